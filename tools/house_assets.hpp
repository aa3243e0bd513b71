// house_assets: the example house's classic assets (arched window and its frame,
// panelled door, cornice, chimney) and the profiles they share, for
// tools/gen_assets.cpp (the house) and tools/gen_city_assets.cpp (the town
// houses wear them too). Needs asset_kit.hpp first.
#pragma once

#include "asset_kit.hpp"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"

namespace {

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

}  // namespace

#pragma GCC diagnostic pop
