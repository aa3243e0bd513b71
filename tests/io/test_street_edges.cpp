// A lot's street edges (Lot::street_edges) from a GeoJSON file: the
// "streetEdges" and "streetWidth" properties, and the street centre lines
// (highway=* LineStrings) the lots face (assign_street_edges); lot maps
// renumber them with the ring.
#include "proclod/io.hpp"
#include "proclod/lot_map.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using namespace proclod;

namespace {

std::string text(const Diagnostics& diags) {
    std::ostringstream s;
    diags.print(s);
    return s.str();
}

std::vector<Lot> read(const std::string& name, const std::string& json, Diagnostics& diags, LotSource* source = nullptr) {
    const fs::path dir = test::fresh_temp_dir("StreetEdges", name);
    const fs::path p = dir / "lots.geojson";
    std::ofstream(p) << json;
    return read_lots(p.string(), diags, source);
}

std::string feature(const std::string& properties, const std::string& ring) {
    return R"({"type":"Feature","properties":{)" + properties + R"(},"geometry":{"type":"Polygon","coordinates":[)" +
           ring + "]}}";
}

std::string collection(const std::vector<std::string>& features) {
    std::string s = R"({"type":"FeatureCollection","features":[)";
    for (std::size_t i = 0; i < features.size(); ++i) s += (i ? "," : "") + features[i];
    return s + "]}";
}

// A 20 x 10 rectangle, counter-clockwise on the map: edge 0 along y = 0
// (the south side), 1 the east, 2 the north, 3 the west side.
const std::string kCcw = "[[0,0],[20,0],[20,10],[0,10],[0,0]]";
// The same, clockwise: edge 0 is the west side (0,0) -> (0,10).
const std::string kCw = "[[0,0],[0,10],[20,10],[20,0],[0,0]]";

/// Whether stored edge `e` of `lot` joins map points a and b (either way).
bool joins(const Lot& lot, int e, glm::dvec2 a, glm::dvec2 b) {
    const auto& o = lot.polygon.outer;
    const vec3 p = o[std::size_t(e)], q = o[(std::size_t(e) + 1) % o.size()];
    const auto at = [](const vec3& v, glm::dvec2 m) { return std::abs(v.x - m.x) < 1e-9 && std::abs(-v.z - m.y) < 1e-9; };
    return (at(p, a) && at(q, b)) || (at(p, b) && at(q, a));
}

}  // namespace

TEST(StreetEdges, PropertyNamesEdgesOfTheRingAsWritten) {
    Diagnostics diags;
    auto lots = read("prop", collection({feature(R"("streetEdges":[1, 2])", kCcw)}), diags);
    ASSERT_EQ(lots.size(), 1u) << text(diags);
    EXPECT_EQ(diags.warning_count(), 0) << text(diags);
    EXPECT_EQ(lots[0].street_edges, (std::vector<int>{1, 2}));
    EXPECT_TRUE(joins(lots[0], 1, {20, 0}, {20, 10}));
    EXPECT_EQ(lots[0].attributes.count("streetEdges"), 0u);  // an array is no attribute
}

TEST(StreetEdges, AClockwiseRingKeepsItsStreetEdgesWhenTurned) {
    // Edge 0 of the clockwise ring is the west side; stored counter-clockwise
    // it is edge 2 ((0,10) -> (0,0)).
    Diagnostics diags;
    auto lots = read("cw", collection({feature(R"("streetEdges":[0])", kCw)}), diags);
    ASSERT_EQ(lots.size(), 1u);
    ASSERT_EQ(lots[0].street_edges.size(), 1u);
    EXPECT_TRUE(joins(lots[0], lots[0].street_edges[0], {0, 0}, {0, 10}));
    EXPECT_EQ(lots[0].street_edges[0], 2);
}

TEST(StreetEdges, RepeatedPointsDoNotShiftTheEdges) {
    // A repeated position (a zero-length edge 1) is dropped; edge 2 as
    // written, (20,0) -> (20,10), is edge 1 of the stored ring.
    Diagnostics diags;
    auto lots = read("rep", collection({feature(R"("streetEdges":[2])", "[[0,0],[20,0],[20,0],[20,10],[0,10],[0,0]]")}), diags);
    ASSERT_EQ(lots.size(), 1u);
    EXPECT_EQ(lots[0].street_edges, std::vector<int>{1});
}

