// The polygon operations on hand-computed cases: offset (inset and border
// faces), setback with per-edge distances, setbackPerEdge, setbackToArea,
// shapeL/U/O on irregular lots, innerRectangle(edge), splitArea, and the
// clean-up operations (convexify, deleteHoles, cleanupGeometry, rectify,
// reduceGeometry, resetGeometry).
#include "test_support.hpp"
#include "grammar/parser.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <algorithm>
#include <cmath>

using namespace proclod;

namespace {

test::Derived run(const std::string& src, std::vector<Lot> lots = {rectangle_lot(20, 30)}) {
    return test::derive_text(src, lots, {}, "polygon.cga");
}

std::vector<const Leaf*> leaves_named(const Model& m, const std::string& name) {
    std::vector<const Leaf*> out;
    for (const Leaf& l : m.leaves)
        if (m.names[l.rule] == name) out.push_back(&l);
    return out;
}

/// Area of a leaf's triangles, in world space.
double leaf_area(const Model& m, const Leaf& l) {
    if (l.mesh < 0) return 0.0;
    const TriMesh& t = m.meshes[std::size_t(l.mesh)];
    auto at = [&](std::uint32_t i) { return vec3(l.transform * glm::vec4(t.positions[i], 1.0f)); };
    double a = 0.0;
    for (std::size_t k = 0; k + 2 < t.indices.size(); k += 3)
        a += 0.5 * glm::length(glm::cross(at(t.indices[k + 1]) - at(t.indices[k]), at(t.indices[k + 2]) - at(t.indices[k])));
    return a;
}

std::vector<double> areas(const Model& m, const std::string& name) {
    std::vector<double> out;
    for (const Leaf* l : leaves_named(m, name)) out.push_back(leaf_area(m, *l));
    return out;
}

double total_area(const Model& m, const std::string& name) {
    double t = 0.0;
    for (double a : areas(m, name)) t += a;
    return t;
}

Box3 leaf_box(const Model& m, const Leaf& l) {
    Box3 b;
    if (l.mesh < 0) return b;
    for (const glm::vec3& p : m.meshes[std::size_t(l.mesh)].positions) b.extend(vec3(l.transform * glm::vec4(p, 1.0f)));
    return b;
}

/// A lot from GeoJSON-style (x, y) corners: world (x, 0, -y).
Lot lot_of(std::vector<std::pair<double, double>> xy, std::vector<std::pair<double, double>> hole = {}) {
    Lot lot;
    for (auto [x, y] : xy) lot.polygon.outer.push_back(vec3(x, 0, -y));
    if (!hole.empty()) {
        std::vector<vec3> h;
        for (auto [x, y] : hole) h.push_back(vec3(x, 0, -y));
        lot.polygon.holes.push_back(h);
    }
    lot.name = "lot";
    return lot;
}

Lot holed_lot() { return lot_of({{0, 0}, {10, 0}, {10, 8}, {0, 8}}, {{3, 3}, {3, 5}, {7, 5}, {7, 3}}); }

Lot l_lot() { return lot_of({{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}}); }

}  // namespace

// ---- offset ------------------------------------------------------------------------

