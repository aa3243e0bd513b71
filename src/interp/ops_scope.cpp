// The scope, the pivot and their transformations: s, t, r, center,
// translate, rotate, rotateScope, setPivot, mirror, mirrorScope,
// alignScopeToAxes, alignScopeToGeometry and alignScopeToGeometryBBox.
//
// CGA's frames, each in the one before: world <- object (initialShape.origin,
// object_frame) <- pivot (Shape::pivot_*) <- scope (Shape::origin/rot/size).
// A shape keeps its scope and pivot in world space; scope.t and scope.r are
// read relative to the pivot (queries.cpp), and every operation here works
// on the world forms, so they agree by construction.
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

void set_scope_attribute(Deriver& d, const Stmt& st, Shape& cur, const std::string& name, const Value& v) {
    const bool pivot = name.rfind("pivot.", 0) == 0;
    const std::size_t at = 6;  // after "scope." or "pivot."
    const std::string what = name.size() == at + 2 ? name.substr(at) : std::string();  // "tx", "ry", "po" ...
    const int k = what.size() == 2 ? (what[1] == 'x' ? 0 : what[1] == 'y' ? 1 : what[1] == 'z' ? 2 : -1) : -1;
    const bool known = k >= 0 && (pivot ? (what[0] == 'p' || what[0] == 'o')
                                        : (what[0] == 't' || what[0] == 'r' || what[0] == 's'));
    if (!known) {
        d.shared_.diags.error(st.loc, "set: '" + name + "' cannot be set (scope.t, scope.r, scope.s, pivot.p and "
                                                       "pivot.o can)");
        return;
    }
    const double x = v.as_float();
    if (!std::isfinite(x)) {
        d.shared_.diags.error(st.loc, "set: the value of '" + name + "' is " + v.as_string() + ", not a finite number");
        return;
    }
    const mat3 p = pivot_axes(cur);
    if (pivot) {
        // The pivot moves (p, in object coordinates) or turns about its origin
        // (o, relative to the object's axes), and the scope, given relative to
        // it, moves with it: scope.t and scope.r keep their values. (The
        // reference does not say; this is what a scope stored relative to
        // its pivot does.)
        const vec3 t = glm::transpose(p) * (cur.origin - cur.pivot_origin);
        const mat3 r = glm::transpose(p) * cur.rot;
        vec3 po = glm::transpose(d.object_rot_) * (cur.pivot_origin - d.object_origin_);
        vec3 oo = geometry::euler_angles(glm::transpose(d.object_rot_) * p);
        if (what[0] == 'p') po[k] = x;
        else oo[k] = x;
        const vec3 origin = d.object_origin_ + d.object_rot_ * po;
        const mat3 axes = d.object_rot_ * geometry::euler_rotation(oo);
        set_pivot(cur, origin, axes);
        cur.origin = origin + axes * t;
        cur.rot = axes * r;
        return;
    }
    if (what[0] == 't') {
        vec3 t = glm::transpose(p) * (cur.origin - cur.pivot_origin);
        t[k] = x;
        cur.origin = cur.pivot_origin + p * t;
    } else if (what[0] == 'r') {
        vec3 r = geometry::euler_angles(glm::transpose(p) * cur.rot);
        r[k] = x;
        cur.rot = p * geometry::euler_rotation(r);
    } else {
        vec3 scale(1.0);
        if (cur.size[k] > 1e-12) scale[k] = x / cur.size[k];
        transform_geometry(cur, glm::scale(mat4(1.0), scale));
        cur.size[k] = x;
    }
}

