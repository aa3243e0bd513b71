// gen_city: writes the lots of the city example (examples/city/) as GeoJSON, and its
// LoD configuration with a camera path that drives along the streets (paper §6: a
// city of 1,436 buildings seen from a car).
//
//   gen_city [--buildings N] [--seed S] [--out lots.geojson] [--camera-out lod.toml]
//            [--frames F] [--min-dist D] [--max-dist D] [--route-length M]
//
// The city is a street grid whose intersections are jittered and the whole grid turned
// a little, so that no block is a rectangle and nothing is axis-aligned. Avenues (every
// third street) are wider than the side streets. Each block is the quadrilateral of its
// four intersections inset by half the width of each street around it; a ring of lots
// of one depth runs around its inside edge, the middle is left to gardens. Along each
// block edge the ring is cut perpendicular to the street into lots. The lot at each
// block corner takes the whole corner, so it fronts two streets (its polygon is a
// pentagon, convex or slightly concave); all other lots are rectangles. Every lot is
// counter-clockwise (on the map, x east, y north) with its first edge on the street, so
// that CGA's comp(f) calls that face "front" (and a corner lot's second street face
// "left").
//
// Building types (the start rules of examples/city/city.cga) depend on the distance
// from the centre: offices and shop blocks downtown, apartments around them, row
// houses at the edge; each type has its own range of frontages, and corner lots are
// never row houses. Each lot's properties set the grammar's attributes under its
// import prefix ("row.floors", "apt.wall_color", ...).
//
// Exactly N lots: the block sizes are scaled (bisection on one factor) until the grid
// holds at least N lots, and the surplus is merged into neighbours along the same
// street (the merged lot takes a type that fits its frontage). A city smaller than one
// block's four corner lots keeps the first N. Frontages are scaled to fill each street
// exactly, so a few leave their type's range by some metres.
//
// The camera path: a drive from the intersection nearest the centre, going straight
// where it can and turning now and then, never along a street twice, keeping off the
// ring road round the city where it can, to the route length. Keys lie on the street centre lines: at each intersection passed straight,
// every <= 35 m along a street, and a short way before and after each turn, so the
// Catmull-Rom curve through them cuts each corner inside the crossing. The camera is
// 1.7 m above the street and looks 25 m ahead along the route; key times are arc
// length at 10 m/s.
//
// Output is deterministic: a fixed PRNG (splitmix64), no clock, fixed number formats.

#include <glm/glm.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using glm::dvec2;

constexpr double kPi = 3.14159265358979323846;

// ------------------------------------------------------------------ options

struct Options {
    int buildings = 1436;
    std::uint64_t seed = 1;
    std::string out = "lots.geojson";
    std::string camera_out;     ///< empty: no LoD config
    int frames = 300;
    double min_dist = 10.0;     ///< Distance_LoD thresholds written into the config
    double max_dist = 120.0;
    double route_length = 1800.0;  ///< metres of driving
};

// ------------------------------------------------------------------ randomness

/// splitmix64 (Steele, Lea, Flood 2014): tiny, fast, the same numbers everywhere.
class Rng {
public:
    explicit Rng(std::uint64_t seed) : s_(seed) {}
    std::uint64_t next()
    {
        std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    /// Uniform in [0, 1).
    double unit() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }
    double uniform(double a, double b) { return a + (b - a) * unit(); }
    int integer(int lo, int hi) { return lo + int(next() % std::uint64_t(hi - lo + 1)); }  ///< [lo, hi]
    bool chance(double p) { return unit() < p; }
    /// An index drawn with the given (non-negative) weights.
    int pick(const std::vector<double>& weights)
    {
        double total = 0.0;
        for (double w : weights) total += w;
        double x = unit() * total;
        for (std::size_t i = 0; i < weights.size(); ++i) {
            if (x < weights[i]) return int(i);
            x -= weights[i];
        }
        return int(weights.size()) - 1;
    }
    template <class T>
    const T& element(const std::vector<T>& v) { return v[std::size_t(next() % v.size())]; }

private:
    std::uint64_t s_;
};

// ------------------------------------------------------------------ building types

enum Type { RowHouse, Apartment, ShopBlock, Office, kTypes };

