// Roof construction on simple polygons: CGA roofHip, roofGable, roofShed and
// roofPyramid.
//
// Hip and gable roofs rest on the straight skeleton of the footprint
// (Aichholzer, Aurenhammer, Alberts, Gaertner, "A novel type of skeleton for
// polygons", J. UCS 1(12), 1995): every footprint edge moves inwards at unit
// speed, and the region it sweeps, lifted to height = time x tan(angle), is
// that edge's roof face, a plane rising at the roof angle.
//
// The skeleton is computed by simulating the shrinking wavefront with edge and
// split events, after Felkel & Obdrzalek, "Straight skeleton implementation"
// (SCCG 1998). Two departures make it robust for building footprints, whose
// rectilinear and symmetric outlines make many events coincide:
//  - each wavefront component (a cycle of moving vertices) looks for its next
//    event by brute force after every event instead of keeping a priority
//    queue whose entries go stale: O(n^2 r) for n vertices, r of them reflex,
//    which is quick for footprints of a few hundred vertices;
//  - at an event time the component is examined as a snapshot: runs of
//    coincident neighbours merge (any number of edge events at once), a reflex
//    vertex lying on another vertex or edge splits the cycle (vertex and split
//    events), and a cycle with no area left collapses into ridges.
// The faces are then checked (every skeleton node on the plane of every face
// it bounds, face areas summing to the footprint area); a degenerate case that
// slips through is retried on a minutely perturbed footprint.
//
// Gable roofs turn the triangular skeleton faces, which close the ends of
// ridges, into vertical walls and extend the neighbouring faces along the
// ridge up to the wall. An overhang moves each face's eave out to its edge
// line pushed outwards (corners at the mitre points), continuing the plane
// below z = 0; gable walls stay on the footprint while the roof reaches past
// them. Shed and pyramid roofs are one plane and a fan of triangles.
//
// All of it works relative to the footprint's bounding-box centre, so map
// coordinates keep their precision.
#include "geometry/roof.hpp"
#include "geometry/boolean2d.hpp"
#include "geometry/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace proclod::geometry {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
constexpr double kRelEps = 1e-9;     // length tolerance, relative to the footprint size
constexpr double kParallel = 1e-12;  // |sin| below which two directions count as parallel
constexpr double kRate = 1e-12;      // speeds below this count as standing still
constexpr double kMinGableRise = 0.75;  // gable apex height / height where the hip ridge ends
// The brute-force event search is O(n^2 r), and the simplicity test O(n^2):
// beyond kMaxRoofVertices (roof.hpp) a footprint is refused, with a reason,
// rather than stalling the derivation.
constexpr std::size_t kMaxVertices = kMaxRoofVertices;

double cross2(const vec2& a, const vec2& b) { return a.x * b.y - a.y * b.x; }

double perimeter(const std::vector<vec2>& p) {
    double len = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) len += glm::distance(p[i], p[(i + 1) % p.size()]);
    return len;
}

double point_segment_distance(const vec2& q, const vec2& a, const vec2& b) {
    const vec2 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double s = len2 > 0.0 ? std::clamp(glm::dot(q - a, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::distance(q, a + s * ab);
}

// ---------------------------------------------------------------------------
// Footprint clean-up: the skeleton needs a simple CCW polygon without
// repeated points, straight-through vertices or zero-width spikes.

struct CleanFootprint {
    std::vector<vec2> pts;  // counter-clockwise, relative to origin
    vec2 origin;            // centre of the bounding box: small coordinates keep precision
    double eps;             // length tolerance
};

bool all_finite(const std::vector<vec2>& p) {
    return std::all_of(p.begin(), p.end(),
                       [](const vec2& q) { return std::isfinite(q.x) && std::isfinite(q.y); });
}

std::pair<vec2, vec2> bounds(const std::vector<vec2>& p) {
    vec2 lo(kInf), hi(-kInf);
    for (const vec2& q : p) {
        lo = glm::min(lo, q);
        hi = glm::max(hi, q);
    }
    return {lo, hi};
}

// Drops repeated points, including a closing copy of the first one.
void remove_duplicates(std::vector<vec2>& p, double eps) {
    std::vector<vec2> out;
    for (const vec2& q : p)
        if (out.empty() || glm::distance(q, out.back()) > eps) out.push_back(q);
    while (out.size() > 1 && glm::distance(out.front(), out.back()) <= eps) out.pop_back();
    p = std::move(out);
}

// True when b adds nothing to the outline a-b-c: it lies on the line a-c, as
// a straight-through vertex or the tip of a zero-width spike.
bool redundant(const vec2& a, const vec2& b, const vec2& c, double eps) {
    const double len = glm::distance(a, c);
    return len <= eps || std::abs(cross2(c - a, b - a)) / len <= eps;
}

// Removes redundant vertices (and the repeated points their removal leaves)
// until none is left, in linear time: the kept vertices are a stack, and a
// vertex is dropped as soon as its successor shows it redundant, which
// exposes its predecessor to the same test; the seam between the last and
// the first kept vertex is settled at the end the same way. `p` has no
// repeated neighbours on entry (remove_duplicates).
void remove_redundant(std::vector<vec2>& p, double eps) {
    std::vector<vec2> out;
    out.reserve(p.size());
    for (const vec2& q : p) {
        while (out.size() >= 2 && redundant(out[out.size() - 2], out.back(), q, eps)) out.pop_back();
        if (out.empty() || glm::distance(q, out.back()) > eps) out.push_back(q);
    }
    // The seam: out[first..] is the loop; drop from either end while the
    // vertices around the seam are redundant or repeated.
    std::size_t first = 0;
    while (out.size() - first >= 3) {
        const std::size_t last = out.size() - 1;
        if (glm::distance(out[first], out[last]) <= eps || redundant(out[last - 1], out[last], out[first], eps))
            out.pop_back();
        else if (redundant(out[last], out[first], out[first + 1], eps))
            ++first;
        else
            break;
    }
    p.assign(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
}

// Side of q relative to the line a-b: +1 left, -1 right, 0 within eps of it.
int side_of(const vec2& a, const vec2& b, const vec2& q, double eps) {
    const double o = cross2(b - a, q - a), tol = eps * glm::distance(a, b);
    return o > tol ? 1 : (o < -tol ? -1 : 0);
}

bool segments_touch(const vec2& a, const vec2& b, const vec2& c, const vec2& d, double eps) {
    // A proper crossing, or else an endpoint within eps of the other segment;
    // round-off on collinear segments falls to the second test.
    if (side_of(a, b, c, eps) * side_of(a, b, d, eps) < 0 && side_of(c, d, a, eps) * side_of(c, d, b, eps) < 0)
        return true;
    return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d),
                     point_segment_distance(c, a, b), point_segment_distance(d, a, b)}) <= eps;
}

// No two non-adjacent edges cross or touch (adjacent ones cannot overlap
// once spikes are gone).
bool is_simple(const std::vector<vec2>& p, double eps) {
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 2; j < n; ++j) {
            if (i == 0 && j == n - 1) continue;
            if (segments_touch(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n], eps)) return false;
        }
    return true;
}

std::optional<CleanFootprint> clean_footprint(const std::vector<vec2>& raw, std::string& why) {
    why = "the footprint is degenerate (fewer than 3 distinct corners, or zero area)";
    if (raw.size() < 3) return std::nullopt;
    if (!all_finite(raw)) {
        why = "the footprint has a coordinate that is not a finite number";
        return std::nullopt;
    }
    const auto [lo, hi] = bounds(raw);
    const double size = std::max(hi.x - lo.x, hi.y - lo.y);
    if (!(size > 0.0) || !std::isfinite(size)) return std::nullopt;
    CleanFootprint fp{{}, 0.5 * (lo + hi), kRelEps * size};
    for (const vec2& q : raw) fp.pts.push_back(q - fp.origin);
    remove_duplicates(fp.pts, fp.eps);
    remove_redundant(fp.pts, fp.eps);
    if (fp.pts.size() < 3) return std::nullopt;
    if (fp.pts.size() > kMaxVertices) {
        why = "the footprint has " + std::to_string(fp.pts.size()) + " corners, more than the " +
              std::to_string(kMaxVertices) + " a roof can be built on";
        return std::nullopt;
    }
    const double area = signed_area(fp.pts);
    if (std::abs(area) <= fp.eps * perimeter(fp.pts)) return std::nullopt;
    if (area < 0.0) std::reverse(fp.pts.begin(), fp.pts.end());
    if (!is_simple(fp.pts, fp.eps)) {
        why = "the footprint is not a simple polygon (its edges cross or touch)";
        return std::nullopt;
    }
    why.clear();
    return fp;
}

// ---------------------------------------------------------------------------
// Edge lines and wavefront vertex motion.

struct EdgeLine {
    vec2 a;    // start point
    vec2 d;    // unit direction
    vec2 n;    // unit inward normal (left of d)
    double c;  // dot(n, a)
};

// Signed distance of q from the line, positive inside the footprint.
double offset_of(const EdgeLine& l, const vec2& q) { return glm::dot(l.n, q) - l.c; }

std::vector<EdgeLine> edge_lines(const std::vector<vec2>& p) {
    std::vector<EdgeLine> lines;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const vec2 d = glm::normalize(p[(i + 1) % p.size()] - p[i]);
        const vec2 n(-d.y, d.x);
        lines.push_back({p[i], d, n, glm::dot(n, p[i])});
    }
    return lines;
}

