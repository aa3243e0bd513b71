// gen_city_assets: writes the architectural assets of the city example
// (examples/city/assets/) as Wavefront OBJ files plus one MTL file.
//
//   gen_city_assets OUTDIR
//
// The city (examples/city/README.md) needs lighter assets than the house's close-up
// ones: it has tens of thousands of windows. These are modelled like the house's
// (tools/gen_assets.cpp, whose mesh kernel this file repeats): metres, y up, front
// facing +z, the minimum corner of the bounding box at the origin, every part a closed
// quad grid (sweeps of 2D profiles along polylines, lathes, lofts and prisms), open
// ends capped by ear clipping, primitives turned outward by the sign of their volume,
// normals averaged inside smoothing regions only. Their sizes are the constants at
// the top of the building grammars in examples/city/rules/.
//
// Output is deterministic byte for byte: fixed "%.5f" formatting, insertion-ordered
// de-duplication of v/vt/vn, no clock, no randomness, no hash-ordered container.

#include <glm/glm.hpp>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using glm::dvec2;
using glm::dvec3;

constexpr double kPi = 3.14159265358979323846;
const dvec3 kX{1.0, 0.0, 0.0};
const dvec3 kY{0.0, 1.0, 0.0};
const dvec3 kZ{0.0, 0.0, 1.0};

// ------------------------------------------------------------------ mesh containers

struct Corner {
    dvec3 p;
    dvec3 n;
    dvec2 uv;
};
using Triangle = std::array<Corner, 3>;

/// One OBJ group: a named part with one material.
struct Part {
    std::string group;
    std::string material;
    std::vector<Triangle> tris;
};

struct Asset {
    std::string name;
    std::string description;
    std::vector<Part> parts;

    /// The part called `group`, created on first use. The reference is only valid until
    /// the next call.
    Part& part(const std::string& group, const std::string& material)
    {
        for (Part& p : parts) {
            if (p.group == group) {
                assert(p.material == material);
                return p;
            }
        }
        parts.push_back({group, material, {}});
        return parts.back();
    }

    std::size_t triangle_count() const
    {
        std::size_t n = 0;
        for (const Part& p : parts) n += p.tris.size();
        return n;
    }
};

// ------------------------------------------------------------------ profiles and paths

/// A 2D polyline with a hard/smooth flag per point (hard = crease: the surfaces on either
/// side of the point do not share normals).
struct Profile {
    std::vector<dvec2> q;
    std::vector<bool> hard;

    Profile& to(double a, double b, bool is_hard = true)
    {
        q.push_back({a, b});
        hard.push_back(is_hard);
        return *this;
    }
    /// Appends an elliptic arc around `c` from angle t0 to t1 (radians) in `steps` steps.
    /// The arc's start is the previous point and is not repeated; inner points are smooth.
    Profile& arc(dvec2 c, dvec2 radius, double t0, double t1, int steps, bool hard_end)
    {
        for (int k = 1; k <= steps; ++k) {
            const double t = t0 + (t1 - t0) * k / steps;
            to(c.x + radius.x * std::cos(t), c.y + radius.y * std::sin(t), k == steps && hard_end);
        }
        return *this;
    }
    /// Appends f(t) for t = 1/steps .. 1 (f(0) is the previous point); inner points smooth.
    Profile& curve(const std::function<dvec2(double)>& f, int steps, bool hard_end)
    {
        for (int k = 1; k <= steps; ++k) {
            const dvec2 v = f(double(k) / steps);
            to(v.x, v.y, k == steps && hard_end);
        }
        return *this;
    }
    std::size_t size() const { return q.size(); }
};

/// A polyline in 3D with a crease flag per vertex.
struct Path {
    std::vector<dvec3> p;
    std::vector<bool> hard;
    bool closed = false;

    Path& to(dvec3 x, bool is_hard)
    {
        p.push_back(x);
        hard.push_back(is_hard);
        return *this;
    }
};

/// Half-cosine blend 0 -> 1, the smooth S used for ogee (cyma) mouldings.
double ease(double t) { return 0.5 - 0.5 * std::cos(kPi * t); }

/// Clockwise (seen from +z) path at z = 0 up the left jamb x = cx - r from y0 to the
/// springing line ys, over a semicircular arch of `n` segments, and down the right jamb.
/// Its left normal points away from the opening. Vertex 1 and n + 1 are the springing
/// points, 2 .. n the arch's inner samples.
Path arched_path(double cx, double y0, double ys, double r, int n, bool closed)
{
    Path path;
    path.closed = closed;
    path.to({cx - r, y0, 0.0}, true);
    path.to({cx - r, ys, 0.0}, false);
    for (int k = 1; k < n; ++k) {
        const double t = kPi - kPi * k / n;
        path.to({cx + r * std::cos(t), ys + r * std::sin(t), 0.0}, false);
    }
    path.to({cx + r, ys, 0.0}, false);
    path.to({cx + r, y0, 0.0}, true);
    return path;
}

// ------------------------------------------------------------------ quad grids

/// A grid of points p[i][j]; i runs along a path (rows), j around a profile (columns).
/// Open directions are capped, so every grid is a closed surface.
struct Grid {
    std::vector<std::vector<dvec3>> p;
    bool wrap_i = false;
    bool wrap_j = false;
    std::vector<bool> hard_i;  ///< per row: crease between the faces before and after it
    std::vector<bool> hard_j;  ///< per column: likewise
};

dvec3 newell_normal(const std::vector<dvec3>& poly)
{
    dvec3 n(0.0);
    for (std::size_t k = 0; k < poly.size(); ++k) n += glm::cross(poly[k], poly[(k + 1) % poly.size()]);
    return n;
}

/// Right-handed in-plane axes (e1, e2) for the unit normal n.
std::pair<dvec3, dvec3> plane_axes(dvec3 n)
{
    const dvec3 helper = std::abs(n.x) < 0.9 ? kX : kY;
    const dvec3 e1 = glm::normalize(glm::cross(helper, n));
    return {e1, glm::cross(n, e1)};
}

double cross2(dvec2 a, dvec2 b) { return a.x * b.y - a.y * b.x; }