struct TypeInfo {
    const char* rule;    ///< start rule in city.cga
    const char* prefix;  ///< import prefix of its attributes
    double min_w, max_w; ///< frontage range, metres
};

const TypeInfo kTypeInfo[kTypes] = {
    {"RowHouse", "row", 5.5, 8.5},
    {"Apartment", "apt", 13.0, 20.0},
    {"ShopBlock", "shop", 9.0, 16.0},
    {"Office", "off", 18.0, 28.0},
};

/// Type weights by zone: 0 downtown, 1 inner ring, 2 outskirts.
const double kZoneWeights[3][kTypes] = {
    {0.02, 0.28, 0.40, 0.30},
    {0.42, 0.30, 0.22, 0.06},
    {0.70, 0.20, 0.10, 0.00},
};

int zone_of(double r) { return r < 0.30 ? 0 : r < 0.62 ? 1 : 2; }

Type pick_type(Rng& rng, int zone, bool corner)
{
    std::vector<double> w(kZoneWeights[zone], kZoneWeights[zone] + kTypes);
    if (corner) w[RowHouse] = 0.0;
    return Type(rng.pick(w));
}

/// The type for a frontage that no longer fits `t` (after merging or splitting).
Type fit_type(Type t, double frontage, bool corner)
{
    if (frontage >= kTypeInfo[t].min_w - 1.0 && frontage <= kTypeInfo[t].max_w + 2.0 && !(corner && t == RowHouse))
        return t;
    if (frontage < 9.0 && !corner) return RowHouse;
    if (frontage < 16.0) return ShopBlock;
    if (frontage < 22.0) return Apartment;
    return Office;
}

// ------------------------------------------------------------------ geometry

double cross(dvec2 a, dvec2 b) { return a.x * b.y - a.y * b.x; }
dvec2 left_normal(dvec2 u) { return {-u.y, u.x}; }

double signed_area(const std::vector<dvec2>& ring)
{
    double a = 0.0;
    for (std::size_t i = 0; i < ring.size(); ++i) a += cross(ring[i], ring[(i + 1) % ring.size()]);
    return 0.5 * a;
}

/// Intersection of the lines p + s u and q + t v (not parallel).
dvec2 intersect(dvec2 p, dvec2 u, dvec2 q, dvec2 v) { return p + u * (cross(q - p, v) / cross(u, v)); }

/// Inset of a convex CCW polygon, edge k moved inward by dist[k].
std::vector<dvec2> inset(const std::vector<dvec2>& poly, const std::vector<double>& dist)
{
    const std::size_t n = poly.size();
    std::vector<dvec2> out(n);
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t prev = (k + n - 1) % n;
        const dvec2 up = glm::normalize(poly[k] - poly[prev]), uk = glm::normalize(poly[(k + 1) % n] - poly[k]);
        out[k] = intersect(poly[prev] + dist[prev] * left_normal(up), up, poly[k] + dist[k] * left_normal(uk), uk);
    }
    return out;
}

// ------------------------------------------------------------------ the city

struct Lot {
    std::vector<dvec2> ring;  ///< CCW, first edge on the street
    Type type = RowHouse;
    bool corner = false;
    double frontage = 0.0;    ///< length of the first edge
    int block = 0, strip = 0;
    int zone = 2;
};

struct Grid {
    int nx = 0, ny = 0;                 ///< blocks along x (east) and y (north)
    std::vector<dvec2> p;               ///< (nx + 1) x (ny + 1) intersections
    std::vector<double> width_x;        ///< nx + 1 north-south streets (constant x), widths
    std::vector<double> width_y;        ///< ny + 1 east-west streets
    dvec2 at(int i, int j) const { return p[std::size_t(j) * std::size_t(nx + 1) + std::size_t(i)]; }
};

struct City {
    Grid grid;
    std::vector<Lot> lots;
};

/// Unit random numbers drawn once per grid layout, so that scaling the blocks moves
/// every street smoothly.
struct Layout {
    int nx = 0, ny = 0;
    std::vector<double> block_u_x, block_u_y;  ///< block sizes in [0, 1)
    std::vector<dvec2> jitter;                  ///< per intersection, in [-1, 1]^2
    std::vector<double> depth_u;                ///< per block
    double angle = 0.0;                         ///< radians
    std::uint64_t lot_seed = 0;
};

