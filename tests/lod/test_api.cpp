// The public API (include/proclod): Rules, derive(Rules), the LoD runtime and
// its draw lists, checked against the internal pipeline they wrap.
#include "proclod/proclod.hpp"

#include "interp/derive.hpp"
#include "lod/lod_pipeline.hpp"
#include "lod/scene.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

using namespace proclod;
namespace fs = std::filesystem;

namespace {

const std::string kHouse = std::string(PROCLOD_SOURCE_DIR) + "/examples/house/house.cga";
const std::string kHousePath = std::string(PROCLOD_SOURCE_DIR) + "/examples/house/lod_path.toml";
const std::string kHouseLod = std::string(PROCLOD_SOURCE_DIR) + "/examples/house/lod.toml";

std::vector<Lot> house_lot() { return {rectangle_lot(20, 14)}; }

TEST(PublicApi, VersionComesFromTheBuild) {
    EXPECT_STREQ(PROCLOD_VERSION, (std::to_string(PROCLOD_VERSION_MAJOR) + "." + std::to_string(PROCLOD_VERSION_MINOR) +
                                   "." + std::to_string(PROCLOD_VERSION_PATCH))
                                      .c_str());
    EXPECT_EQ(PROCLOD_VERSION_NUMBER, PROCLOD_VERSION_MAJOR * 10000 + PROCLOD_VERSION_MINOR * 100 + PROCLOD_VERSION_PATCH);
}

TEST(PublicApi, RulesLoadAndDeriveLikeTheProgram) {
    Diagnostics d;
    const Rules rules = Rules::load(kHouse, d);
    ASSERT_TRUE(rules.valid()) << (d.print(std::cerr), "");
    EXPECT_EQ(rules.path(), kHouse);
    EXPECT_EQ(rules.default_start_rule(), "Lot");
    const std::vector<std::string> names = rules.rule_names();
    EXPECT_NE(std::find(names.begin(), names.end(), "Facade"), names.end());

    const Model a = derive(rules, house_lot(), {}, d);
    const Model b = derive(rules.program(), house_lot(), {}, d);
    EXPECT_FALSE(d.has_errors());
    EXPECT_GT(a.triangle_count(), 0u);
    EXPECT_EQ(a.triangle_count(), b.triangle_count());
    EXPECT_EQ(a.leaves.size(), b.leaves.size());

    // Copies share the program.
    const Rules copy = rules;
    EXPECT_EQ(&copy.program(), &rules.program());
}

TEST(PublicApi, RulesWithErrorsAreNotValid) {
    const fs::path dir = test::fresh_temp_dir("api", "bad_rules");
    std::ofstream(dir / "bad.cga") << "Lot --> extrude(3) Mass\nMass --> comp(f) { side: Wall \n";  // no closing brace
    Diagnostics d;
    const Rules rules = Rules::load((dir / "bad.cga").string(), d);
    EXPECT_FALSE(rules.valid());
    EXPECT_TRUE(d.has_errors());
    Diagnostics missing;
    EXPECT_FALSE(Rules::load((dir / "absent.cga").string(), missing).valid());
    EXPECT_TRUE(missing.has_errors());
    // Deriving rules that did not load is a programming error: an assertion
    // in debug builds, an error and an empty model otherwise.
    EXPECT_DEBUG_DEATH(
        {
            Diagnostics dd;
            const Model m = derive(rules, house_lot(), {}, dd);
            EXPECT_TRUE(m.leaves.empty());
            EXPECT_TRUE(dd.has_errors());
        },
        "did not load");
    fs::remove_all(dir);
}

/// The runtime's draw list against the scene it wraps, frame by frame.
TEST(LodRuntime, DrawListsAgreeWithTheFrameEvaluationAndTheBuiltModel) {
    Diagnostics d;
    LodOptions options;
    auto rt = LodRuntime::create(kHouse, kHousePath, house_lot(), options, d);
    ASSERT_TRUE(rt) << (d.print(std::cerr), "");
    ASSERT_GT(rt->frame_count(), 1);
    const Model& model = rt->model();

    // The same pipeline by hand, as the CLI does it.
    LodPipeline lp;
    ASSERT_TRUE(prepare_lod(kHouse, kHousePath, "", lp, d));
    LevelCache cache;
    LodSettings settings = lod_settings(lp.config);
    LodScene scene(derive(*lp.rewritten, house_lot(), {}, d), settings, cache, d);
    EXPECT_EQ(scene.model().triangle_count(), model.triangle_count());

    DrawList list;
    std::set<Leaf::LodKind> kinds;
    for (int f = 0; f < rt->frame_count(); f += 3) {
        const Camera cam = rt->camera(f);
        rt->draw(cam, list, d);
        const FrameStats want = scene.evaluate(*lp.keep, cam, d).stats;
        EXPECT_EQ(list.stats.triangles, want.triangles) << "frame " << f;
        EXPECT_EQ(list.stats.lod_triangles, want.lod_triangles) << "frame " << f;
        EXPECT_EQ(list.stats.full, want.full);
        EXPECT_EQ(list.stats.reduced, want.reduced);
        EXPECT_EQ(list.stats.impostor, want.impostor);
        EXPECT_EQ(list.stats.culled, want.culled);
        EXPECT_EQ(list.stats.groups, want.groups);

        // Every leaf of the built frame is drawn once by the list, with the
        // same mesh content, material and transform.
        const Model built = rt->build(cam, d);
        std::multiset<std::tuple<std::size_t, std::uint64_t, int>> from_list, from_build;  // (tris, leaf transform key, kind)
        auto key = [](const glm::mat4& m) {
            std::uint64_t h = 0;
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) h = h * 1000003u + std::uint64_t(std::llround(m[c][r] * 1000.0));
            return h;
        };
        std::uint64_t static_tris = 0;
        for (std::uint32_t i : list.static_leaves) {
            const Leaf& l = model.leaves[i];
            ASSERT_LT(l.lod_group, 0);
            static_tris += model.meshes[std::size_t(l.mesh)].triangle_count();
            from_list.insert({model.meshes[std::size_t(l.mesh)].triangle_count(), key(l.transform), 0});
        }
        for (const DrawBatch& b : list.batches) {
            ASSERT_TRUE(b.mesh);
            ASSERT_NE(b.material, nullptr);
            kinds.insert(b.kind);
            if (b.kind == Leaf::LodKind::Full) {
                // The scene's own mesh, not a copy.
                const Leaf& first = model.leaves[b.instances.front()];
                EXPECT_EQ(b.mesh.get(), &model.meshes[std::size_t(first.mesh)]);
                EXPECT_EQ(b.level, -1);
            }
            if (b.kind == Leaf::LodKind::Reduced) {
                EXPECT_GE(b.level, 0);
            }
            for (std::uint32_t i : b.instances) {
                const Leaf& l = model.leaves[i];
                EXPECT_GE(l.lod_group, 0);
                EXPECT_EQ(l.asset, b.asset);
                from_list.insert({b.mesh->triangle_count(), key(l.transform), int(b.kind)});
            }
        }
        for (const Leaf& l : built.leaves) {
            if (l.mesh < 0) continue;
            from_build.insert({built.meshes[std::size_t(l.mesh)].triangle_count(), key(l.transform), int(l.lod_kind)});
        }
        EXPECT_EQ(from_list, from_build) << "frame " << f;
        EXPECT_EQ(built.triangle_count(), list.stats.triangles) << "frame " << f;
        EXPECT_EQ(static_tris + list.stats.lod_triangles, list.stats.triangles);
    }
    // The path shows every form.
    EXPECT_TRUE(kinds.count(Leaf::LodKind::Full));
    EXPECT_TRUE(kinds.count(Leaf::LodKind::Reduced));
    EXPECT_TRUE(kinds.count(Leaf::LodKind::Impostor));
}

