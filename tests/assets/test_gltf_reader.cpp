// Tests for the glTF reader (src/io/gltf_reader.cpp) and glTF assets
// (load_gltf_asset in src/assets/assets.cpp): models written by proclod's own
// writer read back the same; a hand-written glTF's node hierarchy composes;
// a .glb asset is fitted like the same geometry as OBJ; broken files are
// errors, never crashes; the example house reads back with its triangles.
#include "interp/derive.hpp"
#include "test_support.hpp"
#include "proclod/io.hpp"
#include "resolve/program.hpp"

#include "assets/assets.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include <unistd.h>

namespace proclod {
namespace {

namespace fs = std::filesystem;

// ------------------------------------------------------------- helpers

class GltfReader : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() / ("proclod_gltfr_" + std::to_string(::getpid()) + "_" + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    std::string path(const std::string& name) const { return (dir_ / name).string(); }
    std::string write_bytes(const std::string& name, const std::string& bytes) const {
        fs::create_directories((dir_ / name).parent_path());
        std::ofstream(path(name), std::ios::binary) << bytes;
        return path(name);
    }

    fs::path dir_;
};


std::string messages(const Diagnostics& diags) {
    std::string out;
    for (const Diagnostic& d : diags.all()) out += d.str() + "\n";
    return out;
}

std::string base64(const std::string& bytes) {
    static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    std::size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16 | std::uint32_t(std::uint8_t(bytes[i + 1])) << 8 |
                                std::uint8_t(bytes[i + 2]);
        for (int k = 0; k < 4; ++k) out += kDigits[(v >> (18 - 6 * k)) & 63];
    }
    if (i < bytes.size()) {
        std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16;
        if (i + 1 < bytes.size()) v |= std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
        out += kDigits[(v >> 18) & 63];
        out += kDigits[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? kDigits[(v >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

template <class T>
std::string raw(const std::vector<T>& v) {
    return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

void expect_near(const glm::mat4& a, const glm::mat4& b, float tolerance, const std::string& what) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_NEAR(a[c][r], b[c][r], tolerance) << what << " [" << c << "][" << r << "]";
}

void expect_near(const Box3& a, const Box3& b, double tolerance) {
    ASSERT_FALSE(a.empty());
    ASSERT_FALSE(b.empty());
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(a.min[k], b.min[k], tolerance) << "min " << k;
        EXPECT_NEAR(a.max[k], b.max[k], tolerance) << "max " << k;
    }
}

std::string rule_of(const Model& m, const Leaf& l) { return l.rule < m.names.size() ? m.names[l.rule] : "?"; }

std::vector<std::string> tags_of(const Model& m, const Leaf& l) {
    std::vector<std::string> out;
    if (l.tags < m.tag_sets.size())
        for (std::uint32_t t : m.tag_sets[l.tags]) out.push_back(m.names[t]);
    std::sort(out.begin(), out.end());
    return out;
}

std::string asset_of(const Model& m, const Leaf& l) {
    return l.asset >= 0 && std::size_t(l.asset) < m.assets.size() ? m.assets[std::size_t(l.asset)] : "";
}

// A window asset quad (normals, uvs) instanced twice, and a roof in world
// space without normals; a translucent material and an alpha-tested one
// with a colormap; tags, rule names, an asset path and LoD keep/level.
Model sample_model() {
    Model m;
    m.names = {"Window", "Roof", "front", "glass", "upper"};
    m.tag_sets = {{}, {2, 3}, {4}};
    TriMesh quad;
    quad.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    quad.normals.assign(4, glm::vec3(0, 0, 1));
    quad.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    quad.indices = {0, 1, 2, 0, 2, 3};
    TriMesh roof;
    roof.positions = {{0, 5, 0}, {4, 5, 0}, {4, 6, -3}, {0, 6, -3}, {2, 7, -1.5f}};
    roof.indices = {0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
    m.meshes = {quad, roof};
    Material glass;
    glass.color = {0.25f, 0.5f, 0.75f, 0.5f};
    glass.metallic = 0.125f;
    glass.roughness = 0.25f;
    Material leaves;
    leaves.color = {0.5f, 0.125f, 0.0625f, 1.0f};
    leaves.texture = "textures/ivy.png";
    leaves.alpha_mask = true;
    m.materials = {glass, leaves};
    m.assets = {"assets/window.obj"};
    m.asset_hashes = {42};
    m.mesh_keys = {42, 0};

    Leaf w0;
    w0.rule = 0;
    w0.tags = 1;
    w0.mesh = 0;
    w0.material = 0;
    w0.asset = 0;
    w0.transform = glm::scale(glm::translate(glm::mat4(1.0f), {2, 1, 0}), {1.5f, 2, 1});
    w0.keep = 50;
    w0.level = 2;
    Leaf w1 = w0;
    w1.transform = glm::rotate(glm::translate(glm::mat4(1.0f), {5, 1, 0}), glm::radians(90.0f), {0, 1, 0});
    w1.keep = 12.5f;
    w1.level = 0;
    w1.material = 1;
    Leaf roof_leaf;
    roof_leaf.rule = 1;
    roof_leaf.tags = 2;
    roof_leaf.mesh = 1;
    roof_leaf.material = 1;
    m.leaves = {w0, w1, roof_leaf};
    return m;
}

// ------------------------------------------------------------- round trip

void check_round_trip(const Model& in, const Model& out) {
    EXPECT_EQ(out.triangle_count(), in.triangle_count());
    expect_near(out.bounds(), in.bounds(), 1e-5);
    ASSERT_EQ(out.leaves.size(), in.leaves.size());
    // The instanced quad is stored once (its two glTF meshes, one per
    // material, share the accessors).
    EXPECT_EQ(out.meshes.size(), 2u);
    EXPECT_EQ(out.leaves[0].mesh, out.leaves[1].mesh);
    EXPECT_NE(out.leaves[0].mesh, out.leaves[2].mesh);
    EXPECT_EQ(out.mesh_keys.size(), out.meshes.size());
    EXPECT_EQ(out.asset_hashes.size(), out.assets.size());
    for (std::size_t i = 0; i < in.leaves.size(); ++i) {
        SCOPED_TRACE("leaf " + std::to_string(i));
        const Leaf& a = in.leaves[i];
        const Leaf& b = out.leaves[i];
        EXPECT_EQ(rule_of(out, b), rule_of(in, a));
        EXPECT_EQ(tags_of(out, b), tags_of(in, a));
        EXPECT_EQ(asset_of(out, b), asset_of(in, a));
        EXPECT_EQ(b.keep, a.keep);
        EXPECT_EQ(b.level, a.level);
        EXPECT_EQ(b.lod_kind, Leaf::LodKind::None);
        expect_near(b.transform, a.transform, 1e-5f, "transform");
        ASSERT_LT(b.material, out.materials.size());
        const Material& ma = in.materials[a.material];
        const Material& mb = out.materials[b.material];
        for (int k = 0; k < 4; ++k) EXPECT_FLOAT_EQ(mb.color[k], ma.color[k]);
        EXPECT_FLOAT_EQ(mb.metallic, ma.metallic);
        EXPECT_FLOAT_EQ(mb.roughness, ma.roughness);
        EXPECT_EQ(mb.alpha_mask, ma.alpha_mask);
        EXPECT_EQ(mb.texture, ma.texture);
        EXPECT_EQ(mb.texture_file, "");
        // The mesh data itself, in its own frame.
        const TriMesh& ta = in.meshes[std::size_t(a.mesh)];
        const TriMesh& tb = out.meshes[std::size_t(b.mesh)];
        EXPECT_EQ(tb.positions, ta.positions);
        EXPECT_EQ(tb.indices, ta.indices);
        EXPECT_EQ(tb.uvs, ta.uvs);
        ASSERT_EQ(tb.normals.size(), tb.positions.size());
        if (!ta.normals.empty()) {
            EXPECT_EQ(tb.normals, ta.normals);
        }
    }
    // The roof had no normals: the writer computed unit ones.
    for (const glm::vec3& n : out.meshes[std::size_t(out.leaves[2].mesh)].normals)
        EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
    EXPECT_EQ(out.materials.size(), 2u);  // textured and untextured variants merged
}

TEST_F(GltfReader, GlbRoundTripRestoresTheModel) {
    const Model in = sample_model();
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(in, path("m.glb"), diags)) << messages(diags);
    Model out;
    ASSERT_TRUE(read_gltf(path("m.glb"), out, diags)) << messages(diags);
    EXPECT_EQ(diags.error_count() + diags.warning_count(), 0) << messages(diags);
    check_round_trip(in, out);
}

TEST_F(GltfReader, GltfRoundTripRestoresTheModel) {
    const Model in = sample_model();
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(in, path("m.gltf"), diags)) << messages(diags);
    Model out;
    ASSERT_TRUE(read_gltf(path("m.gltf"), out, diags)) << messages(diags);
    EXPECT_EQ(diags.error_count() + diags.warning_count(), 0) << messages(diags);
    check_round_trip(in, out);
}

TEST_F(GltfReader, EmbeddedTextureKeepsItsNameButNoFile) {
    Model in = sample_model();
    // A real PNG to embed (the reader does not decode it).
    const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + std::string(32, '\0');
    in.materials[1].texture_file = write_bytes("ivy.png", png);
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(in, path("t.glb"), diags)) << messages(diags);
    Model out;
    ASSERT_TRUE(read_gltf(path("t.glb"), out, diags)) << messages(diags);
    const Material& m = out.materials[out.leaves[1].material];
    EXPECT_EQ(m.texture, "textures/ivy.png");
    EXPECT_EQ(m.texture_file, "");
    EXPECT_TRUE(m.alpha_mask);
}

TEST_F(GltfReader, EmptyModelReadsAsEmpty) {
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(Model{}, path("e.glb"), diags)) << messages(diags);
    Model out;
    out.leaves.resize(3);  // replaced, not appended to
    ASSERT_TRUE(read_gltf(path("e.glb"), out, diags)) << messages(diags);
    EXPECT_TRUE(out.leaves.empty());
    EXPECT_EQ(out.triangle_count(), 0u);
}

// ------------------------------------------------------------- hand-written glTF

// Four vertices of a unit square in the xy-plane (float32), then the strip
// indices 0 1 2 3 and the fan indices 0 1 3 2 (uint8).
std::string square_buffer() {
    const std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
    const std::vector<std::uint8_t> strip = {0, 1, 2, 3}, fan = {0, 1, 3, 2};
    return raw(positions) + raw(strip) + raw(fan);
}

// Parent (translation 10, 0, 0) > Child (scale 2, mesh 0) > Grandchild
// (matrix: translation 0, 0, 5). Mesh 0: a triangle without indices, the
// square as a strip, and points (skipped).
nlohmann::json hierarchy_gltf(const std::string& buffer_uri) {
    using nlohmann::json;
    json doc = json::parse(R"({
      "asset": {"version": "2.0"},
      "scene": 0,
      "scenes": [{"nodes": [0]}],
      "nodes": [
        {"name": "Parent", "translation": [10, 0, 0], "children": [1]},
        {"name": "Child", "scale": [2, 2, 2], "mesh": 0, "children": [2]},
        {"name": "Grandchild", "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,5,1], "mesh": 1}
      ],
      "meshes": [
        {"name": "square", "primitives": [
          {"attributes": {"POSITION": 1}, "material": 0},
          {"attributes": {"POSITION": 0}, "indices": 2, "mode": 5},
          {"attributes": {"POSITION": 0}, "mode": 0}
        ]},
        {"primitives": [{"attributes": {"POSITION": 0}, "indices": 3, "mode": 6, "material": 1}]}
      ],
      "materials": [
        {"pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.25, 1, 1], "metallicFactor": 0, "roughnessFactor": 0.5,
                                  "baseColorTexture": {"index": 0}}},
        {"alphaMode": "MASK", "pbrMetallicRoughness": {"baseColorTexture": {"index": 1}}}
      ],
      "textures": [{"source": 0}, {"source": 1}],
      "images": [{"uri": "tex/wall%20a.png"}, {"name": "brick", "bufferView": 2, "mimeType": "image/png"}],
      "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]},
        {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]},
        {"bufferView": 1, "componentType": 5121, "count": 4, "type": "SCALAR"},
        {"bufferView": 3, "componentType": 5121, "count": 4, "type": "SCALAR"}
      ],
      "bufferViews": [
        {"buffer": 0, "byteOffset": 0, "byteLength": 48},
        {"buffer": 0, "byteOffset": 48, "byteLength": 4},
        {"buffer": 0, "byteOffset": 0, "byteLength": 8},
        {"buffer": 0, "byteOffset": 52, "byteLength": 4}
      ],
      "buffers": [{"byteLength": 56}]
    })");
    doc["buffers"][0]["uri"] = buffer_uri;
    return doc;
}

