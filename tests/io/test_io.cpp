// Tests for the readers and writers (src/io): glTF/GLB, OBJ+MTL, stats JSON,
// atomic writes, and lots from GeoJSON and OBJ. Expected values are worked
// out by hand from the small fixtures below.
#include "proclod/io.hpp"
#include "test_support.hpp"
#include "core/files.hpp"
#include "assets/image_codec.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tiny_obj_loader.h>

#include <glm/gtc/matrix_transform.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <csignal>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace proclod {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// ------------------------------------------------------------- fixtures

// Four names, three tag sets, two meshes (a window asset quad with normals
// and uvs, a roof in world space without normals), two materials, five
// leaves: two windows instancing the asset with different transforms, a roof,
// a facade without geometry, and the window asset again with the roof material.
Model sample_model() {
    Model m;
    m.names = {"Lot", "Facade", "Window", "Roof"};
    m.tag_sets = {{0, 1, 2}, {0, 3}, {0, 1}};

    TriMesh quad;
    quad.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    quad.normals.assign(4, glm::vec3(0, 0, 1));
    quad.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    quad.indices = {0, 1, 2, 0, 2, 3};
    TriMesh roof;
    roof.positions = {{0, 5, 0}, {4, 5, 0}, {4, 5, -3}, {0, 5, -3}};
    roof.indices = {0, 1, 2, 0, 2, 3};
    m.meshes = {quad, roof};

    Material glass;
    glass.color = {0.25f, 0.5f, 0.75f, 0.5f};
    glass.metallic = 0.125f;
    glass.roughness = 0.25f;
    Material tiles;
    tiles.color = {0.5f, 0.125f, 0.0625f, 1.0f};
    tiles.texture = "textures/tiles.png";
    m.materials = {glass, tiles};
    m.assets = {"assets/window.obj"};

    Leaf w0;
    w0.rule = 2;
    w0.tags = 0;
    w0.mesh = 0;
    w0.material = 0;
    w0.asset = 0;
    w0.transform = glm::scale(glm::translate(glm::mat4(1.0f), {2, 1, 0}), {1.5f, 2, 1});
    w0.keep = 50;
    w0.level = 2;
    Leaf w1 = w0;
    w1.transform = glm::rotate(glm::translate(glm::mat4(1.0f), {5, 1, 0}), glm::radians(90.0f), {0, 1, 0});
    w1.keep = -1;
    w1.level = -1;
    Leaf roof_leaf;
    roof_leaf.rule = 3;
    roof_leaf.tags = 1;
    roof_leaf.mesh = 1;
    roof_leaf.material = 1;
    Leaf facade;
    facade.rule = 1;
    facade.tags = 2;
    Leaf w2 = w1;
    w2.transform = glm::mat4(1.0f);
    w2.material = 1;
    m.leaves = {w0, w1, roof_leaf, facade, w2};
    m.stats.shapes = 12;
    m.stats.seconds = 0.25;
    return m;
}

class IoTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               ("proclod_io_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    std::string path(const std::string& name) const { return (dir_ / name).string(); }
    std::vector<std::string> files() const {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }
    std::string write_text(const std::string& name, const std::string& text) const {
        std::ofstream(path(name), std::ios::binary) << text;
        return path(name);
    }

    fs::path dir_;
};

using proclod::test::read_file;

std::uint32_t u32_at(const std::string& bytes, std::size_t offset) {
    std::uint32_t v = 0;
    std::memcpy(&v, bytes.data() + offset, 4);
    return v;
}

std::string messages(const Diagnostics& diags) {
    std::string all;
    for (const Diagnostic& d : diags.all()) all += d.str() + "\n";
    return all;
}

std::string base64_decode(const std::string& text) {
    std::string out;
    std::uint32_t bits = 0;
    int count = 0;
    for (char c : text) {
        int v;
        if (c >= 'A' && c <= 'Z') v = c - 'A';
        else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
        else if (c >= '0' && c <= '9') v = c - '0' + 52;
        else if (c == '+') v = 62;
        else if (c == '/') v = 63;
        else break;  // '='
        bits = bits << 6 | static_cast<std::uint32_t>(v);
        if ((count += 6) >= 8) {
            count -= 8;
            out += static_cast<char>((bits >> count) & 0xFF);
        }
    }
    return out;
}

// A parsed GLB: the JSON chunk and the BIN chunk.
struct Glb {
    json doc;
    std::string bin;
};

Glb parse_glb(const std::string& bytes) {
    Glb glb;
    const std::uint32_t json_length = u32_at(bytes, 12);
    glb.doc = json::parse(bytes.substr(20, json_length));
    const std::size_t bin_at = 20 + json_length;
    if (bin_at < bytes.size()) glb.bin = bytes.substr(bin_at + 8, u32_at(bytes, bin_at));
    return glb;
}

// The float data of an accessor (tightly packed, as the writer stores it).
std::vector<float> accessor_floats(const json& doc, const std::string& bin, int accessor, int components) {
    const json& a = doc["accessors"][accessor];
    const json& v = doc["bufferViews"][a["bufferView"].get<int>()];
    const std::size_t n = a["count"].get<std::size_t>() * static_cast<std::size_t>(components);
    std::vector<float> out(n);
    std::memcpy(out.data(), bin.data() + v["byteOffset"].get<std::size_t>() + a.value("byteOffset", 0), n * 4);
    return out;
}

// ------------------------------------------------------------- model

TEST(ModelQueries, TriangleCountCountsEveryInstance) {
    // 2 + 2 (windows) + 2 (roof) + 0 (facade) + 2 (window again).
    EXPECT_EQ(sample_model().triangle_count(), 8u);
    EXPECT_EQ(Model{}.triangle_count(), 0u);
}

TEST(ModelQueries, BoundsAreInWorldSpace) {
    // w0: x 2..3.5, y 1..3; w1 (rotated 90 about y, at x=5): x 5, y 1..2, z -1..0;
    // roof: x 0..4, y 5, z -3..0; w2: unit quad at the origin.
    const Box3 box = sample_model().bounds();
    EXPECT_NEAR(box.min.x, 0.0, 1e-6);
    EXPECT_NEAR(box.min.y, 0.0, 1e-6);
    EXPECT_NEAR(box.min.z, -3.0, 1e-6);
    EXPECT_NEAR(box.max.x, 5.0, 1e-6);
    EXPECT_NEAR(box.max.y, 5.0, 1e-6);
    EXPECT_NEAR(box.max.z, 0.0, 1e-6);
    EXPECT_TRUE(Model{}.bounds().empty());
}

// ------------------------------------------------------------- glTF

using GltfWriter = IoTest;

TEST_F(GltfWriter, GlbContainerIsWellFormed) {
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(sample_model(), path("m.glb"), diags)) << messages(diags);
    EXPECT_EQ(diags.all().size(), 0u) << messages(diags);
    const std::string bytes = read_file(path("m.glb"));
    ASSERT_GE(bytes.size(), 28u);
    EXPECT_EQ(bytes.substr(0, 4), "glTF");
    EXPECT_EQ(u32_at(bytes, 4), 2u);
    EXPECT_EQ(u32_at(bytes, 8), bytes.size());
    const std::uint32_t json_length = u32_at(bytes, 12);
    EXPECT_EQ(json_length % 4, 0u);
    EXPECT_EQ(bytes.substr(16, 4), "JSON");
    const std::size_t bin_at = 20 + json_length;
    ASSERT_LT(bin_at + 8, bytes.size());
    const std::uint32_t bin_length = u32_at(bytes, bin_at);
    EXPECT_EQ(bin_length % 4, 0u);
    EXPECT_EQ(bytes.substr(bin_at + 4, 4), std::string("BIN\0", 4));
    EXPECT_EQ(bin_at + 8 + bin_length, bytes.size());
    // JSON padding is spaces, so the chunk still parses.
    const json doc = json::parse(bytes.substr(20, json_length));
    EXPECT_EQ(doc["buffers"][0]["byteLength"].get<std::uint32_t>(), bin_length);
    EXPECT_FALSE(doc["buffers"][0].contains("uri"));
    EXPECT_EQ(doc["asset"]["version"], "2.0");
    EXPECT_EQ(doc["asset"]["generator"], "proclod");
    EXPECT_EQ(files(), std::vector<std::string>{"m.glb"});  // no temp file left
}

// The index of the node named `name` (-1: none).
int node_named(const json& doc, const std::string& name) {
    for (std::size_t i = 0; i < doc["nodes"].size(); ++i)
        if (doc["nodes"][i].value("name", std::string()) == name) return static_cast<int>(i);
    return -1;
}

// The EXT_mesh_gpu_instancing attributes of a node.
const json& instancing(const json& doc, int node) {
    return doc["nodes"][node]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"];
}

// Column `name` of the product table, decoded as T (values tightly packed).
template <class T>
std::vector<T> table_column(const Glb& glb, const std::string& name, const char* part = "values") {
    const json& table = glb.doc["extensions"]["EXT_structural_metadata"]["propertyTables"][0];
    const json& view = glb.doc["bufferViews"][table["properties"][name][part].get<int>()];
    std::vector<T> out(view["byteLength"].get<std::size_t>() / sizeof(T));
    std::memcpy(out.data(), glb.bin.data() + view["byteOffset"].get<std::size_t>(), out.size() * sizeof(T));
    return out;
}

TEST_F(GltfWriter, SharedMeshesAreInstancedTheRestMergedPerLot) {
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(sample_model(), path("m.glb"), diags));
    const Glb glb = parse_glb(read_file(path("m.glb")));
    const json& doc = glb.doc;
    const json& nodes = doc["nodes"];
    // Root, the lot's merged geometry (the roof: its mesh is used once), and
    // one instanced node per (mesh, material): the window with glass (w0, w1)
    // and with tiles (w2). The facade has no geometry: no node.
    ASSERT_EQ(nodes.size(), 4u);
    EXPECT_EQ(doc["scenes"][doc["scene"].get<int>()]["nodes"], json::array({0}));
    EXPECT_EQ(nodes[0]["name"], "proclod");
    EXPECT_EQ(nodes[0]["children"], json::array({1, 2, 3}));
    EXPECT_EQ(nodes[1]["name"], "lot_0");
    EXPECT_EQ(nodes[1]["extras"], json::parse(R"({"lot":0})"));
    EXPECT_EQ(nodes[2]["name"], "assets/window.obj");
    EXPECT_EQ(nodes[3]["name"], "assets/window.obj");
    for (const json& node : nodes) EXPECT_FALSE(node.contains("matrix"));
    EXPECT_FALSE(nodes[1].contains("extensions"));
    EXPECT_EQ(doc["extensionsUsed"], json::parse(R"(["EXT_mesh_gpu_instancing","EXT_mesh_features",
                                                     "EXT_instance_features","EXT_structural_metadata"])"));
    EXPECT_EQ(doc["extensionsRequired"], json::parse(R"(["EXT_mesh_gpu_instancing"])"));

    // Three meshes of one primitive each; the two window meshes share every
    // accessor and differ in material only.
    ASSERT_EQ(doc["meshes"].size(), 3u);
    EXPECT_EQ(doc["meshes"][0]["name"], "lot_0");
    ASSERT_EQ(doc["meshes"][0]["primitives"].size(), 1u);
    const json& window = doc["meshes"][nodes[2]["mesh"].get<int>()]["primitives"][0];
    const json& window2 = doc["meshes"][nodes[3]["mesh"].get<int>()]["primitives"][0];
    ASSERT_EQ(doc["meshes"][nodes[2]["mesh"].get<int>()]["primitives"].size(), 1u);
    EXPECT_EQ(window["attributes"], window2["attributes"]);
    EXPECT_EQ(window["indices"], window2["indices"]);
    EXPECT_NE(window["material"], window2["material"]);
    EXPECT_EQ(doc["meshes"][nodes[2]["mesh"].get<int>()]["name"], "assets/window.obj");
    // Accessors: the roof's POSITION, NORMAL, feature IDs and indices; the
    // window's POSITION, NORMAL, TEXCOORD_0 and indices once; per instanced
    // node TRANSLATION, ROTATION, SCALE and feature IDs.
    EXPECT_EQ(doc["accessors"].size(), 16u);
    // Views: one per kind of data (positions, normals, uvs, feature IDs,
    // 16-bit indices, instance vec3 and vec4), one per table column (lot,
    // rule, tag offsets and values, asset, lod, level, keep).
    EXPECT_EQ(doc["bufferViews"].size(), 15u);

    // Instances: T * R * S of each leaf, in leaf order.
    const json& a = instancing(doc, 2);
    EXPECT_EQ(doc["accessors"][a["TRANSLATION"].get<int>()]["count"], 2);
    EXPECT_EQ(accessor_floats(doc, glb.bin, a["TRANSLATION"], 3), (std::vector<float>{2, 1, 0, 5, 1, 0}));
    const std::vector<float> scale = accessor_floats(doc, glb.bin, a["SCALE"], 3);
    const std::vector<float> expected_scale{1.5f, 2, 1, 1, 1, 1};
    ASSERT_EQ(scale.size(), 6u);
    for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(scale[k], expected_scale[k], 1e-7f) << k;
    const std::vector<float> rotation = accessor_floats(doc, glb.bin, a["ROTATION"], 4);
    ASSERT_EQ(rotation.size(), 8u);
    const std::vector<float> expected{0, 0, 0, 1, 0, std::sqrt(0.5f), 0, std::sqrt(0.5f)};  // x y z w
    for (std::size_t k = 0; k < 8; ++k) EXPECT_NEAR(rotation[k], expected[k], 1e-7f) << k;
    const json& b = instancing(doc, 3);
    EXPECT_EQ(accessor_floats(doc, glb.bin, b["TRANSLATION"], 3), (std::vector<float>{0, 0, 0}));
    EXPECT_EQ(accessor_floats(doc, glb.bin, b["ROTATION"], 4), (std::vector<float>{0, 0, 0, 1}));
    EXPECT_EQ(accessor_floats(doc, glb.bin, b["SCALE"], 3), (std::vector<float>{1, 1, 1}));
    for (const char* key : {"TRANSLATION", "SCALE"}) {
        const json& acc = doc["accessors"][a[key].get<int>()];
        EXPECT_EQ(acc["componentType"], 5126);
        EXPECT_EQ(acc["type"], "VEC3");
    }
    EXPECT_EQ(doc["accessors"][a["ROTATION"].get<int>()]["type"], "VEC4");

    // The roof is merged in world space: its vertices as they were.
    const json& roof = doc["meshes"][0]["primitives"][0];
    EXPECT_EQ(accessor_floats(doc, glb.bin, roof["attributes"]["POSITION"], 3),
              (std::vector<float>{0, 5, 0, 4, 5, 0, 4, 5, -3, 0, 5, -3}));
}

