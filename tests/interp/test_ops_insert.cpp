// Inserting assets and primitives (ops_insert.cpp): the placements of the
// insert modes and of zero scope sizes, up axes, primitive sizes and counts,
// and insertAlongUV, by hand on the reference's statements.
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace proclod;
namespace fs = std::filesystem;

namespace {

/// A folder with box.obj: a 2 x 1 x 0.5 box with its min corner at (1, 1, 1).
class InsertOps : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = test::fresh_temp_dir("ops_insert", ::testing::UnitTest::GetInstance()->current_test_info()->name());
        std::ofstream(dir_ / "box.obj") << "v 1 1 1\nv 3 1 1\nv 3 2 1\nv 1 2 1\nv 1 1 1.5\nv 3 1 1.5\nv 3 2 1.5\nv 1 2 1.5\n"
                                           "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
    }
    void TearDown() override { fs::remove_all(dir_); }

    test::Derived run(const std::string& rules, std::vector<Lot> lots = {rectangle_lot(20, 30)}) {
        return test::derive_text(rules, lots, {}, (dir_ / "r.cga").string());
    }

    fs::path dir_;
};

Box3 world_box(const Model& m) {
    Box3 b;
    for (const Leaf& l : m.leaves) {
        if (l.mesh < 0) continue;
        for (const glm::vec3& p : m.meshes[std::size_t(l.mesh)].positions)
            b.extend(vec3(l.transform * glm::vec4(p, 1.0f)));
    }
    return b;
}

void expect_box(const Box3& b, const vec3& lo, const vec3& hi, double eps = 1e-4) {
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(b.min[i], lo[i], eps) << "min axis " << i;
        EXPECT_NEAR(b.max[i], hi[i], eps) << "max axis " << i;
    }
}

double report_sum(const Model& m, const std::string& key) {
    auto it = m.stats.reports.find(key);
    return it == m.stats.reports.end() ? NAN : it->second.sum;
}

// The lot 20 x 30: scope origin (0, 0, -30), axes along the world's, size (20, 0, 30).

TEST_F(InsertOps, OneZeroScopeSizeTakesTheMeanScaleOfTheOthers) {
    auto r = run("Lot --> i(\"box.obj\") report(\"sy\", scope.sy) X.");
    ASSERT_EQ(r.errors, 0) << r.messages;
    // x: 20 / 2 = 10, z: 30 / 0.5 = 60; y takes (10 + 60) / 2 = 35: 35 m high.
    expect_box(world_box(r.model), {0, 0, -30}, {20, 35, 0});
    EXPECT_DOUBLE_EQ(report_sum(r.model, "sy"), 35.0);
    // The asset counts the faces it was written with: 6 quads, 8 corners, 12 triangles.
    EXPECT_EQ(r.model.face_count(), 6u);
    EXPECT_EQ(r.model.vertex_count(), 8u);
    EXPECT_EQ(r.model.triangle_count(), 12u);
}

TEST_F(InsertOps, AnAssetCountsItsPolygonsPerMaterialPartAndPerInstance) {
    std::ofstream(dir_ / "m.mtl") << "newmtl red\nKd 1 0 0\nnewmtl green\nKd 0 1 0\n";
    std::ofstream(dir_ / "two.obj") << "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\n"
                                       "usemtl red\nf 1 2 3 4\nf 1 5 6 2\nusemtl green\nf 1 4 5\nf 2 6 3\n"
                                       "usemtl red\nf 4 3 6 5\n";
    // Red: 3 quads (6 triangles), green: 2 triangles; inserted twice.
    auto r = run("Lot --> split(x) { 10 : i(\"two.obj\") X. }*");
    ASSERT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(r.model.leaves.size(), 4u);  // 2 instances x 2 parts
    EXPECT_EQ(r.model.face_count(), 2u * (3 + 2));
    EXPECT_EQ(r.model.triangle_count(), 2u * (6 + 2));
}