// The same for several loops in one array: edge i runs from p[i] to p[next[i]].
std::vector<EdgeLine> edge_lines(const std::vector<vec2>& p, const std::vector<int>& next) {
    std::vector<EdgeLine> lines;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const vec2 d = glm::normalize(p[std::size_t(next[i])] - p[i]);
        const vec2 n(-d.y, d.x);
        lines.push_back({p[i], d, n, glm::dot(n, p[i])});
    }
    return lines;
}

// Strictly inside the loop (crossing number), and farther than eps from its edges.
bool strictly_inside(const vec2& q, const std::vector<vec2>& loop, double eps) {
    bool in = false;
    const std::size_t n = loop.size();
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
        const vec2 &a = loop[i], &b = loop[j];
        if (point_segment_distance(q, a, b) <= eps) return false;
        if ((a.y > q.y) != (b.y > q.y) && q.x < (b.x - a.x) * (q.y - a.y) / (b.y - a.y) + a.x) in = !in;
    }
    return in;
}

// Velocity of a wavefront vertex between two edges moving at unit speed
// along their normals: the v with dot(n_in, v) = dot(n_out, v) = 1. None for
// antiparallel edges (a zero-width spike, where the vertex is undefined).
std::optional<vec2> vertex_velocity(const EdgeLine& in, const EdgeLine& out) {
    const double c = glm::dot(in.n, out.n);
    if (c >= 0.0) return (in.n + out.n) / (1.0 + c);  // well conditioned, also when parallel
    const double det = cross2(in.n, out.n);           // Cramer: exact for sharp angles
    if (std::abs(det) <= kParallel) return std::nullopt;
    return vec2(out.n.y - in.n.y, in.n.x - out.n.x) / det;
}

bool is_reflex(const EdgeLine& in, const EdgeLine& out) { return cross2(in.d, out.d) < -kParallel; }

// ---------------------------------------------------------------------------
// The wavefront simulation.

struct SkelNode {
    vec2 p;
    double t;  // time the wavefront passed: distance to the lines of its faces
};

// A step along a face boundary (a skeleton arc or a wavefront edge), directed
// so that the face lies on its left.
struct Segment {
    int from, to;
};

// The footprint may have holes: its loops are one array of vertices, `next`
// giving each vertex's successor in its loop (the outer loop counter-clockwise,
// holes clockwise, so the footprint is on the left of every edge). The
// wavefront is worked on as groups of cycles: an outer cycle and the hole
// cycles inside it, which interact (a reflex vertex of one reaching an edge or
// vertex of another joins the two cycles into one) until one cycle is left,
// which then shrinks as a footprint without holes does.
class Wavefront {
public:
    Wavefront(const std::vector<vec2>& polygon, const std::vector<int>& next, const std::vector<EdgeLine>& lines,
              double eps)
        : polygon_(polygon), next_(next), lines_(lines), eps_(eps), segments_(lines.size()) {}

    /// Runs the simulation; false if it met a configuration it cannot resolve.
    bool run();
    const std::vector<SkelNode>& nodes() const { return nodes_; }
    /// Boundary segments of each edge's face, except the edge itself.
    const std::vector<std::vector<Segment>>& segments() const { return segments_; }

private:
    struct Vertex {
        int node;     // skeleton node it starts from
        vec2 origin;  // position at time t0
        double t0;
        vec2 vel;
        int in, out;  // footprint edges (labels) of the wavefront edges before and after it
        bool moving;  // vel is set
    };
    using Cycle = std::vector<int>;
    using Group = std::vector<Cycle>;  // an outer cycle and the hole cycles inside it, in any order
    // Check: look for events at time t; Event: an event is due at t; Stable: find the next event.
    enum class Mode { Check, Event, Stable };
    enum class Step { Unchanged, Changed, Failed };
    struct Work {
        Group group;
        double t;
        Mode mode;
    };

    vec2 position(int v, double t) const;
    std::vector<vec2> positions(const Cycle& c, double t) const;
    bool reflex(int v) const { return is_reflex(lines_[verts_[v].in], lines_[verts_[v].out]); }
    int node_at(const vec2& p, double t);
    int add_vertex(int in, int out, int node, double t);
    void end_vertex(int v, int node);
    void push(Group g, double t) { work_.push_back({std::move(g), t, Mode::Check}); }
    Step push_regrouped(Group loops, double t);
    /// Cycle `la` of `g` split into `a` and `b` (an event inside one cycle).
    Step replace_split(const Group& g, std::size_t la, Cycle a, Cycle b, double t);
    /// Cycles `la` and `lb` of `g` joined into `joined` (an event between two).
    Step replace_joined(const Group& g, std::size_t la, std::size_t lb, Cycle joined, double t);
    Step push_rest(const Group& g, std::size_t drop, double t);

    Step restructure(Group& g, double t);
    void collapse(const Cycle& c, const std::vector<vec2>& pts, double t);
    Step merge_runs(const Cycle& c, const std::vector<vec2>& pts, double t, Cycle& merged);
    Step split_at_vertex(const Group& g, const std::vector<std::vector<vec2>>& pts, double t);
    Step split_at_edge(const Group& g, const std::vector<std::vector<vec2>>& pts, double t);
    bool on_edge(const vec2& q, const vec2& x, const vec2& y, int f, double t) const;
    bool start_moving(const Group& g);

    double next_event(const Group& g, double t) const;
    double edge_event(const Cycle& c, const std::vector<vec2>& pts, std::size_t i) const;
    double split_event(int vid, const vec2& pv, const Cycle& c, const std::vector<vec2>& pts, std::size_t j,
                       double t, double best) const;

    const std::vector<vec2>& polygon_;
    const std::vector<int>& next_;
    const std::vector<EdgeLine>& lines_;
    double eps_;
    std::vector<SkelNode> nodes_;
    std::vector<Vertex> verts_;
    std::vector<std::vector<Segment>> segments_;
    std::vector<Work> work_;
    /// The cycles' positions at an event time (restructure, next_event): one
    /// buffer reused, so a step allocates nothing for them once warm.
    mutable std::vector<std::vector<vec2>> pts_buf_;
    const std::vector<std::vector<vec2>>& positions_of(const Group& g, double t) const;
};

const std::vector<std::vector<vec2>>& Wavefront::positions_of(const Group& g, double t) const {
    if (pts_buf_.size() < g.size()) pts_buf_.resize(g.size());
    for (std::size_t l = 0; l < g.size(); ++l) {
        std::vector<vec2>& p = pts_buf_[l];
        p.clear();
        for (int v : g[l]) p.push_back(position(v, t));
    }
    return pts_buf_;
}

// Appends count elements of the cyclic sequence c, starting at index first.
void append_cyclic(std::vector<int>& out, const std::vector<int>& c, std::size_t first, std::size_t count) {
    for (std::size_t k = 0; k < count; ++k) out.push_back(c[(first + k) % c.size()]);
}

bool Wavefront::run() {
    const int n = static_cast<int>(polygon_.size());
    std::vector<int> prev(polygon_.size());
    for (int i = 0; i < n; ++i) prev[std::size_t(next_[std::size_t(i)])] = i;
    for (int i = 0; i < n; ++i) {
        nodes_.push_back({polygon_[i], 0.0});
        verts_.push_back({i, polygon_[i], 0.0, vec2(0.0), prev[std::size_t(i)], i, false});
    }
    Group all;
    std::vector<char> seen(polygon_.size(), 0);
    for (int s0 = 0; s0 < n; ++s0) {
        if (seen[std::size_t(s0)]) continue;
        Cycle c;
        for (int v = s0; !seen[std::size_t(v)]; v = next_[std::size_t(v)]) seen[std::size_t(v)] = 1, c.push_back(v);
        all.push_back(std::move(c));
    }
    push(std::move(all), 0.0);
    // Every event removes a vertex or splits a cycle, so a few passes per
    // vertex suffice; the budget only guards against tolerance trouble.
    std::size_t budget = 64 * polygon_.size() + 256;
    while (!work_.empty()) {
        if (budget-- == 0) return false;
        Work w = std::move(work_.back());
        work_.pop_back();
        if (w.mode == Mode::Stable) {
            const double dt = next_event(w.group, w.t);
            if (!std::isfinite(dt)) return false;  // a closed wavefront always shrinks somewhere
            work_.push_back({std::move(w.group), w.t + dt, Mode::Event});
            continue;
        }
        const Step step = restructure(w.group, w.t);
        if (step == Step::Failed) return false;
        if (step == Step::Unchanged) {
            // An announced event that the snapshot does not see would repeat forever.
            if (w.mode == Mode::Event || !start_moving(w.group)) return false;
            work_.push_back({std::move(w.group), w.t, Mode::Stable});
        }
    }
    return true;
}

vec2 Wavefront::position(int v, double t) const {
    const Vertex& w = verts_[v];
    return w.moving ? w.origin + w.vel * (t - w.t0) : w.origin;
}

std::vector<vec2> Wavefront::positions(const Cycle& c, double t) const {
    std::vector<vec2> pts;
    pts.reserve(c.size());
    for (int v : c) pts.push_back(position(v, t));
    return pts;
}

