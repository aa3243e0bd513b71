// Pictures of a model: the camera's view and projection fitted to the
// model's bounds, leaf colours for the LoD and tag views, and pixel helpers.
#include "render/gl_internal.hpp"
#include "core/hash.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace proclod {

namespace render {

glm::vec4 linear_color(glm::u8vec3 srgb, float alpha) {
    const auto linear = [](std::uint8_t v) { return proclod::srgb_to_linear(v / 255.0f); };
    return {linear(srgb.r), linear(srgb.g), linear(srgb.b), alpha};
}

void unpremultiply(std::vector<std::uint8_t>& rgba) {
    for (std::size_t i = 0; i + 3 < rgba.size(); i += 4) {
        const unsigned a = rgba[i + 3];
        if (a == 0 || a == 255) continue;
        for (int k = 0; k < 3; ++k) rgba[i + k] = std::uint8_t(std::min(255u, (rgba[i + k] * 255u + a / 2) / a));
    }
}

std::vector<std::uint8_t> box_filter(const std::vector<std::uint8_t>& rgba, int width, int height, int n) {
    std::vector<std::uint8_t> out(std::size_t(width) * std::size_t(height) * 4);
    const std::size_t stride = std::size_t(width) * std::size_t(n) * 4;
    const unsigned count = unsigned(n * n);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            unsigned sum[4] = {0, 0, 0, 0};
            for (int j = 0; j < n; ++j) {
                const std::uint8_t* row = &rgba[std::size_t(y * n + j) * stride + std::size_t(x * n) * 4];
                for (int i = 0; i < n * 4; ++i) sum[i & 3] += row[i];
            }
            std::uint8_t* o = &out[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4];
            for (int k = 0; k < 4; ++k) o[k] = std::uint8_t((sum[k] + count / 2) / count);
        }
    return out;
}

int supersample_factor(int samples, int width, int height, int max_size) {
    int n = std::clamp(int(std::sqrt(double(std::max(samples, 1)))), 1, 4);
    while (n > 1 && (width * n > max_size || height * n > max_size)) --n;
    return n;
}

Image to_image(std::vector<std::uint8_t> pixels, int width, int height, bool flip) {
    Image out;
    out.width = width;
    out.height = height;
    out.rgba = std::move(pixels);
    if (flip) {
        const std::size_t row = std::size_t(width) * 4;
        for (int y = 0; y < height / 2; ++y)
            std::swap_ranges(out.rgba.begin() + std::ptrdiff_t(row * std::size_t(y)),
                             out.rgba.begin() + std::ptrdiff_t(row * std::size_t(y + 1)),
                             out.rgba.begin() + std::ptrdiff_t(row * std::size_t(height - 1 - y)));
    }
    return out;
}

}  // namespace render

