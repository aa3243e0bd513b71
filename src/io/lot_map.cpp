// Lot maps (lot_map.hpp): a lot file's properties -> start rules and attributes.
#include "proclod/lot_map.hpp"
#include "core/files.hpp"
#include "geometry/color.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace proclod {

namespace {

SourceLoc loc_of(const std::string& path, const toml::source_region& r) {
    return SourceLoc{intern_path(path), int(r.begin.line), int(r.begin.column)};
}

std::string number_text(double v) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

class MapReader {
public:
    MapReader(const std::string& path, Diagnostics& diags, std::uint64_t max_bytes)
        : path_(path), diags_(diags), max_bytes_(max_bytes) {}
    bool read(LotMap& out);

private:
    void error(const toml::node& n, const std::string& message) {
        diags_.error(loc_of(path_, n.source()), message);
        ok_ = false;
    }
    void error(const toml::key& k, const std::string& message) {
        diags_.error(loc_of(path_, k.source()), message);
        ok_ = false;
    }
    bool text(const toml::node& n, const std::string& what, std::string& out);
    bool number(const toml::node& n, const std::string& what, double& out);
    bool text_table(const toml::node& n, const std::string& what, std::map<std::string, std::string>& out);
    void read_start(const toml::node& n, LotMap& out);
    void read_attribute(const toml::node& n, LotMap& out);
    void read_footprint(const toml::node& n, LotMap& out);

