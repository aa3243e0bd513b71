// Mesh clean-up and reshaping of polygon soups (see cleanup.hpp).
//
// Algorithms:
// - Convex decomposition: triangulation, then removal of inessential
//   diagonals (S. Hertel, K. Mehlhorn, "Fast triangulation of simple
//   polygons", FCT 1983).
// - Vertex reduction: Visvalingam and Whyatt, "Line generalisation by
//   repeated elimination of points", The Cartographic Journal 30(1), 1993.
#include "geometry/cleanup.hpp"

#include "geometry/boolean2d.hpp"
#include "geometry/polygon.hpp"
#include "geometry/uv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <queue>
#include <unordered_map>

namespace proclod::geometry {

namespace {

template <class F>
void for_each_loop(Face& f, F&& fn) {
    fn(f.outer);
    for (auto& h : f.holes) fn(h);
}

/// Gives `to` the coordinates of `from` when its vertex count no longer
/// matches them (vertices were dropped or moved).
void refit_uvs(const Face& from, Face& to) {
    if (from.uvs.empty()) return;
    carry_uvs(from, to);
}

bool convex_loop(const std::vector<vec3>& pts, const std::vector<std::uint32_t>& loop, const vec3& n) {
    const std::size_t m = loop.size();
    for (std::size_t i = 0; i < m; ++i) {
        const vec3& a = pts[loop[i]];
        const vec3& b = pts[loop[(i + 1) % m]];
        const vec3& c = pts[loop[(i + 2) % m]];
        const vec3 e1 = b - a, e2 = c - b;
        const double s = glm::dot(glm::cross(e1, e2), n);
        if (s < -1e-9 * glm::length(e1) * glm::length(e2)) return false;
    }
    return true;
}

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) { return (std::uint64_t(a) << 32) | b; }

struct CellKey {
    long long x, y, z;
    bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct CellHash {
    std::size_t operator()(const CellKey& k) const {
        // Unsigned: the products wrap instead of overflowing.
        return std::size_t(std::uint64_t(k.x) * 73856093ull ^ std::uint64_t(k.y) * 19349663ull ^
                           std::uint64_t(k.z) * 83492791ull);
    }
};

CellKey cell_of(const vec3& p, double cell) {
    // Clamped into long long's range (a coordinate far beyond the cell size
    // gives a far cell, never an overflowing conversion).
    const auto index = [cell](double c) {
        return (long long)std::clamp(std::floor(c / cell), -9.0e18, 9.0e18);
    };
    return {index(p.x), index(p.y), index(p.z)};
}

}  // namespace

std::vector<Face> convex_pieces(const Face& face, double max_diagonal) {
    const vec3 n = normal(face.outer);
    if (face.outer.size() < 3 || glm::length(n) < 0.5) return {face};
    std::vector<vec3> pts;
    std::vector<std::uint32_t> tri;
    triangulate(face, pts, tri);
    if (face.holes.empty()) {
        std::vector<std::uint32_t> all(face.outer.size());
        std::iota(all.begin(), all.end(), 0u);
        if (convex_loop(pts, all, n)) return {face};
    }
    if (tri.empty()) return {face};
    std::vector<std::vector<std::uint32_t>> pieces;
    std::vector<char> alive;
    std::unordered_map<std::uint64_t, std::uint32_t> owner;  // directed edge -> piece
    for (std::size_t t = 0; t + 2 < tri.size(); t += 3) {
        const std::uint32_t id = std::uint32_t(pieces.size());
        pieces.push_back({tri[t], tri[t + 1], tri[t + 2]});
        alive.push_back(1);
        for (int k = 0; k < 3; ++k) owner[edge_key(tri[t + k], tri[t + (k + 1) % 3])] = id;
    }
    // The diagonals: edges the triangulation shares between two triangles.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> diagonals;
    for (const auto& [key, piece] : owner) {
        const std::uint32_t a = std::uint32_t(key >> 32), b = std::uint32_t(key);
        if (a < b && owner.count(edge_key(b, a))) diagonals.emplace_back(a, b);
    }
    // Longest first: the first cuts left out are the long ones.
    std::sort(diagonals.begin(), diagonals.end(), [&](const auto& x, const auto& y) {
        const double lx = glm::length(pts[x.first] - pts[x.second]), ly = glm::length(pts[y.first] - pts[y.second]);
        return lx != ly ? lx > ly : x < y;
    });
    auto merged_loop = [&](std::uint32_t p, std::uint32_t q, std::uint32_t i, std::uint32_t j) {
        // p holds i -> j, q holds j -> i: p from j round to i, then q from after i to before j.
        const auto& lp = pieces[p];
        const auto& lq = pieces[q];
        std::vector<std::uint32_t> out;
        const std::size_t sp = std::size_t(std::find(lp.begin(), lp.end(), j) - lp.begin());
        for (std::size_t k = 0; k < lp.size(); ++k) out.push_back(lp[(sp + k) % lp.size()]);
        const std::size_t sq = std::size_t(std::find(lq.begin(), lq.end(), i) - lq.begin());
        for (std::size_t k = 1; k + 1 < lq.size(); ++k) out.push_back(lq[(sq + k) % lq.size()]);
        return out;
    };
    auto try_merge = [&](std::uint32_t i, std::uint32_t j, bool need_convex) {
        auto a = owner.find(edge_key(i, j)), b = owner.find(edge_key(j, i));
        if (a == owner.end() || b == owner.end()) return;
        const std::uint32_t p = a->second, q = b->second;
        if (p == q || !alive[p] || !alive[q]) return;
        std::vector<std::uint32_t> m = merged_loop(p, q, i, j);
        if (need_convex && !convex_loop(pts, m, n)) return;
        owner.erase(a);
        owner.erase(b);
        const std::uint32_t id = std::uint32_t(pieces.size());
        for (std::size_t k = 0; k < m.size(); ++k) {
            auto it = owner.find(edge_key(m[k], m[(k + 1) % m.size()]));
            if (it != owner.end()) it->second = id;
        }
        alive[p] = alive[q] = 0;
        pieces.push_back(std::move(m));
        alive.push_back(1);
    };
    for (const auto& [i, j] : diagonals)
        if (glm::length(pts[i] - pts[j]) > max_diagonal) try_merge(i, j, false);
    for (const auto& [i, j] : diagonals) try_merge(i, j, true);
    std::vector<Face> out;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
        if (!alive[k]) continue;
        Face f;
        for (std::uint32_t v : pieces[k]) f.outer.push_back(pts[v]);
        out.push_back(std::move(f));
    }
    // Pieces in the order of the outer loop: by their lowest vertex index.
    carry_uvs(face, out);
    return out;
}