TEST_F(InsertOps, TwoZeroSizesScaleUniformlyAndMoveAlongTheZeroAxes) {
    // Only sx = 4: k = 4 / 2 = 2 everywhere; the scope moves by k * (1, 1) in y and z.
    auto r = run("Lot --> s(4, 0, 0) i(\"box.obj\") report(\"sz\", scope.sz) X.");
    ASSERT_EQ(r.errors, 0) << r.messages;
    expect_box(world_box(r.model), {0, 2, -28}, {4, 4, -27});
    EXPECT_DOUBLE_EQ(report_sum(r.model, "sz"), 1.0);
}

TEST_F(InsertOps, ZeroScopeAndKeepSizeAndPositionKeepTheAsset) {
    // s(0,0,0): the scope takes the asset's size and moves by its position (1, 1, 1).
    for (const char* rules : {"Lot --> s(0, 0, 0) i(\"box.obj\") report(\"sx\", scope.sx) X.",
                              "Lot --> i(\"box.obj\", yUp, keepSizeAndPosition) report(\"sx\", scope.sx) X."}) {
        auto r = run(rules);
        ASSERT_EQ(r.errors, 0) << r.messages;
        expect_box(world_box(r.model), {1, 1, -29}, {3, 2, -28.5});
        EXPECT_DOUBLE_EQ(report_sum(r.model, "sx"), 2.0);
    }
}

TEST_F(InsertOps, KeepSizeAlignPositionCentresInXzOnYZero) {
    auto r = run("Lot --> i(\"box.obj\", yUp, keepSizeAlignPosition) X.");
    ASSERT_EQ(r.errors, 0) << r.messages;
    // x: (20 - 2) / 2 = 9; z: (30 - 0.5) / 2 = 14.75 from the scope's back.
    expect_box(world_box(r.model), {9, 0, -15.25}, {11, 1, -14.75});
}

TEST_F(InsertOps, AlignSizeAndPositionWithCleanupModesFitsTheScope) {
    for (const char* cleanup : {"noCleanup", "numericalCleanup"}) {
        auto r = run(std::string("Lot --> s(4, 3, 2) i(\"box.obj\", yUp, alignSizeAndPosition, ") + cleanup + ") X.");
        ASSERT_EQ(r.errors, 0) << r.messages;
        expect_box(world_box(r.model), {0, 0, -30}, {4, 3, -28});
    }
}

TEST_F(InsertOps, NumericalCleanupDropsDegenerateTrianglesNoCleanupKeepsThem) {
    // A unit quad (2 triangles), a triangle with a 1e-9 edge and a needle
    // whose corner angle is about 1e-8 rad: numericalCleanup (the default)
    // keeps the quad's 2 triangles, noCleanup all 4.
    std::ofstream(dir_ / "dirty.obj") << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 1 1.000000001 0\nv 0.5 0.00000001 0\n"
                                         "f 1 2 3\nf 1 3 4\nf 3 5 4\nf 1 2 6\n";
    for (const char* rules : {"Lot --> i(\"dirty.obj\") X.", "Lot --> i(\"dirty.obj\", yUp, alignSizeAndPosition, numericalCleanup) X."}) {
        auto r = run(rules);
        ASSERT_EQ(r.errors, 0) << r.messages;
        EXPECT_EQ(r.model.triangle_count(), 2u) << rules;
    }
    auto raw = run("Lot --> i(\"dirty.obj\", yUp, alignSizeAndPosition, noCleanup) X.");
    ASSERT_EQ(raw.errors, 0) << raw.messages;
    EXPECT_EQ(raw.model.triangle_count(), 4u);
    // A clean asset is inserted as it is, with either mode.
    auto box = run("Lot --> i(\"box.obj\") X.");
    EXPECT_EQ(box.model.triangle_count(), 12u);
}

TEST_F(InsertOps, ZUpTurnsTheAssetMinus90DegreesAboutX) {
    // (x, y, z) -> (x, z, -y): the box spans x 1..3, y 1..1.5, z -2..-1.
    auto r = run("Lot --> i(\"box.obj\", zUp, keepSizeAndPosition) report(\"sy\", scope.sy) X.");
    ASSERT_EQ(r.errors, 0) << r.messages;
    expect_box(world_box(r.model), {1, 1, -32}, {3, 1.5, -31});
    EXPECT_DOUBLE_EQ(report_sum(r.model, "sy"), 0.5);
}

