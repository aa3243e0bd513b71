// Texture coordinates and texture images of rule geometry in the writers:
// TEXCOORD_0 in glTF's convention (v down), OBJ's vt with v up, the colour
// map and the other channels embedded in their glTF slots.
#include "proclod/io.hpp"
#include "test_support.hpp"

#include "proclod/render.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace proclod {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A real 2 x 2 PNG (the glTF validator decodes embedded images) whose
// colour depends on the file's name, so that files differ.
void small_png(const fs::path& p) {
    Image im;
    im.width = im.height = 2;
    const std::string name = p.filename().string();
    const auto shade = std::uint8_t(std::hash<std::string>{}(name) & 0xff);
    for (int i = 0; i < 4; ++i) im.rgba.insert(im.rgba.end(), {shade, std::uint8_t(255 - shade), 64, 255});
    std::ofstream(p, std::ios::binary) << encode_png(im);
}

test::Derived derive_in(const fs::path& dir, const std::string& rules) {
    return test::derive_text(rules, {rectangle_lot(20, 30)}, {}, (dir / "rules.cga").string());
}

const std::string kTextured = "Lot --> extrude(9) comp(f) { front : Facade }\n"
                              "Facade --> setupProjection(0, scope.xy, 2, 3) texture(\"t.png\") projectUV(0) F.";

TEST(TextureIo, GltfHasTexcoordsAndTheEmbeddedColormap) {
    const fs::path dir = test::fresh_temp_dir("texture_io", "gltf");
    small_png(dir / "t.png");
    const test::Derived r = derive_in(dir, kTextured);
    ASSERT_EQ(r.errors + r.warnings, 0) << r.messages;
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(r.model, (dir / "m.gltf").string(), diags));
    EXPECT_EQ(diags.all().size(), 0u);
    const json doc = json::parse(test::read_file(dir / "m.gltf"));
    bool texcoords = false;
    for (const json& mesh : doc["meshes"])
        for (const json& p : mesh["primitives"]) texcoords = texcoords || p["attributes"].contains("TEXCOORD_0");
    EXPECT_TRUE(texcoords);
    ASSERT_EQ(doc["images"].size(), 1u);
    EXPECT_EQ(doc["images"][0]["mimeType"], "image/png");
    bool textured = false;
    for (const json& m : doc["materials"])
        textured = textured || m["pbrMetallicRoughness"].contains("baseColorTexture");
    EXPECT_TRUE(textured);

    // Read back: the coordinates in glTF's convention, v = 1 - CGA's v
    // (u 0..10, CGA v 0..3 -> -2..1).
    Model back;
    ASSERT_TRUE(read_gltf((dir / "m.gltf").string(), back, diags));
    glm::vec2 lo(1e9f), hi(-1e9f);
    for (const TriMesh& m : back.meshes)
        for (const glm::vec2& t : m.uvs) {
            lo = glm::min(lo, t);
            hi = glm::max(hi, t);
        }
    EXPECT_NEAR(lo.x, 0.0f, 1e-5f);
    EXPECT_NEAR(hi.x, 10.0f, 1e-5f);
    EXPECT_NEAR(lo.y, -2.0f, 1e-5f);
    EXPECT_NEAR(hi.y, 1.0f, 1e-5f);
    ASSERT_FALSE(back.materials.empty());

    // glTF-Validator, when it is installed.
    const fs::path validator = fs::path(PROCLOD_SOURCE_DIR) / "tools/gltf-validate";
    if (std::system("command -v node >/dev/null 2>&1") == 0 && fs::exists(validator / "node_modules")) {
        ASSERT_TRUE(write_gltf(r.model, (dir / "m.glb").string(), diags));
        const std::string cmd =
            "node " + (validator / "validate.mjs").string() + " " + (dir / "m.glb").string() + " >/dev/null";
        EXPECT_EQ(std::system(cmd.c_str()), 0) << "glTF-Validator reported errors";
    }
}

