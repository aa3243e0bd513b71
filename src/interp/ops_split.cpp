// split: subdivision along a scope axis with absolute, relative (') and
// floating (~) sizes, repeat groups ({ ... }*) and nested groups.
//
// Split (with absolute, floating ~ and relative ' sizes and repeat groups)
// and the scope it works in follow P. Müller, P. Wonka, S. Haegler,
// A. Ulmer, L. Van Gool, "Procedural Modeling of Buildings", ACM SIGGRAPH
// 2006 (sections 3-5), as CityEngine's CGA defines them today.
#include "interp/ops.hpp"
#include "interp/polygon_faces.hpp"

#include "geometry/boolean2d.hpp"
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
            if (p.second_block) continue;  // splitAndSetbackPerimeter's { remainder : ... }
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

namespace {

/// A uv band of `faces` (the shape's, `source`) as geometry, with the tags of the faces its pieces lie in.
GeometryPtr pieces_with_tags(const Deriver& d, const Geometry* source, const PolyMesh& faces, PolyMesh band) {
    if (!source || !d.shared_.reads_tags || source->face_tags().empty()) return make_poly(std::move(band));
    const std::vector<int> from = source_faces_by_plane(faces, band);
    auto g = std::make_shared<Geometry>();
    g->poly = std::move(band);
    inherit_face_tags(d, *source, *g, from);
    return g;
}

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
    // The reference: cut faces keep their tags; the caps that close a cut volume have none.
    const bool tagged = have_geom && d.shared_.reads_tags && !cur.geom->face_tags().empty();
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
            c.geom = pieces_with_tags(d, cur.geom.get(), faces, std::move(band));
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
            std::vector<int> from;  // the tags' source faces, found before the piece moves
            if (tagged) from = faces.faces.size() == 1 ? std::vector<int>(piece.faces.size(), 0)
                                                       : source_faces_by_plane(faces, piece);
            for (Face& fc : piece.faces) {
                for (vec3& p : fc.outer) p[axis] -= lo;
                for (auto& h : fc.holes)
                    for (vec3& p : h) p[axis] -= lo;
            }
            if (tagged) {
                auto g = std::make_shared<Geometry>();
                g->poly = std::move(piece);
                inherit_face_tags(d, *cur.geom, *g, from);
                c.geom = std::move(g);
            } else {
                c.geom = make_poly(std::move(piece));
            }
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

// ---- splitAndSetbackPerimeter -----------------------------------------------------------

/// splitAndSetbackPerimeter(offset [, firstEdge, mask]) { length : depth : ... }[*] { remainder : ... }:
/// the selected edges, from firstEdge on in face-edge order, make a chain;
/// the split pattern (split's sizes, ' relative to the chain's length, and
/// repeats) runs along it from `offset`, wrapping round; each section of the
/// chain is set back by its depth (evaluated per section, with split.index)
/// like a setback of the edge pieces it covers: mitred where it turns a
/// corner, cut square where sections meet, and where sections overlap the
/// deeper one keeps the overlap. A section is one shape; the remainder is
/// the second block's.
bool ops::split_and_setback_perimeter(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    PolyMesh faces;
    std::vector<FacePlane> planes = face_planes(cur, faces);
    std::vector<FaceEdge> edges = face_edges(planes);
    const std::size_t ne = edges.size();
    if (ne == 0) return true;
    // The chain: selected edges from firstEdge on, wrapping round.
    long long first = 0;
    if (st.args.size() > 1) {
        double x = 0.0;
        if (!finite_arg(d, st, 1, cur, f, x)) return true;
        const long long n = (long long)ne;
        first = std::fabs(x) < 9e18 ? ((((long long)std::floor(x)) % n) + n) % n : 0;
    }
    std::vector<char> selected(ne, 1);
    if (st.args.size() > 2) {
        const Value m = d.eval(*st.args[2], cur, f);
        // Missing entries are not selected.
        const Array& a = m.as_array();
        for (std::size_t k = 0; k < ne; ++k) selected[k] = k < a.size() && a[k].as_bool();
    }
    std::vector<std::size_t> chain;
    std::vector<double> start;  // chain position of each chain edge's start
    double L = 0.0;
    for (std::size_t k = 0; k < ne; ++k) {
        const std::size_t e = (std::size_t(first) + k) % ne;
        if (!selected[e]) continue;
        const double len = glm::length(edges[e].b - edges[e].a);
        if (len <= 0.0) continue;
        chain.push_back(e);
        start.push_back(L);
        L += len;
    }
    double offset = 0.0;
    {
        const double x = size_arg(d, *st.args[0], cur, f, L);
        if (!std::isfinite(x)) {
            d.shared_.diags.error(st.args[0]->loc, "argument 1 of '" + st.name + "' is not a finite number");
            return true;
        }
        offset = L > 0.0 ? std::fmod(std::fmod(x, L) + L, L) : 0.0;
    }
    // The sections along the chain (split's plan over the chain's length).
    const std::uint64_t max_shapes = d.shared_.options.limits.max_shapes;
    SplitPlanner planner{d, cur, f, L, double(max_shapes)};
    std::vector<SplitItem> items = planner.plan(st.parts, st.repeat, L);
    if (planner.over) {
        d.shared_.diags.error(st.loc, "splitAndSetbackPerimeter makes more sections than --max-shapes (" +
                                          std::to_string(max_shapes) + ") allows");
        d.aborted_ = true;
        return true;
    }
    double fixed = 0.0, floating = 0.0;
    for (const SplitItem& it : items) (it.floating ? floating : fixed) += it.size;
    const double scale = floating > 0 ? std::max(0.0, L - fixed) / floating : 1.0;
    struct Section {
        const Part* part;
        double lo, hi;  // pattern positions (from offset)
        double depth = 0.0;
        Shape shape;
    };
    std::vector<Section> sections;
    double pos = 0.0;
    for (const SplitItem& it : items) {
        const double sz = it.floating ? it.size * scale : it.size;
        const double lo = pos, hi = std::min(pos + sz, L);
        pos += sz;
        if (hi - lo <= 1e-9 || lo >= L - 1e-9) continue;
        sections.push_back(Section{it.part, lo, hi, 0.0, Shape{}});
    }
    // Each section's depth, evaluated on its own shape (split.index set).
    for (std::size_t k = 0; k < sections.size(); ++k) {
        Section& s = sections[k];
        s.shape = d.child_of(cur);
        s.shape.split_index = int(k);
        s.shape.split_total = int(sections.size());
        if (!s.part || !s.part->depth) continue;
        const double x = d.eval_float(*s.part->depth, s.shape, f);
        if (!std::isfinite(x)) {
            d.shared_.diags.error(s.part->depth->loc, "the setback depth of '" + st.name + "' is not a finite number");
            return true;
        }
        s.depth = std::clamp(x, 0.0, kMaxCoordinate);
    }
    // Chain position -> section (pattern position = chain position - offset, wrapped).
    auto section_at = [&](double chain_pos) -> int {
        const double p = std::fmod(chain_pos - offset + 2.0 * L, L);
        auto it = std::upper_bound(sections.begin(), sections.end(), p, [](double v, const Section& s) { return v < s.lo; });
        if (it == sections.begin()) return -1;
        --it;
        return p < it->hi ? int(it - sections.begin()) : -1;
    };
    // Cuts: every section boundary, as chain positions.
    std::vector<double> cuts;
    for (const Section& s : sections) {
        cuts.push_back(std::fmod(s.lo + offset, L));
        cuts.push_back(std::fmod(s.hi + offset, L));
    }
    std::sort(cuts.begin(), cuts.end());
    // Refined loops: each chain edge split at the cuts inside it, each piece
    // with its section. Per plane, the refined polygon and its edges' sections.
    std::vector<int> chain_of(ne, -1);
    for (std::size_t c = 0; c < chain.size(); ++c) chain_of[chain[c]] = int(c);
    std::vector<geometry::Polygon> refined(planes.size());
    std::vector<std::vector<int>> piece_section(planes.size());
    std::vector<std::vector<double>> piece_depth(planes.size());
    {
        std::size_t e = 0;
        for (std::size_t q = 0; q < planes.size(); ++q) {
            auto do_loop = [&](const geometry::Loop& loop, geometry::Loop& out) {
                for (std::size_t i = 0; i < loop.size(); ++i, ++e) {
                    const int c = chain_of[e];
                    const vec2 a = loop[i], b = loop[(i + 1) % loop.size()];
                    std::vector<double> ts{0.0};
                    if (c >= 0) {
                        const double c0 = start[std::size_t(c)], len = glm::length(b - a);
                        for (double x : cuts) {
                            // A cut may also sit a whole chain length further (wrapped).
                            for (double y : {x, x + L})
                                if (y > c0 + 1e-9 && y < c0 + len - 1e-9) ts.push_back((y - c0) / len);
                        }
                        std::sort(ts.begin(), ts.end());
                    }
                    ts.push_back(1.0);
                    for (std::size_t j = 0; j + 1 < ts.size(); ++j) {
                        out.push_back(a + (b - a) * ts[j]);
                        int sec = -1;
                        if (c >= 0) {
                            const double mid = start[std::size_t(c)] + 0.5 * (ts[j] + ts[j + 1]) * glm::length(b - a);
                            sec = section_at(mid);
                        }
                        piece_section[q].push_back(sec);
                        piece_depth[q].push_back(sec >= 0 ? sections[std::size_t(sec)].depth : 0.0);
                    }
                }
            };
            do_loop(planes[q].poly.outer, refined[q].outer);
            for (const auto& h : planes[q].poly.holes) {
                refined[q].holes.emplace_back();
                do_loop(h, refined[q].holes.back());
            }
        }
    }
    // The setback of the refined pieces, and each section's strips.
    std::vector<std::vector<Face>> section_faces(sections.size());
    std::vector<Face> rest;
    for (std::size_t q = 0; q < planes.size(); ++q) {
        std::vector<char> want(piece_section[q].size());
        for (std::size_t k = 0; k < want.size(); ++k) want[k] = piece_section[q][k] >= 0 && piece_depth[q][k] > 0.0;
        geometry::EdgeInset r = geometry::inset_edges(refined[q], piece_depth[q], want);
        std::vector<std::vector<geometry::Polygon>> by_section(sections.size());
        for (std::size_t k = 0; k < r.strips.size(); ++k)
            if (piece_section[q][k] >= 0)
                for (auto& p : r.strips[k]) by_section[std::size_t(piece_section[q][k])].push_back(std::move(p));
        const Face& src = faces.faces[planes[q].face];
        for (std::size_t s = 0; s < sections.size(); ++s) {
            if (by_section[s].empty()) continue;
            for (const geometry::Polygon& p : geometry::boolean(by_section[s], {}, geometry::BoolOp::Union))
                section_faces[s].push_back(lift(planes[q], p, src));
        }
        for (const geometry::Polygon& p : r.remainder) rest.push_back(lift(planes[q], p, src));
    }
    auto run_on = [&](Shape& c, std::vector<Face> fs, const Part& part) {
        PolyMesh pm;
        pm.faces = std::move(fs);
        c.geom = make_poly(std::move(pm));
        fit_scope_to_geometry(c);
        d.run_part(st, part.seq, c, f, depth);
    };
    for (std::size_t s = 0; s < sections.size() && !d.aborted_; ++s) {
        if (!sections[s].part || section_faces[s].empty()) continue;
        run_on(sections[s].shape, std::move(section_faces[s]), *sections[s].part);
    }
    for (const Part& part : st.parts) {
        if (!part.second_block || d.aborted_) continue;
        if (!part.key || d.eval(*part.key, cur, f).as_string() != "remainder") {
            d.shared_.diags.warning(part.loc, "the second block of '" + st.name + "' takes only 'remainder'");
            continue;
        }
        for (const Face& fc : rest) {
            if (d.aborted_) break;
            if (geometry::area(fc) < 1e-9) continue;
            if (part.merge) {
                Shape c = d.child_of(cur);
                run_on(c, rest, part);
                break;
            }
            Shape c = d.child_of(cur);
            run_on(c, {fc}, part);
        }
    }
    return true;
}

}  // namespace proclod::interp
