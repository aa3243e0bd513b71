// Roof construction on simple polygons (CGA roofGable, roofHip, roofShed, roofPyramid).
#pragma once

#include "proclod/geometry.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace proclod::geometry {

enum class RoofKind { Gable, Hip, Shed, Pyramid, Ridge };

struct RoofParams {
    RoofKind kind = RoofKind::Hip;
    double angle_deg = 30.0;   ///< slope of the roof planes, unless use_height
    /// Eave overhang (hip, gable, and ridge roofs with ridge_dir), >= 0:
    /// horizontal, or measured on the roof plane when overhang_on_slope.
    double overhang = 0.0;
    bool overhang_on_slope = false;
    /// Gable roofs: the overhang beyond the gable walls, along the ridges
    /// (horizontal); < 0: the same as the eave overhang.
    double overhang_gable = -1.0;
    /// Hip and gable roofs: every ridge vertex at the mean ridge height (the
    /// roof planes are then not planar).
    bool even = false;
    int shed_edge = 0;         ///< roofShed: index of the footprint edge that stays at height 0
    /// Ridge roofs: the direction of the one ridge (need not be unit).
    vec2 ridge_dir{1.0, 0.0};
    /// The height of the roof's top instead of the angle: hip and gable (the
    /// highest ridge), shed (the far corner), pyramid (the apex), ridge (the ridge).
    bool use_height = false;
    double height = 0.0;
};

/// What a face of a roof is.
enum class RoofPart : std::uint8_t {
    Bottom,     ///< the footprint, facing down
    Plane,      ///< a sloped roof plane
    GableEnd,   ///< a gable roof's vertical end wall
    Wall,       ///< a vertical wall between an outer footprint edge and a shed or ridge roof
    WallInner,  ///< the same on a hole's edge
};

/// The class of a roof edge, over the roof planes: Eave, a horizontal border
/// edge at the bottom of its plane; Valley, a shared edge where the two
/// planes form a concavity; Hip, another shared edge with an end on an eave;
/// Ridge, the other shared edges; None, the rest (rakes, walls' edges). An
/// edge of a non-plane face that is also an eave is an Eave there too.
enum class RoofEdge : std::uint8_t { None, Eave, Hip, Valley, Ridge };

struct RoofMesh {
    std::vector<Face> faces;
    std::vector<RoofPart> parts;  ///< one per face
    /// Per face, per edge: outer loop edge k from vertex k to k + 1, then the holes'.
    std::vector<std::vector<RoofEdge>> edges;
};

/// The roof over `footprint` (simple, counter-clockwise seen from +z,
/// possibly concave) with `holes` (clockwise), as build_roof makes it, and
/// first the bottom: the footprint and its holes (as given) facing -z, each
/// loop turned over from its first vertex (v0, vn-1, ..., v1). Every kind
/// keeps the holes open: hip and gable roofs rise from the holes' edges too
/// (the straight skeleton of the footprint with its holes); shed, ridge and
/// pyramid roofs have the holes cut out of their planes and inner walls
/// (RoofPart::WallInner) from the holes' edges up to the planes. Empty when
/// build_roof is.
RoofMesh build_roof_mesh(const std::vector<vec2>& footprint, const std::vector<std::vector<vec2>>& holes,
                         const RoofParams& params, std::string* why = nullptr);

/// The edge classes of a roof's faces (see RoofEdge): `plane[i]` says
/// whether face i is a roof plane. Heights along +z.
std::vector<std::vector<RoofEdge>> classify_roof_edges(const std::vector<Face>& faces,
                                                       const std::vector<bool>& plane);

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