// Nodes closer than eps in place and time are one skeleton node, whichever
// cycle or event produced them.
int Wavefront::node_at(const vec2& p, double t) {
    for (std::size_t k = nodes_.size(); k-- > 0;)
        if (std::abs(nodes_[k].t - t) <= eps_ && glm::distance(nodes_[k].p, p) <= eps_)
            return static_cast<int>(k);
    nodes_.push_back({p, t});
    return static_cast<int>(nodes_.size() - 1);
}

int Wavefront::add_vertex(int in, int out, int node, double t) {
    verts_.push_back({node, nodes_[node].p, t, vec2(0.0), in, out, false});
    return static_cast<int>(verts_.size() - 1);
}

// The arc a vertex traced separates the faces of its two labels.
void Wavefront::end_vertex(int v, int node) {
    const Vertex& w = verts_[v];
    if (node == w.node) return;
    segments_[w.in].push_back({w.node, node});
    segments_[w.out].push_back({node, w.node});
}

// Sorts cycles into groups: each cycle of positive area with the cycles of
// negative area (holes) inside it; a cycle without area is a group of its own
// (it collapses). A hole inside no outer cycle cannot be resolved.
Wavefront::Step Wavefront::push_regrouped(Group loops, double t) {
    std::vector<std::vector<vec2>> pts;
    std::vector<int> kind;  // 1 outer, -1 hole, 0 flat
    std::size_t outers = 0, holes = 0;
    for (const Cycle& c : loops) {
        pts.push_back(positions(c, t));
        const double a = signed_area(pts.back());
        kind.push_back(c.size() <= 2 || std::abs(a) <= eps_ * perimeter(pts.back()) ? 0 : (a > 0.0 ? 1 : -1));
        outers += kind.back() == 1;
        holes += kind.back() == -1;
    }
    if (holes == 0 || outers == 1) {
        if (holes > 0) {
            Group g;
            for (std::size_t l = 0; l < loops.size(); ++l)
                if (kind[l] != 0) g.push_back(std::move(loops[l]));
            for (std::size_t l = 0; l < loops.size(); ++l)
                if (kind[l] == 0) push(Group{std::move(loops[l])}, t);
            push(std::move(g), t);
            return Step::Changed;
        }
        for (Cycle& c : loops) push(Group{std::move(c)}, t);
        return Step::Changed;
    }
    if (outers == 0) return Step::Failed;
    std::vector<Group> groups(loops.size());
    for (std::size_t l = 0; l < loops.size(); ++l)
        if (kind[l] != -1) groups[l].push_back(loops[l]);
    for (std::size_t h = 0; h < loops.size(); ++h) {
        if (kind[h] != -1) continue;
        std::size_t pick = loops.size(), best = 0;
        for (std::size_t o = 0; o < loops.size(); ++o) {
            if (kind[o] != 1) continue;
            std::size_t in = 0;
            for (const vec2& q : pts[h]) in += strictly_inside(q, pts[o], eps_);
            if (pick == loops.size() || in > best) pick = o, best = in;
        }
        if (best == 0) return Step::Failed;
        groups[pick].push_back(loops[h]);
    }
    for (Group& g : groups)
        if (!g.empty()) push(std::move(g), t);
    return Step::Changed;
}

// The group without cycle `drop` (which has ended).
Wavefront::Step Wavefront::push_rest(const Group& g, std::size_t drop, double t) {
    Group rest;
    for (std::size_t l = 0; l < g.size(); ++l)
        if (l != drop) rest.push_back(g[l]);
    return rest.empty() ? Step::Changed : push_regrouped(std::move(rest), t);
}

// `g` may be moved from when the step changes it.
Wavefront::Step Wavefront::restructure(Group& g, double t) {
    const std::vector<std::vector<vec2>>& pts = positions_of(g, t);
    for (std::size_t l = 0; l < g.size(); ++l) {
        if (g[l].size() <= 2 || std::abs(signed_area(pts[l])) <= eps_ * perimeter(pts[l])) {
            collapse(g[l], pts[l], t);
            return push_rest(g, l, t);
        }
    }
    for (std::size_t l = 0; l < g.size(); ++l) {
        Cycle merged;
        const Step s = merge_runs(g[l], pts[l], t, merged);
        if (s == Step::Failed) return s;
        if (s == Step::Unchanged) continue;
        if (merged.empty()) return push_rest(g, l, t);  // the whole cycle met in one point
        g[l] = std::move(merged);
        push(std::move(g), t);
        return Step::Changed;
    }
    if (const Step s = split_at_vertex(g, pts, t); s != Step::Unchanged) return s;
    return split_at_edge(g, pts, t);
}

// A cycle without area is a tree of ridges: every vertex stops, and every
// wavefront edge becomes the top of its face.
void Wavefront::collapse(const Cycle& c, const std::vector<vec2>& pts, double t) {
    std::vector<int> ids;
    for (std::size_t i = 0; i < c.size(); ++i) {
        ids.push_back(node_at(pts[i], t));
        end_vertex(c[i], ids.back());
    }
    for (std::size_t i = 0; i < c.size(); ++i) {
        const int a = ids[i], b = ids[(i + 1) % c.size()];
        if (a != b) segments_[verts_[c[i]].out].push_back({b, a});
    }
}

// Edge events: each run of coincident neighbours becomes one vertex joining
// the edges before and after the run.
Wavefront::Step Wavefront::merge_runs(const Cycle& c, const std::vector<vec2>& pts, double t, Cycle& merged) {
    const std::size_t m = c.size();
    std::vector<char> same(m);
    for (std::size_t i = 0; i < m; ++i) same[i] = glm::distance(pts[i], pts[(i + 1) % m]) <= eps_;
    if (std::none_of(same.begin(), same.end(), [](char s) { return s != 0; })) return Step::Unchanged;
    std::size_t start = 0;  // a vertex that begins a run
    while (start < m && same[(start + m - 1) % m]) ++start;
    if (start == m) {
        collapse(c, pts, t);
        return Step::Changed;  // merged stays empty
    }
    for (std::size_t k = 0; k < m; ++k) {
        const std::size_t first = k;
        while (k + 1 < m && same[(start + k) % m]) ++k;
        const std::size_t i0 = (start + first) % m, i1 = (start + k) % m;
        if (first == k) {
            merged.push_back(c[i0]);
            continue;
        }
        vec2 sum(0.0);
        for (std::size_t q = first; q <= k; ++q) sum += pts[(start + q) % m];
        const int node = node_at(sum / static_cast<double>(k - first + 1), t);
        for (std::size_t q = first; q <= k; ++q) end_vertex(c[(start + q) % m], node);
        const int in = verts_[c[i0]].in, out = verts_[c[i1]].out;
        if (in == out) return Step::Failed;  // two pieces of one edge cannot meet again
        merged.push_back(add_vertex(in, out, node, t));
    }
    return Step::Changed;
}

Wavefront::Step Wavefront::replace_split(const Group& g, std::size_t la, Cycle a, Cycle b, double t) {
    if (g.size() == 1) {
        push(Group{std::move(a)}, t);
        push(Group{std::move(b)}, t);
        return Step::Changed;
    }
    Group loops;
    for (std::size_t l = 0; l < g.size(); ++l)
        if (l != la) loops.push_back(g[l]);
    loops.push_back(std::move(a));
    loops.push_back(std::move(b));
    return push_regrouped(std::move(loops), t);
}

Wavefront::Step Wavefront::replace_joined(const Group& g, std::size_t la, std::size_t lb, Cycle joined, double t) {
    Group ng;
    for (std::size_t l = 0; l < g.size(); ++l)
        if (l != la && l != lb) ng.push_back(g[l]);
    ng.push_back(std::move(joined));
    push(std::move(ng), t);
    return Step::Changed;
}

// Vertex events: a reflex vertex meets another, non-adjacent vertex. In one
// cycle, the cycle splits into two, each with a new vertex at the meeting
// point; between two cycles (around a hole), they join into one.
Wavefront::Step Wavefront::split_at_vertex(const Group& g, const std::vector<std::vector<vec2>>& pts, double t) {
    for (std::size_t la = 0; la < g.size(); ++la) {
        const Cycle& c = g[la];
        const std::size_t m = c.size();
        for (std::size_t i = 0; i < m; ++i) {
            if (!reflex(c[i])) continue;
            for (std::size_t lb = 0; lb < g.size(); ++lb) {
                const Cycle& e = g[lb];
                const std::size_t me = e.size();
                for (std::size_t j = 0; j < me; ++j) {
                    if (lb == la && (j == i || j == (i + 1) % m || j == (i + m - 1) % m)) continue;
                    if (glm::distance(pts[la][i], pts[lb][j]) > eps_) continue;
                    const int v = c[i], z = e[j];
                    const int node = node_at(pts[la][i], t);
                    end_vertex(v, node);
                    end_vertex(z, node);
                    const int v_in = verts_[v].in, v_out = verts_[v].out, z_in = verts_[z].in, z_out = verts_[z].out;
                    if (lb == la) {
                        Cycle a{add_vertex(v_in, z_out, node, t)};
                        append_cyclic(a, c, (j + 1) % m, (i + m - j - 1) % m);
                        Cycle b{add_vertex(z_in, v_out, node, t)};
                        append_cyclic(b, c, (i + 1) % m, (j + m - i - 1) % m);
                        return replace_split(g, la, std::move(a), std::move(b), t);
                    }
                    Cycle joined{add_vertex(v_in, z_out, node, t)};
                    append_cyclic(joined, e, (j + 1) % me, me - 1);
                    joined.push_back(add_vertex(z_in, v_out, node, t));
                    append_cyclic(joined, c, (i + 1) % m, m - 1);
                    return replace_joined(g, la, lb, std::move(joined), t);
                }
            }
        }
    }
    return Step::Unchanged;
}