void check_hierarchy(const Model& m, const std::string& dir) {
    // Primitive 0 (1 triangle) and the strip (2) under Child; the fan (2) under Grandchild.
    ASSERT_EQ(m.leaves.size(), 3u);
    EXPECT_EQ(m.triangle_count(), 5u);
    const glm::mat4 child = glm::scale(glm::translate(glm::mat4(1.0f), {10, 0, 0}), {2, 2, 2});
    expect_near(m.leaves[0].transform, child, 1e-6f, "child");
    expect_near(m.leaves[1].transform, child, 1e-6f, "child");
    expect_near(m.leaves[2].transform, glm::translate(child, {0, 0, 5}), 1e-6f, "grandchild");
    EXPECT_EQ(rule_of(m, m.leaves[0]), "Child");
    EXPECT_EQ(rule_of(m, m.leaves[2]), "Grandchild");
    // Two primitives of one node: parts of one product.
    EXPECT_EQ(m.leaves[0].part, 0);
    EXPECT_EQ(m.leaves[1].part, 1);
    EXPECT_EQ(m.leaves[1].parts, 2);
    EXPECT_EQ(m.leaves[2].parts, 1);
    EXPECT_EQ(m.leaves[0].keep, -1.0f);
    EXPECT_EQ(m.leaves[0].level, -1);
    EXPECT_EQ(m.leaves[0].asset, -1);
    EXPECT_TRUE(tags_of(m, m.leaves[0]).empty());

    Box3 world = m.bounds();
    EXPECT_NEAR(world.min.x, 10, 1e-6);
    EXPECT_NEAR(world.max.x, 12, 1e-6);
    EXPECT_NEAR(world.max.y, 2, 1e-6);
    EXPECT_NEAR(world.min.z, 0, 1e-6);
    EXPECT_NEAR(world.max.z, 10, 1e-6);  // 2 * 5

    // Strip (0 1 2), (1 3 2) and fan (1 3 0), (3 2 0): all counter-clockwise
    // seen from +z, so the computed normals are +z.
    const TriMesh& strip = m.meshes[std::size_t(m.leaves[1].mesh)];
    EXPECT_EQ(strip.indices, (std::vector<std::uint32_t>{0, 1, 2, 1, 3, 2}));
    const TriMesh& fan = m.meshes[std::size_t(m.leaves[2].mesh)];
    EXPECT_EQ(fan.indices, (std::vector<std::uint32_t>{1, 3, 0, 3, 2, 0}));
    for (const TriMesh* t : {&strip, &fan, &m.meshes[std::size_t(m.leaves[0].mesh)]}) {
        ASSERT_EQ(t->normals.size(), t->positions.size());
        for (const glm::vec3& n : t->normals) EXPECT_NEAR(glm::distance(n, glm::vec3(0, 0, 1)), 0.0f, 1e-6f);
    }

    // Materials: factors, the external image's resolved file, the embedded one's name.
    const Material& wall = m.materials[m.leaves[0].material];
    EXPECT_FLOAT_EQ(wall.color.r, 0.5f);
    EXPECT_FLOAT_EQ(wall.color.g, 0.25f);
    EXPECT_FLOAT_EQ(wall.metallic, 0.0f);
    EXPECT_FLOAT_EQ(wall.roughness, 0.5f);
    EXPECT_FALSE(wall.alpha_mask);
    EXPECT_EQ(wall.texture, "tex/wall%20a.png");
    EXPECT_EQ(wall.texture_file, (fs::path(dir) / "tex" / "wall a.png").string());
    const Material& brick = m.materials[m.leaves[2].material];
    EXPECT_TRUE(brick.alpha_mask);
    EXPECT_EQ(brick.texture, "brick");
    EXPECT_EQ(brick.texture_file, "");
    // No material: glTF's default.
    const Material& none = m.materials[m.leaves[1].material];
    EXPECT_EQ(none.color, glm::vec4(1.0f));
    EXPECT_FLOAT_EQ(none.metallic, 1.0f);
    EXPECT_FLOAT_EQ(none.roughness, 1.0f);
}

