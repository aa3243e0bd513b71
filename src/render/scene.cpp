// Drawing a scene of instanced meshes: upload, grouping into draws, shading.
//
// A city has ~10^5..10^6 leaves: instanced assets (windows, doors) and
// world-space geometry made by the rules (one small mesh per facade shape).
// Draw calls, not triangles, are what costs on llvmpipe, so:
// - every mesh is uploaded once into one shared vertex/index buffer (indices
//   rebased to the shared vertex buffer);
// - a mesh used by many leaves is one instanced draw per (mesh, material)
//   with a per-instance matrix and colour;
// - meshes used once with an identity transform (world-space geometry) are
//   laid out contiguously by (material, colour) and drawn as one range.
//
// Shading is in the shaders below; see Lighting in render.hpp.
#include "render/gl_internal.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <tuple>

namespace proclod::render {

namespace {

// ---------------------------------------------------------------- shaders

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec4 a_m0;
layout(location = 4) in vec4 a_m1;
layout(location = 5) in vec4 a_m2;
layout(location = 6) in vec4 a_m3;
layout(location = 7) in vec4 a_color;
uniform mat4 u_view_proj;
out vec3 v_world;
out vec3 v_normal;
out vec2 v_uv;
flat out vec4 v_color;
void main() {
    mat4 m = mat4(a_m0, a_m1, a_m2, a_m3);
    vec4 w = m * vec4(a_position, 1.0);
    // The cofactor matrix transforms normals like the inverse transpose (up
    // to a scale the fragment shader normalises away), without an inverse.
    mat3 l = mat3(m);
    mat3 cof = mat3(cross(l[1], l[2]), cross(l[2], l[0]), cross(l[0], l[1]));
    v_world = w.xyz / w.w;
    v_normal = cof * a_normal;
    v_uv = a_uv;
    v_color = a_color;
    gl_Position = u_view_proj * w;
}
)";

constexpr const char* kFragmentShader = R"(#version 330 core
in vec3 v_world;
in vec3 v_normal;
in vec2 v_uv;
flat in vec4 v_color;
uniform vec3 u_eye;
uniform vec3 u_view_dir;
uniform bool u_ortho;
uniform vec4 u_base_color;   // linear
uniform bool u_has_texture;
uniform int u_alpha_mode;    // 0 opaque, 1 mask (cutoff 0.5), 2 blend
uniform sampler2D u_texture; // sRGB texture: samples are linear
uniform vec3 u_light;        // unit, towards the light
uniform float u_ambient;
uniform float u_diffuse;
uniform bool u_wire;
uniform vec3 u_wire_color;   // sRGB
out vec4 frag;
vec3 to_srgb(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
void main() {
    if (u_wire) { frag = vec4(u_wire_color, 1.0); return; }
    vec4 base = u_base_color;
    if (u_has_texture) base *= texture(u_texture, v_uv);
    if (u_alpha_mode == 1 && base.a < 0.5) discard;
    if (v_color.a > 0.5) base.rgb = v_color.rgb;
    vec3 n = v_normal;
    // Meshes without normals store zeros: shade them flat.
    if (dot(n, n) < 1e-20) n = cross(dFdx(v_world), dFdy(v_world));
    n = normalize(n);
    vec3 to_eye = u_ortho ? -u_view_dir : u_eye - v_world;
    if (dot(n, to_eye) < 0.0) n = -n;  // lit from both sides
    float light = u_ambient + u_diffuse * max(dot(n, u_light), 0.0);
    frag = vec4(to_srgb(base.rgb * light), u_alpha_mode == 2 ? clamp(base.a, 0.0, 1.0) : 1.0);
}
)";

GLuint compile(GLenum kind, const char* source, std::string& log) {
    const GLuint s = glCreateShader(kind);
    glShaderSource(s, 1, &source, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char buf[2048] = {};
        glGetShaderInfoLog(s, sizeof buf - 1, nullptr, buf);
        log += buf;
        glDeleteShader(s);
        return 0;
    }
    return s;
}

}  // namespace