TEST_F(GltfWriter, LotsGetOneNodeAndOnePrimitivePerMaterial) {
    // Three lots; lot 1 has no geometry of its own. Lot 0: two roofs with
    // tiles, one with glass and a window quad (used once: merged too), whose
    // uvs make it a primitive of its own; lot 2: one roof.
    Model m = sample_model();
    m.meshes.resize(2);
    const TriMesh roof = m.meshes[1];
    m.meshes = {m.meshes[0], roof, roof, roof, roof};
    m.leaves.clear();
    const auto leaf = [&](std::int32_t mesh, std::uint32_t material, std::uint32_t lot) {
        Leaf l;
        l.rule = 3;
        l.tags = 1;
        l.mesh = mesh;
        l.material = material;
        l.lot = lot;
        m.leaves.push_back(l);
    };
    leaf(1, 1, 0);
    leaf(2, 0, 0);
    leaf(3, 1, 0);
    leaf(0, 0, 0);
    m.leaves.back().transform = glm::translate(glm::mat4(1.0f), {0, 0, 7});
    leaf(4, 1, 2);
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(m, path("l.glb"), diags)) << messages(diags);
    const Glb glb = parse_glb(read_file(path("l.glb")));
    const json& doc = glb.doc;
    ASSERT_EQ(doc["nodes"].size(), 3u);
    EXPECT_EQ(doc["nodes"][1]["name"], "lot_0");
    EXPECT_EQ(doc["nodes"][2]["name"], "lot_2");
    EXPECT_EQ(doc["nodes"][2]["extras"]["lot"], 2);
    EXPECT_FALSE(doc.contains("extensionsRequired"));  // nothing instanced
    const json& lot0 = doc["meshes"][doc["nodes"][1]["mesh"].get<int>()]["primitives"];
    ASSERT_EQ(lot0.size(), 3u);  // tiles, glass, glass with uvs
    EXPECT_NE(lot0[0]["material"], lot0[1]["material"]);
    EXPECT_EQ(lot0[1]["material"], lot0[2]["material"]);
    EXPECT_FALSE(lot0[1]["attributes"].contains("TEXCOORD_0"));
    EXPECT_TRUE(lot0[2]["attributes"].contains("TEXCOORD_0"));
    // The primitives without uvs share their vertex accessors: the three
    // roofs, 12 vertices; the two tiled ones are one primitive of 12
    // indices, the glass one 6. The quad with uvs has its own 4.
    EXPECT_EQ(lot0[0]["attributes"], lot0[1]["attributes"]);
    EXPECT_NE(lot0[0]["attributes"]["POSITION"], lot0[2]["attributes"]["POSITION"]);
    EXPECT_EQ(doc["accessors"][lot0[0]["attributes"]["POSITION"].get<int>()]["count"], 12);
    EXPECT_EQ(doc["accessors"][lot0[0]["indices"].get<int>()]["count"], 12);
    EXPECT_EQ(doc["accessors"][lot0[1]["indices"].get<int>()]["count"], 6);
    EXPECT_EQ(doc["accessors"][lot0[2]["attributes"]["POSITION"].get<int>()]["count"], 4);
    // Each vertex carries its leaf's row; in lots mode a row per (lot, rule,
    // tags, asset, LoD form), which all these leaves share: row 0.
    EXPECT_EQ(accessor_floats(doc, glb.bin, lot0[0]["attributes"]["_FEATURE_ID_0"], 1), std::vector<float>(12, 0.0f));
    EXPECT_EQ(lot0[0]["extensions"]["EXT_mesh_features"]["featureIds"][0]["featureCount"], 1);
    // The window quad moved by its transform.
    const std::vector<float> quad = accessor_floats(doc, glb.bin, lot0[2]["attributes"]["POSITION"], 3);
    EXPECT_EQ(quad, (std::vector<float>{0, 0, 7, 1, 0, 7, 1, 1, 7, 0, 1, 7}));
    const json& lot2 = doc["meshes"][doc["nodes"][2]["mesh"].get<int>()]["primitives"];
    ASSERT_EQ(lot2.size(), 1u);
    EXPECT_EQ(doc["accessors"][lot2[0]["attributes"]["POSITION"].get<int>()]["count"], 4);
}

TEST_F(GltfWriter, ProductRowsFollowTheMetadataMode) {
    const Model m = sample_model();
    Diagnostics diags;
    GltfOptions leaves;
    leaves.metadata = GltfMetadata::Leaves;
    GltfOptions none;
    none.metadata = GltfMetadata::None;
    ASSERT_TRUE(write_gltf(m, path("lots.glb"), diags));
    ASSERT_TRUE(write_gltf(m, path("leaves.glb"), diags, leaves));
    ASSERT_TRUE(write_gltf(m, path("none.glb"), diags, none));
    EXPECT_EQ(diags.all().size(), 0u) << messages(diags);

    // The schema and the enums (names, assets, LoD kinds).
    const Glb lots = parse_glb(read_file(path("lots.glb")));
    const json& meta = lots.doc["extensions"]["EXT_structural_metadata"];
    EXPECT_EQ(meta["schema"]["id"], "proclod");
    const json& props = meta["schema"]["classes"]["product"]["properties"];
    for (const char* key : {"lot", "rule", "tags", "asset", "lod", "level", "keep"})
        EXPECT_TRUE(props.contains(key)) << key;
    EXPECT_EQ(props["tags"]["array"], true);
    EXPECT_EQ(props["asset"]["noData"], "(none)");
    EXPECT_EQ(meta["schema"]["enums"]["name"]["values"],
              json::parse(R"([{"name":"Lot","value":0},{"name":"Facade","value":1},{"name":"Window","value":2},
                              {"name":"Roof","value":3}])"));
    EXPECT_EQ(meta["schema"]["enums"]["asset"]["values"],
              json::parse(R"J([{"name":"(none)","value":-1},{"name":"assets/window.obj","value":0}])J"));

    // lots: one row per (lot, rule, tags, asset, LoD form) in order of first
    // leaf: w0 (level 2), w1 and w2 (no LoD), the roof.
    const json& table = meta["propertyTables"][0];
    EXPECT_EQ(table["class"], "product");
    EXPECT_EQ(table["count"], 3);
    EXPECT_EQ(table_column<std::uint32_t>(lots, "lot"), (std::vector<std::uint32_t>{0, 0, 0}));
    // UINT16 names: padded to 4 bytes in the view's bytes, not in its length.
    EXPECT_EQ(table_column<std::uint16_t>(lots, "rule"), (std::vector<std::uint16_t>{2, 2, 3}));
    EXPECT_EQ(table_column<std::uint32_t>(lots, "tags", "arrayOffsets"), (std::vector<std::uint32_t>{0, 3, 6, 8}));
    EXPECT_EQ(table_column<std::uint16_t>(lots, "tags"), (std::vector<std::uint16_t>{0, 1, 2, 0, 1, 2, 0, 3}));
    EXPECT_EQ(table_column<std::int32_t>(lots, "asset"), (std::vector<std::int32_t>{0, 0, -1}));
    EXPECT_EQ(table_column<std::int32_t>(lots, "level"), (std::vector<std::int32_t>{2, -1, -1}));
    EXPECT_EQ(table_column<float>(lots, "keep"), (std::vector<float>{50, -1, -1}));
    // Feature IDs: the roof's vertices row 2, the glass windows rows 0 and
    // 1, the tiled one row 1.
    const json& roof = lots.doc["meshes"][0]["primitives"][0];
    EXPECT_EQ(accessor_floats(lots.doc, lots.bin, roof["attributes"]["_FEATURE_ID_0"], 1),
              (std::vector<float>{2, 2, 2, 2}));
    EXPECT_EQ(roof["extensions"]["EXT_mesh_features"],
              json::parse(R"({"featureIds":[{"featureCount":1,"attribute":0,"propertyTable":0}]})"));
    EXPECT_EQ(accessor_floats(lots.doc, lots.bin, instancing(lots.doc, 2)["_FEATURE_ID_0"], 1),
              (std::vector<float>{0, 1}));
    EXPECT_EQ(lots.doc["nodes"][2]["extensions"]["EXT_instance_features"],
              json::parse(R"({"featureIds":[{"featureCount":2,"attribute":0,"propertyTable":0}]})"));
    EXPECT_EQ(accessor_floats(lots.doc, lots.bin, instancing(lots.doc, 3)["_FEATURE_ID_0"], 1),
              (std::vector<float>{1}));

    // leaves: row i is leaf i, the facade too.
    const Glb per_leaf = parse_glb(read_file(path("leaves.glb")));
    EXPECT_EQ(per_leaf.doc["extensions"]["EXT_structural_metadata"]["propertyTables"][0]["count"], 5);
    EXPECT_EQ(table_column<std::uint16_t>(per_leaf, "rule"), (std::vector<std::uint16_t>{2, 2, 3, 1, 2}));
    EXPECT_EQ(table_column<std::int32_t>(per_leaf, "level"), (std::vector<std::int32_t>{2, -1, -1, -1, -1}));
    EXPECT_EQ(accessor_floats(per_leaf.doc, per_leaf.bin, instancing(per_leaf.doc, 2)["_FEATURE_ID_0"], 1),
              (std::vector<float>{0, 1}));
    EXPECT_EQ(accessor_floats(per_leaf.doc, per_leaf.bin, instancing(per_leaf.doc, 3)["_FEATURE_ID_0"], 1),
              (std::vector<float>{4}));

    // none: no table, no feature IDs, the same geometry.
    const Glb bare = parse_glb(read_file(path("none.glb")));
    EXPECT_FALSE(bare.doc.contains("extensions"));
    EXPECT_EQ(bare.doc["extensionsUsed"], json::parse(R"(["EXT_mesh_gpu_instancing"])"));
    EXPECT_FALSE(bare.doc["meshes"][0]["primitives"][0]["attributes"].contains("_FEATURE_ID_0"));
    EXPECT_FALSE(bare.doc["meshes"][0]["primitives"][0].contains("extensions"));
    EXPECT_FALSE(instancing(bare.doc, 2).contains("_FEATURE_ID_0"));
    EXPECT_FALSE(bare.doc["nodes"][2]["extensions"].contains("EXT_instance_features"));
    EXPECT_EQ(bare.doc["nodes"].size(), lots.doc["nodes"].size());
    EXPECT_LT(read_file(path("none.glb")).size(), read_file(path("lots.glb")).size());

    // A model without LoD data has no LoD columns.
    Model plain = m;
    for (Leaf& l : plain.leaves) l.keep = -1, l.level = -1;
    ASSERT_TRUE(write_gltf(plain, path("plain.glb"), diags));
    const json plain_props = parse_glb(read_file(path("plain.glb")))
                                 .doc["extensions"]["EXT_structural_metadata"]["propertyTables"][0]["properties"];
    EXPECT_TRUE(plain_props.contains("rule"));
    EXPECT_FALSE(plain_props.contains("level"));
    EXPECT_FALSE(plain_props.contains("lod"));
    EXPECT_FALSE(plain_props.contains("keep"));
}

