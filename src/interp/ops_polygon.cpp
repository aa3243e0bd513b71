// Operations on polygons: extrude, offset, setback, setbackPerEdge,
// setbackToArea, innerRectangle and shapeL / shapeU / shapeO,
// reverseNormals; footprint and envelope (not supported yet).
#include "interp/ops.hpp"
#include "interp/polygon_faces.hpp"

#include "geometry/boolean2d.hpp"
#include "geometry/polygon.hpp"
#include "geometry/uv.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace proclod::interp {

using namespace ast;
using builtins::Op;

// ---- setback / offset ------------------------------------------------------------

namespace {

bool face_plane(const Face& fc, std::size_t index, FacePlane& fp) {
    if (fc.outer.size() < 3) return false;
    vec3 n = geometry::normal(fc.outer);
    if (glm::length(n) < 0.5) return false;
    vec3 ex(0.0);
    for (std::size_t i = 0; i + 1 < fc.outer.size() && glm::length(ex) < 1e-12; ++i) {
        ex = fc.outer[i + 1] - fc.outer[i];
        ex -= n * glm::dot(ex, n);
    }
    if (glm::length(ex) < 1e-12) return false;
    fp.n = n;
    fp.ex = glm::normalize(ex);
    fp.ey = glm::cross(n, fp.ex);
    fp.o = fc.outer[0];
    fp.face = index;
    auto to2 = [&](const std::vector<vec3>& l) {
        geometry::Loop r;
        r.reserve(l.size());
        for (const vec3& p : l) r.emplace_back(glm::dot(p - fp.o, fp.ex), glm::dot(p - fp.o, fp.ey));
        return r;
    };
    fp.poly.outer = to2(fc.outer);
    for (const auto& h : fc.holes)
        if (h.size() >= 3) fp.poly.holes.push_back(to2(h));
    return true;
}

std::vector<vec3> lift_loop(const FacePlane& fp, const geometry::Loop& l) {
    std::vector<vec3> r;
    r.reserve(l.size());
    for (const vec2& q : l) r.push_back(fp.o + fp.ex * q.x + fp.ey * q.y);
    return r;
}

}  // namespace

/// A 2D polygon of fp's plane as a face, with the texture coordinates of
/// `src` (the face it lies in).
Face lift(const FacePlane& fp, const geometry::Polygon& p, const Face& src) {
    Face fc;
    fc.outer = lift_loop(fp, p.outer);
    for (const auto& h : p.holes) fc.holes.push_back(lift_loop(fp, h));
    if (!src.uvs.empty()) geometry::carry_uvs(src, fc);
    return fc;
}

/// The planar faces of the shape (degenerate faces are left out).
std::vector<FacePlane> face_planes(const Shape& s, PolyMesh& faces) {
    std::vector<FacePlane> out;
    if (!s.geom || s.geom->empty()) return out;
    faces = geometry_faces(*s.geom);
    out.reserve(faces.faces.size());
    for (std::size_t i = 0; i < faces.faces.size(); ++i) {
        FacePlane fp;
        if (face_plane(faces.faces[i], i, fp)) out.push_back(std::move(fp));
    }
    return out;
}

std::vector<FaceEdge> face_edges(const std::vector<FacePlane>& planes) {
    std::vector<FaceEdge> out;
    for (std::size_t k = 0; k < planes.size(); ++k) {
        const FacePlane& fp = planes[k];
        auto add = [&](const geometry::Loop& l) {
            for (std::size_t i = 0; i < l.size(); ++i) {
                FaceEdge e;
                e.plane = k;
                e.a = l[i];
                e.b = l[(i + 1) % l.size()];
                e.a3 = fp.o + fp.ex * e.a.x + fp.ey * e.a.y;
                e.b3 = fp.o + fp.ex * e.b.x + fp.ey * e.b.y;
                vec2 dir = e.b - e.a;
                double len = glm::length(dir);
                vec2 out_n = len > 0 ? vec2(dir.y, -dir.x) / len : vec2(0.0);
                e.out_scope = fp.ex * out_n.x + fp.ey * out_n.y;
                out.push_back(e);
            }
        };
        add(fp.poly.outer);
        for (const auto& h : fp.poly.holes) add(h);
    }
    return out;
}

namespace {

/// A setback selector, evaluated once per operation.
/// Logic: a logical expression of selectors (`front || back`, `!side`,
/// isTagged(...)), tested per edge.
struct EdgeSelector {
    enum Kind { All, None, Index, Name, Remainder, Logic } kind = All;
    long long index = 0;
    std::string name;
    const Expr* logic = nullptr;
};

bool is_keyword_ident(const Expr& e) {
    return e.kind == ExprKind::Ident && e.res_kind == RefKind::Unresolved &&
           (selector_word(e.text) || e.text.rfind("uv.", 0) == 0);
}

/// Whether `e` is a selector to test per edge: a logical expression whose
/// leaves include selector keywords or isTagged (a plain keyword, number or
/// condition is evaluated once for the operation).
bool per_edge_logic(const Expr& e) {
    if (e.kind == ExprKind::Call && e.text == "isTagged" && e.res_kind == RefKind::Builtin) return true;
    if (e.kind == ExprKind::Unary && e.unary_op == UnaryOp::Not) return is_keyword_ident(*e.kids[0]) || per_edge_logic(*e.kids[0]);
    if (e.kind == ExprKind::Binary && !e.elementwise && (e.binary_op == BinaryOp::Or || e.binary_op == BinaryOp::And))
        return is_keyword_ident(*e.kids[0]) || is_keyword_ident(*e.kids[1]) || per_edge_logic(*e.kids[0]) ||
               per_edge_logic(*e.kids[1]);
    return false;
}

std::vector<EdgeSelector> edge_selectors(Deriver& d, const Stmt& st, Shape& cur, const Frame& f) {
    std::vector<EdgeSelector> out;
    for (const Part& p : st.parts) {
        EdgeSelector s;
        if (p.key && per_edge_logic(*p.key)) {
            s.kind = EdgeSelector::Logic;
            s.logic = p.key.get();
        } else if (p.key) {
            Value v = d.eval(*p.key, cur, f);
            if (v.is_float()) {
                const double x = v.as_float();
                if (std::isfinite(x) && std::fabs(x) < 9e18) {
                    s.kind = EdgeSelector::Index;
                    s.index = (long long)std::floor(x);
                } else {
                    s.kind = EdgeSelector::None;
                }
            } else if (v.is_bool()) {
                s.kind = v.as_bool() ? EdgeSelector::All : EdgeSelector::None;
            } else {
                s.name = v.as_string();
                s.kind = s.name == "remainder" ? EdgeSelector::Remainder : s.name == "all" ? EdgeSelector::All : EdgeSelector::Name;
            }
        }
        out.push_back(std::move(s));
    }
    return out;
}

/// Whether edge e matches a uv selector (uv.left, uv.right, uv.bottom,
/// uv.top: its outward normal mapped into texture space, classified by its
/// larger component; uv.uMin, uv.uMax, uv.vMin, uv.vMax: both ends at the
/// geometry's extreme coordinate) in set `set`. Edges of faces without that
/// set match none.
struct UvEdges {
    std::vector<char> has;
    std::vector<vec2> a, b, out;
    vec2 lo{1e300}, hi{-1e300};

