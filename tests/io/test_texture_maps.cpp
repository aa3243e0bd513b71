// CGA's texture maps without a glTF slot of their own and the maps'
// placement in the glTF writer: the opacity map in the base colour
// texture's alpha (the CGA reference's material table), bump, dirt and
// specular maps said not to be written at the call, material.<map>.su/sv/
// tu/tv/rw as KHR_texture_transform, and JPEG textures (a broken one is
// left out, not embedded).
#include "proclod/io.hpp"
#include "assets/image_codec.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

namespace proclod {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

assets::RgbaImage image(int w, int h, std::initializer_list<std::array<std::uint8_t, 4>> pixels) {
    assets::RgbaImage im;
    im.width = w;
    im.height = h;
    for (const auto& p : pixels) im.rgba.insert(im.rgba.end(), p.begin(), p.end());
    return im;
}

void write_bytes(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

test::Derived derive_in(const fs::path& dir, const std::string& rules) {
    return test::derive_text(rules, {rectangle_lot(20, 30)}, {}, (dir / "rules.cga").string());
}

/// The textured material of a glTF file (the one with a base colour texture).
json textured_material(const json& doc) {
    for (const json& m : doc["materials"])
        if (m["pbrMetallicRoughness"].contains("baseColorTexture")) return m;
    return json();
}

/// The validator's counts for `file` (null when it is not installed).
json validate(const fs::path& file) {
    const fs::path validator = fs::path(PROCLOD_SOURCE_DIR) / "tools/gltf-validate";
    if (std::system("command -v node >/dev/null 2>&1") != 0 || !fs::exists(validator / "node_modules/gltf-validator"))
        return json();
    const std::string cmd = "node " + (validator / "validate.mjs").string() + " \"" + file.string() + "\" 2>/dev/null";
    FILE* pipe = ::popen(cmd.c_str(), "r");
    if (!pipe) return json();
    std::string out;
    char buf[4096];
    while (std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
    ::pclose(pipe);
    const std::size_t brace = out.find('{');
    return brace == std::string::npos ? json::object({{"unreadable", out}})
                                      : json::parse(out.substr(brace, out.find('\n', brace) - brace), nullptr, false);
}

const char* kQuad = "Lot --> setupProjection(0, scope.xz, 20, 30) projectUV(0) ";

}  // namespace

TEST(TextureMaps, OpacityMapIsTheBaseColourTexturesAlpha) {
    // A red colour map and an opacity map with alpha 255, 0, 128, 64: the
    // embedded base colour texture is red with that alpha, and blends.
    const fs::path dir = test::fresh_temp_dir("texture_maps", "opacity");
    write_bytes(dir / "c.png", assets::encode_png(image(2, 2, {{255, 0, 0, 255}, {255, 0, 0, 255}, {255, 0, 0, 255}, {255, 0, 0, 255}})));
    write_bytes(dir / "o.png", assets::encode_png(image(2, 2, {{9, 9, 9, 255}, {9, 9, 9, 0}, {9, 9, 9, 128}, {9, 9, 9, 64}})));
    const test::Derived r = derive_in(dir, std::string(kQuad) + "texture(\"c.png\") set(material.opacitymap, \"o.png\") X.");
    ASSERT_EQ(r.errors + r.warnings, 0) << r.messages;
    ASSERT_EQ(r.model.materials.size(), 1u);
    EXPECT_EQ(fs::path(r.model.materials[0].opacity_file).filename(), "o.png");
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(r.model, (dir / "m.glb").string(), diags));
    EXPECT_EQ(diags.all().size(), 0u);
    Model back;
    ASSERT_TRUE(read_gltf((dir / "m.glb").string(), back, diags));
    ASSERT_EQ(back.materials.size(), 1u);
    ASSERT_TRUE(back.materials[0].texture_image);
    assets::RgbaImage got;
    std::string why;
    ASSERT_TRUE(assets::decode_image(*back.materials[0].texture_image, got, why)) << why;
    ASSERT_EQ(got.width, 2);
    const std::uint8_t alphas[] = {255, 0, 128, 64};
    for (int i = 0; i < 4; ++i) {
        EXPECT_EQ(got.rgba[std::size_t(i) * 4], 255) << i;
        EXPECT_EQ(got.rgba[std::size_t(i) * 4 + 1], 0) << i;
        EXPECT_EQ(got.rgba[std::size_t(i) * 4 + 3], alphas[i]) << i;
    }
    ASSERT_TRUE(write_gltf(r.model, (dir / "m.gltf").string(), diags));
    const json m = textured_material(json::parse(test::read_file(dir / "m.gltf")));
    EXPECT_EQ(m.value("alphaMode", ""), "BLEND") << m.dump();
    const json v = validate(dir / "m.glb");
    if (!v.is_null()) {
        EXPECT_EQ(v.value("numErrors", -1), 0) << v.dump();
        EXPECT_EQ(v.value("numWarnings", -1), 0) << v.dump();
    }
    // OBJ's MTL has the slot: map_d.
    ASSERT_TRUE(write_obj(r.model, (dir / "m.obj").string(), diags));
    const std::string mtl = test::read_file(dir / "m.mtl");
    EXPECT_NE(mtl.find("map_d o.png"), std::string::npos) << mtl;
    EXPECT_NE(mtl.find("map_Kd c.png"), std::string::npos) << mtl;
}

TEST(TextureMaps, AnOpacityMapAloneIsWhiteWithItsLuminanceAsAlpha) {
    // No colour map; a 4 x 4 grey JPEG (no alpha channel: its luminance is
    // the opacity), 2 x 2 blocks of 200 and 40: white with alpha 200 / 40.
    const fs::path dir = test::fresh_temp_dir("texture_maps", "opacity_alone");
    assets::RgbaImage grey;
    grey.width = grey.height = 16;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            const std::uint8_t g = x < 8 ? 200 : 40;
            grey.rgba.insert(grey.rgba.end(), {g, g, g, 255});
        }
    write_bytes(dir / "o.jpg", assets::encode_jpeg(grey, 100));
    const test::Derived r = derive_in(dir, std::string(kQuad) + "set(material.opacitymap, \"o.jpg\") set(material.opacitymap.mode, \"mask\") "
                                                                "set(material.opacitymap.cutoff, 0.25) X.");
    ASSERT_EQ(r.errors + r.warnings, 0) << r.messages;
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(r.model, (dir / "m.gltf").string(), diags));
    EXPECT_EQ(diags.all().size(), 0u) << diags.all()[0].str();
    const json m = textured_material(json::parse(test::read_file(dir / "m.gltf")));
    EXPECT_EQ(m.value("alphaMode", ""), "MASK");
    EXPECT_NEAR(m.value("alphaCutoff", 0.0), 0.25, 1e-6);
    Model back;
    ASSERT_TRUE(read_gltf((dir / "m.gltf").string(), back, diags));
    ASSERT_TRUE(back.materials[0].texture_image);
    assets::RgbaImage got;
    std::string why;
    ASSERT_TRUE(assets::decode_image(*back.materials[0].texture_image, got, why)) << why;
    ASSERT_EQ(got.width, 16);
    EXPECT_EQ(got.rgba[0], 255);
    EXPECT_NEAR(got.rgba[(4 * 16 + 2) * 4 + 3], 200, 3);
    EXPECT_NEAR(got.rgba[(4 * 16 + 13) * 4 + 3], 40, 3);
}