std::string tiny_png();  // below, with the texture tests

// Every string in a JSON document, keys too.
void json_strings(const json& j, std::vector<std::string>& out) {
    if (j.is_string()) {
        out.push_back(j.get<std::string>());
    } else if (j.is_object()) {
        for (auto it = j.begin(); it != j.end(); ++it) {
            out.push_back(it.key());
            json_strings(it.value(), out);
        }
    } else if (j.is_array()) {
        for (const json& e : j) json_strings(e, out);
    }
}

TEST_F(GltfWriter, NoHostPathInTheFile) {
    // An impostor material as a LoD frame makes it: its colormap is the
    // absolute path of the cache image (which is also the file to embed).
    const std::string image = write_text("0123456789abcdef.png", tiny_png());
    Model m = sample_model();
    m.materials[1].texture = image;
    m.materials[1].texture_file = image;
    m.materials[1].name = "impostor window.obj";
    m.assets = {"/abs/assets/window.obj"};  // (the rules cannot name one; a Model can)
    for (const GltfMetadata mode : {GltfMetadata::Lots, GltfMetadata::Leaves}) {
        GltfOptions o;
        o.metadata = mode;
        Diagnostics diags;
        ASSERT_TRUE(write_gltf(m, path("m.glb"), diags, o)) << messages(diags);
        ASSERT_TRUE(write_gltf(m, path("m.gltf"), diags, o)) << messages(diags);
        EXPECT_EQ(diags.all().size(), 0u) << messages(diags);
        for (const json& doc : {parse_glb(read_file(path("m.glb"))).doc, json::parse(read_file(path("m.gltf")))}) {
            std::vector<std::string> strings;
            json_strings(doc, strings);
            for (const std::string& s : strings) {
                EXPECT_EQ(s.find(dir_.string()), std::string::npos) << s;
                if (!s.empty() && s.rfind("data:", 0) != 0) {
                    EXPECT_NE(s.front(), '/') << s;
                }
            }
            const json& tiles = doc["materials"][1];
            EXPECT_EQ(tiles["name"], "impostor window.obj");
            EXPECT_EQ(tiles["extras"], json::parse(R"({"texture":"0123456789abcdef.png"})"));
            EXPECT_EQ(doc["images"].size(), 1u);  // still embedded
            EXPECT_EQ(doc["nodes"][2]["name"], "window.obj");
        }
    }
}

TEST_F(GltfWriter, MaterialsKeepTheirNames) {
    Model m = sample_model();
    m.materials[0].name = "glass";
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(m, path("m.glb"), diags));
    const json doc = parse_glb(read_file(path("m.glb"))).doc;
    ASSERT_EQ(doc["materials"].size(), 2u);
    EXPECT_EQ(doc["materials"][0]["name"], "glass");
    EXPECT_EQ(doc["materials"][1]["name"], "material_1");  // unnamed: its number
}

TEST_F(GltfWriter, MetadataModeNamesParse) {
    GltfMetadata mode = GltfMetadata::None;
    EXPECT_TRUE(parse_gltf_metadata("leaves", mode));
    EXPECT_EQ(mode, GltfMetadata::Leaves);
    EXPECT_TRUE(parse_gltf_metadata("lots", mode));
    EXPECT_EQ(mode, GltfMetadata::Lots);
    EXPECT_TRUE(parse_gltf_metadata("none", mode));
    EXPECT_EQ(mode, GltfMetadata::None);
    EXPECT_FALSE(parse_gltf_metadata("Lots", mode));
    EXPECT_FALSE(parse_gltf_metadata("", mode));
    EXPECT_EQ(GltfOptions{}.metadata, GltfMetadata::Lots);
}

TEST_F(GltfWriter, MirroredInstancesUseAMirroredCopy) {
    // Two instances of the window, one mirrored in x: the mirrored one is a
    // node of its own on a mirrored copy (x negated, triangles flipped) with
    // a positive scale.
    Model m = sample_model();
    m.leaves.resize(2);
    m.leaves[1].transform = glm::scale(glm::translate(glm::mat4(1.0f), {5, 1, 0}), {-2, 1, 1});
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(m, path("m.glb"), diags)) << messages(diags);
    const Glb glb = parse_glb(read_file(path("m.glb")));
    const json& doc = glb.doc;
    ASSERT_EQ(doc["nodes"].size(), 3u);
    EXPECT_EQ(doc["nodes"][2]["name"], "assets/window.obj mirrored");
    const json& mirrored_mesh = doc["meshes"][doc["nodes"][2]["mesh"].get<int>()];
    EXPECT_EQ(mirrored_mesh["extras"], json::parse(R"({"mirrored":true})"));
    EXPECT_FALSE(doc["meshes"][doc["nodes"][1]["mesh"].get<int>()].contains("extras"));
    const json& plain = doc["meshes"][doc["nodes"][1]["mesh"].get<int>()]["primitives"][0];
    const json& flipped = mirrored_mesh["primitives"][0];
    EXPECT_EQ(accessor_floats(doc, glb.bin, flipped["attributes"]["POSITION"], 3),
              (std::vector<float>{-0.0f, 0, 0, -1, 0, 0, -1, 1, 0, -0.0f, 1, 0}));
    EXPECT_EQ(accessor_floats(doc, glb.bin, flipped["attributes"]["NORMAL"], 3),
              (std::vector<float>{-0.0f, 0, 1, -0.0f, 0, 1, -0.0f, 0, 1, -0.0f, 0, 1}));
    EXPECT_NE(plain["indices"], flipped["indices"]);
    const json& idx = doc["accessors"][flipped["indices"].get<int>()];
    const json& view = doc["bufferViews"][idx["bufferView"].get<int>()];
    std::uint16_t indices[6];
    std::memcpy(indices, glb.bin.data() + view["byteOffset"].get<std::size_t>() + idx.value("byteOffset", 0),
                sizeof indices);
    EXPECT_EQ(std::vector<std::uint16_t>(indices, indices + 6), (std::vector<std::uint16_t>{0, 2, 1, 0, 3, 2}));
    // T * S(-2, 1, 1) = (T * S(2, 1, 1)) * mirror: a positive scale.
    const json& a = instancing(doc, 2);
    EXPECT_EQ(accessor_floats(doc, glb.bin, a["TRANSLATION"], 3), (std::vector<float>{5, 1, 0}));
    EXPECT_EQ(accessor_floats(doc, glb.bin, a["SCALE"], 3), (std::vector<float>{2, 1, 1}));
    EXPECT_EQ(accessor_floats(doc, glb.bin, a["ROTATION"], 4), (std::vector<float>{0, 0, 0, 1}));
}

TEST_F(GltfWriter, ShearedInstanceGetsABakedNodeOfItsOwn) {
    Model m = sample_model();
    m.leaves.resize(2);
    m.leaves[1].transform = glm::mat4(1.0f);
    m.leaves[1].transform[1][0] = 1.0f;  // x += y: not TRS
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(m, path("s.glb"), diags)) << messages(diags);
    const Glb glb = parse_glb(read_file(path("s.glb")));
    const json& doc = glb.doc;
    ASSERT_EQ(doc["nodes"].size(), 3u);
    EXPECT_EQ(doc["accessors"][instancing(doc, 1)["TRANSLATION"].get<int>()]["count"], 1);
    EXPECT_EQ(doc["nodes"][2]["name"], "Window_1");
    EXPECT_FALSE(doc["nodes"][2].contains("matrix"));
    EXPECT_FALSE(doc["nodes"][2].contains("extensions"));
    const json& baked = doc["meshes"][doc["nodes"][2]["mesh"].get<int>()]["primitives"][0];
    EXPECT_EQ(accessor_floats(doc, glb.bin, baked["attributes"]["POSITION"], 3),
              (std::vector<float>{0, 0, 0, 1, 0, 0, 2, 1, 0, 1, 1, 0}));
    EXPECT_EQ(accessor_floats(doc, glb.bin, baked["attributes"]["_FEATURE_ID_0"], 1),
              (std::vector<float>{1, 1, 1, 1}));
}

TEST_F(GltfWriter, LevelsOfAnAssetPartShareVertices) {
    // The window and a "reduced level" of it (its first triangle, the same
    // vertices) instanced by two leaves each: one vertex set, two index
    // accessors.
    Model m = sample_model();
    TriMesh level = m.meshes[0];
    level.indices.resize(3);
    m.meshes.push_back(level);
    m.leaves.resize(2);
    m.leaves.push_back(m.leaves[0]);
    m.leaves.push_back(m.leaves[1]);
    for (std::size_t i = 2; i < 4; ++i) {
        m.leaves[i].mesh = 2;
        m.leaves[i].lod_kind = Leaf::LodKind::Reduced;
        m.leaves[i].level = 1;
    }
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(m, path("l.glb"), diags)) << messages(diags);
    const json doc = parse_glb(read_file(path("l.glb"))).doc;
    ASSERT_EQ(doc["nodes"].size(), 3u);
    EXPECT_EQ(doc["nodes"][2]["name"], "assets/window.obj level 1");
    const json& full = doc["meshes"][doc["nodes"][1]["mesh"].get<int>()]["primitives"][0];
    const json& reduced = doc["meshes"][doc["nodes"][2]["mesh"].get<int>()]["primitives"][0];
    EXPECT_EQ(full["attributes"], reduced["attributes"]);
    EXPECT_EQ(doc["accessors"][full["attributes"]["POSITION"].get<int>()]["count"], 4);
    EXPECT_EQ(doc["accessors"][full["indices"].get<int>()]["count"], 6);
    EXPECT_EQ(doc["accessors"][reduced["indices"].get<int>()]["count"], 3);
}

TEST_F(GltfWriter, AccessorsHoldTheMeshData) {
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(sample_model(), path("m.glb"), diags));
    const Glb glb = parse_glb(read_file(path("m.glb")));
    const json& doc = glb.doc;
    const json& window = doc["meshes"][doc["nodes"][2]["mesh"].get<int>()]["primitives"][0];
    const json& roof = doc["meshes"][doc["nodes"][1]["mesh"].get<int>()]["primitives"][0];
    const json& wpos = doc["accessors"][window["attributes"]["POSITION"].get<int>()];
    EXPECT_EQ(wpos["componentType"], 5126);
    EXPECT_EQ(wpos["type"], "VEC3");
    EXPECT_EQ(wpos["count"], 4);
    EXPECT_EQ(wpos["min"], json::array({0, 0, 0}));
    EXPECT_EQ(wpos["max"], json::array({1, 1, 0}));
    const json& rpos = doc["accessors"][roof["attributes"]["POSITION"].get<int>()];
    EXPECT_EQ(rpos["min"], json::array({0, 5, -3}));
    EXPECT_EQ(rpos["max"], json::array({4, 5, 0}));
    EXPECT_EQ(accessor_floats(doc, glb.bin, roof["attributes"]["POSITION"], 3),
              (std::vector<float>{0, 5, 0, 4, 5, 0, 4, 5, -3, 0, 5, -3}));

    EXPECT_TRUE(window["attributes"].contains("TEXCOORD_0"));
    EXPECT_FALSE(roof["attributes"].contains("TEXCOORD_0"));
    // The roof had no normals: computed on writing; it faces up.
    ASSERT_TRUE(roof["attributes"].contains("NORMAL"));
    EXPECT_EQ(accessor_floats(doc, glb.bin, roof["attributes"]["NORMAL"], 3),
              (std::vector<float>{0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0}));

    // 4 vertices: 16-bit indices.
    const json& idx = doc["accessors"][roof["indices"].get<int>()];
    EXPECT_EQ(idx["componentType"], 5123);
    EXPECT_EQ(idx["count"], 6);
    const json& view = doc["bufferViews"][idx["bufferView"].get<int>()];
    EXPECT_EQ(view["target"], 34963);
    std::uint16_t indices[6];
    std::memcpy(indices, glb.bin.data() + view["byteOffset"].get<std::size_t>() + idx.value("byteOffset", 0),
                sizeof indices);
    EXPECT_EQ(std::vector<std::uint16_t>(indices, indices + 6), (std::vector<std::uint16_t>{0, 1, 2, 0, 2, 3}));
    // Views start on 4 bytes; accessors on a multiple of their component size
    // and end inside their view.
    for (const json& v : doc["bufferViews"]) EXPECT_EQ(v["byteOffset"].get<std::size_t>() % 4, 0u);
    for (const json& a : doc["accessors"]) {
        const std::size_t size = a["componentType"] == 5123 ? 2 : 4;
        const std::size_t components = a["type"] == "VEC4" ? 4 : a["type"] == "VEC3" ? 3 : a["type"] == "VEC2" ? 2 : 1;
        const std::size_t offset = a.value("byteOffset", std::size_t{0});
        EXPECT_EQ(offset % size, 0u);
        EXPECT_LE(offset + a["count"].get<std::size_t>() * components * size,
                  doc["bufferViews"][a["bufferView"].get<int>()]["byteLength"].get<std::size_t>());
    }
}

