// Trim planes: comp(f) with ':' gives each face component a plane at every
// edge it shares with another face of the split geometry, bisecting the
// angle between the two faces (a mitre). set(trim.horizontal, b) and
// set(trim.vertical, b) switch the two classes (by default vertical planes
// cut and horizontal ones do not); trim() cuts the shape's geometry with the
// planes that are on, and inserting an asset or a primitive does the same
// (Deriver::exec_op calls apply_trim_planes after those operations).
#include "interp/fns.hpp"
#include "interp/ops.hpp"

#include "geometry/mesh.hpp"
#include "geometry/polygon.hpp"

#include <array>
#include <cmath>
#include <unordered_map>

namespace proclod::interp {

using namespace ast;

namespace {

/// Builds every face's planes of `src` (once).
void build_planes(const TrimSource& src) {
    src.built = true;
    if (!src.geom) return;
    const PolyMesh& pm = src.geom->poly;
    const std::size_t nf = pm.faces.size();
    src.planes.assign(nf, {});
    geometry::VertexWelder weld(pm);
    auto vid = [&](const vec3& p) { return weld.id(p).first; };
    // Every directed face edge, by its undirected key.
    struct Use {
        int face;
        vec3 a, b;
    };
    std::unordered_map<std::uint64_t, std::vector<Use>> uses;
    std::vector<vec3> normals(nf, vec3(0.0)), ups(nf, vec3(0.0));
    for (std::size_t i = 0; i < nf; ++i) {
        const Face& f = pm.faces[i];
        if (f.outer.size() < 3) continue;
        const vec3 n = geometry::normal(f.outer);
        if (glm::length(n) < 0.5) continue;
        normals[i] = glm::normalize(n);
        // The face's pivot y (comp's zUp frame): the normal cross the first edge.
        vec3 x = f.outer[1] - f.outer[0];
        x -= normals[i] * glm::dot(x, normals[i]);
        if (glm::length(x) > 1e-12) ups[i] = glm::normalize(glm::cross(normals[i], glm::normalize(x)));
        std::vector<const std::vector<vec3>*> loops{&f.outer};
        for (const auto& h : f.holes) loops.push_back(&h);
        for (const auto* loop : loops)
            for (std::size_t k = 0; k < loop->size(); ++k) {
                const vec3 a = (*loop)[k], b = (*loop)[(k + 1) % loop->size()];
                const int ia = vid(a), ib = vid(b);
                if (ia == ib) continue;
                const std::uint64_t key = (std::uint64_t(std::min(ia, ib)) << 32) | std::uint32_t(std::max(ia, ib));
                uses[key].push_back({int(i), a, b});
            }
    }
    const mat3 rot(src.to_world);
    const vec3 shape_up = glm::length(src.up) > 0 ? glm::normalize(src.up) : vec3(0, 1, 0);
    const double sin40 = std::sin(glm::radians(40.0));
    for (const auto& [key, list] : uses) {
        for (const Use& u : list) {
            for (const Use& w : list) {
                if (w.face == u.face) continue;
                // The material of a face lies left of its directed loop edges:
                // into face i is n_i x d_i. The bisecting plane holds the edge
                // and has the normal (into i) - (into j).
                const vec3 du = glm::normalize(u.b - u.a), dw = glm::normalize(w.b - w.a);
                const vec3 in_u = glm::cross(normals[std::size_t(u.face)], du);
                const vec3 in_w = glm::cross(normals[std::size_t(w.face)], dw);
                vec3 m = in_u - in_w;
                if (glm::length(m) < 1e-9) continue;  // the faces fold onto each other
                m = glm::normalize(m);
                TrimPlane p;
                p.point = vec3(src.to_world * glm::dvec4(u.a, 1.0));
                p.normal = glm::normalize(rot * m);
                // The edge's angle to the pivot's xz-plane: below 40 degrees it is horizontal.
                const vec3 up = src.per_face ? ups[std::size_t(u.face)] : glm::transpose(rot) * shape_up;
                p.horizontal = std::fabs(glm::dot(du, up)) < sin40;
                src.planes[std::size_t(u.face)].push_back(p);
                break;  // one plane per edge of the face
            }
        }
    }
}

}  // namespace

const std::vector<TrimPlane>& trim_planes_of(const Shape& s) {
    static const std::vector<TrimPlane> none;
    if (!s.trim_source || s.trim_face < 0) return none;
    if (!s.trim_source->built) build_planes(*s.trim_source);
    if (std::size_t(s.trim_face) >= s.trim_source->planes.size()) return none;
    return s.trim_source->planes[std::size_t(s.trim_face)];
}

bool apply_trim_planes(Deriver& d, const SourceLoc& at, Shape& s) {
    (void)d;
    (void)at;
    if (!s.geom || s.geom->empty() || (!s.trim_horizontal && !s.trim_vertical)) return false;
    const std::vector<TrimPlane>& planes = trim_planes_of(s);
    if (planes.empty()) return false;
    const mat3 inv = glm::transpose(s.rot);
    const Box3 box = geometry_bounds(*s.geom);
    if (box.empty()) return false;
    const double ext = std::max(1e-9, glm::length(box.size()));
    const double eps = 1e-9 * std::max(1.0, ext);
    std::optional<PolyMesh> mesh;
    bool cut = false;
    for (const TrimPlane& p : planes) {
        if (p.horizontal ? !s.trim_horizontal : !s.trim_vertical) continue;
        // The plane in the scope frame.
        const vec3 n = inv * p.normal;
        const vec3 o = inv * (p.point - s.origin);
        double lo = 1e300, hi = -1e300;
        for (int c = 0; c < 8; ++c) {
            const vec3 q((c & 1) ? box.max.x : box.min.x, (c & 2) ? box.max.y : box.min.y, (c & 4) ? box.max.z : box.min.z);
            const double t = glm::dot(n, q - o);
            lo = std::min(lo, t);
            hi = std::max(hi, t);
        }
        if (lo >= -eps) continue;  // wholly on the kept side
        if (!mesh) mesh = geometry_faces(*s.geom);
        cut = true;
        if (hi <= eps) {  // wholly cut away
            mesh->faces.clear();
            break;
        }
        // In a frame whose z is the plane normal, keep 0 <= z (the slab up to beyond the geometry).
        const vec3 x = std::fabs(n.x) < 0.9 ? glm::normalize(glm::cross(vec3(1, 0, 0), n)) : glm::normalize(glm::cross(vec3(0, 1, 0), n));
        const vec3 y = glm::cross(n, x);
        const mat3 to_plane = glm::transpose(mat3(x, y, n));
        const mat3 from_plane(x, y, n);
        for (Face& f : mesh->faces) {
            for (vec3& q : f.outer) q = to_plane * (q - o);
            for (auto& h : f.holes)
                for (vec3& q : h) q = to_plane * (q - o);
        }
        PolyMesh kept = geometry::clip_slab(*mesh, 2, 0.0, hi + 1.0 + ext, true);
        for (Face& f : kept.faces) {
            for (vec3& q : f.outer) q = from_plane * q + o;
            for (auto& h : f.holes)
                for (vec3& q : h) q = from_plane * q + o;
        }
        mesh = std::move(kept);
        if (mesh->faces.empty()) break;
    }
    if (!cut) return false;
    // Trimmed geometry is the shape's own polygons (no longer an instance of the asset).
    auto g = std::make_shared<Geometry>();
    g->poly = std::move(*mesh);
    s.geom = std::move(g);
    return true;
}

bool set_trim_attribute(Shape& s, const std::string& name, const Value& v) {
    if (name == "trim.horizontal") s.trim_horizontal = v.as_bool();
    else if (name == "trim.vertical") s.trim_vertical = v.as_bool();
    else return false;
    return true;
}

Value queries::trim_horizontal(Deriver&, Shape& s) { return Value(s.trim_horizontal); }
Value queries::trim_vertical(Deriver&, Shape& s) { return Value(s.trim_vertical); }

bool ops::trim(Deriver& d, const Stmt& st, Shape& cur, const Frame&, int) {
    apply_trim_planes(d, st.loc, cur);
    return false;
}

}  // namespace proclod::interp
