// Offscreen rendering, PNG files and impostor baking (render.hpp), on
// whatever EGL gives: Mesa llvmpipe without a GPU in CI.
#include "proclod/render.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <chrono>
#include <random>
#include <thread>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace proclod {
namespace {

namespace fs = std::filesystem;

// One context for the whole binary: creating one costs ~50 ms on llvmpipe.
GlContext* context() {
    static std::string error;
    static std::unique_ptr<GlContext> ctx = GlContext::create(&error);
    EXPECT_TRUE(ctx) << error;
    return ctx.get();
}

#define REQUIRE_CONTEXT()                      \
    GlContext* ctx = context();                \
    if (!ctx) GTEST_FAIL() << "no GL context"; \
    (void)0

fs::path temp_dir(const std::string& name) { return proclod::test::fresh_temp_dir("render", name); }

// sRGB encoding as IEC 61966-2-1 gives it, independent of the renderer's.
int to_srgb8(double linear) {
    linear = std::clamp(linear, 0.0, 1.0);
    const double s = linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
    return int(std::lround(s * 255));
}

TriMesh quad(glm::vec3 lo, glm::vec3 hi, float z) {
    TriMesh q;
    q.positions = {{lo.x, lo.y, z}, {hi.x, lo.y, z}, {hi.x, hi.y, z}, {lo.x, hi.y, z}};
    q.normals.assign(4, glm::vec3(0, 0, 1));
    q.indices = {0, 1, 2, 0, 2, 3};
    return q;
}

// Axis-aligned box lo..hi with a normal per face (24 vertices).
TriMesh box(glm::vec3 lo, glm::vec3 hi) {
    TriMesh m;
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side) {
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            glm::vec3 n(0.0f);
            n[axis] = side ? 1.0f : -1.0f;
            const auto base = std::uint32_t(m.positions.size());
            for (int k = 0; k < 4; ++k) {
                glm::vec3 p;
                p[axis] = side ? hi[axis] : lo[axis];
                p[u] = (k == 1 || k == 2) ? hi[u] : lo[u];
                p[v] = (k >= 2) ? hi[v] : lo[v];
                m.positions.push_back(p);
                m.normals.push_back(n);
            }
            m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
        }
    return m;
}

// A disc of radius r in the z = 0 plane, facing +z: a fan of n triangles.
TriMesh disc(float r, int n) {
    TriMesh m;
    m.positions.push_back({0, 0, 0});
    for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * i / n;
        m.positions.push_back({float(r * std::cos(a)), float(r * std::sin(a)), 0.0f});
    }
    m.normals.assign(m.positions.size(), glm::vec3(0, 0, 1));
    for (int i = 0; i < n; ++i)
        m.indices.insert(m.indices.end(), {0u, std::uint32_t(1 + i), std::uint32_t(1 + (i + 1) % n)});
    return m;
}

Material colored(float r, float g, float b, float a = 1.0f) {
    Material m;
    m.color = {r, g, b, a};
    return m;
}

// A model of one leaf per mesh, each with its own material.
Model model_of(std::vector<TriMesh> meshes, std::vector<Material> materials) {
    Model m;
    m.names = {"Shape"};
    m.tag_sets = {{0}};
    m.meshes = std::move(meshes);
    m.materials = std::move(materials);
    for (std::size_t i = 0; i < m.meshes.size(); ++i) {
        Leaf l;
        l.mesh = std::int32_t(i);
        l.material = std::uint32_t(std::min(i, m.materials.size() - 1));
        m.leaves.push_back(l);
    }
    return m;
}

Camera front_camera(int w, int h, double z = 10.0) {
    Camera c;
    c.position = {0, 0, z};
    c.look_at = {0, 0, 0};
    c.width = w;
    c.height = h;
    return c;
}

RenderOptions ortho(double half_height) {
    RenderOptions o;
    o.projection = Projection::Orthographic;
    o.ortho_half_height = half_height;
    return o;
}

Lighting flat_light() {
    Lighting l;
    l.ambient = 1.0f;
    l.diffuse = 0.0f;
    return l;
}

glm::ivec3 rgb(const Image& im, int x, int y) {
    const std::uint8_t* p = im.at(x, y);
    return {p[0], p[1], p[2]};
}

void expect_near_rgb(glm::ivec3 got, glm::ivec3 want, int tol, const std::string& what) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], tol) << what << " channel " << k;
}

// ---------------------------------------------------------------- context

TEST(RenderContext, CreatesHeadlessContext) {
    REQUIRE_CONTEXT();
    EXPECT_NE(ctx->description().find("OpenGL"), std::string::npos) << ctx->description();
    EXPECT_GE(ctx->max_size(), 4096);
}

TEST(RenderContext, ImpossibleVersionIsAnErrorNotACrash) {
    GlContextOptions o;
    o.gl_major = 9;
    o.gl_minor = 9;
    std::string error;
    EXPECT_EQ(GlContext::create(&error, o), nullptr);
    EXPECT_NE(error.find("eglCreateContext"), std::string::npos) << error;
    EXPECT_NE(error.find("EGL_BAD"), std::string::npos) << error;
    EXPECT_NE(error.find("9.9"), std::string::npos) << error;
}

