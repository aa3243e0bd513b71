// Primitive meshes: face and vertex counts, orientation, and the texture
// coordinates of set 0 (the layout of CityEngine's primitives), by hand.
#include "geometry/polygon.hpp"
#include "geometry/primitives.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

using namespace proclod;
using namespace proclod::geometry;

namespace {

std::size_t distinct_positions(const PolyMesh& m) {
    std::set<std::tuple<long, long, long>> seen;
    for (const Face& f : m.faces)
        for (const vec3& p : f.outer)
            seen.emplace(std::lround(p.x * 1e6), std::lround(p.y * 1e6), std::lround(p.z * 1e6));
    return seen.size();
}

Box3 bounds(const PolyMesh& m) {
    Box3 b;
    for (const Face& f : m.faces)
        for (const vec3& p : f.outer) b.extend(p);
    return b;
}

/// Every face has one uv per vertex in set 0 and nothing in the others.
void expect_uvs_in_set_0(const PolyMesh& m) {
    for (const Face& f : m.faces) {
        ASSERT_EQ(f.uvs.size(), 1u);
        EXPECT_EQ(f.uvs[0].size(), f.outer.size());
    }
}

/// Every face's normal points away from the centre of the unit box.
void expect_outward(const PolyMesh& m) {
    for (const Face& f : m.faces) {
        vec3 c(0.0);
        for (const vec3& p : f.outer) c += p;
        c /= double(f.outer.size());
        EXPECT_GT(glm::dot(normal(f.outer), c - vec3(0.5)), 0.0);
    }
}

void expect_near(const vec2& a, const vec2& b) {
    EXPECT_NEAR(a.x, b.x, 1e-12);
    EXPECT_NEAR(a.y, b.y, 1e-12);
}

TEST(Primitives, BoxHasSixFacesEightVerticesAndEachFaceTheWholeTexture) {
    const PolyMesh m = box_mesh();
    ASSERT_EQ(m.faces.size(), 6u);
    EXPECT_EQ(distinct_positions(m), 8u);
    expect_uvs_in_set_0(m);
    expect_outward(m);
    // Front (+z): lower left (0,0,1) is uv (0,0), upper right (1,1,1) is (1,1).
    EXPECT_EQ(m.faces[0].outer[0], vec3(0, 0, 1));
    EXPECT_EQ(m.faces[0].outer[2], vec3(1, 1, 1));
    expect_near(m.faces[0].uvs[0][0], vec2(0, 0));
    expect_near(m.faces[0].uvs[0][2], vec2(1, 1));
    // Top (+y): u along x, v towards the back (-z): (0,1,1) is (0,0), (1,1,0) is (1,1).
    EXPECT_EQ(m.faces[4].outer[0], vec3(0, 1, 1));
    EXPECT_EQ(m.faces[4].outer[2], vec3(1, 1, 0));
    expect_near(m.faces[4].uvs[0][2], vec2(1, 1));
    // Right (+x): seen from outside u runs towards -z: (1,0,1) is (0,0), (1,0,0) is (1,0).
    EXPECT_EQ(m.faces[2].outer[0], vec3(1, 0, 1));
    EXPECT_EQ(m.faces[2].outer[1], vec3(1, 0, 0));
}

TEST(Primitives, CylinderHasCapsAndSidesWrappingUOnce) {
    const PolyMesh m = cylinder_mesh(8);
    ASSERT_EQ(m.faces.size(), 10u);  // 2 caps + 8 sides
    EXPECT_EQ(m.faces[0].outer.size(), 8u);
    EXPECT_EQ(m.faces[2].outer.size(), 4u);
    EXPECT_EQ(distinct_positions(m), 16u);
    expect_uvs_in_set_0(m);
    expect_outward(m);
    EXPECT_GT(normal(m.faces[1].outer).y, 0.99);   // top
    EXPECT_LT(normal(m.faces[0].outer).y, -0.99);  // bottom
    // The first side starts at the front (+z) and u grows towards +x.
    EXPECT_NEAR(m.faces[2].outer[0].z, 1.0, 1e-12);
    EXPECT_NEAR(m.faces[2].outer[0].x, 0.5, 1e-12);
    expect_near(m.faces[2].uvs[0][0], vec2(0, 0));
    expect_near(m.faces[2].uvs[0][2], vec2(0.125, 1));
    expect_near(m.faces[9].uvs[0][1], vec2(1, 0));  // the last side closes at u = 1
    // Caps are mapped flat: the top's front point (0.5, 1, 1) is uv (0.5, 0).
    expect_near(m.faces[1].uvs[0][0], vec2(0.5, 0));
    const Box3 b = bounds(m);
    EXPECT_NEAR(b.min.x, 0, 1e-12);
    EXPECT_NEAR(b.max.z, 1, 1e-12);
}

TEST(Primitives, ConeHasABaseAndTrianglesToTheApex) {
    const PolyMesh m = cone_mesh(8);
    ASSERT_EQ(m.faces.size(), 9u);
    EXPECT_EQ(distinct_positions(m), 9u);
    expect_uvs_in_set_0(m);
    expect_outward(m);
    EXPECT_EQ(m.faces[1].outer[2], vec3(0.5, 1, 0.5));
    expect_near(m.faces[1].uvs[0][2], vec2(0.0625, 1));
}

TEST(Primitives, SphereIsAUVSphere) {
    // 8 sides, 4 rings: 8 triangles at each pole, 16 quads between.
    const PolyMesh m = sphere_mesh(8, 4);
    ASSERT_EQ(m.faces.size(), 32u);
    std::size_t triangles = 0;
    for (const Face& f : m.faces) triangles += f.outer.size() == 3;
    EXPECT_EQ(triangles, 16u);
    EXPECT_EQ(distinct_positions(m), 8u * 3 + 2);
    expect_uvs_in_set_0(m);
    expect_outward(m);
    for (const Face& f : m.faces)
        for (const vec3& p : f.outer) EXPECT_NEAR(glm::length(p - vec3(0.5)), 0.5, 1e-12);
    // The bottom pole has v = 0 and its sector's middle u; the equator v = 0.5.
    expect_near(m.faces[0].uvs[0][0], vec2(0.0625, 0));
    expect_near(m.faces[8].uvs[0][0], vec2(0, 0.25));
    expect_near(m.faces[16].uvs[0][0], vec2(0, 0.5));
    expect_near(m.faces[31].uvs[0][2], vec2(0.9375, 1));
    const Box3 b = bounds(m);
    EXPECT_NEAR(b.min.y, 0, 1e-12);
    EXPECT_NEAR(b.max.x, 1, 1e-12);
}

TEST(Primitives, DiskAndQuadLieInYZeroFacingUp) {
    const PolyMesh disk = disk_mesh(16);
    ASSERT_EQ(disk.faces.size(), 1u);
    EXPECT_EQ(disk.faces[0].outer.size(), 16u);
    EXPECT_GT(normal(disk.faces[0].outer).y, 0.99);
    expect_near(disk.faces[0].uvs[0][0], vec2(0.5, 0));  // (0.5, 0, 1)
    expect_near(disk.faces[0].uvs[0][4], vec2(1, 0.5));  // (1, 0, 0.5)
    const PolyMesh quad = quad_mesh();
    ASSERT_EQ(quad.faces.size(), 1u);
    EXPECT_GT(normal(quad.faces[0].outer).y, 0.99);
    expect_near(quad.faces[0].uvs[0][0], vec2(0, 0));
    expect_near(quad.faces[0].uvs[0][2], vec2(1, 1));
    EXPECT_EQ(quad.faces[0].outer[2], vec3(1, 0, 0));
}

}  // namespace
