// The camera marker of a picture (render.hpp: CameraMarker, camera_marker_layers,
// RenderOptions::marker), as `proclod render --mark-camera` draws it on the city
// seen from above (the paper's Fig. 7).
#include "proclod/render.hpp"

#include <gtest/gtest.h>

#include <glm/gtx/string_cast.hpp>

#include <cmath>
#include <cstdlib>
#include <string>

namespace proclod {
namespace {

GlContext* context() {
    static std::string error;
    static std::unique_ptr<GlContext> ctx = GlContext::create(&error);
    EXPECT_TRUE(ctx) << error;
    return ctx.get();
}

CameraMarker street_camera() {
    CameraMarker m;
    m.camera.position = vec3(0.0, 1.7, 0.0);
    m.camera.look_at = vec3(10.0, 1.7, 0.0);  // looking east (+x)
    m.camera.fov_y = 60.0;
    m.camera.width = 1920;
    m.camera.height = 1080;
    return m;
}

TEST(CameraMarker, LayersAreFlatAtTheCameraAndSpanItsFieldOfView) {
    CameraMarker m = street_camera();
    const double mpp = 0.5;
    std::vector<Model> layers = camera_marker_layers(m, mpp);
    ASSERT_EQ(layers.size(), 3u);  // no path: wedge fill, outlines, disc and arrow
    EXPECT_LT(layers[0].materials[0].color.a, 1.0f);  // the fill is translucent
    EXPECT_EQ(layers[2].materials[0].color.a, 1.0f);
    const double half = std::atan(std::tan(glm::radians(30.0)) * 1920.0 / 1080.0);  // 45.75 degrees
    double widest = 0.0, furthest = 0.0;
    for (const Model& l : layers) {
        ASSERT_EQ(l.leaves.size(), 1u);
        for (const glm::vec3& p : l.meshes[0].positions) EXPECT_FLOAT_EQ(p.y, 1.7f);
    }
    for (const glm::vec3& p : layers[0].meshes[0].positions) {
        const double r = std::hypot(double(p.x), double(p.z));
        furthest = std::max(furthest, r);
        if (r > 1.0) widest = std::max(widest, std::abs(std::atan2(double(p.z), double(p.x))));
        EXPECT_GE(p.x, -1e-4);  // nothing of the wedge behind the camera
    }
    EXPECT_NEAR(furthest, 90.0 * mpp, 1e-3);
    EXPECT_NEAR(widest, half, 1e-6);

    m.path = {{-30, 1.7, 0}, {-10, 1.7, 0}, {0, 1.7, 0}, {0, 1.7, 40}};
    m.wedge_metres = 120.0;
    layers = camera_marker_layers(m, mpp);
    ASSERT_EQ(layers.size(), 5u);  // path casing and path first
    furthest = 0.0;
    for (const glm::vec3& p : layers[2].meshes[0].positions) furthest = std::max(furthest, double(std::hypot(p.x, p.z)));
    EXPECT_NEAR(furthest, 120.0, 1e-3);
}

// A grey ground 200 m square, and a 30 m tower standing over the camera.
Model ground_and_tower() {
    Model m;
    TriMesh g;
    g.positions = {{-100, 0, -100}, {100, 0, -100}, {100, 0, 100}, {-100, 0, 100}};
    g.normals.assign(4, glm::vec3(0, 1, 0));
    g.indices = {0, 2, 1, 0, 3, 2};
    TriMesh t;
    for (int k = 0; k < 4; ++k) {  // the roof only: all a view from above sees
        const float x = (k == 1 || k == 2) ? 5.0f : -5.0f, z = k >= 2 ? 5.0f : -5.0f;
        t.positions.emplace_back(x, 30.0f, z);
        t.normals.emplace_back(0, 1, 0);
    }
    t.indices = {0, 2, 1, 0, 3, 2};
    m.meshes = {g, t};
    Material grey, roof;
    grey.color = {0.2f, 0.2f, 0.2f, 1.0f};
    roof.color = {0.05f, 0.3f, 0.05f, 1.0f};
    m.materials = {grey, roof};
    Leaf a, b;
    a.mesh = 0;
    b.mesh = 1;
    b.material = 1;
    m.leaves = {a, b};
    return m;
}

glm::ivec3 pixel(const Image& img, int x, int y) {
    const std::size_t i = (std::size_t(y) * std::size_t(img.width) + std::size_t(x)) * 4;
    return {img.rgba[i], img.rgba[i + 1], img.rgba[i + 2]};
}

TEST(CameraMarker, DrawnOverTheModelFromAbove) {
    GlContext* ctx = context();
    if (!ctx) GTEST_FAIL() << "no GL context";
    // Straight down, north up: 200 x 200 px for 100 x 100 m, world (0, 0) in the middle.
    Camera view;
    view.position = vec3(0, 100, 0);
    view.look_at = vec3(0, 0, 0);
    view.up = vec3(0, 0, -1);
    view.width = view.height = 200;
    RenderOptions o;
    o.projection = Projection::Orthographic;
    o.ortho_half_height = 50.0;
    const Model model = ground_and_tower();
    Diagnostics diags;
    const Image plain = render_model(*ctx, model, view, o, diags);
    o.marker = street_camera();
    const Image marked = render_model(*ctx, model, view, o, diags);
    ASSERT_FALSE(plain.empty());
    ASSERT_FALSE(marked.empty());
    EXPECT_EQ(diags.error_count(), 0);
    const auto is_marker = [](glm::ivec3 c) { return c.r > 200 && c.g < 40 && c.b > 160; };
    // The camera's disc is on top of the tower that stands over it, in its own colour.
    EXPECT_FALSE(is_marker(pixel(plain, 100, 100)));
    EXPECT_TRUE(is_marker(pixel(marked, 100, 100))) << glm::to_string(pixel(marked, 100, 100));
    // 25 m ahead (east, +x: columns to the right), inside the 45 m wedge: tinted.
    const glm::ivec3 ahead = pixel(marked, 150, 110), ground = pixel(plain, 150, 110);
    EXPECT_GT(ahead.r, ground.r + 40);
    EXPECT_GT(ahead.b, ground.b + 20);  // 30% of the marker colour over the ground
    EXPECT_LT(ahead.g, ground.g + 5);
    // Behind the camera and off to the side: untouched.
    EXPECT_EQ(pixel(marked, 50, 100), pixel(plain, 50, 100));
    EXPECT_EQ(pixel(marked, 150, 190), pixel(plain, 150, 190));

    // A marked camera behind a perspective eye is left out.
    Camera persp = view;
    persp.position = vec3(0, 10, 60);
    persp.look_at = vec3(0, 5, 100);  // looking away (south): the marked camera is behind
    persp.up = vec3(0, 1, 0);
    RenderOptions p;
    const Image without = render_model(*ctx, model, persp, p, diags);
    p.marker = street_camera();
    const Image with = render_model(*ctx, model, persp, p, diags);
    EXPECT_TRUE(with.rgba == without.rgba);
}

}  // namespace
}  // namespace proclod
