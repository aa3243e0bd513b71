// Extrusions: extrude (face.normal, vertex.normal, world.up,
// world.up.flatTop), taper, envelope and footprint. The solids are built by
// the kernel (src/geometry/extrude.cpp); this file reads the arguments, sets
// the scope as CGA does (y along the extrusion, x the previous x projected
// across it) and labels the faces with CGA's component tags.
#include "interp/ops.hpp"

#include "geometry/boolean2d.hpp"
#include "geometry/extrude.hpp"
#include "geometry/polygon.hpp"

#include <algorithm>
#include <cmath>

namespace proclod::interp {

using namespace ast;

namespace {

/// The polygons of the shape (an asset's triangles), or an empty mesh.
PolyMesh shape_faces(const Shape& s) { return s.geom ? geometry_faces(*s.geom) : PolyMesh{}; }

/// Index of the first face with an area, or -1.
int first_valid_face(const PolyMesh& m) {
    for (std::size_t i = 0; i < m.faces.size(); ++i)
        if (m.faces[i].outer.size() >= 3 && geometry::normal(m.faces[i].outer) != vec3(0.0)) return int(i);
    return -1;
}

/// Sets the geometry and the scope after an extrusion along `y` (unit, scope
/// frame) by `distance`: the scope's y along y, its x the previous x
/// projected across it; sizes fit the solid, and for a negative distance
/// the origin stays on the base's side and scope.sy is negative, as CGA has it.
void set_extruded(Shape& cur, PolyMesh mesh, std::vector<FaceTag> tags, const vec3& y, double distance) {
    auto g = std::make_shared<Geometry>();
    g->poly = std::move(mesh);
    auto& face_tags = g->edit_labels().face_tags;
    face_tags.reserve(tags.size());
    for (FaceTag t : tags) {
        face_tags.emplace_back();
        if (t != FaceTag::None) face_tags.back().emplace_back(face_tag_name(t));
    }
    cur.geom = std::move(g);
    realign_scope(cur, axes_keeping_x(y));
    if (distance < 0.0 && cur.size.y > 0.0) {
        const double sy = cur.size.y;
        mat4 down(1.0);
        down[3] = glm::dvec4(0.0, -sy, 0.0, 1.0);
        transform_geometry(cur, down);
        cur.origin += cur.rot[1] * sy;
        cur.size.y = -sy;
    }
}

/// The reference: every face an extrusion makes from a face (its bottom,
/// sides and top) gets that face's tags; the operation's own earlier
/// auto-tags (under `replaced`) give way to the new ones. `parts` runs per
/// valid face of `base`: a bottom first, its top last.
template <class Part>
void keep_source_tags(const Deriver& d, const Geometry& source, const PolyMesh& base, const std::vector<Part>& parts,
                      Shape& cur, std::string_view replaced) {
    if (!d.shared_.reads_tags || source.face_tags().empty()) return;
    std::vector<int> from;
    from.reserve(parts.size());
    int face = -1;
    for (const Part part : parts) {
        if (part == Part::Bottom) {
            // The next face of the base the kernel extruded (it skips degenerate ones).
            for (++face; face < int(base.faces.size()); ++face) {
                const Face& fc = base.faces[std::size_t(face)];
                if (fc.outer.size() >= 3 && geometry::normal(fc.outer) != vec3(0.0)) break;
            }
        }
        from.push_back(face);
    }
    auto g = std::make_shared<Geometry>(*cur.geom);
    inherit_face_tags(d, source, *g, from, replaced);
    cur.geom = std::move(g);
}

/// The world's up direction in the scope frame.
vec3 world_up(const Shape& s) { return glm::normalize(glm::transpose(s.rot) * vec3(0, 1, 0)); }

}  // namespace

// ---- extrude -----------------------------------------------------------------

bool ops::extrude(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    const double h = d.eval_float(*st.args.back(), cur, f);
    const std::string mode = st.args.size() > 1 ? d.eval(*st.args[0], cur, f).as_string() : "face.normal";
    if (!std::isfinite(h)) {
        d.shared_.diags.error(st.loc, "extrude height is not a finite number");
        return false;
    }
    geometry::ExtrudeParams p;
    p.distance = h;
    if (mode == "face.normal") {
        p.along = geometry::ExtrudeAlong::FaceNormals;
    } else if (mode == "vertex.normal") {
        p.along = geometry::ExtrudeAlong::VertexNormals;
    } else if (mode == "world.up" || mode == "world.y" || mode == "world.up.flatTop") {
        p.along = geometry::ExtrudeAlong::Direction;
        p.direction = world_up(cur);
        p.flat = mode == "world.up.flatTop";
    } else {
        d.shared_.diags.error(st.args[0]->loc, "extrude type must be face.normal, vertex.normal, world.up or "
                                               "world.up.flatTop, got '" + mode + "'");
        return false;
    }
    if (!cur.geom || cur.geom->empty()) return false;
    const PolyMesh base = shape_faces(cur);
    const int first = first_valid_face(base);
    if (first < 0) {
        d.shared_.diags.warning(st.loc, "extrude of a degenerate polygon (zero area); nothing extruded");
        return false;
    }
    // Each face becomes a prism: its n vertices make 2n for the caps and 4n for the sides.
    if (!d.shape_vertices_ok(6 * geometry::vertex_count(base), st.loc, "extrude")) return false;
    vec3 y = p.along == geometry::ExtrudeAlong::Direction ? p.direction
             : p.along == geometry::ExtrudeAlong::VertexNormals
                 ? geometry::vertex_normal(base, std::size_t(first), 0)
                 : geometry::normal(base.faces[std::size_t(first)].outer);
    geometry::Extruded ex = geometry::extrude_mesh(base, p);
    std::vector<FaceTag> tags;
    tags.reserve(ex.parts.size());
    for (geometry::ExtrudedPart part : ex.parts) {
        switch (part) {
            case geometry::ExtrudedPart::Bottom: tags.push_back(FaceTag::ExtrudeBottom); break;
            case geometry::ExtrudedPart::SideOuter: tags.push_back(FaceTag::ExtrudeSideOuter); break;
            case geometry::ExtrudedPart::SideInner: tags.push_back(FaceTag::ExtrudeSideInner); break;
            case geometry::ExtrudedPart::Top: tags.push_back(FaceTag::ExtrudeTop); break;
        }
    }
    // world.up.flatTop with a negative distance moves the base down to a
    // plane: the extrusion points down.
    double signed_distance = h;
    if (p.flat) {
        double lo = 1e300, hi = -1e300;
        for (const Face& fc : base.faces)
            for (const vec3& q : fc.outer) lo = std::min(lo, glm::dot(q, y)), hi = std::max(hi, glm::dot(q, y));
        signed_distance = h >= 0.0 ? std::max(lo + h, hi) - lo : std::min(hi + h, lo) - hi;
    }
    const GeometryPtr source = cur.geom;
    set_extruded(cur, std::move(ex.mesh), std::move(tags), y, signed_distance);
    keep_source_tags(d, *source, base, ex.parts, cur, "extrude");
    return false;
}

// ---- taper -------------------------------------------------------------------

bool ops::taper(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    double h = 0.0;
    if (!finite_arg(d, st, 0, cur, f, h)) return false;
    if (!cur.geom || cur.geom->empty()) return false;
    const PolyMesh base = shape_faces(cur);
    const int first = first_valid_face(base);
    if (first < 0) {
        d.shared_.diags.warning(st.loc, "taper of a degenerate polygon (zero area); nothing tapered");
        return false;
    }
    // CGA tapers the first polygon only; a pyramid has no holes (they are dropped).
    const Face& face = base.faces[std::size_t(first)];
    geometry::Tapered t = geometry::taper_face(face, h);
    std::vector<FaceTag> tags;
    for (geometry::TaperedPart part : t.parts)
        tags.push_back(part == geometry::TaperedPart::Bottom ? FaceTag::TaperBottom : FaceTag::TaperSide);
    const GeometryPtr source = cur.geom;
    const std::vector<geometry::TaperedPart> parts = t.parts;
    set_extruded(cur, std::move(t.mesh), std::move(tags), geometry::normal(face.outer), h);
    keep_source_tags(d, *source, base, parts, cur, "taper");
    return false;
}

// ---- footprint ---------------------------------------------------------------

bool ops::footprint(Deriver& d, const Stmt& st, Shape& cur, const Frame&, int) {
    if (!cur.geom || cur.geom->empty()) return false;
    const PolyMesh faces = shape_faces(cur);
    if (!d.shape_vertices_ok(geometry::vertex_count(faces), st.loc, "footprint")) return false;
    // The orthogonal projection onto the scope's xz-plane: the union of every
    // face's shadow, in (x, -z) so that a face seen from +y runs counter-clockwise.
    auto flat = [](const std::vector<vec3>& l) {
        geometry::Loop r;
        r.reserve(l.size());
        for (const vec3& q : l) r.emplace_back(q.x, -q.z);
        return r;
    };
    const Box3 box = geometry_bounds(*cur.geom);
    const double ext = std::max({box.size().x, box.size().z, 1e-9});
    std::vector<geometry::Polygon> shadows;
    for (const Face& fc : faces.faces) {
        if (fc.outer.size() < 3) continue;
        geometry::Polygon p{flat(fc.outer), {}};
        const double a = geometry::signed_area(p.outer);
        if (!(std::abs(a) > 1e-12 * ext * ext)) continue;  // a vertical face casts no area
        for (const auto& hole : fc.holes) p.holes.push_back(flat(hole));
        if (a < 0.0) {
            std::reverse(p.outer.begin(), p.outer.end());
            for (auto& hole : p.holes) std::reverse(hole.begin(), hole.end());
        }
        shadows.push_back(std::move(p));
    }
    const std::vector<geometry::Polygon> merged = geometry::boolean(shadows, {}, geometry::BoolOp::Union);
    PolyMesh out;
    auto lift = [](const geometry::Loop& l) {
        std::vector<vec3> r;
        r.reserve(l.size());
        for (const vec2& q : l) r.emplace_back(q.x, 0.0, -q.y);
        return r;
    };
    for (const geometry::Polygon& p : merged) {
        Face fc{lift(p.outer), {}, {}};
        for (const auto& hole : p.holes) fc.holes.push_back(lift(hole));
        out.faces.push_back(std::move(fc));
    }
    cur.geom = make_poly(std::move(out));
    fit_scope_to_geometry(cur);
    return false;
}

// ---- envelope ----------------------------------------------------------------

namespace {

/// One side's base height and slope angle (degrees from the base plane; 90
/// is a vertical wall with no slope).
struct SideLimit {
    double base = 0.0;
    double angle = 90.0;
};

/// The side an edge faces: its outward normal in the scope frame, as the
/// object.front/back/left/right selectors see it (front +z, right +x).
enum class Side { Front, Back, Left, Right };

Side side_of(const vec3& out) {
    if (std::fabs(out.z) >= std::fabs(out.x) - 1e-9) return out.z > 0 ? Side::Front : Side::Back;
    return out.x > 0 ? Side::Right : Side::Left;
}

/// Keeps the part of `m` where dot(n, p) <= k (n unit), closing the cut.
PolyMesh clip_below(const PolyMesh& m, const vec3& n, double k) {
    vec3 a = std::fabs(n.x) < 0.9 ? vec3(1, 0, 0) : vec3(0, 0, 1);
    a = glm::normalize(a - n * glm::dot(a, n));
    const vec3 b = glm::cross(a, n);
    // Rows a, n, b: a rotation taking n to +y.
    const mat3 to = glm::transpose(mat3(a, n, b));
    const mat3 back = mat3(a, n, b);
    PolyMesh r = m;
    double lo = 1e300, hi = -1e300;
    for (Face& fc : r.faces) {
        for (vec3& q : fc.outer) q = to * q, lo = std::min(lo, q.y), hi = std::max(hi, q.y);
        for (auto& h : fc.holes)
            for (vec3& q : h) q = to * q;
    }
    if (hi <= k) return m;
    if (lo >= k) return {};
    PolyMesh c = geometry::clip_slab(r, 1, lo - 1.0, k, true);
    for (Face& fc : c.faces) {
        for (vec3& q : fc.outer) q = back * q;
        for (auto& h : fc.holes)
            for (vec3& q : h) q = back * q;
    }
    return c;
}

}  // namespace

bool ops::envelope(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    const std::size_t n_args = st.args.size();
    const std::string dir_name = d.eval(*st.args[0], cur, f).as_string();
    if (dir_name != "normal" && dir_name != "world.up") {
        d.shared_.diags.error(st.args[0]->loc, "envelope direction must be normal or world.up, got '" + dir_name + "'");
        return false;
    }
    if (n_args < 4 || n_args == 5 || n_args == 7 || n_args == 9) {
        d.shared_.diags.error(st.loc, "envelope takes 4, 6, 8 or 10 arguments (direction, maxHeight, then base "
                                      "height and angle pairs, or two arrays), got " + std::to_string(n_args));
        return false;
    }
    double max_h = 0.0;
    if (!finite_arg(d, st, 1, cur, f, max_h)) return false;
    // Per side limits, or per edge arrays.
    SideLimit front, back, left, right;
    std::vector<double> bases, angles;
    bool per_edge = false;
    {
        const Value v2 = d.eval(*st.args[2], cur, f);
        if (v2.is_array()) {
            if (n_args != 4) {
                d.shared_.diags.error(st.loc, "envelope with per-edge arrays takes 4 arguments");
                return false;
            }
            per_edge = true;
            for (const Value& x : v2.as_array()) bases.push_back(x.as_float());
            for (const Value& x : d.eval(*st.args[3], cur, f).as_array()) angles.push_back(x.as_float());
        } else {
            double vals[8] = {0, 90, 0, 90, 0, 90, 0, 90};
            for (std::size_t i = 2; i < n_args; ++i)
                if (!finite_arg(d, st, i, cur, f, vals[i - 2])) return false;
            front = {vals[0], vals[1]};
            if (n_args >= 6) back = {vals[2], vals[3]};
            if (n_args == 8) right = left = {vals[4], vals[5]};
            if (n_args == 10) right = {vals[4], vals[5]}, left = {vals[6], vals[7]};
        }
    }
    for (double x : bases)
        if (!std::isfinite(x)) return d.shared_.diags.error(st.loc, "envelope base height is not a finite number"), false;
    for (double x : angles)
        if (!std::isfinite(x)) return d.shared_.diags.error(st.loc, "envelope angle is not a finite number"), false;
    if (!cur.geom || cur.geom->empty() || max_h <= 0.0) return false;
    const PolyMesh faces = shape_faces(cur);
    const int first = first_valid_face(faces);
    if (first < 0) return false;
    if (!d.shape_vertices_ok(16 * geometry::vertex_count(faces), st.loc, "envelope")) return false;
    const vec3 up = world_up(cur);
    const vec3 y = dir_name == "world.up" ? up : geometry::normal(faces.faces[std::size_t(first)].outer);

    PolyMesh out;
    std::size_t edge_index = 0;
    for (const Face& fc : faces.faces) {
        const vec3 n = geometry::normal(fc.outer);
        if (fc.outer.size() < 3 || n == vec3(0.0)) continue;
        const vec3 H = dir_name == "world.up" ? up : n;
        if (glm::dot(H, n) <= 1e-6) continue;  // a face not facing the direction has no envelope
        // Each edge's limit and the plane it cuts along: points P with
        // w(P) = dot(H, P - o) <= base + tan(angle) x (inward distance from
        // the edge's line), i.e. dot(H + t out_n, P) <= base + dot(H, o) + t dot(out_n, a).
        const vec3 o = fc.outer[0];
        struct Cut {
            vec3 normal;
            double k;
        };
        std::vector<Cut> cuts;
        Box3 fb;
        for (const vec3& q : fc.outer) fb.extend(q);
        const double diag = glm::length(fb.size());
        double reach = max_h;  // a sloped side keeps the envelope below base + tan x extent
        auto edges_of = [&](const std::vector<vec3>& loop) {
            for (std::size_t i = 0; i < loop.size(); ++i, ++edge_index) {
                const vec3 a = loop[i], b = loop[(i + 1) % loop.size()];
                vec3 e = b - a;
                e -= H * glm::dot(e, H);
                if (glm::length(e) < 1e-12) continue;
                e = glm::normalize(e);
                const vec3 outward = glm::cross(e, n) - H * glm::dot(glm::cross(e, n), H);
                if (glm::length(outward) < 1e-12) continue;
                const vec3 out_n = glm::normalize(outward);
                SideLimit lim;
                if (per_edge) {
                    if (edge_index < bases.size()) lim.base = bases[edge_index];
                    if (edge_index < angles.size()) lim.angle = angles[edge_index];
                } else {
                    switch (side_of(out_n)) {
                        case Side::Front: lim = front; break;
                        case Side::Back: lim = back; break;
                        case Side::Left: lim = left; break;
                        case Side::Right: lim = right; break;
                    }
                }
                if (lim.angle >= 90.0 - 1e-9) continue;
                const double t = std::tan(std::max(lim.angle, 0.0) * M_PI / 180.0);
                const vec3 N = H + t * out_n;
                const double L = glm::length(N);
                cuts.push_back({N / L, (lim.base + glm::dot(H, o) + t * glm::dot(out_n, a)) / L});
                reach = std::min(reach, std::max(lim.base, 0.0) + t * diag + 1.0);
            }
        };
        edges_of(fc.outer);
        for (const auto& h : fc.holes) edges_of(h);
        // The prism to maxHeight (or as high as the slopes allow), cut by each slope.
        geometry::ExtrudeParams ep;
        ep.along = geometry::ExtrudeAlong::Direction;
        ep.direction = H;
        ep.distance = reach;
        PolyMesh solid = geometry::extrude_mesh(PolyMesh{{Face{fc.outer, fc.holes, {}}}}, ep).mesh;
        if (reach >= max_h) solid = clip_below(solid, H, glm::dot(H, o) + max_h);
        for (const Cut& c : cuts) solid = clip_below(solid, c.normal, c.k);
        for (Face& g : solid.faces) out.faces.push_back(std::move(g));
    }
    // Tags by orientation: along -H the bottom, along +H at the top the top,
    // across H the base walls, else the slopes.
    std::vector<FaceTag> tags;
    for (const Face& g : out.faces) {
        const vec3 gn = geometry::normal(g.outer);
        const double c = glm::dot(gn, y);
        tags.push_back(c < -0.999 ? FaceTag::EnvelopeBottom
                       : c > 0.999 ? FaceTag::EnvelopeTop
                       : std::fabs(c) < 1e-3 ? FaceTag::EnvelopeSideBase
                                             : FaceTag::EnvelopeSideSlope);
    }
    set_extruded(cur, std::move(out), std::move(tags), y, max_h);
    return false;
}

}  // namespace proclod::interp