TEST_F(GltfReader, NodeHierarchyComposesTransforms) {
    write_bytes("tex/wall a.png", "not decoded");
    const std::string uri = "data:application/octet-stream;base64," + base64(square_buffer());
    const std::string file = write_bytes("h.gltf", hierarchy_gltf(uri).dump(2));
    Diagnostics diags;
    Model m;
    ASSERT_TRUE(read_gltf(file, m, diags)) << messages(diags);
    EXPECT_EQ(diags.error_count(), 0) << messages(diags);
    // The points primitive is the one warning, naming the file.
    ASSERT_EQ(diags.warning_count(), 1) << messages(diags);
    EXPECT_NE(diags.all()[0].str().find("h.gltf"), std::string::npos) << messages(diags);
    EXPECT_NE(diags.all()[0].message.find("points"), std::string::npos) << messages(diags);
    check_hierarchy(m, dir_.string());
}

TEST_F(GltfReader, ExternalBufferIsReadRelativeToTheFile) {
    write_bytes("sub/tex/wall a.png", "not decoded");
    write_bytes("sub/square.bin", square_buffer());
    write_bytes("sub/h.gltf", hierarchy_gltf("square.bin").dump());
    // Read from another working directory, by a relative path.
    const fs::path cwd = fs::current_path();
    fs::current_path(dir_);
    Diagnostics diags;
    Model m;
    const bool ok = read_gltf("sub/h.gltf", m, diags);
    fs::current_path(cwd);
    ASSERT_TRUE(ok) << messages(diags);
    EXPECT_EQ(diags.error_count(), 0) << messages(diags);
    check_hierarchy(m, (dir_ / "sub").string());

    // A missing external buffer is an error naming it.
    fs::remove(dir_ / "sub" / "square.bin");
    Diagnostics missing;
    EXPECT_FALSE(read_gltf(path("sub/h.gltf"), m, missing));
    ASSERT_GE(missing.error_count(), 1);
    EXPECT_NE(messages(missing).find("square.bin"), std::string::npos) << messages(missing);
}

