// Tests for the polygon kernel (src/geometry/polygon.cpp): normals, areas,
// loop cleaning, ear-clipping triangulation, slab clipping with caps,
// extrusion and offsetting. Expected values are worked out by hand from the
// fixtures' dimensions; volumes use the divergence theorem,
// V = 1/3 * sum over faces of (point on face) . (vector area of face).
#include "geometry/polygon.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <tuple>

namespace {

using proclod::Face;
using proclod::PolyMesh;
using proclod::vec2;
using proclod::vec3;
namespace geometry = proclod::geometry;

constexpr double kTol = 1e-9;
const double kPi = std::acos(-1.0);

// --- fixtures and independent measurements --------------------------------

/// Lifts 2D points into the plane y = h as (x, h, z), so that a loop that is
/// counter-clockwise in the (z, x) plane faces +y. Fixtures below are given
/// as (x, z) pairs listed so that they face +y; tests assert that.
std::vector<vec3> on_ground(const std::vector<vec2>& xz, double h = 0.0) {
    std::vector<vec3> loop;
    for (const vec2& p : xz) loop.emplace_back(p.x, h, p.y);
    return loop;
}

std::vector<vec3> in_xy(const std::vector<vec2>& xy, double z = 0.0) {
    std::vector<vec3> loop;
    for (const vec2& p : xy) loop.emplace_back(p.x, p.y, z);
    return loop;
}

/// Vector area of a loop by the shoelace formula in 3D (about the origin).
vec3 vector_area(const std::vector<vec3>& loop) {
    vec3 s(0.0);
    for (std::size_t i = 0; i < loop.size(); ++i) s += glm::cross(loop[i], loop[(i + 1) % loop.size()]);
    return 0.5 * s;
}

vec3 face_vector_area(const Face& f) {
    vec3 a = vector_area(f.outer);
    for (const auto& h : f.holes) a += vector_area(h);
    return a;
}

double volume(const PolyMesh& m) {
    double v = 0.0;
    for (const Face& f : m.faces) v += glm::dot(f.outer[0], face_vector_area(f)) / 3.0;
    return v;
}

/// A closed surface has zero total vector area (holds with T-junctions too).
double vector_area_residual(const PolyMesh& m) {
    vec3 s(0.0);
    for (const Face& f : m.faces) s += face_vector_area(f);
    return glm::length(s);
}

/// Every directed edge has its reverse twin: watertight with shared vertices.
bool edges_matched(const PolyMesh& m) {
    using Key = std::tuple<double, double, double, double, double, double>;
    std::map<Key, int> count;
    auto add = [&](const std::vector<vec3>& loop) {
        for (std::size_t i = 0; i < loop.size(); ++i) {
            const vec3 a = loop[i], b = loop[(i + 1) % loop.size()];
            count[{a.x, a.y, a.z, b.x, b.y, b.z}] += 1;
            count[{b.x, b.y, b.z, a.x, a.y, a.z}] -= 1;
        }
    };
    for (const Face& f : m.faces) {
        add(f.outer);
        for (const auto& h : f.holes) add(h);
    }
    for (const auto& [k, c] : count)
        if (c != 0) return false;
    return true;
}

double total_area(const PolyMesh& m) {
    double a = 0.0;
    for (const Face& f : m.faces) a += geometry::area(f);
    return a;
}

struct Tris {
    std::vector<vec3> verts;
    std::vector<std::uint32_t> idx;
    std::size_t count() const { return idx.size() / 3; }
};

Tris tri(const Face& f) {
    Tris t;
    geometry::triangulate(f, t.verts, t.idx);
    return t;
}

/// Sum of triangle areas; counts triangles facing against `n` or degenerate.
double tri_area(const Tris& t, const vec3& n, int* bad = nullptr) {
    double a = 0.0;
    int wrong = 0;
    for (std::size_t i = 0; i < t.idx.size(); i += 3) {
        const vec3 c = glm::cross(t.verts[t.idx[i + 1]] - t.verts[t.idx[i]], t.verts[t.idx[i + 2]] - t.verts[t.idx[i]]);
        a += 0.5 * glm::length(c);
        if (!(glm::dot(c, n) > 1e-12)) ++wrong;
    }
    if (bad) *bad = wrong;
    return a;
}

double mesh_volume_by_triangles(const PolyMesh& m) {
    Tris t;
    for (const Face& f : m.faces) geometry::triangulate(f, t.verts, t.idx);
    double v = 0.0;
    for (std::size_t i = 0; i < t.idx.size(); i += 3)
        v += glm::dot(t.verts[t.idx[i]], glm::cross(t.verts[t.idx[i + 1]], t.verts[t.idx[i + 2]])) / 6.0;
    return v;
}

std::vector<vec2> rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

std::vector<vec2> reversed(std::vector<vec2> l) {
    std::reverse(l.begin(), l.end());
    return l;
}

// (x, z) footprints facing +y: counter-clockwise in (z, x), i.e. clockwise in (x, z).
const std::vector<vec2> kSquareXZ = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};
// L: [0,2]x[0,2] minus [1,2]x[1,2]; area 3.
const std::vector<vec2> kLShapeXZ = {{0, 0}, {0, 2}, {1, 2}, {1, 1}, {2, 1}, {2, 0}};
// U with arms along +x: [0,2]x[0,3] minus the notch [1,2]x[1,2]; area 5.
const std::vector<vec2> kUShapeXZ = {{0, 0}, {0, 3}, {2, 3}, {2, 2}, {1, 2}, {1, 1}, {2, 1}, {2, 0}};

PolyMesh prism(const std::vector<vec2>& xz, double height, const std::vector<std::vector<vec2>>& holes_xz = {}) {
    Face f{on_ground(xz), {}};
    for (const auto& h : holes_xz) f.holes.push_back(on_ground(h));
    return geometry::extrude(PolyMesh{{f}}, vec3(0, 1, 0), height);
}

std::vector<const Face*> faces_facing(const PolyMesh& m, const vec3& dir) {
    std::vector<const Face*> r;
    for (const Face& f : m.faces)
        if (glm::dot(geometry::normal(f.outer), dir) > 1 - 1e-9) r.push_back(&f);
    return r;
}

// --- normal, area, signed_area ---------------------------------------------

TEST(PolygonNormal, SquareOrientations) {
    const auto sq = in_xy(rect(0, 0, 2, 2));
    const vec3 n = geometry::normal(sq);
    EXPECT_NEAR(n.z, 1.0, kTol);
    std::vector<vec3> cw(sq.rbegin(), sq.rend());
    EXPECT_NEAR(geometry::normal(cw).z, -1.0, kTol);
    EXPECT_NEAR(geometry::normal(on_ground(kSquareXZ)).y, 1.0, kTol);
}

