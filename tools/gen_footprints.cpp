// gen_footprints: writes examples/city/footprints.geojson, building footprints of a
// made-up district in the form of an OpenStreetMap export, for running the city's
// grammars (examples/city/city.cga) on footprints that are not lots cut for them.
//
//   gen_footprints [--out footprints.geojson]
//
// No data is downloaded: the outlines below are drawn by hand, in metres, around
// lon -35.0, lat 45.0 (open Atlantic, so nothing real is there). They are what
// makes real footprints hard rather than pretty lots:
// - WGS84 longitude/latitude with 7 decimals (about 1 cm), as OSM stores them, and
//   no "crs" member (RFC 7946);
// - irregular outlines: L, T, U and Z plans, a perimeter block round a courtyard
//   (a polygon with a hole), a curved front, a 28-sided hall, an octagonal kiosk, a
//   cross-shaped church, a building in two parts (MultiPolygon), chamfered corners;
// - terraced houses sharing their party-wall nodes, with the extra nodes OSM puts
//   in a straight wall where a neighbour's wall meets it (collinear vertices);
// - both windings (RFC 7946 wants counter-clockwise outer rings; exports often do
//   not), some repeated vertices and doubled closing vertices;
// - OSM tags as strings: building, building:levels, height ("17", "31.5 m"),
//   roof:shape, building:colour, roof:colour, name, addr:*; some buildings have only
//   a height, some neither, some building=yes;
// - rings that start at an arbitrary vertex, not at the street front; the two
//   streets are in the file as highway=* LineStrings, so the front can be found.
//
// examples/city/osm.toml maps these tags onto the city grammars' start rules and
// attributes (proclod ... --lot-map). Output is deterministic (no randomness at all).
#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using glm::dvec2;
using Ring = std::vector<dvec2>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kLon0 = -35.0, kLat0 = 45.0;

// ------------------------------------------------------------------ shapes (metres)

/// Points of `local` (x along the building's front, y back from it) turned by
/// `degrees` counter-clockwise and moved to `at`.
Ring place(const Ring& local, dvec2 at, double degrees) {
    const double a = degrees * kPi / 180.0, c = std::cos(a), s = std::sin(a);
    Ring out;
    for (const dvec2& p : local) out.push_back(at + dvec2(c * p.x - s * p.y, s * p.x + c * p.y));
    return out;
}

Ring rect(double w, double d) { return {{0, 0}, {w, 0}, {w, d}, {0, d}}; }

/// Adds `n` evenly spaced nodes inside edge i (collinear vertices, as where a
/// neighbour's wall meets it).
Ring split_edge(Ring r, std::size_t i, int n) {
    const dvec2 a = r[i], b = r[(i + 1) % r.size()];
    Ring mid;
    for (int k = 1; k <= n; ++k) mid.push_back(a + (b - a) * (double(k) / (n + 1)));
    r.insert(r.begin() + std::ptrdiff_t(i + 1), mid.begin(), mid.end());
    return r;
}

Ring circle(double radius, int n, double phase = 0.0) {
    Ring r;
    for (int k = 0; k < n; ++k) {
        const double a = phase + 2.0 * kPi * k / n;
        r.push_back({radius * std::cos(a), radius * std::sin(a)});
    }
    return r;
}

Ring reversed(Ring r) { return {r.rbegin(), r.rend()}; }

// ------------------------------------------------------------------ features

struct Building {
    std::vector<std::vector<Ring>> polygons;  ///< each: outer ring, then holes
    std::vector<std::pair<std::string, std::string>> tags;
    bool clockwise = false;   ///< write the outer rings clockwise (holes the other way)
    bool repeat_vertex = false;   ///< write vertex 1 twice
    bool double_close = false;    ///< write the closing vertex twice
};

double signed_area(const Ring& r) {
    double a = 0.0;
    for (std::size_t i = 0; i < r.size(); ++i) {
        const dvec2 p = r[i], q = r[(i + 1) % r.size()];
        a += p.x * q.y - q.x * p.y;
    }
    return 0.5 * a;
}

