// Tests for build_roof: hip roofs on the straight skeleton (rectangles,
// squares, L, U, T, H and plus shapes, regular and concave non-rectilinear
// polygons), gable, shed and pyramid roofs, overhangs and degenerate input.
// Expected values are worked out by hand in the comments; the sweep at the end
// checks the invariants every hip roof has (planar faces at the roof slope
// tiling the footprint, neighbouring faces sharing their edges).
#include "geometry/roof.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace proclod::geometry {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTol = 1e-9;

double tan_deg(double deg) { return std::tan(deg * kPi / 180.0); }
double cos_deg(double deg) { return std::cos(deg * kPi / 180.0); }

RoofParams params(RoofKind kind, double angle, double overhang = 0.0) {
    RoofParams p;
    p.kind = kind;
    p.angle_deg = angle;
    p.overhang = overhang;
    return p;
}

// Newell's normal; its length is twice the polygon's area.
vec3 newell(const std::vector<vec3>& loop) {
    vec3 n(0.0);
    for (std::size_t i = 0; i < loop.size(); ++i) {
        const vec3& a = loop[i];
        const vec3& b = loop[(i + 1) % loop.size()];
        n += vec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    return n;
}

double area3d(const Face& f) { return 0.5 * glm::length(newell(f.outer)); }
vec3 unit_normal(const Face& f) { return glm::normalize(newell(f.outer)); }

// Signed area of the face's shadow on the ground (> 0 when it faces up).
double projected_area(const Face& f) { return 0.5 * newell(f.outer).z; }

double planarity_error(const Face& f) {
    const vec3 n = unit_normal(f);
    double worst = 0.0;
    for (const vec3& q : f.outer) worst = std::max(worst, std::abs(glm::dot(q - f.outer[0], n)));
    return worst;
}

// Angle between the face normal and +z, in degrees.
double slope_deg(const Face& f) { return std::acos(std::clamp(unit_normal(f).z, -1.0, 1.0)) * 180.0 / kPi; }

bool is_vertical(const Face& f) { return std::abs(unit_normal(f).z) < 1e-9; }

Box3 bounds(const std::vector<Face>& faces) {
    Box3 box;
    for (const Face& f : faces)
        for (const vec3& q : f.outer) box.extend(q);
    return box;
}

double total_area(const std::vector<Face>& faces) {
    double a = 0.0;
    for (const Face& f : faces) a += area3d(f);
    return a;
}

double total_projected_area(const std::vector<Face>& faces) {
    double a = 0.0;
    for (const Face& f : faces) a += projected_area(f);
    return a;
}

double polygon_area(const std::vector<vec2>& p) {
    double a = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const vec2& u = p[i];
        const vec2& v = p[(i + 1) % p.size()];
        a += u.x * v.y - u.y * v.x;
    }
    return 0.5 * a;
}

bool has_vertex(const Face& f, const vec3& q, double tol = 1e-9) {
    return std::any_of(f.outer.begin(), f.outer.end(), [&](const vec3& v) { return glm::distance(v, q) < tol; });
}

int faces_with_vertex(const std::vector<Face>& faces, const vec3& q) {
    return static_cast<int>(std::count_if(faces.begin(), faces.end(), [&](const Face& f) { return has_vertex(f, q); }));
}

// Every face edge above the ground is used, reversed, by exactly one other
// face: the roof is closed and neighbouring faces share their vertices.
bool edges_shared(const std::vector<Face>& faces, double tol = 1e-7) {
    std::vector<std::pair<vec3, vec3>> edges;
    for (const Face& f : faces)
        for (std::size_t i = 0; i < f.outer.size(); ++i)
            edges.push_back({f.outer[i], f.outer[(i + 1) % f.outer.size()]});
    for (const auto& [a, b] : edges) {
        if (std::abs(a.z) < tol && std::abs(b.z) < tol) continue;  // footprint edge
        int matches = 0;
        for (const auto& [c, d] : edges)
            if (glm::distance(a, d) < tol && glm::distance(b, c) < tol) ++matches;
        if (matches != 1) return false;
    }
    return true;
}

// The invariants of a hip roof at slope `angle` over `footprint`.
void expect_hip_invariants(const std::vector<vec2>& footprint, const std::vector<Face>& faces, double angle) {
    const double area = std::abs(polygon_area(footprint));
    for (const Face& f : faces) {
        EXPECT_LT(planarity_error(f), 1e-7);
        EXPECT_NEAR(slope_deg(f), angle, 1e-6);
        EXPECT_GT(projected_area(f), 0.0);
    }
    EXPECT_NEAR(total_projected_area(faces), area, 1e-6 * area);
    // Each face rises at the same slope, so its area is its shadow / cos(a).
    EXPECT_NEAR(total_area(faces), area / cos_deg(angle), 1e-6 * area);
    EXPECT_TRUE(edges_shared(faces));
}

