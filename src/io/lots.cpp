// Lot readers: GeoJSON (RFC 7946) polygons and the faces of a Wavefront OBJ
// file, plus the W x D rectangle of --lot.
//
// GeoJSON positions [x, y] in metres map to world (x, 0, -y): east = +x,
// north = -z, so a ring counter-clockwise on the map is counter-clockwise
// seen from +y. RFC 7946 asks for CCW outer rings and CW holes but older
// files ignore it, so every ring is reoriented by the sign of its shoelace
// area. Bad input is reported and skipped; nothing here throws.
//
// Geographic files (RFC 7946 WGS84 longitude/latitude, as OpenStreetMap
// exports are) are projected to local metres: east/north on the plane tangent
// to the WGS84 ellipsoid at the centre of the data's bounding box (see
// geo_to_local). A file is geographic when its "crs" member names CRS84 or
// EPSG:4326; without a "crs" when every position is a valid longitude/latitude
// and no polygon is wider than 0.05 (5 km in degrees, 5 cm in metres). Web
// Mercator (EPSG:3857) is unprojected to lon/lat first; any other "crs" is
// taken to be metric. LineStrings with a "highway" property are street centre
// lines (LotSource::streets), not lots.
#include "proclod/io.hpp"
#include "proclod/lot_map.hpp"
#include "core/paths.hpp"
#include "core/files.hpp"
#include "assets/assets.hpp"
#include "geometry/polygon.hpp"

#include <nlohmann/json.hpp>
#include <tiny_obj_loader.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>

