// Colours as users write them.
#include "geometry/color.hpp"

#include "core/text.hpp"

namespace proclod::geometry {

std::optional<glm::dvec3> parse_hex_color(std::string_view text) {
    if (text.size() != 7 || text[0] != '#') return std::nullopt;
    unsigned v = 0;
    for (std::size_t i = 1; i < 7; ++i) {
        const int d = hex_digit(text[i]);
        if (d < 0) return std::nullopt;
        v = v * 16 + unsigned(d);
    }
    return glm::dvec3(double((v >> 16) & 255), double((v >> 8) & 255), double(v & 255)) / 255.0;
}

}  // namespace proclod::geometry