    UvEdges(const PolyMesh& faces, const std::vector<FacePlane>& planes, const std::vector<FaceEdge>& edges, int set) {
        has.assign(edges.size(), 0);
        a.resize(edges.size());
        b.resize(edges.size());
        out.resize(edges.size());
        std::vector<std::optional<geometry::AffineUV>> maps(planes.size());
        for (std::size_t q = 0; q < planes.size(); ++q) {
            const Face& fc = faces.faces[planes[q].face];
            maps[q] = geometry::fit_affine_uv(fc, set);
            if (!maps[q] || !geometry::has_uv_set(fc, set)) continue;
            for (const vec2& t : fc.uvs[std::size_t(set)]) {
                lo = glm::min(lo, t);
                hi = glm::max(hi, t);
            }
        }
        for (std::size_t e = 0; e < edges.size(); ++e) {
            const auto& m = maps[edges[e].plane];
            if (!m) continue;
            has[e] = 1;
            a[e] = (*m)(edges[e].a3);
            b[e] = (*m)(edges[e].b3);
            out[e] = (*m)(edges[e].a3 + edges[e].out_scope) - a[e];
        }
    }
    bool matches(const std::string& sel, std::size_t e) const {
        if (!has[e]) return false;
        const double eps = 1e-6 * std::max(1.0, glm::length(hi - lo));
        if (sel == "uv.uMin") return std::fabs(a[e].x - lo.x) <= eps && std::fabs(b[e].x - lo.x) <= eps;
        if (sel == "uv.uMax") return std::fabs(a[e].x - hi.x) <= eps && std::fabs(b[e].x - hi.x) <= eps;
        if (sel == "uv.vMin") return std::fabs(a[e].y - lo.y) <= eps && std::fabs(b[e].y - lo.y) <= eps;
        if (sel == "uv.vMax") return std::fabs(a[e].y - hi.y) <= eps && std::fabs(b[e].y - hi.y) <= eps;
        const vec2 o = out[e];
        if (glm::length(o) <= 0.0) return false;
        const char* d = std::fabs(o.x) >= std::fabs(o.y) ? (o.x > 0 ? "uv.right" : "uv.left") : (o.y > 0 ? "uv.top" : "uv.bottom");
        return sel == d;
    }
};

bool mentions_uv(const Expr& e) {
    if (e.kind == ExprKind::Ident && e.text.rfind("uv.", 0) == 0) return true;
    for (const auto& k : e.kids)
        if (mentions_uv(*k)) return true;
    return false;
}

bool mentions_street(const Expr& e) {
    if (e.kind == ExprKind::Ident && e.text.rfind("street.", 0) == 0) return true;
    for (const auto& k : e.kids)
        if (mentions_street(*k)) return true;
    return false;
}

/// The part that takes each edge: the first selector that matches it (-1: none).
std::vector<int> edge_owners(Deriver& d, const Frame& f, const std::vector<EdgeSelector>& sels,
                             const std::vector<FaceEdge>& edges, Shape& cur, const PolyMesh& faces,
                             const std::vector<FacePlane>& planes, int uv_set) {
    std::vector<int> owner(edges.size(), -1);
    const long long n = (long long)edges.size();
    std::optional<UvEdges> uv;
    for (const EdgeSelector& s : sels)
        if (!uv && ((s.kind == EdgeSelector::Name && s.name.rfind("uv.", 0) == 0) ||
                    (s.kind == EdgeSelector::Logic && mentions_uv(*s.logic))))
            uv.emplace(faces, planes, edges, uv_set);
    std::optional<StreetFrame> streets;  // the lot's street edges, when a selector reads street.*
    for (const EdgeSelector& s : sels)
        if (!streets && ((s.kind == EdgeSelector::Name && s.name.rfind("street.", 0) == 0) ||
                         (s.kind == EdgeSelector::Logic && mentions_street(*s.logic))))
            streets = street_frame(d.lot_);
    const mat3 to_object = glm::transpose(d.initial_.rot);
    auto name_matches = [&](const std::string& name, std::size_t e, const vec3& w) {
        if (name == "all") return true;
        return name.rfind("uv.", 0) == 0 ? uv->matches(name, e)
                                         : selector_matches(name, int(e), edges[e].out_scope, w,
                                                            streets ? &*streets : nullptr, &to_object);
    };
    // A logical selector on edge e: keywords classify the edge, isTagged
    // reads the tags of the face the edge bounds, anything else is a
    // condition evaluated on the shape.
    auto logic = [&](const Expr& x, std::size_t e, const vec3& w) {
        return selector_condition(
            x, is_keyword_ident, [&](const std::string& name) { return name_matches(name, e, w); },
            [&](const Expr& call) {
                if (!cur.geom || call.kids.empty()) return false;
                const std::string q = d.eval(*call.kids[0], cur, f).as_string();
                return face_has_tag(*cur.geom, int(planes[edges[e].plane].face), q);
            },
            [&](const Expr& y) {
                const Value v = d.eval(y, cur, f);
                if (v.is_float()) return n > 0 && std::isfinite(v.as_float()) && v.as_float() == double(e);
                if (v.is_string()) return selector_word(v.as_string()) && name_matches(v.as_string(), e, w);
                return v.as_bool();
            });
    };
    for (std::size_t e = 0; e < edges.size() && !d.aborted_; ++e) {
        const vec3 w = cur.rot * edges[e].out_scope;
        for (std::size_t k = 0; k < sels.size(); ++k) {
            const EdgeSelector& s = sels[k];
            bool m = false;
            switch (s.kind) {
                case EdgeSelector::All: m = true; break;
                case EdgeSelector::None:
                case EdgeSelector::Remainder: m = false; break;
                // Too large and negative indices wrap (modulo the edge count).
                case EdgeSelector::Index: m = n > 0 && ((s.index % n) + n) % n == (long long)e; break;
                case EdgeSelector::Name: m = name_matches(s.name, e, w); break;
                case EdgeSelector::Logic: m = logic(*s.logic, e, w); break;
            }
            if (m) {
                owner[e] = int(k);
                break;
            }
        }
    }
    return owner;
}

/// The uv set of argument `i` when given (0 otherwise, or outside 0..5).
int uv_set_arg(Deriver& d, const Stmt& st, std::size_t i, Shape& cur, const Frame& f) {
    if (i >= st.args.size()) return 0;
    const double x = d.eval(*st.args[i], cur, f).as_float();
    return std::isfinite(x) && x >= 0 && x < kUVSets ? int(x) : 0;
}

/// Emits the setback's parts: the strips of the edges each part owns, and
/// the remainder, per part in block order. `dist`: per edge, already 0 for
/// edges no part owns. A ':' part makes a shape of each polygon, '=' one
/// shape of all of them.
/// The setbacks' edge auto-tags of a piece `p` of plane polygon `poly`
/// (distances `dist` per loop edge, outer loop then holes): per edge of p
/// (outer loop, then holes). A strip of edge `strip` (-1: the remainder):
/// its edge on that edge "setback.front", on its inset line "setback.back",
/// the mitre towards a neighbouring strip none, its other ends
/// "setback.side". The remainder: its edges on the polygon's edges
/// "setback.remainder", on an inset line "setback.back", the others (along
/// a strip's end) "setback.side". `strip` -2: the union of the strips
/// (shapeL/U/O), front on the set-back edges. The reference's pictures show these
/// classes; whether "front" follows the selector's name is not said: chosen,
/// it is the set-back edge whatever selected it.
std::vector<std::vector<std::string>> setback_edge_tags(const geometry::Polygon& p, const geometry::Polygon& poly,
                                                        const std::vector<double>& dist, int strip,
                                                        const std::vector<std::vector<geometry::Polygon>>& strips) {
    struct Edge {
        vec2 a, b, in;  ///< in: unit normal into the polygon
        double d;
        int prev, next;  ///< neighbouring edges of its loop
    };
    std::vector<Edge> edges;
    double extent = 1.0;
    auto add_loop = [&](const geometry::Loop& l) {
        const int base = int(edges.size()), n = int(l.size());
        for (int i = 0; i < n; ++i) {
            const vec2 a = l[std::size_t(i)], b = l[std::size_t((i + 1) % n)];
            const vec2 dir = b - a;
            const double len = glm::length(dir);
            const double dd = std::size_t(base + i) < dist.size() ? dist[std::size_t(base + i)] : 0.0;
            edges.push_back({a, b, len > 0 ? vec2(-dir.y, dir.x) / len : vec2(0.0), dd, base + (i + n - 1) % n,
                             base + (i + 1) % n});
            extent = std::max(extent, glm::length(a - l[0]));
        }
    };
    add_loop(poly.outer);
    for (const auto& h : poly.holes) add_loop(h);
    const double tol = 1e-6 * extent;
    // Both ends within tol of the line through a with normal n (and, if
    // `within`, the midpoint over the segment a-b).
    auto on_line = [&](const vec2& a, const vec2& b, const vec2& n, const vec2& u, const vec2& v, bool within) {
        if (n == vec2(0.0)) return false;
        if (std::fabs(glm::dot(u - a, n)) > tol || std::fabs(glm::dot(v - a, n)) > tol) return false;
        if (!within) return true;
        const vec2 dir = b - a;
        const double t = glm::dot((u + v) * 0.5 - a, dir) / glm::dot(dir, dir);
        return t > -1e-9 && t < 1.0 + 1e-9;
    };
    auto on_edge = [&](const Edge& e, const vec2& u, const vec2& v) { return on_line(e.a, e.b, e.in, u, v, true); };
    auto on_inset = [&](const Edge& e, const vec2& u, const vec2& v) {
        return e.d > 0 && on_line(e.a + e.in * e.d, e.b + e.in * e.d, e.in, u, v, false);
    };
    // Do segments a-b and u-v lie on one line and overlap by more than tol?
    auto overlap = [&](const vec2& a, const vec2& b, const vec2& u, const vec2& v) {
        const vec2 dir = b - a;
        const double len = glm::length(dir);
        if (len <= tol) return false;
        const vec2 n(-dir.y / len, dir.x / len);
        if (std::fabs(glm::dot(u - a, n)) > tol || std::fabs(glm::dot(v - a, n)) > tol) return false;
        const double tu = glm::dot(u - a, dir) / len, tv = glm::dot(v - a, dir) / len;
        return std::min(len, std::max(tu, tv)) - std::max(0.0, std::min(tu, tv)) > tol;
    };
    auto tag_of = [&](const vec2& u, const vec2& v) -> const char* {
        if (strip == -2) {  // the union of every strip (shapeL/U/O's shape)
            for (const Edge& o : edges)
                if (o.d > 0 && on_edge(o, u, v)) return "setback.front";
            for (const Edge& o : edges)
                if (on_inset(o, u, v)) return "setback.back";
            return "setback.side";
        }
        if (strip >= 0 && std::size_t(strip) < edges.size()) {
            const Edge& e = edges[std::size_t(strip)];
            if (on_edge(e, u, v)) return "setback.front";
            if (on_inset(e, u, v)) return "setback.back";
            // An edge another strip shares lies between two strips: none.
            for (std::size_t j = 0; j < strips.size(); ++j) {
                if (int(j) == strip) continue;
                for (const geometry::Polygon& o : strips[j]) {
                    auto shares = [&](const geometry::Loop& l) {
                        for (std::size_t i = 0; i < l.size(); ++i)
                            if (overlap(l[i], l[(i + 1) % l.size()], u, v)) return true;
                        return false;
                    };
                    if (shares(o.outer)) return nullptr;
                    for (const auto& h : o.holes)
                        if (shares(h)) return nullptr;
                }
            }
            return "setback.side";
        }
        for (const Edge& o : edges)
            if (on_edge(o, u, v)) return "setback.remainder";
        for (const Edge& o : edges)
            if (on_inset(o, u, v)) return "setback.back";
        return "setback.side";
    };
    std::vector<std::vector<std::string>> out;
    auto tag_loop = [&](const geometry::Loop& l) {
        for (std::size_t i = 0; i < l.size(); ++i) {
            out.emplace_back();
            if (const char* t = tag_of(l[i], l[(i + 1) % l.size()])) out.back().emplace_back(t);
        }
    };
    tag_loop(p.outer);
    for (const auto& h : p.holes) tag_loop(h);
    return out;
}

void emit_setback(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth, const PolyMesh& faces,
                  const std::vector<FacePlane>& planes, const std::vector<FaceEdge>& edges,
                  const std::vector<EdgeSelector>& sels, const std::vector<int>& owner,
                  const std::vector<double>& dist) {
    // Per plane: its edges' distances and which strips are wanted.
    std::vector<std::vector<double>> pd(planes.size());
    std::vector<std::vector<char>> want(planes.size());
    std::vector<std::size_t> first(planes.size() + 1, 0);
    for (std::size_t e = 0; e < edges.size(); ++e) first[edges[e].plane + 1] = e + 1;
    for (std::size_t k = 1; k <= planes.size(); ++k) first[k] = std::max(first[k], first[k - 1]);
    for (std::size_t e = 0; e < edges.size(); ++e) {
        pd[edges[e].plane].push_back(dist[e]);
        // A part that deletes its shapes (`all = NIL`) needs no strips.
        bool made = false;
        if (owner[e] >= 0) {
            const Seq& seq = st.parts[std::size_t(owner[e])].seq;
            made = !seq.empty() && !(seq.size() == 1 && seq[0].kind == StmtKind::Nil);
        }
        want[edges[e].plane].push_back(made ? 1 : 0);
    }
    std::vector<geometry::EdgeInset> res(planes.size());
    for (std::size_t k = 0; k < planes.size(); ++k) res[k] = geometry::inset_edges(planes[k].poly, pd[k], want[k]);
    // The reference: setbacks tag the pieces' edges ("setback.front", ...),
    // and the pieces keep their faces' tags (only made when rules read tags).
    const bool tags = d.shared_.reads_tags;
    using EdgeTags = std::vector<std::vector<std::string>>;
    auto make = [&](std::vector<Face> fs, std::vector<EdgeTags> etags, const Part& part) {
        if (fs.empty()) return;
        Shape c = d.child_of(cur);
        PolyMesh pm;
        pm.faces = std::move(fs);
        if (tags) {
            auto g = std::make_shared<Geometry>();
            g->poly = std::move(pm);
            g->edit_labels().edge_tags = std::move(etags);
            if (cur.geom && !cur.geom->face_tags().empty())
                inherit_face_tags(d, *cur.geom, *g, source_faces_by_plane(faces, g->poly));
            c.geom = std::move(g);
        } else {
            c.geom = make_poly(std::move(pm));
        }
        fit_scope_to_geometry(c);
        d.run_part(st, part.seq, c, f, depth);
    };
    auto keep = [](const geometry::Polygon& p) { return p.outer.size() >= 3 && std::fabs(geometry::signed_area(p.outer)) > 1e-9; };
    for (std::size_t k = 0; k < st.parts.size() && !d.aborted_; ++k) {
        const Part& part = st.parts[k];
        std::vector<Face> all;
        std::vector<EdgeTags> all_tags;
        auto add = [&](std::size_t q, const geometry::Polygon& p, int strip) {
            if (!keep(p)) return;
            const FacePlane& fp = planes[q];
            Face fc = lift(fp, p, faces.faces[fp.face]);
            EdgeTags et;
            if (tags) et = setback_edge_tags(p, fp.poly, pd[q], strip, res[q].strips);
            if (part.merge) {
                all.push_back(std::move(fc));
                all_tags.push_back(std::move(et));
            } else {
                make({std::move(fc)}, {std::move(et)}, part);
            }
        };
        if (sels[k].kind == EdgeSelector::Remainder) {
            for (std::size_t q = 0; q < planes.size() && !d.aborted_; ++q)
                for (const geometry::Polygon& p : res[q].remainder) add(q, p, -1);
        } else {
            for (std::size_t e = 0; e < edges.size() && !d.aborted_; ++e) {
                if (owner[e] != int(k)) continue;
                const std::size_t q = edges[e].plane;
                for (const geometry::Polygon& p : res[q].strips[e - first[q]]) add(q, p, int(e - first[q]));
            }
        }
        if (part.merge) make(std::move(all), std::move(all_tags), part);
    }
}

/// Per-edge distances from argument `i`: a number for every edge, or an
/// array in face-edge order (missing entries: 0). False after an error.
bool edge_distances(Deriver& d, const Stmt& st, std::size_t i, Shape& cur, const Frame& f, std::size_t n,
                    std::vector<double>& out) {
    const Value v = d.eval(*st.args[i], cur, f);
    out.assign(n, 0.0);
    if (v.is_array()) {
        const Array& a = v.as_array();
        for (std::size_t k = 0; k < a.size(); ++k) {
            const double x = a[k].as_float();
            if (!std::isfinite(x)) {
                d.shared_.diags.error(st.args[i]->loc, "element " + std::to_string(k) + " of argument " +
                                                           std::to_string(i + 1) + " of '" + st.name + "' is " +
                                                           a[k].as_string() + ", not a finite number");
                return false;
            }
            if (k < n) out[k] = std::clamp(x, 0.0, kMaxCoordinate);
        }
        return true;
    }
    const double x = v.as_float();
    if (!std::isfinite(x)) {
        d.shared_.diags.error(st.args[i]->loc, "argument " + std::to_string(i + 1) + " of '" + st.name + "' is " +
                                                   v.as_string() + ", not a finite number");
        return false;
    }
    out.assign(n, std::clamp(x, 0.0, kMaxCoordinate));
    return true;
}

}  // namespace