namespace proclod {

namespace {

using nlohmann::json;

SourceLoc file_loc(const std::string& path, int line = 0, int column = 0) {
    return SourceLoc{intern_path(path), line, column};
}

bool read_text(const std::string& path, std::string& text, Diagnostics& diags, std::uint64_t max_bytes) {
    std::string why;
    if (!read_input_file(path, text, why, max_bytes)) {
        diags.error(file_loc(path), "cannot read lot file: it " + why);
        return false;
    }
    return true;
}

// ------------------------------------------------------------------ rings

// Removes repeated consecutive points, including the closing copy of the
// first point that GeoJSON rings carry.
template <class Point>
void drop_repeated_points(std::vector<Point>& ring) {
    ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
    while (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
}

// Area small against the ring's extent: collinear points up to rounding.
bool is_degenerate(double area, double extent) {
    return !(std::abs(area) > 1e-10 * extent * extent);
}

template <class Point>
double extent_of(const std::vector<Point>& ring) {
    Point lo = ring.front(), hi = ring.front();
    for (const Point& p : ring) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    return glm::length(hi - lo);
}

// A vertex where the boundary doubles back on itself: the edges to its
// neighbours point the same way along one line (or one has no length). An
// out-and-back spike of any length adds no area but made the "zero area"
// test, which compares the area with the extent, refuse good lots.
bool is_spike(const vec2& a, const vec2& b, const vec2& c) {
    const vec2 u = a - b, v = c - b;
    const double lu = glm::length(u), lv = glm::length(v);
    if (lu == 0.0 || lv == 0.0) return true;
    return glm::dot(u, v) > 0.0 && std::abs(u.x * v.y - u.y * v.x) <= 1e-9 * lu * lv;
}
bool is_spike(const vec3& a, const vec3& b, const vec3& c) {
    const vec3 u = a - b, v = c - b;
    const double lu = glm::length(u), lv = glm::length(v);
    if (lu == 0.0 || lv == 0.0) return true;
    return glm::dot(u, v) > 0.0 && glm::length(glm::cross(u, v)) <= 1e-9 * lu * lv;
}

// Removes spike vertices (and the repeated points they leave) from a closed
// ring, in linear time; returns how many vertices went.
template <class Point>
std::size_t remove_spikes(std::vector<Point>& ring) {
    const std::size_t before = ring.size();
    std::vector<Point> out;
    out.reserve(ring.size());
    for (const Point& p : ring) {
        out.push_back(p);
        while (out.size() >= 3 && is_spike(out[out.size() - 3], out[out.size() - 2], out.back()))
            out.erase(out.end() - 2);
    }
    // Where the ring closes: the last vertices against the first ones.
    for (bool changed = true; changed && out.size() >= 3;) {
        const std::size_t n = out.size();
        changed = true;
        if (is_spike(out[n - 2], out[n - 1], out[0])) out.pop_back();
        else if (is_spike(out[n - 1], out[0], out[1])) out.erase(out.begin());
        else changed = false;
    }
    ring = std::move(out);
    return before - ring.size();
}

// Two edges of a polygon's rings that cross at a point inside both.
struct Crossing {
    std::size_t ring_a = 0, ring_b = 0;
    vec2 at{0.0};
};

// The first crossing of edges among `rings` (closed, in the plane), found by
// a sweep over x: only edges whose x ranges overlap are compared. Edges that
// share a vertex, touch or overlap along a line do not count (a ring may touch
// itself at a vertex, as OpenStreetMap rings do). Gives up (no crossing) after
// `budget` edge pairs, so a pathological ring costs bounded time.
std::optional<Crossing> find_crossing(const std::vector<std::vector<vec2>>& rings,
                                      std::uint64_t budget = 50'000'000) {
    struct Edge {
        double x0, x1;
        std::size_t ring, index;
        vec2 a, b;
    };
    std::vector<Edge> edges;
    for (std::size_t r = 0; r < rings.size(); ++r)
        for (std::size_t i = 0, n = rings[r].size(); i < n && n >= 3; ++i) {
            const vec2 a = rings[r][i], b = rings[r][(i + 1) % n];
            edges.push_back({std::min(a.x, b.x), std::max(a.x, b.x), r, i, a, b});
        }
    std::sort(edges.begin(), edges.end(), [](const Edge& l, const Edge& r) { return l.x0 < r.x0; });
    const auto orient = [](const vec2& p, const vec2& q, const vec2& t) {
        const double v = (q.x - p.x) * (t.y - p.y) - (q.y - p.y) * (t.x - p.x);
        return v > 0.0 ? 1 : v < 0.0 ? -1 : 0;
    };
    std::vector<const Edge*> active;
    std::uint64_t tests = 0;
    for (const Edge& e : edges) {
        std::size_t keep = 0;
        for (const Edge* o : active) {
            if (o->x1 < e.x0) continue;  // passed: dropped
            active[keep++] = o;
            if (++tests > budget) return std::nullopt;
            if (std::max(o->a.y, o->b.y) < std::min(e.a.y, e.b.y) || std::max(e.a.y, e.b.y) < std::min(o->a.y, o->b.y))
                continue;
            if (o->ring == e.ring) {
                const std::size_t n = rings[e.ring].size(), d = o->index > e.index ? o->index - e.index : e.index - o->index;
                if (d == 1 || d == n - 1) continue;  // neighbours share a vertex
            }
            if (orient(o->a, o->b, e.a) * orient(o->a, o->b, e.b) < 0 && orient(e.a, e.b, o->a) * orient(e.a, e.b, o->b) < 0) {
                // Where: the intersection of the two lines.
                const vec2 r = o->b - o->a, s = e.b - e.a;
                const double t = ((e.a.x - o->a.x) * s.y - (e.a.y - o->a.y) * s.x) / (r.x * s.y - r.y * s.x);
                return Crossing{o->ring, e.ring, o->a + t * r};
            }
        }
        active.resize(keep);
        active.push_back(&e);
    }
    return std::nullopt;
}

// "the outer ring crosses itself near x = 3, y = 4"; `first` names ring 0.
std::string crossing_text(const Crossing& c, const char* x, const char* y, const char* unit = "",
                          const char* first = "the outer ring") {
    const auto ring = [first](std::size_t r) { return r == 0 ? std::string(first) : "hole " + std::to_string(r); };
    std::ostringstream at;
    at.precision(10);
    at << x << " = " << c.at.x << ", " << y << " = " << c.at.y << unit;
    return c.ring_a == c.ring_b ? ring(c.ring_a) + " crosses itself near " + at.str()
                                : ring(std::min(c.ring_a, c.ring_b)) + " and " + ring(std::max(c.ring_a, c.ring_b)) +
                                      " cross near " + at.str();
}

// Reads a GeoJSON linear ring. Returns false with `problem` set when it is
// not an array of positions with finite numbers.
bool parse_ring(const json& ring, std::vector<vec2>& out, std::string& problem) {
    if (!ring.is_array()) {
        problem = "a ring is not an array of positions";
        return false;
    }
    out.clear();
    out.reserve(ring.size());
    for (const json& position : ring) {
        if (!position.is_array() || position.size() < 2 || !position[0].is_number() || !position[1].is_number()) {
            problem = "a position is not an array of two or three numbers";
            return false;
        }
        const vec2 p(position[0].get<double>(), position[1].get<double>());
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
            problem = "a coordinate is NaN or infinite";
            return false;
        }
        out.push_back(p);
    }
    return true;
}

std::vector<vec3> to_world(std::vector<vec2> ring, bool counter_clockwise) {
    if ((geometry::signed_area(ring) > 0) != counter_clockwise) std::reverse(ring.begin(), ring.end());
    std::vector<vec3> world;
    world.reserve(ring.size());
    for (const vec2& p : ring) world.emplace_back(p.x, 0.0, -p.y);
    return world;
}

// ---------------------------------------------------------------- GeoJSON

// Where a polygon came from: "feature 3", "feature 3, polygon 1", ...
struct Origin {
    const std::string& path;
    std::string where;

    std::string lot_name() const { return where.empty() ? path : path + ":" + where; }
    std::string prefix() const { return where.empty() ? std::string() : where + ": "; }
};

class GeoJsonReader {
public:
    GeoJsonReader(const std::string& path, Diagnostics& diags, const Limits& limits)
        : path_(path), diags_(diags), limits_(limits) {}
    std::vector<Lot> read();
    const LotSource& source() const { return source_; }

private:
    void read_root(const json& root);
    void read_feature(const json& feature, const std::string& where);
    void read_geometry(const json& geometry, const Lot& base, const std::string& where);
    void read_polygon(const json& rings, const Lot& base, const Origin& origin);
    void read_street(const json& geometry, bool multi, const Origin& origin);
    void apply_properties(const json& properties, Lot& lot) const;
    void warn(const Origin& origin, const std::string& message) {
        diags_.warning(file_loc(path_), origin.prefix() + message);
    }
    void read_crs(const json& root);
    void project_geographic();
    void drop_crossing_polygons();
    void read_street_edges(const json& properties, const Origin& origin);
    std::vector<int> street_edges_of(const std::vector<vec2>& ring, const Origin& origin) const;

