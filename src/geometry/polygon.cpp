// The planar polygon kernel: normals, areas, loop cleaning, triangulation,
// slab clipping with caps, prism extrusion and polygon offsetting.
//
// Algorithms:
// - Normals and vector areas by Newell's method (Sutherland, Sproull and
//   Schumacker, "A Characterization of Ten Hidden-Surface Algorithms", 1974),
//   summed relative to the first vertex so far-from-origin input keeps its
//   precision.
// - Triangulation by ear clipping (Meisters, "Polygons have ears", 1975) on
//   the projection to the dominant plane of the normal. Holes are eliminated
//   first by bridging each hole's rightmost vertex to a visible vertex of the
//   outer loop, holes taken right to left (D. Eberly, "Triangulation by Ear
//   Clipping", Geometric Tools, 2002). When no ear is found the clipper falls
//   back in stages (drop degenerate vertices, relax the ear test, accept any
//   convex vertex), an idea of mapbox/earcut, with a bounded number of passes.
// - Clipping a face by a half-space: each loop is cut into the chains that
//   lie inside, and the chains are reconnected along the cut line in sorted
//   order, the one-line case of Weiler and Atherton ("Hidden surface removal
//   using polygon area sorting", 1977). A concave face thus yields several
//   faces, never one face with zero-width bridges.
// - Caps: the edges the kept faces leave on a cutting plane are chained into
//   loops by planar face tracing (at a vertex take the leftmost turn), then
//   nested by containment: even depth is an outer loop, odd depth a hole.
// - Offsetting: Clipper by A. Johnson (libpolyclipping), mitred joins.
#include "geometry/polygon.hpp"
#include "geometry/uv.hpp"

#include <polyclipping/clipper.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <unordered_map>
#include <utility>

namespace proclod::geometry {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool is_finite(const vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }
bool is_finite(const vec2& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

template <class V>
bool all_finite(const std::vector<V>& loop) {
    return std::all_of(loop.begin(), loop.end(), [](const V& p) { return is_finite(p); });
}

/// Largest side of the loop's bounding box.
double loop_extent(const std::vector<vec3>& loop) {
    if (loop.empty()) return 0.0;
    vec3 lo = loop[0], hi = loop[0];
    for (const vec3& p : loop) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    const vec3 size = hi - lo;
    return std::max({size.x, size.y, size.z});
}

double cross2(const vec2& a, const vec2& b) { return a.x * b.y - a.y * b.x; }

/// > 0 when a, b, c turn left (counter-clockwise).
double orient(const vec2& a, const vec2& b, const vec2& c) { return cross2(b - a, c - a); }

double dist2(const vec2& a, const vec2& b) {
    const vec2 d = b - a;
    return d.x * d.x + d.y * d.y;
}

/// The two coordinates kept when projecting along the dominant axis of n,
/// ordered so that loops counter-clockwise seen from n stay counter-clockwise.
struct Projection {
    int u = 0;
    int v = 1;
};

Projection dominant_projection(const vec3& n) {
    const vec3 a = glm::abs(n);
    const int k = a.x >= a.y ? (a.x >= a.z ? 0 : 2) : (a.y >= a.z ? 1 : 2);
    Projection pr{(k + 1) % 3, (k + 2) % 3};
    if (n[k] < 0) std::swap(pr.u, pr.v);
    return pr;
}

vec2 project(const vec3& p, Projection pr) { return {p[pr.u], p[pr.v]}; }

/// Even-odd point in polygon test on a projected 3D loop.
bool point_in_loop(const vec2& q, const std::vector<vec3>& loop, Projection pr) {
    bool inside = false;
    for (std::size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) {
        const vec2 a = project(loop[i], pr), b = project(loop[j], pr);
        if ((a.y > q.y) != (b.y > q.y) && q.x < a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y)) inside = !inside;
    }
    return inside;
}

bool point_in_loop(const vec2& q, const std::vector<vec2>& loop) {
    bool inside = false;
    for (std::size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) {
        const vec2& a = loop[i];
        const vec2& b = loop[j];
        if ((a.y > q.y) != (b.y > q.y) && q.x < a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y)) inside = !inside;
    }
    return inside;
}

// ---------------------------------------------------------------------------
// Loop cleaning

/// True if b adds nothing to a -> b -> c: it lies within tol of the line a-c
/// (a straight vertex or a spike), or a and c coincide (a needle).
bool is_redundant(const vec3& a, const vec3& b, const vec3& c, double tol) {
    const vec3 ac = c - a;
    const double len = glm::length(ac);
    if (len <= tol) return true;
    return glm::length(glm::cross(b - a, ac)) <= tol * len;
}

bool near(const vec3& a, const vec3& b, double tol) { return glm::length(b - a) <= tol; }

// ---------------------------------------------------------------------------
// Ear clipping

constexpr std::uint32_t kNone = 0xffffffffu;

/// A vertex of the ring being clipped: a doubly linked list in a vector.
struct EarNode {
    vec2 p;
    std::uint32_t index;  ///< index of the vertex in the face's vertex list
    std::uint32_t prev;
    std::uint32_t next;
};

struct HoleRing {
    std::uint32_t node;  ///< rightmost vertex of the hole
    double x;
};

/// Per-thread scratch so that triangulating millions of faces does not
/// allocate once the buffers have grown.
struct EarScratch {
    std::vector<EarNode> nodes;
    std::vector<HoleRing> holes;
};

EarScratch& ear_scratch() {
    thread_local EarScratch scratch;
    return scratch;
}

void unlink(std::vector<EarNode>& nd, std::uint32_t i) {
    nd[nd[i].prev].next = nd[i].next;
    nd[nd[i].next].prev = nd[i].prev;
}

/// Links a loop into a ring oriented counter-clockwise (`ccw`) or clockwise,
/// dropping consecutive duplicates. Returns a node of the ring and its size,
/// or kNone when fewer than three distinct vertices remain or it has no area.
std::uint32_t link_loop(std::vector<EarNode>& nd, const std::vector<vec3>& loop, std::uint32_t first_index,
                        const vec3& origin, Projection pr, bool ccw, double dup_tol2, std::size_t& count) {
    count = 0;
    if (loop.size() < 3) return kNone;
    const auto first = static_cast<std::uint32_t>(nd.size());
    std::uint32_t last = kNone;
    double a2 = 0.0;  // twice the signed area, about the first vertex
    for (std::size_t i = 0; i < loop.size(); ++i) {
        const vec2 p = project(loop[i] - origin, pr);
        if (last != kNone && dist2(nd[last].p, p) <= dup_tol2) continue;
        if (count >= 2) a2 += orient(nd[first].p, nd[last].p, p);
        const auto id = static_cast<std::uint32_t>(nd.size());
        nd.push_back({p, first_index + static_cast<std::uint32_t>(i), last, kNone});
        if (last != kNone) nd[last].next = id;
        last = id;
        ++count;
    }
    while (last != first && dist2(nd[last].p, nd[first].p) <= dup_tol2) {
        last = nd[last].prev;  // (its share of a2 is a sliver; keep it)
        --count;
    }
    nd[last].next = first;
    nd[first].prev = last;
    if (count < 3 || !(a2 != 0.0)) return kNone;
    if ((a2 > 0) != ccw) {
        for (std::uint32_t i = first, k = 0; k < count; ++k) {
            const std::uint32_t nx = nd[i].next;
            std::swap(nd[i].prev, nd[i].next);
            i = nx;
        }
    }
    return first;
}

std::uint32_t rightmost(const std::vector<EarNode>& nd, std::uint32_t start) {
    std::uint32_t best = start;
    for (std::uint32_t i = nd[start].next; i != start; i = nd[i].next)
        if (nd[i].p.x > nd[best].p.x || (nd[i].p.x == nd[best].p.x && nd[i].p.y < nd[best].p.y)) best = i;
    return best;
}

bool in_triangle_any_orientation(const vec2& a, const vec2& b, const vec2& c, const vec2& p) {
    const double d1 = orient(a, b, p), d2 = orient(b, c, p), d3 = orient(c, a, p);
    const bool has_neg = d1 < 0 || d2 < 0 || d3 < 0;
    const bool has_pos = d1 > 0 || d2 > 0 || d3 > 0;
    return !(has_neg && has_pos);
}

