// convert(): positions and orientations between the scope, pivot, object and
// world frames (the frames of ops_scope.cpp: see object_frame and Shape's
// pivot).
#include "interp/fns.hpp"

#include "geometry/rotation.hpp"

#include <cmath>

namespace proclod::interp {

using ast::Expr;
using Args = std::span<const Value>;

namespace {

struct Rigid {
    vec3 origin;
    mat3 axes;
};

bool frame_named(const Deriver& d, const Shape& s, const std::string& name, Rigid& out) {
    if (name == "scope") out = {s.origin, s.rot};  // its axes only: the size does not scale
    else if (name == "pivot") out = {s.pivot_origin, pivot_axes(s)};
    else if (name == "object") out = {d.object_origin_, d.object_rot_};
    else if (name == "world") out = {vec3(0.0), mat3(1.0)};
    else return false;
    return true;
}

}  // namespace

// convert(coordinate, from, to, type, x, y, z) or convert(from, to, type, [x, y, z]):
// a position (pos) or CGA Euler angles (orient) given in `from` expressed in `to`.
Value fns::convert(Deriver& d, const Expr& call, Shape& s, Args a) {
    const bool one = a.size() == 7;
    if (!one && a.size() != 4) {
        d.shared_.diags.error(call.loc, "convert takes (coordinate, from, to, type, x, y, z) or (from, to, type, "
                                        "[x, y, z]), not " + std::to_string(a.size()) + " arguments");
        return Value(std::nan(""));
    }
    const std::size_t k = one ? 1 : 0;
    int coord = -1;
    if (one) {
        const std::string c = a[0].as_string();
        coord = c == "x" ? 0 : c == "y" ? 1 : c == "z" ? 2 : -1;
        if (coord < 0) {
            d.shared_.diags.error(call.loc, "convert coordinate must be x, y or z, not '" + c + "'");
            return Value(std::nan(""));
        }
    }
    Rigid from, to;
    const std::string fname = a[k].as_string(), tname = a[k + 1].as_string(), type = a[k + 2].as_string();
    if (!frame_named(d, s, fname, from) || !frame_named(d, s, tname, to)) {
        d.shared_.diags.error(call.loc, "convert coordinate systems must be scope, pivot, object or world, not '" +
                                            (frame_named(d, s, fname, from) ? tname : fname) + "'");
        return Value(std::nan(""));
    }
    if (type != "pos" && type != "orient") {
        d.shared_.diags.error(call.loc, "convert type must be pos or orient, not '" + type + "'");
        return Value(std::nan(""));
    }
    vec3 v;
    if (one) {
        v = vec3(a[4].as_float(), a[5].as_float(), a[6].as_float());
    } else {
        const Array& arr = a[3].as_array();
        if (!a[3].is_array() || arr.size() != 3) {
            d.shared_.diags.error(call.loc, "convert coordinates must be an array of 3 numbers");
            return Value(std::nan(""));
        }
        v = vec3(arr[0].as_float(), arr[1].as_float(), arr[2].as_float());
    }
    const mat3 to_inv = glm::transpose(to.axes);
    vec3 r;
    if (type == "pos") r = to_inv * (from.origin + from.axes * v - to.origin);
    else r = geometry::euler_angles(to_inv * from.axes * geometry::euler_rotation(v));
    for (int i = 0; i < 3; ++i)
        if (std::fabs(r[i]) < 1e-9) r[i] = 0.0;
    if (one) return Value(r[coord]);
    return Value(Array{Value(r.x), Value(r.y), Value(r.z)});
}

}  // namespace proclod::interp
