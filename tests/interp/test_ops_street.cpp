// street.* selectors of comp and setback: the initial shape's street edges
// (Lot::street_edges; a W x D rectangle's first edge; a streetWidth
// attribute), classified as the CGA reference's comp and setback pages say
// (front adjacent to a street, back opposite, left and right in between,
// side both), hand computed.
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace proclod;

namespace {

using Result = test::Derived;

Result run(const std::string& src, std::vector<Lot> lots = {rectangle_lot(20, 30)}) {
    return test::derive_text(src, lots);
}

std::vector<const Leaf*> named(const Result& r, const std::string& name) { return test::leaves_named(r.model, name); }

Box3 box_of(const Result& r, const Leaf& l) {
    Box3 b;
    if (l.mesh < 0) return b;
    for (const glm::vec3& p : r.model.meshes[std::size_t(l.mesh)].positions) b.extend(vec3(l.transform * glm::vec4(p, 1.0f)));
    return b;
}

/// The one leaf named `name`'s box (fails when there is not exactly one).
Box3 only(const Result& r, const std::string& name) {
    const auto v = named(r, name);
    EXPECT_EQ(v.size(), 1u) << name << "\n" << r.messages;
    return v.size() == 1 ? box_of(r, *v[0]) : Box3{};
}

constexpr double kEps = 1e-4;
const char* kFaces = "Lot --> extrude(5) comp(f) { street.front : F | street.back : K | street.left : L | street.right : R | all : O }\n";

}  // namespace

TEST(StreetSelectors, RectangleLotsFaceTheStreetWithTheirFirstEdge) {
    // --lot 20x30: edge 0 runs from the origin along +x, the lot on its -z
    // side; its face (outward +z) is the front, the far face back, -x left
    // and +x right (seen from the street, looking into the lot).
    ASSERT_EQ(rectangle_lot(20, 30).street_edges, std::vector<int>{0});
    Result r = run(kFaces);
    EXPECT_EQ(r.errors, 0) << r.messages;
    const Box3 f = only(r, "F"), k = only(r, "K"), l = only(r, "L"), rt = only(r, "R");
    EXPECT_NEAR(f.min.z, 0.0, kEps);
    EXPECT_NEAR(f.max.z, 0.0, kEps);
    EXPECT_NEAR(f.max.x - f.min.x, 20.0, kEps);
    EXPECT_NEAR(k.min.z, -30.0, kEps);
    EXPECT_NEAR(l.max.x, 0.0, kEps);
    EXPECT_NEAR(l.max.z - l.min.z, 30.0, kEps);
    EXPECT_NEAR(rt.min.x, 20.0, kEps);
    EXPECT_EQ(named(r, "O").size(), 2u);  // top and bottom are no street class
}

TEST(StreetSelectors, AStreetOnAnotherEdgeTurnsTheClasses) {
    // The street along edge 1 ((20,0,0) -> (20,0,-30), outward +x): the +x
    // face is the front, -x the back; looking west into the lot, the +z face
    // (edge 0) is on the left, the -z face on the right.
    Lot lot = rectangle_lot(20, 30);
    lot.street_edges = {1};
    Result r = run(kFaces, {lot});
    const Box3 f = only(r, "F"), k = only(r, "K"), l = only(r, "L"), rt = only(r, "R");
    EXPECT_NEAR(f.min.x, 20.0, kEps);
    EXPECT_NEAR(f.max.z - f.min.z, 30.0, kEps);
    EXPECT_NEAR(k.max.x, 0.0, kEps);
    EXPECT_NEAR(l.min.z, 0.0, kEps);
    EXPECT_NEAR(rt.max.z, -30.0, kEps);
    // street.side is left and right.
    Result s = run("Lot --> extrude(5) comp(f) { street.side : S | all : O }", {lot});
    ASSERT_EQ(named(s, "S").size(), 2u);
    for (const Leaf* leaf : named(s, "S")) EXPECT_NEAR(box_of(s, *leaf).max.x - box_of(s, *leaf).min.x, 20.0, kEps);
}

TEST(StreetSelectors, ACornerLotHasTwoFronts) {
    // A square corner lot, streets on edges 0 (+z) and 1 (+x): both faces
    // are front; the street frame (the edges' normals weighted by their
    // lengths) faces +x+z, so -x and -z are 45 degrees from its opposite: back.
    Lot lot = rectangle_lot(20, 20);
    lot.street_edges = {0, 1};
    Result r = run(kFaces, {lot});
    EXPECT_EQ(named(r, "F").size(), 2u) << r.messages;
    EXPECT_EQ(named(r, "K").size(), 2u);
    EXPECT_EQ(named(r, "L").size() + named(r, "R").size(), 0u);
    // 20 x 30: the frame is (30, 0, 20) / |.|, 33.7 degrees from +x: the -x
    // face is 33.7 degrees from its opposite (back), the -z face 56.3 (a
    // side: looking into the lot, against the frame, it is on the right).
    Lot deep = rectangle_lot(20, 30);
    deep.street_edges = {0, 1};
    Result d = run(kFaces, {deep});
    EXPECT_EQ(named(d, "F").size(), 2u) << d.messages;
    EXPECT_NEAR(only(d, "K").max.x, 0.0, kEps);
    EXPECT_NEAR(only(d, "R").max.z, -30.0, kEps);
    EXPECT_TRUE(named(d, "L").empty());
}