void merge_vertices(PolyMesh& mesh, double dist) {
    const double cell = std::max(dist, 1e-12) * 2.0;
    std::unordered_map<CellKey, std::vector<vec3>, CellHash> reps;
    auto snap = [&](vec3& p) {
        const CellKey c = cell_of(p, cell);
        for (long long dx = -1; dx <= 1; ++dx)
            for (long long dy = -1; dy <= 1; ++dy)
                for (long long dz = -1; dz <= 1; ++dz) {
                    auto it = reps.find(CellKey{c.x + dx, c.y + dy, c.z + dz});
                    if (it == reps.end()) continue;
                    for (const vec3& r : it->second)
                        if (glm::length(r - p) <= dist) {
                            p = r;
                            return;
                        }
                }
        reps[c].push_back(p);
    };
    std::vector<Face> out;
    for (Face& f : mesh.faces) {
        const Face before = f;
        bool changed = false;
        for_each_loop(f, [&](std::vector<vec3>& l) {
            for (vec3& p : l) {
                const vec3 q = p;
                snap(p);
                changed = changed || p != q;
            }
            std::vector<vec3> kept;
            for (std::size_t i = 0; i < l.size(); ++i)
                if (kept.empty() || kept.back() != l[i]) kept.push_back(l[i]);
            while (kept.size() > 1 && kept.front() == kept.back()) kept.pop_back();
            changed = changed || kept.size() != l.size();
            l = std::move(kept);
        });
        if (f.outer.size() < 3) continue;
        f.holes.erase(std::remove_if(f.holes.begin(), f.holes.end(), [](const auto& h) { return h.size() < 3; }),
                      f.holes.end());
        if (changed) refit_uvs(before, f);
        out.push_back(std::move(f));
    }
    mesh.faces = std::move(out);
}

