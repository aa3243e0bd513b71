// End-to-end tests of the proclod command: the bundled example, exit codes,
// diagnostics on bad input, atomic outputs.
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <set>
#include <sstream>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

using CliRun = proclod::test::CommandResult;

CliRun sh(const std::string& args) { return proclod::test::run_cli(args); }

fs::path temp_dir(const std::string& name) { return proclod::test::fresh_temp_dir("cli", name); }

std::string example() { return std::string(PROCLOD_SOURCE_DIR) + "/examples/house/house.cga"; }

nlohmann::json read_json(const fs::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// The JSON chunk of a GLB file.
nlohmann::json glb_json(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.size() < 20) return {};
    std::uint32_t length = 0;
    std::memcpy(&length, bytes.data() + 12, 4);
    return nlohmann::json::parse(bytes.substr(20, length));
}

}  // namespace

TEST(Cli, BundledExampleEndToEnd) {
    fs::path d = temp_dir("example");
    CliRun r = sh("derive " + example() + " --lot 20x14 -o " + (d / "house.glb").string() + " --stats " +
               (d / "stats.json").string());
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("wrote"), std::string::npos);
    ASSERT_TRUE(fs::exists(d / "house.glb"));
    nlohmann::json s = read_json(d / "stats.json");
    EXPECT_GT(s["triangles"].get<long>(), 20000);
    EXPECT_EQ(s["errors"].get<int>(), 0);
    EXPECT_EQ(s["warnings"].get<int>(), 0);
    EXPECT_GE(s["inserts"]["assets/window.obj"].get<int>(), 8);
    EXPECT_EQ(s["inserts"]["assets/door.obj"].get<int>(), 1);
    EXPECT_EQ(s["tags"]["Lot"].get<long>(), s["leaves"].get<long>());
    EXPECT_GT(s["tags"]["Window"].get<long>(), 0);
    // Every window insert carries the Window tag.
    EXPECT_GE(s["tags"]["Window"].get<long>(), s["inserts"]["assets/window.obj"].get<long>());
    // GLB magic.
    std::ifstream glb(d / "house.glb", std::ios::binary);
    char magic[4] = {};
    glb.read(magic, 4);
    EXPECT_EQ(std::string(magic, 4), "glTF");
    fs::path validator = fs::path(PROCLOD_SOURCE_DIR) / "tools/gltf-validate";
    if (std::system("command -v node >/dev/null 2>&1") == 0 && fs::exists(validator / "node_modules")) {
        std::string cmd = "node " + (validator / "validate.mjs").string() + " " + (d / "house.glb").string() + " >/dev/null";
        EXPECT_EQ(std::system(cmd.c_str()), 0) << "glTF-Validator reported errors";
    }
    // Same seed, same output bytes; OBJ output too.
    CliRun again = sh("derive " + example() + " --lot 20x14 -o " + (d / "again.glb").string());
    ASSERT_EQ(again.code, 0);
    std::ifstream a(d / "house.glb", std::ios::binary), b(d / "again.glb", std::ios::binary);
    std::stringstream sa, sb;
    sa << a.rdbuf();
    sb << b.rdbuf();
    EXPECT_EQ(sa.str(), sb.str());
    CliRun obj = sh("derive " + example() + " --lot 20x14 -o " + (d / "house.obj").string());
    EXPECT_EQ(obj.code, 0) << obj.out;
    EXPECT_TRUE(fs::exists(d / "house.obj"));
    EXPECT_TRUE(fs::exists(d / "house.mtl"));
    fs::remove_all(d);
}

TEST(Cli, SyntaxErrorsExitOneWithPositions) {
    fs::path d = temp_dir("syntax");
    write(d / "bad.cga", "Lot --> extrude(10) Mass\nMass --> split(y) { 3 : A \nB --> X.\n");
    CliRun r = sh("derive " + (d / "bad.cga").string() + " -o " + (d / "out.glb").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.out.find("bad.cga:3:1: error: expected '}'"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(d / "out.glb"));
    CliRun c = sh("check " + (d / "bad.cga").string());
    EXPECT_EQ(c.code, 1);
    fs::remove_all(d);
}

TEST(Cli, CheckWarnsOfWhatIsNotSupportedAndStrictRefusesIt) {
    fs::path d = temp_dir("unsupported");
    write(d / "uv.cga", "Lot --> extrude(10)\n    bakeUV(0)\n    Mass.\n");
    CliRun c = sh("check " + (d / "uv.cga").string());
    EXPECT_EQ(c.code, 0) << c.out;
    EXPECT_NE(c.out.find("uv.cga:2:5: warning: 'bakeUV' is not supported yet: it has no effect (deprecated in "
                         "CGA: use setupProjection and projectUV)"),
              std::string::npos)
        << c.out;
    CliRun strict = sh("check --strict " + (d / "uv.cga").string());
    EXPECT_EQ(strict.code, 1) << strict.out;
    EXPECT_NE(strict.out.find("uv.cga:2:5: error: 'bakeUV' is not supported yet"), std::string::npos) << strict.out;
    // Warnings only: the rules still derive.
    CliRun r = sh("derive " + (d / "uv.cga").string() + " --lot 10x10 -o " + (d / "out.glb").string());
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_TRUE(fs::exists(d / "out.glb"));
    fs::remove_all(d);
}

TEST(Cli, UsageErrorsExitTwo) {
    EXPECT_EQ(sh("").code, 2);
    EXPECT_EQ(sh("frobnicate").code, 2);
    CliRun r = sh("derive " + example() + " --lot 20by14");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.out.find("--lot expects WIDTHxDEPTH"), std::string::npos);
    EXPECT_EQ(sh("derive /nonexistent/file.cga").code, 2);
    EXPECT_EQ(sh("derive " + example() + " --attr noequals").code, 2);
    EXPECT_EQ(sh("derive " + example() + " --max-depth -3").code, 2);
}