TEST_F(GltfWriter, MaterialsFollowTheModel) {
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(sample_model(), path("m.glb"), diags));
    const json doc = parse_glb(read_file(path("m.glb"))).doc;
    const json& window = doc["meshes"][doc["nodes"][2]["mesh"].get<int>()]["primitives"][0];
    const json& roof = doc["meshes"][doc["nodes"][1]["mesh"].get<int>()]["primitives"][0];
    ASSERT_EQ(doc["materials"].size(), 2u);
    const json& glass = doc["materials"][window["material"].get<int>()];
    EXPECT_EQ(glass["pbrMetallicRoughness"]["baseColorFactor"], json::array({0.25, 0.5, 0.75, 0.5}));
    EXPECT_EQ(glass["pbrMetallicRoughness"]["metallicFactor"], 0.125);
    EXPECT_EQ(glass["pbrMetallicRoughness"]["roughnessFactor"], 0.25);
    EXPECT_EQ(glass["alphaMode"], "BLEND");
    const json& tiles = doc["materials"][roof["material"].get<int>()];
    EXPECT_EQ(tiles["pbrMetallicRoughness"]["baseColorFactor"], json::array({0.5, 0.125, 0.0625, 1}));
    EXPECT_FALSE(tiles.contains("alphaMode"));
}

TEST_F(GltfWriter, GltfEmbedsTheSameBuffer) {
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(sample_model(), path("m.glb"), diags));
    ASSERT_TRUE(write_gltf(sample_model(), path("m.gltf"), diags));
    const Glb glb = parse_glb(read_file(path("m.glb")));
    const json doc = json::parse(read_file(path("m.gltf")));
    const std::string uri = doc["buffers"][0]["uri"];
    const std::string prefix = "data:application/octet-stream;base64,";
    ASSERT_EQ(uri.substr(0, prefix.size()), prefix);
    const std::string bin = base64_decode(uri.substr(prefix.size()));
    EXPECT_EQ(bin.size(), doc["buffers"][0]["byteLength"].get<std::size_t>());
    EXPECT_EQ(bin, glb.bin);
    EXPECT_EQ(doc["nodes"], glb.doc["nodes"]);
    EXPECT_EQ(doc["accessors"], glb.doc["accessors"]);
}

TEST_F(GltfWriter, EmptyModelIsStillGltf) {
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(Model{}, path("e.glb"), diags));
    const std::string bytes = read_file(path("e.glb"));
    EXPECT_EQ(u32_at(bytes, 8), bytes.size());
    EXPECT_EQ(bytes.size(), 20 + u32_at(bytes, 12));  // no BIN chunk
    const json doc = parse_glb(bytes).doc;
    EXPECT_EQ(doc["nodes"].size(), 1u);
    EXPECT_FALSE(doc.contains("meshes"));
    EXPECT_FALSE(doc.contains("buffers"));
}

TEST_F(GltfWriter, ShearIsBakedIntoTheVertices) {
    // glTF node matrices must be TRS; a sheared leaf gets its own vertices.
    Model m = sample_model();
    m.leaves.resize(1);
    m.leaves[0].transform = glm::mat4(1.0f);
    m.leaves[0].transform[1][0] = 1.0f;  // x += y
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(m, path("s.glb"), diags));
    const Glb glb = parse_glb(read_file(path("s.glb")));
    EXPECT_FALSE(glb.doc["nodes"][1].contains("matrix"));
    const int pos = glb.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"];
    // (0,0,0) (1,0,0) (1,1,0) (0,1,0) -> x + y
    EXPECT_EQ(accessor_floats(glb.doc, glb.bin, pos, 3), (std::vector<float>{0, 0, 0, 1, 0, 0, 2, 1, 0, 1, 1, 0}));
}

TEST_F(GltfWriter, BakedMirrorFlipsTheTriangles) {
    // Shear and mirror: baked, and since the winding is no longer flipped by
    // a node matrix, the triangles are: (0 1 2)(0 2 3) -> (0 2 1)(0 3 2).
    Model m = sample_model();
    m.leaves.resize(1);
    m.leaves[0].transform = glm::scale(glm::mat4(1.0f), {-1, 1, 1});
    m.leaves[0].transform[1][0] = 1.0f;
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(m, path("s.glb"), diags));
    const Glb glb = parse_glb(read_file(path("s.glb")));
    EXPECT_FALSE(glb.doc["nodes"][1].contains("matrix"));
    const json& idx = glb.doc["accessors"][glb.doc["meshes"][0]["primitives"][0]["indices"].get<int>()];
    const json& view = glb.doc["bufferViews"][idx["bufferView"].get<int>()];
    std::uint16_t indices[6];
    std::memcpy(indices, glb.bin.data() + view["byteOffset"].get<std::size_t>() + idx.value("byteOffset", 0),
                sizeof indices);
    EXPECT_EQ(std::vector<std::uint16_t>(indices, indices + 6), (std::vector<std::uint16_t>{0, 2, 1, 0, 3, 2}));
}

TEST_F(GltfWriter, BadMeshIndexFailsTheWriteAndWritesNothing) {
    // A file with part of the model missing would pass for the model: the
    // mesh is reported, and nothing is written.
    Model m = sample_model();
    m.meshes[1].indices[4] = 9;  // roof has 4 vertices
    Diagnostics diags;
    EXPECT_FALSE(write_gltf(m, path("b.glb"), diags));
    EXPECT_EQ(diags.error_count(), 2) << messages(diags);  // the mesh, and "nothing written"
    EXPECT_NE(messages(diags).find("vertex index 9"), std::string::npos) << messages(diags);
    EXPECT_NE(messages(diags).find("nothing written"), std::string::npos) << messages(diags);
    EXPECT_FALSE(std::filesystem::exists(path("b.glb")));
}

TEST_F(GltfWriter, ManyLeavesWrite) {
    // 100k instances of one mesh plus 1k own meshes: linear work (the test's
    // timeout catches a quadratic blowup; speed is measured in bench/).
    Model m;
    m.names = {"Window"};
    m.tag_sets = {{0}};
    m.materials = {Material{}};
    m.meshes = {sample_model().meshes[0]};
    for (int i = 0; i < 1000; ++i) m.meshes.push_back(sample_model().meshes[1]);
    for (int i = 0; i < 100000; ++i) {
        Leaf leaf;
        leaf.mesh = i < 1000 ? i + 1 : 0;
        leaf.transform = glm::translate(glm::mat4(1.0f), {float(i % 300), 0, float(i / 300)});
        m.leaves.push_back(leaf);
    }
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(m, path("big.glb"), diags));
    const Glb glb = parse_glb(read_file(path("big.glb")));
    const json& doc = glb.doc;
    // Root, lot 0 with the 1000 meshes used once merged into one primitive,
    // and the instanced quad.
    ASSERT_EQ(doc["nodes"].size(), 3u);
    ASSERT_EQ(doc["meshes"].size(), 2u);
    const json& merged = doc["meshes"][doc["nodes"][1]["mesh"].get<int>()]["primitives"];
    ASSERT_EQ(merged.size(), 1u);
    EXPECT_EQ(doc["accessors"][merged[0]["attributes"]["POSITION"].get<int>()]["count"], 4000);
    EXPECT_EQ(doc["accessors"][instancing(doc, 2)["TRANSLATION"].get<int>()]["count"], 99000);
    const std::vector<float> t = accessor_floats(doc, glb.bin, instancing(doc, 2)["TRANSLATION"], 3);
    EXPECT_EQ(t[0], 1000 % 300);
    EXPECT_EQ(t[2], 1000 / 300);
}

// ------------------------------------------------------------- validator

// The Khronos glTF-Validator through tools/gltf-validate, when node and its
// node_modules are there; returns the report's error count or -1 to skip.
std::string find_on_path(const std::string& exe) {
    const char* env = std::getenv("PATH");
    std::stringstream dirs(env ? env : "");
    for (std::string dir; std::getline(dirs, dir, ':');) {
        const fs::path candidate = fs::path(dir.empty() ? "." : dir) / exe;
        if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
    }
    return {};
}

class GltfValidator : public IoTest {
protected:
    void SetUp() override {
        IoTest::SetUp();
#ifdef PROCLOD_SOURCE_DIR
        script_ = fs::path(PROCLOD_SOURCE_DIR) / "tools" / "gltf-validate" / "validate.mjs";
        const fs::path modules = fs::path(PROCLOD_SOURCE_DIR) / "tools" / "gltf-validate" / "node_modules";
        node_ = find_on_path("node");
        if (node_.empty()) GTEST_SKIP() << "node is not on PATH: glTF-Validator not run";
        if (!fs::exists(modules / "gltf-validator"))
            GTEST_SKIP() << "run `npm ci` in tools/gltf-validate to enable the glTF-Validator tests";
#else
        GTEST_SKIP() << "PROCLOD_SOURCE_DIR not defined: glTF-Validator not run";
#endif
    }

    // Runs the validator; returns its JSON summary (and the exit status).
    json validate(const std::string& file, int& status) {
        const std::string command = "\"" + node_ + "\" \"" + script_.string() + "\" --verbose \"" + file + "\" 2>&1";
        FILE* pipe = ::popen(command.c_str(), "r");
        if (!pipe) return json();
        std::string output;
        char buf[4096];
        while (std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) output.append(buf, n);
        status = ::pclose(pipe);
        status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        output_ = output;
        const std::size_t brace = output.find('{');
        const std::size_t end = output.find('\n', brace);
        return brace == std::string::npos ? json() : json::parse(output.substr(brace, end - brace), nullptr, false);
    }

    std::string node_;
    fs::path script_;
    std::string output_;
};

TEST_F(GltfValidator, GlbAndGltfHaveNoErrorsOrWarnings) {
    Diagnostics diags;
    for (const char* name : {"m.glb", "m.gltf"}) {
        ASSERT_TRUE(write_gltf(sample_model(), path(name), diags));
        int status = -1;
        const json report = validate(path(name), status);
        ASSERT_TRUE(report.is_object()) << output_;
        EXPECT_EQ(report["numErrors"], 0) << name << "\n" << output_;
        EXPECT_EQ(report["numWarnings"], 0) << name << "\n" << output_;
        EXPECT_EQ(status, 0) << output_;
    }
}

TEST_F(GltfValidator, EmptyAndShearedModelsAreValid) {
    Model sheared = sample_model();
    sheared.leaves[0].transform[1][0] = 0.5f;
    sheared.leaves[1].transform = glm::scale(sheared.leaves[1].transform, {-1, 1, 1});  // mirror: still TRS
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(Model{}, path("e.glb"), diags));
    ASSERT_TRUE(write_gltf(sheared, path("s.glb"), diags));
    for (const char* name : {"e.glb", "s.glb"}) {
        int status = -1;
        const json report = validate(path(name), status);
        ASSERT_TRUE(report.is_object()) << output_;
        EXPECT_EQ(report["numErrors"], 0) << name << "\n" << output_;
        EXPECT_EQ(status, 0) << output_;
    }
}