const std::vector<vec2> kRect{{0, 0}, {20, 0}, {20, 10}, {0, 10}};
const std::vector<vec2> kSquare{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
// L made of two 10-wide arms; reflex corner at (10, 10).
const std::vector<vec2> kL{{0, 0}, {20, 0}, {20, 10}, {10, 10}, {10, 20}, {0, 20}};
// U with 10-wide arms and base.
const std::vector<vec2> kU{{0, 0}, {30, 0}, {30, 20}, {20, 20}, {20, 10}, {10, 10}, {10, 20}, {0, 20}};

// ---------------------------------------------------------------------------
// Hip roofs

TEST(RoofHip, RectangleHasTwoTrapezoidsAndTwoHips) {
    const double a = 30.0;
    const std::vector<Face> faces = build_roof(kRect, params(RoofKind::Hip, a));
    ASSERT_EQ(faces.size(), 4u);
    // Face i belongs to footprint edge i: long sides are quads, short ends triangles.
    EXPECT_EQ(faces[0].outer.size(), 4u);
    EXPECT_EQ(faces[1].outer.size(), 3u);
    EXPECT_EQ(faces[2].outer.size(), 4u);
    EXPECT_EQ(faces[3].outer.size(), 3u);
    // Ridge at height D/2 tan a, from (D/2, D/2) to (W - D/2, D/2): length W - D.
    const double h = 5.0 * tan_deg(a);
    EXPECT_NEAR(bounds(faces).max.z, h, kTol);
    const vec3 r0(5, 5, h), r1(15, 5, h);
    EXPECT_EQ(faces_with_vertex(faces, r0), 3);
    EXPECT_EQ(faces_with_vertex(faces, r1), 3);
    EXPECT_NEAR(glm::distance(r0, r1), 20.0 - 10.0, kTol);
    EXPECT_NEAR(total_area(faces), 200.0 / cos_deg(a), 1e-9);
    expect_hip_invariants(kRect, faces, a);
}

TEST(RoofHip, FacesAreCounterClockwiseFromAbove) {
    for (const Face& f : build_roof(kRect, params(RoofKind::Hip, 40.0))) EXPECT_GT(unit_normal(f).z, 0.0);
}

TEST(RoofHip, SquareIsFourTrianglesMeetingAtTheApex) {
    const double a = 45.0;
    const std::vector<Face> faces = build_roof(kSquare, params(RoofKind::Hip, a));
    ASSERT_EQ(faces.size(), 4u);
    const vec3 apex(5, 5, 5.0 * tan_deg(a));
    for (const Face& f : faces) {
        EXPECT_EQ(f.outer.size(), 3u);
        EXPECT_TRUE(has_vertex(f, apex));
    }
    expect_hip_invariants(kSquare, faces, a);
}

TEST(RoofHip, LShape) {
    const double a = 35.0;
    const std::vector<Face> faces = build_roof(kL, params(RoofKind::Hip, a));
    ASSERT_EQ(faces.size(), 6u);
    // Arms 10 wide: ridges at 5 tan a along y = 5 and x = 5; the valley from
    // the reflex corner (10, 10) meets both ridges at (5, 5).
    const double h = 5.0 * tan_deg(a);
    EXPECT_NEAR(bounds(faces).max.z, h, kTol);
    EXPECT_EQ(faces_with_vertex(faces, vec3(5, 5, h)), 4);
    EXPECT_EQ(faces_with_vertex(faces, vec3(15, 5, h)), 3);  // hip ends of the arms
    EXPECT_EQ(faces_with_vertex(faces, vec3(5, 15, h)), 3);
    EXPECT_EQ(faces[1].outer.size(), 3u);  // the arm ends are hips
    EXPECT_EQ(faces[4].outer.size(), 3u);
    expect_hip_invariants(kL, faces, a);
}

TEST(RoofHip, UShape) {
    const double a = 30.0;
    const std::vector<Face> faces = build_roof(kU, params(RoofKind::Hip, a));
    ASSERT_EQ(faces.size(), 8u);
    EXPECT_NEAR(bounds(faces).max.z, 5.0 * tan_deg(a), kTol);
    // Valleys from the inner corners (20, 10) and (10, 10) reach the base
    // ridge y = 5 at (25, 5) and (5, 5).
    EXPECT_EQ(faces_with_vertex(faces, vec3(25, 5, 5.0 * tan_deg(a))), 4);
    EXPECT_EQ(faces_with_vertex(faces, vec3(5, 5, 5.0 * tan_deg(a))), 4);
    expect_hip_invariants(kU, faces, a);
}

struct NamedShape {
    const char* name;
    std::vector<vec2> pts;
};

// Shapes made of 10-wide bars: every ridge is at 5 tan a. (On rectilinear
// footprints the wavefront at time t is the footprint eroded by a square of
// half-size t, so the peak is half the side of the largest axis-aligned
// square that fits, here 10.)
class RoofHipBars : public ::testing::TestWithParam<NamedShape> {};

TEST_P(RoofHipBars, RidgesAtHalfTheBarWidth) {
    const double a = 40.0;
    const std::vector<vec2>& p = GetParam().pts;
    const std::vector<Face> faces = build_roof(p, params(RoofKind::Hip, a));
    ASSERT_EQ(faces.size(), p.size());
    EXPECT_NEAR(bounds(faces).max.z, 5.0 * tan_deg(a), kTol);
    expect_hip_invariants(p, faces, a);
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, RoofHipBars,
    ::testing::Values(
        NamedShape{"T", {{0, 0}, {10, 0}, {10, 20}, {20, 20}, {20, 30}, {-10, 30}, {-10, 20}, {0, 20}}},
        NamedShape{"H", {{0, 0}, {10, 0}, {10, 10}, {20, 10}, {20, 0}, {30, 0}, {30, 30}, {20, 30}, {20, 20},
                         {10, 20}, {10, 30}, {0, 30}}},
        NamedShape{"Plus", {{10, 0}, {20, 0}, {20, 10}, {30, 10}, {30, 20}, {20, 20}, {20, 30}, {10, 30},
                            {10, 20}, {0, 20}, {0, 10}, {10, 10}}},
        NamedShape{"Zigzag", {{0, 0}, {20, 0}, {20, 10}, {30, 10}, {30, 20}, {40, 20}, {40, 30}, {20, 30},
                              {20, 20}, {10, 20}, {10, 10}, {0, 10}}},
        NamedShape{"Comb", {{0, 0}, {50, 0}, {50, 30}, {40, 30}, {40, 10}, {30, 10}, {30, 30}, {20, 30},
                            {20, 10}, {10, 10}, {10, 30}, {0, 30}}}),
    [](const ::testing::TestParamInfo<NamedShape>& info) { return std::string(info.param.name); });

TEST(RoofHip, FatStaircasePeaksAtItsLargestInscribedSquare) {
    // Steps of 10 from (40, 0) up to (0, 40): the largest axis-aligned square
    // inside is [0, 20]^2, so the peak is at 10 tan a, above (10, 10).
    const std::vector<vec2> p{{0, 0},   {40, 0},  {40, 10}, {30, 10}, {30, 20},
                              {20, 20}, {20, 30}, {10, 30}, {10, 40}, {0, 40}};
    const double a = 40.0;
    const std::vector<Face> faces = build_roof(p, params(RoofKind::Hip, a));
    ASSERT_EQ(faces.size(), p.size());
    EXPECT_NEAR(bounds(faces).max.z, 10.0 * tan_deg(a), kTol);
    EXPECT_GE(faces_with_vertex(faces, vec3(10, 10, 10 * tan_deg(a))), 3);
    expect_hip_invariants(p, faces, a);
}

TEST(RoofHip, BarWithNarrowTowerMeetsInOneRidgeTree) {
    // A 20x4 bar with a 4-wide tower on top: bar and tower ridges all reach
    // height 2 tan a at the same time and meet at (10, 2).
    const std::vector<vec2> p{{0, 0}, {20, 0}, {20, 4}, {12, 4}, {12, 10}, {8, 10}, {8, 4}, {0, 4}};
    const double a = 45.0;
    const std::vector<Face> faces = build_roof(p, params(RoofKind::Hip, a));
    ASSERT_EQ(faces.size(), 8u);
    EXPECT_NEAR(bounds(faces).max.z, 2.0, kTol);
    EXPECT_GE(faces_with_vertex(faces, vec3(10, 2, 2)), 4);
    expect_hip_invariants(p, faces, a);
}

TEST(RoofHip, RegularHexagonApexAtApothem) {
    const double r = 6.0, a = 30.0;
    std::vector<vec2> hex;
    for (int i = 0; i < 6; ++i) hex.push_back({3 + r * std::cos(i * kPi / 3), -2 + r * std::sin(i * kPi / 3)});
    const std::vector<Face> faces = build_roof(hex, params(RoofKind::Hip, a));
    ASSERT_EQ(faces.size(), 6u);
    const vec3 apex(3, -2, r * std::sqrt(3.0) / 2.0 * tan_deg(a));  // apothem = r cos 30
    for (const Face& f : faces) {
        EXPECT_EQ(f.outer.size(), 3u);
        EXPECT_TRUE(has_vertex(f, apex, 1e-9));
    }
    expect_hip_invariants(hex, faces, a);
}

TEST(RoofHip, ConcaveDartMeetsAtItsEquidistantPoint) {
    // Concave kite: tip (12, 0), wings (0, +-6), notch (4, 0). On the axis the
    // distance to the outer edges is (12 - x)/sqrt5 and to the inner edges
    // (3x - 12)/sqrt13; all four wavefronts meet where these are equal.
    const std::vector<vec2> dart{{0, -6}, {12, 0}, {0, 6}, {4, 0}};
    const double a = 30.0, s5 = std::sqrt(5.0), s13 = std::sqrt(13.0);
    const double x = 12.0 * (s13 + s5) / (3.0 * s5 + s13);
    const vec3 apex(x, 0, (12.0 - x) / s5 * tan_deg(a));
    const std::vector<Face> faces = build_roof(dart, params(RoofKind::Hip, a));
    ASSERT_EQ(faces.size(), 4u);
    for (const Face& f : faces) EXPECT_TRUE(has_vertex(f, apex, 1e-9));
    expect_hip_invariants(dart, faces, a);
}

TEST(RoofHip, ConcaveArrowPeaksAtTheIncentreOfItsHead) {
    // Shaft 10x4, head the triangle (10,-5) (16,0) (10,5). The shaft ridge is
    // at 2 tan a; the head's wavefront, including its back edge, closes at the
    // head's incentre, r = area / semi-perimeter = 30 / (5 + sqrt61).
    const std::vector<vec2> arrow{{0, -2}, {10, -2}, {10, -5}, {16, 0}, {10, 5}, {10, 2}, {0, 2}};
    const double a = 30.0, r = 30.0 / (5.0 + std::sqrt(61.0));
    const std::vector<Face> faces = build_roof(arrow, params(RoofKind::Hip, a));
    ASSERT_EQ(faces.size(), 7u);
    EXPECT_NEAR(bounds(faces).max.z, r * tan_deg(a), kTol);
    EXPECT_GE(faces_with_vertex(faces, vec3(10 + r, 0, r * tan_deg(a))), 3);
    EXPECT_GE(faces_with_vertex(faces, vec3(2, 0, 2 * tan_deg(a))), 3);  // the shaft's hip end
    expect_hip_invariants(arrow, faces, a);
}

TEST(RoofHip, ClockwiseInputGivesTheSameRoof) {
    std::vector<vec2> cw(kL.rbegin(), kL.rend());
    const std::vector<Face> faces = build_roof(cw, params(RoofKind::Hip, 30.0));
    ASSERT_EQ(faces.size(), 6u);
    EXPECT_NEAR(bounds(faces).max.z, 5.0 * tan_deg(30.0), kTol);
    expect_hip_invariants(kL, faces, 30.0);
}

TEST(RoofHip, RepeatedAndStraightThroughVerticesAreIgnored) {
    const std::vector<vec2> p{{0, 0}, {10, 0}, {20, 0}, {20, 0}, {20, 10}, {0, 10}, {0, 0}};
    const std::vector<Face> faces = build_roof(p, params(RoofKind::Hip, 30.0));
    ASSERT_EQ(faces.size(), 4u);
    EXPECT_NEAR(bounds(faces).max.z, 5.0 * tan_deg(30.0), kTol);
}

TEST(RoofHip, FarFromTheOriginKeepsItsPrecision) {
    const vec2 o(4.5e6, 5.3e6);  // projected map coordinates
    std::vector<vec2> p;
    for (const vec2& q : kL) p.push_back(q + o);
    const std::vector<Face> faces = build_roof(p, params(RoofKind::Hip, 30.0));
    ASSERT_EQ(faces.size(), 6u);
    EXPECT_NEAR(bounds(faces).max.z, 5.0 * tan_deg(30.0), 1e-7);
    EXPECT_EQ(faces_with_vertex(faces, vec3(o + vec2(5, 5), 5.0 * tan_deg(30.0))), 4);
}

TEST(RoofHip, OverhangExtendsTheEavesDownTheSlope) {
    const double a = 30.0, h = 1.5;
    const std::vector<Face> faces = build_roof(kRect, params(RoofKind::Hip, a, h));
    ASSERT_EQ(faces.size(), 4u);
    const Box3 box = bounds(faces);
    EXPECT_NEAR(box.min.x, -h, kTol);
    EXPECT_NEAR(box.min.y, -h, kTol);
    EXPECT_NEAR(box.max.x, 20 + h, kTol);
    EXPECT_NEAR(box.max.y, 10 + h, kTol);
    EXPECT_NEAR(box.min.z, -h * tan_deg(a), kTol);  // the planes continue below the footprint
    EXPECT_NEAR(box.max.z, 5.0 * tan_deg(a), kTol); // the ridge does not move
    for (const Face& f : faces) {
        EXPECT_LT(planarity_error(f), 1e-9);
        EXPECT_NEAR(slope_deg(f), a, 1e-9);
    }
    // The faces now cover the footprint grown by h on every side.
    EXPECT_NEAR(total_projected_area(faces), (20 + 2 * h) * (10 + 2 * h), 1e-9);
}

// ---------------------------------------------------------------------------
// Gable roofs

TEST(RoofGable, RectangleHasTwoSlopesAndTwoGableWalls) {
    const double a = 30.0, h = 5.0 * tan_deg(a);
    const std::vector<Face> faces = build_roof(kRect, params(RoofKind::Gable, a));
    ASSERT_EQ(faces.size(), 4u);
    int walls = 0, slopes = 0;
    double sloped_area = 0.0;
    for (const Face& f : faces) {
        EXPECT_LT(planarity_error(f), 1e-9);
        if (is_vertical(f)) {
            ++walls;
            EXPECT_EQ(f.outer.size(), 3u);
            EXPECT_NEAR(area3d(f), 0.5 * 10.0 * h, 1e-9);  // base D, height D/2 tan a
            // Facing outwards: away from the footprint's centre.
            const vec3 n = unit_normal(f);
            EXPECT_LT(glm::dot(n, vec3(10, 5, 0) - f.outer[0]), 0.0);
        } else {
            ++slopes;
            EXPECT_EQ(f.outer.size(), 4u);
            EXPECT_NEAR(slope_deg(f), a, 1e-9);
            sloped_area += area3d(f);
        }
    }
    EXPECT_EQ(walls, 2);
    EXPECT_EQ(slopes, 2);
    EXPECT_NEAR(sloped_area, 200.0 / cos_deg(a), 1e-9);
    // The ridge spans the whole length W at height D/2 tan a.
    EXPECT_EQ(faces_with_vertex(faces, vec3(0, 5, h)), 3);
    EXPECT_EQ(faces_with_vertex(faces, vec3(20, 5, h)), 3);
    EXPECT_NEAR(bounds(faces).max.z, h, kTol);
    EXPECT_TRUE(edges_shared(faces));
}

TEST(RoofGable, SquareGetsOneRidgeAndTwoGables) {
    const double a = 45.0;
    const std::vector<Face> faces = build_roof(kSquare, params(RoofKind::Gable, a));
    ASSERT_EQ(faces.size(), 4u);
    EXPECT_EQ(std::count_if(faces.begin(), faces.end(), is_vertical), 2);
    EXPECT_NEAR(total_projected_area(faces), 100.0, 1e-9);
    EXPECT_NEAR(bounds(faces).max.z, 5.0, kTol);
    EXPECT_TRUE(edges_shared(faces));
}

TEST(RoofGable, LShapeGablesTheArmEnds) {
    const double a = 30.0, h = 5.0 * tan_deg(a);
    const std::vector<Face> faces = build_roof(kL, params(RoofKind::Gable, a));
    ASSERT_EQ(faces.size(), 6u);
    EXPECT_TRUE(is_vertical(faces[1]));  // the end x = 20
    EXPECT_TRUE(is_vertical(faces[4]));  // the end y = 20
    for (const Face& f : faces) {
        EXPECT_LT(planarity_error(f), 1e-9);
        if (!is_vertical(f)) {
            EXPECT_NEAR(slope_deg(f), a, 1e-9);
        }
    }
    EXPECT_TRUE(has_vertex(faces[1], vec3(20, 5, h)));
    EXPECT_TRUE(has_vertex(faces[4], vec3(5, 20, h)));
    EXPECT_NEAR(total_projected_area(faces), 300.0, 1e-9);
    EXPECT_NEAR(bounds(faces).max.z, h, kTol);
    EXPECT_TRUE(edges_shared(faces));
}

TEST(RoofGable, OverhangReachesPastWallsAndEaves) {
    const double a = 30.0, h = 1.0;
    const std::vector<Face> faces = build_roof(kRect, params(RoofKind::Gable, a, h));
    ASSERT_EQ(faces.size(), 4u);
    const Box3 box = bounds(faces);
    EXPECT_NEAR(box.min.x, -h, kTol);
    EXPECT_NEAR(box.max.x, 20 + h, kTol);
    EXPECT_NEAR(box.min.y, -h, kTol);
    EXPECT_NEAR(box.max.y, 10 + h, kTol);
    EXPECT_NEAR(box.min.z, -h * tan_deg(a), kTol);
    for (const Face& f : faces) {
        EXPECT_LT(planarity_error(f), 1e-9);
        if (is_vertical(f)) {
            // The gable walls stay on the footprint edges, from the ground up.
            for (const vec3& q : f.outer) {
                EXPECT_TRUE(std::abs(q.x) < kTol || std::abs(q.x - 20) < kTol);
                EXPECT_GE(q.z, -kTol);
            }
        } else {
            EXPECT_NEAR(slope_deg(f), a, 1e-9);
        }
    }
    EXPECT_NEAR(total_projected_area(faces), (20 + 2 * h) * (10 + 2 * h), 1e-9);
}

TEST(RoofGable, HexagonWithoutRidgeStaysHipped) {
    std::vector<vec2> hex;
    for (int i = 0; i < 6; ++i) hex.push_back({5 * std::cos(i * kPi / 3), 5 * std::sin(i * kPi / 3)});
    const std::vector<Face> faces = build_roof(hex, params(RoofKind::Gable, 30.0));
    ASSERT_EQ(faces.size(), 6u);
    EXPECT_EQ(std::count_if(faces.begin(), faces.end(), is_vertical), 0);
}

// ---------------------------------------------------------------------------
// Shed roofs

TEST(RoofShed, PlaneRisesAwayFromTheChosenEdge) {
    const double a = 20.0;
    RoofParams p = params(RoofKind::Shed, a);
    p.shed_edge = 0;  // y = 0 stays on the ground
    const std::vector<Face> faces = build_roof(kRect, p);
    // The roof plane and walls under edges 1 (triangle), 2 (quad), 3 (triangle).
    ASSERT_EQ(faces.size(), 4u);
    const Face& top = faces[0];
    EXPECT_LT(planarity_error(top), 1e-9);
    EXPECT_NEAR(slope_deg(top), a, 1e-9);
    EXPECT_TRUE(has_vertex(top, vec3(20, 10, 10 * tan_deg(a))));  // depth tan a at the far edge
    EXPECT_TRUE(has_vertex(top, vec3(0, 0, 0)));
    int triangles = 0, quads = 0;
    for (std::size_t i = 1; i < faces.size(); ++i) {
        EXPECT_TRUE(is_vertical(faces[i]));
        triangles += faces[i].outer.size() == 3;
        quads += faces[i].outer.size() == 4;
    }
    EXPECT_EQ(triangles, 2);
    EXPECT_EQ(quads, 1);
    // Walls: two triangles D x D tan a / 2 and the far wall W x D tan a.
    EXPECT_NEAR(total_area(faces) - area3d(top), 10 * 10 * tan_deg(a) + 20 * 10 * tan_deg(a), 1e-9);
}

TEST(RoofShed, EdgeIndexAndHeightMode) {
    RoofParams p = params(RoofKind::Shed, 30.0);
    p.shed_edge = 1;  // x = 20 stays on the ground: the roof rises towards x = 0
    p.use_height = true;
    p.height = 4.0;
    const std::vector<Face> faces = build_roof(kRect, p);
    ASSERT_FALSE(faces.empty());
    EXPECT_TRUE(has_vertex(faces[0], vec3(0, 0, 4)));
    EXPECT_TRUE(has_vertex(faces[0], vec3(20, 10, 0)));
    EXPECT_NEAR(bounds(faces).max.z, 4.0, kTol);
}

TEST(RoofShed, EdgeIndexRefersToTheGivenOrderEvenWhenClockwise) {
    // Clockwise input: edge 0 runs up x = 0, so the roof rises towards x = 20.
    const std::vector<vec2> cw{{0, 0}, {0, 10}, {20, 10}, {20, 0}};
    RoofParams p = params(RoofKind::Shed, 45.0);
    p.shed_edge = 0;
    const std::vector<Face> faces = build_roof(cw, p);
    ASSERT_FALSE(faces.empty());
    EXPECT_TRUE(has_vertex(faces[0], vec3(20, 0, 20)));
    EXPECT_TRUE(has_vertex(faces[0], vec3(0, 10, 0)));
    EXPECT_GT(unit_normal(faces[0]).z, 0.0);
}

TEST(RoofShed, IndexWrapsAround) {
    RoofParams p = params(RoofKind::Shed, 45.0);
    p.shed_edge = 6;  // edge 2 of four: y = 10 stays, the roof rises towards y = 0
    const std::vector<Face> faces = build_roof(kRect, p);
    ASSERT_FALSE(faces.empty());
    EXPECT_TRUE(has_vertex(faces[0], vec3(0, 0, 10)));
}

// ---------------------------------------------------------------------------
// Pyramid roofs

TEST(RoofPyramid, ApexAboveCentroidAtNearestEdgeDistance) {
    const double a = 40.0;
    const std::vector<Face> faces = build_roof(kRect, params(RoofKind::Pyramid, a));
    ASSERT_EQ(faces.size(), 4u);
    const vec3 apex(10, 5, 5 * tan_deg(a));  // the long sides are 5 away
    for (const Face& f : faces) {
        EXPECT_EQ(f.outer.size(), 3u);
        EXPECT_TRUE(has_vertex(f, apex));
        EXPECT_GT(unit_normal(f).z, 0.0);
    }
    EXPECT_NEAR(total_projected_area(faces), 200.0, 1e-9);
}

TEST(RoofPyramid, ByHeightOverAnLUsesTheCornersMean) {
    RoofParams p = params(RoofKind::Pyramid, 30.0);
    p.use_height = true;
    p.height = 7.0;
    // CGA: the apex stands over the average of the corners:
    // (0 + 20 + 20 + 10 + 10 + 0, 0 + 0 + 10 + 10 + 20 + 20) / 6 = (10, 10).
    const std::vector<Face> faces = build_roof(kL, p);
    ASSERT_EQ(faces.size(), 6u);
    for (const Face& f : faces) EXPECT_TRUE(has_vertex(f, vec3(10.0, 10.0, 7.0)));
}

// ---------------------------------------------------------------------------
// Degenerate input

TEST(RoofDegenerate, GivesNoFaces) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const std::vector<std::vector<vec2>> bad{
        {},
        {{0, 0}, {1, 0}},
        {{0, 0}, {1, 0}, {2, 0}},                   // collinear
        {{1, 1}, {1, 1}, {1, 1}, {1, 1}},           // one point
        {{0, 0}, {5, 0}, {0, 0}, {5, 0}},           // zero area, back and forth
        {{0, 0}, {10, 0}, {10, 10}, {nan, 5}},
        {{0, 0}, {inf, 0}, {10, 10}},
        {{0, 0}, {10, 10}, {10, 0}, {0, 10}},       // self-intersecting bow tie
        {{0, 0}, {10, 0}, {10, 10}, {5, 0}, {0, 10}},  // touches itself
    };
    for (RoofKind kind : {RoofKind::Hip, RoofKind::Gable, RoofKind::Shed, RoofKind::Pyramid})
        for (const auto& p : bad) EXPECT_TRUE(build_roof(p, params(kind, 30.0)).empty());
}

