// roofHip, roofGable and roofPyramid on lots with holes (courtyard
// buildings): the hip and gable planes rise from the courtyard's edges too
// (the straight skeleton of the footprint with its holes), as hand-computed
// heights, face counts, areas and roof edge classes.
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace proclod;

namespace {

using Result = test::Derived;

Result run(const std::string& src, std::vector<Lot> lots) { return test::derive_text(src, lots, {}, "roof_holes.cga"); }

std::size_t count(const Model& m, const std::string& name) { return test::count_named(m, name); }

/// The area of the leaves named `name` (their triangles).
double area(const Model& m, const std::string& name) {
    double a = 0.0;
    for (const Leaf& l : m.leaves) {
        if (m.names[l.rule] != name || l.mesh < 0) continue;
        const TriMesh& t = m.meshes[std::size_t(l.mesh)];
        for (std::size_t k = 0; k + 2 < t.indices.size(); k += 3) {
            const glm::dvec3 p0 = t.positions[t.indices[k]], p1 = t.positions[t.indices[k + 1]],
                             p2 = t.positions[t.indices[k + 2]];
            a += 0.5 * glm::length(glm::cross(p1 - p0, p2 - p0));
        }
    }
    return a;
}

double tan_deg(double d) { return std::tan(d * M_PI / 180.0); }

Lot lot(const std::vector<std::pair<double, double>>& outer, const std::vector<std::pair<double, double>>& hole) {
    Lot l;
    for (auto [x, y] : outer) l.polygon.outer.push_back(vec3(x, 0, -y));
    std::vector<vec3> h;
    for (auto [x, y] : hole) h.push_back(vec3(x, 0, -y));
    l.polygon.holes.push_back(h);
    return l;
}

/// 10 x 8 with a 4 x 2 courtyard at (3..7, 3..5): a ring 3 m wide everywhere.
Lot ring() { return lot({{0, 0}, {10, 0}, {10, 8}, {0, 8}}, {{3, 3}, {3, 5}, {7, 5}, {7, 3}}); }

/// 20 x 10 with a 2 x 2 courtyard at (4..6, 4..6): 4 m to three sides, 14 m to the east.
Lot off_centre() { return lot({{0, 0}, {20, 0}, {20, 10}, {0, 10}}, {{4, 4}, {4, 6}, {6, 6}, {6, 4}}); }

}  // namespace

TEST(OpsRoofHoles, HipRoofAroundACourtyard) {
    // The 3 m ring: the outer and the courtyard wavefronts meet halfway, so
    // the ridge is a rectangle 1.5 m in from both, 1.5 tan(30) up. One plane
    // per edge (4 outer + 4 courtyard) and the bottom.
    Result r = run("Lot --> roofHip(30) comp(f) { top : T. | bottom : B. }", {ring()});
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(r.messages.find("warning"), std::string::npos) << r.messages;
    EXPECT_EQ(count(r.model, "T"), 8u);
    EXPECT_EQ(count(r.model, "B"), 1u);
    EXPECT_NEAR(r.model.bounds().max.y, 1.5 * tan_deg(30), 1e-6);
    // The planes cover the ring (80 - 8 m2) sloped at 30 degrees; the courtyard stays open.
    EXPECT_NEAR(area(r.model, "T"), 72.0 / std::cos(M_PI / 6), 1e-4);
    EXPECT_NEAR(area(r.model, "B"), 72.0, 1e-4);
}

TEST(OpsRoofHoles, EdgeClassesAroundACourtyard) {
    // 8 eaves (4 outer, 4 courtyard), hips from the outer corners, valleys
    // from the courtyard's corners, and the 4 sides of the ridge rectangle.
    Result r = run("Lot --> roofHip(30) comp(e) { eave : E. | hip : H. | valley : V. | ridge : R. | all : O. }",
                   {ring()});
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r.model, "E"), 8u);
    EXPECT_EQ(count(r.model, "H"), 4u);
    EXPECT_EQ(count(r.model, "V"), 4u);
    EXPECT_EQ(count(r.model, "R"), 4u);
    EXPECT_EQ(count(r.model, "O"), 0u);
}

TEST(OpsRoofHoles, CourtyardOffCentreJoinsTheWavefronts) {
    // The courtyard's wavefront meets the outer one at t = 2 (2 m from the
    // courtyard, west, south and north); what is left east of it, 6 m wide,
    // closes at t = 2 + 3: the highest ridge is 5 tan(30) up.
    Result r = run("Lot --> roofHip(30) comp(f) { top : T. }", {off_centre()});
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r.model, "T"), 8u);
    EXPECT_NEAR(r.model.bounds().max.y, 5.0 * tan_deg(30), 1e-6);
    EXPECT_NEAR(area(r.model, "T"), 196.0 / std::cos(M_PI / 6), 1e-3);
    // byHeight: that ridge at the height.
    Result h = run("Lot --> roofHip(byHeight, 3) X.", {off_centre()});
    EXPECT_NEAR(h.model.bounds().max.y, 3.0, 1e-6);
}