// Split events: a reflex vertex reaches the inside of a non-adjacent edge,
// which is cut in two; in one cycle each half closes one of the two new
// cycles, between two cycles the edge's cycle is spliced into the vertex's.
Wavefront::Step Wavefront::split_at_edge(const Group& g, const std::vector<std::vector<vec2>>& pts, double t) {
    for (std::size_t la = 0; la < g.size(); ++la) {
        const Cycle& c = g[la];
        const std::size_t m = c.size();
        for (std::size_t i = 0; i < m; ++i) {
            if (!reflex(c[i])) continue;
            for (std::size_t lb = 0; lb < g.size(); ++lb) {
                const Cycle& e = g[lb];
                const std::size_t me = e.size();
                for (std::size_t j = 0; j < me; ++j) {
                    const std::size_t k = (j + 1) % me;
                    if (e[j] == c[i] || e[k] == c[i]) continue;
                    const int f = verts_[e[j]].out;
                    if (!on_edge(pts[la][i], pts[lb][j], pts[lb][k], f, t)) continue;
                    const int v = c[i];
                    const int node = node_at(pts[la][i], t);
                    end_vertex(v, node);
                    const int v_in = verts_[v].in, v_out = verts_[v].out;
                    if (lb == la) {
                        Cycle a{add_vertex(v_in, f, node, t)};
                        append_cyclic(a, c, k, (i + m - j - 1) % m);
                        Cycle b{add_vertex(f, v_out, node, t)};
                        append_cyclic(b, c, (i + 1) % m, (j + m - i) % m);
                        return replace_split(g, la, std::move(a), std::move(b), t);
                    }
                    Cycle joined{add_vertex(v_in, f, node, t)};
                    append_cyclic(joined, e, k, me);
                    joined.push_back(add_vertex(f, v_out, node, t));
                    append_cyclic(joined, c, (i + 1) % m, m - 1);
                    return replace_joined(g, la, lb, std::move(joined), t);
                }
            }
        }
    }
    return Step::Unchanged;
}

// q lies on the wavefront edge x-y of footprint edge f at time t. The same
// tolerances as in split_event, so that an announced split is always seen.
bool Wavefront::on_edge(const vec2& q, const vec2& x, const vec2& y, int f, double t) const {
    const EdgeLine& l = lines_[f];
    return std::abs(offset_of(l, q) - t) <= eps_ && glm::dot(q - x, l.d) >= -eps_ &&
           glm::dot(y - q, l.d) >= -eps_;
}

bool Wavefront::start_moving(const Group& g) {
    for (const Cycle& c : g)
        for (int v : c) {
            Vertex& w = verts_[v];
            if (w.moving) continue;
            const std::optional<vec2> vel = vertex_velocity(lines_[w.in], lines_[w.out]);
            if (w.in == w.out || !vel) return false;  // a leftover spike: the snapshot missed a split
            w.vel = *vel;
            w.moving = true;
        }
    return true;
}

double Wavefront::next_event(const Group& g, double t) const {
    const std::vector<std::vector<vec2>>& pts = positions_of(g, t);
    double best = kInf;
    for (std::size_t l = 0; l < g.size(); ++l)
        for (std::size_t i = 0; i < g[l].size(); ++i) best = std::min(best, edge_event(g[l], pts[l], i));
    for (std::size_t la = 0; la < g.size(); ++la)
        for (std::size_t i = 0; i < g[la].size(); ++i) {
            if (!reflex(g[la][i])) continue;
            for (std::size_t lb = 0; lb < g.size(); ++lb)
                for (std::size_t j = 0; j < g[lb].size(); ++j)
                    best = std::min(best, split_event(g[la][i], pts[la][i], g[lb], pts[lb], j, t, best));
        }
    return best;
}

// Time until the edge from vertex i to i+1 shrinks to a point.
double Wavefront::edge_event(const Cycle& c, const std::vector<vec2>& pts, std::size_t i) const {
    const std::size_t j = (i + 1) % c.size();
    const Vertex& u = verts_[c[i]];
    const Vertex& w = verts_[c[j]];
    const vec2& d = lines_[u.out].d;
    const double rate = glm::dot(w.vel - u.vel, d);
    if (rate >= -kRate) return kInf;
    return std::max(glm::dot(pts[j] - pts[i], d), 0.0) / -rate;
}

// Time until reflex vertex i reaches the wavefront edge from j to j+1 (kInf
// if it misses it or not before `best`).
double Wavefront::split_event(int vid, const vec2& pv, const Cycle& c, const std::vector<vec2>& pts,
                              std::size_t j, double t, double best) const {
    const std::size_t k = (j + 1) % c.size();
    if (c[j] == vid || c[k] == vid) return kInf;
    const Vertex& v = verts_[vid];
    const EdgeLine& f = lines_[verts_[c[j]].out];
    const double closing = 1.0 - glm::dot(f.n, v.vel);  // the edge line moves at unit speed
    const double gap = offset_of(f, pv) - t;
    if (closing <= kRate || gap < -eps_) return kInf;
    const double dt = std::max(gap, 0.0) / closing;
    if (dt >= best) return kInf;
    const vec2 hit = pv + v.vel * dt;
    const vec2 x = pts[j] + verts_[c[j]].vel * dt;
    const vec2 y = pts[k] + verts_[c[k]].vel * dt;
    if (glm::dot(hit - x, f.d) < -eps_ || glm::dot(y - hit, f.d) < -eps_) return kInf;
    return dt;
}

// ---------------------------------------------------------------------------
// Faces of the skeleton.

struct Skeleton {
    std::vector<vec2> polygon;  // the footprint the skeleton was computed on: its loops, one after the other
    std::vector<int> next, prev;  // each vertex's neighbours in its loop (edge i runs from i to next[i])
    std::vector<EdgeLine> lines;
    std::vector<SkelNode> nodes;           // node i < n is footprint vertex i
    std::vector<std::vector<int>> faces;   // face e: node loop starting e, e+1
};

// Clockwise angle in (0, 2 pi] from direction r to direction o.
double clockwise_angle(const vec2& r, const vec2& o) {
    const double a = std::atan2(-cross2(r, o), glm::dot(r, o));
    return a <= 0.0 ? a + 2.0 * kPi : a;
}

// Walks the segments of face f from the end of its footprint edge back to its
// start. Where the face touches itself at a node, the continuation is the
// first one clockwise from the way back, which keeps the face on the left.
std::optional<std::vector<int>> chain_face(int f, int next, const std::vector<Segment>& segs,
                                           const std::vector<SkelNode>& nodes) {
    std::vector<int> loop{f, next};
    std::vector<char> used(segs.size(), 0);
    for (std::size_t step = 0; step <= segs.size(); ++step) {
        const int cur = loop.back(), prev = loop[loop.size() - 2];
        const vec2 back = nodes[prev].p - nodes[cur].p;
        std::size_t pick = segs.size();
        double pick_angle = kInf;
        for (std::size_t s = 0; s < segs.size(); ++s) {
            if (used[s] || segs[s].from != cur) continue;
            const double a = clockwise_angle(back, nodes[segs[s].to].p - nodes[cur].p);
            if (a < pick_angle) pick = s, pick_angle = a;
        }
        if (pick == segs.size()) return std::nullopt;
        used[pick] = 1;
        if (segs[pick].to == f) return loop;
        loop.push_back(segs[pick].to);
    }
    return std::nullopt;
}

// Drops consecutive nodes at the same place (zero-length arcs of events that
// happened at once).
std::vector<int> without_repeats(const std::vector<int>& loop, const std::vector<SkelNode>& nodes, double eps) {
    std::vector<int> out;
    for (int id : loop)
        if (out.empty() || glm::distance(nodes[out.back()].p, nodes[id].p) > eps) out.push_back(id);
    while (out.size() > 2 && glm::distance(nodes[out.back()].p, nodes[out.front()].p) <= eps) out.pop_back();
    return out;
}

// Inserts the skeleton nodes that lie inside a face's boundary segments
// (where a ridge of another face ends on this one), so that neighbouring
// faces share all their vertices.
void insert_tjunctions(Skeleton& sk, double eps) {
    std::vector<int> used;
    for (const auto& loop : sk.faces) used.insert(used.end(), loop.begin(), loop.end());
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    for (auto& loop : sk.faces) {
        std::vector<int> out;
        for (std::size_t i = 0; i < loop.size(); ++i) {
            const vec2 a = sk.nodes[loop[i]].p, b = sk.nodes[loop[(i + 1) % loop.size()]].p;
            const double len = glm::distance(a, b);
            out.push_back(loop[i]);
            if (len <= 2.0 * eps) continue;
            std::vector<std::pair<double, int>> inside;
            for (int id : used) {
                const vec2 q = sk.nodes[id].p;
                const double s = glm::dot(q - a, b - a) / len;
                if (s > eps && s < len - eps && point_segment_distance(q, a, b) <= eps) inside.push_back({s, id});
            }
            std::sort(inside.begin(), inside.end());
            for (const auto& [s, id] : inside) out.push_back(id);
        }
        loop = std::move(out);
    }
}

