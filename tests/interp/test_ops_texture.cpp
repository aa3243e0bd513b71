// Texture coordinates: setupProjection, projectUV, tileUV, scaleUV,
// translateUV, rotateUV, normalizeUV, deleteUV, copyUV, split(u|v), and the
// material's texture and colour, on hand-computed cases.
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

using namespace proclod;
namespace fs = std::filesystem;

namespace {

using Result = test::Derived;

Result run(const std::string& src, std::vector<Lot> lots = {rectangle_lot(20, 30)}, const std::string& path = "test.cga") {
    return test::derive_text(src, lots, {}, path);
}

std::vector<const Leaf*> leaves_named(const Model& m, const std::string& name) {
    std::vector<const Leaf*> out;
    for (const Leaf& l : m.leaves)
        if (m.names[l.rule] == name) out.push_back(&l);
    return out;
}

/// A leaf's texture coordinates as CGA has them (v up: the mesh stores glTF's v down).
std::vector<vec2> cga_uvs(const Model& m, const Leaf& l) {
    std::vector<vec2> out;
    if (l.mesh < 0) return out;
    for (const glm::vec2& t : m.meshes[std::size_t(l.mesh)].uvs) out.emplace_back(t.x, 1.0 - t.y);
    return out;
}

struct Range {
    vec2 lo{1e300}, hi{-1e300};
};

Range uv_range(const Model& m, const Leaf& l) {
    Range r;
    for (const vec2& t : cga_uvs(m, l)) {
        r.lo = glm::min(r.lo, t);
        r.hi = glm::max(r.hi, t);
    }
    return r;
}

/// The one leaf named `name`, with uvs on every vertex.
const Leaf& one_uv_leaf(const Result& r, const std::string& name) {
    static const Leaf none;
    const auto v = leaves_named(r.model, name);
    EXPECT_EQ(v.size(), 1u) << r.messages;
    if (v.empty() || v[0]->mesh < 0) return none;
    const TriMesh& mesh = r.model.meshes[std::size_t(v[0]->mesh)];
    EXPECT_EQ(mesh.uvs.size(), mesh.positions.size());
    return *v[0];
}

void expect_range(const Result& r, const std::string& name, vec2 lo, vec2 hi) {
    const Leaf& l = one_uv_leaf(r, name);
    const Range got = uv_range(r.model, l);
    EXPECT_NEAR(got.lo.x, lo.x, 1e-6) << name << "\n" << r.messages;
    EXPECT_NEAR(got.lo.y, lo.y, 1e-6) << name;
    EXPECT_NEAR(got.hi.x, hi.x, 1e-6) << name;
    EXPECT_NEAR(got.hi.y, hi.y, 1e-6) << name;
}

// The front facade of a 20 m wide lot extruded 9 m: scope 20 x 9.
const std::string kFacade = "Lot --> extrude(9) comp(f) { front : Facade }\n";

}  // namespace

TEST(OpsTexture, NoProjectionNoUvs) {
    Result r = run(kFacade + "Facade --> X.");
    const auto v = leaves_named(r.model, "X");
    ASSERT_EQ(v.size(), 1u);
    EXPECT_TRUE(r.model.meshes[std::size_t(v[0]->mesh)].uvs.empty());
}

TEST(OpsTexture, SetupProjectionScopeXy) {
    // 2 m x 3 m tiles over 20 m x 9 m: u to 10, v to 3; v follows the height.
    Result r = run(kFacade + "Facade --> setupProjection(0, scope.xy, 2, 3) projectUV(0) X.");
    EXPECT_EQ(r.errors + r.warnings, 0) << r.messages;
    expect_range(r, "X", {0, 0}, {10, 3});
    const Leaf& l = one_uv_leaf(r, "X");
    const TriMesh& mesh = r.model.meshes[std::size_t(l.mesh)];
    const auto uvs = cga_uvs(r.model, l);
    for (std::size_t i = 0; i < uvs.size(); ++i) EXPECT_NEAR(uvs[i].y * 3.0, mesh.positions[i].y, 1e-5);
}

