#include "geometry/uv.hpp"

#include "geometry/polygon.hpp"

#include <cassert>
#include <cmath>

namespace proclod::geometry {

std::size_t vertex_count(const Face& face) {
    std::size_t n = face.outer.size();
    for (const auto& h : face.holes) n += h.size();
    return n;
}

bool has_uv_set(const Face& face, int set) {
    assert(set >= 0 && set < kUVSets);
    return std::size_t(set) < face.uvs.size() && !face.uvs[std::size_t(set)].empty();
}

bool has_uvs(const Face& face) {
    for (const auto& s : face.uvs)
        if (!s.empty()) return true;
    return false;
}

namespace {

template <class F>
void for_each_vertex(const Face& face, F&& f) {
    for (const vec3& p : face.outer) f(p);
    for (const auto& h : face.holes)
        for (const vec3& p : h) f(p);
}

/// Two unit vectors spanning the plane with normal `n`.
void plane_basis(const vec3& n, vec3& e1, vec3& e2) {
    vec3 a = std::fabs(n.x) < 0.9 ? vec3(1, 0, 0) : vec3(0, 1, 0);
    e1 = glm::normalize(glm::cross(n, a));
    e2 = glm::cross(n, e1);
}

/// Solves the symmetric 3x3 system m x = b; false when it is (nearly) singular.
bool solve3(const glm::dmat3& m, const vec3& b, vec3& x) {
    double det = glm::determinant(m);
    double scale = 0.0;
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) scale = std::max(scale, std::fabs(m[c][r]));
    if (!(std::fabs(det) > 1e-12 * scale * scale * scale) || !std::isfinite(det)) return false;
    x = glm::inverse(m) * b;
    return std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z);
}

}  // namespace

std::optional<AffineUV> fit_affine_uv(const Face& face, int set) {
    if (!has_uv_set(face, set)) return std::nullopt;
    const auto& uv = face.uvs[std::size_t(set)];
    assert(uv.size() == vertex_count(face));
    std::size_t n = uv.size();
    vec2 mean_uv(0.0);
    for (const vec2& t : uv) mean_uv += t;
    mean_uv /= double(n);
    AffineUV constant;
    constant.u0 = mean_uv.x;
    constant.v0 = mean_uv.y;

    vec3 nrm = normal(face.outer);
    if (glm::length(nrm) < 0.5 || n < 3) return constant;
    // Fit in plane coordinates about the centroid (well conditioned far
    // from the origin): uv = a * s + b * t + c.
    vec3 centroid(0.0);
    for_each_vertex(face, [&](const vec3& p) { centroid += p; });
    centroid /= double(n);
    vec3 e1, e2;
    plane_basis(nrm, e1, e2);
    glm::dmat3 ata(0.0);
    vec3 atu(0.0), atv(0.0);
    std::size_t i = 0;
    for_each_vertex(face, [&](const vec3& p) {
        vec3 row(glm::dot(p - centroid, e1), glm::dot(p - centroid, e2), 1.0);
        for (int c = 0; c < 3; ++c)
            for (int r = 0; r < 3; ++r) ata[c][r] += row[c] * row[r];
        atu += row * uv[i].x;
        atv += row * uv[i].y;
        ++i;
    });
    vec3 cu, cv;
    if (!solve3(ata, atu, cu) || !solve3(ata, atv, cv)) return constant;
    AffineUV m;
    m.u = cu.x * e1 + cu.y * e2;
    m.u0 = cu.z - glm::dot(m.u, centroid);
    m.v = cv.x * e1 + cv.y * e2;
    m.v0 = cv.z - glm::dot(m.v, centroid);
    return m;
}

void set_uvs(Face& face, int set, const AffineUV& map) {
    assert(set >= 0 && set < kUVSets);
    if (face.uvs.size() <= std::size_t(set)) face.uvs.resize(std::size_t(set) + 1);
    auto& out = face.uvs[std::size_t(set)];
    out.clear();
    out.reserve(vertex_count(face));
    for_each_vertex(face, [&](const vec3& p) { out.push_back(map(p)); });
}

void delete_uvs(Face& face, int set) {
    assert(set >= 0 && set < kUVSets);
    if (std::size_t(set) < face.uvs.size()) face.uvs[std::size_t(set)].clear();
    while (!face.uvs.empty() && face.uvs.back().empty()) face.uvs.pop_back();
}

void carry_uvs(const Face& from, Face& to) {
    to.uvs.clear();
    for (int k = 0; k < int(from.uvs.size()); ++k)
        if (auto m = fit_affine_uv(from, k)) set_uvs(to, k, *m);
}