// Every node lies on the plane of each face it bounds, no face is inverted,
// and the faces tile the footprint.
bool faces_consistent(const Skeleton& sk, double eps) {
    const double tol = 100.0 * eps;
    double total = 0.0;
    for (std::size_t f = 0; f < sk.faces.size(); ++f) {
        std::vector<vec2> pts;
        for (int id : sk.faces[f]) {
            const SkelNode& nd = sk.nodes[id];
            if (std::abs(nd.t - offset_of(sk.lines[f], nd.p)) > tol) return false;
            pts.push_back(nd.p);
        }
        const double a = signed_area(pts);
        if (a < -tol * perimeter(pts)) return false;
        total += a;
    }
    double area = 0.0;  // the loops' signed areas: the holes' count negative
    for (std::size_t i = 0; i < sk.polygon.size(); ++i) area += 0.5 * cross2(sk.polygon[i], sk.polygon[std::size_t(sk.next[i])]);
    return std::abs(total - area) <= 1e-6 * area;
}

std::optional<Skeleton> compute_skeleton(const std::vector<vec2>& polygon, const std::vector<int>& next, double eps) {
    Skeleton sk{polygon, next, std::vector<int>(polygon.size()), edge_lines(polygon, next), {}, {}};
    for (std::size_t i = 0; i < next.size(); ++i) sk.prev[std::size_t(next[i])] = int(i);
    Wavefront wavefront(sk.polygon, sk.next, sk.lines, eps);
    if (!wavefront.run()) return std::nullopt;
    sk.nodes = wavefront.nodes();
    const int n = static_cast<int>(polygon.size());
    for (int f = 0; f < n; ++f) {
        const std::optional<std::vector<int>> loop = chain_face(f, next[std::size_t(f)], wavefront.segments()[f], sk.nodes);
        if (!loop) return std::nullopt;
        sk.faces.push_back(without_repeats(*loop, sk.nodes, eps));
    }
    insert_tjunctions(sk, eps);
    if (!faces_consistent(sk, eps)) return std::nullopt;
    return sk;
}

// Deterministic, irregular offsets of about `amount`: breaks the coincidences
// that a degenerate footprint may pose.
std::vector<vec2> perturbed(const std::vector<vec2>& p, int attempt, double amount) {
    std::vector<vec2> out;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double k = static_cast<double>(i + 1) * attempt;
        const double angle = 2.399963229728653 * k;  // golden angle
        const double radius = amount * (0.5 + 0.5 * std::abs(std::sin(1.7 * k)));
        out.push_back(p[i] + radius * vec2(std::cos(angle), std::sin(angle)));
    }
    return out;
}

// Each loop of `p` (see Skeleton::next) simple.
bool loops_simple(const std::vector<vec2>& p, const std::vector<int>& next, double eps) {
    std::vector<char> seen(p.size(), 0);
    for (std::size_t s0 = 0; s0 < p.size(); ++s0) {
        if (seen[s0]) continue;
        std::vector<vec2> loop;
        for (std::size_t v = s0; !seen[v]; v = std::size_t(next[v])) seen[v] = 1, loop.push_back(p[v]);
        if (!is_simple(loop, eps)) return false;
    }
    return true;
}

std::optional<Skeleton> straight_skeleton(const std::vector<vec2>& polygon, const std::vector<int>& next, double eps) {
    if (std::optional<Skeleton> sk = compute_skeleton(polygon, next, eps)) return sk;
    const double size = eps / kRelEps;
    for (int attempt = 1; attempt <= 3; ++attempt) {
        const std::vector<vec2> p = perturbed(polygon, attempt, 1e-6 * size);
        if (!loops_simple(p, next, eps)) continue;
        if (std::optional<Skeleton> sk = compute_skeleton(p, next, eps)) return sk;
    }
    return std::nullopt;
}

// ---------------------------------------------------------------------------
// Hip and gable roofs from the skeleton.

vec3 lift(const SkelNode& nd, double tan_a) { return {nd.p.x, nd.p.y, nd.t * tan_a}; }

std::vector<vec3> without_repeats(const std::vector<vec3>& loop, double eps) {
    std::vector<vec3> out;
    for (const vec3& q : loop)
        if (out.empty() || glm::distance(out.back(), q) > eps) out.push_back(q);
    while (out.size() > 2 && glm::distance(out.back(), out.front()) <= eps) out.pop_back();
    return out;
}

// The eave corner at vertex i: where the lines of edges i-1 and i, pushed
// outwards by h_prev and h_next, meet; at height z (the plane's eave height).
vec3 eave_corner(const Skeleton& sk, std::size_t i, double h_prev, double h_next, double z) {
    if (h_prev <= 0.0 && h_next <= 0.0) return vec3(sk.polygon[i], 0.0);
    const EdgeLine& a = sk.lines[std::size_t(sk.prev[i])];
    const EdgeLine& b = sk.lines[i];
    const double det = cross2(a.n, b.n);
    if (std::abs(det) <= kParallel) return vec3(sk.polygon[i] - a.n * h_prev, z);
    const double ka = a.c - h_prev, kb = b.c - h_next;  // dot(n, p) = k on each pushed line
    const vec2 p((ka * b.n.y - kb * a.n.y) / det, (a.n.x * kb - b.n.x * ka) / det);
    return vec3(p, z);
}

// A gable end: the ridge end above the wall, and where the roof stops after
// the overhang.
struct GableEnd {
    vec3 wall_apex;
    vec3 roof_apex;
};

// The point of the ridge between the planes of edges e-1 and e+1 above the
// line of edge e pushed outwards by h.
std::optional<vec3> ridge_end(const Skeleton& sk, std::size_t e, double h, double tan_a) {
    const EdgeLine& a = sk.lines[std::size_t(sk.prev[e])];
    const EdgeLine& b = sk.lines[std::size_t(sk.next[e])];
    const EdgeLine& w = sk.lines[e];
    const vec2 r1 = a.n - b.n;  // equal heights: dot(r1, p) = k1
    const double k1 = a.c - b.c;
    const double k2 = w.c - h;  // on the wall line: dot(w.n, p) = k2
    const double det = cross2(r1, w.n);
    if (std::abs(det) <= 1e-9) return std::nullopt;  // the ridge runs along the edge
    const vec2 p((k1 * w.n.y - k2 * r1.y) / det, (r1.x * k2 - w.n.x * k1) / det);
    return vec3(p, offset_of(a, p) * tan_a);
}

// Edge e's face is a triangle whose apex ends the ridge between its
// neighbours' faces: the gable end for it, if the ridge stands over the edge.
std::optional<GableEnd> gable_end(const Skeleton& sk, std::size_t e, double h, double tan_a, double eps) {
    const std::vector<int>& tri = sk.faces[e];
    if (tri.size() != 3) return std::nullopt;
    const vec2 apex = sk.nodes[tri[2]].p;
    const std::vector<int>& before = sk.faces[std::size_t(sk.prev[e])];
    const std::vector<int>& after = sk.faces[std::size_t(sk.next[e])];
    if (glm::distance(sk.nodes[before[2]].p, apex) > eps || glm::distance(sk.nodes[after.back()].p, apex) > eps)
        return std::nullopt;
    const std::optional<vec3> wall = ridge_end(sk, e, 0.0, tan_a);
    const std::optional<vec3> roof = ridge_end(sk, e, h, tan_a);
    if (!wall || !roof) return std::nullopt;
    const EdgeLine& l = sk.lines[e];
    const double s = glm::dot(vec2(*wall) - l.a, l.d);
    const double len = glm::distance(sk.polygon[e], sk.polygon[std::size_t(sk.next[e])]);
    if (s <= eps || s >= len - eps || wall->z <= eps * tan_a) return std::nullopt;
    // A ridge falling steeply towards the wall (a regular hexagon's) makes a
    // stunted gable; such an end stays hipped. Slightly tapering footprints pass.
    if (wall->z < kMinGableRise * sk.nodes[tri[2]].t * tan_a) return std::nullopt;
    return GableEnd{*wall, *roof};
}

// Picks gable ends, shortest edges first (the ends of a ridge are the short
// sides), never two neighbours: the faces between gables carry the ridge.
std::vector<std::optional<GableEnd>> choose_gables(const Skeleton& sk, double h, double tan_a, double eps) {
    const std::size_t n = sk.polygon.size();
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    auto length = [&](std::size_t e) { return glm::distance(sk.polygon[e], sk.polygon[std::size_t(sk.next[e])]); };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return length(a) < length(b); });
    std::vector<std::optional<GableEnd>> gables(n);
    for (std::size_t e : order) {
        if (gables[std::size_t(sk.prev[e])] || gables[std::size_t(sk.next[e])]) continue;
        gables[e] = gable_end(sk, e, h, tan_a, eps);
    }
    return gables;
}

