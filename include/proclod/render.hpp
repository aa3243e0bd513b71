// Offscreen rendering: a headless OpenGL context, PNG files, pictures of a
// model, and the paper's "asset images" (§5.1): impostor textures baked by an
// orthographic capture of each asset's bounding box.
//
// Rendering needs no display and no GPU: the context is EGL on Mesa's
// surfaceless platform (llvmpipe when there is no GPU; the same code uses a
// GPU where the driver offers one), drawing into framebuffer objects.
//
// Conventions (shared with the glTF writer):
// - Material colours are linear; images are 8-bit sRGB with straight alpha,
//   rows top to bottom (proclod::Image).
// - Texture coordinates follow glTF: uv (0, 0) is the first (top) row of the
//   image file, uv (1, 1) the last row's last texel.
#pragma once

#include "proclod/diagnostics.hpp"
#include "proclod/image.hpp"
#include "proclod/camera.hpp"
#include "proclod/lod.hpp"
#include "proclod/model.hpp"

#include <glm/glm.hpp>
#include <glm/ext/vector_uint3_sized.hpp>
#include <glm/ext/vector_uint4_sized.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace proclod {

// ---------------------------------------------------------------- PNG files

/// Largest width or height read_png / decode_png accept.
inline constexpr int kMaxPngSide = 16384;
/// Largest PNG file read_png opens.
inline constexpr std::uint64_t kMaxPngFileBytes = 256ull << 20;

/// Encodes `image` (non-empty, rgba.size() == width * height * 4) as an 8-bit
/// RGBA PNG. Returns the file's bytes, or "" with *error set.
std::string encode_png(const Image& image, std::string* error = nullptr);

/// Decodes a PNG of any colour type and bit depth to 8-bit RGBA (16-bit
/// channels are reduced, palettes and grey expanded, tRNS applied; gamma is
/// left alone). Returns an empty Image with *error set on a malformed file or
/// one larger than kMaxPngSide on a side.
Image decode_png(std::string_view bytes, std::string* error = nullptr);

/// Reads and decodes a PNG file (at most kMaxPngFileBytes). Returns an empty
/// Image with *error set (naming the file) on failure.
Image read_png(const std::string& path, std::string* error = nullptr);

/// Writes `image` as a PNG atomically (temporary file + rename), so `path`
/// holds the old file or the complete new one. Returns false and reports to
/// `diags` on failure.
bool write_png(const Image& image, const std::string& path, Diagnostics& diags);

// ---------------------------------------------------------------- context

struct GlContextOptions {
    /// OpenGL version of the core-profile context to ask for. Renders need
    /// 3.3; a version the driver lacks makes create() fail (used by tests).
    int gl_major = 3;
    int gl_minor = 3;
};

/// A headless OpenGL context with its framebuffers, shaders and texture
/// cache; reusable for any number of renders. Not thread safe: one render at
/// a time per context. Each render makes the context current on the calling
/// thread and releases it when done, so successive renders may come from
/// different threads. Several contexts may coexist (one per thread for
/// parallel renders).
class GlContext {
public:
    /// Creates a context: EGL on the Mesa surfaceless platform, else the EGL
    /// device platform, else the default display; an OpenGL core context made
    /// current without a surface. Returns nullptr with *error set (the EGL or
    /// GL call that failed and the eglGetError name) when no context can be
    /// had; never aborts.
    static std::unique_ptr<GlContext> create(std::string* error = nullptr, const GlContextOptions& options = {});
    ~GlContext();
    GlContext(const GlContext&) = delete;
    GlContext& operator=(const GlContext&) = delete;

    /// "EGL <platform>: <GL_RENDERER>, OpenGL <GL_VERSION>", for logs.
    const std::string& description() const;
    /// Largest render width or height (with supersampling: of the
    /// supersampled image; larger samples are reduced to fit).
    int max_size() const;