Layout make_layout(int nx, int ny, std::uint64_t seed)
{
    Rng rng(seed);
    Layout l;
    l.nx = nx;
    l.ny = ny;
    for (int i = 0; i < nx; ++i) l.block_u_x.push_back(rng.unit());
    for (int j = 0; j < ny; ++j) l.block_u_y.push_back(rng.unit());
    for (int k = 0; k < (nx + 1) * (ny + 1); ++k) l.jitter.push_back({rng.uniform(-1, 1), rng.uniform(-1, 1)});
    for (int k = 0; k < nx * ny; ++k) l.depth_u.push_back(rng.unit());
    l.angle = (rng.chance(0.5) ? 1.0 : -1.0) * rng.uniform(5.0, 14.0) * kPi / 180.0;
    l.lot_seed = rng.next();
    return l;
}

double street_width(int index) { return index % 3 == 0 ? 22.0 : 14.0; }

Grid make_grid(const Layout& l, double scale)
{
    Grid g;
    g.nx = l.nx;
    g.ny = l.ny;
    for (int i = 0; i <= l.nx; ++i) g.width_x.push_back(street_width(i));
    for (int j = 0; j <= l.ny; ++j) g.width_y.push_back(street_width(j));
    // Street centre lines: block size plus half of each street on its sides.
    std::vector<double> xs{0.0}, ys{0.0};
    for (int i = 0; i < l.nx; ++i)
        xs.push_back(xs.back() + scale * (72.0 + 40.0 * l.block_u_x[i]) + 0.5 * (g.width_x[i] + g.width_x[i + 1]));
    for (int j = 0; j < l.ny; ++j)
        ys.push_back(ys.back() + scale * (56.0 + 30.0 * l.block_u_y[j]) + 0.5 * (g.width_y[j] + g.width_y[j + 1]));
    const dvec2 centre{xs.back() / 2, ys.back() / 2};
    const double c = std::cos(l.angle), s = std::sin(l.angle);
    for (int j = 0; j <= l.ny; ++j)
        for (int i = 0; i <= l.nx; ++i) {
            const dvec2 q = dvec2{xs[i], ys[j]} + 4.0 * l.jitter[std::size_t(j * (l.nx + 1) + i)] - centre;
            g.p.push_back({c * q.x - s * q.y, s * q.x + c * q.y});
        }
    return g;
}

/// Frontages for a run of `length` metres: drawn by type until the run is full, then
/// scaled to fill it exactly.
std::vector<std::pair<Type, double>> fill_run(Rng& rng, double length, int zone)
{
    std::vector<std::pair<Type, double>> lots;
    double used = 0.0;
    while (true) {
        const Type t = pick_type(rng, zone, false);
        const double w = rng.uniform(kTypeInfo[t].min_w, kTypeInfo[t].max_w);
        // Stop at the count whose total comes closest to the run.
        if (used + w > length && !lots.empty() && (used + w - length) > (length - used)) break;
        lots.push_back({t, w});
        used += w;
        if (used >= length) break;
    }
    for (auto& [t, w] : lots) w *= length / used;
    return lots;
}