TEST(TextureMaps, MapPlacementIsKhrTextureTransform) {
    // colormap: su 2, tu 0.25, rw 90: CGA's uv' = R(90) (2u, v) + (0.25, 0)
    // = (0.25 - v, 2u); in glTF's v-down coordinates that is scale [2, 1],
    // rotation pi/2 and offset (tu - sv sin, 1 - tv - sv cos) = (-0.75, 1):
    // the extension's (x cos + y sin, -x sin + y cos) of (2u, 1 - v) plus
    // the offset is (0.25 - v, 1 - 2u) = (u', 1 - v'). normalmap: sv 3, tv
    // 0.5: scale [1, 3], offset (0, 1 - 0.5 - 3) = (0, -2.5).
    const fs::path dir = test::fresh_temp_dir("texture_maps", "transform");
    write_bytes(dir / "c.png", assets::encode_png(image(1, 1, {{10, 20, 30, 255}})));
    write_bytes(dir / "n.png", assets::encode_png(image(1, 1, {{128, 128, 255, 255}})));
    const test::Derived r = derive_in(dir, std::string(kQuad) +
                                               "texture(\"c.png\") set(material.colormap.su, 2) set(material.colormap.tu, 0.25) "
                                               "set(material.colormap.rw, 90) set(material.normalmap, \"n.png\") "
                                               "set(material.normalmap.sv, 3) set(material.normalmap.tv, 0.5) X.");
    ASSERT_EQ(r.errors + r.warnings, 0) << r.messages;
    const TextureTransform& t = r.model.materials.at(0).transforms[kColorMap];
    EXPECT_EQ(t.su, 2.0f);
    EXPECT_EQ(t.rw, 90.0f);
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(r.model, (dir / "m.gltf").string(), diags));
    const json doc = json::parse(test::read_file(dir / "m.gltf"));
    ASSERT_TRUE(doc.contains("extensionsUsed"));
    EXPECT_NE(std::find(doc["extensionsUsed"].begin(), doc["extensionsUsed"].end(), "KHR_texture_transform"),
              doc["extensionsUsed"].end());
    const json m = textured_material(doc);
    const json& c = m["pbrMetallicRoughness"]["baseColorTexture"]["extensions"]["KHR_texture_transform"];
    EXPECT_NEAR(c["scale"][0].get<double>(), 2.0, 1e-6);
    EXPECT_NEAR(c["scale"][1].get<double>(), 1.0, 1e-6);
    EXPECT_NEAR(c["rotation"].get<double>(), std::numbers::pi / 2, 1e-6);
    EXPECT_NEAR(c["offset"][0].get<double>(), -0.75, 1e-6);
    EXPECT_NEAR(c["offset"][1].get<double>(), 1.0, 1e-6);
    const json& n = m["normalTexture"]["extensions"]["KHR_texture_transform"];
    EXPECT_NEAR(n["scale"][0].get<double>(), 1.0, 1e-6);
    EXPECT_NEAR(n["scale"][1].get<double>(), 3.0, 1e-6);
    EXPECT_NEAR(n["rotation"].get<double>(), 0.0, 1e-9);
    EXPECT_NEAR(n["offset"][0].get<double>(), 0.0, 1e-6);
    EXPECT_NEAR(n["offset"][1].get<double>(), -2.5, 1e-6);
    // The validator: no errors (a normal texture without tangents is its one
    // warning, MESH_PRIMITIVE_GENERATED_TANGENT_SPACE); the colour map's
    // placement alone gives none.
    ASSERT_TRUE(write_gltf(r.model, (dir / "m.glb").string(), diags));
    const json v = validate(dir / "m.glb");
    if (!v.is_null()) {
        EXPECT_EQ(v.value("numErrors", -1), 0) << v.dump();
    }
    const test::Derived color = derive_in(dir, std::string(kQuad) + "texture(\"c.png\") set(material.colormap.su, 2) "
                                                                   "set(material.colormap.rw, 30) set(material.colormap.tv, -1) X.");
    ASSERT_TRUE(write_gltf(color.model, (dir / "c.glb").string(), diags));
    const json vc = validate(dir / "c.glb");
    if (!vc.is_null()) {
        EXPECT_EQ(vc.value("numErrors", -1), 0) << vc.dump();
        EXPECT_EQ(vc.value("numWarnings", -1), 0) << vc.dump();
    }
    // Without a placement no extension is written.
    const test::Derived plain = derive_in(dir, std::string(kQuad) + "texture(\"c.png\") X.");
    ASSERT_TRUE(write_gltf(plain.model, (dir / "p.gltf").string(), diags));
    EXPECT_EQ(test::read_file(dir / "p.gltf").find("KHR_texture_transform"), std::string::npos);
}

