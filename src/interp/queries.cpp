// Shape attributes read by name (scope.*, pivot.*, split.*, comp.*, initialShape.*,
// material.*, geometry.*, shape.*) and the constants pi, nan, inf.
#include "interp/fns.hpp"
#include "interp/numbers.hpp"

#include "geometry/rotation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace proclod::interp {

// ---- scope ---------------------------------------------------------------------

Value queries::scope_sx(Deriver&, Shape& s) { return Value(s.size.x); }
Value queries::scope_sy(Deriver&, Shape& s) { return Value(s.size.y); }
Value queries::scope_sz(Deriver&, Shape& s) { return Value(s.size.z); }

namespace {

/// `v` with the rounding noise of frame changes (below 1e-9 m) read as 0.
vec3 snapped(vec3 v) {
    for (int k = 0; k < 3; ++k)
        if (std::fabs(v[k]) < 1e-9) v[k] = 0.0;
    return v;
}

/// The scope's origin relative to the pivot, in the pivot's axes (scope.t).
vec3 scope_t(const Shape& s) { return snapped(glm::transpose(pivot_axes(s)) * (s.origin - s.pivot_origin)); }
/// The scope's orientation relative to the pivot as CGA Euler angles (scope.r).
vec3 scope_r(const Shape& s) { return geometry::euler_angles(glm::transpose(pivot_axes(s)) * s.rot); }
/// The pivot in object coordinates (pivot.p, pivot.o).
vec3 pivot_p(const Deriver& d, const Shape& s) {
    return snapped(glm::transpose(d.object_rot_) * (s.pivot_origin - d.object_origin_));
}
vec3 pivot_o(const Deriver& d, const Shape& s) {
    return geometry::euler_angles(glm::transpose(d.object_rot_) * pivot_axes(s));
}

}  // namespace

Value queries::scope_tx(Deriver&, Shape& s) { return Value(scope_t(s).x); }
Value queries::scope_ty(Deriver&, Shape& s) { return Value(scope_t(s).y); }
Value queries::scope_tz(Deriver&, Shape& s) { return Value(scope_t(s).z); }
Value queries::scope_rx(Deriver&, Shape& s) { return Value(scope_r(s).x); }
Value queries::scope_ry(Deriver&, Shape& s) { return Value(scope_r(s).y); }
Value queries::scope_rz(Deriver&, Shape& s) { return Value(scope_r(s).z); }
// The world y of the scope's origin.
Value queries::scope_elevation(Deriver&, Shape& s) { return Value(s.origin.y); }

// ---- pivot and object frame -----------------------------------------------------

Value queries::pivot_px(Deriver& d, Shape& s) { return Value(pivot_p(d, s).x); }
Value queries::pivot_py(Deriver& d, Shape& s) { return Value(pivot_p(d, s).y); }
Value queries::pivot_pz(Deriver& d, Shape& s) { return Value(pivot_p(d, s).z); }
Value queries::pivot_ox(Deriver& d, Shape& s) { return Value(pivot_o(d, s).x); }
Value queries::pivot_oy(Deriver& d, Shape& s) { return Value(pivot_o(d, s).y); }
Value queries::pivot_oz(Deriver& d, Shape& s) { return Value(pivot_o(d, s).z); }
// initialShape.origin: the object frame in world coordinates.
Value queries::initial_shape_origin_px(Deriver& d, Shape&) { return Value(d.object_origin_.x); }
Value queries::initial_shape_origin_py(Deriver& d, Shape&) { return Value(d.object_origin_.y); }
Value queries::initial_shape_origin_pz(Deriver& d, Shape&) { return Value(d.object_origin_.z); }
Value queries::initial_shape_origin_ox(Deriver& d, Shape&) { return Value(geometry::euler_angles(d.object_rot_).x); }
Value queries::initial_shape_origin_oy(Deriver& d, Shape&) { return Value(geometry::euler_angles(d.object_rot_).y); }
Value queries::initial_shape_origin_oz(Deriver& d, Shape&) { return Value(geometry::euler_angles(d.object_rot_).z); }

// ---- split, comp, initial shape ---------------------------------------------------