/// Whether the direction from ring node i towards q starts inside the
/// polygon, i.e. inside the interior wedge at i.
bool locally_inside(const std::vector<EarNode>& nd, std::uint32_t i, const vec2& q) {
    const vec2& a = nd[nd[i].prev].p;
    const vec2& p = nd[i].p;
    const vec2& b = nd[nd[i].next].p;
    if (orient(a, p, b) >= 0) return orient(a, p, q) > 0 && orient(p, b, q) > 0;
    return orient(a, p, q) > 0 || orient(p, b, q) > 0;
}

/// Where the horizontal line at height y meets the segment lo-hi (lo.y <
/// hi.y). Always evaluated from the lower end, so that the two directions
/// of a bridge edge give the same bits.
double ray_hit_x(const vec2& lo, const vec2& hi, double y) {
    if (y == lo.y) return lo.x;  // exact at the ends, where edges meet
    if (y == hi.y) return hi.x;
    return lo.x + (y - lo.y) * (hi.x - lo.x) / (hi.y - lo.y);
}

/// Eberly's visible vertex for hole vertex h: cast a ray towards +x, take the
/// nearest edge hit and its right endpoint; a ring vertex inside the triangle
/// (h, hit, endpoint) may block it, so take the one closest in angle to the ray.
std::uint32_t find_bridge(const std::vector<EarNode>& nd, std::uint32_t hole, std::uint32_t start) {
    const vec2 h = nd[hole].p;
    double qx = kInf, q_down = kInf;
    std::uint32_t m = kNone;
    std::uint32_t i = start;
    do {
        const vec2& a = nd[i].p;
        const vec2& b = nd[nd[i].next].p;
        // Edges going up have the interior on their west side: those are
        // the ones a ray leaving an interior point eastwards can hit first.
        // Hitting a downward edge first means the hole is outside.
        if (a.y >= h.y && b.y <= h.y && b.y != a.y) {
            const double x = ray_hit_x(b, a, h.y);
            if (x >= h.x) q_down = std::min(q_down, x);
        }
        if (a.y <= h.y && b.y >= h.y && b.y != a.y) {
            const double x = ray_hit_x(a, b, h.y);
            if (x >= h.x && x < qx) {
                qx = x;
                if (a.y == h.y) m = i;
                else if (b.y == h.y) m = nd[i].next;
                else m = a.x > b.x ? i : nd[i].next;
            }
        }
        i = nd[i].next;
    } while (i != start);
    if (q_down < qx) return kNone;
    if (m == kNone || qx == h.x) return m;

    const vec2 hit(qx, h.y);
    const vec2 mp = nd[m].p;
    std::uint32_t best = kNone;
    double best_tan = kInf, best_dx = kInf;
    i = start;
    do {
        const vec2& p = nd[i].p;
        if (p.x > h.x && in_triangle_any_orientation(h, hit, mp, p) && locally_inside(nd, i, h)) {
            const double dx = p.x - h.x;
            const double tan = std::abs(p.y - h.y) / dx;
            if (tan < best_tan || (tan == best_tan && dx < best_dx)) {
                best = i;
                best_tan = tan;
                best_dx = dx;
            }
        }
        i = nd[i].next;
    } while (i != start);
    return best != kNone ? best : m;
}

/// Joins the hole ring at b into the outer ring at a with a two-way bridge
/// a -> b ... b' -> a' (a' and b' are copies).
void bridge(std::vector<EarNode>& nd, std::uint32_t a, std::uint32_t b) {
    const auto a2 = static_cast<std::uint32_t>(nd.size());
    const auto b2 = a2 + 1;
    nd.push_back(nd[a]);
    nd.push_back(nd[b]);
    const std::uint32_t an = nd[a].next, bp = nd[b].prev;
    nd[a].next = b;
    nd[b].prev = a;
    nd[a2].next = an;
    nd[an].prev = a2;
    nd[b2].next = a2;
    nd[a2].prev = b2;
    nd[bp].next = b2;
    nd[b2].prev = bp;
}

// Corners turning by less than ~1e-12 rad count as straight: rounding makes
// exactly collinear points turn by a hair either way.
constexpr double kStraightSine = 1e-12;

bool is_degenerate_corner(const vec2& a, const vec2& b, const vec2& c) {
    if (a == b || b == c) return true;
    const double o = orient(a, b, c);
    return o * o <= kStraightSine * kStraightSine * dist2(a, b) * dist2(b, c);
}

bool is_convex_corner(const vec2& a, const vec2& b, const vec2& c) {
    const double o = orient(a, b, c);
    return o > 0 && o * o > kStraightSine * kStraightSine * dist2(a, b) * dist2(b, c);
}

enum class EarTest { kStrict, kWeak, kConvex };

/// Whether an edge from corner x of the counter-clockwise triangle (x, y, z)
/// towards q1 or q2 starts into the triangle.
bool enters_corner(const vec2& x, const vec2& y, const vec2& z, const vec2& q1, const vec2& q2) {
    return (orient(x, y, q1) > 0 && orient(z, x, q1) > 0) || (orient(x, y, q2) > 0 && orient(z, x, q2) > 0);
}

/// A uniform grid over the vertices of a large ring, so that an ear test
/// looks only at the vertices near its triangle instead of the whole ring
/// (which made clipping quadratic in the ring's size). Vertices are never
/// moved, only unlinked; a query skips the unlinked ones and those of other
/// rings (holes left out).
struct EarGrid {
    vec2 lo{0.0};
    double inv_cell = 0.0;
    std::size_t nx = 0, ny = 0;
    std::vector<std::uint32_t> start;  ///< per cell, into ids (CSR)
    std::vector<std::uint32_t> ids;
    std::vector<char> in_ring;         ///< per node: on the ring being clipped

    /// Rings below this size are scanned whole.
    static constexpr std::size_t kMinRing = 64;

    void build(const std::vector<EarNode>& nd, std::uint32_t ring) {
        in_ring.assign(nd.size(), 0);
        vec2 hi(-std::numeric_limits<double>::infinity());
        lo = vec2(std::numeric_limits<double>::infinity());
        std::size_t count = 0;
        std::uint32_t i = ring;
        do {  // (each node at most once: a ring is a cycle)
            in_ring[i] = 1;
            lo = glm::min(lo, nd[i].p);
            hi = glm::max(hi, nd[i].p);
            ++count;
            i = nd[i].next;
        } while (i != ring && count < nd.size());
        const double side = std::max(hi.x - lo.x, hi.y - lo.y);
        const double cells = std::ceil(std::sqrt(double(count)));
        inv_cell = side > 0 ? cells / side : 0.0;
        nx = std::size_t(std::max(1.0, std::ceil((hi.x - lo.x) * inv_cell))) + 1;
        ny = std::size_t(std::max(1.0, std::ceil((hi.y - lo.y) * inv_cell))) + 1;
        start.assign(nx * ny + 1, 0);
        for (std::uint32_t n = 0; n < nd.size(); ++n)
            if (in_ring[n]) ++start[cell_of(nd[n].p) + 1];
        for (std::size_t c = 0; c < nx * ny; ++c) start[c + 1] += start[c];
        ids.assign(count, 0);
        std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
        for (std::uint32_t n = 0; n < nd.size(); ++n)
            if (in_ring[n]) ids[fill[cell_of(nd[n].p)]++] = n;
    }
    std::size_t cx(double x) const { return std::min(nx - 1, std::size_t(std::max(0.0, (x - lo.x) * inv_cell))); }
    std::size_t cy(double y) const { return std::min(ny - 1, std::size_t(std::max(0.0, (y - lo.y) * inv_cell))); }
    std::size_t cell_of(const vec2& p) const { return cy(p.y) * nx + cx(p.x); }

