// Shape operations with CityEngine CGA semantics: extrude, comp, split,
// insert, scope transformations, roofs, setback/offset, materials.
//
// Split (with absolute, floating ~ and relative ' sizes and repeat groups),
// comp (component split into faces, edges and vertices with selectors) and
// the scope they work in follow P. Müller, P. Wonka, S. Haegler, A. Ulmer,
// L. Van Gool, "Procedural Modeling of Buildings", ACM SIGGRAPH 2006
// (sections 3-5), as CityEngine's CGA defines them today.
#include "interp/interp.hpp"

#include "geometry/boolean2d.hpp"
#include "geometry/polygon.hpp"
#include "geometry/roof.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace proclod::interp {

using namespace ast;
using builtins::Op;

namespace {

int axis_index(const std::string& a) {
    if (a == "x" || a == "u") return 0;
    if (a == "y" || a == "v") return 1;
    if (a == "z") return 2;
    return -1;
}

/// Evaluates a size argument: 'r is relative to `ref`.
double size_arg(Deriver& d, const Expr& e, Shape& s, const Frame& f, double ref) {
    if (e.kind == ExprKind::Relative) return d.eval_float(*e.kids[0], s, f) * ref;
    return d.eval_float(e, s, f);
}

bool finite3(const vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

bool parse_hex_color(const std::string& s, glm::dvec3& out) {
    if (s.size() != 7 || s[0] != '#') return false;
    unsigned v = 0;
    for (std::size_t i = 1; i < 7; ++i) {
        char c = s[i];
        int d = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
        if (d < 0) return false;
        v = v * 16 + unsigned(d);
    }
    out = glm::dvec3(double((v >> 16) & 255), double((v >> 8) & 255), double(v & 255)) / 255.0;
    return true;
}

MaterialState& edit_material(Shape& s) {
    auto m = std::make_shared<MaterialState>(s.material ? *s.material : MaterialState{});
    s.material = m;
    return *m;
}

/// Direction class of a normal given in the scope frame.
const char* direction_of(const vec3& n) {
    double ax = std::fabs(n.x), ay = std::fabs(n.y), az = std::fabs(n.z);
    if (ay >= ax - 1e-9 && ay >= az - 1e-9) return n.y > 0 ? "top" : "bottom";
    if (az >= ax - 1e-9) return n.z > 0 ? "front" : "back";
    return n.x > 0 ? "right" : "left";
}

/// Does a comp selector match a face with normal `n_scope` (scope frame) and `n_world`?
bool selector_matches(const std::string& sel, int index, const vec3& n_scope, const vec3& n_world) {
    if (sel == "all") return true;
    std::string dir;
    vec3 n = n_scope;
    std::string key = sel;
    if (sel.rfind("object.", 0) == 0 || sel.rfind("street.", 0) == 0) key = sel.substr(sel.find('.') + 1);
    if (sel.rfind("world.", 0) == 0) {
        key = sel.substr(6);
        n = n_world;
        // world.north = -z, south = +z, east = +x, west = -x (y up).
        if (key == "north") key = "back";
        else if (key == "south") key = "front";
        else if (key == "east") key = "right";
        else if (key == "west") key = "left";
        else if (key == "up") key = "top";
        else if (key == "down") key = "bottom";
    }
    double up = std::fabs(n_world.y);
    if (key == "vertical") return up < std::sin(glm::radians(22.5));
    if (key == "horizontal") return up > std::cos(glm::radians(22.5));
    if (key == "aslant" || key == "nutant") return up >= std::sin(glm::radians(22.5)) && up <= std::cos(glm::radians(22.5));
    (void)index;
    const char* d = direction_of(n);
    if (key == "side") return std::string(d) != "top" && std::string(d) != "bottom";
    return key == d;
}

}  // namespace

// ---- split -------------------------------------------------------------------

namespace {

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

static bool op_split(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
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
            PolyMesh piece = poly::clip_slab(faces, axis, lo, hi, cap);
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
        if (it.part) d.run_seq(it.part->seq, c, f, depth);
        if (d.aborted_) break;
    }
    return true;
}

// ---- comp --------------------------------------------------------------------

static bool op_comp(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    std::string mode = d.eval(*st.args[0], cur, f).as_string();
    if (mode != "f" && mode != "faces") {
        d.shared_.diags.warning(st.loc, "comp(" + mode + ") is not supported yet (only comp(f)); no components made");
        return true;
    }
    if (!cur.geom || cur.geom->empty()) return true;
    PolyMesh faces = geometry_faces(*cur.geom);
    std::size_t nf = faces.faces.size();
    // Selector of each part: keyword text or face index.
    std::vector<std::string> sels;
    for (const Part& p : st.parts) {
        if (!p.key) { sels.push_back("all"); continue; }
        Value v = d.eval(*p.key, cur, f);
        if (v.is_float()) {
            // A face index; anything not a representable index selects nothing.
            const double x = v.as_float();
            sels.push_back(std::isfinite(x) && std::fabs(x) < 1e9 ? "#" + std::to_string(long(x)) : "#none");
        } else {
            sels.push_back(v.as_string());
        }
    }
    std::vector<int> owner(nf, -1);
    std::vector<vec3> normals(nf);
    for (std::size_t i = 0; i < nf; ++i) {
        vec3 n = poly::normal(faces.faces[i].outer);
        normals[i] = n;
        if (glm::length(n) < 0.5) continue;  // degenerate face
        vec3 nw = cur.rot * n;
        for (std::size_t k = 0; k < sels.size(); ++k) {
            const std::string& sel = sels[k];
            bool m = sel[0] == '#' ? std::to_string(i) == sel.substr(1) : selector_matches(sel, int(i), n, nw);
            if (m) { owner[i] = int(k); break; }
        }
    }
    for (std::size_t k = 0; k < st.parts.size(); ++k) {
        const Part& part = st.parts[k];
        std::vector<std::size_t> mine;
        for (std::size_t i = 0; i < nf; ++i)
            if (owner[i] == int(k)) mine.push_back(i);
        if (mine.empty()) continue;
        auto face_shape = [&](const std::vector<std::size_t>& which, int idx, int tot) {
            Shape c = d.child_of(cur);
            c.comp_index = idx;
            c.comp_total = tot;
            c.comp_sel = sels[k];
            const Face& first = faces.faces[which[0]];
            vec3 z = glm::normalize(normals[which[0]]);
            vec3 x = first.outer[1] - first.outer[0];
            x -= z * glm::dot(x, z);
            if (glm::length(x) < 1e-12) x = std::fabs(z.x) < 0.9 ? glm::cross(vec3(1, 0, 0), z) : glm::cross(vec3(0, 1, 0), z);
            x = glm::normalize(x);
            vec3 y = glm::cross(z, x);
            PolyMesh pm;
            for (std::size_t i : which) pm.faces.push_back(faces.faces[i]);
            c.geom = make_poly(std::move(pm));
            realign_scope(c, mat3(x, y, z));
            c.size.z = 0.0;
            d.run_seq(part.seq, c, f, depth);
        };
        if (part.merge) {
            face_shape(mine, 0, 1);
        } else {
            for (std::size_t j = 0; j < mine.size() && !d.aborted_; ++j) face_shape({mine[j]}, int(j), int(mine.size()));
        }
    }
    return true;
}

// ---- extrude -----------------------------------------------------------------

static bool op_extrude(Deriver& d, const Stmt& st, Shape& cur, const Frame& f) {
    double h = d.eval_float(*st.args.back(), cur, f);
    std::string mode = st.args.size() > 1 ? d.eval(*st.args[0], cur, f).as_string() : "face.normal";
    if (!std::isfinite(h)) {
        d.shared_.diags.error(st.loc, "extrude height is not a finite number");
        return false;
    }
    if (!cur.geom || cur.geom->poly.faces.empty()) return false;
    const Face& first = cur.geom->poly.faces[0];
    vec3 n = poly::normal(first.outer);
    if (glm::length(n) < 0.5) {
        d.shared_.diags.warning(st.loc, "extrude of a degenerate polygon (zero area); nothing extruded");
        return false;
    }
    vec3 dir = n;
    if (mode.rfind("world.up", 0) == 0) dir = glm::transpose(cur.rot) * vec3(0, 1, 0);
    // Each face becomes a prism: its n vertices make 2n for the caps and 4n for the sides.
    if (!d.shape_vertices_ok(6 * poly::vertex_count(cur.geom->poly), st.loc, "extrude")) return false;
    PolyMesh m = poly::extrude(cur.geom->poly, dir, h);
    if (mode == "world.up.flatTop") {
        // Flatten the top at the highest base vertex plus h.
        double top = -1e300;
        for (const Face& fc : cur.geom->poly.faces)
            for (const vec3& p : fc.outer) top = std::max(top, glm::dot(p, dir));
        for (Face& fc : m.faces)
            for (vec3& p : fc.outer)
                if (glm::dot(p, dir) > top + 1e-9) p += dir * (top + h - glm::dot(p, dir));
    }
    vec3 x = first.outer[1] - first.outer[0];
    x -= dir * glm::dot(x, dir);
    if (glm::length(x) < 1e-12) x = std::fabs(dir.x) < 0.9 ? glm::cross(vec3(1, 0, 0), dir) : glm::cross(vec3(0, 0, 1), dir);
    x = glm::normalize(x);
    cur.geom = make_poly(std::move(m));
    realign_scope(cur, mat3(x, dir, glm::cross(x, dir)));
    return false;
}

// ---- insert ------------------------------------------------------------------

static void insert_asset(Deriver& d, const std::string& path, SourceLoc loc, Shape& cur, bool lod = false) {
    auto asset = d.shared_.assets.get(path, loc, d.shared_.diags);
    if (!asset) {
        cur.geom = std::make_shared<Geometry>();
        return;
    }
    vec3 a = asset->bounds.size();
    vec3 s = cur.size;
    // CGA fitting: axes with zero scope size take the mean scale of the others.
    double sum = 0.0;
    int nonzero = 0;
    for (int i = 0; i < 3; ++i)
        if (s[i] > 1e-12 && a[i] > 1e-12) { sum += s[i] / a[i]; ++nonzero; }
    double mean = nonzero ? sum / nonzero : 1.0;
    vec3 k;
    for (int i = 0; i < 3; ++i) k[i] = s[i] > 1e-12 ? (a[i] > 1e-12 ? s[i] / a[i] : 1.0) : mean;
    vec3 final_size = a * k;
    for (int i = 0; i < 3; ++i)
        if (a[i] <= 1e-12) final_size[i] = s[i];
    if (path.rfind("builtin:cube", 0) == 0) {
        // The builtin cube is ordinary polygon geometry (comp can split it).
        PolyMesh pm;
        const TriMesh& t = asset->mesh;
        for (std::size_t i = 0; i + 5 < t.indices.size(); i += 6) {
            Face fc;
            for (std::uint32_t j : {t.indices[i], t.indices[i + 1], t.indices[i + 2], t.indices[i + 5]})
                fc.outer.push_back(vec3(t.positions[j]) * final_size);
            pm.faces.push_back(std::move(fc));
        }
        cur.geom = make_poly(std::move(pm));
        cur.size = final_size;
        return;
    }
    auto g = std::make_shared<Geometry>();
    g->asset = asset;
    g->asset_path = path;
    mat4 m = glm::scale(mat4(1.0), k);
    m = m * glm::translate(mat4(1.0), -asset->bounds.min);
    g->asset_xform = m;
    g->lod = lod;
    cur.geom = g;
    cur.size = final_size;
}

// ---- roofs ---------------------------------------------------------------------

static bool op_roof(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, RoofKind kind) {
    if (!cur.geom || cur.geom->poly.faces.empty()) return false;
    const Face& base = cur.geom->poly.faces[0];
    vec3 n = poly::normal(base.outer);
    if (glm::length(n) < 0.5) {
        d.shared_.diags.warning(st.loc, "roof on a degenerate polygon (zero area); no roof made");
        return false;
    }
    // Work in the base polygon's frame: x along its first edge, z up the normal.
    vec3 x = base.outer[1] - base.outer[0];
    x -= n * glm::dot(x, n);
    x = glm::normalize(x);
    vec3 y = glm::cross(n, x);
    vec3 o = base.outer[0];
    std::vector<vec2> fp;
    for (const vec3& p : base.outer) fp.emplace_back(glm::dot(p - o, x), glm::dot(p - o, y));
    RoofParams rp;
    rp.kind = kind;
    std::size_t ai = 0;
    if (!st.args.empty()) {
        Value a0 = d.eval(*st.args[0], cur, f);
        if (a0.is_string() && (a0.as_string() == "byHeight" || a0.as_string() == "byAngle")) {
            rp.use_height = a0.as_string() == "byHeight";
            ai = 1;
        }
    }
    double v = st.args.size() > ai ? d.eval_float(*st.args[ai], cur, f) : 30.0;
    if (!std::isfinite(v)) {
        d.shared_.diags.error(st.loc, "roof angle is not a finite number");
        return false;
    }
    if (rp.use_height) rp.height = v; else rp.angle_deg = v;
    if (kind == RoofKind::Hip || kind == RoofKind::Gable) {
        if (st.args.size() > ai + 1) rp.overhang = std::max(0.0, d.eval_float(*st.args[ai + 1], cur, f));
    }
    if (kind == RoofKind::Shed && st.args.size() > ai + 1) rp.shed_edge = int(d.eval_float(*st.args[ai + 1], cur, f));
    std::vector<Face> faces = build_roof(fp, rp);
    PolyMesh pm;
    for (Face& fc : faces) {
        Face w;
        for (const vec3& p : fc.outer) w.outer.push_back(o + x * p.x + y * p.y + n * p.z);
        pm.faces.push_back(std::move(w));
    }
    cur.geom = make_poly(std::move(pm));
    realign_scope(cur, mat3(x, n, glm::cross(x, n)));
    return false;
}

// ---- setback / offset ------------------------------------------------------------

namespace {

/// Clips a planar face (2D, in its own plane) by the half-plane dot(p, nrm) >= c.
std::vector<vec2> clip_half(const std::vector<vec2>& poly, vec2 nrm, double c) {
    std::vector<vec2> out;
    std::size_t n = poly.size();
    for (std::size_t i = 0; i < n; ++i) {
        vec2 a = poly[i], b = poly[(i + 1) % n];
        double da = glm::dot(a, nrm) - c, db = glm::dot(b, nrm) - c;
        if (da >= 0) out.push_back(a);
        if ((da >= 0) != (db >= 0)) out.push_back(a + (b - a) * (da / (da - db)));
    }
    return out;
}

}  // namespace

static bool op_setback(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    if (!cur.geom || cur.geom->poly.faces.empty()) return true;
    const Face& face = cur.geom->poly.faces[0];
    vec3 n = poly::normal(face.outer);
    if (glm::length(n) < 0.5) return true;
    double dist = d.eval_float(*st.args[0], cur, f);
    if (!std::isfinite(dist) || dist < 0) dist = 0;
    vec3 ex = glm::normalize(face.outer[1] - face.outer[0]);
    vec3 ey = glm::cross(n, ex);
    vec3 o = face.outer[0];
    std::vector<vec2> p2;
    for (const vec3& p : face.outer) p2.emplace_back(glm::dot(p - o, ex), glm::dot(p - o, ey));
    std::size_t ne = p2.size();
    // Which part each edge goes to (selectors on the edge's outward direction).
    std::vector<int> owner(ne, -1);
    int remainder_part = -1;
    std::vector<std::string> sels;
    for (const Part& p : st.parts) sels.push_back(p.key ? d.eval(*p.key, cur, f).as_string() : "all");
    for (std::size_t k = 0; k < sels.size(); ++k)
        if (sels[k] == "remainder") remainder_part = int(k);
    for (std::size_t e = 0; e < ne; ++e) {
        vec2 a = p2[e], b = p2[(e + 1) % ne];
        vec2 dir = b - a;
        vec2 out_n = glm::normalize(vec2(dir.y, -dir.x));
        vec3 out3 = ex * out_n.x + ey * out_n.y;  // scope frame
        vec3 w = cur.rot * out3;
        for (std::size_t k = 0; k < sels.size(); ++k) {
            if (int(k) == remainder_part) continue;
            const std::string& s = sels[k];
            bool m = s == "all" || (s[0] >= '0' && s[0] <= '9' && std::to_string(e) == s) ||
                     selector_matches(s, int(e), out3, w);
            if (m) { owner[e] = int(k); break; }
        }
    }
    auto emit = [&](std::vector<vec2> poly2, int part) {
        if (poly2.size() < 3 || part < 0) return;
        if (std::fabs(poly::signed_area(poly2)) < 1e-9) return;
        Shape c = d.child_of(cur);
        Face fc;
        for (const vec2& q : poly2) fc.outer.push_back(o + ex * q.x + ey * q.y);
        PolyMesh pm;
        pm.faces.push_back(std::move(fc));
        c.geom = make_poly(std::move(pm));
        fit_scope_to_geometry(c);
        d.run_seq(st.parts[part].seq, c, f, depth);
    };
    std::vector<vec2> rest = p2;
    for (std::size_t e = 0; e < ne; ++e) {
        if (owner[e] < 0) continue;
        vec2 a = p2[e], b = p2[(e + 1) % ne];
        vec2 dir = glm::normalize(b - a);
        vec2 in_n(-dir.y, dir.x);  // inward for CCW
        double c0 = glm::dot(a, in_n);
        // The strip: within `dist` of this edge, outside strips of earlier edges.
        std::vector<vec2> strip = clip_half(rest, -in_n, -(c0 + dist));
        emit(strip, owner[e]);
        rest = clip_half(rest, in_n, c0 + dist);
    }
    emit(rest, remainder_part);
    return true;
}

static bool op_offset(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    if (!cur.geom || cur.geom->poly.faces.empty()) return false;
    const Face& face = cur.geom->poly.faces[0];
    vec3 n = poly::normal(face.outer);
    if (glm::length(n) < 0.5) return false;
    double dist = d.eval_float(*st.args[0], cur, f);
    if (!std::isfinite(dist)) dist = 0;
    vec3 ex = glm::normalize(face.outer[1] - face.outer[0]);
    vec3 ey = glm::cross(n, ex);
    vec3 o = face.outer[0];
    auto to2 = [&](const std::vector<vec3>& l) {
        std::vector<vec2> r;
        for (const vec3& p : l) r.emplace_back(glm::dot(p - o, ex), glm::dot(p - o, ey));
        return r;
    };
    auto to3 = [&](const std::vector<vec2>& l) {
        std::vector<vec3> r;
        for (const vec2& q : l) r.push_back(o + ex * q.x + ey * q.y);
        return r;
    };
    std::vector<std::vector<vec2>> loops{to2(face.outer)};
    for (const auto& h : face.holes) loops.push_back(to2(h));
    // CGA: offset(d) grows for d > 0, shrinks for d < 0; poly::offset insets for d > 0.
    auto result = poly::offset(loops, -dist);
    PolyMesh inside;
    for (const auto& polyloops : result) {
        Face fc;
        fc.outer = to3(polyloops[0]);
        for (std::size_t k = 1; k < polyloops.size(); ++k) fc.holes.push_back(to3(polyloops[k]));
        inside.faces.push_back(std::move(fc));
    }
    std::string mode = st.args.size() > 1 ? d.eval(*st.args[1], cur, f).as_string() : "all";
    if (!st.has_block) {
        PolyMesh keep = inside;
        if (mode == "border" && dist < 0) {
            keep.faces.clear();
            Face fc = face;
            for (const Face& in : inside.faces) fc.holes.push_back(poly::reversed(in.outer));
            keep.faces.push_back(std::move(fc));
        }
        cur.geom = make_poly(std::move(keep));
        fit_scope_to_geometry(cur);
        return false;
    }
    for (const Part& p : st.parts) {
        std::string sel = p.key ? d.eval(*p.key, cur, f).as_string() : "inside";
        Shape c = d.child_of(cur);
        if (sel == "inside") {
            c.geom = make_poly(inside);
        } else if (sel == "border") {
            Face fc = face;
            for (const Face& in : inside.faces) fc.holes.push_back(poly::reversed(in.outer));
            PolyMesh pm;
            pm.faces.push_back(std::move(fc));
            c.geom = make_poly(std::move(pm));
        } else {
            continue;
        }
        if (c.geom->empty()) continue;
        fit_scope_to_geometry(c);
        d.run_seq(p.seq, c, f, depth);
    }
    return true;
}

// ---- innerRectangle, shapeL / shapeU / shapeO ----------------------------------------

namespace {

/// A planar shape seen in the plane of two scope axes (u, v), the third axis
/// (w) along the face normal: lots use (x, z), facades (x, y).
struct Plane2D {
    int u = 0, v = 2, w = 1;
    double wpos = 0.0;
    bool flip = false;  ///< mapping (u, v, w) is left-handed relative to the face normal
    std::vector<poly2::Polygon> polys;
};

bool to_plane(const Shape& s, Plane2D& pl) {
    if (!s.geom || s.geom->asset || s.geom->poly.faces.empty()) return false;
    vec3 n = poly::normal(s.geom->poly.faces[0].outer);
    if (glm::length(n) < 0.5) return false;
    int w = std::fabs(n.y) >= std::fabs(n.x) && std::fabs(n.y) >= std::fabs(n.z) ? 1 : std::fabs(n.z) >= std::fabs(n.x) ? 2 : 0;
    pl.w = w;
    pl.u = w == 0 ? 2 : 0;
    pl.v = w == 1 ? 2 : 1;
    vec3 eu(0.0), ev(0.0);
    eu[pl.u] = 1;
    ev[pl.v] = 1;
    pl.flip = glm::dot(glm::cross(eu, ev), n) < 0;
    pl.wpos = s.geom->poly.faces[0].outer[0][w];
    for (const Face& f : s.geom->poly.faces) {
        poly2::Polygon p;
        for (const vec3& q : f.outer) p.outer.emplace_back(q[pl.u], q[pl.v]);
        for (const auto& h : f.holes) {
            poly2::Loop l;
            for (const vec3& q : h) l.emplace_back(q[pl.u], q[pl.v]);
            p.holes.push_back(std::move(l));
        }
        if (pl.flip) {
            std::reverse(p.outer.begin(), p.outer.end());
            for (auto& h : p.holes) std::reverse(h.begin(), h.end());
        }
        pl.polys.push_back(std::move(p));
    }
    return true;
}

PolyMesh from_plane(const Plane2D& pl, const std::vector<poly2::Polygon>& ps) {
    PolyMesh m;
    auto lift = [&](const poly2::Loop& l) {
        std::vector<vec3> out;
        for (const vec2& q : l) {
            vec3 p(0.0);
            p[pl.u] = q.x;
            p[pl.v] = q.y;
            p[pl.w] = pl.wpos;
            out.push_back(p);
        }
        if (pl.flip) std::reverse(out.begin(), out.end());
        return out;
    };
    for (const poly2::Polygon& p : ps) {
        Face f;
        f.outer = lift(p.outer);
        for (const auto& h : p.holes) f.holes.push_back(lift(h));
        m.faces.push_back(std::move(f));
    }
    return m;
}

}  // namespace

static bool op_subshape(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth, Op op) {
    Plane2D pl;
    if (!to_plane(cur, pl)) {
        d.shared_.diags.warning(st.loc, "'" + st.name + "' needs a planar polygon; nothing made");
        return true;
    }
    Box3 b;
    for (const auto& p : pl.polys)
        for (const vec2& q : p.outer) b.extend(vec3(q, 0.0));
    vec2 lo(b.min), hi(b.max);
    std::vector<poly2::Polygon> shape;
    if (op == Op::InnerRectangle) {
        vec2 rlo, rhi;
        poly2::largest_inner_rectangle(pl.polys, rlo, rhi);
        if (rhi.x > rlo.x && rhi.y > rlo.y) shape.push_back(poly2::rectangle(rlo, rhi));
    } else {
        std::vector<double> w;
        for (const auto& a : st.args) w.push_back(std::max(0.0, d.eval_float(*a, cur, f)));
        // In the scope's (u, v) plane the front edge is at high v (lots) or low v (facades: bottom).
        bool lot = pl.w == 1;
        auto front = [&](double t) { return lot ? poly2::rectangle(vec2(lo.x, hi.y - t), hi) : poly2::rectangle(lo, vec2(hi.x, lo.y + t)); };
        auto back = [&](double t) { return lot ? poly2::rectangle(lo, vec2(hi.x, lo.y + t)) : poly2::rectangle(vec2(lo.x, hi.y - t), hi); };
        auto left = [&](double t) { return poly2::rectangle(lo, vec2(lo.x + t, hi.y)); };
        auto right = [&](double t) { return poly2::rectangle(vec2(hi.x - t, lo.y), hi); };
        std::vector<poly2::Polygon> strips;
        if (op == Op::ShapeL) strips = {front(w[0]), left(w[1])};
        else if (op == Op::ShapeU) strips = {front(w[0]), right(w[1]), left(w[2])};
        else strips = {front(w[0]), right(w[1]), back(w[2]), left(w[3])};
        std::vector<poly2::Polygon> u = poly2::boolean(strips, {}, poly2::BoolOp::Union);
        shape = poly2::boolean(pl.polys, u, poly2::BoolOp::Intersection);
    }
    std::vector<poly2::Polygon> rest = poly2::boolean(pl.polys, shape, poly2::BoolOp::Difference);
    for (const Part& part : st.parts) {
        std::string sel = part.key ? d.eval(*part.key, cur, f).as_string() : "shape";
        const std::vector<poly2::Polygon>& which = sel == "remainder" ? rest : shape;
        if (sel != "remainder" && sel != "shape") continue;
        if (poly2::area(which) < 1e-9) continue;
        Shape c = d.child_of(cur);
        c.geom = make_poly(from_plane(pl, which));
        fit_scope_to_geometry(c);
        d.run_seq(part.seq, c, f, depth);
        if (d.aborted_) break;
    }
    return true;
}

// ---- dispatcher ------------------------------------------------------------------

bool Deriver::exec_op(const Stmt& st, Shape& cur, const Frame& f, int depth) {
    const builtins::OpInfo& info = builtins::op_info(st.res_index);
    auto arg = [&](std::size_t i) { return eval(*st.args[i], cur, f); };
    auto num = [&](std::size_t i) { return eval_float(*st.args[i], cur, f); };
    switch (info.op) {
    case Op::Split: return op_split(*this, st, cur, f, depth);
    case Op::Comp: return op_comp(*this, st, cur, f, depth);
    case Op::Extrude: return op_extrude(*this, st, cur, f);
    case Op::Insert: {
        std::string path = arg(0).as_string();
        insert_asset(*this, path, st.loc, cur);
        return false;
    }
    case Op::InsertLoD: {
        // The product's level is picked per frame from its group's keep; a
        // product with no ConditionalLoD above is a group of its own.
        std::string path = arg(0).as_string();
        if (cur.lod_group < 0) cur.lod_group = add_lod_group(cur);
        insert_asset(*this, path, st.loc, cur, true);
        return false;
    }
    case Op::ConditionalLoD:
        cur.lod_group = add_lod_group(cur);
        return false;
    case Op::Focus:
        op_focus(st, cur, f);
        return false;
    case Op::Scale: {
        vec3 ns;
        for (int i = 0; i < 3; ++i) ns[i] = size_arg(*this, *st.args[std::size_t(i)], cur, f, cur.size[i]);
        if (!finite3(ns)) {
            shared_.diags.error(st.loc, "s() size is not a finite number");
            return false;
        }
        vec3 k;
        for (int i = 0; i < 3; ++i) k[i] = cur.size[i] > 1e-12 ? ns[i] / cur.size[i] : 1.0;
        transform_geometry(cur, glm::scale(mat4(1.0), k));
        cur.size = ns;
        return false;
    }
    case Op::Translate: {
        vec3 t;
        for (int i = 0; i < 3; ++i) t[i] = size_arg(*this, *st.args[std::size_t(i)], cur, f, cur.size[i]);
        if (!finite3(t)) {
            shared_.diags.error(st.loc, "t() offset is not a finite number");
            return false;
        }
        cur.origin += cur.rot * t;
        return false;
    }
    case Op::Rotate:
    case Op::RotateScope: {
        std::size_t a0 = st.args.size() == 4 ? 1 : 0;
        bool about_center = a0 == 1 && arg(0).as_string() == "scopeCenter";
        vec3 ang(num(a0), num(a0 + 1), num(a0 + 2));
        if (!finite3(ang)) {
            shared_.diags.error(st.loc, "rotation angle is not a finite number");
            return false;
        }
        mat4 r4 = glm::rotate(mat4(1.0), glm::radians(ang.x), vec3(1, 0, 0));
        r4 = r4 * glm::rotate(mat4(1.0), glm::radians(ang.y), vec3(0, 1, 0));
        r4 = r4 * glm::rotate(mat4(1.0), glm::radians(ang.z), vec3(0, 0, 1));
        mat3 r(r4);
        if (info.op == Op::RotateScope) {
            realign_scope(cur, r);
            return false;
        }
        vec3 center = cur.origin + cur.rot * (cur.size * 0.5);
        cur.rot = cur.rot * r;
        if (about_center) cur.origin = center - cur.rot * (cur.size * 0.5);
        return false;
    }
    case Op::Center: {
        std::string axes = arg(0).as_string();
        vec3 prev_c = cur.prev_origin + cur.prev_rot * (cur.prev_size * 0.5);
        vec3 cur_c = cur.origin + cur.rot * (cur.size * 0.5);
        for (char ch : axes) {
            int a = ch == 'x' ? 0 : ch == 'y' ? 1 : ch == 'z' ? 2 : -1;
            if (a < 0) continue;
            vec3 axis = cur.rot[a];
            cur.origin += axis * glm::dot(prev_c - cur_c, axis);
        }
        return false;
    }
    case Op::TranslateCS: {
        std::string mode = arg(0).as_string(), cs = arg(1).as_string();
        vec3 t(num(2), num(3), num(4));
        if (!finite3(t)) return false;
        if (cs == "scope") cur.origin = (mode == "abs" ? cur.prev_origin : cur.origin) + cur.rot * t;
        else cur.origin = mode == "abs" ? t : cur.origin + t;
        return false;
    }
    case Op::RotateCS: {
        std::string cs = arg(1).as_string();
        vec3 ang(num(2), num(3), num(4));
        if (!finite3(ang)) return false;
        mat4 r4 = glm::rotate(mat4(1.0), glm::radians(ang.x), vec3(1, 0, 0));
        r4 = r4 * glm::rotate(mat4(1.0), glm::radians(ang.y), vec3(0, 1, 0));
        r4 = r4 * glm::rotate(mat4(1.0), glm::radians(ang.z), vec3(0, 0, 1));
        mat3 r(r4);
        if (cs == "scope") cur.rot = cur.rot * r;
        else {
            cur.origin = r * cur.origin;
            cur.rot = r * cur.rot;
        }
        return false;
    }
    case Op::Mirror: {
        vec3 k(arg(0).as_bool() ? -1 : 1, arg(1).as_bool() ? -1 : 1, arg(2).as_bool() ? -1 : 1);
        mat4 m = glm::translate(mat4(1.0), vec3(k.x < 0 ? cur.size.x : 0, k.y < 0 ? cur.size.y : 0, k.z < 0 ? cur.size.z : 0));
        m = m * glm::scale(mat4(1.0), k);
        transform_geometry(cur, m);
        if (k.x * k.y * k.z < 0 && cur.geom && !cur.geom->asset) {
            auto g = std::make_shared<Geometry>(*cur.geom);
            poly::flip(g->poly);
            cur.geom = g;
        }
        return false;
    }
    case Op::MirrorScope:
    case Op::SetPivot: return false;
    case Op::AlignScopeToAxes: {
        std::string a = st.args.empty() ? "xyz" : arg(0).as_string();
        mat3 target(1.0);
        if (a == "y") {
            vec3 x = cur.rot[0];
            x.y = 0;
            if (glm::length(x) < 1e-9) x = vec3(1, 0, 0);
            x = glm::normalize(x);
            target = mat3(x, vec3(0, 1, 0), glm::cross(x, vec3(0, 1, 0)));
        }
        realign_scope(cur, glm::transpose(cur.rot) * target);
        return false;
    }
    case Op::AlignScopeToGeometry: {
        if (!cur.geom || cur.geom->poly.faces.empty()) return false;
        std::string up = arg(0).as_string();
        Value fi = arg(1);
        std::size_t face = 0;
        const auto& fs = cur.geom->poly.faces;
        if (fi.is_float()) face = std::size_t(std::max(0.0, fi.as_float())) % fs.size();
        else if (fi.as_string() == "largestArea")
            for (std::size_t i = 0; i < fs.size(); ++i)
                if (poly::area(fs[i]) > poly::area(fs[face])) face = i;
        std::size_t edge = st.args.size() > 2 ? std::size_t(std::max(0.0, num(2))) : 0;
        const Face& fc = fs[face];
        vec3 n = poly::normal(fc.outer);
        if (glm::length(n) < 0.5) return false;
        edge %= fc.outer.size();
        vec3 x = fc.outer[(edge + 1) % fc.outer.size()] - fc.outer[edge];
        x -= n * glm::dot(x, n);
        if (glm::length(x) < 1e-12) return false;
        x = glm::normalize(x);
        mat3 axes = up == "zUp" ? mat3(x, glm::cross(n, x), n) : mat3(x, n, glm::cross(x, n));
        realign_scope(cur, axes);
        return false;
    }
    case Op::Offset: return op_offset(*this, st, cur, f, depth);
    case Op::Setback: return op_setback(*this, st, cur, f, depth);
    case Op::RoofHip: return op_roof(*this, st, cur, f, RoofKind::Hip);
    case Op::RoofGable: return op_roof(*this, st, cur, f, RoofKind::Gable);
    case Op::RoofShed: return op_roof(*this, st, cur, f, RoofKind::Shed);
    case Op::RoofPyramid: return op_roof(*this, st, cur, f, RoofKind::Pyramid);
    case Op::Color: {
        glm::dvec3 rgb(1.0);
        if (st.args.size() == 1) {
            std::string hex = arg(0).as_string();
            if (!parse_hex_color(hex, rgb)) {
                shared_.diags.warning(st.loc, "color '" + hex + "' is not of the form \"#rrggbb\"");
                return false;
            }
        } else {
            for (std::size_t i = 0; i < 3 && i < st.args.size(); ++i) rgb[int(i)] = std::clamp(num(i), 0.0, 1.0);
        }
        MaterialState& m = edit_material(cur);
        m.set_color(rgb);
        if (st.args.size() > 3) m.mat.color.a = float(std::clamp(num(3), 0.0, 1.0));
        return false;
    }
    case Op::Set: {
        const Expr& target = *st.args[0];
        Value v = arg(1);
        if (target.kind == ExprKind::Ident && target.res_kind == RefKind::Attr) {
            auto o = std::make_shared<AttrOverrides>(cur.overrides ? *cur.overrides : AttrOverrides{});
            bool found = false;
            for (auto& [id, val] : *o)
                if (id == target.res_index) { val = v; found = true; }
            if (!found) o->emplace_back(target.res_index, v);
            cur.overrides = o;
            return false;
        }
        const std::string& name = target.text;
        if (name.rfind("material.", 0) != 0) return false;
        MaterialState& m = edit_material(cur);
        auto component = [&](int k) {
            glm::dvec3 rgb = m.srgb;
            rgb[k] = v.as_float();
            m.set_color(rgb);
        };
        if (name == "material.color.r") component(0);
        else if (name == "material.color.g") component(1);
        else if (name == "material.color.b") component(2);
        else if (name == "material.color.rgb" || name == "material.color") {
            glm::dvec3 rgb;
            if (parse_hex_color(v.as_string(), rgb)) m.set_color(rgb);
        } else if (name == "material.opacity") m.mat.color.a = float(std::clamp(v.as_float(), 0.0, 1.0));
        else if (name == "material.colormap" || name == "material.map") m.mat.texture = v.as_string();
        else if (name == "material.name") m.name = v.as_string();
        else if (name == "material.metallic") m.mat.metallic = float(std::clamp(v.as_float(), 0.0, 1.0));
        else if (name == "material.roughness") m.mat.roughness = float(std::clamp(v.as_float(), 0.0, 1.0));
        return false;
    }
    case Op::Texture: edit_material(cur).mat.texture = arg(0).as_string(); return false;
    case Op::PrimitiveCube: {
        vec3 sz = cur.size;
        for (std::size_t i = 0; i < 3 && i < st.args.size(); ++i) sz[int(i)] = num(i);
        for (int i = 0; i < 3; ++i)
            if (!(sz[i] > 0)) sz[i] = 1.0;
        cur.size = sz;
        insert_asset(*this, "builtin:cube", st.loc, cur);
        return false;
    }
    case Op::PrimitiveQuad: {
        double w = st.args.size() > 0 ? num(0) : cur.size.x, h = st.args.size() > 1 ? num(1) : cur.size.y;
        if (!(w > 0)) w = 1;
        if (!(h > 0)) h = 1;
        PolyMesh pm;
        pm.faces.push_back(Face{{vec3(0, 0, 0), vec3(w, 0, 0), vec3(w, h, 0), vec3(0, h, 0)}, {}});
        cur.geom = make_poly(std::move(pm));
        cur.size = vec3(w, h, 0);
        return false;
    }
    case Op::PrimitiveCylinder:
    case Op::PrimitiveCone:
    case Op::PrimitiveDisk:
    case Op::PrimitiveSphere: {
        // A closed n-gon prism (cylinder/disk) or pyramid (cone) fitted to the scope.
        int nseg = st.args.size() > 0 && info.op != Op::PrimitiveDisk ? std::clamp(int(num(0)), 3, 256) : 16;
        vec3 sz = cur.size;
        for (int i = 0; i < 3; ++i)
            if (!(sz[i] > 0)) sz[i] = 1.0;
        PolyMesh base;
        Face disk;
        for (int k = 0; k < nseg; ++k) {
            double a = 2 * M_PI * k / nseg;
            disk.outer.push_back(vec3(0.5 + 0.5 * std::cos(a), 0, 0.5 - 0.5 * std::sin(a)) * vec3(sz.x, 1, sz.z));
        }
        base.faces.push_back(disk);
        PolyMesh m = info.op == Op::PrimitiveDisk ? base : poly::extrude(base, vec3(0, 1, 0), sz.y);
        if (info.op == Op::PrimitiveCone) {
            vec3 apex(0.5 * sz.x, sz.y, 0.5 * sz.z);
            m.faces.clear();
            m.faces.push_back(Face{poly::reversed(disk.outer), {}});
            for (int k = 0; k < nseg; ++k) m.faces.push_back(Face{{disk.outer[k], disk.outer[(k + 1) % nseg], apex}, {}});
        }
        cur.geom = make_poly(std::move(m));
        cur.size = info.op == Op::PrimitiveDisk ? vec3(sz.x, 0, sz.z) : sz;
        return false;
    }
    case Op::ReverseNormals: {
        if (!cur.geom || cur.geom->asset) return false;
        auto g = std::make_shared<Geometry>(*cur.geom);
        poly::flip(g->poly);
        cur.geom = g;
        return false;
    }
    case Op::InnerRectangle:
    case Op::ShapeL:
    case Op::ShapeU:
    case Op::ShapeO:
        if (st.has_block) return op_subshape(*this, st, cur, f, depth, info.op);
        return false;
    case Op::Footprint:
    case Op::Envelope:
        shared_.diags.warning(st.loc, "operation '" + st.name + "' is not supported yet; the shape is unchanged");
        return st.has_block;
    case Op::NoEffect:
        if (st.has_block) {
            shared_.diags.warning(st.loc, "operation '" + st.name + "' is not supported yet; its block is skipped");
            return true;
        }
        return false;
    case Op::Count: break;
    }
    return false;
}

}  // namespace proclod::interp