namespace {

/// setback and setbackPerEdge once each edge has its distance: the block's
/// selectors pick the edges (an edge no part selects is not set back) and
/// the strips and remainder are made.
void setback_selected(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth, const PolyMesh& faces,
                      const std::vector<FacePlane>& planes, const std::vector<FaceEdge>& edges,
                      std::vector<double>& dist) {
    std::vector<EdgeSelector> sels = edge_selectors(d, st, cur, f);
    std::vector<int> owner = edge_owners(d, f, sels, edges, cur, faces, planes, uv_set_arg(d, st, 1, cur, f));
    for (std::size_t e = 0; e < edges.size(); ++e)
        if (owner[e] < 0) dist[e] = 0.0;
    emit_setback(d, st, cur, f, depth, faces, planes, edges, sels, owner, dist);
}

}  // namespace

bool ops::setback(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    PolyMesh faces;
    std::vector<FacePlane> planes = face_planes(cur, faces);
    std::vector<FaceEdge> edges = face_edges(planes);
    std::vector<double> dist;
    if (!edge_distances(d, st, 0, cur, f, edges.size(), dist)) return true;
    if (planes.empty()) return true;
    setback_selected(d, st, cur, f, depth, faces, planes, edges, dist);
    return true;
}

bool ops::setback_per_edge(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    PolyMesh faces;
    std::vector<FacePlane> planes = face_planes(cur, faces);
    std::vector<FaceEdge> edges = face_edges(planes);
    if (planes.empty()) return true;
    // The distance is evaluated once per face edge, on the edge's component
    // shape (as comp(fe) makes it): the edge as geometry, scope x along it,
    // y along the face normal, comp.index its face-edge index.
    std::vector<double> dist(edges.size(), 0.0);
    for (std::size_t e = 0; e < edges.size() && !d.aborted_; ++e) {
        Shape c = d.child_of(cur);
        c.comp_index = int(e);
        c.comp_total = int(edges.size());
        c.comp_sel = "all";
        Face ef;
        ef.outer = {edges[e].a3, edges[e].b3};
        PolyMesh pm;
        pm.faces.push_back(std::move(ef));
        c.geom = make_poly(std::move(pm));
        vec3 x = edges[e].b3 - edges[e].a3;
        if (glm::length(x) < 1e-12) continue;
        x = glm::normalize(x);
        const vec3 y = planes[edges[e].plane].n;
        realign_scope(c, mat3(x, y, glm::cross(x, y)));
        double v = 0.0;
        if (!finite_arg(d, st, 0, c, f, v)) return true;
        dist[e] = std::clamp(v, 0.0, kMaxCoordinate);
    }
    setback_selected(d, st, cur, f, depth, faces, planes, edges, dist);
    return true;
}

