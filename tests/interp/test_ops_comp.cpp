// comp: components, their order and scopes, selectors, operators (the CGA
// reference's comp page, hand computed).
#include "interp/ops.hpp"
#include "grammar/parser.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace proclod;

namespace {

using Result = test::Derived;

Result run(const std::string& src, std::vector<Lot> lots = {rectangle_lot(20, 30)}) {
    return test::derive_text(src, lots);
}

std::size_t count(const Result& r, const std::string& name) { return test::count_named(r.model, name); }

std::vector<const Leaf*> named(const Result& r, const std::string& name) { return test::leaves_named(r.model, name); }

Box3 box_of(const Result& r, const Leaf& l) {
    Box3 b;
    if (l.mesh < 0) return b;
    for (const glm::vec3& p : r.model.meshes[std::size_t(l.mesh)].positions) b.extend(vec3(l.transform * glm::vec4(p, 1.0f)));
    return b;
}

Lot l_lot() {
    Lot lot;
    for (auto [x, y] : std::vector<std::pair<double, double>>{{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}})
        lot.polygon.outer.push_back(vec3(x, 0, -y));
    lot.name = "L";
    return lot;
}

constexpr double kEps = 1e-4;

}  // namespace

// ---- components and their order -------------------------------------------------

TEST(CompOps, ComponentCountsOfABox) {
    // A 20 x 30 x 5 box: 6 faces, 12 edges, 24 face edges, 8 vertices, 24 face vertices.
    const char* rules[][2] = {{"f", "6"}, {"e", "12"}, {"fe", "24"}, {"v", "8"}, {"fv", "24"}, {"g", "1"}, {"m", "1"}, {"h", "0"}};
    for (auto& [kind, n] : rules) {
        Result r = run(std::string("Lot --> extrude(5) comp(") + kind + ") { all : X. }");
        EXPECT_EQ(r.errors, 0) << r.messages;
        EXPECT_EQ(count(r, "X"), std::size_t(std::stoi(n))) << kind;
    }
}

TEST(CompOps, HolesAreComponents) {
    Lot lot = rectangle_lot(10, 8);
    lot.polygon.holes.push_back({vec3(3, 0, -3), vec3(3, 0, -5), vec3(7, 0, -5), vec3(7, 0, -3)});
    Result r = run("Lot --> comp(h) { all : s('1, '1, 0) H }\nH --> case abs(scope.sx - 4) < 1e-6 && abs(scope.sy - 2) < 1e-6 : Ok. else : Bad.",
                   {lot});
    EXPECT_EQ(count(r, "Ok"), 1u) << r.messages;
    EXPECT_EQ(count(r, "Bad"), 0u);
}

TEST(CompOps, CompAttributesPerSelector) {
    // The comp attribute page: one front shape, the 3 other sides with index
    // 0, 1, 2 of total 3, and one 'all' shape of total 1.
    Result r = run(
        "Lot --> extrude(5) comp(f) { front : F | side : S | all = A }\n"
        "F --> case comp.sel == \"front\" && comp.index == 0 && comp.total == 1 : FOk. else : Bad.\n"
        "S --> case comp.sel == \"side\" && comp.total == 3 : S(comp.index) else : Bad.\n"
        "S(i) --> case i == 0 : S0. case i == 1 : S1. case i == 2 : S2. else : Bad.\n"
        "A --> case comp.sel == \"all\" && comp.index == 0 && comp.total == 1 : AOk. else : Bad.");
    EXPECT_EQ(count(r, "FOk"), 1u) << r.messages;
    EXPECT_EQ(count(r, "S0") + count(r, "S1") + count(r, "S2"), 3u);
    EXPECT_EQ(count(r, "S1"), 1u);
    EXPECT_EQ(count(r, "AOk"), 1u);
    EXPECT_EQ(count(r, "Bad"), 0u);
    // The merged 'all' shape holds top and bottom: 4 triangles.
    auto a = named(r, "AOk");
    ASSERT_EQ(a.size(), 1u);
    EXPECT_EQ(r.model.meshes[std::size_t(a[0]->mesh)].triangle_count(), 4u);
}