GLuint build_program(const char* vertex, const char* fragment, std::string& log) {
    const GLuint vs = compile(GL_VERTEX_SHADER, vertex, log);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment, log);
    if (!vs || !fs) {
        glDeleteShader(vs);
        glDeleteShader(fs);
        return 0;
    }
    const GLuint p = glCreateProgram();
    glAttachShader(p, vs);
    glAttachShader(p, fs);
    glLinkProgram(p);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        char buf[2048] = {};
        glGetProgramInfoLog(p, sizeof buf - 1, nullptr, buf);
        log += buf;
        glDeleteProgram(p);
        return 0;
    }
    return p;
}

namespace {

// ---------------------------------------------------------------- planning

/// One draw call: `count` indices from `first` of the shared index buffer,
/// instances [first_instance, first_instance + instances).
struct Draw {
    std::uint64_t first = 0;
    std::uint64_t count = 0;
    std::uint32_t material = 0;
    std::uint32_t first_instance = 0;
    std::uint32_t instances = 0;
    bool has_uvs = false;
    bool translucent = false;
};

/// Where each mesh goes in the shared buffers, and the draws.
struct Plan {
    std::vector<std::uint32_t> order;       ///< meshes in index-buffer order
    std::vector<std::uint32_t> base_vertex; ///< per mesh
    std::vector<std::uint64_t> first_index; ///< per mesh
    std::uint64_t vertices = 0, indices = 0;
    std::vector<Draw> draws;
    std::vector<float> instance_data;       ///< 20 floats per instance: matrix, colour
};

constexpr std::size_t kInstanceFloats = 20;
/// Merged ranges are split below this many indices (GLsizei is 32-bit).
constexpr std::uint64_t kMaxMergedIndices = 1u << 28;

bool mesh_usable(const TriMesh& m) {
    if (m.indices.size() < 3 || m.positions.empty()) return false;
    const std::uint32_t n = std::uint32_t(std::min<std::size_t>(m.positions.size(), 0xffffffffu));
    return std::all_of(m.indices.begin(), m.indices.end(), [n](std::uint32_t i) { return i < n; });
}

bool mesh_has_uvs(const TriMesh& m) { return !m.uvs.empty() && m.uvs.size() == m.positions.size(); }

const Material& material_of(const SceneInput& s, std::uint32_t i) {
    static const Material kDefault;
    return i < s.materials.size() ? s.materials[i] : kDefault;
}

bool translucent(const Material& m) { return !m.alpha_mask && m.color.a < 1.0f; }

void push_instance(Plan& plan, const glm::mat4& m, const glm::vec4& color) {
    const float* p = &m[0][0];
    plan.instance_data.insert(plan.instance_data.end(), p, p + 16);
    plan.instance_data.insert(plan.instance_data.end(), &color[0], &color[0] + 4);
}

// Gives mesh `m` its place in the shared buffers (once).
void place(Plan& plan, const SceneInput& s, std::uint32_t m) {
    if (plan.first_index[m] != ~std::uint64_t(0)) return;
    plan.order.push_back(m);
    plan.base_vertex[m] = std::uint32_t(plan.vertices);
    plan.first_index[m] = plan.indices;
    plan.vertices += s.meshes[m].positions.size();
    plan.indices += s.meshes[m].indices.size() / 3 * 3;
}

using BatchKey = std::tuple<std::uint32_t, bool, std::uint32_t, std::uint32_t, std::uint32_t, std::uint32_t, int>;

BatchKey batch_key(const Instance& in, bool uvs, int chunk) {
    std::uint32_t c[4];
    std::memcpy(c, &in.color[0], sizeof c);
    return {in.material, uvs, c[0], c[1], c[2], c[3], chunk};
}

// Single-use identity meshes, merged per (material, uvs, colour).
void plan_merged(Plan& plan, const SceneInput& s, const std::vector<std::uint32_t>& merged) {
    std::map<BatchKey, std::vector<std::uint32_t>> batches;
    std::map<BatchKey, std::uint64_t> sizes;
    for (std::uint32_t i : merged) {
        const Instance& in = s.instances[i];
        const bool uvs = mesh_has_uvs(s.meshes[in.mesh]);
        int chunk = 0;
        while (sizes[batch_key(in, uvs, chunk)] >= kMaxMergedIndices) ++chunk;
        const BatchKey key = batch_key(in, uvs, chunk);
        batches[key].push_back(i);
        sizes[key] += s.meshes[in.mesh].indices.size();
    }
    for (const auto& [key, list] : batches) {
        Draw d;
        d.first = plan.indices;
        for (std::uint32_t i : list) place(plan, s, s.instances[i].mesh);
        d.count = plan.indices - d.first;
        const Instance& in = s.instances[list.front()];
        d.material = in.material;
        d.has_uvs = std::get<1>(key);
        d.translucent = translucent(material_of(s, in.material));
        d.first_instance = std::uint32_t(plan.instance_data.size() / kInstanceFloats);
        d.instances = 1;
        push_instance(plan, s.world_transform, in.color);
        plan.draws.push_back(d);
    }
}

// Everything else: one instanced draw per (mesh, material).
void plan_instanced(Plan& plan, const SceneInput& s, const std::vector<std::uint32_t>& rest) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> groups;
    for (std::uint32_t i : rest) groups[{s.instances[i].mesh, s.instances[i].material}].push_back(i);
    for (const auto& [key, list] : groups) {
        place(plan, s, key.first);
        Draw d;
        d.first = plan.first_index[key.first];
        d.count = s.meshes[key.first].indices.size() / 3 * 3;
        d.material = key.second;
        d.has_uvs = mesh_has_uvs(s.meshes[key.first]);
        d.translucent = translucent(material_of(s, key.second));
        d.first_instance = std::uint32_t(plan.instance_data.size() / kInstanceFloats);
        d.instances = std::uint32_t(list.size());
        for (std::uint32_t i : list) push_instance(plan, s.instances[i].transform, s.instances[i].color);
        plan.draws.push_back(d);
    }
}