TEST(PolygonNormal, DegenerateIsZero) {
    EXPECT_EQ(geometry::normal({}), vec3(0.0));
    EXPECT_EQ(geometry::normal({vec3(0), vec3(1, 0, 0)}), vec3(0.0));
    EXPECT_EQ(geometry::normal({vec3(0), vec3(1, 0, 0), vec3(2, 0, 0), vec3(3, 0, 0)}), vec3(0.0));
    EXPECT_EQ(geometry::normal({vec3(1), vec3(1), vec3(1)}), vec3(0.0));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(geometry::normal({vec3(0), vec3(1, 0, 0), vec3(nan, 1, 0)}), vec3(0.0));
}

TEST(PolygonNormal, FarFromOriginKeepsPrecision) {
    // A 1 m square at 1e6 m from the origin.
    std::vector<vec3> sq;
    for (const vec2& p : rect(0, 0, 1, 1)) sq.emplace_back(1e6 + p.x, 1e6 + p.y, 1e6);
    const vec3 n = geometry::normal(sq);
    EXPECT_NEAR(n.z, 1.0, 1e-9);
    EXPECT_NEAR(geometry::area({sq, {}}), 1.0, 1e-6);
}

TEST(PolygonArea, FaceWithHoles) {
    Face f{in_xy(rect(0, 0, 4, 4)), {in_xy(reversed(rect(1, 1, 3, 3)))}};
    EXPECT_NEAR(geometry::area(f), 12.0, kTol);
    // A hole given the wrong way round still subtracts.
    f.holes[0] = in_xy(rect(1, 1, 3, 3));
    EXPECT_NEAR(geometry::area(f), 12.0, kTol);
    // Tilted: the L in the plane x + y + z = 0 keeps its area 3.
    const vec3 u = glm::normalize(vec3(1, -1, 0)), v = glm::normalize(glm::cross(vec3(1, 1, 1), u));
    std::vector<vec3> l;
    for (const vec2& p : reversed(kLShapeXZ)) l.push_back(p.x * u + p.y * v);
    EXPECT_NEAR(geometry::area({l, {}}), 3.0, kTol);
    EXPECT_EQ(geometry::area({}), 0.0);
}

TEST(PolygonArea, SignedArea2D) {
    EXPECT_NEAR(geometry::signed_area(rect(0, 0, 3, 2)), 6.0, kTol);
    EXPECT_NEAR(geometry::signed_area(reversed(rect(0, 0, 3, 2))), -6.0, kTol);
    EXPECT_EQ(geometry::signed_area({{0, 0}, {1, 1}}), 0.0);
}

// --- clean_loop --------------------------------------------------------------

TEST(PolygonClean, RemovesDuplicatesAndCollinear) {
    std::vector<vec3> l = in_xy({{0, 0}, {1, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}, {0, 0}});
    ASSERT_TRUE(geometry::clean_loop(l));
    ASSERT_EQ(l.size(), 4u);
    EXPECT_NEAR(geometry::area({l, {}}), 4.0, kTol);
    for (const vec3& p : l) EXPECT_TRUE((p.x == 0 || p.x == 2) && (p.y == 0 || p.y == 2));
}

TEST(PolygonClean, SeamVertexAndSpike) {
    // Vertex 0 is a straight vertex in the middle of the bottom edge, and
    // (3,1) is a spike out of the right edge.
    std::vector<vec3> l = in_xy({{1, 0}, {2, 0}, {2, 1}, {3, 1}, {2, 1}, {2, 2}, {0, 2}, {0, 0}});
    ASSERT_TRUE(geometry::clean_loop(l));
    EXPECT_EQ(l.size(), 4u);
    EXPECT_NEAR(geometry::area({l, {}}), 4.0, kTol);
}

TEST(PolygonClean, DegenerateLoops) {
    std::vector<vec3> empty;
    EXPECT_FALSE(geometry::clean_loop(empty));
    std::vector<vec3> line = in_xy({{0, 0}, {1, 0}, {2, 0}, {3, 0}});
    EXPECT_FALSE(geometry::clean_loop(line));
    std::vector<vec3> same(5, vec3(1, 2, 3));
    EXPECT_FALSE(geometry::clean_loop(same));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<vec3> bad = in_xy({{0, 0}, {1, 0}, {nan, 1}, {0, 1}});
    EXPECT_FALSE(geometry::clean_loop(bad));
    std::vector<vec3> tri = in_xy({{0, 0}, {1, 0}, {0, 1}});
    EXPECT_TRUE(geometry::clean_loop(tri));
    EXPECT_EQ(tri.size(), 3u);
}

// --- triangulate --------------------------------------------------------------

TEST(PolygonTriangulate, TriangleAndQuad) {
    const Tris t = tri({in_xy({{0, 0}, {1, 0}, {0, 1}}), {}});
    ASSERT_EQ(t.count(), 1u);
    EXPECT_EQ(t.verts.size(), 3u);
    int bad = 0;
    EXPECT_NEAR(tri_area(t, vec3(0, 0, 1), &bad), 0.5, kTol);
    EXPECT_EQ(bad, 0);

    const Tris q = tri({in_xy(rect(0, 0, 2, 3)), {}});
    ASSERT_EQ(q.count(), 2u);
    EXPECT_NEAR(tri_area(q, vec3(0, 0, 1), &bad), 6.0, kTol);
    EXPECT_EQ(bad, 0);
}

TEST(PolygonTriangulate, ConcaveQuadUsesTheInsideDiagonal) {
    // Dart: vertex 2 is reflex, so only the diagonal 0-2 through it lies
    // inside; 1-3 would cross outside.
    const Tris t = tri({in_xy({{0, 0}, {2, -1}, {1, 0}, {2, 1}}), {}});
    ASSERT_EQ(t.count(), 2u);
    int bad = 0;
    EXPECT_NEAR(tri_area(t, vec3(0, 0, 1), &bad), 1.0, kTol);  // two triangles of area 1/2
    EXPECT_EQ(bad, 0);
}

TEST(PolygonTriangulate, QuadWithStraightVertex) {
    // Vertex 1 lies on the segment 0-2: diagonal 0-2 would give a zero-area triangle.
    const Tris t = tri({in_xy({{0, 0}, {1, 0}, {2, 0}, {0, 2}}), {}});
    ASSERT_EQ(t.count(), 2u);
    int bad = 0;
    EXPECT_NEAR(tri_area(t, vec3(0, 0, 1), &bad), 2.0, kTol);
    EXPECT_EQ(bad, 0);
}

