// The shared mesh helpers of the geometry kernel (geometry/mesh.hpp) and the
// FNV-1a helpers they build on (core/hash.hpp).
#include "core/hash.hpp"
#include "geometry/mesh.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace proclod;

namespace {

TriMesh two_triangles() {
    TriMesh m;
    // A unit square in the xy-plane (+z up) folded along x = 1 onto a
    // triangle in the xz-plane; vertex 4 is used by no triangle.
    m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {1, 0, -1}, {5, 5, 5}};
    m.indices = {0, 1, 2, 1, 3, 2};
    return m;
}

TEST(MeshHelpers, UnitOrFallsBackWithoutADirection) {
    EXPECT_EQ(geometry::unit_or({0, 3, 4}, {1, 0, 0}), glm::vec3(0, 0.6f, 0.8f));
    EXPECT_EQ(geometry::unit_or({0, 0, 0}, {1, 0, 0}), glm::vec3(1, 0, 0));
    const float inf = std::numeric_limits<float>::infinity();
    EXPECT_EQ(geometry::unit_or({inf, 0, 0}, {0, 1, 0}), glm::vec3(0, 1, 0));
    EXPECT_EQ(geometry::unit_or({std::nanf(""), 0, 0}, {0, 1, 0}), glm::vec3(0, 1, 0));
}

TEST(MeshHelpers, VertexNormalsAreAreaWeighted) {
    TriMesh m = two_triangles();
    geometry::compute_normals(m);
    ASSERT_EQ(m.normals.size(), m.positions.size());
    EXPECT_EQ(m.normals[0], glm::vec3(0, 0, 1));  // only the first triangle
    // Vertex 3: the second triangle, whose normal is +x.
    EXPECT_NEAR(m.normals[3].x, 1.0f, 1e-6f);
    // Vertices 1 and 2: both triangles, equal areas: halfway.
    EXPECT_NEAR(m.normals[1].x, std::sqrt(0.5f), 1e-6f);
    EXPECT_NEAR(m.normals[1].z, std::sqrt(0.5f), 1e-6f);
    EXPECT_EQ(m.normals[4], glm::vec3(0, 1, 0));  // no triangle: up
    std::vector<glm::vec3> out;
    geometry::vertex_normals(m.positions, m.indices, out);
    EXPECT_EQ(out, m.normals);
}

TEST(FnvHelpers, SpansAndValuesHashTheirBytes) {
    const std::vector<std::uint32_t> v{1, 2, 3};
    const std::string_view bytes(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(std::uint32_t));
    EXPECT_EQ(fnv1a64_span(v), fnv1a64(bytes));
    EXPECT_EQ(fnv1a64_span(std::array<std::uint32_t, 3>{1, 2, 3}), fnv1a64(bytes));
    EXPECT_EQ(fnv1a64_span(std::vector<float>{}, 42), 42u);
    const float f = 0.5f;
    EXPECT_EQ(fnv1a64_value(f, 7), fnv1a64(std::string_view(reinterpret_cast<const char*>(&f), sizeof f), 7));
}

TEST(MeshHelpers, ContentHashCoversEveryArray) {
    const TriMesh m = two_triangles();
    const std::uint64_t h = geometry::content_hash(m);
    EXPECT_EQ(h, geometry::content_hash(two_triangles()));
    EXPECT_EQ(h, fnv1a64_span(m.indices, fnv1a64_span(m.uvs, fnv1a64_span(m.normals, fnv1a64_span(m.positions)))));
    EXPECT_NE(geometry::content_hash(m, 1), h);  // continues from the seed
    TriMesh n = m;
    geometry::compute_normals(n);
    EXPECT_NE(geometry::content_hash(n), h);
    TriMesh u = m;
    u.uvs.assign(u.positions.size(), glm::vec2(0.0f));
    EXPECT_NE(geometry::content_hash(u), h);
    TriMesh i = m;
    std::swap(i.indices[0], i.indices[1]);
    EXPECT_NE(geometry::content_hash(i), h);
}

}  // namespace