TEST(StreetSelectors, SplitPiecesKeepTheirStreetFront) {
    // After extrude and split(y) every floor's face over the street edge is
    // its front: 3 floors, 3 fronts, each 20 wide and 4 high.
    Result r = run("Lot --> extrude(12) split(y) { 4 : Floor }*\n"
                   "Floor --> comp(f) { street.front : F | all : O }");
    const auto f = named(r, "F");
    ASSERT_EQ(f.size(), 3u) << r.messages;
    for (const Leaf* leaf : f) {
        const Box3 b = box_of(r, *leaf);
        EXPECT_NEAR(b.max.x - b.min.x, 20.0, kEps);
        EXPECT_NEAR(b.max.y - b.min.y, 4.0, kEps);
        EXPECT_NEAR(b.max.z, 0.0, kEps);
    }
}

TEST(StreetSelectors, SetbackOnStreetFront) {
    // The setback page's example: setback(5) { street.front = Garden |
    // remainder : Building } on a 20 x 30 lot: a 20 x 5 garden along the
    // street edge and a 20 x 25 building lot behind it.
    Result r = run("Lot --> setback(5) { street.front = Garden | remainder : Building }\n"
                   "Garden --> color(\"#00ff00\")\n"
                   "Building --> offset(-3, inside) extrude(world.up, 10)");
    EXPECT_EQ(r.errors, 0) << r.messages;
    const Box3 g = only(r, "Garden");
    EXPECT_NEAR(g.max.z, 0.0, kEps);
    EXPECT_NEAR(g.min.z, -5.0, kEps);
    EXPECT_NEAR(g.max.x - g.min.x, 20.0, kEps);
    const Box3 b = only(r, "Building");
    EXPECT_NEAR(b.max.z, -8.0, kEps);  // 5 m garden, then the 3 m offset
    EXPECT_NEAR(b.min.z, -27.0, kEps);
    EXPECT_NEAR(b.max.x - b.min.x, 14.0, kEps);
    EXPECT_NEAR(b.max.y, 10.0, kEps);
    // The street on edge 1: the garden runs along x = 20, the whole depth.
    Lot lot = rectangle_lot(20, 30);
    lot.street_edges = {1};
    Result r1 = run("Lot --> setback(5) { street.front = Garden | remainder : Building }", {lot});
    const Box3 g1 = only(r1, "Garden");
    EXPECT_NEAR(g1.min.x, 15.0, kEps);
    EXPECT_NEAR(g1.max.z - g1.min.z, 30.0, kEps);
    // street.side: the two edges in between, 2 m each.
    Result r2 = run("Lot --> setback(2) { street.side = Side | remainder : Rest }");
    const Box3 s = only(r2, "Side");
    EXPECT_NEAR(s.max.x - s.min.x, 20.0, kEps);
    const Box3 rest = only(r2, "Rest");
    EXPECT_NEAR(rest.min.x, 2.0, kEps);
    EXPECT_NEAR(rest.max.x, 18.0, kEps);
    EXPECT_NEAR(rest.max.z - rest.min.z, 30.0, kEps);
}

TEST(StreetSelectors, LogicalSetbackSelectorsReadTheStreetEdges) {
    // !street.front on the 20 x 30 lot whose street is edge 1 (x = 20): the
    // three other edges are set back by 2, the rest is x 2..20, z -2..-28.
    Lot lot = rectangle_lot(20, 30);
    lot.street_edges = {1};
    Result r = run("Lot --> setback(2) { !street.front = Back | remainder : Rest }", {lot});
    const Box3 rest = only(r, "Rest");
    EXPECT_NEAR(rest.min.x, 2.0, kEps);
    EXPECT_NEAR(rest.max.x, 20.0, kEps);
    EXPECT_NEAR(rest.max.z, -2.0, kEps);
    EXPECT_NEAR(rest.min.z, -28.0, kEps);
}

TEST(StreetSelectors, EdgesOfTheLot) {
    // comp(e) on the lot: the edge along the street is the front, 20 long.
    Lot lot = rectangle_lot(20, 30);
    lot.street_edges = {2};  // (20,0,-30) -> (0,0,-30), outward -z
    Result r = run("Lot --> comp(e) { street.front : F | street.back : K | street.side : S | all : O }\n"
                   "F --> case abs(scope.sx - 20) < 1e-6 : FOk. else : Bad.",
                   {lot});
    ASSERT_EQ(named(r, "FOk").size(), 1u) << r.messages;
    EXPECT_EQ(named(r, "K").size(), 1u);
    EXPECT_EQ(named(r, "S").size(), 2u);
}

TEST(StreetSelectors, WithoutStreetEdgesTheyAreObjectSelectors) {
    // No street edges and no streetWidth: street.* is object.* (the comp page).
    Lot lot = rectangle_lot(20, 30);
    lot.street_edges.clear();
    Result r = run("Lot --> extrude(5) rotateScope(0, 90, 0) comp(f) { street.front : F | street.left : L | all : O }", {lot});
    EXPECT_NEAR(only(r, "F").max.z, 0.0, kEps);
    EXPECT_NEAR(only(r, "L").max.x, 0.0, kEps);
    // setback too, in the object frame.
    Result s = run("Lot --> rotateScope(0, 90, 0) setback(5) { street.front = G | remainder : B }", {lot});
    EXPECT_NEAR(only(s, "G").min.z, -5.0, kEps);
}

TEST(StreetSelectors, StreetWidthAttributeTakesPrecedence) {
    // CityEngine's streetWidth attribute map (one width per edge): edge 3
    // ((0,0,-30) -> origin, outward -x) is the street.
    Lot lot = rectangle_lot(20, 30);
    lot.attributes["streetWidth"] = "[0, 0, 0, 12]";
    Result r = run(kFaces, {lot});
    EXPECT_NEAR(only(r, "F").max.x, 0.0, kEps);
    EXPECT_NEAR(only(r, "K").min.x, 20.0, kEps);
}