TEST_F(GltfReader, QuantizedSparseAndShortIndices) {
    // Positions as normalized uint16 (KHR_mesh_quantization style) with a
    // stride of 8, one vertex moved by a sparse substitution; uint16
    // indices; uvs as normalized uint8.
    const std::vector<std::uint16_t> pos = {0, 0, 0, 0, 65535, 0, 0, 0, 0, 65535, 0, 0, 0, 0, 0, 0};
    std::string bin = raw(pos);                                             // 32 bytes at 0
    bin += raw(std::vector<std::uint16_t>{0, 1, 2, 0, 2, 3});              // 12 bytes at 32
    bin += raw(std::vector<std::uint8_t>{3, 0, 0, 0});                      // sparse index 3 at 44
    bin += raw(std::vector<std::uint16_t>{0, 0, 65535, 0});                 // sparse value (0, 0, 1) at 48
    bin += raw(std::vector<std::uint8_t>{0, 0, 255, 0, 255, 255, 0, 255});  // uvs at 56
    nlohmann::json doc = nlohmann::json::parse(R"({
      "asset": {"version": "2.0"},
      "scenes": [{"nodes": [0]}],
      "nodes": [{"mesh": 0}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 2}, "indices": 1}]}],
      "accessors": [
        {"bufferView": 0, "componentType": 5123, "normalized": true, "count": 4, "type": "VEC3",
         "sparse": {"count": 1, "indices": {"bufferView": 2, "componentType": 5121}, "values": {"bufferView": 3}}},
        {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"},
        {"bufferView": 4, "componentType": 5121, "normalized": true, "count": 4, "type": "VEC2"}
      ],
      "bufferViews": [
        {"buffer": 0, "byteOffset": 0, "byteLength": 32, "byteStride": 8},
        {"buffer": 0, "byteOffset": 32, "byteLength": 12},
        {"buffer": 0, "byteOffset": 44, "byteLength": 1},
        {"buffer": 0, "byteOffset": 48, "byteLength": 6},
        {"buffer": 0, "byteOffset": 56, "byteLength": 8}
      ],
      "buffers": [{"byteLength": 64}]
    })");
    ASSERT_EQ(bin.size(), 64u);
    doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(bin);
    const std::string file = write_bytes("q.gltf", doc.dump());
    Diagnostics diags;
    Model m;
    ASSERT_TRUE(read_gltf(file, m, diags)) << messages(diags);
    EXPECT_EQ(diags.error_count() + diags.warning_count(), 0) << messages(diags);
    ASSERT_EQ(m.meshes.size(), 1u);
    const TriMesh& t = m.meshes[0];
    ASSERT_EQ(t.positions.size(), 4u);
    EXPECT_EQ(t.positions[1], glm::vec3(1, 0, 0));
    EXPECT_EQ(t.positions[2], glm::vec3(0, 1, 0));
    EXPECT_EQ(t.positions[3], glm::vec3(0, 0, 1));  // from the sparse values
    EXPECT_EQ(t.indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
    ASSERT_EQ(t.uvs.size(), 4u);
    EXPECT_EQ(t.uvs[1], glm::vec2(1, 0));
    EXPECT_EQ(t.uvs[2], glm::vec2(1, 1));
    EXPECT_EQ(t.uvs[3], glm::vec2(0, 1));
    EXPECT_EQ(rule_of(m, m.leaves[0]), "node_0");  // no name, no extras
}

// ------------------------------------------------------------- errors

// A broken file: read_gltf fails with an error naming the file.
void expect_error(const std::string& file, const std::string& expected = "") {
    Diagnostics diags;
    Model m;
    EXPECT_FALSE(read_gltf(file, m, diags)) << file;
    ASSERT_GE(diags.error_count(), 1) << file;
    const std::string text = messages(diags);
    EXPECT_NE(text.find(fs::path(file).filename().string()), std::string::npos) << text;
    if (!expected.empty()) {
        EXPECT_NE(text.find(expected), std::string::npos) << text;
    }
    EXPECT_TRUE(m.leaves.empty());
}

TEST_F(GltfReader, MissingEmptyAndNonGltfFilesAreErrors) {
    expect_error(path("nope.glb"), "does not exist");
    expect_error(write_bytes("empty.gltf", ""));
    expect_error(write_bytes("text.gltf", "this is not JSON"));
    expect_error(write_bytes("array.gltf", "[1, 2, 3]"));
    expect_error(write_bytes("broken.gltf", R"({"asset": {"version": "2.0"}, "nodes": [)"));
    expect_error(write_bytes("old.gltf", R"({"asset": {"version": "1.0"}})"));
    fs::create_directories(dir_ / "dir.glb");
    expect_error(path("dir.glb"), "is a directory, not a regular file");
    expect_error(write_bytes("deep.gltf", R"({"asset": {"version": "2.0"}, "extras": )" + std::string(100000, '[') +
                                              std::string(100000, ']') + "}"),
                 "nests deeper");
}

