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
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <tuple>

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

/// Every face of the mesh is an edge (2 points: comp(e), comp(fe)).
bool all_edges(const PolyMesh& m) {
    if (m.faces.empty()) return false;
    for (const Face& fc : m.faces)
        if (fc.outer.size() != 2 || !fc.holes.empty()) return false;
    return true;
}

/// extrude on edges: each edge a, b becomes the face a, b, b + d_b, a + d_a
/// (its normal cross(b - a, d): a lot's edge extruded up faces outwards, as
/// extrude's side faces do). face.normal takes each edge's own direction
/// (comp(e): the mean of its faces' normals; comp(fe): out of its face; an
/// edge without one: the scope's z made perpendicular to it); vertex.normal
/// the mean of the directions of the edges at each end, so that edges
/// meeting at a vertex stay together; world.up the world's up, flatTop
/// with every top at one height (the distance from the lowest point).
bool extrude_edges(Deriver& d, const Stmt& st, Shape& cur, const PolyMesh& base, const geometry::ExtrudeParams& p) {
    if (!d.shape_vertices_ok(2 * geometry::vertex_count(base), st.loc, "extrude")) return false;
    const std::vector<vec3>& en = cur.geom->labels ? cur.geom->labels->edge_normal : std::vector<vec3>{};
    const std::size_t n = base.faces.size();
    std::vector<vec3> dir(n, vec3(0.0));
    for (std::size_t i = 0; i < n; ++i) {
        const vec3 e = base.faces[i].outer[1] - base.faces[i].outer[0];
        const vec3 x = glm::length(e) > 0.0 ? glm::normalize(e) : vec3(1, 0, 0);
        vec3 v = i < en.size() ? en[i] : vec3(0.0);
        if (p.along == geometry::ExtrudeAlong::Direction) v = p.direction;
        if (glm::length(v) < 1e-9) {
            v = vec3(0, 0, 1) - x * x.z;
            if (glm::length(v) < 1e-9) v = vec3(0, 1, 0) - x * x.y;
        }
        dir[i] = glm::normalize(v);
    }
    // vertex.normal: per end point, the mean of the directions of the edges there.
    std::vector<std::pair<vec3, vec3>> ends(n);
    for (std::size_t i = 0; i < n; ++i) ends[i] = {dir[i], dir[i]};
    if (p.along == geometry::ExtrudeAlong::VertexNormals) {
        const double eps = 1e-9 * (1.0 + glm::length(cur.size));
        for (std::size_t i = 0; i < n; ++i)
            for (int k = 0; k < 2; ++k) {
                const vec3 q = base.faces[i].outer[std::size_t(k)];
                vec3 sum(0.0);
                for (std::size_t j = 0; j < n; ++j)
                    for (const vec3& r : base.faces[j].outer)
                        if (glm::distance(q, r) <= eps) sum += dir[j];
                if (glm::length(sum) > 1e-9) (k == 0 ? ends[i].first : ends[i].second) = glm::normalize(sum);
            }
    }
    double lo = 1e300, hi = -1e300;
    if (p.flat)
        for (const Face& fc : base.faces)
            for (const vec3& q : fc.outer) lo = std::min(lo, glm::dot(q, p.direction)), hi = std::max(hi, glm::dot(q, p.direction));
    const double top = p.distance >= 0.0 ? std::max(lo + p.distance, hi) : std::min(hi + p.distance, lo);
    PolyMesh out;
    for (std::size_t i = 0; i < n; ++i) {
        const vec3 a = base.faces[i].outer[0], b = base.faces[i].outer[1];
        vec3 ta = a + ends[i].first * p.distance, tb = b + ends[i].second * p.distance;
        if (p.flat) {
            ta = a + p.direction * (top - glm::dot(a, p.direction));
            tb = b + p.direction * (top - glm::dot(b, p.direction));
        }
        out.faces.push_back(Face{{a, b, tb, ta}, {}, {}});
    }
    double signed_distance = p.distance;
    if (p.flat) signed_distance = p.distance >= 0.0 ? top - lo : top - hi;
    const vec3 y = p.along == geometry::ExtrudeAlong::VertexNormals ? ends[0].first : dir[0];
    set_extruded(cur, std::move(out), std::vector<FaceTag>(n, FaceTag::None), y, signed_distance);
    return false;
}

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
    if (all_edges(base)) return extrude_edges(d, st, cur, base, p);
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