// The sloped roof face of edge f: its skeleton face, moved out to the eave
// line by the overhang hx (and, next to a gable, to the gable line pushed by
// hy), and, where a neighbour is a gable, stretched along the ridge to the
// wall. The hip apex stays in the loop, so the two faces beside a gable
// share out its triangle exactly whatever meets at the apex.
std::vector<vec3> sloped_face(const Skeleton& sk, std::size_t f, double hx, double hy, double tan_a,
                              const std::vector<std::optional<GableEnd>>& gables, double eps) {
    const std::size_t next = std::size_t(sk.next[f]), prev = std::size_t(sk.prev[f]);
    const std::vector<int>& loop = sk.faces[f];
    const std::optional<GableEnd>& gn = gables[next];
    const std::optional<GableEnd>& gp = gables[prev];
    const double z = -hx * tan_a;
    std::vector<vec3> out{eave_corner(sk, f, gp ? hy : hx, hx, z), eave_corner(sk, next, hx, gn ? hy : hx, z)};
    if (gn) out.push_back(gn->roof_apex);
    else if (hx > 0.0) out.push_back(vec3(sk.polygon[next], 0.0));  // on the hip arc, shared with the neighbour
    for (std::size_t k = 2; k < loop.size(); ++k) out.push_back(lift(sk.nodes[loop[k]], tan_a));
    if (gp) out.push_back(gp->roof_apex);
    else if (hx > 0.0) out.push_back(vec3(sk.polygon[f], 0.0));
    return without_repeats(out, eps);
}

bool collinear_at(const std::vector<vec3>& loop, std::size_t i, double eps) {
    const vec3& a = loop[(i + loop.size() - 1) % loop.size()];
    const vec3& b = loop[i];
    const vec3& c = loop[(i + 1) % loop.size()];
    return glm::length(glm::cross(b - a, c - b)) <= eps * glm::distance(a, c) && glm::dot(b - a, c - b) > 0.0;
}

struct Vec3Less {
    bool operator()(const vec3& a, const vec3& b) const {
        return a.x != b.x ? a.x < b.x : (a.y != b.y ? a.y < b.y : a.z < b.z);
    }
};

// Drops vertices that are straight-through points of every face they belong
// to (apexes a gable ridge passes, eave-line points under an overhang); a
// vertex that is a corner of some face stays everywhere, so faces keep
// sharing their vertices. Shared vertices are bitwise equal, being computed
// from the same node.
void remove_straight_vertices(std::vector<Face>& faces, double eps) {
    std::map<vec3, bool, Vec3Less> straight;
    for (const Face& f : faces)
        for (std::size_t i = 0; i < f.outer.size(); ++i) {
            const bool s = collinear_at(f.outer, i, eps);
            auto [it, fresh] = straight.emplace(f.outer[i], s);
            if (!fresh) it->second = it->second && s;
        }
    for (Face& f : faces) {
        std::vector<vec3> kept;
        for (const vec3& q : f.outer)
            if (!straight.at(q)) kept.push_back(q);
        if (kept.size() >= 3) f.outer = std::move(kept);
    }
}

Face make_face(std::vector<vec3> loop) { return Face{std::move(loop), {}}; }

double slope_tangent(double angle_deg) { return std::tan(angle_deg * kPi / 180.0); }

bool valid_angle(double angle_deg) { return std::isfinite(angle_deg) && angle_deg >= 0.0 && angle_deg < 90.0; }

double clamped_overhang(double overhang) { return std::isfinite(overhang) && overhang > 0.0 ? overhang : 0.0; }

double max_node_time(const Skeleton& sk) {
    double t = 0.0;
    for (const SkelNode& nd : sk.nodes) t = std::max(t, nd.t);
    return t;
}

// Every vertex above the eaves (a ridge or hip junction) at the mean of their heights.
void make_even(std::vector<Face>& faces, double eps) {
    std::map<vec3, int, Vec3Less> ridge;
    for (const Face& f : faces)
        for (const vec3& q : f.outer)
            if (q.z > eps) ridge.emplace(q, 0);
    if (ridge.empty()) return;
    double sum = 0.0;
    for (const auto& [q, unused] : ridge) sum += q.z;
    const double mean = sum / double(ridge.size());
    for (Face& f : faces)
        for (vec3& q : f.outer)
            if (q.z > eps) q.z = mean;
}

// Hip and gable roofs; with holes (clockwise, relative to the footprint's
// origin), the skeleton of the footprint with its holes: a courtyard building
// gets its roof planes rising from the courtyard's edges too.
std::vector<Face> skeleton_roof(const CleanFootprint& fp, const std::vector<std::vector<vec2>>& holes,
                                const RoofParams& params, bool gable, std::vector<RoofPart>* parts) {
    if (!params.use_height && !valid_angle(params.angle_deg)) return {};
    if (params.use_height && !(std::isfinite(params.height) && params.height > 0.0)) return {};
    std::vector<vec2> pts = fp.pts;
    std::vector<int> next;
    for (std::size_t i = 0; i < pts.size(); ++i) next.push_back(int((i + 1) % pts.size()));
    for (std::vector<vec2> h : holes) {
        remove_redundant(h, fp.eps);
        if (h.size() < 3) continue;
        if (pts.size() + h.size() > kMaxVertices) return {};
        const int base = int(pts.size());
        for (std::size_t i = 0; i < h.size(); ++i) {
            pts.push_back(h[i]);
            next.push_back(base + int((i + 1) % h.size()));
        }
    }
    const std::optional<Skeleton> sk = straight_skeleton(pts, next, fp.eps);
    if (!sk) return {};
    double tan_a = slope_tangent(params.angle_deg);
    if (params.use_height) {
        const double t = max_node_time(*sk);
        if (!(t > fp.eps)) return {};
        tan_a = params.height / t;  // the highest ridge at the height
    }
    double hx = clamped_overhang(params.overhang);
    if (params.overhang_on_slope) hx /= std::sqrt(1.0 + tan_a * tan_a);  // x cos(angle)
    const double hy = params.overhang_gable >= 0.0 ? clamped_overhang(params.overhang_gable) : hx;
    const std::size_t n = sk->polygon.size();
    const std::vector<std::optional<GableEnd>> gables =
        gable ? choose_gables(*sk, hy, tan_a, fp.eps) : std::vector<std::optional<GableEnd>>(n);
    std::vector<Face> faces;
    for (std::size_t f = 0; f < n; ++f) {
        if (gables[f]) {
            faces.push_back(make_face({vec3(sk->polygon[f], 0.0), vec3(sk->polygon[std::size_t(sk->next[f])], 0.0),
                                       gables[f]->wall_apex}));
        } else {
            faces.push_back(make_face(sloped_face(*sk, f, hx, hy, tan_a, gables, fp.eps)));
        }
        if (parts) parts->push_back(gables[f] ? RoofPart::GableEnd : RoofPart::Plane);
    }
    remove_straight_vertices(faces, fp.eps);
    if (params.even) make_even(faces, fp.eps);
    return faces;
}

// ---------------------------------------------------------------------------
// Shed and pyramid roofs.

// The line of input edge `index` (taken modulo the vertex count; repeated
// points skipped), with its normal pointing into the footprint.
std::optional<EdgeLine> shed_line(const std::vector<vec2>& raw, int index, const vec2& origin, double eps) {
    const std::size_t n = raw.size();
    const bool ccw = signed_area(raw) > 0.0;
    const std::size_t first = static_cast<std::size_t>(((index % static_cast<long>(n)) + static_cast<long>(n)) %
                                                       static_cast<long>(n));
    for (std::size_t k = 0; k < n; ++k) {
        const vec2 a = raw[(first + k) % n] - origin, b = raw[(first + k + 1) % n] - origin;
        if (glm::distance(a, b) <= eps) continue;
        const vec2 d = glm::normalize(b - a);
        const vec2 nrm = ccw ? vec2(-d.y, d.x) : vec2(d.y, -d.x);
        return EdgeLine{a, d, nrm, glm::dot(nrm, a)};
    }
    return std::nullopt;
}

// The vertical wall between footprint edge a-b and the roof plane above it
// (or below it, where the plane dips under the footprint), facing outwards.
void add_wall(std::vector<Face>& out, const vec2& a, const vec2& b, double ha, double hb, double eps) {
    if (std::abs(ha) <= eps && std::abs(hb) <= eps) return;
    if ((ha > eps && hb < -eps) || (ha < -eps && hb > eps)) {  // the plane crosses the footprint here
        const vec2 q = a + (ha / (ha - hb)) * (b - a);
        add_wall(out, a, q, ha, 0.0, eps);
        add_wall(out, q, b, 0.0, hb, eps);
        return;
    }
    std::vector<vec3> loop =
        without_repeats(std::vector<vec3>{vec3(a, 0.0), vec3(b, 0.0), vec3(b, hb), vec3(a, ha)}, eps);
    if (ha + hb < 0.0) std::reverse(loop.begin(), loop.end());
    if (loop.size() >= 3) out.push_back(make_face(std::move(loop)));
}

// Holes shifted to the footprint's origin, without repeated points,
// clockwise; degenerate ones dropped.
std::vector<std::vector<vec2>> clean_holes(const std::vector<std::vector<vec2>>& holes, const CleanFootprint& fp) {
    std::vector<std::vector<vec2>> out;
    for (const auto& h : holes) {
        if (!all_finite(h)) continue;
        std::vector<vec2> q;
        for (const vec2& p : h) q.push_back(p - fp.origin);
        remove_duplicates(q, fp.eps);
        if (q.size() < 3 || std::abs(signed_area(q)) <= fp.eps * perimeter(q)) continue;
        if (signed_area(q) > 0.0) std::reverse(q.begin(), q.end());
        out.push_back(std::move(q));
    }
    return out;
}