TEST(PolygonTriangulate, RegularHexagon) {
    std::vector<vec2> hex;
    for (int i = 0; i < 6; ++i) hex.emplace_back(std::cos(i * kPi / 3), std::sin(i * kPi / 3));
    const Tris t = tri({in_xy(hex), {}});
    EXPECT_EQ(t.count(), 4u);
    int bad = 0;
    EXPECT_NEAR(tri_area(t, vec3(0, 0, 1), &bad), 3 * std::sqrt(3.0) / 2, kTol);
    EXPECT_EQ(bad, 0);
}

TEST(PolygonTriangulate, ConcaveShapes) {
    struct Case {
        std::vector<vec2> xy;
        double area;
    };
    const std::vector<Case> cases = {
        {reversed(kLShapeXZ), 3.0},
        {reversed(kUShapeXZ), 5.0},
        // Comb: base [0,5]x[0,1] with teeth [0,1],[2,3],[4,5] up to y = 3.
        {{{0, 0}, {5, 0}, {5, 3}, {4, 3}, {4, 1}, {3, 1}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}}, 11.0},
    };
    for (const Case& c : cases) {
        ASSERT_GT(geometry::signed_area(c.xy), 0);  // fixture is counter-clockwise
        const Tris t = tri({in_xy(c.xy), {}});
        EXPECT_EQ(t.count(), c.xy.size() - 2);
        int bad = 0;
        EXPECT_NEAR(tri_area(t, vec3(0, 0, 1), &bad), c.area, kTol);
        EXPECT_EQ(bad, 0);
    }
}

TEST(PolygonTriangulate, OrientationFollowsNormal) {
    // The L facing -z (clockwise in xy): triangles must face -z too.
    const Tris t = tri({in_xy(kLShapeXZ), {}});
    int bad = 0;
    EXPECT_NEAR(tri_area(t, vec3(0, 0, -1), &bad), 3.0, kTol);
    EXPECT_EQ(bad, 0);
    // Faces on each axis plane and a tilted one.
    const vec3 u = glm::normalize(vec3(1, -1, 0)), n = glm::normalize(vec3(1, 1, 1)), v = glm::cross(n, u);
    std::vector<vec3> tilted;
    for (const vec2& p : reversed(kUShapeXZ)) tilted.push_back(vec3(5, -2, 7) + p.x * u + p.y * v);
    const Tris tt = tri({tilted, {}});
    EXPECT_EQ(tt.count(), 6u);
    EXPECT_NEAR(tri_area(tt, n, &bad), 5.0, kTol);
    EXPECT_EQ(bad, 0);
    const Tris g = tri({on_ground(kLShapeXZ), {}});
    EXPECT_NEAR(tri_area(g, vec3(0, 1, 0), &bad), 3.0, kTol);
    EXPECT_EQ(bad, 0);
}

TEST(PolygonTriangulate, Holes) {
    // One hole: V + 2h - 2 = 8 + 2 - 2 = 8 triangles.
    Face one{in_xy(rect(0, 0, 4, 4)), {in_xy(reversed(rect(1, 1, 3, 3)))}};
    Tris t = tri(one);
    EXPECT_EQ(t.count(), 8u);
    EXPECT_EQ(t.verts.size(), 8u);
    int bad = 0;
    EXPECT_NEAR(tri_area(t, vec3(0, 0, 1), &bad), 12.0, kTol);
    EXPECT_EQ(bad, 0);

    // Two holes side by side: 12 + 4 - 2 = 14 triangles, area 40 - 8.
    Face two{in_xy(rect(0, 0, 10, 4)), {in_xy(reversed(rect(1, 1, 3, 3))), in_xy(reversed(rect(6, 1, 8, 3)))}};
    t = tri(two);
    EXPECT_EQ(t.count(), 14u);
    EXPECT_NEAR(tri_area(t, vec3(0, 0, 1), &bad), 32.0, kTol);
    EXPECT_EQ(bad, 0);

    // Holes given counter-clockwise are treated as holes all the same.
    Face ccw{in_xy(rect(0, 0, 10, 4)), {in_xy(rect(1, 1, 3, 3)), in_xy(rect(6, 1, 8, 3))}};
    t = tri(ccw);
    EXPECT_EQ(t.count(), 14u);
    EXPECT_NEAR(tri_area(t, vec3(0, 0, 1), &bad), 32.0, kTol);
    EXPECT_EQ(bad, 0);
}

TEST(PolygonTriangulate, HolesTouchingAtCorners) {
    // Unit-cell holes in a 7 x 7 square that meet corner to corner, so the
    // boundary passes through the same point twice. Each set must cover
    // 49 minus one per hole, with no triangle inside a hole.
    auto cell = [](double x, double y) { return in_xy(reversed(rect(x, y, x + 1, y + 1))); };
    const std::vector<std::vector<std::pair<int, int>>> sets = {
        {{2, 2}, {3, 1}, {3, 3}}, {{1, 1}, {2, 2}, {2, 4}}, {{1, 1}, {2, 2}, {3, 3}, {4, 4}, {5, 5}},
        {{1, 1}, {1, 3}, {2, 2}, {3, 1}, {3, 3}}};
    for (const auto& set : sets) {
        Face f{in_xy(rect(0, 0, 7, 7)), {}};
        for (const auto& [x, y] : set) f.holes.push_back(cell(x, y));
        const Tris t = tri(f);
        int bad = 0;
        EXPECT_NEAR(tri_area(t, vec3(0, 0, 1), &bad), 49.0 - double(set.size()), kTol) << set.size() << " holes";
        EXPECT_EQ(bad, 0);
        // No triangle centroid falls inside a hole.
        for (std::size_t i = 0; i < t.idx.size(); i += 3) {
            const vec3 c = (t.verts[t.idx[i]] + t.verts[t.idx[i + 1]] + t.verts[t.idx[i + 2]]) / 3.0;
            for (const auto& [x, y] : set) EXPECT_FALSE(c.x > x && c.x < x + 1 && c.y > y && c.y < y + 1);
        }
    }
}