namespace {

using render::Instance;

glm::u8vec3 lerp_u8(glm::u8vec3 a, glm::u8vec3 b, float t) {
    const glm::vec3 c = glm::vec3(a) + (glm::vec3(b) - glm::vec3(a)) * t;
    return glm::u8vec3(glm::round(c));
}

glm::u8vec3 hsv_to_rgb(double h, double s, double v) {
    const double h6 = h * 6.0;
    const int sector = int(h6) % 6;
    const double f = h6 - std::floor(h6);
    const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
    const double table[6][3] = {{v, t, p}, {q, v, p}, {p, v, t}, {p, q, v}, {t, p, v}, {v, p, q}};
    const double* c = table[sector];
    return glm::u8vec3(std::uint8_t(std::lround(c[0] * 255)), std::uint8_t(std::lround(c[1] * 255)),
                       std::uint8_t(std::lround(c[2] * 255)));
}

glm::vec4 leaf_color(const Model& model, const Leaf& leaf, ColorBy by) {
    switch (by) {
    case ColorBy::None: return glm::vec4(0.0f);
    case ColorBy::Lod: return render::linear_color(lod_color(leaf.lod_kind, leaf.keep));
    case ColorBy::Tags:
        return render::linear_color(tag_color(leaf.rule < model.names.size() ? std::string_view(model.names[leaf.rule])
                                                                          : std::string_view()));
    }
    return glm::vec4(0.0f);
}

bool is_identity(const glm::mat4& m) { return m == glm::mat4(1.0f); }

// The model's leaves relative to `origin`, each with a conservative box in
// the scene frame (its mesh's box once, the 8 corners through the leaf's
// transform), and the world box of them all.
render::SceneInput scene_of(const Model& model, const RenderOptions& options, const glm::dvec3& origin,
                            std::vector<Box3>& boxes, Box3& world) {
    render::SceneInput s;
    s.meshes = model.meshes;
    s.materials = model.materials;
    std::vector<Box3> local(model.meshes.size());
    std::vector<char> have(model.meshes.size(), 0);
    const glm::dmat4 shift = glm::translate(glm::dmat4(1.0), -origin);
    s.world_transform = glm::mat4(shift);
    s.instances.reserve(model.leaves.size());
    boxes.reserve(model.leaves.size());
    for (const Leaf& leaf : model.leaves) {
        if (leaf.mesh < 0 || std::size_t(leaf.mesh) >= model.meshes.size()) continue;
        const std::size_t m = std::size_t(leaf.mesh);
        if (!have[m]) {
            for (const glm::vec3& p : model.meshes[m].positions) local[m].extend(vec3(p));
            have[m] = 1;
        }
        if (local[m].empty()) continue;
        const glm::dmat4 t(leaf.transform);
        Box3 b;
        for (int c = 0; c < 8; ++c) {
            const vec3 corner(c & 1 ? local[m].max.x : local[m].min.x, c & 2 ? local[m].max.y : local[m].min.y,
                              c & 4 ? local[m].max.z : local[m].min.z);
            b.extend(vec3(t * glm::dvec4(corner, 1.0)));
        }
        world.extend(b);
        boxes.push_back({b.min - origin, b.max - origin});
        Instance in;
        in.mesh = std::uint32_t(m);
        in.material = leaf.material;
        in.transform = glm::mat4(shift * t);
        in.world_space = is_identity(leaf.transform);
        in.color = leaf_color(model, leaf, options.color_by);
        s.instances.push_back(in);
    }
    return s;
}

// Drops the instances whose box lies wholly outside one of the four side
// planes of the view (which together also reject what is behind a
// perspective eye). llvmpipe transforms vertices on one thread, so for a
// street view of a city this saves most of the frame.
void cull(render::SceneInput& scene, const std::vector<Box3>& boxes, const glm::mat4& view_proj) {
    const glm::dmat4 m(view_proj);
    const glm::dvec4 row0(m[0][0], m[1][0], m[2][0], m[3][0]), row1(m[0][1], m[1][1], m[2][1], m[3][1]);
    const glm::dvec4 row3(m[0][3], m[1][3], m[2][3], m[3][3]);
    const glm::dvec4 planes[4] = {row3 + row0, row3 - row0, row3 + row1, row3 - row1};
    std::size_t kept = 0;
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
        const Box3& b = boxes[i];
        bool inside = true;
        for (const glm::dvec4& p : planes) {
            // The corner furthest along the plane's normal.
            const glm::dvec3 far(p.x >= 0 ? b.max.x : b.min.x, p.y >= 0 ? b.max.y : b.min.y,
                                 p.z >= 0 ? b.max.z : b.min.z);
            if (glm::dot(glm::dvec3(p), far) + p.w < 0) inside = false;
        }
        if (inside) scene.instances[kept++] = scene.instances[i];
    }
    scene.instances.resize(kept);
}

struct Basis {
    glm::dvec3 forward, right, up;
};