TEST_F(GltfReader, BadAccessorsIndicesAndNodesAreErrors) {
    const std::string uri = "data:application/octet-stream;base64," + base64(square_buffer());
    const auto variant = [&](const std::string& name, auto&& edit) {
        nlohmann::json doc = hierarchy_gltf(uri);
        edit(doc);
        return write_bytes(name, doc.dump());
    };
    expect_error(variant("count.gltf", [](auto& d) { d["accessors"][0]["count"] = 5; }), "runs past");
    expect_error(variant("huge.gltf", [](auto& d) { d["accessors"][0]["count"] = 1u << 29; }), "2^28");
    expect_error(variant("view.gltf", [](auto& d) { d["bufferViews"][0]["byteLength"] = 4000; }), "runs past");
    expect_error(variant("stride.gltf", [](auto& d) { d["bufferViews"][0]["byteStride"] = 8; }), "byteStride");
    expect_error(variant("type.gltf", [](auto& d) { d["accessors"][0]["type"] = "VEC2"; }), "expected VEC3");
    expect_error(variant("ctype.gltf", [](auto& d) { d["accessors"][2]["componentType"] = 5126; }), "component type");
    expect_error(variant("noacc.gltf", [](auto& d) { d["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 9; }),
                 "accessor 9");
    expect_error(variant("draco.gltf",
                         [](auto& d) {
                             d["extensionsUsed"] = nlohmann::json::array({"KHR_draco_mesh_compression"});
                             d["extensionsRequired"] = nlohmann::json::array({"KHR_draco_mesh_compression"});
                         }),
                 "not supported");
    expect_error(variant("zeros.gltf",
                         [](auto& d) {
                             d["accessors"][1].erase("bufferView");
                             d["accessors"][1]["count"] = 1 << 24;
                         }),
                 "no bufferView");
    expect_error(variant("node.gltf", [](auto& d) { d["nodes"][1]["children"] = {7}; }), "node 7");
    expect_error(variant("mesh.gltf", [](auto& d) { d["nodes"][1]["mesh"] = 3; }), "mesh 3");
    // Index 3 is out of range for the 3-vertex accessor.
    expect_error(variant("index.gltf",
                         [](auto& d) {
                             d["meshes"][0]["primitives"][1]["attributes"]["POSITION"] = 1;
                         }),
                 "vertex index 3");
    expect_error(variant("nan.gltf",
                         [](auto& d) {
                             std::string bin = square_buffer();
                             const float nan = std::numeric_limits<float>::quiet_NaN();
                             std::memcpy(bin.data() + 4, &nan, 4);
                             d["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(bin);
                         }),
                 "NaN");

    // A node that is its own child is read once, with a warning, not forever.
    const std::string cycle = variant("cycle.gltf", [](auto& d) { d["nodes"][2]["children"] = {0}; });
    Diagnostics diags;
    Model m;
    EXPECT_TRUE(read_gltf(cycle, m, diags)) << messages(diags);
    EXPECT_NE(messages(diags).find("more than once"), std::string::npos) << messages(diags);
    EXPECT_EQ(m.leaves.size(), 3u);
}

TEST_F(GltfReader, TruncatedAndCorruptGlbAreErrorsNotCrashes) {
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(sample_model(), path("good.glb"), diags)) << messages(diags);
    const std::string good = proclod::test::read_file(path("good.glb"));
    ASSERT_GT(good.size(), 100u);
    // Every prefix of the header, some of the JSON, and the BIN chunk cut short.
    std::vector<std::size_t> cuts = {0, 3, 4, 12, 19, 20, 21, 40, good.size() / 2, good.size() - 4, good.size() - 1};
    for (std::size_t cut : cuts) {
        SCOPED_TRACE("cut at " + std::to_string(cut));
        expect_error(write_bytes("cut.glb", good.substr(0, cut)));
    }
    // A header claiming a larger file or a longer BIN chunk.
    std::string longer = good;
    const std::uint32_t huge = 0x7fffffff;
    std::memcpy(longer.data() + 8, &huge, 4);
    expect_error(write_bytes("long.glb", longer), "truncated");
    std::string bin = good;
    std::uint32_t json_size;
    std::memcpy(&json_size, good.data() + 12, 4);
    const std::uint32_t bin_size = std::uint32_t(good.size() - 20 - json_size - 8) + 4;
    std::memcpy(bin.data() + 20 + json_size, &bin_size, 4);
    expect_error(write_bytes("bin.glb", bin), "BIN");

    // Random byte changes: whatever they do, an answer and no crash; a
    // failure always comes with an error.
    std::mt19937 rng(7);
    int failures = 0;
    for (int round = 0; round < 400; ++round) {
        std::string bytes = good;
        const int changes = 1 + int(rng() % 4);
        for (int k = 0; k < changes; ++k) {
            const std::size_t at = round % 2 ? rng() % bytes.size() : 20 + rng() % json_size;
            bytes[at] = char(rng() % 3 == 0 ? "{}[]\",:0-9e"[rng() % 12] : char(rng()));
        }
        const std::string file = write_bytes("fuzz.glb", bytes);
        Diagnostics d;
        Model m;
        const bool ok = read_gltf(file, m, d);
        if (!ok) {
            ++failures;
            EXPECT_GE(d.error_count(), 1);
        } else {
            for (const Leaf& l : m.leaves) {
                ASSERT_GE(l.mesh, 0);
                ASSERT_LT(std::size_t(l.mesh), m.meshes.size());
                ASSERT_LT(l.material, m.materials.size());
                ASSERT_LT(l.tags, m.tag_sets.size());
                ASSERT_LT(l.rule, m.names.size());
                const TriMesh& t = m.meshes[std::size_t(l.mesh)];
                for (std::uint32_t i : t.indices) ASSERT_LT(i, t.positions.size());
            }
        }
    }
    EXPECT_GT(failures, 0);
}

// ------------------------------------------------------------- assets

// A unit cube (outward, counter-clockwise), with normals per face.
TriMesh unit_cube() {
    TriMesh m;
    const glm::vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int a = 0; a < 3; ++a)
        for (int side = 0; side < 2; ++side) {
            const glm::vec3 n = side ? axes[a] : -axes[a];
            const glm::vec3 u = axes[(a + 1) % 3], v = axes[(a + 2) % 3];
            const glm::vec3 c = glm::vec3(0.5f) + 0.5f * n;
            const std::uint32_t base = std::uint32_t(m.positions.size());
            const float s = side ? 1.0f : -1.0f;
            for (auto [x, y] : {std::pair{-1.f, -1.f}, {1.f, -1.f}, {1.f, 1.f}, {-1.f, 1.f}}) {
                m.positions.push_back(c + 0.5f * (x * s * u + y * v));
                m.normals.push_back(n);
            }
            for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
        }
    return m;
}

// A two-material asset made of two cube instances, one rotated.
Model asset_model() {
    Model m;
    m.names = {"Part"};
    m.tag_sets = {{}};
    m.meshes = {unit_cube()};
    Material red, blue;
    red.color = {0.75f, 0.125f, 0.125f, 1.0f};
    blue.color = {0.125f, 0.25f, 0.75f, 1.0f};
    m.materials = {red, blue};
    Leaf a;
    a.mesh = 0;
    a.material = 0;
    a.transform = glm::scale(glm::translate(glm::mat4(1.0f), {1, 1, 1}), {2, 1, 0.5f});
    Leaf b = a;
    b.material = 1;
    b.transform = glm::scale(glm::rotate(glm::translate(glm::mat4(1.0f), {3, 2, 1}), glm::radians(90.0f), {0, 0, 1}),
                             {1, 0.5f, 0.5f});
    m.leaves = {a, b};
    return m;
}

Box3 leaf_box(const Model& m, const Leaf& l) {
    Box3 b;
    if (l.mesh < 0) return b;
    for (const glm::vec3& p : m.meshes[std::size_t(l.mesh)].positions) b.extend(vec3(l.transform * glm::vec4(p, 1.0f)));
    return b;
}

TEST_F(GltfReader, GltfAssetIsFlattenedIntoParts) {
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(asset_model(), path("a.glb"), diags)) << messages(diags);
    TriMesh mesh;
    std::vector<AssetPart> parts;
    std::string error;
    ASSERT_TRUE(load_gltf_asset(path("a.glb"), mesh, parts, error)) << error;
    EXPECT_EQ(mesh.triangle_count(), 24u);
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    Box3 box;
    for (const glm::vec3& p : mesh.positions) box.extend(vec3(p));
    expect_near(box, asset_model().bounds(), 1e-5);
    ASSERT_EQ(parts.size(), 2u);
    EXPECT_TRUE(parts[0].has_material);
    EXPECT_FLOAT_EQ(parts[0].material.color.r, 0.75f);
    EXPECT_FLOAT_EQ(parts[1].material.color.b, 0.75f);
    EXPECT_EQ(parts[0].mesh.triangle_count() + parts[1].mesh.triangle_count(), 24u);
    // Normals follow the rotation: the second cube's +x face points +y now.
    // Every normal is unit length and agrees with its triangle's winding.
    for (const AssetPart& part : parts) {
        const TriMesh& t = part.mesh;
        for (std::size_t i = 0; i < t.indices.size(); i += 3) {
            const glm::vec3 a = t.positions[t.indices[i]], b = t.positions[t.indices[i + 1]], c = t.positions[t.indices[i + 2]];
            const glm::vec3 face = glm::normalize(glm::cross(b - a, c - a));
            EXPECT_GT(glm::dot(face, t.normals[t.indices[i]]), 0.99f);
        }
    }

    // A primitive without a material makes a part without one.
    nlohmann::json doc = hierarchy_gltf("data:application/octet-stream;base64," + base64(square_buffer()));
    write_bytes("h.gltf", doc.dump());
    ASSERT_TRUE(load_gltf_asset(path("h.gltf"), mesh, parts, error)) << error;
    ASSERT_EQ(parts.size(), 3u);
    EXPECT_TRUE(parts[0].has_material);
    EXPECT_FALSE(parts[1].has_material);
    EXPECT_TRUE(parts[2].has_material);
    EXPECT_EQ(mesh.triangle_count(), 5u);

    EXPECT_FALSE(load_gltf_asset(write_bytes("bad.glb", "glTF"), mesh, parts, error));
    EXPECT_FALSE(error.empty());
    EXPECT_TRUE(parts.empty());
}

TEST_F(GltfReader, GlbAssetIsFittedLikeTheSameObj) {
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(asset_model(), path("asset.glb"), diags)) << messages(diags);
    ASSERT_TRUE(write_obj(asset_model(), path("asset.obj"), diags)) << messages(diags);
    write_bytes("r.cga",
                "Lot --> extrude(3) comp(f) { front : s(4, 3, 2) i(\"asset.glb\") G. }\n"
                "Lot2 --> extrude(3) comp(f) { front : s(4, 3, 2) i(\"asset.obj\") O. }\n"
                "Lot3 --> i(\"broken.glb\") B.\n");
    write_bytes("broken.glb", proclod::test::read_file(path("asset.glb")).substr(0, 100));
    Diagnostics d;
    auto program = load_program(path("r.cga"), d);
    ASSERT_TRUE(program);
    const auto run = [&](const std::string& start, const std::string& symbol) {
        DeriveOptions o;
        o.start_rule = start;
        Model m = derive(*program, {rectangle_lot(20, 30)}, o, d);
        Box3 box;
        std::vector<glm::vec4> colors;
        std::uint64_t triangles = 0;
        for (const Leaf& l : m.leaves) {
            if (rule_of(m, l) != symbol) continue;
            box.extend(leaf_box(m, l));
            colors.push_back(m.materials[l.material].color);
            triangles += l.mesh >= 0 ? m.meshes[std::size_t(l.mesh)].triangle_count() : 0;
            EXPECT_GE(l.asset, 0);
            EXPECT_EQ(l.parts, 2);
        }
        return std::make_tuple(box, colors, triangles);
    };
    const auto [glb_box, glb_colors, glb_triangles] = run("Lot", "G");
    const auto [obj_box, obj_colors, obj_triangles] = run("Lot2", "O");
    EXPECT_EQ(d.error_count() + d.warning_count(), 0) << messages(d);
    EXPECT_EQ(glb_triangles, 24u);
    EXPECT_EQ(glb_triangles, obj_triangles);
    expect_near(glb_box, obj_box, 1e-4);
    EXPECT_NEAR(glb_box.size().x, 4.0, 1e-4);
    EXPECT_NEAR(glb_box.size().y, 3.0, 1e-4);
    EXPECT_NEAR(glb_box.size().z, 2.0, 1e-4);
    ASSERT_EQ(glb_colors.size(), 2u);
    EXPECT_EQ(glb_colors, obj_colors);

    // A broken asset is a warning, and nothing is inserted.
    Diagnostics broken;
    DeriveOptions o;
    o.start_rule = "Lot3";
    Model m = derive(*program, {rectangle_lot(20, 30)}, o, broken);
    EXPECT_EQ(broken.warning_count(), 1) << messages(broken);
    EXPECT_NE(messages(broken).find("broken.glb"), std::string::npos) << messages(broken);
    EXPECT_EQ(m.triangle_count(), 0u);
}