TEST_F(GltfValidator, RandomTrsTransformsAreInstancesThatReadBack) {
    // Rotation x non-uniform scale (with mirrors) x translation, at city
    // scales, plus rounding noise: TRS up to rounding, so every leaf is an
    // instance (no baking), its transform reads back to float precision, and
    // the validator finds no error.
    Model m = sample_model();
    m.leaves.clear();
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f), scale(0.01f, 300.0f), angle(0.0f, 6.2831853f);
    for (int i = 0; i < 500; ++i) {
        Leaf leaf;
        leaf.mesh = i % 2;
        const glm::vec3 axis = glm::normalize(glm::vec3(unit(rng), unit(rng), unit(rng)) + glm::vec3(0, 0, 1e-3f));
        const glm::vec3 s(scale(rng) * (i % 3 == 0 ? -1.0f : 1.0f), scale(rng), scale(rng));
        leaf.transform = glm::translate(glm::mat4(1.0f), 5000.0f * glm::vec3(unit(rng), unit(rng), unit(rng)));
        leaf.transform = glm::scale(glm::rotate(leaf.transform, angle(rng), axis), s);
        // Rounding noise as a long chain of scope operations leaves it.
        for (int c = 0; c < 3; ++c)
            for (int r = 0; r < 3; ++r) leaf.transform[c][r] += 1e-6f * unit(rng) * std::abs(s[c]);
        m.leaves.push_back(leaf);
    }
    // A long thin scope whose short axis leans 1e-5 towards the long one:
    // the validator rejects this matrix as written (NODE_MATRIX_NON_TRS).
    for (const float length : {100.0f, 300.0f}) {
        Leaf leaf;
        leaf.mesh = 0;
        leaf.transform = glm::scale(glm::rotate(glm::mat4(1.0f), 0.5f, {0, 1, 0}), {length, 1, 1});
        leaf.transform[1][0] += 1e-5f;
        m.leaves.push_back(leaf);
    }
    Diagnostics diags;
    GltfOptions per_leaf;  // rows in leaf order: the reader restores that order
    per_leaf.metadata = GltfMetadata::Leaves;
    ASSERT_TRUE(write_gltf(m, path("r.glb"), diags, per_leaf));
    const json doc = parse_glb(read_file(path("r.glb"))).doc;
    // Every leaf is an instance (none baked): the two meshes, each plain and
    // mirrored (every third leaf's x scale is negative).
    std::size_t instances = 0;
    for (const json& node : doc["nodes"]) {
        EXPECT_FALSE(node.contains("matrix"));
        if (node.contains("extensions"))
            instances += doc["accessors"][node["extensions"]["EXT_mesh_gpu_instancing"]["attributes"]["SCALE"].get<int>()]
                             ["count"]
                                 .get<std::size_t>();
    }
    EXPECT_EQ(instances, 502u);
    EXPECT_EQ(doc["nodes"].size(), 5u);
    EXPECT_EQ(doc["meshes"].size(), 4u);
    // Read back, each leaf has its transform (to float precision, relative
    // to its scale) and its mesh's vertices land where they did.
    Model back;
    ASSERT_TRUE(read_gltf(path("r.glb"), back, diags)) << messages(diags);
    ASSERT_EQ(back.leaves.size(), m.leaves.size());
    for (std::size_t i = 0; i < m.leaves.size(); ++i) {
        const glm::mat4& a = m.leaves[i].transform;
        const glm::mat4& b = back.leaves[i].transform;
        for (int c = 0; c < 4; ++c) {
            const float scale = c < 3 ? glm::length(glm::vec3(a[c])) : 5000.0f;
            for (int r = 0; r < 3; ++r) ASSERT_NEAR(b[c][r], a[c][r], 2e-5f * scale + 1e-5f) << i << " " << c << r;
        }
        const TriMesh& mesh = m.meshes[std::size_t(m.leaves[i].mesh)];
        EXPECT_EQ(back.meshes[std::size_t(back.leaves[i].mesh)].positions, mesh.positions) << i;
        EXPECT_EQ(back.meshes[std::size_t(back.leaves[i].mesh)].indices, mesh.indices) << i;
    }
    int status = -1;
    const json report = validate(path("r.glb"), status);
    ASSERT_TRUE(report.is_object()) << output_;
    EXPECT_EQ(report["numErrors"], 0) << output_.substr(0, 2000);
}

TEST_F(GltfValidator, ValidatorCatchesAnError) {
    // The wrapper must fail on a broken file, or the tests above prove nothing.
    const std::string bad = write_text("bad.gltf", R"({"asset":{"version":"2.0"},"nodes":[{"mesh":3}]})");
    int status = -1;
    const json report = validate(bad, status);
    ASSERT_TRUE(report.is_object()) << output_;
    EXPECT_GT(report["numErrors"].get<int>(), 0);
    EXPECT_NE(status, 0);
}

// ------------------------------------------------------------- OBJ

using ObjWriter = IoTest;

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

std::size_t count_prefix(const std::vector<std::string>& lines, const std::string& prefix) {
    return static_cast<std::size_t>(std::count_if(lines.begin(), lines.end(), [&](const std::string& l) {
        return l.compare(0, prefix.size(), prefix) == 0;
    }));
}

TEST_F(ObjWriter, WritesWorldSpaceGroupsAndMaterials) {
    Diagnostics diags;
    ASSERT_TRUE(write_obj(sample_model(), path("city.obj"), diags)) << messages(diags);
    EXPECT_EQ(files(), (std::vector<std::string>{"city.mtl", "city.obj"}));
    const auto lines = lines_of(read_file(path("city.obj")));
    // header 2; three window leaves: o, usemtl, 4 v, 4 vt, 4 vn, 2 f = 16 each;
    // roof: o, usemtl, 4 v, 2 f = 8; the facade has no geometry.
    EXPECT_EQ(lines.size(), 2u + 3 * 16 + 8);
    EXPECT_EQ(lines[1], "mtllib city.mtl");
    EXPECT_EQ(count_prefix(lines, "o "), 4u);
    EXPECT_EQ(count_prefix(lines, "usemtl "), 4u);
    EXPECT_EQ(count_prefix(lines, "v "), 16u);
    EXPECT_EQ(count_prefix(lines, "vt "), 12u);
    EXPECT_EQ(count_prefix(lines, "vn "), 12u);
    EXPECT_EQ(count_prefix(lines, "f "), 8u);
    EXPECT_EQ(lines[2], "o Window_0");
    EXPECT_EQ(lines[3], "usemtl material_0");
    EXPECT_EQ(lines[4], "v 2 1 0");      // (0,0,0) scaled, moved by (2,1,0)
    EXPECT_EQ(lines[6], "v 3.5 3 0");    // (1,1,0) -> (1.5*1+2, 2*1+1, 0)
    EXPECT_EQ(lines[16], "f 1/1/1 2/2/2 3/3/3");
    EXPECT_EQ(lines[34], "o Roof_2");
    EXPECT_EQ(lines[40], "f 9 10 11");   // after two windows' 8 vertices
    EXPECT_EQ(lines[42], "o Window_4");
}

TEST_F(ObjWriter, TinyObjReadsItBack) {
    Diagnostics diags;
    ASSERT_TRUE(write_obj(sample_model(), path("city.obj"), diags));
    tinyobj::ObjReader reader;
    ASSERT_TRUE(reader.ParseFromFile(path("city.obj"))) << reader.Error();
    EXPECT_EQ(reader.GetShapes().size(), 4u);
    EXPECT_EQ(reader.GetAttrib().vertices.size(), 16u * 3);
    const auto& materials = reader.GetMaterials();
    ASSERT_EQ(materials.size(), 2u);
    EXPECT_EQ(materials[0].name, "material_0");
    EXPECT_FLOAT_EQ(materials[0].diffuse[2], 0.75f);
    EXPECT_FLOAT_EQ(materials[0].dissolve, 0.5f);
    EXPECT_FLOAT_EQ(materials[0].roughness, 0.25f);
    EXPECT_EQ(materials[1].diffuse_texname, "textures/tiles.png");
    EXPECT_EQ(reader.GetShapes()[2].mesh.material_ids[0], 1);  // roof
}

TEST_F(ObjWriter, MirroredLeafKeepsItsFrontFace) {
    Model m;
    m.names = {"A"};
    m.tag_sets = {{0}};
    m.materials = {Material{}};
    TriMesh tri;
    tri.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    tri.indices = {0, 1, 2};
    m.meshes = {tri};
    Leaf leaf;
    leaf.mesh = 0;
    leaf.transform = glm::scale(glm::mat4(1.0f), {-1, 1, 1});
    m.leaves = {leaf};
    Diagnostics diags;
    ASSERT_TRUE(write_obj(m, path("m.obj"), diags));
    const auto lines = lines_of(read_file(path("m.obj")));
    // World vertices (0,0,0) (-1,0,0) (0,1,0); order 1 3 2 still faces +z.
    EXPECT_EQ(lines[4], "v 0 0 0");
    EXPECT_EQ(lines[5], "v -1 0 0");
    EXPECT_EQ(lines.back(), "f 1 3 2");
}

// ------------------------------------------------------------- stats

using StatsJson = IoTest;

TEST_F(StatsJson, CountsByHand) {
    Diagnostics diags;
    diags.warning({}, "a warning");
    const std::string text = stats_json(sample_model(), diags);
    const json j = json::parse(text);
    EXPECT_EQ(j["triangles"], 8);
    EXPECT_EQ(j["shapes"], 12);
    EXPECT_EQ(j["leaves"], 5);
    EXPECT_EQ(j["inserts"], json::parse(R"({"assets/window.obj": 3})"));
    // Tag set 0 (Lot Facade Window) on 3 leaves, 1 (Lot Roof) on 1, 2 (Lot Facade) on 1.
    EXPECT_EQ(j["tags"], json::parse(R"({"Lot": 5, "Facade": 4, "Window": 3, "Roof": 1})"));
    EXPECT_EQ(j["levels"], json::parse(R"({"2": 1})"));
    // Printed at float precision: exact here, since every extreme is a vertex
    // coordinate that float holds exactly (x: roof 0, window w1 5; ...).
    EXPECT_EQ(j["bbox"]["min"], json::array({0, 0, -3}));
    EXPECT_EQ(j["bbox"]["max"], json::array({5, 5, 0}));
    EXPECT_EQ(j["warnings"], 1);
    EXPECT_EQ(j["errors"], 0);
    EXPECT_EQ(j["seconds"], 0.25);
    const auto ordered = nlohmann::ordered_json::parse(text);  // keys in the documented order
    EXPECT_EQ(ordered.begin().key(), "triangles");
    EXPECT_EQ(std::prev(ordered.end()).key(), "seconds");
}

TEST_F(StatsJson, EmptyModelAndFile) {
    Diagnostics diags;
    diags.error({}, "e1");
    diags.error({}, "e2");
    const std::string text = stats_json(Model{}, diags);
    EXPECT_NE(text.find("\n  \"triangles\": 0,"), std::string::npos) << text;  // 2-space indent
    const json j = json::parse(text);
    EXPECT_EQ(j["bbox"], json::parse(R"({"min":[0,0,0],"max":[0,0,0]})"));
    EXPECT_EQ(j["errors"], 2);
    EXPECT_TRUE(j["inserts"].is_object() && j["inserts"].empty());
    ASSERT_TRUE(write_stats(Model{}, diags, path("stats.json")));
    EXPECT_EQ(read_file(path("stats.json")), text);
    EXPECT_FALSE(write_stats(Model{}, diags, path("missing/stats.json")));
}

// ------------------------------------------------------------- atomic write

using AtomicWrite = IoTest;

TEST_F(AtomicWrite, ReplacesTheTarget) {
    Diagnostics diags;
    const std::string target = write_text("out.txt", "old contents");
    ASSERT_TRUE(write_file_atomic(target, "new", diags));
    EXPECT_EQ(read_file(target), "new");
    EXPECT_EQ(files(), std::vector<std::string>{"out.txt"});
    EXPECT_EQ(diags.all().size(), 0u);
}

TEST_F(AtomicWrite, MissingDirectoryFailsAndLeavesNothing) {
    Diagnostics diags;
    const std::string target = path("no/such/dir/out.glb");
    EXPECT_FALSE(write_file_atomic(target, "data", diags));
    ASSERT_EQ(diags.error_count(), 1);
    const std::string message = diags.all()[0].message;
    EXPECT_NE(message.find(target), std::string::npos) << message;
    EXPECT_NE(message.find(std::strerror(ENOENT)), std::string::npos) << message;
    EXPECT_FALSE(fs::exists(path("no")));
    EXPECT_TRUE(files().empty());
    // Through the writers too.
    EXPECT_FALSE(write_gltf(sample_model(), target, diags));
    EXPECT_FALSE(write_obj(sample_model(), path("no/city.obj"), diags));
    EXPECT_TRUE(files().empty());
}

TEST_F(AtomicWrite, FailedWriteLeavesTheTargetUntouched) {
    // A file size limit makes write(2) fail with EFBIG half way, as a full
    // disk would (we run as root, so permissions cannot make it fail).
    const std::string target = write_text("out.bin", "old contents");
    struct rlimit saved;
    ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
    const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
    struct rlimit small = saved;
    small.rlim_cur = 4096;
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
    Diagnostics diags;
    const bool ok = write_file_atomic(target, std::string(100000, 'x'), diags);
    ::setrlimit(RLIMIT_FSIZE, &saved);
    std::signal(SIGXFSZ, old_handler);
    EXPECT_FALSE(ok);
    ASSERT_EQ(diags.error_count(), 1);
    EXPECT_NE(diags.all()[0].message.find(std::strerror(EFBIG)), std::string::npos) << messages(diags);
    EXPECT_EQ(read_file(target), "old contents");
    EXPECT_EQ(files(), std::vector<std::string>{"out.bin"});
}

TEST_F(AtomicWrite, DirectoryTargetIsNotReplaced) {
    fs::create_directory(path("taken"));
    Diagnostics diags;
    EXPECT_FALSE(write_file_atomic(path("taken"), "data", diags));
    EXPECT_EQ(diags.error_count(), 1);
    EXPECT_TRUE(fs::is_directory(path("taken")));
    EXPECT_EQ(files(), std::vector<std::string>{"taken"});
}

