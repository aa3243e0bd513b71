// The headless OpenGL context: EGL without a window system, GL through
// libepoxy, rendering into framebuffer objects.
//
// Displays are tried in order: Mesa's surfaceless platform
// (EGL_MESA_platform_surfaceless: a GPU render node when there is one, else
// llvmpipe), the EGL device platform (EGL_EXT_platform_device, e.g. NVIDIA's
// driver), then eglGetDisplay(EGL_DEFAULT_DISPLAY). The first display that
// initialises and gives a core context wins; the failures of the others are
// kept for the error message.
#include "render/gl_internal.hpp"
#include "assets/image_codec.hpp"
#include "core/files.hpp"
#include "core/hash.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>

namespace proclod {

namespace render {

std::string egl_error_name(EGLint error) {
    switch (error) {
#define PROCLOD_EGL_ERROR(name) \
    case name: return #name;
        PROCLOD_EGL_ERROR(EGL_SUCCESS)
        PROCLOD_EGL_ERROR(EGL_NOT_INITIALIZED)
        PROCLOD_EGL_ERROR(EGL_BAD_ACCESS)
        PROCLOD_EGL_ERROR(EGL_BAD_ALLOC)
        PROCLOD_EGL_ERROR(EGL_BAD_ATTRIBUTE)
        PROCLOD_EGL_ERROR(EGL_BAD_CONFIG)
        PROCLOD_EGL_ERROR(EGL_BAD_CONTEXT)
        PROCLOD_EGL_ERROR(EGL_BAD_CURRENT_SURFACE)
        PROCLOD_EGL_ERROR(EGL_BAD_DISPLAY)
        PROCLOD_EGL_ERROR(EGL_BAD_MATCH)
        PROCLOD_EGL_ERROR(EGL_BAD_NATIVE_PIXMAP)
        PROCLOD_EGL_ERROR(EGL_BAD_NATIVE_WINDOW)
        PROCLOD_EGL_ERROR(EGL_BAD_PARAMETER)
        PROCLOD_EGL_ERROR(EGL_BAD_SURFACE)
        PROCLOD_EGL_ERROR(EGL_CONTEXT_LOST)
#undef PROCLOD_EGL_ERROR
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, "EGL error 0x%04x", unsigned(error));
    return buf;
}

std::string gl_error_text() {
    std::string out;
    for (GLenum e = glGetError(), n = 0; e != GL_NO_ERROR && n < 8; e = glGetError(), ++n) {
        if (!out.empty()) out += ", ";
        switch (e) {
        case GL_INVALID_ENUM: out += "GL_INVALID_ENUM"; break;
        case GL_INVALID_VALUE: out += "GL_INVALID_VALUE"; break;
        case GL_INVALID_OPERATION: out += "GL_INVALID_OPERATION"; break;
        case GL_INVALID_FRAMEBUFFER_OPERATION: out += "GL_INVALID_FRAMEBUFFER_OPERATION"; break;
        case GL_OUT_OF_MEMORY: out += "GL_OUT_OF_MEMORY"; break;
        default: {
            char buf[32];
            std::snprintf(buf, sizeof buf, "GL error 0x%04x", unsigned(e));
            out += buf;
        }
        }
    }
    return out;
}

}  // namespace render

namespace {

using render::egl_error_name;

// eglTerminate is not reference counted (without EGL_KHR_display_reference):
// terminating a display would kill every other context on it, so displays
// are counted here and terminated when their last context goes.
std::mutex g_display_mutex;
std::map<EGLDisplay, int> g_display_users;

void release_display(EGLDisplay display) {
    std::lock_guard<std::mutex> lock(g_display_mutex);
    auto it = g_display_users.find(display);
    if (it != g_display_users.end() && --it->second > 0) return;
    if (it != g_display_users.end()) g_display_users.erase(it);
    eglTerminate(display);
}

void retain_display(EGLDisplay display) {
    std::lock_guard<std::mutex> lock(g_display_mutex);
    ++g_display_users[display];
}

bool has_extension(const char* list, const char* name) {
    if (!list) return false;
    const std::size_t n = std::strlen(name);
    for (const char* p = std::strstr(list, name); p; p = std::strstr(p + n, name))
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    return false;
}

struct Candidate {
    std::string name;
    EGLDisplay display = EGL_NO_DISPLAY;
};

// Every display worth trying, best first (see the file comment).
std::vector<Candidate> candidate_displays() {
    std::vector<Candidate> out;
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);  // null without client extensions
    const bool platforms = has_extension(client, "EGL_EXT_platform_base");
    if (platforms && has_extension(client, "EGL_MESA_platform_surfaceless"))
        out.push_back({"surfaceless",
                       eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr)});
    if (platforms && has_extension(client, "EGL_EXT_platform_device") &&
        has_extension(client, "EGL_EXT_device_enumeration")) {
        EGLDeviceEXT devices[16];
        EGLint count = 0;
        if (eglQueryDevicesEXT(16, devices, &count))
            for (EGLint i = 0; i < count; ++i)
                out.push_back({"device " + std::to_string(i),
                               eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr)});
    }
    out.push_back({"default display", eglGetDisplay(EGL_DEFAULT_DISPLAY)});
    return out;
}

