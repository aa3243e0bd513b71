#include "geometry/extrude.hpp"

#include "geometry/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace proclod::geometry {

namespace {

struct Vec3Less {
    bool operator()(const vec3& a, const vec3& b) const {
        return a.x != b.x ? a.x < b.x : (a.y != b.y ? a.y < b.y : a.z < b.z);
    }
};

bool finite3(const vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

bool valid_face(const Face& f) {
    if (f.outer.size() < 3) return false;
    for (const vec3& p : f.outer)
        if (!finite3(p)) return false;
    for (const auto& h : f.holes)
        for (const vec3& p : h)
            if (!finite3(p)) return false;
    return normal(f.outer) != vec3(0.0);
}

/// Index of the loop vertex that reversed_keep_first puts at position k.
std::size_t keep_first_index(std::size_t k, std::size_t n) { return k == 0 ? 0 : n - k; }

std::vector<vec3> reversed_keep_first(const std::vector<vec3>& loop) {
    std::vector<vec3> r(loop.size());
    for (std::size_t k = 0; k < loop.size(); ++k) r[k] = loop[keep_first_index(k, loop.size())];
    return r;
}

/// The face's texture coordinates reordered as reversed_keep_first reorders
/// each of its loops.
std::vector<std::vector<vec2>> reversed_keep_first_uvs(const Face& f) {
    std::vector<std::vector<vec2>> out(f.uvs.size());
    for (std::size_t s = 0; s < f.uvs.size(); ++s) {
        const auto& uv = f.uvs[s];
        if (uv.empty()) continue;
        out[s].resize(uv.size());
        std::size_t base = 0;
        auto loop = [&](std::size_t n) {
            for (std::size_t k = 0; k < n && base + k < uv.size(); ++k)
                out[s][base + k] = uv[base + keep_first_index(k, n)];
            base += n;
        };
        loop(f.outer.size());
        for (const auto& h : f.holes) loop(h.size());
    }
    return out;
}

Face turned_keep_first(const Face& f) {
    Face r{reversed_keep_first(f.outer), {}, reversed_keep_first_uvs(f)};
    for (const auto& h : f.holes) r.holes.push_back(reversed_keep_first(h));
    return r;
}

/// A side wall: its undirected base edge and where the edge's ends move
/// (canonical order), and which wall it is (the edge's index in the flat
/// list of all edges).
struct SideRec {
    vec3 a, b, da, db;
    std::size_t edge;
};

bool rec_less(const SideRec& x, const SideRec& y) {
    Vec3Less l;
    if (x.a != y.a) return l(x.a, y.a);
    if (x.b != y.b) return l(x.b, y.b);
    if (x.da != y.da) return l(x.da, y.da);
    return l(x.db, y.db);
}

bool rec_same(const SideRec& x, const SideRec& y) { return x.a == y.a && x.b == y.b && x.da == y.da && x.db == y.db; }

SideRec side_rec(const vec3& a, const vec3& b, const vec3& da, const vec3& db, std::size_t edge) {
    return Vec3Less{}(a, b) ? SideRec{a, b, da, db, edge} : SideRec{b, a, db, da, edge};
}

}  // namespace

vec3 loop_centroid(const std::vector<vec3>& loop) {
    vec3 mean(0.0);
    for (const vec3& p : loop) mean += p;
    if (loop.empty()) return mean;
    mean /= double(loop.size());
    const vec3 n = normal(loop);
    if (n == vec3(0.0)) return mean;
    // Fan of triangles about the mean: area-weighted triangle centroids.
    vec3 sum(0.0);
    double total = 0.0;
    for (std::size_t i = 0; i < loop.size(); ++i) {
        const vec3& a = loop[i];
        const vec3& b = loop[(i + 1) % loop.size()];
        const double w = glm::dot(glm::cross(a - mean, b - mean), n);
        sum += w * (mean + a + b) / 3.0;
        total += w;
    }
    return std::abs(total) > 0.0 ? sum / total : mean;
}

vec3 vertex_normal(const PolyMesh& mesh, std::size_t face, std::size_t vertex) {
    if (face >= mesh.faces.size() || vertex >= mesh.faces[face].outer.size()) return vec3(0.0);
    const vec3 p = mesh.faces[face].outer[vertex];
    vec3 sum(0.0);
    for (const Face& f : mesh.faces) {
        if (!valid_face(f)) continue;
        bool has = std::find(f.outer.begin(), f.outer.end(), p) != f.outer.end();
        for (const auto& h : f.holes) has = has || std::find(h.begin(), h.end(), p) != h.end();
        if (has) sum += normal(f.outer);
    }
    const double len = glm::length(sum);
    return len > 1e-12 ? sum / len : normal(mesh.faces[face].outer);
}

Extruded extrude_mesh(const PolyMesh& mesh, const ExtrudeParams& params) {
    Extruded out;
    const double dist = params.distance;
    if (!std::isfinite(dist)) return out;
    vec3 dir = params.direction;
    if (params.along == ExtrudeAlong::Direction) {
        const double len = glm::length(dir);
        if (!(len > 0.0) || !std::isfinite(len)) return out;
        dir /= len;
    }
    std::vector<std::size_t> valid;
    for (std::size_t i = 0; i < mesh.faces.size(); ++i)
        if (valid_face(mesh.faces[i])) valid.push_back(i);

    // Averaged vertex normals, by position.
    std::map<vec3, vec3, Vec3Less> vnormal;
    if (params.along == ExtrudeAlong::VertexNormals) {
        for (std::size_t i : valid) {
            const Face& f = mesh.faces[i];
            const vec3 n = normal(f.outer);
            for (const vec3& p : f.outer) vnormal[p] += n;
            for (const auto& h : f.holes)
                for (const vec3& p : h) vnormal[p] += n;
        }
        for (auto& [p, n] : vnormal) {
            const double len = glm::length(n);
            n = len > 1e-12 ? n / len : vec3(0.0);
        }
    }
    // The flat plane.
    double plane = 0.0;
    if (params.along == ExtrudeAlong::Direction && params.flat) {
        double lo = 1e300, hi = -1e300;
        for (std::size_t i : valid) {
            for (const vec3& p : mesh.faces[i].outer) {
                lo = std::min(lo, glm::dot(p, dir));
                hi = std::max(hi, glm::dot(p, dir));
            }
        }
        plane = dist >= 0.0 ? std::max(lo + dist, hi) : std::min(hi + dist, lo);
    }
    auto displacement = [&](const vec3& p, const vec3& face_n) -> vec3 {
        switch (params.along) {
            case ExtrudeAlong::FaceNormals: return face_n * dist;
            case ExtrudeAlong::VertexNormals: {
                auto it = vnormal.find(p);
                return (it == vnormal.end() ? face_n : it->second) * dist;
            }
            case ExtrudeAlong::Direction:
                return params.flat ? dir * (plane - glm::dot(p, dir)) : dir * dist;
        }
        return vec3(0.0);
    };

    // Side walls made twice, back to back, are left out: sort them all and
    // mark the walls that occur more than once (by flat edge index).
    const bool several = valid.size() > 1;
    struct FaceDisp {
        std::vector<vec3> outer;
        std::vector<std::vector<vec3>> holes;
        bool flip = false;
    };
    std::vector<FaceDisp> disp(valid.size());
    std::vector<SideRec> recs;
    for (std::size_t k = 0; k < valid.size(); ++k) {
        const Face& f = mesh.faces[valid[k]];
        const vec3 n = normal(f.outer);
        FaceDisp& fd = disp[k];
        double along = 0.0;
        for (const vec3& p : f.outer) {
            fd.outer.push_back(displacement(p, n));
            along += glm::dot(fd.outer.back(), n);
        }
        for (const auto& h : f.holes) {
            fd.holes.emplace_back();
            for (const vec3& p : h) fd.holes.back().push_back(displacement(p, n));
        }
        fd.flip = along < 0.0;
        if (several) {
            auto add = [&](const std::vector<vec3>& loop, const std::vector<vec3>& d) {
                for (std::size_t i = 0; i < loop.size(); ++i) {
                    const std::size_t j = (i + 1) % loop.size();
                    recs.push_back(side_rec(loop[i], loop[j], d[i], d[j], recs.size()));
                }
            };
            add(f.outer, fd.outer);
            for (std::size_t h = 0; h < f.holes.size(); ++h) add(f.holes[h], fd.holes[h]);
        }
    }
    std::vector<char> lamina(recs.size(), 0);
    if (several) {
        std::vector<SideRec> sorted = recs;
        std::sort(sorted.begin(), sorted.end(), rec_less);
        for (std::size_t i = 0; i < sorted.size();) {
            std::size_t j = i + 1;
            while (j < sorted.size() && rec_same(sorted[i], sorted[j])) ++j;
            if (j - i > 1)
                for (std::size_t q = i; q < j; ++q) lamina[sorted[q].edge] = 1;
            i = j;
        }
    }
    std::size_t edge_counter = 0;  // walks the edges in the order of recs

    auto add_sides = [&](const std::vector<vec3>& loop, const std::vector<vec3>& d, bool flip, ExtrudedPart part) {
        for (std::size_t i = 0; i < loop.size(); ++i) {
            const std::size_t j = (i + 1) % loop.size();
            const vec3 &a = loop[i], &b = loop[j];
            const bool internal = several && lamina[edge_counter++];
            if (a == b || internal) continue;
            const vec3 a2 = a + d[i], b2 = b + d[j];
            std::vector<vec3> q = flip ? std::vector<vec3>{b, a, a2, b2} : std::vector<vec3>{a, b, b2, a2};
            // A vertex that does not move makes a triangle; one with neither moving, nothing.
            std::vector<vec3> c;
            for (const vec3& p : q)
                if (c.empty() || p != c.back()) c.push_back(p);
            while (c.size() > 1 && c.back() == c.front()) c.pop_back();
            if (c.size() < 3 || normal(c) == vec3(0.0)) continue;
            out.mesh.faces.push_back({std::move(c), {}, {}});
            out.parts.push_back(part);
        }
    };

    for (std::size_t k = 0; k < valid.size(); ++k) {
        const Face& f = mesh.faces[valid[k]];
        const FaceDisp& fd = disp[k];
        Face top{f.outer, f.holes, f.uvs};
        for (std::size_t i = 0; i < top.outer.size(); ++i) top.outer[i] += fd.outer[i];
        for (std::size_t h = 0; h < top.holes.size(); ++h)
            for (std::size_t i = 0; i < top.holes[h].size(); ++i) top.holes[h][i] += fd.holes[h][i];
        Face bottom = fd.flip ? f : turned_keep_first(f);
        if (fd.flip) top = turned_keep_first(top);
        out.mesh.faces.push_back(std::move(bottom));
        out.parts.push_back(ExtrudedPart::Bottom);
        add_sides(f.outer, fd.outer, fd.flip, ExtrudedPart::SideOuter);
        for (std::size_t h = 0; h < f.holes.size(); ++h)
            add_sides(f.holes[h], fd.holes[h], fd.flip, ExtrudedPart::SideInner);
        out.mesh.faces.push_back(std::move(top));
        out.parts.push_back(ExtrudedPart::Top);
    }
    return out;
}

Tapered taper_face(const Face& face, double height) {
    Tapered out;
    if (!std::isfinite(height) || !valid_face(face)) return out;
    const vec3 n = normal(face.outer);
    const vec3 apex = loop_centroid(face.outer) + n * height;
    const bool flip = height < 0.0;
    Face base{face.outer, {}, {}};
    // The base's coordinates, without the holes' (which the taper drops).
    if (!face.uvs.empty()) {
        base.uvs.resize(face.uvs.size());
        for (std::size_t s = 0; s < face.uvs.size(); ++s)
            if (face.uvs[s].size() >= face.outer.size())
                base.uvs[s].assign(face.uvs[s].begin(), face.uvs[s].begin() + std::ptrdiff_t(face.outer.size()));
    }
    out.mesh.faces.push_back(flip ? base : turned_keep_first(base));
    out.parts.push_back(TaperedPart::Bottom);
    if (height == 0.0) return out;
    for (std::size_t i = 0; i < face.outer.size(); ++i) {
        const vec3& a = face.outer[i];
        const vec3& b = face.outer[(i + 1) % face.outer.size()];
        if (a == b) continue;
        out.mesh.faces.push_back({flip ? std::vector<vec3>{b, a, apex} : std::vector<vec3>{a, b, apex}, {}, {}});
        out.parts.push_back(TaperedPart::Side);
    }
    return out;
}

}  // namespace proclod::geometry