    const std::string& path_;
    Diagnostics& diags_;
    std::uint64_t max_bytes_;
    bool ok_ = true;
};

bool MapReader::text(const toml::node& n, const std::string& what, std::string& out) {
    if (const auto* s = n.as_string()) {
        out = s->get();
        return true;
    }
    error(n, what + " must be a string");
    return false;
}

bool MapReader::number(const toml::node& n, const std::string& what, double& out) {
    if (const auto v = n.value<double>(); v && (n.is_floating_point() || n.is_integer()) && std::isfinite(*v)) {
        out = *v;
        return true;
    }
    error(n, what + " must be a finite number");
    return false;
}

bool MapReader::text_table(const toml::node& n, const std::string& what, std::map<std::string, std::string>& out) {
    const toml::table* t = n.as_table();
    if (!t) {
        error(n, what + " must be a table of strings");
        return false;
    }
    for (const auto& [key, value] : *t) {
        std::string s;
        if (text(value, what + "." + std::string(key.str()), s)) out[std::string(key.str())] = s;
    }
    return true;
}

void MapReader::read_start(const toml::node& n, LotMap& out) {
    const toml::table* t = n.as_table();
    if (!t) return error(n, "[start_rule] must be a table");
    for (const auto& [key, value] : *t) {
        const std::string k(key.str());
        if (k == "property") text(value, "start_rule.property", out.start_property);
        else if (k == "default") text(value, "start_rule.default", out.start_default);
        else if (k == "values") text_table(value, "start_rule.values", out.start_values);
        else error(key, "unknown key '" + k + "' in [start_rule] (property, default, values)");
    }
    if (out.start_property.empty()) error(n, "[start_rule] needs a 'property'");
}

void MapReader::read_attribute(const toml::node& n, LotMap& out) {
    const toml::table* t = n.as_table();
    if (!t) return error(n, "[[attribute]] entries must be tables");
    LotMapAttribute a;
    bool numeric = false, has_values = false;
    for (const auto& [key, value] : *t) {
        const std::string k(key.str());
        double v = 0.0;
        if (k == "rule") text(value, "attribute.rule", a.rule);
        else if (k == "name") text(value, "attribute.name", a.name);
        else if (k == "from") text(value, "attribute.from", a.from);
        else if (k == "values") has_values = text_table(value, "attribute.values", a.values);
        else if (k == "color") {
            if (const auto b = value.value<bool>(); b && value.is_boolean()) a.color = *b;
            else error(value, "attribute.color must be true or false");
        }
        else if (k == "round") {
            if (const auto b = value.value<bool>(); b && value.is_boolean()) a.round = *b;
            else error(value, "attribute.round must be true or false");
            numeric = true;
        } else if (k == "scale" || k == "offset" || k == "min" || k == "max") {
            numeric = true;
            if (!number(value, "attribute." + k, v)) continue;
            if (k == "scale") a.scale = v;
            else if (k == "offset") a.offset = v;
            else if (k == "min") a.min = v;
            else a.max = v;
        } else {
            error(key, "unknown key '" + k + "' in [[attribute]] (rule, name, from, scale, offset, round, min, max, values, color)");
        }
    }
    if (a.name.empty() || a.from.empty()) error(n, "[[attribute]] needs 'name' and 'from'");
    if (numeric && has_values) error(n, "[[attribute]] '" + a.name + "': 'values' is for text, not with scale/offset/round/min/max");
    if (a.color && (numeric || has_values)) error(n, "[[attribute]] '" + a.name + "': a colour takes no scale/offset/round/min/max/values");
    if (a.min && a.max && *a.min > *a.max) error(n, "[[attribute]] '" + a.name + "': min is above max");
    if (a.rule == "*") a.rule.clear();
    a.number = numeric;
    out.attributes.push_back(std::move(a));
}

void MapReader::read_footprint(const toml::node& n, LotMap& out) {
    const toml::table* t = n.as_table();
    if (!t) return error(n, "[footprint] must be a table");
    for (const auto& [key, value] : *t) {
        const std::string k(key.str());
        std::string s;
        if (k != "first_edge") {
            error(key, "unknown key '" + k + "' in [footprint] (first_edge)");
        } else if (text(value, "footprint.first_edge", s)) {
            if (s == "longest") out.first_edge = LotMap::FirstEdge::Longest;
            else if (s == "street") out.first_edge = LotMap::FirstEdge::Street;
            else if (s == "as_given") out.first_edge = LotMap::FirstEdge::AsGiven;
            else error(value, "footprint.first_edge must be \"as_given\", \"longest\" or \"street\"");
        }
    }
}

bool MapReader::read(LotMap& out) {
    std::string content, why;
    if (!read_input_file(path_, content, why, max_bytes_)) {
        diags_.error(SourceLoc{intern_path(path_), 0, 0}, "lot map " + why);
        return false;
    }
    toml::table root;
#if TOML_EXCEPTIONS
    try {
        root = toml::parse(content, std::string_view{});
    } catch (const toml::parse_error& e) {
        diags_.error(loc_of(path_, e.source()), "invalid TOML: " + std::string(e.description()));
        return false;
    }
#else
    toml::parse_result r = toml::parse(content, std::string_view{});
    if (!r) {
        diags_.error(loc_of(path_, r.error().source()), "invalid TOML: " + std::string(r.error().description()));
        return false;
    }
    root = std::move(r).table();
#endif
    out = LotMap{};
    for (const auto& [key, value] : root) {
        const std::string k(key.str());
        if (k == "start_rule") read_start(value, out);
        else if (k == "footprint") read_footprint(value, out);
        else if (k == "attribute") {
            if (const toml::array* a = value.as_array()) {
                for (const toml::node& e : *a) read_attribute(e, out);
            } else {
                error(value, "'attribute' must be an array of tables: [[attribute]]");
            }
        } else {
            error(key, "unknown key '" + k + "' (start_rule, attribute, footprint)");
        }
    }
    return ok_;
}

/// Index of the first vertex of the ring's longest edge (the first such on ties).
std::size_t longest_edge(const std::vector<vec3>& ring) {
    std::size_t best = 0;
    double best_len = -1.0;
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const double len = glm::length(ring[(i + 1) % ring.size()] - ring[i]);
        if (len > best_len * (1.0 + 1e-12)) {
            best = i;
            best_len = len;
        }
    }
    return best;
}

