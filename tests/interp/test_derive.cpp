// Derivation tests: operations on hand-computed cases, tags, seeds, limits.
#include "assets/assets.hpp"
#include "test_support.hpp"
#include "interp/derive.hpp"
#include "grammar/parser.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

using namespace proclod;
namespace fs = std::filesystem;

namespace {

using Result = test::Derived;

Result run(const std::string& src, std::vector<Lot> lots = {rectangle_lot(20, 30)}, DeriveOptions opt = {},
           const std::string& path = "test.cga") {
    return test::derive_text(src, lots, opt, path);
}

std::string rule_of(const Model& m, const Leaf& l) { return m.names[l.rule]; }

/// World bounding box of one leaf.
Box3 leaf_box(const Model& m, const Leaf& l) {
    Box3 b;
    if (l.mesh < 0) return b;
    for (const glm::vec3& p : m.meshes[std::size_t(l.mesh)].positions)
        b.extend(vec3(l.transform * glm::vec4(p, 1.0f)));
    return b;
}

std::vector<const Leaf*> leaves_named(const Model& m, const std::string& name) {
    std::vector<const Leaf*> out;
    for (const Leaf& l : m.leaves)
        if (rule_of(m, l) == name) out.push_back(&l);
    return out;
}

/// The single leaf named `name` (a test failure, not a crash, when missing).
const Leaf& one_leaf(const Model& m, const std::string& name) {
    static const Leaf none;
    auto v = leaves_named(m, name);
    EXPECT_EQ(v.size(), 1u) << "leaves named " << name;
    return v.empty() ? none : *v[0];
}

/// Sizes along x of the leaves with `name`, in derivation order.
std::vector<double> widths(const Model& m, const std::string& name) {
    std::vector<double> w;
    for (const Leaf* l : leaves_named(m, name)) w.push_back(leaf_box(m, *l).size().x);
    return w;
}

std::vector<std::string> tags_of(const Model& m, const Leaf& l) {
    std::vector<std::string> t;
    for (std::uint32_t id : m.tag_sets[l.tags]) t.push_back(m.names[id]);
    std::sort(t.begin(), t.end());
    return t;
}

Lot l_shaped_lot() {
    // GeoJSON-style (x, y) -> world (x, 0, -y); counter-clockwise seen from above.
    Lot lot;
    for (auto [x, y] : std::vector<std::pair<double, double>>{{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}})
        lot.polygon.outer.push_back(vec3(x, 0, -y));
    lot.name = "L";
    return lot;
}

/// A 10 x 8 lot with a 4 x 2 courtyard (80 - 8 = 72 m2): outer loop
/// counter-clockwise seen from above, the hole clockwise.
Lot holed_lot() {
    Lot lot;
    for (auto [x, y] : std::vector<std::pair<double, double>>{{0, 0}, {10, 0}, {10, 8}, {0, 8}})
        lot.polygon.outer.push_back(vec3(x, 0, -y));
    std::vector<vec3> hole;
    for (auto [x, y] : std::vector<std::pair<double, double>>{{3, 3}, {3, 5}, {7, 5}, {7, 3}}) hole.push_back(vec3(x, 0, -y));
    lot.polygon.holes.push_back(hole);
    lot.name = "holed";
    return lot;
}

/// Signed volume enclosed by the triangles of the leaves named `name`, in
/// world space (> 0 when they face outwards).
double signed_volume(const Model& m, const std::string& name) {
    double v = 0.0;
    for (const Leaf* l : leaves_named(m, name)) {
        if (l->mesh < 0) continue;
        const TriMesh& t = m.meshes[std::size_t(l->mesh)];
        auto at = [&](std::uint32_t i) { return vec3(l->transform * glm::vec4(t.positions[i], 1.0f)); };
        for (std::size_t k = 0; k + 2 < t.indices.size(); k += 3)
            v += glm::dot(at(t.indices[k]), glm::cross(at(t.indices[k + 1]), at(t.indices[k + 2]))) / 6.0;
    }
    return v;
}

}  // namespace

