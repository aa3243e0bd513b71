// comp: the component split of a shape into its faces, edges, face edges,
// vertices, face vertices, groups, materials or holes, and the selectors
// (front, side, world.north, vertical, inside, eave, isTagged(...), logical
// expressions, an index ...) that comp and setback share.
//
// Comp and its selectors follow P. Müller, P. Wonka, S. Haegler, A. Ulmer,
// L. Van Gool, "Procedural Modeling of Buildings", ACM SIGGRAPH 2006
// (section 4), as CityEngine's CGA reference defines them today: component
// order, component scopes, the three operators (':' one shape per
// component, '=' one for all, '=:' one per connected set), comp.index /
// comp.total / comp.sel per selector, and the trim planes of face
// components (ops_trim.cpp builds and applies them).
#include "interp/fns.hpp"
#include "interp/ops.hpp"
#include "resolve/comp_selectors.hpp"

#include "geometry/mesh.hpp"
#include "geometry/polygon.hpp"
#include "geometry/uv.hpp"
#include "grammar/parser.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <optional>
#include <unordered_map>

namespace proclod::interp {

using namespace ast;

namespace {

using FaceClass = Geometry::FaceClass;

/// The reference's angle classes: the angle a of a normal to the xz-plane of
/// the frame, in degrees: horizontal ]78.75, 90] and [-90, -78.75],
/// aslant ]11.25, 78.75], vertical ]-11.25, 11.25], nutant ]-78.75, -11.25].
/// (The reference's table prints nutant's lower bound as -78.55, a typo: the
/// classes would leave a gap; -78.75 mirrors aslant.)
enum class Slope { Horizontal, Aslant, Vertical, Nutant };

Slope slope_of(const vec3& n) {
    const double a = glm::degrees(std::asin(std::clamp(n.y, -1.0, 1.0)));
    if (a > 78.75 || a <= -78.75) return Slope::Horizontal;
    if (a > 11.25) return Slope::Aslant;
    if (a > -11.25) return Slope::Vertical;
    return Slope::Nutant;
}

/// The quadrant of a direction (front +z, back -z, right +x, left -x, top
/// +y, bottom -y) by its largest component; ties go to y, then z.
const char* quadrant_of(const vec3& n) {
    const double ax = std::fabs(n.x), ay = std::fabs(n.y), az = std::fabs(n.z);
    if (ay >= ax - 1e-9 && ay >= az - 1e-9) return n.y > 0 ? "top" : "bottom";
    if (az >= ax - 1e-9) return n.z > 0 ? "front" : "back";
    return n.x > 0 ? "right" : "left";
}

/// A quadrant, angle-class or side keyword on a direction `n` in the frame it names.
std::optional<bool> frame_keyword(std::string_view key, const vec3& n) {
    if (glm::dot(n, n) < 0.25) return false;  // degenerate component: no direction
    if (key == "side") return slope_of(n) != Slope::Horizontal;
    if (key == "horizontal") return slope_of(n) == Slope::Horizontal;
    if (key == "vertical") return slope_of(n) == Slope::Vertical;
    if (key == "aslant") return slope_of(n) == Slope::Aslant;
    if (key == "nutant") return slope_of(n) == Slope::Nutant;
    if (key == "front" || key == "back" || key == "left" || key == "right" || key == "top" || key == "bottom")
        return key == quadrant_of(n);
    return std::nullopt;
}


bool is_selector_word(std::string_view w) {
    static constexpr std::string_view words[] = {"front", "back", "left", "right", "top", "bottom", "side",
                                                 "all", "vertical", "horizontal", "aslant", "nutant",
                                                 "inside", "border", "eave", "hip", "valley", "ridge"};
    for (std::string_view x : words)
        if (w == x) return true;
    for (std::string_view prefix : {"object.", "world.", "street."})
        if (w.substr(0, prefix.size()) == prefix) return true;
    return false;
}

// ---- topology: welded vertices, edges and their faces ----------------------

struct Topology {
    std::vector<vec3> verts;
    /// face -> loops (outer, then holes) -> vertex ids
    std::vector<std::vector<std::vector<int>>> loops;
    struct Edge {
        int a = 0, b = 0;             ///< as first met (a -> b in that face's loop)
        int face = 0, loop = 0, k = 0;  ///< where first met
        std::vector<int> faces;       ///< every face using it (once per use)
    };
    std::vector<Edge> edges;  ///< in first-met order: CGA's edge indices
    std::vector<std::vector<std::vector<int>>> loop_edges;  ///< face -> loop -> k -> edge id
    std::vector<std::vector<int>> vert_faces;               ///< vertex -> faces using it
};

Topology build_topology(const PolyMesh& pm) {
    Topology t;
    geometry::VertexWelder weld(pm);
    auto vid = [&](const vec3& p) {
        const auto [id, fresh] = weld.id(p);
        if (fresh) {
            t.verts.push_back(p);
            t.vert_faces.emplace_back();
        }
        return id;
    };
    std::unordered_map<std::uint64_t, int> edge_ids;
    t.loops.resize(pm.faces.size());
    t.loop_edges.resize(pm.faces.size());
    for (std::size_t fi = 0; fi < pm.faces.size(); ++fi) {
        const Face& f = pm.faces[fi];
        std::vector<const std::vector<vec3>*> ls{&f.outer};
        for (const auto& h : f.holes) ls.push_back(&h);
        for (std::size_t li = 0; li < ls.size(); ++li) {
            std::vector<int> loop;
            for (const vec3& p : *ls[li]) loop.push_back(vid(p));
            for (int v : loop)
                if (t.vert_faces[v].empty() || t.vert_faces[v].back() != int(fi)) t.vert_faces[v].push_back(int(fi));
            std::vector<int> le(loop.size(), -1);
            if (loop.size() >= 2) {
                for (std::size_t k = 0; k < loop.size(); ++k) {
                    int a = loop[k], b = loop[(k + 1) % loop.size()];
                    if (a == b) continue;
                    std::uint64_t key = (std::uint64_t(std::min(a, b)) << 32) | std::uint32_t(std::max(a, b));
                    auto [it, fresh] = edge_ids.emplace(key, int(t.edges.size()));
                    if (fresh) {
                        Topology::Edge e;
                        e.a = a;
                        e.b = b;
                        e.face = int(fi);
                        e.loop = int(li);
                        e.k = int(k);
                        t.edges.push_back(e);
                    }
                    t.edges[std::size_t(it->second)].faces.push_back(int(fi));
                    le[k] = it->second;
                }
            }
            t.loops[fi].push_back(std::move(loop));
            t.loop_edges[fi].push_back(std::move(le));
        }
    }
    return t;
}

vec3 safe_normal(const std::vector<vec3>& loop) {
    vec3 n = loop.size() >= 3 ? geometry::normal(loop) : vec3(0.0);
    return glm::length(n) > 0.5 ? glm::normalize(n) : vec3(0.0);
}

/// Any unit vector perpendicular to `z`, preferring `hint` projected.
vec3 perpendicular(const vec3& z, const vec3& hint) {
    vec3 x = hint - z * glm::dot(hint, z);
    if (glm::length(x) < 1e-9) {
        const vec3 alt = std::fabs(z.x) < 0.9 ? vec3(1, 0, 0) : vec3(0, 1, 0);
        x = alt - z * glm::dot(alt, z);
    }
    return glm::normalize(x);
}

/// The roof-edge class of every edge, by the reference's definitions: on the
/// roof surface (the faces not tagged "roof.bottom"), an eave is a
/// horizontal border edge at the bottom of its face; a valley an inside edge
/// whose two faces form a concavity; a hip an inside edge that meets an eave;
/// a ridge any other inside edge. Used when the geometry carries no edge
/// labels (Geometry::edge_class).
std::vector<EdgeClass> classify_roof_edges(const PolyMesh& pm, const Geometry& g, const Topology& t) {
    const std::size_t nf = pm.faces.size();
    std::vector<char> surface(nf, 1);
    std::vector<vec3> normals(nf);
    std::vector<double> min_y(nf, 0.0);
    for (std::size_t i = 0; i < nf; ++i) {
        normals[i] = safe_normal(pm.faces[i].outer);
        if (i < g.face_tags().size())
            for (const std::string& tag : g.face_tags()[i])
                if (tag == "roof.bottom") surface[i] = 0;
        double lo = 1e300;
        for (const vec3& p : pm.faces[i].outer) lo = std::min(lo, p.y);
        min_y[i] = lo;
    }
    std::vector<EdgeClass> out(t.edges.size(), EdgeClass::None);
    std::vector<char> eave_vertex(t.verts.size(), 0);
    std::vector<std::vector<int>> on_surface(t.edges.size());
    for (std::size_t e = 0; e < t.edges.size(); ++e) {
        for (int f : t.edges[e].faces)
            if (surface[std::size_t(f)]) on_surface[e].push_back(f);
        const Topology::Edge& ed = t.edges[e];
        const vec3 a = t.verts[std::size_t(ed.a)], b = t.verts[std::size_t(ed.b)];
        const double len = glm::length(b - a);
        if (on_surface[e].size() != 1 || len <= 0) continue;
        const int f = on_surface[e][0];
        const double tol = 1e-6 * std::max(1.0, len);
        if (std::fabs(a.y - b.y) <= tol && std::max(a.y, b.y) <= min_y[std::size_t(f)] + tol) {
            out[e] = EdgeClass::Eave;
            eave_vertex[std::size_t(ed.a)] = eave_vertex[std::size_t(ed.b)] = 1;
        }
    }
    for (std::size_t e = 0; e < t.edges.size(); ++e) {
        if (on_surface[e].size() != 2) continue;
        const int f0 = on_surface[e][0], f1 = on_surface[e][1];
        // Concave when the second face's centre lies in front of the first's plane.
        vec3 c1(0.0);
        for (const vec3& p : pm.faces[std::size_t(f1)].outer) c1 += p;
        c1 /= double(std::max<std::size_t>(1, pm.faces[std::size_t(f1)].outer.size()));
        const vec3 p0 = t.verts[std::size_t(t.edges[e].a)];
        const double ext = glm::length(c1 - p0);
        if (glm::dot(normals[std::size_t(f0)], c1 - p0) > 1e-6 * std::max(1.0, ext)) out[e] = EdgeClass::Valley;
        else if (eave_vertex[std::size_t(t.edges[e].a)] || eave_vertex[std::size_t(t.edges[e].b)]) out[e] = EdgeClass::Hip;
        else out[e] = EdgeClass::Ridge;
    }
    return out;
}

/// Does tag query `q` match tag `tag`? Subtags are separated by '.'; '?'
/// matches exactly one subtag, '*' one or more; a query matches a tag that
/// starts with subtags it matches ("Facade" matches "Facade.Front").
}  // namespace

bool tag_query_matches(std::string_view q, std::string_view tag) {
    auto head = [](std::string_view s) { return s.substr(0, std::min(s.find('.'), s.size())); };
    auto tail = [](std::string_view s) {
        const auto dot = s.find('.');
        return dot == std::string_view::npos ? std::string_view() : s.substr(dot + 1);
    };
    if (q.empty()) return true;
    if (tag.empty()) return false;
    const std::string_view qh = head(q), th = head(tag);
    if (qh == "*") {
        // One or more subtags: try every split point.
        for (std::string_view rest = tail(tag);; rest = tail(rest)) {
            if (tag_query_matches(tail(q), rest)) return true;
            if (rest.empty()) return false;
        }
    }
    if (qh != "?" && qh != th) return false;
    return tag_query_matches(tail(q), tail(tag));
}

namespace {

bool face_tagged(const Geometry& g, int face, std::string_view q) {
    if (face < 0 || std::size_t(face) >= g.face_tags().size()) return false;
    for (const std::string& t : g.face_tags()[std::size_t(face)])
        if (tag_query_matches(q, t)) return true;
    return false;
}

enum class Kind { Faces, Edges, FaceEdges, Vertices, FaceVertices, Groups, Materials, Holes };

/// One component: its geometry (in the split shape's scope frame), its
/// axes, the direction its selectors classify, and what it touches.
struct Component {
    Face geom;                 ///< a hole as a face, or 2 points (edges), or 1 point (vertices); faces: empty (see `own`)
    bool own = true;           ///< false: the geometry is face faces[0] of the split shape (no copy)
    std::vector<Face> extra;   ///< groups and materials: every face
    mat3 axes{1.0};            ///< x, y, z in the scope frame
    vec3 normal{0.0};          ///< the direction quadrant and angle selectors classify (scope frame)
    std::vector<int> faces;    ///< source faces (faces, holes, fe, fv: one; edges, vertices: adjacent)
    std::vector<int> verts;    ///< welded vertex ids (connectivity)
    std::vector<int> edges;    ///< edge ids (connectivity of faces)
    int edge = -1;             ///< the edge (e, fe)
    int vert = -1;             ///< the vertex (v, fv)
    bool border = false;
};

struct Ctx {
    Deriver& d;
    const Stmt& st;
    Shape& cur;
    const Frame& f;
    Kind kind;
    bool align = true;
    const Geometry& g;
    const PolyMesh& pm;
    std::optional<Topology> topo;
    std::vector<EdgeClass> roof;  ///< per edge (comp(e), when asked for)
    bool roof_done = false;
    mat3 to_object{1.0};          ///< world -> object frame
    StreetFrame streets;          ///< the lot's street edges (when a selector reads street.*)
    std::vector<Component> comps;