TEST(Cli, CheckCleanFileAndUnknownAttr) {
    EXPECT_EQ(sh("check " + example()).code, 0);
    fs::path d = temp_dir("attr");
    CliRun r = sh("derive " + example() + " --attr nosuch=3 -o " + (d / "o.glb").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.out.find("no attribute 'nosuch'"), std::string::npos);
    fs::remove_all(d);
}

TEST(Cli, UnwritableOutputLeavesNothing) {
    fs::path d = temp_dir("unwritable");
    CliRun r = sh("derive " + example() + " -o " + (d / "missing_dir" / "x.glb").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_FALSE(fs::exists(d / "missing_dir"));
    CliRun bad_ext = sh("derive " + example() + " -o " + (d / "x.fbx").string());
    EXPECT_EQ(bad_ext.code, 1);
    EXPECT_NE(bad_ext.out.find("unknown output format"), std::string::npos);
    EXPECT_TRUE(fs::is_empty(d));
    fs::remove_all(d);
}

TEST(Cli, StrictTurnsMissingAssetsIntoErrors) {
    fs::path d = temp_dir("strict");
    write(d / "r.cga", "Lot --> i(\"missing.obj\") X.\n");
    CliRun lax = sh("derive " + (d / "r.cga").string() + " -o " + (d / "a.glb").string());
    EXPECT_EQ(lax.code, 0) << lax.out;
    EXPECT_NE(lax.out.find("r.cga:1:9: warning: asset 'missing.obj' not found"), std::string::npos) << lax.out;
    CliRun strict = sh("derive " + (d / "r.cga").string() + " --strict -o " + (d / "b.glb").string());
    EXPECT_EQ(strict.code, 1);
    fs::remove_all(d);
}

TEST(Cli, DerivationErrorsWriteNoOutput) {
    // A failed run replaces nothing: the outputs keep the files they held (or stay absent).
    fs::path d = temp_dir("recursion");
    write(d / "r.cga", "Lot --> [ Grow ] Keep.\nGrow --> t(0, 1, 0) Grow\n");
    write(d / "o.glb", "previous model");
    write(d / "s.json", "previous stats");
    CliRun r = sh("derive " + (d / "r.cga").string() + " --max-depth 40 -o " + (d / "o.glb").string() + " --stats " +
               (d / "s.json").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.out.find("r.cga:2:21: error: derivation depth limit of 40 reached in rule 'Grow'"), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("proclod: 1 error(s), 0 warning(s); no output written"), std::string::npos) << r.out;
    const auto text_of = [](const fs::path& p) {
        std::ifstream in(p);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    EXPECT_EQ(text_of(d / "o.glb"), "previous model");
    EXPECT_EQ(text_of(d / "s.json"), "previous stats");
    CliRun fresh = sh("derive " + (d / "r.cga").string() + " --max-depth 40 -o " + (d / "new.glb").string());
    EXPECT_EQ(fresh.code, 1);
    EXPECT_FALSE(fs::exists(d / "new.glb"));
    fs::remove_all(d);
}

TEST(Cli, UnknownCommandSuggestsTheNearest) {
    CliRun r = sh("drive x.cga");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.out.find("proclod: error: unknown command 'drive'; did you mean 'derive'?"), std::string::npos) << r.out;
    CliRun far = sh("frobnicate x.cga");
    EXPECT_EQ(far.code, 2);
    EXPECT_EQ(far.out.find("did you mean"), std::string::npos) << far.out;
    EXPECT_NE(far.out.find("commands: derive, check"), std::string::npos) << far.out;
}

TEST(Cli, GraphAndTags) {
    CliRun g = sh("graph " + example() + " --dot");
    ASSERT_EQ(g.code, 0) << g.out;
    EXPECT_EQ(g.out.rfind("digraph", 0), 0u);
    EXPECT_NE(g.out.find("Window"), std::string::npos);
    CliRun t = sh("tags " + example());
    ASSERT_EQ(t.code, 0);
    std::istringstream lines(t.out);
    std::vector<std::string> tags;
    for (std::string l; std::getline(lines, l);) tags.push_back(l);
    for (const char* want : {"Lot", "Facade", "Window", "Door", "Balcony", "Roof"})
        EXPECT_NE(std::find(tags.begin(), tags.end(), want), tags.end()) << want;
    EXPECT_TRUE(std::is_sorted(tags.begin(), tags.end()));
}

TEST(Cli, LotsFromGeoJson) {
    fs::path d = temp_dir("geojson");
    write(d / "lots.geojson", R"({"type":"FeatureCollection","features":[
      {"type":"Feature","properties":{"h":6},"geometry":{"type":"Polygon","coordinates":[[[0,0],[10,0],[10,8],[0,8],[0,0]]]}},
      {"type":"Feature","properties":{"h":9},"geometry":{"type":"Polygon","coordinates":[[[20,0],[30,0],[30,8],[20,8],[20,0]]]}}]})");
    write(d / "r.cga", "attr h = 3\nLot --> extrude(h) X.\n");
    CliRun r = sh("derive " + (d / "r.cga").string() + " --lots " + (d / "lots.geojson").string() + " -o " +
               (d / "o.glb").string() + " --stats " + (d / "s.json").string());
    ASSERT_EQ(r.code, 0) << r.out;
    nlohmann::json s = read_json(d / "s.json");
    EXPECT_EQ(s["leaves"].get<int>(), 2);
    EXPECT_NEAR(s["bbox"]["max"][1].get<double>(), 9.0, 1e-5);  // the second lot's attribute
    EXPECT_NEAR(s["bbox"]["max"][0].get<double>(), 30.0, 1e-5);
    EXPECT_NEAR(s["bbox"]["min"][2].get<double>(), -8.0, 1e-5);
    fs::remove_all(d);
}