void remove_collinear(PolyMesh& mesh, double max_angle) {
    const double lim = std::max(max_angle, 1e-9);
    std::vector<Face> out;
    for (Face& f : mesh.faces) {
        const Face before = f;
        bool changed = false;
        for_each_loop(f, [&](std::vector<vec3>& l) {
            bool again = true;
            while (again && l.size() > 3) {
                again = false;
                for (std::size_t i = 0; i < l.size() && l.size() > 3; ++i) {
                    const vec3& a = l[(i + l.size() - 1) % l.size()];
                    const vec3& b = l[i];
                    const vec3& c = l[(i + 1) % l.size()];
                    const vec3 e1 = b - a, e2 = c - b;
                    const double l1 = glm::length(e1), l2 = glm::length(e2);
                    if (l1 <= 0 || l2 <= 0) continue;
                    const double cosang = glm::dot(e1, e2) / (l1 * l2);
                    const double ang = std::acos(std::clamp(cosang, -1.0, 1.0));
                    if (ang <= lim) {
                        l.erase(l.begin() + std::ptrdiff_t(i));
                        again = changed = true;
                        --i;
                    }
                }
            }
        });
        if (changed) refit_uvs(before, f);
        out.push_back(std::move(f));
    }
    mesh.faces = std::move(out);
}

void remove_duplicate_faces(PolyMesh& mesh, double max_area, double dist) {
    const double amin = std::max(max_area, 1e-12);
    const double tol = std::max(dist, 1e-9);
    const double cell = std::max(tol * 8.0, 1e-6);
    std::unordered_map<CellKey, std::vector<std::size_t>, CellHash> seen;
    auto same = [&](const Face& a, const Face& b) {
        if (a.outer.size() != b.outer.size() || a.holes.size() != b.holes.size()) return false;
        const std::size_t m = a.outer.size();
        for (std::size_t s = 0; s < m; ++s) {
            bool ok = true;
            for (std::size_t k = 0; k < m && ok; ++k) ok = glm::length(a.outer[k] - b.outer[(s + k) % m]) <= tol;
            if (ok) return true;
        }
        return false;
    };
    std::vector<Face> out;
    for (Face& f : mesh.faces) {
        if (area(f) <= amin) continue;
        vec3 c(0.0);
        for (const vec3& p : f.outer) c += p;
        c /= double(f.outer.size());
        auto& bucket = seen[cell_of(c, cell)];
        bool dup = false;
        for (std::size_t k : bucket) dup = dup || same(out[k], f);
        if (dup) continue;
        bucket.push_back(out.size());
        out.push_back(std::move(f));
    }
    mesh.faces = std::move(out);
}

