// Roof construction on simple polygons (CGA roofGable, roofHip, roofShed, roofPyramid).
#pragma once

#include "proclod/geometry.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace proclod::geometry {

enum class RoofKind { Gable, Hip, Shed, Pyramid };

struct RoofParams {
    RoofKind kind = RoofKind::Hip;
    double angle_deg = 30.0;   ///< slope of the roof planes; for Pyramid and Shed may be replaced by height
    double overhang = 0.0;     ///< horizontal overhang (hip/gable), >= 0
    int shed_edge = 0;         ///< roofShed: index of the footprint edge that stays at height 0
    bool use_height = false;   ///< roofPyramid(byHeight, h) / roofShed(byHeight, h)
    double height = 0.0;
};

/// The roof over `footprint`, a simple polygon in the xy-plane given
/// counter-clockwise (seen from +z), possibly concave. Heights go along +z.
/// Returns the roof faces (each planar, CCW seen from outside the roof volume)
/// in the same frame, including gable end walls, or an empty vector when the
/// footprint is degenerate (fewer than 3 distinct vertices, zero area).
/// Hip roofs use the straight skeleton of the footprint, so every roof plane
/// rises at `angle_deg` from its footprint edge.
/// When the result is empty and `why` is given, *why says why (a sentence
/// about the footprint or the parameters), e.g. a footprint of more than
/// kMaxRoofVertices corners once collinear and repeated points are removed.
std::vector<Face> build_roof(const std::vector<vec2>& footprint, const RoofParams& params,
                             std::string* why = nullptr);

/// The most corners a footprint may have for build_roof (the skeleton's event
/// search is quadratic or worse in them).
constexpr std::size_t kMaxRoofVertices = 1000;

}  // namespace proclod::geometry