namespace {

/// A frame in world space: origin and axes (columns).
struct WorldFrame {
    vec3 origin;
    mat3 axes;
};

/// The frame named `cs` (scope, pivot, object, world) of shape `s`; false
/// (with an error at `st`) for another name.
bool named_frame(Deriver& d, const Stmt& st, const Shape& s, const std::string& cs, WorldFrame& out) {
    if (cs == "scope") out = {s.origin, s.rot};
    else if (cs == "pivot") out = {s.pivot_origin, pivot_axes(s)};
    else if (cs == "object") out = {d.object_origin_, d.object_rot_};
    else if (cs == "world") out = {vec3(0.0), mat3(1.0)};
    else {
        d.shared_.diags.error(st.loc, "'" + st.name + "' coordinate system must be scope, pivot, object or world, "
                                      "not '" + cs + "'");
        return false;
    }
    return true;
}

/// The mode argument of translate and rotate: true for abs.
bool abs_mode(Deriver& d, const Stmt& st, const std::string& mode, bool& is_abs) {
    if (mode != "abs" && mode != "rel") {
        d.shared_.diags.error(st.loc, "'" + st.name + "' mode must be abs or rel, not '" + mode + "'");
        return false;
    }
    is_abs = mode == "abs";
    return true;
}

/// Turns the scope by `r` (a rotation in world space) about its origin, or
/// about its centre when `about_center`; the geometry turns with it.
void turn_scope(Shape& cur, const mat3& r, bool about_center) {
    const vec3 center = cur.origin + cur.rot * (cur.size * 0.5);
    cur.rot = r * cur.rot;
    if (about_center) cur.origin = center - cur.rot * (cur.size * 0.5);
}

/// The rotation about the axes of `frame` by CGA Euler angles, in world space.
mat3 about_axes(const mat3& frame, const vec3& degrees) {
    return frame * geometry::euler_rotation(degrees) * glm::transpose(frame);
}

/// The three angle arguments starting at `a0`; false (with an error) unless finite.
bool angles_at(Deriver& d, const Stmt& st, std::size_t a0, Shape& cur, const Frame& f, vec3& ang) {
    for (int i = 0; i < 3; ++i)
        if (!finite_arg(d, st, a0 + std::size_t(i), cur, f, ang[i])) return false;
    return true;
}

/// Index of an axis letter, or -1.
int axis_index(char c) { return c == 'x' ? 0 : c == 'y' ? 1 : c == 'z' ? 2 : -1; }

/// Re-expresses the geometry of `cur` in a new scope at world `origin` with
/// world `axes` and size `size` (the geometry stays where it is in world space).
void move_scope_keeping_geometry(Shape& cur, const vec3& origin, const mat3& axes, const vec3& size) {
    const mat3 inv = glm::transpose(axes);
    mat4 m(inv * cur.rot);
    m[3] = glm::dvec4(inv * (cur.origin - origin), 1.0);
    transform_geometry(cur, m);
    cur.origin = origin;
    cur.rot = axes;
    cur.size = size;
}

/// Makes the pivot the scope's own frame (scope.t and scope.r zero).
void pivot_at_scope(Shape& cur) { set_pivot(cur, cur.origin, cur.rot); }

/// A unit vector along `v`, or along `fallback` when `v` is (nearly) zero.
vec3 unit_or(const vec3& v, const vec3& fallback) {
    const double l = glm::length(v);
    return l > 1e-9 ? v / l : fallback;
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

// t(x, y, z) is translate(rel, scope, x, y, z), with ' relative to the size.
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

// r(x, y, z) is rotate(rel, pivot, x, y, z): the scope turns about the
// pivot's axes (x first, then y, then z) around the scope's origin, or its
// centre with r(scopeCenter, ...).
bool ops::rotate(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    const std::size_t a0 = st.args.size() == 4 ? 1 : 0;
    bool about_center = false;
    if (a0 == 1) {
        const std::string c = d.eval(*st.args[0], cur, f).as_string();
        if (c != "scopeCenter" && c != "scopeOrigin") {
            d.shared_.diags.error(st.loc, "r() rotation centre must be scopeOrigin or scopeCenter, not '" + c + "'");
            return false;
        }
        about_center = c == "scopeCenter";
    }
    vec3 ang;
    if (!angles_at(d, st, a0, cur, f, ang)) return false;
    turn_scope(cur, about_axes(pivot_axes(cur), ang), about_center);
    return false;
}

// rotateScope(x, y, z): the scope turns about the pivot's axes as in r(), the
// geometry stays, and the scope is refitted to it.
bool ops::rotate_scope(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    vec3 ang;
    if (!angles_at(d, st, 0, cur, f, ang)) return false;
    const mat3 target = about_axes(pivot_axes(cur), ang) * cur.rot;
    realign_scope(cur, glm::transpose(cur.rot) * target);
    return false;
}

bool ops::center(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    std::string axes = d.eval(*st.args[0], cur, f).as_string();
    vec3 prev_c = cur.prev_origin + cur.prev_rot * (cur.prev_size * 0.5);
    vec3 cur_c = cur.origin + cur.rot * (cur.size * 0.5);
    for (char ch : axes) {
        int a = axis_index(ch);
        if (a < 0) continue;
        vec3 axis = cur.rot[a];
        cur.origin += axis * glm::dot(prev_c - cur_c, axis);
    }
    return false;
}

// translate(abs|rel, cs, x, y, z): rel adds the vector given in cs's axes to
// the scope's origin; abs puts the origin at the point given in cs. In the
// scope's own frame the two agree (the point (x, y, z) of the scope).
bool ops::translate_cs(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    bool is_abs = false;
    WorldFrame c;
    if (!abs_mode(d, st, d.eval(*st.args[0], cur, f).as_string(), is_abs) ||
        !named_frame(d, st, cur, d.eval(*st.args[1], cur, f).as_string(), c))
        return false;
    vec3 t;
    if (!angles_at(d, st, 2, cur, f, t)) return false;
    cur.origin = (is_abs ? c.origin : cur.origin) + c.axes * t;
    return false;
}

// rotate(abs|rel, cs, x, y, z), always about the scope's origin: rel turns
// the scope about cs's axes by the angles; abs sets the scope's orientation
// relative to cs to them (its scope.r if cs is the pivot). In the scope's own
// frame the two agree.
bool ops::rotate_cs(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    bool is_abs = false;
    WorldFrame c;
    if (!abs_mode(d, st, d.eval(*st.args[0], cur, f).as_string(), is_abs) ||
        !named_frame(d, st, cur, d.eval(*st.args[1], cur, f).as_string(), c))
        return false;
    vec3 ang;
    if (!angles_at(d, st, 2, cur, f, ang)) return false;
    if (is_abs) cur.rot = c.axes * geometry::euler_rotation(ang);
    else turn_scope(cur, about_axes(c.axes, ang), false);
    return false;
}

// setPivot(axisMap, corner): the pivot and the scope move to a corner of the
// scope (corner 0 the origin, 1 +x, 2 +x+z, 3 +z, 4..7 the same above, +y),
// their axes along the scope's edges pointing into it: at the bottom corners
// x points to the next corner of 0-1-2-3 and y up, at the top ones x to the
// next of 4-7-6-5 and y down, as the reference's guide shows. The axis map
// then renames them: "yzx" puts the new y where that x was, z where y was and
// x where z was. The reference shows the three even maps (xyz, yzx, zxy); the
// odd ones (xzy, yxz, zyx) would make a left-handed frame, so there the
// third named axis is the cross product of the other two (pointing out of
// the box; its scope size is negative so the box stays). The scope keeps its
// place and box, with zero scope.t and scope.r; the geometry stays in place.
bool ops::set_pivot(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    const std::string map = d.eval(*st.args[0], cur, f).as_string();
    double k = 0.0;
    if (!finite_arg(d, st, 1, cur, f, k)) return false;
    const bool map_ok = map.size() == 3 && axis_index(map[0]) >= 0 && axis_index(map[1]) >= 0 &&
                        axis_index(map[2]) >= 0 && map[0] != map[1] && map[1] != map[2] && map[0] != map[2];
    if (!map_ok) {
        d.shared_.diags.error(st.loc, "setPivot axis map must be xyz, xzy, yxz, yzx, zxy or zyx, not '" + map + "'");
        return false;
    }
    if (!(k >= 0.0 && k < 8.0)) {
        d.shared_.diags.error(st.args[1]->loc, "setPivot corner index must be in 0..7, not " + Value(k).as_string());
        return false;
    }
    const int corner = int(k);
    // The corner (0/1 along each scope axis) and its xyz frame, in scope axes.
    static constexpr int kCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1},
                                          {0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 1}};
    const vec3 X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
    const vec3 kAxes[8][2] = {{X, Y}, {Z, Y}, {-X, Y}, {-Z, Y}, {Z, -Y}, {-X, -Y}, {-Z, -Y}, {X, -Y}};
    const vec3 ax = kAxes[corner][0], ay = kAxes[corner][1];
    const vec3 c01(kCorner[corner][0], kCorner[corner][1], kCorner[corner][2]);
    mat3 axes;  // in scope axes
    axes[axis_index(map[0])] = ax;
    axes[axis_index(map[1])] = ay;
    const int third = axis_index(map[2]);
    axes[third] = glm::cross(axes[(third + 1) % 3], axes[(third + 2) % 3]);  // ax x ay for the even maps
    const mat3 world_axes = cur.rot * axes;
    const vec3 origin = cur.origin + cur.rot * (c01 * cur.size);
    const vec3 diagonal = cur.rot * ((vec3(1.0) - 2.0 * c01) * cur.size);  // to the opposite corner
    move_scope_keeping_geometry(cur, origin, world_axes, glm::transpose(world_axes) * diagonal);
    pivot_at_scope(cur);
    return false;
}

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