std::vector<Face> shed_roof(const std::vector<vec2>& raw, const CleanFootprint& fp,
                            const std::vector<std::vector<vec2>>& holes, const RoofParams& params,
                            std::vector<RoofPart>* parts) {
    const std::optional<EdgeLine> line = shed_line(raw, params.shed_edge, fp.origin, fp.eps);
    if (!line) return {};
    double tan_a = 0.0;
    if (params.use_height) {
        double far = 0.0;
        for (const vec2& p : fp.pts) far = std::max(far, offset_of(*line, p));
        if (!std::isfinite(params.height) || params.height < 0.0 || far <= fp.eps) return {};
        tan_a = params.height / far;
    } else {
        if (!valid_angle(params.angle_deg)) return {};
        tan_a = slope_tangent(params.angle_deg);
    }
    auto lifted = [&](const std::vector<vec2>& loop) {
        std::vector<vec3> r;
        for (const vec2& p : loop) r.push_back(vec3(p, offset_of(*line, p) * tan_a));
        return r;
    };
    Face top = make_face(lifted(fp.pts));
    for (const auto& h : holes) top.holes.push_back(lifted(h));
    std::vector<Face> faces{std::move(top)};
    if (parts) parts->push_back(RoofPart::Plane);
    auto walls = [&](const std::vector<vec2>& loop, RoofPart part) {
        const std::size_t n = loop.size();
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t before = faces.size();
            const vec2 &a = loop[i], &b = loop[(i + 1) % n];
            add_wall(faces, a, b, offset_of(*line, a) * tan_a, offset_of(*line, b) * tan_a, fp.eps);
            if (parts) parts->resize(parts->size() + (faces.size() - before), part);
        }
    };
    walls(fp.pts, RoofPart::Wall);
    for (const auto& h : holes) walls(h, RoofPart::WallInner);
    return faces;
}

// With holes, the courtyards are cut out of the roof triangles (seen from
// above) and vertical inner walls rise from the holes' edges to the roof,
// as on shed and ridge roofs. (The reference does not say what roofPyramid
// does with holes; a pyramid over a courtyard that covered the courtyard
// would hide it, and a fan to the hole's corners would fold over itself.)
std::vector<Face> pyramid_roof(const CleanFootprint& fp, const std::vector<std::vector<vec2>>& holes,
                               const RoofParams& params, std::vector<RoofPart>* parts) {
    // The apex stands over the mean of the corners; by angle, the first roof
    // triangle rises at the angle (its edge's line is the apex's distance away).
    const std::size_t n = fp.pts.size();
    vec2 c(0.0);
    for (const vec2& p : fp.pts) c += p;
    c /= double(n);
    double height = 0.0;
    if (params.use_height) {
        if (!std::isfinite(params.height) || params.height < 0.0) return {};
        height = params.height;
    } else {
        if (!valid_angle(params.angle_deg)) return {};
        const EdgeLine first = edge_lines(fp.pts)[0];
        height = std::abs(offset_of(first, c)) * slope_tangent(params.angle_deg);
    }
    const vec3 apex(c, height);
    std::vector<Face> faces;
    if (holes.empty()) {
        for (std::size_t i = 0; i < n; ++i) {
            faces.push_back(make_face({vec3(fp.pts[i], 0.0), vec3(fp.pts[(i + 1) % n], 0.0), apex}));
            if (parts) parts->push_back(RoofPart::Plane);
        }
        return faces;
    }
    std::vector<Polygon> cut;
    for (const auto& h : holes) cut.push_back(Polygon{std::vector<vec2>(h.rbegin(), h.rend()), {}});
    // The height of the whole roof above a point: the triangle it lies under.
    auto z_on = [&](const vec2& a, const vec2& b, const vec2& q) {
        const EdgeLine l = edge_lines({a, b, c})[0];
        const double dc = offset_of(l, c);
        return std::abs(dc) > 0.0 ? height * offset_of(l, q) / dc : 0.0;
    };
    for (std::size_t i = 0; i < n; ++i) {
        const vec2 a = fp.pts[i], b = fp.pts[(i + 1) % n];
        for (const Polygon& piece : boolean({Polygon{{a, b, c}, {}}}, cut, BoolOp::Difference)) {
            Face f;
            for (const vec2& q : piece.outer) f.outer.push_back(vec3(q, z_on(a, b, q)));
            for (const auto& h : piece.holes) {
                f.holes.emplace_back();
                for (const vec2& q : h) f.holes.back().push_back(vec3(q, z_on(a, b, q)));
            }
            faces.push_back(std::move(f));
            if (parts) parts->push_back(RoofPart::Plane);
        }
    }
    // Inner walls: per hole edge, per roof triangle it passes under.
    auto z_at = [&](const vec2& q) {
        // The roof height over q: the lowest of the triangles' planes (the
        // pyramid over a convex footprint is the lower envelope of its planes).
        double z = kInf;
        for (std::size_t i = 0; i < n; ++i) {
            const vec2 a = fp.pts[i], b = fp.pts[(i + 1) % n];
            if (cross2(b - a, c - a) <= 0.0) continue;
            if (cross2(c - b, q - b) >= -fp.eps && cross2(a - c, q - c) >= -fp.eps) z = std::min(z, z_on(a, b, q));
        }
        return std::isfinite(z) ? z : 0.0;
    };
    for (const auto& h : holes) {
        for (std::size_t k = 0; k < h.size(); ++k) {
            const vec2 a = h[k], b = h[(k + 1) % h.size()];
            // Split the edge where it crosses the lines from the apex to the corners.
            std::vector<double> cuts{0.0, 1.0};
            for (const vec2& p : fp.pts) {
                const double den = cross2(b - a, p - c);
                if (std::abs(den) <= kParallel) continue;
                const double s = cross2(c - a, p - c) / den;
                if (s > 1e-9 && s < 1.0 - 1e-9) cuts.push_back(s);
            }
            std::sort(cuts.begin(), cuts.end());
            std::vector<vec3> top;
            for (double s : cuts) top.push_back(vec3(a + (b - a) * s, 0.0));
            for (vec3& q : top) q.z = z_at(vec2(q));
            std::vector<vec3> loop{vec3(a, 0.0), vec3(b, 0.0)};
            for (std::size_t q = top.size(); q-- > 0;) loop.push_back(top[q]);
            loop = without_repeats(loop, fp.eps);
            if (loop.size() < 3) continue;
            faces.push_back(make_face(std::move(loop)));
            if (parts) parts->push_back(RoofPart::WallInner);
        }
    }
    return faces;
}

// Ridge roofs: two planes meeting in one ridge along ridge_dir, halfway
// across the footprint, each rising from the footprint's far side at the
// angle; the footprint's outline is lifted onto them, and vertical walls
// close the gap between outline and planes. An overhang grows the planes'
// outline edge by edge (the eave sides by the eave overhang, the sides
// across the ridge by the gable overhang) while the walls stay on the footprint.
std::vector<Face> ridge_roof(const CleanFootprint& fp, const std::vector<std::vector<vec2>>& holes,
                             const RoofParams& params, std::vector<RoofPart>* parts) {
    vec2 u = params.ridge_dir;
    if (!(glm::length(u) > 1e-12) || !all_finite({u})) u = vec2(1.0, 0.0);
    u = glm::normalize(u);
    const vec2 w(-u.y, u.x);
    double wmin = kInf, wmax = -kInf;
    for (const vec2& p : fp.pts) wmin = std::min(wmin, glm::dot(p, w)), wmax = std::max(wmax, glm::dot(p, w));
    const double half = 0.5 * (wmax - wmin), wmid = 0.5 * (wmax + wmin);
    if (!(half > fp.eps)) return {};
    double tan_a = 0.0;
    if (params.use_height) {
        if (!(std::isfinite(params.height) && params.height > 0.0)) return {};
        tan_a = params.height / half;
    } else {
        if (!valid_angle(params.angle_deg)) return {};
        tan_a = slope_tangent(params.angle_deg);
    }
    auto z_at = [&](const vec2& p) {
        const double s = glm::dot(p, w);
        return tan_a * std::min(s - wmin, wmax - s);
    };
    // The planes' outline, grown by the overhangs.
    double hx = clamped_overhang(params.overhang);
    if (params.overhang_on_slope) hx /= std::sqrt(1.0 + tan_a * tan_a);
    const double hy = params.overhang_gable >= 0.0 ? clamped_overhang(params.overhang_gable) : hx;
    std::vector<vec2> grown = fp.pts;
    if (hx > 0.0 || hy > 0.0) {
        const std::vector<EdgeLine> lines = edge_lines(fp.pts);
        const std::size_t n = lines.size();
        std::vector<double> push(n);
        for (std::size_t i = 0; i < n; ++i)
            push[i] = std::abs(glm::dot(lines[i].n, w)) * hx + std::abs(glm::dot(lines[i].n, u)) * hy;
        for (std::size_t i = 0; i < n; ++i) {
            const EdgeLine& a = lines[(i + n - 1) % n];
            const EdgeLine& b = lines[i];
            const double det = cross2(a.n, b.n);
            const double ka = a.c - push[(i + n - 1) % n], kb = b.c - push[i];
            grown[i] = std::abs(det) <= kParallel ? fp.pts[i] - a.n * push[i]
                                                  : vec2((ka * b.n.y - kb * a.n.y) / det, (a.n.x * kb - b.n.x * ka) / det);
        }
    }
    Polygon outline{grown, holes};
    const double big = 4.0 * (glm::length(fp.eps / kRelEps * vec2(1.0)) + hx + hy) + 1.0;
    auto half_plane = [&](double s0, double s1) {
        // The band s0 <= dot(p, w) <= s1, long along u.
        return Polygon{{u * -big + w * s0, u * big + w * s0, u * big + w * s1, u * -big + w * s1}, {}};
    };
    std::vector<Face> faces;
    for (const auto& band : {half_plane(wmid - big, wmid), half_plane(wmid, wmid + big)}) {
        for (const Polygon& piece : boolean({outline}, {band}, BoolOp::Intersection)) {
            Face f;
            for (const vec2& p : piece.outer) f.outer.push_back(vec3(p, z_at(p)));
            for (const auto& h : piece.holes) {
                f.holes.emplace_back();
                for (const vec2& p : h) f.holes.back().push_back(vec3(p, z_at(p)));
            }
            faces.push_back(std::move(f));
            if (parts) parts->push_back(RoofPart::Plane);
        }
    }
    // Walls: a, b, then the roof above them back to a (through the ridge where the edge crosses it).
    auto walls = [&](const std::vector<vec2>& loop, RoofPart part) {
        const std::size_t n = loop.size();
        for (std::size_t i = 0; i < n; ++i) {
            const vec2 &a = loop[i], &b = loop[(i + 1) % n];
            std::vector<vec3> q{vec3(a, 0.0), vec3(b, 0.0), vec3(b, z_at(b))};
            const double sa = glm::dot(a, w) - wmid, sb = glm::dot(b, w) - wmid;
            if ((sa < 0.0 && sb > 0.0) || (sa > 0.0 && sb < 0.0)) {
                const vec2 c = a + (b - a) * (sa / (sa - sb));
                q.push_back(vec3(c, z_at(c)));
            }
            q.push_back(vec3(a, z_at(a)));
            std::vector<vec3> loop3 = without_repeats(q, fp.eps);
            if (loop3.size() < 3 || glm::length(glm::cross(loop3[1] - loop3[0], loop3[2] - loop3[0])) <= fp.eps * fp.eps)
                continue;
            bool flat = true;
            for (const vec3& p : loop3) flat = flat && std::abs(p.z) <= fp.eps;
            if (flat) continue;
            faces.push_back(make_face(std::move(loop3)));
            if (parts) parts->push_back(part);
        }
    };
    walls(fp.pts, RoofPart::Wall);
    for (const auto& h : holes) walls(h, RoofPart::WallInner);
    return faces;
}