TEST_F(AtomicWrite, WriteModelDispatchesOnExtension) {
    Diagnostics diags;
    EXPECT_FALSE(write_model(sample_model(), path("m.xyz"), diags));
    ASSERT_EQ(diags.error_count(), 1);
    EXPECT_EQ(diags.all()[0].message, "unknown output format '.xyz' (use .glb, .gltf or .obj)");
    EXPECT_TRUE(files().empty());
    ASSERT_TRUE(write_model(sample_model(), path("m.GLB"), diags));
    EXPECT_EQ(read_file(path("m.GLB")).substr(0, 4), "glTF");
    ASSERT_TRUE(write_model(sample_model(), path("m.gltf"), diags));
    EXPECT_EQ(read_file(path("m.gltf")).substr(0, 1), "{");
    ASSERT_TRUE(write_model(sample_model(), path("m.obj"), diags));
    EXPECT_TRUE(fs::exists(path("m.mtl")));
    EXPECT_EQ(diags.error_count(), 1);
}

// ------------------------------------------------------------- lots

using LotReader = IoTest;

// Twice the signed area of the loop's projection on the xz-plane, positive
// when counter-clockwise seen from +y (the y component of Newell's normal).
double up_area2(const std::vector<vec3>& loop) {
    double sum = 0;
    for (std::size_t i = 0; i < loop.size(); ++i) {
        const vec3& a = loop[i];
        const vec3& b = loop[(i + 1) % loop.size()];
        sum += a.z * b.x - a.x * b.z;
    }
    return sum;
}

TEST(RectangleLot, CounterClockwiseFromAbove) {
    const Lot lot = rectangle_lot(10, 20);
    EXPECT_EQ(lot.polygon.outer,
              (std::vector<vec3>{{0, 0, 0}, {10, 0, 0}, {10, 0, -20}, {0, 0, -20}}));
    EXPECT_TRUE(lot.polygon.holes.empty());
    EXPECT_DOUBLE_EQ(up_area2(lot.polygon.outer), 400.0);
}

TEST_F(LotReader, PolygonWithHoleIsReoriented) {
    // Outer ring clockwise on the map, hole counter-clockwise: both wrong.
    const std::string file = write_text("lots.geojson", R"({
      "type": "FeatureCollection",
      "features": [{
        "type": "Feature",
        "properties": {"start_rule": "Building", "height": 12.5, "floors": 4,
                       "name": "Town hall", "historic": true, "note": null},
        "geometry": {"type": "Polygon", "coordinates": [
          [[0, 0], [0, 10, 3], [10, 10], [10, 0], [0, 0]],
          [[2, 2], [4, 2], [4, 4], [2, 4], [2, 2]]]}
      }]})");
    Diagnostics diags;
    const std::vector<Lot> lots = read_lots(file, diags);
    EXPECT_EQ(diags.all().size(), 0u) << messages(diags);
    ASSERT_EQ(lots.size(), 1u);
    const Lot& lot = lots[0];
    // Reversed, closing point dropped, (x, y) -> (x, 0, -y), z ignored.
    EXPECT_EQ(lot.polygon.outer, (std::vector<vec3>{{10, 0, 0}, {10, 0, -10}, {0, 0, -10}, {0, 0, 0}}));
    ASSERT_EQ(lot.polygon.holes.size(), 1u);
    EXPECT_EQ(lot.polygon.holes[0], (std::vector<vec3>{{2, 0, -4}, {4, 0, -4}, {4, 0, -2}, {2, 0, -2}}));
    EXPECT_DOUBLE_EQ(up_area2(lot.polygon.outer), 200.0);
    EXPECT_DOUBLE_EQ(up_area2(lot.polygon.holes[0]), -8.0);
    EXPECT_EQ(lot.start_rule, "Building");
    EXPECT_EQ(lot.attributes, (std::map<std::string, std::string>{
                                  {"height", "12.5"}, {"floors", "4"}, {"name", "Town hall"}, {"historic", "true"}}));
    EXPECT_EQ(lot.name, file + ":feature 0");
}

TEST_F(LotReader, MultiPolygonGivesOneLotEach) {
    const std::string file = write_text("multi.json", R"({"type": "Feature",
      "properties": {"startRule": "Park"},
      "geometry": {"type": "MultiPolygon", "coordinates": [
        [[[0, 0], [5, 0], [5, 5], [0, 0]]],
        [[[10, 0], [20, 0], [20, 4], [10, 4], [10, 0]]]]}})");
    Diagnostics diags;
    const std::vector<Lot> lots = read_lots(file, diags);
    EXPECT_EQ(diags.all().size(), 0u) << messages(diags);
    ASSERT_EQ(lots.size(), 2u);
    EXPECT_EQ(lots[0].polygon.outer, (std::vector<vec3>{{0, 0, 0}, {5, 0, 0}, {5, 0, -5}}));
    EXPECT_EQ(lots[1].polygon.outer.size(), 4u);
    EXPECT_DOUBLE_EQ(up_area2(lots[1].polygon.outer), 80.0);
    EXPECT_EQ(lots[0].start_rule, "Park");
    EXPECT_EQ(lots[1].start_rule, "Park");
    EXPECT_TRUE(lots[0].attributes.empty());
    EXPECT_EQ(lots[0].name, file + ":feature 0, polygon 0");
    EXPECT_EQ(lots[1].name, file + ":feature 0, polygon 1");
}

TEST_F(LotReader, BareGeometry) {
    const std::string file = write_text("one.geojson", R"({"type": "Polygon",
      "coordinates": [[[0, 0], [3, 0], [3, 2], [0, 2]]]})");
    Diagnostics diags;
    const std::vector<Lot> lots = read_lots(file, diags);
    ASSERT_EQ(lots.size(), 1u);
    EXPECT_EQ(lots[0].polygon.outer, (std::vector<vec3>{{0, 0, 0}, {3, 0, 0}, {3, 0, -2}, {0, 0, -2}}));
    EXPECT_EQ(lots[0].name, file);
}

TEST_F(LotReader, BadPolygonsAreWarnedAndSkipped) {
    const std::string file = write_text("bad.geojson", R"({"type": "FeatureCollection", "features": [
      {"type": "Feature", "properties": {}, "geometry": {"type": "LineString", "coordinates": [[0, 0], [1, 1]]}},
      {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [1, 1], [2, 2], [0, 0]]]}},
      {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 0], [0, 0]]]}},
      {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [1, "a"], [1, 1]]]}},
      {"type": "Feature", "properties": {}, "geometry": null},
      {"type": "Feature", "properties": {"keep": "me"}, "geometry": {"type": "Polygon", "coordinates": [
        [[0, 0], [4, 0], [4, 4], [0, 4]], [[1, 1], [2, 2], [3, 3]]]}}
    ]})");
    Diagnostics diags;
    const std::vector<Lot> lots = read_lots(file, diags);
    ASSERT_EQ(lots.size(), 1u);
    EXPECT_EQ(lots[0].attributes.at("keep"), "me");
    EXPECT_TRUE(lots[0].polygon.holes.empty());  // the collinear hole is dropped
    EXPECT_EQ(diags.error_count(), 0);
    ASSERT_EQ(diags.warning_count(), 6) << messages(diags);
    const std::vector<Diagnostic> all = diags.all();
    const auto has = [&](const std::string& text) {
        return std::any_of(all.begin(), all.end(), [&](const Diagnostic& d) {
            return d.message.find(text) != std::string::npos && d.loc.file && *d.loc.file == file;
        });
    };
    EXPECT_TRUE(has("feature 0: LineString geometry is not a polygon")) << messages(diags);
    EXPECT_TRUE(has("feature 1: polygon has zero area")) << messages(diags);
    EXPECT_TRUE(has("feature 2: polygon has fewer than 3 distinct points")) << messages(diags);
    EXPECT_TRUE(has("feature 3: a position is not an array of two or three numbers")) << messages(diags);
    EXPECT_TRUE(has("feature 4: feature has no geometry")) << messages(diags);
    EXPECT_TRUE(has("feature 5: hole 1 has zero area")) << messages(diags);
}

TEST_F(LotReader, BrokenJsonReportsLineAndColumn) {
    // The trailing comma makes ']' on line 5, column 3 unexpected.
    const std::string file = write_text("broken.geojson",
                                        "{\n"
                                        "  \"type\": \"FeatureCollection\",\n"
                                        "  \"features\": [\n"
                                        "    {\"type\": \"Feature\", \"geometry\": null},\n"
                                        "  ]\n"
                                        "}\n");
    Diagnostics diags;
    EXPECT_TRUE(read_lots(file, diags).empty());
    ASSERT_EQ(diags.error_count(), 1);
    const Diagnostic d = diags.all()[0];
    ASSERT_NE(d.loc.file, nullptr);
    EXPECT_EQ(*d.loc.file, file);
    EXPECT_EQ(d.loc.line, 5);
    EXPECT_EQ(d.loc.column, 3);
    EXPECT_EQ(d.message.find("invalid JSON: "), 0u) << d.message;
    EXPECT_EQ(d.message.find("[json.exception"), std::string::npos) << d.message;
}

TEST_F(LotReader, InfiniteNumberIsAJsonErrorWithPosition) {
    // JSON has no NaN or infinity; an overflowing literal is the nearest thing.
    const std::string file = write_text("inf.geojson", "{\"type\": \"Polygon\",\n"
                                                       " \"coordinates\": [[[0, 0], [1e999, 0], [1, 1]]]}");
    Diagnostics diags;
    EXPECT_TRUE(read_lots(file, diags).empty());
    ASSERT_EQ(diags.error_count(), 1);
    const Diagnostic d = diags.all()[0];
    EXPECT_EQ(d.loc.line, 2);
    EXPECT_EQ(d.loc.column, 28);  // the literal starts after " \"coordinates\": [[[0, 0], ["
    EXPECT_EQ(d.message, "invalid JSON: number overflow parsing '1e999'");
}

TEST_F(LotReader, UnreadableAndUnknownFiles) {
    Diagnostics diags;
    EXPECT_TRUE(read_lots(path("missing.geojson"), diags).empty());
    EXPECT_TRUE(read_lots(path("missing.obj"), diags).empty());
    EXPECT_EQ(diags.error_count(), 2);
    EXPECT_NE(diags.all()[0].message.find("cannot read lot file: it does not exist"), std::string::npos)
        << messages(diags);
    EXPECT_TRUE(read_lots(write_text("lots.shp", "x"), diags).empty());
    EXPECT_EQ(diags.all().back().message, "unknown lot format '.shp' (use .geojson, .json or .obj)");
    EXPECT_TRUE(read_lots(write_text("list.json", "[1, 2]"), diags).empty());
    EXPECT_EQ(diags.error_count(), 4);
}

TEST_F(LotReader, DegreesAreProjectedWithANote) {
    // More in test_footprints.cpp (GeoProjection.*).
    const std::string file = write_text("wgs84.geojson", R"({"type": "Polygon", "coordinates":
      [[[8.54, 47.37], [8.5401, 47.37], [8.5401, 47.3701], [8.54, 47.37]]]})");
    Diagnostics diags;
    const std::vector<Lot> lots = read_lots(file, diags);
    ASSERT_EQ(lots.size(), 1u);
    // A triangle of 0.0001 x 0.0001 degrees at latitude 47.37: 7.551 x 11.118 m, half of it.
    EXPECT_NEAR(up_area2(lots[0].polygon.outer), 7.551 * 11.118, 0.05);
    EXPECT_EQ(diags.warning_count(), 0);
    ASSERT_EQ(diags.all().size(), 1u);
    EXPECT_EQ(diags.all()[0].severity, Severity::Note);
    EXPECT_NE(diags.all()[0].message.find("longitude/latitude"), std::string::npos);
}

TEST_F(LotReader, ObjNumbersThatAreNotFiniteAreErrorsWithTheirPlace) {
    // tinyobjloader would read these as infinity, 0, or (vw) undefined behaviour.
    for (const auto& [line, what] : std::vector<std::pair<std::string, std::string>>{
             {"v 1e999 0 0", "'1e999' is beyond the range of a float, at "},
             {"v one 0 0", "vertex coordinate 'one' is not a number (at "},
             {"vw 1 1e39 0.5", "vertex weight value '1e39' is not a number within int range (at "},
             // Not a comment to tinyobjloader, which reads 1e15 as a joint id.
             {"vw #x 1e15 0.5", "vertex weight value '#x' is not a number within int range (at "}}) {
        const std::string file = write_text("bad.obj", "v 0 0 0\nv 10 0 0\nv 10 0 -8\n" + line + "\nf 1 2 3\n");
        Diagnostics diags;
        EXPECT_TRUE(read_lots(file, diags).empty()) << line;
        const std::string m = messages(diags);
        EXPECT_NE(m.find(what + file + ":4:"), std::string::npos) << m;
        EXPECT_GT(diags.error_count(), 0) << line;
    }
}