TEST(RoofDegenerate, BadAnglesGiveNoFaces) {
    for (RoofKind kind : {RoofKind::Hip, RoofKind::Gable, RoofKind::Shed, RoofKind::Pyramid})
        for (double a : {90.0, 120.0, -10.0, std::numeric_limits<double>::quiet_NaN()})
            EXPECT_TRUE(build_roof(kRect, params(kind, a)).empty());
    RoofParams p = params(RoofKind::Pyramid, 30.0);
    p.use_height = true;
    p.height = -1.0;
    EXPECT_TRUE(build_roof(kRect, p).empty());
}

TEST(RoofDegenerate, FlatAngleGivesFlatFaces) {
    const std::vector<Face> faces = build_roof(kL, params(RoofKind::Hip, 0.0));
    ASSERT_EQ(faces.size(), 6u);
    EXPECT_NEAR(bounds(faces).max.z, 0.0, kTol);
    EXPECT_NEAR(total_projected_area(faces), 300.0, 1e-9);
}

TEST(RoofDegenerate, NegativeOverhangCountsAsNone) {
    const std::vector<Face> faces = build_roof(kRect, params(RoofKind::Hip, 30.0, -2.0));
    ASSERT_EQ(faces.size(), 4u);
    EXPECT_NEAR(bounds(faces).min.x, 0.0, kTol);
}