// ------------------------------------------------------------- the new layout

// The world-space triangles of each leaf, by rule: what a picture shows.
std::map<std::string, std::multiset<std::vector<float>>> world_triangles(const Model& m) {
    std::map<std::string, std::multiset<std::vector<float>>> out;
    for (const Leaf& l : m.leaves) {
        if (l.mesh < 0) continue;
        const TriMesh& t = m.meshes[std::size_t(l.mesh)];
        for (std::size_t i = 0; i + 2 < t.indices.size(); i += 3) {
            std::vector<float> tri;
            for (int c = 0; c < 3; ++c) {
                const glm::vec4 p = l.transform * glm::vec4(t.positions[t.indices[i + std::size_t(c)]], 1.0f);
                // Rounded: merged vertices went through the transform in the
                // writer, instanced ones go through it here.
                for (int k = 0; k < 3; ++k) tri.push_back(std::round(p[k] * 1e3f) / 1e3f);
            }
            out[rule_of(m, l)].insert(tri);
        }
    }
    return out;
}

// Three lots of a small grammar: walls (merged per lot), a window asset
// made here (instanced), one lot mirrored by a negative scale.
Model three_lots(const fs::path& dir) {
    std::ofstream(dir / "win.obj") << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 0.2\n"
                                      "f 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\n";
    std::ofstream(dir / "r.cga") << "Lot --> extrude(4) Mass\n"
                                    "Mass --> comp(f) { side : Wall | top : Roof }\n"
                                    "Wall --> split(x) { { ~2 : Tile }* }\n"
                                    "Tile --> [ t(0, 1, 0) s(1, 1, 0.2) i(\"win.obj\") Win ] Brick\n"
                                    "Win --> color(\"#8899aa\")\n"
                                    "Brick --> color(\"#aa5533\")\n"
                                    "Roof --> color(\"#553322\")\n";
    Diagnostics d;
    auto program = load_program((dir / "r.cga").string(), d);
    EXPECT_TRUE(program) << messages(d);
    std::vector<Lot> lots = {rectangle_lot(6, 4), rectangle_lot(8, 5), rectangle_lot(4, 4)};
    for (auto& p : lots[1].polygon.outer) p.x += 20;
    for (auto& p : lots[2].polygon.outer) p.z -= 30;
    Model m = derive(*program, lots, {}, d);
    // Lot 2's windows mirrored in their own frame.
    for (Leaf& l : m.leaves)
        if (l.lot == 2 && l.asset >= 0) l.transform = glm::scale(l.transform, {-1, 1, 1});
    EXPECT_EQ(d.error_count(), 0) << messages(d);
    return m;
}

