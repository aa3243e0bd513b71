// The stats JSON's faces, vertices, reports and prints, on a model built by hand.
#include "proclod/io.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace proclod;
using json = nlohmann::json;

namespace {

/// Two rule meshes and an asset mesh used by two leaves.
Model counted_model() {
    Model m;
    m.names = {"A"};
    m.tag_sets = {{0}};
    m.materials = {Material{}};
    // A quad split into two triangles, its four corners written twice (two faces' worth).
    TriMesh quad;
    quad.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    quad.indices = {0, 1, 2, 3, 4, 5};
    quad.polygons = 1;
    // An asset mesh: two triangles on three distinct positions plus one, no polygon count.
    TriMesh asset;
    asset.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, 0}, {1, 1, 1}};
    asset.indices = {0, 1, 2, 3, 1, 4};
    m.meshes = {quad, asset};
    Leaf a;
    a.mesh = 0;
    Leaf b;
    b.mesh = 1;
    b.asset = 0;
    m.assets = {"x.obj"};
    m.asset_hashes = {1};
    m.leaves = {a, b, b, Leaf{}};
    ReportStats area;
    area.add(2.0);
    area.add(4.0);
    ReportStats kinds;
    kinds.strings["house"] = 3;
    m.stats.reports = {{"area", area}, {"kind", kinds}};
    m.stats.prints = {{"r.cga:1:9", "hello"}, {"r.cga:2:1", "3"}};
    return m;
}

TEST(StatsReports, FacesVerticesReportsAndPrintsByHand) {
    Diagnostics diags;
    const json j = json::parse(stats_json(counted_model(), diags));
    EXPECT_EQ(j["triangles"], 2 + 2 * 2);
    EXPECT_EQ(j["faces"], 1 + 2 * 2);     // the quad once, the asset's triangles per instance
    EXPECT_EQ(j["vertices"], 4 + 2 * 4);  // distinct positions per leaf
    EXPECT_EQ(j["reports"], json::parse(R"({"area": {"n": 2, "sum": 6.0, "avg": 3.0, "min": 2.0, "max": 4.0},
                                            "kind": {"n": 0, "sum": 0.0, "avg": null, "min": null, "max": null,
                                                     "strings": {"house": 3}}})"));
    EXPECT_EQ(j["prints"], json::parse(R"(["hello", "3"])"));
    const Model empty;
    const json e = json::parse(stats_json(empty, diags));
    EXPECT_EQ(e["faces"], 0);
    EXPECT_EQ(e["vertices"], 0);
    EXPECT_TRUE(e["reports"].is_object() && e["reports"].empty());
    EXPECT_TRUE(e["prints"].is_array() && e["prints"].empty());
}

TEST(StatsReports, MergingKeepsMinMaxAndAddsInOrder) {
    ReportStats a, b, none;
    a.add(5.0);
    b.add(-1.0);
    b.add(7.0);
    b.strings["s"] = 1;
    none.merge(a);
    none.merge(ReportStats{});
    none.merge(b);
    EXPECT_EQ(none.n, 3u);
    EXPECT_DOUBLE_EQ(none.sum, 11.0);
    EXPECT_DOUBLE_EQ(none.min, -1.0);
    EXPECT_DOUBLE_EQ(none.max, 7.0);
    EXPECT_EQ(none.strings.at("s"), 1u);
}

}  // namespace
