// 2D polygon booleans on top of Clipper (Vatti's clipping algorithm), and
// the largest inner axis-aligned rectangle (maximal rectangle in a raster,
// by the histogram-stack method, refined by bisection on each side).
#include "geometry/boolean2d.hpp"

#include <polyclipping/clipper.hpp>

#include <algorithm>
#include <cmath>
#include <memory>

namespace proclod::geometry {

namespace {

constexpr double kScale = 1e6;

ClipperLib::Path to_path(const Loop& l) {
    ClipperLib::Path p;
    p.reserve(l.size());
    for (const vec2& v : l)
        p.emplace_back(ClipperLib::cInt(std::llround(v.x * kScale)), ClipperLib::cInt(std::llround(v.y * kScale)));
    return p;
}

Loop to_loop(const ClipperLib::Path& p) {
    Loop l;
    l.reserve(p.size());
    for (const auto& q : p) l.emplace_back(double(q.X) / kScale, double(q.Y) / kScale);
    return l;
}

// Within Clipper's integer range once scaled (and NaN-free): a polygon with a
// loop outside it is left out rather than overflowing the conversion.
bool in_range(const Loop& l) {
    return std::all_of(l.begin(), l.end(), [](const vec2& v) { return std::fabs(v.x) < 1e9 && std::fabs(v.y) < 1e9; });
}

ClipperLib::Paths to_paths(const std::vector<Polygon>& ps) {
    ClipperLib::Paths out;
    for (const Polygon& p : ps) {
        if (p.outer.size() < 3 || !in_range(p.outer) ||
            !std::all_of(p.holes.begin(), p.holes.end(), [](const Loop& h) { return in_range(h); }))
            continue;
        out.push_back(to_path(p.outer));
        for (const Loop& h : p.holes)
            if (h.size() >= 3) out.push_back(to_path(h));
    }
    return out;
}

void collect(const ClipperLib::PolyNode* node, std::vector<Polygon>& out) {
    for (const ClipperLib::PolyNode* child : node->Childs) {
        // Children of the root (and of holes) are outer loops.
        Polygon p;
        p.outer = to_loop(child->Contour);
        if (!ClipperLib::Orientation(child->Contour)) std::reverse(p.outer.begin(), p.outer.end());
        for (const ClipperLib::PolyNode* hole : child->Childs) {
            Loop h = to_loop(hole->Contour);
            if (ClipperLib::Orientation(hole->Contour)) std::reverse(h.begin(), h.end());
            p.holes.push_back(std::move(h));
            collect(hole, out);  // islands inside holes
        }
        out.push_back(std::move(p));
    }
}

double signed_area_2d(const Loop& l) {
    double a = 0.0;
    for (std::size_t i = 1; i + 1 < l.size(); ++i) a += (l[i].x - l[0].x) * (l[i + 1].y - l[0].y) - (l[i + 1].x - l[0].x) * (l[i].y - l[0].y);
    return 0.5 * a;
}

}  // namespace

std::vector<Polygon> boolean(const std::vector<Polygon>& a, const std::vector<Polygon>& b, BoolOp op) {
    ClipperLib::Clipper c;
    c.AddPaths(to_paths(a), ClipperLib::ptSubject, true);
    c.AddPaths(to_paths(b), ClipperLib::ptClip, true);
    ClipperLib::PolyTree tree;
    ClipperLib::ClipType ct = op == BoolOp::Intersection ? ClipperLib::ctIntersection
                              : op == BoolOp::Union      ? ClipperLib::ctUnion
                                                         : ClipperLib::ctDifference;
    // Union merges overlapping inputs (non-zero); the other operations read
    // each side's loops even-odd, so holes need no particular winding.
    ClipperLib::PolyFillType fill = op == BoolOp::Union ? ClipperLib::pftNonZero : ClipperLib::pftEvenOdd;
    std::size_t n = 0;
    for (const auto* side : {&a, &b})
        for (const Polygon& p : *side) {
            n += p.outer.size();
            for (const Loop& h : p.holes) n += h.size();
        }
    if (n > 4096) {
        // Large inputs: paths first, then the tree from them (building the
        // tree while clipping is quadratic in the outputs, see minus_shapes).
        ClipperLib::Paths paths;
        c.Execute(ct, paths, fill, fill);
        ClipperLib::Clipper c2;
        c2.AddPaths(paths, ClipperLib::ptSubject, true);
        c2.Execute(ClipperLib::ctUnion, tree, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    } else {
        c.Execute(ct, tree, fill, fill);
    }
    std::vector<Polygon> out;
    collect(&tree, out);
    return out;
}

double area(const std::vector<Polygon>& ps) {
    double t = 0.0;
    for (const Polygon& p : ps) {
        if (!in_range(p.outer)) continue;
        t += std::fabs(ClipperLib::Area(to_path(p.outer)));
        for (const Loop& h : p.holes)
            if (in_range(h)) t -= std::fabs(ClipperLib::Area(to_path(h)));
    }
    return t / (kScale * kScale);
}

// ---- per-edge insets -------------------------------------------------------------

namespace {

double cross2(vec2 a, vec2 b) { return a.x * b.y - a.y * b.x; }

/// One loop edge with its inward normal and distance.
struct InsetEdge {
    vec2 a, b, u, n;
    double d = 0.0;
    int prev = -1, next = -1;  ///< neighbour edges in the same loop
};

/// Where edge e's moved line meets neighbour o's at vertex v (e follows o when
/// `o_before`): the mitre, the neighbour's own line when it stays and the
/// corner is convex, else the perpendicular foot.
vec2 corner(const InsetEdge& e, const InsetEdge& o, vec2 v, bool o_before) {
    const vec2 perp = v + e.n * e.d;
    // Turn at v: left (convex for the inward side) when > 0.
    const double turn = o_before ? cross2(o.u, e.u) : cross2(e.u, o.u);
    // Nearly straight on: the lines meet far away (a hairpin, nearly turning
    // back, keeps its mitre: the strip then ends on the bisector).
    if (std::fabs(turn) < 0.1 && glm::dot(e.u, o.u) > 0.0) return perp;
    const double dov = std::max(o.d, 0.0);
    if (dov <= 0.0 && turn < 0.0) return perp;
    // Solve dot(x, e.n) = e.d, dot(x, o.n) = dov (x relative to v).
    const double det = e.n.x * o.n.y - e.n.y * o.n.x;
    if (std::fabs(det) < 1e-12) return perp;
    vec2 x((e.d * o.n.y - e.n.y * dov) / det, (e.n.x * dov - e.d * o.n.x) / det);
    // A reflex mitre between very different distances runs off: cut it.
    if (turn < 0.0 && glm::length(x) > 4.0 * std::max(e.d, dov)) return perp;
    return v + x;
}

/// The strip shape of edge e: a trapezoid (a, b, b', a') or, turned inside
/// out, the triangle of its end lines.
Loop strip_shape(const InsetEdge& e, const std::vector<InsetEdge>& edges) {
    vec2 a2 = corner(e, edges[std::size_t(e.prev)], e.a, true);
    vec2 b2 = corner(e, edges[std::size_t(e.next)], e.b, false);
    if (glm::dot(b2 - a2, e.u) > 1e-12) return {e.a, e.b, b2, a2};
    // The end lines a -> a2 and b -> b2 meet at the apex.
    vec2 da = a2 - e.a, db = b2 - e.b;
    double den = cross2(da, db);
    vec2 apex = 0.5 * (a2 + b2);
    if (std::fabs(den) > 1e-15) {
        double t = cross2(e.b - e.a, db) / den;
        if (t > 0.0 && t < 1e6) apex = e.a + da * t;
    }
    return {e.a, e.b, apex};
}

double orient(vec2 a, vec2 b, vec2 c) { return cross2(b - a, c - a); }

/// Whether point q is strictly inside the convex counter-clockwise loop c.
bool strictly_inside(const Loop& c, vec2 q, double eps) {
    for (std::size_t i = 0; i < c.size(); ++i) {
        const vec2 a = c[i], b = c[(i + 1) % c.size()];
        const double len = glm::length(b - a);
        if (len <= 0.0) continue;
        if (orient(a, b, q) / len <= eps) return false;
    }
    return true;
}

/// Whether segment (p, q) enters the interior of the convex loop c.
bool enters(const Loop& c, vec2 p, vec2 q, double eps) {
    if (strictly_inside(c, p, eps) || strictly_inside(c, q, eps) || strictly_inside(c, 0.5 * (p + q), eps)) return true;
    const double lpq = glm::length(q - p);
    if (lpq <= 0.0) return false;
    for (std::size_t i = 0; i < c.size(); ++i) {
        const vec2 a = c[i], b = c[(i + 1) % c.size()];
        const double lab = glm::length(b - a);
        if (lab <= 0.0) continue;
        const double o1 = orient(a, b, p) / lab, o2 = orient(a, b, q) / lab;
        const double o3 = orient(p, q, a) / lpq, o4 = orient(p, q, b) / lpq;
        if (((o1 > eps && o2 < -eps) || (o1 < -eps && o2 > eps)) && ((o3 > eps && o4 < -eps) || (o3 < -eps && o4 > eps)))
            return true;
    }
    return false;
}

/// Whether two convex loops overlap by more than touching (separating axes).
bool convex_overlap(const Loop& a, const Loop& b, double eps) {
    for (const Loop* l : {&a, &b}) {
        for (std::size_t i = 0; i < l->size(); ++i) {
            const vec2 e = (*l)[(i + 1) % l->size()] - (*l)[i];
            const double len = glm::length(e);
            if (len <= 0.0) continue;
            const vec2 n(-e.y / len, e.x / len);
            double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
            for (const vec2& p : a) {
                amin = std::min(amin, glm::dot(p, n));
                amax = std::max(amax, glm::dot(p, n));
            }
            for (const vec2& p : b) {
                bmin = std::min(bmin, glm::dot(p, n));
                bmax = std::max(bmax, glm::dot(p, n));
            }
            if (amax <= bmin + eps || bmax <= amin + eps) return false;
        }
    }
    return true;
}

struct Bounds2 {
    vec2 lo{1e300}, hi{-1e300};
    void add(vec2 p) { lo = glm::min(lo, p); hi = glm::max(hi, p); }
    bool overlaps(const Bounds2& o, double eps) const {
        return lo.x < o.hi.x - eps && o.lo.x < hi.x - eps && lo.y < o.hi.y - eps && o.lo.y < hi.y - eps;
    }
};

Bounds2 bounds_of(const Loop& l) {
    Bounds2 b;
    for (const vec2& p : l) b.add(p);
    return b;
}

/// A uniform grid of the polygon's edges, so that a strip finds the edges
/// near it without visiting all of them (lots with many corners).
struct EdgeGrid {
    Bounds2 box;
    double cell = 1.0;
    int nx = 1, ny = 1;
    std::vector<std::vector<int>> cells;
    mutable std::vector<int> stamp;
    mutable int now = 0;

    EdgeGrid(const std::vector<InsetEdge>& edges, const Bounds2& b) : box(b) {
        const vec2 size = glm::max(b.hi - b.lo, vec2(1e-9));
        const double n = double(edges.size());
        cell = std::max(std::sqrt(size.x * size.y / n) * 2.0, std::max(size.x, size.y) / 1024.0);
        nx = std::clamp(int(size.x / cell) + 1, 1, 1024);
        ny = std::clamp(int(size.y / cell) + 1, 1, 1024);
        cells.resize(std::size_t(nx) * std::size_t(ny));
        stamp.assign(edges.size(), 0);
        for (std::size_t k = 0; k < edges.size(); ++k) {
            Bounds2 eb;
            eb.add(edges[k].a);
            eb.add(edges[k].b);
            visit(eb, [&](std::vector<int>& c) { c.push_back(int(k)); });
        }
    }
    template <class F>
    void visit(const Bounds2& q, F&& f) {
        int x0 = std::clamp(int((q.lo.x - box.lo.x) / cell), 0, nx - 1), x1 = std::clamp(int((q.hi.x - box.lo.x) / cell), 0, nx - 1);
        int y0 = std::clamp(int((q.lo.y - box.lo.y) / cell), 0, ny - 1), y1 = std::clamp(int((q.hi.y - box.lo.y) / cell), 0, ny - 1);
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) f(cells[std::size_t(y) * std::size_t(nx) + std::size_t(x)]);
    }
    /// Calls f(k) once for each edge whose cells the box touches.
    template <class F>
    void near(const Bounds2& q, F&& f) {
        ++now;
        visit(q, [&](std::vector<int>& c) {
            for (int k : c)
                if (stamp[std::size_t(k)] != now) {
                    stamp[std::size_t(k)] = now;
                    f(k);
                }
        });
    }
};

/// The polygon cut into tiles by a quadtree, so that a strip is clipped to
/// the few tiles near it rather than to the whole polygon (lots with many
/// corners: the cost is O(n log n) once, then small per strip).
struct TileTree {
    struct Node {
        Bounds2 box;
        std::vector<Polygon> piece;
        int child[4] = {-1, -1, -1, -1};
    };
    std::vector<Node> nodes;

    static std::size_t vertices(const std::vector<Polygon>& ps) {
        std::size_t n = 0;
        for (const Polygon& p : ps) {
            n += p.outer.size();
            for (const Loop& h : p.holes) n += h.size();
        }
        return n;
    }
    TileTree(const Polygon& p, const Bounds2& box) { build({p}, box, 0); }
    int build(std::vector<Polygon> piece, const Bounds2& box, int depth) {
        const int id = int(nodes.size());
        nodes.push_back(Node{box, {}, {-1, -1, -1, -1}});
        if (vertices(piece) <= 256 || depth >= 10) {
            nodes[std::size_t(id)].piece = std::move(piece);
            return id;
        }
        const vec2 mid = 0.5 * (box.lo + box.hi);
        for (int q = 0; q < 4; ++q) {
            Bounds2 b;
            b.lo = vec2(q & 1 ? mid.x : box.lo.x, q & 2 ? mid.y : box.lo.y);
            b.hi = vec2(q & 1 ? box.hi.x : mid.x, q & 2 ? box.hi.y : mid.y);
            std::vector<Polygon> sub = boolean(piece, {rectangle(b.lo, b.hi)}, BoolOp::Intersection);
            const int c = sub.empty() ? -1 : build(std::move(sub), b, depth + 1);
            nodes[std::size_t(id)].child[q] = c;
        }
        return id;
    }
    /// The tiles' pieces that the box touches.
    void near(const Bounds2& q, std::vector<Polygon>& out, int id = 0) const {
        const Node& n = nodes[std::size_t(id)];
        if (!(n.box.lo.x <= q.hi.x && q.lo.x <= n.box.hi.x && n.box.lo.y <= q.hi.y && q.lo.y <= n.box.hi.y)) return;
        bool leaf = true;
        for (int c : n.child)
            if (c >= 0) {
                leaf = false;
                near(q, out, c);
            }
        if (leaf) out.insert(out.end(), n.piece.begin(), n.piece.end());
    }
};

/// The loops of p with the outer counter-clockwise and holes clockwise, as edges.
std::vector<InsetEdge> inset_edge_list(const Polygon& p, const std::vector<double>& dist, Bounds2& box) {
    std::vector<InsetEdge> edges;
    auto add_loop = [&](Loop l, bool hole) {
        if (l.size() < 3) return;
        const bool ccw = signed_area_2d(l) > 0.0;
        if (ccw == hole) std::reverse(l.begin(), l.end());
        const int first = int(edges.size()), n = int(l.size());
        for (int i = 0; i < n; ++i) {
            InsetEdge e;
            e.a = l[std::size_t(i)];
            e.b = l[std::size_t((i + 1) % n)];
            const vec2 d = e.b - e.a;
            const double len = glm::length(d);
            e.u = len > 0.0 ? d / len : vec2(1, 0);
            e.n = vec2(-e.u.y, e.u.x);
            e.prev = first + (i + n - 1) % n;
            e.next = first + (i + 1) % n;
            box.add(e.a);
            edges.push_back(e);
        }
    };
    add_loop(p.outer, false);
    for (const Loop& h : p.holes) add_loop(h, true);
    // Edge numbers follow the input's loops; a reversed loop keeps them by
    // position only, so distances are read in the input's order.
    const double extent = glm::length(box.hi - box.lo);
    for (std::size_t k = 0; k < edges.size(); ++k) {
        double d = k < dist.size() && std::isfinite(dist[k]) ? dist[k] : 0.0;
        edges[k].d = std::clamp(d, 0.0, extent);
    }
    return edges;
}

std::vector<Loop> all_strip_shapes(const std::vector<InsetEdge>& edges) {
    std::vector<Loop> shapes(edges.size());
    for (std::size_t k = 0; k < edges.size(); ++k)
        if (edges[k].d > 0.0 && glm::length(edges[k].b - edges[k].a) > 0.0) shapes[k] = strip_shape(edges[k], edges);
    return shapes;
}

/// The union of paths [lo, hi) (non-zero), as paths: halves first, so that
/// the contours Clipper joins grow with the group, not with every shape
/// (a union of thousands of touching strips in one pass is quadratic).
ClipperLib::Paths union_paths(const ClipperLib::Paths& in, std::size_t lo, std::size_t hi) {
    ClipperLib::Clipper c;
    if (hi - lo <= 64) {
        for (std::size_t i = lo; i < hi; ++i) c.AddPath(in[i], ClipperLib::ptSubject, true);
    } else {
        const std::size_t mid = lo + (hi - lo) / 2;
        c.AddPaths(union_paths(in, lo, mid), ClipperLib::ptSubject, true);
        c.AddPaths(union_paths(in, mid, hi), ClipperLib::ptSubject, true);
    }
    ClipperLib::Paths out;
    c.Execute(ClipperLib::ctUnion, out, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    return out;
}

/// polygon minus the union of the shapes (read non-zero: they are counter-clockwise).
std::vector<Polygon> minus_shapes(const std::vector<Polygon>& subject, const std::vector<Loop>& shapes) {
    ClipperLib::Clipper c;
    c.AddPaths(to_paths(subject), ClipperLib::ptSubject, true);
    ClipperLib::Paths clip;
    for (const Loop& l : shapes)
        if (l.size() >= 3 && in_range(l)) {
            ClipperLib::Path path = to_path(l);
            if (!ClipperLib::Orientation(path)) std::reverse(path.begin(), path.end());
            clip.push_back(std::move(path));
        }
    if (clip.size() > 64) clip = union_paths(clip, 0, clip.size());
    c.AddPaths(clip, ClipperLib::ptClip, true);
    // Paths first, then the polygon tree from them: building the tree while
    // clipping costs O(outputs^2) when many shapes touch (Clipper's
    // FixupFirstLefts), the second pass over the few result paths does not.
    ClipperLib::Paths paths;
    c.Execute(ClipperLib::ctDifference, paths, ClipperLib::pftEvenOdd, ClipperLib::pftNonZero);
    ClipperLib::Clipper c2;
    c2.AddPaths(paths, ClipperLib::ptSubject, true);
    ClipperLib::PolyTree tree;
    c2.Execute(ClipperLib::ctUnion, tree, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    std::vector<Polygon> out;
    collect(&tree, out);
    return out;
}

}  // namespace

EdgeInset inset_edges(const Polygon& p, const std::vector<double>& dist, const std::vector<char>& want) {
    EdgeInset r;
    Bounds2 box;
    std::vector<InsetEdge> edges = inset_edge_list(p, dist, box);
    const std::vector<Loop> shapes = all_strip_shapes(edges);
    r.strips.resize(edges.size());
    const std::vector<Polygon> whole{p};
    r.remainder = minus_shapes(whole, shapes);
    // Strips asked for, by priority: larger distance first, then edge number.
    std::vector<int> order;
    for (std::size_t k = 0; k < edges.size(); ++k)
        if (k < want.size() && want[k] && shapes[k].size() >= 3) order.push_back(int(k));
    if (order.empty()) return r;
    std::vector<int> rank(edges.size(), 0);
    {
        std::vector<int> all;
        for (std::size_t k = 0; k < edges.size(); ++k)
            if (shapes[k].size() >= 3) all.push_back(int(k));
        std::stable_sort(all.begin(), all.end(), [&](int x, int y) { return edges[std::size_t(x)].d > edges[std::size_t(y)].d; });
        for (std::size_t i = 0; i < all.size(); ++i) rank[std::size_t(all[i])] = int(i) + 1;
    }
    const double eps = 1e-7 * std::max(1.0, glm::length(box.hi - box.lo));
    EdgeGrid grid(edges, box);
    std::vector<Bounds2> sb(edges.size());
    for (std::size_t k = 0; k < edges.size(); ++k)
        if (shapes[k].size() >= 3) sb[k] = bounds_of(shapes[k]);
    // Shapes indexed by their own boxes for the overlap search.
    std::vector<InsetEdge> shape_boxes;  // reuse EdgeGrid on box diagonals
    for (std::size_t k = 0; k < edges.size(); ++k) {
        InsetEdge e;
        e.a = shapes[k].size() >= 3 ? sb[k].lo : vec2(box.lo);
        e.b = shapes[k].size() >= 3 ? sb[k].hi : vec2(box.lo);
        shape_boxes.push_back(e);
    }
    Bounds2 all_box = box;
    for (std::size_t k = 0; k < edges.size(); ++k)
        if (shapes[k].size() >= 3) { all_box.add(sb[k].lo); all_box.add(sb[k].hi); }
    EdgeGrid shape_grid(shape_boxes, all_box);
    std::unique_ptr<TileTree> tiles;  // made when a strip of a large polygon needs it
    for (int k : order) {
        const Loop& q = shapes[std::size_t(k)];
        // Clip to the polygon only when one of its edges reaches inside the strip.
        bool inside = true;
        grid.near(sb[std::size_t(k)], [&](int j) {
            if (!inside || j == k) return;
            if (enters(q, edges[std::size_t(j)].a, edges[std::size_t(j)].b, eps)) inside = false;
        });
        std::vector<Polygon> strip{Polygon{q, {}}};
        if (!inside) {
            if (edges.size() <= 256) {
                strip = boolean(strip, whole, BoolOp::Intersection);
            } else {
                if (!tiles) tiles = std::make_unique<TileTree>(p, box);
                std::vector<Polygon> local;
                tiles->near(sb[std::size_t(k)], local);
                strip = boolean(strip, local, BoolOp::Intersection);
            }
        }
        // Strips of higher priority that overlap take their part.
        std::vector<Loop> over;
        const InsetEdge& e = edges[std::size_t(k)];
        shape_grid.near(sb[std::size_t(k)], [&](int j) {
            if (j == k || shapes[std::size_t(j)].size() < 3 || rank[std::size_t(j)] > rank[std::size_t(k)]) return;
            if (!sb[std::size_t(j)].overlaps(sb[std::size_t(k)], eps)) return;
            // Neighbouring trapezoids share their end line and do not overlap.
            const bool neighbour = j == e.prev || j == e.next;
            if (neighbour && shapes[std::size_t(j)].size() == 4 && q.size() == 4) return;
            if (!convex_overlap(q, shapes[std::size_t(j)], eps)) return;
            over.push_back(shapes[std::size_t(j)]);
        });
        if (!over.empty()) strip = minus_shapes(strip, over);
        r.strips[std::size_t(k)] = std::move(strip);
    }
    return r;
}

double inset_edges_remainder_area(const Polygon& p, const std::vector<double>& dist) {
    Bounds2 box;
    std::vector<InsetEdge> edges = inset_edge_list(p, dist, box);
    return area(minus_shapes({p}, all_strip_shapes(edges)));
}

Polygon rectangle(vec2 lo, vec2 hi) { return Polygon{{lo, vec2(hi.x, lo.y), hi, vec2(lo.x, hi.y)}, {}}; }

static bool rect_inside(const std::vector<Polygon>& ps, vec2 lo, vec2 hi) {
    if (hi.x - lo.x <= 0 || hi.y - lo.y <= 0) return false;
    double want = (hi.x - lo.x) * (hi.y - lo.y);
    double got = area(boolean({rectangle(lo, hi)}, ps, BoolOp::Intersection));
    return got >= want * (1.0 - 1e-6) - 1e-9;
}

/// The crossings of the polygons' edges with the line y = `y`, sorted: a point
/// (x, y) is inside (even-odd, holes included) when an odd number of them lie
/// right of x. One line serves
/// every cell of a raster row, so the raster costs O(rows * edges), not
/// O(cells * edges).
struct RowCrossings {
    std::vector<double> xs;

    RowCrossings(const std::vector<Polygon>& ps, double y) {
        auto add = [&](const Loop& l) {
            for (std::size_t i = 0, j = l.size() - 1; i < l.size(); j = i++) {
                const vec2 &a = l[i], &b = l[j];
                if ((a.y > y) != (b.y > y)) xs.push_back((b.x - a.x) * (y - a.y) / (b.y - a.y) + a.x);
            }
        };
        for (const Polygon& p : ps) {
            if (p.outer.size() >= 3) add(p.outer);
            for (const Loop& h : p.holes)
                if (h.size() >= 3) add(h);
        }
        std::sort(xs.begin(), xs.end());
    }
    bool inside(double x) const {
        return (xs.end() - std::upper_bound(xs.begin(), xs.end(), x)) % 2 == 1;
    }
};

void largest_inner_rectangle(const std::vector<Polygon>& ps, vec2& lo, vec2& hi) {
    lo = hi = vec2(0.0);
    Box3 b;
    for (const Polygon& p : ps)
        for (const vec2& v : p.outer) b.extend(vec3(v, 0.0));
    if (b.empty()) return;
    vec2 bmin(b.min), bsize(b.size());
    if (bsize.x <= 0 || bsize.y <= 0) return;
    const int n = 64;
    double cell = std::max(bsize.x, bsize.y) / n;
    int nx = std::max(1, int(std::ceil(bsize.x / cell))), ny = std::max(1, int(std::ceil(bsize.y / cell)));
    // A cell is usable when it lies inside the polygon.
    std::vector<int> height(std::size_t(nx), 0);
    double best = 0.0;
    int bx0 = 0, bx1 = 0, by0 = 0, by1 = 0;
    for (int j = 0; j < ny; ++j) {
        // A cell is tested at its centre and near its four corners: three lines.
        const double y0 = bmin.y + j * cell;
        const RowCrossings low(ps, y0 + 1e-9), mid(ps, y0 + 0.5 * cell), high(ps, y0 + (cell - 1e-9));
        for (int i = 0; i < nx; ++i) {
            const double x0 = bmin.x + i * cell;
            bool in = mid.inside(x0 + 0.5 * cell) && low.inside(x0 + 1e-9) && low.inside(x0 + (cell - 1e-9)) &&
                      high.inside(x0 + 1e-9) && high.inside(x0 + (cell - 1e-9));
            height[std::size_t(i)] = in ? height[std::size_t(i)] + 1 : 0;
        }
        // Largest rectangle in the histogram of heights (stack method).
        std::vector<int> stack;
        for (int i = 0; i <= nx; ++i) {
            int h = i < nx ? height[std::size_t(i)] : 0;
            while (!stack.empty() && height[std::size_t(stack.back())] >= h) {
                int top = stack.back();
                stack.pop_back();
                int left = stack.empty() ? 0 : stack.back() + 1;
                double a = double(height[std::size_t(top)]) * double(i - left);
                if (a > best) {
                    best = a;
                    bx0 = left;
                    bx1 = i;
                    by1 = j + 1;
                    by0 = j + 1 - height[std::size_t(top)];
                }
            }
            stack.push_back(i);
        }
    }
    if (best <= 0) return;
    lo = bmin + vec2(bx0 * cell, by0 * cell);
    hi = bmin + vec2(bx1 * cell, by1 * cell);
    // A spike thinner than a cell can cut the raster rectangle: shrink until inside.
    for (int it = 0; it < 30 && !rect_inside(ps, lo, hi); ++it) {
        vec2 c = 0.5 * (lo + hi), half = 0.45 * (hi - lo);
        lo = c - half;
        hi = c + half;
    }
    if (!rect_inside(ps, lo, hi)) {
        lo = hi = vec2(0.0);
        return;
    }
    // Grow each side as far as it stays inside (bisection up to one cell).
    for (int side = 0; side < 4; ++side) {
        double step_lo = 0.0, step_hi = cell;
        for (int it = 0; it < 20; ++it) {
            double mid = 0.5 * (step_lo + step_hi);
            vec2 l = lo, h = hi;
            if (side == 0) l.x -= mid; else if (side == 1) h.x += mid; else if (side == 2) l.y -= mid; else h.y += mid;
            if (rect_inside(ps, l, h)) step_lo = mid; else step_hi = mid;
        }
        if (side == 0) lo.x -= step_lo; else if (side == 1) hi.x += step_lo; else if (side == 2) lo.y -= step_lo; else hi.y += step_lo;
    }
}

}  // namespace proclod::geometry