TEST(RenderContext, ContextsCoexistAndAreReusable) {
    REQUIRE_CONTEXT();
    const Model m = model_of({box({-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f})}, {colored(0.8f, 0.3f, 0.2f)});
    Diagnostics diags;
    const Image a = render_model(*ctx, m, front_camera(64, 48), RenderOptions{}, diags);
    {
        std::string error;
        auto other = GlContext::create(&error);
        ASSERT_TRUE(other) << error;
        const Image b = render_model(*other, m, front_camera(64, 48), RenderOptions{}, diags);
        EXPECT_EQ(a.rgba, b.rgba);
    }  // destroying the second context leaves the first usable
    const Image c = render_model(*ctx, m, front_camera(64, 48), RenderOptions{}, diags);
    EXPECT_EQ(a.rgba, c.rgba);
    EXPECT_FALSE(diags.has_errors());
}

TEST(RenderContext, SuccessiveRendersMayComeFromOtherThreads) {
    REQUIRE_CONTEXT();
    const Model m = model_of({box({-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f})}, {colored(0.8f, 0.3f, 0.2f)});
    Diagnostics diags;
    const Image here = render_model(*ctx, m, front_camera(32, 32), RenderOptions{}, diags);
    Image there;
    std::thread([&] { there = render_model(*ctx, m, front_camera(32, 32), RenderOptions{}, diags); }).join();
    EXPECT_FALSE(diags.has_errors());
    EXPECT_EQ(here.rgba, there.rgba);
}

// ---------------------------------------------------------------- geometry

// A unit cube seen front-on, orthographic, 2 m high view in 200 px: its
// front face covers pixels 50..149 both ways.
TEST(RenderModel, OrthoCubeFillsItsRectangleInTheLambertColour) {
    REQUIRE_CONTEXT();
    const Model m = model_of({box({-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f})}, {colored(0.5f, 0.2f, 0.1f)});
    RenderOptions o = ortho(1.0);
    o.background = {0, 0, 0, 0};
    Diagnostics diags;
    const Image im = render_model(*ctx, m, front_camera(200, 200), o, diags);
    ASSERT_EQ(im.width, 200);
    ASSERT_EQ(im.height, 200);
    int min_x = 200, max_x = -1, min_y = 200, max_y = -1;
    for (int y = 0; y < 200; ++y)
        for (int x = 0; x < 200; ++x)
            if (im.at(x, y)[3] >= 128) {
                min_x = std::min(min_x, x), max_x = std::max(max_x, x);
                min_y = std::min(min_y, y), max_y = std::max(max_y, y);
            }
    EXPECT_NEAR(min_x, 50, 1);
    EXPECT_NEAR(max_x, 149, 1);
    EXPECT_NEAR(min_y, 50, 1);
    EXPECT_NEAR(max_y, 149, 1);
    // Default light towards (0.4, 0.8, 0.6) / |.|: the +z face gets
    // 0.3 + 0.7 * 0.6 / sqrt(1.16) = 0.689960 of its base colour.
    const double light = 0.3 + 0.7 * 0.6 / std::sqrt(1.16);
    const glm::ivec3 want(to_srgb8(0.5 * light), to_srgb8(0.2 * light), to_srgb8(0.1 * light));
    // By hand: 0.5 * 0.68996 = 0.34498 -> 1.055 * 0.34498^(1/2.4) - 0.055 = 0.6221 -> 159;
    // 0.13799 -> 0.4072 -> 104; 0.068996 -> 0.2913 -> 74.
    EXPECT_EQ(want, glm::ivec3(159, 104, 74));
    for (const glm::ivec2 p : {glm::ivec2(100, 100), glm::ivec2(52, 52), glm::ivec2(147, 60)})
        expect_near_rgb(rgb(im, p.x, p.y), want, 1, "face pixel");
    EXPECT_EQ(im.at(100, 100)[3], 255);
    EXPECT_EQ(im.at(10, 10)[3], 0);
}

// A small quad around P = (1, 0.5, 0) seen from (0, 0, 5), fov_y 60, 400x300:
// x_ndc = 1 / (5 tan 30° * 4/3) = 0.259808, y_ndc = 0.5 / (5 tan 30°) = 0.173205,
// so P is at pixel (400 (1 + x_ndc) / 2, 300 (1 - y_ndc) / 2) = (251.96, 124.02).
TEST(RenderModel, PerspectivePutsAPointAtItsPixel) {
    REQUIRE_CONTEXT();
    const Model m = model_of({quad({0.95f, 0.45f, 0}, {1.05f, 0.55f, 0}, 0.0f)}, {colored(1, 1, 1)});
    Camera cam = front_camera(400, 300, 5.0);
    cam.fov_y = 60.0;
    RenderOptions o;
    o.background = {0, 0, 0, 0};
    Diagnostics diags;
    const Image im = render_model(*ctx, m, cam, o, diags);
    ASSERT_FALSE(im.empty());
    double sx = 0, sy = 0, sw = 0;
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x) {
            const double a = im.at(x, y)[3];
            sx += a * (x + 0.5), sy += a * (y + 0.5), sw += a;
        }
    ASSERT_GT(sw, 0);
    EXPECT_NEAR(sx / sw, 251.96, 0.3);
    EXPECT_NEAR(sy / sw, 124.02, 0.3);
}