std::vector<Lot> make_lots(const Grid& g, const Layout& l)
{
    Rng rng(l.lot_seed);
    std::vector<Lot> lots;
    // The city's half extent, for the zones (rings around the centre).
    double extent = 0.0;
    for (const dvec2& q : g.p) extent = std::max(extent, glm::length(q));
    for (int j = 0; j < g.ny; ++j) {
        for (int i = 0; i < g.nx; ++i) {
            const int block = j * g.nx + i;
            // Corners CCW: SW, SE, NE, NW; edge k lies on the street below, right, above, left.
            const std::vector<dvec2> corners{g.at(i, j), g.at(i + 1, j), g.at(i + 1, j + 1), g.at(i, j + 1)};
            const std::vector<double> half{0.5 * g.width_y[j], 0.5 * g.width_x[i + 1], 0.5 * g.width_y[j + 1],
                                           0.5 * g.width_x[i]};
            const std::vector<dvec2> q = inset(corners, half);
            dvec2 centre(0.0);
            for (const dvec2& c : q) centre += 0.25 * c;
            const double r = glm::length(centre) / std::max(1.0, extent * 0.85);
            const int zone = zone_of(r);
            double shortest = 1e30;
            for (int k = 0; k < 4; ++k) shortest = std::min(shortest, glm::length(q[(k + 1) % 4] - q[k]));
            const double depth_lo = zone == 2 ? 13.0 : zone == 1 ? 15.0 : 18.0;
            const double depth = std::min(depth_lo + 5.0 * l.depth_u[std::size_t(block)], 0.35 * shortest);
            const std::vector<dvec2> inner = inset(q, std::vector<double>(4, depth));
            // feet[k]: the foot of inner[k] on the edge arriving at corner k. The corner
            // lot at k runs from it round the corner; the strip before ends on it. One
            // point for both, so the neighbours share their edge exactly.
            std::vector<dvec2> feet(4);
            for (int k = 0; k < 4; ++k) {
                const dvec2 prev_c = q[(k + 3) % 4], up = glm::normalize(q[k] - prev_c);
                feet[k] = prev_c + up * glm::dot(inner[k] - prev_c, up);
            }

            for (int k = 0; k < 4; ++k) {
                const dvec2 c0 = q[k], c1 = q[(k + 1) % 4];
                const dvec2 u = glm::normalize(c1 - c0), n = left_normal(u);
                const dvec2 i0 = inner[k], i1 = inner[(k + 1) % 4];
                const dvec2 f0 = feet[k], f1 = feet[(k + 1) % 4];
                const double e0 = glm::dot(i0 - c0, u);   // where the inner edge starts
                const double end = glm::dot(f1 - c0, u);  // where this street's lots end
                auto a = [&](double s) { return c0 + s * u; };
                auto b = [&](double s) { return c0 + s * u + depth * n; };

                const Type corner_type = pick_type(rng, zone, true);
                // Its building has a second street face as long as the lot is deep: a
                // narrower frontage keeps it the size of its neighbours.
                double s1 = e0 + 0.6 * rng.uniform(kTypeInfo[corner_type].min_w, kTypeInfo[corner_type].max_w);
                s1 = std::min(s1, end - 6.0);
                Lot corner;
                corner.ring = {c0, a(s1), b(s1), i0, f0};
                corner.type = corner_type;
                corner.corner = true;
                corner.block = block;
                corner.strip = k;
                corner.zone = zone;
                lots.push_back(corner);

                double s = s1;
                for (const auto& [t, w] : fill_run(rng, end - s1, zone)) {
                    Lot lot;
                    lot.ring = {a(s), a(s + w), b(s + w), b(s)};
                    lot.type = t;
                    lot.block = block;
                    lot.strip = k;
                    lot.zone = zone;
                    lots.push_back(lot);
                    s += w;
                }
                // The last cut ends exactly on the foot of inner[k + 1].
                lots.back().ring[1] = f1;
                lots.back().ring[2] = i1;
            }
        }
    }
    for (Lot& lot : lots) lot.frontage = glm::length(lot.ring[1] - lot.ring[0]);
    return lots;
}

/// Merges `surplus` pairs of neighbouring lots along the same street, preferring the
/// narrowest pairs, so that the city has exactly the lots asked for. A corner lot may
/// swallow the lot after it and stays a corner lot. When no pair is left (a city
/// smaller than one block's four streets), lots are dropped from the end.
void merge_surplus(std::vector<Lot>& lots, std::size_t surplus, Rng& rng)
{
    while (surplus > 0) {
        std::vector<std::pair<double, std::size_t>> pairs;  // (combined frontage + noise, first index)
        for (std::size_t k = 0; k + 1 < lots.size(); ++k) {
            const Lot &x = lots[k], &y = lots[k + 1];
            if (y.corner || x.block != y.block || x.strip != y.strip) continue;
            pairs.push_back({x.frontage + y.frontage + (x.corner ? 12.0 : 0.0) + rng.uniform(0.0, 4.0), k});
        }
        if (pairs.empty()) {
            lots.resize(lots.size() - surplus);
            return;
        }
        const auto best = std::min_element(pairs.begin(), pairs.end());
        Lot& x = lots[best->second];
        const Lot& y = lots[best->second + 1];
        x.ring[1] = y.ring[1];
        x.ring[2] = y.ring[2];
        x.frontage = glm::length(x.ring[1] - x.ring[0]);
        x.type = fit_type(x.frontage > y.frontage || x.corner ? x.type : y.type, x.frontage, x.corner);
        lots.erase(lots.begin() + std::ptrdiff_t(best->second + 1));
        --surplus;
    }
}

