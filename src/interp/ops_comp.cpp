// comp: the component split of a shape into its faces, and the selectors
// (front, side, world.north, vertical, an index ...) that comp and setback
// share.
//
// Comp and its selectors follow P. Müller, P. Wonka, S. Haegler, A. Ulmer,
// L. Van Gool, "Procedural Modeling of Buildings", ACM SIGGRAPH 2006
// (section 4), as CityEngine's CGA defines them today.
#include "interp/ops.hpp"

#include "geometry/polygon.hpp"

#include <cmath>

namespace proclod::interp {

using namespace ast;

namespace {

/// Direction class of a normal given in the scope frame.
const char* direction_of(const vec3& n) {
    double ax = std::fabs(n.x), ay = std::fabs(n.y), az = std::fabs(n.z);
    if (ay >= ax - 1e-9 && ay >= az - 1e-9) return n.y > 0 ? "top" : "bottom";
    if (az >= ax - 1e-9) return n.z > 0 ? "front" : "back";
    return n.x > 0 ? "right" : "left";
}

}  // namespace

/// Does a comp selector match a face with normal `n_scope` (scope frame) and `n_world`?
bool selector_matches(const std::string& sel, int index, const vec3& n_scope, const vec3& n_world) {
    if (sel == "all") return true;
    std::string dir;
    vec3 n = n_scope;
    std::string key = sel;
    if (sel.rfind("object.", 0) == 0 || sel.rfind("street.", 0) == 0) key = sel.substr(sel.find('.') + 1);
    if (sel.rfind("world.", 0) == 0) {
        key = sel.substr(6);
        n = n_world;
        // world.north = -z, south = +z, east = +x, west = -x (y up).
        if (key == "north") key = "back";
        else if (key == "south") key = "front";
        else if (key == "east") key = "right";
        else if (key == "west") key = "left";
        else if (key == "up") key = "top";
        else if (key == "down") key = "bottom";
    }
    double up = std::fabs(n_world.y);
    if (key == "vertical") return up < std::sin(glm::radians(22.5));
    if (key == "horizontal") return up > std::cos(glm::radians(22.5));
    if (key == "aslant" || key == "nutant") return up >= std::sin(glm::radians(22.5)) && up <= std::cos(glm::radians(22.5));
    (void)index;
    const char* d = direction_of(n);
    if (key == "side") return std::string(d) != "top" && std::string(d) != "bottom";
    return key == d;
}

bool ops::comp(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    std::string mode = d.eval(*st.args[0], cur, f).as_string();
    if (mode != "f" && mode != "faces") {
        d.shared_.diags.warning(st.loc, "comp(" + mode + ") is not supported yet (only comp(f)); no components made");
        return true;
    }
    if (!cur.geom || cur.geom->empty()) return true;
    PolyMesh faces = geometry_faces(*cur.geom);
    std::size_t nf = faces.faces.size();
    // Selector of each part: keyword text or face index.
    std::vector<std::string> sels;
    for (const Part& p : st.parts) {
        if (!p.key) { sels.push_back("all"); continue; }
        Value v = d.eval(*p.key, cur, f);
        if (v.is_float()) {
            // A face index; anything not a representable index selects nothing.
            const double x = v.as_float();
            sels.push_back(std::isfinite(x) && std::fabs(x) < 1e9 ? "#" + std::to_string(long(x)) : "#none");
        } else {
            sels.push_back(v.as_string());
        }
    }
    std::vector<int> owner(nf, -1);
    std::vector<vec3> normals(nf);
    for (std::size_t i = 0; i < nf; ++i) {
        vec3 n = geometry::normal(faces.faces[i].outer);
        normals[i] = n;
        if (glm::length(n) < 0.5) continue;  // degenerate face
        vec3 nw = cur.rot * n;
        for (std::size_t k = 0; k < sels.size(); ++k) {
            const std::string& sel = sels[k];
            bool m = sel[0] == '#' ? std::to_string(i) == sel.substr(1) : selector_matches(sel, int(i), n, nw);
            if (m) { owner[i] = int(k); break; }
        }
    }
    for (std::size_t k = 0; k < st.parts.size(); ++k) {
        const Part& part = st.parts[k];
        std::vector<std::size_t> mine;
        for (std::size_t i = 0; i < nf; ++i)
            if (owner[i] == int(k)) mine.push_back(i);
        if (mine.empty()) continue;
        auto face_shape = [&](const std::vector<std::size_t>& which, int idx, int tot) {
            Shape c = d.child_of(cur);
            c.comp_index = idx;
            c.comp_total = tot;
            c.comp_sel = sels[k];
            const Face& first = faces.faces[which[0]];
            vec3 z = glm::normalize(normals[which[0]]);
            vec3 x = first.outer[1] - first.outer[0];
            x -= z * glm::dot(x, z);
            if (glm::length(x) < 1e-12) x = std::fabs(z.x) < 0.9 ? glm::cross(vec3(1, 0, 0), z) : glm::cross(vec3(0, 1, 0), z);
            x = glm::normalize(x);
            vec3 y = glm::cross(z, x);
            PolyMesh pm;
            for (std::size_t i : which) pm.faces.push_back(faces.faces[i]);
            c.geom = make_poly(std::move(pm));
            realign_scope(c, mat3(x, y, z));
            c.size.z = 0.0;
            // The pivot at the face's first vertex, with the component's axes.
            set_pivot(c, cur.origin + cur.rot * first.outer[0], c.rot);
            d.run_part(st, part.seq, c, f, depth);
        };
        if (part.merge) {
            face_shape(mine, 0, 1);
        } else {
            for (std::size_t j = 0; j < mine.size() && !d.aborted_; ++j) face_shape({mine[j]}, int(j), int(mine.size()));
        }
    }
    return true;
}

}  // namespace proclod::interp