// ------------------------------------------------------------- LoD

std::string house_config() { return std::string(PROCLOD_SOURCE_DIR) + "/examples/house/lod.toml"; }

TEST(CliLod, EveryCommandThatDerivesTakesTheDeriveOptions) {
    fs::path d = temp_dir("deriveopts");
    for (const std::string c : {"lod", "render", "compare", "bench", "bake"}) {
        std::string args = c + " " + example() + " --lot 20x14";
        if (c != "bake") args += " --config " + house_config();
        if (c == "render") args += " -o " + (d / "x.png").string();
        // --start reaches the derivation: an undefined start rule is an input error.
        CliRun start = sh(args + " --cache " + (d / "cache").string() + " --start NoSuchRule");
        EXPECT_EQ(start.code, 1) << c << ": " << start.out;
        EXPECT_NE(start.out.find("start rule 'NoSuchRule' is not defined"), std::string::npos) << c << ": " << start.out;
        CliRun attr = sh(args + " --attr noequals");
        EXPECT_EQ(attr.code, 2) << c << ": " << attr.out;
        EXPECT_NE(attr.out.find("--attr expects name=value"), std::string::npos) << c << ": " << attr.out;
        CliRun lot = sh(c + " " + example() + " --lot 20by14" + (c == "bake" ? "" : " --config " + house_config()) +
                        (c == "render" ? " -o " + (d / "x.png").string() : ""));
        EXPECT_EQ(lot.code, 2) << c << ": " << lot.out;
    }
    EXPECT_FALSE(fs::exists(d / "x.png"));
}

TEST(CliLod, BundledExampleAtLod) {
    fs::path d = temp_dir("lod");
    CliRun full = sh("derive " + example() + " --lot 20x14 -o " + (d / "full.glb").string() + " --stats " +
                     (d / "full.json").string());
    ASSERT_EQ(full.code, 0) << full.out;
    CliRun r = sh("lod " + example() + " --lot 20x14 --config " + house_config() + " --cache " +
                  (d / "cache").string() + " -o " + (d / "lod.glb").string() + " --stats " + (d / "lod.json").string() +
                  " --rewritten " + (d / "rewritten.cga").string());
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("ConditionalLoD at Window -> InsertLoD in Frame"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("Focus door (\"Door\") at Door"), std::string::npos) << r.out;
    nlohmann::json a = read_json(d / "full.json"), b = read_json(d / "lod.json");
    // Same inserts, fewer triangles: the camera is 50 m away.
    EXPECT_LT(b["triangles"].get<long>(), a["triangles"].get<long>());
    EXPECT_GT(b["lod"]["reduced"].get<long>() + b["lod"]["impostor"].get<long>(), 0);
    EXPECT_EQ(b["lod"]["triangles"], b["triangles"]);
    // The rewritten rules are CGA that proclod checks clean, and derive
    // the original geometry when LoD does nothing.
    CliRun c = sh("check " + (d / "rewritten.cga").string() + " --strict");
    EXPECT_EQ(c.code, 0) << c.out;
    CliRun g = sh("derive " + (d / "rewritten.cga").string() + " --assets " + std::string(PROCLOD_SOURCE_DIR) +
                  "/examples/house --lot 20x14 -o " + (d / "rw.glb").string() + " --stats " + (d / "rw.json").string());
    ASSERT_EQ(g.code, 0) << g.out;
    nlohmann::json rw = read_json(d / "rw.json");
    EXPECT_EQ(rw["triangles"], a["triangles"]);
    EXPECT_EQ(rw["inserts"], a["inserts"]);
    EXPECT_EQ(rw["bbox"], a["bbox"]);

    // A second run reads every level from the disk cache.
    CliRun again = sh("lod " + example() + " --lot 20x14 --config " + house_config() + " --cache " +
                      (d / "cache").string());
    ASSERT_EQ(again.code, 0) << again.out;
    EXPECT_NE(again.out.find("reduction cache: 0 built"), std::string::npos) << again.out;
}