TEST(TextureIo, ObjWritesVUpAndTheMapKd) {
    const fs::path dir = test::fresh_temp_dir("texture_io", "obj");
    small_png(dir / "t.png");
    const test::Derived r = derive_in(dir, kTextured);
    ASSERT_EQ(r.errors, 0) << r.messages;
    Diagnostics diags;
    ASSERT_TRUE(write_obj(r.model, (dir / "m.obj").string(), diags));
    std::istringstream obj(test::read_file(dir / "m.obj"));
    std::string line;
    double vmin = 1e9, vmax = -1e9, umax = -1e9;
    int vts = 0;
    while (std::getline(obj, line)) {
        if (line.rfind("vt ", 0) != 0) continue;
        std::istringstream in(line.substr(3));
        double u = 0, v = 0;
        in >> u >> v;
        vmin = std::min(vmin, v);
        vmax = std::max(vmax, v);
        umax = std::max(umax, u);
        ++vts;
    }
    EXPECT_GT(vts, 0);
    EXPECT_NEAR(vmin, 0.0, 1e-5);  // CGA's v: 0 at the bottom of the facade, 3 at its top
    EXPECT_NEAR(vmax, 3.0, 1e-5);
    EXPECT_NEAR(umax, 10.0, 1e-5);
    EXPECT_NE(test::read_file(dir / "m.mtl").find("map_Kd"), std::string::npos);
}

TEST(TextureIo, OtherChannelsGoToTheirGltfSlots) {
    const fs::path dir = test::fresh_temp_dir("texture_io", "channels");
    for (const char* f : {"t.png", "n.png", "e.png", "o.png", "mr.png"}) small_png(dir / f);
    const test::Derived r = derive_in(
        dir, "Lot --> extrude(9) comp(f) { front : Facade }\n"
             "Facade --> setupProjection(0, scope.xy, 2, 3) projectUV(0) texture(\"t.png\")\n"
             "  set(material.normalmap, \"n.png\") set(material.emissivemap, \"e.png\")\n"
             "  set(material.occlusionmap, \"o.png\") set(material.metallicmap, \"mr.png\")\n"
             "  set(material.roughnessmap, \"mr.png\") set(material.emissive.r, 1) F.");
    ASSERT_EQ(r.errors + r.warnings, 0) << r.messages;
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(r.model, (dir / "m.gltf").string(), diags));
    const json doc = json::parse(test::read_file(dir / "m.gltf"));
    const json* textured = nullptr;
    for (const json& m : doc["materials"])
        if (m["pbrMetallicRoughness"].contains("baseColorTexture")) textured = &m;
    ASSERT_NE(textured, nullptr);
    const json& m = *textured;
    EXPECT_TRUE(m.contains("normalTexture"));
    EXPECT_TRUE(m.contains("emissiveTexture"));
    EXPECT_TRUE(m.contains("occlusionTexture"));
    EXPECT_TRUE(m["pbrMetallicRoughness"].contains("metallicRoughnessTexture"));
    // A map replaces its scalar: factors 1.
    EXPECT_EQ(m["pbrMetallicRoughness"]["metallicFactor"], 1);
    EXPECT_EQ(m["pbrMetallicRoughness"]["roughnessFactor"], 1);
    EXPECT_EQ(m["emissiveFactor"], json::array({1, 1, 1}));
    EXPECT_EQ(doc["images"].size(), 5u);  // the shared metallic-roughness image once
}

TEST(TextureIo, EmissiveAndMetallicScalars) {
    const fs::path dir = test::fresh_temp_dir("texture_io", "scalars");
    const test::Derived r = derive_in(dir, "Lot --> set(material.emissive.g, 1) set(material.metallic, 0.25) "
                                           "set(material.roughness, 0.5) X.");
    ASSERT_EQ(r.errors + r.warnings, 0) << r.messages;
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(r.model, (dir / "m.gltf").string(), diags));
    const json doc = json::parse(test::read_file(dir / "m.gltf"));
    ASSERT_EQ(doc["materials"].size(), 1u);
    const json& m = doc["materials"][0];
    EXPECT_EQ(m["emissiveFactor"], json::array({0, 1, 0}));
    EXPECT_EQ(m["pbrMetallicRoughness"]["metallicFactor"], 0.25);
    EXPECT_EQ(m["pbrMetallicRoughness"]["roughnessFactor"], 0.5);
}

}  // namespace
}  // namespace proclod
