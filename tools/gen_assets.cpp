// gen_assets: writes the architectural assets of the bundled example house
// (examples/house/assets/) as Wavefront OBJ files plus one MTL file.
//
//   gen_assets OUTDIR
//
// Each asset is modelled in metres, y up, front facing +z, with the minimum corner of
// its bounding box at the origin, so that CGA's i() can fit it to a scope. Every asset
// is a union of closed primitives, each one a quad grid:
//   * sweep: a 2D profile carried along a planar polyline (the classic construction of
//     a moulding). The profile lives in the plane spanned by the path's left normal and
//     a fixed axis; at a path vertex it is offset along the mitre vector
//     (n_in + n_out) / (1 + n_in . n_out), which keeps every offset edge parallel to the
//     path at the right distance.
//   * lathe: a surface of revolution of a (radius, height) profile, for turned balusters,
//     knobs and chimney pots.
//   * loft / prism: rings of equal vertex count joined by quads.
// Open ends are capped by ear clipping (Meisters, "Polygons have ears", 1975); among the
// valid ears the one with the largest minimum angle is cut first, to avoid slivers.
// Each primitive is turned outward by the sign of its enclosed volume (divergence
// theorem), so no winding is hand-maintained. Vertex normals are area-weighted averages
// of the quad normals around a vertex inside one smoothing region; regions are separated
// by crease rows/columns, where normals (never positions) are duplicated. Positions that
// print alike are one OBJ vertex, so parts that meet on a common boundary share vertices.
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

#include "asset_kit.hpp"
#include "house_assets.hpp"

namespace {

// ------------------------------------------------------------------ balcony

Asset make_balcony()
{
    Asset a{"balcony", "stone balcony: moulded slab on two consoles, turned balusters, corner posts, handrail", {}};
    const double W = 1.80, slab_y = 0.30, slab_h = 0.16, top = slab_y + slab_h;

    // Slab with a moulded edge, swept around its outline.
    Profile edge;
    edge.to(-0.04, slab_h).to(0.02, slab_h, false);
    edge.arc({0.02, slab_h - 0.02}, {0.02, 0.02}, 0.5 * kPi, 0.0, 2, false);
    edge.to(0.04, 0.12);
    edge.curve([](double t) { return dvec2{0.04 - 0.03 * ease(t), 0.12 - 0.06 * t}; }, 3, true);
    edge.to(0.01, 0.02).to(0.0, 0.0).to(-0.04, 0.0);
    add_grid(a.part("slab", "stone"), sweep(rect_path_xz(0.04, W - 0.04, 0.04, 0.66, slab_y), kY, edge, false));

    // Consoles: S-scrolled brackets under the slab.
    Profile scroll;
    scroll.to(0.0, 0.0).to(0.0, slab_y + 0.005).to(0.52, slab_y + 0.005).to(0.52, 0.22);
    scroll.curve([](double t) { return dvec2{0.52 - 0.46 * t, 0.22 * (1.0 - ease(t))}; }, 8, true);
    for (const double x : {0.22, W - 0.32}) add_grid(a.part("consoles", "stone"), prism(kSideFrame, scroll, x, x + 0.10));

    // Centre line of the balustrade: U-shaped, open at the wall.
    const double xl = 0.06, xr = W - 0.06, zf = 0.64, zb = 0.055;  // back posts clear the wall
    Path u;
    u.to({xl, 0.0, 0.0}, true).to({xl, 0.0, zf}, true).to({xr, 0.0, zf}, true).to({xr, 0.0, 0.0}, true);
    auto lifted = [&](double y) {
        Path p = u;
        for (dvec3& v : p.p) v.y = y;
        return p;
    };
    const double plinth_top = top - 0.005 + 0.065, rail_y = 1.18;
    add_grid(a.part("plinth_rail", "stone"), sweep(lifted(top - 0.005), kY, bar_profile(0.04, 0.0, 0.065), true));

    Profile rail;
    rail.to(-0.045, 0.0).to(0.045, 0.0).to(0.045, 0.035, false);
    rail.arc({0.0, 0.035}, {0.045, 0.045}, 0.0, kPi, 6, true);
    add_grid(a.part("handrail", "stone"), sweep(lifted(rail_y), kY, rail, true));

    // Corner posts: a square "lathe" (a profile swept around a square).
    Profile post;
    post.to(0.0, 0.0).to(0.015, 0.0).to(0.015, 0.07).to(0.0, 0.09).to(0.0, 0.62).to(0.018, 0.645);
    post.to(0.018, 0.715).to(0.0, 0.73);
    const double s = 0.035, post_y = top - 0.005;
    for (const dvec2 c : {dvec2{xl, zb}, dvec2{xr, zb}, dvec2{xl, zf}, dvec2{xr, zf}})
        add_grid(a.part("posts", "stone"), sweep(rect_path_xz(c.x - s, c.x + s, c.y - s, c.y + s, post_y), kY, post, false));

    // Turned balusters: seven along the front, one in each side.
    Profile bal;
    const double hb = rail_y + 0.005 - (plinth_top - 0.005);
    bal.to(0.028, 0.0).to(0.028, 0.05).to(0.020, 0.08, false).to(0.041, 0.25, false).to(0.017, 0.50, false);
    bal.to(0.027, 0.59).to(0.027, hb);
    std::vector<dvec2> spots;
    for (int k = 0; k < 7; ++k) spots.push_back({xl + 0.05 + (xr - xl - 0.10) * (k + 0.5) / 7.0, zf});
    spots.push_back({xl, (zb + zf) / 2});
    spots.push_back({xr, (zb + zf) / 2});
    for (const dvec2 c : spots)
        add_grid(a.part("balusters", "stone"), lathe({c.x, plinth_top - 0.005, c.y}, kY, kX, bal, 12));
    return a;
}

// ------------------------------------------------------------------ writing

const char* kMtl =
    "# assets.mtl: materials of the example house's assets (tools/gen_assets.cpp).\n"
    "newmtl glass\nKa 0 0 0\nKd 0.32 0.42 0.48\nKs 0.9 0.9 0.9\nNs 200\nd 0.45\nillum 2\n\n"
    "newmtl wood\nKa 0 0 0\nKd 0.36 0.21 0.12\nKs 0.1 0.1 0.1\nNs 20\nd 1\nillum 2\n\n"
    "newmtl paint\nKa 0 0 0\nKd 0.92 0.91 0.87\nKs 0.2 0.2 0.2\nNs 40\nd 1\nillum 2\n\n"
    "newmtl stone\nKa 0 0 0\nKd 0.84 0.80 0.71\nKs 0.05 0.05 0.05\nNs 8\nd 1\nillum 2\n\n"
    "newmtl metal\nKa 0 0 0\nKd 0.18 0.18 0.19\nKs 0.8 0.8 0.8\nNs 120\nd 1\nillum 2\n\n"
    "newmtl brick\nKa 0 0 0\nKd 0.55 0.26 0.18\nKs 0.05 0.05 0.05\nNs 8\nd 1\nillum 2\n\n"
    "newmtl terracotta\nKa 0 0 0\nKd 0.70 0.38 0.22\nKs 0.05 0.05 0.05\nNs 8\nd 1\nillum 2\n";

}  // namespace

int main(int argc, char** argv)
{
    const auto assets = [] {
        return std::vector<Asset>{
            make_window(),
            make_window_frame(),
            make_door(),
            make_balcony(),
            make_cornice(),
            make_chimney()};
    };
    return write_asset_set(argc, argv, "gen_assets", "assets.mtl", kMtl, assets, 14, -1);
}