// Two faces 5 cm apart 2 km away, with geometry 1 m from the eye as well:
// the depth buffer must still tell them apart (reversed float z).
TEST(RenderModel, DepthResolvesCentimetresAtTwoKilometres) {
    REQUIRE_CONTEXT();
    // The far face is drawn first, so equal depths would show it.
    const Model m = model_of({quad({-20, -20, 0}, {20, 20, 0}, -0.05f), quad({-20, -20, 0}, {20, 20, 0}, 0.0f),
                              quad({5.0f, 5.0f, 0}, {5.1f, 5.1f, 0}, 1999.0f)},  // out of view, 1 m away
                             {colored(0, 1, 0), colored(1, 0, 0), colored(0, 0, 1)});
    Camera cam = front_camera(64, 64, 2000.0);
    cam.fov_y = 0.5;
    RenderOptions o;
    o.lighting = flat_light();
    Diagnostics diags;
    const Image im = render_model(*ctx, m, cam, o, diags);
    ASSERT_FALSE(im.empty());
    int red = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) red += rgb(im, x, y) == glm::ivec3(255, 0, 0);
    EXPECT_EQ(red, 64 * 64);
}

TEST(RenderModel, InstancesDrawEachLeafWithItsTransform) {
    REQUIRE_CONTEXT();
    Model m = model_of({quad({-0.1f, -0.1f, 0}, {0.1f, 0.1f, 0}, 0.0f)}, {colored(1, 1, 1)});
    m.leaves.clear();
    for (int i = 0; i < 3; ++i) {
        Leaf l;
        l.mesh = 0;
        l.transform = glm::translate(glm::mat4(1.0f), glm::vec3(-0.5f + 0.5f * float(i), 0.0f, 0.0f));
        m.leaves.push_back(l);
    }
    RenderOptions o = ortho(1.0);
    o.background = {0, 0, 0, 0};
    Diagnostics diags;
    const Image im = render_model(*ctx, m, front_camera(200, 200), o, diags);
    ASSERT_FALSE(im.empty());
    for (int x : {50, 100, 150}) EXPECT_EQ(im.at(x, 100)[3], 255) << x;  // the three centres
    for (int x : {75, 125}) EXPECT_EQ(im.at(x, 100)[3], 0) << x;         // the gaps
}

// Leaves outside the view are culled before drawing; one straddling its
// edge, or surrounding the eye, must still be drawn.
TEST(RenderModel, CullingKeepsWhatReachesIntoTheView) {
    REQUIRE_CONTEXT();
    Model m = model_of({quad({-0.5f, -0.5f, 0}, {0.5f, 0.5f, 0}, 0.0f)}, {colored(1, 0, 0)});
    m.leaves[0].transform = glm::translate(glm::mat4(1.0f), glm::vec3(-1.0f, 0.0f, 0.0f));  // half outside, left
    m.leaves.push_back(m.leaves[0]);
    m.leaves.back().transform = glm::translate(glm::mat4(1.0f), glm::vec3(-5.0f, 0.0f, 0.0f));  // outside
    RenderOptions o = ortho(1.0);
    o.lighting = flat_light();
    Diagnostics diags;
    const Image im = render_model(*ctx, m, front_camera(100, 100), o, diags);
    ASSERT_FALSE(im.empty());
    expect_near_rgb(rgb(im, 10, 50), {255, 0, 0}, 0, "the quad's visible half");
    expect_near_rgb(rgb(im, 60, 50), {200, 210, 220}, 0, "background");

    // Perspective: a box around the eye is seen from inside.
    m.meshes.push_back(box({-50, -50, -50}, {50, 50, 50}));
    m.materials.push_back(colored(0, 0, 1));
    Leaf around;
    around.mesh = 1;
    around.material = 1;
    m.leaves.push_back(around);
    o.projection = Projection::Perspective;
    const Image p = render_model(*ctx, m, front_camera(100, 100), o, diags);
    ASSERT_FALSE(p.empty());
    expect_near_rgb(rgb(p, 90, 50), {0, 0, 255}, 0, "the box around the eye");
    EXPECT_FALSE(diags.has_errors());
}

TEST(RenderModel, TranslucentMaterialsBlendOverOpaqueOnes) {
    REQUIRE_CONTEXT();
    const Model m = model_of({quad({-1, -1, 0}, {1, 1, 0}, 0.5f), quad({-1, -1, 0}, {1, 1, 0}, 0.0f)},
                             {colored(1, 0, 0, 0.5f), colored(1, 1, 1)});
    RenderOptions o = ortho(2.0);
    o.lighting = flat_light();
    Diagnostics diags;
    const Image im = render_model(*ctx, m, front_camera(100, 100), o, diags);
    ASSERT_FALSE(im.empty());
    // Blending is of sRGB-encoded colours: half red over white.
    expect_near_rgb(rgb(im, 50, 50), {255, 128, 128}, 2, "blended");
}