Plan make_plan(const SceneInput& s, Diagnostics& diags) {
    const std::size_t n = s.meshes.size();
    std::vector<std::uint32_t> uses(n, 0);
    std::vector<std::int8_t> usable(n, -1);  // -1 unknown
    std::vector<std::uint32_t> valid;
    for (std::uint32_t i = 0; i < s.instances.size(); ++i) {
        const std::uint32_t m = s.instances[i].mesh;
        if (m >= n) continue;
        if (usable[m] < 0) {
            usable[m] = mesh_usable(s.meshes[m]);
            if (!usable[m] && s.meshes[m].indices.size() >= 3 && !s.meshes[m].positions.empty())
                diags.warning({}, "render: mesh " + std::to_string(m) + " has indices past its vertices; skipped");
        }
        if (!usable[m]) continue;
        ++uses[m];
        valid.push_back(i);
    }
    std::vector<std::uint32_t> merged, rest;
    for (std::uint32_t i : valid)
        (uses[s.instances[i].mesh] == 1 && s.instances[i].world_space ? merged : rest).push_back(i);
    Plan plan;
    plan.base_vertex.assign(n, 0);
    plan.first_index.assign(n, ~std::uint64_t(0));
    plan_merged(plan, s, merged);
    plan_instanced(plan, s, rest);
    // Opaque first (translucent blends over them), grouped by material.
    std::stable_sort(plan.draws.begin(), plan.draws.end(), [](const Draw& a, const Draw& b) {
        return std::tie(a.translucent, a.material) < std::tie(b.translucent, b.material);
    });
    return plan;
}

// ---------------------------------------------------------------- upload

/// The scene's GL buffers, deleted with it.
struct Buffers {
    GLuint positions = 0, normals = 0, uvs = 0, indices = 0, instances = 0;
    Buffers() {
        glGenBuffers(1, &positions);
        glGenBuffers(1, &normals);
        glGenBuffers(1, &uvs);
        glGenBuffers(1, &indices);
        glGenBuffers(1, &instances);
    }
    ~Buffers() {
        const GLuint all[] = {positions, normals, uvs, indices, instances};
        glDeleteBuffers(5, all);
    }
    Buffers(const Buffers&) = delete;
    Buffers& operator=(const Buffers&) = delete;
};

// Maps a new buffer of `bytes` for writing; nullptr when GL cannot.
void* map_new(GLenum target, GLuint buffer, std::uint64_t bytes) {
    glBindBuffer(target, buffer);
    glBufferData(target, GLsizeiptr(std::max<std::uint64_t>(bytes, 4)), nullptr, GL_STATIC_DRAW);
    return glMapBufferRange(target, 0, GLsizeiptr(std::max<std::uint64_t>(bytes, 4)),
                            GL_MAP_WRITE_BIT | GL_MAP_INVALIDATE_BUFFER_BIT);
}

