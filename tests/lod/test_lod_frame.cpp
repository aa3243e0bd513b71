// LoD frames: the rewritten rules derived once, keep evaluated per camera,
// InsertLoD products made full, reduced, impostor or culled (paper §5.1).
#include "interp/derive.hpp"
#include "lod/scene.hpp"
#include "lod/lod_pipeline.hpp"

#include "lod_facade.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

using namespace proclod;
namespace fs = std::filesystem;

namespace {

// An n x n grid of quads in the unit square (z = 0.5): 2 n^2 triangles.
std::string grid_obj(int n) {
    std::string s;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) s += "v " + std::to_string(double(i) / n) + " " + std::to_string(double(j) / n) + " 0.5\n";
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            int a = j * (n + 1) + i + 1, b = a + 1, c = a + n + 2, d = a + n + 1;
            s += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n";
            s += "f " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(d) + "\n";
        }
    return s;
}

class LodFrameTest : public ::testing::Test {
protected:
    fs::path dir;
    void SetUp() override {
        dir = fs::temp_directory_path() /
              ("proclod_frame_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
        fs::remove_all(dir);
        fs::create_directories(dir);
        write("glass.obj", grid_obj(10));  // 200 triangles
        write("frame.obj", grid_obj(6));   // 72
        write("door.obj", grid_obj(8));    // 128
        write("rules.cga", test::kFacadeRules);
    }
    void TearDown() override { fs::remove_all(dir); }
    std::string write(const std::string& name, const std::string& text) {
        std::ofstream(dir / name) << text;
        return (dir / name).string();
    }

    /// The rules rewritten with a config whose [lod] keep is `keep`.
    bool prepare(const std::string& keep, LodPipeline& lp, Diagnostics& d, const std::string& extra = "") {
        std::string cfg = "[camera]\nposition = [7.0, 4.0, 20.0]\nlook_at = [7.0, 4.0, 0.0]\nfov_y = 60\n"
                          "resolution = [1000, 1000]\n" + extra +
                          "[lod]\nmin_keep = 10\nlevels = 20\nkeep = \"" + keep + "\"\n";
        LodConfig config;
        if (!parse_lod_config(cfg, (dir / "lod.toml").string(), config, d)) return false;
        return prepare_lod((dir / "rules.cga").string(), std::move(config), "", lp, d);
    }
};

TEST(KeepLevel, RoundsUpToTheLevelGrid) {
    EXPECT_EQ(keep_level(25.0, 20), 5);
    EXPECT_EQ(keep_level(25.5, 20), 6);
    EXPECT_EQ(keep_level(0.0, 20), 0);
    EXPECT_EQ(keep_level(0.01, 20), 1);
    EXPECT_EQ(keep_level(100.0, 20), 20);
    EXPECT_EQ(keep_level(150.0, 20), 20);
    EXPECT_EQ(keep_level(33.3, 3), 1);
    EXPECT_EQ(keep_level(12.345, 0), 1235);  // continuous: hundredths of a percent
}

TEST(LodForm, KeepGivesKindAndLevel) {
    using K = Leaf::LodKind;
    auto form = [](double keep, int levels = 20) {
        const LodForm f = lod_form(keep, 10.0, levels);
        return std::make_pair(f.kind, f.level);
    };
    EXPECT_EQ(form(-1.0), std::make_pair(K::Culled, -1));
    EXPECT_EQ(form(0.0), std::make_pair(K::Impostor, -1));
    EXPECT_EQ(form(9.9), std::make_pair(K::Impostor, -1));
    EXPECT_EQ(form(10.0), std::make_pair(K::Reduced, 2));
    EXPECT_EQ(form(50.0), std::make_pair(K::Reduced, 10));
    EXPECT_EQ(form(99.99), std::make_pair(K::Full, 20));  // rounds up to the full level
    EXPECT_EQ(form(100.0), std::make_pair(K::Full, 20));
    EXPECT_EQ(form(250.0), std::make_pair(K::Full, 20));
    EXPECT_EQ(form(50.0, 0), std::make_pair(K::Reduced, 5000));  // continuous
    EXPECT_EQ(form(100.0, 0), std::make_pair(K::Full, 10000));
}

TEST_F(LodFrameTest, KeepAllGivesTheFullModel) {
    Diagnostics d;
    LodPipeline lp;
    ASSERT_TRUE(prepare("100", lp, d)) << d.all().size();
    Model full = derive(*lp.original, {rectangle_lot(14, 10)}, {}, d);
    Model once = derive(*lp.rewritten, {rectangle_lot(14, 10)}, {}, d);
    LevelCache cache;
    LodScene scene(std::move(once), LodSettings{}, cache, d);
    FrameChoice c = scene.evaluate(*lp.keep, lp.config.camera, d);
    // 8 windows x (glass + frame) + 1 door.
    EXPECT_EQ(c.stats.full, 17u);
    EXPECT_EQ(c.stats.reduced + c.stats.impostor + c.stats.culled, 0u);
    EXPECT_EQ(c.stats.triangles, full.triangle_count());
    Model frame = scene.build(c, d);
    EXPECT_EQ(frame.triangle_count(), full.triangle_count());
    EXPECT_EQ(frame.leaves.size(), full.leaves.size());
    EXPECT_EQ(d.error_count(), 0);
}

TEST_F(LodFrameTest, HalfKeepReducesEveryInsertOnce) {
    Diagnostics d;
    LodPipeline lp;
    ASSERT_TRUE(prepare("50", lp, d));
    Model once = derive(*lp.rewritten, {rectangle_lot(14, 10)}, {}, d);
    const std::size_t meshes_before = once.meshes.size();
    LevelCache cache;
    LodScene scene(std::move(once), LodSettings{}, cache, d);
    FrameChoice c = scene.evaluate(*lp.keep, lp.config.camera, d);
    EXPECT_EQ(c.stats.reduced, 17u);
    for (std::int32_t level : c.level) EXPECT_EQ(level, 10);
    Model frame = scene.build(c, d);
    // Three assets, one reduced mesh each, shared by all their instances.
    EXPECT_EQ(frame.meshes.size(), meshes_before + 3);
    std::set<std::int32_t> used;
    std::uint64_t lod_tris = 0;
    for (const Leaf& l : frame.leaves)
        if (l.lod_group >= 0) {
            EXPECT_EQ(l.lod_kind, Leaf::LodKind::Reduced);
            EXPECT_EQ(l.level, 10);
            EXPECT_FLOAT_EQ(l.keep, 50.0f);
            used.insert(l.mesh);
            lod_tris += frame.meshes[std::size_t(l.mesh)].triangle_count();
        }
    EXPECT_EQ(used.size(), 3u);
    EXPECT_EQ(lod_tris, c.stats.lod_triangles);
    // A flat grid with a locked border cannot lose its border vertices, but
    // halves well below its 200/72/128 triangles: at most 60% remain.
    EXPECT_LE(c.stats.lod_triangles, std::uint64_t(0.6 * (8 * 200 + 8 * 72 + 128)));
    EXPECT_GT(c.stats.lod_triangles, 0u);
    // Second frame: every level comes from memory.
    const auto before = cache.stats().builds;
    scene.evaluate(*lp.keep, lp.config.camera, d);
    EXPECT_EQ(cache.stats().builds, before);
}

TEST_F(LodFrameTest, LowKeepGivesImpostorsAndNegativeCulls) {
    Diagnostics d;
    LodPipeline lp;
    ASSERT_TRUE(prepare("if(prod.has(\\\"Door\\\"), -1, 5)", lp, d)) << (d.print(std::cerr), "");
    Model once = derive(*lp.rewritten, {rectangle_lot(14, 10)}, {}, d);
    const std::size_t leaves = once.leaves.size();
    // Lot numbers to follow through the frame (one lot here: number the leaves).
    for (std::size_t i = 0; i < once.leaves.size(); ++i) once.leaves[i].lot = std::uint32_t(i);
    LevelCache cache;
    LodSettings s;
    s.impostor_dir = (dir / "impostors").string();
    LodScene scene(std::move(once), s, cache, d);
    FrameChoice c = scene.evaluate(*lp.keep, lp.config.camera, d);
    EXPECT_EQ(c.stats.impostor, 16u);
    EXPECT_EQ(c.stats.culled, 1u);
    EXPECT_EQ(c.stats.lod_triangles, 16u * 2);
    Model frame = scene.build(c, d);
    EXPECT_EQ(frame.leaves.size(), leaves - 1);
    // Every frame leaf keeps its lot: the numbers in order, the culled one missing.
    for (std::size_t i = 1; i < frame.leaves.size(); ++i) EXPECT_GT(frame.leaves[i].lot, frame.leaves[i - 1].lot);
    EXPECT_LE(frame.leaves.back().lot, leaves - 1);
    int impostors = 0;
    for (const Leaf& l : frame.leaves) {
        if (l.lod_kind != Leaf::LodKind::Impostor) continue;
        ++impostors;
        const TriMesh& q = frame.meshes[std::size_t(l.mesh)];
        ASSERT_EQ(q.triangle_count(), 2u);
        ASSERT_EQ(q.uvs.size(), 4u);
        // The quad lies on the asset's front face (z = 0.5 for the grids).
        for (const glm::vec3& p : q.positions) EXPECT_FLOAT_EQ(p.z, 0.5f);
        const Material& m = frame.materials[l.material];
        EXPECT_TRUE(m.alpha_mask);
        EXPECT_EQ(fs::path(m.texture).parent_path(), dir / "impostors");
        EXPECT_EQ(fs::path(m.texture).extension(), ".png");
        EXPECT_TRUE(m.texture_file.empty());  // not baked yet
    }
    EXPECT_EQ(impostors, 16);
}

TEST_F(LodFrameTest, FocusDrivesSemanticKeep) {
    Diagnostics d;
    LodPipeline lp;
    ASSERT_TRUE(prepare("if(prod.has(\\\"ground\\\"), 100, 30)", lp, d,
                        "[focus.ground]\nselect = \"Bottom and Window\"\n"));
    Model once = derive(*lp.rewritten, {rectangle_lot(14, 10)}, {}, d);
    LevelCache cache;
    LodSettings s;
    s.focus = {"ground"};
    LodScene scene(std::move(once), s, cache, d);
    FrameChoice c = scene.evaluate(*lp.keep, lp.config.camera, d);
    // Ground-floor windows (4 x glass + frame) full; upper windows and the door at 30.
    EXPECT_EQ(c.stats.full, 8u);
    EXPECT_EQ(c.stats.reduced, 9u);
    int focused = 0;
    for (const LodProduct& p : scene.products()) focused += (p.focus_mask & 1) != 0;
    EXPECT_EQ(focused, 4);
    ASSERT_EQ(scene.focus_indices().size(), 1u);
    EXPECT_EQ(scene.focus_indices()[0].size(), 4u);
}

TEST_F(LodFrameTest, DistanceCriterionFollowsTheCamera) {
    Diagnostics d;
    LodPipeline lp;
    ASSERT_TRUE(prepare("Distance_LoD(camera, prod, min_dist = 5, max_dist = 25)", lp, d));
    Model once = derive(*lp.rewritten, {rectangle_lot(14, 10)}, {}, d);
    LevelCache cache;
    LodScene scene(std::move(once), LodSettings{}, cache, d);
    // The facade is the lot's front edge at z = 0, facing +z.
    Camera near = lp.config.camera, far = lp.config.camera;
    near.position = vec3(7, 4, 1);
    far.position = vec3(7, 4, 200);
    FrameChoice cn = scene.evaluate(*lp.keep, near, d), cf = scene.evaluate(*lp.keep, far, d);
    EXPECT_GT(cn.stats.full, 0u);
    EXPECT_EQ(cf.stats.full + cf.stats.reduced, 0u);
    EXPECT_EQ(cf.stats.impostor, 17u);
    EXPECT_GT(cn.stats.triangles, cf.stats.triangles);
    // Every group's keep is the linear ramp of its centre's distance.
    for (std::size_t g = 0; g < scene.products().size(); ++g) {
        double dist = glm::length(scene.products()[g].center - near.position);
        double expect = std::clamp((25.0 - dist) / 20.0 * 100.0, 0.0, 100.0);
        EXPECT_NEAR(cn.keep[g], expect, 1e-3);
    }
}

}  // namespace

