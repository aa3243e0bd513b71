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

std::optional<glm::dvec4> parse_hex_color_opacity(std::string_view text) {
    if (text.size() == 7) {
        const std::optional<glm::dvec3> rgb = parse_hex_color(text);
        if (!rgb) return std::nullopt;
        return glm::dvec4(*rgb, 1.0);
    }
    if (text.size() != 9 || text[0] != '#') return std::nullopt;
    glm::dvec4 out;
    for (int k = 0; k < 4; ++k) {
        const int hi = hex_digit(text[std::size_t(1 + 2 * k)]), lo = hex_digit(text[std::size_t(2 + 2 * k)]);
        if (hi < 0 || lo < 0) return std::nullopt;
        out[k] = double(hi * 16 + lo) / 255.0;
    }
    return out;
}

}  // namespace proclod::geometry
