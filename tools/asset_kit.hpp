// asset_kit: the modelling kit the asset generators share (tools/gen_*_assets.cpp
// and tools/gen_assets.cpp): mesh containers, profiles and paths, quad grids with
// crease-aware normals, ear-clipped caps, sweeps, lathes, lofts and prisms. See
// tools/gen_assets.cpp for the constructions and the references.
//
// Header-only, included by exactly one generator each; helpers a generator does
// not use are fine (hence the pragma).
#pragma once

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

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"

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

/// Closed rectangle in the plane y = const whose left normal (about +y) points outward.
Path rect_path_xz(double x0, double x1, double z0, double z1, double y)
{
    Path path;
    path.closed = true;
    path.to({x1, y, z1}, true).to({x0, y, z1}, true).to({x0, y, z0}, true).to({x1, y, z0}, true);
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

/// The OBJ text of `asset` (v/vt/vn de-duplicated in insertion order, one group
/// and usemtl per part), written by generator `tool` against material library `mtllib`.
Written obj_text(const Asset& asset, const char* tool, const char* mtllib)
{
    dvec3 lo(1e30);
    for (const Part& part : asset.parts)
        for (const Triangle& t : part.tris)
            for (const Corner& c : t) lo = glm::min(lo, c.p);
    // Each asset is designed (or moved there) with its minimum at the origin; a shift
    // here would move it against the other assets drawn in the same frame (window and
    // frame, say).
    if (glm::length(lo) > 1e-9)
        std::fprintf(stderr, "%s: warning: %s is shifted by (%g, %g, %g) to the origin\n", tool, asset.name.c_str(),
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
    out << "# Generated by tools/" << tool << ".cpp (proclod); regenerate instead of editing.\n";
    out << "# Metres, y up, front facing +z, bounding box minimum at the origin; "
        << asset.triangle_count() << " triangles.\n";
    out << "mtllib " << mtllib << "\n";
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

/// Size of the asset's bounding box.
dvec3 bounds_size(const Asset& asset)
{
    dvec3 lo(1e30), hi(-1e30);
    for (const Part& part : asset.parts)
        for (const Triangle& t : part.tris)
            for (const Corner& c : t) {
                lo = glm::min(lo, c.p);
                hi = glm::max(hi, c.p);
            }
    return hi - lo;
}

bool write_text(const char* tool, const std::filesystem::path& path, const std::string& text)
{
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    if (!f) {
        std::fprintf(stderr, "%s: cannot write %s\n", tool, path.string().c_str());
        return false;
    }
    return true;
}

/// The main of an asset generator `tool OUTDIR`: writes the material library
/// `mtl` as OUTDIR/`mtl_name` and each asset `make()` returns as
/// OUTDIR/<name>.obj, refusing assets that are not closed, and prints a line
/// per asset: its name padded to `name_width`, its triangles and bytes, and
/// its bounding box with `size_digits` decimals (none when negative).
/// Returns the exit code.
int write_asset_set(int argc, char** argv, const char* tool, const char* mtl_name, const char* mtl,
                    const std::function<std::vector<Asset>()>& make, int name_width, int size_digits)
{
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s OUTDIR\n", tool);
        return 2;
    }
    const std::filesystem::path dir(argv[1]);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
        std::fprintf(stderr, "%s: cannot create %s: %s\n", tool, dir.string().c_str(), ec.message().c_str());
        return 1;
    }
    const std::vector<Asset> assets = make();
    bool ok = write_text(tool, dir / mtl_name, mtl);
    for (const Asset& asset : assets) {
        const Written w = obj_text(asset, tool, mtl_name);
        if (w.unpaired != 0) {
            std::fprintf(stderr, "%s: %s is not closed (%zu unpaired edges)\n", tool, asset.name.c_str(), w.unpaired);
            ok = false;
        }
        ok = write_text(tool, dir / (asset.name + ".obj"), w.text) && ok;
        std::printf("%-*s %6zu triangles %8zu bytes", name_width, (asset.name + ".obj").c_str(), asset.triangle_count(),
                    w.text.size());
        if (size_digits >= 0) {
            const dvec3 size = bounds_size(asset);
            std::printf("  %.*f x %.*f x %.*f m", size_digits, size.x, size_digits, size.y, size_digits, size.z);
        }
        std::printf("\n");
    }
    return ok ? 0 : 1;
}

}  // namespace

#pragma GCC diagnostic pop
