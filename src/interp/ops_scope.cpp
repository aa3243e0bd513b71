// The scope and its transformations: s, t, r, center, translate, rotate,
// rotateScope, setPivot, mirror, mirrorScope, alignScopeToAxes and
// alignScopeToGeometry.
#include "interp/numbers.hpp"
#include "interp/ops.hpp"

#include "geometry/rotation.hpp"

#include "geometry/polygon.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace proclod::interp {

using namespace ast;

double size_arg(Deriver& d, const Expr& e, Shape& s, const Frame& f, double ref) {
    if (e.kind == ExprKind::Relative) return d.eval_float(*e.kids[0], s, f) * ref;
    return d.eval_float(e, s, f);
}

namespace {

/// r(x, y, z), r(scopeCenter|scopeOrigin, x, y, z) and rotateScope(x, y, z).
bool rotate_by(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, bool scope_only) {
    std::size_t a0 = st.args.size() == 4 ? 1 : 0;
    bool about_center = a0 == 1 && d.eval(*st.args[0], cur, f).as_string() == "scopeCenter";
    vec3 ang(d.eval_float(*st.args[a0], cur, f), d.eval_float(*st.args[a0 + 1], cur, f),
             d.eval_float(*st.args[a0 + 2], cur, f));
    if (!finite3(ang)) {
        d.shared_.diags.error(st.loc, "rotation angle is not a finite number");
        return false;
    }
    mat3 r = geometry::euler_rotation(ang);
    if (scope_only) {
        realign_scope(cur, r);
        return false;
    }
    vec3 center = cur.origin + cur.rot * (cur.size * 0.5);
    cur.rot = cur.rot * r;
    if (about_center) cur.origin = center - cur.rot * (cur.size * 0.5);
    return false;
}

}  // namespace

bool ops::scale(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    vec3 ns;
    for (int i = 0; i < 3; ++i) ns[i] = size_arg(d, *st.args[std::size_t(i)], cur, f, cur.size[i]);
    if (!finite3(ns)) {
        d.shared_.diags.error(st.loc, "s() size is not a finite number");
        return false;
    }
    vec3 k;
    for (int i = 0; i < 3; ++i) k[i] = cur.size[i] > 1e-12 ? ns[i] / cur.size[i] : 1.0;
    transform_geometry(cur, glm::scale(mat4(1.0), k));
    cur.size = ns;
    return false;
}

bool ops::translate(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    vec3 t;
    for (int i = 0; i < 3; ++i) t[i] = size_arg(d, *st.args[std::size_t(i)], cur, f, cur.size[i]);
    if (!finite3(t)) {
        d.shared_.diags.error(st.loc, "t() offset is not a finite number");
        return false;
    }
    cur.origin += cur.rot * t;
    return false;
}

bool ops::rotate(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    return rotate_by(d, st, cur, f, false);
}

bool ops::rotate_scope(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    return rotate_by(d, st, cur, f, true);
}

bool ops::center(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    std::string axes = d.eval(*st.args[0], cur, f).as_string();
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

bool ops::translate_cs(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    std::string mode = d.eval(*st.args[0], cur, f).as_string(), cs = d.eval(*st.args[1], cur, f).as_string();
    vec3 t;
    for (int i = 0; i < 3; ++i)
        if (!finite_arg(d, st, std::size_t(2 + i), cur, f, t[i])) return false;
    if (cs == "scope") cur.origin = (mode == "abs" ? cur.prev_origin : cur.origin) + cur.rot * t;
    else cur.origin = mode == "abs" ? t : cur.origin + t;
    return false;
}

bool ops::rotate_cs(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    std::string cs = d.eval(*st.args[1], cur, f).as_string();
    vec3 ang;
    for (int i = 0; i < 3; ++i)
        if (!finite_arg(d, st, std::size_t(2 + i), cur, f, ang[i])) return false;
    mat3 r = geometry::euler_rotation(ang);
    if (cs == "scope") cur.rot = cur.rot * r;
    else {
        cur.origin = r * cur.origin;
        cur.rot = r * cur.rot;
    }
    return false;
}

bool ops::set_pivot(Deriver&, const Stmt&, Shape&, const Frame&, int) { return false; }

bool ops::mirror(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    vec3 k(d.eval(*st.args[0], cur, f).as_bool() ? -1 : 1, d.eval(*st.args[1], cur, f).as_bool() ? -1 : 1,
           d.eval(*st.args[2], cur, f).as_bool() ? -1 : 1);
    mat4 m = glm::translate(mat4(1.0), vec3(k.x < 0 ? cur.size.x : 0, k.y < 0 ? cur.size.y : 0, k.z < 0 ? cur.size.z : 0));
    m = m * glm::scale(mat4(1.0), k);
    transform_geometry(cur, m);
    if (k.x * k.y * k.z < 0 && cur.geom && !cur.geom->asset) {
        auto g = std::make_shared<Geometry>(*cur.geom);
        geometry::flip(g->poly);
        cur.geom = g;
    }
    return false;
}

bool ops::mirror_scope(Deriver&, const Stmt&, Shape&, const Frame&, int) { return false; }

bool ops::align_scope_to_axes(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    std::string a = st.args.empty() ? "xyz" : d.eval(*st.args[0], cur, f).as_string();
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

bool ops::align_scope_to_geometry(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    if (!cur.geom || cur.geom->poly.faces.empty()) return false;
    std::string up = d.eval(*st.args[0], cur, f).as_string();
    Value fi = d.eval(*st.args[1], cur, f);
    std::size_t face = 0;
    const auto& fs = cur.geom->poly.faces;
    // Face and edge indices wrap around; negative ones are 0, NaN is an error.
    auto wrapped = [&](double x, std::size_t n, const char* what) -> std::optional<std::size_t> {
        const std::optional<std::int64_t> k = to_integer(x, 0, std::numeric_limits<std::int64_t>::max());
        if (!k) {
            d.shared_.diags.error(st.loc, std::string("alignScopeToGeometry ") + what + " index is not a number");
            return std::nullopt;
        }
        return std::size_t(*k) % n;
    };
    if (fi.is_float()) {
        const std::optional<std::size_t> k = wrapped(fi.as_float(), fs.size(), "face");
        if (!k) return false;
        face = *k;
    } else if (fi.as_string() == "largestArea") {
        for (std::size_t i = 0; i < fs.size(); ++i)
            if (geometry::area(fs[i]) > geometry::area(fs[face])) face = i;
    }
    const Face& fc = fs[face];
    if (fc.outer.empty()) return false;
    std::size_t edge = 0;
    if (st.args.size() > 2) {
        const std::optional<std::size_t> k = wrapped(d.eval_float(*st.args[2], cur, f), fc.outer.size(), "edge");
        if (!k) return false;
        edge = *k;
    }
    vec3 n = geometry::normal(fc.outer);
    if (glm::length(n) < 0.5) return false;
    vec3 x = fc.outer[(edge + 1) % fc.outer.size()] - fc.outer[edge];
    x -= n * glm::dot(x, n);
    if (glm::length(x) < 1e-12) return false;
    x = glm::normalize(x);
    mat3 axes = up == "zUp" ? mat3(x, glm::cross(n, x), n) : mat3(x, n, glm::cross(x, n));
    realign_scope(cur, axes);
    return false;
}

}  // namespace proclod::interp