    Ctx(Deriver& d_, const Stmt& st_, Shape& cur_, const Frame& f_, Kind k, const Geometry& g_, const PolyMesh& pm_)
        : d(d_), st(st_), cur(cur_), f(f_), kind(k), g(g_), pm(pm_) {}

    const Topology& topology() {
        if (!topo) topo = build_topology(pm);
        return *topo;
    }
};

bool is_border_edge(const Topology& t, int e) { return e >= 0 && t.edges[std::size_t(e)].faces.size() == 1; }

/// The roof-edge class of every edge: the geometry's labels, else by the definitions.
const std::vector<EdgeClass>& roof_classes(Ctx& c) {
    if (c.roof_done) return c.roof;
    c.roof_done = true;
    const Topology& t = c.topology();
    if (!c.g.edge_class().empty()) {
        c.roof.assign(t.edges.size(), EdgeClass::None);
        for (std::size_t fi = 0; fi < c.g.edge_class().size() && fi < t.loop_edges.size(); ++fi)
            for (std::size_t q = 0; q < c.g.edge_class()[fi].size() && q < t.loop_edges[fi][0].size(); ++q) {
                const int e = t.loop_edges[fi][0][q];
                if (e >= 0 && c.g.edge_class()[fi][q] != EdgeClass::None) c.roof[std::size_t(e)] = c.g.edge_class()[fi][q];
            }
    } else {
        c.roof = classify_roof_edges(c.pm, c.g, t);
    }
    return c.roof;
}

bool is_roof_bottom(const Geometry& g, int face) {
    if (face < 0 || std::size_t(face) >= g.face_tags().size()) return false;
    for (const std::string& tag : g.face_tags()[std::size_t(face)])
        if (tag == "roof.bottom") return true;
    return false;
}

/// The component list of `kind`, in CGA's index order.
void make_components(Ctx& c) {
    const PolyMesh& pm = c.pm;
    const std::size_t nf = pm.faces.size();
    auto face_axes = [&](const std::vector<vec3>& loop, const vec3& n) {
        vec3 x = loop.size() >= 2 ? loop[1] - loop[0] : vec3(1, 0, 0);
        x = perpendicular(n, x);
        return mat3(x, glm::cross(n, x), n);
    };
    switch (c.kind) {
    case Kind::Faces:
        for (std::size_t i = 0; i < nf; ++i) {
            Component k;
            k.own = false;
            k.normal = safe_normal(pm.faces[i].outer);
            if (k.normal != vec3(0.0)) k.axes = face_axes(pm.faces[i].outer, k.normal);
            k.faces = {int(i)};
            c.comps.push_back(std::move(k));
        }
        break;
    case Kind::Holes:
        for (std::size_t i = 0; i < nf; ++i) {
            for (const auto& h : pm.faces[i].holes) {
                if (h.size() < 3) continue;
                Component k;
                // The hole as a face turned like its face (a hole runs the other
                // way): backwards from its first vertex, as extrude's bottom.
                k.geom.outer.assign(1, h[0]);
                k.geom.outer.insert(k.geom.outer.end(), h.rbegin(), h.rend() - 1);
                if (!pm.faces[i].uvs.empty()) geometry::carry_uvs(pm.faces[i], k.geom);
                k.normal = safe_normal(k.geom.outer);
                if (k.normal != vec3(0.0)) k.axes = face_axes(k.geom.outer, k.normal);
                k.faces = {int(i)};
                c.comps.push_back(std::move(k));
            }
        }
        break;
    case Kind::Groups:
    case Kind::Materials: {
        // Rule geometry is one group of one material. An inserted asset's
        // groups are its OBJ g / o groups or glTF nodes (AssetGroups), each
        // its triangles in the asset's order, groups in first-use order; its
        // materials are its material parts.
        std::vector<std::vector<Face>> sets;
        const AssetGroups* groups = c.g.asset ? &c.g.asset->groups : nullptr;
        if (c.kind == Kind::Groups && groups && groups->names.size() > 1 &&
            groups->of_triangle.size() == pm.faces.size()) {
            sets.resize(groups->names.size());
            for (std::size_t i = 0; i < nf; ++i) sets[groups->of_triangle[i]].push_back(pm.faces[i]);
        } else if (c.g.asset && c.g.asset->parts.size() > 1) {
            for (const AssetPart& part : c.g.asset->parts) {
                std::vector<Face> fs;
                const TriMesh& t = part.mesh;
                for (std::size_t i = 0; i + 2 < t.indices.size(); i += 3) {
                    Face fc;
                    for (int q = 0; q < 3; ++q)
                        fc.outer.push_back(vec3(c.g.asset_xform * glm::dvec4(vec3(t.positions[t.indices[i + q]]), 1.0)));
                    fs.push_back(std::move(fc));
                }
                sets.push_back(std::move(fs));
            }
        } else {
            sets.push_back(pm.faces);
        }
        for (auto& s : sets) {
            if (s.empty()) continue;
            Component k;
            k.geom = s[0];
            k.normal = safe_normal(k.geom.outer);
            k.extra = std::move(s);
            c.comps.push_back(std::move(k));
        }
        break;
    }
    case Kind::Edges: {
        const Topology& t = c.topology();
        const std::vector<EdgeClass>& roof = roof_classes(c);
        for (std::size_t e = 0; e < t.edges.size(); ++e) {
            const Topology::Edge& ed = t.edges[e];
            Component k;
            vec3 avg(0.0);
            for (int fi : ed.faces) avg += safe_normal(pm.faces[std::size_t(fi)].outer);
            // Roof edges are oriented as the reference says: an eave
            // anti-clockwise around its roof face (as that face's loop runs),
            // hips, valleys and ridges upwards (ending higher); other edges
            // as first met.
            int ia = ed.a, ib = ed.b;
            const EdgeClass rc = roof[e];
            if (rc == EdgeClass::Eave) {
                for (int fi : ed.faces) {
                    if (is_roof_bottom(c.g, fi)) continue;
                    for (std::size_t li = 0; li < t.loops[std::size_t(fi)].size(); ++li)
                        for (std::size_t q = 0; q < t.loops[std::size_t(fi)][li].size(); ++q)
                            if (t.loop_edges[std::size_t(fi)][li][q] == int(e)) {
                                ia = t.loops[std::size_t(fi)][li][q];
                                ib = t.loops[std::size_t(fi)][li][(q + 1) % t.loops[std::size_t(fi)][li].size()];
                            }
                    break;
                }
            } else if (rc != EdgeClass::None && t.verts[std::size_t(ia)].y > t.verts[std::size_t(ib)].y) {
                std::swap(ia, ib);
            }
            vec3 a = t.verts[std::size_t(ia)], b = t.verts[std::size_t(ib)];
            k.geom.outer = {a, b};
            k.faces = ed.faces;
            k.verts = {ia, ib};
            k.edge = int(e);
            k.border = ed.faces.size() == 1;
            vec3 x = b - a;
            if (glm::length(x) > 0) x = glm::normalize(x);
            vec3 z = glm::length(avg) > 1e-9 ? glm::normalize(avg) : vec3(0.0);
            k.normal = z;
            if (glm::length(x) > 0) {
                z = perpendicular(x, z == vec3(0.0) ? perpendicular(x, vec3(0, 1, 0)) : z);
                k.axes = mat3(x, glm::cross(z, x), z);
            }
            c.comps.push_back(std::move(k));
        }
        break;
    }
    case Kind::FaceEdges:
    case Kind::FaceVertices: {
        const Topology& t = c.topology();
        for (std::size_t i = 0; i < nf; ++i) {
            const vec3 n = safe_normal(pm.faces[i].outer);
            for (std::size_t li = 0; li < t.loops[i].size(); ++li) {
                const std::vector<int>& loop = t.loops[i][li];
                const std::size_t m = loop.size();
                for (std::size_t q = 0; q < m; ++q) {
                    const vec3 p = t.verts[std::size_t(loop[q])];
                    const vec3 next = t.verts[std::size_t(loop[(q + 1) % m])];
                    const vec3 prev = t.verts[std::size_t(loop[(q + m - 1) % m])];
                    Component k;
                    k.faces = {int(i)};
                    vec3 x;
                    if (c.kind == Kind::FaceEdges) {
                        k.geom.outer = {p, next};
                        k.verts = {loop[q], loop[(q + 1) % m]};
                        k.edge = t.loop_edges[i][li][q];
                        k.border = is_border_edge(t, k.edge);
                        x = next - p;
                    } else {
                        k.geom.outer = {p};
                        k.verts = {loop[q]};
                        k.vert = loop[q];
                        // The tangent: the mean of the directions of the two edges at the vertex.
                        const vec3 d0 = glm::length(p - prev) > 0 ? glm::normalize(p - prev) : vec3(0.0);
                        const vec3 d1 = glm::length(next - p) > 0 ? glm::normalize(next - p) : vec3(0.0);
                        x = d0 + d1;
                        if (glm::length(x) < 1e-9) x = d1;
                    }
                    if (glm::length(x) > 0 && n != vec3(0.0)) {
                        x = perpendicular(n, x);
                        // y along the face normal, z out of the face (right-handed).
                        k.axes = mat3(x, n, glm::cross(x, n));
                        k.normal = glm::cross(x, n);
                    }
                    c.comps.push_back(std::move(k));
                }
            }
        }
        if (c.kind == Kind::FaceVertices) {
            std::vector<char> border(t.verts.size(), 0);
            for (const Topology::Edge& e : t.edges)
                if (e.faces.size() == 1) border[std::size_t(e.a)] = border[std::size_t(e.b)] = 1;
            for (Component& k : c.comps) k.border = border[std::size_t(k.vert)];
        }
        break;
    }
    case Kind::Vertices: {
        const Topology& t = c.topology();
        std::vector<char> border(t.verts.size(), 0);
        for (std::size_t e = 0; e < t.edges.size(); ++e)
            if (t.edges[e].faces.size() == 1) border[std::size_t(t.edges[e].a)] = border[std::size_t(t.edges[e].b)] = 1;
        const vec3 hint = vec3(1, 0, 0);  // the split shape's scope x, projected
        for (std::size_t v = 0; v < t.verts.size(); ++v) {
            Component k;
            k.geom.outer = {t.verts[v]};
            k.faces = t.vert_faces[v];
            k.verts = {int(v)};
            k.vert = int(v);
            k.border = border[v];
            vec3 avg(0.0);
            for (int fi : k.faces) avg += safe_normal(pm.faces[std::size_t(fi)].outer);
            if (glm::length(avg) > 1e-9) {
                const vec3 z = glm::normalize(avg);
                const vec3 x = perpendicular(z, hint);
                k.axes = mat3(x, glm::cross(z, x), z);
                k.normal = z;
            }
            c.comps.push_back(std::move(k));
        }
        break;
    }
    }
}

/// Whether any selector reads inside or border (faces and holes then need
/// the topology; others never pay for it).
bool mentions_border(const Expr& e) {
    if (e.kind == ExprKind::Ident && (e.text == "inside" || e.text == "border")) return true;
    if (e.kind == ExprKind::Call || (e.kind == ExprKind::Ident && e.res_kind == RefKind::Function)) return true;
    for (const auto& k : e.kids)
        if (mentions_border(*k)) return true;
    return false;
}

void classify_face_borders(Ctx& c) {
    const auto face_border = [&](std::size_t i) {
        if (i < c.g.face_class().size() && c.g.face_class()[i] != FaceClass::Unknown)
            return c.g.face_class()[i] == FaceClass::Border;
        const Topology& t = c.topology();
        for (const auto& le : t.loop_edges[i])
            for (int e : le)
                if (is_border_edge(t, e)) return true;
        return false;
    };
    for (Component& k : c.comps)
        if (!k.faces.empty()) k.border = face_border(std::size_t(k.faces[0]));
}

// ---- selectors ----------------------------------------------------------------

struct Selecting {
    Ctx& c;
    std::size_t index = 0;  ///< the component being tested
    std::optional<Shape> shape;  ///< the component as a shape (built when an expression needs one)
};

Shape component_shape(Ctx& c, const std::vector<std::size_t>& which);

}  // namespace

bool street_keyword(const StreetFrame& sf, std::string_view key, const vec3& nw);

namespace {

bool keyword_matches(Ctx& c, std::size_t i, std::string_view key) {
    const Component& k = c.comps[i];
    if (key == "all") return true;
    if (key == "inside") return !k.border;
    if (key == "border") return k.border;
    if (key == "eave" || key == "hip" || key == "valley" || key == "ridge") {
        if (k.edge < 0 || c.kind != Kind::Edges) return false;  // edge components only (the reference)
        EdgeClass want = key == "eave" ? EdgeClass::Eave : key == "hip" ? EdgeClass::Hip
                       : key == "valley" ? EdgeClass::Valley : EdgeClass::Ridge;
        return roof_classes(c)[std::size_t(k.edge)] == want;
    }
    const auto any_face = [&](auto&& test) {
        if (k.extra.empty()) return test(k.normal);
        for (const Face& fc : k.extra)
            if (test(safe_normal(fc.outer))) return true;
        return false;
    };
    if (key.substr(0, 6) == "world.")
        return any_face([&](const vec3& n) { return frame_keyword(builtins::world_alias(key.substr(6)), c.cur.rot * n).value_or(false); });
    if (key.substr(0, 7) == "object.")
        return any_face([&](const vec3& n) {
            return frame_keyword(key.substr(7), c.to_object * (c.cur.rot * n)).value_or(false);
        });
    if (key.substr(0, 7) == "street.") {
        if (c.streets.empty())  // no street edges: CityEngine falls back to object.*
            return any_face([&](const vec3& n) {
                return frame_keyword(key.substr(7), c.to_object * (c.cur.rot * n)).value_or(false);
            });
        vec3 n = k.normal;
        // A border edge of a horizontal face (comp(e) of a lot): its
        // direction is its outward normal in the face, as setback's edges.
        if (c.kind == Kind::Edges && k.edge >= 0 && k.faces.size() == 1) {
            const Topology& t = c.topology();
            const Topology::Edge& ed = t.edges[std::size_t(k.edge)];
            const vec3 fn = safe_normal(c.pm.faces[std::size_t(ed.face)].outer);
            if (slope_of(c.cur.rot * fn) == Slope::Horizontal) {
                const vec3 out = glm::cross(t.verts[std::size_t(ed.b)] - t.verts[std::size_t(ed.a)], fn);
                if (glm::length(out) > 0) n = glm::normalize(out);
            }
        }
        if (!k.extra.empty()) return any_face([&](const vec3& fnrm) { return street_keyword(c.streets, key.substr(7), c.cur.rot * fnrm); });
        return street_keyword(c.streets, key.substr(7), c.cur.rot * n);
    }
    return any_face([&](const vec3& n) { return frame_keyword(key, n).value_or(false); });
}

/// The edge tags (Geometry::edge_tags) of every face's loop edge on edge `e`
/// of the topology.
std::vector<std::string> tags_of_edge(Ctx& c, int e) {
    std::vector<std::string> out;
    if (e < 0 || c.g.edge_tags().empty()) return out;
    const Topology& t = c.topology();
    for (std::size_t fi = 0; fi < t.loop_edges.size() && fi < c.g.edge_tags().size(); ++fi) {
        std::size_t at = 0;
        for (const auto& loop : t.loop_edges[fi])
            for (std::size_t q = 0; q < loop.size(); ++q, ++at)
                if (loop[q] == e && at < c.g.edge_tags()[fi].size())
                    for (const std::string& tag : c.g.edge_tags()[fi][at])
                        if (std::find(out.begin(), out.end(), tag) == out.end()) out.push_back(tag);
    }
    return out;
}

/// isTagged(query [, e | v]) on component i: its faces' tags (a face's tags
/// identify its edges and vertices), and an edge component's own edge tags;
/// with e (v), also the faces that share an edge (a vertex) with it.
bool is_tagged(Ctx& c, Selecting& s, const Expr& call) {
    if ((c.g.face_tags().empty() && c.g.edge_tags().empty()) || call.kids.empty()) return false;
    const std::string q = c.d.eval(*call.kids[0], c.cur, c.f).as_string();
    std::string sub;
    if (call.kids.size() > 1) sub = c.d.eval(*call.kids[1], c.cur, c.f).as_string();
    const Component& k = c.comps[s.index];
    if ((c.kind == Kind::Edges || c.kind == Kind::FaceEdges) && !c.g.edge_tags().empty())
        for (const std::string& t : tags_of_edge(c, k.edge))
            if (tag_query_matches(q, t)) return true;
    if (c.g.face_tags().empty()) return false;
    std::vector<int> faces = k.faces;
    if (c.kind == Kind::FaceEdges && k.edge >= 0) faces = c.topology().edges[std::size_t(k.edge)].faces;
    if (c.kind == Kind::FaceVertices && k.vert >= 0) faces = c.topology().vert_faces[std::size_t(k.vert)];
    if (c.kind == Kind::Groups || c.kind == Kind::Materials) {
        faces.resize(c.pm.faces.size());
        std::iota(faces.begin(), faces.end(), 0);
    }
    if (sub == "e" || sub == "v") {
        const Topology& t = c.topology();
        std::vector<int> more = faces;
        for (int fi : faces) {
            if (sub == "e") {
                for (const auto& le : t.loop_edges[std::size_t(fi)])
                    for (int e : le)
                        if (e >= 0) more.insert(more.end(), t.edges[std::size_t(e)].faces.begin(), t.edges[std::size_t(e)].faces.end());
            } else {
                for (const auto& loop : t.loops[std::size_t(fi)])
                    for (int v : loop) more.insert(more.end(), t.vert_faces[std::size_t(v)].begin(), t.vert_faces[std::size_t(v)].end());
            }
        }
        if (c.kind == Kind::Edges || c.kind == Kind::FaceEdges || c.kind == Kind::Vertices || c.kind == Kind::FaceVertices)
            for (int v : k.verts) more.insert(more.end(), t.vert_faces[std::size_t(v)].begin(), t.vert_faces[std::size_t(v)].end());
        faces = std::move(more);
    }
    for (int fi : faces)
        if (face_tagged(c.g, fi, q)) return true;
    return false;
}

bool is_keyword_ident(const Expr& e) {
    return e.kind == ExprKind::Ident && e.res_kind == RefKind::Unresolved && is_selector_word(e.text);
}

/// Whether the value of `e` can differ between components (it reads the
/// shape, or calls a function that may).
bool per_component(const Expr& e) {
    if (e.kind == ExprKind::Call) return true;
    if (e.kind == ExprKind::Ident && (e.res_kind == RefKind::Builtin || e.res_kind == RefKind::Function ||
                                      is_keyword_ident(e)))
        return true;
    for (const auto& k : e.kids)
        if (per_component(*k)) return true;
    return false;
}

/// A selector expression as a condition on component s.index.
bool test(Selecting& s, const Expr& e) {
    Ctx& c = s.c;
    return selector_condition(
        e, is_keyword_ident, [&](const std::string& word) { return keyword_matches(c, s.index, word); },
        [&](const Expr& call) { return is_tagged(c, s, call); },
        [&](const Expr& x) {
            if (!s.shape) s.shape = component_shape(c, {s.index});
            return c.d.eval(x, *s.shape, c.f).as_bool();
        });
}

/// Whether a value matches component i: a number is its index, a bool
/// itself, a string a selector keyword.
bool value_matches(Ctx& c, std::size_t i, const Value& v) {
    if (v.is_float()) return v.as_float() == double(i);
    if (v.is_string()) return is_selector_word(v.as_string()) && keyword_matches(c, i, v.as_string());
    return v.as_bool();
}

/// A selector that reads the component: logical expressions of selectors
/// are conditions (test); any other value matches as value_matches says.
bool top_test(Selecting& s, const Expr& e) {
    const bool logic = is_keyword_ident(e) || e.kind == ExprKind::Bool ||
                       (e.kind == ExprKind::Unary && e.unary_op == UnaryOp::Not) ||
                       (e.kind == ExprKind::Binary && !e.elementwise &&
                        (e.binary_op == BinaryOp::Or || e.binary_op == BinaryOp::And)) ||
                       (e.kind == ExprKind::Call && e.text == "isTagged" && e.res_kind == RefKind::Builtin);
    if (logic) return test(s, e);
    if (!s.shape) s.shape = component_shape(s.c, {s.index});
    return value_matches(s.c, s.index, s.c.d.eval(e, *s.shape, s.c.f));
}

bool mentions_street(const Expr& e) {
    if (e.kind == ExprKind::Ident && e.text.rfind("street.", 0) == 0) return true;
    for (const auto& k : e.kids)
        if (mentions_street(*k)) return true;
    return false;
}

/// One block entry's selector, prepared once per comp.
struct Sel {
    const Expr* key = nullptr;
    enum { All, Index, Keyword, Never, Test } how = All;
    long long index = 0;
    std::string word;
    std::string text;  ///< comp.sel
};

Sel prepare(Ctx& c, const Part& p) {
    Sel s;
    s.key = p.key.get();
    if (!p.key) {
        s.text = "all";
        return s;
    }
    const Expr& e = *p.key;
    s.text = e.kind == ExprKind::Ident ? e.text : print_expr(e);
    if (is_keyword_ident(e)) {
        s.how = Sel::Keyword;
        s.word = e.text;
        return s;
    }
    if (per_component(e)) {
        s.how = Sel::Test;  // evaluated on each component (top_test)
        return s;
    }
    Value v = c.d.eval(e, c.cur, c.f);
    if (v.is_float()) {
        const double x = v.as_float();
        if (std::isfinite(x) && std::fabs(x) < 1e15 && x == std::floor(x) && x >= 0) {
            s.how = Sel::Index;
            s.index = (long long)x;
        } else {
            s.how = Sel::Never;  // not an index: selects nothing
        }
    } else if (v.is_bool()) {
        s.how = v.as_bool() ? Sel::All : Sel::Never;
    } else {
        s.how = Sel::Keyword;
        s.word = v.as_string();
        if (!is_selector_word(s.word)) s.how = Sel::Never;
    }
    return s;
}

// ---- component shapes -----------------------------------------------------------

/// Gives `out` (a copy of the split shape) the components' geometry and scope.
void fill_component(Ctx& c, const std::vector<std::size_t>& which, Shape& out) {
    const Component& first = c.comps[which[0]];
    PolyMesh pm;
    auto g = std::make_shared<Geometry>();
    const bool face_kind = c.kind == Kind::Faces || c.kind == Kind::Holes;
    for (std::size_t i : which) {
        const Component& k = c.comps[i];
        if (!k.extra.empty()) {
            for (const Face& fc : k.extra) pm.faces.push_back(fc);
        } else {
            pm.faces.push_back(k.own ? k.geom : c.pm.faces[std::size_t(k.faces[0])]);  // uvs come along
        }
        // Component tags: a face keeps its own; edges and vertices carry those of their faces.
        if (!c.g.face_tags().empty()) {
            std::vector<std::string> tags;
            for (int fi : k.faces)
                if (std::size_t(fi) < c.g.face_tags().size())
                    tags.insert(tags.end(), c.g.face_tags()[std::size_t(fi)].begin(), c.g.face_tags()[std::size_t(fi)].end());
            auto& own = g->edit_labels().face_tags;
            own.resize(pm.faces.size());
            own.back() = std::move(tags);
        }
        // Edge tags: a face keeps its edges'; an edge (2 points, 2 loop edges) its own.
        if (!c.g.edge_tags().empty()) {
            auto& own = g->edit_labels().edge_tags;
            own.resize(pm.faces.size());
            if (c.kind == Kind::Faces && std::size_t(k.faces[0]) < c.g.edge_tags().size())
                own.back() = c.g.edge_tags()[std::size_t(k.faces[0])];
            else if ((c.kind == Kind::Edges || c.kind == Kind::FaceEdges) && k.own)
                own.back().assign(k.geom.outer.size(), tags_of_edge(c, k.edge));
        }
        if (c.kind == Kind::Edges || c.kind == Kind::FaceEdges) {
            // The edge's default extrusion direction (extrude of edges).
            auto& en = g->edit_labels().edge_normal;
            en.resize(pm.faces.size(), vec3(0.0));
            en.back() = k.normal;
        }
        if (face_kind && c.kind == Kind::Faces && !c.g.edge_class().empty() && std::size_t(k.faces[0]) < c.g.edge_class().size()) {
            auto& own = g->edit_labels().edge_class;
            own.resize(pm.faces.size());
            own.back() = c.g.edge_class()[std::size_t(k.faces[0])];
        }
    }
    if (!g->face_tags().empty()) g->edit_labels().face_tags.resize(pm.faces.size());
    if (!g->edge_class().empty()) g->edit_labels().edge_class.resize(pm.faces.size());
    if (!g->edge_tags().empty()) g->edit_labels().edge_tags.resize(pm.faces.size());
    g->poly = std::move(pm);
    out.geom = g;
    if (c.align && c.kind != Kind::Groups && c.kind != Kind::Materials) {
        realign_scope(out, first.axes);
        // The pivot goes to the component's first vertex (a face's first,
        // an edge's start, the vertex itself) with the scope's axes.
        const Face& src = first.own ? first.geom : c.pm.faces[std::size_t(first.faces[0])];
        if (!src.outer.empty()) set_pivot(out, c.cur.origin + c.cur.rot * src.outer[0], out.rot);
    } else {
        fit_scope_to_geometry(out);  // noAlign (and groups, materials): orientation kept
    }
    if (c.kind == Kind::Faces || c.kind == Kind::Holes) out.size.z = c.align ? 0.0 : out.size.z;
}

Shape component_shape(Ctx& c, const std::vector<std::size_t>& which) {
    Shape out = c.cur;
    out.children = 0;
    fill_component(c, which, out);
    return out;
}

/// The connected sets of `mine` (component indices): faces connect through
/// a shared edge, components without faces through a shared vertex. Sets in
/// the order of their first component.
std::vector<std::vector<std::size_t>> connect_sets(Ctx& c, const std::vector<std::size_t>& mine) {
    const Topology& t = c.topology();
    std::vector<std::size_t> parent(mine.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](std::size_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    std::unordered_map<int, std::size_t> seen;  // edge or vertex id -> first member
    for (std::size_t j = 0; j < mine.size(); ++j) {
        const Component& k = c.comps[mine[j]];
        std::vector<int> keys;
        if (c.kind == Kind::Faces) {
            for (const auto& le : t.loop_edges[std::size_t(k.faces[0])])
                for (int e : le)
                    if (e >= 0) keys.push_back(e);
        } else if (c.kind == Kind::Holes || c.kind == Kind::Groups || c.kind == Kind::Materials) {
            keys.push_back(int(mine[j]));  // holes, groups and materials are their own sets
        } else {
            keys = k.verts;
        }
        for (int key : keys) {
            auto [it, fresh] = seen.emplace(key, j);
            if (!fresh) parent[find(j)] = find(it->second);
        }
    }
    std::vector<std::vector<std::size_t>> sets;
    std::unordered_map<std::size_t, std::size_t> set_of;
    for (std::size_t j = 0; j < mine.size(); ++j) {
        auto [it, fresh] = set_of.emplace(find(j), sets.size());
        if (fresh) sets.emplace_back();
        sets[it->second].push_back(mine[j]);
    }
    return sets;
}

std::optional<Kind> kind_of(const std::string& m) {
    if (m == "f" || m == "faces") return Kind::Faces;
    if (m == "e" || m == "edges") return Kind::Edges;
    if (m == "fe") return Kind::FaceEdges;
    if (m == "v" || m == "vertices") return Kind::Vertices;
    if (m == "fv") return Kind::FaceVertices;
    if (m == "g" || m == "groups") return Kind::Groups;
    if (m == "m" || m == "materials") return Kind::Materials;
    if (m == "h" || m == "holes") return Kind::Holes;
    return std::nullopt;
}

/// comp's and modify's arguments: the component kind (`kinds` lists the
/// ones `verb` takes, for the message) and the scope alignment (zUp, the
/// default, or noAlign). Empty after an error at the argument.
std::optional<std::pair<Kind, bool>> component_args(Deriver& d, const Stmt& st, Shape& cur, const Frame& f,
                                                    const char* verb, const char* kinds, bool edits) {
    const std::string mode = d.eval(*st.args[0], cur, f).as_string();
    const std::optional<Kind> kind = kind_of(mode);
    if (!kind || (edits && (*kind == Kind::Groups || *kind == Kind::Materials || *kind == Kind::Holes))) {
        d.shared_.diags.error(st.args[0]->loc, std::string(verb) + ": unknown component '" + mode + "' (" + kinds +
                                                   (edits ? "); nothing modified" : "); no components made"));
        return std::nullopt;
    }
    bool align = true;
    if (st.args.size() > 1) {
        const std::string a = d.eval(*st.args[1], cur, f).as_string();
        if (a == "noAlign") align = false;
        else if (a != "zUp") {
            d.shared_.diags.error(st.args[1]->loc, std::string(verb) + ": unknown scope alignment '" + a + "' (zUp or noAlign)");
            return std::nullopt;
        }
    }
    return std::make_pair(*kind, align);
}

/// comp's and modify's selection: each part's selector prepared, the lot's
/// street edges and the faces' borders found when a selector reads them,
/// and each component's part (-1: none), exclusive, left to right: the
/// first selector that matches takes it.
std::vector<int> select_components(Ctx& c, const Stmt& st, std::vector<Sel>& sels) {
    sels.clear();
    sels.reserve(st.parts.size());
    bool streets = false, borders = false;
    for (const Part& p : st.parts) {
        sels.push_back(prepare(c, p));
        streets |= p.key && mentions_street(*p.key);
        borders |= p.key && mentions_border(*p.key);
    }
    if (streets) c.streets = street_frame(c.d.lot_);
    if (borders && (c.kind == Kind::Faces || c.kind == Kind::Holes)) classify_face_borders(c);
    const std::size_t n = c.comps.size();
    std::vector<int> owner(n, -1);
    for (std::size_t i = 0; i < n && !c.d.aborted_; ++i) {
        if (c.kind == Kind::Faces && c.comps[i].normal == vec3(0.0)) continue;  // degenerate face
        Selecting s{c, i, std::nullopt};
        for (std::size_t j = 0; j < sels.size(); ++j) {
            const Sel& sel = sels[j];
            bool m = false;
            switch (sel.how) {
            case Sel::All: m = true; break;
            case Sel::Index: m = (long long)i == sel.index; break;
            case Sel::Keyword: m = keyword_matches(c, i, sel.word); break;
            case Sel::Never: m = false; break;
            case Sel::Test: m = top_test(s, *sel.key); break;
            }
            if (m) {
                owner[i] = int(j);
                break;
            }
        }
    }
    return owner;
}

/// Calls `each(j, which, index, total)` for the shapes part j makes of the
/// components it took: one per component (':'), one of them all ('='), or
/// one per connected set ('=:'), in block order.
template <class Each>
void for_each_part_shape(Ctx& c, const Stmt& st, const std::vector<int>& owner, Each&& each) {
    for (std::size_t j = 0; j < st.parts.size() && !c.d.aborted_; ++j) {
        const Part& part = st.parts[j];
        std::vector<std::size_t> mine;
        for (std::size_t i = 0; i < owner.size(); ++i)
            if (owner[i] == int(j)) mine.push_back(i);
        if (mine.empty()) continue;
        if (part.connect) {
            const auto sets = connect_sets(c, mine);
            for (std::size_t q = 0; q < sets.size() && !c.d.aborted_; ++q) each(j, sets[q], int(q), int(sets.size()));
        } else if (part.merge) {
            each(j, mine, 0, 1);
        } else {
            for (std::size_t q = 0; q < mine.size() && !c.d.aborted_; ++q) each(j, {mine[q]}, int(q), int(mine.size()));
        }
    }
}

/// The shape of components `which` (part j's `index`-th of `total`), as a
/// child of the split shape, without trim planes.
Shape component_child(Ctx& c, const std::vector<std::size_t>& which, const Sel& sel, int index, int total) {
    Shape ch = c.d.child_of(c.cur);
    fill_component(c, which, ch);
    ch.comp_index = index;
    ch.comp_total = total;
    ch.comp_sel = sel.text;
    ch.trim_source.reset();
    ch.trim_face = -1;
    return ch;
}

}  // namespace

StreetFrame street_frame(const Lot& lot) {
    StreetFrame out;
    const auto& o = lot.polygon.outer;
    // A streetWidth attribute (CityEngine's per-edge street widths, given as
    // text: --attr streetWidth="[0, 8, 0, 0]") overrides the lot's street edges.
    std::vector<int> edges;
    bool widths = false;
    if (auto it = lot.attributes.find("streetWidth"); it != lot.attributes.end()) {
        const std::string& text = it->second;
        for (std::size_t i = 0, k = 0; i < text.size();) {
            char* end = nullptr;
            const double v = std::strtod(text.c_str() + i, &end);
            if (end == text.c_str() + i) {
                ++i;
                continue;
            }
            if (v > 0) edges.push_back(int(k));
            ++k;
            widths = true;
            i = std::size_t(end - text.c_str());
        }
    }
    if (!widths) edges = lot.street_edges;
    vec3 sum(0.0);
    for (int i : edges) {
        if (i < 0 || std::size_t(i) >= o.size()) continue;
        const vec3 d = o[(std::size_t(i) + 1) % o.size()] - o[std::size_t(i)];
        const vec3 n(-d.z, 0.0, d.x);  // outward for a loop counter-clockwise seen from above
        const double len = glm::length(n);
        if (len <= 0) continue;
        out.normals.push_back(n / len);
        sum += n;
    }
    // Streets on opposite sides (a through lot) cancel: the first street edge is the front then.
    double total = 0.0;
    for (int i : edges)
        if (i >= 0 && std::size_t(i) < o.size()) total += glm::length(o[(std::size_t(i) + 1) % o.size()] - o[std::size_t(i)]);
    out.front = glm::length(sum) > 1e-9 * total ? glm::normalize(sum) : out.normals.empty() ? vec3(0.0) : out.normals[0];
    return out;
}

/// street.front, back, left, right or side (`key`) on a component whose
/// direction (its normal; an edge's, its outward normal in its face) is
/// `nw` (world). The reference: components adjacent to a street are front,
/// rear ones back, the ones in between left and right. proclod's rule (the
/// reference gives none): a direction within 45 degrees of the outward
/// normal of one of the lot's street edges is front (a facade over a street
/// edge faces it; so does one set back from it); else one within 45 degrees
/// of the opposite of the street frame's `front` (the street edges' mean
/// normal) is back; the others are left or right as seen from the street
/// looking into the lot. Horizontal directions (roofs, the lot face) are none.
bool street_keyword(const StreetFrame& sf, std::string_view key, const vec3& nw) {
    vec3 h(nw.x, 0.0, nw.z);
    if (glm::length(h) < 1e-9 || slope_of(nw) == Slope::Horizontal) return false;
    h = glm::normalize(h);
    const double c45 = std::sqrt(0.5) - 1e-12;
    bool front = false;
    for (const vec3& s : sf.normals) front = front || glm::dot(h, s) >= c45;
    const vec3 left = glm::cross(vec3(0, 1, 0), -sf.front);  // looking from the street into the lot
    const std::string_view cls = front ? "front" : glm::dot(h, -sf.front) >= c45 ? "back"
                                               : glm::dot(h, left) > 0             ? "left"
                                                                                   : "right";
    if (key == "side") return cls == "left" || cls == "right";
    return key == cls;
}

bool selector_word(std::string_view w) { return is_selector_word(w); }

bool face_has_tag(const Geometry& g, int face, std::string_view query) { return face_tagged(g, face, query); }

/// Does a comp or setback selector match a face or edge with normal
/// `n_scope` (scope frame) and `n_world`? Quadrants and angle classes in the
/// scope frame, world.* in the world; object.* in the object frame when
/// `to_object` is given (else the scope frame); street.* by `streets`, or
/// as object.* when the lot has no street edges.
bool selector_matches(const std::string& sel, int index, const vec3& n_scope, const vec3& n_world,
                      const StreetFrame* streets, const mat3* to_object) {
    (void)index;
    if (sel == "all") return true;
    std::string_view key = sel;
    if (key.substr(0, 7) == "street." && streets && !streets->empty())
        return street_keyword(*streets, key.substr(7), n_world);
    if ((key.substr(0, 7) == "object." || key.substr(0, 7) == "street.") && to_object)
        return frame_keyword(key.substr(7), *to_object * n_world).value_or(false);
    if (key.substr(0, 7) == "object." || key.substr(0, 7) == "street.") key = key.substr(7);
    if (key.substr(0, 6) == "world.") return frame_keyword(builtins::world_alias(key.substr(6)), n_world).value_or(false);
    return frame_keyword(key, n_scope).value_or(false);
}

/// isTagged(query [, e | v]) read on a shape (a comp selector reads it per
/// component, in `test`): whether a face of its geometry has a tag the query
/// matches. The edges and vertices of the shape's faces carry their faces'
/// tags, so the subcomponent makes no difference on a whole shape.
Value fns::is_tagged(Deriver&, const Expr&, Shape& s, std::span<const Value> args) {
    if (!s.geom || s.geom->face_tags().empty()) return Value(false);
    const std::string q = str_arg(args, 0);
    for (std::size_t i = 0; i < s.geom->face_tags().size(); ++i)
        if (face_tagged(*s.geom, int(i), q)) return Value(true);
    return Value(false);
}

bool ops::comp(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    const auto args = component_args(d, st, cur, f, "comp", "f, e, fe, v, fv, g, m or h", false);
    if (!args) return true;
    const std::optional<Kind> kind = args->first;
    const bool align = args->second;
    if (!cur.geom || cur.geom->empty()) return true;
    const GeometryPtr keep = cur.geom;  // the split geometry stays alive while its components run
    PolyMesh asset_faces;
    if (keep->asset) asset_faces = geometry_faces(*keep);
    const PolyMesh& faces = keep->asset ? asset_faces : keep->poly;
    Ctx c(d, st, cur, f, *kind, *keep, faces);
    c.align = align;
    c.to_object = glm::transpose(d.initial_.rot);
    make_components(c);
    std::vector<Sel> sels;
    const std::vector<int> owner = select_components(c, st, sels);
    // Trim planes come from the faces of a ':' split (only they have them).
    std::shared_ptr<const TrimSource> trims;
    for_each_part_shape(c, st, owner, [&](std::size_t j, const std::vector<std::size_t>& which, int idx, int tot) {
        const Part& part = st.parts[j];
        Shape ch = component_child(c, which, sels[j], idx, tot);
        if (c.kind == Kind::Faces && !part.merge) {
            if (!trims) {
                auto t = std::make_shared<TrimSource>();
                t->geom = keep->asset ? make_poly(faces) : keep;
                t->to_world = scope_matrix(cur);
                t->up = cur.rot[1];
                t->per_face = c.align;
                trims = std::move(t);
            }
            ch.trim_source = trims;
            ch.trim_face = int(which[0]);
        }
        d.run_part(st, part.seq, ch, f, depth);
    });
    return true;
}

// ---- modify: comp with the edited components recomposed into the shape ------
//
// modify(f | e | fe | v | fv [, noAlign]) { selector operator operations | ... }
// runs each selected component's operations as comp does, but the shapes
// they end in (their leaves; a part without a successor ends in the
// component itself) go back into the current shape's geometry instead of
// the model, and the shape keeps its place in the tree (no successors).
// The recomposition, as the reference describes it:
//  - a component that comes back as one shape with the same vertices (the
//    same loops, e.g. moved, scaled or rotated) moves its vertices, and
//    every face sharing them follows (modify(f) { top: s('0.5, '0.5, '0.5) X. }
//    slants the facades; modify(e) { ridge: t(0, 2, 0) X. } moves a ridge
//    with the roof planes at it). e and v move the welded vertex in every
//    face; fe and fv only in the component's own face. A vertex moved by
//    several components goes to the mean of their positions.
//  - an edge that comes back in several pieces (split along it) puts the
//    pieces' inner points into the faces that use it;
//  - a face that comes back otherwise (split, extruded, several shapes) is
//    replaced by the faces of what came back; deleted (NIL), it is removed.
//    An edge or vertex that is deleted stays where it was.
// Then the scope is fitted to the new geometry, orientation kept. The
// untouched faces keep their tags, edge classes and texture coordinates;
// moved faces keep theirs too (vertex for vertex). Materials the operations
// set stay with the component's shape and are not recomposed.
namespace {

struct Recomposition {
    const Ctx& c;
    struct Mover {
        vec3 sum{0.0};
        int n = 0;
    };
    std::unordered_map<int, Mover> moved;                    ///< welded vertex -> its new place (e, v, and faces)
    std::unordered_map<std::uint64_t, Mover> moved_in_face;  ///< (face, vertex) -> its new place (fe, fv)
    /// Edge id (e) or (face, edge id) key (fe) -> the points inside the edge from its a to its b.
    std::unordered_map<std::uint64_t, std::pair<int, std::vector<vec3>>> inserts;
    std::vector<char> replaced;                  ///< per face
    std::vector<std::vector<Face>> replacement;  ///< per face
    std::vector<std::vector<std::vector<std::string>>> replacement_tags;
};

std::uint64_t face_key(int face, int id) { return (std::uint64_t(std::uint32_t(face)) << 32) | std::uint32_t(id); }

void move_vertex(Recomposition& r, int face, int v, const vec3& p) {
    Recomposition::Mover& m = face < 0 ? r.moved[v] : r.moved_in_face[face_key(face, v)];
    m.sum += p;
    ++m.n;
}

/// The points of the shapes that came back, in the split shape's scope frame.
std::vector<std::vector<vec3>> result_points(const Shape& cur, const std::vector<Shape>& got) {
    const mat3 inv = glm::transpose(cur.rot);
    std::vector<std::vector<vec3>> out;
    for (const Shape& s : got) {
        if (!s.geom || s.geom->empty()) {
            // A piece of an edge that split made keeps no geometry: its
            // scope's x is the piece.
            out.push_back({inv * (s.origin - cur.origin), inv * (s.origin + s.rot[0] * s.size.x - cur.origin)});
            continue;
        }
        const PolyMesh pm = geometry_faces(*s.geom);
        for (const Face& fc : pm.faces) {
            out.emplace_back();
            for (const vec3& v : fc.outer) out.back().push_back(inv * (s.origin + s.rot * v - cur.origin));
        }
    }
    return out;
}

/// Faces of the shapes that came back, in the split shape's scope frame (with their tags).
void result_faces(const Shape& cur, const std::vector<Shape>& got, std::vector<Face>& faces,
                  std::vector<std::vector<std::string>>& tags) {
    const mat3 inv = glm::transpose(cur.rot);
    auto map = [&](const Shape& s, std::vector<vec3>& loop) {
        for (vec3& v : loop) v = inv * (s.origin + s.rot * v - cur.origin);
    };
    for (const Shape& s : got) {
        if (!s.geom || s.geom->empty()) continue;
        PolyMesh pm = geometry_faces(*s.geom);
        for (std::size_t k = 0; k < pm.faces.size(); ++k) {
            Face fc = std::move(pm.faces[k]);
            if (fc.outer.size() < 3) continue;
            map(s, fc.outer);
            for (auto& h : fc.holes) map(s, h);
            faces.push_back(std::move(fc));
            tags.push_back(k < s.geom->face_tags().size() ? s.geom->face_tags()[k] : std::vector<std::string>{});
        }
    }
}

/// Records what component `i` (its shapes `got`) does to the geometry.
void recompose_component(Recomposition& r, std::size_t i, const std::vector<Shape>& got, bool deleted) {
    const Ctx& c = r.c;
    const Component& k = c.comps[i];
    const Topology& t = *c.topo;
    const bool per_face = c.kind == Kind::FaceEdges || c.kind == Kind::FaceVertices;
    const int face = per_face ? k.faces[0] : -1;
    if (c.kind == Kind::Faces) {
        const std::size_t fi = std::size_t(k.faces[0]);
        const Face& orig = c.pm.faces[fi];
        // One shape with one face of the same loops: its vertices move.
        if (got.size() == 1 && got[0].geom && !got[0].geom->asset && got[0].geom->poly.faces.size() == 1) {
            const Face& g0 = got[0].geom->poly.faces[0];
            bool same = g0.outer.size() == orig.outer.size() && g0.holes.size() == orig.holes.size();
            for (std::size_t h = 0; same && h < orig.holes.size(); ++h) same = g0.holes[h].size() == orig.holes[h].size();
            if (same) {
                const mat3 inv = glm::transpose(c.cur.rot);
                const Shape& s = got[0];
                for (std::size_t li = 0; li < t.loops[fi].size(); ++li) {
                    const std::vector<vec3>& loop = li == 0 ? g0.outer : g0.holes[li - 1];
                    for (std::size_t q = 0; q < loop.size(); ++q)
                        move_vertex(r, -1, t.loops[fi][li][q], inv * (s.origin + s.rot * loop[q] - c.cur.origin));
                }
                return;
            }
        }
        r.replaced[fi] = 1;
        if (!deleted) result_faces(c.cur, got, r.replacement[fi], r.replacement_tags[fi]);
        return;
    }
    if (deleted) return;
    const std::vector<std::vector<vec3>> pts = result_points(c.cur, got);
    if (c.kind == Kind::Vertices || c.kind == Kind::FaceVertices) {
        if (!pts.empty() && !pts[0].empty()) move_vertex(r, face, k.vert, pts[0][0]);
        return;
    }
    // Edges: the pieces that came back, end to end, from the edge's a to its b.
    std::vector<vec3> chain;
    const double eps = 1e-9 * (1.0 + glm::length(c.cur.size));
    for (const auto& piece : pts)
        for (const vec3& p : piece)
            if (chain.empty() || glm::distance(chain.back(), p) > eps) chain.push_back(p);
    if (chain.size() < 2 || k.verts.size() != 2) {
        if (chain.size() == 1 && k.verts.size() == 2) {  // collapsed to a point
            move_vertex(r, face, k.verts[0], chain[0]);
            move_vertex(r, face, k.verts[1], chain[0]);
        }
        return;
    }
    move_vertex(r, face, k.verts[0], chain.front());
    move_vertex(r, face, k.verts[1], chain.back());
    if (chain.size() > 2)
        r.inserts[per_face ? face_key(face, k.edge) : std::uint64_t(std::uint32_t(k.edge))] = {
            k.verts[0], std::vector<vec3>(chain.begin() + 1, chain.end() - 1)};
}

/// The recomposed geometry.
GeometryPtr recomposed(Recomposition& r) {
    const Ctx& c = r.c;
    const Geometry& g = c.g;
    const bool topo = c.topo.has_value();
    PolyMesh out;
    std::vector<std::vector<std::string>> tags;
    std::vector<std::vector<EdgeClass>> classes;
    const bool has_tags = !g.face_tags().empty(), has_classes = !g.edge_class().empty();
    bool any_tags = has_tags;
    auto place = [&](std::size_t fi, int v, const vec3& p) {
        if (auto it = r.moved_in_face.find(face_key(int(fi), v)); it != r.moved_in_face.end())
            return it->second.sum / double(it->second.n);
        if (auto it = r.moved.find(v); it != r.moved.end()) return it->second.sum / double(it->second.n);
        return p;
    };
    for (std::size_t fi = 0; fi < c.pm.faces.size(); ++fi) {
        const Face& orig = c.pm.faces[fi];
        if (!r.replaced.empty() && r.replaced[fi]) {
            for (std::size_t q = 0; q < r.replacement[fi].size(); ++q) {
                out.faces.push_back(std::move(r.replacement[fi][q]));
                tags.push_back(std::move(r.replacement_tags[fi][q]));
                any_tags = any_tags || !tags.back().empty();
                classes.emplace_back();
            }
            continue;
        }
        Face nf = orig;
        std::vector<EdgeClass> ec = has_classes && fi < g.edge_class().size() ? g.edge_class()[fi] : std::vector<EdgeClass>{};
        if (topo) {
            bool grew = false;
            std::vector<EdgeClass> nec;
            std::size_t ei = 0;  // edge index over the loops, for the classes
            for (std::size_t li = 0; li < c.topo->loops[fi].size(); ++li) {
                const std::vector<vec3>& src = li == 0 ? orig.outer : orig.holes[li - 1];
                const std::vector<int>& ids = c.topo->loops[fi][li];
                std::vector<vec3> loop;
                for (std::size_t q = 0; q < ids.size(); ++q, ++ei) {
                    loop.push_back(place(fi, ids[q], src[q]));
                    const EdgeClass cls = ei < ec.size() ? ec[ei] : EdgeClass::None;
                    nec.push_back(cls);
                    const int e = c.topo->loop_edges[fi][li][q];
                    if (e < 0 || r.inserts.empty()) continue;
                    const auto it = r.inserts.find(c.kind == Kind::FaceEdges ? face_key(int(fi), e)
                                                                             : std::uint64_t(std::uint32_t(e)));
                    if (it == r.inserts.end()) continue;
                    const std::vector<vec3>& mid = it->second.second;
                    if (ids[q] == it->second.first) loop.insert(loop.end(), mid.begin(), mid.end());
                    else loop.insert(loop.end(), mid.rbegin(), mid.rend());
                    nec.insert(nec.end(), mid.size(), cls);
                    grew = true;
                }
                (li == 0 ? nf.outer : nf.holes[li - 1]) = std::move(loop);
            }
            if (grew) {
                nf.uvs.clear();  // new vertices: no coordinates for them
                ec = std::move(nec);
            }
        }
        out.faces.push_back(std::move(nf));
        tags.push_back(has_tags && fi < g.face_tags().size() ? g.face_tags()[fi] : std::vector<std::string>{});
        classes.push_back(std::move(ec));
    }
    auto ng = std::make_shared<Geometry>();
    ng->poly = std::move(out);
    if (any_tags) ng->edit_labels().face_tags = std::move(tags);
    if (has_classes) ng->edit_labels().edge_class = std::move(classes);
    return ng;
}

}  // namespace

bool ops::modify(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    const auto args = component_args(d, st, cur, f, "modify", "f, e, fe, v or fv", true);
    if (!args) return false;
    const std::optional<Kind> kind = args->first;
    const bool align = args->second;
    if (!cur.geom || cur.geom->empty()) return false;
    const GeometryPtr keep = cur.geom;
    PolyMesh asset_faces;
    if (keep->asset) asset_faces = geometry_faces(*keep);
    const PolyMesh& faces = keep->asset ? asset_faces : keep->poly;
    Ctx c(d, st, cur, f, *kind, *keep, faces);
    c.align = align;
    c.to_object = glm::transpose(d.initial_.rot);
    make_components(c);
    c.topology();  // the recomposition welds through it
    // The selection is comp's.
    std::vector<Sel> sels;
    const std::vector<int> owner = select_components(c, st, sels);
    Recomposition r{c, {}, {}, {}, std::vector<char>(faces.faces.size(), 0),
                    std::vector<std::vector<Face>>(faces.faces.size()),
                    std::vector<std::vector<std::vector<std::string>>>(faces.faces.size())};
    bool changed = false;
    for_each_part_shape(c, st, owner, [&](std::size_t j, const std::vector<std::size_t>& which, int idx, int tot) {
        const Part& part = st.parts[j];
        Shape ch = component_child(c, which, sels[j], idx, tot);
        std::vector<Shape> got;
        std::vector<Shape>* const saved = d.capture_;
        d.capture_ = &got;
        bool produced = true;
        if (d.shape_finite(ch, st.loc, st.name, "makes")) produced = d.run_seq(part.seq, ch, f, depth);
        d.capture_ = saved;
        if (d.aborted_) return;
        if (!produced) got.push_back(std::move(ch));  // the part ended in the component itself
        changed = true;
        if (which.size() == 1) {
            recompose_component(r, which[0], got, got.empty());
            return;
        }
        // '=' and '=:': the components went as one shape; faces are
        // replaced by what came back (the first takes it all); edges and
        // vertices move when the shape came back with them one to one
        // (as many edges or points, in order: moved, scaled, rotated).
        if (c.kind != Kind::Faces) {
            const std::vector<std::vector<vec3>> pts = result_points(cur, got);
            if (pts.size() != which.size()) return;
            const bool per_face = c.kind == Kind::FaceEdges || c.kind == Kind::FaceVertices;
            for (std::size_t q = 0; q < which.size(); ++q) {
                const Component& k = c.comps[which[q]];
                if (pts[q].size() != k.verts.size()) return;
            }
            for (std::size_t q = 0; q < which.size(); ++q) {
                const Component& k = c.comps[which[q]];
                for (std::size_t v = 0; v < k.verts.size(); ++v)
                    move_vertex(r, per_face ? k.faces[0] : -1, k.verts[v], pts[q][v]);
            }
            return;
        }
        for (std::size_t q = 0; q < which.size(); ++q) r.replaced[std::size_t(c.comps[which[q]].faces[0])] = 1;
        if (!got.empty())
            result_faces(cur, got, r.replacement[std::size_t(c.comps[which[0]].faces[0])],
                         r.replacement_tags[std::size_t(c.comps[which[0]].faces[0])]);
    });
    if (!changed || d.aborted_) return false;
    cur.geom = recomposed(r);
    cur.trim_source.reset();
    cur.trim_face = -1;
    fit_scope_to_geometry(cur);
    return false;
}

}  // namespace proclod::interp
