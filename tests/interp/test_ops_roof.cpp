// roofGable, roofHip, roofShed, roofPyramid and roofRidge: every argument
// form of the CGA reference, on convex, concave, holed and multi-face
// shapes, as hand-computed heights, bounds, face counts and scopes.
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace proclod;

namespace {

using Result = test::Derived;

Result run(const std::string& src, std::vector<Lot> lots = {rectangle_lot(20, 30)}) {
    return test::derive_text(src, lots, {}, "roof.cga");
}

std::size_t count(const Model& m, const std::string& name) {
    std::size_t n = 0;
    for (const Leaf& l : m.leaves) n += m.names[l.rule] == name;
    return n;
}

std::string check(const std::string& cond) { return "Check --> case " + cond + " : Yes. else : No.\n"; }

double tan_deg(double d) { return std::tan(d * M_PI / 180.0); }

Lot l_lot() {
    Lot lot;
    for (auto [x, y] : std::vector<std::pair<double, double>>{{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}})
        lot.polygon.outer.push_back(vec3(x, 0, -y));
    return lot;
}

/// 10 x 8 with a 4 x 2 courtyard at (3..7, 3..5).
Lot holed_lot() {
    Lot lot;
    for (auto [x, y] : std::vector<std::pair<double, double>>{{0, 0}, {10, 0}, {10, 8}, {0, 8}})
        lot.polygon.outer.push_back(vec3(x, 0, -y));
    std::vector<vec3> hole;
    for (auto [x, y] : std::vector<std::pair<double, double>>{{3, 3}, {3, 5}, {7, 5}, {7, 3}}) hole.push_back(vec3(x, 0, -y));
    lot.polygon.holes.push_back(hole);
    return lot;
}

}  // namespace

TEST(OpsRoof, ByHeightSetsTheRidgeHeight) {
    // roofGable(byHeight, 2) is a 2 m roof (not a 30 degree one), and so are the others.
    for (const char* op : {"roofGable(byHeight, 2)", "roofHip(byHeight, 2)", "roofShed(byHeight, 2)",
                           "roofPyramid(byHeight, 2)", "roofRidge(byHeight, 2)"}) {
        Result r = run(std::string("Lot --> ") + op + " X.");
        EXPECT_EQ(r.errors, 0) << op << r.messages;
        EXPECT_NEAR(r.model.bounds().max.y, 2.0, 1e-5) << op;
        EXPECT_NEAR(r.model.bounds().min.y, 0.0, 1e-5) << op;
    }
    // byAngle is the same as the plain angle: half the 20 m width x tan(30).
    Result a = run("Lot --> roofHip(byAngle, 30) X.");
    EXPECT_NEAR(a.model.bounds().max.y, 10.0 * tan_deg(30), 1e-5);
}

TEST(OpsRoof, FaceCountsAndTheScope) {
    // Every roof keeps the face it stands on (roof.bottom): hip 1 + 4,
    // gable 1 + 2 slopes + 2 gable ends, pyramid 1 + 4, shed 1 + plane + 3
    // walls (the edge at height 0 has none), ridge 1 + 2 planes + 2 walls.
    const std::vector<std::pair<std::string, std::size_t>> cases{{"roofHip(30)", 5},   {"roofGable(30)", 5},
                                                                 {"roofPyramid(30)", 5}, {"roofShed(10)", 5},
                                                                 {"roofRidge(byAngle, 30)", 5}};
    for (const auto& [op, n] : cases) {
        Result r = run("Lot --> " + op + " comp(f) { all : F. }");
        EXPECT_EQ(r.errors, 0) << op << r.messages;
        EXPECT_EQ(count(r.model, "F"), n) << op;
    }
    // The scope: x kept, y along the face normal, sizes fit the roof.
    Result s = run("Lot --> roofHip(30) Check\n" +
                   check("abs(scope.sx - 20) < 1e-6 && abs(scope.sz - 30) < 1e-6 && abs(scope.sy - 5.773502691896258) < 1e-6"));
    EXPECT_EQ(count(s.model, "Yes"), 1u) << s.messages;
    // roof.bottom is selected by bottom; the roof planes by top / side.
    Result c = run("Lot --> roofGable(30) comp(f) { bottom : B. | horizontal : H. | aslant : A. | vertical : V. }");
    EXPECT_EQ(count(c.model, "B"), 1u);
    EXPECT_EQ(count(c.model, "A"), 2u);
    EXPECT_EQ(count(c.model, "V"), 2u);
}

