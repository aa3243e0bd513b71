// extrude, taper, footprint and envelope: the CGA reference's statements as
// hand-computed cases (scope sizes, face counts, world bounds).
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace proclod;

namespace {

using Result = test::Derived;

Result run(const std::string& src, std::vector<Lot> lots = {rectangle_lot(20, 30)}) {
    return test::derive_text(src, lots, {}, "extrude.cga");
}

std::vector<const Leaf*> leaves_named(const Model& m, const std::string& name) {
    std::vector<const Leaf*> out;
    for (const Leaf& l : m.leaves)
        if (m.names[l.rule] == name) out.push_back(&l);
    return out;
}

std::size_t count(const Model& m, const std::string& name) { return leaves_named(m, name).size(); }

Box3 leaf_box(const Model& m, const Leaf& l) {
    Box3 b;
    if (l.mesh < 0) return b;
    for (const glm::vec3& p : m.meshes[std::size_t(l.mesh)].positions) b.extend(vec3(l.transform * glm::vec4(p, 1.0f)));
    return b;
}

/// Leaves `Yes` and `No` count the shapes for which `cond` held.
std::string check(const std::string& cond) { return "Check --> case " + cond + " : Yes. else : No.\n"; }

Lot l_lot() {
    Lot lot;
    for (auto [x, y] : std::vector<std::pair<double, double>>{{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}})
        lot.polygon.outer.push_back(vec3(x, 0, -y));
    return lot;
}

bool near(double a, double b) { return std::fabs(a - b) < 1e-4; }

}  // namespace

TEST(OpsExtrude, ScopeFitsTheSolidWithYAlongTheNormal) {
    Result r = run("Lot --> extrude(10) Check\n" +
                   check("abs(scope.sx - 20) < 1e-6 && abs(scope.sy - 10) < 1e-6 && abs(scope.sz - 30) < 1e-6"));
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r.model, "Yes"), 1u) << r.messages;
    // Bottom, four sides, top.
    Result c = run("Lot --> extrude(10) comp(f) { all : F. }");
    EXPECT_EQ(count(c.model, "F"), 6u);
}

TEST(OpsExtrude, NegativeDistanceGivesANegativeScopeSy) {
    Result r = run("Lot --> extrude(-5) Check\n" + check("abs(scope.sy + 5) < 1e-6 && abs(scope.sx - 20) < 1e-6"));
    EXPECT_EQ(count(r.model, "Yes"), 1u) << r.messages;
    Result b = run("Lot --> extrude(-5) X.");
    const Box3 box = b.model.bounds();
    EXPECT_NEAR(box.min.y, -5.0, 1e-5);
    EXPECT_NEAR(box.max.y, 0.0, 1e-5);
    // The solid is turned outside out: its bottom (the lot) faces up, the top down.
    Result c = run("Lot --> extrude(-5) comp(f) { top : T. | bottom : B. | side : S. }");
    EXPECT_EQ(count(c.model, "T"), 1u);
    EXPECT_EQ(count(c.model, "B"), 1u);
    EXPECT_EQ(count(c.model, "S"), 4u);
    EXPECT_NEAR(leaf_box(c.model, *leaves_named(c.model, "B")[0]).min.y, -5.0, 1e-5);
}