Value queries::split_index(Deriver&, Shape& s) { return Value(double(s.split_index)); }
Value queries::split_total(Deriver&, Shape& s) { return Value(double(s.split_total)); }
Value queries::comp_index(Deriver&, Shape& s) { return Value(double(s.comp_index)); }
Value queries::comp_total(Deriver&, Shape& s) { return Value(double(s.comp_total)); }
Value queries::comp_sel(Deriver&, Shape& s) { return Value(s.comp_sel); }
Value queries::initial_shape_origin(Deriver&, Shape&) { return Value(0.0); }
Value queries::initial_shape_name(Deriver& d, Shape&) { return Value(d.lot_.name); }

// ---- material ------------------------------------------------------------------

Value queries::material_name(Deriver&, Shape& s) { return Value(s.material ? s.material->name : std::string()); }
// The colour as set (sRGB), not the linear one kept for rendering.
Value queries::material_color_r(Deriver&, Shape& s) { return Value(s.material ? s.material->srgb.r : 1.0); }
Value queries::material_color_g(Deriver&, Shape& s) { return Value(s.material ? s.material->srgb.g : 1.0); }
Value queries::material_color_b(Deriver&, Shape& s) { return Value(s.material ? s.material->srgb.b : 1.0); }
Value queries::material_color_rgb(Deriver&, Shape& s) {
    const glm::dvec3 c = s.material ? s.material->srgb : glm::dvec3(1.0);
    auto byte = [](double v) { return int(to_integer(std::round(std::clamp(v, 0.0, 1.0) * 255), 0, 255).value_or(0)); };
    char buf[16];
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b));
    return Value(std::string(buf));
}
Value queries::material_opacity(Deriver&, Shape& s) { return Value(s.material ? double(s.material->mat.color.a) : 1.0); }
Value queries::material_colormap(Deriver&, Shape& s) { return Value(s.material ? s.material->mat.texture : std::string()); }
Value queries::material_metallic(Deriver&, Shape& s) { return Value(s.material ? double(s.material->mat.metallic) : 0.0); }
Value queries::material_roughness(Deriver&, Shape& s) {
    return Value(s.material ? double(s.material->mat.roughness) : 0.8);
}

// ---- geometry ------------------------------------------------------------------

Value queries::geometry_area(Deriver&, Shape& s) { return Value(s.geom ? interp::geometry_area(*s.geom) : 0.0); }
Value queries::geometry_height(Deriver&, Shape& s) { return Value(s.geom ? geometry_bounds(*s.geom).size().y : 0.0); }
Value queries::geometry_n_vertices(Deriver&, Shape& s) { return Value(double(s.geom ? corner_count(*s.geom) : 0)); }
Value queries::geometry_n_faces(Deriver&, Shape& s) { return Value(s.geom ? double(s.geom->poly.faces.size()) : 0.0); }
Value queries::geometry_is_rectangular(Deriver&, Shape& s) { return Value(s.geom && is_rectangular(*s.geom)); }
Value queries::geometry_is_planar(Deriver&, Shape& s) { return Value(s.geom && s.geom->poly.faces.size() == 1); }
Value queries::geometry_is_closed(Deriver&, Shape& s) { return Value(s.geom && s.geom->poly.faces.size() > 3); }
Value queries::geometry_is_concave(Deriver&, Shape&) { return Value(false); }

// ---- randomness, constants, the shape's symbol and tags ----------------------------

Value queries::seedian(Deriver& d, Shape& s) { return Value(d.rand01(s)); }
Value queries::pi(Deriver&, Shape&) { return Value(M_PI); }
Value queries::nan(Deriver&, Shape&) { return Value(std::nan("")); }
Value queries::inf(Deriver&, Shape&) { return Value(HUGE_VAL); }
Value queries::shape_symbol(Deriver& d, Shape& s) { return Value(d.shared_.program.names[s.symbol]); }
Value queries::shape_tags(Deriver& d, Shape& s) {
    Array r;
    for (std::uint32_t t : d.tag_set(s.tags)) r.push_back(Value(d.shared_.program.names[t]));
    return Value(std::move(r));
}

}  // namespace proclod::interp
