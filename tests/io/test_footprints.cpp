// Real-footprint lots: longitude/latitude GeoJSON projected to local metres
// (read_lots, geo_to_local), lot maps from OpenStreetMap tags to the city
// grammars (lot_map.hpp), and the city's rules run on the bundled district
// examples/city/footprints.geojson (tools/gen_footprints.cpp) with
// examples/city/osm.toml.
#include "interp/derive.hpp"
#include "proclod/io.hpp"
#include "proclod/lot_map.hpp"
#include "resolve/program.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;
using namespace proclod;

namespace {

const fs::path kCityDir = fs::path(PROCLOD_SOURCE_DIR) / "examples" / "city";
const fs::path kFootprints = kCityDir / "footprints.geojson";
const fs::path kOsmMap = kCityDir / "osm.toml";

std::string text(const Diagnostics& diags) {
    std::ostringstream s;
    diags.print(s);
    return s.str();
}

using proclod::test::read_file;

fs::path temp_dir(const std::string& name) { return proclod::test::fresh_temp_dir("footprints", name); }

std::string write_text(const fs::path& dir, const std::string& name, const std::string& content) {
    const fs::path p = dir / name;
    std::ofstream(p, std::ios::binary) << content;
    return p.string();
}

/// Signed area of a world loop seen from +y (x east, z = -north): positive when
/// counter-clockwise on the map.
double map_area(const std::vector<vec3>& loop) {
    double twice = 0.0;
    for (std::size_t i = 0; i < loop.size(); ++i) {
        const vec3& a = loop[i];
        const vec3& b = loop[(i + 1) % loop.size()];
        twice += a.x * (-b.z) - b.x * (-a.z);
    }
    return 0.5 * twice;
}

glm::dvec2 xz(const vec3& p) { return {p.x, p.z}; }

double segment_distance(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
    const glm::dvec2 ab = b - a;
    const double t = std::clamp(glm::dot(p - a, ab) / std::max(glm::dot(ab, ab), 1e-300), 0.0, 1.0);
    return glm::length(p - (a + t * ab));
}

bool inside_loop(glm::dvec2 p, const std::vector<vec3>& loop) {
    bool in = false;
    for (std::size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) {
        const glm::dvec2 a = xz(loop[i]), b = xz(loop[j]);
        if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
    }
    return in;
}

/// Distance on the map from p to the footprint (0 inside it; a hole is outside).
double footprint_distance(glm::dvec2 p, const Face& f) {
    bool in = inside_loop(p, f.outer);
    for (const auto& h : f.holes) in = in && !inside_loop(p, h);
    if (in) return 0.0;
    double d = 1e300;
    const auto edges = [&](const std::vector<vec3>& loop) {
        for (std::size_t i = 0; i < loop.size(); ++i)
            d = std::min(d, segment_distance(p, xz(loop[i]), xz(loop[(i + 1) % loop.size()])));
    };
    edges(f.outer);
    for (const auto& h : f.holes) edges(h);
    return d;
}

/// Andrew's monotone chain: the convex hull of the loop on the map, counter-clockwise.
std::vector<glm::dvec2> convex_hull(const std::vector<vec3>& loop) {
    std::vector<glm::dvec2> p;
    for (const vec3& q : loop) p.push_back(xz(q));
    std::sort(p.begin(), p.end(), [](glm::dvec2 a, glm::dvec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    const auto turn = [](glm::dvec2 o, glm::dvec2 a, glm::dvec2 b) {
        return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    };
    std::vector<glm::dvec2> h(2 * p.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        while (k >= 2 && turn(h[k - 2], h[k - 1], p[i]) <= 0) --k;
        h[k++] = p[i];
    }
    for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
        while (k >= t && turn(h[k - 2], h[k - 1], p[i]) <= 0) --k;
        h[k++] = p[i];
    }
    h.resize(k - 1);
    return h;
}

/// Distance from p to a convex polygon (0 inside: on one side of every edge).
double hull_distance(glm::dvec2 p, const std::vector<glm::dvec2>& hull) {
    bool left = true, right = true;
    double d = 1e300;
    for (std::size_t i = 0; i < hull.size(); ++i) {
        const glm::dvec2 a = hull[i], b = hull[(i + 1) % hull.size()];
        const double side = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
        left = left && side >= 0;
        right = right && side <= 0;
        d = std::min(d, segment_distance(p, a, b));
    }
    return left || right ? 0.0 : d;
}

/// The district as `proclod ... --lots footprints.geojson --lot-map osm.toml` reads it.
std::vector<Lot> district_lots(Diagnostics& diags) {
    LotSource source;
    std::vector<Lot> lots = read_lots(kFootprints.string(), diags, &source);
    LotMap map;
    EXPECT_TRUE(load_lot_map(kOsmMap.string(), map, diags)) << text(diags);
    apply_lot_map(map, lots, diags, source.streets);
    return lots;
}

// ======================================================================== projection

TEST(GeoProjection, MatchesTheEllipsoidsRadiiNearTheOrigin) {
    // WGS84 at 45 degrees: 1 degree of latitude is 111,131.78 m along the meridian
    // (M = a (1 - e2) / (1 - e2 sin^2)^1.5), 1 degree of longitude 78,846.84 m along
    // the parallel (N cos: a cos / (1 - e2 sin^2)^0.5).
    const GeoOrigin o{-35.0, 45.0};
    const glm::dvec2 north = geo_to_local(-35.0, 45.001, o), east = geo_to_local(-34.999, 45.0, o);
    EXPECT_NEAR(north.y, 111.131777, 1e-4);
    EXPECT_NEAR(north.x, 0.0, 1e-9);
    EXPECT_NEAR(east.x, 78.846835, 1e-4);
    // The parallel curves north of the tangent plane's east axis: d^2 tan(lat) / 2R.
    EXPECT_NEAR(east.y, 78.847 * 78.847 / (2 * 6388838.0), 2e-5);
    EXPECT_EQ(geo_to_local(-35.0, 45.0, o), glm::dvec2(0.0));
    // Across the antimeridian: 0.002 degrees of longitude apart at the equator.
    const GeoOrigin date_line{180.0, 0.0};
    EXPECT_NEAR(geo_to_local(-179.999, 0.0, date_line).x - geo_to_local(179.999, 0.0, date_line).x, 222.639, 0.002);
}

TEST(GeoProjection, BundledFootprintsAreProjectedAboutTheirCentre) {
    Diagnostics diags;
    LotSource source;
    const std::vector<Lot> lots = read_lots(kFootprints.string(), diags, &source);
    EXPECT_EQ(diags.error_count() + diags.warning_count(), 0) << text(diags);
    ASSERT_EQ(lots.size(), 34u);  // 33 buildings, one of them in two parts
    EXPECT_TRUE(source.geographic);
    EXPECT_TRUE(source.crs.empty());
    ASSERT_EQ(source.streets.size(), 2u);  // High Street and Cross Street, highway=* LineStrings
    EXPECT_EQ(source.streets[0].size(), 3u);
    EXPECT_NEAR(source.origin.lon, -35.0, 0.003);
    EXPECT_NEAR(source.origin.lat, 45.0, 0.003);
    Box3 all;
    std::size_t holes = 0;
    for (const Lot& lot : lots) {
        // Counter-clockwise outer rings and clockwise holes, whatever the file had.
        EXPECT_GT(map_area(lot.polygon.outer), 10.0) << lot.name;
        for (const auto& h : lot.polygon.holes) EXPECT_LT(map_area(h), -10.0) << lot.name;
        holes += lot.polygon.holes.size();
        for (std::size_t i = 0; i < lot.polygon.outer.size(); ++i)
            EXPECT_GT(glm::length(lot.polygon.outer[i] - lot.polygon.outer[(i + 1) % lot.polygon.outer.size()]), 0.5)
                << lot.name << ": repeated vertex " << i;
        for (const vec3& p : lot.polygon.outer) {
            all.extend(p);
            EXPECT_EQ(p.y, 0.0);
        }
    }
    EXPECT_EQ(holes, 1u);
    // The bounding box is centred on the origin, and as large as drawn (metres).
    EXPECT_NEAR(all.min.x + all.max.x, 0.0, 0.01);
    EXPECT_NEAR(all.min.z + all.max.z, 0.0, 0.01);
    EXPECT_GT(all.size().x, 200.0);
    EXPECT_LT(all.size().x, 320.0);

    // The courtyard block: outer 58 x 46 m, courtyard 32 x 20 m, drawn in metres and
    // written with 7 decimals (about 1 cm).
    const Lot& block = lots[0];
    ASSERT_EQ(block.polygon.holes.size(), 1u);
    EXPECT_NEAR(map_area(block.polygon.outer), 58.0 * 46.0, 1.5);
    EXPECT_NEAR(-map_area(block.polygon.holes[0]), 32.0 * 20.0, 0.6);
    std::vector<double> edges;
    for (std::size_t i = 0; i < 4; ++i) {
        const auto& h = block.polygon.holes[0];
        edges.push_back(glm::length(h[i] - h[(i + 1) % 4]));
    }
    std::sort(edges.begin(), edges.end());
    EXPECT_NEAR(edges[0], 20.0, 0.02);
    EXPECT_NEAR(edges[3], 32.0, 0.02);
    // OSM tags come through as text.
    EXPECT_EQ(block.attributes.at("building"), "apartments");
    EXPECT_EQ(block.attributes.at("building:levels"), "5");
}

TEST(GeoProjection, MetricFilesStayAsTheyAre) {
    Diagnostics diags;
    LotSource source;
    const std::vector<Lot> lots = read_lots((kCityDir / "lots.geojson").string(), diags, &source);
    EXPECT_EQ(lots.size(), 1436u);
    EXPECT_FALSE(source.geographic);
    EXPECT_EQ(diags.all().size(), 0u) << text(diags);
}

TEST(GeoProjection, CrsMemberDecides) {
    const fs::path dir = temp_dir("crs");
    const auto file = [&](const std::string& name, const std::string& crs, const std::string& ring) {
        return write_text(dir, name, R"({"type":"FeatureCollection",)" + crs +
                                         R"("features":[{"type":"Feature","properties":{},"geometry":{"type":"Polygon","coordinates":[)" +
                                         ring + "]}}]}");
    };
    const std::string small_degrees = "[[8.54,47.37],[8.5402,47.37],[8.5402,47.3701],[8.54,47.3701],[8.54,47.37]]";
    {
        // No crs, lon/lat-sized numbers, a polygon 15 x 11 m in degrees: projected.
        Diagnostics diags;
        LotSource s;
        const auto lots = read_lots(file("plain.geojson", "", small_degrees), diags, &s);
        ASSERT_EQ(lots.size(), 1u);
        EXPECT_TRUE(s.geographic);
        EXPECT_NEAR(s.origin.lon, 8.5401, 1e-9);
        EXPECT_NEAR(s.origin.lat, 47.37005, 1e-9);
        EXPECT_NEAR(map_area(lots[0].polygon.outer), 15.07 * 11.12, 0.5);
        EXPECT_EQ(diags.warning_count(), 0) << text(diags);
    }
    {
        // A metric crs: the same numbers are metres.
        Diagnostics diags;
        LotSource s;
        const auto lots = read_lots(
            file("utm.geojson", R"("crs":{"type":"name","properties":{"name":"urn:ogc:def:crs:EPSG::25832"}},)", small_degrees),
            diags, &s);
        ASSERT_EQ(lots.size(), 1u);
        EXPECT_FALSE(s.geographic);
        EXPECT_EQ(s.crs, "urn:ogc:def:crs:EPSG::25832");
        EXPECT_NEAR(map_area(lots[0].polygon.outer), 0.0002 * 0.0001, 1e-12);
    }
    {
        // CRS84 named: lon/lat even for a 2 km polygon (0.03 x 0.02 degrees).
        Diagnostics diags;
        LotSource s;
        const auto lots = read_lots(file("crs84.geojson",
                                         R"("crs":{"type":"name","properties":{"name":"urn:ogc:def:crs:OGC:1.3:CRS84"}},)",
                                         "[[8.5,47.3],[8.53,47.3],[8.53,47.32],[8.5,47.32],[8.5,47.3]]"),
                                    diags, &s);
        ASSERT_EQ(lots.size(), 1u);
        EXPECT_TRUE(s.geographic);
        // 0.03 degrees of longitude at 47.31 = 2,268.0 m, 0.02 of latitude 2,223.5 m.
        EXPECT_NEAR(map_area(lots[0].polygon.outer), 2268.0 * 2223.5, 2268.0 * 2223.5 * 1e-3);
    }
    {
        // Web Mercator: a 100 m square of the map at latitude 45 is 70.7 m on the ground.
        Diagnostics diags;
        LotSource s;
        const double y = 5621521.486;  // latitude 45
        std::ostringstream ring;
        ring.precision(12);
        ring << "[[1000," << y << "],[1100," << y << "],[1100," << y + 100 << "],[1000," << y + 100 << "],[1000," << y
             << "]]";
        const auto lots = read_lots(
            file("mercator.geojson", R"("crs":{"type":"name","properties":{"name":"EPSG:3857"}},)", ring.str()), diags,
            &s);
        ASSERT_EQ(lots.size(), 1u);
        EXPECT_TRUE(s.geographic);
        EXPECT_NEAR(s.origin.lat, 45.0, 0.001);
        EXPECT_NEAR(map_area(lots[0].polygon.outer), 70.71 * 70.71, 5.0);
    }
}

// ======================================================================== lot maps

TEST(LotMap, ReadsOsmNumbersAndColours) {
    EXPECT_EQ(parse_osm_number("17"), 17.0);
    EXPECT_EQ(parse_osm_number(" 17.5 m"), 17.5);
    EXPECT_EQ(parse_osm_number("17m"), 17.0);
    EXPECT_EQ(parse_osm_number("4;5"), 4.0);
    EXPECT_NEAR(*parse_osm_number("10 ft"), 3.048, 1e-12);
    EXPECT_NEAR(*parse_osm_number("10'"), 3.048, 1e-12);
    EXPECT_EQ(parse_osm_number("nine metres"), std::nullopt);
    EXPECT_EQ(parse_osm_number("12 km"), std::nullopt);
    EXPECT_EQ(parse_osm_number(""), std::nullopt);
    EXPECT_EQ(parse_color("#A0522D"), "#a0522d");
    EXPECT_EQ(parse_color("#abc"), "#aabbcc");
    EXPECT_EQ(parse_color("Light Grey"), "#d3d3d3");
    EXPECT_EQ(parse_color("brown"), "#a52a2a");
    EXPECT_EQ(parse_color("#12345"), std::nullopt);
    EXPECT_EQ(parse_color("sky"), std::nullopt);
}

TEST(LotMap, StartRulesAttributesAndFirstEdge) {
    const fs::path dir = temp_dir("map");
    Diagnostics diags;
    LotMap map;
    ASSERT_TRUE(load_lot_map(write_text(dir, "m.toml", R"(
[start_rule]
property = "building"
default = "Lot"
[start_rule.values]
apartments = "Apartment"

[footprint]
first_edge = "longest"

[[attribute]]
rule = "Apartment"
name = "apt.floors"
from = "building:levels"
round = true
min = 2
max = 10

[[attribute]]
rule = "Apartment"
name = "apt.floors"
from = "height"
scale = 0.5
offset = -1

[[attribute]]
name = "roof"
from = "roof:shape"
values = { hipped = "hip" }

[[attribute]]
name = "wall"
from = "building:colour"
color = true
)"),
                             map, diags))
        << text(diags);
    std::vector<Lot> lots(4);
    lots[0].attributes = {{"building", "apartments"}, {"building:levels", "12"}, {"height", "30"}, {"roof:shape", "hipped"}};
    lots[1].attributes = {{"building", "apartments"}, {"height", "9 m"}, {"roof:shape", "gabled"}, {"building:colour", "white"}};
    lots[2].attributes = {{"building", "yes"}, {"building:levels", "x"}, {"building:colour", "sky"}};
    lots[3].attributes = {{"building", "apartments"}, {"apt.floors", "3"}, {"height", "oops"}};
    lots[3].start_rule = "Custom";
    for (Lot& l : lots) l.name = "lot";
    // Edges 0-1 (2 m), 1-2 (4 m), 2-3 (2 m), 3-0 (4 m): the first of the two 4 m edges
    // comes first.
    lots[0].polygon.outer = {{0, 0, 0}, {0, 0, -2}, {-4, 0, -2}, {-4, 0, 0}};
    apply_lot_map(map, lots, diags);
    EXPECT_EQ(lots[0].start_rule, "Apartment");
    EXPECT_EQ(lots[0].attributes.at("apt.floors"), "10");  // levels win over height, clamped
    EXPECT_EQ(lots[0].attributes.at("roof"), "hip");
    EXPECT_EQ(lots[0].polygon.outer.front(), vec3(0, 0, -2));
    EXPECT_EQ(lots[1].attributes.at("apt.floors"), "3.5");  // from the height: -1 + 0.5 * 9
    EXPECT_EQ(lots[1].attributes.count("roof"), 0u);      // gabled is not listed
    EXPECT_EQ(lots[1].attributes.at("wall"), "#ffffff");
    EXPECT_EQ(lots[2].start_rule, "Lot");                 // the default
    EXPECT_EQ(lots[2].attributes.count("apt.floors"), 0u);
    EXPECT_EQ(lots[2].attributes.count("wall"), 0u);
    EXPECT_EQ(lots[3].start_rule, "Custom");              // the file's start rule stays
    EXPECT_EQ(lots[3].attributes.at("apt.floors"), "3");  // and so do its attributes
    EXPECT_EQ(diags.error_count(), 0) << text(diags);
    EXPECT_EQ(diags.warning_count(), 1) << text(diags);  // lot 2's colour "sky"
    EXPECT_NE(text(diags).find("'sky' is not a colour"), std::string::npos) << text(diags);
}

TEST(LotMap, NumbersThatAreNotAreWarnedAbout) {
    const fs::path dir = temp_dir("nan");
    Diagnostics diags;
    LotMap map;
    ASSERT_TRUE(load_lot_map(write_text(dir, "m.toml", "[[attribute]]\nname = \"f\"\nfrom = \"height\"\nround = true\n"), map,
                             diags));
    std::vector<Lot> lots(1);
    lots[0].name = "x.geojson:feature 4";
    lots[0].attributes = {{"height", "nine metres"}};
    apply_lot_map(map, lots, diags);
    EXPECT_EQ(lots[0].attributes.count("f"), 0u);
    ASSERT_EQ(diags.warning_count(), 1);
    EXPECT_NE(text(diags).find("x.geojson:feature 4: property 'height' = 'nine metres' is not a number"), std::string::npos)
        << text(diags);
}

TEST(LotMap, BadMapsAreErrorsWithPositions) {
    const fs::path dir = temp_dir("bad");
    Diagnostics diags;
    LotMap map;
    EXPECT_FALSE(load_lot_map(write_text(dir, "a.toml", "[[attribute]]\nname = \"f\"\nfrom = \"h\"\nscale = \"two\"\n"
                                                        "colour = true\n[footprint]\nfirst_edge = \"shortest\"\n"
                                                        "[start]\n"),
                              map, diags));
    const std::string t = text(diags);
    EXPECT_NE(t.find("a.toml:4:9: error: attribute.scale must be a finite number"), std::string::npos) << t;
    EXPECT_NE(t.find("a.toml:5:1: error: unknown key 'colour' in [[attribute]]"), std::string::npos) << t;
    EXPECT_NE(t.find("a.toml:7:14: error: footprint.first_edge must be \"as_given\", \"longest\" or \"street\""),
              std::string::npos)
        << t;
    EXPECT_NE(t.find("unknown key 'start'"), std::string::npos) << t;
    Diagnostics d2;
    EXPECT_FALSE(load_lot_map(write_text(dir, "b.toml", "[start_rule\n"), map, d2));
    EXPECT_NE(text(d2).find("invalid TOML"), std::string::npos) << text(d2);
    Diagnostics d3;
    EXPECT_FALSE(load_lot_map((dir / "missing.toml").string(), map, d3));
    EXPECT_NE(text(d3).find("lot map does not exist"), std::string::npos) << text(d3);
}

// ======================================================================== the district

TEST(Footprints, CommittedFileIsTheGeneratorsOutput) {
    const fs::path exe = fs::path(PROCLOD_CLI).parent_path() / "gen_footprints";
    ASSERT_TRUE(fs::exists(exe)) << exe << " not found: build the default target (tools/gen_footprints.cpp)";
    const fs::path dir = temp_dir("gen");
    const std::string cmd = "\"" + exe.string() + "\" --out \"" + (dir / "f.geojson").string() + "\" > /dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    EXPECT_TRUE(read_file(dir / "f.geojson") == read_file(kFootprints))
        << "examples/city/footprints.geojson differs from gen_footprints' output; regenerate it (examples/city/README.md)";
}

TEST(Footprints, OsmTagsPickTheGrammars) {
    Diagnostics diags;
    const std::vector<Lot> lots = district_lots(diags);
    EXPECT_EQ(diags.error_count() + diags.warning_count(), 0) << text(diags);
    std::map<std::string, int> by_rule;
    for (const Lot& lot : lots) ++by_rule[lot.start_rule];
    EXPECT_EQ(by_rule, (std::map<std::string, int>{
                           {"", 4}, {"Apartment", 7}, {"Office", 2}, {"RowHouse", 16}, {"ShopBlock", 5}}));
    // The courtyard block: five storeys from building:levels; the curved flats from
    // their height alone (16 m: 5 storeys of 3.4 + 3 x 4 + 0.9 = 16.3 m).
    EXPECT_EQ(lots[0].attributes.at("apt.floors"), "5");
    EXPECT_EQ(lots[0].attributes.at("apt.wall_color"), "#d8c8a8");
    int from_height = 0;
    for (const Lot& lot : lots)
        if (lot.start_rule == "Apartment" && !lot.attributes.count("building:levels")) {
            ++from_height;
            EXPECT_EQ(lot.attributes.at("apt.floors"), "5") << lot.name;
        }
    EXPECT_EQ(from_height, 1);
}

TEST(Footprints, RingsStartAtTheirStreetFront) {
    // The file's rings start anywhere; osm.toml's first_edge = "street" turns each to
    // start at the edge facing a street.
    Diagnostics diags;
    LotSource source;
    std::vector<Lot> raw = read_lots(kFootprints.string(), diags, &source);
    const std::vector<Lot> lots = district_lots(diags);
    ASSERT_EQ(raw.size(), lots.size());
    int moved = 0, fronted = 0;
    std::vector<std::string> unfronted;
    for (std::size_t i = 0; i < lots.size(); ++i) {
        const int front = street_front_edge(lots[i].polygon, source.streets);
        if (front < 0) {
            unfronted.push_back(lots[i].name.substr(lots[i].name.rfind(':') + 1));
            continue;
        }
        ++fronted;
        EXPECT_EQ(front, 0) << lots[i].name;
        moved += raw[i].polygon.outer.front() != lots[i].polygon.outer.front();
        // Rotated, not changed.
        EXPECT_TRUE(std::is_permutation(raw[i].polygon.outer.begin(), raw[i].polygon.outer.end(),
                                        lots[i].polygon.outer.begin()));
    }
    // All but the outhouse 64 m behind the High Street, out of reach: it keeps its
    // first edge.
    EXPECT_EQ(unfronted, std::vector<std::string>{"feature 23"});
    EXPECT_GE(moved, 20);
    // The seven terraced houses: their first edge is their frontage on the High Street,
    // 6.2-7.4 m wide and 9 m from its centre line (8 m carriageway, 1 m pavement).
    const auto& high_street = source.streets[0];
    for (std::size_t i = 1; i <= 7; ++i) {
        const auto& r = lots[i].polygon.outer;
        EXPECT_EQ(lots[i].start_rule, "RowHouse");
        const double width = glm::length(r[1] - r[0]);
        EXPECT_GE(width, 6.15) << lots[i].name;
        EXPECT_LE(width, 7.45) << lots[i].name;
        const glm::dvec2 mid = 0.5 * (xz(r[0]) + xz(r[1]));
        double d = 1e300;
        for (std::size_t k = 0; k + 1 < high_street.size(); ++k)
            d = std::min(d, segment_distance(mid, xz(high_street[k]), xz(high_street[k + 1])));
        EXPECT_NEAR(d, 9.0, 0.05) << lots[i].name;
    }
}

TEST(Footprints, CityRulesDeriveEveryBuildingInsideItsFootprint) {
    Diagnostics diags;
    const std::vector<Lot> lots = district_lots(diags);
    auto program = load_program((kCityDir / "city.cga").string(), diags);
    ASSERT_TRUE(program);
    ASSERT_EQ(diags.error_count(), 0) << text(diags);

    DeriveOptions options;
    options.threads = 1;
    std::uint64_t total = 0;
    for (const Lot& lot : lots) {
        Diagnostics d;
        const Model m = derive(*program, {lot}, options, d);
        EXPECT_EQ(d.error_count() + d.warning_count(), 0) << lot.name << "\n" << text(d);
        const std::uint64_t tris = m.triangle_count();
        total += tris;
        // Plausible: every building has facades with windows (no grammar makes fewer
        // than ~1,500 triangles on a 50 m2 footprint), none runs away.
        EXPECT_GE(tris, 1'000u) << lot.name << " (" << lot.start_rule << ")";
        EXPECT_LE(tris, 150'000u) << lot.name << " (" << lot.start_rule << ")";
        std::size_t inserts = 0;
        double worst = 0.0, top = 0.0, bottom = 0.0, units_out = 0.0;
        const std::uint32_t roof_unit = std::uint32_t(m.find_name_id("RoofUnitAsset"));
        const std::vector<glm::dvec2> hull = convex_hull(lot.polygon.outer);
        for (const Leaf& leaf : m.leaves) {
            if (leaf.mesh < 0) continue;
            inserts += leaf.asset >= 0;
            for (const glm::vec3& q : m.meshes[std::size_t(leaf.mesh)].positions) {
                const vec3 p = vec3(glm::dmat4(leaf.transform) * glm::dvec4(vec3(q), 1.0));
                if (leaf.rule == roof_unit) {
                    // office.cga centres its rooftop units in the scope, the footprint's
                    // bounding rectangle: on the L-shaped office that is beside the
                    // short arm, 1.4-2.8 m off the roof (examples/city/README.md, "Real
                    // footprints"). They are only held to the footprint's convex hull.
                    units_out = std::max(units_out, hull_distance(xz(p), hull));
                    continue;
                }
                worst = std::max(worst, footprint_distance(xz(p), lot.polygon));
                top = std::max(top, p.y);
                bottom = std::min(bottom, p.y);
            }
        }
        EXPECT_GT(inserts, 0u) << lot.name;
        // Nothing stands further out than the deepest asset, the apartments' glass
        // balconies (1.3 m), nothing below the ground or above a 12-storey tower.
        EXPECT_LE(worst, 1.5) << lot.name << " (" << lot.start_rule << ")";
        EXPECT_LE(units_out, 1.0) << lot.name << ": rooftop units outside the footprint's convex hull";
        EXPECT_GE(bottom, -1e-3) << lot.name;
        EXPECT_LE(top, 60.0) << lot.name;
    }
    EXPECT_GT(total, 300'000u);
    EXPECT_LT(total, 2'000'000u);
}

TEST(Footprints, OneAndTwoThreadsWriteTheSameModel) {
    Diagnostics diags;
    const std::vector<Lot> lots = district_lots(diags);
    auto program = load_program((kCityDir / "city.cga").string(), diags);
    ASSERT_TRUE(program);
    const fs::path dir = temp_dir("threads");
    std::string bytes[2];
    for (int threads : {1, 2}) {
        DeriveOptions options;
        options.threads = threads;
        const Model m = derive(*program, lots, options, diags);
        const fs::path out = dir / ("t" + std::to_string(threads) + ".glb");
        ASSERT_TRUE(write_model(m, out.string(), diags)) << text(diags);
        bytes[threads - 1] = read_file(out);
    }
    EXPECT_EQ(diags.error_count() + diags.warning_count(), 0) << text(diags);
    EXPECT_GT(bytes[0].size(), 900'000u);  // the district: about 1 MB
    EXPECT_TRUE(bytes[0] == bytes[1]) << "1 and 2 threads wrote different GLBs";
}

TEST(Footprints, CliDerivesTheDistrict) {
    const fs::path dir = temp_dir("cli");
    const std::string cmd = std::string("\"") + PROCLOD_CLI + "\" derive \"" + (kCityDir / "city.cga").string() +
                            "\" --lots \"" + kFootprints.string() + "\" --lot-map \"" + kOsmMap.string() + "\" -o \"" +
                            (dir / "d.glb").string() + "\" > \"" + (dir / "out.txt").string() + "\" 2> \"" +
                            (dir / "err.txt").string() + "\"";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << read_file(dir / "err.txt");
    EXPECT_TRUE(fs::exists(dir / "d.glb"));
    const std::string err = read_file(dir / "err.txt");
    EXPECT_NE(err.find("note: longitude/latitude (WGS84) projected to metres"), std::string::npos) << err;
    EXPECT_EQ(err.find("warning"), std::string::npos) << err;
    EXPECT_EQ(err.find("error"), std::string::npos) << err;
}

}  // namespace