/// Every type at least once (small cities): the lot whose frontage suits a missing
/// type best takes it.
void ensure_every_type(std::vector<Lot>& lots)
{
    for (int t = 0; t < kTypes; ++t) {
        if (std::any_of(lots.begin(), lots.end(), [t](const Lot& l) { return l.type == t; })) continue;
        const double want = 0.5 * (kTypeInfo[t].min_w + kTypeInfo[t].max_w);
        std::size_t best = lots.size();
        double best_d = 1e30;
        for (std::size_t k = 0; k < lots.size(); ++k) {
            if (lots[k].corner && t == RowHouse) continue;
            int same = 0;  // never take the last lot of a type
            for (const Lot& l : lots) same += l.type == lots[k].type;
            if (same <= 1) continue;
            const double d = std::abs(lots[k].frontage - want);
            if (d < best_d) best_d = d, best = k;
        }
        if (best < lots.size()) lots[best].type = Type(t);
    }
}

int grid_size(int buildings)
{
    return std::max(1, int(std::lround(std::sqrt(double(buildings) / 26.0))));
}

/// The city with exactly `buildings` lots.
City make_city(const Options& o)
{
    const int nx = std::max(1, int(std::lround(grid_size(o.buildings) * 1.12)));
    const int ny = grid_size(o.buildings);
    const Layout layout = make_layout(nx, ny, o.seed);
    // Bisection on the block scale: the smallest scale with at least N lots.
    // Below 0.85 the blocks get too small for two corner lots along a street.
    double lo = 0.85, hi = 4.0;
    for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (make_lots(make_grid(layout, mid), layout).size() >= std::size_t(o.buildings)) hi = mid;
        else lo = mid;
    }
    City city;
    city.grid = make_grid(layout, hi);
    city.lots = make_lots(city.grid, layout);
    Rng rng(layout.lot_seed ^ 0x5DEECE66Dull);
    if (city.lots.size() > std::size_t(o.buildings)) merge_surplus(city.lots, city.lots.size() - std::size_t(o.buildings), rng);
    ensure_every_type(city.lots);
    return city;
}

// ------------------------------------------------------------------ attributes

std::string num(double v, int decimals)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    std::string s(buf);
    if (s.find_first_not_of("-0.") == std::string::npos) s = s.substr(s[0] == '-' ? 1 : 0);  // no "-0.00"
    return s;
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

const std::vector<std::string> kRowWalls{"#a4553c", "#b5654a", "#8e4b36", "#c9b48a", "#d8cfc0", "#7d8c94", "#9c6b4e",
                                         "#c48c6a", "#e0d6bf"};
const std::vector<std::string> kRowRoofs{"#4f4541", "#5b3a2e", "#3f4448", "#6b4a3a"};
const std::vector<std::string> kAptWalls{"#d9c7a7", "#e3d5b8", "#c7d3d6", "#e0c3a8", "#cfcab8", "#b9c4b0", "#e8e2d4"};
const std::vector<std::string> kAptBases{"#9a8a76", "#7f7a72", "#8c6f5a", "#6f7478"};
const std::vector<std::string> kShopWalls{"#c8b89a", "#d6c3a0", "#b7a48a", "#ccbfae", "#a9a08f", "#d2b48c"};
const std::vector<std::string> kShopPiers{"#d8d0c0", "#e6dfd0", "#bfb6a4"};
const std::vector<std::string> kCores{"#b5b0a6", "#9fa4a8", "#c4bcae", "#8f9498"};
const std::vector<std::string> kRoofs{"#6e6b66", "#5d5550", "#7d7a74", "#4f4c49"};

