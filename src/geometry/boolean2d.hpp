// Boolean operations on 2D polygons with holes (through the Clipper library),
// used by innerRectangle, shapeL/U/O and setbacks.
#pragma once

#include "proclod/geometry.hpp"

#include <vector>

namespace proclod::geometry {

using Loop = std::vector<vec2>;

/// A polygon: outer loop counter-clockwise, holes clockwise.
struct Polygon {
    Loop outer;
    std::vector<Loop> holes;
};

enum class BoolOp { Intersection, Union, Difference };

/// a (op) b, with a precision of 1e-6 (coordinates are scaled to integers).
/// Union reads loops by the non-zero rule (overlapping outers merge; holes
/// must wind clockwise); the other operations read loops even-odd.
std::vector<Polygon> boolean(const std::vector<Polygon>& a, const std::vector<Polygon>& b, BoolOp op);

double area(const std::vector<Polygon>& ps);

/// Axis-aligned rectangle [lo, hi] as a polygon.
Polygon rectangle(vec2 lo, vec2 hi);

/// The largest axis-aligned rectangle inside `ps` (found on a grid, then
/// grown side by side while it stays inside). Empty (lo == hi) if none.
void largest_inner_rectangle(const std::vector<Polygon>& ps, vec2& lo, vec2& hi);

}  // namespace proclod::geometry
