// split: subdivision along a scope axis with absolute, relative (') and
// floating (~) sizes, repeat groups ({ ... }*) and nested groups.
//
// Split (with absolute, floating ~ and relative ' sizes and repeat groups)
// and the scope it works in follow P. Müller, P. Wonka, S. Haegler,
// A. Ulmer, L. Van Gool, "Procedural Modeling of Buildings", ACM SIGGRAPH
// 2006 (sections 3-5), as CityEngine's CGA defines them today.
#include "interp/ops.hpp"

#include "geometry/polygon.hpp"
#include "geometry/uv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace proclod::interp {

using namespace ast;

namespace {

int axis_index(const std::string& a) {
    if (a == "x" || a == "u") return 0;
    if (a == "y" || a == "v") return 1;
    if (a == "z") return 2;
    return -1;
}

struct SplitItem {
    const Part* part = nullptr;
    double size = 0.0;
    bool floating = false;
};

/// Expands parts (with nested repeat groups) into items for a given length.
/// A plan of more than `max_items` parts is not made: `over` is set and
/// `planned` holds how many parts it would have had.
struct SplitPlanner {
    Deriver& d;
    Shape& s;
    const Frame& f;
    double length;
    double max_items;
    bool over = false;
    double planned = 0.0;

    struct Entry {
        const Part* part = nullptr;  // leaf part
        const Part* group = nullptr; // repeat group
        double size = 0.0;
        bool floating = false;
    };

    std::vector<Entry> entries(const std::vector<Part>& parts) {
        std::vector<Entry> out;
        for (const Part& p : parts) {
            if (p.group) {
                if (p.group_repeat) {
                    out.push_back(Entry{nullptr, &p, 0.0, false});
                } else {
                    auto inner = entries(p.parts);
                    out.insert(out.end(), inner.begin(), inner.end());
                }
                continue;
            }
            Entry e{&p, nullptr, 0.0, false};
            if (p.key) {
                if (p.key->kind == ExprKind::Floating) {
                    e.floating = true;
                    e.size = d.eval_float(*p.key->kids[0], s, f);
                } else {
                    e.size = size_arg(d, *p.key, s, f, length);
                }
            }
            if (!std::isfinite(e.size) || e.size < 0) {
                d.shared_.diags.warning(p.loc, "split size " + std::to_string(e.size) + " is negative or not finite; using 0");
                e.size = 0.0;
            }
            out.push_back(e);
        }
        return out;
    }

    double nominal(const std::vector<Entry>& es) {
        double t = 0;
        for (const Entry& e : es) t += e.size;
        return t;
    }

    /// The flat item list for `parts` filling `avail`.
    std::vector<SplitItem> plan(const std::vector<Part>& parts, bool repeat_all, double avail) {
        std::vector<Entry> es = entries(parts);
        std::vector<SplitItem> items;
        if (repeat_all) {
            expand_repeat(es, avail, items);
            return items;
        }
        double fixed = 0.0;
        int groups = 0;
        for (const Entry& e : es) {
            if (e.group) ++groups;
            else fixed += e.size;
        }
        double per_group = groups ? std::max(0.0, avail - fixed) / groups : 0.0;
        for (const Entry& e : es) {
            if (e.group) {
                expand_repeat(entries(e.group->parts), per_group, items);
            } else if (over) {
                planned += 1;
            } else {
                items.push_back(SplitItem{e.part, e.size, e.floating});
            }
        }
        if (!over) planned = double(items.size());
        return items;
    }

    void expand_repeat(const std::vector<Entry>& inner, double avail, std::vector<SplitItem>& items) {
        double nom = nominal(inner);
        bool has_float = std::any_of(inner.begin(), inner.end(), [](const Entry& e) { return e.floating; });
        if (nom <= 1e-12) return;
        double n = has_float ? std::max(1.0, std::nearbyint(avail / nom)) : std::floor(avail / nom + 1e-9);
        // Absolute-only repeats: the remainder is a cut-off copy of the pattern.
        std::vector<SplitItem> tail;
        if (!has_float) {
            double rest = avail - n * nom;
            for (const Entry& e : inner) {
                if (rest <= 1e-9 || e.group) break;
                double sz = std::min(e.size, rest);
                tail.push_back(SplitItem{e.part, sz, false});
                rest -= sz;
            }
        }
        // Count the parts before making any: a repeat of tiny sizes (or over
        // a huge scope) must fail at once, not after filling the memory.
        const double leaves =
            double(std::count_if(inner.begin(), inner.end(), [](const Entry& e) { return !e.group; }));
        const double at_least = (over ? planned : double(items.size())) + n * leaves + double(tail.size());
        if (over || at_least > max_items) {
            over = true;
            planned = at_least;
            return;
        }
        for (double k = 0; k < n; ++k) {
            const std::size_t before = items.size();
            for (const Entry& e : inner) {
                if (e.group) {
                    expand_repeat(entries(e.group->parts), e.size, items);
                } else {
                    items.push_back(SplitItem{e.part, e.size, e.floating});
                }
                if (over) return;
            }
            if (items.size() == before) break;  // (nested groups only, which make nothing here)
            // Nested groups make more parts than `leaves` counts: check as they come.
            const double projected =
                double(items.size()) + (n - k - 1) * double(items.size() - before) + double(tail.size());
            if (projected > max_items) {
                over = true;
                planned = projected;
                return;
            }
        }
        items.insert(items.end(), tail.begin(), tail.end());
    }
};

}  // namespace

