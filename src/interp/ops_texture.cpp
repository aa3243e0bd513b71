// Texture coordinates: setupProjection, projectUV, tileUV, scaleUV,
// translateUV, rotateUV, normalizeUV, deleteUV, copyUV.
//
// A shape's projections (Shape::projections, one per UV set) are world
// position -> uv maps; projectUV bakes one into the faces (Face::uvs, CGA's
// convention: v up), and the other operations edit the baked coordinates.
// Shapes that never set up a projection hold a null pointer and pay nothing.
#include "interp/ops.hpp"

#include "geometry/polygon.hpp"
#include "geometry/uv.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace proclod::interp {

using namespace ast;

namespace {

/// Argument `i` as a UV set index (an integer from 0 to kUVSets - 1); false
/// with an error at the argument otherwise.
bool uv_set_arg(Deriver& d, const Stmt& st, std::size_t i, Shape& s, const Frame& f, int& out) {
    double x = 0.0;
    if (!finite_arg(d, st, i, s, f, x)) return false;
    if (x < 0 || x > kUVSets - 1 || x != std::floor(x)) {
        d.shared_.diags.error(st.args[i]->loc, "uvSet of '" + st.name + "' must be an integer from 0 to " +
                                                   std::to_string(kUVSets - 1) + ", got " + Value(x).as_string());
        return false;
    }
    out = int(x);
    return true;
}

/// The shape's polygons, to edit (an inserted asset becomes its triangles,
/// with its texture coordinates as set 0).
PolyMesh editable_faces(const Shape& s) {
    if (!s.geom) return {};
    return geometry_faces(*s.geom);
}

/// Applies `fn(face, uvs of set)` to every face that has set `set`; the
/// shape keeps its geometry untouched when no face has it.
template <class Fn>
void edit_uvs(Shape& s, int set, Fn&& fn) {
    if (!s.geom || s.geom->empty()) return;
    if (!s.geom->asset) {
        bool any = false;
        for (const Face& fc : s.geom->poly.faces) any = any || geometry::has_uv_set(fc, set);
        if (!any) return;
    }
    PolyMesh m = editable_faces(s);
    bool any = false;
    for (Face& fc : m.faces)
        if (geometry::has_uv_set(fc, set)) {
            fn(fc, fc.uvs[std::size_t(set)]);
            any = true;
        }
    if (any) s.geom = make_poly(std::move(m));
}

/// The extent of the shape's scope box along the world direction `axis`.
double world_extent(const Shape& s, const vec3& axis) {
    double lo = 1e300, hi = -1e300;
    for (int i = 0; i < 8; ++i) {
        const vec3 c((i & 1) ? s.size.x : 0.0, (i & 2) ? s.size.y : 0.0, (i & 4) ? s.size.z : 0.0);
        const double t = glm::dot(s.origin + s.rot * c, axis);
        lo = std::min(lo, t);
        hi = std::max(hi, t);
    }
    return hi - lo;
}

/// A texture size argument in metres: absolute, relative to `extent` ('r) or
/// floating (~w: the size nearest to w that fits `extent` a whole number of
/// times). False with an error when it is not finite or 0 (when `zero_ok`
/// is false).
bool tile_size_arg(Deriver& d, const Stmt& st, std::size_t i, Shape& s, const Frame& f, double extent,
                   bool zero_ok, double& out) {
    const Expr& e = *st.args[i];
    double w = 0.0;
    if (e.kind == ExprKind::Floating) {
        w = d.eval_float(*e.kids[0], s, f);
        if (std::isfinite(w) && w != 0.0 && extent > 0) {
            const double n = std::max(1.0, std::nearbyint(extent / std::fabs(w)));
            w = std::copysign(extent / n, w);
        }
    } else {
        w = size_arg(d, e, s, f, extent);
    }
    if (!std::isfinite(w) || (!zero_ok && w == 0.0)) {
        d.shared_.diags.error(e.loc, "argument " + std::to_string(i + 1) + " of '" + st.name + "' is " +
                                         Value(w).as_string() +
                                         (zero_ok ? ", not a finite number" : ", not a finite, non-zero size"));
        return false;
    }
    out = w;
    return true;
}

}  // namespace