// The camera's orthonormal frame; an `up` parallel to the view is replaced.
Basis camera_basis(const Camera& camera) {
    Basis b;
    b.forward = camera.forward();
    glm::dvec3 r = glm::cross(b.forward, camera.up);
    if (glm::length(r) < 1e-9) {
        const glm::dvec3 alt = std::abs(b.forward.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
        r = glm::cross(b.forward, alt);
    }
    b.right = glm::normalize(r);
    b.up = glm::cross(b.right, b.forward);
    return b;
}

// Eye-space depth range [lo, hi] of the box along `forward`, and the largest
// |x| and |y| of its corners in the camera frame.
void box_extent(const Box3& box, const glm::dvec3& eye, const Basis& b, double& lo, double& hi, double& max_x,
                double& max_y) {
    lo = 1e300, hi = -1e300, max_x = 0, max_y = 0;
    for (int c = 0; c < 8; ++c) {
        const glm::dvec3 p(c & 1 ? box.max.x : box.min.x, c & 2 ? box.max.y : box.min.y, c & 4 ? box.max.z : box.min.z);
        const glm::dvec3 d = p - eye;
        lo = std::min(lo, glm::dot(d, b.forward));
        hi = std::max(hi, glm::dot(d, b.forward));
        max_x = std::max(max_x, std::abs(glm::dot(d, b.right)));
        max_y = std::max(max_y, std::abs(glm::dot(d, b.up)));
    }
}

// Near and far planes for a perspective view of `box`: as tight as the
// model allows, inside the camera's own planes. With a float reversed-z
// buffer precision is relative, so near may be small; with depth24 the
// ratio far/near is capped at 1e4 (24 bits then still resolve ~far/1700).
void perspective_planes(const Camera& camera, const Box3& box, bool reversed, double& near, double& far) {
    near = std::max(camera.near_plane, 1e-4);
    far = std::max(camera.far_plane, near * 2.0);
    if (box.empty()) return;
    const glm::dvec3 eye = camera.position;
    const glm::dvec3 gap = glm::max(glm::dvec3(0.0), glm::max(box.min - eye, eye - box.max));
    const glm::dvec3 reach = glm::max(glm::abs(box.min - eye), glm::abs(box.max - eye));
    far = std::min(far, glm::length(reach) * 1.01 + 1e-3);
    near = std::max(near, 0.5 * glm::length(gap));
    if (!reversed) near = std::max(near, far * 1e-4);
    if (far <= near) far = near * 2.0;
}

glm::dmat4 projection(double fov_y, double aspect, double near, double far, bool reversed) {
    // Reversed z maps near to 1 and far to 0: the same matrix with the planes swapped.
    if (reversed) return glm::perspectiveRH_ZO(glm::radians(fov_y), aspect, far, near);
    return glm::perspectiveRH_NO(glm::radians(fov_y), aspect, near, far);
}

glm::dmat4 ortho(double hw, double hh, double near, double far, bool reversed) {
    if (reversed) return glm::orthoRH_ZO(-hw, hw, -hh, hh, far, near);
    return glm::orthoRH_NO(-hw, hw, -hh, hh, near, far);
}

render::ViewSetup view_of(const Camera& camera, const RenderOptions& o, const Box3& box, int w, int h, bool reversed,
                          double* half_height = nullptr) {
    const Basis b = camera_basis(camera);
    const double aspect = double(w) / double(h);
    // The scene frame is world minus the eye: the eye sits at the origin.
    const glm::dmat4 view = glm::lookAtRH(glm::dvec3(0.0), b.forward, b.up);
    glm::dmat4 proj;
    if (o.projection == Projection::Orthographic) {
        double lo = -1, hi = 1, mx = 1, my = 1;
        if (!box.empty()) box_extent(box, camera.position, b, lo, hi, mx, my);
        const double pad = 0.01 * (hi - lo) + 1e-3;
        const double hh = o.ortho_half_height > 0 ? o.ortho_half_height : std::max({my, mx / aspect, 1e-6}) * 1.02;
        if (half_height) *half_height = hh;
        proj = ortho(hh * aspect, hh, lo - pad, hi + pad, reversed);
    } else {
        double near = 0, far = 0;
        perspective_planes(camera, box, reversed, near, far);
        proj = projection(camera.fov_y > 0 && camera.fov_y < 180 ? camera.fov_y : 60.0, aspect, near, far, reversed);
    }
    render::ViewSetup v;
    v.view_proj = glm::mat4(proj * view);
    v.eye = glm::vec3(0.0f);
    v.forward = glm::vec3(b.forward);
    v.ortho = o.projection == Projection::Orthographic;
    return v;
}

// `over` drawn over `under` (both straight alpha, GL rows, same size).
void composite_over(std::vector<std::uint8_t>& under, const std::vector<std::uint8_t>& over) {
    for (std::size_t i = 0; i + 3 < under.size() && i + 3 < over.size(); i += 4) {
        const unsigned ao = over[i + 3];
        if (ao == 0) continue;
        const double a = ao / 255.0, b = under[i + 3] / 255.0, out = a + b * (1.0 - a);
        for (int k = 0; k < 3; ++k)
            under[i + k] = std::uint8_t(std::lround((over[i + k] * a + under[i + k] * b * (1.0 - a)) / out));
        under[i + 3] = std::uint8_t(std::lround(out * 255.0));
    }
}

// Metres per output pixel at `p` in the view (its depth along the view axis);
// 0 when p is behind a perspective eye.
double metres_per_pixel(const Camera& camera, const RenderOptions& o, double ortho_half_height, int h, const vec3& p) {
    if (o.projection == Projection::Orthographic) return 2.0 * ortho_half_height / h;
    const double depth = glm::dot(p - camera.position, camera_basis(camera).forward);
    if (depth <= 0.0) return 0.0;
    const double fov = camera.fov_y > 0 && camera.fov_y < 180 ? camera.fov_y : 60.0;
    return 2.0 * depth * std::tan(glm::radians(fov) * 0.5) / h;
}

// Draws the marker's layers one by one over `pixels`, each unhidden by what
// is under it, in its own colours (flat light: ambient 1).
bool draw_marker(GlContext::Impl& impl, const CameraMarker& marker, const Camera& camera, const RenderOptions& options,
                 const render::ViewSetup& view, double half_height, const render::DrawSettings& base,
                 std::vector<std::uint8_t>& pixels, Diagnostics& diags) {
    const double mpp = metres_per_pixel(camera, options, half_height, base.height, marker.camera.position);
    if (!(mpp > 0.0)) return true;  // behind the eye: nothing to draw
    render::DrawSettings set = base;
    set.background = glm::u8vec4(0);
    set.wireframe = false;
    set.textures = false;
    set.lighting.ambient = 1.0f;
    set.lighting.diffuse = 0.0f;
    RenderOptions plain;
    for (const Model& layer : camera_marker_layers(marker, mpp)) {
        std::vector<Box3> boxes;
        Box3 box;
        render::SceneInput scene = scene_of(layer, plain, camera.position, boxes, box);
        cull(scene, boxes, view.view_proj);
        if (scene.instances.empty()) continue;
        const std::vector<std::uint8_t> over = render::draw_scene(impl, scene, view, set, diags);
        if (over.empty()) return false;
        composite_over(pixels, over);
    }
    return true;
}

}  // namespace