    /// Calls f(i) for each linked ring vertex in the cells the box [a, b] touches
    /// until f returns false; returns false then.
    template <class F>
    bool each_near(const std::vector<EarNode>& nd, const vec2& a, const vec2& b, F&& f) const {
        for (std::size_t y = cy(a.y), y1 = cy(b.y); y <= y1; ++y)
            for (std::size_t x = cx(a.x), x1 = cx(b.x); x <= x1; ++x) {
                const std::size_t c = y * nx + x;
                for (std::uint32_t k = start[c]; k < start[c + 1]; ++k) {
                    const std::uint32_t i = ids[k];
                    if (!in_ring[i] || nd[nd[i].next].prev != i) continue;  // unlinked
                    if (!f(i)) return false;
                }
            }
        return true;
    }
};

/// An ear: a convex vertex whose triangle holds no reflex or straight vertex
/// (strict: not even on its boundary, which keeps vertices lying on the
/// diagonal; weak: only strictly inside). Vertices at the corners'
/// positions (bridge copies, pinch points) do not block. `grid` (for large
/// rings) finds the vertices near the triangle; without it the ring is scanned.
bool is_ear(const std::vector<EarNode>& nd, std::uint32_t ear, EarTest test, const EarGrid* grid = nullptr) {
    const std::uint32_t ia = nd[ear].prev, ic = nd[ear].next;
    const vec2 a = nd[ia].p, b = nd[ear].p, c = nd[ic].p;
    if (!is_convex_corner(a, b, c)) return false;
    if (test == EarTest::kConvex) return true;
    const vec2 lo = glm::min(a, glm::min(b, c)), hi = glm::max(a, glm::max(b, c));
    // Whether vertex i (not a corner of the ear) keeps the triangle from being an ear.
    auto blocks = [&](std::uint32_t i) {
        const vec2 p = nd[i].p;
        if (p.x < lo.x || p.y < lo.y || p.x > hi.x || p.y > hi.y) return false;
        if (p == a || p == b || p == c) {
            // A copy of a corner (bridge end, pinch point) is harmless
            // unless the boundary through it enters the triangle there.
            const vec2& pp = nd[nd[i].prev].p;
            const vec2& pn = nd[nd[i].next].p;
            return p == a ? enters_corner(a, b, c, pp, pn)
                          : (p == b ? enters_corner(b, c, a, pp, pn) : enters_corner(c, a, b, pp, pn));
        }
        const double d1 = orient(a, b, p), d2 = orient(b, c, p), d3 = orient(c, a, p);
        const bool inside = test == EarTest::kStrict ? (d1 >= 0 && d2 >= 0 && d3 >= 0) : (d1 > 0 && d2 > 0 && d3 > 0);
        return inside && !is_convex_corner(nd[nd[i].prev].p, p, nd[nd[i].next].p);
    };
    if (grid)
        return grid->each_near(nd, lo, hi, [&](std::uint32_t i) { return i == ia || i == ear || i == ic || !blocks(i); });
    for (std::uint32_t i = nd[ic].next; i != ia; i = nd[i].next)
        if (blocks(i)) return false;
    return true;
}


/// Removes duplicate and collinear ring vertices; returns a remaining node.
std::uint32_t filter_degenerate(std::vector<EarNode>& nd, std::uint32_t start, std::size_t& count) {
    std::uint32_t p = start, end = start;
    while (count > 2) {
        const std::uint32_t pr = nd[p].prev, nx = nd[p].next;
        if (is_degenerate_corner(nd[pr].p, nd[p].p, nd[nx].p)) {
            unlink(nd, p);
            --count;
            p = end = pr;
            continue;
        }
        p = nx;
        if (p == end) break;
    }
    return p;
}

/// A zero-length edge or a zero-width spike (the boundary doubling back).
/// Unlike a straight vertex it adds nothing to any triangle.
bool is_spike(const vec2& a, const vec2& b, const vec2& c) {
    if (a == b || b == c || a == c) return true;
    return is_degenerate_corner(a, b, c) && glm::dot(b - a, c - b) < 0;
}

/// Removes spikes at i and those its removal exposes; returns a remaining node.
std::uint32_t drop_spikes(std::vector<EarNode>& nd, std::uint32_t i, std::size_t& count) {
    while (count > 2) {
        const std::uint32_t pr = nd[i].prev, nx = nd[i].next;
        if (is_spike(nd[pr].p, nd[i].p, nd[nx].p)) {
            unlink(nd, i);
            --count;
            i = pr;
        } else if (count > 2 && is_spike(nd[i].p, nd[nx].p, nd[nd[nx].next].p)) {
            unlink(nd, nx);
            --count;
        } else {
            break;
        }
    }
    return i;
}

void emit(std::vector<std::uint32_t>& out, std::uint32_t base, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    out.push_back(base + a);
    out.push_back(base + b);
    out.push_back(base + c);
}

/// Clips ears off the ring until a triangle is left. A pass around the ring
/// without an ear escalates: filter degenerate vertices, then weak ears, then
/// any convex vertex, then give up; a clipped ear resets to strict.
void clip_ears(std::vector<EarNode>& nd, std::uint32_t start, std::size_t count, std::uint32_t base,
               std::vector<std::uint32_t>& out) {
    std::uint32_t ear = start, stop = start;
    int stage = 0;
    std::size_t failures = 0;
    const std::size_t max_failures = 4 * count + 8;
    thread_local EarGrid grid_storage;
    const EarGrid* grid = nullptr;
    if (count >= EarGrid::kMinRing) {
        grid_storage.build(nd, start);
        grid = &grid_storage;
    }
    while (count > 2) {
        const std::uint32_t prev = nd[ear].prev, next = nd[ear].next;
        const EarTest test = stage < 2 ? EarTest::kStrict : (stage == 2 ? EarTest::kWeak : EarTest::kConvex);
        if (is_ear(nd, ear, test, grid)) {
            emit(out, base, nd[prev].index, nd[ear].index, nd[next].index);
            unlink(nd, ear);
            --count;
            // Clipping next to a bridge or pinch point can leave a spike;
            // left in, a zero-area rest of the ring could still show an ear.
            std::uint32_t keep = drop_spikes(nd, prev, count);
            keep = drop_spikes(nd, nd[keep].next, count);  // was `next`, unless that went
            ear = stop = nd[keep].next;  // skipping one vertex makes fewer slivers
            stage = 0;
            continue;
        }
        ear = next;
        if (ear != stop) continue;
        if (++failures > max_failures || stage == 3) break;
        if (stage == 0) ear = stop = filter_degenerate(nd, ear, count);
        ++stage;
    }
}

/// A strictly convex ring that turns around once can be fanned directly.
bool is_strictly_convex(const std::vector<EarNode>& nd, std::uint32_t start) {
    int x_flips = 0;
    std::uint32_t i = start;
    do {
        const EarNode& n = nd[i];
        if (!is_convex_corner(nd[n.prev].p, n.p, nd[n.next].p)) return false;
        const double dx0 = n.p.x - nd[n.prev].p.x, dx1 = nd[n.next].p.x - n.p.x;
        if ((dx0 > 0 && dx1 < 0) || (dx0 < 0 && dx1 > 0)) ++x_flips;
        i = n.next;
    } while (i != start);
    return x_flips <= 2;
}

void fan(const std::vector<EarNode>& nd, std::uint32_t start, std::uint32_t base, std::vector<std::uint32_t>& out) {
    for (std::uint32_t i = nd[start].next; nd[i].next != start; i = nd[i].next)
        emit(out, base, nd[start].index, nd[i].index, nd[nd[i].next].index);
}

/// Quads: take the diagonal whose two triangles both have positive area.
bool triangulate_quad(const std::vector<vec3>& q, Projection pr, std::uint32_t base, std::vector<std::uint32_t>& out) {
    std::array<vec2, 4> p;
    for (int i = 0; i < 4; ++i) p[i] = project(q[i] - q[0], pr);
    if (is_convex_corner(p[0], p[1], p[2]) && is_convex_corner(p[2], p[3], p[0])) {
        emit(out, base, 0, 1, 2);
        emit(out, base, 0, 2, 3);
        return true;
    }
    if (is_convex_corner(p[1], p[2], p[3]) && is_convex_corner(p[3], p[0], p[1])) {
        emit(out, base, 1, 2, 3);
        emit(out, base, 1, 3, 0);
        return true;
    }
    return false;  // bow-tie or degenerate: let the general path sort it out
}