// setupProjection(uvSet, axes, textureWidth, textureHeight [, widthOffset,
// heightOffset [, uwFactor]]): u = (distance along the u axis + uwFactor *
// distance along w + widthOffset) / textureWidth, v = (distance along the v
// axis + heightOffset) / textureHeight, distances from the origin of the
// chosen frame (the scope's, or the world's), w = u x v.
//
// Not documented, chosen: the offsets are added to the distances (the
// reference's "global texture projection" passes minus the origin's
// distance to keep u small); ' and ~ sizes refer to the scope's size along
// the chosen axis (for world axes: the extent of the scope box along it).
bool ops::setup_projection(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    int set = 0;
    if (!uv_set_arg(d, st, 0, cur, f, set)) return false;
    const std::string axes = d.eval(*st.args[1], cur, f).as_string();
    const bool scope = axes.rfind("scope.", 0) == 0;
    const bool world = axes.rfind("world.", 0) == 0;
    const std::string pair = axes.substr(std::min<std::size_t>(axes.size(), 6));
    const auto axis_of = [](char c) { return c == 'x' ? 0 : c == 'y' ? 1 : c == 'z' ? 2 : -1; };
    const int ua = pair.size() == 2 ? axis_of(pair[0]) : -1, va = pair.size() == 2 ? axis_of(pair[1]) : -1;
    if (!(scope || world) || ua < 0 || va < 0 || ua == va) {
        d.shared_.diags.error(st.args[1]->loc, "setupProjection axes must be scope.xy, scope.xz, scope.yx, "
                                               "scope.yz, scope.zx, scope.zy or the same with world., got '" +
                                                   axes + "'");
        return false;
    }
    const mat3 frame = scope ? cur.rot : mat3(1.0);
    const vec3 origin = scope ? cur.origin : vec3(0.0);
    const vec3 u_axis = frame[ua], v_axis = frame[va];
    const vec3 w_axis = glm::cross(u_axis, v_axis);
    const double u_extent = scope ? cur.size[ua] : world_extent(cur, u_axis);
    const double v_extent = scope ? cur.size[va] : world_extent(cur, v_axis);
    double width = 0.0, height = 0.0, off_u = 0.0, off_v = 0.0, uw = 0.0;
    if (!tile_size_arg(d, st, 2, cur, f, u_extent, false, width)) return false;
    if (!tile_size_arg(d, st, 3, cur, f, v_extent, false, height)) return false;
    if (st.args.size() > 4 && !finite_arg(d, st, 4, cur, f, off_u)) return false;
    if (st.args.size() > 5 && !finite_arg(d, st, 5, cur, f, off_v)) return false;
    if (st.args.size() > 6 && !finite_arg(d, st, 6, cur, f, uw)) return false;
    geometry::AffineUV map;
    const vec3 u_dir = u_axis + uw * w_axis;
    map.u = u_dir / width;
    map.u0 = (off_u - glm::dot(origin, u_dir)) / width;
    map.v = v_axis / height;
    map.v0 = (off_v - glm::dot(origin, v_axis)) / height;
    auto p = std::make_shared<Projections>(cur.projections ? *cur.projections : Projections{});
    p->sets[std::size_t(set)] = map;
    cur.projections = std::move(p);
    return false;
}