TEST(CliLod, MetadataOptionOnEveryCommandThatWritesModels) {
    fs::path d = temp_dir("metadata");
    const std::string derive = "derive " + example() + " --lot 20x14";
    const std::string lod = "lod " + example() + " --lot 20x14 --config " + house_config() + " --cache " +
                            (d / "cache").string();
    const auto table = [](const nlohmann::json& doc) -> nlohmann::json {
        if (!doc.contains("extensions")) return nullptr;
        return doc["extensions"]["EXT_structural_metadata"]["propertyTables"][0];
    };
    // Default lots; leaves: a row per leaf (the stats count them); none: no table.
    for (const std::string& cmd : {derive, lod}) {
        SCOPED_TRACE(cmd);
        ASSERT_EQ(sh(cmd + " -o " + (d / "lots.glb").string()).code, 0);
        CliRun leaves = sh(cmd + " --metadata leaves -o " + (d / "leaves.glb").string() + " --stats " +
                           (d / "s.json").string());
        ASSERT_EQ(leaves.code, 0) << leaves.out;
        ASSERT_EQ(sh(cmd + " --metadata none -o " + (d / "none.glb").string()).code, 0);
        const nlohmann::json lots_table = table(glb_json(d / "lots.glb"));
        const nlohmann::json leaves_table = table(glb_json(d / "leaves.glb"));
        ASSERT_TRUE(lots_table.is_object());
        ASSERT_TRUE(leaves_table.is_object());
        EXPECT_EQ(leaves_table["count"], read_json(d / "s.json")["leaves"]);
        EXPECT_LT(lots_table["count"].get<int>(), leaves_table["count"].get<int>());
        EXPECT_TRUE(table(glb_json(d / "none.glb")).is_null());
        EXPECT_EQ(glb_json(d / "none.glb")["nodes"].size(), glb_json(d / "lots.glb")["nodes"].size());
        CliRun bad = sh(cmd + " --metadata rows -o " + (d / "bad.glb").string());
        EXPECT_EQ(bad.code, 2) << bad.out;
        EXPECT_NE(bad.out.find("--metadata"), std::string::npos) << bad.out;
        EXPECT_FALSE(fs::exists(d / "bad.glb"));
    }
}

// The accessor's elements as floats (float components, tightly packed).
std::vector<float> floats_of(const nlohmann::json& doc, const std::string& bin, int accessor, int components) {
    const nlohmann::json& a = doc["accessors"][accessor];
    EXPECT_EQ(a["componentType"], 5126);
    const nlohmann::json& v = doc["bufferViews"][a["bufferView"].get<int>()];
    std::vector<float> out(a["count"].get<std::size_t>() * std::size_t(components));
    std::memcpy(out.data(), bin.data() + v["byteOffset"].get<std::size_t>() + a.value("byteOffset", std::size_t{0}),
                out.size() * 4);
    return out;
}