TEST(Split, FloatingRepeatChoosesLeastStretching) {
    // 20 m split into ~3 m tiles: rint(20/3) = 7 tiles of 20/7 m.
    Result r = run("Lot --> split(x) { { ~3 : A }* }\nA --> X.");
    auto w = widths(r.model, "X");
    ASSERT_EQ(w.size(), 7u);
    for (double x : w) EXPECT_NEAR(x, 20.0 / 7.0, 1e-5);
}

TEST(Split, AbsoluteRelativeAndFloating) {
    Result r = run("Lot --> split(x) { '0.25 : A. | ~1 : B. | 2 : C. | ~3 : D. }");
    EXPECT_NEAR(widths(r.model, "A")[0], 5.0, 1e-5);
    EXPECT_NEAR(widths(r.model, "C")[0], 2.0, 1e-5);
    // 13 m left for the floating parts, shared 1:3.
    EXPECT_NEAR(widths(r.model, "B")[0], 13.0 / 4.0, 1e-5);
    EXPECT_NEAR(widths(r.model, "D")[0], 13.0 * 3.0 / 4.0, 1e-5);
}

TEST(Split, AbsoluteRepeatCutsTheRemainder) {
    Result r = run("Lot --> split(x) { 3 : A. }*");
    auto w = widths(r.model, "A");
    ASSERT_EQ(w.size(), 7u);  // 6 x 3 m + 2 m
    EXPECT_NEAR(w.back(), 2.0, 1e-5);
    EXPECT_NEAR(w.front(), 3.0, 1e-5);
}

TEST(Split, OverflowingSizesAreCut) {
    Result r = run("Lot --> split(x) { 15 : A. | 15 : B. | 5 : C. }");
    EXPECT_NEAR(widths(r.model, "A")[0], 15.0, 1e-5);
    EXPECT_NEAR(widths(r.model, "B")[0], 5.0, 1e-5);
    EXPECT_TRUE(widths(r.model, "C").empty());
}

TEST(Split, NestedRepeatGroupsAndIndex) {
    // 1 m borders, then ~4 m bays of [~1 wall | 2 window | ~1 wall] in 18 m: rint(18/4) = 4 bays... 18/4 = 4.5 -> 4 or 5?
    // nearbyint(4.5) rounds to even: 4 bays of 4.5 m, each window 2 m, walls 1.25 m.
    Result r = run("Lot --> split(x) { 1 : E. | { ~4 : Bay }* | 1 : E. }\n"
                   "Bay --> split(x) { ~1 : W. | 2 : Win. | ~1 : W. }");
    EXPECT_EQ(leaves_named(r.model, "Win").size(), 4u);
    for (double x : widths(r.model, "W")) EXPECT_NEAR(x, 1.25, 1e-5);
    Result r2 = run("Lot --> split(x) { { ~2 : T(split.index, split.total) }* }\n"
                    "T(i, n) --> case i == n - 1 : Last. case i == 0 : First. else : Mid.");
    EXPECT_EQ(leaves_named(r2.model, "First").size(), 1u);
    EXPECT_EQ(leaves_named(r2.model, "Last").size(), 1u);
    EXPECT_EQ(leaves_named(r2.model, "Mid").size(), 8u);
}

TEST(Split, FloorsOfAMassAreClosedVolumes) {
    Result r = run("Lot --> extrude(9) split(y) { ~3 : Floor }*\nFloor --> comp(f) { top : T. | bottom : B. | side : S. }");
    EXPECT_EQ(leaves_named(r.model, "T").size(), 3u);
    EXPECT_EQ(leaves_named(r.model, "B").size(), 3u);
    EXPECT_EQ(leaves_named(r.model, "S").size(), 12u);
    for (const Leaf* l : leaves_named(r.model, "T")) {
        Box3 b = leaf_box(r.model, *l);
        EXPECT_NEAR(b.size().x, 20.0, 1e-5);
        EXPECT_NEAR(b.size().z, 30.0, 1e-5);
    }
}

