// What the LoD criteria see of one product (paper §5).
#pragma once

#include "proclod/camera.hpp"
#include "proclod/geometry.hpp"

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace proclod {

/// Bits of LodProduct::focus_mask, one per focus: the most foci a
/// configuration may define (lod_config.hpp: kMaxFocus, checked equal in
/// criteria.cpp).
inline constexpr std::size_t kFocusBits = 64;

/// The focus_mask bit of focus `index`. No focus has an index of kFocusBits
/// or more: a debug assertion, else 0 (a shift that far is undefined).
inline std::uint64_t focus_bit(std::size_t index) {
    assert(index < kFocusBits && "focus index beyond the bits of focus_mask");
    return index < kFocusBits ? std::uint64_t(1) << index : 0;
}

/// What the criteria see of one product: the shape a ConditionalLoD runs on
/// (its oriented scope box in world space), its tags, and per-level
/// simplification errors of the assets it inserts. Camera-independent: made
/// once per derivation, evaluated per frame.
struct LodProduct {
    vec3 center{0.0};                        ///< world-space centre of the scope box
    vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};  ///< unit world directions of scope x, y, z
    vec3 half_size{0.0};                     ///< half extents along axes (>= 0)
    std::span<const std::uint32_t> tags;     ///< sorted tag name ids (Model::names indices)
    std::uint64_t focus_mask = 0;            ///< bit i set: the product carries focus i's tag
    /// World-space simplification error per cache level l = 0..levels (keep =
    /// 100 l / levels), the largest over the product's assets; empty when
    /// unknown. Level `levels` (full asset) has error 0.
    std::span<const float> level_error;

    /// Radius of the bounding sphere of the scope box.
    double radius() const;
    /// Whether the product carries focus `index`'s tag (false for an index
    /// of kFocusBits or more, with focus_bit's debug assertion).
    bool has_focus(std::size_t index) const { return (focus_mask & focus_bit(index)) != 0; }
};

}  // namespace proclod