TEST(CliLod, ExtensionDataIsConsistent) {
    // What glTF-Validator cannot check (it does not know the extensions):
    // instance attributes of one count, unit rotations, positive scales,
    // integer feature IDs within the table, exact featureCounts, array
    // offsets that fit the values, enum values the schema defines.
    fs::path d = temp_dir("extensions");
    for (const char* mode : {"lots", "leaves"}) {
        SCOPED_TRACE(mode);
        CliRun r = sh("lod " + example() + " --lot 20x14 --config " + house_config() + " --cache " +
                      (d / "cache").string() + " -o " + (d / "f.glb").string() + " --metadata " + mode);
        ASSERT_EQ(r.code, 0) << r.out;
        std::ifstream in(d / "f.glb", std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        std::uint32_t json_length = 0, bin_length = 0;
        std::memcpy(&json_length, bytes.data() + 12, 4);
        std::memcpy(&bin_length, bytes.data() + 20 + json_length, 4);
        const nlohmann::json doc = nlohmann::json::parse(bytes.substr(20, json_length));
        const std::string bin = bytes.substr(28 + json_length, bin_length);
        const nlohmann::json& meta = doc["extensions"]["EXT_structural_metadata"];
        const nlohmann::json& table = meta["propertyTables"][0];
        const std::size_t rows = table["count"];
        ASSERT_GT(rows, 0u);
        const auto check_ids = [&](const std::vector<float>& ids, const nlohmann::json& feature_ids) {
            std::set<float> distinct;
            for (float id : ids) {
                EXPECT_EQ(id, std::floor(id));
                EXPECT_GE(id, 0.0f);
                EXPECT_LT(id, float(rows));
                distinct.insert(id);
            }
            ASSERT_EQ(feature_ids.size(), 1u);
            EXPECT_EQ(feature_ids[0]["featureCount"], distinct.size());
            EXPECT_EQ(feature_ids[0]["attribute"], 0);
            EXPECT_EQ(feature_ids[0]["propertyTable"], 0);
        };
        std::size_t instanced = 0, merged = 0;
        for (const nlohmann::json& node : doc["nodes"]) {
            if (!node.contains("mesh")) continue;
            const nlohmann::json& mesh = doc["meshes"][node["mesh"].get<int>()];
            if (node.contains("extensions")) {
                ++instanced;
                const nlohmann::json& at = node["extensions"]["EXT_mesh_gpu_instancing"]["attributes"];
                const std::vector<float> t = floats_of(doc, bin, at["TRANSLATION"], 3),
                                         q = floats_of(doc, bin, at["ROTATION"], 4),
                                         sc = floats_of(doc, bin, at["SCALE"], 3),
                                         ids = floats_of(doc, bin, at["_FEATURE_ID_0"], 1);
                const std::size_t n = ids.size();
                ASSERT_GT(n, 0u);
                EXPECT_EQ(t.size(), 3 * n);
                EXPECT_EQ(q.size(), 4 * n);
                EXPECT_EQ(sc.size(), 3 * n);
                for (std::size_t i = 0; i < n; ++i)
                    EXPECT_NEAR(q[4 * i] * q[4 * i] + q[4 * i + 1] * q[4 * i + 1] + q[4 * i + 2] * q[4 * i + 2] +
                                    q[4 * i + 3] * q[4 * i + 3],
                                1.0f, 1e-5f);
                for (float v : sc) EXPECT_GT(v, 0.0f);
                check_ids(ids, node["extensions"]["EXT_instance_features"]["featureIds"]);
                for (const nlohmann::json& p : mesh["primitives"]) EXPECT_FALSE(p.contains("extensions"));
            } else {
                for (const nlohmann::json& p : mesh["primitives"]) {
                    ++merged;
                    const std::vector<float> ids = floats_of(doc, bin, p["attributes"]["_FEATURE_ID_0"], 1);
                    EXPECT_EQ(ids.size(), doc["accessors"][p["attributes"]["POSITION"].get<int>()]["count"]);
                    check_ids(ids, p["extensions"]["EXT_mesh_features"]["featureIds"]);
                }
            }
        }
        EXPECT_GT(instanced, 0u);
        EXPECT_GT(merged, 0u);
        // Columns: one value per row; tags' offsets ascend to their values' count.
        const auto view_length = [&](const nlohmann::json& v) {
            return doc["bufferViews"][v.get<int>()]["byteLength"].get<std::size_t>();
        };
        const nlohmann::json& props = table["properties"];
        const std::size_t name_size = meta["schema"]["enums"]["name"]["valueType"] == "UINT16" ? 2 : 4;
        EXPECT_EQ(view_length(props["lot"]["values"]), 4 * rows);
        EXPECT_EQ(view_length(props["rule"]["values"]), name_size * rows);
        EXPECT_EQ(view_length(props["asset"]["values"]), 4 * rows);
        EXPECT_EQ(view_length(props["lod"]["values"]), rows);
        EXPECT_EQ(view_length(props["level"]["values"]), 4 * rows);
        EXPECT_EQ(view_length(props["keep"]["values"]), 4 * rows);
        const nlohmann::json& offsets_view = doc["bufferViews"][props["tags"]["arrayOffsets"].get<int>()];
        ASSERT_EQ(offsets_view["byteLength"], 4 * (rows + 1));
        std::vector<std::uint32_t> offsets(rows + 1);
        std::memcpy(offsets.data(), bin.data() + offsets_view["byteOffset"].get<std::size_t>(), 4 * (rows + 1));
        EXPECT_EQ(offsets[0], 0u);
        for (std::size_t i = 0; i < rows; ++i) EXPECT_LE(offsets[i], offsets[i + 1]);
        EXPECT_GE(view_length(props["tags"]["values"]), name_size * offsets[rows]);
        const nlohmann::json& names = meta["schema"]["enums"]["name"]["values"];
        std::set<std::string> unique;
        for (std::size_t i = 0; i < names.size(); ++i) {
            EXPECT_EQ(names[i]["value"], i);
            EXPECT_TRUE(unique.insert(names[i]["name"].get<std::string>()).second);
        }
    }
}

TEST(CliLod, FramesNameNoFileOfTheMachine) {
    // The impostor images live in the cache: the frame embeds them and names
    // none of their paths (nor any other absolute path).
    fs::path d = temp_dir("hostpaths");
    // The house's configuration with the camera 400 m away: impostors.
    std::ifstream config_in(house_config());
    std::string config((std::istreambuf_iterator<char>(config_in)), std::istreambuf_iterator<char>());
    const std::size_t at = config.find("position = [45.0, 6.0, 30.0]");
    ASSERT_NE(at, std::string::npos);
    config.replace(at, std::string("position = [45.0, 6.0, 30.0]").size(), "position = [45.0, 6.0, 400.0]");
    write(d / "far.toml", config);
    CliRun r = sh("lod " + example() + " --lot 20x14 --config " + (d / "far.toml").string() + " --cache " +
                  (d / "cache").string() + " -o " + (d / "lod.gltf").string() + " --metadata leaves");
    ASSERT_EQ(r.code, 0) << r.out;
    std::ifstream in(d / "lod.gltf");
    const nlohmann::json doc = nlohmann::json::parse(in);
    std::vector<std::string> strings;
    const std::function<void(const nlohmann::json&)> walk = [&](const nlohmann::json& j) {
        if (j.is_string()) strings.push_back(j.get<std::string>());
        for (auto it = j.begin(); (j.is_object() || j.is_array()) && it != j.end(); ++it) {
            if (j.is_object()) strings.push_back(it.key());
            walk(*it);
        }
    };
    walk(doc);
    ASSERT_GT(strings.size(), 100u);
    bool impostor = false;
    for (const std::string& s : strings) {
        EXPECT_EQ(s.find(d.string()), std::string::npos) << s;
        EXPECT_EQ(s.find(PROCLOD_SOURCE_DIR), std::string::npos) << s;
        if (!s.empty() && s.rfind("data:", 0) != 0) {
            EXPECT_NE(s.front(), '/') << s;
        }
        impostor = impostor || s.rfind("impostor ", 0) == 0;
    }
    EXPECT_TRUE(impostor) << "no impostor material in the frame";
}

TEST(CliLod, GraphWithConfigWritesRewrittenRulesAndDot) {
    fs::path d = temp_dir("lodgraph");
    CliRun r = sh("graph " + example() + " --config " + house_config() + " --rewritten " +
                  (d / "rw.cga").string() + " --dot " + (d / "rw.dot").string());
    ASSERT_EQ(r.code, 0) << r.out;
    std::ifstream in(d / "rw.cga");
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find("ConditionalLoD(\"Window\")"), std::string::npos);
    EXPECT_NE(text.str().find("InsertLoD(frame_asset)"), std::string::npos);
    EXPECT_NE(text.str().find("Focus(\"GroundFloor and Window\", \"ground_windows\")"), std::string::npos);
    std::ifstream dot(d / "rw.dot");
    std::stringstream dtext;
    dtext << dot.rdbuf();
    EXPECT_EQ(dtext.str().rfind("digraph", 0), 0u);
    EXPECT_NE(dtext.str().find("ConditionalLoD"), std::string::npos);
}