bool ops::setback_to_area(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    PolyMesh faces;
    std::vector<FacePlane> planes = face_planes(cur, faces);
    std::vector<FaceEdge> edges = face_edges(planes);
    double target = 0.0;
    if (!finite_arg(d, st, 0, cur, f, target)) return true;
    if (target <= 0.0) {
        d.shared_.diags.warning(st.args[0]->loc, "setbackToArea needs an area > 0; the remainder is empty");
        target = 0.0;
    }
    // setbackToArea(area [, minDistances [, maxDistances]] [, uvSet]): arrays are the bounds.
    std::vector<double> lo(edges.size(), 0.0), hi(edges.size(), kMaxCoordinate);
    int uv_set = 0;
    for (std::size_t i = 1, arrays = 0; i < st.args.size(); ++i) {
        const Value v = d.eval(*st.args[i], cur, f);
        if (!v.is_array()) {  // the uv set (uv selectors)
            uv_set = uv_set_arg(d, st, i, cur, f);
            continue;
        }
        std::vector<double>& out = arrays++ == 0 ? lo : hi;
        std::vector<double> got;
        if (!edge_distances(d, st, i, cur, f, edges.size(), got)) return true;
        // A missing entry of maxDistances does not bound its edge.
        const Array& a = v.as_array();
        for (std::size_t k = 0; k < edges.size(); ++k)
            if (&out == &lo || k < a.size()) out[k] = got[k];
    }
    if (planes.empty()) return true;
    std::vector<EdgeSelector> sels = edge_selectors(d, st, cur, f);
    std::vector<int> owner = edge_owners(d, f, sels, edges, cur, faces, planes, uv_set);
    // Distances: each selected edge's minimum plus a common offset t, within
    // its maximum; t is found by bisection on the remainder's area (which
    // shrinks as t grows). A target out of reach takes the nearest: no
    // offset when the shape is already smaller, the largest when even that
    // leaves more.
    auto dists_for = [&](double t) {
        std::vector<double> r(edges.size(), 0.0);
        for (std::size_t e = 0; e < edges.size(); ++e)
            if (owner[e] >= 0) r[e] = std::min(std::max(lo[e] + t, lo[e]), std::max(hi[e], lo[e]));
        return r;
    };
    auto rest_area = [&](const std::vector<double>& ds) {
        double a = 0.0;
        for (std::size_t q = 0, e0 = 0; q < planes.size(); ++q) {
            std::vector<double> pd;
            while (e0 < edges.size() && edges[e0].plane == q) pd.push_back(ds[e0++]);
            a += geometry::inset_edges_remainder_area(planes[q].poly, pd);
        }
        return a;
    };
    Box3 b;
    for (const FaceEdge& e : edges) b.extend(e.a3);
    const double extent = b.empty() ? 0.0 : glm::length(b.size());
    double t_lo = 0.0, t_hi = extent;
    if (rest_area(dists_for(0.0)) <= target) {
        t_hi = 0.0;
    } else if (rest_area(dists_for(extent)) > target) {
        t_lo = extent;
    } else {
        for (int it = 0; it < 48 && t_hi - t_lo > 1e-7 * std::max(1.0, extent); ++it) {
            const double mid = 0.5 * (t_lo + t_hi);
            (rest_area(dists_for(mid)) > target ? t_lo : t_hi) = mid;
        }
    }
    emit_setback(d, st, cur, f, depth, faces, planes, edges, sels, owner, dists_for(0.5 * (t_lo + t_hi)));
    return true;
}