TEST_F(InsertOps, BadUpAxisModeOrCleanupIsAnErrorAtTheArgument) {
    auto r = run("Lot --> i(\"box.obj\", \"sideways\") X.");
    EXPECT_NE(r.messages.find("r.cga:1:22: error: up axis 'sideways' of 'i' is not yUp or zUp"), std::string::npos)
        << r.messages;
    r = run("Lot --> i(\"box.obj\", yUp, \"fit\") X.");
    EXPECT_NE(r.messages.find("error: insert mode 'fit' of 'i' is not"), std::string::npos) << r.messages;
    r = run("Lot --> i(\"box.obj\", yUp, keepSizeAndPosition, \"tidy\") X.");
    EXPECT_NE(r.messages.find("error: cleanup mode 'tidy' of 'i' is not numericalCleanup or noCleanup"),
              std::string::npos)
        << r.messages;
}

// ---- primitives ----

TEST_F(InsertOps, PrimitiveCubeFillsTheScopeWithTheMeanForAZeroSize) {
    // Reference: the scope's zero size takes the average of the others: (20 + 10) / 2 = 15.
    auto r = run("Lot --> primitiveCube() X.", {rectangle_lot(20, 10)});
    ASSERT_EQ(r.errors, 0) << r.messages;
    expect_box(world_box(r.model), {0, 0, -10}, {20, 15, 0});
    EXPECT_EQ(r.model.face_count(), 6u);
    EXPECT_EQ(r.model.vertex_count(), 8u);
    EXPECT_EQ(r.model.triangle_count(), 12u);
}

TEST_F(InsertOps, PrimitivesWithASizeSitInTheXzCentreOnYZero) {
    // primitiveCube(10, 15, 20) on 20 x 30: x 5..15, z 5..25 from the back.
    auto r = run("Lot --> primitiveCube(10, 15, 20) report(\"sx\", scope.sx) X.");
    ASSERT_EQ(r.errors, 0) << r.messages;
    expect_box(world_box(r.model), {5, 0, -25}, {15, 15, -5});
    EXPECT_DOUBLE_EQ(report_sum(r.model, "sx"), 10.0);
    // Cylinder, 8 sides, radius 10, height 15: 2 caps + 8 sides; 16 vertices; 8 * 2 + 2 * 6 triangles.
    r = run("Lot --> primitiveCylinder(8, 10, 15) X.");
    ASSERT_EQ(r.errors, 0) << r.messages;
    expect_box(world_box(r.model), {0, 0, -25}, {20, 15, -5});
    EXPECT_EQ(r.model.face_count(), 10u);
    EXPECT_EQ(r.model.vertex_count(), 16u);
    EXPECT_EQ(r.model.triangle_count(), 28u);
    // Cone: base + 8 sides; 8 + 1 vertices; 6 + 8 triangles.
    r = run("Lot --> primitiveCone(8, 10, 15) X.");
    expect_box(world_box(r.model), {0, 0, -25}, {20, 15, -5});
    EXPECT_EQ(r.model.face_count(), 9u);
    EXPECT_EQ(r.model.vertex_count(), 9u);
    EXPECT_EQ(r.model.triangle_count(), 14u);
    // Sphere, 8 sides, 4 divisions, radius 10: 32 faces, 8 * 3 + 2 vertices, 16 + 16 * 2 triangles.
    r = run("Lot --> primitiveSphere(8, 4, 10) X.");
    expect_box(world_box(r.model), {0, 0, -25}, {20, 20, -5});
    EXPECT_EQ(r.model.face_count(), 32u);
    EXPECT_EQ(r.model.vertex_count(), 26u);
    EXPECT_EQ(r.model.triangle_count(), 48u);
    // Disk, 8 vertices, radius 10: one octagon in the lot's plane.
    r = run("Lot --> primitiveDisk(8, 10) X.");
    expect_box(world_box(r.model), {0, 0, -25}, {20, 0, -5});
    EXPECT_EQ(r.model.face_count(), 1u);
    EXPECT_EQ(r.model.vertex_count(), 8u);
}