TEST(TextureMaps, BumpDirtAndSpecularMapsAreSaidNotToBeWritten) {
    const fs::path dir = test::fresh_temp_dir("texture_maps", "legacy");
    const test::Derived r = derive_in(dir, "Lot --> set(material.bumpmap, \"b.png\")\n"
                                           "  set(material.dirtmap.su, 2) set(material.specularmap, \"s.png\") X.");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(r.warnings, 3) << r.messages;
    EXPECT_NE(r.messages.find("rules.cga:1:13: warning: set(material.bumpmap, ...): glTF has no place for CGA's bumpmap"),
              std::string::npos)
        << r.messages;
    EXPECT_NE(r.messages.find("rules.cga:2:7: warning: set(material.dirtmap.su, ...)"), std::string::npos) << r.messages;
    EXPECT_NE(r.messages.find("CGA's specularmap"), std::string::npos) << r.messages;
}

TEST(TextureMaps, UvSetsOfTheOpacityAndNormalMapsAreSaidNotToBeWritten) {
    // The texturing page's sets 4 (opacitymap) and 5 (normalmap): the glTF
    // output has uv set 0 only; a projection into another set is silent.
    const fs::path dir = test::fresh_temp_dir("texture_maps", "uvsets");
    const test::Derived r = derive_in(dir, "Lot --> setupProjection(5, scope.xz, 2, 2) projectUV(5)\n"
                                           "  setupProjection(4, scope.xz, 2, 2) projectUV(4) setupProjection(2, scope.xz, 2, 2) projectUV(2) X.");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(r.warnings, 2) << r.messages;
    EXPECT_NE(r.messages.find("rules.cga:1:54: warning: projectUV(5): uv set 5 (the normalmap's) is not written"),
              std::string::npos)
        << r.messages;
    EXPECT_NE(r.messages.find("projectUV(4): uv set 4 (the opacitymap's)"), std::string::npos) << r.messages;
}