// Quantized positions: the faces of a roof meet in points computed along
// different paths (the skeleton, the booleans, the bottom given as input).
struct PointKey {
    long long x, y, z;
    bool operator<(const PointKey& o) const { return std::tie(x, y, z) < std::tie(o.x, o.y, o.z); }
    bool operator==(const PointKey& o) const { return x == o.x && y == o.y && z == o.z; }
};

}  // namespace

std::vector<std::vector<RoofEdge>> classify_roof_edges(const std::vector<Face>& faces, const std::vector<bool>& plane) {
    std::vector<std::vector<RoofEdge>> out(faces.size());
    double size = 0.0;
    for (const Face& f : faces)
        for (const vec3& q : f.outer) size = std::max({size, std::abs(q.x), std::abs(q.y), std::abs(q.z)});
    const double grid = std::max(size, 1.0) * 1e-7;
    auto key = [&](const vec3& q) {
        return PointKey{std::llround(q.x / grid), std::llround(q.y / grid), std::llround(q.z / grid)};
    };
    using EdgeKey = std::pair<PointKey, PointKey>;
    auto edge_key = [&](const vec3& a, const vec3& b) {
        PointKey ka = key(a), kb = key(b);
        return kb < ka ? EdgeKey{kb, ka} : EdgeKey{ka, kb};
    };
    auto loops_of = [](const Face& f) {
        std::vector<const std::vector<vec3>*> l{&f.outer};
        for (const auto& h : f.holes) l.push_back(&h);
        return l;
    };
    // Which roof planes have each edge.
    std::map<EdgeKey, std::vector<std::size_t>> planes_of;
    for (std::size_t i = 0; i < faces.size(); ++i) {
        if (!plane[i]) continue;
        for (const auto* loop : loops_of(faces[i]))
            for (std::size_t k = 0; k < loop->size(); ++k)
                planes_of[edge_key((*loop)[k], (*loop)[(k + 1) % loop->size()])].push_back(i);
    }
    const double tol = grid * 10.0;
    std::map<EdgeKey, RoofEdge> cls;
    std::map<PointKey, bool> on_eave;
    // Eaves and valleys first; hips need the eaves' ends.
    for (const auto& [ek, fs] : planes_of) {
        const std::size_t f0 = fs[0];
        // Recover the edge's points from the first face that has it.
        vec3 a(0.0), b(0.0);
        for (const auto* loop : loops_of(faces[f0]))
            for (std::size_t k = 0; k < loop->size(); ++k)
                if (edge_key((*loop)[k], (*loop)[(k + 1) % loop->size()]) == ek) a = (*loop)[k], b = (*loop)[(k + 1) % loop->size()];
        if (fs.size() == 1) {
            double zmin = kInf;
            for (const vec3& q : faces[f0].outer) zmin = std::min(zmin, q.z);
            const bool eave = std::abs(a.z - b.z) <= tol && std::min(a.z, b.z) <= zmin + tol;
            cls[ek] = eave ? RoofEdge::Eave : RoofEdge::None;
            if (eave) on_eave[ek.first] = on_eave[ek.second] = true;
            continue;
        }
        // Concave when the other plane rises above this one's plane.
        const vec3 na = normal(faces[f0].outer);
        const Face& other = faces[fs[1]];
        double above = 0.0;
        for (const vec3& q : other.outer) {
            const double s = glm::dot(q - a, na);
            if (std::abs(s) > std::abs(above)) above = s;
        }
        cls[ek] = above > tol ? RoofEdge::Valley : RoofEdge::Ridge;
    }
    for (auto& [ek, c] : cls)
        if (c == RoofEdge::Ridge && planes_of[ek].size() > 1 && (on_eave.count(ek.first) || on_eave.count(ek.second)))
            c = RoofEdge::Hip;
    for (std::size_t i = 0; i < faces.size(); ++i) {
        for (const auto* loop : loops_of(faces[i]))
            for (std::size_t k = 0; k < loop->size(); ++k) {
                auto it = cls.find(edge_key((*loop)[k], (*loop)[(k + 1) % loop->size()]));
                RoofEdge c = it == cls.end() ? RoofEdge::None : it->second;
                if (!plane[i] && c != RoofEdge::Eave) c = RoofEdge::None;
                out[i].push_back(c);
            }
    }
    return out;
}

RoofMesh build_roof_mesh(const std::vector<vec2>& footprint, const std::vector<std::vector<vec2>>& holes,
                         const RoofParams& params, std::string* why) {
    RoofMesh out;
    std::string reason;
    const std::optional<CleanFootprint> fp = clean_footprint(footprint, reason);
    if (!fp) {
        if (why) *why = reason;
        return out;
    }
    const std::vector<std::vector<vec2>> hs = clean_holes(holes, *fp);
    std::vector<Face> faces;
    std::vector<RoofPart> parts;
    switch (params.kind) {
        case RoofKind::Hip: faces = skeleton_roof(*fp, hs, params, false, &parts); break;
        case RoofKind::Gable: faces = skeleton_roof(*fp, hs, params, true, &parts); break;
        case RoofKind::Shed: faces = shed_roof(footprint, *fp, hs, params, &parts); break;
        case RoofKind::Pyramid: faces = pyramid_roof(*fp, hs, params, &parts); break;
        case RoofKind::Ridge: faces = ridge_roof(*fp, hs, params, &parts); break;
    }
    if (faces.empty()) {
        if (why)
            *why = "no roof fits the footprint with these parameters (an angle of 0 or 90 degrees or more, a "
                   "negative height, or a footprint the skeleton cannot resolve)";
        return out;
    }
    const vec3 shift(fp->origin, 0.0);
    for (Face& f : faces) {
        for (vec3& q : f.outer) q += shift;
        for (auto& h : f.holes)
            for (vec3& q : h) q += shift;
    }
    // The bottom, as given, turned over from its first vertex.
    auto turned = [](const std::vector<vec2>& loop) {
        std::vector<vec3> r;
        for (std::size_t k = 0; k < loop.size(); ++k) r.push_back(vec3(loop[k == 0 ? 0 : loop.size() - k], 0.0));
        return r;
    };
    Face bottom = make_face(turned(footprint));
    for (const auto& h : holes) bottom.holes.push_back(turned(h));
    out.faces.push_back(std::move(bottom));
    out.parts.push_back(RoofPart::Bottom);
    for (std::size_t i = 0; i < faces.size(); ++i) {
        out.faces.push_back(std::move(faces[i]));
        out.parts.push_back(parts[i]);
    }
    std::vector<bool> plane;
    for (RoofPart p : out.parts) plane.push_back(p == RoofPart::Plane);
    out.edges = classify_roof_edges(out.faces, plane);
    return out;
}

std::vector<Face> build_roof(const std::vector<vec2>& footprint, const RoofParams& params, std::string* why) {
    RoofMesh m = build_roof_mesh(footprint, {}, params, why);
    if (m.faces.empty()) return {};
    m.faces.erase(m.faces.begin());  // the bottom
    return std::move(m.faces);
}

}  // namespace proclod::geometry