// mirrorScope(x, y, z): each flipped scope axis is mirrored within the box:
// the scope's origin moves to the opposite face and its size along the axis
// becomes negative (CGA's mirroring, as s() with a negative size), while the
// geometry and the pivot stay where they are. (The reference says only that
// the scope is mirrored and the geometry stays; a scope's orientation is a
// rotation, so the flip is in its size.)
bool ops::mirror_scope(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    vec3 origin = cur.origin, size = cur.size;
    for (int i = 0; i < 3; ++i) {
        if (!d.eval(*st.args[std::size_t(i)], cur, f).as_bool()) continue;
        origin += cur.rot[i] * cur.size[i];
        size[i] = -cur.size[i];
    }
    move_scope_keeping_geometry(cur, origin, cur.rot, size);
    return false;
}

// alignScopeToAxes(axes): the scope turns to the world's (or the object's)
// axes, all of them or one: world.y keeps the scope's x projected onto the xz
// plane, world.x its z projected onto yz, world.z its x projected onto xy
// (when that projection vanishes, the scope's other free axis projected
// instead); x, y, z are world.x, world.y, world.z. The scope is refitted to
// the geometry and the pivot put at its origin (scope.t and scope.r zero).
bool ops::align_scope_to_axes(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    const std::string given = st.args.empty() ? "world.xyz" : d.eval(*st.args[0], cur, f).as_string();
    std::string a = given;
    mat3 frame(1.0);
    if (a.rfind("object.", 0) == 0) {
        frame = d.object_rot_;
        a = a.substr(7);
    } else if (a.rfind("world.", 0) == 0) {
        a = a.substr(6);
    }
    mat3 target = frame;
    const vec3 sx = cur.rot[0], sy = cur.rot[1], sz = cur.rot[2];
    auto flat = [](const vec3& v, const vec3& n) { return v - n * glm::dot(v, n); };
    if (a == "y") {
        const vec3 y = frame[1];
        vec3 x = flat(sx, y);
        if (glm::length(x) < 1e-9) x = glm::cross(y, unit_or(flat(sz, y), frame[2]));
        x = unit_or(x, frame[0]);
        target = mat3(x, y, glm::cross(x, y));
    } else if (a == "x") {
        const vec3 x = frame[0];
        vec3 z = flat(sz, x);
        if (glm::length(z) < 1e-9) z = glm::cross(x, unit_or(flat(sy, x), frame[1]));
        z = unit_or(z, frame[2]);
        target = mat3(x, glm::cross(z, x), z);
    } else if (a == "z") {
        const vec3 z = frame[2];
        vec3 x = flat(sx, z);
        if (glm::length(x) < 1e-9) x = glm::cross(unit_or(flat(sy, z), frame[1]), z);
        x = unit_or(x, frame[0]);
        target = mat3(x, glm::cross(z, x), z);
    } else if (a != "xyz") {
        d.shared_.diags.error(st.loc, "alignScopeToAxes axes must be x, y, z or world. or object. followed by x, y, "
                                      "z or xyz, not '" + given + "'");
        return false;
    }
    realign_scope(cur, glm::transpose(cur.rot) * target);
    pivot_at_scope(cur);
    return false;
}

