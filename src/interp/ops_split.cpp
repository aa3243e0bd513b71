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
    // split(u|v, uvSpace|unitSpace, uvSet): in the texture space of a uv set.
    const bool uv = axis_name == "u" || axis_name == "v";
    bool unit_space = false;
    int uv_set = 0;
    bool adjust = true;
    for (std::size_t i = 1; i < st.args.size(); ++i) {
        if (uv && i == 2) {
            double k = 0.0;
            if (!finite_arg(d, st, i, cur, f, k)) return true;
            if (k < 0 || k > kUVSets - 1 || k != std::floor(k)) {
                d.shared_.diags.error(st.args[i]->loc, "uvSet of 'split' must be an integer from 0 to " +
                                                           std::to_string(kUVSets - 1));
                return true;
            }
            uv_set = int(k);
            continue;
        }
        std::string m = d.eval(*st.args[i], cur, f).as_string();
        if (uv && i == 1 && m != "uvSpace" && m != "unitSpace") {
            d.shared_.diags.error(st.args[i]->loc, "a u or v split is in uvSpace or unitSpace, got '" + m + "'");
            return true;
        }
        if (m == "noAdjust") adjust = false;
        if (m == "unitSpace") unit_space = true;
    }
    PolyMesh faces;
    bool have_geom = cur.geom && !cur.geom->empty();
    if (have_geom) faces = geometry_faces(*cur.geom);
    // The borders of a uv split are the least and greatest coordinates; in
    // unitSpace its sizes are metres on the surface (by the mean metres per
    // unit of the faces).
    vec2 uv_lo(0.0), uv_hi(0.0), metres(1.0);
    bool stand_in = false;  // the coordinates were made here (the shape had none)
    if (uv) {
        if (!geometry::uv_bounds(faces, uv_set, uv_lo, uv_hi)) {
            // Not documented, chosen: a shape without the set (a lot has no
            // coordinates, a CityEngine street has) is split as if the set
            // spanned its scope once: u along x, v along y (z on a flat
            // shape), so street rules still cut their lots into bands.
            const int second = cur.size.y > 1e-12 ? 1 : 2;
            d.shared_.diags.warning(st.loc, "split(" + axis_name + ") on a shape without texture coordinates in uv set " +
                                                std::to_string(uv_set) + ": split as if they spanned the scope (u along x, v along " +
                                                (second == 1 ? "y" : "z") + ")");
            geometry::AffineUV m;
            if (cur.size.x > 1e-12) m.u[0] = 1.0 / cur.size.x;
            if (cur.size[second] > 1e-12) m.v[second] = 1.0 / cur.size[second];
            for (Face& fc : faces.faces) geometry::set_uvs(fc, uv_set, m);
            stand_in = true;
            if (!geometry::uv_bounds(faces, uv_set, uv_lo, uv_hi)) return true;
        }
        if (unit_space) metres = geometry::mean_length_per_uv(faces, uv_set);
    }
    double length = uv ? (uv_hi - uv_lo)[axis] * metres[axis] : cur.size[axis];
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
        if (uv) {
            const double a = uv_lo[axis] + lo / metres[axis], b = uv_lo[axis] + hi / metres[axis];
            PolyMesh band = geometry::clip_uv_band(faces, uv_set, axis, a, b);
            if (stand_in)
                for (Face& fc : band.faces) geometry::delete_uvs(fc, uv_set);
            c.geom = make_poly(std::move(band));
            if (!c.geom->empty()) fit_scope_to_geometry(c);
            if (it.part) d.run_part(st, it.part->seq, c, f, depth);
            if (d.aborted_) break;
            continue;
        }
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

}  // namespace proclod::interp