TEST(OpsTexture, ReferenceFacadeTiles) {
    // The reference's setupProjection(0, scope.xy, 1.5, 1, 0, 0, 1): 1.5 m x 1 m tiles.
    Result r = run(kFacade + "Facade --> setupProjection(0, scope.xy, 1.5, 1, 0, 0, 1) projectUV(0) X.");
    expect_range(r, "X", {0, 0}, {20 / 1.5, 9});
    // scope.sx x scope.sy (the dirt map's) spans the facade once.
    Result s = run(kFacade + "Facade --> setupProjection(2, scope.xy, scope.sx, scope.sy, 0, 0, 1) projectUV(2) "
                             "copyUV(2, 0) X.");
    expect_range(s, "X", {0, 0}, {1, 1});
}

TEST(OpsTexture, RelativeAndFloatingSizes) {
    // '0.5: half the scope (10 m tiles); ~2 on a 7 m scope: 4 tiles of 1.75 m.
    Result r = run(kFacade + "Facade --> setupProjection(0, scope.xy, '0.5, '1) projectUV(0) X.");
    expect_range(r, "X", {0, 0}, {2, 1});
    Result s = run("Lot --> extrude(9) comp(f) { front : s(7, '1, '1) Facade }\n"
                   "Facade --> setupProjection(0, scope.xy, ~2, ~4) projectUV(0) X.");
    // 7 / ~2 -> 4 tiles; 9 / ~4 -> 2 tiles.
    expect_range(s, "X", {0, 0}, {4, 2});
}

TEST(OpsTexture, OffsetsAndSecondAxisOrder) {
    // Offsets add to the distances before dividing: u = (x + 1) / 2.
    Result r = run(kFacade + "Facade --> setupProjection(0, scope.xy, 2, 3, 1, -3) projectUV(0) X.");
    expect_range(r, "X", {0.5, -1}, {10.5, 2});
    // scope.yx: u along the height, v along the width.
    Result s = run(kFacade + "Facade --> setupProjection(0, scope.yx, 3, 2) projectUV(0) X.");
    expect_range(s, "X", {0, 0}, {3, 10});
}

TEST(OpsTexture, WorldProjection) {
    // world.xz on the lot (20 x 30 at the origin): u = x / 4, v = z / 5.
    Result r = run("Lot --> setupProjection(0, world.xz, 4, 5) projectUV(0) X.");
    const Leaf& l = one_uv_leaf(r, "X");
    const TriMesh& mesh = r.model.meshes[std::size_t(l.mesh)];
    const auto uvs = cga_uvs(r.model, l);
    ASSERT_FALSE(uvs.empty());
    for (std::size_t i = 0; i < uvs.size(); ++i) {
        EXPECT_NEAR(uvs[i].x, mesh.positions[i].x / 4.0, 1e-5);
        EXPECT_NEAR(uvs[i].y, mesh.positions[i].z / 5.0, 1e-5);
    }
}

TEST(OpsTexture, TileUV) {
    // After a '1 x '1 projection (uv in [0, 1]), 4 m x 3 m tiles: u to 5, v to 3.
    const std::string base = kFacade + "Facade --> setupProjection(0, scope.xy, '1, '1) projectUV(0) ";
    expect_range(run(base + "tileUV(0, 4, 3) X."), "X", {0, 0}, {5, 3});
    // ~6 on 20 m: 3 tiles; '0.5 of 9 m: 2 tiles. 0 leaves v alone.
    expect_range(run(base + "tileUV(0, ~6, '0.5) X."), "X", {0, 0}, {3, 2});
    expect_range(run(base + "tileUV(0, 10, 0) X."), "X", {0, 0}, {2, 1});
}

TEST(OpsTexture, ScaleTranslateRotate) {
    const std::string base = kFacade + "Facade --> setupProjection(0, scope.xy, '1, '1) projectUV(0) ";
    expect_range(run(base + "scaleUV(0, 2, -1) X."), "X", {0, -1}, {2, 0});
    expect_range(run(base + "translateUV(0, 0.5, -2) X."), "X", {0.5, -2}, {1.5, -1});
    // 90 degrees counter-clockwise about (0, 0): (u, v) -> (-v, u).
    Result r = run(base + "rotateUV(0, 90) X.");
    expect_range(r, "X", {-1, 0}, {0, 1});
    const Leaf& l = one_uv_leaf(r, "X");
    const TriMesh& mesh = r.model.meshes[std::size_t(l.mesh)];
    const auto uvs = cga_uvs(r.model, l);
    for (std::size_t i = 0; i < uvs.size(); ++i) EXPECT_NEAR(uvs[i].x, -mesh.positions[i].y / 9.0, 1e-5);
}