// projectUV(uvSet): the set's projection evaluated at every vertex. Without
// a setupProjection for the set (not documented), nothing changes and the
// operation warns.
bool ops::project_uv(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    int set = 0;
    if (!uv_set_arg(d, st, 0, cur, f, set)) return false;
    if (!cur.projections || !cur.projections->sets[std::size_t(set)]) {
        d.shared_.diags.warning(st.loc, "projectUV(" + std::to_string(set) +
                                            ") without a setupProjection for that uv set; nothing projected");
        return false;
    }
    if (!cur.geom || cur.geom->empty()) return false;
    // The world map in the scope frame: p_world = origin + rot * p.
    const geometry::AffineUV& w = *cur.projections->sets[std::size_t(set)];
    geometry::AffineUV local;
    local.u = glm::transpose(cur.rot) * w.u;
    local.u0 = w.u0 + glm::dot(w.u, cur.origin);
    local.v = glm::transpose(cur.rot) * w.v;
    local.v0 = w.v0 + glm::dot(w.v, cur.origin);
    PolyMesh m = editable_faces(cur);
    for (Face& fc : m.faces) geometry::set_uvs(fc, set, local);
    cur.geom = make_poly(std::move(m));
    return false;
}

// tileUV(uvSet, textureWidth, textureHeight): scales the coordinates so that
// one unit of u spans textureWidth metres on the surface and one unit of v
// textureHeight (0: that coordinate is left alone). ~ and ' refer to the
// extent of the coordinates in metres. Not documented, chosen: the metres
// per unit are the area-weighted mean over the faces (one factor for the
// shape, so tiles meet across its faces).
bool ops::tile_uv(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    int set = 0;
    if (!uv_set_arg(d, st, 0, cur, f, set)) return false;
    if (!cur.geom || cur.geom->empty()) return false;
    const PolyMesh m = editable_faces(cur);
    const vec2 metres = geometry::mean_length_per_uv(m, set);
    vec2 lo, hi;
    if (!geometry::uv_bounds(m, set, lo, hi)) return false;
    const vec2 extent = (hi - lo) * metres;
    double tw = 0.0, th = 0.0;
    if (!tile_size_arg(d, st, 1, cur, f, extent.x, true, tw)) return false;
    if (!tile_size_arg(d, st, 2, cur, f, extent.y, true, th)) return false;
    const vec2 k(tw != 0.0 && metres.x > 0 ? metres.x / tw : 1.0, th != 0.0 && metres.y > 0 ? metres.y / th : 1.0);
    edit_uvs(cur, set, [&](Face&, std::vector<vec2>& uv) {
        for (vec2& t : uv) t *= k;
    });
    return false;
}

bool ops::scale_uv(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    int set = 0;
    vec2 k(1.0);
    if (!uv_set_arg(d, st, 0, cur, f, set) || !finite_arg(d, st, 1, cur, f, k.x) || !finite_arg(d, st, 2, cur, f, k.y))
        return false;
    edit_uvs(cur, set, [&](Face&, std::vector<vec2>& uv) {
        for (vec2& t : uv) t *= k;
    });
    return false;
}

bool ops::translate_uv(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    int set = 0;
    vec2 o(0.0);
    if (!uv_set_arg(d, st, 0, cur, f, set) || !finite_arg(d, st, 1, cur, f, o.x) || !finite_arg(d, st, 2, cur, f, o.y))
        return false;
    edit_uvs(cur, set, [&](Face&, std::vector<vec2>& uv) {
        for (vec2& t : uv) t += o;
    });
    return false;
}

// rotateUV(uvSet, angle): counter-clockwise by `angle` degrees about (0, 0).
bool ops::rotate_uv(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    int set = 0;
    double deg = 0.0;
    if (!uv_set_arg(d, st, 0, cur, f, set) || !finite_arg(d, st, 1, cur, f, deg)) return false;
    const double a = glm::radians(deg), c = std::cos(a), s = std::sin(a);
    edit_uvs(cur, set, [&](Face&, std::vector<vec2>& uv) {
        for (vec2& t : uv) t = vec2(c * t.x - s * t.y, s * t.x + c * t.y);
    });
    return false;
}