/// The lot's feature properties as "key": value pairs (values already JSON).
std::vector<std::pair<std::string, std::string>> properties(const Lot& lot, Rng& rng)
{
    const std::string p = std::string(kTypeInfo[lot.type].prefix) + ".";
    std::vector<std::pair<std::string, std::string>> props{{"startRule", quoted(kTypeInfo[lot.type].rule)}};
    auto add = [&](const std::string& key, const std::string& value) { props.push_back({p + key, value}); };
    const std::string corner = lot.corner ? "true" : "false";
    switch (lot.type) {
    case RowHouse:
        add("floors", std::to_string(rng.pick({0.5, 0.42, 0.08}) + 2));
        add("roof_angle", num(rng.uniform(35.0, 50.0), 1));
        add("wall_color", quoted(rng.element(kRowWalls)));
        add("roof_color", quoted(rng.element(kRowRoofs)));
        break;
    case Apartment:
        add("floors", std::to_string(lot.zone == 0 ? rng.integer(4, 5) : lot.zone == 1 ? rng.integer(3, 4) : 3));
        add("wall_color", quoted(rng.element(kAptWalls)));
        add("base_color", quoted(rng.element(kAptBases)));
        add("roof_color", quoted(rng.element(kRoofs)));
        add("corner", corner);
        break;
    case ShopBlock:
        add("upper_floors", std::to_string(lot.zone == 0 ? rng.integer(2, 3) : rng.integer(1, 2)));
        add("roof_type", quoted(rng.chance(0.45) ? "hip" : "flat"));
        add("wall_color", quoted(rng.element(kShopWalls)));
        add("pier_color", quoted(rng.element(kShopPiers)));
        add("roof_color", quoted(rng.element(kRoofs)));
        add("corner", corner);
        break;
    case Office:
        add("floors", std::to_string(lot.zone == 0 ? rng.integer(6, 10) : rng.integer(4, 6)));
        add("roof_units", std::to_string(rng.integer(1, 2)));
        add("core_color", quoted(rng.element(kCores)));
        add("corner", corner);
        break;
    default: break;
    }
    return props;
}

std::string geojson(const City& city, std::uint64_t seed)
{
    Rng rng(seed * 0x9E3779B97F4A7C15ull + 7);
    std::ostringstream out;
    out << "{\"type\":\"FeatureCollection\",\n\"features\":[\n";
    for (std::size_t k = 0; k < city.lots.size(); ++k) {
        const Lot& lot = city.lots[k];
        out << "{\"type\":\"Feature\",\"properties\":{\"id\":" << k;
        for (const auto& [key, value] : properties(lot, rng)) out << ",\"" << key << "\":" << value;
        out << "},\"geometry\":{\"type\":\"Polygon\",\"coordinates\":[[";
        for (std::size_t v = 0; v <= lot.ring.size(); ++v) {
            const dvec2 q = lot.ring[v % lot.ring.size()];
            out << (v ? "," : "") << "[" << num(q.x, 2) << "," << num(q.y, 2) << "]";
        }
        out << "]]}}" << (k + 1 < city.lots.size() ? "," : "") << "\n";
    }
    out << "]}\n";
    return out.str();
}

// ------------------------------------------------------------------ camera path

struct Node {
    int i = 0, j = 0;
    bool operator==(const Node&) const = default;
};

/// A drive through the grid's intersections: from the one nearest the centre, straight
/// on where possible (a turn now and then), never along a street twice, never onto the
/// outer ring road unless there is no other way.
std::vector<Node> drive(const Grid& g, double length, Rng& rng)
{
    Node cur{g.nx / 2, g.ny / 2};
    std::vector<Node> route{cur};
    std::set<std::array<int, 4>> used;
    auto key = [](Node a, Node b) {
        return a.i < b.i || (a.i == b.i && a.j < b.j) ? std::array<int, 4>{a.i, a.j, b.i, b.j}
                                                      : std::array<int, 4>{b.i, b.j, a.i, a.j};
    };
    const int di[4] = {1, 0, -1, 0}, dj[4] = {0, 1, 0, -1};
    int heading = rng.integer(0, 3);
    double driven = 0.0;
    while (driven < length) {
        std::vector<double> w(4, 0.0);
        for (int h = 0; h < 4; ++h) {
            const Node next{cur.i + di[h], cur.j + dj[h]};
            if (next.i < 0 || next.j < 0 || next.i > g.nx || next.j > g.ny) continue;
            if (used.count(key(cur, next))) continue;
            if (h == (heading + 2) % 4) continue;  // no U-turns
            const bool ring = ((next.i == 0 || next.i == g.nx) && cur.i == next.i) ||
                              ((next.j == 0 || next.j == g.ny) && cur.j == next.j);
            w[h] = (h == heading ? 3.0 : 1.0) * (ring ? 0.05 : 1.0);
        }
        if (std::all_of(w.begin(), w.end(), [](double x) { return x == 0.0; })) break;
        heading = rng.pick(w);
        const Node next{cur.i + di[heading], cur.j + dj[heading]};
        used.insert(key(cur, next));
        driven += glm::length(g.at(next.i, next.j) - g.at(cur.i, cur.j));
        route.push_back(next);
        cur = next;
    }
    return route;
}

