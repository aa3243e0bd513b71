// gen_hotel_assets: writes the architectural assets of the seaside hotel example
// (examples/hotel/assets/) as Wavefront OBJ files plus one MTL file.
//
//   gen_hotel_assets OUTDIR
//
// The assets: a casement window and its stone surround (inserted together, like the
// paper's window + frame of Fig. 4), a French window opening onto a balcony, a stone
// balcony with turned balusters, a panelled entrance door with fanlight, steps and an
// entablature on consoles, a glazed iron marquise over the door, a wall lantern, a
// lobby shopfront window with stall riser and transom lights, and a striped canvas
// awning in two colourings.
//
// Each asset is modelled in metres, y up, front facing +z, with the minimum corner of
// its bounding box at the origin, so that CGA's i() can fit it to a scope of its own
// size (examples/hotel/hotel.cga holds the sizes this tool prints). The modelling kit
// (sweeps, lathes, lofts, ear-clipped caps, outward orientation by the enclosed
// volume's sign, smoothing regions split at creases) is the one of tools/gen_assets.cpp,
// repeated here because every tools/gen_NAME.cpp builds on its own:
//   * sweep: a 2D profile carried along a planar polyline (a moulding). The profile lives
//     in the plane spanned by the path's left normal and a fixed axis; at a path vertex it
//     is offset along the mitre vector (n_in + n_out) / (1 + n_in . n_out).
//   * lathe: a surface of revolution of a (radius, height) profile (balusters, lantern).
//   * loft / prism: rings of equal vertex count joined by quads.
// Open ends are capped by ear clipping (Meisters, "Polygons have ears", 1975). Positions
// that print alike are one OBJ vertex.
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

