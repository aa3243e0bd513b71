// JPEG base colour textures in renders: a quad with a JPEG orientation image
// (four coloured quadrants) shows each quadrant at its corner, drawn from the
// file and from a GLB that embeds it (image/jpeg), as `proclod render
// MODEL.glb` draws it; a broken JPEG is drawn untextured with a warning.
#include "proclod/io.hpp"
#include "proclod/render.hpp"
#include "assets/image_codec.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace proclod {
namespace {

namespace fs = std::filesystem;

GlContext* jpeg_context() {
    static std::string error;
    static std::unique_ptr<GlContext> ctx = GlContext::create(&error);
    EXPECT_TRUE(ctx) << error;
    return ctx.get();
}

// Upright (row 0 the top): red top-left, green top-right, blue bottom-left,
// white bottom-right; 32 x 32 so that each quadrant is whole 8 x 8 JPEG blocks.
assets::RgbaImage quadrants(int n = 32) {
    assets::RgbaImage im;
    im.width = im.height = n;
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const bool right = x >= n / 2, bottom = y >= n / 2;
            const std::array<std::uint8_t, 4> c = !bottom ? (right ? std::array<std::uint8_t, 4>{0, 255, 0, 255}
                                                                   : std::array<std::uint8_t, 4>{255, 0, 0, 255})
                                                          : (right ? std::array<std::uint8_t, 4>{255, 255, 255, 255}
                                                                   : std::array<std::uint8_t, 4>{0, 0, 255, 255});
            im.rgba.insert(im.rgba.end(), c.begin(), c.end());
        }
    return im;
}

Model textured_quad(const Material& m) {
    Model model;
    model.names = {"Quad"};
    model.tag_sets = {{0}};
    TriMesh q;
    q.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    q.normals.assign(4, glm::vec3(0, 0, 1));
    q.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};  // glTF's convention: v = 0 at the image's top
    q.indices = {0, 1, 2, 0, 2, 3};
    model.meshes = {q};
    model.materials = {m};
    Leaf l;
    l.mesh = 0;
    model.leaves = {l};
    return model;
}

Camera front_camera() {
    Camera c;
    c.position = {0, 0, 10};
    c.look_at = {0, 0, 0};
    c.width = c.height = 80;
    return c;
}

RenderOptions flat_ortho() {
    RenderOptions o;
    o.projection = Projection::Orthographic;
    o.ortho_half_height = 1.0;
    o.lighting.ambient = 1.0f;
    o.lighting.diffuse = 0.0f;
    return o;
}

/// The colour at (x, y), within 12 of `want` per channel (JPEG is lossy at
/// the quadrants' edges; a tenth in from the corners it is near exact).
void expect_near(const Image& im, int x, int y, glm::ivec3 want, const std::string& what) {
    const std::uint8_t* p = im.at(x, y);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(int(p[k]), want[k], 12) << what << " at " << x << "," << y << " channel " << k;
}

void expect_quadrants(const Image& im, const std::string& what) {
    ASSERT_FALSE(im.empty()) << what;
    const int a = im.width / 5, b = im.width - 1 - im.width / 5;
    expect_near(im, a, a, {255, 0, 0}, what + ": top-left");
    expect_near(im, b, a, {0, 255, 0}, what + ": top-right");
    expect_near(im, a, b, {0, 0, 255}, what + ": bottom-left");
    expect_near(im, b, b, {255, 255, 255}, what + ": bottom-right");
}

}  // namespace

TEST(RenderJpeg, QuadShowsTheJpegUpright) {
    GlContext* ctx = jpeg_context();
    if (!ctx) GTEST_FAIL() << "no GL context";
    const fs::path dir = test::fresh_temp_dir("render_jpeg", "quad");
    const std::string jpeg = assets::encode_jpeg(quadrants(), 95);
    ASSERT_TRUE(assets::is_jpeg(jpeg));
    std::ofstream(dir / "q.jpg", std::ios::binary) << jpeg;
    Diagnostics diags;
    Material m;
    m.texture_file = (dir / "q.jpg").string();
    const Model model = textured_quad(m);
    expect_quadrants(render_model(*ctx, model, front_camera(), flat_ortho(), diags), "from the file");
    EXPECT_EQ(diags.warning_count(), 0);

    // Embedded in a GLB as image/jpeg and read back: the same picture.
    ASSERT_TRUE(write_gltf(model, (dir / "q.glb").string(), diags));
    fs::remove(dir / "q.jpg");
    Model back;
    ASSERT_TRUE(read_gltf((dir / "q.glb").string(), back, diags));
    ASSERT_EQ(back.materials.size(), 1u);
    ASSERT_TRUE(back.materials[0].texture_image);
    EXPECT_TRUE(assets::is_jpeg(*back.materials[0].texture_image));
    expect_quadrants(render_model(*ctx, back, front_camera(), flat_ortho(), diags), "from the GLB");
    EXPECT_EQ(diags.warning_count(), 0);
    EXPECT_FALSE(diags.has_errors());
}

TEST(RenderJpeg, ABrokenJpegIsDrawnUntextured) {
    GlContext* ctx = jpeg_context();
    if (!ctx) GTEST_FAIL() << "no GL context";
    const fs::path dir = test::fresh_temp_dir("render_jpeg", "broken");
    const std::string jpeg = assets::encode_jpeg(quadrants(), 95);
    std::ofstream(dir / "b.jpg", std::ios::binary) << jpeg.substr(0, 40);  // the header, cut in its tables
    Diagnostics diags;
    Material m;
    m.texture_file = (dir / "b.jpg").string();
    const Image shown = render_model(*ctx, textured_quad(m), front_camera(), flat_ortho(), diags);
    ASSERT_EQ(diags.warning_count(), 1);
    EXPECT_NE(diags.all()[0].str().find("b.jpg' is a broken JPEG image"), std::string::npos) << diags.all()[0].str();
    expect_near(shown, 40, 40, {255, 255, 255}, "untextured (white)");
}

}  // namespace proclod