Ring oriented(Ring r, bool ccw) { return (signed_area(r) > 0) == ccw ? r : reversed(std::move(r)); }

/// Metres east/north of (kLon0, kLat0) -> lon/lat on the WGS84 ellipsoid, to first
/// order (meridian and prime-vertical radii at kLat0): within millimetres of the
/// tangent-plane projection proclod reads them back with, over a few hundred metres.
dvec2 to_lon_lat(dvec2 m) {
    constexpr double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2.0 - f);
    const double phi = kLat0 * kPi / 180.0, w = 1.0 - e2 * std::sin(phi) * std::sin(phi);
    const double meridian = a * (1.0 - e2) / std::pow(w, 1.5), prime = a / std::sqrt(w);
    return {kLon0 + m.x / (prime * std::cos(phi)) * 180.0 / kPi, kLat0 + m.y / meridian * 180.0 / kPi};
}

std::string json_text(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
    }
    return out + "\"";
}

/// `start`: the vertex the ring is written from (OSM's first node is arbitrary).
std::string ring_json(const Ring& ring, const Building& b, std::size_t start) {
    Ring r = ring;
    std::rotate(r.begin(), r.begin() + std::ptrdiff_t(start % r.size()), r.end());
    if (b.repeat_vertex) r.insert(r.begin() + 1, r[1]);
    r.push_back(r.front());
    if (b.double_close) r.push_back(r.front());
    std::string out = "[";
    char buf[64];
    for (std::size_t i = 0; i < r.size(); ++i) {
        const dvec2 ll = to_lon_lat(r[i]);
        std::snprintf(buf, sizeof buf, "%s[%.7f,%.7f]", i ? "," : "", ll.x, ll.y);
        out += buf;
    }
    return out + "]";
}

std::string polygon_json(const std::vector<Ring>& rings, const Building& b, std::size_t start) {
    std::string out = "[";
    for (std::size_t i = 0; i < rings.size(); ++i) {
        const bool outer = i == 0;
        out += (i ? "," : "") + ring_json(oriented(rings[i], outer != b.clockwise), b, start + i);
    }
    return out + "]";
}

std::string feature_json(const Building& b, int id) {
    std::string props = "{\"@id\":\"way/" + std::to_string(id) + "\"";
    for (const auto& [k, v] : b.tags) props += "," + json_text(k) + ":" + json_text(v);
    props += "}";
    std::string geometry;
    // Rings start at a vertex that depends on the id, not at the street front.
    const std::size_t start = std::size_t(id) * 7 + 3;
    if (b.polygons.size() == 1) {
        geometry = "{\"type\":\"Polygon\",\"coordinates\":" + polygon_json(b.polygons[0], b, start) + "}";
    } else {
        geometry = "{\"type\":\"MultiPolygon\",\"coordinates\":[";
        for (std::size_t i = 0; i < b.polygons.size(); ++i)
            geometry += (i ? "," : "") + polygon_json(b.polygons[i], b, start + i);
        geometry += "]}";
    }
    return "{\"type\":\"Feature\",\"id\":\"way/" + std::to_string(id) + "\",\"properties\":" + props +
           ",\"geometry\":" + geometry + "}";
}

// ------------------------------------------------------------------ the district

