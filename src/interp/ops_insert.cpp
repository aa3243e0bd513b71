// Inserting assets (i, insert) fitted to the scope, and the primitives
// (primitiveCube, primitiveQuad, primitiveCylinder, primitiveSphere,
// primitiveCone, primitiveDisk), as CGA's insert operation places them.
//
// Placement (op_i): the geometry's bounding box is made to coincide with the
// scope. With insert mode alignSizeAndPosition (the default) it is scaled
// to the scope's size; a zero scope size is filled from the others: one zero
// size takes the mean of the other two axes' scale factors, two zero sizes
// take the one non-zero axis's factor (and the scope moves along the zero
// axes by the scaled asset position), three zero sizes keep the asset as it
// is (keepSizeAndPosition: the scope takes the asset's size and moves by
// its position). keepSizeAlignPosition keeps the size and centres the
// geometry in the scope's xz with its bounding box on y = 0. After every
// insertion the scope is the geometry's bounding box.
#include "interp/numbers.hpp"
#include "interp/ops.hpp"

#include "geometry/polygon.hpp"
#include "geometry/primitives.hpp"
#include "geometry/uv.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <array>
#include <map>
#include <tuple>

namespace proclod::interp {

using namespace ast;
using builtins::Op;

namespace {

constexpr double kZero = 1e-12;  ///< a scope or asset size at most this is zero

enum class InsertMode { AlignSizeAndPosition, KeepSizeAndPosition, KeepSizeAlignPosition };

/// How a geometry whose bounding box is [amin, amin + a] (scope frame) is
/// placed: p -> scale * (p - amin) in the new scope frame, whose origin is
/// the old one moved by `shift` (along the old axes) and whose size is `size`.
struct Placement {
    vec3 scale{1.0};
    vec3 shift{0.0};
    vec3 size{0.0};
};

/// `centred`: the axes keepSizeAlignPosition centres on (x and z for an
/// asset; the two in-plane axes for a flat primitive); the others go to 0.
Placement place_box(const vec3& amin, const vec3& a, const vec3& s, InsertMode mode, const bool centred[3]) {
    Placement p;
    bool zero[3], flat[3];
    int zeros = 0;
    for (int i = 0; i < 3; ++i) {
        zero[i] = !(s[i] > kZero);
        flat[i] = !(a[i] > kZero);
        zeros += zero[i];
    }
    if (mode == InsertMode::AlignSizeAndPosition && zeros == 3) mode = InsertMode::KeepSizeAndPosition;
    if (mode == InsertMode::KeepSizeAndPosition) {
        p.shift = amin;
        p.size = a;
        return p;
    }
    if (mode == InsertMode::KeepSizeAlignPosition) {
        for (int i = 0; i < 3; ++i) p.shift[i] = centred[i] ? 0.5 * (s[i] - a[i]) : 0.0;
        p.size = a;
        return p;
    }
    // alignSizeAndPosition. An axis along which the geometry is flat keeps
    // the scope's size (the geometry lies at its start).
    for (int i = 0; i < 3; ++i) {
        p.scale[i] = zero[i] || flat[i] ? 1.0 : s[i] / a[i];
        p.size[i] = zero[i] ? a[i] : s[i];
    }
    if (zeros == 2) {
        const int j = !zero[0] ? 0 : !zero[1] ? 1 : 2;
        const double k = flat[j] ? 1.0 : p.scale[j];
        for (int i = 0; i < 3; ++i)
            if (zero[i]) {
                p.scale[i] = k;
                p.size[i] = k * a[i];
                p.shift[i] = k * amin[i];
            }
    } else if (zeros == 1) {
        const int j = zero[0] ? 0 : zero[1] ? 1 : 2;
        double sum = 0.0;
        int n = 0;
        for (int i = 0; i < 3; ++i)
            if (i != j && !flat[i]) {
                sum += p.scale[i];
                ++n;
            }
        p.scale[j] = n ? sum / n : 1.0;
        p.size[j] = p.scale[j] * a[j];
    }
    return p;
}

/// The map of a placement: geometry frame -> the new scope frame.
mat4 placement_matrix(const Placement& p, const vec3& amin) {
    return glm::scale(mat4(1.0), p.scale) * glm::translate(mat4(1.0), -amin);
}

/// Moves the scope by the placement (its axes stay).
void apply_scope(Shape& cur, const Placement& p) {
    cur.origin += cur.rot * p.shift;
    cur.size = p.size;
}

Box3 mesh_bounds(const PolyMesh& m) {
    Box3 b;
    for (const Face& f : m.faces) {
        for (const vec3& v : f.outer) b.extend(v);
        for (const auto& h : f.holes)
            for (const vec3& v : h) b.extend(v);
    }
    return b;
}

void transform_mesh(PolyMesh& m, const mat4& x) {
    for (Face& f : m.faces) {
        for (vec3& v : f.outer) v = vec3(x * glm::dvec4(v, 1.0));
        for (auto& h : f.holes)
            for (vec3& v : h) v = vec3(x * glm::dvec4(v, 1.0));
    }
}

/// Places polygon geometry (in its own frame) in the scope and makes it the
/// shape's geometry. Every insertion ends here or in insert_asset.
void place_polygons(Shape& cur, PolyMesh m, InsertMode mode, const bool centred[3]) {
    const Box3 b = mesh_bounds(m);
    const vec3 amin = b.empty() ? vec3(0.0) : b.min;
    const Placement p = place_box(amin, b.size(), cur.size, mode, centred);
    transform_mesh(m, placement_matrix(p, amin));
    apply_scope(cur, p);
    cur.geom = make_poly(std::move(m));
}

constexpr bool kAssetCentred[3] = {true, false, true};

/// The up-axis rotation: zUp turns the asset by -90 degrees about x
/// ((x, y, z) -> (x, z, -y)), so its z axis becomes the scope's y.
mat4 up_axis_matrix(bool z_up) {
    if (!z_up) return mat4(1.0);
    mat4 r(1.0);
    r[1] = glm::dvec4(0, 0, -1, 0);  // image of y
    r[2] = glm::dvec4(0, 1, 0, 0);   // image of z
    return r;
}

bool parse_mode(Deriver& d, const Stmt& st, const std::string& text, InsertMode& mode) {
    if (text == "alignSizeAndPosition") mode = InsertMode::AlignSizeAndPosition;
    else if (text == "keepSizeAndPosition") mode = InsertMode::KeepSizeAndPosition;
    else if (text == "keepSizeAlignPosition") mode = InsertMode::KeepSizeAlignPosition;
    else {
        d.shared_.diags.error(st.args[2]->loc, "insert mode '" + text + "' of '" + st.name +
                                                   "' is not alignSizeAndPosition, keepSizeAndPosition or "
                                                   "keepSizeAlignPosition");
        return false;
    }
    return true;
}

/// Places the asset at `path` in the scope (see the file comment).
void place_asset(Deriver& d, const std::string& path, SourceLoc loc, Shape& cur, bool lod, bool z_up,
                 InsertMode mode, bool cleanup = true) {
    if (path.rfind("builtin:cube", 0) == 0) {
        // The builtin cube is ordinary polygon geometry (comp can split it),
        // with the primitive cube's texture coordinates.
        PolyMesh m = geometry::box_mesh();
        if (z_up) transform_mesh(m, up_axis_matrix(true));
        place_polygons(cur, std::move(m), mode, kAssetCentred);
        return;
    }
    // numericalCleanup (the default) drops the asset's degenerate triangles;
    // noCleanup inserts it as read.
    auto asset = cleanup ? d.shared_.assets.get_cleaned(path, loc, d.shared_.diags)
                         : d.shared_.assets.get(path, loc, d.shared_.diags);
    if (!asset) {
        cur.geom = std::make_shared<Geometry>();
        return;
    }
    const mat4 up = up_axis_matrix(z_up);
    Box3 b;  // the asset's box after the up-axis rotation (exact: quarter turns)
    if (!asset->bounds.empty())
        for (int c = 0; c < 8; ++c) {
            const vec3 corner((c & 1) ? asset->bounds.max.x : asset->bounds.min.x,
                              (c & 2) ? asset->bounds.max.y : asset->bounds.min.y,
                              (c & 4) ? asset->bounds.max.z : asset->bounds.min.z);
            b.extend(vec3(up * glm::dvec4(corner, 1.0)));
        }
    const vec3 amin = b.empty() ? vec3(0.0) : b.min;
    const Placement p = place_box(amin, b.size(), cur.size, mode, kAssetCentred);
    auto g = std::make_shared<Geometry>();
    g->asset = asset;
    g->asset_path = path;
    g->asset_xform = placement_matrix(p, amin) * up;
    g->lod = lod;
    apply_scope(cur, p);
    cur.geom = g;
}

/// The number argument `i` (finite and not negative), for a primitive's size.
bool size_arg_of(Deriver& d, const Stmt& st, std::size_t i, Shape& cur, const Frame& f, double& out) {
    if (!finite_arg(d, st, i, cur, f, out)) return false;
    if (out < 0) {
        d.shared_.diags.error(st.args[i]->loc, "argument " + std::to_string(i + 1) + " of '" + st.name +
                                                   "' is a size and must not be negative");
        return false;
    }
    return true;
}

/// The count argument `i` (truncated), from `lo` to kMaxSegments: counts
/// outside are taken as the nearest bound, with a warning.
constexpr int kMaxSegments = 1024;
bool count_arg(Deriver& d, const Stmt& st, std::size_t i, Shape& cur, const Frame& f, int lo, int& out) {
    const double x = d.eval_float(*st.args[i], cur, f);
    const std::optional<std::int64_t> k = to_integer(x, lo - 1, kMaxSegments + 1);
    if (!k) {
        d.shared_.diags.error(st.args[i]->loc, "argument " + std::to_string(i + 1) + " of '" + st.name +
                                                   "' (a count) is not a number");
        return false;
    }
    out = int(std::clamp<std::int64_t>(*k, lo, kMaxSegments));
    if (out != *k)
        d.shared_.diags.warning(st.args[i]->loc, "argument " + std::to_string(i + 1) + " of '" + st.name + "' is " +
                                                     Value(x).as_string() + "; it is taken as " + std::to_string(out) +
                                                     " (from " + std::to_string(lo) + " to " +
                                                     std::to_string(kMaxSegments) + ")");
    return true;
}

bool arity_error(Deriver& d, const Stmt& st, const char* forms) {
    d.shared_.diags.error(st.loc, "'" + st.name + "' takes " + forms + " arguments, not " + std::to_string(st.args.size()));
    return false;
}

/// A closed primitive (in the unit box) fitted to the scope, or, given its
/// size, placed in the scope's xz centre on y = 0.
void place_solid(Shape& cur, PolyMesh m, const vec3* size) {
    if (size) {
        transform_mesh(m, glm::scale(mat4(1.0), *size));
        place_polygons(cur, std::move(m), InsertMode::KeepSizeAlignPosition, kAssetCentred);
    } else {
        place_polygons(cur, std::move(m), InsertMode::AlignSizeAndPosition, kAssetCentred);
    }
}

/// A flat primitive (in y = 0, facing +y, width along x and length along z)
/// in the plane of the scope: when exactly one scope size is zero it lies
/// across that axis, facing its positive direction, else in the scope's xz
/// plane. With `size` (width, length) it is centred in that plane.
///
/// Chosen (the reference shows the planes, not the axes): on a vertical
/// plane the texture stays upright (v along the scope's y) and u runs to the
/// right seen from the side the primitive faces: in the xy plane (sz = 0)
/// width runs along x; in the yz plane (sx = 0) width runs along -z.
void place_flat(Shape& cur, PolyMesh m, const vec2* size) {
    const vec3 s = cur.size;
    const bool zx = !(s.x > kZero), zy = !(s.y > kZero), zz = !(s.z > kZero);
    if (size) transform_mesh(m, glm::scale(mat4(1.0), vec3(size->x, 1.0, size->y)));
    mat4 r(1.0);  // native frame -> scope frame: the images of x, y (the normal) and z
    int normal_axis = 1;
    if (zz && !zx && !zy) {
        r[0] = glm::dvec4(1, 0, 0, 0);
        r[1] = glm::dvec4(0, 0, 1, 0);
        r[2] = glm::dvec4(0, -1, 0, 0);
        normal_axis = 2;
    } else if (zx && !zy && !zz) {
        r[0] = glm::dvec4(0, 0, -1, 0);
        r[1] = glm::dvec4(1, 0, 0, 0);
        r[2] = glm::dvec4(0, -1, 0, 0);
        normal_axis = 0;
    }
    transform_mesh(m, r);
    bool centred[3] = {true, true, true};
    centred[normal_axis] = false;
    place_polygons(cur, std::move(m), size ? InsertMode::KeepSizeAlignPosition : InsertMode::AlignSizeAndPosition,
                   centred);
}

}  // namespace

void insert_asset(Deriver& d, const std::string& path, SourceLoc loc, Shape& cur, bool lod) {
    place_asset(d, path, loc, cur, lod, false, InsertMode::AlignSizeAndPosition);
}

bool ops::insert(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    insert_call(d, st, cur, f, false);
    return false;
}

void insert_call(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, bool lod) {
    const std::string path = d.eval(*st.args[0], cur, f).as_string();
    bool z_up = false;
    InsertMode mode = InsertMode::AlignSizeAndPosition;
    if (st.args.size() > 1) {
        const std::string up = d.eval(*st.args[1], cur, f).as_string();
        if (up != "yUp" && up != "zUp") {
            d.shared_.diags.error(st.args[1]->loc, "up axis '" + up + "' of '" + st.name + "' is not yUp or zUp");
            return;
        }
        z_up = up == "zUp";
    }
    if (st.args.size() > 2 && !parse_mode(d, st, d.eval(*st.args[2], cur, f).as_string(), mode)) return;
    bool cleanup = true;
    if (st.args.size() > 3) {
        const std::string c = d.eval(*st.args[3], cur, f).as_string();
        if (c != "numericalCleanup" && c != "noCleanup") {
            d.shared_.diags.error(st.args[3]->loc, "cleanup mode '" + c + "' of '" + st.name +
                                                       "' is not numericalCleanup or noCleanup");
            return;
        }
        cleanup = c == "numericalCleanup";
    }
    place_asset(d, path, st.loc, cur, lod, z_up, mode, cleanup);
}

// ---- primitives ------------------------------------------------------------------

bool ops::primitive_cube(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    if (st.args.size() != 0 && st.args.size() != 3) return arity_error(d, st, "0 or 3");
    vec3 size;
    for (std::size_t i = 0; i < st.args.size(); ++i)
        if (!size_arg_of(d, st, i, cur, f, size[int(i)])) return false;
    place_solid(cur, geometry::box_mesh(), st.args.empty() ? nullptr : &size);
    return false;
}

bool ops::primitive_quad(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    if (st.args.size() != 0 && st.args.size() != 2) return arity_error(d, st, "0 or 2");
    vec2 size;
    for (std::size_t i = 0; i < st.args.size(); ++i)
        if (!size_arg_of(d, st, i, cur, f, size[int(i)])) return false;
    place_flat(cur, geometry::quad_mesh(), st.args.empty() ? nullptr : &size);
    return false;
}

bool ops::primitive_disk(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    int n = 16;
    if (!st.args.empty() && !count_arg(d, st, 0, cur, f, 3, n)) return false;
    double radius = 0.0;
    if (st.args.size() > 1 && !size_arg_of(d, st, 1, cur, f, radius)) return false;
    const vec2 size(2 * radius, 2 * radius);
    place_flat(cur, geometry::disk_mesh(n), st.args.size() > 1 ? &size : nullptr);
    return false;
}

namespace {

/// primitiveCylinder and primitiveCone: (), (sides) or (sides, radius, height).
bool round_primitive(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, PolyMesh (*mesh)(int)) {
    if (st.args.size() == 2) return arity_error(d, st, "0, 1 or 3");
    int n = 16;
    if (!st.args.empty() && !count_arg(d, st, 0, cur, f, 3, n)) return false;
    double radius = 0.0, height = 0.0;
    if (st.args.size() == 3 && (!size_arg_of(d, st, 1, cur, f, radius) || !size_arg_of(d, st, 2, cur, f, height)))
        return false;
    const vec3 size(2 * radius, height, 2 * radius);
    place_solid(cur, mesh(n), st.args.size() == 3 ? &size : nullptr);
    return false;
}

}  // namespace

bool ops::primitive_cylinder(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    return round_primitive(d, st, cur, f, geometry::cylinder_mesh);
}

bool ops::primitive_cone(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    return round_primitive(d, st, cur, f, geometry::cone_mesh);
}

bool ops::primitive_sphere(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    if (st.args.size() == 1) return arity_error(d, st, "0, 2 or 3");
    int sides = 16, rings = 16;
    if (st.args.size() >= 2 && (!count_arg(d, st, 0, cur, f, 3, sides) || !count_arg(d, st, 1, cur, f, 2, rings)))
        return false;
    double radius = 0.0;
    if (st.args.size() == 3 && !size_arg_of(d, st, 2, cur, f, radius)) return false;
    const vec3 size(2 * radius);
    place_solid(cur, geometry::sphere_mesh(sides, rings), st.args.size() == 3 ? &size : nullptr);
    return false;
}

// ---- insertAlongUV -----------------------------------------------------------------
//
// The asset is laid out in the shape's uv space: its x span is u in [0, 1],
// its z span is -v (z from the front of the box to its back is v from 0 to
// 1), both repeated over every whole uv tile a face covers, and its y span
// is the height. Each tile's copy is cut by each triangle (a quad: two
// triangles) of the shape in uv space, and every cut piece is mapped back
// onto that triangle (barycentrically), lifted by its height along the
// scope's y or the interpolated vertex normals. Faces of more than four
// corners get nothing, as the reference says. With alignPosition the asset's
// lowest point sits on the faces; keepPosition keeps the asset's y origin
// there. The asset's own texture coordinates (if any) are carried in set 0.

namespace {

struct UVPoint {
    vec2 uv;      ///< in the shape's uv space
    double h;     ///< height above the face
    vec2 tex;     ///< the asset's texture coordinate
};

/// Sutherland-Hodgman: the part of `poly` on the left of the directed line a->b.
std::vector<UVPoint> clip_half(const std::vector<UVPoint>& poly, const vec2& a, const vec2& b) {
    std::vector<UVPoint> out;
    const auto side = [&](const vec2& p) { return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x); };
    for (std::size_t i = 0; i < poly.size(); ++i) {
        const UVPoint& p = poly[i];
        const UVPoint& q = poly[(i + 1) % poly.size()];
        const double sp = side(p.uv), sq = side(q.uv);
        if (sp >= 0) out.push_back(p);
        if ((sp >= 0) != (sq >= 0)) {
            const double t = sp / (sp - sq);
            out.push_back({p.uv + (q.uv - p.uv) * t, p.h + (q.h - p.h) * t, p.tex + (q.tex - p.tex) * t});
        }
    }
    return out;
}

struct UVTriangle {
    vec3 p[3];    ///< scope frame
    vec3 n[3];    ///< lift direction at each corner
    vec2 uv[3];
};

}  // namespace

