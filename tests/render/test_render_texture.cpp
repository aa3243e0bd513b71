// Base colour textures in renders: a quad with an orientation image (four
// coloured quadrants) shows each quadrant at its corner, drawn from the image
// file, from a GLB that embeds it (proclod render MODEL.glb), and from rules
// that project texture coordinates onto a facade.
#include "proclod/io.hpp"
#include "proclod/render.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace proclod {
namespace {

namespace fs = std::filesystem;

GlContext* texture_context() {
    static std::string error;
    static std::unique_ptr<GlContext> ctx = GlContext::create(&error);
    EXPECT_TRUE(ctx) << error;
    return ctx.get();
}

// Upright (row 0 the top): red top-left, green top-right, blue bottom-left,
// white bottom-right.
Image quadrants(int n = 16) {
    Image im;
    im.width = im.height = n;
    im.rgba.resize(std::size_t(n) * std::size_t(n) * 4);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const bool right = x >= n / 2, bottom = y >= n / 2;
            const glm::u8vec4 c = !bottom ? (right ? glm::u8vec4(0, 255, 0, 255) : glm::u8vec4(255, 0, 0, 255))
                                          : (right ? glm::u8vec4(255, 255, 255, 255) : glm::u8vec4(0, 0, 255, 255));
            std::uint8_t* p = im.at(x, y);
            for (int k = 0; k < 4; ++k) p[k] = c[k];
        }
    return im;
}

Camera facing(const glm::dvec3& centre, const glm::dvec3& normal, int size) {
    Camera c;
    c.position = centre + normal * 10.0;
    c.look_at = centre;
    c.width = c.height = size;
    return c;
}

RenderOptions flat_ortho(double half) {
    RenderOptions o;
    o.projection = Projection::Orthographic;
    o.ortho_half_height = half;
    o.lighting.ambient = 1.0f;
    o.lighting.diffuse = 0.0f;
    return o;
}

glm::ivec3 px(const Image& im, int x, int y) {
    const std::uint8_t* p = im.at(x, y);
    return {p[0], p[1], p[2]};
}

/// The four quadrant colours at the image's corners (a tenth in from each edge).
void expect_quadrants(const Image& im, const std::string& what) {
    ASSERT_FALSE(im.empty()) << what;
    const int a = im.width / 5, b = im.width - 1 - im.width / 5;
    const auto near = [&](glm::ivec3 got, glm::ivec3 want, const char* corner) {
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], 3) << what << ": " << corner << " channel " << k;
    };
    near(px(im, a, a), {255, 0, 0}, "top-left");
    near(px(im, b, a), {0, 255, 0}, "top-right");
    near(px(im, a, b), {0, 0, 255}, "bottom-left");
    near(px(im, b, b), {255, 255, 255}, "bottom-right");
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

TEST(RenderTexture, QuadShowsTheImageUpright) {
    GlContext* ctx = texture_context();
    if (!ctx) GTEST_FAIL() << "no GL context";
    const fs::path dir = test::fresh_temp_dir("render_texture", "quad");
    Diagnostics diags;
    ASSERT_TRUE(write_png(quadrants(), (dir / "q.png").string(), diags));
    Material m;
    m.texture_file = (dir / "q.png").string();
    const Model model = textured_quad(m);
    const Image shown = render_model(*ctx, model, facing({0, 0, 0}, {0, 0, 1}, 80), flat_ortho(1.0), diags);
    expect_quadrants(shown, "from the file");

    // Written as GLB (the image embedded) and read back, as `proclod render
    // MODEL.glb` does: the same picture.
    ASSERT_TRUE(write_gltf(model, (dir / "q.glb").string(), diags));
    fs::remove(dir / "q.png");
    Model back;
    ASSERT_TRUE(read_gltf((dir / "q.glb").string(), back, diags));
    ASSERT_EQ(back.materials.size(), 1u);
    EXPECT_TRUE(back.materials[0].texture_file.empty());
    ASSERT_TRUE(back.materials[0].texture_image);
    const Image again = render_model(*ctx, back, facing({0, 0, 0}, {0, 0, 1}, 80), flat_ortho(1.0), diags);
    expect_quadrants(again, "from the GLB");
    EXPECT_FALSE(diags.has_errors()) << diags.all().size();
}

TEST(RenderTexture, ProjectedFacadeShowsTheImageUpright) {
    GlContext* ctx = texture_context();
    if (!ctx) GTEST_FAIL() << "no GL context";
    const fs::path dir = test::fresh_temp_dir("render_texture", "facade");
    Diagnostics diags;
    ASSERT_TRUE(write_png(quadrants(), (dir / "q.png").string(), diags));
    // A 4 m x 4 m facade, its scope's x and y spanning the image once.
    const test::Derived r = test::derive_text(
        "Lot --> extrude(4) comp(f) { front : Facade }\n"
        "Facade --> setupProjection(0, scope.xy, scope.sx, scope.sy) texture(\"q.png\") projectUV(0) F.",
        {rectangle_lot(4, 4)}, {}, (dir / "rules.cga").string());
    ASSERT_EQ(r.errors + r.warnings, 0) << r.messages;
    ASSERT_EQ(r.model.leaves.size(), 1u);
    const TriMesh& mesh = r.model.meshes[std::size_t(r.model.leaves[0].mesh)];
    ASSERT_EQ(mesh.uvs.size(), mesh.positions.size());
    Box3 box;
    for (const glm::vec3& p : mesh.positions) box.extend(glm::dvec3(p));
    const glm::dvec3 centre = (box.min + box.max) * 0.5;
    const Image shown =
        render_model(*ctx, r.model, facing(centre, glm::dvec3(mesh.normals[0]), 80), flat_ortho(2.0), diags);
    expect_quadrants(shown, "projected on the facade");
}

}  // namespace
}  // namespace proclod