TEST(OpsRoofHoles, GableRoofAroundACourtyard) {
    // No skeleton face of the ring is a triangle ending a ridge: the gable
    // roof is the hip roof.
    Result r = run("Lot --> roofGable(30) comp(f) { top : T. | side : S. }", {ring()});
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r.model, "T"), 8u);
    EXPECT_EQ(count(r.model, "S"), 0u);
    EXPECT_NEAR(r.model.bounds().max.y, 1.5 * tan_deg(30), 1e-6);
    // A 12 x 9 building around a 6 x 3 courtyard: the ring is 3 m wide;
    // hip and gable alike, 1.5 tan(45).
    Lot wide = lot({{0, 0}, {12, 0}, {12, 9}, {0, 9}}, {{3, 3}, {3, 6}, {9, 6}, {9, 3}});
    Result g = run("Lot --> roofGable(45, 1) X.", {wide});
    EXPECT_EQ(g.errors, 0) << g.messages;
    EXPECT_NEAR(g.model.bounds().max.y, 1.5, 1e-6);
    // The overhang (1 m on the slope, cos(45) out) reaches past the outer
    // edges and into the courtyard.
    EXPECT_NEAR(g.model.bounds().min.x, -std::sqrt(0.5), 1e-6);
    EXPECT_NEAR(g.model.bounds().min.y, -std::sqrt(0.5), 1e-6);
}

TEST(OpsRoofHoles, PyramidKeepsTheCourtyardOpen) {
    // roofPyramid(byHeight, 4) on the ring: the apex at the corners' mean
    // (5, 4) lies over the courtyard, which is cut out of the four
    // triangles; inner walls rise from the courtyard's edges to the roof.
    // The south triangle's plane is z = y: 3 m at the courtyard's south edge.
    Result r = run("Lot --> roofPyramid(byHeight, 4) comp(f) { top : T. | side : S. | bottom : B. }", {ring()});
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r.model, "T"), 4u);
    EXPECT_EQ(count(r.model, "S"), 4u);
    EXPECT_EQ(count(r.model, "B"), 1u);
    EXPECT_NEAR(r.model.bounds().max.y, 3.0, 1e-6);
    // The roof over the ring, seen from above, is the ring: the planes' area
    // is each piece's plan area times its slope factor. South and north
    // pieces rise 1 per 1 (factor sqrt 2), west and east 4 per 5.
    // South triangle (0,0),(10,0),(5,4) = 20 m2, minus the part over the
    // courtyard: the triangle above y = 3 between the lines to the apex,
    // (3.75..6.25, 3..4): 1.25 m2; north alike. West (0,0),(0,8),(5,4) = 20,
    // minus its part over the courtyard: x in 3..3.75 the full 2 m
    // (1.5 m2), then between the lines to the apex up to it (1.25 m2); east
    // alike. The four cuts add up to the courtyard's 8 m2.
    const double south = (20.0 - 1.25) * std::sqrt(2.0);
    const double west = (20.0 - 2.75) * std::sqrt(1.0 + 0.8 * 0.8);
    EXPECT_NEAR(area(r.model, "T"), 2.0 * south + 2.0 * west, 1e-3);
}

TEST(OpsRoofHoles, IrregularCourtyards) {
    // Two courtyards, one L-shaped, in a rotated (non axis-aligned) lot: the
    // planes still tile the roofed area (plan area / cos(angle)).
    auto turned = [](double x, double y) {
        const double c = std::cos(0.3), s = std::sin(0.3);
        return vec3(c * x - s * y + 100.0, 0, -(s * x + c * y) - 50.0);
    };
    Lot l;
    for (auto [x, y] : std::vector<std::pair<double, double>>{{0, 0}, {30, 0}, {30, 12}, {18, 12}, {18, 20}, {0, 20}})
        l.polygon.outer.push_back(turned(x, y));
    std::vector<vec3> h1, h2;
    for (auto [x, y] : std::vector<std::pair<double, double>>{{3, 3}, {3, 9}, {6, 9}, {6, 5}, {10, 5}, {10, 3}})
        h1.push_back(turned(x, y));
    for (auto [x, y] : std::vector<std::pair<double, double>>{{20, 4}, {20, 8}, {26, 8}, {26, 4}}) h2.push_back(turned(x, y));
    l.polygon.holes = {h1, h2};
    const double plan = 30 * 12 + 18 * 8 - (3 * 6 + 4 * 2) - 24;
    for (const char* op : {"roofHip(30)", "roofGable(30)"}) {
        Result r = run(std::string("Lot --> ") + op + " comp(f) { top : T. | bottom : B. | side : S. }", {l});
        EXPECT_EQ(r.errors, 0) << op << r.messages;
        EXPECT_EQ(r.messages.find("warning"), std::string::npos) << op << r.messages;
        EXPECT_NEAR(area(r.model, "B"), plan, 1e-3) << op;
        if (std::string(op) == "roofHip(30)") {
            EXPECT_EQ(count(r.model, "T"), 16u) << op;  // one plane per edge: 6 + 6 + 4
            EXPECT_NEAR(area(r.model, "T"), plan / std::cos(M_PI / 6), 1e-2) << op;
        }
    }
}