TEST_F(LotReader, ObjFacesAreLotsFacingUp) {
    const std::string file = write_text("lots.obj",
                                        "# three faces\n"
                                        "v 0 0 0\nv 10 0 0\nv 10 0 -8\nv 0 0 -8\n"
                                        "v 20 0 0\nv 20 0 -5\nv 30 0 0\n"
                                        "f 1 2 3 4\n"   // counter-clockwise from above
                                        "f 5 6 7\n"     // clockwise: turned over
                                        "f 1 2 5\n");  // collinear: skipped
    Diagnostics diags;
    const std::vector<Lot> lots = read_lots(file, diags);
    ASSERT_EQ(lots.size(), 2u) << messages(diags);
    EXPECT_EQ(lots[0].polygon.outer, (std::vector<vec3>{{0, 0, 0}, {10, 0, 0}, {10, 0, -8}, {0, 0, -8}}));
    EXPECT_EQ(lots[1].polygon.outer, (std::vector<vec3>{{30, 0, 0}, {20, 0, -5}, {20, 0, 0}}));
    EXPECT_DOUBLE_EQ(up_area2(lots[1].polygon.outer), 50.0);
    EXPECT_EQ(lots[0].name, file + ":face 0");
    EXPECT_EQ(lots[1].name, file + ":face 1");
    ASSERT_EQ(diags.warning_count(), 1) << messages(diags);
    EXPECT_NE(diags.all()[0].message.find("face 2: face has zero area"), std::string::npos) << messages(diags);
}

// ------------------------------------------------------------- textures

// PNG (RFC 2083 / ISO 15948) chunks: length and CRC-32 big endian, the CRC
// over type and data; the image data a zlib stream (RFC 1950) holding one
// stored deflate block (RFC 1951 3.2.4), checked by Adler-32.
std::uint32_t png_crc32(std::string_view bytes) {
    std::uint32_t c = 0xFFFFFFFFu;
    for (char ch : bytes) {
        c ^= static_cast<std::uint8_t>(ch);
        for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return ~c;
}

std::string big_endian32(std::uint32_t v) {
    return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
}

std::string png_chunk(const std::string& type, const std::string& data) {
    return big_endian32(static_cast<std::uint32_t>(data.size())) + type + data + big_endian32(png_crc32(type + data));
}

// A 2x2 RGBA image, 8 bits per channel: opaque red, transparent black on the
// first row; transparent black, opaque white on the second.
std::string tiny_png() {
    const std::string rows[2] = {std::string("\0\xff\0\0\xff\0\0\0\0", 9), std::string("\0\0\0\0\0\xff\xff\xff\xff", 9)};
    const std::string raw = rows[0] + rows[1];  // each row: filter type 0, then the pixels
    std::uint32_t a = 1, b = 0;
    for (char c : raw) {
        a = (a + static_cast<std::uint8_t>(c)) % 65521;
        b = (b + a) % 65521;
    }
    std::string zlib("\x78\x01", 2);  // deflate, 32K window; (0x78 * 256 + 0x01) % 31 == 0
    zlib += std::string("\x01\x12\x00\xed\xff", 5);  // final stored block, LEN 18, NLEN ~18 (little endian)
    zlib += raw + big_endian32(b << 16 | a);
    const std::string ihdr = big_endian32(2) + big_endian32(2) + std::string("\x08\x06\x00\x00\x00", 5);
    return std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", ihdr) + png_chunk("IDAT", zlib) +
           png_chunk("IEND", "");
}

TEST(GltfTexturePng, TinyPngIsWellFormed) {
    // Known values: CRC-32 of "123456789" and of the IEND chunk type.
    EXPECT_EQ(png_crc32("123456789"), 0xCBF43926u);
    const std::string png = tiny_png();
    // 8 signature + IHDR 12 + 13 + IDAT 12 + 29 (2 + 5 + 18 + 4) + IEND 12.
    ASSERT_EQ(png.size(), 86u);
    EXPECT_EQ(png.substr(png.size() - 4), "\xae\x42\x60\x82");
    EXPECT_EQ(png.substr(12, 4), "IHDR");
    // The same bytes as made (and decoded) by Python's zlib and checked by file(1).
    std::string hex;
    for (char c : png) {
        static constexpr char kHex[] = "0123456789abcdef";
        hex += kHex[static_cast<std::uint8_t>(c) >> 4];
        hex += kHex[static_cast<std::uint8_t>(c) & 15];
    }
    EXPECT_EQ(hex,
              "89504e470d0a1a0a0000000d494844520000000200000002080600000072b60d24"
              "0000001d494441547801011200edff00ff0000ff000000000000000000ffffffff28e905fb"
              "284ce3540000000049454e44ae426082");
}

// An impostor: a 2 x 3 quad with uvs (no normals) and an alpha-tested
// textured material; a unit box without uvs twice, once with a plain
// material, once with the impostor's (its primitive must not get the texture).
Model textured_model(const std::string& texture_file) {
    Model m;
    m.names = {"Impostor", "Box"};
    m.tag_sets = {{0}, {1}};
    TriMesh quad;
    quad.positions = {{0, 0, 0}, {2, 0, 0}, {2, 3, 0}, {0, 3, 0}};
    quad.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    quad.indices = {0, 1, 2, 0, 2, 3};
    TriMesh box;
    for (int i = 0; i < 8; ++i) box.positions.push_back({float(i & 1), float(i >> 1 & 1), float(i >> 2 & 1)});
    // Outward, counter-clockwise: -z, +z, -y, +y, -x, +x.
    box.indices = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                   2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
    m.meshes = {quad, box};
    Material impostor;
    impostor.texture_file = texture_file;
    impostor.alpha_mask = true;
    Material plain;
    plain.color = {0.5f, 0.5f, 0.5f, 1.0f};
    m.materials = {impostor, plain};
    Leaf q;
    q.rule = 0;
    q.mesh = 0;
    q.material = 0;
    q.lod_kind = Leaf::LodKind::Impostor;
    Leaf b;
    b.rule = 1;
    b.tags = 1;
    b.mesh = 1;
    b.material = 1;
    b.transform = glm::translate(glm::mat4(1.0f), {4, 0, 0});
    Leaf b2 = b;
    b2.material = 0;
    b2.transform = glm::translate(glm::mat4(1.0f), {6, 0, 0});
    m.leaves = {q, b, b2};
    return m;
}

const json& primitive_of(const json& doc, int node) {
    return doc["meshes"][doc["nodes"][node]["mesh"].get<int>()]["primitives"][0];
}

using GltfTextureWriter = IoTest;

// These tests look at textures and the buffer's layout: without product
// metadata (its columns would come between the geometry and the images).
GltfOptions bare() {
    GltfOptions o;
    o.metadata = GltfMetadata::None;
    return o;
}

TEST_F(GltfTextureWriter, GlbEmbedsTheImpostorImage) {
    const std::string png = tiny_png();
    const std::string file = write_text("impostor.png", png);
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(textured_model(file), path("m.glb"), diags, bare()));
    EXPECT_EQ(diags.all().size(), 0u) << messages(diags);
    const std::string bytes = read_file(path("m.glb"));
    EXPECT_EQ(u32_at(bytes, 8), bytes.size());
    const Glb glb = parse_glb(bytes);
    const json& doc = glb.doc;

    // One image, in its own bufferView after the geometry's six views
    // (positions, normals, uvs, 16-bit indices, instance vec3 and vec4).
    // The quad (used once) is the lot's merged geometry; the box (twice) is
    // two instanced nodes, one per material. Padded sections: positions
    // (4 + 8) * 12 = 144, normals 144, uvs 4 * 8 = 32, indices (6 + 36) * 2
    // = 84, translations and scales 4 * 12 = 48, rotations 2 * 16 = 32: the
    // image starts at 484; the buffer ends at 484 + 88 (86 padded).
    ASSERT_EQ(doc["images"].size(), 1u);
    EXPECT_EQ(doc["images"][0], json::parse(R"({"bufferView":6,"mimeType":"image/png"})"));
    ASSERT_EQ(doc["bufferViews"].size(), 7u);
    EXPECT_EQ(doc["bufferViews"][6], json::parse(R"({"buffer":0,"byteOffset":484,"byteLength":86})"));
    EXPECT_EQ(doc["buffers"][0]["byteLength"], 572);
    EXPECT_EQ(glb.bin.size(), 572u);
    EXPECT_EQ(glb.bin.substr(484, 86), png);
    EXPECT_EQ(glb.bin.substr(570), std::string(2, '\0'));

    ASSERT_EQ(doc["samplers"].size(), 1u);  // alpha-tested: clamp to edge, trilinear
    EXPECT_EQ(doc["samplers"][0],
              json::parse(R"({"magFilter":9729,"minFilter":9987,"wrapS":33071,"wrapT":33071})"));
    EXPECT_EQ(doc["textures"], json::parse(R"([{"sampler":0,"source":0}])"));

    // Materials in order of first use: impostor with uvs, plain, impostor
    // without uvs (the box): same factors and alpha mode, no texture.
    ASSERT_EQ(doc["materials"].size(), 3u);
    const json& quad = primitive_of(doc, 1);
    EXPECT_TRUE(quad["attributes"].contains("TEXCOORD_0"));
    ASSERT_EQ(quad["material"], 0);
    const json& impostor = doc["materials"][0];
    EXPECT_EQ(impostor["pbrMetallicRoughness"]["baseColorTexture"], json::parse(R"({"index":0})"));
    EXPECT_EQ(impostor["pbrMetallicRoughness"]["baseColorFactor"], json::array({1, 1, 1, 1}));
    EXPECT_EQ(impostor["alphaMode"], "MASK");
    EXPECT_EQ(impostor["alphaCutoff"], 0.5);
    EXPECT_EQ(impostor["doubleSided"], true);
    EXPECT_EQ(primitive_of(doc, 2)["material"], 1);
    EXPECT_FALSE(doc["materials"][1].contains("alphaMode"));
    EXPECT_FALSE(doc["materials"][1]["pbrMetallicRoughness"].contains("baseColorTexture"));
    const json& box = primitive_of(doc, 3);
    EXPECT_FALSE(box["attributes"].contains("TEXCOORD_0"));
    ASSERT_EQ(box["material"], 2);
    const json& untextured = doc["materials"][2];
    EXPECT_FALSE(untextured["pbrMetallicRoughness"].contains("baseColorTexture"));
    EXPECT_EQ(untextured["name"], impostor["name"]);
    EXPECT_EQ(untextured["alphaMode"], "MASK");
    // The two box nodes share the stored box: 4 + 3 accessors, and each
    // node's TRANSLATION, ROTATION and SCALE.
    EXPECT_EQ(doc["accessors"].size(), 13u);
    EXPECT_EQ(box["attributes"], primitive_of(doc, 2)["attributes"]);
}

TEST_F(GltfTextureWriter, GltfCarriesTheImageInTheDataUri) {
    const std::string png = tiny_png();
    const Model m = textured_model(write_text("impostor.png", png));
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(m, path("m.glb"), diags, bare()));
    ASSERT_TRUE(write_gltf(m, path("m.gltf"), diags, bare()));
    EXPECT_EQ(diags.all().size(), 0u) << messages(diags);
    const Glb glb = parse_glb(read_file(path("m.glb")));
    const json doc = json::parse(read_file(path("m.gltf")));
    const std::string uri = doc["buffers"][0]["uri"];
    const std::string prefix = "data:application/octet-stream;base64,";
    ASSERT_EQ(uri.substr(0, prefix.size()), prefix);
    const std::string bin = base64_decode(uri.substr(prefix.size()));
    EXPECT_EQ(bin, glb.bin);
    EXPECT_EQ(bin.substr(484, 86), png);
    for (const char* key : {"images", "samplers", "textures", "materials", "bufferViews"})
        EXPECT_EQ(doc[key], glb.doc[key]) << key;
}