TEST(TextureMaps, JpegTexturesAreEmbeddedAndBrokenOnesLeftOut) {
    const fs::path dir = test::fresh_temp_dir("texture_maps", "jpeg");
    assets::RgbaImage im;
    im.width = im.height = 8;
    im.rgba.assign(8 * 8 * 4, 200);
    const std::string jpeg = assets::encode_jpeg(im);
    write_bytes(dir / "t.jpg", jpeg);
    write_bytes(dir / "broken.jpg", jpeg.substr(0, jpeg.size() / 3));
    const test::Derived r = derive_in(dir, std::string(kQuad) + "texture(\"t.jpg\") X.");
    Diagnostics diags;
    ASSERT_TRUE(write_gltf(r.model, (dir / "m.gltf").string(), diags));
    EXPECT_EQ(diags.all().size(), 0u);
    const json doc = json::parse(test::read_file(dir / "m.gltf"));
    ASSERT_EQ(doc["images"].size(), 1u);
    EXPECT_EQ(doc["images"][0]["mimeType"], "image/jpeg");
    const test::Derived b = derive_in(dir, std::string(kQuad) + "texture(\"broken.jpg\") X.");
    Diagnostics bd;
    ASSERT_TRUE(write_gltf(b.model, (dir / "b.gltf").string(), bd));
    ASSERT_EQ(bd.warning_count(), 1);
    EXPECT_NE(bd.all()[0].str().find("broken.jpg' is a broken JPEG image"), std::string::npos) << bd.all()[0].str();
    EXPECT_FALSE(json::parse(test::read_file(dir / "b.gltf")).contains("images"));
}

}  // namespace proclod