std::string failed(const std::string& where, const char* call) {
    return where + ": " + call + " failed (" + egl_error_name(eglGetError()) + ")";
}

// A config for an OpenGL context; EGL_NO_CONFIG_KHR when the display has
// none but allows configless contexts (we never draw to an EGL surface).
bool choose_config(EGLDisplay display, EGLConfig& config, const std::string& where, std::string& why) {
    const EGLint attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                              EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8, EGL_NONE};
    EGLint count = 0;
    if (eglChooseConfig(display, attribs, &config, 1, &count) && count > 0) return true;
    if (has_extension(eglQueryString(display, EGL_EXTENSIONS), "EGL_KHR_no_config_context")) {
        config = EGL_NO_CONFIG_KHR;
        return true;
    }
    why = count == 0 ? where + ": eglChooseConfig found no OpenGL pbuffer config" : failed(where, "eglChooseConfig");
    return false;
}

// Creates the context on an initialised display and makes it current.
bool create_on(GlContext::Impl& impl, const Candidate& c, const GlContextOptions& options, std::string& why) {
    EGLConfig config{};
    if (!choose_config(c.display, config, c.name, why)) return false;
    if (!eglBindAPI(EGL_OPENGL_API)) {
        why = failed(c.name, "eglBindAPI(EGL_OPENGL_API)");
        return false;
    }
    const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION, options.gl_major, EGL_CONTEXT_MINOR_VERSION, options.gl_minor,
                              EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    impl.context = eglCreateContext(c.display, config, EGL_NO_CONTEXT, attribs);
    if (impl.context == EGL_NO_CONTEXT) {
        why = failed(c.name, "eglCreateContext") + " for OpenGL " + std::to_string(options.gl_major) + "." +
              std::to_string(options.gl_minor) + " core";
        return false;
    }
    impl.display = c.display;
    if (!eglMakeCurrent(c.display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl.context)) {
        why = failed(c.name, "eglMakeCurrent without a surface");
        eglDestroyContext(c.display, impl.context);
        impl.context = EGL_NO_CONTEXT;
        impl.display = EGL_NO_DISPLAY;
        return false;
    }
    return true;
}

// eglInitialize, with the allocations Mesa keeps from it out of LeakSanitizer's
// reports (gl_internal.hpp: DriverAllocations).
bool initialize_display(EGLDisplay display) {
    [[maybe_unused]] const render::DriverAllocations driver;
    EGLint major = 0, minor = 0;
    return eglInitialize(display, &major, &minor) == EGL_TRUE;
}

// Tries the candidates in order; on success impl.display/context are set and
// current. `why` collects every failure.
bool open_context(GlContext::Impl& impl, const GlContextOptions& options, std::string& platform, std::string& why) {
    for (const Candidate& c : candidate_displays()) {
        std::string reason;
        if (c.display == EGL_NO_DISPLAY) {
            reason = failed(c.name, "eglGetPlatformDisplay");
        } else if (!initialize_display(c.display)) {
            reason = failed(c.name, "eglInitialize");
        } else {
            retain_display(c.display);
            if (create_on(impl, c, options, reason)) {
                platform = c.name;
                return true;
            }
            release_display(c.display);
        }
        why += (why.empty() ? "" : "; ") + reason;
    }
    return false;
}

