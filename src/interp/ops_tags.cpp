// Component tags: tag and deleteTags, and the functions geometry.hasTags and
// geometry.tags that read them. Tags live where the operations' auto-tags
// do (Geometry::Labels::face_tags, one list per face), so comp's isTagged
// selects user tags as it selects "extrude.top", and every operation that
// keeps the labels (transforms share them; comp gives each component its
// face's) keeps user tags too.
//
// Edges carry tags of their own (Labels::edge_tags, per face and loop edge):
// tag(name, edges) and the setbacks' auto-tags set them, comp keeps them on
// its face and edge components, and comp(e)'s isTagged, geometry.hasTags
// and geometry.tags read them; the other operations that make new faces drop
// them. Vertices carry none: tag(name, vertices) tags nothing (the row says
// so), and geometry.hasTags / geometry.tags with vertices see no tags (the
// reference's note: those functions test only the component's own tags, not
// the ones it inherits from its faces).
#include "interp/fns.hpp"
#include "interp/ops.hpp"

#include "geometry/polygon.hpp"

#include <algorithm>
#include <cmath>

namespace proclod::interp {

using namespace ast;

namespace {

/// The components argument `i` of a call: "" when absent, else the keyword.
/// Not one of `allowed`: an error at the argument, and nullopt.
std::optional<std::string> components_arg(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, std::size_t i,
                                          std::initializer_list<const char*> allowed) {
    if (st.args.size() <= i) return std::string();
    const Value v = d.eval(*st.args[i], cur, f);
    const std::string w = v.as_string();
    for (const char* a : allowed)
        if (w == a) return w;
    std::string list;
    for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
    d.shared_.diags.error(st.args[i]->loc, st.name + ": unknown components '" + w + "' (" + list + "); nothing done");
    return std::nullopt;
}

/// A string argument: the value, or an error at the argument (nullopt) when
/// it is not a string.
std::optional<std::string> string_arg(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, std::size_t i,
                                      const char* what) {
    const Value v = d.eval(*st.args[i], cur, f);
    if (!v.is_string()) {
        const std::string type = v.type_name();
        d.shared_.diags.error(st.args[i]->loc, st.name + ": the " + std::string(what) + (type == "array" ? " is an " : " is a ") + type +
                                                   " (" + v.as_string() + "), not a string; nothing done");
        return std::nullopt;
    }
    return v.as_string();
}

/// The number of faces labels index: the polygons, or an asset's triangles
/// as comp takes them (geometry_faces).
std::size_t labelled_faces(const Geometry& g) {
    return g.asset ? geometry_faces(g).faces.size() : g.poly.faces.size();
}

/// A copy of the shape's geometry whose labels it may change (the geometry
/// itself is shared and immutable).
Geometry& own_geometry(Shape& cur) {
    auto g = std::make_shared<Geometry>(*cur.geom);
    cur.geom = g;
    return *g;
}

bool wants_faces(const std::string& components) { return components.empty() || components == "all" ||
                                                          components == "auto" || components == "faces"; }
bool wants_edges(const std::string& components) { return components.empty() || components == "all" ||
                                                          components == "edges"; }

/// The number of edges of each face's loops (outer loop, then the holes).
std::vector<std::size_t> loop_edge_counts(const Geometry& g) {
    std::vector<std::size_t> out;
    auto count = [&](const PolyMesh& m) {
        for (const Face& f : m.faces) {
            std::size_t n = f.outer.size();
            for (const auto& h : f.holes) n += h.size();
            out.push_back(n);
        }
    };
    if (g.asset) count(geometry_faces(g));
    else count(g.poly);
    return out;
}

void add_once(std::vector<std::string>& list, const std::string& t) {
    if (std::find(list.begin(), list.end(), t) == list.end()) list.push_back(t);
}

}  // namespace

bool ops::tag(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    const std::optional<std::string> name = string_arg(d, st, cur, f, 0, "tag name");
    if (!name) return false;
    const std::optional<std::string> comps = components_arg(d, st, cur, f, 1, {"auto", "faces", "edges", "vertices"});
    if (!comps || *comps == "vertices") return false;
    // The reserved wildcards are filtered out of the name, as the reference
    // says. A name that is empty then is no tag (it could never be queried
    // apart from every other tag); nothing is tagged.
    std::string t;
    for (char c : *name)
        if (c != '?' && c != '*') t += c;
    if (t.empty() || !cur.geom || cur.geom->empty()) return false;
    if (*comps == "edges") {
        const std::vector<std::size_t> counts = loop_edge_counts(*cur.geom);
        if (counts.empty()) return false;
        Geometry& g = own_geometry(cur);
        auto& tags = g.edit_labels().edge_tags;
        tags.resize(counts.size());
        for (std::size_t i = 0; i < counts.size(); ++i) {
            tags[i].resize(counts[i]);
            for (auto& list : tags[i]) add_once(list, t);
        }
        return false;
    }
    const std::size_t n = labelled_faces(*cur.geom);
    if (n == 0) return false;
    Geometry& g = own_geometry(cur);
    auto& tags = g.edit_labels().face_tags;
    tags.resize(n);
    for (auto& list : tags) add_once(list, t);
    return false;
}

bool ops::delete_tags(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    std::optional<std::string> query = std::string();
    if (!st.args.empty()) query = string_arg(d, st, cur, f, 0, "tag query");
    if (!query) return false;
    const std::optional<std::string> comps = components_arg(d, st, cur, f, 1, {"all", "faces", "edges", "vertices"});
    if (!comps || !cur.geom) return false;
    const bool faces = wants_faces(*comps) && *comps != "auto", edges = wants_edges(*comps);
    auto matching = [&](const std::vector<std::string>& list) {
        for (const std::string& t : list)
            if (tag_query_matches(*query, t)) return true;
        return false;
    };
    bool any = false;
    if (faces)
        for (const auto& list : cur.geom->face_tags()) any = any || matching(list);
    if (edges)
        for (const auto& face : cur.geom->edge_tags())
            for (const auto& list : face) any = any || matching(list);
    if (!any) return false;
    Geometry& g = own_geometry(cur);
    auto drop = [&](std::vector<std::string>& list) {
        list.erase(std::remove_if(list.begin(), list.end(),
                                  [&](const std::string& t) { return tag_query_matches(*query, t); }),
                   list.end());
    };
    if (faces) {
        auto& tags = g.edit_labels().face_tags;
        for (auto& list : tags) drop(list);
        if (std::all_of(tags.begin(), tags.end(), [](const auto& l) { return l.empty(); })) tags.clear();
    }
    if (edges) {
        auto& tags = g.edit_labels().edge_tags;
        bool left = false;
        for (auto& face : tags)
            for (auto& list : face) drop(list), left = left || !list.empty();
        if (!left) tags.clear();
    }
    return false;
}

namespace {

/// The sorted, distinct face tags of the shape that `args` (query [, components]) select.
std::vector<std::string> selected_tags(const Shape& s, std::span<const Value> args) {
    std::vector<std::string> out;
    const std::string comps = str_arg(args, 1);
    if (!s.geom) return out;
    const std::string q = str_arg(args, 0);
    if (wants_faces(comps) && comps != "auto")
        for (const auto& list : s.geom->face_tags())
            for (const std::string& t : list)
                if (tag_query_matches(q, t)) out.push_back(t);
    if (wants_edges(comps))
        for (const auto& face : s.geom->edge_tags())
            for (const auto& list : face)
                for (const std::string& t : list)
                    if (tag_query_matches(q, t)) out.push_back(t);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

}  // namespace

Value fns::geometry_has_tags(Deriver&, const Expr&, Shape& s, std::span<const Value> args) {
    return Value(!selected_tags(s, args).empty());
}

Value fns::geometry_tags(Deriver&, const Expr&, Shape& s, std::span<const Value> args) {
    Array a;
    for (std::string& t : selected_tags(s, args)) a.emplace_back(std::move(t));
    return Value(std::move(a));
}

// ---- tags that follow the faces operations make -----------------------------

void inherit_face_tags(const Deriver& d, const Geometry& source, Geometry& out, const std::vector<int>& source_of,
                       std::string_view replaced) {
    if (!d.shared_.reads_tags || source.face_tags().empty()) return;
    const auto& from = source.face_tags();
    const std::size_t n = out.asset ? labelled_faces(out) : out.poly.faces.size();
    std::vector<std::vector<std::string>> tags(n);
    bool any = false;
    for (std::size_t j = 0; j < n && j < source_of.size(); ++j) {
        const int s = source_of[j];
        if (s < 0 || std::size_t(s) >= from.size()) continue;
        for (const std::string& t : from[std::size_t(s)])
            if (replaced.empty() || !tag_query_matches(replaced, t)) tags[j].push_back(t);
        any = any || !tags[j].empty();
    }
    if (!any) return;
    const auto& own = out.face_tags();
    for (std::size_t j = 0; j < n && j < own.size(); ++j)
        for (const std::string& t : own[j])
            if (std::find(tags[j].begin(), tags[j].end(), t) == tags[j].end()) tags[j].push_back(t);
    out.edit_labels().face_tags = std::move(tags);
}

std::vector<int> source_faces_by_plane(const PolyMesh& source, const PolyMesh& pieces) {
    struct Plane {
        vec3 n{0.0};
        double d = 0.0;
    };
    std::vector<Plane> planes(source.faces.size());
    double extent = 1.0;
    for (std::size_t i = 0; i < source.faces.size(); ++i) {
        const Face& f = source.faces[i];
        const vec3 n = f.outer.size() >= 3 ? geometry::normal(f.outer) : vec3(0.0);
        const double len = glm::length(n);
        if (!(len > 0.0) || !std::isfinite(len) || f.outer.empty()) continue;
        planes[i] = {n / len, glm::dot(n / len, f.outer[0])};
        for (const vec3& p : f.outer) extent = std::max(extent, glm::length(p - f.outer[0]));
    }
    const double tol = 1e-6 * extent;
    // Is `p` inside the outer loop of face i (even-odd, across the dominant normal axis)?
    auto inside = [&](std::size_t i, const vec3& p) {
        const vec3 a = glm::abs(planes[i].n);
        const int k = a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
        const int u = (k + 1) % 3, v = (k + 2) % 3;
        const auto& loop = source.faces[i].outer;
        bool in = false;
        for (std::size_t q = 0, r = loop.size() - 1; q < loop.size(); r = q++) {
            const vec3 &A = loop[q], &B = loop[r];
            if ((A[v] > p[v]) != (B[v] > p[v]) && p[u] < (B[u] - A[u]) * (p[v] - A[v]) / (B[v] - A[v]) + A[u]) in = !in;
        }
        return in;
    };
    std::vector<int> out(pieces.faces.size(), -1);
    for (std::size_t j = 0; j < pieces.faces.size(); ++j) {
        const Face& f = pieces.faces[j];
        if (f.outer.size() < 3) continue;
        vec3 c(0.0);
        for (const vec3& p : f.outer) c += p;
        c /= double(f.outer.size());
        const vec3 nj = geometry::normal(f.outer);
        const double lj = glm::length(nj);
        if (!(lj > 0.0)) continue;
        int first = -1;
        for (std::size_t i = 0; i < planes.size(); ++i) {
            if (planes[i].n == vec3(0.0) || glm::dot(planes[i].n, nj / lj) < 1.0 - 1e-6 ||
                std::fabs(glm::dot(planes[i].n, c) - planes[i].d) > tol)
                continue;
            if (first < 0) first = int(i);
            if (inside(i, c)) {
                first = int(i);
                break;
            }
        }
        out[j] = first;
    }
    return out;
}

}  // namespace proclod::interp
