// Scope and geometry helpers shared by the shape operations.
#include "interp/interp.hpp"

#include "geometry/polygon.hpp"

namespace proclod::interp {

const char* face_tag_name(FaceTag tag) {
    switch (tag) {
        case FaceTag::None: return "";
        case FaceTag::ExtrudeBottom: return "extrude.bottom";
        case FaceTag::ExtrudeSideOuter: return "extrude.side.outer";
        case FaceTag::ExtrudeSideInner: return "extrude.side.inner";
        case FaceTag::ExtrudeTop: return "extrude.top";
        case FaceTag::TaperBottom: return "taper.bottom";
        case FaceTag::TaperSide: return "taper.side";
        case FaceTag::RoofBottom: return "roof.bottom";
        case FaceTag::RoofTop: return "roof.top";
        case FaceTag::RoofSide: return "roof.side";
        case FaceTag::RoofSideOuter: return "roof.side.outer";
        case FaceTag::RoofSideInner: return "roof.side.inner";
        case FaceTag::EnvelopeBottom: return "envelope.bottom";
        case FaceTag::EnvelopeSideBase: return "envelope.side.base";
        case FaceTag::EnvelopeSideSlope: return "envelope.side.slope";
        case FaceTag::EnvelopeSideInner: return "envelope.side.inner";
        case FaceTag::EnvelopeTop: return "envelope.top";
    }
    return "";
}

Box3 geometry_bounds(const Geometry& g) {
    Box3 b;
    if (g.asset) {
        const Box3& a = g.asset->bounds;
        for (int i = 0; i < 8; ++i) {
            vec3 c((i & 1) ? a.max.x : a.min.x, (i & 2) ? a.max.y : a.min.y, (i & 4) ? a.max.z : a.min.z);
            b.extend(vec3(g.asset_xform * glm::dvec4(c, 1.0)));
        }
        return b;
    }
    for (const Face& f : g.poly.faces) {
        for (const vec3& p : f.outer) b.extend(p);
    }
    return b;
}

PolyMesh geometry_faces(const Geometry& g) {
    if (!g.asset) return g.poly;
    PolyMesh m;
    const TriMesh& t = g.asset->mesh;
    m.faces.reserve(t.indices.size() / 3);
    // The asset's texture coordinates become set 0 of its faces, turned from
    // the meshes' convention (glTF's, v down) to the faces' (CGA's, v up).
    const bool uvs = !t.uvs.empty() && t.uvs.size() == t.positions.size();
    for (std::size_t i = 0; i + 2 < t.indices.size(); i += 3) {
        Face f;
        for (int k = 0; k < 3; ++k)
            f.outer.push_back(vec3(g.asset_xform * glm::dvec4(vec3(t.positions[t.indices[i + k]]), 1.0)));
        if (uvs) {
            f.uvs.resize(1);
            for (int k = 0; k < 3; ++k) {
                const glm::vec2 uv = t.uvs[t.indices[i + k]];
                f.uvs[0].emplace_back(double(uv.x), 1.0 - double(uv.y));
            }
        }
        m.faces.push_back(std::move(f));
    }
    return m;
}

GeometryPtr make_poly(PolyMesh m) {
    auto g = std::make_shared<Geometry>();
    g->poly = std::move(m);
    return g;
}

mat4 scope_matrix(const Shape& s) {
    mat4 m(s.rot);
    m[3] = glm::dvec4(s.origin, 1.0);
    return m;
}

void set_pivot(Shape& s, const vec3& origin, const mat3& axes) {
    s.pivot_origin = origin;
    s.pivot_rot = glm::normalize(glm::quat_cast(axes));
}

mat4 object_frame(const Deriver& d, const Shape&) {
    mat4 m(d.object_rot_);
    m[3] = glm::dvec4(d.object_origin_, 1.0);
    return m;
}

static Geometry transformed(const Geometry& g, const mat4& m) {
    Geometry out;
    out.labels = g.labels;  // one to one with the faces, shared
    if (g.asset) {
        out.asset = g.asset;
        out.asset_path = g.asset_path;
        out.asset_xform = m * g.asset_xform;
        out.lod = g.lod;  // a moved InsertLoD product still has its level picked per frame
        out.default_materials = g.default_materials;
        return out;
    }
    if (g.labels && !g.labels->edge_normal.empty()) {
        // Edge directions turn with the geometry (normals: the inverse transpose).
        const mat3 nm = glm::transpose(glm::inverse(mat3(m)));
        auto& en = out.edit_labels().edge_normal;
        for (vec3& v : en) {
            const vec3 t = nm * v;
            v = glm::length(t) > 0.0 ? glm::normalize(t) : v;
        }
    }
    out.poly.faces.reserve(g.poly.faces.size());
    for (const Face& f : g.poly.faces) {
        Face nf;
        nf.uvs = f.uvs;
        nf.outer.reserve(f.outer.size());
        for (const vec3& p : f.outer) nf.outer.push_back(vec3(m * glm::dvec4(p, 1.0)));
        for (const auto& h : f.holes) {
            std::vector<vec3> nh;
            nh.reserve(h.size());
            for (const vec3& p : h) nh.push_back(vec3(m * glm::dvec4(p, 1.0)));
            nf.holes.push_back(std::move(nh));
        }
        nf.uvs = f.uvs;  // coordinates belong to the vertices: a transform keeps them
        out.poly.faces.push_back(std::move(nf));
    }
    return out;
}

void realign_scope(Shape& s, const mat3& axes) {
    mat3 inv = glm::transpose(axes);
    if (!s.geom || s.geom->empty()) {
        s.rot = s.rot * axes;
        return;
    }
    mat4 to_new(inv);
    Geometry g = transformed(*s.geom, to_new);
    Box3 b = geometry_bounds(g);
    vec3 lo = b.empty() ? vec3(0.0) : b.min;
    mat4 shift(1.0);
    shift[3] = glm::dvec4(-lo, 1.0);
    Geometry g2 = transformed(g, shift);
    s.origin += s.rot * (axes * lo);
    s.rot = s.rot * axes;
    s.size = b.empty() ? vec3(0.0) : b.size();
    s.geom = std::make_shared<Geometry>(std::move(g2));
}

void fit_scope_to_geometry(Shape& s) { realign_scope(s, mat3(1.0)); }

mat3 axes_keeping_x(const vec3& y) {
    vec3 x(0.0);
    for (const vec3& c : {vec3(1, 0, 0), vec3(0, 0, 1), vec3(0, 1, 0)}) {
        x = c - y * glm::dot(c, y);
        if (glm::length(x) > 1e-9) break;
    }
    x = glm::normalize(x);
    return mat3(x, y, glm::cross(x, y));
}

/// Applies an affine map (scope frame -> scope frame) to the geometry.
void transform_geometry(Shape& s, const mat4& m) {
    if (!s.geom || s.geom->empty()) return;
    s.geom = std::make_shared<Geometry>(transformed(*s.geom, m));
}

}  // namespace proclod::interp
