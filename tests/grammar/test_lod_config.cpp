// Tests for the LoD configuration reader (src/lod/config.cpp): fields read
// back, defaults, every error with its file:line:col, keep/select offset
// mapping, camera path sampling and glob matching. Line and column numbers
// below are counted by hand in the literal configs (line numbers are noted
// at the end of each line of text).
#include "grammar/lod_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace proclod {
namespace {

namespace fs = std::filesystem;

struct Result {
    bool ok = false;
    LodConfig cfg;
    std::vector<std::string> errors;  ///< Diagnostic::str() of every error, in report order
};

Result parse(std::string_view text, const std::string& path = "cfg.toml") {
    Result r;
    Diagnostics diags;
    r.ok = parse_lod_config(text, path, r.cfg, diags);
    for (const Diagnostic& d : diags.all())
        if (d.severity == Severity::Error) r.errors.push_back(d.str());
    return r;
}

std::string all_errors(const Result& r) {
    std::string s;
    for (const std::string& e : r.errors) s += "\n  " + e;
    return s.empty() ? "\n  (no errors)" : s;
}

// True when reading failed and one error is "cfg.toml:line:col: error: ..."
// containing `text`.
::testing::AssertionResult has_error(const Result& r, int line, int col, std::string_view text) {
    if (r.ok) return ::testing::AssertionFailure() << "the config was accepted";
    const std::string prefix = "cfg.toml:" + std::to_string(line) + ":" + std::to_string(col) + ": error: ";
    for (const std::string& e : r.errors)
        if (e.rfind(prefix, 0) == 0 && e.find(text) != std::string::npos) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "no error " << prefix << "..." << text << "... among:" << all_errors(r);
}

void expect_vec(const vec3& got, const vec3& want, double tol = 1e-12) {
    EXPECT_NEAR(got.x, want.x, tol);
    EXPECT_NEAR(got.y, want.y, tol);
    EXPECT_NEAR(got.z, want.z, tol);
}

void expect_loc(const SourceLoc& loc, int line, int col) {
    EXPECT_EQ(loc.line, line);
    EXPECT_EQ(loc.column, col);
}

// A valid camera on lines 1-3 and a valid [lod] on the two lines after
// whatever comes between.
const std::string kCamera = "[camera]\nposition = [0, 2, 10]\nlook_at = [0, 2, 0]\n";
const std::string kLod = "[lod]\nkeep = \"100\"\n";

// ------------------------------------------------------------ read back

TEST(LodConfig, FullFileReadsBackEveryField) {
    const std::string text =
        "# LoD for the house\n"                           // 1
        "[camera]\n"                                      // 2
        "position = [30.0, 1.7, 40.0]\n"                  // 3
        "look_at  = [0.0, 8.0, 0.0]\n"                    // 4
        "fov_y    = 45.5\n"                               // 5
        "resolution = [1280, 720]\n"                      // 6
        "\n"                                              // 7
        "[focus.door]\n"                                  // 8
        "select = \"Door\"\n"                             // 9
        "[focus.ground_windows]\n"                        // 10
        "select = \"Bottom and Window\"\n"                // 11
        "[focus.alpha]\n"                                 // 12
        "select = 'Roof'\n"                               // 13
        "\n"                                              // 14
        "[lod]\n"                                         // 15
        "targets  = [\"Window*\", \"Door?\"]\n"           // 16
        "min_keep = 12.5\n"                               // 17
        "levels   = 40\n"                                 // 18
        "cache = \"cache/lod\"\n"                         // 19
        "keep = \"\"\"\n"                                 // 20
        "let a = ScreenSize_LoD(camera, prod, full_px = 300, min_px = 4);\n"  // 21
        "max(a, 0)\n"                                     // 22
        "\"\"\"\n";                                       // 23
    const Result r = parse(text, "/work/proj/lod.toml");
    ASSERT_TRUE(r.ok) << all_errors(r);
    const LodConfig& c = r.cfg;
    EXPECT_EQ(c.path, "/work/proj/lod.toml");

    expect_vec(c.camera.position, {30.0, 1.7, 40.0}, 0.0);
    expect_vec(c.camera.look_at, {0.0, 8.0, 0.0}, 0.0);
    EXPECT_EQ(c.camera.fov_y, 45.5);
    EXPECT_EQ(c.camera.width, 1280);
    EXPECT_EQ(c.camera.height, 720);
    EXPECT_TRUE(c.keys.empty());
    EXPECT_EQ(c.frames, 1);
    EXPECT_EQ(c.frame_count(), 1);

    // File order, which is not toml++'s (alphabetical) order.
    ASSERT_EQ(c.focus.size(), 3u);
    EXPECT_EQ(c.focus[0].name, "door");
    EXPECT_EQ(c.focus[0].select, "Door");
    expect_loc(c.focus[0].loc, 9, 11);  // the D after `select = "`
    expect_loc(c.focus[0].name_loc, 8, 8);
    EXPECT_EQ(c.focus[1].name, "ground_windows");
    EXPECT_EQ(c.focus[1].select, "Bottom and Window");
    expect_loc(c.focus[1].loc, 11, 11);
    EXPECT_EQ(c.focus[2].name, "alpha");
    EXPECT_EQ(c.focus[2].select, "Roof");
    expect_loc(c.focus[2].loc, 13, 11);
    EXPECT_EQ(*c.focus[0].loc.file, "/work/proj/lod.toml");

    EXPECT_EQ(c.targets, (std::vector<std::string>{"Window*", "Door?"}));
    expect_loc(c.targets_loc, 16, 12);
    EXPECT_EQ(c.min_keep, 12.5);
    EXPECT_EQ(c.levels, 40);
    ASSERT_TRUE(c.cache_dir.has_value());
    EXPECT_EQ(*c.cache_dir, "/work/proj/cache/lod");
    EXPECT_EQ(c.keep, "let a = ScreenSize_LoD(camera, prod, full_px = 300, min_px = 4);\nmax(a, 0)\n");
    expect_loc(c.keep_loc, 21, 1);  // toml++ drops the newline after the opening """
}

TEST(LodConfig, DefaultsWhenOmitted) {
    const Result r = parse(kCamera + kLod);
    ASSERT_TRUE(r.ok) << all_errors(r);
    const LodConfig& c = r.cfg;
    expect_vec(c.camera.position, {0, 2, 10}, 0.0);
    expect_vec(c.camera.look_at, {0, 2, 0}, 0.0);
    EXPECT_EQ(c.camera.fov_y, 60.0);
    EXPECT_EQ(c.camera.width, 1920);
    EXPECT_EQ(c.camera.height, 1080);
    EXPECT_TRUE(c.focus.empty());
    EXPECT_EQ(c.targets, std::vector<std::string>{"*"});
    expect_loc(c.targets_loc, 4, 1);  // defaulted: the [lod] header
    EXPECT_EQ(c.min_keep, 10.0);
    EXPECT_EQ(c.levels, 20);
    EXPECT_FALSE(c.cache_dir.has_value());
    EXPECT_EQ(c.keep, "100");
    expect_loc(c.keep_loc, 5, 9);
    EXPECT_EQ(c.frame_count(), 1);
    EXPECT_EQ(c.time_at_frame(0), 0.0);
    expect_vec(c.camera_at_frame(0).position, c.camera.position, 0.0);
}

TEST(LodConfig, IntegersAcceptedWhereFloatsAreExpected) {
    const Result r = parse("[camera]\nposition = [30, 2, -40]\nlook_at = [0, 8, 0]\nfov_y = 45\n"
                           "[lod]\nmin_keep = 5\nkeep = \"1\"\n");
    ASSERT_TRUE(r.ok) << all_errors(r);
    expect_vec(r.cfg.camera.position, {30, 2, -40}, 0.0);
    EXPECT_EQ(r.cfg.camera.fov_y, 45.0);
    EXPECT_EQ(r.cfg.min_keep, 5.0);
}

TEST(LodConfig, InlineTablesAndLiteralStrings) {
    const Result r = parse("camera = { position = [1, 2, 3], look_at = [4, 5, 6] }\n"
                           "lod = { keep = 'max(1, 2)', levels = 0 }\n");
    ASSERT_TRUE(r.ok) << all_errors(r);
    expect_vec(r.cfg.camera.look_at, {4, 5, 6}, 0.0);
    EXPECT_EQ(r.cfg.levels, 0);
    EXPECT_EQ(r.cfg.keep, "max(1, 2)");
    expect_loc(r.cfg.keep_loc, 2, 17);
}

TEST(LodConfig, RelativeCacheWithoutFolderAndAbsoluteCache) {
    Result r = parse(kCamera + "[lod]\nkeep = \"1\"\ncache = \"./a/../lodcache\"\n", "lod.toml");
    ASSERT_TRUE(r.ok) << all_errors(r);
    EXPECT_EQ(*r.cfg.cache_dir, "lodcache");
    r = parse(kCamera + "[lod]\nkeep = \"1\"\ncache = \"/var/cache/x\"\n", "/work/proj/lod.toml");
    ASSERT_TRUE(r.ok) << all_errors(r);
    EXPECT_EQ(*r.cfg.cache_dir, "/var/cache/x");
}

// ------------------------------------------------------------ errors

TEST(LodConfig, BadTomlReportsTomlMessageAndPosition) {
    Result r = parse("[camera]\nposition = [0, 2,, 10]\n");
    EXPECT_TRUE(has_error(r, 2, 18, "invalid TOML"));
    EXPECT_TRUE(has_error(r, 2, 18, "comma"));
    EXPECT_EQ(r.errors.size(), 1u);
    r = parse(kCamera + "[lod]\nlevels = @\n");
    EXPECT_TRUE(has_error(r, 5, 10, "invalid TOML"));
}

TEST(LodConfig, UnknownTopLevelTablesAndKeys) {
    const Result r = parse("[cmaera]\nposition = [0, 2, 10]\n"  // 1-2
                           "[lod]\nkeep = \"1\"\n"               // 3-4
                           "[render]\nx = 1\n"                   // 5-6
                           "", "cfg.toml");
    EXPECT_TRUE(has_error(r, 1, 2, "unknown table [cmaera]; did you mean [camera]?"));
    EXPECT_TRUE(has_error(r, 5, 2, "unknown table [render]; expected one of [camera], [focus], [lod]"));
    EXPECT_TRUE(has_error(r, 1, 1, "missing [camera]"));

    const Result k = parse("lods = 3\n" + kCamera + kLod);
    EXPECT_TRUE(has_error(k, 1, 1, "unknown top-level key 'lods'; did you mean 'lod'?"));
}

TEST(LodConfig, UnknownKeysNameTheNearestValidKey) {
    const std::string text =
        "[camera]\n"                       // 1
        "position = [0, 2, 10]\n"          // 2
        "look_at = [0, 2, 0]\n"            // 3
        "fov = 50\n"                       // 4
        "[focus.door]\n"                   // 5
        "select = \"Door\"\n"              // 6
        "  selct = \"Window\"\n"           // 7
        "[lod]\n"                          // 8
        "keep = \"1\"\n"                   // 9
        "min_kep = 5\n"                    // 10
        "colour = 3\n";                    // 11
    const Result r = parse(text);
    EXPECT_TRUE(has_error(r, 4, 1, "unknown key 'fov' in [camera]; did you mean 'fov_y'?"));
    EXPECT_TRUE(has_error(r, 7, 3, "unknown key 'selct' in [focus.door]; did you mean 'select'?"));
    EXPECT_TRUE(has_error(r, 10, 1, "unknown key 'min_kep' in [lod]; did you mean 'min_keep'?"));
    EXPECT_TRUE(has_error(r, 11, 1,
                          "unknown key 'colour' in [lod]; expected one of 'targets', 'min_keep', 'levels', 'keep', "
                          "'cache'"));
    EXPECT_EQ(r.errors.size(), 4u) << all_errors(r);
    // Reported in file order although found section by section.
    EXPECT_NE(r.errors[0].find("cfg.toml:4:1:"), std::string::npos);
    EXPECT_NE(r.errors[3].find("cfg.toml:11:1:"), std::string::npos);

    const Result k = parse("[camera]\n"                                            // 1
                           "[[camera.keys]]\nt = 0\nposition = [0, 0, 0]\nlook_at = [1, 0, 0]\n"  // 2-5
                           "[[camera.keys]]\nt = 1\npositon = [1, 0, 0]\nlook_at = [2, 0, 0]\n"   // 6-9
                           + kLod);
    EXPECT_TRUE(has_error(k, 8, 1, "unknown key 'positon' in [[camera.keys]]; did you mean 'position'?"));
    EXPECT_TRUE(has_error(k, 6, 1, "[[camera.keys]] entry is missing 'position'"));
}

TEST(LodConfig, WrongTypesAndRanges) {
    const std::string text =
        "[camera]\n"                         // 1
        "position = [0, 2]\n"                // 2
        "look_at = [0, \"up\", 0]\n"         // 3
        "fov_y = 180\n"                      // 4
        "resolution = [1920, 0]\n"           // 5
        + kLod;                              // 6-7
    const Result r = parse(text);
    EXPECT_TRUE(has_error(r, 2, 12, "'position' must be an array of 3 numbers"));
    EXPECT_TRUE(has_error(r, 3, 15, "'look_at' must be an array of 3 numbers"));
    EXPECT_TRUE(has_error(r, 4, 9, "'fov_y' must be between 0 and 180 degrees (exclusive), got 180"));
    EXPECT_TRUE(has_error(r, 5, 21, "'resolution' must be [width, height], 2 integers from 1 to 100000"));
    EXPECT_EQ(r.errors.size(), 4u) << all_errors(r);

    Result s = parse(kCamera + "fov_y = \"wide\"\nresolution = [1920.0, 1080]\n" + kLod);
    EXPECT_TRUE(has_error(s, 4, 9, "'fov_y' must be a number of degrees"));
    EXPECT_TRUE(has_error(s, 5, 15, "'resolution' must be [width, height], 2 integers"));
    s = parse(kCamera + "fov_y = 0\nresolution = [1920, 1080, 3]\n" + kLod);
    EXPECT_TRUE(has_error(s, 4, 9, "got 0"));
    EXPECT_TRUE(has_error(s, 5, 14, "'resolution' must be [width, height]"));
    s = parse(kCamera + "resolution = [-1920, 1080]\n" + kLod);
    EXPECT_TRUE(has_error(s, 4, 15, "'resolution' must be [width, height]"));
    s = parse("camera = 3\n" + kLod);
    EXPECT_TRUE(has_error(s, 1, 10, "'camera' must be a table"));
}

TEST(LodConfig, NonFiniteValuesAreErrors) {
    const std::string text =
        "[camera]\n"                         // 1
        "position = [0, nan, 10]\n"          // 2
        "look_at = [0, 2, -inf]\n"           // 3
        "fov_y = inf\n"                      // 4
        "[lod]\n"                            // 5
        "min_keep = nan\n"                   // 6
        "keep = \"1\"\n";                    // 7
    const Result r = parse(text);
    EXPECT_TRUE(has_error(r, 2, 16, "'position' must be finite, got nan"));
    EXPECT_TRUE(has_error(r, 3, 18, "'look_at' must be finite, got -inf"));
    EXPECT_TRUE(has_error(r, 4, 9, "'fov_y' must be finite, got inf"));
    EXPECT_TRUE(has_error(r, 6, 12, "'min_keep' must be finite"));

    const Result k = parse("[camera]\n"
                           "[[camera.keys]]\nt = nan\nposition = [0, 0, 0]\nlook_at = [1, 0, 0]\n"  // 2-5
                           "[[camera.keys]]\nt = 1\nposition = [1, 0, 0]\nlook_at = [2, 0, 0]\n" + kLod);
    EXPECT_TRUE(has_error(k, 3, 5, "'t' must be finite, got nan"));
}

TEST(LodConfig, HugeCameraCoordinatesAreErrors) {
    // Found by fuzz_lod_config: a path key at 8.9e61 m made the centripetal
    // Catmull-Rom interpolation overflow to a non-finite camera.
    const Result k = parse("[camera]\n"
                           "[[camera.keys]]\nt = 0\nposition = [90, 1.7, 8.9e61]\nlook_at = [1, 0, 0]\n"  // 2-5
                           "[[camera.keys]]\nt = 1\nposition = [1, 0, 0]\nlook_at = [2, 0, 0]\n"
                           "[[camera.keys]]\nt = -2e9\nposition = [5, 0, 0]\nlook_at = [2, 0, 0]\n" + kLod);
    EXPECT_TRUE(has_error(k, 4, 22, "'position' coordinates must lie within ±1e9 m, got 8.9e+61"));
    EXPECT_TRUE(has_error(k, 11, 5, "'t' must lie within ±1e9 s"));
    const Result edge = parse("[camera]\nposition = [1e9, 0, -1e9]\nlook_at = [0, 0, 0]\n" + kLod);
    EXPECT_TRUE(edge.ok);
    EXPECT_TRUE(edge.errors.empty());
}

TEST(LodConfig, CameraNeedsExactlyOneOfViewAndPath) {
    Result r = parse("[camera]\nfov_y = 50\n" + kLod);
    EXPECT_TRUE(has_error(r, 1, 1, "[camera] needs either 'position' and 'look_at' or [[camera.keys]]"));
    r = parse("[camera]\nposition = [0, 0, 0]\n" + kLod);
    EXPECT_TRUE(has_error(r, 1, 1, "[camera] is missing 'look_at'"));
    r = parse(kCamera +                                                               // 1-3
              "[[camera.keys]]\nt = 0\nposition = [0, 0, 0]\nlook_at = [1, 0, 0]\n"  // 4-7
              "[[camera.keys]]\nt = 1\nposition = [1, 0, 0]\nlook_at = [2, 0, 0]\n" + kLod);
    EXPECT_TRUE(has_error(r, 2, 12, "[camera] has both 'position'/'look_at' and [[camera.keys]]"));
    r = parse(kLod);
    EXPECT_TRUE(has_error(r, 1, 1, "missing [camera] table"));
    r = parse("[camera]\nposition = [1, 2, 3]\nlook_at = [1, 2, 3]\n" + kLod);
    EXPECT_TRUE(has_error(r, 3, 11, "'look_at' equals 'position'"));
    r = parse(kCamera + "frames = 10\n" + kLod);
    EXPECT_TRUE(has_error(r, 4, 10, "'frames' needs a camera path"));
}

TEST(LodConfig, CameraPathKeysChecked) {
    Result r = parse("[camera]\n[[camera.keys]]\nt = 0\nposition = [0, 0, 0]\nlook_at = [1, 0, 0]\n" + kLod);
    EXPECT_TRUE(has_error(r, 2, 1, "a camera path needs at least 2 [[camera.keys]], got 1"));

    const std::string text =
        "[camera]\n"                                                             // 1
        "frames = 0\n"                                                           // 2
        "[[camera.keys]]\nt = 0.5\nposition = [0, 0, 0]\nlook_at = [1, 0, 0]\n"   // 3-6
        "[[camera.keys]]\nt = 0.5\nposition = [1, 0, 0]\nlook_at = [2, 0, 0]\n"   // 7-10
        "[[camera.keys]]\nt = 2\nposition = [2, 0, 0]\nlook_at = [3, 0, 0]\n"     // 11-14
        "[[camera.keys]]\nt = 1\nposition = [3, 0, 0]\nlook_at = [4, 0, 0]\n"     // 15-18
        + kLod;
    r = parse(text);
    EXPECT_TRUE(has_error(r, 2, 10, "'frames' must be between 1 and 1000000, got 0"));
    EXPECT_TRUE(has_error(r, 8, 5, "t must increase strictly: t = 0.5 follows t = 0.5"));
    EXPECT_TRUE(has_error(r, 16, 5, "t must increase strictly: t = 1 follows t = 2"));
    EXPECT_EQ(r.errors.size(), 3u) << all_errors(r);

    r = parse("[camera]\nkeys = [1, 2]\n" + kLod);
    EXPECT_TRUE(has_error(r, 2, 9, "'keys' must be an array of tables"));
    r = parse("[camera]\nkeys = 5\n" + kLod);
    EXPECT_TRUE(has_error(r, 2, 8, "'keys' must be an array of tables"));
    r = parse("[camera]\n[[camera.keys]]\nposition = [0, 0, 0]\nlook_at = [1, 0, 0]\n"
              "[[camera.keys]]\nt = 1\nposition = [1, 0, 0]\nlook_at = [2, 0, 0]\n" + kLod);
    EXPECT_TRUE(has_error(r, 2, 1, "[[camera.keys]] entry is missing 't'"));
}

TEST(LodConfig, LodSectionChecked) {
    Result r = parse(kCamera + "[lod]\nlevels = 5\n");
    EXPECT_TRUE(has_error(r, 4, 1, "[lod] is missing 'keep'"));
    r = parse(kCamera);
    EXPECT_TRUE(has_error(r, 1, 1, "missing [lod] table"));

    const std::string text = kCamera +   // 1-3
        "[lod]\n"                        // 4
        "min_keep = 101\n"               // 5
        "levels = -1\n"                  // 6
        "keep = \"  \\n \"\n"            // 7
        "targets = [\"*\", 3, \"\"]\n"   // 8
        "cache = \"\"\n";                // 9
    r = parse(text);
    EXPECT_TRUE(has_error(r, 5, 12, "'min_keep' must be between 0 and 100, got 101"));
    EXPECT_TRUE(has_error(r, 6, 10, "'levels' must be between 0 and 1000, got -1"));
    EXPECT_TRUE(has_error(r, 7, 8, "'keep' is empty"));
    EXPECT_TRUE(has_error(r, 8, 17, "'targets' must be an array of strings"));
    EXPECT_TRUE(has_error(r, 8, 20, "empty pattern in 'targets'"));
    EXPECT_TRUE(has_error(r, 9, 9, "'cache' must be a non-empty string"));
    EXPECT_EQ(r.errors.size(), 6u) << all_errors(r);

    r = parse(kCamera + "[lod]\nmin_keep = -0.5\nlevels = 1001\nkeep = 3\n");
    EXPECT_TRUE(has_error(r, 5, 12, "got -0.5"));
    EXPECT_TRUE(has_error(r, 6, 10, "got 1001"));
    EXPECT_TRUE(has_error(r, 7, 8, "'keep' must be a string"));
    r = parse(kCamera + "[lod]\nlevels = 20.0\ntargets = \"*\"\nkeep = \"1\"\n");
    EXPECT_TRUE(has_error(r, 5, 10, "'levels' must be an integer between 0 and 1000"));
    EXPECT_TRUE(has_error(r, 6, 11, "'targets' must be an array of strings"));

    r = parse(kCamera + "[lod]\nmin_keep = 0\nlevels = 1000\ntargets = []\nkeep = \"1\"\n");
    ASSERT_TRUE(r.ok) << all_errors(r);  // both ends of the ranges are allowed
    EXPECT_EQ(r.cfg.levels, 1000);
    EXPECT_TRUE(r.cfg.targets.empty());
}

TEST(LodConfig, FocusChecked) {
    const std::string text = kCamera +   // 1-3
        "[focus.door]\n"                 // 4
        "select = \" \"\n"               // 5
        "[focus.2nd]\n"                  // 6
        "select = \"Window\"\n"          // 7
        "[focus.\"big door\"]\n"         // 8
        "select = \"Door\"\n"            // 9
        "[focus.roof]\n"                 // 10
        "color = 1\n"                    // 11
        "[focus.wall]\n"                 // 12
        "select = 4\n"                   // 13
        + kLod;
    const Result r = parse(text);
    EXPECT_TRUE(has_error(r, 5, 10, "[focus.door] 'select' is empty"));
    EXPECT_TRUE(has_error(r, 6, 8, "focus name '2nd' must be an identifier ([A-Za-z_][A-Za-z0-9_]*)"));
    EXPECT_TRUE(has_error(r, 8, 8, "focus name 'big door' must be an identifier"));
    EXPECT_TRUE(has_error(r, 10, 1, "[focus.roof] is missing 'select'"));
    EXPECT_TRUE(has_error(r, 11, 1, "unknown key 'color' in [focus.roof]"));
    EXPECT_TRUE(has_error(r, 13, 10, "'select' must be a string"));
    EXPECT_EQ(r.errors.size(), 6u) << all_errors(r);

    const Result s = parse(kCamera + "[focus]\ndoor = \"Door\"\n" + kLod);
    EXPECT_TRUE(has_error(s, 5, 8, "[focus.door] must be a table with a 'select'"));
    const Result t = parse("focus = 1\n" + kCamera + kLod);
    EXPECT_TRUE(has_error(t, 1, 9, "'focus' must be a table"));
}

TEST(LodConfig, AtMost64Focus) {
    std::string text = kCamera;  // lines 1-3; focus i on lines 4 + 2i, 5 + 2i
    for (int i = 0; i < 65; ++i) text += "[focus.f" + std::to_string(i) + "]\nselect = \"T\"\n";
    Result r = parse(text + kLod);
    EXPECT_TRUE(has_error(r, 4 + 2 * 64, 8, "too many focus entries: at most 64"));
    text = kCamera;
    for (int i = 0; i < 64; ++i) text += "[focus.f" + std::to_string(i) + "]\nselect = \"T\"\n";
    r = parse(text + kLod);
    ASSERT_TRUE(r.ok) << all_errors(r);
    ASSERT_EQ(r.cfg.focus.size(), 64u);
    EXPECT_EQ(r.cfg.focus[10].name, "f10");  // file order: f10 after f9, not after f1
}

TEST(LodConfig, SeveralErrorsInOneRun) {
    const std::string text =
        "[camera]\n"                   // 1
        "position = [0, 2, 10]\n"      // 2
        "look_at = [0, 2]\n"           // 3
        "[focus.x]\n"                  // 4
        "select = \"\"\n"              // 5
        "[lod]\n"                      // 6
        "levels = 5000\n";             // 7
    const Result r = parse(text);
    ASSERT_EQ(r.errors.size(), 4u) << all_errors(r);
    EXPECT_TRUE(has_error(r, 3, 11, "'look_at'"));
    EXPECT_TRUE(has_error(r, 5, 10, "'select' is empty"));
    EXPECT_TRUE(has_error(r, 6, 1, "missing 'keep'"));
    EXPECT_TRUE(has_error(r, 7, 10, "'levels'"));
}

// ------------------------------------------------------------ files

class LodConfigFile : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() / ("proclod_cfg_" + std::to_string(::getpid()) + "_" + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string write(const std::string& name, const std::string& text) const {
        const std::string p = (dir_ / name).string();
        std::ofstream(p, std::ios::binary) << text;
        return p;
    }
    fs::path dir_;
};

TEST_F(LodConfigFile, LoadsFileAndResolvesCacheBesideIt) {
    const std::string p = write("lod.toml", kCamera + "[lod]\nkeep = \"50\"\ncache = \"lodcache\"\n");
    LodConfig cfg;
    Diagnostics diags;
    ASSERT_TRUE(load_lod_config(p, cfg, diags));
    EXPECT_EQ(cfg.path, p);
    EXPECT_EQ(cfg.keep, "50");
    EXPECT_EQ(*cfg.keep_loc.file, p);
    EXPECT_EQ(*cfg.cache_dir, (dir_ / "lodcache").string());
}

TEST_F(LodConfigFile, MissingFileOrDirectoryNamesThePath) {
    const std::string p = (dir_ / "nope.toml").string();
    LodConfig cfg;
    Diagnostics diags;
    EXPECT_FALSE(load_lod_config(p, cfg, diags));
    ASSERT_EQ(diags.error_count(), 1);
    EXPECT_EQ(diags.all()[0].str().rfind(p + ": error: cannot read LoD config", 0), 0u) << diags.all()[0].str();

    Diagnostics d2;
    EXPECT_FALSE(load_lod_config(dir_.string(), cfg, d2));
    ASSERT_EQ(d2.error_count(), 1);
    EXPECT_NE(d2.all()[0].str().find(dir_.string() + ": error: cannot read LoD config: it is a directory"),
              std::string::npos);
}

TEST_F(LodConfigFile, RefusesFilesOver16MiB) {
    // A comment line padded to just over the limit: valid TOML otherwise.
    std::string big = kCamera + kLod + "#";
    big.resize(kMaxLodConfigBytes + 1, 'x');
    const std::string p = write("big.toml", big);
    LodConfig cfg;
    Diagnostics diags;
    EXPECT_FALSE(load_lod_config(p, cfg, diags));
    ASSERT_EQ(diags.error_count(), 1);
    EXPECT_NE(diags.all()[0].str().find("larger than 16 MiB"), std::string::npos);

    Diagnostics d2;
    EXPECT_FALSE(parse_lod_config(big, "big.toml", cfg, d2));
    EXPECT_EQ(d2.error_count(), 1);

    big.resize(kMaxLodConfigBytes);  // exactly at the limit: read
    Diagnostics d3;
    EXPECT_TRUE(load_lod_config(write("limit.toml", big), cfg, d3));
}

// ------------------------------------------------------------ offsets

TEST(LodConfig, KeepLocationOnMultiLineKeep) {
    const std::string text = kCamera +           // 1-3
        "[lod]\n"                                // 4
        "keep = \"\"\"\n"                        // 5
        "let a = ScreenSize_LoD(camera, prod, full_px = 300, min_px = 4);\n"  // 6
        "  max(a, 0)\n"                          // 7
        "\"\"\"\n";                              // 8
    const Result r = parse(text);
    ASSERT_TRUE(r.ok) << all_errors(r);
    const LodConfig& c = r.cfg;
    expect_loc(c.keep_location(0), 6, 1);
    expect_loc(c.keep_location(c.keep.find("ScreenSize")), 6, 9);
    expect_loc(c.keep_location(c.keep.find("max")), 7, 3);
    expect_loc(c.keep_location(c.keep.find("0)")), 7, 10);
    expect_loc(c.keep_location(c.keep.find('\n')), 6, 65);  // the line end itself
    expect_loc(c.keep_location(c.keep.size()), 8, 1);       // the closing quotes
    expect_loc(c.keep_location(c.keep.size() + 10), 8, 1);
    EXPECT_EQ(*c.keep_location(3).file, "cfg.toml");
}

TEST(LodConfig, KeepLocationThroughEscapesCrlfAndLineEndingBackslash) {
    // keep = "a\tb + c" with a backslash-t escape: 'a' col 9, '\t' 10, 'b' 12, 'c' 16, end 17.
    Result r = parse(kCamera + "[lod]\nkeep = \"a\\tb + c\"\n");
    ASSERT_TRUE(r.ok) << all_errors(r);
    ASSERT_EQ(r.cfg.keep, "a\tb + c");
    expect_loc(r.cfg.keep_location(0), 5, 9);
    expect_loc(r.cfg.keep_location(1), 5, 10);
    expect_loc(r.cfg.keep_location(2), 5, 12);
    expect_loc(r.cfg.keep_location(6), 5, 16);
    expect_loc(r.cfg.keep_location(7), 5, 17);

    // Columns count characters: 'é' is 2 bytes but 1 column; \u00e9 is 6 columns for 2 bytes.
    r = parse(kCamera + "[lod]\nkeep = \"é + \\u00e9 + x\"\n");
    ASSERT_TRUE(r.ok) << all_errors(r);
    ASSERT_EQ(r.cfg.keep, "é + é + x");
    expect_loc(r.cfg.keep_location(1), 5, 9);    // inside the first é
    expect_loc(r.cfg.keep_location(2), 5, 10);   // the space after it
    expect_loc(r.cfg.keep_location(5), 5, 13);   // the escape's backslash
    expect_loc(r.cfg.keep_location(7), 5, 19);   // the space after the escape
    expect_loc(r.cfg.keep_location(10), 5, 22);  // x

    // Line-ending backslashes drop the newline and the indentation after it.
    r = parse(kCamera + "[lod]\n"    // 4
                        "keep = \"\"\"\\\n"  // 5: keep = """\   .
                        "       max(1, \\\n"  // 6
                        "       2)\"\"\"\n"); // 7
    ASSERT_TRUE(r.ok) << all_errors(r);
    ASSERT_EQ(r.cfg.keep, "max(1, 2)");
    expect_loc(r.cfg.keep_location(0), 6, 8);
    expect_loc(r.cfg.keep_location(7), 7, 8);
    expect_loc(r.cfg.keep_location(9), 7, 10);

    // CRLF line ends read as "\n"; the CR is where the line ends.
    r = parse("[camera]\r\nposition = [0, 2, 10]\r\nlook_at = [0, 2, 0]\r\n[lod]\r\nkeep = '''\r\nab\r\ncd'''\r\n");
    ASSERT_TRUE(r.ok) << all_errors(r);
    ASSERT_EQ(r.cfg.keep, "ab\ncd");
    expect_loc(r.cfg.keep_location(0), 6, 1);
    expect_loc(r.cfg.keep_location(2), 6, 3);
    expect_loc(r.cfg.keep_location(3), 7, 1);
    expect_loc(r.cfg.keep_location(5), 7, 3);
}

TEST(LodConfig, KeepLocationOfHandMadeConfigCountsFromKeepLoc) {
    LodConfig c;
    c.keep = "ab\ncé d";
    c.keep_loc = SourceLoc{intern_path("x.toml"), 5, 3};
    expect_loc(c.keep_location(1), 5, 4);
    expect_loc(c.keep_location(3), 6, 1);
    expect_loc(c.keep_location(5), 6, 2);  // inside é
    expect_loc(c.keep_location(6), 6, 3);
    expect_loc(c.keep_location(7), 6, 4);
    expect_loc(c.keep_location(99), 6, 5);
}

TEST(LodConfig, SelectLocationMapsIntoTheFocusString) {
    const Result r = parse(kCamera + "[focus.low]\nselect = \"Bottom and Windw\"\n" + kLod);
    ASSERT_TRUE(r.ok) << all_errors(r);
    const FocusSpec& f = r.cfg.focus.at(0);
    expect_loc(f.select_location(0), 5, 11);
    expect_loc(f.select_location(f.select.find("Windw")), 5, 22);
}

TEST(LodConfig, ByteOrderMarkIsNotAColumn) {
    const Result r = parse("\xEF\xBB\xBF" + kCamera + "[lod]\nkeep = \"1\"\n");
    ASSERT_TRUE(r.ok) << all_errors(r);
    expect_loc(r.cfg.keep_loc, 5, 9);
}

// ------------------------------------------------------------ camera path

std::string key_text(double t, const vec3& p, const vec3& l) {
    auto v = [](const vec3& x) {
        return "[" + std::to_string(x.x) + ", " + std::to_string(x.y) + ", " + std::to_string(x.z) + "]";
    };
    return "[[camera.keys]]\nt = " + std::to_string(t) + "\nposition = " + v(p) + "\nlook_at = " + v(l) + "\n";
}

TEST(LodConfig, TwoKeyPathIsLinear) {
    const vec3 p0{0, 2, 10}, p1{8, 6, -2}, l0{0, 0, 0}, l1{4, 0, -4};
    const Result r = parse("[camera]\nfov_y = 40\nframes = 5\n" + key_text(0, p0, l0) + key_text(1, p1, l1) + kLod);
    ASSERT_TRUE(r.ok) << all_errors(r);
    const LodConfig& c = r.cfg;
    ASSERT_EQ(c.keys.size(), 2u);
    EXPECT_EQ(c.frame_count(), 5);
    expect_vec(c.camera.position, p0, 0.0);  // the first frame
    expect_vec(c.camera_at_frame(0).position, p0, 0.0);
    expect_vec(c.camera_at_frame(0).look_at, l0, 0.0);
    expect_vec(c.camera_at_frame(4).position, p1, 0.0);
    expect_vec(c.camera_at_frame(4).look_at, l1, 0.0);
    expect_vec(c.camera_at_frame(2).position, {4, 4, 4});  // (p0 + p1) / 2
    expect_vec(c.camera_at_frame(2).look_at, {2, 0, -2});
    expect_vec(c.camera_at_frame(1).position, {2, 3, 7});  // p0 + (p1 - p0) / 4
    EXPECT_EQ(c.camera_at_frame(3).fov_y, 40.0);
    EXPECT_EQ(c.time_at_frame(1), 0.25);
    // Out-of-range frames clamp.
    expect_vec(c.camera_at_frame(-3).position, p0, 0.0);
    expect_vec(c.camera_at_frame(99).position, p1, 0.0);
}

TEST(LodConfig, FramesDefaultToOnePerKeyAndSpanTheKeysEvenly) {
    const Result r = parse("[camera]\n" + key_text(2, {0, 0, 0}, {0, 0, -1}) + key_text(3, {1, 0, 0}, {1, 0, -1}) +
                           key_text(6, {2, 0, 0}, {2, 0, -1}) + kLod);
    ASSERT_TRUE(r.ok) << all_errors(r);
    EXPECT_EQ(r.cfg.frames, 3);
    EXPECT_EQ(r.cfg.time_at_frame(0), 2.0);
    EXPECT_EQ(r.cfg.time_at_frame(1), 4.0);  // evenly in t, not one frame per key
    EXPECT_EQ(r.cfg.time_at_frame(2), 6.0);
}

TEST(LodConfig, FourKeyPathPassesThroughEveryKeyAtItsT) {
    const std::vector<CameraKey> want = {
        {0.0, {0, 2, 0}, {0, 0, -5}},
        {0.5, {10, 3, 1}, {5, 0, -5}},
        {2.0, {12, 8, -6}, {5, 1, -9}},
        {3.0, {-4, 2, -9}, {0, 0, -12}},
    };
    std::string text = "[camera]\nframes = 7\n";
    for (const CameraKey& k : want) text += key_text(k.t, k.position, k.look_at);
    const Result r = parse(text + kLod);
    ASSERT_TRUE(r.ok) << all_errors(r);
    for (const CameraKey& k : want) {
        expect_vec(r.cfg.camera_at(k.t).position, k.position, 1e-9);
        expect_vec(r.cfg.camera_at(k.t).look_at, k.look_at, 1e-9);
        // A curve, not a jump: just before and after the key it is still there.
        for (double dt : {-1e-7, 1e-7}) {
            const double t = std::clamp(k.t + dt, 0.0, 3.0);
            EXPECT_LT(glm::length(r.cfg.camera_at(t).position - k.position), 1e-4) << "t = " << t;
        }
    }
    // Frames 0, 7/... land at t = 0, 0.5, 1, ...: frame 1 is key 1, frame 4 key 2, frame 6 key 3.
    expect_vec(r.cfg.camera_at_frame(1).position, want[1].position, 1e-9);
    expect_vec(r.cfg.camera_at_frame(4).position, want[2].position, 1e-9);
    expect_vec(r.cfg.camera_at_frame(6).position, want[3].position, 1e-9);
}

TEST(LodConfig, PathIsCentripetalCatmullRom) {
    // Symmetric keys (0,0) (1,1) (2,1) (3,0) at t = 0..3. At t = 1.5, the
    // middle segment's Hermite form gives p = (p1 + p2) / 2 + (m1 - m2) / 8,
    // with centripetal knot gaps a = |p1 - p0|^(1/2) = 2^(1/4), b = 1, and
    // tangent y m1.y = b (1/a - 1/(a + b)) = -m2.y, so
    // y = 1 + 1 / (4 a (a + 1)) (uniform Catmull-Rom would give 1.125).
    std::string text = "[camera]\n";
    text += key_text(0, {0, 0, 0}, {0, 0, -5});
    text += key_text(1, {1, 1, 0}, {0, 0, -5});
    text += key_text(2, {2, 1, 0}, {0, 0, -5});
    text += key_text(3, {3, 0, 0}, {0, 0, -5});
    const Result r = parse(text + kLod);
    ASSERT_TRUE(r.ok) << all_errors(r);
    const double a = std::pow(2.0, 0.25);
    expect_vec(r.cfg.camera_at(1.5).position, {1.5, 1.0 + 1.0 / (4.0 * a * (a + 1.0)), 0.0}, 1e-12);
    expect_vec(r.cfg.camera_at(1.5).look_at, {0, 0, -5}, 0.0);  // a still target stays still
}

TEST(LodConfig, EvenlySpacedCollinearKeysMoveAtConstantSpeed) {
    // Keys x = 2t: Catmull-Rom with equal knot gaps reproduces a line, also
    // in the end segments (mirrored neighbours).
    std::string text = "[camera]\n";
    for (int i = 0; i < 4; ++i) text += key_text(i, {2.0 * i, 1, 0}, {2.0 * i, 1, -10});
    const Result r = parse(text + kLod);
    ASSERT_TRUE(r.ok) << all_errors(r);
    for (double t : {0.25, 1.3, 2.9}) expect_vec(r.cfg.camera_at(t).position, {2 * t, 1, 0}, 1e-12);
}

TEST(LodConfig, EqualConsecutiveKeysHoldStill) {
    std::string text = "[camera]\n";
    text += key_text(0, {0, 0, 0}, {0, 0, -1});
    text += key_text(1, {5, 0, 0}, {0, 0, -1});
    text += key_text(2, {5, 0, 0}, {0, 0, -1});
    text += key_text(3, {9, 0, 3}, {0, 0, -1});
    const Result r = parse(text + kLod);
    ASSERT_TRUE(r.ok) << all_errors(r);
    expect_vec(r.cfg.camera_at(1.5).position, {5, 0, 0}, 0.0);
    for (double t : {0.5, 2.5}) {
        const vec3 p = r.cfg.camera_at(t).position;
        EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    }
}

// ------------------------------------------------------------ globs

TEST(LodConfig, GlobMatch) {
    EXPECT_TRUE(glob_match("*", ""));
    EXPECT_TRUE(glob_match("*", "Window"));
    EXPECT_TRUE(glob_match("Window", "Window"));
    EXPECT_FALSE(glob_match("Window", "window"));  // case-sensitive
    EXPECT_FALSE(glob_match("Window", "Windows"));  // whole name
    EXPECT_TRUE(glob_match("Win*", "Window"));
    EXPECT_TRUE(glob_match("Win*", "Win"));
    EXPECT_TRUE(glob_match("*dow", "Window"));
    EXPECT_FALSE(glob_match("*dow", "Windows"));
    EXPECT_TRUE(glob_match("W*w", "Window"));
    EXPECT_TRUE(glob_match("W*w", "Ww"));
    EXPECT_FALSE(glob_match("W*w", "Win"));
    EXPECT_TRUE(glob_match("?indow", "Window"));
    EXPECT_FALSE(glob_match("a?c", "ac"));
    EXPECT_TRUE(glob_match("*a*b*", "xaybz"));
    EXPECT_FALSE(glob_match("*a*b*", "xbyaz"));
    EXPECT_TRUE(glob_match("Door_*_??", "Door_front_L1"));
    EXPECT_TRUE(glob_match("", ""));
    EXPECT_FALSE(glob_match("", "a"));
    EXPECT_TRUE(glob_match("**", "ab"));
    EXPECT_TRUE(glob_match("?", "é"));   // one character, two bytes
    EXPECT_FALSE(glob_match("??", "é"));
    EXPECT_TRUE(glob_match("*é", "Façadé"));
    // Backtracking stays cheap on a pattern that cannot match.
    EXPECT_FALSE(glob_match("a*a*a*a*a*a*b", std::string(5000, 'a')));
}

}  // namespace
}  // namespace proclod