// GL-side setup once the context is current: limits, depth convention,
// the vertex array and the two samplers (tiling colormaps repeat, impostors
// clamp so the opposite border does not bleed in).
bool init_gl(GlContext::Impl& impl, std::string& why) {
    if (epoxy_gl_version() < 33) {
        why = "OpenGL 3.3 is needed, the driver gives " + std::to_string(epoxy_gl_version() / 10) + "." +
              std::to_string(epoxy_gl_version() % 10);
        return false;
    }
    GLint rb = 0, vp[2] = {0, 0};
    GLfloat lines[2] = {1.0f, 1.0f};
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &rb);
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, vp);
    glGetFloatv(GL_ALIASED_LINE_WIDTH_RANGE, lines);
    impl.max_size = std::min({rb, vp[0], vp[1]});
    impl.max_line_width = std::max(1.0f, lines[1]);
    if (epoxy_gl_version() >= 45 || epoxy_has_gl_extension("GL_ARB_clip_control")) {
        glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
        impl.depth = {true, GL_DEPTH_COMPONENT32F};
    }
    glGenVertexArrays(1, &impl.vao);
    GLuint samplers[2];
    glGenSamplers(2, samplers);
    for (int i = 0; i < 2; ++i) {
        const GLint wrap = i == 0 ? GL_REPEAT : GL_CLAMP_TO_EDGE;
        glSamplerParameteri(samplers[i], GL_TEXTURE_WRAP_S, wrap);
        glSamplerParameteri(samplers[i], GL_TEXTURE_WRAP_T, wrap);
        glSamplerParameteri(samplers[i], GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
        glSamplerParameteri(samplers[i], GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    }
    impl.sampler_repeat = samplers[0];
    impl.sampler_clamp = samplers[1];
    const std::string err = render::gl_error_text();
    if (!err.empty()) {
        why = "OpenGL setup failed: " + err;
        return false;
    }
    return true;
}

void delete_targets(render::Framebuffers& fb) {
    const GLuint rbs[] = {fb.color, fb.depth};
    glDeleteFramebuffers(1, &fb.fbo);
    glDeleteRenderbuffers(2, rbs);
    fb = {};
}

// The target: RGBA8 colour and depth renderbuffers. False when GL reports it
// incomplete.
bool make_target(render::Framebuffers& fb, int w, int h, GLenum depth_format) {
    glGenFramebuffers(1, &fb.fbo);
    glGenRenderbuffers(1, &fb.color);
    glGenRenderbuffers(1, &fb.depth);
    glBindFramebuffer(GL_FRAMEBUFFER, fb.fbo);
    glBindRenderbuffer(GL_RENDERBUFFER, fb.color);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, fb.color);
    glBindRenderbuffer(GL_RENDERBUFFER, fb.depth);
    glRenderbufferStorage(GL_RENDERBUFFER, depth_format, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, fb.depth);
    return glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
}

}  // namespace

GlContext::Impl::~Impl() {
    if (context == EGL_NO_CONTEXT) return;
    if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
        delete_targets(fb);
        for (auto& [path, t] : textures) glDeleteTextures(1, &t.texture);
        const GLuint samplers[] = {sampler_repeat, sampler_clamp};
        glDeleteSamplers(2, samplers);
        glDeleteVertexArrays(1, &vao);
        if (scene.program) glDeleteProgram(scene.program);
        eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    eglDestroyContext(display, context);
    release_display(display);
}

bool GlContext::Impl::make_current(Diagnostics& diags) {
    if (eglGetCurrentContext() == context) return true;
    if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) return true;
    diags.error({}, "render: eglMakeCurrent failed (" + egl_error_name(eglGetError()) + ")");
    return false;
}

void GlContext::Impl::release() { eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT); }

bool GlContext::Impl::prepare_targets(int width, int height, Diagnostics& diags) {
    if (fb.width != width || fb.height != height) {
        delete_targets(fb);
        const bool ok = make_target(fb, width, height, depth.format);
        const std::string err = render::gl_error_text();
        if (!ok || !err.empty()) {
            delete_targets(fb);
            diags.error({}, "render: cannot make a " + std::to_string(width) + "x" + std::to_string(height) +
                                " framebuffer" + (err.empty() ? "" : " (" + err + ")"));
            return false;
        }
        fb.width = width;
        fb.height = height;
    }
    glBindFramebuffer(GL_FRAMEBUFFER, fb.fbo);
    glViewport(0, 0, width, height);
    return true;
}

std::vector<std::uint8_t> GlContext::Impl::read_pixels() {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fb.fbo);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    std::vector<std::uint8_t> pixels(std::size_t(fb.width) * std::size_t(fb.height) * 4);
    glReadPixels(0, 0, fb.width, fb.height, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
    return pixels;
}