// ---------------------------------------------------------------------------
// Invariants over many footprints

std::vector<vec2> random_star(std::mt19937& rng, int n) {
    std::uniform_real_distribution<double> radius(2.0, 10.0);
    std::vector<vec2> p;
    for (int i = 0; i < n; ++i) {
        const double t = 2.0 * kPi * i / n, r = radius(rng);
        p.push_back({r * std::cos(t), r * std::sin(t)});
    }
    return p;
}

// Rectilinear footprint on an integer grid: columns of random height above
// and below the x axis. Equal widths everywhere make many events coincide.
std::vector<vec2> random_columns(std::mt19937& rng, int n) {
    std::uniform_int_distribution<int> height(1, 4);
    std::vector<int> up(n), down(n);
    for (int i = 0; i < n; ++i) up[i] = height(rng), down[i] = height(rng);
    std::vector<vec2> p;
    for (int i = 0; i < n; ++i) {
        p.push_back({double(i), -double(down[i])});
        p.push_back({double(i + 1), -double(down[i])});
    }
    for (int i = n - 1; i >= 0; --i) {
        p.push_back({double(i + 1), double(up[i])});
        p.push_back({double(i), double(up[i])});
    }
    return p;
}

TEST(RoofHip, InvariantsHoldOnRandomFootprints) {
    std::mt19937 rng(20240611);
    for (int k = 0; k < 40; ++k) {
        const std::vector<vec2> star = random_star(rng, 5 + k);
        const std::vector<Face> faces = build_roof(star, params(RoofKind::Hip, 35.0));
        ASSERT_EQ(faces.size(), star.size()) << "star " << k;
        expect_hip_invariants(star, faces, 35.0);

        const std::vector<vec2> columns = random_columns(rng, 1 + k % 10);
        const std::vector<Face> roof = build_roof(columns, params(RoofKind::Hip, 45.0));
        ASSERT_FALSE(roof.empty()) << "columns " << k;
        expect_hip_invariants(columns, roof, 45.0);
    }
}

}  // namespace
}  // namespace proclod::geometry