void triangulate_general(const Face& face, const vec3& n, std::uint32_t base, std::vector<std::uint32_t>& out) {
    EarScratch& s = ear_scratch();
    s.nodes.clear();
    s.holes.clear();
    const Projection pr = dominant_projection(n);
    const vec3 origin = face.outer[0];
    const double ext = loop_extent(face.outer);
    const double dup_tol2 = (1e-12 * ext) * (1e-12 * ext);

    std::size_t count = 0;
    const std::uint32_t outer = link_loop(s.nodes, face.outer, 0, origin, pr, true, dup_tol2, count);
    if (outer == kNone) return;
    auto offset = static_cast<std::uint32_t>(face.outer.size());
    for (const auto& hole : face.holes) {
        std::size_t hole_count = 0;
        const std::uint32_t h = all_finite(hole) ? link_loop(s.nodes, hole, offset, origin, pr, false, dup_tol2, hole_count)
                                                 : kNone;
        offset += static_cast<std::uint32_t>(hole.size());
        if (h == kNone) continue;
        const std::uint32_t r = rightmost(s.nodes, h);
        s.holes.push_back({r, s.nodes[r].p.x});
        count += hole_count;
    }
    if (s.holes.empty() && is_strictly_convex(s.nodes, outer)) {
        fan(s.nodes, outer, base, out);
        return;
    }
    std::sort(s.holes.begin(), s.holes.end(), [](const HoleRing& a, const HoleRing& b) { return a.x > b.x; });
    for (const HoleRing& hole : s.holes) {
        const std::uint32_t m = find_bridge(s.nodes, hole.node, outer);
        if (m == kNone) {
            // Not inside the outer loop: leave it out.
            std::size_t skipped = 1;
            for (std::uint32_t i = s.nodes[hole.node].next; i != hole.node; i = s.nodes[i].next) ++skipped;
            count -= skipped;
            continue;
        }
        bridge(s.nodes, m, hole.node);
        count += 2;
    }
    clip_ears(s.nodes, outer, count, base, out);
}

// ---------------------------------------------------------------------------
// Slab clipping

/// Keep the side sign * (p[axis] - c) > eps; points within eps are snapped
/// onto the plane and count as outside, so a face touching the plane from
/// the kept side is kept whole and one lying in it is dropped here (the
/// caller decides those by their normal).
struct CutPlane {
    int axis;
    double c;
    double sign;
    double eps;
    double area_eps;
};

double side(const CutPlane& pl, const vec3& p) { return pl.sign * (p[pl.axis] - pl.c); }

bool lex_less(const vec3& a, const vec3& b) {
    if (a.x != b.x) return a.x < b.x;
    if (a.y != b.y) return a.y < b.y;
    return a.z < b.z;
}

/// Where edge a-b (one end inside, one outside) meets the plane. Computed
/// with the endpoints in a canonical order so that the two faces sharing an
/// edge get bit-identical points.
vec3 cut_point(const CutPlane& pl, vec3 a, double sa, vec3 b, double sb) {
    if (sa == 0.0) return a;
    if (sb == 0.0) return b;
    if (lex_less(b, a)) {
        std::swap(a, b);
        std::swap(sa, sb);
    }
    vec3 p = a + (sa / (sa - sb)) * (b - a);
    p[pl.axis] = pl.c;
    return p;
}

/// A run of a loop inside the kept half-space: from the point where the
/// boundary enters to the point where it leaves, with their positions along
/// the cut line.
struct Chain {
    std::vector<vec3> pts;
    double t_entry = 0.0;
    double t_exit = 0.0;
};

/// A loop with its vertices snapped to the plane where within eps, and their
/// sides.
struct SidedLoop {
    std::vector<vec3> pts;
    std::vector<double> s;
    std::size_t inside = 0;
};

void classify(const CutPlane& pl, const std::vector<vec3>& loop, SidedLoop& sl) {
    sl.pts.assign(loop.begin(), loop.end());
    sl.s.resize(loop.size());
    sl.inside = 0;
    for (std::size_t i = 0; i < loop.size(); ++i) {
        double s = side(pl, sl.pts[i]);
        if (std::abs(s) <= pl.eps) {
            sl.pts[i][pl.axis] = pl.c;
            s = 0.0;
        }
        sl.s[i] = s;
        if (s > pl.eps) ++sl.inside;
    }
}

/// Cuts a partly inside loop into its inside chains.
/// `chains` holds `count` chains in use; the storage of the others is reused.
void cut_into_chains(const CutPlane& pl, const SidedLoop& sl, const vec3& line_dir, std::vector<Chain>& chains,
                     std::size_t& count) {
    const std::size_t n = sl.pts.size();
    auto in = [&](std::size_t i) { return sl.s[i % n] > pl.eps; };
    std::size_t i0 = 0;
    while (!(in(i0) && !in(i0 + n - 1))) ++i0;  // an entry: outside -> inside
    std::size_t i = i0;
    do {
        if (count == chains.size()) chains.emplace_back();
        Chain& ch = chains[count++];
        ch.pts.clear();
        const std::size_t p = (i + n - 1) % n;
        ch.pts.push_back(cut_point(pl, sl.pts[p], sl.s[p], sl.pts[i % n], sl.s[i % n]));
        while (in(i)) ch.pts.push_back(sl.pts[i++ % n]);
        const std::size_t l = (i + n - 1) % n;
        ch.pts.push_back(cut_point(pl, sl.pts[l], sl.s[l], sl.pts[i % n], sl.s[i % n]));
        ch.t_entry = glm::dot(ch.pts.front(), line_dir);
        ch.t_exit = glm::dot(ch.pts.back(), line_dir);
        while (!in(i)) ++i;
        i %= n;
    } while (i != i0);
}

void append_deduped(std::vector<vec3>& loop, const vec3& p, double eps) {
    if (loop.empty() || !near(loop.back(), p, eps)) loop.push_back(p);
}

void close_deduped(std::vector<vec3>& loop, double eps) {
    while (loop.size() > 1 && near(loop.back(), loop.front(), eps)) loop.pop_back();
}

/// Joins chains into loops: the cut line is walked in direction line_dir, so
/// inside the face each interval of it runs from an exit to the next entry;
/// pairing sorted exits with sorted entries rebuilds the boundary.
void join_chains(const std::vector<Chain>& chains, std::size_t n, double eps, std::vector<std::vector<vec3>>& loops) {
    if (n == 1) {  // the usual cut of a convex face: the chain closes on itself
        std::vector<vec3> loop;
        loop.reserve(chains[0].pts.size());
        for (const vec3& p : chains[0].pts) append_deduped(loop, p, eps);
        close_deduped(loop, eps);
        loops.push_back(std::move(loop));
        return;
    }
    std::vector<std::size_t> by_exit(n), by_entry(n), next(n);
    std::iota(by_exit.begin(), by_exit.end(), 0);
    std::iota(by_entry.begin(), by_entry.end(), 0);
    std::stable_sort(by_exit.begin(), by_exit.end(), [&](std::size_t a, std::size_t b) { return chains[a].t_exit < chains[b].t_exit; });
    std::stable_sort(by_entry.begin(), by_entry.end(),
                     [&](std::size_t a, std::size_t b) { return chains[a].t_entry < chains[b].t_entry; });
    for (std::size_t k = 0; k < n; ++k) next[by_exit[k]] = by_entry[k];

    std::vector<char> used(n, 0);
    for (std::size_t start = 0; start < n; ++start) {
        if (used[start]) continue;
        std::vector<vec3> loop;
        std::size_t j = start;
        do {
            used[j] = 1;
            for (const vec3& p : chains[j].pts) append_deduped(loop, p, eps);
            j = next[j];
        } while (!used[j]);
        close_deduped(loop, eps);
        loops.push_back(std::move(loop));
    }
}

double loop_area_along(const std::vector<vec3>& loop, const vec3& n) { return 0.5 * glm::dot(twice_area_vector(loop), n); }

/// Puts each hole into the first outer loop that contains it.
void assign_holes(std::vector<Face>& faces, std::vector<std::vector<vec3>>& holes, const vec3& n) {
    const Projection pr = dominant_projection(n);
    for (auto& hole : holes) {
        const vec2 q = project(hole[0], pr);
        for (Face& f : faces) {
            if (point_in_loop(q, f.outer, pr)) {
                f.holes.push_back(std::move(hole));
                break;
            }
        }
    }
}