namespace {

TEST_F(LodFrameTest, StandardStrategyGivesTheSameTriangles) {
    Diagnostics d;
    LodPipeline lp;
    ASSERT_TRUE(prepare("Distance_LoD(camera, prod, min_dist = 2, max_dist = 30)", lp, d));
    const std::vector<Lot> lots{rectangle_lot(14, 10)};
    LevelCache cache;
    LodScene scene(derive(*lp.rewritten, lots, {}, d), LodSettings{}, cache, d);
    int mixed = 0;
    for (double z : {1.0, 4.0, 9.0, 16.0, 28.0, 60.0}) {
        Camera cam = lp.config.camera;
        cam.position = vec3(3, 2, z);
        FrameChoice ours = scene.evaluate(*lp.keep, cam, d);
        Model frame;
        FrameStats std_stats = standard_lod_frame(*lp.rewritten, lots, {}, *lp.keep, cam, LodSettings{}, d, &frame);
        EXPECT_EQ(std_stats.triangles, ours.stats.triangles) << z;
        EXPECT_EQ(std_stats.full, ours.stats.full);
        EXPECT_EQ(std_stats.reduced, ours.stats.reduced);
        EXPECT_EQ(std_stats.impostor, ours.stats.impostor);
        EXPECT_EQ(frame.triangle_count(), ours.stats.triangles);
        mixed += ours.stats.full > 0 && ours.stats.reduced > 0;
    }
    EXPECT_GT(mixed, 0);  // some frames mix levels, so the comparison means something
    EXPECT_EQ(d.error_count(), 0);
}

TEST_F(LodFrameTest, SameFramesForAnyThreadCountAndRun) {
    Diagnostics d;
    LodPipeline lp;
    ASSERT_TRUE(prepare("Distance_LoD(camera, prod, min_dist = 2, max_dist = 30) * (0.5 + 0.5 * (prod.center.x > 7))",
                        lp, d));
    std::vector<Lot> lots;
    for (int i = 0; i < 6; ++i) {
        Lot l = rectangle_lot(10 + i, 10);
        for (vec3& p : l.polygon.outer) p.x += 30.0 * i;
        lots.push_back(l);
    }
    auto frame_of = [&](int threads) {
        DeriveOptions o;
        o.threads = threads;
        LevelCache cache;
        LodScene scene(derive(*lp.rewritten, lots, o, d), LodSettings{}, cache, d);
        Camera cam = lp.config.camera;
        cam.position = vec3(40, 3, 12);
        FrameChoice c = scene.evaluate(*lp.keep, cam, d);
        return std::make_pair(c, scene.build(c, d));
    };
    auto [c1, m1] = frame_of(1);
    auto [c2, m2] = frame_of(2);
    auto [c3, m3] = frame_of(0);
    EXPECT_EQ(c1.keep, c2.keep);
    EXPECT_EQ(c1.level, c2.level);
    EXPECT_EQ(c1.keep, c3.keep);
    EXPECT_EQ(c1.stats.triangles, c2.stats.triangles);
    ASSERT_EQ(m1.leaves.size(), m2.leaves.size());
    for (std::size_t i = 0; i < m1.leaves.size(); ++i) {
        EXPECT_EQ(m1.leaves[i].level, m2.leaves[i].level);
        EXPECT_EQ(m1.leaves[i].transform, m2.leaves[i].transform);
        const TriMesh& a = m1.meshes[std::size_t(m1.leaves[i].mesh)];
        const TriMesh& b = m2.meshes[std::size_t(m2.leaves[i].mesh)];
        EXPECT_EQ(a.indices, b.indices);
        EXPECT_EQ(a.positions, b.positions);
    }
    EXPECT_GT(c1.stats.reduced, 0u);
}

}  // namespace