/// The district, in metres east/north of (kLon0, kLat0). Two streets cross at the
/// origin: the high street runs 12 degrees north of east (16 m wide), the cross
/// street at right angles to it (14 m). Building fronts face the streets.
std::vector<Building> district() {
    const double street = 12.0;  // the high street's bearing, degrees from east
    // Street frame -> map: u along the high street, v across it.
    const auto at = [&](double u, double v) { return place({{u, v}}, {0, 0}, street)[0]; };
    std::vector<Building> out;
    const auto add = [&](std::vector<Ring> rings, std::vector<std::pair<std::string, std::string>> tags, bool cw = false,
                         bool repeat = false, bool dclose = false) {
        Building b;
        b.polygons.push_back(std::move(rings));
        b.tags = std::move(tags);
        b.clockwise = cw;
        b.repeat_vertex = repeat;
        b.double_close = dclose;
        out.push_back(std::move(b));
    };

    // ---- north-west: a perimeter block of flats round a courtyard (a hole).
    {
        Ring outer = split_edge(split_edge(rect(58, 46), 2, 2), 0, 3);  // nodes where neighbours' walls met
        Ring hole = place(rect(32, 20), {13, 13}, 0);
        add({place(outer, at(-73, 14), street), place(hole, at(-73, 14), street)},
            {{"building", "apartments"}, {"building:levels", "5"}, {"roof:shape", "flat"},
             {"building:colour", "#d8c8a8"}, {"addr:street", "High Street"}, {"addr:housenumber", "2"}},
            true);
    }
    // ---- north-east: a terrace of seven houses on the high street, sharing nodes.
    {
        const double widths[7] = {6.4, 7.1, 6.2, 6.8, 7.4, 6.5, 7.0};
        const double depths[7] = {11.5, 12.0, 11.0, 12.5, 11.0, 12.0, 11.5};
        const char* levels[7] = {"3", "2", "3", "2", "3", "3", "2"};
        const char* colours[7] = {"#b5654a", "brown", "#c48c6a", "beige", "#a0522d", "#b5654a", "#c8a070"};
        double u = 12.0;
        for (int k = 0; k < 7; ++k) {
            const double w = widths[k], d = depths[k];
            Ring r;
            if (k % 3 == 1) {
                // A narrower rear extension: an L of six corners.
                r = {{0, 0}, {w, 0}, {w, d}, {w - 2.6, d}, {w - 2.6, d + 4.0}, {0, d + 4.0}};
            } else {
                r = rect(w, d);
            }
            // The neighbours' front and rear corners sit on this house's side walls.
            if (k > 0 && depths[k - 1] < d) r.insert(r.end(), dvec2(0, depths[k - 1]));
            std::vector<std::pair<std::string, std::string>> tags{
                {"building", k == 0 || k == 6 ? "house" : "terrace"},
                {"building:levels", levels[k]},
                {"roof:shape", "gabled"},
                {"building:colour", colours[k]},
                {"roof:colour", k % 2 ? "#4f4541" : "darkgrey"},
                {"addr:street", "High Street"},
                {"addr:housenumber", std::to_string(11 + 2 * k)}};
            add({place(r, at(u, 9), street)}, std::move(tags), k % 2 == 1, k == 3, k == 5);
            u += w;
        }
    }
    // ---- north-east, behind: two detached houses, one with a bay window.
    add({place({{0, 0}, {4, 0}, {4.6, -1.2}, {7.4, -1.2}, {8, 0}, {11, 0}, {11, 9}, {0, 9}}, at(22, 40), street + 20)},
        {{"building", "detached"}, {"building:levels", "2"}, {"roof:shape", "gabled"}});
    add({place(rect(9.5, 8), at(48, 38), street - 35)}, {{"building", "house"}, {"building:levels", "1"}}, true);
    add({place({{0, 0}, {10, 0}, {10, 6}, {6, 6}, {6, 11}, {0, 11}}, at(62, 30), street + 8)},
        {{"building", "house"}, {"height", "7.5"}, {"roof:shape", "hipped"}}, false, false, true);

    // ---- south-east: an L-shaped office, a round market hall, a kiosk, a tower.
    add({place({{0, 0}, {42, 0}, {42, 14}, {14, 14}, {14, 32}, {0, 32}}, at(54, -9), street + 180)},
        {{"building", "office"}, {"building:levels", "8"}, {"height", "31.5 m"}, {"name", "Harbour House"},
         {"roof:shape", "flat"}});
    add({place(circle(13, 28), at(24, -42), 0)},
        {{"building", "retail"}, {"building:levels", "1"}, {"roof:shape", "dome"}, {"name", "Market Hall"}}, true);
    add({place(circle(3.4, 8, kPi / 8), at(45, -52), 0)}, {{"building", "kiosk"}, {"building:levels", "1"}});
    {
        // Chamfered corners: eight corners, every other edge 3 m.
        const Ring r{{3, 0}, {19, 0}, {22, 3}, {22, 19}, {19, 22}, {3, 22}, {0, 19}, {0, 3}};
        add({place(r, at(84, -9), street + 180)},
            {{"building", "office"}, {"building:levels", "12"}, {"height", "47"}, {"roof:colour", "grey"}}, false, true);
    }
    // ---- south-west: a U-shaped shop block, a T, a curved front, a Z, a church.
    add({place({{0, 0}, {36, 0}, {36, 22}, {26, 22}, {26, 9}, {10, 9}, {10, 22}, {0, 22}}, at(-12, -9), street + 180)},
        {{"building", "retail"}, {"building:levels", "4"}, {"roof:shape", "hipped"}, {"building:colour", "#c8b89a"}});
    add({place({{0, 0}, {30, 0}, {30, 10}, {20, 10}, {20, 24}, {10, 24}, {10, 10}, {0, 10}}, at(-52, -9), street + 180)},
        {{"building", "commercial"}, {"building:levels", "3"}, {"roof:shape", "flat"}}, true);
    {
        // A front bowed out to the street: an arc of 11 nodes.
        Ring r;
        for (int k = 0; k <= 10; ++k) {
            const double t = k / 10.0;
            r.push_back({24.0 * t, -3.0 * std::sin(kPi * t)});
        }
        r.push_back({24, 13});
        r.push_back({0, 13});
        add({place(r, at(-82, -12), street + 180)}, {{"building", "apartments"}, {"height", "16"}});
    }
    add({place({{0, 0}, {18, 0}, {18, 12}, {30, 12}, {30, 24}, {12, 24}, {12, 12}, {0, 12}}, at(-40, -45), street + 180)},
        {{"building", "residential"}, {"building:levels", "4"}, {"building:colour", "#e3d5b8"}}, false, false, true);
    {
        // A cross-shaped church: nave 30 x 10, transept 22 x 8.
        const Ring r{{0, 0}, {10, 0}, {10, 10}, {17, 10}, {17, 18}, {10, 18}, {10, 30},
                     {0, 30}, {0, 18}, {-7, 18}, {-7, 10}, {0, 10}};
        add({place(r, at(-75, -48), street + 90)}, {{"building", "yes"}, {"name", "St Brendan"}, {"height", "14"}});
    }
    // ---- one building in two parts (MultiPolygon), and some building=yes.
    {
        Building b;
        b.polygons.push_back({place(rect(20, 12), at(80, 40), street)});
        b.polygons.push_back({place(rect(12, 16), at(80, 58), street + 5)});
        b.tags = {{"building", "residential"}, {"building:levels", "3"}, {"name", "Courtyard Flats"}};
        out.push_back(std::move(b));
    }
    add({place({{0, 0}, {16, 0}, {13, 11}, {2, 11}}, at(-52, 70), street)}, {{"building", "yes"}});
    add({place({{0, 0}, {12, 0}, {14, 7}, {6, 12}, {-2, 7}}, at(-30, 75), street - 10)},
        {{"building", "yes"}, {"building:levels", "2"}}, true);
    add({place(rect(14, 10), at(-88, 64), street)}, {{"building", "yes"}, {"height", "nine metres"}});  // 64 m back

    // ---- the south side of the high street, east: three pairs of semi-detached houses.
    for (int k = 0; k < 3; ++k) {
        const double u = 96.0 + 22.0 * k;
        const char* levels = k == 1 ? "3" : "2";
        for (int half = 0; half < 2; ++half) {
            Ring r = rect(7.5, 10.5);
            if (half == 1) r = split_edge(r, 1, 1);  // the shared wall's mid node
            add({place(r, at(u + 7.5 * half, -9), street + 180)},
                {{"building", "semidetached_house"}, {"building:levels", levels}, {"roof:shape", "gabled"}},
                (k + half) % 2 == 1);
        }
    }
    // ---- the north side, east: a shop block on the corner of a lane, and flats.
    add({place({{0, 0}, {16, 0}, {16, 14}, {4, 14}, {0, 10}}, at(72, 9), street)},
        {{"building", "retail"}, {"building:levels", "3"}, {"roof:shape", "flat"}, {"addr:housenumber", "27"}});
    add({place(rect(22, 13), at(94, 9), street)},
        {{"building", "apartments"}, {"building:levels", "6"}, {"roof:colour", "#6e6b66"}}, true);
    add({place({{0, 0}, {20, 0}, {20, 12}, {8, 12}, {8, 20}, {0, 20}}, at(122, 9), street)},
        {{"building", "apartments"}, {"building:levels", "4;5"}});
    return out;
}