glm::u8vec3 lod_color(Leaf::LodKind kind, float keep) {
    switch (kind) {
    case Leaf::LodKind::None:
    case Leaf::LodKind::Culled: return {200, 200, 200};
    case Leaf::LodKind::Full: return {40, 180, 60};
    case Leaf::LodKind::Reduced: {
        const float t = std::isfinite(keep) ? std::clamp(keep / 100.0f, 0.0f, 1.0f) : 0.0f;
        return lerp_u8({220, 40, 30}, {250, 220, 40}, t);
    }
    case Leaf::LodKind::Impostor: return {50, 90, 220};
    }
    return {200, 200, 200};
}

glm::u8vec3 tag_color(std::string_view rule_name) {
    const std::uint64_t h = fnv1a64(rule_name);
    return hsv_to_rgb(double(h >> 11) * 0x1p-53, 0.65, 0.9);
}

Image render_model(GlContext& ctx, const Model& model, const Camera& camera, const RenderOptions& options,
                   Diagnostics& diags) {
    const int w = options.width > 0 ? options.width : camera.width;
    const int h = options.height > 0 ? options.height : camera.height;
    if (w <= 0 || h <= 0 || w > ctx.max_size() || h > ctx.max_size()) {
        diags.error({}, "render: image size " + std::to_string(w) + "x" + std::to_string(h) + " is outside 1.." +
                            std::to_string(ctx.max_size()));
        return {};
    }
    Box3 box;
    std::vector<Box3> boxes;
    render::SceneInput scene = scene_of(model, options, camera.position, boxes, box);
    GlContext::Impl& impl = GlContextAccess::impl(ctx);
    if (options.marker) {
        // Depth planes that hold the marker too (its path may leave the model).
        box.extend(options.marker->camera.position);
        for (const vec3& p : options.marker->path) box.extend(p);
    }
    double half_height = 0.0;
    const render::ViewSetup view = view_of(camera, options, box, w, h, impl.depth.reversed, &half_height);
    cull(scene, boxes, view.view_proj);
    render::DrawSettings set;
    set.width = w;
    set.height = h;
    set.supersample = render::supersample_factor(options.samples, w, h, ctx.max_size());
    set.background = options.background.a == 0 ? glm::u8vec4(0) : options.background;
    set.lighting = options.lighting;
    set.wireframe = options.wireframe;
    set.wire_color = options.wire_color;
    set.textures = options.textures;
    std::vector<std::uint8_t> pixels = render::draw_scene(impl, scene, view, set, diags);
    if (pixels.empty()) return {};
    if (options.marker && !draw_marker(impl, *options.marker, camera, options, view, half_height, set, pixels, diags))
        return {};
    return render::to_image(std::move(pixels), w, h, true);
}

}  // namespace proclod