TEST(StreetEdges, StreetWidthArrayGivesTheEdgesWithAStreet) {
    Diagnostics diags;
    auto lots = read("width", collection({feature(R"("streetWidth":[0, 12.5, 0, 8])", kCcw)}), diags);
    ASSERT_EQ(lots.size(), 1u);
    EXPECT_EQ(lots[0].street_edges, (std::vector<int>{1, 3}));
}

TEST(StreetEdges, BadPropertiesAreWarnedAboutAndIgnored) {
    Diagnostics diags;
    auto lots = read("bad", collection({feature(R"("streetEdges":"front")", kCcw), feature(R"("streetEdges":[0, 1.5])", kCcw),
                                        feature(R"("streetEdges":[-1])", kCcw), feature(R"("streetEdges":[0, 7])", kCcw),
                                        feature(R"("streetWidth":[0, "wide"])", kCcw)}),
                     diags);
    ASSERT_EQ(lots.size(), 5u) << text(diags);
    EXPECT_EQ(diags.error_count(), 0);
    EXPECT_EQ(diags.warning_count(), 5) << text(diags);
    const std::string t = text(diags);
    EXPECT_NE(t.find("feature 0: property \"streetEdges\" must be an array of edge indices"), std::string::npos) << t;
    EXPECT_NE(t.find("feature 3: street edge 7 is not an edge of the polygon (its outer ring has 4 edges)"), std::string::npos) << t;
    EXPECT_NE(t.find("feature 4: property \"streetWidth\" must be an array of numbers"), std::string::npos) << t;
    EXPECT_TRUE(lots[0].street_edges.empty());
    EXPECT_TRUE(lots[1].street_edges.empty());
    EXPECT_EQ(lots[3].street_edges, std::vector<int>{0});  // the good index stays
}

TEST(StreetEdges, FoundFromStreetCentreLines) {
    // A street along y = -6 (6 m south of the first lot's south edge), a
    // second lot behind the first (its south edge faces the first lot, not
    // the street), and a street 40 m east (beyond the 25 m reach).
    const std::string street = R"({"type":"Feature","properties":{"highway":"residential"},)"
                               R"("geometry":{"type":"LineString","coordinates":[[-50,-6],[80,-6]]}})";
    const std::string far = R"({"type":"Feature","properties":{"highway":"primary"},)"
                            R"("geometry":{"type":"LineString","coordinates":[[60,-50],[60,50]]}})";
    Diagnostics diags;
    LotSource source;
    auto lots = read("lines", collection({feature("", kCcw), feature("", "[[0,12],[20,12],[20,22],[0,22],[0,12]]"), street, far}),
                     diags, &source);
    ASSERT_EQ(lots.size(), 2u) << text(diags);
    EXPECT_EQ(source.streets.size(), 2u);
    EXPECT_EQ(lots[0].street_edges, std::vector<int>{0});
    EXPECT_TRUE(lots[1].street_edges.empty());
    // A street running across the edge (north-south, 3 m east of the east
    // side) is along the east edge only.
    const std::string cross = R"({"type":"Feature","properties":{"highway":"service"},)"
                              R"("geometry":{"type":"LineString","coordinates":[[23,-100],[23,100]]}})";
    auto lots2 = read("cross", collection({feature("", kCcw), cross}), diags);
    ASSERT_EQ(lots2.size(), 1u);
    EXPECT_EQ(lots2[0].street_edges, std::vector<int>{1});
    // A given property wins over the lines.
    auto lots3 = read("given", collection({feature(R"("streetEdges":[2])", kCcw), street}), diags);
    EXPECT_EQ(lots3[0].street_edges, std::vector<int>{2});
}

TEST(StreetEdges, LotMapsRenumberThemWithTheRing) {
    // first_edge = "longest" on a lot whose longest edge is edge 2: the ring
    // starts there, and street edge 2 becomes edge 0.
    Diagnostics diags;
    auto lots = read("map", collection({feature(R"("streetEdges":[2, 3])", "[[0,0],[10,0],[10,10],[-20,10],[0,0]]")}), diags);
    ASSERT_EQ(lots.size(), 1u);
    LotMap map;
    map.first_edge = LotMap::FirstEdge::Longest;
    apply_lot_map(map, lots, diags);
    EXPECT_EQ(lots[0].street_edges, (std::vector<int>{0, 1}));
    EXPECT_TRUE(joins(lots[0], 0, {10, 10}, {-20, 10}));
}