/// Turns a piece's outer loop so that it starts like its source face: at the
/// edge that runs most nearly along the source's first edge (`along`), the
/// lowest such edge in the face's up direction (n x along), and failing a
/// parallel one at its lowest vertex. comp(f) takes a face's scope x from its
/// first edge, so the pieces of a wall keep x along the wall and y up (the
/// joined chains would otherwise start wherever the cut met the boundary).
void start_like_source(std::vector<vec3>& loop, const vec3& along, const vec3& up) {
    const std::size_t n = loop.size();
    if (n < 3) return;
    std::size_t best = 0;
    double best_align = -2.0, best_low = 0.0, best_left = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const vec3 e = loop[(i + 1) % n] - loop[i];
        const double len = glm::length(e);
        if (!(len > 0.0)) continue;
        const double align = glm::dot(e, along) / len;
        const double low = glm::dot(loop[i], up), left = glm::dot(loop[i], along);
        const bool better = align > best_align + 1e-9 ||
                            (align > best_align - 1e-9 &&
                             (low < best_low - 1e-12 || (low <= best_low + 1e-12 && left < best_left)));
        if (better) {
            best = i;
            best_align = std::max(best_align, align);
            best_low = low;
            best_left = left;
        }
    }
    std::rotate(loop.begin(), loop.begin() + static_cast<std::ptrdiff_t>(best), loop.end());
}

/// How many of `loop`'s vertices are on the kept side, farther than eps.
std::size_t count_inside(const CutPlane& pl, const std::vector<vec3>& loop) {
    std::size_t k = 0;
    for (const vec3& p : loop) k += side(pl, p) > pl.eps ? 1 : 0;
    return k;
}

/// Clips one face (normal n, not lying in the plane) to the kept side.
void clip_face(const Face& face, const vec3& n, const CutPlane& pl, std::vector<Face>& out) {
    // Wholly cut away, or wholly kept (no vertex to snap): no loop is copied.
    const std::size_t outer_inside = count_inside(pl, face.outer);
    if (outer_inside == 0) return;
    if (outer_inside == face.outer.size() &&
        std::all_of(face.holes.begin(), face.holes.end(),
                    [&](const auto& h) { return h.size() < 3 || count_inside(pl, h) == h.size(); })) {
        out.push_back(face);
        return;
    }
    // Scratch storage kept between calls (clip_face does not recurse; a lot
    // is derived on one thread, and each thread has its own).
    struct Scratch {
        std::vector<SidedLoop> loops;
        std::vector<Chain> chains;
        std::vector<std::vector<vec3>> outers, holes;
        std::vector<Face> pieces;
    };
    static thread_local Scratch scratch;
    std::vector<SidedLoop>& loops = scratch.loops;
    std::size_t nloops = 0;
    auto next_loop = [&]() -> SidedLoop& {
        if (nloops == loops.size()) loops.emplace_back();
        return loops[nloops++];
    };
    classify(pl, face.outer, next_loop());
    for (const auto& hole : face.holes) {
        if (hole.size() < 3) continue;
        SidedLoop& h = next_loop();
        classify(pl, hole, h);
        if (glm::dot(twice_area_vector(h.pts), n) > 0) {  // holes must run clockwise
            std::reverse(h.pts.begin(), h.pts.end());
            std::reverse(h.s.begin(), h.s.end());
        }
    }

    vec3 grad(0.0);
    grad[pl.axis] = pl.sign;
    const vec3 line_dir = glm::cross(grad, n);  // kept side on its left within the face
    std::size_t nchains = 0;
    std::vector<std::vector<vec3>>& outers = scratch.outers;
    std::vector<std::vector<vec3>>& holes = scratch.holes;
    outers.clear();
    holes.clear();
    for (std::size_t li = 0; li < nloops; ++li) {
        const SidedLoop& sl = loops[li];
        if (sl.inside == 0) continue;
        if (sl.inside == sl.pts.size()) (li == 0 ? outers : holes).push_back(sl.pts);
        else cut_into_chains(pl, sl, line_dir, scratch.chains, nchains);
    }
    if (nchains > 0) join_chains(scratch.chains, nchains, pl.eps, outers);

    std::vector<Face>& pieces = scratch.pieces;
    pieces.clear();
    vec3 along = face.outer[1] - face.outer[0];
    along -= n * glm::dot(along, n);
    const double along_len = glm::length(along);
    for (auto& loop : outers) {
        if (loop.size() < 3 || loop_area_along(loop, n) <= pl.area_eps) continue;
        if (along_len > 0.0) start_like_source(loop, along / along_len, glm::cross(n, along / along_len));
        pieces.push_back({std::move(loop), {}});
    }
    std::erase_if(holes, [&](const auto& h) { return -loop_area_along(h, n) <= pl.area_eps; });
    assign_holes(pieces, holes, n);
    carry_uvs(face, pieces);
    for (Face& f : pieces) out.push_back(std::move(f));
    pieces.clear();
}

// ---------------------------------------------------------------------------
// Caps

/// 2D coordinates on an axis plane, counter-clockwise seen from +axis.
vec2 plane_uv(const vec3& p, int axis) { return {p[(axis + 1) % 3], p[(axis + 2) % 3]}; }

struct Segment {
    std::uint32_t a;
    std::uint32_t b;
};

/// Merges segment endpoints closer than tol; returns a cluster id per point.
std::vector<std::uint32_t> cluster_points(const std::vector<vec2>& pts, double tol) {
    std::vector<std::uint32_t> order(pts.size()), id(pts.size(), kNone);
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        return pts[a].x != pts[b].x ? pts[a].x < pts[b].x : pts[a].y < pts[b].y;
    });
    for (std::size_t k = 0; k < order.size(); ++k) {
        const std::uint32_t i = order[k];
        if (id[i] != kNone) continue;
        id[i] = i;
        for (std::size_t m = k + 1; m < order.size() && pts[order[m]].x - pts[i].x <= tol; ++m) {
            const std::uint32_t j = order[m];
            if (id[j] == kNone && std::abs(pts[j].y - pts[i].y) <= tol) id[j] = i;
        }
    }
    return id;
}

/// A closed loop found on a cap plane, in +axis plane coordinates.
struct CapLoop {
    std::vector<vec3> pts;
    std::vector<vec2> uv;
    double area = 0.0;  ///< signed, > 0 counter-clockwise seen from +axis
    int depth = 0;
    int parent = -1;
};

/// Drops segments that cancel against a reverse twin (two kept faces meeting
/// on the plane need no cap between them).
std::vector<Segment> cancel_twins(const std::vector<Segment>& segs) {
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> open;
    std::vector<char> alive(segs.size(), 1);
    auto key = [](std::uint32_t a, std::uint32_t b) { return (std::uint64_t(a) << 32) | b; };
    for (std::size_t i = 0; i < segs.size(); ++i) {
        auto twin = open.find(key(segs[i].b, segs[i].a));
        if (twin != open.end() && !twin->second.empty()) {
            alive[twin->second.back()] = 0;
            twin->second.pop_back();
            alive[i] = 0;
        } else {
            open[key(segs[i].a, segs[i].b)].push_back(i);
        }
    }
    std::vector<Segment> kept;
    for (std::size_t i = 0; i < segs.size(); ++i)
        if (alive[i]) kept.push_back(segs[i]);
    return kept;
}

