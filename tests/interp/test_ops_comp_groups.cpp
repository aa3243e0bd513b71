// comp(g): an inserted asset splits into its groups (OBJ g and o lines, in
// first-use order; a group named again gathers its faces), comp(m) into its
// materials; rule geometry is one group.
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace proclod;
namespace fs = std::filesystem;

namespace {

class CompGroups : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = test::fresh_temp_dir("comp_groups", ::testing::UnitTest::GetInstance()->current_test_info()->name());
        // A unit cube's front, right and back walls in group "walls" (the
        // back named again after the roof), its top in "roof", its left wall
        // in object "door"; no materials, so one material part.
        std::ofstream(dir_ / "house.obj") << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                                             "g walls\nf 1 2 3 4\nf 2 6 7 3\n"
                                             "g roof\nf 4 3 7 8\n"
                                             "g walls\nf 6 5 8 7\n"
                                             "o door\nf 5 1 4 8\n";
        // Two nodes, "left" and "right" (2 m to the right), sharing one
        // triangle mesh: two groups.
        std::ofstream(dir_ / "two.gltf") << R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0,1]}],"nodes":[{"name":"left","mesh":0},{"name":"right","mesh":0,"translation":[2,0,0]}],"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],"buffers":[{"byteLength":44,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIAAAA="}],"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":6}],"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},{"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}]})";
    }
    void TearDown() override { fs::remove_all(dir_); }

    test::Derived run(const std::string& rules) {
        return test::derive_text(rules, {rectangle_lot(20, 30)}, {}, (dir_ / "r.cga").string());
    }

    std::size_t count(const test::Derived& r, const std::string& name) { return test::count_named(r.model, name); }

    fs::path dir_;
};

}  // namespace

TEST_F(CompGroups, AnObjSplitsIntoItsGroups) {
    // Three groups in first-use order: walls (3 quads, 3 m2), roof (1 m2), door (1 m2).
    auto r = run("Lot --> s(1, 1, 1) i(\"house.obj\") comp(g) { all : G }\n"
                 "G --> case comp.index == 0 && comp.total == 3 && abs(geometry.area - 3) < 1e-6 : Walls.\n"
                 "      case comp.index == 1 && abs(geometry.area - 1) < 1e-6 && abs(scope.sy) < 1e-6 : Roof.\n"
                 "      case comp.index == 2 && abs(geometry.area - 1) < 1e-6 && abs(scope.sx) < 1e-6 : Door.\n"
                 "      else : Wrong.");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r, "Walls"), 1u) << r.messages;
    EXPECT_EQ(count(r, "Roof"), 1u);
    EXPECT_EQ(count(r, "Door"), 1u);
    EXPECT_EQ(count(r, "Wrong"), 0u);
    // Selected by index, and merged with '='.
    auto s = run("Lot --> s(1, 1, 1) i(\"house.obj\") comp(g) { 1 : R. | all = O. }");
    EXPECT_EQ(count(s, "R"), 1u);
    EXPECT_EQ(count(s, "O"), 1u);
    // Its materials: no material, one part: one component.
    auto m = run("Lot --> s(1, 1, 1) i(\"house.obj\") comp(m) { all : M. }");
    EXPECT_EQ(count(m, "M"), 1u);
}

TEST_F(CompGroups, AGltfSplitsIntoItsNodes) {
    // Each node's triangle (0.5 m2) is a group; the second lies 2 m to the right.
    auto r = run("Lot --> s(3, 1, 0) i(\"two.gltf\", yUp, keepSizeAndPosition) comp(g) { all : G }\n"
                 "G --> case comp.index == 0 && abs(geometry.area - 0.5) < 1e-6 && abs(scope.tx) < 1e-6 : Left.\n"
                 "      case comp.index == 1 && abs(geometry.area - 0.5) < 1e-6 && abs(scope.tx - 2) < 1e-6 : Right.\n"
                 "      else : Wrong.");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r, "Left"), 1u) << r.messages;
    EXPECT_EQ(count(r, "Right"), 1u);
    EXPECT_EQ(count(r, "Wrong"), 0u);
}

TEST_F(CompGroups, RuleGeometryIsOneGroup) {
    auto r = run("Lot --> extrude(3) comp(g) { all : G. }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r, "G"), 1u);
}