namespace proclod::geometry {

// ---- large footprints -------------------------------------------------------------

// A rectangle whose edges carry many collinear points: the clean-up removes
// them in linear time (it was quadratic: 100,000 points took seconds) and the
// hip roof is the rectangle's four faces.
TEST(RoofLargeFootprints, CollinearPointsAreRemovedInLinearTime) {
    const int per_edge = 50'000;
    std::vector<vec2> fp;
    const vec2 corners[] = {{0, 0}, {20, 0}, {20, 12}, {0, 12}};
    for (int e = 0; e < 4; ++e)
        for (int k = 0; k < per_edge; ++k)
            fp.push_back(corners[e] + (corners[(e + 1) % 4] - corners[e]) * (double(k) / per_edge));
    RoofParams rp;
    rp.kind = RoofKind::Hip;
    std::string why;
    const auto faces = build_roof(fp, rp, &why);
    EXPECT_EQ(faces.size(), 4u) << why;
    EXPECT_TRUE(why.empty()) << why;
}

// More corners than the skeleton handles: no roof, and a reason that says so.
TEST(RoofLargeFootprints, TooManyCornersSaysWhy) {
    const std::size_t n = kMaxRoofVertices + 2;
    std::vector<vec2> fp;
    for (std::size_t k = 0; k < n; ++k) {
        const double a = 2 * M_PI * double(k) / double(n), r = k % 2 ? 10.0 : 9.0;
        fp.emplace_back(r * std::cos(a), r * std::sin(a));
    }
    for (auto kind : {RoofKind::Hip, RoofKind::Gable,
                      RoofKind::Shed, RoofKind::Pyramid}) {
        RoofParams rp;
        rp.kind = kind;
        std::string why;
        EXPECT_TRUE(build_roof(fp, rp, &why).empty());
        EXPECT_NE(why.find("has " + std::to_string(n) + " corners, more than the 1000"), std::string::npos) << why;
    }
    // Degenerate and bad parameters have reasons too.
    RoofParams rp;
    std::string why;
    EXPECT_TRUE(build_roof({{0, 0}, {1, 0}, {2, 0}}, rp, &why).empty());
    EXPECT_NE(why.find("degenerate"), std::string::npos) << why;
    rp.angle_deg = 95;
    EXPECT_TRUE(build_roof({{0, 0}, {4, 0}, {4, 3}, {0, 3}}, rp, &why).empty());
    EXPECT_NE(why.find("parameters"), std::string::npos) << why;
}

}  // namespace proclod::geometry