TEST(OpsRoof, HipWithOverhangAndEven) {
    // The 4-argument form. An overhang of 1 m measured on the 30 degree
    // planes: 0.866 m out, 0.5 m down.
    Result r = run("Lot --> roofHip(byAngle, 30, 1, true) X.");
    EXPECT_EQ(r.errors, 0) << r.messages;
    const Box3 b = r.model.bounds();
    const double out = std::cos(M_PI / 6);
    EXPECT_NEAR(b.min.x, -out, 1e-5);
    EXPECT_NEAR(b.max.x, 20.0 + out, 1e-5);
    EXPECT_NEAR(b.min.y, -0.5, 1e-5);
    EXPECT_NEAR(b.max.y, 10.0 * tan_deg(30), 1e-5);
    Result three = run("Lot --> roofHip(30, 1, false) X.");
    EXPECT_EQ(three.errors, 0) << three.messages;
}

TEST(OpsRoof, EvenHipOnATrapezoidLevelsTheRidge) {
    // A quadrilateral 10 deep on the right, 6 on the left: the ridge ends
    // at different heights, and even puts both at their mean.
    Lot trap;
    for (auto [x, y] : std::vector<std::pair<double, double>>{{0, 0}, {20, 0}, {20, 10}, {0, 6}})
        trap.polygon.outer.push_back(vec3(x, 0, -y));
    Result uneven = run("Lot --> roofHip(45) X.", {trap});
    Result even = run("Lot --> roofHip(45, 0, true) X.", {trap});
    EXPECT_EQ(even.errors, 0) << even.messages;
    EXPECT_LT(even.model.bounds().max.y, uneven.model.bounds().max.y - 1e-3);
}

TEST(OpsRoof, GableOverhangsXAndY) {
    // roofGable(30, 2, 1): the ridge runs along the 30 m side; the eaves
    // reach 2 cos(30) out and 2 sin(30) = 1 m down, the gable ends 1 m past the walls.
    Result r = run("Lot --> roofGable(30, 2, 1) X.");
    EXPECT_EQ(r.errors, 0) << r.messages;
    const Box3 b = r.model.bounds();
    const double out = 2.0 * std::cos(M_PI / 6);
    EXPECT_NEAR(b.min.x, -out, 1e-5);
    EXPECT_NEAR(b.max.x, 20.0 + out, 1e-5);
    EXPECT_NEAR(b.min.z, -31.0, 1e-5);
    EXPECT_NEAR(b.max.z, 1.0, 1e-5);
    EXPECT_NEAR(b.min.y, -1.0, 1e-5);
    EXPECT_NEAR(b.max.y, 10.0 * tan_deg(30), 1e-5);
    // overhangX alone: no overhang at the gables.
    Result x = run("Lot --> roofGable(30, 2) X.");
    EXPECT_NEAR(x.model.bounds().max.z, 0.0, 1e-5);
    EXPECT_NEAR(x.model.bounds().max.x, 20.0 + out, 1e-5);
}

TEST(OpsRoof, GableEdgeIndexOrientsTheRidge) {
    // Without an index the ridge runs along the long (30 m) side: 10 tan(30).
    // Index 0 (the 20 m front edge) turns it across: 15 tan(30).
    Result plain = run("Lot --> roofGable(30) X.");
    EXPECT_NEAR(plain.model.bounds().max.y, 10.0 * tan_deg(30), 1e-5);
    Result idx = run("Lot --> roofGable(30, 0, 0, false, 0) comp(f) { all : F. }");
    EXPECT_EQ(idx.errors, 0) << idx.messages;
    EXPECT_NEAR(idx.model.bounds().max.y, 15.0 * tan_deg(30), 1e-5);
    EXPECT_EQ(count(idx.model, "F"), 5u);
    Result odd = run("Lot --> roofGable(30, 0, 0, false, 5) X.");  // 5 wraps to edge 1 (along the depth)
    EXPECT_NEAR(odd.model.bounds().max.y, 10.0 * tan_deg(30), 1e-5);
}