TEST(Offset, WithoutSelectorKeepsInsetAndBorderFaces) {
    // offset(-1) of 20 x 30: the inset 18 x 28 = 504 m2 first, then one border
    // quad per edge, in edge order, each starting with its edge (as the
    // reference's figures mark it): (20 + 18) / 2 = 19 and (30 + 28) / 2 = 29.
    auto r = run("Lot --> offset(-1) comp(f) { all : F }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    auto a = areas(r.model, "F");
    ASSERT_EQ(a.size(), 5u);
    EXPECT_NEAR(a[0], 504.0, 1e-3);
    EXPECT_NEAR(a[1], 19.0, 1e-3);
    EXPECT_NEAR(a[2], 29.0, 1e-3);
    EXPECT_NEAR(a[3], 19.0, 1e-3);
    EXPECT_NEAR(a[4], 29.0, 1e-3);
    // The selectors of the reference's example.
    auto sel = run("Lot --> offset(-1) comp(f) { inside : I | border : B }");
    EXPECT_EQ(areas(sel.model, "I").size(), 1u);
    EXPECT_EQ(areas(sel.model, "B").size(), 4u);
    // Each border quad's first edge is the lot's edge, so its scope x runs
    // along it and scope.sx is the edge's length: two 30 m and two 20 m.
    auto sx = run("Lot --> offset(-1) comp(f) { border : B }\nB --> case scope.sx > 25 : Long. else : Short.");
    EXPECT_EQ(sx.errors, 0) << sx.messages;
    EXPECT_EQ(leaves_named(sx.model, "Long").size(), 2u);
    EXPECT_EQ(leaves_named(sx.model, "Short").size(), 2u);
    // As one shape: inside + border = the lot.
    auto whole = run("Lot --> offset(-1) X.");
    EXPECT_NEAR(total_area(whole.model, "X"), 600.0, 1e-3);
}

TEST(Offset, KeepFacesInsideOrBorder) {
    EXPECT_NEAR(total_area(run("Lot --> offset(-1, inside) X.").model, "X"), 504.0, 1e-3);
    EXPECT_NEAR(total_area(run("Lot --> offset(-1, border) X.").model, "X"), 96.0, 1e-3);
    EXPECT_NEAR(total_area(run("Lot --> offset(-1, all) X.").model, "X"), 600.0, 1e-3);
}

TEST(Offset, GrowingTurnsTheBorderOver) {
    // offset(1): the grown 22 x 32 polygon (704 m2, facing up) and the four
    // border quads outside the lot ((20 + 22) / 2 = 21, (30 + 32) / 2 = 31),
    // turned over (clockwise): inside + border = original.
    auto r = run("Lot --> offset(1) comp(f) { all : F }");
    auto a = areas(r.model, "F");
    ASSERT_EQ(a.size(), 5u);
    EXPECT_NEAR(a[0], 704.0, 1e-3);
    EXPECT_NEAR(a[1], 21.0, 1e-3);
    EXPECT_NEAR(a[2], 31.0, 1e-3);
    EXPECT_NEAR(a[3] + a[4], 52.0, 1e-3);
    auto fs = leaves_named(r.model, "F");
    ASSERT_EQ(fs.size(), 5u);
    const TriMesh& up = r.model.meshes[std::size_t(fs[0]->mesh)];
    ASSERT_FALSE(up.normals.empty());
    EXPECT_GT((fs[0]->transform * glm::vec4(up.normals[0], 0.0f)).y, 0.9f);
    for (std::size_t k = 1; k < fs.size(); ++k) {
        const TriMesh& down = r.model.meshes[std::size_t(fs[k]->mesh)];
        ASSERT_FALSE(down.normals.empty());
        EXPECT_LT((fs[k]->transform * glm::vec4(down.normals[0], 0.0f)).y, -0.9f) << "border " << k;
    }
}

TEST(Offset, EveryFaceOfAMultiFaceShape) {
    // The 10 x 8 lot with a 4 x 2 hole: the inset by 1 is 8 x 6 minus the
    // hole grown to 6 x 4 (24 m2).
    auto r = run("Lot --> offset(-1, inside) X.", {holed_lot()});
    EXPECT_NEAR(total_area(r.model, "X"), 24.0, 1e-3);
    // Five faces (the 16 x 26 inset and four border quads 2 m deep), each
    // inset by 1: 14 x 24 = 336, and the quads' insets have no area.
    auto two = run("Lot --> offset(-2) offset(-1, inside) X.");
    EXPECT_NEAR(total_area(two.model, "X"), 336.0, 1e-3);
}

// ---- setback -----------------------------------------------------------------------

TEST(Setback, AllEdgesColonMakesAShapePerStrip) {
    // setback(3) of 20 x 30: strips are trapezoids mitred at the corners:
    // front and back (20 + 14) / 2 * 3 = 51, the sides (30 + 24) / 2 * 3 = 81,
    // in edge order (front, right, back, left); the remainder 14 x 24.
    auto r = run("Lot --> setback(3) { all : A | remainder : R }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    auto a = areas(r.model, "A");
    ASSERT_EQ(a.size(), 4u);
    EXPECT_NEAR(a[0], 51.0, 1e-3);
    EXPECT_NEAR(a[1], 81.0, 1e-3);
    EXPECT_NEAR(a[2], 51.0, 1e-3);
    EXPECT_NEAR(a[3], 81.0, 1e-3);
    EXPECT_NEAR(total_area(r.model, "R"), 336.0, 1e-3);
}

TEST(Setback, EqualsCombinesTheStripsIntoOneShape) {
    auto r = run("Lot --> setback(3) { all = A | remainder = R }");
    auto a = areas(r.model, "A");
    ASSERT_EQ(a.size(), 1u);
    EXPECT_NEAR(a[0], 264.0, 1e-3);
    const Box3 rb = leaf_box(r.model, *leaves_named(r.model, "R").at(0));
    EXPECT_NEAR(rb.size().x, 14.0, 1e-4);
    EXPECT_NEAR(rb.size().z, 24.0, 1e-4);
}

TEST(Setback, DistanceArrayInFaceEdgeOrder) {
    // [1, 2, 3, 4]: front 1, right 2, back 3, left 4: remainder x 4..18, depth 1..27.
    auto r = run("const ds = [1, 2, 3, 4]\nLot --> setback(ds) { all = A | remainder : R }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    const Box3 rb = leaf_box(r.model, *leaves_named(r.model, "R").at(0));
    EXPECT_NEAR(rb.size().x, 14.0, 1e-4);
    EXPECT_NEAR(rb.size().z, 26.0, 1e-4);
    EXPECT_NEAR(rb.min.x, 4.0, 1e-4);
    EXPECT_NEAR(total_area(r.model, "R"), 364.0, 1e-3);
    // Too few elements: the missing edges are not set back (only the front, by 2).
    auto s = run("Lot --> setback([2]) { all = A | remainder : R }");
    EXPECT_NEAR(total_area(s.model, "A"), 40.0, 1e-3);
    EXPECT_NEAR(total_area(s.model, "R"), 560.0, 1e-3);
}

TEST(Setback, IndexSelectorsWrap) {
    // -1 is the last edge (left), 5 is edge 1 (right).
    auto r = run("Lot --> setback(2) { -1 : A | 5 : B | remainder : R }");
    const Box3 a = leaf_box(r.model, *leaves_named(r.model, "A").at(0));
    const Box3 b = leaf_box(r.model, *leaves_named(r.model, "B").at(0));
    EXPECT_NEAR(a.min.x, 0.0, 1e-4);
    EXPECT_NEAR(a.size().x, 2.0, 1e-4);
    EXPECT_NEAR(b.max.x, 20.0, 1e-4);
    EXPECT_NEAR(total_area(r.model, "R"), 16.0 * 30.0, 1e-3);
}

TEST(Setback, LogicalSelectorsAreTestedPerEdge) {
    // front || back: only those two edges are set back, so their strips are
    // 20 x 3 rectangles and the remainder is 20 x 24.
    auto r = run("Lot --> setback(3) { front || back : A | remainder : R }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    auto a = areas(r.model, "A");
    ASSERT_EQ(a.size(), 2u);
    EXPECT_NEAR(a[0], 60.0, 1e-3);
    EXPECT_NEAR(a[1], 60.0, 1e-3);
    EXPECT_NEAR(total_area(r.model, "R"), 480.0, 1e-3);
    // !front: the other three edges.
    auto n = run("Lot --> setback(3) { !front : A | remainder : R }");
    EXPECT_EQ(areas(n.model, "A").size(), 3u);
    // A condition on the shape combines with a keyword: scope.sx > 10 holds, so left && ... is left.
    auto c = run("Lot --> setback(3) { left && scope.sx > 10 : A | remainder : R }");
    ASSERT_EQ(areas(c.model, "A").size(), 1u);
    EXPECT_NEAR(areas(c.model, "A")[0], 90.0, 1e-3);
    auto none = run("Lot --> setback(3) { left && scope.sx > 100 : A | remainder : R }");
    EXPECT_TRUE(areas(none.model, "A").empty());
    EXPECT_NEAR(total_area(none.model, "R"), 600.0, 1e-3);
}

TEST(Setback, IsTaggedSelectsTheEdgesOfTaggedFaces) {
    // The top of an extrusion is tagged extrude.top: every edge of it is selected.
    auto r = run("Lot --> extrude(5) comp(f) { top : T }\n"
                 "T --> setback(2) { isTagged(\"extrude.top\") = A | remainder : R }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_NEAR(total_area(r.model, "A"), 600.0 - 16.0 * 26.0, 1e-3);
    // No roof.top here, so the expression is its keyword: the top face's
    // edges lie in its scope's xy-plane, the left one (-x) is one of the
    // 30 m edges (the face's x runs along the lot's first, 20 m edge).
    auto n = run("Lot --> extrude(5) comp(f) { top : T }\n"
                 "T --> setback(2) { isTagged(\"roof.top\") || left : A | remainder : R }");
    ASSERT_EQ(areas(n.model, "A").size(), 1u);
    EXPECT_NEAR(areas(n.model, "A")[0], 60.0, 1e-3);
    EXPECT_NEAR(total_area(n.model, "R"), 540.0, 1e-3);
}

TEST(Setback, FaceWithAHoleSetsBackTheHoleEdgesToo) {
    // 10 x 8 with a 4 x 2 courtyard, setback(1) on every edge: the remainder
    // is 8 x 6 minus 6 x 4 = 24; the strips 72 - 24 = 48.
    auto r = run("Lot --> setback(1) { all = A | remainder = R }", {holed_lot()});
    EXPECT_NEAR(total_area(r.model, "R"), 24.0, 1e-3);
    EXPECT_NEAR(total_area(r.model, "A"), 48.0, 1e-3);
}

TEST(Setback, ConcaveLotKeepsTheStripsLocal) {
    // The L lot (64 m2), front edge (0,0)-(10,0) set back by 2: a 10 x 2 strip;
    // the short edge (10,4)-(4,4) of the inner corner by 1: 6 x 1.
    auto r = run("Lot --> setback([2, 0, 1]) { all : A | remainder = R }", {l_lot()});
    auto a = areas(r.model, "A");
    ASSERT_EQ(a.size(), 2u);
    EXPECT_NEAR(a[0], 20.0, 1e-3);
    EXPECT_NEAR(a[1], 6.0, 1e-3);
    EXPECT_NEAR(total_area(r.model, "R"), 64.0 - 26.0, 1e-3);
}

TEST(Setback, MultiFaceShapeUsesFaceEdgeOrder) {
    // offset(-2): the inset face (edges 0-3) then the ring (outer 4-7, hole
    // 8-11). Setting back the inset's four edges by 1: 16 x 26 - 14 x 24 = 80.
    auto r = run("Lot --> offset(-2) setback([1, 1, 1, 1]) { all = A | remainder = R }");
    EXPECT_NEAR(total_area(r.model, "A"), 80.0, 1e-3);
    EXPECT_NEAR(total_area(r.model, "R"), 600.0 - 80.0, 1e-3);
}

TEST(Setback, NonFiniteArrayElementIsAnError) {
    auto r = run("Lot --> setback([1, 0/0]) { all = A }");
    EXPECT_EQ(r.errors, 1);
    EXPECT_NE(r.messages.find("polygon.cga:1:17: error: element 1 of argument 1 of 'setback' is nan"), std::string::npos)
        << r.messages;
}

TEST(Setback, UvSelectorsReadTheEdgesTextureCoordinates) {
    // The lot's uv set 1 runs u along x (0..1 over 20 m), v across it (0..1 over 30 m).
    Lot lot = rectangle_lot(20, 30);
    lot.polygon.uvs.resize(2);
    lot.polygon.uvs[1] = {vec2(0, 0), vec2(1, 0), vec2(1, 1), vec2(0, 1)};
    auto r = run("Lot --> setback(2, 1) { uv.bottom : A | uv.uMax : B | remainder : R }", {lot});
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_NEAR(total_area(r.model, "A"), 38.0, 1e-3);  // the front edge, v = 0, mitred with the right
    EXPECT_NEAR(total_area(r.model, "B"), 58.0, 1e-3);  // the right edge, u = 1
    EXPECT_NEAR(total_area(r.model, "R"), 18.0 * 28.0, 1e-3);
    // Set 0 has no coordinates: no edge matches.
    auto none = run("Lot --> setback(2) { uv.bottom : A | remainder : R }", {lot});
    EXPECT_TRUE(leaves_named(none.model, "A").empty());
}

TEST(SetbackPerEdge, DistanceIsEvaluatedOnEachEdge) {
    // comp.index + 1: the same as [1, 2, 3, 4].
    auto r = run("Lot --> setbackPerEdge(comp.index + 1) { all = A | remainder : R }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_NEAR(total_area(r.model, "R"), 364.0, 1e-3);
    // scope.sx is the edge's length: 20, 30, 20, 30 / 5 = 4, 6, 4, 6: (20 - 12) x (30 - 8).
    auto s = run("Lot --> setbackPerEdge(scope.sx / 5) { all = A | remainder : R }");
    EXPECT_NEAR(total_area(s.model, "R"), 176.0, 1e-3);
}

TEST(SetbackToArea, RemainderHasTheArea) {
    // The reference's square: 400 m2 set back to 100: 5 on every edge.
    auto r = run("Lot --> setbackToArea(100) { all = NIL | remainder = G }", {rectangle_lot(20, 20)});
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_NEAR(total_area(r.model, "G"), 100.0, 1e-3);
    const Box3 g = leaf_box(r.model, *leaves_named(r.model, "G").at(0));
    EXPECT_NEAR(g.size().x, 10.0, 1e-4);
    // The setback faces have 300 m2.
    auto s = run("Lot --> setbackToArea(geometry.area - 300) { all = Green }", {rectangle_lot(20, 20)});
    EXPECT_NEAR(total_area(s.model, "Green"), 300.0, 1e-3);
    // Only front and left set back: (20 - t)^2 = 100, t = 10.
    auto l = run("Lot --> setbackToArea(100) { front = B | left = Red | remainder = G }", {rectangle_lot(20, 20)});
    EXPECT_NEAR(total_area(l.model, "G"), 100.0, 1e-3);
    EXPECT_NEAR(total_area(l.model, "B") + total_area(l.model, "Red"), 300.0, 1e-3);
}

TEST(SetbackToArea, MinimumDistancesGrowByACommonOffset) {
    // [5, 0, 0, 0] + t: (20 - 2t)(15 - 2t) = 200, w = 20 - 2t = (5 + sqrt(825)) / 2.
    auto r = run("Lot --> setbackToArea(200, [5, 0, 0, 0]) { all = NIL | remainder = R }", {rectangle_lot(20, 20)});
    EXPECT_NEAR(total_area(r.model, "R"), 200.0, 1e-3);
    const Box3 b = leaf_box(r.model, *leaves_named(r.model, "R").at(0));
    EXPECT_NEAR(b.size().x, (5.0 + std::sqrt(825.0)) / 2.0, 1e-4);
    // Maximum distances bound it: 1 m at most on every edge leaves 18 x 18.
    auto m = run("Lot --> setbackToArea(100, [0, 0, 0, 0], [1, 1, 1, 1]) { all = NIL | remainder = R }",
                 {rectangle_lot(20, 20)});
    EXPECT_NEAR(total_area(m.model, "R"), 324.0, 1e-3);
}

// ---- shapeL / shapeU / shapeO ----------------------------------------------------------

TEST(ShapeLUO, IrregularLotIsSetBackAlongItsEdges) {
    // Trapezoid (0,0) (20,0) (20,30) (5,30), 525 m2: shapeL(5, 4) sets back the
    // front edge by 5 and the slanted left edge by 4 (along the edge, not the
    // bounding box). The remainder: between y = 5 and 30, right of the left
    // edge's line moved by 4 (x = 4.8886 at y = 5, 9.0553 at y = 30).
    const double s = std::sqrt(5.0 * 5.0 + 30.0 * 30.0);
    const double nx = 30.0 / s, ny = -5.0 / s;  // inward normal of the left edge
    const double x5 = (4.0 - ny * 5.0) / nx, x30 = (4.0 - ny * 30.0) / nx;
    const double rest = 25.0 * ((20.0 - x5) + (20.0 - x30)) / 2.0;
    auto r = run("Lot --> shapeL(5, 4) { shape : S | remainder : R }", {lot_of({{0, 0}, {20, 0}, {20, 30}, {5, 30}})});
    EXPECT_EQ(r.errors, 0) << r.messages;
    ASSERT_EQ(leaves_named(r.model, "S").size(), 1u);
    EXPECT_NEAR(total_area(r.model, "R"), rest, 1e-3);
    EXPECT_NEAR(total_area(r.model, "S"), 525.0 - rest, 1e-3);
}

TEST(ShapeLUO, UAndOOnARectangle) {
    // shapeU(4, 3, 2) on 20 x 30: front 4, right 3, left 2: remainder 15 x 26.
    auto u = run("Lot --> shapeU(4, 3, 2) { shape = S | remainder = R }");
    EXPECT_NEAR(total_area(u.model, "R"), 15.0 * 26.0, 1e-3);
    EXPECT_NEAR(total_area(u.model, "S"), 600.0 - 390.0, 1e-3);
    // shapeO(4, 3, 2, 1): remainder 16 x 24, the ring in one polygon.
    auto o = run("Lot --> shapeO(4, 3, 2, 1) { shape : S | remainder : R }");
    EXPECT_EQ(leaves_named(o.model, "S").size(), 1u);
    EXPECT_NEAR(total_area(o.model, "R"), 16.0 * 24.0, 1e-3);
}

// ---- innerRectangle ----------------------------------------------------------------

TEST(InnerRectangle, EdgeAlignmentFollowsAnEdge) {
    // A square of side 10 turned 45 degrees, in world-aligned scope: the
    // scope-aligned inner rectangle is half of it (50), the edge-aligned one all of it.
    const double h = 10.0 / std::sqrt(2.0);
    Lot diamond = lot_of({{0, -h}, {h, 0}, {0, h}, {-h, 0}});
    auto sc = run("Lot --> alignScopeToAxes() innerRectangle(scope) { shape : S | remainder = R }", {diamond});
    EXPECT_NEAR(total_area(sc.model, "S"), 50.0, 1.0);
    auto ed = run("Lot --> alignScopeToAxes() innerRectangle(edge) { shape : S | remainder = R }", {diamond});
    EXPECT_EQ(ed.errors, 0) << ed.messages;
    EXPECT_NEAR(total_area(ed.model, "S"), 100.0, 0.5);
    EXPECT_LT(total_area(ed.model, "R"), 0.5);
}

// ---- splitArea ---------------------------------------------------------------------

TEST(SplitArea, RelativeAreasOfATriangle) {
    // Triangle (0,0) (10,0) (0,10), 50 m2: '0.7 left of x = 10 - sqrt(30).
    auto r = run("Lot --> splitArea(x) { '0.7 : G | '0.3 : Y }", {lot_of({{0, 0}, {10, 0}, {0, 10}})});
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_NEAR(total_area(r.model, "G"), 35.0, 1e-3);
    EXPECT_NEAR(total_area(r.model, "Y"), 15.0, 1e-3);
    const Box3 g = leaf_box(r.model, *leaves_named(r.model, "G").at(0));
    EXPECT_NEAR(g.size().x, 10.0 - std::sqrt(30.0), 1e-4);
}

TEST(SplitArea, RepeatAndFloatingAreas) {
    // '0.3 repeated on 600 m2: 180, 180, 180 and the rest, 60.
    auto r = run("Lot --> splitArea(x) { '0.3 : A }*");
    auto a = areas(r.model, "A");
    ASSERT_EQ(a.size(), 4u);
    EXPECT_NEAR(a[0], 180.0, 1e-3);
    EXPECT_NEAR(a[3], 60.0, 1e-3);
    // ~1 | 20 | ~1 on the triangle: 15, 20, 15.
    auto f = run("Lot --> splitArea(x) { ~1 : A | 20 : B | ~1 : C }", {lot_of({{0, 0}, {10, 0}, {0, 10}})});
    EXPECT_NEAR(total_area(f.model, "A"), 15.0, 1e-3);
    EXPECT_NEAR(total_area(f.model, "B"), 20.0, 1e-3);
    EXPECT_NEAR(total_area(f.model, "C"), 15.0, 1e-3);
}

TEST(SplitArea, NoAdjustKeepsTheSlabScope) {
    // The triangle's right piece: geometry from x = 10 - sqrt(30) to 10 but only
    // up to y = sqrt(30) high; with noAdjust its scope is the slab, 10 deep.
    const Lot tri = lot_of({{0, 0}, {10, 0}, {0, 10}});
    const std::string rules = "Y --> case scope.sz > 9.999 : Slab. else : Fitted.\n";
    auto r = run("Lot --> splitArea(x, noAdjust) { '0.7 : G | '0.3 : Y }\n" + rules, {tri});
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(leaves_named(r.model, "Slab").size(), 1u);
    auto a = run("Lot --> splitArea(x) { '0.7 : G | '0.3 : Y }\n" + rules, {tri});
    EXPECT_EQ(leaves_named(a.model, "Fitted").size(), 1u);
}

// ---- splitAndSetbackPerimeter ---------------------------------------------------------

TEST(SplitAndSetbackPerimeter, SectionsAlongThePerimeter) {
    // Perimeter 100 of 20 x 30: the front edge (0-20) by 2, the right edge
    // (20-50) by 3, mitred at their corner (17, 2): A = (20 + 17) / 2 * 2 = 37,
    // B = (30 + 28) / 2 * 3 = 87; the rest stays.
    auto r = run("Lot --> splitAndSetbackPerimeter(0) { 20 : 2 : A | 30 : 3 : B } { remainder : R }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_NEAR(total_area(r.model, "A"), 37.0, 1e-3);
    EXPECT_NEAR(total_area(r.model, "B"), 87.0, 1e-3);
    EXPECT_NEAR(total_area(r.model, "R"), 600.0 - 124.0, 1e-3);
    // A section inside an edge is cut square: offset 5, 10 long, 2 deep.
    auto s = run("Lot --> splitAndSetbackPerimeter(5) { 10 : 2 : A } { remainder : R }");
    EXPECT_NEAR(total_area(s.model, "A"), 20.0, 1e-3);
    const Box3 a = leaf_box(s.model, *leaves_named(s.model, "A").at(0));
    EXPECT_NEAR(a.min.x, 5.0, 1e-4);
    EXPECT_NEAR(a.size().x, 10.0, 1e-4);
    EXPECT_NEAR(total_area(s.model, "R"), 580.0, 1e-3);
}

TEST(SplitAndSetbackPerimeter, RepeatAndRelativeLengths) {
    // ~25 repeated: four sections round the perimeter, each 1 deep: the
    // strips of a 1 m setback of every edge, 600 - 18 x 28 = 96.
    auto r = run("Lot --> splitAndSetbackPerimeter(0) { ~25 : 1 : A }* { remainder : R }");
    EXPECT_EQ(leaves_named(r.model, "A").size(), 4u);
    EXPECT_NEAR(total_area(r.model, "A"), 96.0, 1e-3);
    EXPECT_NEAR(total_area(r.model, "R"), 504.0, 1e-3);
    // From '0.1 of 100, '0.2 long: 10..20 on the front edge, 0..10 up the right one.
    auto q = run("Lot --> splitAndSetbackPerimeter('0.1) { '0.2 : 1 : A } { remainder : R }");
    EXPECT_EQ(leaves_named(q.model, "A").size(), 1u);
    // Cut square at both ends, mitred at the corner (19, 1): 9.5 + 9.5.
    EXPECT_NEAR(total_area(q.model, "A"), 19.0, 1e-3);
}

TEST(SplitAndSetbackPerimeter, PrintsBackAsWritten) {
    Diagnostics d;
    auto f = parse_source("Lot --> splitAndSetbackPerimeter(0) { 20 : 2 : A | ~1 : 0 : NIL }* { remainder : R }\n",
                          "p.cga", d);
    ASSERT_EQ(d.error_count(), 0);
    const std::string text = print_file(*f);
    EXPECT_NE(text.find("20 : 2 : A"), std::string::npos) << text;
    EXPECT_NE(text.find("}* {"), std::string::npos) << text;
    auto again = parse_source(text, "again.cga", d);
    EXPECT_TRUE(same_ast(*f, *again)) << text;
}

// ---- clean-up ----------------------------------------------------------------------

TEST(Convexify, SplitsConcavePolygonsIntoConvexPieces) {
    auto r = run("Lot --> convexify() comp(f) { all : P }", {l_lot()});
    EXPECT_EQ(r.errors, 0) << r.messages;
    auto a = areas(r.model, "P");
    EXPECT_GE(a.size(), 2u);
    EXPECT_LE(a.size(), 3u);  // one reflex corner: at most 2r + 1 pieces
    EXPECT_NEAR(total_area(r.model, "P"), 64.0, 1e-3);
    // maxLength 1: every cut is longer, none is made.
    auto k = run("Lot --> convexify(1) comp(f) { all : P }", {l_lot()});
    EXPECT_EQ(leaves_named(k.model, "P").size(), 1u);
    // A convex lot stays one face.
    EXPECT_EQ(leaves_named(run("Lot --> convexify() comp(f) { all : P }").model, "P").size(), 1u);
}

TEST(DeleteHoles, FillsTheCourtyard) {
    EXPECT_NEAR(total_area(run("Lot --> X.", {holed_lot()}).model, "X"), 72.0, 1e-3);
    EXPECT_NEAR(total_area(run("Lot --> deleteHoles() X.", {holed_lot()}).model, "X"), 80.0, 1e-3);
}

TEST(CleanupGeometry, MergesCoplanarFacesAndCollinearVertices) {
    // offset's inset and border faces share their edges: merged into the lot.
    auto r = run("Lot --> offset(-2) cleanupGeometry(edges, 0) comp(f) { all : F }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    auto a = areas(r.model, "F");
    ASSERT_EQ(a.size(), 1u);
    EXPECT_NEAR(a[0], 600.0, 1e-3);
    // A collinear corner is removed by vertices: 5 corners become 4.
    Lot five = lot_of({{0, 0}, {5, 0}, {10, 0}, {10, 10}, {0, 10}});
    auto v = run("Lot --> cleanupGeometry(vertices, 0) X.", {five});
    EXPECT_EQ(v.model.meshes.at(std::size_t(leaves_named(v.model, "X").at(0)->mesh)).positions.size(), 4u);
    auto keep = run("Lot --> X.", {five});
    EXPECT_EQ(keep.model.meshes.at(std::size_t(leaves_named(keep.model, "X").at(0)->mesh)).positions.size(), 5u);
    // An unknown component is an error at its argument.
    auto bad = run("Lot --> cleanupGeometry(\"corners\", 0) X.");
    EXPECT_EQ(bad.errors, 1) << bad.messages;
}

TEST(CleanupGeometry, OnAnInsertedAssetWarnsAndKeepsIt) {
    // Reshaping an asset would make it polygons without its materials: it is
    // kept, with a warning at the operation; deleteHoles and convexify
    // without a length change nothing on its triangles, silently.
    const auto dir = test::fresh_temp_dir("ops_polygon", "asset_reshape");
    std::ofstream(dir / "box.obj") << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                                      "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
    const std::string path = (dir / "r.cga").string();
    for (const char* op : {"cleanupGeometry(all, 0)", "rectify(5)", "reduceGeometry(0.5)", "convexify(1)", "reverseNormals"}) {
        auto r = test::derive_text(std::string("Lot --> i(\"box.obj\") ") + op + " X.", {rectangle_lot(20, 30)}, {}, path);
        EXPECT_EQ(r.errors, 0) << r.messages;
        EXPECT_NE(r.messages.find("on an inserted asset is not supported"), std::string::npos) << op << r.messages;
        EXPECT_EQ(r.model.triangle_count(), 12u) << op;
    }
    for (const char* op : {"deleteHoles", "convexify"}) {
        auto r = test::derive_text(std::string("Lot --> i(\"box.obj\") ") + op + " X.", {rectangle_lot(20, 30)}, {}, path);
        EXPECT_EQ(r.warnings, 0) << op << r.messages;
        EXPECT_EQ(r.model.triangle_count(), 12u) << op;
    }
    std::filesystem::remove_all(dir);
}

TEST(Rectify, AlignsNearlyAxisParallelEdges) {
    // (0,0) (10,0.5) (10.3,8) (0,8) with 15 degrees: each edge turns about its
    // midpoint onto the axis: 10.15 x 7.75.
    Lot skew = lot_of({{0, 0}, {10, 0.5}, {10.3, 8}, {0, 8}});
    auto r = run("Lot --> alignScopeToAxes() rectify(15) X.", {skew});
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_NEAR(total_area(r.model, "X"), 10.15 * 7.75, 1e-3);
    // 1 degree is less than either deviation: unchanged.
    auto k = run("Lot --> alignScopeToAxes() rectify(1) X.", {skew});
    EXPECT_NEAR(total_area(k.model, "X"), total_area(run("Lot --> X.", {skew}).model, "X"), 1e-6);
}

TEST(ReduceGeometry, DropsTheGivenFractionOfVertices) {
    std::vector<std::pair<double, double>> oct;
    for (int i = 0; i < 8; ++i) oct.emplace_back(10 * std::cos(i * M_PI / 4 + 0.1), 10 * std::sin(i * M_PI / 4 + 0.1));
    auto r = run("Lot --> reduceGeometry(0.5) X.", {lot_of(oct)});
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(r.model.meshes.at(std::size_t(leaves_named(r.model, "X").at(0)->mesh)).positions.size(), 4u);
}

TEST(ResetGeometry, RestoresTheInitialShapeAndScope) {
    auto r = run("Lot --> offset(-2, inside) t(3, 0, 0) resetGeometry() X.");
    const Box3 b = leaf_box(r.model, *leaves_named(r.model, "X").at(0));
    EXPECT_NEAR(b.size().x, 20.0, 1e-4);
    EXPECT_NEAR(b.size().z, 30.0, 1e-4);
    EXPECT_NEAR(b.min.x, 0.0, 1e-4);
}
