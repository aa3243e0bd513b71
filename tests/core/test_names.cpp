// The one "did you mean" rule (core/names.hpp) that every reader of user
// names uses: rules, LoD configurations, keep expressions, the CLI.
#include "core/names.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

using namespace proclod;

namespace {

using Names = std::vector<std::string>;

TEST(Names, NearMeansFewEditsAndALetterOfEachLeft) {
    EXPECT_TRUE(is_near_name("fov", "fov_y"));     // 2 edits, 3 letters: still near
    EXPECT_TRUE(is_near_name("mx", "max"));        // 1 edit of 2 letters
    EXPECT_TRUE(is_near_name("heigth", "height"));
    EXPECT_TRUE(is_near_name("Windw", "window"));  // case does not count
    EXPECT_FALSE(is_near_name("x", "pi"));         // nothing of 'x' would be left
    EXPECT_FALSE(is_near_name("x", "y"));
    EXPECT_FALSE(is_near_name("ab", "cd"));
    EXPECT_FALSE(is_near_name("render", "camera"));
    // Long names allow a third of their length, at least 2.
    EXPECT_TRUE(is_near_name("ScrenSizLoD", "ScreenSize_LoD"));  // 3 edits of 11 letters
    EXPECT_FALSE(is_near_name("abcd", "xyzd"));                  // 3 edits of 4
    EXPECT_FALSE(is_near_name("frobnicate", "derive"));
}

TEST(Names, NearestComeFirstAndTiesKeepPoolOrder) {
    const Names pool{"wall", "Window", "Windows", "door", "Wind"};
    EXPECT_EQ(nearest_names("windw", pool), (Names{"Window", "Wind", "Windows"}));
    EXPECT_EQ(nearest_names("windw", pool, 1), (Names{"Window"}));
    EXPECT_EQ(nearest_names("windw", {"Windows", "Window"}, 1), (Names{"Window"}));
    EXPECT_EQ(nearest_names("a", {"b", "a", "a"}), (Names{"a"}));
    EXPECT_TRUE(nearest_names("xyzzy", pool).empty());
    // Near or not, for a list of the nearest.
    EXPECT_EQ(ranked_names("xyzzy", Names{"Window", "Wall", "Door"}), (Names{"Wall", "Door", "Window"}));
}

TEST(Names, DidYouMeanFormatsThePicks) {
    EXPECT_EQ(did_you_mean(Names{}), "");
    EXPECT_EQ(did_you_mean(Names{"max"}), "; did you mean 'max'?");
    EXPECT_EQ(did_you_mean(Names{"a", "b"}), "; did you mean 'a' or 'b'?");
    EXPECT_EQ(did_you_mean(Names{"camera"}, "[", "]"), "; did you mean [camera]?");
}

}  // namespace