/// Where the ray o + t d (t > 0) crosses segment ab: t, or a negative number.
double ray_hit(glm::dvec2 o, glm::dvec2 d, glm::dvec2 a, glm::dvec2 b) {
    const glm::dvec2 e = b - a;
    const double den = d.x * e.y - d.y * e.x;
    if (std::abs(den) < 1e-12) return -1.0;  // parallel
    const glm::dvec2 w = a - o;
    const double t = (w.x * e.y - w.y * e.x) / den, u = (w.x * d.y - w.y * d.x) / den;
    return u >= 0.0 && u <= 1.0 && t > 0.0 ? t : -1.0;
}

}  // namespace

int street_front_edge(const Face& lot, const std::vector<std::vector<vec3>>& streets, double reach) {
    // On the map: x east, y north (world z = -north). Outer rings are
    // counter-clockwise there, so an edge's outward normal is its direction
    // turned clockwise.
    const auto map = [](const vec3& p) { return glm::dvec2(p.x, -p.z); };
    const auto& ring = lot.outer;
    const std::size_t n = ring.size();
    int best = -1;
    double best_t = reach;
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec2 a = map(ring[i]), b = map(ring[(i + 1) % n]);
        const double len = glm::length(b - a);
        if (len < 1.0) continue;
        const glm::dvec2 dir = (b - a) / len, normal(dir.y, -dir.x), mid = 0.5 * (a + b);
        double t = 1e300;
        for (const auto& street : streets)
            for (std::size_t k = 0; k + 1 < street.size(); ++k) {
                const double h = ray_hit(mid, normal, map(street[k]), map(street[k + 1]));
                if (h > 0.0) t = std::min(t, h);
            }
        if (!(t < best_t)) continue;
        // The ray must not cross the footprint itself (a U's inner arm, a courtyard).
        bool blocked = false;
        const auto check = [&](const std::vector<vec3>& loop, bool outer) {
            for (std::size_t k = 0; k < loop.size() && !blocked; ++k) {
                if (outer && k == i) continue;
                const double h = ray_hit(mid, normal, map(loop[k]), map(loop[(k + 1) % loop.size()]));
                blocked = h > 1e-9 && h < t;
            }
        };
        check(ring, true);
        for (const auto& hole : lot.holes) check(hole, false);
        if (blocked) continue;
        best = int(i);
        best_t = t;
    }
    return best;
}

std::optional<std::string> parse_color(const std::string& text) {
    std::string s;
    for (char c : text)
        if (!std::isspace(static_cast<unsigned char>(c)) && c != '_')
            s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    // "#rgb" is short for "#rrggbb"; the result is what color() in the rules reads.
    if (s.size() == 4 && s[0] == '#') s = std::string{'#', s[1], s[1], s[2], s[2], s[3], s[3]};
    if (geometry::parse_hex_color(s)) return s;
    // The colour names most used on OSM buildings and roofs (CSS values).
    static const std::map<std::string, std::string> names{
        {"white", "#ffffff"},     {"black", "#000000"},     {"grey", "#808080"},      {"gray", "#808080"},
        {"lightgrey", "#d3d3d3"}, {"lightgray", "#d3d3d3"}, {"darkgrey", "#a9a9a9"},  {"darkgray", "#a9a9a9"},
        {"silver", "#c0c0c0"},    {"red", "#ff0000"},       {"darkred", "#8b0000"},   {"maroon", "#800000"},
        {"brown", "#a52a2a"},     {"tan", "#d2b48c"},       {"beige", "#f5f5dc"},     {"ivory", "#fffff0"},
        {"cream", "#fffdd0"},     {"yellow", "#ffff00"},    {"orange", "#ffa500"},    {"pink", "#ffc0cb"},
        {"salmon", "#fa8072"},    {"green", "#008000"},     {"darkgreen", "#006400"}, {"olive", "#808000"},
        {"blue", "#0000ff"},      {"lightblue", "#add8e6"}, {"navy", "#000080"},      {"teal", "#008080"},
        {"sienna", "#a0522d"},    {"wheat", "#f5deb3"},     {"khaki", "#f0e68c"},     {"terracotta", "#e2725b"},
    };
    const auto it = names.find(s);
    if (it != names.end()) return it->second;
    return std::nullopt;
}