TEST(RenderModel, EmptyModelGivesTheBackgroundAndBadSizesAnError) {
    REQUIRE_CONTEXT();
    Diagnostics diags;
    const Image im = render_model(*ctx, Model{}, front_camera(32, 16), RenderOptions{}, diags);
    ASSERT_EQ(im.width, 32);
    expect_near_rgb(rgb(im, 5, 5), {200, 210, 220}, 0, "background");
    EXPECT_EQ(im.at(5, 5)[3], 255);
    EXPECT_FALSE(diags.has_errors());
    RenderOptions o;
    o.width = ctx->max_size() + 1;
    EXPECT_TRUE(render_model(*ctx, Model{}, front_camera(32, 16), o, diags).empty());
    EXPECT_TRUE(diags.has_errors());
}

TEST(RenderModel, MeshWithBadIndicesIsSkippedWithAWarning) {
    REQUIRE_CONTEXT();
    TriMesh bad = quad({-1, -1, 0}, {1, 1, 0}, 0.0f);
    bad.indices[2] = 99;
    const Model m = model_of({bad}, {colored(1, 0, 0)});
    Diagnostics diags;
    const Image im = render_model(*ctx, m, front_camera(32, 32), ortho(2.0), diags);
    ASSERT_FALSE(im.empty());
    EXPECT_EQ(diags.warning_count(), 1);
    expect_near_rgb(rgb(im, 16, 16), {200, 210, 220}, 0, "nothing drawn");
}

// ---------------------------------------------------------------- colour modes

TEST(RenderColorBy, LodColoursAreTheDocumentedOnes) {
    EXPECT_EQ(lod_color(Leaf::LodKind::None, -1), glm::u8vec3(200, 200, 200));
    EXPECT_EQ(lod_color(Leaf::LodKind::Full, 100), glm::u8vec3(40, 180, 60));
    EXPECT_EQ(lod_color(Leaf::LodKind::Reduced, 100), glm::u8vec3(250, 220, 40));
    EXPECT_EQ(lod_color(Leaf::LodKind::Reduced, 0), glm::u8vec3(220, 40, 30));
    EXPECT_EQ(lod_color(Leaf::LodKind::Reduced, 50), glm::u8vec3(235, 130, 35));
    EXPECT_EQ(lod_color(Leaf::LodKind::Impostor, 5), glm::u8vec3(50, 90, 220));
}

TEST(RenderColorBy, LodShowsEachLeafsForm) {
    REQUIRE_CONTEXT();
    // Four quads side by side: none, full, reduced (keep 40), impostor.
    Model m = model_of({quad({-0.2f, -0.2f, 0}, {0.2f, 0.2f, 0}, 0.0f)}, {colored(1, 1, 1)});
    m.leaves.clear();
    const Leaf::LodKind kinds[] = {Leaf::LodKind::None, Leaf::LodKind::Full, Leaf::LodKind::Reduced,
                                   Leaf::LodKind::Impostor};
    for (int i = 0; i < 4; ++i) {
        Leaf l;
        l.mesh = 0;
        l.lod_kind = kinds[i];
        l.keep = 40.0f;
        l.transform = glm::translate(glm::mat4(1.0f), glm::vec3(-1.5f + float(i), 0.0f, 0.0f));
        m.leaves.push_back(l);
    }
    RenderOptions o = ortho(1.0);
    o.color_by = ColorBy::Lod;
    o.lighting = flat_light();
    Diagnostics diags;
    const Image im = render_model(*ctx, m, front_camera(400, 200), o, diags);
    ASSERT_FALSE(im.empty());
    for (int i = 0; i < 4; ++i)
        expect_near_rgb(rgb(im, 50 + 100 * i, 100), glm::ivec3(lod_color(kinds[i], 40.0f)), 1,
                        "leaf " + std::to_string(i));
}

TEST(RenderColorBy, TagsGiveAStableColourPerRule) {
    EXPECT_EQ(tag_color("Window"), tag_color(std::string("Window")));
    EXPECT_NE(tag_color("Window"), tag_color("Door"));
    // Stable across runs and builds: FNV-1a of the name, not std::hash.
    EXPECT_EQ(tag_color("Window"), tag_color("Window"));
    const glm::u8vec3 c = tag_color("Facade");
    EXPECT_EQ(std::max({c.r, c.g, c.b}), 230);  // value 0.9
    REQUIRE_CONTEXT();
    Model m = model_of({quad({-0.4f, -0.4f, 0}, {0.4f, 0.4f, 0}, 0.0f)}, {colored(1, 1, 1)});
    m.names = {"Window", "Door"};
    m.leaves.clear();
    for (std::uint32_t i = 0; i < 2; ++i) {
        Leaf l;
        l.mesh = 0;
        l.rule = i;
        l.transform = glm::translate(glm::mat4(1.0f), glm::vec3(-0.5f + float(i), 0.0f, 0.0f));
        m.leaves.push_back(l);
    }
    RenderOptions o = ortho(0.5);
    o.color_by = ColorBy::Tags;
    o.lighting = flat_light();
    Diagnostics diags;
    const Image im = render_model(*ctx, m, front_camera(200, 100), o, diags);
    ASSERT_FALSE(im.empty());
    expect_near_rgb(rgb(im, 50, 50), glm::ivec3(tag_color("Window")), 1, "Window");
    expect_near_rgb(rgb(im, 150, 50), glm::ivec3(tag_color("Door")), 1, "Door");
}