namespace {

/// CityEngine's border faces of an offset: one quad per edge of the face,
/// between the edge and its offset line (the edge first, as the reference's
/// figures mark it), loops in order (the outer, then each hole). `s` is how
/// far each edge moves to its left, into the face (s > 0 shrinks; s < 0
/// grows, and the quads come out clockwise, turned over as CityEngine's
/// are). The corners are the mitre points of neighbouring offset lines; the
/// quads are used only when `in` (the offset, computed by the 2D kernel) is
/// exactly those mitre loops. Empty when the offset changed the face's
/// topology (a loop vanished or split, or a sharp corner was cut off): the
/// caller then takes the difference of the face and its offset as one border.
std::vector<geometry::Polygon> border_quads(const geometry::Polygon& face, const std::vector<geometry::Polygon>& in,
                                            double s) {
    if (in.size() != 1 || in[0].holes.size() != face.holes.size()) return {};
    std::vector<const std::vector<vec2>*> src{&face.outer}, dst{&in[0].outer};
    for (const auto& h : face.holes) src.push_back(&h);
    for (const auto& h : in[0].holes) dst.push_back(&h);
    double extent = 0.0;
    for (const vec2& p : face.outer) extent = std::max({extent, std::fabs(p.x), std::fabs(p.y)});
    const double tol = 1e-4 + 1e-7 * extent;
    std::vector<bool> used(dst.size(), false);
    std::vector<geometry::Polygon> quads;
    for (const std::vector<vec2>* loop : src) {
        const std::vector<vec2>& l = *loop;
        const std::size_t n = l.size();
        if (n < 3) return {};
        std::vector<vec2> m(n);
        for (std::size_t i = 0; i < n; ++i) {
            const vec2 e0 = l[i] - l[(i + n - 1) % n], e1 = l[(i + 1) % n] - l[i];
            if (glm::length(e0) <= 0.0 || glm::length(e1) <= 0.0) return {};
            const vec2 d0 = glm::normalize(e0), d1 = glm::normalize(e1);
            const vec2 n0(-d0.y, d0.x), n1(-d1.y, d1.x);
            const double denom = 1.0 + glm::dot(n0, n1);
            if (denom < 1e-6) return {};  // a hairpin corner: its mitre point is far away
            m[i] = l[i] + s * (n0 + n1) / denom;
        }
        // The result loop that is these mitre points, in order from any start.
        bool found = false;
        for (std::size_t k = 0; k < dst.size() && !found; ++k) {
            const std::vector<vec2>& r = *dst[k];
            if (used[k] || r.size() != n) continue;
            std::size_t j0 = 0;
            for (std::size_t j = 1; j < n; ++j)
                if (glm::length(r[j] - m[0]) < glm::length(r[j0] - m[0])) j0 = j;
            bool same = true;
            for (std::size_t i = 0; i < n && same; ++i) same = glm::length(r[(j0 + i) % n] - m[i]) <= tol;
            if (same) found = used[k] = true;
        }
        if (!found) return {};
        for (std::size_t i = 0; i < n; ++i) {
            geometry::Polygon q;
            q.outer = {l[i], l[(i + 1) % n], m[(i + 1) % n], m[i]};
            quads.push_back(std::move(q));
        }
    }
    return quads;
}

}  // namespace

