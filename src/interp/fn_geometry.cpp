// Built-in functions: geometry measures (geometry.area(), ...) and the
// occlusion and context queries.
#include "interp/fns.hpp"

#include "geometry/polygon.hpp"

#include <cmath>

namespace proclod::interp {

using ast::Expr;
using Args = std::span<const Value>;

double geometry_area(const Geometry& g) {
    double a = 0.0;
    if (g.asset) {
        const TriMesh& m = g.asset->mesh;
        for (std::size_t i = 0; i + 2 < m.indices.size(); i += 3) {
            vec3 p0 = vec3(g.asset_xform * glm::dvec4(vec3(m.positions[m.indices[i]]), 1.0));
            vec3 p1 = vec3(g.asset_xform * glm::dvec4(vec3(m.positions[m.indices[i + 1]]), 1.0));
            vec3 p2 = vec3(g.asset_xform * glm::dvec4(vec3(m.positions[m.indices[i + 2]]), 1.0));
            a += 0.5 * glm::length(glm::cross(p1 - p0, p2 - p0));
        }
        return a;
    }
    for (const Face& f : g.poly.faces) a += geometry::area(f);
    return a;
}

bool is_rectangular(const Geometry& g) {
    if (g.asset || g.poly.faces.size() != 1) return false;
    const Face& f = g.poly.faces[0];
    if (f.outer.size() != 4 || !f.holes.empty()) return false;
    for (int i = 0; i < 4; ++i) {
        vec3 a = f.outer[(i + 1) % 4] - f.outer[i], b = f.outer[(i + 2) % 4] - f.outer[(i + 1) % 4];
        double la = glm::length(a), lb = glm::length(b);
        if (la < 1e-12 || lb < 1e-12 || std::fabs(glm::dot(a, b)) > 1e-3 * la * lb) return false;
    }
    return true;
}

std::size_t corner_count(const Geometry& g) {
    std::size_t n = 0;
    for (const Face& fc : g.poly.faces) n += fc.outer.size();
    return n;
}

// ---- geometry ----------------------------------------------------------------------

Value fns::geometry_area(Deriver&, const Expr&, Shape& s, Args) {
    return Value(s.geom ? interp::geometry_area(*s.geom) : 0.0);
}
Value fns::geometry_height(Deriver&, const Expr&, Shape& s, Args) {
    return Value(s.geom ? geometry_bounds(*s.geom).size().y : 0.0);
}
Value fns::geometry_du(Deriver&, const Expr&, Shape& s, Args) { return Value(s.size.x); }
Value fns::geometry_dv(Deriver&, const Expr&, Shape& s, Args) { return Value(s.size.y > 0 ? s.size.y : s.size.z); }
Value fns::geometry_n_vertices(Deriver&, const Expr&, Shape& s, Args) {
    return Value(double(s.geom ? corner_count(*s.geom) : 0));
}
Value fns::geometry_n_faces(Deriver&, const Expr&, Shape& s, Args) {
    return Value(s.geom ? double(s.geom->poly.faces.size()) : 0.0);
}
Value fns::geometry_is_rectangular(Deriver&, const Expr&, Shape& s, Args) {
    return Value(s.geom && is_rectangular(*s.geom));
}
Value fns::geometry_is_planar(Deriver&, const Expr&, Shape& s, Args) {
    return Value(s.geom && s.geom->poly.faces.size() == 1);
}
Value fns::geometry_is_closed(Deriver&, const Expr&, Shape& s, Args) {
    return Value(s.geom && s.geom->poly.faces.size() > 3);
}
Value fns::geometry_angle(Deriver&, const Expr&, Shape&, Args) { return Value(0.0); }

// ---- occlusion and context (no other shapes are known: nothing is hit) -------------

Value fns::inside(Deriver&, const Expr&, Shape&, Args) { return Value(false); }
Value fns::overlaps(Deriver&, const Expr&, Shape&, Args) { return Value(false); }
Value fns::touches(Deriver&, const Expr&, Shape&, Args) { return Value(false); }
Value fns::occlusion_query(Deriver&, const Expr&, Shape&, Args) { return Value(false); }
Value fns::context_count(Deriver&, const Expr&, Shape&, Args) { return Value(0.0); }
Value fns::minimum_distance(Deriver&, const Expr&, Shape&, Args) { return Value(HUGE_VAL); }

}  // namespace proclod::interp