TEST(PolygonTriangulate, HolesOutsideTheOuterLoopAreIgnored) {
    // "Holes" left of, right of and above the square: nothing to cut out.
    Face f{in_xy(rect(0, 0, 4, 4)),
           {in_xy(reversed(rect(-3, 1, -1, 3))), in_xy(reversed(rect(5, 1, 7, 3))), in_xy(reversed(rect(1, 5, 3, 7)))}};
    const Tris t = tri(f);
    int bad = 0;
    EXPECT_NEAR(tri_area(t, vec3(0, 0, 1), &bad), 16.0, kTol);
    EXPECT_EQ(bad, 0);
    EXPECT_EQ(t.count(), 2u);
}

TEST(PolygonTriangulate, HolesInConcaveOuter) {
    // U-shaped outer with a hole in each arm and one in the base, holes in
    // line so that bridges from one pass next to another.
    Face f{in_xy(reversed(kUShapeXZ)),
           {in_xy(reversed(rect(0.2, 0.2, 0.8, 0.8))), in_xy(reversed(rect(1.2, 0.2, 1.8, 0.8))),
            in_xy(reversed(rect(1.2, 2.2, 1.8, 2.8))), in_xy(reversed(rect(0.2, 1.2, 0.8, 1.8)))}};
    const Tris t = tri(f);
    EXPECT_EQ(t.count(), 8u + 16u + 8u - 2u);
    int bad = 0;
    EXPECT_NEAR(tri_area(t, vec3(0, 0, 1), &bad), 5.0 - 4 * 0.36, kTol);
    EXPECT_EQ(bad, 0);
}

TEST(PolygonTriangulate, CollinearVerticesAreKept) {
    // Square with edge midpoints: n - 2 = 6 triangles, none degenerate.
    const Tris t = tri({in_xy({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}}), {}});
    EXPECT_EQ(t.count(), 6u);
    int bad = 0;
    EXPECT_NEAR(tri_area(t, vec3(0, 0, 1), &bad), 4.0, kTol);
    EXPECT_EQ(bad, 0);
    // A triangle with three extra points on one edge: 6 - 2 = 4 triangles.
    const Tris u = tri({in_xy({{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}, {0, 4}}), {}});
    EXPECT_EQ(u.count(), 4u);
    EXPECT_NEAR(tri_area(u, vec3(0, 0, 1), &bad), 8.0, kTol);
    EXPECT_EQ(bad, 0);
}

TEST(PolygonTriangulate, DuplicateVertices) {
    const Tris t = tri({in_xy({{0, 0}, {0, 0}, {2, 0}, {2, 0}, {2, 2}, {0, 2}, {0, 2}, {0, 0}}), {}});
    int bad = 0;
    EXPECT_NEAR(tri_area(t, vec3(0, 0, 1), &bad), 4.0, kTol);
    EXPECT_EQ(bad, 0);
    EXPECT_EQ(t.count(), 2u);
}

TEST(PolygonTriangulate, AppendsToBuffers) {
    Tris t;
    geometry::triangulate({in_xy(rect(0, 0, 1, 1)), {}}, t.verts, t.idx);
    geometry::triangulate({in_xy({{5, 0}, {6, 0}, {5, 1}}), {}}, t.verts, t.idx);
    ASSERT_EQ(t.verts.size(), 7u);
    ASSERT_EQ(t.count(), 3u);
    for (std::size_t i = 6; i < 9; ++i) EXPECT_GE(t.idx[i], 4u);
    EXPECT_EQ(t.verts[t.idx[6]].x + t.verts[t.idx[7]].x + t.verts[t.idx[8]].x, 16.0);
}

TEST(PolygonTriangulate, StarShapedPolygonsMatchShoelaceArea) {
    // Random star-shaped polygons around the origin are simple; their
    // triangulation has n - 2 triangles covering the shoelace area.
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> radius(0.3, 1.0);
    for (int k = 0; k < 200; ++k) {
        const int n = 5 + k % 40;
        std::vector<vec2> p;
        for (int i = 0; i < n; ++i) {
            const double a = 2 * kPi * i / n;
            const double r = radius(rng);
            p.emplace_back(r * std::cos(a), r * std::sin(a));
        }
        const Tris t = tri({in_xy(p), {}});
        EXPECT_EQ(t.count(), std::size_t(n - 2)) << "polygon " << k;
        int bad = 0;
        EXPECT_NEAR(tri_area(t, vec3(0, 0, 1), &bad), geometry::signed_area(p), 1e-9) << "polygon " << k;
        EXPECT_EQ(bad, 0) << "polygon " << k;
    }
}

TEST(PolygonTriangulate, DegenerateInputGivesNothing) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const std::vector<Face> faces = {
        {},
        {in_xy({{0, 0}, {1, 0}}), {}},
        {in_xy({{0, 0}, {1, 0}, {2, 0}, {3, 0}, {1.5, 0}}), {}},
        {std::vector<vec3>(6, vec3(1, 1, 1)), {}},
        {in_xy({{0, 0}, {1, 0}, {nan, 1}, {0, 1}}), {}},
        {in_xy({{0, 0}, {inf, 0}, {1, 1}}), {}},
        {in_xy({{nan, nan}, {nan, nan}, {nan, nan}}), {}},
        {{}, {in_xy(rect(0, 0, 1, 1))}},
    };
    for (const Face& f : faces) {
        Tris t;
        geometry::triangulate(f, t.verts, t.idx);
        EXPECT_EQ(t.count(), 0u);
        EXPECT_TRUE(t.verts.empty());
    }
    // A NaN hole is ignored, the outer still triangulates.
    const Tris t = tri({in_xy(rect(0, 0, 1, 1)), {in_xy({{nan, 0}, {0.5, 0.5}, {0.2, 0.6}})}});
    EXPECT_NEAR(tri_area(t, vec3(0, 0, 1)), 1.0, kTol);
}

TEST(PolygonTriangulate, GarbageTerminatesWithValidIndices) {
    // Random self-intersecting loops, bow-ties, holes outside the outer
    // loop: nothing is asserted about the triangles but that they exist in
    // bounds, and that every call returns.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> c(-1.0, 1.0);
    for (int k = 0; k < 300; ++k) {
        Face f;
        const int n = 3 + k % 30;
        for (int i = 0; i < n; ++i) f.outer.emplace_back(c(rng), c(rng), k % 3 == 0 ? c(rng) * 1e-3 : 0.0);
        if (k % 2) {
            f.holes.emplace_back();
            for (int i = 0; i < 5; ++i) f.holes.back().emplace_back(c(rng) * 2, c(rng) * 2, 0.0);
        }
        Tris t;
        geometry::triangulate(f, t.verts, t.idx);
        for (std::uint32_t i : t.idx) ASSERT_LT(i, t.verts.size());
    }
    const Tris bow = tri({in_xy({{0, 0}, {1, 1}, {1, 0}, {0, 1}}), {}});
    for (std::uint32_t i : bow.idx) EXPECT_LT(i, bow.verts.size());
}

