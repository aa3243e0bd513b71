// Per-edge insets and the clean-up kernels on hand-computed polygons.
#include "geometry/boolean2d.hpp"
#include "geometry/cleanup.hpp"
#include "geometry/polygon.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace proclod;
using namespace proclod::geometry;

namespace {

Polygon rect(double w, double h) { return rectangle(vec2(0.0), vec2(w, h)); }

double strips_area(const EdgeInset& r) {
    double a = 0.0;
    for (const auto& s : r.strips) a += area(s);
    return a;
}

}  // namespace

TEST(InsetEdges, RectangleStripsAreMitredTrapezoids) {
    EdgeInset r = inset_edges(rect(20, 30), {3, 3, 3, 3}, {1, 1, 1, 1});
    ASSERT_EQ(r.strips.size(), 4u);
    EXPECT_NEAR(area(r.strips[0]), 51.0, 1e-6);
    EXPECT_NEAR(area(r.strips[1]), 81.0, 1e-6);
    EXPECT_NEAR(area(r.remainder), 14.0 * 24.0, 1e-6);
    // Strips and remainder tile the polygon.
    EXPECT_NEAR(strips_area(r) + area(r.remainder), 600.0, 1e-6);
    EXPECT_NEAR(inset_edges_remainder_area(rect(20, 30), {3, 3, 3, 3}), 336.0, 1e-6);
}

TEST(InsetEdges, DistanceBeyondTheWidthTakesEverything) {
    // 10 x 10 by 6 on every edge: four triangles meeting at the centre.
    EdgeInset r = inset_edges(rect(10, 10), {6, 6, 6, 6}, {1, 1, 1, 1});
    EXPECT_LT(area(r.remainder), 1e-6);
    for (const auto& s : r.strips) EXPECT_NEAR(area(s), 25.0, 1e-6);
    // 1e300 acts as the polygon's extent.
    EdgeInset big = inset_edges(rect(10, 10), {1e300, 0, 0, 0}, {1, 0, 0, 0});
    EXPECT_NEAR(area(big.strips[0]), 100.0, 1e-6);
    EXPECT_LT(area(big.remainder), 1e-6);
}

TEST(InsetEdges, DeeperStripKeepsTheOverlap) {
    // 10 wide, 4 deep: front by 3 and back by 2 overlap by 1; the front (deeper) keeps it.
    EdgeInset r = inset_edges(rect(10, 4), {3, 0, 2, 0}, {1, 0, 1, 0});
    EXPECT_NEAR(area(r.strips[0]), 30.0, 1e-6);
    EXPECT_NEAR(area(r.strips[2]), 10.0, 1e-6);
    EXPECT_LT(area(r.remainder), 1e-6);
}

TEST(InsetEdges, HoleEdgesMoveIntoTheFace) {
    Polygon p = rect(10, 8);
    p.holes.push_back({vec2(3, 3), vec2(3, 5), vec2(7, 5), vec2(7, 3)});  // clockwise
    std::vector<double> d(8, 1.0);
    EdgeInset r = inset_edges(p, d, std::vector<char>(8, 1));
    EXPECT_NEAR(area(r.remainder), 48.0 - 24.0, 1e-6);
    EXPECT_NEAR(strips_area(r), 48.0, 1e-6);
}

TEST(InsetEdges, ManyCornersStayExact) {
    // A 2000-gon (a circle of radius 50): every edge by 1 leaves the 49-circle.
    Polygon p;
    const int n = 2000;
    for (int i = 0; i < n; ++i) p.outer.emplace_back(50 * std::cos(2 * M_PI * i / n), 50 * std::sin(2 * M_PI * i / n));
    std::vector<double> d(n, 1.0);
    EdgeInset r = inset_edges(p, d, std::vector<char>(n, 1));
    const double whole = area(std::vector<Polygon>{p});
    const double inner = whole * (49.0 * 49.0) / (50.0 * 50.0);
    EXPECT_NEAR(area(r.remainder), inner, 1e-3 * whole);
    EXPECT_NEAR(strips_area(r) + area(r.remainder), whole, 1e-3 * whole);
}

TEST(ConvexPieces, LShapeAndMaximumCut) {
    Face l;
    for (auto [x, y] : std::vector<std::pair<double, double>>{{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}})
        l.outer.push_back(vec3(x, 0, -y));
    auto pieces = convex_pieces(l, 1e300);
    EXPECT_GE(pieces.size(), 2u);
    EXPECT_LE(pieces.size(), 3u);
    double a = 0.0;
    for (const Face& f : pieces) {
        a += area(f);
        const vec3 n = normal(f.outer);
        for (std::size_t i = 0; i < f.outer.size(); ++i) {
            const vec3 e1 = f.outer[(i + 1) % f.outer.size()] - f.outer[i];
            const vec3 e2 = f.outer[(i + 2) % f.outer.size()] - f.outer[(i + 1) % f.outer.size()];
            EXPECT_GE(glm::dot(glm::cross(e1, e2), n), -1e-9);
        }
    }
    EXPECT_NEAR(a, 64.0, 1e-9);
    EXPECT_EQ(convex_pieces(l, 1.0).size(), 1u);
}

TEST(Cleanup, MergeVerticesAndDuplicates) {
    PolyMesh m;
    Face a;
    a.outer = {vec3(0, 0, 0), vec3(1, 0, 0), vec3(1, 0, -1), vec3(0, 0, -1)};
    Face b = a;
    b.outer[1] += vec3(1e-4, 0, 0);
    m.faces = {a, b};
    // Tolerance 0: b is not a copy; 1 mm merges its corner onto a's and removes it.
    PolyMesh exact = m;
    merge_vertices(exact, 0.0);
    remove_duplicate_faces(exact, 0.0, 0.0);
    EXPECT_EQ(exact.faces.size(), 2u);
    merge_vertices(m, 1e-3);
    remove_duplicate_faces(m, 0.0, 1e-3);
    EXPECT_EQ(m.faces.size(), 1u);
}

TEST(Cleanup, ReduceKeepsThreePerLoop) {
    PolyMesh m;
    Face f;
    for (int i = 0; i < 10; ++i) f.outer.push_back(vec3(std::cos(i * 0.6283), 0, -std::sin(i * 0.6283)));
    m.faces.push_back(f);
    reduce_vertices(m, 0.3);
    EXPECT_EQ(m.faces[0].outer.size(), 7u);
    reduce_vertices(m, 1.0);
    EXPECT_EQ(m.faces[0].outer.size(), 3u);
}