/// Points along a polyline at arc length s (clamped; extrapolated past the end).
dvec2 along(const std::vector<dvec2>& line, const std::vector<double>& arc, double s)
{
    if (s >= arc.back()) {
        const dvec2 u = glm::normalize(line.back() - line[line.size() - 2]);
        return line.back() + (s - arc.back()) * u;
    }
    const std::size_t k = std::size_t(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin());
    const std::size_t a = k == 0 ? 0 : k - 1;
    const double t = (s - arc[a]) / std::max(1e-9, arc[a + 1] - arc[a]);
    return line[a] + t * (line[a + 1] - line[a]);
}

struct Key {
    double t;
    dvec2 position, look_at;  ///< map coordinates
};

std::vector<Key> camera_keys(const Grid& g, const std::vector<Node>& route)
{
    std::vector<dvec2> pts;
    std::vector<dvec2> v;
    for (const Node& n : route) v.push_back(g.at(n.i, n.j));
    if (v.size() < 2) v.push_back(v.front() + dvec2(40.0, 0.0));
    const double spacing = 35.0, turn_r = 9.0;
    auto segment = [&](dvec2 a, dvec2 b) {  // intermediate keys from a (excluded) to b (excluded)
        const double len = glm::length(b - a);
        const int parts = std::max(1, int(std::ceil(len / spacing)));
        for (int p = 1; p < parts; ++p) pts.push_back(a + (b - a) * (double(p) / parts));
    };
    pts.push_back(v.front());
    dvec2 from = v.front();
    for (std::size_t k = 1; k + 1 < v.size(); ++k) {
        const dvec2 u_in = glm::normalize(v[k] - v[k - 1]), u_out = glm::normalize(v[k + 1] - v[k]);
        if (glm::dot(u_in, u_out) > 0.9) {  // straight on
            segment(from, v[k]);
            pts.push_back(v[k]);
            from = v[k];
        } else {
            const dvec2 before = v[k] - turn_r * u_in, after = v[k] + turn_r * u_out;
            segment(from, before);
            pts.push_back(before);
            pts.push_back(after);
            from = after;
        }
    }
    segment(from, v.back());
    pts.push_back(v.back());

    std::vector<double> arc{0.0};
    for (std::size_t k = 1; k < pts.size(); ++k) arc.push_back(arc.back() + glm::length(pts[k] - pts[k - 1]));
    std::vector<Key> keys;
    const double speed = 10.0, ahead = 25.0;
    for (std::size_t k = 0; k < pts.size(); ++k) keys.push_back({arc[k] / speed, pts[k], along(pts, arc, arc[k] + ahead)});
    return keys;
}