/// Traces closed loops through directed segments whose region lies on their
/// left; at a vertex with several ways out it turns as far left as possible,
/// which keeps loops that touch at a vertex apart. Open chains are dropped.
std::vector<std::vector<std::uint32_t>> trace_loops(const std::vector<Segment>& segs, const std::vector<vec2>& uv,
                                                    std::size_t point_count) {
    std::vector<std::uint32_t> first(point_count + 1, 0), outgoing(segs.size());
    for (const Segment& s : segs) ++first[s.a + 1];
    for (std::size_t i = 1; i <= point_count; ++i) first[i] += first[i - 1];
    std::vector<std::uint32_t> fill(first.begin(), first.end() - 1);
    for (std::uint32_t i = 0; i < segs.size(); ++i) outgoing[fill[segs[i].a]++] = i;

    std::vector<char> used(segs.size(), 0);
    std::vector<std::vector<std::uint32_t>> loops;
    for (std::uint32_t e0 = 0; e0 < segs.size(); ++e0) {
        if (used[e0]) continue;
        std::vector<std::uint32_t> loop;
        std::uint32_t e = e0;
        bool closed = false;
        for (std::size_t steps = 0; steps <= segs.size(); ++steps) {
            used[e] = 1;
            loop.push_back(segs[e].a);
            const std::uint32_t v = segs[e].b;
            if (v == segs[e0].a) {
                closed = true;
                break;
            }
            const vec2 din = uv[v] - uv[segs[e].a];
            std::uint32_t best = kNone;
            double best_turn = -kInf;
            for (std::uint32_t k = first[v]; k < first[v + 1]; ++k) {
                const std::uint32_t cand = outgoing[k];
                if (used[cand]) continue;
                const vec2 dout = uv[segs[cand].b] - uv[v];
                const double turn = std::atan2(cross2(din, dout), glm::dot(din, dout));
                if (turn > best_turn) {
                    best_turn = turn;
                    best = cand;
                }
            }
            if (best == kNone) break;
            e = best;
        }
        if (closed && loop.size() >= 3) loops.push_back(std::move(loop));
    }
    return loops;
}

/// Whether `inner` lies inside `outer` (a smaller loop in a larger one).
bool contains(const CapLoop& outer, const CapLoop& inner) {
    if (std::abs(outer.area) <= std::abs(inner.area)) return false;
    // Vertices may be shared where loops touch; edge midpoints rarely are.
    int votes = 0, total = 0;
    for (std::size_t i = 0; i < inner.uv.size() && total < 3; ++i) {
        const vec2 m = 0.5 * (inner.uv[i] + inner.uv[(i + 1) % inner.uv.size()]);
        votes += point_in_loop(m, outer.uv) ? 1 : 0;
        ++total;
    }
    return 2 * votes > total;
}

/// Nests loops by containment and orients them: even depth outer loops
/// counter-clockwise (seen from +axis), odd depth holes clockwise.
std::vector<Face> nest_loops(std::vector<CapLoop>& loops) {
    for (std::size_t i = 0; i < loops.size(); ++i) {
        double parent_area = kInf;
        for (std::size_t j = 0; j < loops.size(); ++j) {
            if (i == j || !contains(loops[j], loops[i])) continue;
            ++loops[i].depth;
            if (std::abs(loops[j].area) < parent_area) {
                parent_area = std::abs(loops[j].area);
                loops[i].parent = static_cast<int>(j);
            }
        }
    }
    std::vector<Face> faces;
    std::vector<int> face_of(loops.size(), -1);
    for (std::size_t i = 0; i < loops.size(); ++i) {
        CapLoop& l = loops[i];
        const bool hole = l.depth % 2 == 1;
        if ((l.area > 0) == hole) std::reverse(l.pts.begin(), l.pts.end());
        if (!hole) {
            face_of[i] = static_cast<int>(faces.size());
            faces.push_back({l.pts, {}});
        }
    }
    for (std::size_t i = 0; i < loops.size(); ++i)
        if (loops[i].depth % 2 == 1 && loops[i].parent >= 0 && face_of[loops[i].parent] >= 0)
            faces[face_of[loops[i].parent]].holes.push_back(loops[i].pts);
    return faces;
}

double face_area_sum(const std::vector<Face>& faces) {
    double a = 0.0;
    for (const Face& f : faces) a += area(f);
    return a;
}

// Clipper works on integers: scaled coordinates, with a map back to the exact
// input points so that caps keep sharing vertices with the walls.
struct IntKey {
    std::size_t operator()(const ClipperLib::IntPoint& p) const {
        return std::hash<long long>()(p.X) ^ (std::hash<long long>()(p.Y) * 0x9e3779b97f4a7c15ull);
    }
};
struct IntEq {
    bool operator()(const ClipperLib::IntPoint& a, const ClipperLib::IntPoint& b) const { return a.X == b.X && a.Y == b.Y; }
};
using PointMap = std::unordered_map<ClipperLib::IntPoint, vec3, IntKey, IntEq>;

ClipperLib::IntPoint to_int(const vec2& p, double scale) {
    return {static_cast<ClipperLib::cInt>(std::llround(p.x * scale)), static_cast<ClipperLib::cInt>(std::llround(p.y * scale))};
}

ClipperLib::Path to_path(const std::vector<vec3>& loop, int axis, double scale, PointMap& back) {
    ClipperLib::Path path;
    path.reserve(loop.size());
    for (const vec3& p : loop) {
        path.push_back(to_int(plane_uv(p, axis), scale));
        back.emplace(path.back(), p);
    }
    return path;
}

std::vector<vec3> from_path(const ClipperLib::Path& path, int axis, double c, double scale, const PointMap& back) {
    std::vector<vec3> loop;
    loop.reserve(path.size());
    for (const auto& ip : path) {
        auto it = back.find(ip);
        if (it != back.end()) {
            loop.push_back(it->second);
            continue;
        }
        vec3 p(0.0);
        p[axis] = c;
        p[(axis + 1) % 3] = double(ip.X) / scale;
        p[(axis + 2) % 3] = double(ip.Y) / scale;
        loop.push_back(p);
    }
    return loop;
}

