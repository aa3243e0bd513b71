// What a browser draws of proclod's glTF: models loaded by three.js's
// GLTFLoader in headless Chromium (tools/web-check), one draw call per
// primitive of the file, GPU instances as one draw call per instanced node.
// Runs when node, tools/web-check/node_modules and Chromium (/usr/bin/chromium,
// or $PROCLOD_CHROMIUM) are there; skips with the reason otherwise.
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Result {
    int code = -1;
    std::string out;  ///< stdout
    std::string err;  ///< stderr
};

Result run(const std::string& command, const fs::path& dir) {
    Result r;
    const std::string err_file = (dir / "stderr.txt").string();
    FILE* p = ::popen((command + " 2> \"" + err_file + "\"").c_str(), "r");
    if (!p) return r;
    std::array<char, 4096> buf;
    std::size_t n;
    while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
    const int status = ::pclose(p);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.err = proclod::test::read_file(err_file);
    return r;
}

std::string on_path(const std::string& exe) {
    const char* env = std::getenv("PATH");
    std::stringstream dirs(env ? env : "");
    for (std::string dir; std::getline(dirs, dir, ':');) {
        const fs::path candidate = fs::path(dir.empty() ? "." : dir) / exe;
        if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
    }
    return {};
}

json glb_json(const fs::path& p) {
    const std::string bytes = proclod::test::read_file(p);
    if (bytes.size() < 20) return {};
    std::uint32_t length = 0;
    std::memcpy(&length, bytes.data() + 12, 4);
    return json::parse(bytes.substr(20, length));
}

// What the file says a client draws: primitives of plain nodes, of
// instanced nodes, and the instances.
struct Expected {
    std::size_t plain = 0, instanced = 0, instances = 0;
};

Expected expected_of(const json& doc) {
    Expected e;
    for (const json& node : doc["nodes"]) {
        if (!node.contains("mesh")) continue;
        const std::size_t primitives = doc["meshes"][node["mesh"].get<int>()]["primitives"].size();
        if (node.contains("extensions") && node["extensions"].contains("EXT_mesh_gpu_instancing")) {
            e.instanced += primitives;
            const int t = node["extensions"]["EXT_mesh_gpu_instancing"]["attributes"]["TRANSLATION"];
            e.instances += primitives * doc["accessors"][t]["count"].get<std::size_t>();
        } else {
            e.plain += primitives;
        }
    }
    return e;
}

class WebCheck : public ::testing::Test {
protected:
    void SetUp() override {
        node_ = on_path("node");
        if (node_.empty()) GTEST_SKIP() << "node is not on PATH: the three.js draw-call check is not run";
        const char* env = std::getenv("PROCLOD_CHROMIUM");
        chromium_ = env && *env ? env : "/usr/bin/chromium";
        if (::access(chromium_.c_str(), X_OK) != 0)
            GTEST_SKIP() << "no Chromium at " << chromium_
                         << " (apt-get install chromium, or set PROCLOD_CHROMIUM): the three.js check is not run";
        tool_ = fs::path(PROCLOD_SOURCE_DIR) / "tools" / "web-check";
        if (!fs::exists(tool_ / "node_modules" / "three") || !fs::exists(tool_ / "node_modules" / "playwright-core"))
            GTEST_SKIP() << "run `npm ci --prefix tools/web-check` to enable the three.js draw-call check";
        dir_ = proclod::test::fresh_temp_dir("web", ::testing::UnitTest::GetInstance()->current_test_info()->name());
    }
    void TearDown() override {
        if (!dir_.empty()) fs::remove_all(dir_);
    }

    /// proclod with `args`; must succeed.
    void proclod(const std::string& args) {
        const Result r = run(std::string("\"") + PROCLOD_CLI + "\" " + args, dir_);
        ASSERT_EQ(r.code, 0) << r.out << r.err;
    }