bool ops::insert_along_uv(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    double set_value = 0.0, height = 0.0;
    if (!finite_arg(d, st, 0, cur, f, set_value)) return false;
    const std::string path = d.eval(*st.args[1], cur, f).as_string();
    if (!finite_arg(d, st, 2, cur, f, height)) return false;
    const std::optional<std::int64_t> set = to_integer(set_value, -1, 10);
    if (!set || *set < 0 || *set > 9) {
        d.shared_.diags.error(st.args[0]->loc, "uv set " + Value(set_value).as_string() + " of '" + st.name +
                                                   "' is not an integer from 0 to 9");
        return false;
    }
    bool along_normals = false, keep_position = false;
    if (st.args.size() > 3) {
        const std::string dir = d.eval(*st.args[3], cur, f).as_string();
        if (dir != "scope.y" && dir != "vertex.normal") {
            d.shared_.diags.error(st.args[3]->loc, "height direction '" + dir + "' of '" + st.name +
                                                       "' is not scope.y or vertex.normal");
            return false;
        }
        along_normals = dir == "vertex.normal";
    }
    if (st.args.size() > 4) {
        const std::string align = d.eval(*st.args[4], cur, f).as_string();
        if (align != "alignPosition" && align != "keepPosition") {
            d.shared_.diags.error(st.args[4]->loc, "height alignment '" + align + "' of '" + st.name +
                                                       "' is not alignPosition or keepPosition");
            return false;
        }
        keep_position = align == "keepPosition";
    }
    const int k = int(*set);
    const PolyMesh faces = cur.geom ? geometry_faces(*cur.geom) : PolyMesh{};
    bool any = false;
    for (const Face& fc : faces.faces) any = any || (k < kUVSets && geometry::has_uv_set(fc, k));
    if (!any) {
        d.shared_.diags.warning(st.loc, "'" + st.name + "': the shape has no texture coordinates in uv set " +
                                            std::to_string(k) + " (set them up with setupProjection and projectUV); "
                                            "nothing is inserted");
        cur.geom = std::make_shared<Geometry>();
        return false;
    }
    auto asset = d.shared_.assets.get_cleaned(path, st.loc, d.shared_.diags);
    if (!asset || asset->mesh.indices.empty()) {
        cur.geom = std::make_shared<Geometry>();
        return false;
    }

    // Vertex normals: the mean of the normals of the faces at each position.
    std::map<std::tuple<double, double, double>, vec3> vertex_normals;
    const auto key = [](const vec3& p) { return std::make_tuple(p.x, p.y, p.z); };
    if (along_normals)
        for (const Face& fc : faces.faces) {
            const vec3 n = geometry::normal(fc.outer);
            for (const vec3& p : fc.outer) vertex_normals[key(p)] += n;
        }
    const auto lift = [&](const vec3& p, const vec3& face_n) {
        if (!along_normals) return vec3(0, 1, 0);
        const vec3 n = vertex_normals[key(p)];
        return glm::length(n) > 1e-12 ? glm::normalize(n) : face_n;
    };
    std::vector<UVTriangle> tris;
    for (const Face& fc : faces.faces) {
        if (!geometry::has_uv_set(fc, k) || !fc.holes.empty() || fc.outer.size() < 3 || fc.outer.size() > 4) continue;
        const vec3 fn = geometry::normal(fc.outer);
        const auto& uv = fc.uvs[std::size_t(k)];
        const auto add = [&](int a, int b, int c) {
            UVTriangle t;
            const int ix[3] = {a, b, c};
            for (int j = 0; j < 3; ++j) {
                t.p[j] = fc.outer[std::size_t(ix[j])];
                t.n[j] = lift(t.p[j], fn);
                t.uv[j] = uv[std::size_t(ix[j])];
            }
            tris.push_back(t);
        };
        add(0, 1, 2);
        if (fc.outer.size() == 4) add(0, 2, 3);
    }

    // The asset in tile units: x -> u, z -> -v, y -> height.
    const Box3& b = asset->bounds;
    const vec3 a = b.size();
    const TriMesh& mesh = asset->mesh;
    const bool has_tex = mesh.uvs.size() == mesh.positions.size();
    const auto tile_point = [&](std::uint32_t i) {
        const vec3 p(mesh.positions[i]);
        UVPoint q;
        q.uv = vec2(a.x > kZero ? (p.x - b.min.x) / a.x : 0.0, a.z > kZero ? (b.max.z - p.z) / a.z : 0.0);
        q.h = a.y > kZero ? (keep_position ? p.y : p.y - b.min.y) * (height / a.y) : 0.0;
        q.tex = has_tex ? vec2(mesh.uvs[i]) : vec2(0.0);
        return q;
    };
    std::vector<std::array<UVPoint, 3>> asset_tris;
    for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3)
        asset_tris.push_back({tile_point(mesh.indices[i]), tile_point(mesh.indices[i + 1]), tile_point(mesh.indices[i + 2])});

    PolyMesh out;
    const std::uint64_t limit = d.shared_.options.limits.max_shape_vertices;
    std::uint64_t vertices = 0;
    for (const UVTriangle& t : tris) {
        const double area2 = (t.uv[1].x - t.uv[0].x) * (t.uv[2].y - t.uv[0].y) -
                             (t.uv[1].y - t.uv[0].y) * (t.uv[2].x - t.uv[0].x);
        if (std::fabs(area2) < 1e-18) continue;
        const bool ccw = area2 > 0;
        const vec2 lo = glm::min(t.uv[0], glm::min(t.uv[1], t.uv[2]));
        const vec2 hi = glm::max(t.uv[0], glm::max(t.uv[1], t.uv[2]));
        const double tiles = (std::floor(hi.x) - std::floor(lo.x) + 1) * (std::floor(hi.y) - std::floor(lo.y) + 1);
        if (tiles * double(asset_tris.size()) * 3 > double(limit)) {
            d.shared_.diags.error(st.loc, "'" + st.name + "' would repeat the asset over " + Value(tiles).as_string() +
                                              " uv tiles of one face, more than the shape vertex limit allows "
                                              "(raise it with --max-shape-vertices)");
            d.aborted_ = true;
            return false;
        }
        for (double tu = std::floor(lo.x); tu <= std::floor(hi.x); ++tu)
            for (double tv = std::floor(lo.y); tv <= std::floor(hi.y); ++tv)
                for (const auto& at : asset_tris) {
                    std::vector<UVPoint> poly;
                    for (const UVPoint& q : at) poly.push_back({q.uv + vec2(tu, tv), q.h, q.tex});
                    for (int e = 0; e < 3 && poly.size() >= 3; ++e)
                        poly = ccw ? clip_half(poly, t.uv[e], t.uv[(e + 1) % 3])
                                   : clip_half(poly, t.uv[(e + 1) % 3], t.uv[e]);
                    if (poly.size() < 3) continue;
                    Face fc;
                    std::vector<vec2> tex;
                    for (const UVPoint& q : poly) {
                        // Barycentric coordinates of q in the uv triangle.
                        const vec2 r = q.uv - t.uv[0];
                        const double w1 = (r.x * (t.uv[2].y - t.uv[0].y) - r.y * (t.uv[2].x - t.uv[0].x)) / area2;
                        const double w2 = ((t.uv[1].x - t.uv[0].x) * r.y - (t.uv[1].y - t.uv[0].y) * r.x) / area2;
                        const double w0 = 1 - w1 - w2;
                        const vec3 p = w0 * t.p[0] + w1 * t.p[1] + w2 * t.p[2];
                        vec3 n = w0 * t.n[0] + w1 * t.n[1] + w2 * t.n[2];
                        n = glm::length(n) > 1e-12 ? glm::normalize(n) : vec3(0, 1, 0);
                        fc.outer.push_back(p + n * q.h);
                        tex.push_back(q.tex);
                    }
                    if (!ccw) {  // mirrored uvs mirror the asset: keep its faces facing out
                        std::reverse(fc.outer.begin(), fc.outer.end());
                        std::reverse(tex.begin(), tex.end());
                    }
                    if (!geometry::clean_loop(fc.outer)) continue;
                    if (fc.outer.size() != tex.size()) tex.clear();  // (a corner was merged away)
                    if (has_tex && !tex.empty()) {
                        fc.uvs.resize(1);
                        fc.uvs[0] = std::move(tex);
                    }
                    vertices += fc.outer.size();
                    if (vertices > limit) return d.shape_vertices_ok(vertices, st.loc, st.name.c_str());
                    out.faces.push_back(std::move(fc));
                }
    }
    cur.geom = make_poly(std::move(out));
    return false;
}

}  // namespace proclod::interp