TEST(CompOps, IndexSelection) {
    // comp(f) { 0 : ... | 2 : ... } on an extruded box: face 0 is the bottom
    // (extrude's order: bottom, the sides in lot-edge order, top), 2 the second side.
    // The bottom runs the lot's loop backwards from its first vertex: its first edge is 30 long.
    Result r = run("Lot --> extrude(5) comp(f) { 0 : B | 2 : S | 5 : T }\n"
                   "B --> case abs(scope.sx - 30) < 1e-6 && abs(scope.sy - 20) < 1e-6 : BOk. else : Bad.\n"
                   "S --> case abs(scope.sx - 30) < 1e-6 && abs(scope.sy - 5) < 1e-6 : SOk. else : Bad.\n"
                   "T --> case abs(scope.sx - 20) < 1e-6 && abs(scope.sy - 30) < 1e-6 : TOk. else : Bad.");
    EXPECT_EQ(count(r, "BOk"), 1u) << r.messages;
    EXPECT_EQ(count(r, "SOk"), 1u);
    EXPECT_EQ(count(r, "TOk"), 1u);
    EXPECT_EQ(count(r, "Bad"), 0u);
}

// ---- component scopes ---------------------------------------------------------------

TEST(CompOps, EdgeScopesAreOneDimensional) {
    // Each edge: sx its length, sy = sz = 0; 4 edges of each length 5, 20 and 30.
    Result r = run("Lot --> extrude(5) comp(e) { all : E }\n"
                   "E --> case scope.sy != 0 || scope.sz != 0 : Bad. case abs(scope.sx - 5) < 1e-6 : H. "
                   "case abs(scope.sx - 20) < 1e-6 : W. case abs(scope.sx - 30) < 1e-6 : D. else : Bad.");
    EXPECT_EQ(count(r, "H"), 4u) << r.messages;
    EXPECT_EQ(count(r, "W"), 4u);
    EXPECT_EQ(count(r, "D"), 4u);
    EXPECT_EQ(count(r, "Bad"), 0u);
}

TEST(CompOps, EdgeAxesFollowTheEdgeAndTheFaceNormals) {
    // On the flat lot, edge 0 runs from (0,0,0) along +x; z is the face
    // normal (up), y = z x x = -z world. A unit cube in that scope.
    Result r = run("Lot --> comp(e) { 0 : s('1, 1, 1) primitiveCube() X. }");
    auto x = named(r, "X");
    ASSERT_EQ(x.size(), 1u) << r.messages;
    Box3 b = box_of(r, *x[0]);
    EXPECT_NEAR(b.min.x, 0, kEps);
    EXPECT_NEAR(b.max.x, 20, kEps);
    EXPECT_NEAR(b.min.y, 0, kEps);
    EXPECT_NEAR(b.max.y, 1, kEps);
    EXPECT_NEAR(b.min.z, -1, kEps);
    EXPECT_NEAR(b.max.z, 0, kEps);
}

TEST(CompOps, FaceEdgeAxesPointOutOfTheFace) {
    // Face edge 0: x along the edge, y the face normal (up), z out of the face (+z world).
    Result r = run("Lot --> comp(fe) { 0 : s('1, 1, 1) primitiveCube() X. }");
    auto x = named(r, "X");
    ASSERT_EQ(x.size(), 1u) << r.messages;
    Box3 b = box_of(r, *x[0]);
    EXPECT_NEAR(b.min.x, 0, kEps);
    EXPECT_NEAR(b.max.x, 20, kEps);
    EXPECT_NEAR(b.max.y, 1, kEps);
    EXPECT_NEAR(b.min.z, 0, kEps);
    EXPECT_NEAR(b.max.z, 1, kEps);
}