void merge_coplanar(PolyMesh& mesh, double max_angle, double dist) {
    struct Group {
        vec3 n;
        double c;
        std::vector<std::size_t> faces;
    };
    const double cos_lim = std::cos(std::max(max_angle, 1e-9));
    std::vector<Group> groups;
    std::vector<int> group_of(mesh.faces.size(), -1);
    auto same_uvs = [](const Face& a, const Face& b) {
        if (a.uvs.size() != b.uvs.size()) return false;
        for (int k = 0; k < int(a.uvs.size()); ++k) {
            auto ma = fit_affine_uv(a, k), mb = fit_affine_uv(b, k);
            if (bool(ma) != bool(mb)) return false;
            if (!ma) continue;
            if (glm::length(ma->u - mb->u) > 1e-6 || glm::length(ma->v - mb->v) > 1e-6 ||
                std::fabs(ma->u0 - mb->u0) > 1e-6 || std::fabs(ma->v0 - mb->v0) > 1e-6)
                return false;
        }
        return true;
    };
    for (std::size_t i = 0; i < mesh.faces.size(); ++i) {
        const Face& f = mesh.faces[i];
        const vec3 n = normal(f.outer);
        if (glm::length(n) < 0.5) continue;
        const double c = glm::dot(n, f.outer[0]);
        int g = -1;
        for (std::size_t k = 0; k < groups.size() && g < 0; ++k)
            if (glm::dot(groups[k].n, n) >= cos_lim && std::fabs(groups[k].c - c) <= std::max(dist, 1e-9) &&
                same_uvs(mesh.faces[groups[k].faces[0]], f))
                g = int(k);
        if (g < 0) {
            groups.push_back(Group{n, c, {}});
            g = int(groups.size()) - 1;
        }
        groups[std::size_t(g)].faces.push_back(i);
        group_of[i] = g;
    }
    std::vector<Face> out;
    std::vector<char> done(groups.size(), 0);
    for (std::size_t i = 0; i < mesh.faces.size(); ++i) {
        const int g = group_of[i];
        if (g < 0 || groups[std::size_t(g)].faces.size() < 2) {
            out.push_back(mesh.faces[i]);
            continue;
        }
        if (done[std::size_t(g)]) continue;
        done[std::size_t(g)] = 1;
        const Group& gr = groups[std::size_t(g)];
        // In the group's plane: ex along the first face's first edge.
        const Face& first = mesh.faces[gr.faces[0]];
        vec3 ex = first.outer[1] - first.outer[0];
        ex -= gr.n * glm::dot(ex, gr.n);
        if (glm::length(ex) < 1e-12) ex = std::fabs(gr.n.x) < 0.9 ? glm::cross(gr.n, vec3(1, 0, 0)) : glm::cross(gr.n, vec3(0, 1, 0));
        ex = glm::normalize(ex);
        const vec3 ey = glm::cross(gr.n, ex);
        const vec3 o = first.outer[0];
        auto to2 = [&](const std::vector<vec3>& l) {
            Loop r;
            for (const vec3& p : l) r.emplace_back(glm::dot(p - o, ex), glm::dot(p - o, ey));
            return r;
        };
        std::vector<Polygon> polys;
        for (std::size_t k : gr.faces) {
            Polygon p;
            p.outer = to2(mesh.faces[k].outer);
            for (const auto& h : mesh.faces[k].holes) p.holes.push_back(to2(h));
            polys.push_back(std::move(p));
        }
        std::vector<Polygon> u = boolean(polys, {}, BoolOp::Union);
        if (u.size() >= gr.faces.size()) {
            for (std::size_t k : gr.faces) out.push_back(mesh.faces[k]);
            continue;
        }
        // The group's faces leave their place to the merged ones, at the first's.
        auto lift = [&](const Loop& l) {
            std::vector<vec3> r;
            for (const vec2& q : l) r.push_back(o + ex * q.x + ey * q.y);
            return r;
        };
        for (const Polygon& p : u) {
            Face f;
            f.outer = lift(p.outer);
            for (const Loop& h : p.holes) f.holes.push_back(lift(h));
            refit_uvs(first, f);
            out.push_back(std::move(f));
        }
        (void)dist;
    }
    // Faces of merged groups went out at their group's first face; the
    // others kept their place. Remove the duplicates that the loop above
    // skipped (nothing to do: each group was written once).
    mesh.faces = std::move(out);
}

void reduce_vertices(PolyMesh& mesh, double fraction) {
    const double frac = std::clamp(fraction, 0.0, 1.0);
    if (frac <= 0.0) return;
    for (Face& f : mesh.faces) {
        const Face before = f;
        bool changed = false;
        for_each_loop(f, [&](std::vector<vec3>& l) {
            const std::size_t n = l.size();
            if (n <= 3) return;
            const std::size_t drop = std::min(n - 3, std::size_t(std::llround(frac * double(n))));
            if (drop == 0) return;
            std::vector<std::size_t> prev(n), next(n);
            std::vector<int> version(n, 0);
            std::vector<char> gone(n, 0);
            for (std::size_t i = 0; i < n; ++i) {
                prev[i] = (i + n - 1) % n;
                next[i] = (i + 1) % n;
            }
            auto cost = [&](std::size_t i) { return glm::length(glm::cross(l[i] - l[prev[i]], l[next[i]] - l[i])); };
            using Item = std::tuple<double, std::size_t, int>;
            std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
            for (std::size_t i = 0; i < n; ++i) heap.emplace(cost(i), i, 0);
            std::size_t removed = 0;
            while (removed < drop && !heap.empty()) {
                auto [c, i, ver] = heap.top();
                heap.pop();
                if (gone[i] || ver != version[i]) continue;
                gone[i] = 1;
                ++removed;
                const std::size_t a = prev[i], b = next[i];
                next[a] = b;
                prev[b] = a;
                heap.emplace(cost(a), a, ++version[a]);
                heap.emplace(cost(b), b, ++version[b]);
            }
            std::vector<vec3> kept;
            for (std::size_t i = 0; i < n; ++i)
                if (!gone[i]) kept.push_back(l[i]);
            l = std::move(kept);
            changed = true;
        });
        if (changed) refit_uvs(before, f);
    }
}