TEST(Comp, SelectorsOnExtrudedLShape) {
    Result r = run("Lot --> extrude(5) comp(f) { front : F. | back : Bk. | left : L. | right : R. | top : T. | bottom : Bo. }",
                   {l_shaped_lot()});
    EXPECT_EQ(r.errors, 0);
    EXPECT_EQ(leaves_named(r.model, "F").size(), 1u);
    EXPECT_EQ(leaves_named(r.model, "Bk").size(), 2u);
    EXPECT_EQ(leaves_named(r.model, "L").size(), 1u);
    EXPECT_EQ(leaves_named(r.model, "R").size(), 2u);
    EXPECT_EQ(leaves_named(r.model, "T").size(), 1u);
    EXPECT_EQ(leaves_named(r.model, "Bo").size(), 1u);
    // The front face is the first lot edge: 10 m wide, 5 m high, at z = 0.
    Box3 f = leaf_box(r.model, one_leaf(r.model, "F"));
    EXPECT_NEAR(f.size().x, 10.0, 1e-5);
    EXPECT_NEAR(f.size().y, 5.0, 1e-5);
    EXPECT_NEAR(f.max.z, 0.0, 1e-5);
}

TEST(Comp, ExclusiveLeftToRightAndMerge) {
    // 'front' takes the front face first; 'side' gets the 5 other side faces, merged into one shape.
    Result r = run("Lot --> extrude(5) comp(f) { front : F. | side = S. | all : A. }", {l_shaped_lot()});
    EXPECT_EQ(leaves_named(r.model, "F").size(), 1u);
    EXPECT_EQ(leaves_named(r.model, "S").size(), 1u);
    EXPECT_EQ(leaves_named(r.model, "A").size(), 2u);  // top and bottom
    // The merged side shape holds 5 faces: 10 triangles.
    const Leaf& s = one_leaf(r.model, "S");
    ASSERT_GE(s.mesh, 0);
    EXPECT_EQ(r.model.meshes[std::size_t(s.mesh)].triangle_count(), 10u);
}

TEST(Comp, FaceScopeAxes) {
    // The facade's scope: x along the bottom edge, y up; s() then scales in that frame.
    Result r = run("Lot --> extrude(6) comp(f) { front : Facade }\nFacade --> s('0.5, '0.5, 0) X.");
    Box3 b = leaf_box(r.model, one_leaf(r.model, "X"));
    EXPECT_NEAR(b.min.x, 0.0, 1e-5);
    EXPECT_NEAR(b.max.x, 10.0, 1e-5);
    EXPECT_NEAR(b.max.y, 3.0, 1e-5);
}

TEST(Insert, FitsTheAssetBoundingBoxToTheScope) {
    fs::path dir = fs::temp_directory_path() / "proclod_insert_test";
    fs::create_directories(dir);
    // A 2 x 1 x 0.5 box with its min corner at (1, 1, 1).
    std::ofstream(dir / "box.obj") << "v 1 1 1\nv 3 1 1\nv 3 2 1\nv 1 2 1\nv 1 1 1.5\nv 3 1 1.5\nv 3 2 1.5\nv 1 2 1.5\n"
                                      "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
    std::string rules = "Lot --> extrude(3) comp(f) { front : F }\nF --> s(4, 3, 0) i(\"box.obj\") X.\n"
                        "Lot2 --> extrude(3) comp(f) { front : s(4, 3, 2) i(\"box.obj\") Y. }";
    Result r = run(rules, {rectangle_lot(20, 30)}, {}, (dir / "r.cga").string());
    ASSERT_EQ(r.errors, 0);
    const Leaf& x = one_leaf(r.model, "X");
    ASSERT_GE(x.asset, 0);
    Box3 b = leaf_box(r.model, x);
    // Scale x: 4/2 = 2, y: 3/1 = 3; zero depth takes the mean 2.5: 0.5 * 2.5 = 1.25.
    EXPECT_NEAR(b.size().x, 4.0, 1e-5);
    EXPECT_NEAR(b.size().y, 3.0, 1e-5);
    EXPECT_NEAR(b.size().z, 1.25, 1e-5);
    EXPECT_NEAR(b.min.y, 0.0, 1e-5);  // min corner at the scope origin
    DeriveOptions o;
    o.start_rule = "Lot2";
    Result r2 = run(rules, {rectangle_lot(20, 30)}, o, (dir / "r.cga").string());
    Box3 b2 = leaf_box(r2.model, one_leaf(r2.model, "Y"));
    EXPECT_NEAR(b2.size().z, 2.0, 1e-5);
    fs::remove_all(dir);
}

