// Rotations of shape frames, and the smallest rectangle around points.
#include "geometry/rotation.hpp"

#include <algorithm>
#include <cmath>

namespace proclod::geometry {

mat3 euler_rotation(const vec3& degrees) {
    const vec3 a = glm::radians(degrees);
    const double sa = std::sin(a.x), ca = std::cos(a.x), sb = std::sin(a.y), cb = std::cos(a.y),
                 sg = std::sin(a.z), cg = std::cos(a.z);
    mat3 r;  // r[col][row]
    r[0][0] = cb * cg;
    r[1][0] = sa * sb * cg - ca * sg;
    r[2][0] = sa * sg + ca * sb * cg;
    r[0][1] = cb * sg;
    r[1][1] = ca * cg + sa * sb * sg;
    r[2][1] = ca * sb * sg - sa * cg;
    r[0][2] = -sb;
    r[1][2] = sa * cb;
    r[2][2] = ca * cb;
    return r;
}

vec3 euler_angles(const mat3& r) {
    // Rows and columns as the matrix is written: m(row, col) = r[col][row].
    auto m = [&](int row, int col) { return r[col][row]; };
    const double s = std::clamp(-m(2, 0), -1.0, 1.0);
    vec3 a;
    if (std::fabs(s) > 1.0 - 1e-12) {
        // cos(beta) = 0: only alpha - gamma (beta = 90) or alpha + gamma
        // (beta = -90) is defined; gamma is 0.
        a.y = s > 0 ? M_PI / 2 : -M_PI / 2;
        a.z = 0.0;
        a.x = s > 0 ? std::atan2(m(0, 1), m(1, 1)) : std::atan2(-m(0, 1), m(1, 1));
    } else {
        a.y = std::asin(s);
        a.x = std::atan2(m(2, 1), m(2, 2));
        a.z = std::atan2(m(1, 0), m(0, 0));
    }
    vec3 d = glm::degrees(a);
    for (int k = 0; k < 3; ++k) {
        if (std::fabs(d[k]) < 1e-9) d[k] = 0.0;
        if (d[k] <= -180.0 + 1e-9) d[k] = 180.0;
    }
    return d;
}

std::vector<vec2> convex_hull(std::vector<vec2> p) {
    std::sort(p.begin(), p.end(), [](const vec2& a, const vec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    p.erase(std::unique(p.begin(), p.end()), p.end());
    if (p.size() < 3) return p;
    auto cross = [](const vec2& o, const vec2& a, const vec2& b) {
        return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    };
    std::vector<vec2> h(2 * p.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {  // lower hull
        while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
        h[k++] = p[i];
    }
    for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {  // upper hull
        while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
        h[k++] = p[i];
    }
    h.resize(k - 1);
    return h;
}

OrientedRect min_area_rectangle(const std::vector<vec2>& points) {
    OrientedRect best;
    if (points.empty()) return best;
    const std::vector<vec2> hull = convex_hull(points);
    auto span = [&](const vec2& axis, OrientedRect& r) {
        const vec2 perp(-axis.y, axis.x);
        r.axis = axis;
        r.min = vec2(HUGE_VAL);
        r.max = vec2(-HUGE_VAL);
        for (const vec2& q : hull) {
            const vec2 c(glm::dot(q, axis), glm::dot(q, perp));
            r.min = glm::min(r.min, c);
            r.max = glm::max(r.max, c);
        }
    };
    span(vec2(1, 0), best);
    if (hull.size() < 2) return best;
    double best_area = HUGE_VAL;
    const double scale = std::max(best.max.x - best.min.x, best.max.y - best.min.y);
    for (std::size_t i = 0; i < hull.size(); ++i) {
        const vec2 e = hull[(i + 1) % hull.size()] - hull[i];
        const double len = glm::length(e);
        if (len <= 1e-12 * scale) continue;
        OrientedRect r;
        span(e / len, r);
        const double area = (r.max.x - r.min.x) * (r.max.y - r.min.y);
        // A rectangle no smaller (within rounding) keeps the earlier edge.
        if (area < best_area * (1.0 - 1e-12)) {
            best_area = area;
            best = r;
        }
    }
    // The axis along the longer side.
    if (best.max.y - best.min.y > (best.max.x - best.min.x) * (1.0 + 1e-12)) {
        const vec2 a = best.axis;
        best.axis = vec2(-a.y, a.x);  // the old perpendicular; the new perpendicular is the old -axis
        const vec2 lo = best.min, hi = best.max;
        best.min = vec2(lo.y, -hi.x);
        best.max = vec2(hi.y, -lo.x);
    }
    return best;
}

}  // namespace proclod::geometry