TEST(RenderWireframe, AddsDarkLinesAlongEdges) {
    REQUIRE_CONTEXT();
    const Model m = model_of({box({-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f})}, {colored(0.9f, 0.9f, 0.9f)});
    RenderOptions o = ortho(1.0);
    Diagnostics diags;
    const auto dark_count = [&](const Image& im, int x0, int x1, int y0, int y1) {
        int n = 0;
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) n += rgb(im, x, y).r < 160;  // face ~207, sky 200
        return n;
    };
    const Image plain = render_model(*ctx, m, front_camera(200, 200), o, diags);
    o.wireframe = true;
    const Image wired = render_model(*ctx, m, front_camera(200, 200), o, diags);
    ASSERT_FALSE(plain.empty());
    ASSERT_FALSE(wired.empty());
    EXPECT_EQ(dark_count(plain, 0, 199, 0, 199), 0);
    // Every row of the left and right edges (x = 50, 149) has a dark pixel
    // (a line on a pixel boundary is shared by two pixels when antialiased).
    for (int y = 55; y < 145; y += 10) {
        EXPECT_GT(dark_count(wired, 48, 52, y, y), 0) << "left edge, row " << y;
        EXPECT_GT(dark_count(wired, 147, 151, y, y), 0) << "right edge, row " << y;
    }
    // The face's diagonal is an edge too, and most of the face stays light.
    EXPECT_GT(dark_count(wired, 60, 140, 60, 140), 60);
    EXPECT_LT(dark_count(wired, 60, 140, 60, 140), 81 * 81 / 10);
}

// ---------------------------------------------------------------- textures

// A 4x4 texture: top-left quadrant red, top-right green, bottom-left blue,
// bottom-right transparent (rows from the top, as in the file).
Image quadrant_texture() {
    Image t;
    t.width = t.height = 4;
    t.rgba.resize(64);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) {
            std::uint8_t* p = t.at(x, y);
            const int q = (y >= 2) * 2 + (x >= 2);
            const std::uint8_t c[4][4] = {{255, 0, 0, 255}, {0, 255, 0, 255}, {0, 0, 255, 255}, {90, 90, 90, 0}};
            std::copy(c[q], c[q] + 4, p);
        }
    return t;
}

// glTF convention: uv (0, 0) is the top-left of the image.
TEST(RenderTexture, AlphaMaskQuadShowsItsTextureAndDiscardsBelowHalf) {
    REQUIRE_CONTEXT();
    const fs::path dir = temp_dir("texture");
    Diagnostics diags;
    ASSERT_TRUE(write_png(quadrant_texture(), (dir / "q.png").string(), diags));
    TriMesh q = quad({-1, -1, 0}, {1, 1, 0}, 0.0f);  // corners: bottom-left, bottom-right, top-right, top-left
    q.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    Material mat;
    mat.texture_file = (dir / "q.png").string();
    mat.alpha_mask = true;
    const Model m = model_of({q}, {mat});
    RenderOptions o = ortho(1.0);
    o.lighting = flat_light();
    o.background = {0, 0, 0, 0};
    const Image im = render_model(*ctx, m, front_camera(100, 100), o, diags);
    ASSERT_FALSE(im.empty());
    expect_near_rgb(rgb(im, 25, 25), {255, 0, 0}, 1, "top-left");
    expect_near_rgb(rgb(im, 75, 25), {0, 255, 0}, 1, "top-right");
    expect_near_rgb(rgb(im, 25, 75), {0, 0, 255}, 1, "bottom-left");
    EXPECT_EQ(im.at(25, 25)[3], 255);
    EXPECT_EQ(im.at(75, 75)[3], 0) << "alpha < 0.5 is discarded";
    EXPECT_FALSE(diags.has_errors());
    EXPECT_EQ(diags.warning_count(), 0);
}