/// The outward horizontal normals (world) of the lot's street edges: edge i
/// of the lot's outer loop is on a street when its streetWidth attribute
/// (one width per edge, as CityEngine's auto-generated street widths give
/// it) is above 0. The same reading as comp's street.* selectors.
std::vector<vec3> street_sides(const Lot& lot) {
    std::vector<vec3> out;
    const auto it = lot.attributes.find("streetWidth");
    if (it == lot.attributes.end()) return out;
    const std::string& text = it->second;
    std::vector<double> widths;
    for (std::size_t i = 0; i < text.size();) {
        char* end = nullptr;
        const double v = std::strtod(text.c_str() + i, &end);
        if (end == text.c_str() + i) {
            ++i;
            continue;
        }
        widths.push_back(v);
        i = std::size_t(end - text.c_str());
    }
    const auto& o = lot.polygon.outer;
    for (std::size_t i = 0; i < widths.size() && i < o.size(); ++i) {
        if (!(widths[i] > 0)) continue;
        const vec3 d = o[(i + 1) % o.size()] - o[i];
        const vec3 n(-d.z, 0.0, d.x);  // outward for a loop counter-clockwise seen from above
        if (glm::length(n) > 0) out.push_back(glm::normalize(n));
    }
    return out;
}

/// The street side of an edge facing `out_w` (world): street.front when it
/// faces a street edge (within 45 degrees of its outward normal), else back
/// (facing away from the first street edge), right or left of it; as comp's
/// street.* selectors classify. Empty streets: the object directions (side_of).
Side street_side_of(const std::vector<vec3>& streets, const vec3& out_w) {
    vec3 h(out_w.x, 0.0, out_w.z);
    if (glm::length(h) < 1e-9) return Side::Back;
    h = glm::normalize(h);
    const double c45 = std::sqrt(0.5);
    for (const vec3& s : streets)
        if (glm::dot(h, s) >= c45 - 1e-12) return Side::Front;
    const vec3 s0 = streets[0];
    const vec3 r0 = glm::cross(vec3(0, 1, 0), s0);
    return glm::dot(h, s0) <= -c45 ? Side::Back : glm::dot(h, r0) > 0 ? Side::Right : Side::Left;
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

/// One slope of an envelope: the plane it keeps the volume under (unit
/// normal, offset: dot(normal, P) <= k) and, for concave faces, its edge
/// (a, b, its outward normal: all across H).
struct Cut {
    vec3 normal;
    double k;
    vec3 a, b, out;
};

/// Whether the loop (normal n) has a reflex corner.
bool has_reflex_corner(const std::vector<vec3>& loop, const vec3& n) {
    const std::size_t m = loop.size();
    for (std::size_t i = 0; i < m; ++i) {
        const vec3 e0 = loop[i] - loop[(i + m - 1) % m], e1 = loop[(i + 1) % m] - loop[i];
        if (glm::dot(glm::cross(e0, e1), n) < -1e-12 * (glm::dot(e0, e0) + glm::dot(e1, e1))) return true;
    }
    return false;
}

/// The envelope of a concave face (or one with holes): each slope cuts only
/// the part of the volume over its own edge's side, the points whose foot
/// on the edge's line lies within the edge and that are on its inner side
/// (on a convex face every point is, and the cut is along the whole line).
/// The face is cut into cells by those bounds (the perpendiculars at the
/// edges' ends and the edges' lines, across H), each cell's prism is cut by
/// its slopes and the top, and the cells' walls on the cutting planes are
/// merged (shared parts dropped, steps between cells kept), so the volume
/// stays closed. Empty when the cells would be too many (the caller then
/// cuts along whole lines).
std::optional<PolyMesh> concave_envelope(const Face& fc, const vec3& H, const std::vector<Cut>& cuts, double reach,
                                         double max_h) {
    constexpr std::size_t kMaxCells = 512;
    const vec3 n = geometry::normal(fc.outer);
    vec3 ax = std::fabs(H.x) < 0.9 ? vec3(1, 0, 0) : vec3(0, 0, 1);
    ax = glm::normalize(ax - H * glm::dot(ax, H));
    const vec3 ay = glm::cross(H, ax);
    auto flat = [&](const vec3& q) { return vec2(glm::dot(q, ax), glm::dot(q, ay)); };
    const vec3 o = fc.outer[0];
    const double nh = glm::dot(n, H);
    auto lift = [&](const vec2& q) {
        const vec3 p = ax * q.x + ay * q.y;
        return p + H * (glm::dot(n, o - p) / nh);  // onto the face's plane, along H
    };
    auto loop2 = [&](const std::vector<vec3>& l) {
        geometry::Loop r;
        for (const vec3& q : l) r.push_back(flat(q));
        return r;
    };
    geometry::Polygon base{loop2(fc.outer), {}};
    for (const auto& h : fc.holes) base.holes.push_back(loop2(h));
    if (geometry::signed_area(base.outer) < 0.0) {
        std::reverse(base.outer.begin(), base.outer.end());
        for (auto& h : base.holes) std::reverse(h.begin(), h.end());
    }
    Box3 fb;
    for (const vec3& q : fc.outer) fb.extend(q);
    const double big = 4.0 * glm::length(fb.size()) + 1.0 + glm::length(flat(fb.min)) + glm::length(flat(fb.max));
    // The cutting lines: per slope, its edge's line and the perpendiculars at its ends.
    struct Line {
        vec2 p, d;  // a point and the unit direction
    };
    std::vector<Line> lines;
    for (const Cut& c : cuts) {
        const vec2 a = flat(c.a), b = flat(c.b);
        if (glm::distance(a, b) < 1e-9) continue;
        const vec2 d = glm::normalize(b - a), perp(-d.y, d.x);
        lines.push_back({a, d});
        lines.push_back({a, perp});
        lines.push_back({b, perp});
    }
    std::vector<geometry::Polygon> cells{base};
    for (const Line& l : lines) {
        const vec2 side(-l.d.y, l.d.x);
        const geometry::Polygon left{{l.p - l.d * big, l.p + l.d * big, l.p + l.d * big + side * big, l.p - l.d * big + side * big}, {}};
        std::vector<geometry::Polygon> next;
        for (const geometry::Polygon& c : cells) {
            for (auto op : {geometry::BoolOp::Intersection, geometry::BoolOp::Difference})
                for (geometry::Polygon& q : geometry::boolean({c}, {left}, op))
                    if (std::abs(geometry::signed_area(q.outer)) > 1e-9) next.push_back(std::move(q));
        }
        cells = std::move(next);
        if (cells.size() > kMaxCells) return std::nullopt;
    }
    // Each cell's solid.
    PolyMesh all;
    for (const geometry::Polygon& c : cells) {
        vec2 cen(0.0);
        double area = 0.0;
        for (std::size_t i = 0; i < c.outer.size(); ++i) {
            const vec2 p0 = c.outer[i], p1 = c.outer[(i + 1) % c.outer.size()];
            const double w = p0.x * p1.y - p1.x * p0.y;
            cen += (p0 + p1) * w;
            area += w;
        }
        if (std::abs(area) < 1e-12) continue;
        cen /= 3.0 * area;
        Face cf;
        for (const vec2& q : c.outer) cf.outer.push_back(lift(q));
        for (const auto& h : c.holes) {
            cf.holes.emplace_back();
            for (const vec2& q : h) cf.holes.back().push_back(lift(q));
        }
        if (glm::dot(geometry::normal(cf.outer), H) < 0.0) geometry::flip(cf);
        geometry::ExtrudeParams ep;
        ep.along = geometry::ExtrudeAlong::Direction;
        ep.direction = H;
        ep.distance = reach;
        PolyMesh solid = geometry::extrude_mesh(PolyMesh{{cf}}, ep).mesh;
        if (reach >= max_h) solid = clip_below(solid, H, glm::dot(H, o) + max_h);
        for (const Cut& k : cuts) {
            const vec2 a = flat(k.a), b = flat(k.b);
            const double len = glm::distance(a, b);
            if (len < 1e-9) continue;
            const vec2 d = (b - a) / len;
            const double along = glm::dot(cen - a, d);
            const double depth = -glm::dot(cen - a, flat(k.out));  // flat(out) is the outward direction in 2D
            if (along < -1e-7 || along > len + 1e-7 || depth < -1e-7) continue;
            solid = clip_below(solid, k.normal, k.k);
        }
        for (Face& g : solid.faces) all.faces.push_back(std::move(g));
    }
    // Merge the walls on the cutting planes.
    std::vector<char> used(all.faces.size(), 0);
    PolyMesh out;
    const double tol = 1e-6 * (1.0 + glm::length(fb.size()));
    for (const Line& l : lines) {
        const vec3 ldir = glm::normalize(ax * double(l.d.x) + ay * double(l.d.y));
        const vec3 lnorm = glm::cross(ldir, H);
        const double off = glm::dot(ax * double(l.p.x) + ay * double(l.p.y), lnorm);
        std::vector<geometry::Polygon> pos, neg;
        for (std::size_t i = 0; i < all.faces.size(); ++i) {
            if (used[i]) continue;
            const Face& g = all.faces[i];
            bool on = true;
            for (const vec3& q : g.outer) on = on && std::abs(glm::dot(q, lnorm) - off) <= tol;
            if (!on) continue;
            used[i] = 1;
            auto to2 = [&](const std::vector<vec3>& loop) {
                geometry::Loop r;
                for (const vec3& q : loop) r.emplace_back(glm::dot(q, ldir), glm::dot(q, H));
                return r;
            };
            geometry::Polygon pg{to2(g.outer), {}};
            for (const auto& h : g.holes) pg.holes.push_back(to2(h));
            const bool plus = glm::dot(geometry::normal(g.outer), lnorm) > 0.0;
            if (geometry::signed_area(pg.outer) < 0.0) {
                std::reverse(pg.outer.begin(), pg.outer.end());
                for (auto& h : pg.holes) std::reverse(h.begin(), h.end());
            }
            (plus ? pos : neg).push_back(std::move(pg));
        }
        if (pos.empty() && neg.empty()) continue;
        const std::vector<geometry::Polygon> up = geometry::boolean(pos, {}, geometry::BoolOp::Union);
        const std::vector<geometry::Polygon> un = geometry::boolean(neg, {}, geometry::BoolOp::Union);
        auto emit = [&](const std::vector<geometry::Polygon>& ps, bool plus) {
            for (const geometry::Polygon& pg : ps) {
                if (std::abs(geometry::signed_area(pg.outer)) < 1e-9) continue;
                auto to3 = [&](const geometry::Loop& loop) {
                    std::vector<vec3> r;
                    for (const vec2& q : loop) r.push_back(ldir * q.x + H * q.y + lnorm * off);
                    if (!plus) std::reverse(r.begin(), r.end());
                    return r;
                };
                Face f3{to3(pg.outer), {}, {}};
                for (const auto& h : pg.holes) f3.holes.push_back(to3(h));
                out.faces.push_back(std::move(f3));
            }
        };
        emit(un.empty() ? up : geometry::boolean(up, un, geometry::BoolOp::Difference), true);
        emit(up.empty() ? un : geometry::boolean(un, up, geometry::BoolOp::Difference), false);
    }
    // The cells' other faces: the pieces of one plane (the top, a slope,
    // the bottom, a vertical side) become one face again.
    std::map<std::tuple<long long, long long, long long, long long>, std::vector<std::size_t>> planes;
    std::vector<std::tuple<long long, long long, long long, long long>> order;
    for (std::size_t i = 0; i < all.faces.size(); ++i) {
        if (used[i] || all.faces[i].outer.size() < 3) continue;
        const vec3 fn = geometry::normal(all.faces[i].outer);
        if (fn == vec3(0.0)) continue;
        const auto key = std::make_tuple(std::llround(fn.x * 1e6), std::llround(fn.y * 1e6), std::llround(fn.z * 1e6),
                                         std::llround(glm::dot(fn, all.faces[i].outer[0]) / tol));
        auto [it, fresh] = planes.emplace(key, std::vector<std::size_t>{});
        if (fresh) order.push_back(key);
        it->second.push_back(i);
    }
    for (const auto& key : order) {
        const std::vector<std::size_t>& ids = planes[key];
        if (ids.size() == 1) {
            out.faces.push_back(std::move(all.faces[ids[0]]));
            continue;
        }
        const vec3 fn = geometry::normal(all.faces[ids[0]].outer);
        vec3 u = std::fabs(fn.x) < 0.9 ? vec3(1, 0, 0) : vec3(0, 1, 0);
        u = glm::normalize(u - fn * glm::dot(u, fn));
        const vec3 v = glm::cross(fn, u);
        const double off = glm::dot(fn, all.faces[ids[0]].outer[0]);
        std::vector<geometry::Polygon> ps;
        for (std::size_t i : ids) {
            auto to2 = [&](const std::vector<vec3>& loop) {
                geometry::Loop r;
                for (const vec3& q : loop) r.emplace_back(glm::dot(q, u), glm::dot(q, v));
                return r;
            };
            geometry::Polygon pg{to2(all.faces[i].outer), {}};
            for (const auto& h : all.faces[i].holes) pg.holes.push_back(to2(h));
            ps.push_back(std::move(pg));
        }
        for (const geometry::Polygon& pg : geometry::boolean(ps, {}, geometry::BoolOp::Union)) {
            auto to3 = [&](const geometry::Loop& loop) {
                std::vector<vec3> r;
                for (const vec2& q : loop) r.push_back(u * q.x + v * q.y + fn * off);
                return r;
            };
            Face f3{to3(pg.outer), {}, {}};
            for (const auto& h : pg.holes) f3.holes.push_back(to3(h));
            out.faces.push_back(std::move(f3));
        }
    }
    return out;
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
    // The sides by the lot's street edges where it has them (streetWidth),
    // else by the object's directions, as the reference says.
    const std::vector<vec3> streets = per_edge ? std::vector<vec3>{} : street_sides(d.lot_);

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
                    switch (streets.empty() ? side_of(out_n) : street_side_of(streets, cur.rot * out_n)) {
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
                cuts.push_back({N / L, (lim.base + glm::dot(H, o) + t * glm::dot(out_n, a)) / L, a, b, out_n});
                reach = std::min(reach, std::max(lim.base, 0.0) + t * diag + 1.0);
            }
        };
        edges_of(fc.outer);
        for (const auto& h : fc.holes) edges_of(h);
        // A concave face (or one with holes): each slope over its own edge's side.
        if (!cuts.empty() && (!fc.holes.empty() || has_reflex_corner(fc.outer, n))) {
            if (std::optional<PolyMesh> solid = concave_envelope(fc, H, cuts, reach, max_h)) {
                for (Face& g : solid->faces) out.faces.push_back(std::move(g));
                continue;
            }
            d.shared_.diags.warning(st.loc, "envelope: a face has too many sloped edges to cut each slope over its "
                                            "own edge's side; its slopes cut along their edges' whole lines");
        }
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