namespace {

/// A face index or selector argument's meaning: an index (wrapped modulo the
/// count, so -1 is the last) or a selector name.
struct IndexArg {
    bool is_index = false;
    double index = 0.0;
    std::string selector;
};

/// `x` (a finite number) truncated and wrapped into 0 .. n-1 (n > 0).
std::size_t wrap_index(double x, std::size_t n) {
    double r = std::fmod(std::trunc(x), double(n));
    if (r < 0) r += double(n);
    return std::min(std::size_t(r), n - 1);
}

}  // namespace

// alignScopeToGeometry(upAxis, face, edge): the new x axis along an edge of a
// face and the up axis (y for yUp, z for zUp) along that face's normal. face
// is an index (negative ones count from the end), largest (the largest face,
// the first of equal ones) or world.lowest (the face with the lowest vertex
// in world y, the lowest mean height among equal ones), or any with an edge
// selector (the edge that selector prefers among every face's, and its
// face); edge is an index into the face's outer loop (wrapped as well),
// longest or world.lowest (the edge with the lowest midpoint in world y; the
// first of equal ones). The pivot goes to the edge's first vertex with the
// new axes, and the scope is the geometry's bounding box along them.
bool ops::align_scope_to_geometry(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    const std::string up = d.eval(*st.args[0], cur, f).as_string();
    if (up != "yUp" && up != "zUp") {
        d.shared_.diags.error(st.loc, "alignScopeToGeometry up axis must be yUp or zUp, not '" + up + "'");
        return false;
    }
    auto arg = [&](std::size_t i, const char* what, IndexArg& out) {
        out = IndexArg{};
        if (i >= st.args.size()) {
            out.is_index = true;
            return true;
        }
        const Value v = d.eval(*st.args[i], cur, f);
        if (v.is_float()) {
            out.is_index = true;
            out.index = v.as_float();
            if (std::isfinite(out.index)) return true;
            if (std::isinf(out.index)) {
                out.index = 0.0;  // no face is at an infinite index: wrapped, it is the first
                return true;
            }
            d.shared_.diags.error(st.loc, std::string("alignScopeToGeometry ") + what + " index is not a number");
            return false;
        }
        out.selector = v.as_string();
        return true;
    };
    IndexArg fa, ea;
    if (!arg(1, "face", fa) || !arg(2, "edge", ea)) return false;
    if (!fa.is_index && fa.selector != "largest" && fa.selector != "world.lowest" && fa.selector != "any") {
        d.shared_.diags.error(st.loc, "alignScopeToGeometry face must be an index, largest, world.lowest or any, "
                                      "not '" + fa.selector + "'");
        return false;
    }
    if (!ea.is_index && ea.selector != "longest" && ea.selector != "world.lowest") {
        d.shared_.diags.error(st.loc, "alignScopeToGeometry edge must be an index, longest or world.lowest, not '" +
                                          ea.selector + "'");
        return false;
    }
    if (fa.selector == "any" && ea.is_index) {
        d.shared_.diags.error(st.loc, "alignScopeToGeometry face selector 'any' needs an edge selector (longest or "
                                      "world.lowest), not an edge index");
        return false;
    }
    if (!cur.geom || cur.geom->empty()) return false;  // nothing to align to: the scope stays
    const PolyMesh faces = cur.geom->asset ? geometry_faces(*cur.geom) : PolyMesh{};
    const std::vector<Face>& fs = cur.geom->asset ? faces.faces : cur.geom->poly.faces;
    if (fs.empty()) return false;
    auto world_y = [&](const vec3& p) { return (cur.origin + cur.rot * p).y; };
    // How much an edge selector prefers edge e of face fc (smaller is better).
    auto edge_cost = [&](const Face& fc, std::size_t e) {
        const vec3& a = fc.outer[e];
        const vec3& b = fc.outer[(e + 1) % fc.outer.size()];
        if (ea.selector == "longest") return -glm::length(b - a);
        return 0.5 * (world_y(a) + world_y(b));
    };
    std::size_t face = 0, edge = 0;
    if (fa.selector == "any") {
        double best = HUGE_VAL;
        for (std::size_t i = 0; i < fs.size(); ++i) {
            if (fs[i].outer.size() < 2 || glm::length(geometry::normal(fs[i].outer)) < 0.5) continue;
            for (std::size_t e = 0; e < fs[i].outer.size(); ++e) {
                const double c = edge_cost(fs[i], e);
                if (c < best - 1e-9) best = c, face = i, edge = e;
            }
        }
    } else {
        if (fa.is_index) face = wrap_index(fa.index, fs.size());
        else if (fa.selector == "largest") {
            double best = -1.0;
            for (std::size_t i = 0; i < fs.size(); ++i) {
                const double a = geometry::area(fs[i]);
                if (a > best * (1.0 + 1e-9) + 1e-12) best = a, face = i;
            }
        } else {  // world.lowest
            double best_min = HUGE_VAL, best_mean = HUGE_VAL;
            for (std::size_t i = 0; i < fs.size(); ++i) {
                if (fs[i].outer.empty()) continue;
                double lo = HUGE_VAL, mean = 0.0;
                for (const vec3& p : fs[i].outer) lo = std::min(lo, world_y(p)), mean += world_y(p);
                mean /= double(fs[i].outer.size());
                if (lo < best_min - 1e-9 || (lo < best_min + 1e-9 && mean < best_mean - 1e-9))
                    best_min = std::min(lo, best_min), best_mean = mean, face = i;
            }
        }
        const Face& fc = fs[face];
        if (fc.outer.size() < 2) return false;
        if (ea.is_index) edge = wrap_index(ea.index, fc.outer.size());
        else {
            double best = HUGE_VAL;
            for (std::size_t e = 0; e < fc.outer.size(); ++e) {
                const double c = edge_cost(fc, e);
                if (c < best - 1e-9) best = c, edge = e;
            }
        }
    }
    const Face& fc = fs[face];
    if (fc.outer.size() < 2) return false;
    const vec3 n = geometry::normal(fc.outer);
    if (glm::length(n) < 0.5) return false;  // a degenerate face has no normal to align to
    const vec3 start = fc.outer[edge];
    vec3 x = fc.outer[(edge + 1) % fc.outer.size()] - start;
    x -= n * glm::dot(x, n);
    if (glm::length(x) < 1e-12) return false;  // a zero-length edge has no direction
    x = glm::normalize(x);
    const mat3 axes = up == "zUp" ? mat3(x, glm::cross(n, x), n) : mat3(x, n, glm::cross(x, n));
    const vec3 pivot = cur.origin + cur.rot * start;
    realign_scope(cur, axes);
    set_pivot(cur, pivot, cur.rot);
    return false;
}

