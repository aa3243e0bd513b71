// Asset images (paper §5.1): "for each [Insert], we make an instance of the
// corresponding asset, scaling it to fit an unitary orthographic viewport, in
// order to get a screen capture and store it on disk". Here the capture looks
// at the asset's +z face, the face LodScene puts the impostor quad on, and
// its bounding box's x/y extent is the viewport.
//
// Colour bleeding: texels outside the silhouette are transparent but their
// RGB still gets filtered into the border (bilinear, and more so in coarse
// mipmaps); filling them with the nearest covered colour hides the seam.
// Nearest covered texel by jump flooding (Rong & Tan, "Jump flooding in GPU
// with applications to Voronoi diagram and distance transform", I3D 2006),
// here on the CPU with a final step-1 pass (their "JFA+1") for accuracy.
#include "proclod/io.hpp"
#include "core/files.hpp"
#include "lod/scene.hpp"
#include "render/gl_internal.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>

namespace proclod {

namespace {

Box3 bounds_of(std::span<const TriMesh> meshes) {
    Box3 box;
    for (const TriMesh& m : meshes)
        for (std::uint32_t i : m.indices)
            if (i < m.positions.size()) box.extend(vec3(m.positions[i]));
    return box;
}

// Front-on orthographic view of `box` (centred on the scene origin): x/y
// extent exactly onto the viewport, camera on the +z side.
render::ViewSetup front_view(const Box3& box, bool reversed) {
    const vec3 half = glm::max(box.size() * 0.5, vec3(1e-6 * std::max({box.size().x, box.size().y, 1.0})));
    const glm::dvec3 eye(0.0, 0.0, half.z + 1.0);
    const glm::dmat4 view = glm::lookAtRH(eye, glm::dvec3(0.0), glm::dvec3(0.0, 1.0, 0.0));
    const double near = 0.5, far = 2.0 * half.z + 1.5;
    const glm::dmat4 proj = reversed ? glm::orthoRH_ZO(-half.x, half.x, -half.y, half.y, far, near)
                                     : glm::orthoRH_NO(-half.x, half.x, -half.y, half.y, near, far);
    render::ViewSetup v;
    v.view_proj = glm::mat4(proj * view);
    v.eye = glm::vec3(eye);
    v.forward = glm::vec3(0.0f, 0.0f, -1.0f);
    v.ortho = true;
    return v;
}

/// An asset's material parts: (mesh, material) per part index, from the
/// first InsertLoD leaf that shows it.
using Parts = std::map<std::uint16_t, std::pair<std::int32_t, std::uint32_t>>;

std::map<std::int32_t, Parts> asset_parts(const Model& model) {
    std::map<std::int32_t, Parts> out;
    for (const Leaf& l : model.leaves) {
        // The leaves LodScene makes impostors of; a LoD frame's replacements are not the asset.
        if (l.lod_group < 0 || l.asset < 0 || l.mesh < 0 || std::size_t(l.mesh) >= model.meshes.size()) continue;
        if (l.lod_kind == Leaf::LodKind::Reduced || l.lod_kind == Leaf::LodKind::Impostor) continue;
        if (std::size_t(l.asset) >= model.asset_hashes.size()) continue;
        out[l.asset].try_emplace(l.part, l.mesh, l.material);
    }
    return out;
}

Image bake_parts(GlContext& ctx, const Model& model, const Parts& parts, const ImpostorOptions& options,
                 Diagnostics& diags) {
    std::vector<TriMesh> meshes;
    std::vector<Material> materials;
    for (const auto& [part, mm] : parts) {
        meshes.push_back(model.meshes[std::size_t(mm.first)]);
        materials.push_back(mm.second < model.materials.size() ? model.materials[mm.second] : Material{});
    }
    return bake_impostor(ctx, meshes, materials, options, diags);
}

}  // namespace

void bleed_colors(Image& image) {
    const int w = image.width, h = image.height;
    if (image.empty()) return;
    // nearest[i]: index of the nearest covered texel found so far, -1 none.
    std::vector<std::int32_t> nearest(std::size_t(w) * std::size_t(h), -1);
    bool any = false;
    for (int i = 0; i < w * h; ++i)
        if (image.rgba[std::size_t(i) * 4 + 3] > 0) {
            nearest[std::size_t(i)] = i;
            any = true;
        }
    if (!any) return;
    const auto dist2 = [w](int a, int b) {
        const long dx = a % w - b % w, dy = a / w - b / w;
        return dx * dx + dy * dy;
    };
    std::vector<std::int32_t> next(nearest.size());
    std::vector<int> steps;
    for (int s = std::max(w, h) / 2; s >= 1; s /= 2) steps.push_back(s);
    steps.push_back(1);
    for (int s : steps) {
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const int i = y * w + x;
                std::int32_t best = nearest[std::size_t(i)];
                for (int dy = -s; dy <= s; dy += s)
                    for (int dx = -s; dx <= s; dx += s) {
                        const int nx = x + dx, ny = y + dy;
                        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
                        const std::int32_t c = nearest[std::size_t(ny * w + nx)];
                        if (c >= 0 && (best < 0 || dist2(i, c) < dist2(i, best))) best = c;
                    }
                next[std::size_t(i)] = best;
            }
        nearest.swap(next);
    }
    for (std::size_t i = 0; i < nearest.size(); ++i) {
        if (image.rgba[i * 4 + 3] > 0) continue;
        const std::size_t src = std::size_t(nearest[i]) * 4;
        for (int k = 0; k < 3; ++k) image.rgba[i * 4 + std::size_t(k)] = image.rgba[src + std::size_t(k)];
    }
}