// normalizeUV(uvSet, uv | uvUniform | u | v, separatePerFace |
// collectiveAllFaces): the coordinates moved and scaled into [0, 1] over
// each face or over all. uvUniform scales u and v by one factor (the larger
// range fills [0, 1]). Not documented, chosen: the defaults when left out
// are uv and collectiveAllFaces; a coordinate with no range is moved to 0.
bool ops::normalize_uv(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    int set = 0;
    if (!uv_set_arg(d, st, 0, cur, f, set)) return false;
    const std::string mode = st.args.size() > 1 ? d.eval(*st.args[1], cur, f).as_string() : "uv";
    const std::string type = st.args.size() > 2 ? d.eval(*st.args[2], cur, f).as_string() : "collectiveAllFaces";
    if (mode != "uv" && mode != "uvUniform" && mode != "u" && mode != "v") {
        d.shared_.diags.error(st.args[1]->loc, "normalizeUV mode must be uv, uvUniform, u or v, got '" + mode + "'");
        return false;
    }
    if (type != "separatePerFace" && type != "collectiveAllFaces") {
        d.shared_.diags.error(st.args[2]->loc,
                              "normalizeUV type must be separatePerFace or collectiveAllFaces, got '" + type + "'");
        return false;
    }
    const auto normalize = [&](std::vector<vec2>& uv, vec2 lo, vec2 hi) {
        vec2 range = hi - lo;
        if (mode == "uvUniform") range = vec2(std::max(range.x, range.y));
        const bool du = mode != "v", dv = mode != "u";
        for (vec2& t : uv) {
            if (du) t.x = range.x > 0 ? (t.x - lo.x) / range.x : 0.0;
            if (dv) t.y = range.y > 0 ? (t.y - lo.y) / range.y : 0.0;
        }
    };
    if (type == "collectiveAllFaces") {
        if (!cur.geom || cur.geom->empty()) return false;
        vec2 lo, hi;
        if (!geometry::uv_bounds(editable_faces(cur), set, lo, hi)) return false;
        edit_uvs(cur, set, [&](Face&, std::vector<vec2>& uv) { normalize(uv, lo, hi); });
    } else {
        edit_uvs(cur, set, [&](Face&, std::vector<vec2>& uv) {
            vec2 lo(1e300), hi(-1e300);
            for (const vec2& t : uv) {
                lo = glm::min(lo, t);
                hi = glm::max(hi, t);
            }
            normalize(uv, lo, hi);
        });
    }
    return false;
}

bool ops::delete_uv(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    int set = 0;
    if (!uv_set_arg(d, st, 0, cur, f, set)) return false;
    if (!cur.geom || cur.geom->empty()) return false;
    bool any = false;
    PolyMesh m = editable_faces(cur);
    for (Face& fc : m.faces)
        if (geometry::has_uv_set(fc, set)) {
            geometry::delete_uvs(fc, set);
            any = true;
        }
    if (any || cur.geom->asset) cur.geom = make_poly(std::move(m));
    return false;
}

// copyUV(uvSetSource, uvSetDest): faces without the source set lose the
// destination set (it becomes a copy of nothing).
bool ops::copy_uv(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    int from = 0, to = 0;
    if (!uv_set_arg(d, st, 0, cur, f, from) || !uv_set_arg(d, st, 1, cur, f, to)) return false;
    if (from == to || !cur.geom || cur.geom->empty()) return false;
    PolyMesh m = editable_faces(cur);
    bool any = false;
    for (Face& fc : m.faces) {
        if (geometry::has_uv_set(fc, from)) {
            if (fc.uvs.size() <= std::size_t(to)) fc.uvs.resize(std::size_t(to) + 1);
            fc.uvs[std::size_t(to)] = fc.uvs[std::size_t(from)];
            any = true;
        } else if (geometry::has_uv_set(fc, to)) {
            geometry::delete_uvs(fc, to);
            any = true;
        }
    }
    if (any) cur.geom = make_poly(std::move(m));
    return false;
}

}  // namespace proclod::interp