TEST_F(InsertOps, RoundPrimitivesFitTheScopeByDefault) {
    auto r = run("Lot --> primitiveSphere() X.", {rectangle_lot(20, 10)});
    ASSERT_EQ(r.errors, 0) << r.messages;
    expect_box(world_box(r.model), {0, 0, -10}, {20, 15, 0});
    EXPECT_EQ(r.model.face_count(), 16u * 16u);
    // A pentagon does not span the unit box: its own box is fitted. Across x it
    // spans sin 72 = 0.951, along z (1 + cos 36) / 2 = 0.905; the height takes
    // the mean scale (10 / 0.951 + 10 / 0.905) / 2 = 10.785.
    r = run("Lot --> primitiveCylinder(5) X.", {rectangle_lot(10, 10)});
    ASSERT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(r.model.face_count(), 7u);
    const double pi = 3.14159265358979323846;
    const double height = 0.5 * (10 / std::sin(0.4 * pi) + 10 / (0.5 * (1 + std::cos(0.2 * pi))));
    expect_box(world_box(r.model), {0, 0, -10}, {10, height, 0});
}

TEST_F(InsertOps, PrimitiveQuadLiesInThePlaneOfTheNonZeroSizes) {
    // On a lot (sy = 0): the lot's own rectangle, facing up.
    auto r = run("Lot --> primitiveQuad() X.");
    ASSERT_EQ(r.errors, 0) << r.messages;
    expect_box(world_box(r.model), {0, 0, -30}, {20, 0, 0});
    ASSERT_EQ(r.model.meshes.size(), 1u);
    EXPECT_NEAR(r.model.meshes[0].normals[0].y, 1.0f, 1e-6);
    // Reference: rotateScope(0, 0, 90) makes sx 0; the quad fits the scope's yz.
    r = run("Lot --> rotateScope(0, 0, 90) primitiveQuad() X.");
    ASSERT_EQ(r.errors, 0) << r.messages;
    expect_box(world_box(r.model), {0, 0, -30}, {20, 0, 0});
    EXPECT_NEAR(r.model.meshes[0].normals[0].y, 1.0f, 1e-6);  // facing the scope's +x: the world's up
    // primitiveQuad(10, 20) there: length 20 along the scope's y (20), width 10 centred in z (30).
    r = run("Lot --> rotateScope(0, 0, 90) primitiveQuad(10, 20) X.");
    ASSERT_EQ(r.errors, 0) << r.messages;
    expect_box(world_box(r.model), {0, 0, -20}, {20, 0, -10});
    // On a facade (sz = 0) it faces out, in the facade's plane.
    r = run("Lot --> extrude(10) comp(f) { front: primitiveQuad() X. }");
    ASSERT_EQ(r.errors, 0) << r.messages;
    expect_box(world_box(r.model), {0, 0, 0}, {20, 10, 0});
    EXPECT_NEAR(r.model.meshes[0].normals[0].z, 1.0f, 1e-6);
}

TEST_F(InsertOps, PrimitiveArgumentFormsAreChecked) {
    auto r = run("Lot --> primitiveCube(1, 2) X.");
    EXPECT_NE(r.messages.find("r.cga:1:9: error: 'primitiveCube' takes 0 or 3 arguments, not 2"), std::string::npos)
        << r.messages;
    r = run("Lot --> primitiveSphere(8) X.");
    EXPECT_NE(r.messages.find("'primitiveSphere' takes 0, 2 or 3 arguments, not 1"), std::string::npos) << r.messages;
    r = run("Lot --> primitiveCylinder(8, 2) X.");
    EXPECT_NE(r.messages.find("'primitiveCylinder' takes 0, 1 or 3 arguments, not 2"), std::string::npos) << r.messages;
    r = run("Lot --> primitiveQuad(-1, 2) X.");
    EXPECT_NE(r.messages.find("argument 1 of 'primitiveQuad' is a size and must not be negative"), std::string::npos)
        << r.messages;
    r = run("Lot --> primitiveDisk(2) X.");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_NE(r.messages.find("warning: argument 1 of 'primitiveDisk' is 2; it is taken as 3"), std::string::npos)
        << r.messages;
    EXPECT_EQ(r.model.vertex_count(), 3u);
}

