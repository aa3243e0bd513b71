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

#include "asset_kit.hpp"
#include "house_assets.hpp"

namespace {

// ------------------------------------------------------------------ the house's classics

// The town houses wear the example house's arched windows, door, chimney and cornice
// (tools/house_assets.hpp, shared with tools/gen_assets.cpp). The window and its frame,
// which the house inserts separately, are one asset here.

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
        // The grille bars are part of the fan shroud's group and share its material.
        bar(a.part("fan", "aluminium"), {x, h + 0.34, D / 2 - 0.52}, {x, h + 0.34, D / 2 + 0.52}, kY, round_profile(0.01, 4));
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

}  // namespace

int main(int argc, char** argv)
{
    const auto assets = [] {
        return std::vector<Asset>{
            make_casement_window(),
            make_sash_window(),
            make_curtain_panel(),
            make_glass_balcony(),
            make_entrance_door(),
            make_shopfront(),
            make_roof_unit(),
            make_townhouse_window(),
            make_townhouse_door(),
            make_chimney(),
            make_cornice()};
    };
    return write_asset_set(argc, argv, "gen_city_assets", "city.mtl", kMtl, assets, 20, 3);
}