bool ops::split(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    std::string axis_name = st.args.empty() ? "x" : d.eval(*st.args[0], cur, f).as_string();
    int axis = axis_index(axis_name);
    if (axis < 0) {
        d.shared_.diags.error(st.loc, "split axis must be x, y or z, got '" + axis_name + "'");
        return false;
    }
    if (axis_name == "v" && cur.size.y <= 1e-12) axis = 2;
    bool adjust = true;
    for (std::size_t i = 1; i < st.args.size(); ++i) {
        std::string m = d.eval(*st.args[i], cur, f).as_string();
        if (m == "noAdjust") adjust = false;
    }
    double length = cur.size[axis];
    const std::uint64_t max_shapes = d.shared_.options.limits.max_shapes;
    SplitPlanner planner{d, cur, f, length, double(max_shapes)};
    std::vector<SplitItem> items = planner.plan(st.parts, st.repeat, length);
    if (planner.over) {
        char count[48], axis_length[32];
        if (!std::isfinite(planner.planned)) std::snprintf(count, sizeof count, "unboundedly many");
        else if (planner.planned < 1e15) std::snprintf(count, sizeof count, "%.0f", planner.planned);
        else std::snprintf(count, sizeof count, "%.3g", planner.planned);
        std::snprintf(axis_length, sizeof axis_length, "%g", length);
        d.shared_.diags.error(st.loc, "split makes " + std::string(count) + " parts, more than --max-shapes (" +
                                          std::to_string(max_shapes) + ") allows (the split axis is " +
                                          axis_length + " m long)");
        d.aborted_ = true;
        return true;
    }
    double fixed = 0.0, floating = 0.0;
    for (const SplitItem& it : items) (it.floating ? floating : fixed) += it.size;
    double scale = floating > 0 ? std::max(0.0, length - fixed) / floating : 1.0;

    PolyMesh faces;
    bool have_geom = cur.geom && !cur.geom->empty();
    if (have_geom) faces = geometry_faces(*cur.geom);
    bool cap = faces.faces.size() > 1;
    double pos = 0.0;
    int total = 0;
    for (const SplitItem& it : items) {
        double sz = it.floating ? it.size * scale : it.size;
        if (pos + 1e-9 < length && sz > 1e-9) ++total;
        pos += sz;
    }
    pos = 0.0;
    int index = 0;
    for (const SplitItem& it : items) {
        double sz = it.floating ? it.size * scale : it.size;
        double lo = pos, hi = std::min(pos + sz, length);
        pos += sz;
        if (hi - lo <= 1e-9 || lo >= length - 1e-9) continue;
        Shape c = d.child_of(cur);
        c.split_index = index++;
        c.split_total = total;
        vec3 shift(0.0);
        shift[axis] = lo;
        c.origin = cur.origin + cur.rot * shift;
        c.size[axis] = hi - lo;
        if (have_geom) {
            PolyMesh piece = geometry::clip_slab(faces, axis, lo, hi, cap);
            for (Face& fc : piece.faces) {
                for (vec3& p : fc.outer) p[axis] -= lo;
                for (auto& h : fc.holes)
                    for (vec3& p : h) p[axis] -= lo;
            }
            c.geom = make_poly(std::move(piece));
            if (adjust && !c.geom->empty()) {
                vec3 keep_size = c.size;
                fit_scope_to_geometry(c);
                // A flat piece keeps the split's extent on the split axis.
                if (c.size[axis] <= 1e-12) c.size[axis] = keep_size[axis];
            }
        }
        if (it.part) d.run_part(st, it.part->seq, c, f, depth);
        if (d.aborted_) break;
    }
    return true;
}

// ---- splitArea --------------------------------------------------------------------

namespace {

/// The faces' parts with p[axis] in [lo, hi], each with its face's texture coordinates.
PolyMesh slab_of(const PolyMesh& faces, int axis, double lo, double hi) {
    PolyMesh out;
    for (const Face& fc : faces.faces) {
        PolyMesh one;
        one.faces.push_back(fc);
        PolyMesh piece = geometry::clip_slab(one, axis, lo, hi, false);
        if (!fc.uvs.empty()) geometry::carry_uvs(fc, piece.faces);
        for (Face& p : piece.faces) out.faces.push_back(std::move(p));
    }
    return out;
}

double mesh_area(const PolyMesh& m) {
    double a = 0.0;
    for (const Face& f : m.faces) a += geometry::area(f);
    return a;
}

}  // namespace