std::string lod_toml(const Options& o, const std::vector<Key>& keys, std::size_t lots)
{
    std::ostringstream out;
    out << "# LoD configuration of the city experiment (paper §6): a car drives along the streets of\n"
        << "# the " << lots << "-building city, and Distance_LoD from the camera picks each asset's level.\n"
        << "# Written by tools/gen_city.cpp; regenerate instead of editing:\n"
        << "#   gen_city --buildings " << o.buildings << " --seed " << o.seed << " --frames " << o.frames
        << " --min-dist " << num(o.min_dist, 1) << " --max-dist " << num(o.max_dist, 1)
        << " --out examples/city/lots.geojson --camera-out examples/city/lod.toml\n"
        << "#   proclod lod examples/city/city.cga --lots examples/city/lots.geojson --config examples/city/lod.toml "
           "--frames 0:"
        << (o.frames - 1) << "\n"
        << "# Keys lie on the street centre lines, 1.7 m above the street (world = (x, 1.7, -y) of the\n"
        << "# map), each looking 25 m ahead along the route; t is seconds at 10 m/s.\n"
        << "[camera]\n"
        << "fov_y = 60.0\n"
        << "resolution = [1920, 1080]\n"
        << "frames = " << o.frames << "\n";
    for (const Key& k : keys) {
        out << "\n[[camera.keys]]\n"
            << "t = " << num(k.t, 3) << "\n"
            << "position = [" << num(k.position.x, 2) << ", 1.7, " << num(-k.position.y, 2) << "]\n"
            << "look_at = [" << num(k.look_at.x, 2) << ", 1.7, " << num(-k.look_at.y, 2) << "]\n";
    }
    out << "\n[lod]\n"
        << "targets = [\"*\"]\n"
        << "min_keep = 10     # keep below 10: the asset's impostor (a textured quad)\n"
        << "levels = 20       # reduced assets cached in 5% steps\n"
        << "keep = \"\"\"\n"
        << "Distance_LoD(camera, prod, min_dist = " << num(o.min_dist, 1) << ", max_dist = " << num(o.max_dist, 1)
        << ")\n"
        << "\"\"\"\n";
    return out.str();
}

// ------------------------------------------------------------------ main

bool write_text(const std::string& path, const std::string& text)
{
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    if (!f) {
        std::fprintf(stderr, "gen_city: cannot write %s\n", path.c_str());
        return false;
    }
    return true;
}

int usage()
{
    std::fprintf(stderr,
                 "usage: gen_city [--buildings N (1436)] [--seed S (1)] [--out lots.geojson]\n"
                 "                [--camera-out lod.toml] [--frames F (300)] [--min-dist D (10)]\n"
                 "                [--max-dist D (120)] [--route-length M (1800)]\n");
    return 2;
}

bool parse_number(const char* text, double& out)
{
    char* end = nullptr;
    out = std::strtod(text, &end);
    return end != text && *end == '\0' && std::isfinite(out);
}

}  // namespace

int main(int argc, char** argv)
{
    Options o;
    for (int k = 1; k < argc; ++k) {
        const std::string a = argv[k];
        if (k + 1 >= argc) return usage();
        const char* v = argv[++k];
        double x = 0.0;
        if (a == "--out") o.out = v;
        else if (a == "--camera-out" || a == "--camera") o.camera_out = v;
        else if (!parse_number(v, x)) return usage();
        else if (a == "--buildings" && x >= 1 && x <= 1e6) o.buildings = int(x);
        else if (a == "--seed" && x >= 0) o.seed = std::uint64_t(x);
        else if (a == "--frames" && x >= 2 && x <= 1e6) o.frames = int(x);
        else if (a == "--min-dist" && x >= 0) o.min_dist = x;
        else if (a == "--max-dist" && x > 0) o.max_dist = x;
        else if (a == "--route-length" && x > 0) o.route_length = x;
        else return usage();
    }
    if (o.max_dist <= o.min_dist) return usage();

    const City city = make_city(o);
    for (const Lot& l : city.lots)
        if (!(signed_area(l.ring) > 1.0)) {
            std::fprintf(stderr, "gen_city: internal error: a lot of block %d is not counter-clockwise\n", l.block);
            return 1;
        }
    bool ok = write_text(o.out, geojson(city, o.seed));
    int count[kTypes] = {};
    for (const Lot& l : city.lots) ++count[l.type];
    std::printf("%zu lots (%d row houses, %d apartments, %d shop blocks, %d offices) on %d x %d blocks -> %s\n",
                city.lots.size(), count[RowHouse], count[Apartment], count[ShopBlock], count[Office], city.grid.nx,
                city.grid.ny, o.out.c_str());
    if (!o.camera_out.empty()) {
        Rng rng(o.seed * 0xD1B54A32D192ED03ull + 11);
        const std::vector<Node> route = drive(city.grid, o.route_length, rng);
        const std::vector<Key> keys = camera_keys(city.grid, route);
        ok = write_text(o.camera_out, lod_toml(o, keys, city.lots.size())) && ok;
        std::printf("camera path: %zu keys, %.0f m through %zu intersections, %d frames -> %s\n", keys.size(),
                    keys.back().t * 10.0, route.size(), o.frames, o.camera_out.c_str());
    }
    return ok ? 0 : 1;
}