double min_angle(dvec2 a, dvec2 b, dvec2 c)
{
    auto angle = [](dvec2 o, dvec2 u, dvec2 v) {
        return std::acos(std::clamp(glm::dot(glm::normalize(u - o), glm::normalize(v - o)), -1.0, 1.0));
    };
    return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

/// Ear clipping of a simple polygon given in 3D; triangles keep the polygon's winding.
std::vector<std::array<int, 3>> triangulate(const std::vector<dvec3>& poly)
{
    const int n = int(poly.size());
    assert(n >= 3);
    const dvec3 normal = glm::normalize(newell_normal(poly));
    const auto [e1, e2] = plane_axes(normal);
    std::vector<dvec2> q(n);
    double extent = 0.0;
    for (int k = 0; k < n; ++k) {
        q[k] = {glm::dot(poly[k], e1), glm::dot(poly[k], e2)};
        extent = std::max(extent, glm::length(q[k] - q[0]));
    }
    const double eps = 1e-12 * extent * extent;

    std::vector<int> ring(n);
    for (int k = 0; k < n; ++k) ring[k] = k;
    std::vector<std::array<int, 3>> tris;
    while (ring.size() > 3) {
        const int m = int(ring.size());
        int best = -1;
        double best_quality = -1.0;
        for (int k = 0; k < m; ++k) {
            const int a = ring[(k + m - 1) % m], b = ring[k], c = ring[(k + 1) % m];
            if (cross2(q[b] - q[a], q[c] - q[b]) <= eps) continue;  // reflex or flat
            bool empty = true;
            for (int o : ring) {
                if (o == a || o == b || o == c) continue;
                if (glm::length(q[o] - q[a]) < 1e-12 || glm::length(q[o] - q[b]) < 1e-12 ||
                    glm::length(q[o] - q[c]) < 1e-12)
                    continue;
                // Inclusive test: a vertex on the ear's diagonal also blocks it.
                if (cross2(q[b] - q[a], q[o] - q[a]) >= -eps && cross2(q[c] - q[b], q[o] - q[b]) >= -eps &&
                    cross2(q[a] - q[c], q[o] - q[c]) >= -eps) {
                    empty = false;
                    break;
                }
            }
            if (!empty) continue;
            const double quality = min_angle(q[a], q[b], q[c]);
            if (quality > best_quality) {
                best_quality = quality;
                best = k;
            }
        }
        assert(best >= 0 && "polygon without an ear: not simple");
        if (best < 0) best = 0;
        tris.push_back({ring[(best + m - 1) % m], ring[best], ring[(best + 1) % m]});
        ring.erase(ring.begin() + best);
    }
    tris.push_back({ring[0], ring[1], ring[2]});
    return tris;
}

double signed_volume(dvec3 a, dvec3 b, dvec3 c) { return glm::dot(a, glm::cross(b, c)) / 6.0; }

/// Metric planar UVs on a cap.
dvec2 planar_uv(dvec3 p, const std::pair<dvec3, dvec3>& axes) { return {glm::dot(p, axes.first), glm::dot(p, axes.second)}; }

/// Triangulates the grid and its caps into `part`, oriented outward.
void add_grid(Part& part, const Grid& g)
{
    const int ni = int(g.p.size());
    assert(ni >= 2);
    const int nj = int(g.p[0].size());
    assert(std::all_of(g.p.begin(), g.p.end(), [nj](const auto& row) { return int(row.size()) == nj; }));
    assert(int(g.hard_i.size()) == ni && int(g.hard_j.size()) == nj);
    const int fi_n = g.wrap_i ? ni : ni - 1;
    const int fj_n = g.wrap_j ? nj : nj - 1;
    auto P = [&](int i, int j) { return g.p[i % ni][j % nj]; };

    // Caps: their vertex order continues the quads' edges in the opposite direction.
    std::vector<std::vector<dvec3>> caps;
    if (!g.wrap_i) {
        std::vector<dvec3> first, last;
        for (int j = 0; j < nj; ++j) first.push_back(P(0, j));
        for (int j = nj - 1; j >= 0; --j) last.push_back(P(ni - 1, j));
        caps.push_back(first);
        caps.push_back(last);
    }
    if (!g.wrap_j) {
        std::vector<dvec3> first, last;
        for (int i = ni - 1; i >= 0; --i) first.push_back(P(i, 0));
        for (int i = 0; i < ni; ++i) last.push_back(P(i, nj - 1));
        caps.push_back(first);
        caps.push_back(last);
    }
    std::vector<std::vector<std::array<int, 3>>> cap_tris;
    for (const auto& cap : caps) cap_tris.push_back(triangulate(cap));

    double volume = 0.0;
    for (int i = 0; i < fi_n; ++i) {
        for (int j = 0; j < fj_n; ++j) {
            volume += signed_volume(P(i, j), P(i + 1, j), P(i + 1, j + 1));
            volume += signed_volume(P(i, j), P(i + 1, j + 1), P(i, j + 1));
        }
    }
    for (std::size_t c = 0; c < caps.size(); ++c)
        for (const auto& t : cap_tris[c]) volume += signed_volume(caps[c][t[0]], caps[c][t[1]], caps[c][t[2]]);
    assert(volume != 0.0);
    const bool flip = volume < 0.0;
    const double sign = flip ? -1.0 : 1.0;

    // Area-weighted quad normals (the cross product of the diagonals is twice the area).
    std::vector<std::vector<dvec3>> fn(fi_n, std::vector<dvec3>(fj_n));
    for (int i = 0; i < fi_n; ++i)
        for (int j = 0; j < fj_n; ++j)
            fn[i][j] = sign * glm::cross(P(i + 1, j + 1) - P(i, j), P(i, j + 1) - P(i + 1, j));

    // Faces sharing the normal at corner row `i` of face row `fi` (i is fi or fi + 1).
    auto neighbours = [](int f, int v, int f_n, bool wrap, int n, const std::vector<bool>& hard) {
        std::vector<int> out{f};
        if (hard[v % n]) return out;
        const int other = v == f ? f - 1 : f + 1;
        if (wrap)
            out.push_back((other + f_n) % f_n);
        else if (other >= 0 && other < f_n)
            out.push_back(other);
        return out;
    };
    auto corner_normal = [&](int fi, int fj, int i, int j) {
        dvec3 n(0.0);
        for (int a : neighbours(fi, i, fi_n, g.wrap_i, ni, g.hard_i))
            for (int b : neighbours(fj, j, fj_n, g.wrap_j, nj, g.hard_j)) n += fn[a][b];
        return glm::normalize(n);
    };

    // Metric UVs: u = arc length along i per column, v = arc length along j per row.
    std::vector<std::vector<dvec2>> uv(fi_n + 1, std::vector<dvec2>(fj_n + 1));
    for (int j = 0; j <= fj_n; ++j)
        for (int i = 1; i <= fi_n; ++i) uv[i][j].x = uv[i - 1][j].x + glm::length(P(i, j) - P(i - 1, j));
    for (int i = 0; i <= fi_n; ++i)
        for (int j = 1; j <= fj_n; ++j) uv[i][j].y = uv[i][j - 1].y + glm::length(P(i, j) - P(i, j - 1));

    auto corner = [&](int fi, int fj, int i, int j) { return Corner{P(i, j), corner_normal(fi, fj, i, j), uv[i][j]}; };
    for (int i = 0; i < fi_n; ++i) {
        for (int j = 0; j < fj_n; ++j) {
            const Corner a = corner(i, j, i, j), b = corner(i, j, i + 1, j);
            const Corner c = corner(i, j, i + 1, j + 1), d = corner(i, j, i, j + 1);
            // Cut along the shorter diagonal: better shaped triangles on curved strips.
            const bool ac = glm::length(c.p - a.p) <= glm::length(d.p - b.p);
            std::array<Triangle, 2> t = ac ? std::array<Triangle, 2>{Triangle{a, b, c}, Triangle{a, c, d}}
                                           : std::array<Triangle, 2>{Triangle{a, b, d}, Triangle{b, c, d}};
            for (Triangle& tri : t) {
                if (flip) std::swap(tri[1], tri[2]);
                part.tris.push_back(tri);
            }
        }
    }
    for (std::size_t c = 0; c < caps.size(); ++c) {
        const dvec3 n = sign * glm::normalize(newell_normal(caps[c]));
        const auto axes = plane_axes(n);
        for (const auto& t : cap_tris[c]) {
            Triangle tri;
            for (int k = 0; k < 3; ++k) tri[k] = {caps[c][t[k]], n, planar_uv(caps[c][t[k]], axes)};
            if (flip) std::swap(tri[1], tri[2]);
            part.tris.push_back(tri);
        }
    }
}

// ------------------------------------------------------------------ primitives

/// Sweeps `prof` (a = along the path's left normal about `axis`, b = along `axis`)
/// along a planar path perpendicular to `axis`.
Grid sweep(const Path& path, dvec3 axis, const Profile& prof, bool profile_closed)
{
    const int n = int(path.p.size());
    assert(n >= 2);
    Grid g;
    g.wrap_i = path.closed;
    g.wrap_j = profile_closed;
    g.hard_i = path.hard;
    g.hard_j = prof.hard;
    for (int k = 0; k < n; ++k) {
        const bool has_in = k > 0 || path.closed;
        const bool has_out = k + 1 < n || path.closed;
        dvec3 n_in(0.0), n_out(0.0);
        if (has_in) n_in = glm::normalize(glm::cross(axis, path.p[k] - path.p[(k + n - 1) % n]));
        if (has_out) n_out = glm::normalize(glm::cross(axis, path.p[(k + 1) % n] - path.p[k]));
        const dvec3 mitre = has_in && has_out ? (n_in + n_out) / (1.0 + glm::dot(n_in, n_out)) : n_in + n_out;
        std::vector<dvec3> ring;
        for (const dvec2& q : prof.q) ring.push_back(path.p[k] + q.x * mitre + q.y * axis);
        g.p.push_back(ring);
    }
    return g;
}

/// Surface of revolution of `prof` (x = radius > 0, y = height along `axis`).
Grid lathe(dvec3 base, dvec3 axis, dvec3 ref, const Profile& prof, int segments)
{
    const dvec3 e1 = glm::normalize(ref - glm::dot(ref, axis) * axis);
    const dvec3 e2 = glm::cross(axis, e1);
    Grid g;
    g.wrap_j = true;
    g.hard_i = prof.hard;
    g.hard_j.assign(segments, false);
    for (const dvec2& q : prof.q) {
        assert(q.x > 0.0);
        std::vector<dvec3> ring;
        for (int s = 0; s < segments; ++s) {
            // Half-step phase: a face, not an edge, looks straight along +z.
            const double t = 2.0 * kPi * (s + 0.5) / segments;
            ring.push_back(base + q.y * axis + q.x * (std::cos(t) * e1 + std::sin(t) * e2));
        }
        g.p.push_back(ring);
    }
    return g;
}

/// A frame mapping 2D outline coordinates plus depth into 3D.
struct Frame {
    dvec3 origin;
    dvec3 u;
    dvec3 v;
    dvec3 w;
    dvec3 at(dvec2 q, double depth) const { return origin + q.x * u + q.y * v + depth * w; }
};

/// Rings of one outline each (same vertex count) at the given depths, hard between rings.
Grid loft(const Frame& f, const std::vector<std::vector<dvec2>>& rings, const std::vector<double>& depth,
          const std::vector<bool>& hard_j)
{
    assert(rings.size() == depth.size());
    Grid g;
    g.wrap_j = true;
    g.hard_i.assign(rings.size(), true);
    g.hard_j = hard_j;
    for (std::size_t r = 0; r < rings.size(); ++r) {
        std::vector<dvec3> ring;
        for (const dvec2& q : rings[r]) ring.push_back(f.at(q, depth[r]));
        g.p.push_back(ring);
    }
    return g;
}

Grid prism(const Frame& f, const Profile& outline, double d0, double d1)
{
    return loft(f, {outline.q, outline.q}, {d0, d1}, outline.hard);
}

std::vector<dvec2> rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

const Frame kFrontFrame{{0.0, 0.0, 0.0}, kX, kY, kZ};  ///< outline in xy, depth along z
const Frame kSideFrame{{0.0, 0.0, 0.0}, kZ, kY, kX};   ///< outline in (z, y), depth along x

Grid box(dvec3 lo, dvec3 hi)
{
    return loft(kFrontFrame, {rect(lo.x, lo.y, hi.x, hi.y), rect(lo.x, lo.y, hi.x, hi.y)}, {lo.z, hi.z},
                {true, true, true, true});
}

/// Inward offset of a counter-clockwise convex polygon by `d` (mitred).
std::vector<dvec2> inset(const std::vector<dvec2>& poly, double d)
{
    const int n = int(poly.size());
    std::vector<dvec2> out;
    for (int k = 0; k < n; ++k) {
        const dvec2 t_in = glm::normalize(poly[k] - poly[(k + n - 1) % n]);
        const dvec2 t_out = glm::normalize(poly[(k + 1) % n] - poly[k]);
        const dvec2 n_in{-t_in.y, t_in.x}, n_out{-t_out.y, t_out.x};
        out.push_back(poly[k] + d * (n_in + n_out) / (1.0 + glm::dot(n_in, n_out)));
    }
    return out;
}

/// A straight moulded bar from p0 to p1; the profile's a runs along cross(axis, p1 - p0).
void bar(Part& part, dvec3 p0, dvec3 p1, dvec3 axis, const Profile& prof)
{
    Path path;
    path.to(p0, true).to(p1, true);
    add_grid(part, sweep(path, axis, prof, true));
}

// ------------------------------------------------------------------ shared profiles

/// Architrave with reveal, swept around an opening. a = outward from the opening edge,
/// b = depth from the back of the reveal. Band width w; the wall plane lies at b = zw
/// and the back band stands h proud of it. Index 1 is (w, 0) and 2 is (w, zw): the
/// outer edge at the back and at the wall plane, where the spandrel fill attaches.
Profile architrave_profile(double w, double zw, double h)
{
    Profile p;
    p.to(0.0, 0.0).to(w, 0.0).to(w, zw).to(w, zw + 0.70 * h, false);
    p.arc({w - 0.30 * h, zw + 0.70 * h}, {0.30 * h, 0.30 * h}, 0.0, 0.5 * kPi, 2, false);  // rounded back band
    p.to(0.70 * w, zw + h);
    const dvec2 s0{0.70 * w, zw + h}, s1{0.55 * w, zw + 0.55 * h};
    p.curve([=](double t) { return dvec2{s0.x + (s1.x - s0.x) * t, s0.y + (s1.y - s0.y) * ease(t)}; }, 3, true);  // cyma
    p.to(0.50 * w, zw + 0.55 * h).to(0.50 * w, zw + 0.48 * h).to(0.22 * w, zw + 0.44 * h, false);  // fascia
    p.arc({0.22 * w, zw + 0.20 * h}, {0.22 * w, 0.24 * h}, 0.5 * kPi, kPi, 2, false);  // bead into the reveal
    return p;
}

/// Window/door casing around the opening, a <= 0 (into the opening), depth b0 .. b1.
Profile casing_profile(double width, double b0, double b1)
{
    const double r = 0.28 * width;
    Profile p;
    p.to(0.0, b0).to(0.0, b1).to(-0.43 * width, b1, false);
    p.arc({-0.43 * width, b1 - r}, {r, r}, 0.5 * kPi, kPi, 2, true);  // ovolo
    p.to(-width, b1 - r).to(-width, b0);
    return p;
}

/// Symmetric glazing bar / sash rail: half width hw, depth b0 .. b1, chamfered front.
Profile bar_profile(double hw, double b0, double b1)
{
    const double d = b1 - b0;
    Profile p;
    p.to(-hw, b0).to(hw, b0).to(hw, b0 + 0.5 * d).to(0.4 * hw, b1).to(-0.4 * hw, b1).to(-hw, b0 + 0.5 * d);
    return p;
}


// ------------------------------------------------------------------ the house's classics

// The town houses wear the example house's arched windows, door, chimney and cornice
// (tools/gen_assets.cpp, repeated here so that the city's assets live in one folder).
// The window and its frame, which the house inserts separately, are one asset here.

// ------------------------------------------------------------------ window

// Shared by window.obj and window_frame.obj: both are drawn in one bay frame of
// 1.30 x 2.10 m, so a rule can fit both to the same scope (the sash unit fills the
// lower 1.90 m of it). The wall plane lies 0.20 m in front of the assets' back.
constexpr double kWinCx = 0.65;      // opening centre
constexpr double kWinR = 0.50;       // half width of the opening = arch radius
constexpr double kWinSill = 0.10;    // sill top = opening bottom
constexpr double kWinSpring = 1.40;  // springing line
constexpr double kWinBayW = 1.30;
constexpr double kWinBayH = 2.10;
constexpr double kWinWall = 0.20;
constexpr int kWinArch = 12;

Profile window_sill_profile()
{
    // (z, y): weathered top, bullnose, cove and drip groove underneath.
    Profile p;
    p.to(0.0, 0.0).to(0.0, 0.10).to(0.13, 0.10).to(0.28, 0.085, false);
    p.arc({0.28, 0.065}, {0.02, 0.02}, 0.5 * kPi, 0.0, 2, false);  // bullnose, front at z = 0.30
    p.to(0.30, 0.04).to(0.29, 0.04);
    p.arc({0.29, 0.02}, {0.02, 0.02}, 0.5 * kPi, kPi, 2, true);  // cove
    p.to(0.265, 0.02).to(0.265, 0.03).to(0.255, 0.03).to(0.255, 0.02);  // drip
    p.to(0.20, 0.02).to(0.20, 0.0);
    return p;
}

Asset make_window()
{
    Asset a{"window", "arched sash window with fanlight, glazing bars and a moulded sill", {}};
    const double cx = kWinCx, r = kWinR, ys = kWinSpring;
    const double in = 0.07;  // casing width into the opening

    add_grid(a.part("casing", "paint"),
             sweep(arched_path(cx, kWinSill, ys, r, kWinArch, true), kZ, casing_profile(in, 0.02, 0.11), true));

    // Sash: a transom on the springing line (top at ys) and a mullion below it.
    const Profile rail = bar_profile(0.03, 0.03, 0.09);
    const double left = cx - r + in, right = cx + r - in, bottom = kWinSill + in;
    bar(a.part("sash", "paint"), {left - 0.005, ys - 0.03, 0.0}, {right + 0.005, ys - 0.03, 0.0}, kZ, rail);
    bar(a.part("sash", "paint"), {cx, bottom - 0.005, 0.0}, {cx, ys - 0.055, 0.0}, kZ, rail);

    // Glazing bars: each lower light in 2 x 3 panes.
    const Profile gb = bar_profile(0.012, 0.045, 0.078);
    const double top = ys - 0.06;
    for (const double x0 : {left, cx + 0.03}) {
        const double x1 = x0 + (right - left - 0.06) / 2.0;
        bar(a.part("glazing_bars", "paint"), {(x0 + x1) / 2, bottom - 0.005, 0.0}, {(x0 + x1) / 2, top + 0.005, 0.0}, kZ,
            gb);
        for (int k = 1; k <= 2; ++k) {
            const double y = bottom + (top - bottom) * k / 3.0;
            bar(a.part("glazing_bars", "paint"), {x0 - 0.005, y, 0.0}, {x1 + 0.005, y, 0.0}, kZ, gb);
        }
        add_grid(a.part("glass", "glass"), box({x0 - 0.005, bottom - 0.005, 0.056}, {x1 + 0.005, top + 0.005, 0.064}));
    }

    // Fanlight: a sunburst of five radial bars around a semicircular hub.
    const double hub = 0.10, fan_r = r - in;
    Path hub_path;
    for (int k = 0; k <= 6; ++k) {
        const double t = kPi - kPi * k / 6;
        hub_path.to({cx + hub * std::cos(t), ys + hub * std::sin(t), 0.0}, false);
    }
    add_grid(a.part("glazing_bars", "paint"), sweep(hub_path, kZ, gb, true));
    for (int k = 1; k <= 5; ++k) {
        const double t = kPi * k / 6;
        const dvec3 dir{std::cos(t), std::sin(t), 0.0};
        const dvec3 c{cx, ys, 0.0};
        bar(a.part("glazing_bars", "paint"), c + (hub - 0.005) * dir, c + (fan_r + 0.01) * dir, kZ, gb);
    }
    Profile fan;
    fan.to(cx - fan_r - 0.005, ys - 0.01).to(cx + fan_r + 0.005, ys - 0.01).to(cx + fan_r + 0.005, ys, false);
    fan.arc({cx, ys}, {fan_r + 0.005, fan_r + 0.005}, 0.0, kPi, kWinArch, true);
    add_grid(a.part("glass", "glass"), prism(kFrontFrame, fan, 0.056, 0.064));

    add_grid(a.part("sill", "stone"), prism(kSideFrame, window_sill_profile(), 0.0, kWinBayW));
    return a;
}

Asset make_window_frame()
{
    Asset a{"window_frame", "architrave swept around the arched window opening, reveal, keystone and spandrels", {}};
    const double cx = kWinCx, ys = kWinSpring, w = 0.15;
    const Grid arch = sweep(arched_path(cx, 0.0, ys, kWinR, kWinArch, false), kZ,
                            architrave_profile(w, kWinWall, 0.08), true);
    add_grid(a.part("architrave", "stone"), arch);

    // Spandrels: the wall between the architrave's outer edge and the bay rectangle
    // above the springing line, attached to the architrave's own ring vertices.
    std::vector<dvec3> back{{0.0, kWinBayH, 0.0}, {kWinBayW, kWinBayH, 0.0}};
    std::vector<dvec3> front{{0.0, kWinBayH, kWinWall}, {kWinBayW, kWinBayH, kWinWall}};
    std::vector<bool> hard{true, true};
    for (int i = kWinArch + 1; i >= 1; --i) {
        back.push_back(arch.p[i][1]);
        front.push_back(arch.p[i][2]);
        hard.push_back(i == kWinArch + 1 || i == 1);
    }
    Grid spandrel;
    spandrel.p = {back, front};
    spandrel.wrap_j = true;
    spandrel.hard_i = {true, true};
    spandrel.hard_j = hard;
    add_grid(a.part("spandrel", "stone"), spandrel);

    // Keystone: a wedge at the crown with a chamfered face.
    const std::vector<dvec2> wedge{{cx - 0.05, 1.88}, {cx + 0.05, 1.88}, {cx + 0.08, kWinBayH}, {cx - 0.08, kWinBayH}};
    add_grid(a.part("keystone", "stone"),
             loft(kFrontFrame, {wedge, wedge, inset(wedge, 0.012)}, {0.16, 0.288, 0.30}, {true, true, true, true}));
    return a;
}

// ------------------------------------------------------------------ door

constexpr double kDoorCx = 1.00;
constexpr double kDoorR = 0.80;
constexpr double kDoorSill = 0.30;  // threshold = top of the upper step
constexpr double kDoorSpring = 2.60;
constexpr double kDoorW = 2.00;
constexpr double kDoorH = 3.68;
constexpr double kDoorWall = 0.25;
constexpr int kDoorArch = 16;

/// A stone step: block from y0 to y1 reaching z = zf, with a half-round nosing.
Profile step_profile(double y0, double y1, double zf)
{
    const double rn = 0.0225;
    Profile p;
    p.to(0.0, y0).to(zf - 0.03, y0).to(zf - 0.03, y1 - 2 * rn).to(zf - rn, y1 - 2 * rn, false);
    p.arc({zf - rn, y1 - rn}, {rn, rn}, -0.5 * kPi, 0.5 * kPi, 4, false);
    p.to(0.0, y1);
    return p;
}

/// Raised and fielded panel standing on the leaf face at depth z.
void panel(Part& part, double x0, double y0, double x1, double y1, double z)
{
    const std::vector<dvec2> outer = rect(x0, y0, x1, y1), field = inset(outer, 0.045);
    add_grid(part, loft(kFrontFrame, {outer, outer, field, field}, {z - 0.005, z + 0.006, z + 0.02, z + 0.024},
                        {true, true, true, true}));
}

/// Door knob on a back plate, centred at (x, y) on the leaf face z.
void knob(Part& part, double x, double y, double z)
{
    add_grid(part, box({x - 0.025, y - 0.10, z - 0.002}, {x + 0.025, y + 0.10, z + 0.008}));
    Profile k;
    k.to(0.010, 0.0).to(0.010, 0.022, false).to(0.021, 0.042, false).to(0.026, 0.058, false).to(0.018, 0.072, false);
    k.to(0.007, 0.077);
    add_grid(part, lathe({x, y + 0.02, z + 0.006}, kZ, kX, k, 12));
}

Asset make_door()
{
    Asset a{"door", "panelled double door with arched fanlight, architrave, plinth blocks, keystone and steps", {}};
    const double cx = kDoorCx, r = kDoorR, ys = kDoorSpring, w = 0.20;

    const Grid arch = sweep(arched_path(cx, kDoorSill, ys, r, kDoorArch, false), kZ,
                            architrave_profile(w, kDoorWall, 0.10), true);
    add_grid(a.part("architrave", "stone"), arch);
    std::vector<dvec3> back{{0.0, kDoorH, 0.0}, {kDoorW, kDoorH, 0.0}};
    std::vector<dvec3> front{{0.0, kDoorH, kDoorWall}, {kDoorW, kDoorH, kDoorWall}};
    std::vector<bool> hard{true, true};
    for (int i = kDoorArch + 1; i >= 1; --i) {
        back.push_back(arch.p[i][1]);
        front.push_back(arch.p[i][2]);
        hard.push_back(i == kDoorArch + 1 || i == 1);
    }
    Grid spandrel;
    spandrel.p = {back, front};
    spandrel.wrap_j = true;
    spandrel.hard_i = {true, true};
    spandrel.hard_j = hard;
    add_grid(a.part("spandrel", "stone"), spandrel);

    const std::vector<dvec2> wedge{{cx - 0.07, 3.36}, {cx + 0.07, 3.36}, {cx + 0.11, kDoorH}, {cx - 0.11, kDoorH}};
    add_grid(a.part("keystone", "stone"),
             loft(kFrontFrame, {wedge, wedge, inset(wedge, 0.015)}, {0.20, 0.355, 0.37}, {true, true, true, true}));

    // Plinth blocks under the architrave legs, chamfered on top.
    for (const double x0 : {0.0, kDoorW - w}) {
        const std::vector<dvec2> foot = rect(x0, 0.20, x0 + w, 0.37);  // (x, z)
        const Frame up{{0.0, 0.0, 0.0}, kX, kZ, kY};
        add_grid(a.part("plinth", "stone"),
                 loft(up, {foot, foot, inset(foot, 0.015)}, {kDoorSill, 0.62, 0.64}, {true, true, true, true}));
    }

    // Wooden door frame, a transom on the springing line, the fanlight.
    const double in = 0.08, left = cx - r + in, right = cx + r - in;
    add_grid(a.part("door_frame", "wood"),
             sweep(arched_path(cx, kDoorSill, ys, r, kDoorArch, false), kZ, casing_profile(in, 0.0, 0.12), true));
    bar(a.part("transom", "wood"), {left - 0.005, ys - 0.04, 0.0}, {right + 0.005, ys - 0.04, 0.0}, kZ,
        bar_profile(0.04, 0.0, 0.11));
    const double fan_r = r - in, hub = 0.15;
    Profile fan;
    fan.to(cx - fan_r - 0.005, ys - 0.01).to(cx + fan_r + 0.005, ys - 0.01).to(cx + fan_r + 0.005, ys, false);
    fan.arc({cx, ys}, {fan_r + 0.005, fan_r + 0.005}, 0.0, kPi, kDoorArch, true);
    add_grid(a.part("fanlight_glass", "glass"), prism(kFrontFrame, fan, 0.04, 0.048));
    const Profile fb = bar_profile(0.01, 0.03, 0.06);
    Path hub_path;
    for (int k = 0; k <= 8; ++k) {
        const double t = kPi - kPi * k / 8;
        hub_path.to({cx + hub * std::cos(t), ys + hub * std::sin(t), 0.0}, false);
    }
    add_grid(a.part("fanlight_bars", "metal"), sweep(hub_path, kZ, fb, true));
    for (int k = 1; k <= 5; ++k) {
        const double t = kPi * k / 6;
        const dvec3 dir{std::cos(t), std::sin(t), 0.0}, c{cx, ys, 0.0};
        bar(a.part("fanlight_bars", "metal"), c + (hub - 0.005) * dir, c + (fan_r + 0.01) * dir, kZ, fb);
    }

    // Two leaves with two raised panels each, and knobs at the meeting stiles.
    const double leaf_top = ys - 0.08, face = 0.07;
    for (int side = 0; side < 2; ++side) {
        const double x0 = side == 0 ? left : cx + 0.002, x1 = side == 0 ? cx - 0.002 : right;
        const std::string group = side == 0 ? "leaf_left" : "leaf_right";
        add_grid(a.part(group, "wood"), box({x0, kDoorSill, 0.01}, {x1, leaf_top, face}));
        const double px0 = x0 + 0.12, px1 = x1 - 0.12, y0 = kDoorSill + 0.20;
        panel(a.part(group, "wood"), px0, y0, px1, y0 + 0.55, face);
        panel(a.part(group, "wood"), px0, y0 + 0.72, px1, leaf_top - 0.16, face);
        knob(a.part("handles", "metal"), side == 0 ? x1 - 0.07 : x0 + 0.07, 1.25, face);
    }

    // Two steps across the bay; the upper one runs back under the door.
    add_grid(a.part("steps", "stone"), prism(kSideFrame, step_profile(0.0, 0.15, 0.95), 0.0, kDoorW));
    add_grid(a.part("steps", "stone"), prism(kSideFrame, step_profile(0.15, kDoorSill, 0.60), 0.0, kDoorW));
    return a;
}


// ------------------------------------------------------------------ cornice

Asset make_cornice()
{
    Asset a{"cornice", "2 m cornice segment: bed moulding, dentils, modillions, corona and cyma recta", {}};
    const double L = 2.0;
    Profile p;  // (z, y)
    p.to(0.0, 0.0).to(0.03, 0.0).to(0.03, 0.04, false);
    p.arc({0.03, 0.09}, {0.05, 0.05}, -0.5 * kPi, 0.0, 2, true);  // ovolo bed moulding
    p.to(0.08, 0.15).to(0.38, 0.15).to(0.38, 0.30).to(0.39, 0.30).to(0.39, 0.32);
    p.curve([](double t) { return dvec2{0.39 + 0.06 * ease(t), 0.32 + 0.14 * t}; }, 4, true);  // cyma recta
    p.to(0.45, 0.50).to(0.0, 0.50);
    add_grid(a.part("profile", "stone"), prism(kSideFrame, p, 0.0, L));

    // Modillions under the corona soffit, dentils between them.
    Profile m;
    m.to(0.075, 0.155).to(0.36, 0.155).to(0.36, 0.125);
    m.curve([](double t) { return dvec2{0.36 - 0.24 * t, 0.125 - 0.035 * ease(t)}; }, 6, true);
    m.to(0.075, 0.09);
    const std::vector<double> modillions{0.5, 1.5};
    for (const double x : modillions) add_grid(a.part("modillions", "stone"), prism(kSideFrame, m, x - 0.04, x + 0.04));
    for (int k = 0; k < 20; ++k) {
        const double x = 0.05 + 0.10 * k;
        bool clear = true;
        for (const double mx : modillions) clear = clear && std::abs(x - mx) > 0.08;
        if (clear) add_grid(a.part("dentils", "stone"), box({x - 0.03, 0.09, 0.075}, {x + 0.03, 0.155, 0.14}));
    }
    return a;
}

// ------------------------------------------------------------------ chimney

Asset make_chimney()
{
    Asset a{"chimney", "brick chimney stack with corbelled courses, stone cap and two pots", {}};
    const Frame up{{0.0, 0.0, 0.0}, kX, kZ, kY};  // outline in (x, z), height along y
    const std::vector<dvec2> shaft = rect(0.07, 0.07, 0.83, 0.48);
    const std::vector<dvec2> c1 = inset(shaft, -0.04), c2 = inset(shaft, -0.07);
    add_grid(a.part("stack", "brick"), loft(up, {shaft, shaft, c1, c1, c2, c2}, {0.0, 1.40, 1.40, 1.48, 1.48, 1.56},
                                            {true, true, true, true}));
    const std::vector<dvec2> cap = inset(shaft, -0.05);
    add_grid(a.part("cap", "stone"), loft(up, {cap, cap, inset(cap, 0.03)}, {1.555, 1.60, 1.63}, {true, true, true, true}));

    Profile pot;
    pot.to(0.09, 0.0).to(0.09, 0.04).to(0.07, 0.07, false).to(0.065, 0.22, false).to(0.075, 0.30);
    pot.to(0.085, 0.31).to(0.085, 0.35).to(0.06, 0.35).to(0.06, 0.30);
    for (const double x : {0.27, 0.63}) add_grid(a.part("pots", "terracotta"), lathe({x, 1.625, 0.275}, kY, kX, pot, 12));
    return a;
}

Asset make_townhouse_window()
{
    Asset a{"townhouse_window", "arched sash window with fanlight in its moulded architrave, keystone and spandrels "
                                "(the house's window.obj and window_frame.obj in one bay)",
            {}};
    for (const Asset& part_of : {make_window_frame(), make_window()})
        for (const Part& p : part_of.parts) a.parts.push_back(p);
    return a;
}

Asset make_townhouse_door()
{
    Asset a = make_door();
    a.name = "townhouse_door";
    return a;
}

// ------------------------------------------------------------------ city helpers

/// Rectangle (closed) or U (open at the bottom) around an opening at z = 0, run
/// clockwise seen from +z: up the left jamb, across the head, down the right jamb.
/// Its left normal about +z points away from the opening.
Path opening_path(double x0, double y0, double x1, double y1, bool closed, double leg_y0)
{
    Path path;
    path.closed = closed;
    path.to({x0, closed ? y0 : leg_y0, 0.0}, true).to({x0, y1, 0.0}, true).to({x1, y1, 0.0}, true);
    path.to({x1, closed ? y0 : leg_y0, 0.0}, true);
    return path;
}

/// A flat band around an opening: a = 0 .. w away from the opening edge, depth from
/// the back (b = 0) to `proud` in front of the wall plane zw, chamfered at the front.
Profile band_profile(double w, double zw, double proud, double chamfer)
{
    Profile p;
    p.to(0.0, 0.0).to(w, 0.0).to(w, zw).to(w, zw + proud - chamfer).to(w - chamfer, zw + proud).to(0.0, zw + proud);
    return p;
}

/// A sash or leaf frame inside a light: a <= 0 into the light, depth b0 .. b1.
Profile stile_profile(double width, double b0, double b1)
{
    Profile p;
    p.to(0.005, b0).to(0.005, b1).to(-width + 0.01, b1).to(-width, b1 - 0.01).to(-width, b0);
    return p;
}

/// A round bar (handrail, pipe) of radius r: a closed polygon of `n` points.
Profile round_profile(double r, int n)
{
    Profile p;
    for (int k = 0; k < n; ++k) {
        const double t = 2.0 * kPi * (k + 0.5) / n;
        p.to(r * std::cos(t), r * std::sin(t), false);
    }
    return p;
}

/// A cylinder of radius r from `base` along `axis` for `length`, `segments` around.
void rod(Part& part, dvec3 base, dvec3 axis, double r, double length, int segments)
{
    Profile p;
    p.to(r, 0.0).to(r, length);
    add_grid(part, lathe(base, axis, std::abs(axis.y) > 0.9 ? kX : kY, p, segments));
}

/// A lever handle on a rose: a small disc on the face at z and a bar pointing down.
void lever(Part& part, double x, double y, double z)
{
    Profile rose;
    rose.to(0.025, 0.0).to(0.025, 0.012, false).to(0.012, 0.02);
    add_grid(part, lathe({x, y, z}, kZ, kX, rose, 8));
    add_grid(part, box({x - 0.008, y - 0.11, z + 0.012}, {x + 0.008, y + 0.01, z + 0.032}));
}

/// Up frame: outline in (x, z), height along y.
const Frame kUpFrame{{0.0, 0.0, 0.0}, kX, kZ, kY};

/// A slab: outline (x, z) from y0 to y1 with a chamfered top edge.
void slab(Part& part, const std::vector<dvec2>& outline, double y0, double y1, double chamfer)
{
    add_grid(part, loft(kUpFrame, {outline, outline, inset(outline, chamfer)}, {y0, y1 - chamfer, y1},
                        std::vector<bool>(outline.size(), true)));
}

// ------------------------------------------------------------------ casement window

// 1.40 x 1.60 x 0.22 m: a rendered surround, a two-light casement with a top light,
// lever handles and a stone sill. The wall plane lies 0.15 in front of the back.
Asset make_casement_window()
{
    Asset a{"casement_window", "two-light casement with top light, rendered surround, lever handles, stone sill", {}};
    const double W = 1.40, wall = 0.15, ox0 = 0.10, ox1 = W - 0.10, oy0 = 0.14, oy1 = 1.50, ty = 1.12;
    add_grid(a.part("surround", "render"),
             sweep(opening_path(ox0, oy0, ox1, oy1, false, 0.04), kZ, band_profile(0.10, wall, 0.03, 0.012), true));
    add_grid(a.part("frame", "paint"), sweep(opening_path(ox0, oy0, ox1, oy1, true, 0.0), kZ, casing_profile(0.06, 0.02, 0.09), true));
    const Profile rail = bar_profile(0.03, 0.03, 0.085);
    bar(a.part("frame", "paint"), {ox0 + 0.05, ty, 0.0}, {ox1 - 0.05, ty, 0.0}, kZ, rail);
    bar(a.part("frame", "paint"), {W / 2, oy0 + 0.05, 0.0}, {W / 2, ty - 0.025, 0.0}, kZ, rail);

    // Two opening sashes with their handles at the meeting stiles.
    const double ly0 = oy0 + 0.06, ly1 = ty - 0.03;
    for (int side = 0; side < 2; ++side) {
        const double lx0 = side == 0 ? ox0 + 0.06 : W / 2 + 0.03, lx1 = side == 0 ? W / 2 - 0.03 : ox1 - 0.06;
        add_grid(a.part("sash", "paint"), sweep(opening_path(lx0, ly0, lx1, ly1, true, 0.0), kZ,
                                                stile_profile(0.05, 0.035, 0.08), true));
        add_grid(a.part("glass", "glass"), box({lx0 - 0.005, ly0 - 0.005, 0.052}, {lx1 + 0.005, ly1 + 0.005, 0.058}));
        lever(a.part("handles", "metal"), side == 0 ? lx1 - 0.025 : lx0 + 0.025, 0.66, 0.08);
    }
    add_grid(a.part("glass", "glass"), box({ox0 + 0.04, ty + 0.025, 0.052}, {ox1 - 0.04, oy1 - 0.04, 0.058}));

    Profile sill;  // (z, y)
    sill.to(0.0, 0.0).to(0.0, 0.14).to(0.15, 0.14).to(0.205, 0.125).to(0.22, 0.11).to(0.22, 0.02);
    sill.to(0.205, 0.02).to(0.205, 0.0);
    add_grid(a.part("sill", "stone"), prism(kSideFrame, sill, 0.0, W));
    return a;
}

// ------------------------------------------------------------------ sash window

// 1.30 x 2.10 x 0.30 m: a classic double-hung sash window, moulded architrave, hood
// moulding with a keystone, stone sill. The wall plane lies 0.20 in front of the back.
Asset make_sash_window()
{
    Asset a{"sash_window", "double-hung sash window, moulded architrave, hood moulding, keystone, stone sill", {}};
    const double W = 1.30, wall = 0.20, ox0 = 0.15, ox1 = W - 0.15, oy0 = 0.10, oy1 = 1.80, meet = 0.95;
    add_grid(a.part("architrave", "stone"),
             sweep(opening_path(ox0, oy0, ox1, oy1, false, 0.06), kZ, architrave_profile(0.15, wall, 0.06), true));

    Profile hood;  // (z, y): a small cornice over the architrave
    hood.to(0.0, 1.95).to(0.25, 1.95).to(0.25, 1.985).to(0.275, 2.0, false);
    hood.curve([](double t) { return dvec2{0.275 + 0.025 * t, 2.0 + 0.06 * ease(t)}; }, 3, true);
    hood.to(0.30, 2.10).to(0.0, 2.10);
    add_grid(a.part("hood", "stone"), prism(kSideFrame, hood, 0.0, W));
    const std::vector<dvec2> wedge{{W / 2 - 0.05, 1.74}, {W / 2 + 0.05, 1.74}, {W / 2 + 0.07, 1.95}, {W / 2 - 0.07, 1.95}};
    add_grid(a.part("keystone", "stone"),
             loft(kFrontFrame, {wedge, wedge, inset(wedge, 0.012)}, {0.16, 0.27, 0.28}, {true, true, true, true}));

    // Sill: weathered top, bullnose and drip, 0.30 deep, across the whole bay.
    Profile sill;
    sill.to(0.0, 0.0).to(0.0, 0.10).to(0.13, 0.10).to(0.28, 0.085, false);
    sill.arc({0.28, 0.065}, {0.02, 0.02}, 0.5 * kPi, 0.0, 2, false);
    sill.to(0.30, 0.04).to(0.29, 0.03).to(0.265, 0.03).to(0.265, 0.015).to(0.25, 0.015).to(0.25, 0.0);
    add_grid(a.part("sill", "stone"), prism(kSideFrame, sill, 0.0, W));

    add_grid(a.part("casing", "paint"), sweep(opening_path(ox0, oy0, ox1, oy1, true, 0.0), kZ, casing_profile(0.06, 0.03, 0.11), true));
    const double in = 0.06, left = ox0 + in, right = ox1 - in, bottom = oy0 + in, top = oy1 - in;
    bar(a.part("sash", "paint"), {left - 0.005, meet, 0.0}, {right + 0.005, meet, 0.0}, kZ, bar_profile(0.025, 0.04, 0.095));
    const Profile gb = bar_profile(0.012, 0.05, 0.08);
    for (const auto& [y0, y1] : {std::pair{bottom, meet - 0.02}, std::pair{meet + 0.02, top}}) {
        bar(a.part("glazing_bars", "paint"), {W / 2, y0 - 0.005, 0.0}, {W / 2, y1 + 0.005, 0.0}, kZ, gb);
        bar(a.part("glazing_bars", "paint"), {left - 0.005, (y0 + y1) / 2, 0.0}, {right + 0.005, (y0 + y1) / 2, 0.0}, kZ, gb);
        add_grid(a.part("glass", "glass"), box({left - 0.005, y0 - 0.005, 0.062}, {right + 0.005, y1 + 0.005, 0.068}));
    }
    return a;
}

// ------------------------------------------------------------------ curtain wall panel

// 3.00 x 3.60 x 0.30 m: one storey-high module of a stick curtain wall: half mullions
// at both edges (two neighbouring modules make one mullion), a centre mullion,
// transoms, a spandrel panel, vision glass, a dark interior behind and a sunshade fin.
// It stands on the facade plane (its back at z = 0).
Asset make_curtain_panel()
{
    Asset a{"curtain_panel", "storey-high curtain wall module: mullions with pressure caps, transoms, spandrel, "
                             "vision glass, sunshade fin",
            {}};
    const double W = 3.00, H = 3.60, sy = 0.95;
    add_grid(a.part("interior", "interior"), box({0.0, 0.0, 0.0}, {W, H, 0.02}));
    add_grid(a.part("spandrel", "spandrel"), box({0.03, 0.03, 0.10}, {W - 0.03, sy, 0.13}));
    add_grid(a.part("glass", "glass"), box({0.03, sy, 0.11}, {W / 2 - 0.03, H - 0.03, 0.125}));
    add_grid(a.part("glass", "glass"), box({W / 2 + 0.03, sy, 0.11}, {W - 0.03, H - 0.03, 0.125}));

    // Mullion section (a across, b depth): box section with a wider pressure cap. lo/hi
    // cut it to a half section at the module edges.
    auto section = [](double lo, double hi) {
        const double pts[][2] = {{-0.02, 0.02}, {0.02, 0.02}, {0.02, 0.12}, {0.032, 0.13}, {0.032, 0.19},
                                 {0.024, 0.215}, {-0.024, 0.215}, {-0.032, 0.19}, {-0.032, 0.13}, {-0.02, 0.12}};
        std::vector<dvec2> q;
        for (const auto& v : pts) q.push_back({std::clamp(v[0], lo, hi), v[1]});
        // Clamping leaves repeated and collinear points on the cut: drop them.
        for (bool changed = true; changed;) {
            changed = false;
            for (std::size_t k = 0; k < q.size() && q.size() > 3; ++k) {
                const dvec2 prev = q[(k + q.size() - 1) % q.size()], next = q[(k + 1) % q.size()];
                if (std::abs(cross2(q[k] - prev, next - q[k])) < 1e-12) {
                    q.erase(q.begin() + std::ptrdiff_t(k));
                    changed = true;
                    break;
                }
            }
        }
        Profile p;
        for (const dvec2& v : q) p.to(v.x, v.y);
        return p;
    };
    // Vertical bars run up (+y): a = -x. Horizontal bars run along +x: a = +y.
    bar(a.part("mullions", "aluminium"), {0.0, 0.0, 0.0}, {0.0, H, 0.0}, kZ, section(-0.032, 0.0));
    bar(a.part("mullions", "aluminium"), {W / 2, 0.0, 0.0}, {W / 2, H, 0.0}, kZ, section(-1.0, 1.0));
    bar(a.part("mullions", "aluminium"), {W, 0.0, 0.0}, {W, H, 0.0}, kZ, section(0.0, 0.032));
    bar(a.part("transoms", "aluminium"), {0.03, 0.0, 0.0}, {W - 0.03, 0.0, 0.0}, kZ, section(0.0, 0.032));
    bar(a.part("transoms", "aluminium"), {0.03, sy, 0.0}, {W - 0.03, sy, 0.0}, kZ, section(-1.0, 1.0));
    bar(a.part("transoms", "aluminium"), {0.03, H, 0.0}, {W - 0.03, H, 0.0}, kZ, section(-0.032, 0.0));

    Profile fin;  // (z, y): a lens-shaped blade on the transom line above the head
    fin.to(0.20, 3.02).to(0.25, 3.005, false).to(0.30, 3.0).to(0.30, 3.02).to(0.25, 3.035, false).to(0.20, 3.04);
    add_grid(a.part("fin", "aluminium"), prism(kSideFrame, fin, 0.05, W - 0.05));
    return a;
}

// ------------------------------------------------------------------ balcony

// 2.80 x 1.25 x 1.30 m: a concrete slab (its top 0.20 above the base) with a glass
// balustrade held by clamps between steel posts, and a round handrail. Its back stands
// on the facade plane.
Asset make_glass_balcony()
{
    Asset a{"glass_balcony", "concrete slab, glass balustrade in clamps, steel posts and handrail", {}};
    const double W = 2.80, D = 1.30, top = 0.20, rail_y = 1.222, r = 0.025;
    slab(a.part("slab", "concrete"), rect(0.0, 0.0, W, D), 0.0, top, 0.02);

    const double xl = 0.06, xr = W - 0.06, zb = 0.06, zf = D - 0.06;
    Path u;
    u.to({xl, rail_y, 0.0}, true).to({xl, rail_y, zf}, true).to({xr, rail_y, zf}, true).to({xr, rail_y, 0.0}, true);
    add_grid(a.part("handrail", "metal"), sweep(u, kY, round_profile(0.028, 10), true));
    for (const dvec2 c : {dvec2{xl, zb}, dvec2{xr, zb}, dvec2{xl, zf}, dvec2{xr, zf}})
        rod(a.part("posts", "metal"), {c.x, top - 0.005, c.y}, kY, r, rail_y - top, 10);

    const double g0 = top + 0.06, g1 = rail_y - 0.08;
    add_grid(a.part("glass", "glass"), box({xl + 0.04, g0, zf - 0.008}, {xr - 0.04, g1, zf + 0.004}));
    add_grid(a.part("glass", "glass"), box({xl - 0.008, g0, zb + 0.04}, {xl + 0.004, g1, zf - 0.04}));
    add_grid(a.part("glass", "glass"), box({xr - 0.004, g0, zb + 0.04}, {xr + 0.008, g1, zf - 0.04}));
    for (const double y : {g0 + 0.06, g1 - 0.06}) {
        for (const double x : {xl + 0.5, xr - 0.5})
            add_grid(a.part("clamps", "metal"), box({x - 0.03, y - 0.025, zf - 0.018}, {x + 0.03, y + 0.025, zf + 0.014}));
        for (const double x : {xl, xr})
            add_grid(a.part("clamps", "metal"), box({x - 0.018, y - 0.025, D / 2 - 0.03}, {x + 0.018, y + 0.025, D / 2 + 0.03}));
    }
    return a;
}

// ------------------------------------------------------------------ entrance door

// 1.80 x 3.00 x 0.55 m: a glazed double door in a steel frame with a transom light,
// pull handles, a stone surround, a canopy and a step. The wall plane lies 0.25 in
// front of the back; the threshold (top of the step) is 0.15 above the base.
Asset make_entrance_door()
{
    Asset a{"entrance_door", "glazed double door, transom light, pull handles, stone surround, canopy, step", {}};
    const double W = 1.80, wall = 0.25, ox0 = 0.15, ox1 = W - 0.15, sill = 0.15, oy1 = 2.80, ty = 2.35;
    add_grid(a.part("surround", "stone"),
             sweep(opening_path(ox0, sill, ox1, oy1, false, 0.0), kZ, band_profile(0.15, wall, 0.04, 0.015), true));
    add_grid(a.part("frame", "metal"), sweep(opening_path(ox0, sill, ox1, oy1, false, sill), kZ,
                                              casing_profile(0.05, 0.0, 0.10), true));
    bar(a.part("frame", "metal"), {ox0 + 0.045, ty, 0.0}, {ox1 - 0.045, ty, 0.0}, kZ, bar_profile(0.03, 0.0, 0.10));
    add_grid(a.part("glass", "glass"), box({ox0 + 0.04, ty + 0.02, 0.045}, {ox1 - 0.04, oy1 - 0.04, 0.052}));

    const double cx = W / 2, l0 = sill + 0.005, l1 = ty - 0.035;
    for (int side = 0; side < 2; ++side) {
        const double x0 = side == 0 ? ox0 + 0.05 : cx + 0.003, x1 = side == 0 ? cx - 0.003 : ox1 - 0.05;
        add_grid(a.part("leaves", "metal"), sweep(opening_path(x0, l0, x1, l1, true, 0.0), kZ,
                                                   stile_profile(0.07, 0.02, 0.075), true));
        add_grid(a.part("glass", "glass"), box({x0 - 0.005, l0 - 0.005, 0.044}, {x1 + 0.005, l1 + 0.005, 0.051}));
        const double hx = side == 0 ? x1 - 0.06 : x0 + 0.06;
        rod(a.part("handles", "aluminium"), {hx, 0.85, 0.125}, kY, 0.014, 0.65, 10);
        for (const double y : {0.95, 1.40})
            add_grid(a.part("handles", "aluminium"), box({hx - 0.008, y - 0.008, 0.07}, {hx + 0.008, y + 0.008, 0.126}));
    }
    slab(a.part("canopy", "concrete"), rect(0.0, 0.0, W, 0.55), 2.90, 3.00, 0.015);
    slab(a.part("step", "stone"), rect(0.10, 0.0, W - 0.10, 0.55), 0.0, sill, 0.01);
    return a;
}

// ------------------------------------------------------------------ shop front

// 4.50 x 4.00 x 1.20 m: pilasters, a stall riser, a display window with mullions, a
// glazed door at the right, a fascia for the sign and a canvas awning with a
// scalloped valance. The wall plane lies 0.30 in front of the back.
Asset make_shopfront()
{
    Asset a{"shopfront", "pilasters, stall riser, display window, glazed door, fascia, awning with valance", {}};
    const double W = 4.50, wall = 0.30, px = 0.30, top = 3.25, dx0 = 3.30, dx1 = W - px;

    for (const double x0 : {0.0, W - px}) {
        const double x1 = x0 + px;
        const std::vector<dvec2> base = rect(x0, 0.0, x1, wall + 0.10), shaft = inset(base, 0.03);
        add_grid(a.part("pilasters", "stone"), loft(kUpFrame, {base, base, shaft, shaft, base, base},
                                                    {0.0, 0.30, 0.32, 3.10, 3.12, 3.30}, {true, true, true, true}));
    }
    Profile fascia;  // (z, y): board with a moulded cornice
    fascia.to(0.0, top).to(wall + 0.06, top).to(wall + 0.06, 3.80).to(wall + 0.10, 3.84).to(wall + 0.10, 3.90);
    fascia.to(wall + 0.15, 3.95).to(wall + 0.15, 4.00).to(0.0, 4.00);
    add_grid(a.part("fascia", "paint_dark"), prism(kSideFrame, fascia, 0.0, W));

    Profile riser;  // (z, y): stall riser with a sloped sill
    riser.to(0.0, 0.0).to(wall, 0.0).to(wall, 0.50).to(wall + 0.04, 0.52).to(wall + 0.04, 0.56).to(0.0, 0.60);
    add_grid(a.part("riser", "tile"), prism(kSideFrame, riser, px - 0.01, dx0 - 0.04));

    // Display window.
    const double wx0 = px, wx1 = dx0 - 0.05, wy0 = 0.58, wy1 = top - 0.02, ty = 2.55;
    add_grid(a.part("frame", "paint_dark"), sweep(opening_path(wx0, wy0, wx1, wy1, true, 0.0), kZ,
                                                   casing_profile(0.07, 0.10, 0.22), true));
    const Profile mull = bar_profile(0.035, 0.12, 0.21);
    for (const double x : {wx0 + (wx1 - wx0) / 3, wx0 + 2 * (wx1 - wx0) / 3})
        bar(a.part("frame", "paint_dark"), {x, wy0 + 0.06, 0.0}, {x, wy1 - 0.06, 0.0}, kZ, mull);
    bar(a.part("frame", "paint_dark"), {wx0 + 0.06, ty, 0.0}, {wx1 - 0.06, ty, 0.0}, kZ, mull);
    add_grid(a.part("glass", "glass"), box({wx0 + 0.05, wy0 + 0.05, 0.15}, {wx1 - 0.05, wy1 - 0.05, 0.16}));

    // Door.
    add_grid(a.part("door", "paint_dark"), sweep(opening_path(dx0, 0.0, dx1, top - 0.02, false, 0.0), kZ,
                                                  casing_profile(0.06, 0.10, 0.22), true));
    bar(a.part("door", "paint_dark"), {dx0 + 0.05, ty, 0.0}, {dx1 - 0.05, ty, 0.0}, kZ, mull);
    add_grid(a.part("door", "paint_dark"), sweep(opening_path(dx0 + 0.06, 0.02, dx1 - 0.06, ty - 0.04, true, 0.0), kZ,
                                                  stile_profile(0.09, 0.11, 0.17), true));
    add_grid(a.part("glass", "glass"), box({dx0 + 0.05, 0.05, 0.13}, {dx1 - 0.05, wy1 - 0.05, 0.14}));
    rod(a.part("handles", "aluminium"), {dx0 + 0.16, 0.85, 0.22}, kY, 0.014, 0.5, 8);

    // Awning: canvas from the wall under the fascia out to z = 1.2, arms, valance.
    Profile canvas;  // (z, y)
    canvas.to(wall, top - 0.03).to(wall, top + 0.03);
    canvas.curve([&](double t) { return dvec2{wall + (1.20 - wall) * t, top + 0.03 - 0.50 * t + 0.06 * std::sin(kPi * t)}; }, 4,
                 true);
    canvas.to(1.20, top - 0.49);
    canvas.curve([&](double t) { return dvec2{1.20 - (1.20 - wall) * t, top - 0.49 + 0.46 * t + 0.06 * std::sin(kPi * t)}; }, 3,
                 true);
    canvas.q.pop_back();
    canvas.hard.pop_back();
    add_grid(a.part("awning", "canvas"), prism(kSideFrame, canvas, 0.20, W - 0.20));
    const int scallops = 8;
    for (int k = 0; k < scallops; ++k) {
        const double x0 = 0.20 + (W - 0.40) * k / scallops, x1 = 0.20 + (W - 0.40) * (k + 1) / scallops;
        Profile s;  // (x, y) in the front frame, extruded in z
        s.to(x0, top - 0.47).to(x1, top - 0.47).to(x1, top - 0.62, false);
        s.arc({(x0 + x1) / 2, top - 0.62}, {(x1 - x0) / 2, 0.10}, 0.0, -kPi, 4, true);
        add_grid(a.part("awning", "canvas"), prism(kFrontFrame, s, 1.185, 1.195));
    }
    for (const double x : {0.35, W - 0.35})
        bar(a.part("arms", "metal"), {x, 2.45, wall}, {x, top - 0.46, 1.17}, kX, round_profile(0.015, 6));
    return a;
}

// ------------------------------------------------------------------ rooftop unit

// 2.40 x 1.50 x 1.60 m: an air-handling unit: a housing with louvres on its front and a
// fan shroud with a grille on top.
Asset make_roof_unit()
{
    Asset a{"roof_unit", "rooftop air-handling unit: housing, front louvres, fan shroud with grille", {}};
    const double W = 2.40, D = 1.60, h = 1.10;
    slab(a.part("housing", "aluminium"), rect(0.0, 0.0, W, D), 0.0, h + 0.05, 0.05);
    Profile shroud;  // (r, y)
    shroud.to(0.50, 0.0).to(0.52, 0.30, false).to(0.56, 0.33).to(0.56, 0.35).to(0.47, 0.35).to(0.47, 0.05);
    add_grid(a.part("fan", "aluminium"), lathe({W / 2, h, D / 2}, kY, kX, shroud, 16));
    for (int k = -2; k <= 2; ++k) {
        const double x = W / 2 + 0.18 * k;
        bar(a.part("fan", "metal"), {x, h + 0.34, D / 2 - 0.52}, {x, h + 0.34, D / 2 + 0.52}, kY, round_profile(0.01, 4));
    }
    for (int k = 0; k < 6; ++k) {
        Profile slat;  // (z, y)
        const double y = 0.20 + 0.13 * k;
        slat.to(D - 0.01, y).to(D, y).to(D, y + 0.02).to(D - 0.01, y + 0.1);
        add_grid(a.part("louvres", "metal"), prism(kSideFrame, slat, 0.25, W - 0.25));
    }
    return a;
}
// ------------------------------------------------------------------ writing

std::string num(double v)
{
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.5f", v);
    std::string s(buf);
    if (s == "-0.00000") s = "0.00000";
    return s;
}

/// Insertion-ordered set of OBJ attribute lines; indices are 1-based.
class LineIndex {
public:
    int get(const std::string& line)
    {
        const auto [it, inserted] = index_.emplace(line, int(lines_.size()) + 1);
        if (inserted) lines_.push_back(line);
        return it->second;
    }
    const std::vector<std::string>& lines() const { return lines_; }

private:
    std::map<std::string, int> index_;
    std::vector<std::string> lines_;
};

/// Every directed edge of a closed surface has a partner running the other way.
/// Returns the number of unpaired directed edges.
std::size_t unpaired_edges(const std::vector<std::array<int, 3>>& faces)
{
    std::map<std::pair<int, int>, int> count;
    for (const auto& f : faces)
        for (int k = 0; k < 3; ++k) ++count[{f[k], f[(k + 1) % 3]}];
    std::size_t bad = 0;
    for (const auto& [edge, n] : count) {
        const auto back = count.find({edge.second, edge.first});
        if (back == count.end() || back->second != n) ++bad;
    }
    return bad;
}

struct Written {
    std::string text;
    std::size_t unpaired = 0;
};

Written obj_text(const Asset& asset)
{
    dvec3 lo(1e30);
    for (const Part& part : asset.parts)
        for (const Triangle& t : part.tris)
            for (const Corner& c : t) lo = glm::min(lo, c.p);
    // Each asset is designed with its minimum at the origin; a shift here would move it
    // against the other assets drawn in the same frame (window and frame, say).
    if (glm::length(lo) > 1e-9)
        std::fprintf(stderr, "gen_city_assets: warning: %s is shifted by (%g, %g, %g) to the origin\n", asset.name.c_str(),
                     -lo.x, -lo.y, -lo.z);

    LineIndex v, vt, vn;
    std::vector<std::vector<std::array<std::array<int, 3>, 3>>> faces;  // per part, per face: (v, vt, vn) x 3
    std::vector<std::array<int, 3>> by_position;
    for (const Part& part : asset.parts) {
        faces.emplace_back();
        for (const Triangle& t : part.tris) {
            std::array<std::array<int, 3>, 3> f;
            for (int k = 0; k < 3; ++k) {
                const dvec3 p = t[k].p - lo;
                f[k] = {v.get("v " + num(p.x) + " " + num(p.y) + " " + num(p.z)),
                        vt.get("vt " + num(t[k].uv.x) + " " + num(t[k].uv.y)),
                        vn.get("vn " + num(t[k].n.x) + " " + num(t[k].n.y) + " " + num(t[k].n.z))};
            }
            faces.back().push_back(f);
            by_position.push_back({f[0][0], f[1][0], f[2][0]});
        }
    }

    std::ostringstream out;
    out << "# " << asset.name << ".obj: " << asset.description << "\n";
    out << "# Generated by tools/gen_city_assets.cpp (proclod); regenerate instead of editing.\n";
    out << "# Metres, y up, front facing +z, bounding box minimum at the origin; "
        << asset.triangle_count() << " triangles.\n";
    out << "mtllib city.mtl\n";
    out << "o " << asset.name << "\n";
    for (const auto* index : {&v, &vt, &vn})
        for (const std::string& line : index->lines()) out << line << "\n";
    for (std::size_t p = 0; p < asset.parts.size(); ++p) {
        out << "g " << asset.parts[p].group << "\n";
        out << "usemtl " << asset.parts[p].material << "\n";
        for (const auto& f : faces[p]) {
            out << "f";
            for (const auto& c : f) out << " " << c[0] << "/" << c[1] << "/" << c[2];
            out << "\n";
        }
    }
    return {out.str(), unpaired_edges(by_position)};
}

const char* kMtl =
    "# city.mtl: materials of the city example's assets (tools/gen_city_assets.cpp).\n"
    "newmtl glass\nKa 0 0 0\nKd 0.30 0.40 0.46\nKs 0.9 0.9 0.9\nNs 200\nd 0.55\nillum 2\n\n"
    "newmtl paint\nKa 0 0 0\nKd 0.92 0.91 0.87\nKs 0.2 0.2 0.2\nNs 40\nd 1\nillum 2\n\n"
    "newmtl paint_dark\nKa 0 0 0\nKd 0.12 0.22 0.20\nKs 0.2 0.2 0.2\nNs 40\nd 1\nillum 2\n\n"
    "newmtl render\nKa 0 0 0\nKd 0.86 0.84 0.78\nKs 0.02 0.02 0.02\nNs 4\nd 1\nillum 2\n\n"
    "newmtl stone\nKa 0 0 0\nKd 0.80 0.76 0.67\nKs 0.05 0.05 0.05\nNs 8\nd 1\nillum 2\n\n"
    "newmtl concrete\nKa 0 0 0\nKd 0.62 0.62 0.60\nKs 0.03 0.03 0.03\nNs 6\nd 1\nillum 2\n\n"
    "newmtl metal\nKa 0 0 0\nKd 0.16 0.16 0.17\nKs 0.8 0.8 0.8\nNs 120\nd 1\nillum 2\n\n"
    "newmtl aluminium\nKa 0 0 0\nKd 0.70 0.72 0.74\nKs 0.8 0.8 0.8\nNs 120\nd 1\nillum 2\n\n"
    "newmtl spandrel\nKa 0 0 0\nKd 0.20 0.24 0.27\nKs 0.6 0.6 0.6\nNs 80\nd 1\nillum 2\n\n"
    "newmtl interior\nKa 0 0 0\nKd 0.10 0.10 0.11\nKs 0 0 0\nNs 1\nd 1\nillum 1\n\n"
    "newmtl tile\nKa 0 0 0\nKd 0.20 0.32 0.30\nKs 0.4 0.4 0.4\nNs 60\nd 1\nillum 2\n\n"
    "newmtl canvas\nKa 0 0 0\nKd 0.62 0.16 0.12\nKs 0.02 0.02 0.02\nNs 4\nd 1\nillum 2\n\n"
    "newmtl wood\nKa 0 0 0\nKd 0.36 0.21 0.12\nKs 0.1 0.1 0.1\nNs 20\nd 1\nillum 2\n\n"
    "newmtl brick\nKa 0 0 0\nKd 0.55 0.26 0.18\nKs 0.05 0.05 0.05\nNs 8\nd 1\nillum 2\n\n"
    "newmtl terracotta\nKa 0 0 0\nKd 0.70 0.38 0.22\nKs 0.05 0.05 0.05\nNs 8\nd 1\nillum 2\n";

bool write_text(const std::filesystem::path& path, const std::string& text)
{
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    if (!f) {
        std::fprintf(stderr, "gen_city_assets: cannot write %s\n", path.string().c_str());
        return false;
    }
    return true;
}

}  // namespace

