// Geometry clean-up and reshaping: convexify, deleteHoles, cleanupGeometry,
// rectify, reduceGeometry and resetGeometry (modify is with comp, in ops_comp.cpp).
#include "interp/ops.hpp"

#include "geometry/cleanup.hpp"
#include "geometry/polygon.hpp"
#include "geometry/uv.hpp"

#include <algorithm>
#include <cmath>

namespace proclod::interp {

using namespace ast;

namespace {

/// The shape's polygons to reshape, or false (with nothing changed) for no
/// geometry or an inserted asset. An asset stays as inserted: reshaping it
/// would make it the shape's own polygons and lose its materials, so the
/// operation says so (once per position) unless `exact_on_assets` (the
/// operation would not change its triangles anyway).
bool polygons(Deriver& d, const Stmt& st, const Shape& cur, PolyMesh& out, bool exact_on_assets = false) {
    if (!cur.geom) return false;
    if (cur.geom->asset) {
        if (!exact_on_assets) warn_asset_kept(d, st);
        return false;
    }
    if (cur.geom->poly.faces.empty()) return false;
    out = cur.geom->poly;
    return true;
}

/// Sets the reshaped polygons; the scope keeps its orientation and fits them.
/// With `d`, face i gets the component tags of the old face from[i] (the
/// reference: the clean-up operations keep tags; reduceGeometry clears them).
void set_polygons(Shape& cur, PolyMesh m, std::vector<Geometry::FaceClass> classes = {}, const Deriver* d = nullptr,
                  const std::vector<int>& from = {}) {
    auto g = std::make_shared<Geometry>();
    g->poly = std::move(m);
    if (classes.size() == g->poly.faces.size()) g->edit_labels().face_class = std::move(classes);
    if (d && cur.geom) inherit_face_tags(*d, *cur.geom, *g, from);
    cur.geom = g;
    fit_scope_to_geometry(cur);
}

}  // namespace

void warn_asset_kept(Deriver& d, const Stmt& st) {
    d.shared_.diags.warning(st.loc, "'" + st.name + "' on an inserted asset is not supported: the asset is left as it is");
}

bool ops::convexify(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    double max_len = 1e300;
    if (!st.args.empty()) {
        if (!finite_arg(d, st, 0, cur, f, max_len)) return false;
        max_len = std::max(max_len, 0.0);
    }
    PolyMesh m;
    if (!polygons(d, st, cur, m, max_len >= 1e300)) return false;
    PolyMesh out;
    std::vector<Geometry::FaceClass> classes;
    std::vector<int> from;
    const auto& fc = cur.geom->face_class();
    for (std::size_t i = 0; i < m.faces.size(); ++i) {
        std::vector<Face> pieces = geometry::convex_pieces(m.faces[i], max_len);
        for (Face& p : pieces) {
            out.faces.push_back(std::move(p));
            if (!fc.empty()) classes.push_back(fc[i]);
            from.push_back(int(i));
        }
    }
    if (!d.shape_vertices_ok(geometry::vertex_count(out), st.loc, "convexify")) return false;
    set_polygons(cur, std::move(out), std::move(classes), &d, from);
    return false;
}

bool ops::delete_holes(Deriver& d, const Stmt& st, Shape& cur, const Frame&, int) {
    PolyMesh m;
    if (!polygons(d, st, cur, m, true)) return false;
    bool any = false;
    for (Face& fc : m.faces) {
        if (fc.holes.empty()) continue;
        any = true;
        fc.holes.clear();
        // Each set lists the outer loop's coordinates first: keep those.
        for (auto& set : fc.uvs)
            if (!set.empty()) set.resize(fc.outer.size());
    }
    if (!any) return false;
    auto g = std::make_shared<Geometry>(*cur.geom);
    g->poly = std::move(m);
    cur.geom = g;  // the outer loops are unchanged: so is the scope
    return false;
}

bool ops::cleanup_geometry(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    const std::string what = d.eval(*st.args[0], cur, f).as_string();
    double tol = 0.0;
    if (!finite_arg(d, st, 1, cur, f, tol)) return false;
    if (what != "vertices" && what != "edges" && what != "faces" && what != "all") {
        d.shared_.diags.error(st.args[0]->loc,
                              "cleanupGeometry components must be vertices, edges, faces or all, got '" + what + "'");
        return false;
    }
    tol = std::clamp(tol, 0.0, 1.0);
    PolyMesh m;
    if (!polygons(d, st, cur, m)) return false;
    // Tolerance 0: exact matches only; 1: 1 m, 10 degrees, 1 m2 (linear between).
    const double dist = tol * 1.0, angle = glm::radians(10.0 * tol), area = tol * 1.0;
    const bool tagged = d.shared_.reads_tags && !cur.geom->face_tags().empty();
    PolyMesh before;
    if (tagged) before = m;
    geometry::merge_vertices(m, dist);
    if (what == "vertices" || what == "all") geometry::remove_collinear(m, angle);
    if (what == "faces" || what == "all") geometry::remove_duplicate_faces(m, area, dist);
    if (what == "edges" || what == "all") geometry::merge_coplanar(m, angle, dist);
    // Faces were merged or dropped: the inside / border marks no longer apply.
    // Tags: each face keeps those of the face it lies in (coplanar faces with
    // different tags are still merged here: not the reference's rule).
    std::vector<int> from;
    if (tagged) from = source_faces_by_plane(before, m);
    set_polygons(cur, std::move(m), {}, tagged ? &d : nullptr, from);
    return false;
}

bool ops::rectify(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    double angle = 0.0;
    if (!finite_arg(d, st, 0, cur, f, angle)) return false;
    angle = std::clamp(angle, 0.0, 45.0);
    PolyMesh m;
    if (!polygons(d, st, cur, m)) return false;
    const std::size_t n = m.faces.size();
    geometry::rectify(m, glm::radians(angle));
    // One face for one: each keeps its tags (if rectify kept the count).
    std::vector<int> from;
    if (m.faces.size() == n)
        for (std::size_t i = 0; i < n; ++i) from.push_back(int(i));
    set_polygons(cur, std::move(m), cur.geom->face_class(), &d, from);
    return false;
}

bool ops::reduce_geometry(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    double t = 0.0;
    if (!finite_arg(d, st, 0, cur, f, t)) return false;
    PolyMesh m;
    if (!polygons(d, st, cur, m)) return false;
    geometry::reduce_vertices(m, std::clamp(t, 0.0, 1.0));
    set_polygons(cur, std::move(m), cur.geom->face_class());
    return false;
}

bool ops::reset_geometry(Deriver& d, const Stmt&, Shape& cur, const Frame&, int) {
    // The initial shape's geometry, scope and pivot, and no trim planes;
    // attributes, material, projections and everything else the shape
    // carries stay (CGA reference, resetGeometry).
    cur.geom = d.initial_.geom;
    cur.origin = d.initial_.origin;
    cur.rot = d.initial_.rot;
    cur.size = d.initial_.size;
    cur.pivot_origin = d.initial_.pivot_origin;
    cur.pivot_rot = d.initial_.pivot_rot;
    cur.trim_source.reset();  // and its trim planes are removed
    cur.trim_face = -1;
    return false;
}

}  // namespace proclod::interp