/// Caps minus the kept faces lying in the same plane (which already close
/// part of the opening).
std::vector<Face> subtract_faces(const std::vector<Face>& caps, const std::vector<Face>& in_plane, int axis, double c,
                                 double area_eps) {
    double max_abs = 1.0;
    for (const auto* faces : {&caps, &in_plane})
        for (const Face& f : *faces)
            for (const vec3& p : f.outer) max_abs = std::max({max_abs, std::abs(p[(axis + 1) % 3]), std::abs(p[(axis + 2) % 3])});
    const double scale = std::min(1e9, 1e15 / max_abs);
    PointMap back;
    ClipperLib::Paths subject, clip;
    for (const Face& f : caps) {
        subject.push_back(to_path(f.outer, axis, scale, back));
        for (const auto& h : f.holes) subject.push_back(to_path(h, axis, scale, back));
    }
    for (const Face& f : in_plane) {
        clip.push_back(to_path(f.outer, axis, scale, back));
        for (const auto& h : f.holes) clip.push_back(to_path(h, axis, scale, back));
    }
    ClipperLib::PolyTree tree;
    try {
        ClipperLib::Clipper clipper;
        clipper.AddPaths(subject, ClipperLib::ptSubject, true);
        clipper.AddPaths(clip, ClipperLib::ptClip, true);
        clipper.Execute(ClipperLib::ctDifference, tree, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    } catch (const ClipperLib::clipperException&) {
        return caps;  // out of range coordinates: keep the unsubtracted caps
    }
    std::vector<Face> result;
    for (ClipperLib::PolyNode* node = tree.GetFirst(); node; node = node->GetNext()) {
        if (node->IsHole() || node->IsOpen()) continue;
        Face f{from_path(node->Contour, axis, c, scale, back), {}};
        for (ClipperLib::PolyNode* h : node->Childs) f.holes.push_back(from_path(h->Contour, axis, c, scale, back));
        if (area(f) > area_eps) result.push_back(std::move(f));
    }
    return result;
}

/// Closes the opening the kept faces leave on plane p[axis] = c. `top` is
/// true for the slab's hi plane (cap normal +axis), false for lo (-axis).
void build_caps(const std::vector<Face>& kept, const std::vector<char>& in_plane, int axis, double c, bool top, double eps,
                double area_eps, std::vector<Face>& out) {
    std::vector<vec3> pts;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> raw;
    std::vector<Face> plane_faces;
    for (std::size_t fi = 0; fi < kept.size(); ++fi) {
        const Face& f = kept[fi];
        if (in_plane[fi]) {
            if (f.outer[0][axis] == c) plane_faces.push_back(f);
            continue;
        }
        auto scan = [&](const std::vector<vec3>& loop) {
            for (std::size_t i = 0; i < loop.size(); ++i) {
                const vec3& a = loop[i];
                const vec3& b = loop[(i + 1) % loop.size()];
                if (a[axis] != c || b[axis] != c || a == b) continue;
                // The cap runs each cut edge against its face. Seen from
                // +axis that leaves the cap region on the left of b->a at
                // the top plane and of a->b at the bottom one.
                const auto ia = static_cast<std::uint32_t>(pts.size());
                pts.push_back(top ? b : a);
                pts.push_back(top ? a : b);
                raw.emplace_back(ia, ia + 1);
            }
        };
        scan(f.outer);
        for (const auto& h : f.holes) scan(h);
    }
    if (raw.empty()) return;

    std::vector<vec2> uv(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) uv[i] = plane_uv(pts[i], axis);
    const std::vector<std::uint32_t> id = cluster_points(uv, eps);
    std::vector<Segment> segs;
    for (const auto& [a, b] : raw)
        if (id[a] != id[b]) segs.push_back({id[a], id[b]});
    segs = cancel_twins(segs);

    std::vector<CapLoop> loops;
    for (const auto& ring : trace_loops(segs, uv, pts.size())) {
        CapLoop l;
        for (std::uint32_t i : ring) {
            l.pts.push_back(pts[i]);
            l.uv.push_back(uv[i]);
        }
        l.area = signed_area(l.uv);
        if (std::abs(l.area) > area_eps) loops.push_back(std::move(l));
    }
    std::vector<Face> caps = nest_loops(loops);
    if (!plane_faces.empty()) {
        // The common case is a plane through the mass's own top or bottom:
        // the faces there close the whole opening.
        const double covered = face_area_sum(plane_faces), opening = face_area_sum(caps);
        if (std::abs(opening - covered) <= area_eps * double(1 + caps.size() + plane_faces.size())) return;
        caps = subtract_faces(caps, plane_faces, axis, c, area_eps);
    }
    // Where a cap starts (comp(f) takes its scope x from the first edge): on
    // a vertical plane at the edge along which the cap's y points up (+y),
    // on a horizontal one at the edge along +x; the lowest such edge first.
    vec3 nrm(0.0), along(0.0);
    nrm[axis] = top ? 1.0 : -1.0;
    if (axis == 1) along.x = 1.0;
    else if (axis == 0) along.z = top ? -1.0 : 1.0;
    else along.x = top ? 1.0 : -1.0;
    const vec3 up = glm::cross(nrm, along);
    for (Face& f : caps) {
        if (!top) flip(f);  // stored counter-clockwise seen from +axis; the bottom faces -axis
        start_like_source(f.outer, along, up);
        out.push_back(std::move(f));
    }
}

bool face_finite(const Face& f) {
    if (!all_finite(f.outer)) return false;
    return std::all_of(f.holes.begin(), f.holes.end(), [](const auto& h) { return all_finite(h); });
}

/// Coordinate scale of a mesh, for tolerances: the largest of its extent and
/// its distance from the origin (float error grows with both).
double mesh_scale(const PolyMesh& mesh) {
    Box3 box;
    for (const Face& f : mesh.faces)
        if (face_finite(f))
            for (const vec3& p : f.outer) box.extend(p);
    if (box.empty()) return 0.0;
    const vec3 size = box.size();
    const vec3 far = glm::max(glm::abs(box.min), glm::abs(box.max));
    return std::max({size.x, size.y, size.z, far.x, far.y, far.z});
}

bool lies_in_plane(const std::vector<vec3>& loop, int axis, double c, double eps) {
    return std::all_of(loop.begin(), loop.end(), [&](const vec3& p) { return std::abs(p[axis] - c) <= eps; });
}

Face snapped_to_plane(Face f, int axis, double c) {
    for (vec3& p : f.outer) p[axis] = c;
    for (auto& h : f.holes)
        for (vec3& p : h) p[axis] = c;
    return f;
}

// ---------------------------------------------------------------------------
// Extrusion

std::vector<vec3> reversed_keep_first(const std::vector<vec3>& loop) {
    std::vector<vec3> r;
    r.reserve(loop.size());
    if (loop.empty()) return r;
    r.push_back(loop[0]);
    for (std::size_t i = loop.size() - 1; i > 0; --i) r.push_back(loop[i]);
    return r;
}

std::vector<vec3> moved(const std::vector<vec3>& loop, const vec3& d) {
    std::vector<vec3> r(loop);
    for (vec3& p : r) p += d;
    return r;
}

void add_side_quads(const std::vector<vec3>& loop, const vec3& d, bool flip, PolyMesh& out) {
    for (std::size_t i = 0; i < loop.size(); ++i) {
        const vec3& a = loop[i];
        const vec3& b = loop[(i + 1) % loop.size()];
        if (flip) out.faces.push_back({{b, a, a + d, b + d}, {}});
        else out.faces.push_back({{a, b, b + d, a + d}, {}});
    }
}

// ---------------------------------------------------------------------------
// Offsetting

double offset_scale(const std::vector<std::vector<vec2>>& loops, double d) {
    double max_abs = std::abs(d);
    for (const auto& l : loops)
        for (const vec2& p : l) max_abs = std::max({max_abs, std::abs(p.x), std::abs(p.y)});
    // 1e6 (micrometres for metre input), less if that would overflow Clipper's range.
    return std::min(1e6, 1e15 / std::max(max_abs, 1.0));
}

std::vector<vec2> from_int_path(const ClipperLib::Path& path, double scale, bool ccw) {
    std::vector<vec2> loop;
    loop.reserve(path.size());
    for (const auto& ip : path) loop.emplace_back(double(ip.X) / scale, double(ip.Y) / scale);
    if ((signed_area(loop) > 0) != ccw) std::reverse(loop.begin(), loop.end());
    return loop;
}

/// Walks a PolyTree: each outer contour with its holes is one polygon; the
/// islands inside those holes are polygons of their own.
void collect_polygons(const ClipperLib::PolyNode& node, double scale, std::vector<std::vector<std::vector<vec2>>>& out) {
    for (const ClipperLib::PolyNode* outer : node.Childs) {
        std::vector<std::vector<vec2>> poly;
        poly.push_back(from_int_path(outer->Contour, scale, true));
        for (const ClipperLib::PolyNode* hole : outer->Childs) poly.push_back(from_int_path(hole->Contour, scale, false));
        if (poly[0].size() >= 3) out.push_back(std::move(poly));
        for (const ClipperLib::PolyNode* hole : outer->Childs) collect_polygons(*hole, scale, out);
    }
}

}  // namespace

// ---------------------------------------------------------------------------
// Public API

vec3 twice_area_vector(const std::vector<vec3>& loop) {
    vec3 s(0.0);
    if (loop.size() < 3) return s;
    const vec3 o = loop[0];
    for (std::size_t i = 1; i + 1 < loop.size(); ++i) s += glm::cross(loop[i] - o, loop[i + 1] - o);
    return s;
}

vec3 normal(const std::vector<vec3>& loop) {
    const vec3 s = twice_area_vector(loop);
    const double len = glm::length(s);
    const double ext = loop_extent(loop);
    if (!(len > 1e-14 * ext * ext)) return vec3(0.0);  // also rejects NaN
    return s / len;
}

double area(const Face& face) {
    const vec3 n = normal(face.outer);
    if (n == vec3(0.0)) return 0.0;
    double a = 0.5 * glm::dot(twice_area_vector(face.outer), n);
    for (const auto& h : face.holes) a -= 0.5 * std::abs(glm::dot(twice_area_vector(h), n));
    return std::isfinite(a) ? std::max(a, 0.0) : 0.0;
}

double signed_area(const std::vector<vec2>& loop) {
    if (loop.size() < 3) return 0.0;
    double s = 0.0;
    const vec2 o = loop[0];
    for (std::size_t i = 1; i + 1 < loop.size(); ++i) s += cross2(loop[i] - o, loop[i + 1] - o);
    return 0.5 * s;
}