TEST_F(GltfTextureWriter, OneFileIsEmbeddedOnce) {
    // Three materials name one file three ways; two are alpha-tested (clamp),
    // one is a colormap (repeat): one image, two samplers, two textures.
    const std::string png = tiny_png();
    fs::create_directory(path("tex"));
    const std::string file = write_text("tex/t.png", png);
    Model m = textured_model(file);
    m.meshes.resize(1);  // just the quad
    m.materials.resize(3);
    m.materials[0].texture_file = path("tex/./t.png");
    m.materials[1] = Material{};
    m.materials[1].texture_file = path("tex/../tex/t.png");
    m.materials[1].texture = "colormaps/t.png";
    m.materials[2] = m.materials[0];
    m.materials[2].texture_file = file;
    m.materials[2].color = {0.5f, 1.0f, 1.0f, 1.0f};
    const Leaf quad_leaf = m.leaves[0];
    m.leaves.assign(3, quad_leaf);
    for (std::uint32_t i = 0; i < 3; ++i) {
        m.leaves[i].material = i;
        m.leaves[i].transform = glm::translate(glm::mat4(1.0f), {3.0f * float(i), 0, 0});
    }
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(m, path("m.glb"), diags, bare()));
    EXPECT_EQ(diags.all().size(), 0u) << messages(diags);
    const Glb glb = parse_glb(read_file(path("m.glb")));
    const json& doc = glb.doc;
    // Quad only, three instanced nodes: positions 48, normals 48, uvs 32,
    // indices 12, translations and scales 72, rotations 48 -> image at 260.
    ASSERT_EQ(doc["images"].size(), 1u);
    EXPECT_EQ(doc["bufferViews"][6], json::parse(R"({"buffer":0,"byteOffset":260,"byteLength":86})"));
    EXPECT_EQ(glb.bin.size(), 348u);
    EXPECT_EQ(glb.bin.substr(260, 86), png);
    ASSERT_EQ(doc["samplers"].size(), 2u);
    EXPECT_EQ(doc["samplers"][0]["wrapS"], 33071);
    EXPECT_EQ(doc["samplers"][1]["wrapS"], 10497);
    EXPECT_EQ(doc["samplers"][1]["wrapT"], 10497);
    EXPECT_EQ(doc["textures"], json::parse(R"([{"sampler":0,"source":0},{"sampler":1,"source":0}])"));
    ASSERT_EQ(doc["materials"].size(), 3u);
    EXPECT_EQ(doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["index"], 0);
    EXPECT_EQ(doc["materials"][1]["pbrMetallicRoughness"]["baseColorTexture"]["index"], 1);
    EXPECT_EQ(doc["materials"][2]["pbrMetallicRoughness"]["baseColorTexture"]["index"], 0);
    EXPECT_FALSE(doc["materials"][1].contains("alphaMode"));
    EXPECT_EQ(doc["materials"][1]["extras"], json::parse(R"({"texture":"colormaps/t.png"})"));
}

TEST_F(GltfTextureWriter, MissingFileWarnsOnceAndIsLeftOut) {
    Model m = textured_model(path("missing.png"));
    m.materials[1].texture_file = path("missing.png");  // a second material, same file
    Leaf quad = m.leaves[0];
    quad.material = 1;
    m.leaves.push_back(quad);  // node 4: the quad with material 1
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(m, path("m.glb"), diags, bare()));
    EXPECT_EQ(diags.error_count(), 0) << messages(diags);
    ASSERT_EQ(diags.warning_count(), 1) << messages(diags);
    EXPECT_EQ(diags.all()[0].message,
              "texture file '" + path("missing.png") + "' does not exist; material written untextured");
    const Glb glb = parse_glb(read_file(path("m.glb")));
    const json& doc = glb.doc;
    for (const char* key : {"images", "samplers", "textures"}) EXPECT_FALSE(doc.contains(key)) << key;
    EXPECT_EQ(doc["bufferViews"].size(), 6u);
    // positions 144, normals 144, uvs 32, indices 84, four instanced nodes'
    // translations and scales 96 and rotations 64.
    EXPECT_EQ(glb.bin.size(), 564u);
    // Each material is written once, untextured: with uvs or without.
    ASSERT_EQ(doc["materials"].size(), 2u);
    EXPECT_EQ(primitive_of(doc, 1)["material"], 0);
    EXPECT_EQ(primitive_of(doc, 3)["material"], 0);
    EXPECT_EQ(primitive_of(doc, 2)["material"], 1);
    EXPECT_EQ(primitive_of(doc, 4)["material"], 1);
    EXPECT_EQ(doc["meshes"].size(), 4u);
    EXPECT_EQ(doc["materials"][0]["alphaMode"], "MASK");
    for (const json& material : doc["materials"])
        EXPECT_FALSE(material["pbrMetallicRoughness"].contains("baseColorTexture"));
}

TEST_F(GltfTextureWriter, NonImagesAreWarningsAndJpegIsRecognized) {
    fs::create_directory(path("folder.png"));
    std::string big("\x89PNG\r\n\x1a\n", 8);
    const std::string huge = write_text("huge.png", big);
    fs::resize_file(huge, (std::uintmax_t{64} << 20) + 1);  // sparse: one byte over the cap
    // A real JPEG (the writer decodes a JPEG once: a broken one is refused,
    // tests/io/test_texture_maps.cpp).
    assets::RgbaImage grey;
    grey.width = grey.height = 8;
    grey.rgba.assign(8 * 8 * 4, 128);
    const std::string jpeg_bytes = assets::encode_jpeg(grey);
    const std::string jpeg = write_text("photo.jpg", jpeg_bytes);
    Model m = textured_model(write_text("notes.png", "not an image"));
    m.meshes[1] = m.meshes[0];  // every leaf has uvs
    for (const std::string& file : {path("folder.png"), huge, jpeg}) {
        Material textured = m.materials[0];
        textured.texture_file = file;
        m.materials.push_back(textured);
        Leaf leaf = m.leaves[0];
        leaf.material = static_cast<std::uint32_t>(m.materials.size() - 1);
        m.leaves.push_back(leaf);
    }
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(m, path("m.glb"), diags, bare()));
    EXPECT_EQ(diags.error_count(), 0) << messages(diags);
    ASSERT_EQ(diags.warning_count(), 3) << messages(diags);
    const std::vector<Diagnostic> all = diags.all();
    EXPECT_EQ(all[0].message, "texture file '" + path("notes.png") +
                                  "' is not a PNG or JPEG image; material written untextured");
    EXPECT_EQ(all[1].message, "texture file '" + path("folder.png") +
                                  "' is a directory, not a regular file; material written untextured");
    EXPECT_EQ(all[2].message, "texture file '" + huge + "' is larger than 64 MiB; material written untextured");
    const json doc = parse_glb(read_file(path("m.glb"))).doc;
    EXPECT_EQ(doc["images"], json::parse(R"([{"bufferView":6,"mimeType":"image/jpeg"}])"));
    EXPECT_EQ(doc["bufferViews"][6]["byteLength"], jpeg_bytes.size());
}

class GltfTextureValidator : public GltfValidator {};

TEST_F(GltfTextureValidator, TexturedModelsHaveNoErrorsOrWarnings) {
    const std::string file = write_text("impostor.png", tiny_png());
    Model shared = textured_model(file);
    shared.materials[1].texture_file = file;  // a colormap (repeat): untextured variant on the box
    Leaf quad = shared.leaves[0];
    quad.material = 1;
    shared.leaves.push_back(quad);  // and textured on the quad: a second sampler and texture
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(textured_model(file), path("m.glb"), diags));
    ASSERT_TRUE(write_gltf(textured_model(file), path("m.gltf"), diags));
    ASSERT_TRUE(write_gltf(shared, path("s.glb"), diags));
    ASSERT_TRUE(write_gltf(textured_model(path("missing.png")), path("x.glb"), diags));
    EXPECT_EQ(diags.warning_count(), 1) << messages(diags);  // the missing file
    for (const char* name : {"m.glb", "m.gltf", "s.glb", "x.glb"}) {
        int status = -1;
        const json report = validate(path(name), status);
        ASSERT_TRUE(report.is_object()) << output_;
        EXPECT_EQ(report["numErrors"], 0) << name << "\n" << output_;
        EXPECT_EQ(report["numWarnings"], 0) << name << "\n" << output_;
        EXPECT_EQ(status, 0) << output_;
    }
}

TEST_F(GltfTextureValidator, ValidatorSeesAMissingTexcoord) {
    // Proves the test above would catch a textured material on a primitive
    // without TEXCOORD_0: the same file with the box pointed at material 0.
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(textured_model(write_text("impostor.png", tiny_png())), path("m.gltf"), diags));
    json doc = json::parse(read_file(path("m.gltf")));
    ASSERT_EQ(doc["meshes"][2]["primitives"][0]["material"], 2);
    doc["meshes"][2]["primitives"][0]["material"] = 0;
    const std::string broken = write_text("broken.gltf", doc.dump());
    int status = -1;
    const json report = validate(broken, status);
    ASSERT_TRUE(report.is_object()) << output_;
    EXPECT_GT(report["numErrors"].get<int>() + report["numWarnings"].get<int>(), 0) << output_;
}

// ------------------------------------------------------------- OBJ textures

using ObjTextureWriter = IoTest;

TEST_F(ObjTextureWriter, MapsAndTexcoords) {
    fs::create_directories(path("tex"));
    fs::create_directories(path("out"));
    const std::string outside = write_text("tex/impostor.png", tiny_png());
    const std::string beside = write_text("out/colors.png", tiny_png());
    Model m = textured_model(outside);
    m.meshes[0].normals.assign(4, glm::vec3(0, 0, 1));  // the quad: v/vt/vn corners
    m.materials[1].texture_file = beside;                // repeat colormap, beside the .mtl
    Material missing;
    missing.texture_file = path("out/missing.png");
    missing.texture = "rules/colormap.png";  // falls back to the rules' colormap path
    m.materials.push_back(missing);
    Diagnostics diags;
    ASSERT_TRUE(write_obj(m, path("out/city.obj"), diags));
    EXPECT_EQ(diags.error_count(), 0) << messages(diags);
    ASSERT_EQ(diags.warning_count(), 1) << messages(diags);
    EXPECT_EQ(diags.all()[0].message,
              "texture file '" + path("out/missing.png") + "' does not exist; material written without it");

    const auto mtl = lines_of(read_file(path("out/city.mtl")));
    const auto has = [&](const std::string& line) { return std::find(mtl.begin(), mtl.end(), line) != mtl.end(); };
    EXPECT_TRUE(has("map_Kd ../tex/impostor.png"));
    EXPECT_TRUE(has("map_d ../tex/impostor.png"));
    EXPECT_TRUE(has("map_Kd colors.png"));
    EXPECT_TRUE(has("map_Kd rules/colormap.png"));
    EXPECT_EQ(count_prefix(mtl, "map_Kd "), 3u);
    EXPECT_EQ(count_prefix(mtl, "map_d "), 1u);  // only the alpha-tested impostor

    // header 2; quad: o, usemtl, 4 v, 4 vt, 4 vn, 2 f = 16; two boxes: o,
    // usemtl, 8 v, 12 f = 22 each.
    const auto obj = lines_of(read_file(path("out/city.obj")));
    ASSERT_EQ(obj.size(), 2u + 16 + 2 * 22);
    EXPECT_EQ(obj[2], "o Impostor_0");
    EXPECT_EQ(obj[3], "usemtl material_0");
    // OBJ's v grows upwards: the quad's bottom-left (glTF uv (0, 1)) is vt 0 0.
    EXPECT_EQ(obj[8], "vt 0 0");
    EXPECT_EQ(obj[10], "vt 1 1");
    EXPECT_EQ(count_prefix(obj, "vt "), 4u);
    EXPECT_EQ(obj[16], "f 1/1/1 2/2/2 3/3/3");
    EXPECT_EQ(obj[17], "f 1/1/1 3/3/3 4/4/4");
    EXPECT_EQ(obj[18], "o Box_1");
    EXPECT_EQ(obj[28], "f 5 7 8");  // box without uvs or normals: plain indices after the quad's 4
    EXPECT_EQ(obj[40], "o Box_2");
    EXPECT_EQ(obj[41], "usemtl material_0");  // the textured material, just no vt to map

    tinyobj::ObjReader reader;
    ASSERT_TRUE(reader.ParseFromFile(path("out/city.obj"))) << reader.Error();
    EXPECT_EQ(reader.GetAttrib().texcoords, (std::vector<tinyobj::real_t>{0, 0, 1, 0, 1, 1, 0, 1}));
    const auto& materials = reader.GetMaterials();
    ASSERT_EQ(materials.size(), 3u);
    EXPECT_EQ(materials[0].diffuse_texname, "../tex/impostor.png");
    EXPECT_EQ(materials[0].alpha_texname, "../tex/impostor.png");
    EXPECT_EQ(materials[1].diffuse_texname, "colors.png");
    EXPECT_EQ(materials[1].alpha_texname, "");
    const auto& quad = reader.GetShapes()[0].mesh;
    ASSERT_EQ(quad.indices.size(), 6u);
    EXPECT_EQ(quad.indices[2].texcoord_index, 2);
    EXPECT_EQ(quad.indices[2].normal_index, 2);
}

TEST_F(ObjTextureWriter, RelativeToTheMtlFolder) {
    // The .mtl's folder given relative to the working directory, the texture absolute.
    const std::string file = write_text("t.png", tiny_png());
    fs::create_directories(path("a/b"));
    const fs::path cwd = fs::current_path();
    fs::current_path(dir_);
    Model m = textured_model(file);
    Diagnostics diags;
    const bool ok = write_obj(m, "a/b/m.obj", diags);
    fs::current_path(cwd);
    ASSERT_TRUE(ok) << messages(diags);
    const auto mtl = lines_of(read_file(path("a/b/m.mtl")));
    EXPECT_EQ(std::count(mtl.begin(), mtl.end(), "map_Kd ../../t.png"), 1);
    EXPECT_EQ(std::count(mtl.begin(), mtl.end(), "map_d ../../t.png"), 1);
}

}  // namespace
}  // namespace proclod