std::optional<double> parse_osm_number(const std::string& text) {
    std::string s = text.substr(0, text.find(';'));
    const auto blank = [](unsigned char c) { return std::isspace(c) != 0; };
    while (!s.empty() && blank(s.front())) s.erase(s.begin());
    while (!s.empty() && blank(s.back())) s.pop_back();
    if (s.empty()) return std::nullopt;
    double v = 0.0;
    const char* begin = s.data() + (s.front() == '+' ? 1 : 0);
    const char* end = s.data() + s.size();
    const auto r = std::from_chars(begin, end, v);
    if (r.ec != std::errc() || !std::isfinite(v)) return std::nullopt;
    std::string unit(r.ptr, end);
    while (!unit.empty() && blank(unit.front())) unit.erase(unit.begin());
    if (unit.empty() || unit == "m") return v;
    if (unit == "ft" || unit == "'" || unit == "feet") return v * 0.3048;
    return std::nullopt;
}

bool load_lot_map(const std::string& path, LotMap& out, Diagnostics& diags, const Limits& limits) {
    try {
        return MapReader(path, diags, limits.max_input_bytes).read(out);
    } catch (const std::exception& e) {
        diags.error(SourceLoc{intern_path(path), 0, 0}, std::string("internal error while reading the lot map: ") + e.what());
        return false;
    }
}

void apply_lot_map(const LotMap& map, std::vector<Lot>& lots, Diagnostics& diags,
                   const std::vector<std::vector<vec3>>& streets) {
    for (Lot& lot : lots) {
        const SourceLoc where{};
        if (lot.start_rule.empty() && !map.start_property.empty()) {
            const auto it = lot.attributes.find(map.start_property);
            const auto to = it == lot.attributes.end() ? map.start_values.end() : map.start_values.find(it->second);
            lot.start_rule = to != map.start_values.end() ? to->second : map.start_default;
        }
        std::map<std::string, std::string> added;  // by this map: later entries for them are skipped
        for (const LotMapAttribute& a : map.attributes) {
            if (!a.rule.empty() && a.rule != lot.start_rule) continue;
            if (lot.attributes.count(a.name) || added.count(a.name)) continue;
            const auto it = lot.attributes.find(a.from);
            if (it == lot.attributes.end()) continue;
            if (a.color) {
                if (const auto c = parse_color(it->second)) added[a.name] = *c;
                else diags.warning(where, lot.name + ": property '" + a.from + "' = '" + it->second +
                                              "' is not a colour; '" + a.name + "' not set from it");
                continue;
            }
            if (!a.number) {
                if (a.values.empty()) {
                    added[a.name] = it->second;
                } else if (const auto v = a.values.find(it->second); v != a.values.end()) {
                    added[a.name] = v->second;
                }
                continue;
            }
            const std::optional<double> v = parse_osm_number(it->second);
            if (!v) {
                diags.warning(where, lot.name + ": property '" + a.from + "' = '" + it->second +
                                         "' is not a number; '" + a.name + "' not set from it");
                continue;
            }
            double x = a.offset + a.scale * *v;
            if (a.round) x = std::round(x);
            if (a.min) x = std::max(x, *a.min);
            if (a.max) x = std::min(x, *a.max);
            added[a.name] = number_text(x);
        }
        lot.attributes.insert(added.begin(), added.end());
        auto& ring = lot.polygon.outer;
        if (ring.size() < 3) continue;
        std::size_t first = 0;
        if (map.first_edge == LotMap::FirstEdge::Longest) first = longest_edge(ring);
        if (map.first_edge == LotMap::FirstEdge::Street)
            first = std::size_t(std::max(0, street_front_edge(lot.polygon, streets)));
        std::rotate(ring.begin(), ring.begin() + std::ptrdiff_t(first), ring.end());
        const int n = int(ring.size());
        for (int& e : lot.street_edges) e = ((e - int(first)) % n + n) % n;
        std::sort(lot.street_edges.begin(), lot.street_edges.end());
    }
}