TEST_F(GltfReader, EveryMetadataModeGivesTheSamePicture) {
    const Model in = three_lots(dir_);
    ASSERT_GT(in.leaves.size(), 20u);
    // derive numbers the leaves' lots in input order.
    std::set<std::uint32_t> derived_lots;
    for (std::size_t i = 0; i < in.leaves.size(); ++i) {
        derived_lots.insert(in.leaves[i].lot);
        if (i > 0) {
            EXPECT_GE(in.leaves[i].lot, in.leaves[i - 1].lot);
        }
    }
    EXPECT_EQ(derived_lots, (std::set<std::uint32_t>{0, 1, 2}));
    const auto expected = world_triangles(in);
    for (const GltfMetadata mode : {GltfMetadata::Lots, GltfMetadata::Leaves, GltfMetadata::None}) {
        SCOPED_TRACE(int(mode));
        GltfOptions o;
        o.metadata = mode;
        Diagnostics diags;
        ASSERT_TRUE(write_gltf(in, path("m.glb"), diags, o)) << messages(diags);
        Model out;
        ASSERT_TRUE(read_gltf(path("m.glb"), out, diags)) << messages(diags);
        EXPECT_EQ(diags.error_count() + diags.warning_count(), 0) << messages(diags);
        EXPECT_EQ(out.triangle_count(), in.triangle_count());
        expect_near(out.bounds(), in.bounds(), 1e-4);
        if (mode == GltfMetadata::None) {
            // No product data: each lot's merged geometry is a leaf per
            // material named after the lot, instances after their asset.
            std::multiset<std::vector<float>> all_in, all_out;
            for (const auto& [rule, tris] : expected) all_in.insert(tris.begin(), tris.end());
            for (const auto& [rule, tris] : world_triangles(out)) all_out.insert(tris.begin(), tris.end());
            EXPECT_TRUE(all_out == all_in);
            std::set<std::string> rules;
            for (const Leaf& l : out.leaves) rules.insert(rule_of(out, l));
            EXPECT_EQ(rules, (std::set<std::string>{"lot_0", "lot_1", "lot_2", "win.obj", "win.obj mirrored"}));
            continue;
        }
        // Rules, and the triangles each rule made, come back.
        EXPECT_TRUE(world_triangles(out) == expected);
        if (mode == GltfMetadata::Leaves) {
            // One leaf per leaf, in order, with its lot, tags and asset.
            ASSERT_EQ(out.leaves.size(), in.leaves.size());
            for (std::size_t i = 0; i < in.leaves.size(); ++i) {
                EXPECT_EQ(rule_of(out, out.leaves[i]), rule_of(in, in.leaves[i])) << i;
                EXPECT_EQ(tags_of(out, out.leaves[i]), tags_of(in, in.leaves[i])) << i;
                EXPECT_EQ(asset_of(out, out.leaves[i]), asset_of(in, in.leaves[i])) << i;
                EXPECT_EQ(out.leaves[i].lot, in.leaves[i].lot) << i;
                if (in.leaves[i].asset >= 0) {
                    // Instances keep their own transform and mesh, mirrors too.
                    expect_near(out.leaves[i].transform, in.leaves[i].transform, 1e-5f, "instance");
                    EXPECT_EQ(out.meshes[std::size_t(out.leaves[i].mesh)].positions,
                              in.meshes[std::size_t(in.leaves[i].mesh)].positions);
                }
            }
        } else {
            // lots: leaves with the same lot, rule, tags and asset in a lot's
            // merged geometry come back as one; every lot is there.
            std::set<std::uint32_t> lots;
            for (const Leaf& l : out.leaves) lots.insert(l.lot);
            EXPECT_EQ(lots, (std::set<std::uint32_t>{0, 1, 2}));
            for (const Leaf& l : out.leaves) {
                if (rule_of(out, l) == "Win") {
                    EXPECT_EQ(asset_of(out, l), "win.obj");
                }
            }
        }
    }
}

TEST_F(GltfReader, AMeshTwoAssetsShareIsStoredOnce) {
    // The quad is asset 0 for one leaf and asset 1 for another (with another
    // material), and asset 1 has a second mesh (the quad moved, used first):
    // the quad's vertices are numbered within one vertex set only, and every
    // leaf lands where it was.
    Model in = sample_model();
    in.assets = {"assets/window.obj", "assets/other.obj"};
    in.asset_hashes = {42, 43};
    TriMesh moved = in.meshes[0];
    for (glm::vec3& p : moved.positions) p.x += 5;
    in.meshes.push_back(moved);
    in.mesh_keys.push_back(44);
    Leaf c = in.leaves[0], a = in.leaves[0], b = in.leaves[1], d = in.leaves[1];
    c.mesh = 2, c.asset = 1, c.material = 0;
    d.mesh = 2, d.asset = 1, d.material = 0;
    a.material = 0;
    b.asset = 1, b.material = 1;
    in.leaves = {c, a, b, d};
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(in, path("m.glb"), diags)) << messages(diags);
    EXPECT_EQ(diags.error_count() + diags.warning_count(), 0) << messages(diags);
    Model out;
    ASSERT_TRUE(read_gltf(path("m.glb"), out, diags)) << messages(diags);
    EXPECT_EQ(diags.error_count() + diags.warning_count(), 0) << messages(diags);
    EXPECT_TRUE(world_triangles(out) == world_triangles(in));
    EXPECT_EQ(out.triangle_count(), in.triangle_count());
}

TEST_F(GltfReader, LodFormsComeBackForColorByLod) {
    Model in = sample_model();
    in.leaves[0].lod_kind = Leaf::LodKind::Reduced;
    in.leaves[1].lod_kind = Leaf::LodKind::Impostor;
    in.leaves[2].lot = 7;
    for (const GltfMetadata mode : {GltfMetadata::Lots, GltfMetadata::Leaves}) {
        GltfOptions o;
        o.metadata = mode;
        Diagnostics diags;
        ASSERT_TRUE(write_gltf(in, path("m.glb"), diags, o)) << messages(diags);
        Model out;
        ASSERT_TRUE(read_gltf(path("m.glb"), out, diags)) << messages(diags);
        ASSERT_EQ(out.leaves.size(), 3u);
        EXPECT_EQ(out.leaves[0].lod_kind, Leaf::LodKind::Reduced);
        EXPECT_EQ(out.leaves[0].keep, 50);
        EXPECT_EQ(out.leaves[1].lod_kind, Leaf::LodKind::Impostor);
        EXPECT_EQ(out.leaves[1].keep, 12.5f);
        EXPECT_EQ(out.leaves[2].lod_kind, Leaf::LodKind::None);
        EXPECT_EQ(out.leaves[2].lot, 7u);
        EXPECT_EQ(rule_of(out, out.leaves[2]), "Roof");
    }
}

TEST_F(GltfReader, OldNodeExtrasStillRead) {
    // The layout proclod wrote before product tables: a node per leaf with
    // its data in extras.
    nlohmann::json doc = hierarchy_gltf("data:application/octet-stream;base64," + base64(square_buffer()));
    doc["nodes"][1]["extras"] = nlohmann::json::parse(
        R"({"rule":"Door","tags":["front","Door"],"asset":"assets/door.obj","keep":20,"level":3})");
    write_bytes("old.gltf", doc.dump());
    Diagnostics diags;
    Model m;
    ASSERT_TRUE(read_gltf(path("old.gltf"), m, diags)) << messages(diags);
    ASSERT_EQ(m.leaves.size(), 3u);
    EXPECT_EQ(rule_of(m, m.leaves[0]), "Door");
    EXPECT_EQ(tags_of(m, m.leaves[0]), (std::vector<std::string>{"Door", "front"}));
    EXPECT_EQ(asset_of(m, m.leaves[0]), "assets/door.obj");
    EXPECT_EQ(m.leaves[0].keep, 20);
    EXPECT_EQ(m.leaves[0].level, 3);
    EXPECT_EQ(rule_of(m, m.leaves[2]), "Grandchild");
}

