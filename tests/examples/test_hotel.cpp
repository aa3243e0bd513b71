// Tests of the seaside hotel example (examples/hotel/, the paper's hotel experiment of
// section 6 and Fig. 8): the full model's size, its layout (doors, windows, balconies
// counted by hand from hotel.cga), the tags its products carry, the three LoD
// configurations, and the committed assets against tools/gen_hotel_assets.
//
// gen_hotel_assets is built next to the CLI (PROCLOD_CLI's folder) by the default
// build target.
#include "interp/derive.hpp"
#include "proclod/io.hpp"
#include "lod/scene.hpp"
#include "lod/lod_pipeline.hpp"
#include "resolve/program.hpp"
#include "simplify/reduce.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace fs = std::filesystem;
using namespace proclod;

namespace {

const fs::path kHotelDir = fs::path(PROCLOD_SOURCE_DIR) / "examples" / "hotel";
const fs::path kRules = kHotelDir / "hotel.cga";

// The documented lot (README.md) and the paper's hotel: 31,774 polygons.
constexpr double kLotWidth = 36.0, kLotDepth = 20.0;
constexpr double kPaperTriangles = 31774.0;

std::string text(const Diagnostics& diags)
{
    std::ostringstream os;
    diags.print(os);
    return os.str();
}

using proclod::test::read_file;

/// The hotel derived once with the default seed, shared by the tests below.
struct Hotel {
    Model model;
    std::string diagnostics;
    int errors = 0, warnings = 0;
};

const Hotel& hotel()
{
    static const Hotel h = [] {
        Hotel out;
        Diagnostics diags;
        auto program = load_program(kRules.string(), diags);
        if (program) out.model = derive(*program, {rectangle_lot(kLotWidth, kLotDepth)}, DeriveOptions{}, diags);
        out.diagnostics = text(diags);
        out.errors = program ? diags.error_count() : 1;
        out.warnings = diags.warning_count();
        return out;
    }();
    return h;
}

/// Tag names of a leaf.
std::set<std::string> tags_of(const Model& m, const Leaf& leaf)
{
    std::set<std::string> out;
    for (std::uint32_t t : m.tag_sets[leaf.tags]) out.insert(m.names[t]);
    return out;
}

/// Inserted products made by `rule`: an asset with several materials is one leaf
/// per material part, so only part 0 counts.
int count_products(const Model& m, const std::string& rule)
{
    const int id = m.find_name_id(rule);
    if (id < 0) return 0;
    return int(std::count_if(m.leaves.begin(), m.leaves.end(), [&](const Leaf& l) {
        return l.rule == std::uint32_t(id) && l.part == 0 && l.asset >= 0;
    }));
}

}  // namespace

// ======================================================================== full model

TEST(HotelExample, DerivesWithoutDiagnostics)
{
    const Hotel& h = hotel();
    EXPECT_EQ(h.errors, 0) << h.diagnostics;
    EXPECT_EQ(h.warnings, 0) << h.diagnostics;
    EXPECT_FALSE(h.model.leaves.empty());
}

TEST(HotelExample, FullDetailIsThePapersHotelWithinTenPercent)
{
    // Paper section 6: "a single building composed of 31774 polygons". README.md
    // gives our figure (31,652 on the 36 x 20 lot, seed 0).
    const std::uint64_t tris = hotel().model.triangle_count();
    EXPECT_GE(tris, std::uint64_t(0.9 * kPaperTriangles)) << tris;
    EXPECT_LE(tris, std::uint64_t(1.1 * kPaperTriangles)) << tris;
}