    struct Impl;  ///< internal (src/render/gl_internal.hpp)


private:
    explicit GlContext(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
    friend struct GlContextAccess;
};

// ---------------------------------------------------------------- rendering

/// One directional light plus ambient, Lambert, lit from both sides (a
/// normal facing away from the eye is flipped): for base colour c (linear),
/// the output is srgb(c * (ambient + diffuse * max(0, dot(n, direction)))).
struct Lighting {
    /// Towards the light, world space (normalised by the renderer): from the
    /// front-right and above, so the +z, +x and +y faces differ in shade.
    glm::vec3 direction{0.4f, 0.8f, 0.6f};
    float ambient = 0.3f;
    float diffuse = 0.7f;
};

enum class Projection { Perspective, Orthographic };

/// What colours the geometry (lighting applies to every mode).
enum class ColorBy {
    None,  ///< material colour times its texture
    Lod,   ///< the LoD form of each leaf: lod_color()
    Tags,  ///< the rule that made each leaf: tag_color(Model::names[Leaf::rule])
};

/// A camera drawn into a picture (like the paper's Fig. 7, where the city seen
/// from above marks the car): its field of view as a translucent wedge with
/// an outlined edge, a disc with an arrow at its position, and optionally
/// its path as a line. Flat, horizontal, at the camera's height; sized in
/// output pixels at the camera's depth in the view, so it reads the same at
/// any distance; drawn over the model, never hidden by it.
struct CameraMarker {
    Camera camera;           ///< position, view direction, fov_y and aspect (width / height)
    std::vector<vec3> path;  ///< polyline drawn under the marker; may be empty
    double size = 1.0;       ///< scale: 1 = a wedge 90 px long, a path 5 px wide
    double wedge_metres = 0.0;  ///< > 0: the wedge this long in metres instead
    glm::u8vec3 color{255, 0, 200};  ///< sRGB; magenta is none of the LoD colours
};

/// The marker's geometry for a view with `metres_per_pixel` at the marked
/// camera, as layers to draw in order, each over the ones before (path
/// casing, path, wedge fill, outlines, disc and arrow). World space, normals
/// up, linear material colours; the wedge fill is translucent.
std::vector<Model> camera_marker_layers(const CameraMarker& marker, double metres_per_pixel);

struct RenderOptions {
    int width = 0;   ///< 0: the camera's width
    int height = 0;  ///< 0: the camera's height
    /// Perspective: Camera::fov_y, aspect width / height. Orthographic: the
    /// camera's position, look_at and up with a view ortho_half_height metres
    /// high (above and below the centre), width by the aspect.
    Projection projection = Projection::Perspective;
    /// Orthographic half height in metres; <= 0: fit the model's bounds.
    double ortho_half_height = 0.0;
    ColorBy color_by = ColorBy::None;
    /// Overlay every triangle edge as a 1-pixel line of wire_color (sRGB).
    bool wireframe = false;
    glm::u8vec3 wire_color{40, 40, 40};
    /// sRGB with alpha; by default an opaque light sky grey. With alpha 0
    /// the background is transparent (rgb ignored) and the image has
    /// straight, not premultiplied, colours.
    glm::u8vec4 background{200, 210, 220, 255};
    Lighting lighting;
    /// Anti-aliasing samples per pixel: an n x n supersampling grid, n =
    /// floor(sqrt(samples)) in 1..4 (4: 2 x 2; 0 or 1: off), box filtered.
    /// Supersampling, not MSAA: on llvmpipe (no GPU) 2 x 2 supersampling
    /// measured 1.5-3x faster than 4x MSAA, and it shades every sample.
    int samples = 4;
    /// Use Material::texture_file images (loaded once per file per context,
    /// mipmapped; an unreadable file is reported as a warning and the
    /// material drawn untextured).
    bool textures = true;
    /// Draw this camera marker over the picture (see CameraMarker).
    std::optional<CameraMarker> marker;
};

/// color_by Lod colours, sRGB (the output colour where the light is flat,
/// i.e. ambient = 1, diffuse = 0):
///   None (not InsertLoD)   light grey  (200, 200, 200), Culled alike
///   Full                   green       ( 40, 180,  60)
///   Reduced                from yellow (250, 220,  40) at keep 100
///                          to red      (220,  40,  30) at keep 0, linear in keep
///   Impostor               blue        ( 50,  90, 220)
glm::u8vec3 lod_color(Leaf::LodKind kind, float keep);

/// color_by Tags colour of a rule name: a hue from a hash of the name
/// (FNV-1a), saturation 0.65, value 0.9; stable across runs and models.
glm::u8vec3 tag_color(std::string_view rule_name);

/// Renders every leaf of `model` (a leaf's mesh through its transform, mesh
/// data uploaded once and instanced per leaf) as seen from `camera`. Opaque
/// and alpha-masked materials (alpha < 0.5 discarded) first, then
/// translucent ones (alpha < 1) blended over them, unsorted. Leaves whose
/// bounding box is outside the view are culled first.
/// Depth: perspective near and far planes are fitted to the model's bounds
/// inside the camera's near_plane..far_plane; an orthographic view spans the
/// model's whole depth, also behind the camera position (a view from above
/// needs no care with the camera's height). Where the driver has
/// glClipControl (any GL 4.5), depth is reversed-z in a float buffer: 5 cm
/// apart at 2 km still resolve with a near plane of 0.5 m.
/// Returns the image (options' size, rows top first), or an empty Image with
/// an error reported to `diags` (size beyond max_size(), GL out of memory,
/// ...). Leaves with an out-of-range mesh are skipped; meshes with
/// out-of-range indices are skipped with a warning. options.marker is drawn
/// last, layer by layer over the picture (not hidden by the model), in its
/// own colours; it is sized at the marked camera's depth in this view, and
/// left out when that camera is behind a perspective eye.
Image render_model(GlContext& ctx, const Model& model, const Camera& camera, const RenderOptions& options,
                   Diagnostics& diags);

// ---------------------------------------------------------------- impostors

struct ImpostorOptions {
    int size = 256;  ///< image width and height in texels (1 .. max_size())
    Lighting lighting;
    int samples = 4;  ///< as RenderOptions::samples
    /// Fill the colour of transparent texels from the nearest covered texel
    /// (bleed_colors), so filtering and mipmaps show no dark halo.
    bool bleed = true;
};

/// Bakes an asset image (paper §5.1) of the asset made of `meshes` (in the
/// asset's own frame; meshes[i] drawn with materials[i], a default material
/// where `materials` is shorter): seen front-on from +z looking down -z,
/// orthographic, lit like render_model, with a transparent background. The
/// x/y extent of the meshes' bounding box fills the whole image exactly.
///
/// Orientation: the image is upright, row 0 the TOP of the asset, as the
/// PNG is viewed on its own and as glTF samples it: the impostor quad of
/// LodScene::impostor_quad has uv (0, 0) at the box's (min.x, max.y) and
/// (1, 1) at (max.x, min.y), so texel column u * size holds x = min.x + u *
/// width and image row v * size holds y = max.y - v * height.
/// Returns an empty Image with an error in `diags` when the meshes have no
/// triangles or rendering fails.
Image bake_impostor(GlContext& ctx, std::span<const TriMesh> meshes, std::span<const Material> materials,
                    const ImpostorOptions& options, Diagnostics& diags);

/// Sets the RGB of every texel with alpha 0 to that of the nearest texel with
/// alpha > 0 (Euclidean distance by jump flooding, which may pick a seed a
/// fraction of a texel further than the nearest); alpha is unchanged. An
/// image with no covered texel is left as it is. O(texels log size).
void bleed_colors(Image& image);

/// Bakes the image of every asset an InsertLoD product of `model` shows
/// (leaves with lod_group >= 0 and the full asset; its material parts
/// together, in the asset's frame, as LodScene places the quad) into
/// `dir`/<16 hex digits of Model::asset_hashes[a]>.png, the file
/// LodScene::impostor_image names. Files already there are kept unless
/// `overwrite`. Creates `dir`. Returns the number of images written; problems
/// go to `diags`.
int bake_impostors(GlContext& ctx, const Model& model, const std::string& dir, const ImpostorOptions& options,
                   Diagnostics& diags, bool overwrite = false);

/// Bakes the images `runtime` lacks (LodRuntime::missing_impostors) into its
/// impostor folder with an offscreen context of its own, then reloads them.
/// Returns the number of images written. Without an OpenGL context, or
/// without an impostor folder, a warning says why and the impostors stay
/// untextured. Not to be called while the runtime draws.
int bake_impostors(LodRuntime& runtime, Diagnostics& diags, const ImpostorOptions& options = {});

}  // namespace proclod