TEST(Insert, MissingAssetWarnsAndInsertsNothing) {
    Result r = run("Lot --> i(\"nope.obj\") X.");
    EXPECT_EQ(r.errors, 0);
    EXPECT_EQ(r.warnings, 1);
    EXPECT_EQ(r.model.triangle_count(), 0u);
    EXPECT_EQ(r.model.leaves.size(), 1u);
}

TEST(Tags, EveryProductCarriesTheRulesAboveIt) {
    Result r = run("Lot --> extrude(3) Mass\nMass --> comp(f) { front : Facade | top : Roof. }\nFacade --> split(x) { ~5 : Tile }*\nTile --> Window\nWindow --> color(\"#ff0000\")");
    auto win = leaves_named(r.model, "Window");
    ASSERT_EQ(win.size(), 4u);
    EXPECT_EQ(tags_of(r.model, *win[0]), (std::vector<std::string>{"Facade", "Lot", "Mass", "Tile", "Window"}));
    auto roof = leaves_named(r.model, "Roof");
    ASSERT_EQ(roof.size(), 1u);
    EXPECT_EQ(tags_of(r.model, *roof[0]), (std::vector<std::string>{"Lot", "Mass", "Roof"}));
}

TEST(Seeds, SameSeedSameResultDifferentSeedDifferent) {
    const char* src = "Lot --> split(x) { { ~1 : T }* }\nT --> 50% : A. else : B.";
    auto pattern = [&](std::uint64_t seed, int threads, int lots) {
        DeriveOptions o;
        o.seed = seed;
        o.threads = threads;
        std::vector<Lot> ls(std::size_t(lots), rectangle_lot(20, 30));
        Result r = run(src, ls, o);
        std::string s;
        for (const Leaf& l : r.model.leaves) s += rule_of(r.model, l);
        return s;
    };
    EXPECT_EQ(pattern(1, 1, 1), pattern(1, 1, 1));
    EXPECT_NE(pattern(1, 1, 1), pattern(2, 1, 1));
    // Thread count does not change the result.
    EXPECT_EQ(pattern(7, 1, 16), pattern(7, 4, 16));
    std::string p = pattern(3, 1, 1);
    EXPECT_GT(std::count(p.begin(), p.end(), 'A'), 3);
    EXPECT_GT(std::count(p.begin(), p.end(), 'B'), 3);
}

TEST(Limits, RunawayRecursionIsStoppedAndTheRestIsKept) {
    DeriveOptions o;
    o.limits.max_depth = 50;
    Result r = run("Lot --> [ Grow ] Keep.\nGrow --> t(0, 1, 0) Grow", {rectangle_lot(20, 30)}, o);
    EXPECT_EQ(r.errors, 1);
    bool named = false;
    for (const Diagnostic& d : r.diags) named |= d.message.find("depth limit") != std::string::npos &&
                                                 d.message.find("'Grow'") != std::string::npos;
    EXPECT_TRUE(named);
    EXPECT_EQ(leaves_named(r.model, "Keep").size(), 1u);
}