TEST_F(GltfReader, GpuInstancesOfAnyFileExpand) {
    // A hand-written file: the square strip instanced three times under a
    // translated parent (instance transforms apply after the node's).
    using nlohmann::json;
    const std::vector<float> t = {0, 0, 0, 5, 0, 0, 0, 0, 5};
    const std::vector<float> r = {0, 0, 0, 1, 0, 0, 0, 1, 0, std::sqrt(0.5f), 0, std::sqrt(0.5f)};
    const std::vector<float> sc = {1, 1, 1, 2, 2, 2, 1, 3, 1};
    const std::string buffer = square_buffer() + raw(t) + raw(r) + raw(sc);
    json doc = json::parse(R"({
      "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
      "extensionsUsed": ["EXT_mesh_gpu_instancing"], "extensionsRequired": ["EXT_mesh_gpu_instancing"],
      "nodes": [
        {"translation": [0, 10, 0], "children": [1]},
        {"name": "grid", "mesh": 0, "extensions": {"EXT_mesh_gpu_instancing":
          {"attributes": {"TRANSLATION": 2, "ROTATION": 3, "SCALE": 4}}}}
      ],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 5}]}],
      "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]},
        {"bufferView": 1, "componentType": 5121, "count": 4, "type": "SCALAR"},
        {"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC3"},
        {"bufferView": 3, "componentType": 5126, "count": 3, "type": "VEC4"},
        {"bufferView": 4, "componentType": 5126, "count": 3, "type": "VEC3"}
      ],
      "bufferViews": [
        {"buffer": 0, "byteOffset": 0, "byteLength": 48},
        {"buffer": 0, "byteOffset": 48, "byteLength": 4},
        {"buffer": 0, "byteOffset": 56, "byteLength": 36},
        {"buffer": 0, "byteOffset": 92, "byteLength": 48},
        {"buffer": 0, "byteOffset": 140, "byteLength": 36}
      ],
      "buffers": [{"byteLength": 176}]
    })");
    doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(buffer);
    write_bytes("i.gltf", doc.dump());
    Diagnostics diags;
    Model m;
    ASSERT_TRUE(read_gltf(path("i.gltf"), m, diags)) << messages(diags);
    EXPECT_EQ(diags.warning_count() + diags.error_count(), 0) << messages(diags);
    ASSERT_EQ(m.leaves.size(), 3u);
    EXPECT_EQ(m.meshes.size(), 1u);
    const glm::mat4 up = glm::translate(glm::mat4(1.0f), {0, 10, 0});
    expect_near(m.leaves[0].transform, up, 1e-6f, "instance 0");
    expect_near(m.leaves[1].transform, glm::scale(glm::translate(up, {5, 0, 0}), {2, 2, 2}), 1e-6f, "instance 1");
    expect_near(m.leaves[2].transform,
                glm::scale(glm::rotate(glm::translate(up, {0, 0, 5}), glm::radians(90.0f), {0, 1, 0}), {1, 3, 1}),
                1e-6f, "instance 2");
    for (const Leaf& l : m.leaves) EXPECT_EQ(rule_of(m, l), "grid");
}

TEST_F(GltfReader, MtlMaterialNamesTravelThroughTheGltf) {
    // Two MTL materials that look the same but for their names: two materials,
    // named as the MTL names them, in the glTF and back.
    write_bytes("two.mtl", "newmtl brick\nKd 0.5 0.2 0.1\nnewmtl mortar\nKd 0.5 0.2 0.1\n");
    write_bytes("two.obj", "mtllib two.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                           "usemtl brick\nf 1 2 3\nusemtl mortar\nf 1 3 4\n");
    write_bytes("r.cga", "Lot --> extrude(2) comp(f) { top : T }\nT --> i(\"two.obj\") X\nX --> color(\"#ffffff\")\n");
    Diagnostics d;
    auto program = load_program(path("r.cga"), d);
    ASSERT_TRUE(program) << messages(d);
    const Model m = derive(*program, {rectangle_lot(4, 4)}, {}, d);
    ASSERT_EQ(d.error_count(), 0) << messages(d);
    std::set<std::string> names;
    for (const Leaf& l : m.leaves)
        if (l.asset >= 0) names.insert(m.materials[l.material].name);
    EXPECT_EQ(names, (std::set<std::string>{"brick", "mortar"}));
    ASSERT_TRUE(write_gltf(m, path("m.glb"), d)) << messages(d);
    const std::string bytes = proclod::test::read_file(path("m.glb"));
    std::uint32_t length = 0;
    std::memcpy(&length, bytes.data() + 12, 4);
    const nlohmann::json doc = nlohmann::json::parse(bytes.substr(20, length));
    std::set<std::string> written;
    for (const auto& mat : doc["materials"]) written.insert(mat["name"].get<std::string>());
    EXPECT_TRUE(written.count("brick")) << doc["materials"].dump();
    EXPECT_TRUE(written.count("mortar")) << doc["materials"].dump();
    Model back;
    ASSERT_TRUE(read_gltf(path("m.glb"), back, d)) << messages(d);
    std::set<std::string> read;
    for (const Leaf& l : back.leaves)
        if (asset_of(back, l) == "two.obj") read.insert(back.materials[l.material].name);
    EXPECT_EQ(read, (std::set<std::string>{"brick", "mortar"}));
}

// ------------------------------------------------------------- the example house

TEST_F(GltfReader, HouseGlbReadsBackWithTheStatsTriangles) {
    const std::string rules = std::string(PROCLOD_SOURCE_DIR) + "/examples/house/house.cga";
    Diagnostics d;
    auto program = load_program(rules, d);
    ASSERT_TRUE(program) << messages(d);
    const Model house = derive(*program, {rectangle_lot(20, 14)}, {}, d);
    ASSERT_EQ(d.error_count(), 0) << messages(d);
    const auto stats = nlohmann::json::parse(stats_json(house, d));
    const std::uint64_t triangles = stats["triangles"].get<std::uint64_t>();
    ASSERT_GT(triangles, 40000u);
    ASSERT_TRUE(write_gltf(house, path("house.glb"), d)) << messages(d);

    Diagnostics rd;
    Model back;
    ASSERT_TRUE(read_gltf(path("house.glb"), back, rd)) << messages(rd);
    EXPECT_EQ(rd.error_count() + rd.warning_count(), 0) << messages(rd);
    EXPECT_EQ(back.triangle_count(), triangles);
    expect_near(back.bounds(), house.bounds(), 1e-3);
    // Assets come back instanced: no more meshes than the derivation had.
    EXPECT_LE(back.meshes.size(), house.meshes.size());
    std::size_t inserted = 0, inserted_back = 0;
    for (const Leaf& l : house.leaves) inserted += l.mesh >= 0 && l.asset >= 0;
    for (const Leaf& l : back.leaves) inserted_back += l.asset >= 0;
    EXPECT_EQ(inserted_back, inserted);
    std::set<std::string> assets(house.assets.begin(), house.assets.end());
    EXPECT_EQ(std::set<std::string>(back.assets.begin(), back.assets.end()), assets);
}

}  // namespace
}  // namespace proclod