    /// Loads `model` in three.js and checks what it drew against the file:
    /// returns the tool's report.
    json check(const fs::path& model) {
        const Result r = run("\"" + node_ + "\" \"" + (tool_ / "draw-calls.mjs").string() + "\" --chromium \"" + chromium_ +
                              "\" \"" + model.string() + "\"",
                          dir_);
        EXPECT_EQ(r.code, 0) << r.err;
        const json report = json::parse(r.out, nullptr, false);
        EXPECT_TRUE(report.is_object()) << r.out << r.err;
        if (!report.is_object()) return {};
        const Expected e = expected_of(glb_json(model));
        EXPECT_EQ(report["meshes"], e.plain) << report;
        EXPECT_EQ(report["instancedMeshes"], e.instanced) << report;
        EXPECT_EQ(report["instances"], e.instances) << report;
        if (report["webgl"] == true) {
            // One draw call per primitive, however many instances.
            EXPECT_EQ(report["drawCalls"], e.plain + e.instanced) << report;
        } else {
            std::printf("note: no WebGL in headless Chromium (%s): objects counted, not drawn\n",
                        report.value("error", std::string("?")).c_str());
        }
        return report;
    }

    std::string node_, chromium_;
    fs::path tool_, dir_;
};

TEST_F(WebCheck, HouseAndCityLotsDrawInFewCalls) {
    const std::string src = PROCLOD_SOURCE_DIR;
    // The house, and its LoD frame (reduced levels and impostors instanced).
    proclod("derive " + src + "/examples/house/house.cga --lot 20x14 -o \"" + (dir_ / "house.glb").string() +
            "\" --stats \"" + (dir_ / "house.json").string() + "\"");
    proclod("lod " + src + "/examples/house/house.cga --lot 20x14 --config " + src +
            "/examples/house/lod.toml --no-cache -o \"" + (dir_ / "house_lod.glb").string() + "\"");
    // Forty lots of the city along the first frame's street, at LoD.
    std::ifstream in(src + "/examples/city/lots.geojson");
    json lots = json::parse(in);
    ASSERT_GT(lots["features"].size(), 40u);
    lots["features"].erase(lots["features"].begin() + 40, lots["features"].end());
    std::ofstream(dir_ / "lots.geojson") << lots.dump();
    proclod("lod " + src + "/examples/city/city.cga --lots \"" + (dir_ / "lots.geojson").string() + "\" --config " +
            src + "/examples/city/lod.toml --frames 0 --no-cache -o \"" + (dir_ / "city.glb").string() +
            "\" --stats \"" + (dir_ / "city.json").string() + "\"");

    const json house = check(dir_ / "house.glb");
    const json house_lod = check(dir_ / "house_lod.glb");
    const json city = check(dir_ / "city.glb");
    ASSERT_TRUE(house.is_object() && house_lod.is_object() && city.is_object());
    // A leaf was a draw call; now a few per lot plus one per shared mesh.
    std::ifstream hs(dir_ / "house.json"), cs(dir_ / "city.json");
    const json house_stats = json::parse(hs), city_stats = json::parse(cs);
    const std::size_t house_leaves = house_stats["leaves"], city_leaves = city_stats["leaves"];
    const std::size_t house_calls = house["meshes"].get<std::size_t>() + house["instancedMeshes"].get<std::size_t>();
    const std::size_t city_calls = city["meshes"].get<std::size_t>() + city["instancedMeshes"].get<std::size_t>();
    EXPECT_LT(house_calls * 10, house_leaves) << house;
    EXPECT_LT(city_calls * 10, city_leaves) << city;
    EXPECT_GT(city["instancedMeshes"].get<int>(), 0);
    if (house["webgl"] == true) {
        // Every triangle drawn: the stats' count.
        EXPECT_EQ(house["triangles"], house_stats["triangles"]) << house;
        EXPECT_EQ(city["triangles"], city_stats["triangles"]) << city;
    }
    std::printf("three.js draw calls: house %zu (%zu leaves), house LoD %zu, 40 city lots %zu (%zu leaves)\n",
                house_calls, house_leaves,
                house_lod["meshes"].get<std::size_t>() + house_lod["instancedMeshes"].get<std::size_t>(), city_calls,
                city_leaves);
}

}  // namespace