// --- extrude ------------------------------------------------------------------

TEST(PolygonExtrude, FaceOrderAndFirstEdges) {
    const auto base = on_ground(kSquareXZ);
    ASSERT_NEAR(geometry::normal(base).y, 1.0, kTol);
    const PolyMesh m = geometry::extrude(PolyMesh{{{base, {}}}}, vec3(0, 1, 0), 2.0);
    ASSERT_EQ(m.faces.size(), 6u);
    // Bottom: the original reversed, facing down.
    EXPECT_NEAR(geometry::normal(m.faces[0].outer).y, -1.0, kTol);
    EXPECT_EQ(m.faces[0].outer[0], base[0]);
    EXPECT_NEAR(geometry::area(m.faces[0]), 1.0, kTol);
    // Sides: [v_i, v_i+1, v_i+1 + d, v_i + d], facing away from the centre.
    const vec3 d(0, 2, 0), centre(0.5, 1, 0.5);
    for (std::size_t i = 0; i < 4; ++i) {
        const auto& q = m.faces[1 + i].outer;
        ASSERT_EQ(q.size(), 4u);
        const vec3 a = base[i], b = base[(i + 1) % 4];
        EXPECT_EQ(q[0], a);
        EXPECT_EQ(q[1], b);
        EXPECT_EQ(q[2], b + d);
        EXPECT_EQ(q[3], a + d);
        const vec3 mid = 0.25 * (q[0] + q[1] + q[2] + q[3]);
        EXPECT_GT(glm::dot(geometry::normal(q), mid - centre), 0.4);
    }
    // Top: moved by d, same orientation.
    ASSERT_EQ(m.faces[5].outer.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(m.faces[5].outer[i], base[i] + d);
    EXPECT_NEAR(volume(m), 2.0, kTol);
    EXPECT_TRUE(edges_matched(m));
}

TEST(PolygonExtrude, HolesGetInwardWalls) {
    // rect() is counter-clockwise in (x, z), which faces -y: this prism is
    // inside out (negative volume), and `s` accounts for that below.
    const PolyMesh m = prism(rect(0, 0, 4, 4), 3.0, {reversed(rect(1, 1, 3, 3))});
    ASSERT_EQ(m.faces.size(), 10u);
    const double v = volume(m);
    EXPECT_NEAR(std::abs(v), 12.0 * 3.0, kTol);
    EXPECT_TRUE(edges_matched(m));
    // Side walls 5..8 belong to the hole; each faces the hole's axis (2, *, 2).
    const double s = v > 0 ? 1.0 : -1.0;
    for (std::size_t i = 5; i < 9; ++i) {
        const auto& q = m.faces[i].outer;
        const vec3 mid = 0.25 * (q[0] + q[1] + q[2] + q[3]);
        EXPECT_GT(s * glm::dot(geometry::normal(q), vec3(2, mid.y, 2) - mid), 0.4);
    }
}

TEST(PolygonFlip, TurnsOuterLoopsAndHolesOver) {
    const PolyMesh m = prism({{0, 0}, {0, 4}, {4, 4}, {4, 0}}, 3.0, {{{1, 1}, {3, 1}, {3, 3}, {1, 3}}});
    const double v = volume(m);
    ASSERT_NEAR(v, 12.0 * 3.0, kTol);
    PolyMesh f = m;
    geometry::flip(f);
    EXPECT_NEAR(volume(f), -v, kTol);  // inside out, the courtyard still a hole
    EXPECT_TRUE(edges_matched(f));
    for (std::size_t i = 0; i < f.faces.size(); ++i) {
        const vec3 n = geometry::normal(f.faces[i].outer);
        EXPECT_NEAR(glm::dot(n, geometry::normal(m.faces[i].outer)), -1.0, kTol) << i;
        for (const auto& h : f.faces[i].holes) EXPECT_NEAR(glm::dot(geometry::normal(h), n), -1.0, kTol) << i;
        EXPECT_NEAR(geometry::area(f.faces[i]), geometry::area(m.faces[i]), kTol) << i;
    }
    geometry::flip(f);
    for (std::size_t i = 0; i < f.faces.size(); ++i) {
        EXPECT_EQ(f.faces[i].outer, m.faces[i].outer) << i;
        EXPECT_EQ(f.faces[i].holes, m.faces[i].holes) << i;
    }
}

TEST(PolygonExtrude, ClosedWithOutwardNormals) {
    const PolyMesh l = prism(kLShapeXZ, 3.0);
    ASSERT_EQ(l.faces.size(), 8u);
    EXPECT_NEAR(volume(l), 9.0, kTol);  // positive: normals point outwards
    EXPECT_TRUE(edges_matched(l));
    // Extruding downwards keeps the solid outward-oriented.
    const PolyMesh down = geometry::extrude(PolyMesh{{{on_ground(kLShapeXZ), {}}}}, vec3(0, 1, 0), -2.0);
    EXPECT_NEAR(volume(down), 6.0, kTol);
    EXPECT_TRUE(edges_matched(down));
    EXPECT_TRUE(geometry::extrude(l, vec3(0.0), 1.0).faces.empty());
}

// --- clip_slab ------------------------------------------------------------

TEST(PolygonClip, CubeSlabIsAClosedBox) {
    const PolyMesh cube = prism(kSquareXZ, 1.0);
    const PolyMesh s = geometry::clip_slab(cube, 1, 0.25, 0.75, true);
    EXPECT_EQ(s.faces.size(), 6u);
    EXPECT_NEAR(volume(s), 0.5, kTol);
    EXPECT_TRUE(edges_matched(s));
    EXPECT_NEAR(total_area(s), 2 * 1 + 4 * 0.5, kTol);
    EXPECT_EQ(faces_facing(s, vec3(0, 1, 0)).size(), 1u);
    EXPECT_EQ(faces_facing(s, vec3(0, -1, 0)).size(), 1u);
    EXPECT_NEAR(mesh_volume_by_triangles(s), 0.5, kTol);

    const PolyMesh open = geometry::clip_slab(cube, 1, 0.25, 0.75, false);
    EXPECT_EQ(open.faces.size(), 4u);
    EXPECT_NEAR(total_area(open), 2.0, kTol);
}

TEST(PolygonClip, AlongEachAxis) {
    const PolyMesh cube = prism(kSquareXZ, 1.0);
    for (int axis = 0; axis < 3; ++axis) {
        const PolyMesh s = geometry::clip_slab(cube, axis, 0.1, 0.4, true);
        EXPECT_EQ(s.faces.size(), 6u) << axis;
        EXPECT_NEAR(volume(s), 0.3, kTol) << axis;
        EXPECT_TRUE(edges_matched(s)) << axis;
        vec3 up(0.0);
        up[axis] = 1;
        ASSERT_EQ(faces_facing(s, up).size(), 1u);
        ASSERT_EQ(faces_facing(s, -up).size(), 1u);
        EXPECT_NEAR(faces_facing(s, up)[0]->outer[0][axis], 0.4, kTol);
        EXPECT_NEAR(faces_facing(s, -up)[0]->outer[0][axis], 0.1, kTol);
    }
}

TEST(PolygonClip, SlabAroundOrAtTheMass) {
    const PolyMesh cube = prism(kSquareXZ, 1.0);
    const PolyMesh all = geometry::clip_slab(cube, 1, -1.0, 2.0, true);
    EXPECT_EQ(all.faces.size(), 6u);
    EXPECT_NEAR(volume(all), 1.0, kTol);
    // The slab [0, 1] has the mass's own bottom and top in its planes: they
    // are kept and no caps are added on top of them.
    const PolyMesh same = geometry::clip_slab(cube, 1, 0.0, 1.0, true);
    EXPECT_EQ(same.faces.size(), 6u);
    EXPECT_NEAR(volume(same), 1.0, kTol);
    EXPECT_TRUE(edges_matched(same));
    EXPECT_TRUE(geometry::clip_slab(cube, 1, 2.0, 3.0, true).faces.empty());
}

TEST(PolygonClip, SplitPiecesDoNotShareFaces) {
    // Floors [0, 0.5] and [0.5, 1]: without caps the pieces' faces add up
    // to the cube's surface exactly (bottom in one, top in the other).
    const PolyMesh cube = prism(kSquareXZ, 1.0);
    const PolyMesh a = geometry::clip_slab(cube, 1, 0.0, 0.5, false), b = geometry::clip_slab(cube, 1, 0.5, 1.0, false);
    EXPECT_NEAR(total_area(a) + total_area(b), 6.0, kTol);
    EXPECT_EQ(a.faces.size() + b.faces.size(), 10u);
    const PolyMesh ca = geometry::clip_slab(cube, 1, 0.0, 0.5, true), cb = geometry::clip_slab(cube, 1, 0.5, 1.0, true);
    EXPECT_NEAR(volume(ca), 0.5, kTol);
    EXPECT_NEAR(volume(cb), 0.5, kTol);
    EXPECT_TRUE(edges_matched(ca));
    EXPECT_TRUE(edges_matched(cb));
}

TEST(PolygonClip, LShapedPrismFloorsHaveLShapedCaps) {
    const PolyMesh mass = prism(kLShapeXZ, 3.0);
    const PolyMesh floor = geometry::clip_slab(mass, 1, 1.0, 2.0, true);
    EXPECT_EQ(floor.faces.size(), 8u);
    EXPECT_NEAR(volume(floor), 3.0, kTol);
    EXPECT_TRUE(edges_matched(floor));
    const auto top = faces_facing(floor, vec3(0, 1, 0)), bottom = faces_facing(floor, vec3(0, -1, 0));
    ASSERT_EQ(top.size(), 1u);
    ASSERT_EQ(bottom.size(), 1u);
    EXPECT_EQ(top[0]->outer.size(), 6u);
    EXPECT_EQ(bottom[0]->outer.size(), 6u);
    EXPECT_NEAR(geometry::area(*top[0]), 3.0, kTol);
    EXPECT_NEAR(geometry::area(*bottom[0]), 3.0, kTol);
    for (const vec3& p : top[0]->outer) EXPECT_EQ(p.y, 2.0);
    for (const vec3& p : bottom[0]->outer) EXPECT_EQ(p.y, 1.0);
    EXPECT_NEAR(mesh_volume_by_triangles(floor), 3.0, kTol);
}

TEST(PolygonClip, UShapedPrismThroughTheNotchGivesTwoPieces) {
    // Arms along x at z in [0,1] and [2,3], x in [1,2]; the plane x = 1.5
    // cuts both arms.
    const PolyMesh mass = prism(kUShapeXZ, 2.0);
    const PolyMesh tips = geometry::clip_slab(mass, 0, 1.5, 10.0, true);
    EXPECT_NEAR(volume(tips), 2 * 0.5 * 1 * 2.0, kTol);
    EXPECT_TRUE(edges_matched(tips));
    const auto caps = faces_facing(tips, vec3(-1, 0, 0));
    ASSERT_EQ(caps.size(), 2u);
    for (const Face* c : caps) {
        EXPECT_NEAR(geometry::area(*c), 2.0, kTol);
        EXPECT_TRUE(c->holes.empty());
        for (const vec3& p : c->outer) EXPECT_EQ(p.x, 1.5);
    }
    // The top and bottom of the mass fall apart into two faces each.
    EXPECT_EQ(faces_facing(tips, vec3(0, 1, 0)).size(), 2u);
    EXPECT_EQ(faces_facing(tips, vec3(0, -1, 0)).size(), 2u);

    const PolyMesh rest = geometry::clip_slab(mass, 0, -1.0, 1.5, true);
    EXPECT_NEAR(volume(rest), (5.0 - 1.0) * 2.0, kTol);
    EXPECT_TRUE(edges_matched(rest));
    int caps_at_cut = 0;  // the notch wall at x = 1 faces +x too
    for (const Face* f : faces_facing(rest, vec3(1, 0, 0))) caps_at_cut += f->outer[0].x == 1.5 ? 1 : 0;
    EXPECT_EQ(caps_at_cut, 2);
    EXPECT_NEAR(mesh_volume_by_triangles(rest), 8.0, kTol);
}

TEST(PolygonClip, ConcaveFaceSplitsIntoSeparateFaces) {
    // A comb in the xy plane cut across its teeth: three separate faces.
    const Face comb{in_xy({{0, 0}, {5, 0}, {5, 3}, {4, 3}, {4, 1}, {3, 1}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}}), {}};
    const PolyMesh cut = geometry::clip_slab(PolyMesh{{comb}}, 1, 2.0, 5.0, false);
    ASSERT_EQ(cut.faces.size(), 3u);
    for (const Face& f : cut.faces) {
        EXPECT_EQ(f.outer.size(), 4u);
        EXPECT_NEAR(geometry::area(f), 1.0, kTol);
        EXPECT_NEAR(geometry::normal(f.outer).z, 1.0, kTol);
    }
    // The other side keeps one face: base plus tooth stumps.
    const PolyMesh base = geometry::clip_slab(PolyMesh{{comb}}, 1, -1.0, 2.0, false);
    ASSERT_EQ(base.faces.size(), 1u);
    EXPECT_NEAR(geometry::area(base.faces[0]), 8.0, kTol);
}