bool ops::offset(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    if (!cur.geom || cur.geom->empty()) return false;
    double dist = 0.0;
    if (!finite_arg(d, st, 0, cur, f, dist)) return false;
    dist = std::clamp(dist, -kMaxCoordinate, kMaxCoordinate);
    std::string mode = st.args.size() > 1 ? d.eval(*st.args[1], cur, f).as_string() : "all";
    PolyMesh faces;
    std::vector<FacePlane> planes = face_planes(cur, faces);
    // Per face: the offset polygons (inside) and the border faces, the
    // difference of the face and its offset. Growing (dist > 0), the border
    // lies outside the face and is turned over (its normal points away), so
    // that inside + border = the face in both cases, as in CityEngine.
    PolyMesh inside, border;
    for (const FacePlane& fp : planes) {
        const Face& src = faces.faces[fp.face];
        std::vector<std::vector<vec2>> loops{fp.poly.outer};
        for (const auto& h : fp.poly.holes) loops.push_back(h);
        // CGA: offset(d) grows for d > 0, shrinks for d < 0; geometry::offset insets for d > 0.
        std::vector<geometry::Polygon> in;
        for (auto& pl : geometry::offset(loops, -dist)) {
            geometry::Polygon p;
            p.outer = std::move(pl[0]);
            for (std::size_t k = 1; k < pl.size(); ++k) p.holes.push_back(std::move(pl[k]));
            in.push_back(std::move(p));
        }
        if (mode != "border")
            for (const geometry::Polygon& p : in) inside.faces.push_back(lift(fp, p, src));
        if (mode == "inside" || dist == 0.0) continue;
        std::vector<geometry::Polygon> quads = border_quads(fp.poly, in, -dist);
        if (!quads.empty()) {
            for (const geometry::Polygon& p : quads) border.faces.push_back(lift(fp, p, src));
            continue;
        }
        const std::vector<geometry::Polygon> self{fp.poly};
        std::vector<geometry::Polygon> ring = dist < 0 ? geometry::boolean(self, in, geometry::BoolOp::Difference)
                                                       : geometry::boolean(in, self, geometry::BoolOp::Difference);
        for (const geometry::Polygon& p : ring) {
            if (p.outer.size() < 3) continue;
            Face fc = lift(fp, p, src);
            if (dist > 0) geometry::flip(fc);
            border.faces.push_back(std::move(fc));
        }
    }
    const GeometryPtr source = cur.geom;
    auto classed = [&](PolyMesh a, PolyMesh b) {
        auto g = std::make_shared<Geometry>();
        auto& classes = g->edit_labels().face_class;
        classes.assign(a.faces.size(), Geometry::FaceClass::Inside);
        classes.resize(a.faces.size() + b.faces.size(), Geometry::FaceClass::Border);
        g->poly = std::move(a);
        for (Face& fc : b.faces) g->poly.faces.push_back(std::move(fc));
        // The inside and border faces lie in their face's plane and keep its tags.
        if (d.shared_.reads_tags && !source->face_tags().empty())
            inherit_face_tags(d, *source, *g, source_faces_by_plane(faces, g->poly));
        return g;
    };
    if (!st.has_block) {
        // Inside faces first, then the border faces (the order comp(f) sees).
        cur.geom = classed(std::move(inside), std::move(border));
        fit_scope_to_geometry(cur);
        return false;
    }
    // proclod's block form, offset(d) { inside : A | border : B }, the same as
    // offset(d) comp(f) { inside = A | border = B }.
    for (const Part& p : st.parts) {
        std::string sel = p.key ? d.eval(*p.key, cur, f).as_string() : "inside";
        Shape c = d.child_of(cur);
        if (sel == "inside") c.geom = classed(inside, {});
        else if (sel == "border") c.geom = classed({}, border);
        else continue;
        if (c.geom->empty()) continue;
        fit_scope_to_geometry(c);
        d.run_part(st, p.seq, c, f, depth);
        if (d.aborted_) break;
    }
    return true;
}

// ---- innerRectangle, shapeL / shapeU / shapeO ----------------------------------------

