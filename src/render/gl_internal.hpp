// Internal to src/render: the state a GlContext owns, and the pieces the
// renderer and the impostor baker share.
#pragma once

#include "proclod/render.hpp"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstdint>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#if defined(__SANITIZE_ADDRESS__)
#define PROCLOD_LSAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PROCLOD_LSAN 1
#endif
#endif
#ifdef PROCLOD_LSAN
#include <sanitizer/lsan_interface.h>
#endif

namespace proclod::render {

/// Mesa 22.3's llvmpipe leaks 112 bytes on the first draw of a process (its
/// shader variant code; a 30-line EGL program shows it), and Debian 12's
/// 22.3.6-1+deb12u2 another 128 bytes in eglInitialize (a 10-line program
/// shows it), which LeakSanitizer reports in the sanitizer build. Draw calls
/// and eglInitialize, which allocate nothing of ours, run inside one of
/// these: LeakSanitizer then ignores what the driver allocates. Nothing in
/// other builds.
struct DriverAllocations {
#ifdef PROCLOD_LSAN
    DriverAllocations() { __lsan_disable(); }
    ~DriverAllocations() { __lsan_enable(); }
    DriverAllocations(const DriverAllocations&) = delete;
    DriverAllocations& operator=(const DriverAllocations&) = delete;
#endif
};

/// The offscreen target: a framebuffer object with RGBA8 colour and depth.
struct Framebuffers {
    int width = 0, height = 0;
    GLuint fbo = 0, color = 0, depth = 0;
};

/// A texture made from an image file, remembered with the file's size and
/// time so a rewritten file (a re-baked impostor) is loaded again.
struct CachedTexture {
    GLuint texture = 0;  ///< 0: the file could not be used
    std::uintmax_t file_size = 0;
    std::int64_t file_time = 0;
};

/// Uniform locations of the scene shader.
struct SceneProgram {
    GLuint program = 0;
    GLint view_proj = -1, eye = -1, view_dir = -1, ortho = -1;
    GLint base_color = -1, has_texture = -1, alpha_mode = -1, texture = -1;
    GLint light = -1, ambient = -1, diffuse = -1, wire = -1, wire_color = -1;
};

/// Draws with a depth value convention chosen once per context: reversed
/// z into a float depth buffer where glClipControl exists (precision nearly
/// uniform in log depth, which a city seen from the street needs), else the
/// classic [-1, 1] mapping into depth24.
struct DepthMode {
    bool reversed = false;
    GLenum format = GL_DEPTH_COMPONENT24;
};

}  // namespace proclod::render

namespace proclod {

/// The renderer's way in to a context's state.
struct GlContextAccess {
    static GlContext::Impl& impl(GlContext& ctx) { return *ctx.impl_; }
};

struct GlContext::Impl {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
    std::string description;
    int max_size = 0;
    float max_line_width = 1.0f;
    render::DepthMode depth;
    render::Framebuffers fb;
    render::SceneProgram scene;
    GLuint vao = 0;
    GLuint sampler_repeat = 0, sampler_clamp = 0;
    std::unordered_map<std::string, render::CachedTexture> textures;

    ~Impl();
    /// Makes the context current on this thread; false (and an error in
    /// `diags`) when EGL refuses.
    bool make_current(Diagnostics& diags);
    /// Releases the context from this thread, so that the next render may
    /// come from another thread.
    void release();
    /// The target at this size, bound for drawing. False when GL cannot make it.
    bool prepare_targets(int width, int height, Diagnostics& diags);
    /// Reads the target back, bottom row first (GL order).
    std::vector<std::uint8_t> read_pixels();
    /// The texture of an image file, loading it on first use (or when the
    /// file changed); 0 when unusable (reported as a warning).
    GLuint texture_for(const std::string& path, Diagnostics& diags);
    /// The texture of an encoded image in memory (Material::texture_image),
    /// decoded on first use; 0 when unusable (reported as a warning).
    GLuint texture_for_image(const std::string& bytes, Diagnostics& diags);
    /// A new mipmapped sRGB texture of `image` (row 0 at t = 0); 0 when GL
    /// refuses it (a warning naming `what`).
    GLuint upload_texture(const Image& image, const std::string& what, Diagnostics& diags);
    /// Compiles the scene shader on first use; false when it does not build.
    bool ensure_program(Diagnostics& diags);
};

namespace render {

/// Compiles and links a program; 0 with the compiler's log appended to `log`.
GLuint build_program(const char* vertex, const char* fragment, std::string& log);

/// The name of an EGL error code ("EGL_BAD_MATCH"), or its hex value.
std::string egl_error_name(EGLint error);
/// A GL error as text, or "" when glGetError reports none (drains the queue).
std::string gl_error_text();

/// An 8-bit sRGB colour as linear RGBA (proclod::srgb_to_linear of each
/// component / 255; the shader encodes the output with its inverse).
glm::vec4 linear_color(glm::u8vec3 srgb, float alpha = 1.0f);

/// Undoes the premultiplication that blending and filtering over a
/// transparent (0, 0, 0, 0) background leave: rgb /= alpha.
void unpremultiply(std::vector<std::uint8_t>& rgba);

/// Averages n x n blocks of a (width n) x (height n) RGBA image.
std::vector<std::uint8_t> box_filter(const std::vector<std::uint8_t>& rgba, int width, int height, int n);

/// The supersampling grid side for `samples` samples per pixel (n = floor
/// sqrt), reduced until width n and height n fit in `max_size`.
int supersample_factor(int samples, int width, int height, int max_size);

/// The GL rows (bottom first) as an Image, flipped to top-first when `flip`.
Image to_image(std::vector<std::uint8_t> pixels, int width, int height, bool flip);

/// One mesh drawn once: `transform` maps the mesh to the scene frame (world
/// minus the view's origin, so float precision is spent near the eye).
struct Instance {
    std::uint32_t mesh = 0;
    std::uint32_t material = 0;  ///< index into SceneInput::materials; past the end: default material
    glm::mat4 transform{1.0f};
    /// transform == SceneInput::world_transform (world-space geometry made by
    /// the rules): single-use meshes of this kind are merged into one draw.
    bool world_space = false;
    glm::vec4 color{0.0f};       ///< linear rgb replacing the material's when a = 1
};

struct SceneInput {
    std::span<const TriMesh> meshes;
    std::span<const Material> materials;
    std::vector<Instance> instances;
    glm::mat4 world_transform{1.0f};  ///< world -> scene frame
};

/// Where the scene is seen from, in the scene frame.
struct ViewSetup {
    glm::mat4 view_proj{1.0f};
    glm::vec3 eye{0.0f};
    glm::vec3 forward{0.0f, 0.0f, -1.0f};
    bool ortho = false;
};

struct DrawSettings {
    int width = 0, height = 0;
    int supersample = 1;  ///< n: n x n samples per pixel (box filtered)
    glm::u8vec4 background{0, 0, 0, 0};
    Lighting lighting;
    bool wireframe = false;
    glm::u8vec3 wire_color{0, 0, 0};
    bool textures = true;
};

/// Uploads the scene (each mesh once), draws it and reads it back: GL rows,
/// bottom first, straight alpha. Empty (and an error in `diags`) on failure.
std::vector<std::uint8_t> draw_scene(GlContext::Impl& ctx, const SceneInput& scene, const ViewSetup& view,
                                     const DrawSettings& settings, Diagnostics& diags);

}  // namespace render

}  // namespace proclod