TEST(PolygonClip, FacesWithHoles) {
    const Face ring{in_xy(rect(0, 0, 4, 4)), {in_xy(reversed(rect(1, 1, 3, 3)))}};
    // Through the hole: one C-shaped face, no holes left.
    const PolyMesh c = geometry::clip_slab(PolyMesh{{ring}}, 0, -1.0, 2.0, false);
    ASSERT_EQ(c.faces.size(), 1u);
    EXPECT_TRUE(c.faces[0].holes.empty());
    EXPECT_NEAR(geometry::area(c.faces[0]), 6.0, kTol);
    // Beside the hole: the hole stays a hole.
    const PolyMesh h = geometry::clip_slab(PolyMesh{{ring}}, 0, -1.0, 3.5, false);
    ASSERT_EQ(h.faces.size(), 1u);
    EXPECT_EQ(h.faces[0].holes.size(), 1u);
    EXPECT_NEAR(geometry::area(h.faces[0]), 14.0 - 4.0, kTol);
    // Both planes through the hole: two strips.
    const PolyMesh strips = geometry::clip_slab(PolyMesh{{ring}}, 0, 1.5, 2.5, false);
    ASSERT_EQ(strips.faces.size(), 2u);
    EXPECT_NEAR(total_area(strips), 2.0, kTol);
}