TEST(CompOps, VertexScopesHaveZeroSizeAtTheVertex) {
    Result r = run("Lot --> comp(v) { all : V }\n"
                   "V --> case scope.sx == 0 && scope.sy == 0 && scope.sz == 0 : s(1, 1, 1) primitiveCube() Ok. else : Bad.");
    auto v = named(r, "Ok");
    ASSERT_EQ(v.size(), 4u) << r.messages;
    // Vertex order: first met walking the lot loop: (0,0,0), (20,0,0), (20,0,-30), (0,0,-30).
    const vec3 corners[] = {vec3(0, 0, 0), vec3(20, 0, 0), vec3(20, 0, -30), vec3(0, 0, -30)};
    for (int i = 0; i < 4; ++i) {
        Box3 b = box_of(r, *v[std::size_t(i)]);
        // The cube's corner at the pivot: the vertex lies on its box's surface corners.
        bool at_corner = false;
        for (int c = 0; c < 8; ++c) {
            vec3 q((c & 1) ? b.max.x : b.min.x, (c & 2) ? b.max.y : b.min.y, (c & 4) ? b.max.z : b.min.z);
            at_corner |= glm::length(q - corners[i]) < 1e-3;
        }
        EXPECT_TRUE(at_corner) << i;
    }
}

TEST(CompOps, FaceVertexAxes) {
    // Face vertex 1 of the lot, (20,0,0): tangent (1,0,-1)/sqrt2, y up, z out of the face.
    Result r = run("Lot --> comp(fv) { 1 : s(1, 1, 1) primitiveCube() X. }");
    auto x = named(r, "X");
    ASSERT_EQ(x.size(), 1u) << r.messages;
    Box3 b = box_of(r, *x[0]);
    const double h = std::sqrt(0.5);
    EXPECT_NEAR(b.min.y, 0, kEps);
    EXPECT_NEAR(b.max.y, 1, kEps);
    // x = (h, 0, -h), z = x cross y = (h, 0, h): the cube spans x in [20, 20 + 2h], z in [-h, h].
    EXPECT_NEAR(b.min.x, 20, kEps);
    EXPECT_NEAR(b.max.x, 20 + 2 * h, kEps);
    EXPECT_NEAR(b.min.z, -h, kEps);
    EXPECT_NEAR(b.max.z, h, kEps);
}

TEST(CompOps, FaceScopeZUpAndNoAlign) {
    // zUp: the right face's scope is 30 x 5 x 0; noAlign keeps the mass's
    // orientation: 0 x 5 x 30.
    Result r = run("Lot --> extrude(5) comp(f) { right : A } comp(f, noAlign) { right : B }\n"
                   "A --> case abs(scope.sx - 30) < 1e-6 && abs(scope.sy - 5) < 1e-6 && scope.sz == 0 : AOk. else : Bad.\n"
                   "B --> case abs(scope.sx) < 1e-6 && abs(scope.sy - 5) < 1e-6 && abs(scope.sz - 30) < 1e-6 : BOk. else : Bad.");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r, "AOk"), 1u) << r.messages;
    EXPECT_EQ(count(r, "BOk"), 1u);
    EXPECT_EQ(count(r, "Bad"), 0u);
}

// ---- selectors ----------------------------------------------------------------------------

TEST(CompOps, SelectorClassesOnABox) {
    Result r = run("Lot --> extrude(5) comp(f) { horizontal : H | vertical : V }\n"
                   "Lot2 --> extrude(5) comp(f) { side : S | top : T | bottom : B }");
    EXPECT_EQ(count(r, "H"), 2u);
    EXPECT_EQ(count(r, "V"), 4u);
    Result r2 = run("Lot --> extrude(5) comp(f) { side : S | top : T | bottom : B }");
    EXPECT_EQ(count(r2, "S"), 4u);
    EXPECT_EQ(count(r2, "T"), 1u);
    EXPECT_EQ(count(r2, "B"), 1u);
    Result r3 = run("Lot --> extrude(5) comp(f) { front : F | back : K | left : L | right : R | world.up : U | world.down : D }");
    for (const char* n : {"F", "K", "L", "R", "U", "D"}) EXPECT_EQ(count(r3, n), 1u) << n;
}