// alignScopeToGeometryBBox(axes): the two named scope axes turn about the
// third so that they span the smallest-area rectangle around the geometry
// seen along the third; the first named axis is along its longer side. Of
// the two directions along that side, the one nearer the axis's old
// direction is taken (the reference does not say). The scope is refitted to
// the geometry and the pivot put at its origin.
bool ops::align_scope_to_geometry_bbox(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    const std::string a = d.eval(*st.args[0], cur, f).as_string();
    const int first = a.size() == 2 ? axis_index(a[0]) : -1, second = a.size() == 2 ? axis_index(a[1]) : -1;
    if (first < 0 || second < 0 || first == second) {
        d.shared_.diags.error(st.loc,
                              "alignScopeToGeometryBBox axes must be xy, yx, xz, zx, yz or zy, not '" + a + "'");
        return false;
    }
    const int fixed = 3 - first - second;
    std::vector<vec2> pts;
    if (cur.geom && !cur.geom->empty()) {
        const PolyMesh faces = cur.geom->asset ? geometry_faces(*cur.geom) : PolyMesh{};
        for (const Face& fc : cur.geom->asset ? faces.faces : cur.geom->poly.faces) {
            for (const vec3& p : fc.outer) pts.emplace_back(p[first], p[second]);
            for (const auto& h : fc.holes)
                for (const vec3& p : h) pts.emplace_back(p[first], p[second]);
        }
    }
    vec2 dir = geometry::min_area_rectangle(pts).axis;
    if (dir.x < -1e-12 || (std::fabs(dir.x) <= 1e-12 && dir.y < 0)) dir = -dir;
    mat3 axes(1.0);  // in the scope's axes
    axes[first] = vec3(0.0);
    axes[first][first] = dir.x;
    axes[first][second] = dir.y;
    axes[fixed] = vec3(0.0);
    axes[fixed][fixed] = 1.0;
    axes[second] = glm::cross(axes[(second + 1) % 3], axes[(second + 2) % 3]);
    realign_scope(cur, axes);
    pivot_at_scope(cur);
    return false;
}

}  // namespace proclod::interp