TEST_F(InsertOps, BuiltinCubeIsPolygonsThatCompSplits) {
    auto r = run("Lot --> s(2, 2, 2) i(\"builtin:cube\") comp(f) { side: S. }");
    ASSERT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(r.model.leaves.size(), 4u);
}

// ---- insertAlongUV ----

TEST_F(InsertOps, InsertAlongUVLaysTheAssetOverTheQuadsTexture) {
    // The quad's uvs span [0, 1]: one copy, x along u (world x), -z along v, 2 m high.
    auto r = run("Lot --> primitiveQuad() insertAlongUV(0, \"box.obj\", 2) X.");
    ASSERT_EQ(r.errors, 0) << r.messages;
    expect_box(world_box(r.model), {0, 0, -30}, {20, 2, 0});
    EXPECT_GT(r.model.face_count(), 6u);  // cut along the quad's diagonal
    // keepPosition: the asset's y origin on the face (its box is 1 to 2 high): 2..4 m.
    r = run("Lot --> primitiveQuad() insertAlongUV(0, \"box.obj\", 2, scope.y, keepPosition) X.");
    ASSERT_EQ(r.errors, 0) << r.messages;
    expect_box(world_box(r.model), {0, 2, -30}, {20, 4, 0});
}

TEST_F(InsertOps, InsertAlongUVBendsTheAssetAroundACylinder) {
    // primitiveCylinder() on 10 x 10 is 10 high; its 16 sides wrap u once; the
    // caps (16-gons) get nothing. Along the vertex normals of the sides (as
    // in the reference's curved windows) the box stands 1 m out.
    auto r = run("Lot --> primitiveCylinder() comp(f) { side = S }\n"
                 "S --> insertAlongUV(0, \"box.obj\", 1, vertex.normal) X.",
                 {rectangle_lot(10, 10)});
    ASSERT_EQ(r.errors, 0) << r.messages;
    expect_box(world_box(r.model), {-1, 0, -11}, {11, 10, 1}, 1e-3);
    // Along the scope's y it is lifted up instead.
    r = run("Lot --> primitiveCylinder() insertAlongUV(0, \"box.obj\", 1) X.", {rectangle_lot(10, 10)});
    ASSERT_EQ(r.errors, 0) << r.messages;
    expect_box(world_box(r.model), {0, 0, -10}, {10, 11, 0}, 1e-3);
}

TEST_F(InsertOps, InsertAlongUVWithoutTextureCoordinatesWarnsAtTheCall) {
    auto r = run("Lot --> insertAlongUV(0, \"box.obj\", 2) X.");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_NE(r.messages.find("r.cga:1:9: warning: 'insertAlongUV': the shape has no texture coordinates in uv set 0"),
              std::string::npos)
        << r.messages;
    EXPECT_EQ(r.model.triangle_count(), 0u);
    r = run("Lot --> primitiveQuad() insertAlongUV(12, \"box.obj\", 2) X.");
    EXPECT_NE(r.messages.find("error: uv set 12 of 'insertAlongUV' is not an integer from 0 to 9"), std::string::npos)
        << r.messages;
}

}  // namespace

// A product of InsertLoD stays one whose level a frame picks when later
// operations move, scale or turn it (the rewrite puts InsertLoD where i()
// was, and rules go on transforming the inserted shape).
TEST_F(InsertOps, InsertLoDProductKeepsItsGroupThroughTransforms) {
    auto r = run("Lot --> ConditionalLoD() InsertLoD(\"box.obj\") t(1, 0, 0) s(2, 2, 2) r(0, 30, 0) X.");
    ASSERT_EQ(r.errors, 0) << r.messages;
    ASSERT_EQ(r.model.lod_groups.size(), 1u);
    int products = 0;
    for (const Leaf& l : r.model.leaves)
        if (l.mesh >= 0) {
            ++products;
            EXPECT_EQ(l.lod_group, 0);
        }
    EXPECT_EQ(products, 1);
}