void assign_street_edges(std::vector<Lot>& lots, const std::vector<std::vector<vec3>>& streets, double reach) {
    if (streets.empty() || lots.empty()) return;
    const auto map = [](const vec3& p) { return glm::dvec2(p.x, -p.z); };
    struct Box {
        glm::dvec2 lo{1e300}, hi{-1e300};
        void add(glm::dvec2 p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
        bool meets(const Box& o) const { return lo.x <= o.hi.x && o.lo.x <= hi.x && lo.y <= o.hi.y && o.lo.y <= hi.y; }
    };
    std::vector<Box> boxes(lots.size());
    for (std::size_t l = 0; l < lots.size(); ++l)
        for (const vec3& p : lots[l].polygon.outer) boxes[l].add(map(p));
    // The street segments, with their boxes, so that a ray only tests the near ones.
    struct Seg {
        glm::dvec2 a, b;
        Box box;
    };
    std::vector<Seg> segs;
    for (const auto& street : streets)
        for (std::size_t k = 0; k + 1 < street.size(); ++k) {
            Seg s{map(street[k]), map(street[k + 1]), {}};
            s.box.add(s.a);
            s.box.add(s.b);
            if (glm::length(s.b - s.a) > 0.0) segs.push_back(s);
        }
    const double cos30 = std::cos(glm::radians(30.0));
    const auto crosses = [&](const std::vector<vec3>& loop, glm::dvec2 o, glm::dvec2 d, double t, long skip) {
        for (std::size_t k = 0; k < loop.size(); ++k) {
            if (long(k) == skip) continue;
            const double h = ray_hit(o, d, map(loop[k]), map(loop[(k + 1) % loop.size()]));
            if (h > 1e-9 && h < t) return true;
        }
        return false;
    };
    for (std::size_t l = 0; l < lots.size(); ++l) {
        Lot& lot = lots[l];
        if (!lot.street_edges.empty()) continue;
        const auto& ring = lot.polygon.outer;
        const std::size_t n = ring.size();
        Box near = boxes[l];
        near.lo -= glm::dvec2(reach), near.hi += glm::dvec2(reach);
        for (std::size_t i = 0; i < n; ++i) {
            const glm::dvec2 a = map(ring[i]), b = map(ring[(i + 1) % n]);
            const double len = glm::length(b - a);
            if (len < 1.0) continue;
            // Outer rings run counter-clockwise on the map: the outward normal is the direction turned clockwise.
            const glm::dvec2 dir = (b - a) / len, normal(dir.y, -dir.x), mid = 0.5 * (a + b);
            double t = reach;
            for (const Seg& s : segs) {
                if (!s.box.meets(near)) continue;
                const glm::dvec2 sd = glm::normalize(s.b - s.a);
                if (std::abs(glm::dot(sd, dir)) < cos30) continue;
                const double h = ray_hit(mid, normal, s.a, s.b);
                if (h > 0.0 && h <= t) t = h;
            }
            if (!(t < reach)) continue;
            bool blocked = crosses(ring, mid, normal, t, long(i));
            for (const auto& hole : lot.polygon.holes) blocked = blocked || crosses(hole, mid, normal, t, -1);
            Box ray;
            ray.add(mid);
            ray.add(mid + t * normal);
            for (std::size_t o = 0; o < lots.size() && !blocked; ++o)
                if (o != l && boxes[o].meets(ray)) blocked = crosses(lots[o].polygon.outer, mid, normal, t, -1);
            if (!blocked) lot.street_edges.push_back(int(i));
        }
    }
}

}  // namespace proclod