TEST(OpsTexture, NormalizeUV) {
    // u in [0, 10], v in [0, 3] before.
    const std::string base = kFacade + "Facade --> setupProjection(0, scope.xy, 2, 3) projectUV(0) ";
    expect_range(run(base + "normalizeUV(0, uv, collectiveAllFaces) X."), "X", {0, 0}, {1, 1});
    expect_range(run(base + "normalizeUV(0, uvUniform, collectiveAllFaces) X."), "X", {0, 0}, {1, 0.3});
    expect_range(run(base + "normalizeUV(0, u, separatePerFace) X."), "X", {0, 0}, {1, 3});
    expect_range(run(base + "translateUV(0, 1, 1) normalizeUV(0, v, separatePerFace) X."), "X", {1, 0}, {11, 1});
}

TEST(OpsTexture, NormalizeUVPerFaceOrAll) {
    // The mass projected with scope.xy: the top face's v is 3 everywhere
    // (9 m / 3 m). Over all faces, it normalizes to 1; on its own, a
    // coordinate with no range goes to 0.
    const std::string base = "Lot --> extrude(9) setupProjection(0, scope.xy, 2, 3) projectUV(0) ";
    for (const bool per_face : {false, true}) {
        Result r = run(base + "normalizeUV(0, uv, " + (per_face ? "separatePerFace" : "collectiveAllFaces") + ") X.");
        const Leaf& l = one_uv_leaf(r, "X");
        const TriMesh& mesh = r.model.meshes[std::size_t(l.mesh)];
        const auto uvs = cga_uvs(r.model, l);
        ASSERT_EQ(uvs.size(), mesh.positions.size());
        int top_at_0 = 0, top_at_1 = 0;
        for (std::size_t i = 0; i < uvs.size(); ++i) {
            EXPECT_GE(uvs[i].y, -1e-6);
            EXPECT_LE(uvs[i].y, 1 + 1e-6);
            if (std::abs(mesh.positions[i].y - 9.0f) < 1e-4f) (std::abs(uvs[i].y) < 1e-6 ? top_at_0 : top_at_1)++;
        }
        if (per_face) EXPECT_GT(top_at_0, 0);
        else EXPECT_EQ(top_at_0, 0);
        EXPECT_GT(top_at_1, 0);
    }
}

TEST(OpsTexture, DeleteAndCopyUV) {
    const std::string base = kFacade + "Facade --> setupProjection(0, scope.xy, 2, 3) projectUV(0) ";
    Result r = run(base + "deleteUV(0) X.");
    const auto v = leaves_named(r.model, "X");
    ASSERT_EQ(v.size(), 1u);
    EXPECT_TRUE(r.model.meshes[std::size_t(v[0]->mesh)].uvs.empty());
    // Set 1 projected, copied onto set 0 (what the mesh carries).
    Result c = run(kFacade + "Facade --> setupProjection(1, scope.xy, 4, 9) projectUV(1) copyUV(1, 0) X.");
    expect_range(c, "X", {0, 0}, {5, 1});
}

TEST(OpsTexture, ProjectionFollowsSplitAndSurvivesTransforms) {
    // Set up on the facade, projected in each tile: the tiles continue one
    // another (no seams). 5 m tiles of a 20 m facade, 2 m texture: tile 1 has u 2.5..5.
    Result r = run(kFacade + "Facade --> setupProjection(0, scope.xy, 2, 3) split(x) { 5 : W }*\n"
                             "W --> projectUV(0) X.");
    const auto xs = leaves_named(r.model, "X");
    ASSERT_EQ(xs.size(), 4u) << r.messages;
    std::vector<double> starts;
    for (const Leaf* l : xs) {
        const Range g = uv_range(r.model, *l);
        EXPECT_NEAR(g.hi.x - g.lo.x, 2.5, 1e-6);
        starts.push_back(g.lo.x);
    }
    std::sort(starts.begin(), starts.end());
    for (std::size_t k = 0; k < starts.size(); ++k) EXPECT_NEAR(starts[k], 2.5 * double(k), 1e-6);
    // Coordinates stay on their vertices through s() and t().
    expect_range(run(kFacade + "Facade --> setupProjection(0, scope.xy, 2, 3) projectUV(0) s('0.5, '1, 0) t(1, 0, 0) X."),
                 "X", {0, 0}, {10, 3});
}

