// The cap on kept diagnostics: counts stay exact, and errors reported after a
// flood of warnings are still shown.
#include "proclod/diagnostics.hpp"

#include <gtest/gtest.h>

using namespace proclod;

TEST(Diagnostics, AFloodOfWarningsDoesNotHideTheError) {
    Diagnostics d;
    const std::string* f = intern_path("flood.cga");
    for (int i = 0; i < 30000; ++i) d.warning(SourceLoc{f, i + 1, 1}, "warning " + std::to_string(i));
    d.error(SourceLoc{f, 40000, 1}, "the error");
    EXPECT_EQ(d.warning_count(), 30000);
    EXPECT_EQ(d.error_count(), 1);
    const auto all = d.all();
    EXPECT_LT(all.size(), 2100u);
    EXPECT_EQ(all.back().message, "the error");
    EXPECT_EQ(all.back().severity, Severity::Error);
}