    const std::string& path_;
    Diagnostics& diags_;
    const Limits& limits_;
    std::vector<Lot> lots_;
    LotSource source_;
    // The feature's "streetEdges" (or "streetWidth" array) property: edge
    // indices of its outer rings as written, and those rings' positions
    // (set while its polygons are read). has_street_: the property was given.
    bool has_street_ = false;
    std::vector<long long> street_given_;
    std::vector<vec2> raw_ring_;
    enum class Crs { Unknown, Geographic, WebMercator, Metric } crs_ = Crs::Unknown;
};

// nlohmann reports the byte offset just past the offending character. Lines
// end at LF, CRLF or a lone CR, as in the rule files' lexer.
void line_column(const std::string& text, std::size_t byte, int& line, int& column) {
    const std::size_t pos = std::min(byte > 0 ? byte - 1 : 0, text.size());
    line = 1;
    std::size_t line_start = 0;
    for (std::size_t i = 0; i < pos; ++i)
        if (text[i] == '\n' || (text[i] == '\r' && (i + 1 >= text.size() || text[i + 1] != '\n'))) {
            ++line;
            line_start = i + 1;
        }
    column = 1;  // in characters: UTF-8 continuation bytes do not count
    for (std::size_t i = line_start; i < pos; ++i)
        if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) ++column;
}

// "[json.exception.parse_error.101] parse error at line 1, column 5: syntax
// error ..." -> "syntax error ...": the position goes into the SourceLoc.
std::string parse_error_text(const std::string& what) {
    const std::size_t column = what.find("column ");
    if (column != std::string::npos) {
        const std::size_t colon = what.find(": ", column);
        return colon == std::string::npos ? what : what.substr(colon + 2);
    }
    const std::size_t bracket = what.find("] ");  // "[json.exception.out_of_range.406] ..."
    return what.compare(0, 1, "[") == 0 && bracket != std::string::npos ? what.substr(bracket + 2) : what;
}

std::vector<Lot> GeoJsonReader::read() {
    std::string text;
    if (!read_text(path_, text, diags_, limits_.max_input_bytes)) return {};
    json root;
    try {
        root = json::parse(text);
    } catch (const json::parse_error& e) {
        int line = 0, column = 0;
        line_column(text, e.byte, line, column);
        diags_.error(file_loc(path_, line, column), "invalid JSON: " + parse_error_text(e.what()));
        return {};
    } catch (const json::out_of_range& e) {
        // A number too large for a double (JSON's only way to spell infinity).
        // nlohmann gives no offset here, but names the literal: find it.
        const std::string what = e.what();
        const std::size_t open = what.find("parsing '");
        const std::size_t close = open == std::string::npos ? open : what.find('\'', open + 9);
        int line = 0, column = 0;
        if (close != std::string::npos) {
            const std::size_t at = text.find(what.substr(open + 9, close - open - 9));
            if (at != std::string::npos) line_column(text, at + 1, line, column);
        }
        diags_.error(file_loc(path_, line, column), "invalid JSON: " + parse_error_text(what));
        return {};
    }
    read_crs(root);
    read_root(root);
    project_geographic();
    drop_crossing_polygons();
    assign_street_edges(lots_, source_.streets);
    return std::move(lots_);
}

void GeoJsonReader::read_root(const json& root) {
    const std::string type = root.is_object() && root.contains("type") && root["type"].is_string()
                                 ? root["type"].get<std::string>()
                                 : std::string();
    if (type == "FeatureCollection") {
        const auto features = root.find("features");
        if (features == root.end() || !features->is_array()) {
            diags_.error(file_loc(path_), "FeatureCollection has no \"features\" array");
            return;
        }
        for (std::size_t i = 0; i < features->size(); ++i)
            read_feature((*features)[i], "feature " + std::to_string(i));
    } else if (type == "Feature") {
        read_feature(root, "feature 0");
    } else if (!type.empty()) {
        read_geometry(root, Lot{}, "");
    } else {
        diags_.error(file_loc(path_), "not GeoJSON: expected an object with a \"type\" "
                                      "(FeatureCollection, Feature, Polygon or MultiPolygon)");
    }
}

void GeoJsonReader::read_feature(const json& feature, const std::string& where) {
    const Origin origin{path_, where};
    if (!feature.is_object() || feature.value("type", json()) != "Feature") {
        warn(origin, "not a GeoJSON Feature; skipped");
        return;
    }
    Lot base;
    has_street_ = false;
    street_given_.clear();
    if (const auto properties = feature.find("properties"); properties != feature.end()) {
        apply_properties(*properties, base);
        read_street_edges(*properties, origin);
    }
    const auto geometry = feature.find("geometry");
    if (geometry == feature.end() || geometry->is_null()) {
        warn(origin, "feature has no geometry; skipped");
        return;
    }
    read_geometry(*geometry, base, where);
}

// start_rule / startRule picks the start rule; every other scalar property
// becomes an attribute override, as text, like --attr. Null, array and object
// values have no CGA attribute type and are ignored.
void GeoJsonReader::apply_properties(const json& properties, Lot& lot) const {
    if (!properties.is_object()) return;
    for (const auto& [key, value] : properties.items()) {
        std::string text;
        if (value.is_string()) text = value.get<std::string>();
        else if (value.is_boolean()) text = value.get<bool>() ? "true" : "false";
        else if (value.is_number()) text = value.dump();
        else continue;
        if (key == "start_rule" || key == "startRule") lot.start_rule = text;
        else lot.attributes[key] = text;
    }
}

// A lot's street edges, as CityEngine's street selectors want them: the
// property "streetEdges", an array of outer-edge indices (edge i runs from
// position i to position i + 1 of the outer ring as written; the last edge
// closes the ring), or, failing it, a "streetWidth" array (CityEngine's
// street width attribute map: one width per edge, an edge with a width
// above 0 faces a street). Anything else in them is warned about and the
// property ignored.
void GeoJsonReader::read_street_edges(const json& properties, const Origin& origin) {
    if (!properties.is_object()) return;
    const auto edges = properties.find("streetEdges");
    const auto widths = properties.find("streetWidth");
    if (edges != properties.end()) {
        bool ok = edges->is_array();
        for (std::size_t i = 0; ok && i < edges->size(); ++i) {
            const json& v = (*edges)[i];
            ok = v.is_number_integer() || v.is_number_unsigned() ||
                 (v.is_number_float() && std::floor(v.get<double>()) == v.get<double>());
            ok = ok && v.get<double>() >= 0.0 && v.get<double>() < 1e9;
            if (ok) street_given_.push_back((long long)v.get<double>());
        }
        if (!ok) {
            warn(origin, "property \"streetEdges\" must be an array of edge indices (whole numbers 0, 1, 2 ...; "
                         "edge i runs from position i to i + 1 of the outer ring); it is ignored");
            street_given_.clear();
            return;
        }
        has_street_ = true;
        return;
    }
    if (widths == properties.end() || !widths->is_array()) return;  // a number stays the attribute it is
    for (std::size_t i = 0; i < widths->size(); ++i) {
        const json& v = (*widths)[i];
        if (!v.is_number() || !std::isfinite(v.get<double>())) {
            warn(origin, "property \"streetWidth\" must be an array of numbers, one street width per edge "
                         "(0: no street); it is ignored");
            street_given_.clear();
            return;
        }
        if (v.get<double>() > 0.0) street_given_.push_back((long long)i);
    }
    has_street_ = true;
}

// The street edges of a lot whose outer ring is `ring` (as stored: repeated
// points and spikes removed, in the file's orientation), from the property
// indices of the ring as written (raw_ring_): an edge of `ring` is a street
// edge when it lies along one of the given edges.
std::vector<int> GeoJsonReader::street_edges_of(const std::vector<vec2>& ring, const Origin& origin) const {
    std::vector<vec2> raw = raw_ring_;
    if (raw.size() > 1 && raw.front() == raw.back()) raw.pop_back();
    const std::size_t m = raw.size(), n = ring.size();
    std::vector<int> out;
    double extent = 0.0;
    for (const vec2& p : raw) extent = std::max({extent, std::abs(p.x), std::abs(p.y)});
    const double tol = 1e-9 * std::max(1.0, extent);
    const auto on = [tol](vec2 p, vec2 a, vec2 b) {
        const vec2 d = b - a;
        const double len2 = glm::dot(d, d);
        const double t = len2 > 0 ? std::clamp(glm::dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
        return glm::length(p - (a + t * d)) <= tol;
    };
    std::vector<char> given(m, 0);
    for (long long i : street_given_) {
        if (i < 0 || std::size_t(i) >= m) {
            diags_.warning(file_loc(path_), origin.prefix() + "street edge " + std::to_string(i) +
                                                " is not an edge of the polygon (its outer ring has " +
                                                std::to_string(m) + " edges); it is ignored");
            continue;
        }
        given[std::size_t(i)] = 1;
    }
    for (std::size_t j = 0; j < n; ++j) {
        const vec2 a = ring[j], b = ring[(j + 1) % n];
        for (std::size_t i = 0; i < m; ++i)
            if (given[i] && on(a, raw[i], raw[(i + 1) % m]) && on(b, raw[i], raw[(i + 1) % m])) {
                out.push_back(int(j));
                break;
            }
    }
    return out;
}

void GeoJsonReader::read_geometry(const json& geometry, const Lot& base, const std::string& where) {
    const auto child = [&where](const char* what, std::size_t i) {
        return (where.empty() ? std::string() : where + ", ") + what + " " + std::to_string(i);
    };
    const Origin origin{path_, where};
    if (!geometry.is_object() || !geometry.contains("type") || !geometry["type"].is_string()) {
        warn(origin, "geometry has no \"type\"; skipped");
        return;
    }
    const std::string type = geometry["type"].get<std::string>();
    if (type == "GeometryCollection") {
        const auto geometries = geometry.find("geometries");
        if (geometries == geometry.end() || !geometries->is_array()) {
            warn(origin, "GeometryCollection has no \"geometries\" array; skipped");
            return;
        }
        for (std::size_t i = 0; i < geometries->size(); ++i)
            read_geometry((*geometries)[i], base, child("geometry", i));
        return;
    }
    if ((type == "LineString" || type == "MultiLineString") && base.attributes.count("highway")) {
        read_street(geometry, type == "MultiLineString", origin);
        return;
    }
    if (type != "Polygon" && type != "MultiPolygon") {
        warn(origin, type + " geometry is not a polygon; skipped");
        return;
    }
    const auto coordinates = geometry.find("coordinates");
    if (coordinates == geometry.end() || !coordinates->is_array()) {
        warn(origin, type + " has no \"coordinates\" array; skipped");
        return;
    }
    if (type == "Polygon") {
        read_polygon(*coordinates, base, origin);
        return;
    }
    for (std::size_t i = 0; i < coordinates->size(); ++i)
        read_polygon((*coordinates)[i], base, Origin{path_, child("polygon", i)});
}

// A street centre line (OSM highway=*): not a lot, but it tells lot maps which
// side of a footprint faces the street (LotSource::streets).
void GeoJsonReader::read_street(const json& geometry, bool multi, const Origin& origin) {
    const auto coordinates = geometry.find("coordinates");
    if (coordinates == geometry.end() || !coordinates->is_array()) {
        warn(origin, "street has no \"coordinates\" array; skipped");
        return;
    }
    const auto read_line = [&](const json& line) {
        std::vector<vec2> points;
        std::string problem;
        if (!parse_ring(line, points, problem)) {
            warn(origin, problem + "; street skipped");
            return;
        }
        points.erase(std::unique(points.begin(), points.end()), points.end());
        if (points.size() < 2) return;
        std::vector<vec3> world;
        for (const vec2& p : points) world.emplace_back(p.x, 0.0, -p.y);
        source_.streets.push_back(std::move(world));
    };
    if (!multi) return read_line(*coordinates);
    for (const json& line : *coordinates) read_line(line);
}

void GeoJsonReader::read_polygon(const json& rings, const Lot& base, const Origin& origin) {
    if (!rings.is_array() || rings.empty()) {
        warn(origin, "polygon has no rings; skipped");
        return;
    }
    Lot lot = base;
    lot.name = origin.lot_name();
    std::vector<vec2> ring;
    std::string problem;
    for (std::size_t r = 0; r < rings.size(); ++r) {
        const bool outer = r == 0;
        if (!parse_ring(rings[r], ring, problem)) {
            warn(origin, problem + "; polygon skipped");
            return;
        }
        if (outer && has_street_) raw_ring_ = ring;
        drop_repeated_points(ring);
        const std::size_t spikes = ring.size() >= 3 ? remove_spikes(ring) : 0;
        const char* degenerate = ring.size() < 3 ? (spikes ? "zero area: it is nothing but spikes (edges running "
                                                             "out and back along one line)"
                                                           : "fewer than 3 distinct points")
                                 : is_degenerate(geometry::signed_area(ring), extent_of(ring))
                                     ? "zero area (its points lie on one line, up to rounding)"
                                     : nullptr;
        // Lobes of a bow tie cancel: no area, but the fault is the crossing.
        std::optional<Crossing> crossing;
        if (degenerate && ring.size() >= 4 && (crossing = find_crossing({ring})))
            degenerate = nullptr;
        if (crossing) {
            warn(origin, std::string(outer ? "polygon" : "hole " + std::to_string(r)) +
                             " is self-intersecting: its lobes' areas cancel (" +
                             crossing_text(*crossing, "x", "y", "", "the ring") + "); " +
                             (outer ? "skipped" : "hole ignored"));
            if (outer) return;
            continue;
        }
        if (spikes && !degenerate)
            warn(origin, std::string(outer ? "polygon" : "hole " + std::to_string(r)) + " has a spike (its boundary "
                         "runs out and back along one line): " + std::to_string(spikes) + " vertices removed");
        if (degenerate && outer) {
            warn(origin, std::string("polygon has ") + degenerate + "; skipped");
            return;
        }
        if (degenerate) {
            warn(origin, "hole " + std::to_string(r) + " has " + degenerate + "; hole ignored");
            continue;
        }
        if (outer && has_street_) {
            // Edge j of `ring` is edge n-2-j (mod n) once to_world reverses it.
            lot.street_edges = street_edges_of(ring, origin);
            const long long n = (long long)ring.size();
            if (!(geometry::signed_area(ring) > 0))
                for (int& e : lot.street_edges) e = int(((n - 2 - e) % n + n) % n);
            std::sort(lot.street_edges.begin(), lot.street_edges.end());
        }
        if (outer) lot.polygon.outer = to_world(ring, true);
        else lot.polygon.holes.push_back(to_world(ring, false));
    }
    lots_.push_back(std::move(lot));
}

// The GeoJSON 2008 "crs" member (RFC 7946 dropped it, but GDAL and QGIS
// still write it): {"type": "name", "properties": {"name": "EPSG:25832"}}.
void GeoJsonReader::read_crs(const json& root) {
    if (!root.is_object()) return;
    const auto crs = root.find("crs");
    if (crs == root.end() || crs->is_null()) return;
    std::string name;
    if (crs->is_object()) {
        const auto properties = crs->find("properties");
        if (properties != crs->end() && properties->is_object()) {
            const auto n = properties->find("name");
            if (n != properties->end() && n->is_string()) name = n->get<std::string>();
        }
    }
    if (name.empty()) {
        diags_.warning(file_loc(path_), "\"crs\" has no name; it is ignored");
        return;
    }
    source_.crs = name;
    std::string upper = name;
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    // The EPSG code is the last number: "EPSG:4326", "urn:ogc:def:crs:EPSG::4326",
    // "http://www.opengis.net/def/crs/EPSG/0/4326".
    std::size_t end = upper.size();
    while (end > 0 && !std::isdigit(static_cast<unsigned char>(upper[end - 1]))) --end;
    std::size_t begin = end;
    while (begin > 0 && std::isdigit(static_cast<unsigned char>(upper[begin - 1]))) --begin;
    const std::string code = upper.substr(begin, end - begin);
    const bool epsg = upper.find("EPSG") != std::string::npos;
    if (upper.find("CRS84") != std::string::npos || upper.find("CRS:84") != std::string::npos ||
        (epsg && (code == "4326" || code == "4258" || code == "4269")))
        crs_ = Crs::Geographic;  // WGS84, ETRS89, NAD83: within a metre of each other
    else if (epsg && (code == "3857" || code == "900913" || code == "3785"))
        crs_ = Crs::WebMercator;
    else
        crs_ = Crs::Metric;
}

// Positions are stored as world (x, 0, -y) while reading; here x is the
// longitude and -z the latitude (or Web Mercator metres) until projected.
void GeoJsonReader::project_geographic() {
    if (lots_.empty() || crs_ == Crs::Metric) return;  // streets alone stay as they are
    const auto each_point = [this](auto&& f) {
        for (Lot& lot : lots_) {
            for (vec3& p : lot.polygon.outer) f(p);
            for (auto& hole : lot.polygon.holes)
                for (vec3& p : hole) f(p);
        }
        for (auto& street : source_.streets)
            for (vec3& p : street) f(p);
    };
    // Longitudes of a polygon unwrapped round its first vertex: a lot across
    // the antimeridian (179.9999 ... -179.9999) is 0.0002 degrees wide, not
    // 360. `crossed` says whether any polygon needed it.
    const auto unwrap_lot = [](Lot& lot, bool& crossed) {
        const double ref = lot.polygon.outer.front().x;
        const auto fix = [&](vec3& p) {
            if (std::abs(p.x - ref) <= 180.0) return;
            p.x = ref + std::remainder(p.x - ref, 360.0);
            crossed = true;
        };
        for (vec3& p : lot.polygon.outer) fix(p);
        for (auto& hole : lot.polygon.holes)
            for (vec3& p : hole) fix(p);
    };
    const bool guessed = crs_ == Crs::Unknown;
    bool crossed = false;
    if (crs_ == Crs::Unknown) {
        // RFC 7946 says lon/lat, but metric files without a "crs" are common
        // (ours among them): lon/lat-sized numbers on polygons a few
        // centimetres wide are degrees (measured with longitudes unwrapped).
        double widest = 0.0;
        bool in_range = true;
        for (const Lot& lot : lots_) {
            for (const vec3& p : lot.polygon.outer) in_range = in_range && std::abs(p.x) <= 180.0 && std::abs(p.z) <= 90.0;
            Lot unwrapped = lot;
            bool c = false;
            unwrap_lot(unwrapped, c);
            widest = std::max(widest, extent_of(unwrapped.polygon.outer));
        }
        if (!in_range || widest > 0.05) return;
    }
    if (crs_ == Crs::Geographic || crs_ == Crs::Unknown)
        for (Lot& lot : lots_) unwrap_lot(lot, crossed);
    if (crs_ == Crs::WebMercator) {
        constexpr double r = 6378137.0, half_world = std::numbers::pi * r;
        bool in_range = true;
        each_point([&](vec3& p) { in_range = in_range && std::abs(p.x) <= half_world * (1.0 + 1e-9); });
        if (!in_range) {
            diags_.warning(file_loc(path_), "Web Mercator x beyond the antimeridian; coordinates read as metres");
            return;
        }
        each_point([&](vec3& p) {
            const double lon = p.x / r * (180.0 / std::numbers::pi);
            const double lat = (2.0 * std::atan(std::exp(-p.z / r)) - 0.5 * std::numbers::pi) * (180.0 / std::numbers::pi);
            p = vec3(lon, 0.0, -lat);
        });
    }
    // The origin: the centre of the bounding box of the lots (streets may run
    // on), with longitudes unwrapped round the first one (a town on the
    // antimeridian).
    const double lon_ref = lots_.front().polygon.outer.front().x;
    const auto unwrap = [lon_ref](double lon) { return lon_ref + std::remainder(lon - lon_ref, 360.0); };
    vec2 lo(1e300), hi(-1e300);
    for (const Lot& lot : lots_)
        for (const vec3& p : lot.polygon.outer) {
            const vec2 q(unwrap(p.x), -p.z);
            lo = glm::min(lo, q);
            hi = glm::max(hi, q);
        }
    GeoOrigin origin{std::remainder(0.5 * (lo.x + hi.x), 360.0), 0.5 * (lo.y + hi.y)};
    if (std::abs(origin.lat) > 89.0) {
        diags_.warning(file_loc(path_), "longitude/latitude data at a pole cannot be projected; read as metres");
        return;
    }
    each_point([&](vec3& p) {
        const vec2 en = geo_to_local(p.x, -p.z, origin);
        p = vec3(en.x, 0.0, -en.y);
    });
    // Rings were oriented on the raw numbers; a ring unwrapped across the
    // antimeridian may have turned over.
    if (crossed) {
        const auto orient = [](std::vector<vec3>& ring, bool counter_clockwise) {
            std::vector<vec2> map;
            for (const vec3& p : ring) map.emplace_back(p.x, -p.z);
            if ((geometry::signed_area(map) > 0) != counter_clockwise) std::reverse(ring.begin(), ring.end());
        };
        for (Lot& lot : lots_) {
            orient(lot.polygon.outer, true);
            for (auto& hole : lot.polygon.holes) orient(hole, false);
        }
    }
    source_.geographic = true;
    source_.origin = origin;
    // Beyond ~20 km the tangent plane's scale error (d^2 / 2R^2) passes 5 mm per km.
    if (hi.y - lo.y > 0.4 || (hi.x - lo.x) * std::cos(origin.lat * std::numbers::pi / 180.0) > 0.4)
        diags_.warning(file_loc(path_), "longitude/latitude data spans more than 40 km; the local projection "
                                        "distorts it (reproject the file to a metric CRS)");
    std::ostringstream note;
    note.precision(9);
    note << "longitude/latitude (WGS84) projected to metres east/north of lon " << origin.lon << ", lat "
         << origin.lat << " (world x = east, z = -north)";
    if (guessed)
        note << "; the file has no \"crs\" and every position is a longitude/latitude on polygons under 5 km, so "
                "they are read as degrees (RFC 7946); if they are metres, say so with a metric \"crs\", e.g. "
                "\"crs\": {\"type\": \"name\", \"properties\": {\"name\": \"EPSG:25832\"}}";
    diags_.note(file_loc(path_), note.str());
    // Read as metres, such a file made 360 m slivers of these lots: the
    // guess is worth a warning (a declared lon/lat CRS needs none).
    if (crossed && guessed)
        diags_.warning(file_loc(path_),
                       "polygons cross the antimeridian (longitude 180/-180); their longitudes are taken as "
                       "continuous across it; the file has no \"crs\", so the coordinates were guessed to be "
                       "longitude/latitude: declare \"crs\": {\"type\": \"name\", \"properties\": "
                       "{\"name\": \"urn:ogc:def:crs:OGC:1.3:CRS84\"}} to say so, or a metric EPSG code if they "
                       "are metres");
}

// A polygon whose rings cross (itself, or a hole the outer ring) has no
// inside to build on: warned and skipped like the other unusable polygons.
// Checked on the final coordinates (after projection and antimeridian
// unwrapping), so the place is given in the lots' metres.
void GeoJsonReader::drop_crossing_polygons() {
    std::size_t keep = 0;
    for (std::size_t i = 0; i < lots_.size(); ++i) {
        Lot& lot = lots_[i];
        std::vector<std::vector<vec2>> rings;
        const auto map = [](const std::vector<vec3>& ring) {
            std::vector<vec2> m;
            m.reserve(ring.size());
            for (const vec3& p : ring) m.emplace_back(p.x, -p.z);
            return m;
        };
        rings.push_back(map(lot.polygon.outer));
        for (const auto& h : lot.polygon.holes) rings.push_back(map(h));
        if (const std::optional<Crossing> c = find_crossing(rings)) {
            const std::string where = lot.name.size() > path_.size() ? lot.name.substr(path_.size() + 1) : "";
            warn(Origin{path_, where},
                 "polygon is self-intersecting: " +
                     (source_.geographic ? crossing_text(*c, "east", "north", " m from the projection origin")
                                         : crossing_text(*c, "x", "y")) +
                     "; skipped");
            continue;
        }
        if (keep != i) lots_[keep] = std::move(lot);
        ++keep;
    }
    lots_.resize(keep);
}

// -------------------------------------------------------------------- OBJ

std::vector<Lot> read_obj_lots(const std::string& path, Diagnostics& diags, const Limits& limits) {
    std::string text, why;
    if (!read_input_file(path, text, why, limits.max_input_bytes)) {
        diags.error(file_loc(path), "cannot read lot file: it " + why);
        return {};
    }
    // tinyobjloader reads bad numbers as 0 (or undefined behaviour): checked first.
    AssetError bad;
    if (!check_obj_vertices(path, text, limits.max_asset_vertices, bad)) {
        diags.error(file_loc(path), "cannot read OBJ lots: " + bad.message);
        return {};
    }
    tinyobj::ObjReaderConfig config;
    config.triangulate = false;  // a face is a lot, whatever its vertex count
    config.vertex_color = false;
    tinyobj::ObjReader reader;
    const bool ok = reader.ParseFromString(text, std::string(), config);
    // Materials do not matter for lots: a missing .mtl is not worth a warning.
    std::istringstream warnings(reader.Warning());
    for (std::string line; std::getline(warnings, line);)
        if (!line.empty() && line.find("aterial") == std::string::npos) diags.warning(file_loc(path), line);
    if (!ok) {
        std::string error = reader.Error();
        while (!error.empty() && (error.back() == '\n' || error.back() == '\r')) error.pop_back();
        diags.error(file_loc(path), "cannot read OBJ lots: " + error);
        return {};
    }
    const auto& vertices = reader.GetAttrib().vertices;
    std::vector<Lot> lots;
    std::size_t face = 0;
    for (const tinyobj::shape_t& shape : reader.GetShapes()) {
        std::size_t offset = 0;
        for (const auto corner_count : shape.mesh.num_face_vertices) {
            const std::string where = "face " + std::to_string(face++);
            std::vector<vec3> loop;
            bool finite = true, indexed = true;
            for (std::size_t k = 0; k < corner_count; ++k) {
                const int v = shape.mesh.indices[offset + k].vertex_index;
                if (v < 0 || 3 * static_cast<std::size_t>(v) + 2 >= vertices.size()) {
                    indexed = false;
                    break;
                }
                const auto i = 3 * static_cast<std::size_t>(v);
                const vec3 p(vertices[i], vertices[i + 1], vertices[i + 2]);
                finite = finite && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
                loop.push_back(p);
            }
            offset += corner_count;
            if (!indexed) {
                diags.warning(file_loc(path), where + ": a vertex index is out of range; skipped");
                continue;
            }
            if (!finite) {
                diags.warning(file_loc(path), where + ": a coordinate is NaN or infinite; skipped");
                continue;
            }
            drop_repeated_points(loop);
            const std::size_t spikes = loop.size() >= 3 ? remove_spikes(loop) : 0;
            if (loop.size() < 3) {
                diags.warning(file_loc(path), where + (spikes ? ": face has zero area: it is nothing but spikes (edges "
                                                                "running out and back along one line); skipped"
                                                              : ": face has fewer than 3 distinct points; skipped"));
                continue;
            }
            const vec3 normal = geometry::twice_area_vector(loop);  // Newell: length twice the area
            // Self-intersection, in the plane the face is most nearly in (a
            // bow tie, whose lobes cancel, has no normal: any plane through
            // its points will do, taken from its extent).
            const auto crossing_of = [&](const vec3& n) -> std::optional<std::string> {
                const vec3 a = glm::abs(n);
                const int drop = a.x >= a.y && a.x >= a.z ? 0 : a.y >= a.z ? 1 : 2;
                std::vector<std::vector<vec2>> rings(1);
                for (const vec3& p : loop) rings[0].emplace_back(drop == 0 ? p.y : p.x, drop == 2 ? p.y : p.z);
                const std::optional<Crossing> c = find_crossing(rings);
                if (!c) return std::nullopt;
                return crossing_text(*c, drop == 0 ? "y" : "x", drop == 2 ? "y" : "z", "", "the face");
            };
            if (is_degenerate(0.5 * glm::length(normal), extent_of(loop))) {
                if (const auto crossing = loop.size() >= 4 ? crossing_of(vec3(0, 1, 0)) : std::nullopt)
                    diags.warning(file_loc(path), where + ": face is self-intersecting: its lobes' areas cancel (" +
                                                      *crossing + "); skipped");
                else
                    diags.warning(file_loc(path),
                                  where + ": face has zero area (its points lie on one line, up to rounding); skipped");
                continue;
            }
            if (spikes)
                diags.warning(file_loc(path), where + ": face has a spike (its boundary runs out and back along one "
                                                      "line): " + std::to_string(spikes) + " vertices removed");
            if (const auto crossing = crossing_of(normal)) {
                diags.warning(file_loc(path), where + ": face is self-intersecting: " + *crossing + "; skipped");
                continue;
            }
            // The lot's normal must point up; a face wound the other way is turned over.
            if (normal.y < 0.0) std::reverse(loop.begin(), loop.end());
            Lot lot;
            lot.polygon.outer = std::move(loop);
            lot.name = path + ":" + where;
            lots.push_back(std::move(lot));
        }
    }
    return lots;
}

}  // namespace

vec2 geo_to_local(double lon, double lat, const GeoOrigin& origin) {
    // WGS84: semi-major axis and first eccentricity squared.
    constexpr double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2.0 - f);
    constexpr double deg = std::numbers::pi / 180.0;
    const auto ecef = [&](double lon_deg, double lat_deg) {
        const double l = lon_deg * deg, p = lat_deg * deg;
        const double n = a / std::sqrt(1.0 - e2 * std::sin(p) * std::sin(p));  // prime vertical radius
        return vec3(n * std::cos(p) * std::cos(l), n * std::cos(p) * std::sin(l), n * (1.0 - e2) * std::sin(p));
    };
    const vec3 d = ecef(lon, lat) - ecef(origin.lon, origin.lat);
    const double l0 = origin.lon * deg, p0 = origin.lat * deg;
    const double east = -std::sin(l0) * d.x + std::cos(l0) * d.y;
    const double north = -std::sin(p0) * std::cos(l0) * d.x - std::sin(p0) * std::sin(l0) * d.y + std::cos(p0) * d.z;
    return {east, north};
}

std::vector<Lot> read_lots(const std::string& path, Diagnostics& diags, LotSource* source, const Limits& limits) {
    if (source) *source = LotSource{};
    try {
        const std::string ext = lower_extension(path);
        if (ext == ".geojson" || ext == ".json") {
            GeoJsonReader reader(path, diags, limits);
            std::vector<Lot> lots = reader.read();
            if (source) *source = reader.source();
            return lots;
        }
        if (ext == ".obj") return read_obj_lots(path, diags, limits);
        diags.error(file_loc(path), "unknown lot format '" + ext + "' (use .geojson, .json or .obj)");
    } catch (const std::exception& e) {
        // Nothing above should throw; this keeps a bug from ending the run.
        diags.error(file_loc(path), std::string("internal error while reading lots: ") + e.what());
    }
    return {};
}

}  // namespace proclod