TEST(PolygonClip, CapsOfATubeHaveHoles) {
    // (x, z) square ring facing +y, extruded 3 up; a floor slab through it.
    const PolyMesh tube = prism(reversed(rect(0, 0, 4, 4)), 3.0, {rect(1, 1, 3, 3)});
    ASSERT_NEAR(volume(tube), 36.0, kTol);
    const PolyMesh s = geometry::clip_slab(tube, 1, 1.0, 2.0, true);
    EXPECT_NEAR(volume(s), 12.0, kTol);
    EXPECT_TRUE(edges_matched(s));
    const auto top = faces_facing(s, vec3(0, 1, 0)), bottom = faces_facing(s, vec3(0, -1, 0));
    ASSERT_EQ(top.size(), 1u);
    ASSERT_EQ(bottom.size(), 1u);
    EXPECT_EQ(top[0]->holes.size(), 1u);
    EXPECT_EQ(bottom[0]->holes.size(), 1u);
    EXPECT_NEAR(geometry::area(*top[0]), 12.0, kTol);
    EXPECT_NEAR(mesh_volume_by_triangles(s), 12.0, kTol);
}

TEST(PolygonClip, FacesInTheCuttingPlaneBelongToOneSide) {
    // An L profile in the xy plane, (0,0) (2,0) (2,1) (1,1) (1,2) (0,2),
    // extruded 1 along z: a step with a ledge at y = 1 over x in [1, 2].
    const std::vector<vec2> profile = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
    const PolyMesh mass = geometry::extrude(PolyMesh{{{in_xy(profile), {}}}}, vec3(0, 0, 1), 1.0);
    ASSERT_NEAR(volume(mass), 3.0, kTol);
    ASSERT_NEAR(total_area(mass), 14.0, kTol);  // 2 x 3 + perimeter 8 x 1

    // Without caps: the ledge (facing +y at y = 1) is the lower floor's top.
    const PolyMesh lo = geometry::clip_slab(mass, 1, 0.0, 1.0, false), hi = geometry::clip_slab(mass, 1, 1.0, 2.0, false);
    EXPECT_NEAR(total_area(lo), 9.0, kTol);
    EXPECT_NEAR(total_area(hi), 5.0, kTol);
    EXPECT_EQ(faces_facing(lo, vec3(0, 1, 0)).size(), 1u);
    EXPECT_TRUE(faces_facing(hi, vec3(0, -1, 0)).empty());

    // With caps both floors are closed: the lower one's top is the ledge
    // plus a cap over x in [0, 1]; the upper one's bottom is a 1 x 1 cap.
    const PolyMesh clo = geometry::clip_slab(mass, 1, 0.0, 1.0, true), chi = geometry::clip_slab(mass, 1, 1.0, 2.0, true);
    EXPECT_NEAR(volume(clo), 2.0, kTol);
    EXPECT_NEAR(volume(chi), 1.0, kTol);
    EXPECT_LT(vector_area_residual(clo), 1e-9);
    EXPECT_LT(vector_area_residual(chi), 1e-9);
    const auto tops = faces_facing(clo, vec3(0, 1, 0));
    ASSERT_EQ(tops.size(), 2u);
    EXPECT_NEAR(geometry::area(*tops[0]), 1.0, kTol);
    EXPECT_NEAR(geometry::area(*tops[1]), 1.0, kTol);
    const auto bottoms = faces_facing(chi, vec3(0, -1, 0));
    ASSERT_EQ(bottoms.size(), 1u);
    EXPECT_NEAR(geometry::area(*bottoms[0]), 1.0, kTol);
    EXPECT_NEAR(mesh_volume_by_triangles(clo), 2.0, kTol);
}

TEST(PolygonClip, NearlyOnThePlaneSnaps) {
    // The cube's top sits 1e-12 above hi = 1: treated as lying in the plane.
    PolyMesh cube = prism(kSquareXZ, 1.0 + 1e-12);
    const PolyMesh s = geometry::clip_slab(cube, 1, 0.5, 1.0, true);
    EXPECT_EQ(s.faces.size(), 6u);
    EXPECT_NEAR(volume(s), 0.5, 1e-9);
    EXPECT_TRUE(edges_matched(s));
}