TEST(CliLod, RewrittenCityCarriesItsImportedGrammars) {
    // The city's inserts are all in its imported grammars (rules/*.cga): the
    // rewritten set is the main file plus those files, beside it.
    fs::path d = temp_dir("lodcity");
    const std::string city = std::string(PROCLOD_SOURCE_DIR) + "/examples/city";
    CliRun r = sh("graph " + city + "/city.cga --config " + city + "/lod.toml --rewritten " + (d / "city.cga").string() +
                  " -o " + (d / "city.dot").string());
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("ConditionalLoD at apt.Window -> InsertLoD in apt.WindowAsset"), std::string::npos) << r.out;
    for (const char* g : {"rowhouse", "apartment", "shopblock", "office"}) {
        std::ifstream in(d / "rules" / (std::string(g) + ".cga"));
        std::stringstream text;
        text << in.rdbuf();
        EXPECT_NE(text.str().find("InsertLoD("), std::string::npos) << g;
        EXPECT_EQ(text.str().find(" i("), std::string::npos) << g;
    }
    CliRun c = sh("check " + (d / "city.cga").string() + " --strict");
    EXPECT_EQ(c.code, 0) << c.out;
    // Every keep 100 (no configuration): the original geometry, lot for lot.
    for (const char* lot : {"--lot 12x20 --seed 1", "--lot 30x24 --seed 2", "--lot 40x40 --seed 5"}) {
        CliRun a = sh("derive " + city + "/city.cga " + lot + " --stats " + (d / "a.json").string());
        CliRun b = sh("derive " + (d / "city.cga").string() + " --assets " + city + " " + lot + " --stats " +
                      (d / "b.json").string());
        ASSERT_EQ(a.code, 0) << a.out;
        ASSERT_EQ(b.code, 0) << b.out;
        nlohmann::json ja = read_json(d / "a.json"), jb = read_json(d / "b.json");
        EXPECT_GT(ja["triangles"].get<long>(), 0) << lot;
        EXPECT_FALSE(ja["inserts"].empty()) << lot;
        EXPECT_EQ(jb["triangles"], ja["triangles"]) << lot;
        EXPECT_EQ(jb["inserts"], ja["inserts"]) << lot;
        EXPECT_EQ(jb["bbox"], ja["bbox"]) << lot;
    }
}

TEST(CliLod, ObjFramesEachGetTheirOwnMtlAndNoTemporaryFiles) {
    // Frames are staged and renamed into place once all succeed; an OBJ's
    // MTL must be staged with it and named after the OBJ it ends up as.
    fs::path d = temp_dir("lodobj");
    const std::string cfg = std::string(PROCLOD_SOURCE_DIR) + "/examples/house/lod_path.toml";
    CliRun r = sh("lod " + example() + " --lot 20x14 --config " + cfg + " --no-cache --out-pattern " +
                  (d / "out_%04d.obj").string() + " --frames 0:2");
    ASSERT_EQ(r.code, 0) << r.out;
    for (int i = 0; i <= 2; ++i) {
        const std::string stem = "out_000" + std::to_string(i);
        const std::string obj = proclod::test::read_file(d / (stem + ".obj"));
        ASSERT_FALSE(obj.empty()) << stem;
        std::istringstream lines(obj);
        std::string line, mtllib;
        while (std::getline(lines, line))
            if (line.rfind("mtllib ", 0) == 0) mtllib = line.substr(7);
        EXPECT_EQ(mtllib, stem + ".mtl");
        const std::string mtl = proclod::test::read_file(d / (stem + ".mtl"));
        EXPECT_NE(mtl.find("newmtl "), std::string::npos) << stem;
        // Every material the OBJ uses is in its MTL.
        std::istringstream uses(obj);
        while (std::getline(uses, line))
            if (line.rfind("usemtl ", 0) == 0) {
                EXPECT_NE(mtl.find("newmtl " + line.substr(7) + "\n"), std::string::npos) << line;
            }
    }
    for (const auto& e : fs::directory_iterator(d)) {
        const std::string name = e.path().filename().string();
        EXPECT_NE(name.rfind(".proclod-", 0), 0u) << name;
        EXPECT_EQ(name.find(".tmp."), std::string::npos) << name;
    }
}

TEST(CliLod, ConfigErrorsNameTheLine) {
    fs::path d = temp_dir("lodbad");
    write(d / "bad.toml", "[camera]\nposition = [0, 1, 2]\nlook_at = [0, 0, 0]\n[lod]\nkeep = \"Distanse_LoD(camera, prod, 1, 2)\"\n");
    CliRun r = sh("lod " + example() + " --config " + (d / "bad.toml").string() + " -o " + (d / "x.glb").string());
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find("bad.toml:5:"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("Distance_LoD"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(d / "x.glb"));
    CliRun f = sh("lod " + example() + " --config " + house_config() + " --frames 3");
    EXPECT_EQ(f.code, 2) << f.out;
}

TEST(CliLod, BenchRunsTheStrategiesOnTheSameFrames) {
    fs::path d = temp_dir("bench");
    const std::string cfg = std::string(PROCLOD_SOURCE_DIR) + "/examples/house/lod_path.toml";
    CliRun r = sh("bench " + example() + " --lot 20x14 --config " + cfg + " --frames 40:49 --json " +
                  (d / "bench.json").string());
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("standard / ours:"), std::string::npos) << r.out;
    nlohmann::json j = read_json(d / "bench.json");
    ASSERT_EQ(j.size(), 3u);
    EXPECT_EQ(j[0]["strategy"], "ours");
    EXPECT_EQ(j[1]["strategy"], "standard");
    EXPECT_EQ(j[0]["frames"], 10);
    // Ours and standard take the same decisions: the same triangles, frame by frame.
    EXPECT_EQ(j[0]["frame_triangles"], j[1]["frame_triangles"]);
    EXPECT_GT(j[0]["mean_triangles"].get<double>(), 0.0);
    CliRun bad = sh("bench " + example() + " --config " + cfg + " --strategies ours,fast");
    EXPECT_EQ(bad.code, 2) << bad.out;
}