// Copies one mesh's vertex attributes, zeros where it has none (the shader
// reads a zero normal as "shade flat").
void copy_vertices(const TriMesh& m, std::uint32_t base, glm::vec3* pos, glm::vec3* nrm, glm::vec2* uv) {
    const std::size_t n = m.positions.size();
    std::copy(m.positions.begin(), m.positions.end(), pos + base);
    if (m.normals.size() == n) std::copy(m.normals.begin(), m.normals.end(), nrm + base);
    else std::fill(nrm + base, nrm + base + n, glm::vec3(0.0f));
    if (m.uvs.size() == n) std::copy(m.uvs.begin(), m.uvs.end(), uv + base);
    else std::fill(uv + base, uv + base + n, glm::vec2(0.0f));
}

/// The shared buffers, mapped for writing (nullptr where GL refused).
struct Mapped {
    glm::vec3* positions = nullptr;
    glm::vec3* normals = nullptr;
    glm::vec2* uvs = nullptr;
    std::uint32_t* indices = nullptr;
};

Mapped map_all(const Plan& plan, const Buffers& b) {
    const std::uint64_t v = plan.vertices;
    Mapped m;
    m.positions = static_cast<glm::vec3*>(map_new(GL_ARRAY_BUFFER, b.positions, v * sizeof(glm::vec3)));
    m.normals = static_cast<glm::vec3*>(map_new(GL_ARRAY_BUFFER, b.normals, v * sizeof(glm::vec3)));
    m.uvs = static_cast<glm::vec2*>(map_new(GL_ARRAY_BUFFER, b.uvs, v * sizeof(glm::vec2)));
    m.indices = static_cast<std::uint32_t*>(
        map_new(GL_ELEMENT_ARRAY_BUFFER, b.indices, plan.indices * sizeof(std::uint32_t)));
    return m;
}

// Unmaps what was mapped; false when a buffer was not mapped or its data
// was lost meanwhile.
bool unmap_all(const Mapped& m, const Buffers& b) {
    const std::pair<GLenum, GLuint> buffers[] = {{GL_ARRAY_BUFFER, b.positions}, {GL_ARRAY_BUFFER, b.normals},
                                                 {GL_ARRAY_BUFFER, b.uvs}, {GL_ELEMENT_ARRAY_BUFFER, b.indices}};
    const void* ptrs[] = {m.positions, m.normals, m.uvs, m.indices};
    bool ok = true;
    for (int i = 0; i < 4; ++i) {
        if (!ptrs[i]) {
            ok = false;
            continue;
        }
        glBindBuffer(buffers[i].first, buffers[i].second);
        ok = glUnmapBuffer(buffers[i].first) == GL_TRUE && ok;
    }
    return ok;
}

bool upload(const SceneInput& s, const Plan& plan, const Buffers& b) {
    const Mapped m = map_all(plan, b);
    if (m.positions && m.normals && m.uvs && m.indices) {
        for (std::uint32_t mesh : plan.order) {
            const std::uint32_t base = plan.base_vertex[mesh];
            copy_vertices(s.meshes[mesh], base, m.positions, m.normals, m.uvs);
            const std::vector<std::uint32_t>& in = s.meshes[mesh].indices;
            std::uint32_t* out = m.indices + plan.first_index[mesh];
            const std::size_t count = in.size() / 3 * 3;
            for (std::size_t k = 0; k < count; ++k) out[k] = in[k] + base;
        }
    }
    const bool ok = unmap_all(m, b);
    glBindBuffer(GL_ARRAY_BUFFER, b.instances);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(std::max<std::size_t>(plan.instance_data.size() * sizeof(float), 4)),
                 plan.instance_data.empty() ? nullptr : plan.instance_data.data(), GL_STATIC_DRAW);
    return ok;
}