namespace {

/// A planar face seen along the scope axis closest to its normal (w): its
/// loops in the plane of the other two (u, v), counter-clockwise seen from
/// the normal side; lifted back onto the face's own plane.
struct AxisPlane {
    int u = 0, v = 2, w = 1;
    bool flip = false;  ///< (u, v) is clockwise seen from the normal side
    vec3 n{0.0};
    double c = 0.0;     ///< plane: dot(n, p) = c
    geometry::Polygon poly;
};

bool axis_plane(const Face& fc, AxisPlane& pl) {
    if (fc.outer.size() < 3) return false;
    vec3 n = geometry::normal(fc.outer);
    if (glm::length(n) < 0.5) return false;
    const int w = std::fabs(n.y) >= std::fabs(n.x) && std::fabs(n.y) >= std::fabs(n.z) ? 1
                  : std::fabs(n.z) >= std::fabs(n.x)                                 ? 2
                                                                                     : 0;
    pl.w = w;
    pl.u = w == 0 ? 2 : 0;
    pl.v = w == 1 ? 2 : 1;
    vec3 eu(0.0), ev(0.0);
    eu[pl.u] = 1;
    ev[pl.v] = 1;
    pl.flip = glm::dot(glm::cross(eu, ev), n) < 0;
    pl.n = n;
    pl.c = glm::dot(n, fc.outer[0]);
    auto to2 = [&](const std::vector<vec3>& l) {
        geometry::Loop r;
        for (const vec3& q : l) r.emplace_back(q[pl.u], q[pl.v]);
        if (pl.flip) std::reverse(r.begin(), r.end());
        return r;
    };
    pl.poly.outer = to2(fc.outer);
    for (const auto& h : fc.holes)
        if (h.size() >= 3) pl.poly.holes.push_back(to2(h));
    return true;
}

Face axis_lift(const AxisPlane& pl, const geometry::Polygon& p, const Face& src) {
    auto lift = [&](const geometry::Loop& l) {
        std::vector<vec3> out;
        for (const vec2& q : l) {
            vec3 x(0.0);
            x[pl.u] = q.x;
            x[pl.v] = q.y;
            x[pl.w] = (pl.c - pl.n[pl.u] * q.x - pl.n[pl.v] * q.y) / pl.n[pl.w];
            out.push_back(x);
        }
        if (pl.flip) std::reverse(out.begin(), out.end());
        return out;
    };
    Face fc;
    fc.outer = lift(p.outer);
    for (const auto& h : p.holes) fc.holes.push_back(lift(h));
    if (!src.uvs.empty()) geometry::carry_uvs(src, fc);
    return fc;
}

geometry::Loop rotated(const geometry::Loop& l, double c, double s) {
    geometry::Loop r;
    r.reserve(l.size());
    for (const vec2& p : l) r.emplace_back(c * p.x - s * p.y, s * p.x + c * p.y);
    return r;
}

geometry::Polygon rotated(const geometry::Polygon& p, double c, double s) {
    geometry::Polygon r;
    r.outer = rotated(p.outer, c, s);
    for (const auto& h : p.holes) r.holes.push_back(rotated(h, c, s));
    return r;
}

/// The largest rectangle inside p with sides along the (u, v) axes, or, for
/// `along_edges`, with a side parallel to one of its edges: of each loop the
/// edges longer than a quarter of that loop's longest (as CityEngine).
geometry::Polygon inner_rectangle_of(const geometry::Polygon& p, bool along_edges) {
    std::vector<double> angles{0.0};
    if (along_edges) {
        angles.clear();
        auto add = [&](const geometry::Loop& l) {
            double longest = 0.0;
            for (std::size_t i = 0; i < l.size(); ++i) longest = std::max(longest, glm::length(l[(i + 1) % l.size()] - l[i]));
            for (std::size_t i = 0; i < l.size(); ++i) {
                const vec2 dv = l[(i + 1) % l.size()] - l[i];
                if (glm::length(dv) <= 0.25 * longest || glm::length(dv) <= 0.0) continue;
                // Directions a quarter turn apart give the same rectangles.
                double a = std::fmod(std::atan2(dv.y, dv.x) + 4.0 * M_PI, 0.5 * M_PI);
                bool seen = false;
                for (double b : angles) seen = seen || std::fabs(a - b) < 1e-9 || std::fabs(std::fabs(a - b) - 0.5 * M_PI) < 1e-9;
                if (!seen) angles.push_back(a);
            }
        };
        add(p.outer);
        for (const auto& h : p.holes) add(h);
        if (angles.empty()) angles.push_back(0.0);
    }
    geometry::Polygon best;
    double best_area = 0.0;
    for (double a : angles) {
        const double c = std::cos(a), s = std::sin(a);
        // Rotate by -a so the edge lies along u, find the axis-aligned rectangle, rotate back.
        const geometry::Polygon q = rotated(p, c, -s);
        vec2 lo, hi;
        geometry::largest_inner_rectangle({q}, lo, hi);
        const double ar = (hi.x - lo.x) * (hi.y - lo.y);
        if (hi.x > lo.x && hi.y > lo.y && ar > best_area * (1.0 + 1e-9)) {
            best_area = ar;
            best = rotated(geometry::rectangle(lo, hi), c, s);
        }
    }
    return best;
}

/// Runs a `shape` / `remainder` block: per face the shape polygons and the
/// rest; ':' makes a shape of each polygon, '=' one of all.
/// `shape_tags` and `rest_tags` (empty, or parallel to `shape` and `rest`):
/// the edge tags of each face (setback_edge_tags).
using FaceEdgeTags = std::vector<std::vector<std::string>>;
void emit_shape_remainder(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth,
                          const std::vector<std::vector<Face>>& shape, const std::vector<std::vector<Face>>& rest,
                          const PolyMesh& faces, const std::vector<std::vector<FaceEdgeTags>>& shape_tags = {},
                          const std::vector<std::vector<FaceEdgeTags>>& rest_tags = {}) {
    // The pieces lie in the planes of the shape's `faces` and keep their tags.
    const bool face_tags = d.shared_.reads_tags && cur.geom && !cur.geom->face_tags().empty();
    for (const Part& part : st.parts) {
        if (d.aborted_) break;
        const std::string sel = part.key ? d.eval(*part.key, cur, f).as_string() : "shape";
        if (sel != "remainder" && sel != "shape") continue;
        const auto& which = sel == "remainder" ? rest : shape;
        const auto& which_tags = sel == "remainder" ? rest_tags : shape_tags;
        std::vector<Face> all;
        std::vector<FaceEdgeTags> all_tags;
        auto make = [&](std::vector<Face> fs, std::vector<FaceEdgeTags> etags) {
            if (fs.empty()) return;
            Shape c = d.child_of(cur);
            PolyMesh pm;
            pm.faces = std::move(fs);
            if (!which_tags.empty() || face_tags) {
                auto g = std::make_shared<Geometry>();
                g->poly = std::move(pm);
                if (!which_tags.empty()) g->edit_labels().edge_tags = std::move(etags);
                if (face_tags) inherit_face_tags(d, *cur.geom, *g, source_faces_by_plane(faces, g->poly));
                c.geom = std::move(g);
            } else {
                c.geom = make_poly(std::move(pm));
            }
            fit_scope_to_geometry(c);
            d.run_part(st, part.seq, c, f, depth);
        };
        for (std::size_t q = 0; q < which.size(); ++q)
            for (std::size_t i = 0; i < which[q].size(); ++i) {
                const Face& fc = which[q][i];
                if (geometry::area(fc) < 1e-9) continue;
                FaceEdgeTags et;
                if (q < which_tags.size() && i < which_tags[q].size()) et = which_tags[q][i];
                if (part.merge) {
                    all.push_back(fc);
                    all_tags.push_back(std::move(et));
                } else if (!d.aborted_) {
                    make({fc}, {std::move(et)});
                }
            }
        if (part.merge) make(std::move(all), std::move(all_tags));
    }
}

}  // namespace