// ------------------------------------------------------------- renders

TEST(CliRender, BakeFindsTheAssetsOfImportedGrammars) {
    // The city inserts its assets only inside its imported grammars, so bake
    // must see those files rewritten for LoD too, not just the main file.
    fs::path d = temp_dir("bakecity");
    const std::string city = std::string(PROCLOD_SOURCE_DIR) + "/examples/city/city.cga";
    CliRun b = sh("bake " + city + " --lot 30x24 --seed 2 --cache " + (d / "cache").string() + " --size 16");
    ASSERT_EQ(b.code, 0) << b.out;
    std::size_t pngs = 0;
    for (const auto& e : fs::directory_iterator(d / "cache" / "impostors")) pngs += e.path().extension() == ".png";
    EXPECT_GT(pngs, 0u) << b.out;
    EXPECT_NE(b.out.find("baked " + std::to_string(pngs) + " impostor image(s) of " + std::to_string(pngs) +
                         " asset(s)"),
              std::string::npos)
        << b.out;
}

TEST(CliRender, RenderCompareAndBakeTheHouse) {
    fs::path d = temp_dir("render");
    const std::string cache = (d / "cache").string();
    CliRun b = sh("bake " + example() + " --lot 20x14 --cache " + cache + " --size 64");
    ASSERT_EQ(b.code, 0) << b.out;
    // Six asset files are inserted by the house (builtin:cube is polygons).
    EXPECT_NE(b.out.find("baked 6 impostor image(s)"), std::string::npos) << b.out;
    std::size_t pngs = 0;
    for (const auto& e : fs::directory_iterator(d / "cache" / "impostors")) pngs += e.path().extension() == ".png";
    EXPECT_EQ(pngs, 6u);

    CliRun r = sh("render " + example() + " --lot 20x14 --config " + house_config() + " --cache " + cache +
                  " --size 160x90 --color-by lod -o " + (d / "lod.png").string());
    ASSERT_EQ(r.code, 0) << r.out;
    std::ifstream png(d / "lod.png", std::ios::binary);
    std::string head(24, '\0');
    png.read(head.data(), 24);
    EXPECT_EQ(head.substr(1, 3), "PNG");
    // IHDR width and height, big-endian at bytes 16..23.
    auto be32 = [&](int at) {
        return (unsigned(std::uint8_t(head[at])) << 24) | (unsigned(std::uint8_t(head[at + 1])) << 16) |
               (unsigned(std::uint8_t(head[at + 2])) << 8) | unsigned(std::uint8_t(head[at + 3]));
    };
    EXPECT_EQ(be32(16), 160u);
    EXPECT_EQ(be32(20), 90u);

    CliRun c = sh("compare " + example() + " --lot 20x14 --config " + house_config() + " --cache " + cache +
                  " --size 160x90 --json " + (d / "cmp.json").string());
    ASSERT_EQ(c.code, 0) << c.out;
    nlohmann::json j = read_json(d / "cmp.json");
    ASSERT_EQ(j["frames"].size(), 1u);
    const double ssim = j["frames"][0]["ssim"].get<double>();
    EXPECT_GT(ssim, 0.5);
    EXPECT_LT(ssim, 1.0);  // the LoD model is not the full one
    EXPECT_GT(j["frames"][0]["triangle_ratio"].get<double>(), 0.0);
    EXPECT_LT(j["frames"][0]["triangle_ratio"].get<double>(), 1.0);
}