TEST(Limits, ShapeExplosionIsStopped) {
    DeriveOptions o;
    o.limits.max_shapes = 1000;
    Result r = run("Lot --> split(x) { ~0.1 : A }*\nA --> split(z) { ~0.1 : B }*\nB --> X.", {rectangle_lot(20, 30)}, o);
    EXPECT_EQ(r.errors, 1);
    EXPECT_LE(r.model.stats.shapes, 1001u);
    EXPECT_GT(r.model.leaves.size(), 100u);
}

TEST(Attributes, CommandLineOverride) {
    DeriveOptions o;
    o.attrs["h"] = "7.5";
    Result r = run("attr h = 3\nLot --> extrude(h) X.", {rectangle_lot(20, 30)}, o);
    EXPECT_NEAR(r.model.bounds().size().y, 7.5, 1e-5);
    Result r2 = run("attr h = 3\nLot --> extrude(h) X.");
    EXPECT_NEAR(r2.model.bounds().size().y, 3.0, 1e-5);
}

TEST(Attributes, SetChangesTheSubtree) {
    Result r = run("attr h = 3\nLot --> set(h, 6) A\nA --> extrude(h) X.");
    EXPECT_NEAR(r.model.bounds().size().y, 6.0, 1e-5);
}

TEST(Transforms, TranslateRotateCenter) {
    Result r = run("Lot --> extrude(2) s(4, 2, 4) t(1, 0, 0) X.");
    Box3 b = r.model.bounds();
    EXPECT_NEAR(b.min.x, 1.0, 1e-5);
    EXPECT_NEAR(b.max.x, 5.0, 1e-5);
    Result c = run("Lot --> extrude(2) A\nA --> s(4, '1, '1) center(x) X.");
    Box3 bc = c.model.bounds();
    EXPECT_NEAR(bc.min.x, 8.0, 1e-5);
    EXPECT_NEAR(bc.max.x, 12.0, 1e-5);
}

TEST(Roofs, HeightsAndSlopesOnTheMassTop) {
    // 20 x 30 lot, 6 m mass; the roofs stand on the top face. Every roof
    // keeps the face it stands on as its bottom (CGA's roof.bottom), so
    // comp(f) finds one face more than the roof planes.
    auto top_height = [](const std::string& roof) {
        Result r = run("Lot --> extrude(6) comp(f) { top : " + roof + " R }\nR --> comp(f) { all : F. }");
        EXPECT_EQ(r.errors, 0);
        return std::make_pair(r.model.bounds().max.y - 6.0, leaves_named(r.model, "F").size());
    };
    auto [hip, hip_faces] = top_height("roofHip(30)");
    EXPECT_NEAR(hip, 10.0 * std::tan(M_PI / 6), 1e-4);  // half the short side x tan(30)
    EXPECT_EQ(hip_faces, 5u);
    auto [gable, gable_faces] = top_height("roofGable(40)");
    EXPECT_NEAR(gable, 10.0 * std::tan(40 * M_PI / 180), 1e-4);
    EXPECT_EQ(gable_faces, 5u);  // two slopes, two gable ends, the bottom
    // The apex over the corners' mean; the first triangle (on the first,
    // 20 m edge, 15 m from the centre) rises at the angle.
    auto [pyr, pyr_faces] = top_height("roofPyramid(45)");
    EXPECT_NEAR(pyr, 15.0, 1e-4);
    EXPECT_EQ(pyr_faces, 5u);
    auto [shed, shed_faces] = top_height("roofShed(20)");
    EXPECT_NEAR(shed, 30.0 * std::tan(20 * M_PI / 180), 1e-4);  // rises across the 30 m depth
    (void)shed_faces;
    // Every hip plane rises at 30 degrees: normal.y = cos(30); the bottom faces down.
    Result r = run("Lot --> extrude(6) comp(f) { top : roofHip(30) R }\nR --> comp(f) { all : F. }");
    int down = 0;
    for (const Leaf* l : leaves_named(r.model, "F")) {
        const TriMesh& m = r.model.meshes[std::size_t(l->mesh)];
        ASSERT_FALSE(m.normals.empty());
        if (m.normals[0].y < -0.999f) {
            ++down;
            continue;
        }
        EXPECT_NEAR(m.normals[0].y, std::cos(M_PI / 6), 1e-4);
    }
    EXPECT_EQ(down, 1);
}

