// 2D polygon booleans on top of Clipper (Vatti's clipping algorithm), and
// the largest inner axis-aligned rectangle (maximal rectangle in a raster,
// by the histogram-stack method, refined by bisection on each side).
#include "geometry/boolean2d.hpp"

#include <polyclipping/clipper.hpp>

#include <algorithm>
#include <cmath>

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
    c.Execute(ct, tree, fill, fill);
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