TEST(CompOps, AngleClassesInTheScopeFrame) {
    // rotateScope turns the scope, not the geometry: with the scope's y along
    // world x, the left and right walls are the horizontal ones.
    Result r = run("Lot --> extrude(5) rotateScope(0, 0, 90) comp(f) { horizontal : H | world.up : U | all : O }\n"
                   "H --> case abs(scope.sx - 30) < 1e-6 || abs(scope.sy - 30) < 1e-6 : HOk. else : Bad.");
    EXPECT_EQ(count(r, "HOk"), 2u) << r.messages;
    EXPECT_EQ(count(r, "U"), 1u);
    EXPECT_EQ(count(r, "O"), 3u);
}

TEST(CompOps, RoofPlanesAreAslantAndSide) {
    // A 30 degree hip roof: its planes' normals are 60 degrees above the
    // xz-plane: aslant (]11.25, 78.75]), not horizontal, so 'side' takes them.
    Result r = run("Lot --> roofHip(30) comp(f) { aslant : A | all : O }\nLot2 --> X.");
    EXPECT_EQ(count(r, "A"), 4u) << r.messages;
    Result r2 = run("Lot --> roofHip(30) comp(f) { side : S | all : O }");
    EXPECT_EQ(count(r2, "S"), 4u);
    // At 80 degrees the planes' normals are 10 degrees above the xz-plane: vertical.
    Result r3 = run("Lot --> roofHip(80) comp(f) { vertical : V | aslant : A | all : O }");
    EXPECT_EQ(count(r3, "V"), 4u) << r3.messages;
    // Turned inside out, the planes face down: nutant.
    Result r4 = run("Lot --> roofHip(30) reverseNormals() comp(f) { nutant : N | all : O }");
    EXPECT_EQ(count(r4, "N"), 4u);
}

TEST(CompOps, LogicalSelectors) {
    // top || front = one shape of the two faces; the rest one by one.
    Result r = run("Lot --> extrude(5) comp(f) { top || front = X | all : Y }");
    ASSERT_EQ(count(r, "X"), 1u);
    EXPECT_EQ(r.model.meshes[std::size_t(named(r, "X")[0]->mesh)].triangle_count(), 4u);
    EXPECT_EQ(count(r, "Y"), 4u);
    // An expression reading the component: areas 600 (top, bottom), 100 and 150 (sides).
    Result r2 = run("Lot --> extrude(5) comp(f) { geometry.area() > 120 && !bottom : Big | all : Small }");
    EXPECT_EQ(count(r2, "Big"), 3u) << r2.messages;  // top and the two 30 m sides
    EXPECT_EQ(count(r2, "Small"), 3u);
    // A user function as a selector.
    Result r3 = run("three = geometry.nVertices == 3\nLot --> roofGable(30) comp(f) { three : T | all : O }");
    EXPECT_EQ(count(r3, "T"), 2u) << r3.messages;  // the two gable triangles
}

TEST(CompOps, InsideAndBorder) {
    // A closed box has no border; a lone face is all border.
    Result r = run("Lot --> extrude(5) comp(f) { inside : I | border : B }");
    EXPECT_EQ(count(r, "I"), 6u);
    Result r2 = run("Lot --> comp(f) { inside : I | border : B } comp(e) { border : EB | inside : EI } comp(v) { border : VB }");
    EXPECT_EQ(count(r2, "B"), 1u);
    EXPECT_EQ(count(r2, "EB"), 4u);
    EXPECT_EQ(count(r2, "VB"), 4u);
    // An open box (no top): the sides and the bottom border the opening.
    Result r3 = run("Lot --> extrude(5) comp(f) { top : NIL | all = Open }\nOpen --> comp(f) { border : B | inside : I } comp(e) { border : EB }");
    EXPECT_EQ(count(r3, "B"), 4u);
    EXPECT_EQ(count(r3, "I"), 1u);
    EXPECT_EQ(count(r3, "EB"), 4u);
}

