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

/// The edges of a polygon moved inward, each by its own distance: the
/// regions they sweep (strips) and what is left (the remainder).
///
/// Edges are numbered the outer loop's first (edge i runs from vertex i to
/// i + 1), then each hole's in order. Edge k moves inward (to its left: the
/// outer loop counter-clockwise, holes clockwise) by dist[k] (<= 0 or
/// missing: it stays). Its strip is the trapezoid between the edge and the
/// moved line, bounded at each end by the line from the vertex to where the
/// moved line meets the neighbour's moved line (a mitre; for a neighbour that
/// stays, its own line at a convex corner, the perpendicular at a reflex or
/// straight one); a trapezoid the distance turns inside out becomes the
/// triangle its end lines make. Strips are clipped to the polygon; where
/// strips overlap, the one of larger distance keeps the overlap (equal
/// distances: the lower edge number). The remainder is the polygon minus
/// every strip. Distances beyond the polygon's extent act as its extent.
struct EdgeInset {
    std::vector<std::vector<Polygon>> strips;  ///< per edge; empty when not asked for or not moved
    std::vector<Polygon> remainder;
};
/// `want[k]`: compute edge k's strip (missing: no); the remainder is always made.
EdgeInset inset_edges(const Polygon& p, const std::vector<double>& dist, const std::vector<char>& want);
/// The area of the remainder of inset_edges alone (no strips): for searches
/// of a distance by area.
double inset_edges_remainder_area(const Polygon& p, const std::vector<double>& dist);

/// Axis-aligned rectangle [lo, hi] as a polygon.
Polygon rectangle(vec2 lo, vec2 hi);

/// The largest axis-aligned rectangle inside `ps` (found on a grid, then
/// grown side by side while it stays inside). Empty (lo == hi) if none.
void largest_inner_rectangle(const std::vector<Polygon>& ps, vec2& lo, vec2& hi);

}  // namespace proclod::geometry