// Every numeric option of every command is read whole, in decimal, within its
// range: hex, octal-looking wrap-arounds, digit separators, suffixes, signs on
// unsigned values and overflow are usage errors naming the option and the
// value, before any work (no rule file is even needed to be valid here: the
// value is refused while the command line is read).
TEST(CliOptions, NumericValuesAreParsedStrictly) {
    const fs::path d = temp_dir("strict_numbers");
    write(d / "r.cga", "attr height = 10\nLot --> extrude(height) Mass.\n");
    const std::string rules = (d / "r.cga").string();
    struct Case {
        std::string command, option;
        std::vector<std::string> bad;
    };
    const std::vector<Case> cases = {
        {"derive", "--seed", {"-1", "18446744073709551616", "0x10", "1_000", "1e3", " 5", ""}},
        {"derive", "--threads", {"-1", "1025", "0x2", "2.0", "4k"}},
        {"derive", "--max-depth", {"0", "100001", "1e3", "2147483648", "+5x"}},
        {"derive", "--max-shapes", {"0", "10k", "1099511627777", "-5"}},
        {"derive", "--max-triangles", {"0", "0x10", "99999999999999999999"}},
        {"derive", "--max-eval-steps", {"1_000"}},
        {"derive", "--max-string-length", {"1.5"}},
        {"derive", "--max-array-size", {"abc"}},
        {"derive", "--max-asset-bytes", {"1M"}},
        {"derive", "--max-asset-vertices", {"-0"}},
        {"derive", "--max-input-bytes", {"010x"}},
        {"derive", "--max-shape-vertices", {"4611686018427387905"}},
        {"lod", "--seed", {"-1"}},
        {"bench", "--standard-frames", {"0", "0x3"}},
        {"bake", "--size", {"7", "4097", "0x40"}},
        {"render", "--ortho", {"nan", "inf", "0", "-3", "1e999", "2m"}},
    };
    for (const Case& c : cases)
        for (const std::string& v : c.bad) {
            const CliRun r = sh(c.command + " " + rules + " " + c.option + " " + proclod::test::shell_quote(v) + " -o " +
                                (d / "out.glb").string());
            EXPECT_EQ(r.code, 2) << c.command << " " << c.option << " '" << v << "': " << r.out;
            EXPECT_NE(r.out.find("proclod: error: " + c.option + " expects"), std::string::npos)
                << c.command << " " << c.option << " '" << v << "': " << r.out;
            EXPECT_NE(r.out.find("(got '" + v + "')"), std::string::npos) << c.option << " '" << v << "': " << r.out;
        }
    // Plain decimals are accepted (a leading zero is not octal).
    const CliRun ok = sh("derive " + rules + " --seed 010 --threads 1 --max-depth 50 --max-shapes 1000 -o " +
                         (d / "out.glb").string());
    EXPECT_EQ(ok.code, 0) << ok.out;
}

// --attr values are typed by the attribute's declaration: a number takes only
// a decimal number, a boolean only true/false; a string anything.
TEST(CliOptions, AttrValuesAreTypedByTheDeclaration) {
    const fs::path d = temp_dir("attr_types");
    write(d / "r.cga",
          "attr height = 10\nattr width = height * 2\nattr tall = height > 5\nattr label = \"a\" + height\n"
          "attr pick = rand(1, 2)\nattr anything = foo()\nfoo = 3\n"
          "Lot --> extrude(height) Mass.\n");
    const std::string base = "derive " + (d / "r.cga").string() + " -o " + (d / "out.glb").string();
    for (const std::string bad : {"height=1_000", "height=5=6", "height=0x10", "height=abc", "height=", "height=inf",
                                  "height=nan", "height=1e999", "width=12px", "pick=two", "tall=1", "tall=yes"}) {
        const CliRun r = sh(base + " --attr " + proclod::test::shell_quote(bad));
        EXPECT_EQ(r.code, 2) << bad << ": " << r.out;
        EXPECT_NE(r.out.find("proclod: error: --attr '" + bad + "': attribute '"), std::string::npos) << bad << ": "
                                                                                                        << r.out;
        EXPECT_FALSE(fs::exists(d / "out.glb")) << bad;
    }
    for (const std::string good : {"height=12", "height=-0.5e1", "height=+3", "height=.5", "width=4", "tall=false",
                                   "label=anything at all", "label=", "anything=abc", "anything=7"}) {
        const CliRun r = sh(base + " --attr " + proclod::test::shell_quote(good));
        EXPECT_EQ(r.code, 0) << good << ": " << r.out;
    }
    // The value reaches the derivation as the number it spells.
    const CliRun r = sh(base + " --attr height=12.5");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("x 12.50 x"), std::string::npos) << r.out;
}

// The cache folder is the program's, but anything may sit in it: FIFOs,
// huge sparse files and garbage at the entries' names are cache misses with
// a warning, never a hang, an error or a read of many GB.
TEST(CliCache, FifosHugeAndGarbageEntriesAreMisses) {
    const fs::path d = temp_dir("cache_kinds");
    const std::string args = "lod " + example() + " --lot 20x14 --config " + house_config() + " --cache " +
                             (d / "cache").string() + " -o " + (d / "o.glb").string();
    CliRun first = sh(args);
    ASSERT_EQ(first.code, 0) << first.out;
    std::vector<fs::path> entries;
    for (const auto& e : fs::directory_iterator(d / "cache"))
        if (e.path().extension() == ".lvl") entries.push_back(e.path());
    std::sort(entries.begin(), entries.end());
    ASSERT_GE(entries.size(), 3u);
    fs::remove(entries[0]);
    ASSERT_EQ(::mkfifo(entries[0].c_str(), 0600), 0);
    fs::resize_file(entries[1], std::uintmax_t(30) << 30);  // sparse: no disk used
    write(entries[2], "garbage");
    const CliRun again = proclod::test::run_cli(args, {}, 20);
    ASSERT_EQ(again.code, 0) << again.out;
    EXPECT_NE(again.out.find("is a named pipe (FIFO), not a regular file; ignored, the level is rebuilt"),
              std::string::npos)
        << again.out;
    EXPECT_NE(again.out.find("more than the largest possible entry for this asset"), std::string::npos) << again.out;
    EXPECT_NE(again.out.find("is damaged or not a cache entry"), std::string::npos) << again.out;
    for (int i = 0; i < 3; ++i) {
        EXPECT_TRUE(fs::is_regular_file(entries[std::size_t(i)])) << entries[std::size_t(i)];
        EXPECT_LT(fs::file_size(entries[std::size_t(i)]), std::uintmax_t(1) << 26);
    }
    fs::remove_all(d);
}