TEST(RenderTexture, UnreadableTextureIsAWarningAndDrawsUntextured) {
    REQUIRE_CONTEXT();
    const fs::path dir = temp_dir("bad_texture");
    std::ofstream(dir / "bad.png") << "not a png";
    TriMesh q = quad({-1, -1, 0}, {1, 1, 0}, 0.0f);
    q.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    Material mat = colored(0.0f, 1.0f, 0.0f);
    mat.texture_file = (dir / "bad.png").string();
    const Model m = model_of({q}, {mat});
    RenderOptions o = ortho(1.0);
    o.lighting = flat_light();
    Diagnostics diags;
    const Image im = render_model(*ctx, m, front_camera(20, 20), o, diags);
    ASSERT_FALSE(im.empty());
    expect_near_rgb(rgb(im, 10, 10), {0, 255, 0}, 0, "material colour");
    EXPECT_EQ(diags.warning_count(), 1);
    EXPECT_FALSE(diags.has_errors());
}

// ---------------------------------------------------------------- impostors

double coverage(const Image& im) {
    double sum = 0;
    for (std::size_t i = 3; i < im.rgba.size(); i += 4) sum += im.rgba[i];
    return sum / (255.0 * im.width * im.height);
}

TEST(ImpostorBake, DiscCoversItsAreaAndFillsTheImageEdgeToEdge) {
    REQUIRE_CONTEXT();
    const TriMesh d = disc(1.0f, 256);
    Diagnostics diags;
    const Image im = bake_impostor(*ctx, std::span(&d, 1), std::span<const Material>(), ImpostorOptions{}, diags);
    ASSERT_EQ(im.width, 256);
    ASSERT_EQ(im.height, 256);
    EXPECT_NEAR(coverage(im), M_PI / 4, 0.02 * M_PI / 4);
    // The disc touches the box on all four sides, the corners stay empty.
    for (const glm::ivec2 p : {glm::ivec2(128, 0), glm::ivec2(128, 255), glm::ivec2(0, 128), glm::ivec2(255, 128)})
        EXPECT_GT(im.at(p.x, p.y)[3], 0) << p.x << "," << p.y;
    EXPECT_EQ(im.at(0, 0)[3], 0);
    EXPECT_EQ(im.at(255, 255)[3], 0);
    // Antialiased: the rim has partly covered texels; without, none.
    const auto partial = [](const Image& i) {
        int n = 0;
        for (std::size_t k = 3; k < i.rgba.size(); k += 4) n += i.rgba[k] > 0 && i.rgba[k] < 255;
        return n;
    };
    EXPECT_GT(partial(im), 256);
    ImpostorOptions aliased;
    aliased.samples = 1;
    EXPECT_EQ(partial(bake_impostor(*ctx, std::span(&d, 1), std::span<const Material>(), aliased, diags)), 0);
}

TEST(ImpostorBake, LShapeCoverageAndBledColours) {
    REQUIRE_CONTEXT();
    // An L of three unit squares in a 2 x 2 box: 3/4 covered.
    TriMesh l;
    for (const glm::vec2 o : {glm::vec2(0, 0), glm::vec2(1, 0), glm::vec2(0, 1)}) {
        const TriMesh q = quad({o.x, o.y, 0}, {o.x + 1, o.y + 1, 0}, 0.0f);
        const auto base = std::uint32_t(l.positions.size());
        l.positions.insert(l.positions.end(), q.positions.begin(), q.positions.end());
        l.normals.insert(l.normals.end(), q.normals.begin(), q.normals.end());
        for (std::uint32_t i : q.indices) l.indices.push_back(base + i);
    }
    const Material green = colored(0.1f, 0.6f, 0.2f);
    ImpostorOptions opt;
    opt.size = 128;
    Diagnostics diags;
    const Image im = bake_impostor(*ctx, std::span(&l, 1), std::span(&green, 1), opt, diags);
    ASSERT_EQ(im.width, 128);
    EXPECT_NEAR(coverage(im), 0.75, 0.02 * 0.75);
    // Transparent texels carry the shape's colour, not black.
    const glm::ivec3 inside = rgb(im, 10, 10);
    int transparent = 0;
    for (int y = 0; y < 128; ++y)
        for (int x = 0; x < 128; ++x)
            if (im.at(x, y)[3] == 0) {
                ++transparent;
                expect_near_rgb(rgb(im, x, y), inside, 3, "bled texel");
                if (HasFailure()) return;
            }
    EXPECT_GT(transparent, 128 * 128 / 5);
}

