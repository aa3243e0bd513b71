// The stats JSON's counts, reports and prints through the CLI (derive and
// lod), and print's lines on standard error.
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace {

nlohmann::ordered_json read_json(const fs::path& p) {
    std::ifstream in(p);
    return nlohmann::ordered_json::parse(in);
}

TEST(CliReports, StatsHaveFacesVerticesReportsAndPrints) {
    const fs::path d = proclod::test::fresh_temp_dir("cli_reports", "stats");
    std::ofstream(d / "r.cga") << "Lot --> print(\"lot \" + scope.sx) extrude(10) comp(f) { side : Facade | top : T. }\n"
                                  "Facade --> report(\"facade.area\", geometry.area) print(comp.index) X.\n";
    const auto r = proclod::test::run_cli("derive " + (d / "r.cga").string() + " --lot 20x30 --stats " +
                                          (d / "s.json").string());
    ASSERT_EQ(r.code, 0) << r.out;
    // Each print on standard error as file:line:col: print: VALUE, in derivation order.
    const std::string at = (d / "r.cga").string();
    const std::size_t first = r.out.find(at + ":1:9: print: lot 20\n");
    const std::size_t second = r.out.find(at + ":2:49: print: 0\n");
    const std::size_t last = r.out.find(at + ":2:49: print: 3\n");
    EXPECT_NE(first, std::string::npos) << r.out;
    EXPECT_LT(first, second) << r.out;
    EXPECT_LT(second, last) << r.out;
    const auto s = read_json(d / "s.json");
    // Keys: triangles, then faces and vertices.
    auto key = s.begin();
    EXPECT_EQ((key++).key(), "triangles");
    EXPECT_EQ((key++).key(), "faces");
    EXPECT_EQ((key++).key(), "vertices");
    EXPECT_EQ(s["faces"], 5);      // 4 facades + the top, one quad each
    EXPECT_EQ(s["vertices"], 20);  // 4 per leaf, nothing merged across leaves
    EXPECT_EQ(s["triangles"], 10);
    const auto& area = s["reports"]["facade.area"];
    EXPECT_EQ(area["n"], 4);
    EXPECT_DOUBLE_EQ(area["sum"].get<double>(), 1000.0);
    EXPECT_DOUBLE_EQ(area["avg"].get<double>(), 250.0);
    EXPECT_DOUBLE_EQ(area["min"].get<double>(), 200.0);
    EXPECT_DOUBLE_EQ(area["max"].get<double>(), 300.0);
    EXPECT_EQ(s["prints"], nlohmann::ordered_json::parse(R"(["lot 20", "0", "1", "2", "3"])"));
    fs::remove_all(d);
}

TEST(CliReports, LodStatsCarryTheReportsOfTheDerivation) {
    const fs::path d = proclod::test::fresh_temp_dir("cli_reports", "lod");
    std::ofstream(d / "r.cga") << "Lot --> report(\"lots\", 1) print(\"x\") extrude(10) X.\n";
    std::ofstream(d / "lod.toml") << "[camera]\nposition = [10.0, 10.0, 40.0]\nlook_at = [10.0, 0.0, -7.0]\n"
                                     "fov_y = 50.0\nresolution = [320, 200]\n[lod]\ntargets = [\"*\"]\nkeep = \"100\"\n";
    const auto r = proclod::test::run_cli("lod " + (d / "r.cga").string() + " --config " + (d / "lod.toml").string() +
                                          " --lot 20x14 --no-cache --stats " + (d / "s.json").string());
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find(":1:27: print: x\n"), std::string::npos) << r.out;
    const auto s = read_json(d / "s.json");
    EXPECT_EQ(s["reports"]["lots"]["n"], 1);
    EXPECT_EQ(s["prints"].size(), 1u);
    EXPECT_EQ(s["faces"], 6);
    EXPECT_EQ(s["vertices"], 8);
    fs::remove_all(d);
}

}  // namespace