struct Street {
    std::vector<dvec2> line;
    std::vector<std::pair<std::string, std::string>> tags;
};

/// The street centre lines (OSM highway=* ways).
std::vector<Street> streets() {
    const double street = 12.0;
    const auto at = [&](double u, double v) { return place({{u, v}}, {0, 0}, street)[0]; };
    return {
        {{at(-140, 0), at(0, 0), at(175, 0)}, {{"highway", "secondary"}, {"name", "High Street"}, {"lanes", "2"}}},
        {{at(0, -95), at(0, 0), at(0, 100)}, {{"highway", "residential"}, {"name", "Cross Street"}}},
    };
}

std::string street_json(const Street& s, int id) {
    std::string props = "{\"@id\":\"way/" + std::to_string(id) + "\"";
    for (const auto& [k, v] : s.tags) props += "," + json_text(k) + ":" + json_text(v);
    props += "}";
    std::string coords = "[";
    char buf[64];
    for (std::size_t i = 0; i < s.line.size(); ++i) {
        const dvec2 ll = to_lon_lat(s.line[i]);
        std::snprintf(buf, sizeof buf, "%s[%.7f,%.7f]", i ? "," : "", ll.x, ll.y);
        coords += buf;
    }
    return "{\"type\":\"Feature\",\"id\":\"way/" + std::to_string(id) + "\",\"properties\":" + props +
           ",\"geometry\":{\"type\":\"LineString\",\"coordinates\":" + coords + "]}}";
}

}  // namespace