// An asymmetric asset, a white square with a red mark at its top-right
// (+x, +y) corner: the mark must be where the impostor quad's uvs put it.
TEST(ImpostorBake, OrientationMatchesTheImpostorQuadUvs) {
    REQUIRE_CONTEXT();
    const std::vector<TriMesh> parts = {quad({-1, -1, 0}, {1, 1, 0}, 0.0f), quad({0.5f, 0.5f, 0}, {1, 1, 0}, 0.01f)};
    const std::vector<Material> mats = {colored(1, 1, 1), colored(1, 0, 0)};
    ImpostorOptions opt;
    opt.size = 64;
    opt.lighting = flat_light();
    Diagnostics diags;
    const Image im = bake_impostor(*ctx, parts, mats, opt, diags);
    ASSERT_EQ(im.width, 64);
    // The image is upright (row 0 the top): the quad (LodScene::impostor_quad)
    // has uv (0, 0) at (min.x, max.y) and (1, 1) at (max.x, min.y); in glTF,
    // uv (u, v) is texel (u W, v H) from the top-left. The mark at the
    // top-right corner, uv (0.875, 0.125), is texel (56, 8).
    expect_near_rgb(rgb(im, 56, 8), {255, 0, 0}, 1, "mark");
    expect_near_rgb(rgb(im, 8, 8), {255, 255, 255}, 1, "min.x, max.y");
    expect_near_rgb(rgb(im, 56, 56), {255, 255, 255}, 1, "max.x, min.y");

    // End to end: the quad with the baked image, rendered front-on, shows
    // the mark at the top-right, as the asset itself.
    const fs::path dir = temp_dir("orientation");
    ASSERT_TRUE(write_png(im, (dir / "imp.png").string(), diags));
    TriMesh q = quad({-1, -1, 0}, {1, 1, 0}, 0.01f);
    q.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};  // as LodScene's front_quad
    Material mat;
    mat.texture_file = (dir / "imp.png").string();
    mat.alpha_mask = true;
    RenderOptions o = ortho(1.0);
    o.lighting = flat_light();
    const Image shown = render_model(*ctx, model_of({q}, {mat}), front_camera(100, 100), o, diags);
    const Image asset = render_model(*ctx, model_of(parts, mats), front_camera(100, 100), o, diags);
    ASSERT_FALSE(shown.empty());
    expect_near_rgb(rgb(shown, 88, 12), {255, 0, 0}, 2, "mark seen on the quad");
    expect_near_rgb(rgb(shown, 12, 12), {255, 255, 255}, 2, "top-left seen on the quad");
    expect_near_rgb(rgb(shown, 88, 88), {255, 255, 255}, 2, "bottom-right seen on the quad");
    expect_near_rgb(rgb(asset, 88, 12), {255, 0, 0}, 0, "mark on the asset");
    EXPECT_FALSE(diags.has_errors());
}

TEST(ImpostorBake, EmptyAssetIsAnError) {
    REQUIRE_CONTEXT();
    Diagnostics diags;
    EXPECT_TRUE(bake_impostor(*ctx, {}, {}, ImpostorOptions{}, diags).empty());
    EXPECT_TRUE(diags.has_errors());
}

TEST(ImpostorBake, BleedFillsFromTheNearestCoveredTexel) {
    Image im;
    im.width = 9;
    im.height = 3;
    im.rgba.assign(9 * 3 * 4, 0);
    std::copy_n(std::array<std::uint8_t, 4>{255, 0, 0, 255}.data(), 4, im.at(0, 1));
    std::copy_n(std::array<std::uint8_t, 4>{0, 0, 255, 128}.data(), 4, im.at(8, 1));
    bleed_colors(im);
    for (int y = 0; y < 3; ++y) {
        for (int x = 0; x < 4; ++x) EXPECT_EQ(rgb(im, x, y), glm::ivec3(255, 0, 0)) << x << "," << y;
        for (int x = 5; x < 9; ++x) EXPECT_EQ(rgb(im, x, y), glm::ivec3(0, 0, 255)) << x << "," << y;
    }
    EXPECT_EQ(im.at(4, 0)[3], 0);  // alpha untouched
    EXPECT_EQ(im.at(8, 1)[3], 128);
}

TEST(ImpostorBake, BakeImpostorsWritesTheFilesLodSceneNames) {
    REQUIRE_CONTEXT();
    Model m = model_of({disc(1.0f, 32), quad({-1, -1, 0}, {1, 1, 0}, 0.0f)}, {colored(1, 0, 0)});
    m.assets = {"disc.obj", "plain.obj"};
    m.asset_hashes = {0xabcdef0123456789ull, 0x42};
    m.leaves[0].asset = 0;
    m.leaves[0].lod_group = 0;
    m.leaves[1].asset = 1;  // no InsertLoD: never an impostor, not baked
    const fs::path dir = temp_dir("bake_all") / "impostors";
    Diagnostics diags;
    ImpostorOptions opt;
    opt.size = 32;
    EXPECT_EQ(bake_impostors(*ctx, m, dir.string(), opt, diags), 1);
    std::string error;
    const Image im = read_png((dir / "abcdef0123456789-2.png").string(), &error);
    EXPECT_EQ(im.width, 32) << error;
    EXPECT_FALSE(fs::exists(dir / "0000000000000042-2.png"));
    EXPECT_EQ(bake_impostors(*ctx, m, dir.string(), opt, diags), 0);  // kept
    EXPECT_EQ(bake_impostors(*ctx, m, dir.string(), opt, diags, true), 1);
    EXPECT_FALSE(diags.has_errors());

    // What is not a readable PNG at the name (a FIFO, garbage) is not a baked
    // image: said, and baked over, without waiting on the FIFO.
    const fs::path image = dir / "abcdef0123456789-2.png";
    for (const bool fifo : {true, false}) {
        fs::remove(image);
        if (fifo) ASSERT_EQ(::mkfifo(image.c_str(), 0600), 0);
        else std::ofstream(image) << "not a png";
        Diagnostics d;
        EXPECT_EQ(bake_impostors(*ctx, m, dir.string(), opt, d), 1) << fifo;
        EXPECT_EQ(d.warning_count(), 1) << fifo;
        EXPECT_FALSE(d.has_errors());
        EXPECT_EQ(read_png(image.string(), &error).width, 32) << error;
    }
}