bool ops::inner_rectangle(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    if (!st.has_block) return false;
    const std::string align = st.args.empty() ? "scope" : d.eval(*st.args[0], cur, f).as_string();
    if (align != "scope" && align != "edge") {
        d.shared_.diags.error(st.args[0]->loc, "innerRectangle alignment must be scope or edge, got '" + align + "'");
        return true;
    }
    if (!cur.geom || cur.geom->empty()) return true;
    PolyMesh faces = geometry_faces(*cur.geom);
    std::vector<std::vector<Face>> shape, rest;
    for (const Face& fc : faces.faces) {
        AxisPlane pl;
        if (!axis_plane(fc, pl)) continue;
        const geometry::Polygon r = inner_rectangle_of(pl.poly, align == "edge");
        std::vector<Face> s1, r1;
        std::vector<geometry::Polygon> sh;
        if (r.outer.size() >= 3) sh.push_back(r);
        for (const geometry::Polygon& p : sh) s1.push_back(axis_lift(pl, p, fc));
        for (const geometry::Polygon& p : geometry::boolean({pl.poly}, sh, geometry::BoolOp::Difference))
            r1.push_back(axis_lift(pl, p, fc));
        shape.push_back(std::move(s1));
        rest.push_back(std::move(r1));
    }
    emit_shape_remainder(d, st, cur, f, depth, shape, rest, faces);
    return true;
}

namespace {

/// shapeL / shapeU / shapeO: a setback of the edges facing front, right, back
/// and left (comp(fe)'s selectors in the scope frame) by the given widths,
/// the shape being the union of the strips, per face.
bool shape_luo(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth, std::vector<const char*> sides) {
    if (!st.has_block) return false;
    std::vector<double> w;
    for (std::size_t i = 0; i < st.args.size(); ++i) {
        double x = 0.0;
        if (!finite_arg(d, st, i, cur, f, x)) return true;
        w.push_back(std::clamp(x, 0.0, kMaxCoordinate));
    }
    PolyMesh faces;
    std::vector<FacePlane> planes = face_planes(cur, faces);
    std::vector<FaceEdge> edges = face_edges(planes);
    std::vector<std::vector<Face>> shape(planes.size()), rest(planes.size());
    // The reference: shapeL/U/O tag their pieces' edges as setback does.
    const bool tags = d.shared_.reads_tags;
    std::vector<std::vector<FaceEdgeTags>> shape_tags(tags ? planes.size() : 0), rest_tags(tags ? planes.size() : 0);
    std::vector<double> pd;
    std::size_t e = 0;
    for (std::size_t q = 0; q < planes.size(); ++q) {
        pd.clear();
        for (; e < edges.size() && edges[e].plane == q; ++e) {
            double dist = 0.0;
            for (std::size_t k = 0; k < sides.size() && k < w.size(); ++k)
                if (selector_matches(sides[k], int(e), edges[e].out_scope, cur.rot * edges[e].out_scope)) {
                    dist = w[k];
                    break;
                }
            pd.push_back(dist);
        }
        std::vector<char> want(pd.size());
        for (std::size_t k = 0; k < pd.size(); ++k) want[k] = pd[k] > 0.0;
        geometry::EdgeInset r = geometry::inset_edges(planes[q].poly, pd, want);
        std::vector<geometry::Polygon> strips;
        for (auto& sv : r.strips)
            for (auto& p : sv) strips.push_back(std::move(p));
        const Face& src = faces.faces[planes[q].face];
        for (const geometry::Polygon& p : geometry::boolean(strips, {}, geometry::BoolOp::Union)) {
            shape[q].push_back(lift(planes[q], p, src));
            if (tags) shape_tags[q].push_back(setback_edge_tags(p, planes[q].poly, pd, -2, {}));
        }
        for (const geometry::Polygon& p : r.remainder) {
            rest[q].push_back(lift(planes[q], p, src));
            if (tags) rest_tags[q].push_back(setback_edge_tags(p, planes[q].poly, pd, -1, {}));
        }
    }
    emit_shape_remainder(d, st, cur, f, depth, shape, rest, faces, shape_tags, rest_tags);
    return true;
}

}  // namespace

bool ops::shape_l(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    return shape_luo(d, st, cur, f, depth, {"front", "left"});
}

bool ops::shape_u(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    return shape_luo(d, st, cur, f, depth, {"front", "right", "left"});
}

bool ops::shape_o(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    return shape_luo(d, st, cur, f, depth, {"front", "right", "back", "left"});
}

// ---- reverseNormals ----------------------------------------------------------------

bool ops::reverse_normals(Deriver& d, const Stmt& st, Shape& cur, const Frame&, int) {
    if (!cur.geom) return false;
    if (cur.geom->asset) {  // as the reshaping operations (ops_cleanup.cpp)
        warn_asset_kept(d, st);
        return false;
    }
    auto g = std::make_shared<Geometry>(*cur.geom);
    geometry::flip(g->poly);
    cur.geom = g;
    return false;
}

}  // namespace proclod::interp
