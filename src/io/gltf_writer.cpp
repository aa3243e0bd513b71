// glTF 2.0 writer: binary GLB, or .gltf JSON with the buffer embedded as a
// base64 data URI (Khronos glTF 2.0 specification: 3.6 binary data, 3.7
// geometry, 3.9 materials, 4.4 GLB file format).
//
// Layout: node 0 is a root named "proclod" whose children are one node per
// Leaf (leaf i is node i + 1). Each (mesh, material) pair in use becomes one
// glTF mesh, so a mesh used by many leaves is stored once and referenced by
// many nodes (instancing). A mesh used with several materials is still stored
// once in the buffer: its glTF meshes share the accessors. The buffer holds
// one bufferView per kind of data (positions, normals, uvs, indices).
//
// Textures: a material whose texture_file is a readable PNG or JPEG gets it
// as its base colour texture. Each distinct file is embedded once, as a
// bufferView of the same buffer after the geometry (GLB: in the BIN chunk;
// .gltf: inside the base64 data URI), however many materials use it. A
// textured material also has an untextured variant, for primitives without
// uvs (a baseColorTexture needs TEXCOORD_0 on every primitive that uses it).
//
// The JSON text is assembled by hand, with nlohmann-json escaping the strings:
// a city has ~1M nodes and a JSON DOM of that size would cost gigabytes and
// seconds. Repeated pieces (rule names, tag lists, asset paths) are escaped
// once and reused; every leaf costs O(1) apart from the mesh it first uses.
// The file is written as a list of pieces, so the binary data is not copied.
#include "proclod/io.hpp"
#include "io/stage.hpp"
#include "core/paths.hpp"
#include "core/files.hpp"
#include "geometry/mesh.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <new>
#include <unordered_map>
#include <utility>