TEST(Subdivision, OffsetSetbackInnerRectangleShapeL) {
    // offset(-2) of the 20 x 30 lot: inside 16 x 26, border = the rest.
    Result r = run("Lot --> offset(-2) { inside : In. | border : Bd. }");
    Box3 in = leaf_box(r.model, one_leaf(r.model, "In"));
    EXPECT_NEAR(in.size().x, 16.0, 1e-4);
    EXPECT_NEAR(in.size().z, 26.0, 1e-4);
    // setback(3) on the front edge: a 20 x 3 strip and a 20 x 27 remainder.
    Result s = run("Lot --> setback(3) { front : Strip. | remainder : Rest. }");
    Box3 strip = leaf_box(s.model, one_leaf(s.model, "Strip"));
    EXPECT_NEAR(strip.size().z, 3.0, 1e-4);
    EXPECT_NEAR(strip.max.z, 0.0, 1e-4);  // the front edge is the first edge, at z = 0
    EXPECT_NEAR(leaf_box(s.model, one_leaf(s.model, "Rest")).size().z, 27.0, 1e-4);
    // innerRectangle of an L-shaped lot (10 x 10 with a 6 x 6 notch): the largest
    // axis-aligned rectangle is 10 x 4 (area 40).
    Result ir = run("Lot --> innerRectangle(scope) { shape : S. | remainder : Rm. }", {l_shaped_lot()});
    Box3 sb = leaf_box(ir.model, one_leaf(ir.model, "S"));
    EXPECT_NEAR(sb.size().x * sb.size().z, 40.0, 0.05);
    EXPECT_EQ(leaves_named(ir.model, "Rm").size(), 1u);
    // shapeL(5, 4) on 20 x 30: the L covers 20*5 + 4*25 = 200 m2.
    Result sl = run("Lot --> shapeL(5, 4) { shape : L. | remainder : Rm. }");
    const Leaf& l = one_leaf(sl.model, "L");
    ASSERT_GE(l.mesh, 0);
    const TriMesh& m = sl.model.meshes[std::size_t(l.mesh)];
    double area = 0;
    for (std::size_t i = 0; i < m.indices.size(); i += 3) {
        glm::vec3 a = m.positions[m.indices[i]], b = m.positions[m.indices[i + 1]], c = m.positions[m.indices[i + 2]];
        area += 0.5 * glm::length(glm::cross(b - a, c - a));
    }
    EXPECT_NEAR(area, 200.0, 1e-3);
    Box3 rm = leaf_box(sl.model, one_leaf(sl.model, "Rm"));
    EXPECT_NEAR(rm.size().x, 16.0, 1e-4);
    EXPECT_NEAR(rm.size().z, 25.0, 1e-4);
}

