// scatter(domain, nPoints, distribution[, mean[, stddev]]) { operations }:
// point shapes in or on the current shape, each running the block.
//
// Domains: surface (on the faces, each child's scope y along the face
// normal), volume (inside a closed mesh; an open one falls back to surface,
// as the reference says), scope (inside the scope box). Distributions:
// uniform (surface points by area) and gaussian about a mean at the scope's
// center, front, back, left, right, top or bottom, with a standard deviation
// (default '0.16: relative to each scope size; an absolute one is the same
// on every axis). The children have a zero-size scope and no faces.
//
// Chosen where the reference says nothing: a gaussian point on a surface is
// the point of the surface nearest to a gaussian point in the scope; in a
// volume, gaussian points outside are drawn again (up to a bound, then a
// warning says how many were placed); in the scope box they are clamped to
// the box. The points are drawn from a generator seeded by one draw of the
// shape's random sequence, so the same lot and seed give the same points.
#include "interp/numbers.hpp"
#include "interp/ops.hpp"

#include "geometry/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

namespace proclod::interp {

using namespace ast;

namespace {

struct Rng {
    std::uint64_t state;
    std::uint64_t next() {
        std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }
    double normal() {
        // Box-Muller; 1 - u is in (0, 1], so the logarithm is finite.
        const double u = 1.0 - uniform(), v = uniform();
        return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
    }
};

struct Triangle {
    vec3 a, b, c, n;
};

/// The shape's faces as triangles in the scope frame, with their normals.
std::vector<Triangle> triangles_of(const Geometry& g) {
    std::vector<Triangle> out;
    std::vector<vec3> verts;
    std::vector<std::uint32_t> idx;
    for (const Face& face : geometry_faces(g).faces) {
        verts.clear();
        idx.clear();
        geometry::triangulate(face, verts, idx);
        vec3 n = geometry::normal(face.outer);
        if (!(glm::length(n) > 0.5)) n = vec3(0, 1, 0);
        for (std::size_t i = 0; i + 2 < idx.size(); i += 3)
            out.push_back({verts[idx[i]], verts[idx[i + 1]], verts[idx[i + 2]], n});
    }
    return out;
}

/// Whether every edge of the triangles is shared by an even number of them
/// (closed; the triangulation's inner edges pair up within a face).
bool is_closed(const std::vector<Triangle>& tris) {
    if (tris.size() < 4) return false;
    using Key = std::tuple<double, double, double>;
    const auto key = [](const vec3& p) {
        const double q = 1e-7;  // positions closer than this are one vertex
        return Key(std::round(p.x / q), std::round(p.y / q), std::round(p.z / q));
    };
    std::map<std::pair<Key, Key>, int> edges;
    for (const Triangle& t : tris) {
        const Key k[3] = {key(t.a), key(t.b), key(t.c)};
        for (int e = 0; e < 3; ++e) {
            Key u = k[e], v = k[(e + 1) % 3];
            if (v < u) std::swap(u, v);
            ++edges[{u, v}];
        }
    }
    for (const auto& [edge, count] : edges)
        if (count % 2) return false;
    return true;
}

/// Whether `p` lies inside the closed triangles (crossings of a ray).
bool inside(const std::vector<Triangle>& tris, const vec3& p) {
    // An oblique direction: a ray along an axis would graze edges of boxes.
    const vec3 dir = glm::normalize(vec3(0.8191520442889918, 0.3139606752947, 0.4791346328743));
    int crossings = 0;
    for (const Triangle& t : tris) {
        const vec3 e1 = t.b - t.a, e2 = t.c - t.a;
        const vec3 h = glm::cross(dir, e2);
        const double det = glm::dot(e1, h);
        if (std::fabs(det) < 1e-14) continue;
        const vec3 s = p - t.a;
        const double u = glm::dot(s, h) / det;
        if (u < 0 || u > 1) continue;
        const vec3 q = glm::cross(s, e1);
        const double v = glm::dot(dir, q) / det;
        if (v < 0 || u + v > 1) continue;
        if (glm::dot(e2, q) / det > 0) ++crossings;
    }
    return crossings % 2 == 1;
}

/// The point of triangle `t` nearest to `p`.
vec3 nearest_on(const Triangle& t, const vec3& p) {
    // Ericson, Real-Time Collision Detection, 5.1.5, by Voronoi regions.
    const vec3 ab = t.b - t.a, ac = t.c - t.a, ap = p - t.a;
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return t.a;
    const vec3 bp = p - t.b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return t.b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return t.a + ab * (d1 / (d1 - d3));
    const vec3 cp = p - t.c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return t.c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return t.a + ac * (d2 / (d2 - d6));
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return t.b + (t.c - t.b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    const double denom = 1.0 / (va + vb + vc);
    return t.a + ab * (vb * denom) + ac * (vc * denom);
}

struct Sample {
    vec3 p;       ///< scope frame
    vec3 normal;  ///< scope frame (surface points)
};

}  // namespace

bool ops::scatter(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int depth) {
    const std::string domain = d.eval(*st.args[0], cur, f).as_string();
    double count_value = 0.0;
    if (!finite_arg(d, st, 1, cur, f, count_value)) return true;
    const std::string dist = d.eval(*st.args[2], cur, f).as_string();
    if (domain != "surface" && domain != "volume" && domain != "scope") {
        d.shared_.diags.error(st.args[0]->loc, "scatter domain '" + domain + "' is not surface, volume or scope");
        return true;
    }
    if (dist != "uniform" && dist != "gaussian") {
        d.shared_.diags.error(st.args[2]->loc, "scatter distribution '" + dist + "' is not uniform or gaussian");
        return true;
    }
    if (st.args.size() > 3 && dist != "gaussian") {
        d.shared_.diags.error(st.args[3]->loc, "a mean and a standard deviation are for a gaussian scatter only");
        return true;
    }
    if (count_value < 0 || count_value > double(d.shared_.options.limits.max_shapes)) {
        d.shared_.diags.error(st.args[1]->loc, "scatter of " + Value(count_value).as_string() +
                                                   " points: the count must be 0 to the shape limit of " +
                                                   std::to_string(d.shared_.options.limits.max_shapes));
        return true;
    }
    // Fractional counts are rounded to the nearest whole point.
    const std::uint64_t n = std::uint64_t(std::llround(count_value));
    if (st.parts.size() != 1 || st.parts[0].key || st.parts[0].group) {
        d.shared_.diags.error(st.loc, "the block of 'scatter' is one sequence of operations, without selectors or '|'");
        return true;
    }
    const Seq& seq = st.parts[0].seq;

    // The mean (relative to the scope) and the standard deviation per axis.
    vec3 mean(0.5);
    if (st.args.size() > 3) {
        const std::string m = d.eval(*st.args[3], cur, f).as_string();
        if (m == "front") mean.z = 1;
        else if (m == "back") mean.z = 0;
        else if (m == "left") mean.x = 0;
        else if (m == "right") mean.x = 1;
        else if (m == "top") mean.y = 1;
        else if (m == "bottom") mean.y = 0;
        else if (m != "center") {
            d.shared_.diags.error(st.args[3]->loc, "scatter mean '" + m +
                                                       "' is not center, front, back, left, right, top or bottom");
            return true;
        }
    }
    vec3 sigma = 0.16 * cur.size;
    if (st.args.size() > 4) {
        const Expr& e = *st.args[4];
        const bool relative = e.kind == ExprKind::Relative;
        const Value v = d.eval(relative ? *e.kids[0] : e, cur, f);
        const double x = v.as_float();
        if (!std::isfinite(x) || x < 0) {
            d.shared_.diags.error(e.loc, "scatter standard deviation " + v.as_string() +
                                             " is not a finite number of at least 0");
            return true;
        }
        sigma = relative ? x * cur.size : vec3(x);
    }
    const vec3 centre = mean * cur.size;

    Rng rng{std::uint64_t(d.rand01(cur) * 9007199254740992.0) ^ 0xD1B54A32D192ED03ull};
    const auto gaussian_point = [&] {
        return centre + sigma * vec3(rng.normal(), rng.normal(), rng.normal());
    };

    std::vector<Sample> samples;
    samples.reserve(std::size_t(std::min<std::uint64_t>(n, 1u << 20)));
    std::string mode = domain;
    std::vector<Triangle> tris;
    if (mode != "scope") {
        if (cur.geom) tris = triangles_of(*cur.geom);
        if (mode == "volume" && !is_closed(tris)) mode = "surface";  // (the reference's fallback)
        if (tris.empty() && n > 0) {
            d.shared_.diags.warning(st.loc, "scatter on a shape without faces places no points");
            return true;
        }
    }
    if (mode == "scope") {
        for (std::uint64_t i = 0; i < n; ++i) {
            vec3 p = dist == "uniform" ? cur.size * vec3(rng.uniform(), rng.uniform(), rng.uniform()) : gaussian_point();
            samples.push_back({glm::clamp(p, glm::min(vec3(0.0), cur.size), glm::max(vec3(0.0), cur.size)), vec3(0, 1, 0)});
        }
    } else if (mode == "surface") {
        if (dist == "uniform") {
            std::vector<double> cumulative;
            double total = 0.0;
            for (const Triangle& t : tris) {
                total += 0.5 * glm::length(glm::cross(t.b - t.a, t.c - t.a));
                cumulative.push_back(total);
            }
            for (std::uint64_t i = 0; i < n && total > 0; ++i) {
                const double r = rng.uniform() * total;
                const std::size_t k = std::min<std::size_t>(
                    std::size_t(std::upper_bound(cumulative.begin(), cumulative.end(), r) - cumulative.begin()),
                    tris.size() - 1);
                const Triangle& t = tris[k];
                const double s = std::sqrt(rng.uniform()), u = rng.uniform();
                samples.push_back({t.a * (1 - s) + t.b * (s * (1 - u)) + t.c * (s * u), t.n});
            }
        } else {
            for (std::uint64_t i = 0; i < n; ++i) {
                const vec3 g = gaussian_point();
                double best = 1e300;
                Sample s{};
                for (const Triangle& t : tris) {
                    const vec3 q = nearest_on(t, g);
                    const double dd = glm::dot(q - g, q - g);
                    if (dd < best) {
                        best = dd;
                        s = {q, t.n};
                    }
                }
                samples.push_back(s);
            }
        }
    } else {  // volume
        Box3 box;
        for (const Triangle& t : tris) {
            box.extend(t.a);
            box.extend(t.b);
            box.extend(t.c);
        }
        const std::uint64_t max_tries = 100 * n + 1000;
        std::uint64_t tries = 0;
        while (samples.size() < n && tries < max_tries) {
            ++tries;
            const vec3 p = dist == "uniform"
                               ? box.min + box.size() * vec3(rng.uniform(), rng.uniform(), rng.uniform())
                               : gaussian_point();
            if (inside(tris, p)) samples.push_back({p, vec3(0, 1, 0)});
        }
        if (samples.size() < n)
            d.shared_.diags.warning(st.loc, "scatter placed " + std::to_string(samples.size()) + " of " +
                                                std::to_string(n) + " points inside the volume (after " +
                                                std::to_string(max_tries) + " tries)");
    }

    static const GeometryPtr kNoFaces = std::make_shared<const Geometry>();
    for (const Sample& s : samples) {
        if (d.aborted_) break;
        Shape c = d.child_of(cur);
        c.origin = cur.origin + cur.rot * s.p;
        c.size = vec3(0.0);
        c.geom = kNoFaces;
        if (mode == "surface") {
            // y along the face normal; x the scope's x projected onto the face.
            const vec3 y = glm::normalize(cur.rot * s.normal);
            vec3 x = cur.rot[0] - y * glm::dot(cur.rot[0], y);
            if (glm::length(x) < 1e-9) x = cur.rot[2] - y * glm::dot(cur.rot[2], y);
            x = glm::normalize(x);
            c.rot = mat3(x, y, glm::cross(x, y));
        }
        d.run_part(st, seq, c, f, depth);
    }
    return true;
}

}  // namespace proclod::interp