// Binds the per-vertex attributes (locations 0..2) and the index buffer.
void bind_vertices(const Buffers& b) {
    const std::pair<GLuint, GLint> attrs[] = {{b.positions, 3}, {b.normals, 3}, {b.uvs, 2}};
    for (GLuint loc = 0; loc < 3; ++loc) {
        glBindBuffer(GL_ARRAY_BUFFER, attrs[loc].first);
        glEnableVertexAttribArray(loc);
        glVertexAttribPointer(loc, attrs[loc].second, GL_FLOAT, GL_FALSE, 0, nullptr);
        glVertexAttribDivisor(loc, 0);
    }
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b.indices);
    glBindBuffer(GL_ARRAY_BUFFER, b.instances);
    for (GLuint loc = 3; loc < 8; ++loc) {
        glEnableVertexAttribArray(loc);
        glVertexAttribDivisor(loc, 1);
    }
}

// Points the per-instance attributes (locations 3..7) at a draw's first
// instance: GL 3.3 has no base-instance draw.
void bind_instances(std::uint32_t first_instance) {
    const std::size_t stride = kInstanceFloats * sizeof(float);
    for (GLuint k = 0; k < 5; ++k) {
        const std::size_t offset = first_instance * stride + k * 4 * sizeof(float);
        glVertexAttribPointer(3 + k, 4, GL_FLOAT, GL_FALSE, GLsizei(stride), reinterpret_cast<const void*>(offset));
    }
}

// ---------------------------------------------------------------- drawing

void set_frame_uniforms(const SceneProgram& p, const ViewSetup& v, const DrawSettings& s) {
    glUniformMatrix4fv(p.view_proj, 1, GL_FALSE, &v.view_proj[0][0]);
    glUniform3fv(p.eye, 1, &v.eye[0]);
    glUniform3fv(p.view_dir, 1, &v.forward[0]);
    glUniform1i(p.ortho, v.ortho ? 1 : 0);
    glm::vec3 light = s.lighting.direction;
    const float len = glm::length(light);
    light = len > 0.0f ? light / len : glm::vec3(0.0f, 1.0f, 0.0f);
    glUniform3fv(p.light, 1, &light[0]);
    glUniform1f(p.ambient, s.lighting.ambient);
    glUniform1f(p.diffuse, s.lighting.diffuse);
    const glm::vec3 wire = glm::vec3(s.wire_color) / 255.0f;
    glUniform3fv(p.wire_color, 1, &wire[0]);
    glUniform1i(p.texture, 0);
    glUniform1i(p.wire, 0);
}

void set_material(GlContext::Impl& ctx, const SceneInput& s, const Draw& d, const DrawSettings& set,
                  Diagnostics& diags) {
    const Material& m = material_of(s, d.material);
    glUniform4fv(ctx.scene.base_color, 1, &m.color[0]);
    glUniform1i(ctx.scene.alpha_mode, m.alpha_mask ? 1 : translucent(m) ? 2 : 0);
    GLuint tex = 0;
    if (set.textures && d.has_uvs && !m.texture_file.empty()) tex = ctx.texture_for(m.texture_file, diags);
    else if (set.textures && d.has_uvs && m.texture_image) tex = ctx.texture_for_image(*m.texture_image, diags);
    glUniform1i(ctx.scene.has_texture, tex ? 1 : 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, tex);
    glBindSampler(0, m.alpha_mask ? ctx.sampler_clamp : ctx.sampler_repeat);
}

void issue(const Draw& d) {
    bind_instances(d.first_instance);
    [[maybe_unused]] const DriverAllocations driver;
    glDrawElementsInstanced(GL_TRIANGLES, GLsizei(d.count), GL_UNSIGNED_INT,
                            reinterpret_cast<const void*>(d.first * sizeof(std::uint32_t)), GLsizei(d.instances));
}