bool clean_loop(std::vector<vec3>& loop, double eps) {
    if (!all_finite(loop)) {
        loop.clear();
        return false;
    }
    // eps is relative to the loop's size (absolute below 1 unit).
    const double tol = eps * std::max(1.0, loop_extent(loop));
    // One pass with the kept vertices as a stack, then settle the seam
    // between the end and the start; [b, w) is the kept range.
    std::size_t w = 0;
    for (std::size_t i = 0; i < loop.size(); ++i) {
        const vec3 p = loop[i];
        if (w > 0 && near(loop[w - 1], p, tol)) continue;
        while (w >= 2 && is_redundant(loop[w - 2], loop[w - 1], p, tol)) --w;
        if (w > 0 && near(loop[w - 1], p, tol)) continue;
        loop[w++] = p;
    }
    std::size_t b = 0;
    while (w - b >= 3) {
        if (near(loop[w - 1], loop[b], tol)) --w;
        else if (is_redundant(loop[w - 2], loop[w - 1], loop[b], tol)) --w;
        else if (is_redundant(loop[w - 1], loop[b], loop[b + 1], tol)) ++b;
        else break;
    }
    loop.erase(loop.begin() + static_cast<std::ptrdiff_t>(w), loop.end());
    loop.erase(loop.begin(), loop.begin() + static_cast<std::ptrdiff_t>(b));
    if (loop.size() < 3) {
        loop.clear();
        return false;
    }
    return true;
}

void triangulate(const Face& face, std::vector<vec3>& verts_out, std::vector<std::uint32_t>& out) {
    if (face.outer.size() < 3 || !all_finite(face.outer)) return;
    const vec3 n = normal(face.outer);
    if (n == vec3(0.0)) return;
    const auto base = static_cast<std::uint32_t>(verts_out.size());
    const std::size_t first_index = out.size();
    verts_out.insert(verts_out.end(), face.outer.begin(), face.outer.end());
    for (const auto& h : face.holes) verts_out.insert(verts_out.end(), h.begin(), h.end());

    bool done = false;
    if (face.holes.empty() && face.outer.size() == 3) {
        emit(out, base, 0, 1, 2);
        done = true;
    } else if (face.holes.empty() && face.outer.size() == 4) {
        done = triangulate_quad(face.outer, dominant_projection(n), base, out);
    }
    if (!done) triangulate_general(face, n, base, out);
    if (out.size() == first_index) verts_out.resize(base);  // nothing emitted: leave no unused vertices
}

PolyMesh clip_slab(const PolyMesh& mesh, int axis, double lo, double hi, bool cap) {
    PolyMesh result;
    if (axis < 0 || axis > 2 || !(hi > lo) || std::isnan(lo) || std::isnan(hi)) return result;
    const double scale = mesh_scale(mesh);
    const double eps = 1e-9 * std::max(scale, 1e-300);
    if (hi - lo <= 2 * eps) return result;
    const double area_eps = eps * std::max(scale, 1e-300);
    const CutPlane lower{axis, lo, 1.0, eps, area_eps};
    const CutPlane upper{axis, hi, -1.0, eps, area_eps};

    std::vector<char> in_plane;  // per output face: lies in a cutting plane
    std::vector<Face> pieces;
    for (const Face& f : mesh.faces) {
        if (f.outer.size() < 3 || !face_finite(f)) continue;
        const vec3 n = normal(f.outer);
        if (n == vec3(0.0)) continue;
        // A face in a cutting plane goes with the side it faces away from,
        // so pieces of a split mass stay closed and share no faces.
        if (lies_in_plane(f.outer, axis, lo, eps) || lies_in_plane(f.outer, axis, hi, eps)) {
            const bool at_lo = lies_in_plane(f.outer, axis, lo, eps);
            if (at_lo ? n[axis] < 0 : n[axis] > 0) {
                result.faces.push_back(snapped_to_plane(f, axis, at_lo ? lo : hi));
                in_plane.push_back(1);
            }
            continue;
        }
        // Wholly between the planes (no vertex within eps of either): kept
        // as it is, which is what the two cuts below would give.
        double fmin = kInf, fmax = -kInf;
        for (const vec3& p : f.outer) {
            fmin = std::min(fmin, p[axis]);
            fmax = std::max(fmax, p[axis]);
        }
        if (fmax - lo <= eps || hi - fmin <= eps) continue;  // no vertex inside: nothing kept
        if (fmin - lo > eps && hi - fmax > eps && f.holes.empty()) {
            result.faces.push_back(f);
            in_plane.push_back(0);
            continue;
        }
        pieces.clear();
        // clip_face gives each cut piece the coordinates of its place.
        clip_face(f, n, lower, pieces);
        for (const Face& piece : pieces) clip_face(piece, n, upper, result.faces);
        in_plane.resize(result.faces.size(), 0);
    }
    if (cap) {
        std::vector<Face> caps;
        build_caps(result.faces, in_plane, axis, lo, false, eps, area_eps, caps);
        build_caps(result.faces, in_plane, axis, hi, true, eps, area_eps, caps);
        for (Face& f : caps) result.faces.push_back(std::move(f));
    }
    return result;
}

std::uint64_t vertex_count(const PolyMesh& mesh) {
    std::uint64_t n = 0;
    for (const Face& f : mesh.faces) {
        n += f.outer.size();
        for (const auto& h : f.holes) n += h.size();
    }
    return n;
}

std::vector<vec3> reversed(const std::vector<vec3>& loop) { return {loop.rbegin(), loop.rend()}; }

void flip(Face& face) {
    std::reverse(face.outer.begin(), face.outer.end());
    for (auto& h : face.holes) std::reverse(h.begin(), h.end());
}

void flip(PolyMesh& mesh) {
    for (Face& f : mesh.faces) flip(f);
}

PolyMesh extrude(const PolyMesh& mesh, const vec3& dir, double distance) {
    PolyMesh out;
    const double len = glm::length(dir);
    if (!std::isfinite(distance) || !(len > 0) || !std::isfinite(len)) return out;
    if (distance == 0.0) return mesh;
    const vec3 d = dir / len * distance;
    // Extruding backwards turns the prism inside out; flipping every face
    // keeps normals pointing out of the solid.
    const bool flip = distance < 0;
    for (const Face& f : mesh.faces) {
        if (f.outer.size() < 3 || !face_finite(f) || normal(f.outer) == vec3(0.0)) continue;
        Face bottom{reversed_keep_first(f.outer), {}};
        for (const auto& h : f.holes) bottom.holes.push_back(reversed_keep_first(h));
        Face top{moved(f.outer, d), {}};
        for (const auto& h : f.holes) top.holes.push_back(moved(h, d));
        if (flip) {
            bottom = f;
            top.outer = reversed_keep_first(top.outer);
            for (auto& h : top.holes) h = reversed_keep_first(h);
        }
        out.faces.push_back(std::move(bottom));
        add_side_quads(f.outer, d, flip, out);
        for (const auto& h : f.holes) add_side_quads(h, d, flip, out);
        out.faces.push_back(std::move(top));
    }
    return out;
}

std::vector<std::vector<std::vector<vec2>>> offset(const std::vector<std::vector<vec2>>& loops, double d) {
    std::vector<std::vector<std::vector<vec2>>> result;
    if (!std::isfinite(d)) return result;
    const double scale = offset_scale(loops, d);
    ClipperLib::Paths input;
    for (const auto& l : loops) {
        if (l.size() < 3 || !all_finite(l)) continue;
        ClipperLib::Path path;
        for (const vec2& p : l) path.push_back(to_int(p, scale));
        input.push_back(std::move(path));
    }
    if (input.empty()) return result;
    try {
        // Normalise first: loops of either orientation, outer and holes by
        // even-odd, so that Clipper's offset sees outers positive and holes negative.
        ClipperLib::Paths normalised;
        ClipperLib::Clipper unite;
        unite.AddPaths(input, ClipperLib::ptSubject, true);
        unite.Execute(ClipperLib::ctUnion, normalised, ClipperLib::pftEvenOdd, ClipperLib::pftEvenOdd);
        ClipperLib::ClipperOffset off(/*miterLimit=*/2.0);
        off.AddPaths(normalised, ClipperLib::jtMiter, ClipperLib::etClosedPolygon);
        ClipperLib::PolyTree tree;
        off.Execute(tree, -d * scale);
        collect_polygons(tree, scale, result);
    } catch (const ClipperLib::clipperException&) {
        result.clear();
    }
    return result;
}

}  // namespace proclod::geometry