// Dynamic import calls: alias(attr = value, ...).Rule derives the imported
// rule with those attributes set, for that call only.
TEST(DeriveImports, ImportCallSetsTheImportsAttributes) {
    fs::path dir = fs::temp_directory_path() / "proclod_import_call";
    fs::create_directories(dir);
    std::ofstream(dir / "plant.cga") << "attr Name = \"Oak\"\nattr Height = 4\nGenerate --> extrude(Height) Trunk.\n";
    std::ofstream(dir / "main.cga")
        << "import Plant : \"plant.cga\"\n"
           "Lot --> split(x){ ~1: Plant(Name = \"Palm\", Height = 3 * 3).Generate | ~1: Plant.Generate }\n";
    Diagnostics d;
    auto p = load_program((dir / "main.cga").string(), d);
    ASSERT_TRUE(p);
    EXPECT_EQ(d.error_count(), 0);
    Model m = derive(*p, {rectangle_lot(10, 10)}, {}, d);
    auto trunks = leaves_named(m, "Trunk");
    ASSERT_EQ(trunks.size(), 2u);
    EXPECT_NEAR(leaf_box(m, *trunks[0]).size().y, 9.0, 1e-9);
    EXPECT_NEAR(leaf_box(m, *trunks[1]).size().y, 4.0, 1e-9);

    // The form prints back as written and parses to the same AST.
    auto f = parse_file((dir / "main.cga").string(), d);
    std::string text = print_file(*f);
    EXPECT_NE(text.find("Plant(Name = \"Palm\", Height = 3 * 3).Generate"), std::string::npos) << text;
    auto again = parse_source(text, "again.cga", d);
    EXPECT_TRUE(same_ast(*f, *again));

    // An attribute the import does not have is an error at its value.
    std::ofstream(dir / "bad.cga") << "import Plant : \"plant.cga\"\nLot --> Plant(Hieght = 2).Generate\n";
    Diagnostics bad;
    load_program((dir / "bad.cga").string(), bad);
    ASSERT_EQ(bad.error_count(), 1);
    EXPECT_EQ(bad.all()[0].message, "import 'Plant' has no attribute 'Hieght'");
    EXPECT_EQ(bad.all()[0].loc.line, 2);
    EXPECT_EQ(bad.all()[0].loc.column, 24);
    fs::remove_all(dir);
}

// Found by fuzzing (fuzz/crashes/): each once undefined behaviour or a bad print.
TEST(FuzzRegressions, NonFiniteCompSelectorSelectsNothing) {
    Result r = run("attr e = 0\nLot --> extrude(2) comp(f){ (0/e)*1e300 : A | all : B }\n");
    EXPECT_EQ(r.errors, 0);
    EXPECT_TRUE(leaves_named(r.model, "A").empty());
    EXPECT_EQ(leaves_named(r.model, "B").size(), 6u);
}

TEST(FuzzRegressions, ImportCallWithDottedRulePrintsBack) {
    Diagnostics d;
    auto f = parse_source("import P : \"p.cga\"\nLot --> P(a = 1).B.C\n", "t.cga", d);
    ASSERT_TRUE(f);
    const std::string text = print_file(*f);
    EXPECT_NE(text.find("P(a = 1).B.C"), std::string::npos) << text;
    auto g = parse_source(text, "t2.cga", d);
    EXPECT_TRUE(same_ast(*f, *g));
    EXPECT_EQ(d.error_count(), 0);
}

// Found by fuzzing: a face index near INT_MAX overflowed the range check.
TEST(FuzzRegressionsObj, HugeFaceIndexIsAnError) {
    const auto path = std::filesystem::temp_directory_path() / "proclod_huge_index.obj";
    std::ofstream(path) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1077777777 2 2\n";
    proclod::TriMesh m;
    std::string error;
    EXPECT_FALSE(proclod::load_obj(path.string(), m, error));
    EXPECT_FALSE(error.empty());
    std::filesystem::remove(path);
}

TEST(ReverseNormals, HoledLotExtrudesToTheSameVolume) {
    // reverseNormals turns the lot over, holes included (a face's holes run
    // against its outer loop), so the extrusion grows downwards and encloses
    // 72 m2 x 3.5 m, with every face pointing out of the solid.
    Result plain = run("Lot --> extrude(3.5) Mass.", {holed_lot()});
    Result flipped = run("Lot --> reverseNormals extrude(3.5) Mass.", {holed_lot()});
    ASSERT_EQ(plain.errors + flipped.errors, 0);
    EXPECT_NEAR(signed_volume(plain.model, "Mass"), 252.0, 1e-3);
    EXPECT_NEAR(signed_volume(flipped.model, "Mass"), 252.0, 1e-3);
    EXPECT_NEAR(leaf_box(flipped.model, one_leaf(flipped.model, "Mass")).min.y, -3.5, 1e-5);
    Result twice = run("Lot --> reverseNormals reverseNormals extrude(3.5) Mass.", {holed_lot()});
    EXPECT_NEAR(signed_volume(twice.model, "Mass"), 252.0, 1e-3);
    EXPECT_NEAR(leaf_box(twice.model, one_leaf(twice.model, "Mass")).max.y, 3.5, 1e-5);
}