void clear(const GlContext::Impl& ctx, const DrawSettings& s) {
    // The clear colour is premultiplied, like everything blending leaves over it.
    const float a = s.background.a / 255.0f;
    glClearColor(s.background.r / 255.0f * a, s.background.g / 255.0f * a, s.background.b / 255.0f * a, a);
    glClearDepth(ctx.depth.reversed ? 0.0 : 1.0);
    glDepthMask(GL_TRUE);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void draw_filled(GlContext::Impl& ctx, const SceneInput& s, const Plan& plan, const DrawSettings& set,
                 Diagnostics& diags) {
    const bool rev = ctx.depth.reversed;
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(rev ? GL_GREATER : GL_LESS);
    glDisable(GL_CULL_FACE);
    if (set.wireframe) {
        // Push the faces back so their own edges pass the depth test.
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(rev ? -1.0f : 1.0f, rev ? -1.0f : 1.0f);
    }
    bool blending = false;
    for (const Draw& d : plan.draws) {
        if (d.translucent && !blending) {
            blending = true;
            glEnable(GL_BLEND);
            glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
            glDepthMask(GL_FALSE);
        }
        set_material(ctx, s, d, set, diags);
        issue(d);
    }
    glDisable(GL_BLEND);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDepthMask(GL_TRUE);
}

// `width` in target pixels: the supersampling factor, so that lines are one
// output pixel wide.
void draw_wires(GlContext::Impl& ctx, const Plan& plan, float width) {
    glDepthFunc(ctx.depth.reversed ? GL_GEQUAL : GL_LEQUAL);
    glDepthMask(GL_FALSE);
    glLineWidth(std::min(width, ctx.max_line_width));
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    glUniform1i(ctx.scene.wire, 1);
    for (const Draw& d : plan.draws) issue(d);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glLineWidth(1.0f);
    glUniform1i(ctx.scene.wire, 0);
    glDepthMask(GL_TRUE);
}

}  // namespace

namespace {

std::vector<std::uint8_t> draw_current(GlContext::Impl& ctx, const SceneInput& scene, const ViewSetup& view,
                                       const DrawSettings& settings, Diagnostics& diags) {
    if (!ctx.ensure_program(diags)) return {};
    gl_error_text();  // start from a clean error queue
    const int n = std::max(1, settings.supersample);
    if (!ctx.prepare_targets(settings.width * n, settings.height * n, diags)) return {};
    const Plan plan = make_plan(scene, diags);
    if (plan.vertices > 0xffffffffu) {
        diags.error({}, "render: " + std::to_string(plan.vertices) +
                            " distinct vertices; at most 2^32 - 1 can be drawn");
        return {};
    }
    std::vector<std::uint8_t> pixels;
    {
        Buffers buffers;
        glBindVertexArray(ctx.vao);
        if (!upload(scene, plan, buffers)) {
            diags.error({}, "render: cannot upload " + std::to_string(plan.vertices) + " vertices (" +
                                gl_error_text() + ")");
            return {};
        }
        bind_vertices(buffers);
        glUseProgram(ctx.scene.program);
        set_frame_uniforms(ctx.scene, view, settings);
        clear(ctx, settings);
        draw_filled(ctx, scene, plan, settings, diags);
        if (settings.wireframe) draw_wires(ctx, plan, float(n));
        pixels = ctx.read_pixels();
        glBindVertexArray(0);
    }
    const std::string err = gl_error_text();
    if (!err.empty()) {
        diags.error({}, "render: OpenGL failed (" + err + ")");
        return {};
    }
    if (n > 1) pixels = box_filter(pixels, settings.width, settings.height, n);
    if (settings.background.a < 255) unpremultiply(pixels);
    return pixels;
}

}  // namespace

std::vector<std::uint8_t> draw_scene(GlContext::Impl& ctx, const SceneInput& scene, const ViewSetup& view,
                                     const DrawSettings& settings, Diagnostics& diags) {
    if (!ctx.make_current(diags)) return {};
    std::vector<std::uint8_t> pixels = draw_current(ctx, scene, view, settings, diags);
    ctx.release();
    return pixels;
}

}  // namespace proclod::render

namespace proclod {

bool GlContext::Impl::ensure_program(Diagnostics& diags) {
    if (scene.program) return true;
    std::string log;
    const GLuint p = render::build_program(render::kVertexShader, render::kFragmentShader, log);
    if (!p) {
        diags.error({}, "render: the scene shader does not build: " + log);
        return false;
    }
    scene.program = p;
    const auto at = [p](const char* name) { return glGetUniformLocation(p, name); };
    scene.view_proj = at("u_view_proj");
    scene.eye = at("u_eye");
    scene.view_dir = at("u_view_dir");
    scene.ortho = at("u_ortho");
    scene.base_color = at("u_base_color");
    scene.has_texture = at("u_has_texture");
    scene.alpha_mode = at("u_alpha_mode");
    scene.texture = at("u_texture");
    scene.light = at("u_light");
    scene.ambient = at("u_ambient");
    scene.diffuse = at("u_diffuse");
    scene.wire = at("u_wire");
    scene.wire_color = at("u_wire_color");
    return true;
}

}  // namespace proclod