TEST(PolygonClip, BadInput) {
    const PolyMesh cube = prism(kSquareXZ, 1.0);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(geometry::clip_slab(cube, 1, 0.7, 0.2, true).faces.empty());
    EXPECT_TRUE(geometry::clip_slab(cube, 1, 0.5, 0.5, true).faces.empty());
    EXPECT_TRUE(geometry::clip_slab(cube, 1, nan, 0.5, true).faces.empty());
    EXPECT_TRUE(geometry::clip_slab(cube, 3, 0.0, 0.5, true).faces.empty());
    EXPECT_TRUE(geometry::clip_slab(PolyMesh{}, 1, 0.0, 0.5, true).faces.empty());
    PolyMesh junk = cube;
    junk.faces.push_back({in_xy({{0, 0}, {nan, 0}, {0, 1}}), {}});
    junk.faces.push_back({in_xy({{0, 0}, {1, 0}}), {}});
    junk.faces.push_back({in_xy({{0, 0}, {1, 0}, {2, 0}}), {}});
    const PolyMesh s = geometry::clip_slab(junk, 1, 0.25, 0.75, true);
    EXPECT_EQ(s.faces.size(), 6u);
    EXPECT_NEAR(volume(s), 0.5, kTol);
    // An open mesh (no top): what does not close is left open, no crash.
    PolyMesh open = cube;
    open.faces.pop_back();
    const PolyMesh o = geometry::clip_slab(open, 1, 0.25, 0.75, true);
    EXPECT_EQ(o.faces.size(), 6u);
}

// --- offset -------------------------------------------------------------------

double loops_area(const std::vector<std::vector<vec2>>& poly_loops) {
    double a = 0.0;
    for (const auto& l : poly_loops) a += geometry::signed_area(l);
    return a;
}

TEST(PolygonOffset, SquareInsetAndOutset) {
    const auto in = geometry::offset({rect(0, 0, 10, 10)}, 1.0);
    ASSERT_EQ(in.size(), 1u);
    ASSERT_EQ(in[0].size(), 1u);
    EXPECT_EQ(in[0][0].size(), 4u);
    EXPECT_NEAR(geometry::signed_area(in[0][0]), 64.0, 1e-6);
    for (const vec2& p : in[0][0]) {
        EXPECT_TRUE(std::abs(p.x - 1) < 1e-6 || std::abs(p.x - 9) < 1e-6);
        EXPECT_TRUE(std::abs(p.y - 1) < 1e-6 || std::abs(p.y - 9) < 1e-6);
    }
    // Outset, mitred: a 12 x 12 square with sharp corners, not rounded.
    const auto out = geometry::offset({reversed(rect(0, 0, 10, 10))}, -1.0);
    ASSERT_EQ(out.size(), 1u);
    ASSERT_EQ(out[0].size(), 1u);
    EXPECT_EQ(out[0][0].size(), 4u);
    EXPECT_NEAR(geometry::signed_area(out[0][0]), 144.0, 1e-6);
    for (const vec2& p : out[0][0]) {
        EXPECT_TRUE(std::abs(p.x + 1) < 1e-6 || std::abs(p.x - 11) < 1e-6);
        EXPECT_TRUE(std::abs(p.y + 1) < 1e-6 || std::abs(p.y - 11) < 1e-6);
    }
}

TEST(PolygonOffset, HolesAndGrouping) {
    const auto r = geometry::offset({rect(0, 0, 10, 10), reversed(rect(4, 4, 6, 6))}, 1.0);
    ASSERT_EQ(r.size(), 1u);
    ASSERT_EQ(r[0].size(), 2u);
    EXPECT_NEAR(geometry::signed_area(r[0][0]), 64.0, 1e-6);   // outer, CCW
    EXPECT_NEAR(geometry::signed_area(r[0][1]), -16.0, 1e-6);  // hole [3,7]^2, CW
    // Growing by 1 shrinks the 2 x 2 hole by 1 on each side: it disappears.
    const auto g = geometry::offset({rect(0, 0, 10, 10), reversed(rect(4, 4, 6, 6))}, -1.0);
    ASSERT_EQ(g.size(), 1u);
    EXPECT_EQ(g[0].size(), 1u);
    EXPECT_NEAR(loops_area(g[0]), 144.0, 1e-6);
}

TEST(PolygonOffset, SplitsAndVanishes) {
    // Two 4 x 4 squares joined by a bridge 0.5 wide: an inset of 1 removes
    // the bridge and leaves two 2 x 2 squares.
    const std::vector<vec2> dumbbell = {{0, 0},    {4, 0}, {4, 1.75}, {6, 1.75}, {6, 0}, {10, 0},
                                        {10, 4},   {6, 4}, {6, 2.25}, {4, 2.25}, {4, 4}, {0, 4}};
    const auto r = geometry::offset({dumbbell}, 1.0);
    ASSERT_EQ(r.size(), 2u);
    for (const auto& p : r) {
        ASSERT_EQ(p.size(), 1u);
        EXPECT_NEAR(geometry::signed_area(p[0]), 4.0, 1e-6);
    }
    EXPECT_TRUE(geometry::offset({rect(0, 0, 10, 10)}, 6.0).empty());
    EXPECT_TRUE(geometry::offset({}, 1.0).empty());
    EXPECT_TRUE(geometry::offset({{{0, 0}, {1, 0}, {2, 0}}}, -1.0).empty());  // no area, nothing to grow
    EXPECT_TRUE(geometry::offset({rect(0, 0, 1, 1)}, std::numeric_limits<double>::quiet_NaN()).empty());
}

// Large rings: the ear test looks only at the vertices near the ear (a grid),
// which must find every vertex the whole-ring scan would: a star of 20,000
// corners (every other one reflex) with a star-shaped hole triangulates into
// exactly its area, every triangle facing up, in time linear-ish in its size.
TEST(PolygonTriangulate, LargeStarWithHoleIsExact) {
    auto star = [](std::size_t n, double r_out, double r_in, bool cw) {
        std::vector<vec2> l;
        for (std::size_t k = 0; k < n; ++k) {
            const double a = 2 * M_PI * double(k) / double(n) * (cw ? -1.0 : 1.0), r = k % 2 ? r_out : r_in;
            l.emplace_back(r * std::cos(a), r * std::sin(a));
        }
        return l;
    };
    const std::size_t n = 20'000;
    Face f{in_xy(star(n, 50.0, 49.0, false)), {in_xy(star(n / 10, 20.0, 18.0, true))}};
    const Tris t = tri(f);
    EXPECT_EQ(t.count(), n + n / 10);  // n - 2 for the outer ring, + hole size + 2 for the bridged hole
    int bad = 0;
    EXPECT_NEAR(tri_area(t, vec3(0, 0, 1), &bad), geometry::area(f), 1e-6 * geometry::area(f));
    EXPECT_EQ(bad, 0);
}

}  // namespace
