// Operations on polygons: extrude, offset, setback, innerRectangle and
// shapeL / shapeU / shapeO, reverseNormals; footprint and envelope (not
// supported yet).
#include "interp/ops.hpp"

#include "geometry/boolean2d.hpp"
#include "geometry/polygon.hpp"

#include <algorithm>
#include <cmath>

namespace proclod::interp {

using namespace ast;
using builtins::Op;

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

bool ops::setback(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    if (!cur.geom || cur.geom->poly.faces.empty()) return true;
    const Face& face = cur.geom->poly.faces[0];
    vec3 n = geometry::normal(face.outer);
    if (glm::length(n) < 0.5) return true;
    double dist = 0.0;
    if (!finite_arg(d, st, 0, cur, f, dist)) return true;
    dist = std::clamp(dist, 0.0, kMaxCoordinate);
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
        if (std::fabs(geometry::signed_area(poly2)) < 1e-9) return;
        Shape c = d.child_of(cur);
        Face fc;
        for (const vec2& q : poly2) fc.outer.push_back(o + ex * q.x + ey * q.y);
        PolyMesh pm;
        pm.faces.push_back(std::move(fc));
        c.geom = make_poly(std::move(pm));
        fit_scope_to_geometry(c);
        d.run_part(st, st.parts[part].seq, c, f, depth);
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

bool ops::offset(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    if (!cur.geom || cur.geom->poly.faces.empty()) return false;
    const Face& face = cur.geom->poly.faces[0];
    vec3 n = geometry::normal(face.outer);
    if (glm::length(n) < 0.5) return false;
    double dist = 0.0;
    if (!finite_arg(d, st, 0, cur, f, dist)) return false;
    dist = std::clamp(dist, -kMaxCoordinate, kMaxCoordinate);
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
    // CGA: offset(d) grows for d > 0, shrinks for d < 0; geometry::offset insets for d > 0.
    auto result = geometry::offset(loops, -dist);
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
            for (const Face& in : inside.faces) fc.holes.push_back(geometry::reversed(in.outer));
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
            for (const Face& in : inside.faces) fc.holes.push_back(geometry::reversed(in.outer));
            PolyMesh pm;
            pm.faces.push_back(std::move(fc));
            c.geom = make_poly(std::move(pm));
        } else {
            continue;
        }
        if (c.geom->empty()) continue;
        fit_scope_to_geometry(c);
        d.run_part(st, p.seq, c, f, depth);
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
    std::vector<geometry::Polygon> polys;
};

bool to_plane(const Shape& s, Plane2D& pl) {
    if (!s.geom || s.geom->asset || s.geom->poly.faces.empty()) return false;
    vec3 n = geometry::normal(s.geom->poly.faces[0].outer);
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
        geometry::Polygon p;
        for (const vec3& q : f.outer) p.outer.emplace_back(q[pl.u], q[pl.v]);
        for (const auto& h : f.holes) {
            geometry::Loop l;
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

PolyMesh from_plane(const Plane2D& pl, const std::vector<geometry::Polygon>& ps) {
    PolyMesh m;
    auto lift = [&](const geometry::Loop& l) {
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
    for (const geometry::Polygon& p : ps) {
        Face f;
        f.outer = lift(p.outer);
        for (const auto& h : p.holes) f.holes.push_back(lift(h));
        m.faces.push_back(std::move(f));
    }
    return m;
}

bool subshape(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth, Op op) {
    Plane2D pl;
    if (!to_plane(cur, pl)) {
        d.shared_.diags.warning(st.loc, "'" + st.name + "' needs a planar polygon; nothing made");
        return true;
    }
    Box3 b;
    for (const auto& p : pl.polys)
        for (const vec2& q : p.outer) b.extend(vec3(q, 0.0));
    vec2 lo(b.min), hi(b.max);
    std::vector<geometry::Polygon> shape;
    if (op == Op::InnerRectangle) {
        vec2 rlo, rhi;
        geometry::largest_inner_rectangle(pl.polys, rlo, rhi);
        if (rhi.x > rlo.x && rhi.y > rlo.y) shape.push_back(geometry::rectangle(rlo, rhi));
    } else {
        // Strip widths: a negative one is 0, one wider than the shape is the shape.
        std::vector<double> w;
        const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
        for (std::size_t i = 0; i < st.args.size(); ++i) {
            double x = 0.0;
            if (!finite_arg(d, st, i, cur, f, x)) return true;
            w.push_back(std::clamp(x, 0.0, extent));
        }
        // In the scope's (u, v) plane the front edge is at high v (lots) or low v (facades: bottom).
        bool lot = pl.w == 1;
        auto front = [&](double t) { return lot ? geometry::rectangle(vec2(lo.x, hi.y - t), hi) : geometry::rectangle(lo, vec2(hi.x, lo.y + t)); };
        auto back = [&](double t) { return lot ? geometry::rectangle(lo, vec2(hi.x, lo.y + t)) : geometry::rectangle(vec2(lo.x, hi.y - t), hi); };
        auto left = [&](double t) { return geometry::rectangle(lo, vec2(lo.x + t, hi.y)); };
        auto right = [&](double t) { return geometry::rectangle(vec2(hi.x - t, lo.y), hi); };
        std::vector<geometry::Polygon> strips;
        if (op == Op::ShapeL) strips = {front(w[0]), left(w[1])};
        else if (op == Op::ShapeU) strips = {front(w[0]), right(w[1]), left(w[2])};
        else strips = {front(w[0]), right(w[1]), back(w[2]), left(w[3])};
        std::vector<geometry::Polygon> u = geometry::boolean(strips, {}, geometry::BoolOp::Union);
        shape = geometry::boolean(pl.polys, u, geometry::BoolOp::Intersection);
    }
    std::vector<geometry::Polygon> rest = geometry::boolean(pl.polys, shape, geometry::BoolOp::Difference);
    for (const Part& part : st.parts) {
        std::string sel = part.key ? d.eval(*part.key, cur, f).as_string() : "shape";
        const std::vector<geometry::Polygon>& which = sel == "remainder" ? rest : shape;
        if (sel != "remainder" && sel != "shape") continue;
        if (geometry::area(which) < 1e-9) continue;
        Shape c = d.child_of(cur);
        c.geom = make_poly(from_plane(pl, which));
        fit_scope_to_geometry(c);
        d.run_part(st, part.seq, c, f, depth);
        if (d.aborted_) break;
    }
    return true;
}

}  // namespace

bool ops::inner_rectangle(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    return st.has_block && subshape(d, st, cur, f, depth, Op::InnerRectangle);
}

bool ops::shape_l(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    return st.has_block && subshape(d, st, cur, f, depth, Op::ShapeL);
}

bool ops::shape_u(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    return st.has_block && subshape(d, st, cur, f, depth, Op::ShapeU);
}

bool ops::shape_o(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    return st.has_block && subshape(d, st, cur, f, depth, Op::ShapeO);
}

// ---- reverseNormals ----------------------------------------------------------------

bool ops::reverse_normals(Deriver&, const Stmt&, Shape& cur, const Frame&, int) {
    if (!cur.geom || cur.geom->asset) return false;
    auto g = std::make_shared<Geometry>(*cur.geom);
    geometry::flip(g->poly);
    cur.geom = g;
    return false;
}

}  // namespace proclod::interp
