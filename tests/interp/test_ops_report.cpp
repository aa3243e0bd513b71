// report and print (ops_report.cpp), and the face and vertex counts of
// derived models: aggregation over a run, determinism across threads, and
// the order of prints.
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

using namespace proclod;

namespace {

test::Derived run(const std::string& rules, std::vector<Lot> lots = {rectangle_lot(20, 30)}, int threads = 0) {
    DeriveOptions o;
    o.threads = threads;
    return test::derive_text(rules, lots, o, "report.cga");
}

std::vector<std::string> prints(const Model& m) {
    std::vector<std::string> out;
    for (const PrintRecord& p : m.stats.prints) out.push_back(p.text);
    return out;
}

TEST(Report, AggregatesNSumMinAndMaxOverTheRun) {
    // The reference's facade report on a 20 x 30 lot extruded 10 m: facades
    // of 20 x 10 (two) and 30 x 10 (two).
    auto r = run("Lot --> extrude(10) comp(f) { side : Facade | top : Roof. }\n"
                 "Facade --> report(\"facades\", 1) report(\"facade.area\", geometry.area) X.");
    ASSERT_EQ(r.errors, 0) << r.messages;
    const ReportStats& facades = r.model.stats.reports.at("facades");
    EXPECT_EQ(facades.n, 4u);
    EXPECT_DOUBLE_EQ(facades.sum, 4.0);
    const ReportStats& area = r.model.stats.reports.at("facade.area");
    EXPECT_EQ(area.n, 4u);
    EXPECT_NEAR(area.sum, 1000.0, 1e-9);
    EXPECT_NEAR(area.min, 200.0, 1e-9);
    EXPECT_NEAR(area.max, 300.0, 1e-9);
}

TEST(Report, BoolsCountAsZeroOrOneAndStringsByText) {
    auto r = run("Lot --> report(\"b\", true) report(\"b\", false) report(\"b\", 1 < 2)\n"
                 "  report(\"kind\", \"house\") report(\"kind\", \"shop\") report(\"kind\", \"house\") X.");
    ASSERT_EQ(r.errors, 0) << r.messages;
    const ReportStats& b = r.model.stats.reports.at("b");
    EXPECT_EQ(b.n, 3u);
    EXPECT_DOUBLE_EQ(b.sum, 2.0);
    EXPECT_DOUBLE_EQ(b.min, 0.0);
    EXPECT_DOUBLE_EQ(b.max, 1.0);
    const ReportStats& kind = r.model.stats.reports.at("kind");
    EXPECT_EQ(kind.n, 0u);
    EXPECT_EQ(kind.strings.at("house"), 2u);
    EXPECT_EQ(kind.strings.at("shop"), 1u);
}

TEST(Report, AnArrayValueIsAnErrorAtTheValue) {
    auto r = run("Lot --> report(\"a\", [1, 2]) X.");
    EXPECT_NE(r.messages.find("report.cga:1:21: error: the value of 'report' is an array"), std::string::npos)
        << r.messages;
}

TEST(Report, LotsMergeInLotOrderWhateverTheThreads) {
    // Three lots 10, 20 and 30 m wide: sums 60, min 10, max 30; the prints in lot order.
    const std::vector<Lot> lots = {rectangle_lot(10, 10), rectangle_lot(20, 10), rectangle_lot(30, 10)};
    const std::string rules = "Lot --> report(\"w\", scope.sx) print(\"lot \" + scope.sx) X.";
    const auto one = run(rules, lots, 1), many = run(rules, lots, 3);
    ASSERT_EQ(one.errors, 0) << one.messages;
    for (const auto* r : {&one, &many}) {
        const ReportStats& w = r->model.stats.reports.at("w");
        EXPECT_EQ(w.n, 3u);
        EXPECT_DOUBLE_EQ(w.sum, 60.0);
        EXPECT_DOUBLE_EQ(w.min, 10.0);
        EXPECT_DOUBLE_EQ(w.max, 30.0);
        EXPECT_EQ(prints(r->model), (std::vector<std::string>{"lot 10", "lot 20", "lot 30"}));
    }
}

TEST(Print, AppendsStrOfTheValueInDerivationOrder) {
    // The reference's example: the split's index per floor; then str() of other types.
    auto r = run("Lot --> extrude(8) split(y) { 2 : print(\"idx: \" + split.index) X. }*");
    ASSERT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(prints(r.model), (std::vector<std::string>{"idx: 0", "idx: 1", "idx: 2", "idx: 3"}));
    r = run("Lot --> print(1.5) print([1, 2]) print(\"a\") print(false) X.");
    EXPECT_EQ(prints(r.model), (std::vector<std::string>{"1.5", "[1,2]", "a", "false"}));
    ASSERT_FALSE(r.model.stats.prints.empty());
    EXPECT_EQ(r.model.stats.prints[0].at, "report.cga:1:9");
}

TEST(Print, TheFunctionPrintsAndReturnsItsValue) {
    // The reference's print function: prints its argument and returns it, so
    // the extrusion is 5 high and "5" is printed once, at the call.
    auto r = run("Lot --> extrude(print(2 + 3)) X.");
    ASSERT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(prints(r.model), (std::vector<std::string>{"5"}));
    ASSERT_EQ(r.model.stats.prints.size(), 1u);
    EXPECT_EQ(r.model.stats.prints[0].at, "report.cga:1:17");
    EXPECT_NEAR(r.model.bounds().max.y, 5.0, 1e-9);
    // Every evaluation prints: once per split piece, in derivation order.
    r = run("Lot --> extrude(8) split(y) { 2 : s('1, print(split.index + 1), '1) X. }*");
    EXPECT_EQ(prints(r.model), (std::vector<std::string>{"1", "2", "3", "4"}));
}

TEST(Counts, FacesAsGeneratedAndVerticesSharedPerLeafOnly) {
    // One box leaf: 6 faces, 8 shared vertices, 12 triangles.
    auto r = run("Lot --> extrude(10) X.");
    ASSERT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(r.model.face_count(), 6u);
    EXPECT_EQ(r.model.vertex_count(), 8u);
    EXPECT_EQ(r.model.triangle_count(), 12u);
    // Its six faces as six leaves: nothing merged across shapes, 6 * 4 vertices.
    r = run("Lot --> extrude(10) comp(f) { side : S. | top : T. | bottom : B. }");
    ASSERT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(r.model.leaves.size(), 6u);
    EXPECT_EQ(r.model.face_count(), 6u);
    EXPECT_EQ(r.model.vertex_count(), 24u);
    // An L-shaped footprint is one face (of 6 vertices), four triangles.
    Lot l;
    for (auto [x, y] : std::vector<std::pair<double, double>>{{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}})
        l.polygon.outer.push_back(vec3(x, 0, -y));
    r = run("Lot --> X.", {l});
    EXPECT_EQ(r.model.face_count(), 1u);
    EXPECT_EQ(r.model.vertex_count(), 6u);
    EXPECT_EQ(r.model.triangle_count(), 4u);
}

}  // namespace