TEST(OpsTexture, SplitCarriesUVs) {
    // Projected before the split: the pieces keep the coordinates of their place.
    Result r = run(kFacade + "Facade --> setupProjection(0, scope.xy, '1, '1) projectUV(0) "
                             "split(x) { 5 : A | ~1 : B }");
    expect_range(r, "A", {0, 0}, {0.25, 1});
    expect_range(r, "B", {0.25, 0}, {1, 1});
    Result v = run(kFacade + "Facade --> setupProjection(0, scope.xy, '1, '1) projectUV(0) split(y) { 3 : A | ~1 : B }");
    expect_range(v, "A", {0, 0}, {1, 1.0 / 3});
    expect_range(v, "B", {0, 1.0 / 3}, {1, 1});
}

TEST(OpsTexture, SplitUVSpace) {
    // The reference: split(u, uvSpace, 0) { 0.5 : X }* cuts at u = 0.5 whatever the facade's size.
    Result r = run(kFacade + "Facade --> setupProjection(0, scope.xy, '1, '1) projectUV(0) "
                             "split(u, uvSpace, 0) { 0.5 : X. }*");
    EXPECT_EQ(r.errors + r.warnings, 0) << r.messages;
    const auto xs = leaves_named(r.model, "X");
    ASSERT_EQ(xs.size(), 2u);
    for (const Leaf* l : xs) {
        const Range g = uv_range(r.model, *l);
        EXPECT_NEAR(g.hi.x - g.lo.x, 0.5, 1e-6);
        EXPECT_NEAR(g.hi.y - g.lo.y, 1.0, 1e-6);
        Box3 b;
        for (const glm::vec3& p : r.model.meshes[std::size_t(l->mesh)].positions) b.extend(vec3(p));
        EXPECT_NEAR(std::max(b.size().x, b.size().z), 10.0, 1e-5);  // half of the 20 m facade
        EXPECT_NEAR(b.size().y, 9.0, 1e-5);
    }
    // unitSpace: sizes in metres on the surface; 5 m parts of 20 m.
    Result u = run(kFacade + "Facade --> setupProjection(0, scope.xy, '1, '1) projectUV(0) "
                             "split(u, unitSpace, 0) { 5 : X }*");
    EXPECT_EQ(leaves_named(u.model, "X").size(), 4u) << u.messages;
    // v in uvSpace: split.index counts the parts.
    Result w = run(kFacade + "Facade --> setupProjection(0, scope.xy, 2, 3) projectUV(0) "
                             "split(v, uvSpace, 0) { 1 : X | ~1 : Y }");
    expect_range(w, "X", {0, 0}, {10, 1});
    expect_range(w, "Y", {0, 1}, {10, 3});
}

TEST(OpsTexture, SplitUVWithoutCoordinatesSplitsTheScope) {
    // Chosen: as if the set spanned the scope once (u along x), with a warning.
    Result r = run(kFacade + "Facade --> split(u, unitSpace, 0) { 5 : X. }*");
    const auto xs = leaves_named(r.model, "X");
    ASSERT_EQ(xs.size(), 4u) << r.messages;
    EXPECT_TRUE(r.model.meshes[std::size_t(xs[0]->mesh)].uvs.empty());  // the stand-in set is not kept
    EXPECT_NE(r.messages.find("without texture coordinates"), std::string::npos) << r.messages;
    Result v = run("Lot --> split(v, uvSpace, 0) { 0.25 : X. }*");  // the flat lot: v along z (30 m)
    const auto vs = leaves_named(v.model, "X");
    ASSERT_EQ(vs.size(), 4u) << v.messages;
    Box3 b;
    for (const glm::vec3& p : v.model.meshes[std::size_t(vs[0]->mesh)].positions) b.extend(vec3(p));
    EXPECT_NEAR(b.size().z, 7.5, 1e-5);
    EXPECT_NEAR(b.size().x, 20.0, 1e-5);
}

