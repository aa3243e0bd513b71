#include "geometry/uv.hpp"

#include <gtest/gtest.h>

using namespace proclod;
using namespace proclod::geometry;

namespace {

/// A 4 x 2 rectangle in the plane z = 3 with a projected set 0
/// (u = x / 2, v = y / 4 + 0.5) and no other set.
Face rectangle_with_uvs() {
    Face f;
    f.outer = {{0, 0, 3}, {4, 0, 3}, {4, 2, 3}, {0, 2, 3}};
    f.uvs.resize(1);
    for (const vec3& p : f.outer) f.uvs[0].push_back({p.x / 2, p.y / 4 + 0.5});
    return f;
}

}  // namespace

TEST(UV, FitReproducesProjectedCoordinatesAnywhereInThePlane) {
    Face f = rectangle_with_uvs();
    auto m = fit_affine_uv(f, 0);
    ASSERT_TRUE(m.has_value());
    vec2 at = (*m)({1.5, 0.5, 3});
    EXPECT_NEAR(at.x, 0.75, 1e-12);
    EXPECT_NEAR(at.y, 0.625, 1e-12);
    EXPECT_FALSE(fit_affine_uv(f, 1).has_value());
}

TEST(UV, CarryGivesAPieceTheCoordinatesOfItsPlace) {
    Face f = rectangle_with_uvs();
    Face piece;
    piece.outer = {{1, 0, 3}, {2, 0, 3}, {2, 1, 3}, {1, 1, 3}};
    piece.holes = {{{1.25, 0.25, 3}, {1.25, 0.75, 3}, {1.75, 0.75, 3}}};
    carry_uvs(f, piece);
    ASSERT_EQ(piece.uvs.size(), 1u);
    ASSERT_EQ(piece.uvs[0].size(), 7u);  // 4 outer + 3 hole vertices
    EXPECT_NEAR(piece.uvs[0][2].x, 1.0, 1e-12);
    EXPECT_NEAR(piece.uvs[0][2].y, 0.75, 1e-12);
    EXPECT_NEAR(piece.uvs[0][6].x, 0.875, 1e-12);  // the hole's last vertex
    EXPECT_NEAR(piece.uvs[0][6].y, 0.6875, 1e-12);
}

TEST(UV, CarryFromAFaceWithoutCoordinatesClearsThem) {
    Face bare;
    bare.outer = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
    Face piece = rectangle_with_uvs();
    carry_uvs(bare, piece);
    EXPECT_FALSE(has_uvs(piece));
}

TEST(UV, FarFromTheOriginTheFitStaysExact) {
    Face f = rectangle_with_uvs();
    for (vec3& p : f.outer) p += vec3(1e7, 2e6, -5e6);
    auto m = fit_affine_uv(f, 0);
    ASSERT_TRUE(m.has_value());
    vec2 at = (*m)(f.outer[2]);
    EXPECT_NEAR(at.x, f.uvs[0][2].x, 1e-6);
    EXPECT_NEAR(at.y, f.uvs[0][2].y, 1e-6);
}

TEST(UV, ADegenerateFaceGetsItsMeanCoordinate) {
    Face line;
    line.outer = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    line.uvs = {{{0, 0}, {1, 0}, {2, 3}}};
    auto m = fit_affine_uv(line, 0);
    ASSERT_TRUE(m.has_value());
    vec2 at = (*m)({5, 5, 5});
    EXPECT_NEAR(at.x, 1.0, 1e-12);
    EXPECT_NEAR(at.y, 1.0, 1e-12);
}

TEST(UV, SetAndDeleteKeepTheOtherSets) {
    Face f = rectangle_with_uvs();
    AffineUV m;
    m.u = {1, 0, 0};
    set_uvs(f, 2, m);
    ASSERT_EQ(f.uvs.size(), 3u);
    EXPECT_TRUE(has_uv_set(f, 0));
    EXPECT_FALSE(has_uv_set(f, 1));
    EXPECT_EQ(f.uvs[2][1].x, 4.0);
    delete_uvs(f, 2);
    EXPECT_EQ(f.uvs.size(), 1u);
    delete_uvs(f, 0);
    EXPECT_TRUE(f.uvs.empty());
    EXPECT_FALSE(has_uvs(f));
}