namespace {

/// A texture image from its encoded bytes: PNG through libspng (as every
/// PNG the renderer reads), JPEG through stb_image. Empty, with `why` set,
/// when it is neither or broken.
Image decode_texture(std::string_view bytes, std::string& why) {
    if (!assets::is_jpeg(bytes)) {
        Image image = decode_png(bytes, &why);
        if (image.empty() && !assets::is_png(bytes)) why = "is not a PNG or JPEG image";
        return image;
    }
    assets::RgbaImage decoded;
    if (!assets::decode_image(bytes, decoded, why)) return {};
    Image image;
    image.width = decoded.width;
    image.height = decoded.height;
    image.rgba = std::move(decoded.rgba);
    return image;
}

/// A texture file (PNG or JPEG) of at most 256 MiB.
Image read_texture(const std::string& path, std::string& why) {
    InputReadOptions read;
    read.max_bytes = kMaxPngFileBytes;
    read.limit_name = "texture size limit";
    read.raise_with = nullptr;
    std::string bytes, failure;
    if (const InputStatus status = read_input_file(path, bytes, failure, read); status != InputStatus::Ok) {
        why = status == InputStatus::TooLarge ? "'" + path + "' is larger than 256 MiB" : "'" + path + "' " + failure;
        return {};
    }
    Image image = decode_texture(bytes, why);
    if (image.empty()) why = "'" + path + "' " + why;
    return image;
}

}  // namespace

GLuint GlContext::Impl::texture_for(const std::string& path, Diagnostics& diags) {
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    const std::int64_t time = ec ? 0 : std::filesystem::last_write_time(path, ec).time_since_epoch().count();
    auto [it, fresh] = textures.try_emplace(path);
    render::CachedTexture& t = it->second;
    if (!fresh && t.file_size == size && t.file_time == time) return t.texture;
    if (t.texture) glDeleteTextures(1, &t.texture);
    t = {0, size, time};
    std::string why;
    const Image image = read_texture(path, why);
    if (image.empty()) {
        diags.warning({}, "render: texture " + why + "; drawn untextured");
        return 0;
    }
    t.texture = upload_texture(image, "'" + path + "'", diags);
    return t.texture;
}

GLuint GlContext::Impl::texture_for_image(const std::string& bytes, Diagnostics& diags) {
    // Embedded images are keyed by their content (no file to stat).
    const std::string key = "embedded:" + std::to_string(fnv1a64(bytes)) + ":" + std::to_string(bytes.size());
    auto [it, fresh] = textures.try_emplace(key);
    if (!fresh) return it->second.texture;
    std::string why;
    const Image image = decode_texture(bytes, why);
    if (image.empty()) {
        diags.warning({}, "render: an embedded texture cannot be drawn (it " + why + "); drawn untextured");
        return 0;
    }
    it->second.texture = upload_texture(image, "an embedded image", diags);
    return it->second.texture;
}

GLuint GlContext::Impl::upload_texture(const Image& image, const std::string& what, Diagnostics& diags) {
    GLuint texture = 0;
    glGenTextures(1, &texture);
    glBindTexture(GL_TEXTURE_2D, texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    // Row 0 of the file goes to t = 0: uv (0, 0) is the top-left texel, as in glTF.
    glTexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8_ALPHA8, image.width, image.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                 image.rgba.data());
    {
        // llvmpipe makes the mipmaps with a blit draw: the first one leaks like a draw (gl_internal.hpp).
        [[maybe_unused]] const render::DriverAllocations driver;
        glGenerateMipmap(GL_TEXTURE_2D);
    }
    const std::string err = render::gl_error_text();
    if (!err.empty()) {
        diags.warning({}, "render: cannot upload texture " + what + " (" + err + "); drawn untextured");
        glDeleteTextures(1, &texture);
        texture = 0;
    }
    return texture;
}

GlContext::GlContext(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GlContext::~GlContext() = default;

const std::string& GlContext::description() const { return impl_->description; }
int GlContext::max_size() const { return impl_->max_size; }

std::unique_ptr<GlContext> GlContext::create(std::string* error, const GlContextOptions& options) {
    auto impl = std::make_unique<Impl>();
    std::string platform, why;
    if (!open_context(*impl, options, platform, why)) {
        if (error) *error = "no OpenGL context: " + why;
        return nullptr;
    }
    if (!init_gl(*impl, why)) {
        if (error) *error = "no usable OpenGL context (" + platform + "): " + why;
        return nullptr;  // ~Impl releases the context
    }
    impl->description = "EGL " + platform + ": " + reinterpret_cast<const char*>(glGetString(GL_RENDERER)) +
                        ", OpenGL " + reinterpret_cast<const char*>(glGetString(GL_VERSION));
    return std::unique_ptr<GlContext>(new GlContext(std::move(impl)));
}

}  // namespace proclod