TEST(CompOps, ConnectingOperator) {
    // The L-shaped mass: its two back faces (normals -z) are apart, its six sides form one ring.
    Result r = run("Lot --> extrude(5) comp(f) { back =: B | side =: S | all = A }\n"
                   "B --> case comp.total == 2 : B(comp.index) else : Bad.\nB(i) --> X.",
                   {l_lot()});
    EXPECT_EQ(count(r, "X"), 2u) << r.messages;
    // The other sides without the two back faces: front, right, left in one
    // run and the inner right face alone.
    EXPECT_EQ(count(r, "S"), 2u);
    EXPECT_EQ(count(r, "A"), 1u);
    EXPECT_EQ(count(r, "Bad"), 0u);
    Result r2 = run("Lot --> extrude(5) comp(f) { side || top =: X }", {l_lot()});
    EXPECT_EQ(count(r2, "X"), 1u);
    // Edges connect through shared vertices: the lot's 6 edges are one loop.
    Result r3 = run("Lot --> comp(e) { all =: E }", {l_lot()});
    EXPECT_EQ(count(r3, "E"), 1u);
}

TEST(CompOps, ConnectingOperatorParsesAndPrints) {
    Diagnostics d;
    auto f = parse_source("Lot --> comp(f) { front =: X | all = Y | top : Z }\n", "t.cga", d);
    ASSERT_TRUE(f);
    EXPECT_EQ(d.error_count(), 0);
    const std::string text = print_file(*f);
    EXPECT_NE(text.find("front =: X"), std::string::npos) << text;
    EXPECT_NE(text.find("all = Y"), std::string::npos) << text;
    EXPECT_NE(text.find("top : Z"), std::string::npos) << text;
}

TEST(CompOps, StreetSelectors) {
    // Without street widths, street.* is object.*: the lot's first edge is its front.
    Result r = run("Lot --> extrude(5) comp(f) { street.front : F | street.back : K | street.side : S | all : O }\n"
                   "F --> case abs(scope.sx - 20) < 1e-6 : FOk. else : Bad.");
    EXPECT_EQ(count(r, "FOk"), 1u) << r.messages;
    EXPECT_EQ(count(r, "K"), 1u);
    EXPECT_EQ(count(r, "S"), 2u);
    // With a street only on edge 2 (the far side, outward -z), that face is the front.
    Lot lot = rectangle_lot(20, 30);
    lot.attributes["streetWidth"] = "[0, 0, 8, 0]";
    Result r2 = run("Lot --> extrude(5) comp(f) { street.front : F | street.back : K | street.right : R | all : O }\n"
                    "F --> case scope.sx > 19 : FOk. else : Bad.\n"
                    "R --> case abs(scope.sx - 30) < 1e-6 : R2. else : Bad.",
                    {lot});
    EXPECT_EQ(count(r2, "FOk"), 1u) << r2.messages;
    EXPECT_EQ(count(r2, "K"), 1u);
    EXPECT_EQ(count(r2, "R2"), 1u);
    // The street front faces -z: world.north.
    Result r3 = run("Lot --> extrude(5) comp(f) { street.front && world.north : F | all : O }", {lot});
    EXPECT_EQ(count(r3, "F"), 1u);
}

TEST(CompOps, ObjectSelectorsUseTheInitialShapesFrame) {
    // After the scope is turned, object.front is still the lot's first edge's face.
    Result r = run("Lot --> extrude(5) rotateScope(0, 90, 0) comp(f) { object.front : F | front : G | all : O }\n"
                   "F --> case abs(scope.sx - 20) < 1e-6 : FOk. else : Bad.");
    EXPECT_EQ(count(r, "FOk"), 1u) << r.messages;
    EXPECT_EQ(count(r, "G"), 1u);
}

TEST(CompOps, RoofEdges) {
    // A hip roof on a 20 x 30 lot: 4 eaves, 4 hips, 1 ridge.
    Result r = run("Lot --> roofHip(30) comp(e) { eave : E | hip : H | ridge : R | valley : V | all : O }");
    EXPECT_EQ(count(r, "E"), 4u) << r.messages;
    EXPECT_EQ(count(r, "H"), 4u);
    EXPECT_EQ(count(r, "R"), 1u);
    EXPECT_EQ(count(r, "V"), 0u);
    // The L-shaped hip roof has one valley at its inner corner.
    Result r2 = run("Lot --> roofHip(30) comp(e) { eave : E | valley : V | all : O }", {l_lot()});
    EXPECT_EQ(count(r2, "E"), 6u) << r2.messages;
    EXPECT_EQ(count(r2, "V"), 1u);
}