TEST(OpsExtrude, EveryFaceAlongItsOwnNormal) {
    // The four walls of a 20 x 30 x 6 mass as one shape: each goes out 1 m
    // along its own normal (not along the first wall's), with its own
    // internal faces where neighbours meet at an angle: 4 prisms of 6 faces.
    Result r = run("Lot --> extrude(6) comp(f) { side = S }\nS --> extrude(1) comp(f) { all : F. }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r.model, "F"), 24u);
    const Box3 b = r.model.bounds();
    EXPECT_NEAR(b.min.x, -1.0, 1e-5);
    EXPECT_NEAR(b.max.x, 21.0, 1e-5);
    EXPECT_NEAR(b.min.z, -31.0, 1e-5);
    EXPECT_NEAR(b.max.z, 1.0, 1e-5);
    EXPECT_NEAR(b.max.y, 6.0, 1e-5);
}

TEST(OpsExtrude, VertexNormalsKeepTheFacesTogether) {
    // Along averaged vertex normals the corners move diagonally by 1 m
    // (1/sqrt 2 on x and z); no internal faces: 4 bottoms, 4 tops and the
    // 8 walls on the strip's two open borders.
    Result r = run("Lot --> extrude(6) comp(f) { side = S }\nS --> extrude(vertex.normal, 1) comp(f) { all : F. }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r.model, "F"), 16u);
    const double k = 1.0 / std::sqrt(2.0);
    const Box3 b = r.model.bounds();
    EXPECT_NEAR(b.min.x, -k, 1e-5);
    EXPECT_NEAR(b.max.x, 20.0 + k, 1e-5);
    EXPECT_NEAR(b.max.z, k, 1e-5);
}

TEST(OpsExtrude, WorldUpAndFlatTop) {
    // A facade extruded along the world's y rises 2 m above the 6 m mass.
    Result r = run("Lot --> extrude(6) comp(f) { front : F }\nF --> extrude(world.up, 2) X.");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_NEAR(r.model.bounds().max.y, 8.0, 1e-5);
    // A shed plane rising 30 tan(20) = 10.92 m: flatTop measures from the
    // lowest vertex, but reaches at least the highest.
    const double high = 30.0 * std::tan(20.0 * M_PI / 180.0);
    for (auto [d, top] : std::vector<std::pair<double, double>>{{0.0, high}, {2.0, high}, {15.0, 15.0}}) {
        Result f = run("Lot --> roofShed(20) comp(f) { top : T }\nT --> extrude(world.up.flatTop, " +
                       std::to_string(d) + ") comp(f) { all : F. }\n");
        EXPECT_EQ(f.errors, 0) << f.messages;
        EXPECT_NEAR(f.model.bounds().max.y, top, 1e-4) << d;
        EXPECT_NEAR(f.model.bounds().min.y, 0.0, 1e-4) << d;
        // Bottom, top, the wall on the low edge, two triangles at the sides;
        // at d = 0 the high edge does not move and makes no wall.
        EXPECT_EQ(count(f.model, "F"), d == 0.0 || d == 2.0 ? 5u : 6u) << d;
    }
    // A negative distance: the flat plane at the highest vertex - 20, at most the lowest.
    Result n = run("Lot --> roofShed(20) comp(f) { top : T }\nT --> extrude(world.up.flatTop, -20) X.");
    EXPECT_NEAR(n.model.bounds().min.y, high - 20.0, 1e-4);
}

TEST(OpsExtrude, TheScopeKeepsThePreviousXAxis) {
    // After rotateScope(0, 90, 0) the scope's x runs along the lot's depth;
    // extrude keeps it (the old x projected), so scope.sx is the 30 m depth.
    Result r = run("Lot --> rotateScope(0, 90, 0) extrude(3) Check\n" +
                   check("abs(scope.sx - 30) < 1e-6 && abs(scope.sz - 20) < 1e-6 && abs(scope.sy - 3) < 1e-6"));
    EXPECT_EQ(count(r.model, "Yes"), 1u) << r.messages;
}

TEST(OpsExtrude, SplitPiecesKeepTheirOrientation) {
    // Four 5 m pieces of the lot, each extruded: front is the +z face of
    // every piece (the street side at z = 0), right the +x face.
    Result r = run("Lot --> split(x) { 5 : P }*\nP --> extrude(3) comp(f) { front : Fr. | right : R. | all : O. }");
    ASSERT_EQ(count(r.model, "Fr"), 4u);
    ASSERT_EQ(count(r.model, "R"), 4u);
    for (const Leaf* l : leaves_named(r.model, "Fr")) {
        const Box3 b = leaf_box(r.model, *l);
        EXPECT_NEAR(b.min.z, 0.0, 1e-5);
        EXPECT_NEAR(b.max.z, 0.0, 1e-5);
        EXPECT_NEAR(b.size().x, 5.0, 1e-5);
    }
    for (const Leaf* l : leaves_named(r.model, "R")) EXPECT_NEAR(leaf_box(r.model, *l).size().z, 30.0, 1e-5);
}

TEST(OpsExtrude, SideFacesOfSplitFloorsStandUpright) {
    // Each floor's walls: y points up, so the 1 m strip at the bottom of a
    // wall (split(y)) sits at the floor's base, in every floor.
    Result r = run("Lot --> extrude(9) split(y) { 3 : F }*\nF --> comp(f) { side : W }\n"
                   "W --> split(y) { 1 : Low. | ~1 : Rest. }");
    const auto low = leaves_named(r.model, "Low");
    ASSERT_EQ(low.size(), 12u) << r.messages;
    int at[3] = {0, 0, 0};
    for (const Leaf* l : low) {
        const Box3 b = leaf_box(r.model, *l);
        EXPECT_NEAR(b.size().y, 1.0, 1e-5);
        const double base = b.min.y;
        ASSERT_TRUE(near(base, 0.0) || near(base, 3.0) || near(base, 6.0)) << base;
        ++at[int(std::lround(base / 3.0))];
    }
    EXPECT_EQ(at[0], 4);
    EXPECT_EQ(at[1], 4);
    EXPECT_EQ(at[2], 4);
    // And the wall's x runs along the bottom edge: split(x) of the front
    // wall in 5 m pieces gives 4 pieces 5 m wide.
    Result x = run("Lot --> extrude(9) split(y) { 3 : F }*\nF --> comp(f) { front : W }\nW --> split(x) { 5 : P. }*");
    ASSERT_EQ(count(x.model, "P"), 12u);
    for (const Leaf* l : leaves_named(x.model, "P")) EXPECT_NEAR(leaf_box(x.model, *l).size().x, 5.0, 1e-5);
}

TEST(OpsExtrude, TaperMakesAPyramidOverTheFirstFace) {
    // Apex 10 m above the centre of the 20 x 30 lot: bottom and 4 triangles.
    Result r = run("Lot --> taper(10) comp(f) { all : F. }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r.model, "F"), 5u);
    EXPECT_NEAR(r.model.bounds().max.y, 10.0, 1e-5);
    Result s = run("Lot --> taper(10) Check\n" + check("abs(scope.sy - 10) < 1e-6 && abs(scope.sx - 20) < 1e-6"));
    EXPECT_EQ(count(s.model, "Yes"), 1u) << s.messages;
    Result n = run("Lot --> taper(-4) Check\n" + check("abs(scope.sy + 4) < 1e-6"));
    EXPECT_EQ(count(n.model, "Yes"), 1u) << n.messages;
    Result nb = run("Lot --> taper(-4) X.");
    EXPECT_NEAR(nb.model.bounds().min.y, -4.0, 1e-5);
}

TEST(OpsExtrude, FootprintProjectsOntoTheScopeBase) {
    // The mass of an L lot projects to the L (64 m2) at the scope's y = 0.
    Result r = run("Lot --> extrude(5) footprint() comp(f) { all : F. }", {l_lot()});
    EXPECT_EQ(r.errors, 0) << r.messages;
    ASSERT_EQ(count(r.model, "F"), 1u);
    const Box3 b = r.model.bounds();
    EXPECT_NEAR(b.min.y, 0.0, 1e-5);
    EXPECT_NEAR(b.max.y, 0.0, 1e-5);
    EXPECT_NEAR(b.size().x, 10.0, 1e-5);
    // Its normal is the scope's y: extruding it again makes the mass.
    Result e = run("Lot --> extrude(5) footprint() extrude(2) X.", {l_lot()});
    EXPECT_NEAR(e.model.bounds().max.y, 2.0, 1e-5);
    Result s = run("Lot --> extrude(5) footprint() Check\n" + check("scope.sy == 0 && abs(scope.sx - 10) < 1e-6"),
                   {l_lot()});
    EXPECT_EQ(count(s.model, "Yes"), 1u) << s.messages;
}

TEST(OpsExtrude, EnvelopeSlopesFromTheStreetFront) {
    // The reference's example: envelope(normal, 50, 15, 30) on a 20 x 30
    // lot: a 15 m front wall, then a plane rising at 30 degrees; it stays
    // under 50 m, reaching 15 + 30 tan(30) = 32.32 m at the back.
    Result r = run("Lot --> envelope(normal, 50, 15, 30) comp(f) { all : F. }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_NEAR(r.model.bounds().max.y, 15.0 + 30.0 * std::tan(M_PI / 6), 1e-4);
    // Bottom, front wall, slope, back wall, two side walls.
    EXPECT_EQ(count(r.model, "F"), 6u);
    // Cut at 20 m: a flat top as well.
    Result c = run("Lot --> envelope(normal, 20, 15, 30) comp(f) { all : F. }");
    EXPECT_NEAR(c.model.bounds().max.y, 20.0, 1e-4);
    EXPECT_EQ(count(c.model, "F"), 7u);
    // Front and back slopes (back base 10, 45 degrees): they meet where
    // 15 + 0.577 d = 10 + (30 - d), at d = 15.85 m, 24.15 m high.
    Result fb = run("Lot --> envelope(normal, 50, 15, 30, 10, 45) X.");
    const double t = std::tan(M_PI / 6), d = 25.0 / (1.0 + t);
    EXPECT_NEAR(fb.model.bounds().max.y, 15.0 + t * d, 1e-3);
    Result bad = run("Lot --> envelope(normal, 50, 15) X.");
    EXPECT_GT(bad.errors, 0);
}