TEST(HotelExample, LayoutHasTheDoorsWindowsAndBalconiesOfTheRules)
{
    // By hand from hotel.cga on the 36 x 20 lot. A repeat { ~w : X }* over a length L
    // makes round(L / w) parts.
    //
    // Sea front: 36 m less two 1.2 m margins = 33.6 m, / 4.8 = 7 bays, the middle one
    //   is index floor(9 / 2) = 4 (the corner walls count as indices 0 and 8).
    //   Ground floor: the middle bay is the Entrance (1 Door, 1 Canopy, 2 Lamps), the
    //     other 6 are LobbyTiles (6 lobby windows, 6 Awnings).
    //   First floor: 7 BalconyTiles (7 French windows, 7 Balconies).
    //   Second floor: balconies where (index - 4) % 2 == 0, i.e. bays 2, 4, 6: 3 more
    //     French windows and Balconies, 4 dressed windows.
    //   Third floor: 7 dressed windows.
    // Main block's ends (10 m deep, two 1.0 m margins, 8 / 4.0 = 2 bays) x 4 storeys:
    //   2 x 8 = 16 dressed windows.
    // Wings' outer sides (10 m, 2 bays) x 2 storeys (ground floor + wing_floors = 1):
    //   2 x 4 = 8 dressed windows.
    // -> dressed windows (a Frame and a Glass each): 4 + 7 + 16 + 8 = 35.
    // Plain (service) windows: the main block's back wall between the wings (36 - 2 x 9
    //   = 18 m, less margins 16 m, / 5.0 = 3 bays) x 4 storeys = 12; the wings' backs
    //   (9 m: 7 / 5.0 -> 1 bay) x 2 storeys x 2 wings = 4; the courtyard sides (10 m,
    //   2 bays) x 2 storeys x 2 wings = 8 -> 24.
    const Model& m = hotel().model;
    EXPECT_EQ(count_products(m, "Door"), 1);
    EXPECT_EQ(count_products(m, "Canopy"), 1);
    EXPECT_EQ(count_products(m, "Lamp"), 2);
    EXPECT_EQ(count_products(m, "LobbyWindow"), 6);
    EXPECT_EQ(count_products(m, "Awning"), 6);
    EXPECT_EQ(count_products(m, "FrenchWindow"), 7 + 3);
    EXPECT_EQ(count_products(m, "Balcony"), 7 + 3);
    EXPECT_EQ(count_products(m, "Frame"), 35);
    EXPECT_EQ(count_products(m, "Glass"), 35);
    EXPECT_EQ(count_products(m, "ServiceWindow"), 24);

    // Every window of any kind comes from a Window rule: 6 + 10 + 35 + 24 = 75.
    const int window = m.find_name_id("Window");
    ASSERT_GE(window, 0);
    int windows = 0;
    for (const Leaf& l : m.leaves) {
        if (l.part != 0 || l.asset < 0 || m.names[l.rule] == "Glass") continue;  // a Frame and its Glass are one window
        const auto& ts = m.tag_sets[l.tags];
        windows += std::find(ts.begin(), ts.end(), std::uint32_t(window)) != ts.end();
    }
    EXPECT_EQ(windows, 75);
}

TEST(HotelExample, LeavesCarryTheTagsOfTheirDerivation)
{
    const Model& m = hotel().model;
    std::map<std::string, int> right_windows;
    for (const Leaf& l : m.leaves) {
        const std::set<std::string> t = tags_of(m, l);
        const std::string& rule = m.names[l.rule];
        EXPECT_TRUE(t.count("Lot") && t.count("Hotel")) << rule;
        EXPECT_TRUE(t.count(rule)) << rule << " is not among its own tags";
        if (rule == "Balcony") {
            for (const char* tag : {"Facade", "FrontFacade", "MainBlock", "Floor", "Tile", "BalconyTile"})
                EXPECT_TRUE(t.count(tag)) << "a Balcony leaf lacks " << tag;
            EXPECT_FALSE(t.count("GroundFloor"));
        }
        if (rule == "Door" || rule == "Canopy" || rule == "Lamp") {
            for (const char* tag : {"Facade", "FrontFacade", "GroundFloor", "Floor", "Entrance"})
                EXPECT_TRUE(t.count(tag)) << "a " << rule << " leaf lacks " << tag;
        }
        if (rule == "Awning" || rule == "LobbyWindow") {
            for (const char* tag : {"Facade", "FrontFacade", "GroundFloor", "LobbyTile"})
                EXPECT_TRUE(t.count(tag)) << "a " << rule << " leaf lacks " << tag;
        }
        if (rule == "Frame" || rule == "Glass" || rule == "ServiceWindow" || rule == "FrenchWindow" ||
            rule == "LobbyWindow") {
            EXPECT_TRUE(t.count("Window") && t.count("Facade") && t.count("Floor")) << rule;
            if (t.count("RightFacade") && l.part == 0) ++right_windows[rule];
            // A dressed window has exactly one kind of facade above it.
            int facades = 0;
            for (const char* f : {"FrontFacade", "RightFacade", "LeftFacade", "RearFacade", "CourtyardFacade"})
                facades += int(t.count(f));
            EXPECT_EQ(facades, 1) << rule;
        }
        if (rule == "ServiceWindow") {
            EXPECT_TRUE(t.count("RearFacade") || t.count("CourtyardFacade")) << "service windows are on the back walls";
        }
        if (rule == "RoofTiles") {
            EXPECT_TRUE(t.count("Roof"));
            EXPECT_FALSE(t.count("Facade"));
        }
    }
    // "RightFacade and Window": the main block's end (2 bays x 4 storeys) and the right
    // wing's outer side (2 bays x 2 storeys), flush at x = 36.
    EXPECT_EQ(right_windows["Frame"], 12);
    EXPECT_EQ(right_windows["Glass"], 12);
    EXPECT_EQ(right_windows.size(), 2u);
}