TEST(LodRuntime, ADrawListIsReusedAndDrawingIsRepeatable) {
    Diagnostics d;
    auto rt = LodRuntime::create(kHouse, kHouseLod, house_lot(), {}, d);
    ASSERT_TRUE(rt);
    DrawList a, b;
    rt->draw(rt->camera(0), a, d);
    rt->draw(Camera{}, b, d);        // another view first, then the same one again
    rt->draw(rt->camera(0), b, d);
    ASSERT_EQ(a.batches.size(), b.batches.size());
    for (std::size_t i = 0; i < a.batches.size(); ++i) {
        EXPECT_EQ(a.batches[i].kind, b.batches[i].kind);
        EXPECT_EQ(a.batches[i].level, b.batches[i].level);
        EXPECT_EQ(a.batches[i].mesh.get(), b.batches[i].mesh.get());
        EXPECT_EQ(a.batches[i].instances, b.batches[i].instances);
    }
    EXPECT_EQ(a.stats.triangles, b.stats.triangles);
}

TEST(LodRuntime, MissingImpostorImagesAreSaidAndBakedThroughTheLibrary) {
    const fs::path dir = test::fresh_temp_dir("api", "impostors");
    LodOptions options;
    options.impostor_dir = (dir / "impostors").string();
    Diagnostics d;
    auto rt = LodRuntime::create(kHouse, kHouseLod, house_lot(), options, d);
    ASSERT_TRUE(rt);
    EXPECT_EQ(rt->impostor_dir(), options.impostor_dir);
    const int missing = rt->missing_impostors();
    EXPECT_GT(missing, 0);
    bool warned = false;
    for (const Diagnostic& x : d.all())
        warned |= x.severity == Severity::Warning && x.message.find("no impostor image") != std::string::npos &&
                  x.message.find(options.impostor_dir) != std::string::npos;
    EXPECT_TRUE(warned);

    Diagnostics bake;
    const int baked = bake_impostors(*rt, bake);
    if (baked == 0) {
        // No OpenGL here: a warning says so, and nothing changed.
        bool said = false;
        for (const Diagnostic& x : bake.all()) said |= x.message.find("no offscreen OpenGL") != std::string::npos;
        EXPECT_TRUE(said);
        EXPECT_EQ(rt->missing_impostors(), missing);
        GTEST_SKIP() << "no OpenGL context";
    }
    EXPECT_EQ(baked, missing);
    EXPECT_EQ(rt->missing_impostors(), 0);
    // Impostor batches now carry the image.
    DrawList list;
    bool textured = false;
    for (int f = 0; f < 1; ++f) rt->draw(Camera{vec3(400, 2, 400), vec3(10, 5, -7)}, list, d);
    for (const DrawBatch& b : list.batches)
        if (b.kind == Leaf::LodKind::Impostor) {
            EXPECT_FALSE(b.material->texture_file.empty());
            EXPECT_TRUE(fs::exists(b.material->texture_file));
            textured = true;
        }
    EXPECT_TRUE(textured);
    fs::remove_all(dir);
}

TEST(LodRuntime, WithoutAnImpostorFolderAWarningSaysImpostorsAreUntextured) {
    Diagnostics d;
    auto rt = LodRuntime::create(kHouse, kHouseLod, house_lot(), {}, d);
    ASSERT_TRUE(rt);
    EXPECT_TRUE(rt->impostor_dir().empty());
    bool warned = false;
    for (const Diagnostic& x : d.all()) warned |= x.message.find("no impostor folder") != std::string::npos;
    EXPECT_TRUE(warned);
    Diagnostics bake;
    EXPECT_EQ(bake_impostors(*rt, bake), 0);
    EXPECT_GT(bake.warning_count(), 0);
}

TEST(LodRuntime, BadInputGivesNullAndDiagnostics) {
    Diagnostics d;
    EXPECT_EQ(LodRuntime::create(kHouse, "/nonexistent/lod.toml", house_lot(), {}, d), nullptr);
    EXPECT_TRUE(d.has_errors());
    Diagnostics d2;
    EXPECT_EQ(LodRuntime::create("/nonexistent/rules.cga", kHouseLod, house_lot(), {}, d2), nullptr);
    EXPECT_TRUE(d2.has_errors());
}

}  // namespace