TEST(ReverseNormals, FlippedFaceKeepsItsCourtyardOpen) {
    // Triangulated, the turned-over lot covers 72 m2, not 80 + 8.
    Result r = run("Lot --> reverseNormals Top.", {holed_lot()});
    ASSERT_EQ(r.errors, 0);
    const Leaf& l = one_leaf(r.model, "Top");
    ASSERT_GE(l.mesh, 0);
    const TriMesh& t = r.model.meshes[std::size_t(l.mesh)];
    double area = 0.0, down = 0.0;
    for (std::size_t k = 0; k + 2 < t.indices.size(); k += 3) {
        const vec3 a(t.positions[t.indices[k]]), b(t.positions[t.indices[k + 1]]), c(t.positions[t.indices[k + 2]]);
        const vec3 n = glm::cross(vec3(l.transform * glm::vec4(glm::vec3(b - a), 0.0f)),
                                  vec3(l.transform * glm::vec4(glm::vec3(c - a), 0.0f)));
        area += glm::length(n) / 2.0;
        down += -n.y / 2.0;
    }
    EXPECT_NEAR(area, 72.0, 1e-3);
    EXPECT_NEAR(down, 72.0, 1e-3);  // every triangle faces down
}

TEST(MaterialQueries, ColourReadsBackAsSet) {
    // CGA's material.color.* are the colour as set (sRGB): "#rrggbb" and
    // 0..1 components, not the linear values kept for rendering.
    Result r = run(R"(
Lot --> color("#808080") Rgb R G B
Rgb --> case material.color.rgb == "#808080" : Yes. else : No.
R --> case abs(material.color.r - 128 / 255) < 1e-6 : Yes. else : No.
G --> case abs(material.color.g - 128 / 255) < 1e-6 : Yes. else : No.
B --> case abs(material.color.b - 128 / 255) < 1e-6 : Yes. else : No.
)");
    ASSERT_EQ(r.errors, 0);
    EXPECT_EQ(leaves_named(r.model, "Yes").size(), 4u);
    EXPECT_EQ(leaves_named(r.model, "No").size(), 0u);
    // The model keeps the linear colour (glTF baseColorFactor).
    const Leaf& l = *leaves_named(r.model, "Yes").at(0);
    EXPECT_NEAR(r.model.materials.at(l.material).color.r, 0.2158605, 1e-6);
}

TEST(MaterialQueries, ComponentsSetOneByOneReadBack) {
    Result r = run(R"(
Lot --> color(0.25, 0.5, 1) set(material.color.g, 0.75) Check
Check --> case material.color.r == 0.25 && material.color.g == 0.75 && material.color.b == 1
                   && material.color.rgb == "#40bfff" : Yes.
          else : No.
)");
    ASSERT_EQ(r.errors, 0);
    EXPECT_EQ(leaves_named(r.model, "Yes").size(), 1u);
    Result hex = run(R"(
Lot --> set(material.color.rgb, "#336699") Check
Check --> case material.color.rgb == "#336699" && abs(material.color.b - 0.6) < 1e-6 : Yes. else : No.
)");
    ASSERT_EQ(hex.errors, 0);
    EXPECT_EQ(leaves_named(hex.model, "Yes").size(), 1u);
    // No colour set: white.
    Result white = run("Lot --> case material.color.rgb == \"#ffffff\" && material.color.r == 1 : Yes. else : No.");
    EXPECT_EQ(leaves_named(white.model, "Yes").size(), 1u);
}