int main(int argc, char** argv) {
    std::string out = "footprints.geojson";
    for (int k = 1; k < argc; ++k) {
        const std::string a = argv[k];
        if (a == "--out" && k + 1 < argc) out = argv[++k];
        else {
            std::fprintf(stderr, "usage: gen_footprints [--out footprints.geojson]\n");
            return 2;
        }
    }
    const std::vector<Building> buildings = district();
    std::ostringstream s;
    s << "{\"type\":\"FeatureCollection\",\n\"generator\":\"proclod tools/gen_footprints.cpp: a made-up district "
         "drawn by hand, in the form of an OpenStreetMap export\",\n\"features\":[\n";
    std::size_t lots = 0;
    for (std::size_t i = 0; i < buildings.size(); ++i) {
        s << feature_json(buildings[i], int(1001 + i)) << ",\n";
        lots += buildings[i].polygons.size();
    }
    const std::vector<Street> ways = streets();
    for (std::size_t i = 0; i < ways.size(); ++i)
        s << street_json(ways[i], int(901 + i)) << (i + 1 < ways.size() ? ",\n" : "\n");
    s << "]}\n";
    std::ofstream f(out, std::ios::binary);
    f << s.str();
    f.close();
    if (!f) {
        std::fprintf(stderr, "gen_footprints: cannot write %s\n", out.c_str());
        return 1;
    }
    std::printf("%zu buildings (%zu footprints), %zu streets -> %s\n", buildings.size(), lots, ways.size(), out.c_str());
    return 0;
}