TEST(OpsTexture, BadArguments) {
    Result r = run(kFacade + "Facade --> setupProjection(12, scope.xy, 1, 1) X.");
    EXPECT_GE(r.errors, 1);
    EXPECT_NE(r.messages.find("test.cga:2:"), std::string::npos) << r.messages;
    Result z = run(kFacade + "Facade --> setupProjection(0, scope.xy, 0, 1) X.");
    EXPECT_GE(z.errors, 1) << z.messages;
    Result p = run(kFacade + "Facade --> projectUV(3) X.");
    EXPECT_NE(p.messages.find("without a setupProjection"), std::string::npos) << p.messages;
}

TEST(OpsTexture, ColorWithOpacity) {
    Result r = run("Lot --> color(\"#ff000080\") X.");
    ASSERT_EQ(r.errors + r.warnings, 0) << r.messages;
    const auto v = leaves_named(r.model, "X");
    ASSERT_EQ(v.size(), 1u);
    const Material& m = r.model.materials[v[0]->material];
    EXPECT_NEAR(m.color.r, 1.0, 1e-6);
    EXPECT_NEAR(m.color.g, 0.0, 1e-6);
    EXPECT_NEAR(m.color.a, 128.0 / 255.0, 1e-6);
    // material.color.* read back sRGB, as written.
    Result s = run("Lot --> color(\"#80402080\") set(material.opacity, material.color.r) "
                   "color(material.color.r, 0, 0) X.");
    const auto w = leaves_named(s.model, "X");
    ASSERT_EQ(w.size(), 1u) << s.messages;
    EXPECT_NEAR(s.model.materials[w[0]->material].color.a, 128.0 / 255.0, 1e-6);
    EXPECT_NEAR(s.model.materials[w[0]->material].color.r, srgb_to_linear(128.0f / 255.0f), 1e-6);
}

TEST(OpsTexture, OpacityMapModeMask) {
    Result r = run("Lot --> set(material.opacitymap.mode, \"mask\") A\nA --> X.");
    ASSERT_EQ(r.errors + r.warnings, 0) << r.messages;
    EXPECT_TRUE(r.model.materials[leaves_named(r.model, "X")[0]->material].alpha_mask);
    Result b = run("Lot --> set(material.opacitymap.mode, \"mask\") set(material.opacitymap.mode, \"blend\") X.");
    EXPECT_FALSE(b.model.materials[leaves_named(b.model, "X")[0]->material].alpha_mask);
    Result w = run("Lot --> set(material.opacitymap.mode, \"cutout\") X.");
    EXPECT_NE(w.messages.find("material.opacitymap.mode"), std::string::npos) << w.messages;
}

TEST(OpsTexture, TextureResolvesLikeAssets) {
    const fs::path dir = test::fresh_temp_dir("ops_texture", "resolve");
    { std::ofstream(dir / "bricks.png") << "not really a png"; }
    const std::string rules = kFacade + "Facade --> setupProjection(0, scope.xy, 2, 3) texture(\"bricks.png\") projectUV(0) X.";
    Result r = run(rules, {rectangle_lot(20, 30)}, (dir / "test.cga").string());
    EXPECT_EQ(r.errors + r.warnings, 0) << r.messages;
    const auto v = leaves_named(r.model, "X");
    ASSERT_EQ(v.size(), 1u);
    const Material& m = r.model.materials[v[0]->material];
    EXPECT_EQ(m.texture, "bricks.png");
    EXPECT_EQ(fs::path(m.texture_file), (dir / "bricks.png").lexically_normal());
    // set(material.colormap, ...) does the same.
    Result s = run(kFacade + "Facade --> set(material.colormap, \"bricks.png\") X.", {rectangle_lot(20, 30)},
                   (dir / "test.cga").string());
    EXPECT_EQ(s.model.materials[leaves_named(s.model, "X")[0]->material].texture_file, m.texture_file);
    // Missing: a warning, the name kept; outside the folders: an error.
    Result miss = run(kFacade + "Facade --> texture(\"nothere.png\") X.", {rectangle_lot(20, 30)},
                      (dir / "test.cga").string());
    EXPECT_NE(miss.messages.find("not found"), std::string::npos) << miss.messages;
    Result out = run(kFacade + "Facade --> texture(\"../../outside.png\") X.", {rectangle_lot(20, 30)},
                     (dir / "test.cga").string());
    EXPECT_GE(out.errors, 1) << out.messages;
}