int main(int argc, char** argv)
{
    if (argc != 2) {
        std::fprintf(stderr, "usage: gen_city_assets OUTDIR\n");
        return 2;
    }
    const std::filesystem::path dir(argv[1]);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
        std::fprintf(stderr, "gen_city_assets: cannot create %s: %s\n", dir.string().c_str(), ec.message().c_str());
        return 1;
    }
    const std::vector<Asset> assets{make_casement_window(), make_sash_window(),      make_curtain_panel(),
                                    make_glass_balcony(),   make_entrance_door(),    make_shopfront(),
                                    make_roof_unit(),       make_townhouse_window(), make_townhouse_door(),
                                    make_chimney(),         make_cornice()};
    bool ok = write_text(dir / "city.mtl", kMtl);
    for (const Asset& asset : assets) {
        const Written w = obj_text(asset);
        if (w.unpaired != 0) {
            std::fprintf(stderr, "gen_city_assets: %s is not closed (%zu unpaired edges)\n", asset.name.c_str(), w.unpaired);
            ok = false;
        }
        ok = write_text(dir / (asset.name + ".obj"), w.text) && ok;
        dvec3 lo(1e30), hi(-1e30);
        for (const Part& part : asset.parts)
            for (const Triangle& t : part.tris)
                for (const Corner& c : t) {
                    lo = glm::min(lo, c.p);
                    hi = glm::max(hi, c.p);
                }
        std::printf("%-20s %6zu triangles %8zu bytes  %.3f x %.3f x %.3f m\n", (asset.name + ".obj").c_str(),
                    asset.triangle_count(), w.text.size(), hi.x - lo.x, hi.y - lo.y, hi.z - lo.z);
    }
    return ok ? 0 : 1;
}
