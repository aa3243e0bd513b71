// The camera marker of a picture (render.hpp, CameraMarker): flat geometry at
// the camera's height, in layers the renderer draws over the model one by one.
#include "render/gl_internal.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace proclod {

namespace {

constexpr double kPi = std::numbers::pi;

/// One layer: triangles in one material, normals up.
struct Layer {
    TriMesh mesh;
    glm::vec4 color{1.0f};  ///< linear

    void triangle(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, double y) {
        const auto base = std::uint32_t(mesh.positions.size());
        for (const glm::dvec2& p : {a, b, c}) {
            mesh.positions.emplace_back(float(p.x), float(y), float(p.y));
            mesh.normals.emplace_back(0.0f, 1.0f, 0.0f);
        }
        mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2});
    }
    void disc(glm::dvec2 c, double r, double y, int n = 20) {
        for (int k = 0; k < n; ++k) {
            const double a0 = 2 * kPi * k / n, a1 = 2 * kPi * (k + 1) / n;
            triangle(c, c + r * glm::dvec2(std::cos(a0), std::sin(a0)), c + r * glm::dvec2(std::cos(a1), std::sin(a1)), y);
        }
    }
    /// A band `width` wide along the polyline, with round joins and ends.
    void line(const std::vector<glm::dvec2>& pts, double width, double y) {
        const double h = 0.5 * width;
        for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
            const glm::dvec2 a = pts[i], b = pts[i + 1];
            const double len = glm::length(b - a);
            if (len <= 0.0) continue;
            const glm::dvec2 n = glm::dvec2(-(b - a).y, (b - a).x) / len * h;
            triangle(a - n, b - n, b + n, y);
            triangle(a - n, b + n, a + n, y);
        }
        for (const glm::dvec2& p : pts) disc(p, h, y, 10);
    }

    Model model() && {
        Model m;
        Material mat;
        mat.color = color;
        m.materials.push_back(mat);
        m.meshes.push_back(std::move(mesh));
        m.mesh_keys.push_back(0);
        Leaf leaf;
        leaf.mesh = 0;
        m.leaves.push_back(leaf);
        return m;
    }
};

}  // namespace

std::vector<Model> camera_marker_layers(const CameraMarker& marker, double metres_per_pixel) {
    const double px = std::max(metres_per_pixel, 1e-9) * std::max(marker.size, 1e-3);
    const Camera& cam = marker.camera;
    // The map plane: (x, z) of the world; everything at the camera's height.
    const double y = cam.position.y;
    const glm::dvec2 eye(cam.position.x, cam.position.z);
    glm::dvec2 fwd(cam.forward().x, cam.forward().z);
    const bool has_direction = glm::length(fwd) > 1e-6;
    fwd = has_direction ? glm::normalize(fwd) : glm::dvec2(0.0, -1.0);
    const glm::dvec2 side(-fwd.y, fwd.x);
    const auto rotate = [&](double angle) { return std::cos(angle) * fwd + std::sin(angle) * side; };

    Layer casing, path, fill, outline, body;
    const glm::u8vec3 black{20, 20, 20}, white{255, 255, 255};
    casing.color = render::linear_color(black);
    path.color = render::linear_color(white);
    fill.color = render::linear_color(marker.color, 0.3f);
    outline.color = render::linear_color(black);
    body.color = render::linear_color(marker.color);

    // The path: white on a dark casing, so it shows on any colour.
    std::vector<glm::dvec2> line;
    for (const vec3& p : marker.path) {
        const glm::dvec2 q(p.x, p.z);
        if (line.empty() || glm::length(q - line.back()) > 0.5 * px) line.push_back(q);
    }
    if (line.size() >= 2) {
        casing.line(line, 5.0 * px, y);
        path.line(line, 2.5 * px, y);
    }

    // The field of view seen from above: the horizontal angle of the image.
    if (has_direction) {
        const double aspect = cam.height > 0 ? double(cam.width) / double(cam.height) : 16.0 / 9.0;
        const double half = std::atan(std::tan(glm::radians(std::clamp(cam.fov_y, 1.0, 179.0)) * 0.5) * aspect);
        const double reach = marker.wedge_metres > 0.0 ? marker.wedge_metres : 90.0 * px;
        const int n = 24;
        std::vector<glm::dvec2> arc;
        for (int k = 0; k <= n; ++k) arc.push_back(eye + reach * rotate(-half + 2.0 * half * k / n));
        for (int k = 0; k < n; ++k) fill.triangle(eye, arc[std::size_t(k)], arc[std::size_t(k) + 1], y);
        std::vector<glm::dvec2> rim{eye};
        rim.insert(rim.end(), arc.begin(), arc.end());
        rim.push_back(eye);
        body.line(rim, 2.0 * px, y);
    }

    // The camera: a disc with an arrow along the view, on a dark casing.
    const double r = 6.0 * px;
    const glm::dvec2 tip = eye + 22.0 * px * fwd, base = eye + 7.0 * px * fwd;
    outline.disc(eye, r + 2.0 * px, y);
    if (has_direction) {
        outline.triangle(tip + 3.0 * px * fwd, base - 1.5 * px * fwd + 9.0 * px * side, base - 1.5 * px * fwd - 9.0 * px * side, y);
        body.triangle(tip, base + 6.5 * px * side, base - 6.5 * px * side, y);
    }
    body.disc(eye, r, y);

    std::vector<Model> layers;
    for (Layer* l : {&casing, &path, &fill, &outline, &body})
        if (!l->mesh.indices.empty()) layers.push_back(std::move(*l).model());
    return layers;
}

}  // namespace proclod