/// splitArea(axis [, adjust | noAdjust]) { area : ... }: cuts perpendicular
/// to the scope axis such that each part's geometry has the given area
/// (absolute, ' relative to the geometry's area, ~ floating), with repeats
/// as split has them. The cut for each part is found by bisection on the
/// area below a plane (monotone along the axis).
bool ops::split_area(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    const std::string axis_name = d.eval(*st.args[0], cur, f).as_string();
    const int axis = axis_name == "x" ? 0 : axis_name == "y" ? 1 : axis_name == "z" ? 2 : -1;
    if (axis < 0) {
        d.shared_.diags.error(st.args[0]->loc, "splitArea axis must be x, y or z, got '" + axis_name + "'");
        return true;
    }
    bool adjust = true;
    if (st.args.size() > 1) {
        const std::string m = d.eval(*st.args[1], cur, f).as_string();
        if (m != "adjust" && m != "noAdjust") {
            d.shared_.diags.error(st.args[1]->loc, "splitArea mode must be adjust or noAdjust, got '" + m + "'");
            return true;
        }
        adjust = m == "adjust";
    }
    if (!cur.geom || cur.geom->empty()) return true;
    const PolyMesh faces = geometry_faces(*cur.geom);
    const double total = mesh_area(faces);
    const std::uint64_t max_shapes = d.shared_.options.limits.max_shapes;
    SplitPlanner planner{d, cur, f, total, double(max_shapes)};
    std::vector<SplitItem> items = planner.plan(st.parts, st.repeat, total);
    if (planner.over) {
        d.shared_.diags.error(st.loc, "splitArea makes more parts than --max-shapes (" + std::to_string(max_shapes) +
                                          ") allows");
        d.aborted_ = true;
        return true;
    }
    double fixed = 0.0, floating = 0.0;
    for (const SplitItem& it : items) (it.floating ? floating : fixed) += it.size;
    const double scale = floating > 0 ? std::max(0.0, total - fixed) / floating : 1.0;
    Box3 b = geometry_bounds(*cur.geom);
    const double lo_all = b.min[axis], hi_all = b.max[axis];
    // The plane below which the geometry has area `a`.
    auto cut_at = [&](double a) {
        if (a <= 0.0) return lo_all;
        if (a >= total) return hi_all;
        double lo = lo_all, hi = hi_all;
        for (int it = 0; it < 60 && hi - lo > 1e-9 * std::max(1.0, hi_all - lo_all); ++it) {
            const double mid = 0.5 * (lo + hi);
            (mesh_area(slab_of(faces, axis, lo_all - 1.0, mid)) < a ? lo : hi) = mid;
        }
        return 0.5 * (lo + hi);
    };
    struct Piece {
        const Part* part;
        double lo, hi;
    };
    std::vector<Piece> pieces;
    double cum = 0.0, at = lo_all;
    for (const SplitItem& it : items) {
        const double sz = it.floating ? it.size * scale : it.size;
        if (sz <= 0.0 || cum >= total * (1.0 - 1e-12)) {
            cum += sz;
            continue;
        }
        cum += sz;
        const double next = cut_at(std::min(cum, total));
        pieces.push_back(Piece{it.part, at, next});
        at = next;
    }
    int index = 0;
    const int count = int(pieces.size());
    for (const Piece& p : pieces) {
        if (d.aborted_) break;
        Shape c = d.child_of(cur);
        c.split_index = index++;
        c.split_total = count;
        // The piece's scope: the slab of the parent's scope between the cuts.
        const double lo = p.lo - b.min[axis] + 0.0, hi = p.hi - b.min[axis];
        vec3 shift(0.0);
        shift[axis] = p.lo;
        c.origin = cur.origin + cur.rot * shift;
        c.size[axis] = std::max(0.0, hi - lo);
        PolyMesh piece = slab_of(faces, axis, p.lo, p.hi);
        for (Face& fc : piece.faces) {
            for (vec3& q : fc.outer) q[axis] -= p.lo;
            for (auto& h : fc.holes)
                for (vec3& q : h) q[axis] -= p.lo;
        }
        c.geom = make_poly(std::move(piece));
        if (adjust && !c.geom->empty()) {
            const vec3 keep = c.size;
            fit_scope_to_geometry(c);
            if (c.size[axis] <= 1e-12) c.size[axis] = keep[axis];
        }
        if (p.part) d.run_part(st, p.part->seq, c, f, depth);
    }
    return true;
}

}  // namespace proclod::interp