TEST(HotelExample, RightFacadeFacesPlusXAndTheSeaFrontPlusZ)
{
    // The camera of the LoD configurations stands east of the building (+x): every
    // asset of the RightFacade lies in the wall plane x = 36 (from 0.15 behind it to the
    // sill's nose 0.10 in front); the door is centred on the sea front (z = 0), its
    // steps reaching 0.6 m out.
    const Model& m = hotel().model;
    int right = 0;
    Box3 door;  // the union of the door's material parts
    for (const Leaf& l : m.leaves) {
        if (l.asset < 0 || l.mesh < 0) continue;
        Box3 b;
        for (const glm::vec3& p : m.meshes[std::size_t(l.mesh)].positions)
            b.extend(vec3(l.transform * glm::vec4(p, 1.0f)));
        const std::set<std::string> t = tags_of(m, l);
        if (t.count("RightFacade")) {
            ++right;
            EXPECT_GT(b.min.x, 35.84) << m.names[l.rule];
            EXPECT_LT(b.max.x, 36.11) << m.names[l.rule];
        }
        if (m.names[l.rule] == "Door") door.extend(b);
    }
    EXPECT_GT(right, 0);
    ASSERT_FALSE(door.empty());
    EXPECT_NEAR(0.5 * (door.min.x + door.max.x), 18.0, 0.01);
    EXPECT_NEAR(door.min.z, -0.3, 0.01);  // its back, door_recess behind the wall
    EXPECT_NEAR(door.max.z, 0.597, 0.01);
    EXPECT_NEAR(door.min.y, 0.0, 0.01);
}

TEST(HotelExample, EveryAssetIsFittedUndistorted)
{
    // hotel.cga's size constants are the assets' bounding boxes, so i() scales no
    // asset: each inserted leaf's transform is a rotation plus a translation.
    const Model& m = hotel().model;
    int inserted = 0;
    for (const Leaf& l : m.leaves) {
        if (l.asset < 0) continue;
        ++inserted;
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(glm::length(glm::vec3(l.transform[c])), 1.0f, 1e-4f)
                << m.assets[std::size_t(l.asset)] << " is scaled along axis " << c << " by rule " << m.names[l.rule];
    }
    EXPECT_GT(inserted, 0);
}

// ======================================================================== LoD (Fig. 8)

namespace {

struct LodResult {
    std::uint64_t triangles = 0;
    std::uint64_t full = 0, reduced = 0, impostor = 0;
    float door_keep = -1.0f;
    int warnings = 0, errors = 0;
    std::string diagnostics;
};

LodResult run_config(const std::string& config)
{
    LodResult r;
    Diagnostics diags;
    LodPipeline lp;
    if (!prepare_lod(kRules.string(), (kHotelDir / config).string(), "", lp, diags)) {
        r.errors = std::max(1, diags.error_count());
        r.diagnostics = text(diags);
        return r;
    }
    Model model = derive(*lp.rewritten, {rectangle_lot(kLotWidth, kLotDepth)}, DeriveOptions{}, diags);
    const LodSettings settings = lod_settings(lp.config);
    LevelCache cache;  // memory only
    LodScene scene(std::move(model), settings, cache, diags);
    const FrameChoice choice = scene.evaluate(*lp.keep, lp.config.camera, diags);
    r.triangles = choice.stats.triangles;
    r.full = choice.stats.full;
    r.reduced = choice.stats.reduced;
    r.impostor = choice.stats.impostor;
    const int door = scene.model().find_name_id("Door");
    for (std::size_t g = 0; g < scene.model().lod_groups.size(); ++g)
        if (door >= 0 && scene.model().lod_groups[g].rule == std::uint32_t(door)) r.door_keep = choice.keep[g];
    r.warnings = diags.warning_count();
    r.errors = diags.error_count();
    r.diagnostics = text(diags);
    return r;
}

double percent(std::uint64_t tris) { return 100.0 * double(tris) / double(hotel().model.triangle_count()); }

}  // namespace