// ---------------------------------------------------------------- PNG

Image random_image(int w, int h, unsigned seed) {
    std::mt19937 rng(seed);
    Image im;
    im.width = w;
    im.height = h;
    im.rgba.resize(std::size_t(w) * std::size_t(h) * 4);
    for (auto& b : im.rgba) b = std::uint8_t(rng());
    return im;
}

TEST(PngIo, WriteReadRoundTripIsByteExact) {
    const fs::path dir = temp_dir("png");
    const Image im = random_image(37, 23, 7);
    Diagnostics diags;
    ASSERT_TRUE(write_png(im, (dir / "a.png").string(), diags));
    std::string error;
    const Image back = read_png((dir / "a.png").string(), &error);
    ASSERT_FALSE(back.empty()) << error;
    EXPECT_EQ(back.width, 37);
    EXPECT_EQ(back.height, 23);
    EXPECT_EQ(back.rgba, im.rgba);
    // Atomic write: nothing but the file is left in the folder.
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

// CRC-32 (ISO-HDLC), to forge a PNG chunk with a valid checksum.
std::uint32_t crc32(const std::string& bytes) {
    std::uint32_t c = 0xffffffffu;
    for (unsigned char b : bytes) {
        c ^= b;
        for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return ~c;
}

TEST(PngIo, CorruptOrHugeFilesAreErrors) {
    const std::string good = encode_png(random_image(8, 8, 1));
    ASSERT_GT(good.size(), 60u);
    std::string error;
    EXPECT_TRUE(decode_png(good.substr(0, good.size() / 2), &error).empty());
    EXPECT_FALSE(error.empty());
    std::string flipped = good;
    flipped[good.size() - 20] ^= 0x55;  // inside IDAT: its CRC no longer matches
    error.clear();
    EXPECT_TRUE(decode_png(flipped, &error).empty());
    EXPECT_FALSE(error.empty());
    error.clear();
    EXPECT_TRUE(decode_png("GIF89a and so on", &error).empty());
    EXPECT_FALSE(error.empty());
    // A valid header claiming 20000 x 8 pixels is refused before decoding.
    std::string wide = good;
    const std::uint32_t w = 20000;
    for (int k = 0; k < 4; ++k) wide[16 + k] = char(w >> (24 - 8 * k));
    const std::uint32_t crc = crc32(wide.substr(12, 17));
    for (int k = 0; k < 4; ++k) wide[29 + k] = char(crc >> (24 - 8 * k));
    error.clear();
    EXPECT_TRUE(decode_png(wide, &error).empty());
    EXPECT_FALSE(error.empty());
    error.clear();
    EXPECT_TRUE(read_png("/nonexistent/x.png", &error).empty());
    EXPECT_NE(error.find("/nonexistent/x.png"), std::string::npos) << error;
}

// An impostor image or texture is read only if it is a regular file: a FIFO
// in its place (render hung on one in the cache) or a device is refused at
// once, and a huge sparse file without being read.
TEST(PngIo, OnlyRegularFilesAreRead) {
    const fs::path dir = temp_dir("png_kinds");
    const std::string pipe = (dir / "abcdef0123456789-2.png").string();
    ASSERT_EQ(::mkfifo(pipe.c_str(), 0600), 0);
    std::string error;
    auto result = std::async(std::launch::async, [&] { return read_png(pipe, &error); });
    if (result.wait_for(std::chrono::seconds(5)) != std::future_status::ready) {
        const int fd = ::open(pipe.c_str(), O_WRONLY | O_NONBLOCK);
        if (fd >= 0) ::close(fd);
        ADD_FAILURE() << "read_png blocked on a FIFO";
    }
    EXPECT_TRUE(result.get().empty());
    EXPECT_NE(error.find("is a named pipe (FIFO), not a regular file"), std::string::npos) << error;
    error.clear();
    EXPECT_TRUE(read_png("/dev/zero", &error).empty());
    EXPECT_NE(error.find("is a device"), std::string::npos) << error;
    const std::string sparse = (dir / "big.png").string();
    const int fd = ::open(sparse.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::ftruncate(fd, off_t(30) << 30), 0);
    ::close(fd);
    error.clear();
    EXPECT_TRUE(read_png(sparse, &error).empty());
    EXPECT_NE(error.find("larger than 256 MiB"), std::string::npos) << error;
    fs::remove_all(dir);
}

TEST(PngIo, WritingAnEmptyImageIsAnError) {
    Diagnostics diags;
    EXPECT_FALSE(write_png(Image{}, (temp_dir("png_empty") / "e.png").string(), diags));
    EXPECT_TRUE(diags.has_errors());
}

}  // namespace
}  // namespace proclod
