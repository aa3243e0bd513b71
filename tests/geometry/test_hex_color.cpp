// "#rrggbb" colours of the geometry kernel (geometry/color.hpp).
#include "geometry/color.hpp"

#include <gtest/gtest.h>

using namespace proclod;

namespace {

TEST(HexColor, ReadsSixHexDigitsOfEitherCase) {
    EXPECT_EQ(geometry::parse_hex_color("#ff8000"), glm::dvec3(1.0, 128.0 / 255.0, 0.0));
    EXPECT_EQ(geometry::parse_hex_color("#A0522d"), glm::dvec3(160.0, 82.0, 45.0) / 255.0);
    EXPECT_EQ(geometry::parse_hex_color("#000000"), glm::dvec3(0.0));
    for (const char* bad : {"", "#", "ff8000", "#ff800", "#ff80000", "#gg0000", "#ff 800", " #ff8000", "#abc"})
        EXPECT_FALSE(geometry::parse_hex_color(bad)) << bad;
}

}  // namespace