TEST(CompOps, RoofEdgesPointUpwards) {
    // Hips run from the eave corners up to the ridge (5.77 m high on the
    // 30 degree roof): a 1 m cube at each hip's pivot sits at the bottom.
    Result r = run("Lot --> roofHip(30) comp(e) { hip : s(1, 0.1, 0.1) primitiveCube() H. | eave : s(1, 0.1, 0.1) primitiveCube() E. }");
    auto hips = named(r, "H");
    ASSERT_EQ(hips.size(), 4u) << r.messages;
    for (const Leaf* l : hips) EXPECT_LT(box_of(r, *l).min.y, 0.2);
    // Eaves run anti-clockwise around the roof seen from above: the first
    // eave of the lot's loop starts at (0, 0, 0) and runs along +x.
    bool along_x = false;
    for (const Leaf* l : named(r, "E")) {
        Box3 b = box_of(r, *l);
        along_x |= std::fabs(b.min.x) < 1e-3 && std::fabs(b.max.x - 1) < 1e-3 && b.max.z > -0.2;
    }
    EXPECT_TRUE(along_x);
}

TEST(CompOps, TagQueries) {
    EXPECT_TRUE(interp::tag_query_matches("Facade", "Facade.Front"));
    EXPECT_TRUE(interp::tag_query_matches("Facade.Front", "Facade.Front"));
    EXPECT_FALSE(interp::tag_query_matches("Facade.Front", "Facade"));
    EXPECT_FALSE(interp::tag_query_matches("Fac", "Facade"));
    EXPECT_TRUE(interp::tag_query_matches("?.Front", "Facade.Front"));
    EXPECT_FALSE(interp::tag_query_matches("?.Front", "Facade.TypeA.Front"));
    EXPECT_TRUE(interp::tag_query_matches("Facade.*.Left", "Facade.TypeA.Side.Left"));
    EXPECT_FALSE(interp::tag_query_matches("Facade.*.Left", "Facade.Left"));
    EXPECT_TRUE(interp::tag_query_matches("envelope.side", "envelope.side.slope"));
    // extrude tags its faces: isTagged selects its top, and a prefix its sides.
    Result r = run("Lot --> extrude(5) comp(f) { isTagged(\"extrude.top\") : T | isTagged(\"extrude.side\") : S | all : O }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r, "T"), 1u);
    EXPECT_EQ(count(r, "S"), 4u);
    EXPECT_EQ(count(r, "O"), 1u);
    // Untagged geometry (a lot): isTagged selects nothing.
    Result lot = run("Lot --> comp(f) { isTagged(\"extrude.top\") : T | all : O }");
    EXPECT_EQ(count(lot, "T"), 0u);
    EXPECT_EQ(count(lot, "O"), 1u);
}

TEST(CompOps, SelectorsThatCanNeverMatchWarn) {
    Result r = run("Lot --> extrude(5) comp(f) { top && bottom : X. | eave : Y. | horizontal && vertical : Z. | all : O. }");
    EXPECT_EQ(r.errors, 0);
    EXPECT_GE(r.warnings, 3) << r.messages;
    EXPECT_NE(r.messages.find("test.cga:1:30: warning: comp selector 'top && bottom' can never match"), std::string::npos)
        << r.messages;
    EXPECT_NE(r.messages.find("eave, hip, valley and ridge select edges of comp(e) only"), std::string::npos);
    // Satisfiable ones do not warn.
    Result ok = run("Lot --> extrude(5) comp(f) { top || front : X. | !side : Y. | side && !horizontal : Z. | all : O. }");
    EXPECT_EQ(ok.warnings, 0) << ok.messages;
    Result e = run("Lot --> roofHip(30) comp(e) { eave : X. | ridge || hip : Y. }");
    EXPECT_EQ(e.warnings, 0) << e.messages;
}

TEST(CompOps, UnknownComponentIsAnError) {
    Result r = run("Lot --> comp(q) { all : X. }");
    EXPECT_GE(r.errors, 1);
    EXPECT_NE(r.messages.find("test.cga:1:14: error"), std::string::npos) << r.messages;
}