namespace {

// ------------------------------------------------------------------ hotel kit

/// Path around the rectangular opening [x0, x1] x [y0, y1] at z = 0: up the left jamb,
/// across the head and down the right jamb (and, when closed, back along the sill).
/// Its left normal (about +z) points away from the opening, so a profile's a runs
/// outward.
Path opening_path(double x0, double y0, double x1, double y1, bool closed)
{
    Path path;
    path.closed = closed;
    path.to({x0, y0, 0.0}, true).to({x0, y1, 0.0}, true).to({x1, y1, 0.0}, true).to({x1, y0, 0.0}, true);
    return path;
}

/// Rectangle a0..a1 x b0..b1 as a closed profile.
Profile rect_profile(double a0, double a1, double b0, double b1)
{
    Profile p;
    p.to(a0, b0).to(a1, b0).to(a1, b1).to(a0, b1);
    return p;
}

/// Joinery section of width w into the opening (a <= 0), depth b0..b1, its front inner
/// arris chamfered.
Profile frame_profile(double w, double b0, double b1)
{
    const double c = std::min(0.3 * w, 0.5 * (b1 - b0));
    Profile p;
    p.to(0.0, b0).to(0.0, b1).to(-(w - c), b1).to(-w, b1 - c).to(-w, b0);
    return p;
}

/// Stone surround swept around an opening: a = outward from the opening edge (0 .. w),
/// b = depth from the back of the reveal. The wall plane lies at b = zw and the face
/// stands h proud of it: a splayed outer fillet, a flat face and a step into the reveal.
Profile surround_profile(double w, double zw, double h)
{
    Profile p;
    p.to(0.0, 0.0).to(w, 0.0).to(w, zw).to(w, zw + 0.35 * h);
    p.to(0.85 * w, zw + h).to(0.30 * w, zw + h).to(0.22 * w, zw + 0.6 * h).to(0.0, zw + 0.5 * h);
    return p;
}

/// A moulded hood (small cornice) of height h reaching depth d, as a (z, y) outline from
/// y = 0: fillet, cavetto step, corona and a flat top back to the wall.
Profile hood_profile(double d, double h)
{
    Profile p;
    p.to(0.0, 0.0).to(d - 0.04, 0.0).to(d - 0.04, 0.17 * h).to(d - 0.015, 0.33 * h);
    p.to(d - 0.015, 0.67 * h).to(d, 0.78 * h).to(d, h).to(0.0, h);
    return p;
}

/// Keystone: a wedge centred on x = cx from y0 to y1, its face chamfered, depth z0..z1.
void keystone(Part& part, double cx, double y0, double y1, double half_bottom, double half_top, double z0, double z1)
{
    const std::vector<dvec2> wedge{{cx - half_bottom, y0}, {cx + half_bottom, y0}, {cx + half_top, y1}, {cx - half_top, y1}};
    add_grid(part, loft(kFrontFrame, {wedge, wedge, inset(wedge, 0.01)}, {z0, z1 - 0.01, z1}, {true, true, true, true}));
}

/// Raised and fielded panel standing on a face at depth z.
void panel(Part& part, double x0, double y0, double x1, double y1, double z)
{
    const std::vector<dvec2> outer = rect(x0, y0, x1, y1), field = inset(outer, 0.04);
    add_grid(part, loft(kFrontFrame, {outer, outer, field, field}, {z - 0.005, z + 0.006, z + 0.018, z + 0.022},
                        {true, true, true, true}));
}

/// A stone step: block from y0 to y1 reaching z = zf, with a half-round nosing.
Profile step_profile(double y0, double y1, double zf)
{
    const double rn = 0.0225;
    Profile p;
    p.to(0.0, y0).to(zf - 0.03, y0).to(zf - 0.03, y1 - 2 * rn).to(zf - rn, y1 - 2 * rn, false);
    p.arc({zf - rn, y1 - rn}, {rn, rn}, -0.5 * kPi, 0.5 * kPi, 3, false);
    p.to(0.0, y1);
    return p;
}

/// Symmetric glazing bar / rail: half width hw, depth b0 .. b1, chamfered front.
Profile bar_profile(double hw, double b0, double b1)
{
    const double d = b1 - b0;
    Profile p;
    p.to(-hw, b0).to(hw, b0).to(hw, b0 + 0.5 * d).to(0.4 * hw, b1).to(-0.4 * hw, b1).to(-hw, b0 + 0.5 * d);
    return p;
}

/// The lining of an opening's reveal, from the back (z = 0) to the wall plane zw: a
/// rectangular tube t thick inside the opening's outline.
void reveal_lining(Part& part, double x0, double y0, double x1, double y1, double t, double zw)
{
    add_grid(part, sweep(opening_path(x0, y0, x1, y1, true), kZ, rect_profile(-t, 0.0, 0.0, zw), true));
}

/// Moves every corner of the asset by d (for assets designed around a centre line).
void translate(Asset& a, dvec3 d)
{
    for (Part& part : a.parts)
        for (Triangle& t : part.tris)
            for (Corner& c : t) c.p += d;
}

/// Moves the asset so that the minimum corner of its bounding box is the origin.
void to_origin(Asset& a)
{
    dvec3 lo(1e30);
    for (const Part& part : a.parts)
        for (const Triangle& t : part.tris)
            for (const Corner& c : t) lo = glm::min(lo, c.p);
    translate(a, -lo);
}

// ------------------------------------------------------------------ windows

// window.obj (the casement unit) and window_frame.obj (its stone surround) are drawn in
// one frame: the surround's opening is x 0.20 .. 1.20, y 0.12 .. 1.82, exactly the
// casement unit's 1.00 x 1.70 box. In every opening asset the wall plane lies 0.15 in
// front of the back (the door's 0.30).
constexpr double kWinW = 1.00;
constexpr double kWinH = 1.70;
constexpr double kWall = 0.15;       // wall plane, from the back of every opening asset
constexpr double kWinSill = 0.06;    // the unit's own sill; its opening starts above
constexpr double kFrameW = 1.40;
constexpr double kFrameJamb = 0.20;  // surround width = (kFrameW - kWinW) / 2
constexpr double kFrameSill = 0.12;

/// The casement unit. window.obj goes inside window_frame.obj, whose architrave is its
/// reveal; service_window.obj is the same unit with a reveal lining of its own, for the
/// plain windows of the back and courtyard walls, which have no surround.
Asset make_window(bool lining)
{
    Asset a{lining ? "service_window" : "window",
            lining ? "plain casement window: reveal lining, frame, mullion, transom, glazing bars, glass, sill"
                   : "casement window unit for window_frame.obj: frame, mullion, transom, glazing bars, glass, sill",
            {}};
    const double y0 = kWinSill, y1 = kWinH;

    // A weathered sill the width of the unit: flat inside the reveal, then falling to a
    // nose, with a drip groove underneath.
    Profile sill;  // (z, y)
    sill.to(0.0, 0.0).to(0.165, 0.0).to(0.165, 0.01).to(0.175, 0.01).to(0.175, 0.0).to(0.21, 0.0);
    sill.to(0.21, 0.035).to(0.195, 0.05).to(kWall, y0).to(0.0, y0);
    add_grid(a.part("sill", "stone"), prism(kSideFrame, sill, 0.0, kWinW));

    if (lining) reveal_lining(a.part("reveal", "render"), 0.0, y0, kWinW, y1, 0.03, kWall);

    // Frame (inside the lining, or filling the opening to its edge where the surround's
    // architrave is the reveal), transom (a top light over two casements), mullion, one
    // glazing bar per casement.
    const double edge = lining ? 0.03 : 0.0;
    add_grid(a.part("frame", "paint"), sweep(opening_path(edge, y0 + edge, kWinW - edge, y1 - edge, true), kZ,
                                             frame_profile(0.09 - edge, 0.02, 0.09), true));
    const double in_x0 = 0.09, in_x1 = kWinW - 0.09, in_y0 = y0 + 0.09, in_y1 = y1 - 0.09;
    const double transom = 1.22, cx = 0.5 * kWinW;
    const Profile rail = rect_profile(-0.025, 0.025, 0.03, 0.085);
    bar(a.part("frame", "paint"), {in_x0 - 0.005, transom, 0.0}, {in_x1 + 0.005, transom, 0.0}, kZ, rail);
    bar(a.part("frame", "paint"), {cx, in_y0 - 0.005, 0.0}, {cx, transom - 0.02, 0.0}, kZ, rail);
    const Profile gb = rect_profile(-0.01, 0.01, 0.045, 0.075);
    const double yg = 0.5 * (in_y0 + transom - 0.025);
    bar(a.part("glazing_bars", "paint"), {in_x0 - 0.005, yg, 0.0}, {cx - 0.02, yg, 0.0}, kZ, gb);
    bar(a.part("glazing_bars", "paint"), {cx + 0.02, yg, 0.0}, {in_x1 + 0.005, yg, 0.0}, kZ, gb);
    add_grid(a.part("glass", "glass"), box({in_x0 - 0.005, in_y0 - 0.005, 0.055}, {in_x1 + 0.005, in_y1 + 0.005, 0.062}));
    return a;
}

Asset make_window_frame()
{
    Asset a{"window_frame", "stone window surround: moulded sill, architrave, keystone and hood", {}};
    const double x0 = kFrameJamb, x1 = kFrameW - kFrameJamb, y0 = kFrameSill, y1 = kFrameSill + kWinH;

    Profile sill;  // (z, y): the full bay wide, projecting 0.10 in front of the wall
    sill.to(0.0, 0.0).to(0.22, 0.0).to(0.22, 0.02).to(0.25, 0.05).to(0.25, 0.095).to(0.235, 0.11);
    sill.to(0.20, kFrameSill).to(0.0, kFrameSill);
    add_grid(a.part("sill", "stone"), prism(kSideFrame, sill, 0.0, kFrameW));

    add_grid(a.part("architrave", "stone"),
             sweep(opening_path(x0, y0, x1, y1, false), kZ, surround_profile(kFrameJamb, kWall, 0.06), true));

    const double head = y1 + kFrameJamb;  // top of the architrave's head
    Profile hood = hood_profile(0.25, 0.18);
    for (dvec2& q : hood.q) q.y += head;
    add_grid(a.part("hood", "stone"), prism(kSideFrame, hood, 0.0, kFrameW));

    keystone(a.part("keystone", "stone"), 0.5 * kFrameW, y1 - 0.02, head + 0.02, 0.06, 0.08, 0.16, 0.235);
    return a;
}

// French window: two glazed leaves over panelled bottoms and a top light, in a stone
// surround with a hood; the threshold is at y = 0 (the room's floor, the balcony slab).
constexpr double kFrenchW = 1.60;
constexpr double kFrenchOpenH = 2.45;

Asset make_french_window()
{
    Asset a{"french_window", "French window: threshold, surround, hood, frame, transom, two panelled glazed leaves", {}};
    const double x0 = kFrameJamb, x1 = kFrenchW - kFrameJamb, y1 = kFrenchOpenH, cx = 0.5 * kFrenchW;
    add_grid(a.part("threshold", "stone"), box({x0, 0.0, 0.0}, {x1, 0.04, 0.20}));
    add_grid(a.part("architrave", "stone"),
             sweep(opening_path(x0, 0.0, x1, y1, false), kZ, surround_profile(kFrameJamb, kWall, 0.06), true));
    const double head = y1 + kFrameJamb;
    Profile hood = hood_profile(0.25, 0.20);
    for (dvec2& q : hood.q) q.y += head;
    add_grid(a.part("hood", "stone"), prism(kSideFrame, hood, 0.0, kFrenchW));

    reveal_lining(a.part("reveal", "render"), x0, 0.04, x1, y1, 0.03, kWall);
    add_grid(a.part("frame", "paint"),
             sweep(opening_path(x0 + 0.03, 0.07, x1 - 0.03, y1 - 0.03, true), kZ, frame_profile(0.06, 0.02, 0.09), true));
    const double in_x0 = x0 + 0.09, in_x1 = x1 - 0.09, in_y0 = 0.13, in_y1 = y1 - 0.09;
    const double transom = 2.02;
    const Profile rail = bar_profile(0.03, 0.03, 0.085);
    bar(a.part("frame", "paint"), {in_x0 - 0.005, transom, 0.0}, {in_x1 + 0.005, transom, 0.0}, kZ, rail);
    bar(a.part("frame", "paint"), {cx, in_y0 - 0.005, 0.0}, {cx, transom - 0.025, 0.0}, kZ, rail);
    const Profile gb = rect_profile(-0.01, 0.01, 0.045, 0.075);

    // Each leaf: a solid bottom rail with a raised panel, glazing in two panes above.
    const double lock = 0.66;
    for (int side = 0; side < 2; ++side) {
        const double lx0 = side == 0 ? in_x0 - 0.005 : cx + 0.025, lx1 = side == 0 ? cx - 0.025 : in_x1 + 0.005;
        add_grid(a.part("leaves", "paint"), box({lx0, in_y0 - 0.005, 0.03}, {lx1, lock, 0.075}));
        panel(a.part("leaves", "paint"), lx0 + 0.05, in_y0 + 0.06, lx1 - 0.05, lock - 0.07, 0.075);
        const double y = 0.5 * (lock + transom - 0.03);
        bar(a.part("glazing_bars", "paint"), {lx0, y, 0.0}, {lx1, y, 0.0}, kZ, gb);
    }
    add_grid(a.part("glass", "glass"), box({in_x0 - 0.005, lock - 0.01, 0.05}, {in_x1 + 0.005, in_y1 + 0.005, 0.056}));
    return a;
}

// ------------------------------------------------------------------ balcony

// Stone balcony: moulded slab on two scrolled consoles, a plinth rail, turned balusters
// (five along the front, one in each side), square corner posts and a rounded handrail.
// The slab top is 0.30 above the asset's base (the consoles hang below it).
constexpr double kBalconyW = 2.00;
constexpr double kBalconyD = 0.90;
constexpr double kBalconyFloor = 0.30;

Asset make_balcony()
{
    Asset a{"balcony", "stone balcony: moulded slab, scrolled consoles, turned balusters, corner posts, handrail", {}};
    const double W = kBalconyW, D = kBalconyD, slab_h = 0.14, slab_y = kBalconyFloor - slab_h;

    Profile edge;  // a = outward, b = up from the slab's underside
    edge.to(-0.03, slab_h).to(0.01, slab_h).to(0.03, slab_h - 0.02).to(0.03, 0.07).to(0.0, 0.035).to(0.0, 0.0).to(-0.03, 0.0);
    add_grid(a.part("slab", "stone"), sweep(rect_path_xz(0.03, W - 0.03, 0.03, D - 0.03, slab_y), kY, edge, false));

    Profile scroll;  // (z, y): the wall side is z = 0
    scroll.to(0.0, 0.0).to(0.0, slab_y + 0.005).to(0.60, slab_y + 0.005).to(0.60, 0.11);
    scroll.curve([](double t) { return dvec2{0.60 - 0.54 * t, 0.11 * (1.0 - ease(t))}; }, 4, true);
    for (const double x : {0.35, W - 0.45}) add_grid(a.part("consoles", "stone"), prism(kSideFrame, scroll, x, x + 0.10));

    // The balustrade's centre line: a U open at the wall.
    const double xl = 0.08, xr = W - 0.08, zf = D - 0.08;
    auto u_path = [&](double y) {
        Path p;
        p.to({xl, y, 0.0}, true).to({xl, y, zf}, true).to({xr, y, zf}, true).to({xr, y, 0.0}, true);
        return p;
    };
    const double base = kBalconyFloor - 0.005, plinth_top = base + 0.06, rail_y = 1.13;
    add_grid(a.part("rails", "stone"), sweep(u_path(base), kY, rect_profile(-0.04, 0.04, 0.0, 0.06), true));
    Profile rail;
    rail.to(-0.045, 0.0).to(0.045, 0.0).to(0.045, 0.03, false);
    rail.arc({0.0, 0.03}, {0.045, 0.04}, 0.0, kPi, 4, true);
    add_grid(a.part("rails", "stone"), sweep(u_path(rail_y), kY, rail, true));

    const Frame up{{0.0, 0.0, 0.0}, kX, kZ, kY};  // outline in (x, z), height along y
    for (const double x : {xl, xr}) {
        auto sq = [&](double s) { return rect(x - s, zf - s, x + s, zf + s); };
        add_grid(a.part("posts", "stone"), loft(up, {sq(0.05), sq(0.038), sq(0.038), sq(0.05)},
                                                {base, plinth_top + 0.03, rail_y - 0.06, rail_y + 0.005},
                                                {true, true, true, true}));
    }

    Profile bal;  // (radius, height): square-ish foot, vase belly, neck, collar
    const double hb = rail_y + 0.005 - (plinth_top - 0.005);
    bal.to(0.026, 0.0).to(0.026, 0.06).to(0.043, 0.27, false).to(0.016, 0.54, false).to(0.027, 0.62).to(0.027, hb);
    std::vector<dvec2> spots;
    for (int k = 0; k < 5; ++k) spots.push_back({xl + 0.05 + (xr - xl - 0.10) * (k + 0.5) / 5.0, zf});
    spots.push_back({xl, 0.5 * zf});
    spots.push_back({xr, 0.5 * zf});
    for (const dvec2 c : spots)
        add_grid(a.part("balusters", "stone"), lathe({c.x, plinth_top - 0.005, c.y}, kY, kX, bal, 7));
    return a;
}

// ------------------------------------------------------------------ entrance

// Panelled double door with a fanlight, in a stone architrave under an entablature on
// two consoles; two steps in front. The wall plane is 0.30 in front of the back.
constexpr double kDoorW = 2.60;
constexpr double kDoorWall = 0.30;

Asset make_door()
{
    Asset a{"door", "entrance: steps, architrave, consoles and cornice, double door with panels, glazing, fanlight, pulls", {}};
    const double W = kDoorW, jamb = 0.25, x0 = jamb, x1 = W - jamb, sill = 0.30, y1 = 3.45, cx = 0.5 * W;

    add_grid(a.part("steps", "stone"), prism(kSideFrame, step_profile(0.0, 0.15, 0.90), 0.0, W));
    add_grid(a.part("steps", "stone"), prism(kSideFrame, step_profile(0.15, sill, 0.55), 0.0, W));

    add_grid(a.part("architrave", "stone"),
             sweep(opening_path(x0, sill, x1, y1, false), kZ, surround_profile(jamb, kDoorWall, 0.08), true));
    const double head = y1 + jamb;  // 3.70
    Profile cornice;                // (z, y) from the head up: frieze, bed moulding, corona, cyma
    cornice.to(0.0, 0.0).to(kDoorWall + 0.06, 0.0).to(kDoorWall + 0.06, 0.10).to(kDoorWall + 0.10, 0.13);
    cornice.to(kDoorWall + 0.10, 0.17).to(kDoorWall + 0.20, 0.19).to(kDoorWall + 0.20, 0.25);
    cornice.curve([&](double t) { return dvec2{kDoorWall + 0.20 + 0.05 * ease(t), 0.25 + 0.05 * t}; }, 2, true);
    cornice.to(0.0, 0.30);
    for (dvec2& q : cornice.q) q.y += head;
    add_grid(a.part("cornice", "stone"), prism(kSideFrame, cornice, 0.0, W));

    // Consoles under the cornice's ends, on the architrave's face.
    Profile console;  // (z, y)
    const double cz = kDoorWall + 0.08;
    console.to(0.0, head - 0.50).to(cz, head - 0.50).to(cz + 0.02, head - 0.46, false);
    console.curve([&](double t) { return dvec2{cz + 0.02 + 0.10 * ease(t), head - 0.46 + 0.40 * t}; }, 4, true);
    console.to(cz + 0.12, head + 0.005).to(0.0, head + 0.005);
    for (const double x : {0.03, W - 0.15}) add_grid(a.part("consoles", "stone"), prism(kSideFrame, console, x, x + 0.12));

    reveal_lining(a.part("reveal", "render"), x0, sill, x1, y1, 0.03, kDoorWall);
    add_grid(a.part("door_frame", "wood"),
             sweep(opening_path(x0 + 0.03, sill, x1 - 0.03, y1 - 0.03, false), kZ, frame_profile(0.07, 0.0, 0.12), true));
    const double in_x0 = x0 + 0.10, in_x1 = x1 - 0.10, transom = 2.80;
    bar(a.part("door_frame", "wood"), {in_x0 - 0.005, transom, 0.0}, {in_x1 + 0.005, transom, 0.0}, kZ,
        bar_profile(0.04, 0.0, 0.11));
    add_grid(a.part("glass", "glass"), box({in_x0 - 0.005, transom + 0.03, 0.04}, {in_x1 + 0.005, y1 - 0.095, 0.048}));
    for (int k = 1; k <= 3; ++k) {
        const double x = in_x0 + (in_x1 - in_x0) * k / 4.0;
        bar(a.part("fanlight_bars", "metal"), {x, transom + 0.035, 0.0}, {x, y1 - 0.09, 0.0}, kZ,
            rect_profile(-0.012, 0.012, 0.03, 0.06));
    }

    // Two leaves: a raised panel below, a glazed panel in a bolection moulding above,
    // a long brass pull at the meeting stiles.
    const double leaf_top = transom - 0.045, face = 0.07;
    for (int side = 0; side < 2; ++side) {
        const double lx0 = side == 0 ? in_x0 : cx + 0.003, lx1 = side == 0 ? cx - 0.003 : in_x1;
        const std::string group = side == 0 ? "leaf_left" : "leaf_right";
        add_grid(a.part(group, "wood"), box({lx0, sill, 0.01}, {lx1, leaf_top, face}));
        panel(a.part(group, "wood"), lx0 + 0.12, sill + 0.18, lx1 - 0.12, sill + 0.95, face);
        const double gx0 = lx0 + 0.14, gx1 = lx1 - 0.14, gy0 = sill + 1.15, gy1 = leaf_top - 0.16;
        add_grid(a.part("glass", "glass"), box({gx0, gy0, face - 0.004}, {gx1, gy1, face + 0.004}));
        add_grid(a.part(group, "wood"),
                 sweep(opening_path(gx0 + 0.03, gy0 + 0.03, gx1 - 0.03, gy1 - 0.03, true), kZ,
                       rect_profile(-0.03, 0.03, face - 0.005, face + 0.02), true));
        const double px = side == 0 ? lx1 - 0.08 : lx0 + 0.08;
        Profile pull;
        pull.to(0.012, 0.0).to(0.012, 0.60);
        add_grid(a.part("handles", "brass"), lathe({px, 1.05, face + 0.055}, kY, kX, pull, 8));
        for (const double y : {1.10, 1.60})
            add_grid(a.part("handles", "brass"), box({px - 0.01, y - 0.01, face - 0.002}, {px + 0.01, y + 0.01, face + 0.05}));
    }
    return a;
}

// Glazed iron marquise over the door: a wall plate, three curved cantilever ribs under
// rafters, a sloping glass roof, a front beam with a scalloped valance.
constexpr double kCanopyW = 3.20;

Asset make_canopy()
{
    Asset a{"canopy", "glazed iron marquise: wall plate, curved ribs, rafters, glass roof, scalloped valance", {}};
    const double W = kCanopyW, D = 1.70, top = 0.70, front_y = 0.46, tip = D - 0.06;
    add_grid(a.part("ironwork", "iron"), box({0.0, top - 0.12, 0.0}, {W, top, 0.05}));
    auto roof_y = [&](double z) { return top - 0.06 - (top - 0.06 - front_y) * z / tip; };
    // Glass roof from the wall plate to the front beam.
    Profile glass;  // (z, y)
    glass.to(0.05, roof_y(0.05)).to(tip, roof_y(tip)).to(tip, roof_y(tip) + 0.012).to(0.05, roof_y(0.05) + 0.012);
    add_grid(a.part("glass", "glass"), prism(kSideFrame, glass, 0.04, W - 0.04));
    for (const double x : {0.08, 0.5 * W, W - 0.08}) {
        // Rafter under the glass and a quarter-elliptic rib from low on the wall to the tip.
        bar(a.part("ironwork", "iron"), {x, roof_y(0.03) - 0.02, 0.03}, {x, roof_y(tip) - 0.02, tip}, kX,
            rect_profile(-0.02, 0.02, -0.015, 0.015));
        Path rib;
        for (int k = 0; k <= 6; ++k) {
            const double t = 0.5 * kPi * k / 6.0;
            rib.to({x, (roof_y(tip) - 0.02) * std::sin(t), 0.02 + (tip - 0.02) * (1.0 - std::cos(t))}, k == 0 || k == 6);
        }
        add_grid(a.part("ironwork", "iron"), sweep(rib, kX, rect_profile(-0.025, 0.025, -0.015, 0.015), true));
    }
    // Front beam and the valance hanging from it: eight scallops.
    add_grid(a.part("ironwork", "iron"), box({0.0, roof_y(tip) - 0.06, tip - 0.04}, {W, roof_y(tip) + 0.03, D}));
    Profile val;  // (x, y) outline, front view
    const double vy = roof_y(tip) - 0.06, depth = 0.14;
    val.to(0.0, vy).to(0.0, vy - depth);
    const int n = 8;
    for (int k = 0; k < n; ++k) {
        const double xa = W * k / n, xb = W * (k + 1) / n;
        val.curve([&](double t) { return dvec2{xa + (xb - xa) * t, vy - depth + 0.07 * std::sin(kPi * t)}; }, 3, true);
    }
    val.to(W, vy);
    add_grid(a.part("valance", "iron"), prism(kFrontFrame, val, D - 0.025, D - 0.012));
    to_origin(a);
    return a;
}

// Wall lantern: back plate, a scrolled bracket arm and the hexagonal lantern standing on it.
Asset make_lamp()
{
    Asset a{"lamp", "wall lantern: back plate, scrolled bracket, hexagonal lantern with glass, roof and finial", {}};
    const double cx = 0.0, cz = 0.30;
    add_grid(a.part("ironwork", "iron"), box({cx - 0.06, 0.0, 0.0}, {cx + 0.06, 0.30, 0.03}));
    Path arm;  // out from the plate, curving up under the lantern
    for (int k = 0; k <= 5; ++k) {
        const double t = 0.5 * kPi * k / 5.0;
        arm.to({cx, 0.08 + 0.16 * (1.0 - std::cos(t)), 0.025 + (cz - 0.025) * std::sin(t)}, k == 0 || k == 5);
    }
    add_grid(a.part("ironwork", "iron"), sweep(arm, kX, rect_profile(-0.012, 0.012, -0.012, 0.012), true));
    Profile bottom;  // (radius, height)
    bottom.to(0.008, 0.0).to(0.02, 0.04, false).to(0.09, 0.16).to(0.10, 0.18).to(0.10, 0.20);
    add_grid(a.part("ironwork", "iron"), lathe({cx, 0.20, cz}, kY, kX, bottom, 6));
    Profile body;
    body.to(0.085, 0.0).to(0.12, 0.30);
    add_grid(a.part("glass", "lamp_glass"), lathe({cx, 0.395, cz}, kY, kX, body, 6));
    Profile roof;
    roof.to(0.14, 0.0).to(0.14, 0.025).to(0.05, 0.13).to(0.02, 0.16).to(0.035, 0.20).to(0.006, 0.24);
    add_grid(a.part("ironwork", "iron"), lathe({cx, 0.69, cz}, kY, kX, roof, 6));
    to_origin(a);
    return a;
}

// ------------------------------------------------------------------ lobby window

// Shopfront window of the lobby: a stone surround with keystone and sill, a reveal
// lining, a frame with two mullions and a transom, and a panelled stall riser.
constexpr double kLobbyW = 2.60;

Asset make_lobby_window()
{
    Asset a{"lobby_window", "lobby shopfront: sill, surround, keystone, frame, mullions, transom, stall riser, glass", {}};
    const double W = kLobbyW, jamb = 0.15, x0 = jamb, x1 = W - jamb, y0 = 0.12, y1 = 3.15;
    Profile sill;  // (z, y)
    sill.to(0.0, 0.0).to(0.22, 0.0).to(0.22, 0.02).to(0.25, 0.05).to(0.25, 0.095).to(0.235, 0.11);
    sill.to(0.20, y0).to(0.0, y0);
    add_grid(a.part("surround", "stone"), prism(kSideFrame, sill, 0.0, W));
    add_grid(a.part("surround", "stone"),
             sweep(opening_path(x0, y0, x1, y1, false), kZ, surround_profile(jamb, kWall, 0.06), true));
    keystone(a.part("surround", "stone"), 0.5 * W, y1 - 0.02, y1 + jamb, 0.07, 0.09, 0.16, 0.235);

    reveal_lining(a.part("reveal", "render"), x0, y0, x1, y1, 0.03, kWall);
    add_grid(a.part("frame", "paint"),
             sweep(opening_path(x0 + 0.03, y0 + 0.03, x1 - 0.03, y1 - 0.03, true), kZ, frame_profile(0.06, 0.02, 0.09), true));
    const double in_x0 = x0 + 0.09, in_x1 = x1 - 0.09, in_y0 = y0 + 0.09, in_y1 = y1 - 0.09;
    const double riser = 0.75, transom = 2.55;
    const Profile rail = bar_profile(0.03, 0.03, 0.09);
    add_grid(a.part("riser", "paint"), box({in_x0 - 0.005, in_y0 - 0.005, 0.03}, {in_x1 + 0.005, riser, 0.08}));
    for (int k = 0; k < 2; ++k) {
        const double px0 = in_x0 + (in_x1 - in_x0) * k / 2.0, px1 = in_x0 + (in_x1 - in_x0) * (k + 1) / 2.0;
        panel(a.part("riser", "paint"), px0 + 0.07, in_y0 + 0.07, px1 - 0.07, riser - 0.07, 0.08);
    }
    bar(a.part("frame", "paint"), {in_x0 - 0.005, riser, 0.0}, {in_x1 + 0.005, riser, 0.0}, kZ, rail);
    bar(a.part("frame", "paint"), {in_x0 - 0.005, transom, 0.0}, {in_x1 + 0.005, transom, 0.0}, kZ, rail);
    for (int k = 1; k <= 2; ++k) {
        const double x = in_x0 + (in_x1 - in_x0) * k / 3.0;
        bar(a.part("frame", "paint"), {x, riser + 0.025, 0.0}, {x, in_y1 + 0.005, 0.0}, kZ, rail);
    }
    add_grid(a.part("glass", "glass"), box({in_x0 - 0.005, riser, 0.055}, {in_x1 + 0.005, in_y1 + 0.005, 0.062}));
    return a;
}

// ------------------------------------------------------------------ awning

// Striped canvas awning: a head box on the wall, the canvas falling in a gentle curve to
// a straight valance, two folding arms. Stripes alternate `dark` and white canvas.
Asset make_awning(const std::string& name, const std::string& dark, const std::string& colour_name)
{
    Asset a{name, "striped canvas awning (" + colour_name + " and white): head box, curved canvas, valance, arms", {}};
    const double W = 2.80, D = 1.15, H = 1.00, front_y = 0.42, valance = 0.22, t = 0.012;
    const int stripes = 7;
    Profile head;  // (z, y)
    head.to(0.0, H - 0.16).to(0.14, H - 0.16).to(0.16, H - 0.12).to(0.16, H - 0.02).to(0.14, H).to(0.0, H);
    add_grid(a.part("head", "paint"), prism(kSideFrame, head, 0.0, W));

    // The canvas section: top surface from under the head box to the front, the valance,
    // and back along the underside t lower.
    const int n = 4;
    const double z0 = 0.12, y0 = H - 0.12;
    auto top = [&](double s) { return dvec2{z0 + (D - z0) * s, y0 - (y0 - front_y) * (s + 0.35 * s * (1.0 - s))}; };
    Profile canvas;
    for (int k = 0; k <= n; ++k) canvas.to(top(double(k) / n).x, top(double(k) / n).y);
    canvas.to(D, front_y - valance).to(D - t, front_y - valance);
    for (int k = n; k >= 0; --k) {
        dvec2 p = top(double(k) / n);
        if (k == n) p.x = D - t;
        canvas.to(p.x, p.y - t);
    }
    for (int s = 0; s < stripes; ++s) {
        const bool coloured = s % 2 == 0;
        add_grid(a.part(coloured ? "canvas_" + colour_name : "canvas_white", coloured ? dark : "canvas_white"),
                 prism(kSideFrame, canvas, W * s / stripes, W * (s + 1) / stripes));
    }
    for (const double x : {0.10, W - 0.10})
        bar(a.part("arms", "iron"), {x, 0.0, 0.02}, {x, top(0.97).y - 0.02, top(0.97).x}, kX,
            rect_profile(-0.012, 0.012, -0.012, 0.012));
    to_origin(a);
    return a;
}

// ------------------------------------------------------------------ writing

const char* kMtl =
    "# hotel.mtl: materials of the seaside hotel's assets (tools/gen_hotel_assets.cpp).\n"
    "newmtl glass\nKa 0 0 0\nKd 0.30 0.40 0.46\nKs 0.9 0.9 0.9\nNs 200\nd 0.45\nillum 2\n\n"
    "newmtl lamp_glass\nKa 0 0 0\nKd 0.95 0.86 0.60\nKs 0.6 0.6 0.6\nNs 100\nd 0.7\nillum 2\n\n"
    "newmtl paint\nKa 0 0 0\nKd 0.95 0.95 0.93\nKs 0.2 0.2 0.2\nNs 40\nd 1\nillum 2\n\n"
    "newmtl render\nKa 0 0 0\nKd 0.93 0.90 0.84\nKs 0.02 0.02 0.02\nNs 4\nd 1\nillum 2\n\n"
    "newmtl stone\nKa 0 0 0\nKd 0.86 0.82 0.74\nKs 0.05 0.05 0.05\nNs 8\nd 1\nillum 2\n\n"
    "newmtl wood\nKa 0 0 0\nKd 0.16 0.24 0.30\nKs 0.2 0.2 0.2\nNs 40\nd 1\nillum 2\n\n"
    "newmtl metal\nKa 0 0 0\nKd 0.18 0.18 0.19\nKs 0.8 0.8 0.8\nNs 120\nd 1\nillum 2\n\n"
    "newmtl brass\nKa 0 0 0\nKd 0.78 0.60 0.25\nKs 0.9 0.8 0.5\nNs 150\nd 1\nillum 2\n\n"
    "newmtl iron\nKa 0 0 0\nKd 0.08 0.09 0.10\nKs 0.4 0.4 0.4\nNs 60\nd 1\nillum 2\n\n"
    "newmtl canvas_white\nKa 0 0 0\nKd 0.93 0.92 0.88\nKs 0 0 0\nNs 1\nd 1\nillum 1\n\n"
    "newmtl canvas_blue\nKa 0 0 0\nKd 0.10 0.25 0.55\nKs 0 0 0\nNs 1\nd 1\nillum 1\n\n"
    "newmtl canvas_red\nKa 0 0 0\nKd 0.65 0.12 0.10\nKs 0 0 0\nNs 1\nd 1\nillum 1\n";

}  // namespace

int main(int argc, char** argv)
{
    const auto assets = [] {
        return std::vector<Asset>{
            make_window(false),
            make_window(true),
            make_window_frame(),
            make_french_window(),
            make_balcony(),
            make_door(),
            make_canopy(),
            make_lamp(),
            make_lobby_window(),
            make_awning("awning_blue", "canvas_blue", "blue"),
            make_awning("awning_red", "canvas_red", "red")};
    };
    return write_asset_set(argc, argv, "gen_hotel_assets", "hotel.mtl", kMtl, assets, 18, 5);
}