void carry_uvs(const Face& from, std::vector<Face>& pieces) {
    if (!has_uvs(from)) {
        for (Face& p : pieces) p.uvs.clear();
        return;
    }
    std::vector<std::optional<AffineUV>> maps;
    for (int k = 0; k < int(from.uvs.size()); ++k) maps.push_back(fit_affine_uv(from, k));
    for (Face& p : pieces) {
        p.uvs.clear();
        for (int k = 0; k < int(maps.size()); ++k)
            if (maps[std::size_t(k)]) set_uvs(p, k, *maps[std::size_t(k)]);
    }
}

namespace {

/// The face's affine uv map of set `set` as a frame: rows U, V and the unit
/// normal, so that q = a * (p - c) + (u0 + U.c, v0 + V.c, 0) gives (u, v,
/// height over the face). False when the coordinates do not span the face.
struct UVFrame {
    glm::dmat3 a{1.0};    // rows: U, V, N (glm is column-major: a[col][row])
    glm::dmat3 inv{1.0};
    vec3 c{0.0};
    vec3 b{0.0};
};

bool uv_frame(const Face& face, int set, UVFrame& out) {
    const std::optional<AffineUV> m = fit_affine_uv(face, set);
    if (!m) return false;
    vec3 n = normal(face.outer);
    const double ln = glm::length(n);
    if (!(ln > 0.5)) return false;
    n /= ln;
    const double lu = glm::length(m->u), lv = glm::length(m->v);
    if (!(lu > 0) || !(lv > 0)) return false;
    const double det = glm::dot(glm::cross(m->u, m->v), n);
    if (!(std::fabs(det) > 1e-9 * lu * lv) || !std::isfinite(det)) return false;
    for (int k = 0; k < 3; ++k) {
        out.a[k][0] = m->u[k];
        out.a[k][1] = m->v[k];
        out.a[k][2] = n[k];
    }
    out.inv = glm::inverse(out.a);
    out.c = face.outer[0];
    out.b = vec3((*m)(out.c), 0.0);
    return true;
}

std::vector<vec3> to_frame(const UVFrame& fr, const std::vector<vec3>& loop) {
    std::vector<vec3> r;
    r.reserve(loop.size());
    for (const vec3& p : loop) r.push_back(fr.a * (p - fr.c) + fr.b);
    return r;
}

void from_frame(const UVFrame& fr, std::vector<vec3>& loop) {
    for (vec3& q : loop) q = fr.inv * (q - fr.b) + fr.c;
}

}  // namespace

vec2 length_per_uv(const Face& face, int set) {
    UVFrame fr;
    if (!uv_frame(face, set, fr)) return vec2(0.0);
    // The columns of the inverse are dp/du, dp/dv and dp/dh.
    return {glm::length(fr.inv[0]), glm::length(fr.inv[1])};
}

vec2 mean_length_per_uv(const PolyMesh& mesh, int set) {
    vec2 sum(0.0), weight(0.0);
    for (const Face& f : mesh.faces) {
        if (!has_uv_set(f, set)) continue;
        const vec2 l = length_per_uv(f, set);
        const double a = area(f);
        for (int k = 0; k < 2; ++k)
            if (l[k] > 0 && a > 0) {
                sum[k] += a * l[k];
                weight[k] += a;
            }
    }
    return {weight.x > 0 ? sum.x / weight.x : 0.0, weight.y > 0 ? sum.y / weight.y : 0.0};
}

bool uv_bounds(const PolyMesh& mesh, int set, vec2& lo, vec2& hi) {
    bool any = false;
    lo = vec2(1e300);
    hi = vec2(-1e300);
    for (const Face& f : mesh.faces) {
        if (!has_uv_set(f, set)) continue;
        for (const vec2& t : f.uvs[std::size_t(set)]) {
            lo = glm::min(lo, t);
            hi = glm::max(hi, t);
            any = true;
        }
    }
    return any;
}

PolyMesh clip_uv_band(const PolyMesh& mesh, int set, int dir, double lo, double hi) {
    PolyMesh out;
    if (dir < 0 || dir > 1 || !(hi > lo)) return out;
    PolyMesh one;
    one.faces.resize(1);
    for (const Face& f : mesh.faces) {
        UVFrame fr;
        if (!uv_frame(f, set, fr)) continue;
        Face& q = one.faces[0];
        q.outer = to_frame(fr, f.outer);
        q.holes.clear();
        for (const auto& h : f.holes) q.holes.push_back(to_frame(fr, h));
        PolyMesh pieces = clip_slab(one, dir, lo, hi, false);
        for (Face& p : pieces.faces) {
            p.uvs.clear();
            from_frame(fr, p.outer);
            for (auto& h : p.holes) from_frame(fr, h);
        }
        carry_uvs(f, pieces.faces);
        for (Face& p : pieces.faces) out.faces.push_back(std::move(p));
    }
    return out;
}

}  // namespace proclod::geometry