TEST(OpsRoof, ShedByHeightWithAnEdgeIndex) {
    // roofShed(byHeight, 4, 1): edge 1 (x = 20) stays at 0, the far side (x = 0) is 4 m up.
    Result r = run("Lot --> roofShed(byHeight, 4, 1) comp(f) { top : T. }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_NEAR(r.model.bounds().max.y, 4.0, 1e-5);
    ASSERT_EQ(count(r.model, "T"), 1u);
    const Leaf* t = nullptr;
    for (const Leaf& l : r.model.leaves)
        if (r.model.names[l.rule] == "T") t = &l;
    const TriMesh& m = r.model.meshes[std::size_t(t->mesh)];
    for (const glm::vec3& p : m.positions) EXPECT_NEAR(p.y, 4.0 * (20.0 - p.x) / 20.0, 1e-4);
    // roofShed(angle, index) wraps the index.
    Result w = run("Lot --> roofShed(10, -3) X.");  // -3 wraps to edge 1
    EXPECT_NEAR(w.model.bounds().max.y, 20.0 * tan_deg(10), 1e-5);
}

TEST(OpsRoof, PyramidAtTheCornersMean) {
    // By angle: the first triangle rises at the angle; the first edge is
    // 15 m from the centre.
    Result r = run("Lot --> roofPyramid(30) X.");
    EXPECT_NEAR(r.model.bounds().max.y, 15.0 * tan_deg(30), 1e-5);
}

TEST(OpsRoof, RidgeFollowsTheScopeX) {
    // The ridge along the scope's x (20 m): across the 30 m depth, 15 tan(30).
    Result r = run("Lot --> roofRidge(byAngle, 30) X.");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_NEAR(r.model.bounds().max.y, 15.0 * tan_deg(30), 1e-5);
    // Turned 90 degrees, across the 20 m width: 10 tan(30).
    Result t = run("Lot --> rotateScope(0, 90, 0) roofRidge(byAngle, 30) X.");
    EXPECT_NEAR(t.model.bounds().max.y, 10.0 * tan_deg(30), 1e-5);
    Result bad = run("Lot --> roofRidge(30) X.");
    EXPECT_GT(bad.errors, 0);
}

TEST(OpsRoof, ConcaveLots) {
    // The L's bars are 4 m wide: the hip ridges are 2 tan(30) up; one plane per edge.
    Result r = run("Lot --> roofHip(30) comp(f) { all : F. }", {l_lot()});
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_NEAR(r.model.bounds().max.y, 2.0 * tan_deg(30), 1e-5);
    EXPECT_EQ(count(r.model, "F"), 7u);
    Result g = run("Lot --> roofGable(30) X.", {l_lot()});
    EXPECT_EQ(g.errors, 0) << g.messages;
    EXPECT_NEAR(g.model.bounds().max.y, 2.0 * tan_deg(30), 1e-5);
    Result s = run("Lot --> roofShed(byHeight, 3) X.", {l_lot()});
    EXPECT_NEAR(s.model.bounds().max.y, 3.0, 1e-5);
}

TEST(OpsRoof, LotsWithHoles) {
    // A shed over the courtyard lot: the plane keeps the hole, with walls
    // inside it: bottom, plane, 3 outer walls (edge 0 stays at 0), 4 inner.
    Result s = run("Lot --> roofShed(byHeight, 4) comp(f) { all : F. }", {holed_lot()});
    EXPECT_EQ(s.errors, 0) << s.messages;
    EXPECT_EQ(count(s.model, "F"), 9u);
    EXPECT_NEAR(s.model.bounds().max.y, 4.0, 1e-5);
    // roofRidge too: two planes, each with part of the hole... (the hole
    // straddles the ridge at y = 4: each half has a notch, no hole).
    Result r = run("Lot --> roofRidge(byHeight, 4) X.", {holed_lot()});
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_NEAR(r.model.bounds().max.y, 4.0, 1e-5);
    // A hip roof rises from the courtyard's edges too (test_ops_roof_holes.cpp):
    // the ring is 3 m wide, the ridges 1.5 tan(30) up.
    Result h = run("Lot --> roofHip(30) X.", {holed_lot()});
    EXPECT_EQ(h.errors, 0);
    EXPECT_EQ(h.messages.find("warning"), std::string::npos) << h.messages;
    EXPECT_NEAR(h.model.bounds().max.y, 1.5 * tan_deg(30), 1e-5);
}

TEST(OpsRoof, EveryFaceOfTheShapeGetsARoof) {
    // The four walls of the mass as one shape: a 2 m pyramid on each.
    Result r = run("Lot --> extrude(6) comp(f) { side = S }\nS --> roofPyramid(byHeight, 2) comp(f) { all : F. }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r.model, "F"), 20u);
    const Box3 b = r.model.bounds();
    EXPECT_NEAR(b.min.x, -2.0, 1e-5);
    EXPECT_NEAR(b.max.x, 22.0, 1e-5);
    EXPECT_NEAR(b.max.z, 2.0, 1e-5);
}

TEST(OpsRoof, WrongArgumentsAreErrors) {
    EXPECT_GT(run("Lot --> roofHip(byWidth, 3) X.").errors, 0);
    EXPECT_GT(run("Lot --> roofHip(byAngle, 30, 1, true, 2) X.").errors, 0);  // 5 arguments
    EXPECT_GT(run("Lot --> roofGable(byAngle, 30, 1, 1, true, 2) X.").errors, 0);
    EXPECT_GT(run("Lot --> roofPyramid(byAngle, 30, 1) X.").errors, 0);
    EXPECT_GT(run("Lot --> roofShed(byHeight, 3, 0/0) X.").errors, 0);
    EXPECT_EQ(run("Lot --> roofShed(byHeight, 3, 2) X.").errors, 0);
}
