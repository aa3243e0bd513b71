// Colours as users write them (rules, lot maps): "#rrggbb", sRGB-encoded.
// Material::color is linear (srgb_to_linear, proclod/model.hpp).
#pragma once

#include "proclod/geometry.hpp"

#include <optional>
#include <string_view>

namespace proclod::geometry {

/// The sRGB components (each 0..1) of "#rrggbb" (hex digits of either case),
/// or nullopt for any other text. What CGA's color("#rrggbb") and
/// set(material.color, "#rrggbb") accept.
std::optional<glm::dvec3> parse_hex_color(std::string_view text);

/// The sRGB components and opacity (each 0..1) of "#rrggbb" (opacity 1) or
/// "#rrggbboo", or nullopt for any other text: what CGA's color(hexValue)
/// accepts.
std::optional<glm::dvec4> parse_hex_color_opacity(std::string_view text);

}  // namespace proclod::geometry