// The paper's figures: 5,903 (18%), 5,044 (16%) and 9,696 (30%) of 31,774 polygons. We
// accept 5 percentage points either way; README.md gives ours.
TEST(HotelLod, ScreenSizeFromTheRightReducesLikeThePaper)
{
    const LodResult r = run_config("hotel_screensize.toml");
    ASSERT_EQ(r.errors, 0) << r.diagnostics;
    EXPECT_EQ(r.warnings, 0) << r.diagnostics;
    EXPECT_NEAR(percent(r.triangles), 18.0, 5.0) << r.triangles;
    EXPECT_GT(r.reduced, 0u);   // the windows facing the camera
    EXPECT_GT(r.impostor, 0u);  // the left facade and the far end of the sea front
}

TEST(HotelLod, DoorFocusKeepsTheDoorAndReducesByDistance)
{
    const LodResult r = run_config("hotel_door.toml");
    ASSERT_EQ(r.errors, 0) << r.diagnostics;
    EXPECT_EQ(r.warnings, 0) << r.diagnostics;
    EXPECT_NEAR(percent(r.triangles), 16.0, 5.0) << r.triangles;
    EXPECT_EQ(r.door_keep, 100.0f);
    EXPECT_GT(r.impostor, r.reduced);  // beyond 6 m from the door everything is a texture
}

TEST(HotelLod, BothCriteriaCombinedWithMax)
{
    const LodResult both = run_config("hotel_both.toml");
    ASSERT_EQ(both.errors, 0) << both.diagnostics;
    EXPECT_EQ(both.warnings, 0) << both.diagnostics;
    EXPECT_NEAR(percent(both.triangles), 30.0, 5.0) << both.triangles;
    EXPECT_EQ(both.door_keep, 100.0f);
    // max() keeps at least what either criterion keeps.
    EXPECT_GE(both.triangles, run_config("hotel_screensize.toml").triangles);
    EXPECT_GE(both.triangles, run_config("hotel_door.toml").triangles);
}

// ======================================================================== committed assets

TEST(HotelExample, CommittedAssetsAreExactlyWhatGenHotelAssetsWrites)
{
    const fs::path exe = fs::path(PROCLOD_CLI).parent_path() / "gen_hotel_assets";
    ASSERT_TRUE(fs::exists(exe)) << exe << " not found: build the default target";
    const fs::path dir = fs::temp_directory_path() / ("proclod_hotel_assets_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    ASSERT_EQ(std::system(("\"" + exe.string() + "\" \"" + dir.string() + "\" > /dev/null").c_str()), 0);
    std::set<std::string> generated, committed;
    for (const auto& e : fs::directory_iterator(dir)) generated.insert(e.path().filename().string());
    for (const auto& e : fs::directory_iterator(kHotelDir / "assets"))
        if (e.is_regular_file()) committed.insert(e.path().filename().string());
    EXPECT_EQ(generated, committed) << "examples/hotel/assets does not hold exactly the files gen_hotel_assets writes";
    for (const std::string& name : generated) {
        const std::string bytes = read_file(dir / name);
        EXPECT_TRUE(bytes == read_file(kHotelDir / "assets" / name))
            << "examples/hotel/assets/" << name << " differs from gen_hotel_assets' output; regenerate (README.md)";
        EXPECT_LT(bytes.size(), 300u * 1024u) << name;
        if (name.ends_with(".obj")) {
            EXPECT_NE(bytes.find("\nusemtl "), std::string::npos) << name;
            EXPECT_NE(bytes.find("\nvn "), std::string::npos) << name;
        }
    }
    EXPECT_EQ(generated.size(), 12u);  // 11 OBJ files and hotel.mtl
    fs::remove_all(dir);
}

TEST(HotelExample, AssetsExistThatTheRulesName)
{
    // Every "assets/....obj" string in hotel.cga names a committed file.
    const std::string rules = read_file(kRules);
    std::size_t at = 0, named = 0;
    while ((at = rules.find("\"assets/", at)) != std::string::npos) {
        const std::size_t end = rules.find('"', at + 1);
        ASSERT_NE(end, std::string::npos);
        const std::string path = rules.substr(at + 1, end - at - 1);
        EXPECT_TRUE(fs::exists(kHotelDir / path)) << path;
        ++named;
        at = end + 1;
    }
    EXPECT_EQ(named, 11u);  // nine consts and the two awning colourings
}