Image bake_impostor(GlContext& ctx, std::span<const TriMesh> meshes, std::span<const Material> materials,
                    const ImpostorOptions& options, Diagnostics& diags) {
    if (options.size <= 0 || options.size > ctx.max_size()) {
        diags.error({}, "impostor: size " + std::to_string(options.size) + " is outside 1.." +
                            std::to_string(ctx.max_size()));
        return {};
    }
    const Box3 box = bounds_of(meshes);
    if (box.empty()) {
        diags.error({}, "impostor: the asset has no triangles");
        return {};
    }
    const glm::dvec3 centre = (box.min + box.max) * 0.5;
    render::SceneInput scene;
    scene.meshes = meshes;
    scene.materials = materials;
    scene.world_transform = glm::mat4(glm::translate(glm::dmat4(1.0), -centre));
    for (std::uint32_t i = 0; i < meshes.size(); ++i) {
        render::Instance in;
        in.mesh = i;
        in.material = i;  // past the end of `materials`: the default material
        in.transform = scene.world_transform;
        in.world_space = true;
        scene.instances.push_back(in);
    }
    GlContext::Impl& impl = GlContextAccess::impl(ctx);
    render::DrawSettings set;
    set.width = set.height = options.size;
    set.supersample = render::supersample_factor(options.samples, options.size, options.size, ctx.max_size());
    set.background = glm::u8vec4(0);
    set.lighting = options.lighting;
    const render::ViewSetup view = front_view(box, impl.depth.reversed);
    std::vector<std::uint8_t> pixels = render::draw_scene(impl, scene, view, set, diags);
    if (pixels.empty()) return {};
    // GL rows come bottom first; the image is stored top row first, as PNG
    // viewers and glTF clients read it (the quad has v = 0 at max.y).
    Image image = render::to_image(std::move(pixels), options.size, options.size, true);
    if (options.bleed) bleed_colors(image);
    return image;
}

int bake_impostors(GlContext& ctx, const Model& model, const std::string& dir, const ImpostorOptions& options,
                   Diagnostics& diags, bool overwrite) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
        diags.error({}, "impostor: cannot create '" + dir + "': " + ec.message());
        return 0;
    }
    remove_stale_temp_files(dir);  // left by bakers killed mid-write
    int written = 0;
    for (const auto& [asset, parts] : asset_parts(model)) {
        // The file LodScene::impostor_image reads (impostor_file).
        const std::string path = impostor_file(dir, model.asset_hashes[std::size_t(asset)]);
        // Only a readable PNG is a baked image: anything else there (a FIFO,
        // a folder, a damaged file) is said and baked over.
        if (!overwrite && std::filesystem::exists(path, ec)) {
            std::string why;
            if (!read_png(path, &why).empty()) continue;
            diags.warning({}, "impostor: " + why + "; baked again");
        }
        const Image image = bake_parts(ctx, model, parts, options, diags);
        if (!image.empty() && write_png(image, path, diags)) ++written;
    }
    return written;
}

int bake_impostors(LodRuntime& runtime, Diagnostics& diags, const ImpostorOptions& options) {
    if (runtime.missing_impostors() == 0) return 0;
    if (runtime.impostor_dir().empty()) {
        diags.warning({}, "impostor: no impostor folder (LodOptions::impostor_dir or cache_dir); impostors stay "
                          "untextured");
        return 0;
    }
    std::string error;
    const std::unique_ptr<GlContext> ctx = GlContext::create(&error);
    if (!ctx) {
        diags.warning({}, "impostor: no offscreen OpenGL (" + error + "); impostors stay untextured");
        return 0;
    }
    const int written = bake_impostors(*ctx, runtime.model(), runtime.impostor_dir(), options, diags);
    runtime.reload_impostors();
    return written;
}

}  // namespace proclod