void rectify(PolyMesh& mesh, double max_angle) {
    vec3 total(0.0);
    for (const Face& f : mesh.faces) total += twice_area_vector(f.outer);
    if (glm::length(total) <= 0.0) return;
    const vec3 a = glm::abs(total);
    const int w = a.y >= a.x && a.y >= a.z ? 1 : a.z >= a.x ? 2 : 0;
    const int u = w == 0 ? 1 : 0, v = w == 2 ? 1 : 2;
    // Vertex identity by position, so faces sharing a corner move it together.
    std::map<std::tuple<double, double, double>, std::size_t> ids;
    std::vector<vec3> pos;
    auto id_of = [&](const vec3& p) {
        auto [it, fresh] = ids.emplace(std::make_tuple(p.x, p.y, p.z), pos.size());
        if (fresh) pos.push_back(p);
        return it->second;
    };
    for (Face& f : mesh.faces)
        for_each_loop(f, [&](std::vector<vec3>& l) {
            for (const vec3& p : l) id_of(p);
        });
    std::vector<std::size_t> pu(pos.size()), pv(pos.size());
    std::iota(pu.begin(), pu.end(), 0);
    std::iota(pv.begin(), pv.end(), 0);
    auto find = [](std::vector<std::size_t>& p, std::size_t x) {
        while (p[x] != x) x = p[x] = p[p[x]];
        return x;
    };
    const double lim = std::clamp(max_angle, 0.0, M_PI / 4);
    for (Face& f : mesh.faces)
        for_each_loop(f, [&](std::vector<vec3>& l) {
            for (std::size_t i = 0; i < l.size(); ++i) {
                const vec3& p = l[i];
                const vec3& q = l[(i + 1) % l.size()];
                const double du = std::fabs(q[u] - p[u]), dv = std::fabs(q[v] - p[v]);
                if (du + dv <= 0.0) continue;
                const std::size_t ip = id_of(p), iq = id_of(q);
                if (std::atan2(dv, du) <= lim) pv[find(pv, ip)] = find(pv, iq);       // along u: one v
                else if (std::atan2(du, dv) <= lim) pu[find(pu, ip)] = find(pu, iq);  // along v: one u
            }
        });
    std::vector<double> su(pos.size(), 0.0), sv(pos.size(), 0.0);
    std::vector<int> nu(pos.size(), 0), nv(pos.size(), 0);
    for (std::size_t i = 0; i < pos.size(); ++i) {
        su[find(pu, i)] += pos[i][u];
        ++nu[find(pu, i)];
        sv[find(pv, i)] += pos[i][v];
        ++nv[find(pv, i)];
    }
    for (Face& f : mesh.faces) {
        const Face before = f;
        const vec3 n = normal(f.outer);
        const double c = glm::dot(n, f.outer.empty() ? vec3(0.0) : f.outer[0]);
        for_each_loop(f, [&](std::vector<vec3>& l) {
            for (vec3& p : l) {
                const std::size_t i = id_of(p);
                const std::size_t ru = find(pu, i), rv = find(pv, i);
                vec3 q = p;
                q[u] = su[ru] / nu[ru];
                q[v] = sv[rv] / nv[rv];
                if (std::fabs(n[w]) > 1e-6) q[w] = (c - n[u] * q[u] - n[v] * q[v]) / n[w];
                p = q;
            }
        });
        refit_uvs(before, f);
    }
}

}  // namespace proclod::geometry