namespace proclod {

namespace {

static_assert(std::endian::native == std::endian::little,
              "glTF buffers are little endian and are written in host byte order");

constexpr int kComponentFloat = 5126;
constexpr int kComponentUnsignedShort = 5123;
constexpr int kComponentUnsignedInt = 5125;
constexpr int kTargetArrayBuffer = 34962;
constexpr int kTargetElementArrayBuffer = 34963;
constexpr std::uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t kGlbVersion = 2;
constexpr std::uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kChunkBin = 0x004E4942;   // "BIN\0"
constexpr int kFilterLinear = 9729;
constexpr int kFilterLinearMipmapLinear = 9987;
constexpr int kWrapClampToEdge = 33071;
constexpr int kWrapRepeat = 10497;
constexpr std::uintmax_t kMaxImageBytes = std::uintmax_t{64} << 20;  // 64 MiB

// ---------------------------------------------------------------- JSON text

void append_uint(std::string& out, std::uint64_t v) {
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

// Shortest text that reads back as the same value; JSON has no NaN or
// infinity, so those (which a valid model never has) are written as 0.
template <class Real>
void append_real(std::string& out, Real v) {
    if (!std::isfinite(v)) v = 0;
    char buf[40];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

std::string json_quoted(std::string_view s) {
    // `replace` turns invalid UTF-8 (e.g. a Latin-1 rule file) into U+FFFD
    // instead of throwing.
    return nlohmann::json(std::string(s)).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// A JSON array assembled item by item: next() opens an item.
struct JsonArray {
    std::string text;
    std::size_t size = 0;
    std::string& next() {
        if (size++ > 0) text += ',';
        return text;
    }
};

// Base64 (RFC 4648) of a byte stream given in pieces.
class Base64Writer {
public:
    explicit Base64Writer(std::string& out) : out_(out) {}
    void add(std::string_view bytes) {
        for (char c : bytes) {
            bits_ = bits_ << 8 | static_cast<std::uint8_t>(c);
            if (++held_ == 3) {
                emit(4);
                held_ = 0;
                bits_ = 0;
            }
        }
    }
    void finish() {
        if (held_ == 0) return;
        bits_ <<= 8 * (3 - held_);
        emit(held_ + 1);
        out_.append(static_cast<std::size_t>(3 - held_), '=');
    }

private:
    void emit(int digits) {
        static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        for (int i = 0; i < digits; ++i) out_ += kDigits[(bits_ >> (18 - 6 * i)) & 63];
    }
    std::string& out_;
    std::uint32_t bits_ = 0;
    int held_ = 0;
};

void append_u32(std::string& out, std::uint32_t v) {
    char bytes[4];
    std::memcpy(bytes, &v, 4);
    out.append(bytes, 4);
}

void put_u32(std::string& out, std::size_t at, std::uint32_t v) { std::memcpy(out.data() + at, &v, 4); }

constexpr std::size_t round_up4(std::size_t n) { return (n + 3) & ~std::size_t{3}; }

// ---------------------------------------------------------------- geometry

bool is_identity(const glm::mat4& m) { return m == glm::mat4(1.0f); }

// glTF requires a node matrix to be decomposable into translation, rotation
// and scale (TRS): affine, with orthogonal, non-zero linear columns. A matrix
// that is TRS up to rounding (any rotation in float is) is written with its
// columns re-orthogonalized (Gram-Schmidt, lengths kept), because the Khronos
// validator's decompose-recompose test is stricter than float rounding at
// large scales. Returns false for a matrix that is not TRS at all (shear,
// projection, zero scale), whose leaf then gets its vertices baked.
bool trs_matrix(const glm::mat4& m, glm::mat4& out) {
    if (m[0][3] != 0 || m[1][3] != 0 || m[2][3] != 0 || m[3][3] != 1) return false;
    glm::dvec3 c[3] = {glm::dvec3(m[0]), glm::dvec3(m[1]), glm::dvec3(m[2])};
    double len[3];
    for (int i = 0; i < 3; ++i) {
        len[i] = glm::length(c[i]);
        if (!(len[i] > 0) || !std::isfinite(len[i])) return false;
        c[i] /= len[i];
    }
    constexpr double kTolerance = 1e-5;  // cosine of the angle between columns
    if (std::abs(glm::dot(c[0], c[1])) > kTolerance || std::abs(glm::dot(c[1], c[2])) > kTolerance ||
        std::abs(glm::dot(c[0], c[2])) > kTolerance)
        return false;
    c[1] = glm::normalize(c[1] - glm::dot(c[1], c[0]) * c[0]);
    c[2] = glm::normalize(c[2] - glm::dot(c[2], c[0]) * c[0] - glm::dot(c[2], c[1]) * c[1]);
    out = m;
    for (int i = 0; i < 3; ++i) out[i] = glm::vec4(glm::vec3(c[i] * len[i]), 0.0f);
    return true;
}

// Normals as glTF wants them, unit length: the mesh's own, normalized, or,
// when it has none, area-weighted vertex normals (geometry::vertex_normals).
void output_normals(const TriMesh& mesh, std::vector<glm::vec3>& normals) {
    normals.clear();
    if (mesh.normals.size() == mesh.positions.size()) {
        for (const glm::vec3& n : mesh.normals) normals.push_back(geometry::unit_or(n, glm::vec3(0.0f, 1.0f, 0.0f)));
        return;
    }
    geometry::vertex_normals(mesh.positions, mesh.indices, normals);
}

// A copy of `mesh` with `m` applied, for the rare leaf whose transform glTF
// cannot store (shear, projection, zero scale).
TriMesh bake(const TriMesh& mesh, const glm::mat4& m) {
    TriMesh out;
    out.positions.reserve(mesh.positions.size());
    for (const glm::vec3& p : mesh.positions) {
        const glm::vec4 q = m * glm::vec4(p, 1.0f);
        out.positions.push_back(q.w != 0.0f && q.w != 1.0f ? glm::vec3(q) / q.w : glm::vec3(q));
    }
    const glm::mat3 linear(m);
    const float det = glm::determinant(linear);
    if (mesh.normals.size() == mesh.positions.size() && det != 0.0f && std::isfinite(det)) {
        const glm::mat3 normal_matrix = glm::transpose(glm::inverse(linear));
        out.normals.reserve(mesh.normals.size());
        for (const glm::vec3& n : mesh.normals) out.normals.push_back(normal_matrix * n);
    }
    out.uvs = mesh.uvs;
    out.indices = mesh.indices;
    // A mirroring matrix on a node makes viewers flip the winding (glTF 3.7.4);
    // once baked, the triangles must be flipped here instead.
    if (det < 0.0f)
        for (std::size_t i = 0; i + 2 < out.indices.size(); i += 3) std::swap(out.indices[i + 1], out.indices[i + 2]);
    return out;
}

// ---------------------------------------------------------------- images

// An image file to embed: its bytes, zero padded to 4 (bufferViews of the
// buffer start on 4 bytes), and its unpadded size.
struct EmbeddedImage {
    std::string bytes;
    std::size_t size = 0;
    const char* mime = nullptr;
};

// The MIME type of a PNG or JPEG image by its signature, or nullptr.
const char* image_mime_type(std::string_view head) {
    static constexpr char kPng[] = "\x89PNG\r\n\x1a\n";
    if (head.size() >= 8 && head.substr(0, 8) == std::string_view(kPng, 8)) return "image/png";
    if (head.size() >= 3 && head.substr(0, 3) == "\xff\xd8\xff") return "image/jpeg";
    return nullptr;
}

// Reads a PNG or JPEG file; on failure returns false and says why in `why`
// (text that follows the file name in a message).
bool read_image(const std::string& file, EmbeddedImage& image, std::string& why) {
    std::error_code ec;
    const std::filesystem::file_status status = std::filesystem::status(file, ec);
    if (status.type() == std::filesystem::file_type::not_found) {
        why = "does not exist";
        return false;
    }
    if (ec) {
        why = "cannot be read (" + ec.message() + ")";
        return false;
    }
    if (!std::filesystem::is_regular_file(status)) {
        why = "is not a regular file";
        return false;
    }
    const std::uintmax_t size = std::filesystem::file_size(file, ec);
    if (ec) {
        why = "cannot be read (" + ec.message() + ")";
        return false;
    }
    if (size > kMaxImageBytes) {
        why = "is larger than 64 MiB";
        return false;
    }
    errno = 0;
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        why = "cannot be read (" + std::string(errno ? std::strerror(errno) : "open failed") + ")";
        return false;
    }
    image.size = static_cast<std::size_t>(size);
    image.bytes.assign(round_up4(image.size), '\0');
    in.read(image.bytes.data(), static_cast<std::streamsize>(image.size));
    if (static_cast<std::uintmax_t>(in.gcount()) != size) {
        why = "cannot be read (short read)";
        return false;
    }
    image.mime = image_mime_type(std::string_view(image.bytes).substr(0, image.size));
    if (!image.mime) {
        why = "is not a PNG or JPEG image";
        return false;
    }
    return true;
}

// ---------------------------------------------------------------- builder

// The binary buffer is kept in sections, one per kind of data, and each
// section is one bufferView shared by all accessors of that kind: one view per
// accessor would cost ~300 MB of JSON for a million small meshes. Sections are
// laid out in the buffer in the order they are first used, each padded to 4.
enum Section { kPositions, kNormals, kTexcoords, kIndices32, kIndices16, kSectionCount };
constexpr int kSectionTarget[kSectionCount] = {kTargetArrayBuffer, kTargetArrayBuffer, kTargetArrayBuffer,
                                               kTargetElementArrayBuffer, kTargetElementArrayBuffer};
// glTF wants byteStride on vertex views that several accessors share (and
// forbids it on index views).
constexpr int kSectionStride[kSectionCount] = {sizeof(glm::vec3), sizeof(glm::vec3), sizeof(glm::vec2), 0, 0};

// Accessor indices of one stored mesh; -1 = attribute absent.
struct Geometry {
    int position = -1;
    int normal = -1;
    int texcoord = -1;
    int indices = -1;
};

// Builds the file as a list of pieces (JSON text, then binary sections), so
// that nothing large is copied into one buffer before it is written.
class GltfBuilder {
public:
    GltfBuilder(const Model& model, Diagnostics& diags, bool binary);
    void add_leaves();
    /// The file's bytes, in order; empty (and reported) when GLB's 4 GiB
    /// limit is exceeded. Views into this builder: keep it alive.
    std::vector<std::string_view> finish(const std::string& path);

private:
    void reserve_buffers();
    void add_leaf(std::size_t index, const Leaf& leaf);
    void append_extras(std::string& out, const Leaf& leaf) const;
    int mesh_for_leaf(std::size_t index, const Leaf& leaf, bool baked);
    int geometry_for_mesh(std::size_t mesh);
    int add_geometry(const TriMesh& mesh, std::size_t mesh_index, std::size_t baked_leaf = kNotBaked);
    static constexpr std::size_t kNotBaked = std::numeric_limits<std::size_t>::max();
    int add_accessor(Section section, const void* data, std::size_t bytes, int component, std::size_t count,
                     const char* type, const std::string& min_max = {});
    int material_for(std::uint32_t material, bool has_uvs);
    int add_material(std::size_t slot, int texture);
    int texture_for(const Material& material);
    int image_for_file(const std::string& file);
    int sampler_for(bool clamp);
    int gltf_mesh(int geometry, int material, std::int32_t asset);
    std::size_t layout_sections();

    const Model& model_;
    Diagnostics& diags_;
    const bool binary_;
    std::string head_;  ///< GLB header placeholder, the JSON up to and including the nodes
    JsonArray meshes_, materials_, accessors_, samplers_, textures_;
    std::string sections_[kSectionCount];
    int view_of_section_[kSectionCount] = {-1, -1, -1, -1, -1};
    std::vector<Section> view_order_;
    std::string views_json_, buffer_json_, tail_;
    std::vector<int> geometry_of_mesh_;                    ///< model mesh -> geometry; -1 none yet, -2 unusable
    std::vector<Geometry> geometries_;
    /// Model material (+ default) -> glTF material: [0] untextured, [1] for
    /// primitives with uvs (== [0] when the material has no usable texture).
    std::vector<std::array<int, 2>> material_of_slot_;
    std::vector<EmbeddedImage> images_;                    ///< glTF image i, stored after the sections
    std::unordered_map<std::string, int> image_of_file_;   ///< normalized path -> image; -1 unusable
    std::unordered_map<std::uint64_t, int> texture_of_pair_;  ///< (image, sampler) -> glTF texture
    int sampler_of_wrap_[2] = {-1, -1};                    ///< [clamp] -> glTF sampler
    std::string images_json_;
    std::unordered_map<std::uint64_t, int> mesh_of_pair_;  ///< (geometry, glTF material) -> glTF mesh
    std::vector<std::string> quoted_names_, quoted_tag_sets_, quoted_assets_;
    std::vector<glm::vec3> scratch_normals_;
    std::vector<std::uint16_t> scratch_indices_;
};

GltfBuilder::GltfBuilder(const Model& model, Diagnostics& diags, bool binary)
    : model_(model),
      diags_(diags),
      binary_(binary),
      geometry_of_mesh_(model.meshes.size(), -1),
      material_of_slot_(model.materials.size() + 1, std::array<int, 2>{-1, -1}) {
    quoted_names_.reserve(model.names.size());
    for (const std::string& name : model.names) quoted_names_.push_back(json_quoted(name));
    quoted_assets_.reserve(model.assets.size());
    for (const std::string& asset : model.assets) quoted_assets_.push_back(json_quoted(asset));
    quoted_tag_sets_.reserve(model.tag_sets.size());
    for (const auto& tags : model.tag_sets) {
        std::string text = "[";
        for (std::uint32_t tag : tags) {
            if (tag >= model.names.size()) continue;
            if (text.size() > 1) text += ',';
            text += quoted_names_[tag];
        }
        quoted_tag_sets_.push_back(text + "]");
    }
}

// One pass over the leaves sizes every buffer, so that none grows by
// doubling (and copying) through hundreds of megabytes.
void GltfBuilder::reserve_buffers() {
    std::vector<bool> used(model_.meshes.size(), false);
    std::size_t bytes[kSectionCount] = {};
    std::size_t meshes = 0;
    for (const Leaf& leaf : model_.leaves) {
        if (leaf.mesh < 0 || static_cast<std::size_t>(leaf.mesh) >= used.size()) continue;
        if (used[static_cast<std::size_t>(leaf.mesh)]) continue;
        used[static_cast<std::size_t>(leaf.mesh)] = true;
        ++meshes;
        const TriMesh& mesh = model_.meshes[static_cast<std::size_t>(leaf.mesh)];
        bytes[kPositions] += mesh.positions.size() * sizeof(glm::vec3);
        bytes[kNormals] += mesh.positions.size() * sizeof(glm::vec3);
        if (mesh.uvs.size() == mesh.positions.size()) bytes[kTexcoords] += mesh.uvs.size() * sizeof(glm::vec2);
        if (mesh.positions.size() <= 65535) bytes[kIndices16] += mesh.indices.size() * sizeof(std::uint16_t);
        else bytes[kIndices32] += mesh.indices.size() * sizeof(std::uint32_t);
    }
    for (int s = 0; s < kSectionCount; ++s) sections_[s].reserve(bytes[s] + 4);
    // Text sizes: typical lengths of a node, a mesh and a mesh's accessors.
    head_.reserve(512 + model_.leaves.size() * 200);
    meshes_.text.reserve(meshes * 100);
    accessors_.text.reserve(meshes * 400);
    mesh_of_pair_.reserve(meshes);
}

void GltfBuilder::add_leaves() {
    reserve_buffers();
    if (binary_) head_.assign(20, '\0');  // GLB header and JSON chunk header, patched in finish()
    head_ += R"({"asset":{"version":"2.0","generator":"proclod"},"scene":0,)";
    head_ += R"("scenes":[{"name":"proclod","nodes":[0]}],"nodes":[{"name":"proclod")";
    if (!model_.leaves.empty()) {
        head_ += ",\"children\":[";
        for (std::size_t i = 1; i <= model_.leaves.size(); ++i) {
            if (i > 1) head_ += ',';
            append_uint(head_, i);
        }
        head_ += ']';
    }
    head_ += '}';
    for (std::size_t i = 0; i < model_.leaves.size(); ++i) add_leaf(i, model_.leaves[i]);
    head_ += ']';
}

void GltfBuilder::add_leaf(std::size_t index, const Leaf& leaf) {
    // The node's matrix, or none when identity or baked into the vertices.
    glm::mat4 matrix(1.0f);
    const bool has_matrix = !is_identity(leaf.transform) && trs_matrix(leaf.transform, matrix);
    const bool baked = !is_identity(leaf.transform) && !has_matrix;
    const int mesh = mesh_for_leaf(index, leaf, baked);

    std::string& out = head_;
    // Name "Rule_index": the quoted rule name without its closing quote.
    out += ",{\"name\":";
    if (leaf.rule < quoted_names_.size()) out.append(quoted_names_[leaf.rule], 0, quoted_names_[leaf.rule].size() - 1);
    else out += "\"leaf";
    out += '_';
    append_uint(out, index);
    out += '"';
    if (mesh >= 0) {
        out += ",\"mesh\":";
        append_uint(out, static_cast<std::uint64_t>(mesh));
    }
    if (has_matrix) {
        out += ",\"matrix\":[";
        for (int c = 0; c < 4; ++c)  // glm and glTF are both column major
            for (int r = 0; r < 4; ++r) {
                if (c + r > 0) out += ',';
                append_real(out, matrix[c][r]);
            }
        out += ']';
    }
    append_extras(out, leaf);
    out += '}';
}

void GltfBuilder::append_extras(std::string& out, const Leaf& leaf) const {
    out += ",\"extras\":{\"rule\":";
    out += leaf.rule < quoted_names_.size() ? quoted_names_[leaf.rule] : std::string("null");
    out += ",\"tags\":";
    out += leaf.tags < quoted_tag_sets_.size() ? quoted_tag_sets_[leaf.tags] : std::string("[]");
    out += ",\"asset\":";
    const bool has_asset = leaf.asset >= 0 && static_cast<std::size_t>(leaf.asset) < quoted_assets_.size();
    out += has_asset ? quoted_assets_[static_cast<std::size_t>(leaf.asset)] : std::string("null");
    if (leaf.keep >= 0) {
        out += ",\"keep\":";
        append_real(out, leaf.keep);
        // The file's encoding of the form: the level, -2 for an impostor.
        out += ",\"level\":";
        out += std::to_string(leaf.lod_kind == Leaf::LodKind::Impostor ? -2 : leaf.level);
    }
    out += '}';
}

// The glTF mesh of a leaf, or -1 when it has no (usable) geometry. With
// `baked`, the leaf's transform is applied to a copy of its vertices.
int GltfBuilder::mesh_for_leaf(std::size_t index, const Leaf& leaf, bool baked) {
    if (leaf.mesh < 0) return -1;
    const auto mesh = static_cast<std::size_t>(leaf.mesh);
    if (mesh >= model_.meshes.size()) {
        diags_.error({}, "internal: leaf " + std::to_string(index) + " refers to mesh " +
                             std::to_string(mesh) + " of " + std::to_string(model_.meshes.size()) +
                             "; written without geometry");
        return -1;
    }
    const int geometry = baked ? add_geometry(bake(model_.meshes[mesh], leaf.transform), mesh, index)
                               : geometry_for_mesh(mesh);
    if (geometry < 0) return -1;
    const bool has_uvs = geometries_[static_cast<std::size_t>(geometry)].texcoord >= 0;
    return gltf_mesh(geometry, material_for(leaf.material, has_uvs), leaf.asset);
}

int GltfBuilder::geometry_for_mesh(std::size_t mesh) {
    int& geometry = geometry_of_mesh_[mesh];
    if (geometry == -1) {
        geometry = add_geometry(model_.meshes[mesh], mesh);
        if (geometry < 0) geometry = -2;
    }
    return geometry;
}

// Stores one mesh's vertex and index data; returns its Geometry index, or -1
// when there is nothing valid to store (reported unless simply empty).
int GltfBuilder::add_geometry(const TriMesh& mesh, std::size_t mesh_index, std::size_t baked_leaf) {
    const auto label = [&] {
        return "mesh " + std::to_string(mesh_index) +
               (baked_leaf == kNotBaked ? std::string() : " of leaf " + std::to_string(baked_leaf));
    };
    const std::size_t vertex_count = mesh.positions.size();
    const std::size_t index_count = mesh.indices.size() / 3 * 3;
    if (vertex_count == 0 || index_count == 0) return -1;
    if (vertex_count > std::numeric_limits<std::uint32_t>::max()) {
        diags_.error({}, label() + " has too many vertices for glTF; written without geometry");
        return -1;
    }
    std::uint32_t max_index = 0;
    for (std::size_t i = 0; i < index_count; ++i) max_index = std::max(max_index, mesh.indices[i]);
    if (max_index >= vertex_count) {
        diags_.error({}, "internal: " + label() + " has vertex index " + std::to_string(max_index) + " but " +
                             std::to_string(vertex_count) + " vertices; written without geometry");
        return -1;
    }
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    bool finite = true;
    for (const glm::vec3& p : mesh.positions) {
        finite = finite && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    if (!finite) {
        diags_.error({}, label() + " has a NaN or infinite vertex position; written without geometry");
        return -1;
    }

    // min/max must equal the stored float32 values exactly (the validator
    // checks): write each float widened to double, whose shortest text reads
    // back as exactly that float in any JSON reader.
    std::string bounds = ",\"min\":[";
    for (int k = 0; k < 3; ++k) {
        if (k) bounds += ',';
        append_real(bounds, static_cast<double>(lo[k]));
    }
    bounds += "],\"max\":[";
    for (int k = 0; k < 3; ++k) {
        if (k) bounds += ',';
        append_real(bounds, static_cast<double>(hi[k]));
    }
    bounds += ']';

    Geometry g;
    g.position = add_accessor(kPositions, mesh.positions.data(), vertex_count * sizeof(glm::vec3), kComponentFloat,
                              vertex_count, "VEC3", bounds);
    output_normals(mesh, scratch_normals_);
    g.normal = add_accessor(kNormals, scratch_normals_.data(), vertex_count * sizeof(glm::vec3), kComponentFloat,
                            vertex_count, "VEC3");
    if (mesh.uvs.size() == vertex_count) {
        g.texcoord = add_accessor(kTexcoords, mesh.uvs.data(), vertex_count * sizeof(glm::vec2), kComponentFloat,
                                  vertex_count, "VEC2");
    }
    // 16-bit indices halve the index data of small meshes; 65535 is the
    // primitive restart value and must not occur, hence the strict bound.
    if (vertex_count <= 65535) {
        scratch_indices_.assign(mesh.indices.begin(), mesh.indices.begin() + static_cast<std::ptrdiff_t>(index_count));
        g.indices = add_accessor(kIndices16, scratch_indices_.data(), index_count * sizeof(std::uint16_t),
                                 kComponentUnsignedShort, index_count, "SCALAR");
    } else {
        g.indices = add_accessor(kIndices32, mesh.indices.data(), index_count * sizeof(std::uint32_t),
                                 kComponentUnsignedInt, index_count, "SCALAR");
    }
    geometries_.push_back(g);
    return static_cast<int>(geometries_.size() - 1);
}

// Appends data to a section and describes it by an accessor. Offsets stay
// aligned to the component size: each section holds one component type.
int GltfBuilder::add_accessor(Section section, const void* data, std::size_t bytes, int component,
                              std::size_t count, const char* type, const std::string& min_max) {
    if (view_of_section_[section] < 0) {
        view_of_section_[section] = static_cast<int>(view_order_.size());
        view_order_.push_back(section);
    }
    std::string& bin = sections_[section];
    const std::size_t offset = bin.size();
    bin.append(static_cast<const char*>(data), bytes);

    std::string& out = accessors_.next();
    out += "{\"bufferView\":";
    append_uint(out, static_cast<std::uint64_t>(view_of_section_[section]));
    if (offset > 0) {
        out += ",\"byteOffset\":";
        append_uint(out, offset);
    }
    out += ",\"componentType\":";
    append_uint(out, static_cast<std::uint64_t>(component));
    out += ",\"count\":";
    append_uint(out, count);
    out += ",\"type\":\"";
    out += type;
    out += '"';
    out += min_max;
    out += '}';
    return static_cast<int>(accessors_.size - 1);
}

// glTF material for a model material index, for a primitive with or without
// uvs; an index past the table (which a well-formed model never has) gets a
// default material.
int GltfBuilder::material_for(std::uint32_t material, bool has_uvs) {
    const std::size_t slot = std::min<std::size_t>(material, model_.materials.size());
    std::array<int, 2>& variants = material_of_slot_[slot];
    if (!has_uvs || slot == model_.materials.size() || model_.materials[slot].texture_file.empty()) {
        if (variants[0] < 0) variants[0] = add_material(slot, -1);
        return variants[0];
    }
    if (variants[1] < 0) {
        const int texture = texture_for(model_.materials[slot]);
        if (texture >= 0) variants[1] = add_material(slot, texture);
        else variants[1] = material_for(material, false);  // unusable file: reported, written untextured
    }
    return variants[1];
}

// Writes one glTF material; `texture` is its base colour texture or -1.
int GltfBuilder::add_material(std::size_t slot, int texture) {
    const Material m = slot < model_.materials.size() ? model_.materials[slot] : Material{};
    const auto unit = [](float v, float fallback) { return std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : fallback; };
    std::string& out = materials_.next();
    out += "{\"name\":";
    out += slot < model_.materials.size() ? json_quoted("material_" + std::to_string(slot)) : json_quoted("default");
    out += ",\"pbrMetallicRoughness\":{\"baseColorFactor\":[";
    for (int k = 0; k < 4; ++k) {
        if (k) out += ',';
        append_real(out, unit(m.color[k], 1.0f));
    }
    out += ']';
    if (texture >= 0) {
        out += ",\"baseColorTexture\":{\"index\":";
        append_uint(out, static_cast<std::uint64_t>(texture));
        out += '}';
    }
    out += ",\"metallicFactor\":";
    append_real(out, unit(m.metallic, 0.0f));
    out += ",\"roughnessFactor\":";
    append_real(out, unit(m.roughness, 0.8f));
    out += '}';
    // Alpha-tested (impostor quads, seen from both sides) wins over blending.
    if (m.alpha_mask) out += ",\"alphaMode\":\"MASK\",\"alphaCutoff\":0.5,\"doubleSided\":true";
    else if (unit(m.color.w, 1.0f) < 1.0f) out += ",\"alphaMode\":\"BLEND\"";
    // The colormap path as written in the rules is kept for tools.
    if (!m.texture.empty()) out += ",\"extras\":{\"texture\":" + json_quoted(m.texture) + "}";
    out += '}';
    return static_cast<int>(materials_.size - 1);
}

// The glTF texture of a material's texture_file, or -1 when the file is not
// usable (reported once per file).
int GltfBuilder::texture_for(const Material& material) {
    const int image = image_for_file(material.texture_file);
    if (image < 0) return -1;
    const int sampler = sampler_for(material.alpha_mask);
    const std::uint64_t key = static_cast<std::uint64_t>(image) << 32 | static_cast<std::uint32_t>(sampler);
    const auto [it, inserted] = texture_of_pair_.try_emplace(key, static_cast<int>(textures_.size));
    if (inserted) {
        std::string& out = textures_.next();
        out += "{\"sampler\":";
        append_uint(out, static_cast<std::uint64_t>(sampler));
        out += ",\"source\":";
        append_uint(out, static_cast<std::uint64_t>(image));
        out += '}';
    }
    return it->second;
}

// The glTF image of a file, embedding it on first use; -1 (and a warning,
// once) when it cannot be read or is not a PNG or JPEG image. Spellings of
// one file ("t.png", "./t.png", a symlink) share an image.
int GltfBuilder::image_for_file(const std::string& file) {
    std::error_code ec;
    std::filesystem::path key = std::filesystem::weakly_canonical(file, ec);
    if (ec) key = std::filesystem::path(file).lexically_normal();
    const auto [it, inserted] = image_of_file_.try_emplace(key.string(), -1);
    if (!inserted) return it->second;
    EmbeddedImage image;
    std::string why;
    if (!read_image(file, image, why)) {
        diags_.warning({}, "texture file '" + file + "' " + why + "; material written untextured");
        return -1;
    }
    images_.push_back(std::move(image));
    it->second = static_cast<int>(images_.size() - 1);
    return it->second;
}

// Impostors are baked images of one object: clamp, or a viewer's bilinear
// filter bleeds the opposite edge (often opaque) into the cut-out border.
// Colormaps tile across facades: repeat. Trilinear filtering either way.
int GltfBuilder::sampler_for(bool clamp) {
    int& index = sampler_of_wrap_[clamp ? 1 : 0];
    if (index >= 0) return index;
    const int wrap = clamp ? kWrapClampToEdge : kWrapRepeat;
    std::string& out = samplers_.next();
    out += "{\"magFilter\":" + std::to_string(kFilterLinear) +
           ",\"minFilter\":" + std::to_string(kFilterLinearMipmapLinear) + ",\"wrapS\":" + std::to_string(wrap) +
           ",\"wrapT\":" + std::to_string(wrap) + "}";
    index = static_cast<int>(samplers_.size - 1);
    return index;
}

// One glTF mesh per (geometry, material) pair; named after the asset it
// instances, if any (world-space meshes stay unnamed: a million of them).
int GltfBuilder::gltf_mesh(int geometry, int material, std::int32_t asset) {
    const std::uint64_t key = static_cast<std::uint64_t>(geometry) << 32 | static_cast<std::uint32_t>(material);
    const auto [it, inserted] = mesh_of_pair_.try_emplace(key, static_cast<int>(meshes_.size));
    if (!inserted) return it->second;
    const Geometry& g = geometries_[static_cast<std::size_t>(geometry)];
    std::string& out = meshes_.next();
    out += '{';
    if (asset >= 0 && static_cast<std::size_t>(asset) < quoted_assets_.size())
        out += "\"name\":" + quoted_assets_[static_cast<std::size_t>(asset)] + ",";
    out += "\"primitives\":[{\"attributes\":{\"POSITION\":" + std::to_string(g.position) +
           ",\"NORMAL\":" + std::to_string(g.normal);
    if (g.texcoord >= 0) out += ",\"TEXCOORD_0\":" + std::to_string(g.texcoord);
    out += "},\"indices\":" + std::to_string(g.indices) + ",\"material\":" + std::to_string(material) + "}]}";
    return it->second;
}

// Pads the sections, describes them as bufferViews; returns the buffer size.
std::size_t GltfBuilder::layout_sections() {
    std::size_t offset = 0;
    for (std::size_t v = 0; v < view_order_.size(); ++v) {
        std::string& bytes = sections_[view_order_[v]];
        if (v > 0) views_json_ += ',';
        const Section section = view_order_[v];
        views_json_ += "{\"buffer\":0,\"byteOffset\":" + std::to_string(offset) +
                       ",\"byteLength\":" + std::to_string(bytes.size());
        if (kSectionStride[section] > 0) views_json_ += ",\"byteStride\":" + std::to_string(kSectionStride[section]);
        views_json_ += ",\"target\":" + std::to_string(kSectionTarget[section]) + "}";
        bytes.resize(round_up4(bytes.size()), '\0');
        offset += bytes.size();
    }
    // Images after the geometry, one view each (no target: not vertex data).
    for (std::size_t i = 0; i < images_.size(); ++i) {
        const EmbeddedImage& image = images_[i];
        if (!views_json_.empty()) views_json_ += ',';
        views_json_ += "{\"buffer\":0,\"byteOffset\":" + std::to_string(offset) +
                       ",\"byteLength\":" + std::to_string(image.size) + "}";
        if (i > 0) images_json_ += ',';
        images_json_ += "{\"bufferView\":" + std::to_string(view_order_.size() + i) + ",\"mimeType\":\"" +
                        image.mime + "\"}";
        offset += image.bytes.size();  // padded to 4
    }
    return offset;
}

std::vector<std::string_view> GltfBuilder::finish(const std::string& path) {
    const std::size_t bin_size = layout_sections();
    std::vector<std::string_view> parts{head_};
    // glTF forbids empty top-level arrays: leave out what is unused.
    const auto array = [&parts](std::string_view open, std::string_view items) {
        if (items.empty()) return;
        parts.push_back(open);
        parts.push_back(items);
        parts.push_back("]");
    };
    array(",\"meshes\":[", meshes_.text);
    array(",\"materials\":[", materials_.text);
    array(",\"accessors\":[", accessors_.text);
    array(",\"samplers\":[", samplers_.text);
    array(",\"images\":[", images_json_);
    array(",\"textures\":[", textures_.text);
    array(",\"bufferViews\":[", views_json_);
    if (!view_order_.empty() || !images_.empty()) {
        buffer_json_ = ",\"buffers\":[{\"byteLength\":" + std::to_string(bin_size);
        if (!binary_) {
            buffer_json_.reserve(bin_size / 3 * 4 + 128);
            buffer_json_ += ",\"uri\":\"data:application/octet-stream;base64,";
            Base64Writer base64(buffer_json_);
            for (Section s : view_order_) base64.add(sections_[s]);
            for (const EmbeddedImage& image : images_) base64.add(image.bytes);
            base64.finish();
            buffer_json_ += '"';
        }
        buffer_json_ += "}]";
        parts.push_back(buffer_json_);
    }
    parts.push_back("}");
    if (!binary_) return parts;

    // GLB: JSON chunk padded with spaces, then the BIN chunk (sections are padded).
    std::size_t json_size = 0;
    for (std::string_view part : parts) json_size += part.size();
    json_size -= 20;
    tail_.assign(round_up4(json_size) - json_size, ' ');
    json_size = round_up4(json_size);
    if (bin_size > 0) {
        append_u32(tail_, static_cast<std::uint32_t>(bin_size));
        append_u32(tail_, kChunkBin);
    }
    const std::size_t total = 20 + json_size + (bin_size > 0 ? 8 + bin_size : 0);
    if (total > std::numeric_limits<std::uint32_t>::max()) {
        diags_.error({}, "cannot write '" + path + "': the model exceeds the 4 GiB limit of GLB (write .gltf instead)");
        return {};
    }
    put_u32(head_, 0, kGlbMagic);
    put_u32(head_, 4, kGlbVersion);
    put_u32(head_, 8, static_cast<std::uint32_t>(total));
    put_u32(head_, 12, static_cast<std::uint32_t>(json_size));
    put_u32(head_, 16, kChunkJson);
    parts.push_back(tail_);
    for (Section s : view_order_) parts.push_back(sections_[s]);
    for (const EmbeddedImage& image : images_) parts.push_back(image.bytes);
    return parts;
}

}  // namespace

bool stage_gltf(const Model& model, const std::string& path, StagedFiles& out, Diagnostics& diags) {
    try {
        GltfBuilder builder(model, diags, lower_extension(path) == ".glb");
        builder.add_leaves();
        const std::vector<std::string_view> parts = builder.finish(path);
        return !parts.empty() && out.add(path, parts, diags);
    } catch (const std::bad_alloc&) {
        diags.error({}, "cannot write '" + path + "': out of memory");
        return false;
    }
}

bool write_gltf(const Model& model, const std::string& path, Diagnostics& diags) {
    StagedFiles staged;
    return stage_gltf(model, path, staged, diags) && staged.commit(diags);
}

}  // namespace proclod
