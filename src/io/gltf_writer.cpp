// glTF 2.0 writer: binary GLB, or .gltf JSON with the buffer embedded as a
// base64 data URI (Khronos glTF 2.0 specification: 3.6 binary data, 3.7
// geometry, 3.9 materials, 4.4 GLB file format), laid out for real-time
// clients: a city of a hundred thousand leaves is a few thousand nodes.
//
// Layout. Node 0 is a root named "proclod". Its children are, in this order:
//  - One node per lot that has geometry used by a single leaf (what the rules
//    made: walls, roofs; and assets inserted only once), named "lot_N" with
//    extras {"lot": N} (N = Leaf::lot, the lot's index in the input). Its
//    mesh has one primitive per (material, with or without uvs): the lot's
//    leaves merged in world space, leaf transforms applied to the vertices.
//    The primitives with uvs share one set of vertex accessors, those without
//    another, each with indices of its own.
//  - One node per (mesh, material, mirrored) for the meshes several leaves
//    share (inserted assets, their reduced levels, impostor quads), GPU
//    instanced with EXT_mesh_gpu_instancing: TRANSLATION, ROTATION (unit
//    quaternion) and SCALE accessors with one element per leaf, the node at
//    identity. Named after the asset, plus " level L" or " impostor".
//  - One node per leaf of a shared mesh whose transform is not translation *
//    rotation * scale (shear, projection, zero scale), its vertices baked into
//    world space; named "Rule_index".
//
// EXT_mesh_gpu_instancing is in extensionsRequired as well as extensionsUsed,
// as its specification asks: it defines no fallback, and a client without it
// would draw each shared mesh once at its own origin, a wrong picture rather
// than a coarse one (three.js, Babylon.js and Cesium read the extension).
//
// Mirrors. A transform with a negative determinant becomes a positive scale
// on a mirrored copy of the mesh (x negated, triangles flipped), whose glTF
// mesh has extras {"mirrored": true}. Negative instance scales are avoided:
// the extension does not forbid them, but clients that draw the instances of
// a node in one draw call (three.js's InstancedMesh) pick the face winding
// per node, not per instance, and would draw such instances inside out.
//
// Levels share vertices. The meshes of one asset part (Leaf::asset and
// Leaf::part: the full asset and the reduced levels a LoD frame uses) are
// stored as one set of vertex accessors, their vertices deduplicated (the
// reduction moves no vertex and flat faces keep their normals), with one
// index accessor per level.
//
// Product data (GltfOptions::metadata) travels as EXT_structural_metadata:
// schema "proclod", class "product", one property table "products". Rows are
// picked by feature IDs, a FLOAT _FEATURE_ID_0 (integers, exact up to 2^24)
// vertex attribute on merged and baked primitives (EXT_mesh_features) and a
// _FEATURE_ID_0 instance attribute on instanced nodes (EXT_instance_features).
// Columns: lot (UINT32); rule (ENUM "name": Model::names, value = index);
// tags (variable-length array of ENUM "name"); asset (ENUM "asset", value =
// Model::assets index, noData "(none)" = -1); and when some leaf has LoD data,
// lod (ENUM "lodKind": none, full, reduced, impostor), level (INT32, -1 =
// none) and keep (FLOAT32, -1 = none). The modes:
//  - leaves: row i is Leaf i (leaves without geometry have rows too).
//  - lots (the default): one row per distinct (lot, rule, tags, asset, lod,
//    level) of the leaves with geometry, in the order of their first leaf,
//    whose keep the row carries (a level's leaves differ by less than a level
//    step). Each lot's rows list its products' rules and tags: a client picks
//    a surface and gets its lot, rule and tags, for far fewer rows than leaves.
//  - none: no table, no feature IDs; the nodes and meshes only.
// More than 2^24 rows do not fit float feature IDs: leaves then falls back to
// lots, and lots to none, with a warning. gltf_reader.cpp reads all of this
// back, splitting merged primitives by feature ID.
//
// Textures: a material whose texture_file is a readable PNG or JPEG gets it
// as its base colour texture. Each distinct file is embedded once, as a
// bufferView of the same buffer after the geometry (GLB: in the BIN chunk;
// .gltf: inside the base64 data URI), however many materials use it. A
// textured material also has an untextured variant, for primitives without
// uvs (a baseColorTexture needs TEXCOORD_0 on every primitive that uses it).
// A JPEG is decoded once before it is embedded (a broken one is left out
// with a warning). CGA's opacitymap has no glTF slot: as the CGA reference
// maps it, it becomes the base colour texture's alpha (the colour map, or
// white, with its alpha multiplied by the opacity map's alpha channel, else
// luminance; embedded as a PNG, alphaMode BLEND or MASK at
// material.opacitymap.cutoff). Each map's placement (material.<map>.su, sv,
// tu, tv, rw) is its textureInfo's KHR_texture_transform (append_texture_info).
//
// No host paths: the files are self-contained, and no string in them names a
// file of the machine that wrote them. Material extras.texture (the colormap
// as written in the rules) is written as it is when relative; an absolute one
// (an impostor image in the cache) is reduced to its file name; so are asset
// paths, which the rules can only give relative. Materials keep the names
// their asset's MTL gives them ("material_N" when they have none).
//
// The JSON text is assembled by hand, with nlohmann-json escaping the strings:
// a city has ~1M leaves and a JSON DOM of that size would cost gigabytes and
// seconds. Repeated pieces (rule names, asset paths) are escaped once and
// reused; every leaf costs O(1) apart from the geometry it adds. The file is
// written as a list of pieces, so the binary data is not copied.
#include "proclod/io.hpp"
#include "io/stage.hpp"
#include "assets/image_codec.hpp"
#include "core/paths.hpp"
#include "core/files.hpp"
#include "geometry/mesh.hpp"

#include <nlohmann/json.hpp>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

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
#include <numbers>
#include <map>
#include <unordered_map>
#include <unordered_set>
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

// Shortest text that reads back as the same value. JSON has no NaN or
// infinity: check_model_numbers refuses a model with them before any is
// built, so the 0 here only guards against a bug.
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
    InputReadOptions read;
    read.max_bytes = kMaxImageBytes;
    read.limit_name = "embedded image size limit";
    read.raise_with = nullptr;
    const InputStatus status = read_input_file(file, image.bytes, why, read);
    if (status != InputStatus::Ok) {
        if (status == InputStatus::TooLarge) why = "is larger than 64 MiB";
        return false;
    }
    image.size = image.bytes.size();
    image.bytes.resize(round_up4(image.size), '\0');
    image.mime = image_mime_type(std::string_view(image.bytes).substr(0, image.size));
    if (!image.mime) {
        why = "is not a PNG or JPEG image";
        return false;
    }
    // A JPEG is decoded once here: a viewer refuses the whole file for a
    // broken one (PNGs are checked by their chunks' CRCs when decoded).
    if (std::string_view(image.mime) == "image/jpeg") {
        assets::RgbaImage decoded;
        if (!assets::decode_image(std::string_view(image.bytes).substr(0, image.size), decoded, why)) return false;
    }
    return true;
}

// ---------------------------------------------------------------- products

// The translation, rotation and positive scale of an instance transform that
// trs_matrix accepted and that does not mirror (determinant > 0).
struct Trs {
    glm::vec3 translation{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 scale{1.0f};
};

Trs decompose(const glm::mat4& m) {
    Trs out;
    out.translation = glm::vec3(m[3]);
    glm::dmat3 r;
    for (int i = 0; i < 3; ++i) {
        const glm::dvec3 c(m[i]);
        const double len = glm::length(c);
        out.scale[i] = static_cast<float>(len);
        r[i] = c / len;
    }
    glm::dquat q = glm::quat_cast(r);
    q = glm::normalize(q);
    if (q.w < 0) q = -q;  // either sign is the same rotation; keep w >= 0
    out.rotation = glm::quat(q);
    return out;
}

// x -> -x in the mesh frame: a mirrored instance T is stored as T * kMirror on
// the mirrored mesh (kMirror is its own inverse).
const glm::mat4 kMirror = glm::scale(glm::mat4(1.0f), glm::vec3(-1.0f, 1.0f, 1.0f));

constexpr std::uint32_t kNoRow = std::numeric_limits<std::uint32_t>::max();
constexpr std::size_t kMaxFeatureRows = std::size_t{1} << 24;  // float feature IDs are exact up to here

// A string that names no file of this machine: a relative path as it is, an
// absolute one (POSIX or Windows) reduced to its last component.
std::string portable_path(const std::string& text) {
    const bool absolute = (!text.empty() && (text[0] == '/' || text[0] == '\\')) ||
                          (text.size() > 2 && std::isalpha(static_cast<unsigned char>(text[0])) && text[1] == ':' &&
                           (text[2] == '/' || text[2] == '\\'));
    if (!absolute) return text;
    const std::size_t slash = text.find_last_of("/\\");
    return text.substr(slash + 1);
}

// ---------------------------------------------------------------- builder

// The binary buffer is kept in sections, one per kind of data, and each
// section is one bufferView shared by all accessors of that kind: one view per
// accessor would cost ~300 MB of JSON for a million small meshes. Sections are
// laid out in the buffer in the order they are first used, each padded to 4.
enum Section {
    kPositions,
    kNormals,
    kTexcoords,
    kFeatureIds,
    kIndices32,
    kIndices16,
    kInstanceVec3,  ///< instance translations and scales
    kInstanceVec4,  ///< instance rotations
    kSectionCount
};
constexpr int kSectionTarget[kSectionCount] = {
    kTargetArrayBuffer,        kTargetArrayBuffer, kTargetArrayBuffer, kTargetArrayBuffer,
    kTargetElementArrayBuffer, kTargetElementArrayBuffer, 0, 0};
// glTF wants byteStride on vertex views that several accessors share (and
// forbids it on index views).
constexpr int kSectionStride[kSectionCount] = {sizeof(glm::vec3), sizeof(glm::vec3), sizeof(glm::vec2),
                                               sizeof(float),     0,
                                               0,                 0,
                                               0};

// Accessor indices of one primitive's data; -1 = absent.
struct Geometry {
    int position = -1;
    int normal = -1;
    int texcoord = -1;
    int feature = -1;
    int indices = -1;
};

// A merged primitive: leaves of one lot with one glTF material, all with or
// all without uvs.
struct Bucket {
    int material = -1;
    bool uvs = false;
    std::vector<std::uint32_t> leaves;
};

// The instances of one (mesh, glTF material, mirrored) triple.
struct InstanceGroup {
    std::int32_t mesh = -1;
    int material = -1;
    bool mirrored = false;
    std::size_t family = 0;
    std::vector<std::uint32_t> leaves;
};

// Meshes stored as one vertex set: the levels of one asset part.
struct Family {
    std::vector<std::int32_t> members;  ///< model meshes
    bool uvs = false;
    bool built = false;                 ///< the union below is made
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec2> uvs_data;
    int vertices[2] = {-1, -1};  ///< [mirrored] -> index into vertex_sets_
};

// Vertex accessors of a family (mirrored or not) and their vertex count.
struct VertexSet {
    Geometry accessors;  ///< indices unset
    std::size_t count = 0;
};

// Something stored in the buffer after the sections with its own bufferView
// (an image, a property table column): bytes zero padded to 4, and the
// unpadded size.
struct Blob {
    std::string bytes;
    std::size_t size = 0;
};

// Builds the file as a list of pieces (JSON text, then binary sections), so
// that nothing large is copied into one buffer before it is written.
class GltfBuilder {
public:
    GltfBuilder(const Model& model, Diagnostics& diags, bool binary, const GltfOptions& options);
    void build();
    /// The file's bytes, in order; empty (and reported) when GLB's 4 GiB
    /// limit is exceeded. Views into this builder: keep it alive.
    std::vector<std::string_view> finish(const std::string& path);

private:
    bool mesh_usable(std::size_t mesh);
    void assign_rows();
    void classify();
    void write_nodes();
    void write_lot_node(std::uint32_t lot, const std::vector<std::size_t>& buckets);
    void write_instance_node(const InstanceGroup& group);
    void write_baked_node(std::uint32_t leaf);
    void merged_primitives(const std::vector<const Bucket*>& buckets, std::vector<std::string>& out);
    const VertexSet& family_vertices(std::size_t family, bool mirrored);
    int family_indices(const InstanceGroup& group);
    void append_primitive(std::string& out, const Geometry& g, int material, std::size_t features) const;
    void append_feature_ids(std::string& out, std::size_t features) const;
    int add_positions(const std::vector<glm::vec3>& positions);
    int add_indices(const std::uint32_t* indices, std::size_t count, std::size_t vertex_count);
    int add_accessor(Section section, const void* data, std::size_t bytes, int component, std::size_t count,
                     const char* type, const std::string& min_max = {});
    int add_blob(std::string bytes);
    int material_for(std::uint32_t material, bool has_uvs);
    int add_material(std::size_t slot, int texture, bool channels);
    int texture_for(const Material& material);
    int texture_of_image(int image, bool clamp);
    int image_for_file(const std::string& file);
    int image_for_bytes(const std::shared_ptr<const std::string>& bytes);
    int image_with_opacity(const Material& material);
    void append_texture_info(std::string& out, const char* name, int texture, const TextureTransform& t);
    int sampler_for(bool clamp);
    void write_metadata();
    std::size_t layout_sections();

    const Model& model_;
    Diagnostics& diags_;
    const bool binary_;
    GltfMetadata metadata_;
    std::string head_;  ///< GLB header placeholder, the JSON up to and including the nodes
    JsonArray meshes_, materials_, accessors_, samplers_, textures_;
    std::string sections_[kSectionCount];
    int view_of_section_[kSectionCount] = {-1, -1, -1, -1, -1, -1, -1, -1};
    std::vector<Section> view_order_;
    std::string views_json_, buffer_json_, tail_, extensions_json_;
    std::vector<signed char> usable_;                      ///< per model mesh: -1 not checked, 0 no, 1 yes
    std::vector<std::uint32_t> uses_;                      ///< per model mesh: leaves using it
    /// Model material (+ default) -> glTF material: [0] untextured, [1] for
    /// primitives with uvs (== [0] when the material has no usable texture).
    std::vector<std::array<int, 2>> material_of_slot_;
    std::vector<EmbeddedImage> images_;                    ///< glTF image i, stored after the blobs
    std::unordered_map<std::string, int> image_of_file_;   ///< normalized path -> image; -1 unusable
    std::unordered_map<const std::string*, int> image_of_bytes_;  ///< Material::texture_image -> image; -1 unusable
    std::unordered_map<std::uint64_t, int> texture_of_pair_;  ///< (image, sampler) -> glTF texture
    int sampler_of_wrap_[2] = {-1, -1};                    ///< [clamp] -> glTF sampler
    std::string images_json_;
    std::vector<Blob> blobs_;                              ///< bufferViews after the sections
    std::vector<std::string> quoted_names_;

    // Product rows (metadata) and the layout.
    std::vector<std::uint32_t> row_of_leaf_;  ///< kNoRow: none
    std::vector<std::uint32_t> row_leaf_;     ///< row -> the leaf whose values it carries
    std::map<std::uint32_t, std::vector<std::size_t>> lot_buckets_;  ///< lot -> buckets, first use order
    std::vector<Bucket> buckets_;
    std::vector<InstanceGroup> groups_;
    std::vector<Family> families_;
    std::vector<VertexSet> vertex_sets_;
    std::vector<std::vector<std::uint32_t>> family_remap_;  ///< per model mesh in a family: vertex -> family vertex
    std::map<std::pair<std::int32_t, bool>, int> indices_of_mesh_;  ///< (mesh, mirrored) -> index accessor
    std::vector<std::uint32_t> baked_;                       ///< leaves written as their own baked node
    struct Column {
        std::string name;
        int values = -1;   ///< blob
        int offsets = -1;  ///< blob of array offsets, -1 none
    };
    std::vector<Column> columns_;          ///< of the property table; empty: no metadata
    std::string metadata_schema_, extensions_used_;
    std::size_t table_rows_ = 0;
    bool has_mesh_features_ = false, has_instance_features_ = false;
    bool has_texture_transform_ = false;                   ///< a textureInfo has KHR_texture_transform
    std::unordered_map<std::string, int> image_of_opacity_;  ///< (colour image, opacity file) -> image; -1 unusable
    std::vector<glm::vec3> scratch_positions_, scratch_normals_;
    std::vector<glm::vec2> scratch_uvs_;
    std::vector<float> scratch_features_;
    std::vector<std::uint32_t> scratch_indices_;
    std::vector<std::uint16_t> scratch_indices16_;
};

GltfBuilder::GltfBuilder(const Model& model, Diagnostics& diags, bool binary, const GltfOptions& options)
    : model_(model),
      diags_(diags),
      binary_(binary),
      metadata_(options.metadata),
      usable_(model.meshes.size(), -1),
      uses_(model.meshes.size(), 0),
      material_of_slot_(model.materials.size() + 1, std::array<int, 2>{-1, -1}),
      family_remap_(model.meshes.size()) {
    quoted_names_.reserve(model.names.size());
    for (const std::string& name : model.names) quoted_names_.push_back(json_quoted(name));
}

// Whether a model mesh can be written: some triangles, indices in range,
// finite positions. Problems are reported once per mesh.
bool GltfBuilder::mesh_usable(std::size_t index) {
    signed char& state = usable_[index];
    if (state >= 0) return state == 1;
    state = 0;
    const TriMesh& mesh = model_.meshes[index];
    const std::size_t vertex_count = mesh.positions.size();
    const std::size_t index_count = mesh.indices.size() / 3 * 3;
    if (vertex_count == 0 || index_count == 0) return false;
    const std::string label = "mesh " + std::to_string(index);
    if (vertex_count > std::numeric_limits<std::uint32_t>::max()) {
        diags_.error({}, label + " has too many vertices for glTF");
        return false;
    }
    std::uint32_t max_index = 0;
    for (std::size_t i = 0; i < index_count; ++i) max_index = std::max(max_index, mesh.indices[i]);
    if (max_index >= vertex_count) {
        diags_.error({}, "internal: " + label + " has vertex index " + std::to_string(max_index) + " but " +
                             std::to_string(vertex_count) + " vertices");
        return false;
    }
    for (const glm::vec3& p : mesh.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
            diags_.error({}, label + " has a NaN or infinite vertex position");
            return false;
        }
    state = 1;
    return true;
}

void GltfBuilder::build() {
    for (std::size_t i = 0; i < model_.leaves.size(); ++i) {
        const Leaf& leaf = model_.leaves[i];
        if (leaf.mesh < 0) continue;
        if (static_cast<std::size_t>(leaf.mesh) >= model_.meshes.size()) {
            diags_.error({}, "internal: leaf " + std::to_string(i) + " refers to mesh " + std::to_string(leaf.mesh) +
                                 " of " + std::to_string(model_.meshes.size()) + "");
            continue;
        }
        ++uses_[static_cast<std::size_t>(leaf.mesh)];
    }
    assign_rows();
    classify();
    write_nodes();
    write_metadata();
}

// The feature-ID rows of the leaves, per the metadata mode.
void GltfBuilder::assign_rows() {
    const auto has_geometry = [&](const Leaf& l) {
        return l.mesh >= 0 && static_cast<std::size_t>(l.mesh) < model_.meshes.size();
    };
    if (metadata_ == GltfMetadata::Leaves && model_.leaves.size() > kMaxFeatureRows) {
        diags_.warning({}, "--metadata leaves: " + std::to_string(model_.leaves.size()) +
                               " leaves are more rows than float feature IDs hold (2^24); written as lots");
        metadata_ = GltfMetadata::Lots;
    }
    if (metadata_ == GltfMetadata::Leaves) {
        row_of_leaf_.resize(model_.leaves.size());
        row_leaf_.resize(model_.leaves.size());
        for (std::size_t i = 0; i < model_.leaves.size(); ++i)
            row_of_leaf_[i] = row_leaf_[i] = static_cast<std::uint32_t>(i);
        return;
    }
    if (metadata_ == GltfMetadata::Lots) {
        using Key = std::tuple<std::uint32_t, std::uint32_t, std::uint32_t, std::int32_t, int, std::int32_t>;
        std::map<Key, std::uint32_t> rows;
        row_of_leaf_.assign(model_.leaves.size(), kNoRow);
        for (std::size_t i = 0; i < model_.leaves.size(); ++i) {
            const Leaf& l = model_.leaves[i];
            if (!has_geometry(l)) continue;
            const Key key{l.lot, l.rule, l.tags, l.asset, static_cast<int>(l.lod_kind), l.level};
            const auto [it, inserted] = rows.try_emplace(key, static_cast<std::uint32_t>(row_leaf_.size()));
            if (inserted) row_leaf_.push_back(static_cast<std::uint32_t>(i));
            row_of_leaf_[i] = it->second;
        }
        if (row_leaf_.size() > kMaxFeatureRows) {
            diags_.warning({}, "--metadata lots: " + std::to_string(row_leaf_.size()) +
                                   " rows are more than float feature IDs hold (2^24); written without metadata");
            metadata_ = GltfMetadata::None;
        }
    }
    if (metadata_ == GltfMetadata::None) {
        row_of_leaf_.clear();
        row_leaf_.clear();
    }
}

// Sorts the leaves with usable geometry into lot buckets, instance groups
// and baked nodes. A mesh goes to its lot's merged geometry when one leaf
// uses it, unless it is one of several levels of an asset part: those are
// instanced (one instance, maybe) to share the part's vertices.
void GltfBuilder::classify() {
    using FamilyKey = std::tuple<std::int64_t, std::int64_t, bool>;  // (asset, part | -1 - mesh, uvs)
    const auto family_key = [&](const Leaf& leaf, bool uvs) {
        // The levels of an asset part share vertices; other meshes (impostor
        // quads, shared rule geometry) are their own family.
        const bool asset_part = leaf.asset >= 0 && leaf.lod_kind != Leaf::LodKind::Impostor;
        return FamilyKey{asset_part ? leaf.asset : -1,
                         asset_part ? std::int64_t(leaf.part) : -1 - std::int64_t(leaf.mesh), uvs};
    };
    const auto usable = [&](const Leaf& leaf) {
        return leaf.mesh >= 0 && static_cast<std::size_t>(leaf.mesh) < model_.meshes.size() &&
               mesh_usable(static_cast<std::size_t>(leaf.mesh));
    };
    const auto has_uvs = [&](const Leaf& leaf) {
        const TriMesh& m = model_.meshes[static_cast<std::size_t>(leaf.mesh)];
        return m.uvs.size() == m.positions.size();
    };
    // Distinct meshes per family; a mesh belongs to the family of the first
    // leaf that uses it (its vertices are numbered within one family).
    std::map<FamilyKey, std::vector<std::int32_t>> members;
    std::unordered_map<std::int32_t, FamilyKey> family_of_mesh;
    for (const Leaf& leaf : model_.leaves) {
        if (!usable(leaf)) continue;
        const auto [it, first] = family_of_mesh.try_emplace(leaf.mesh, family_key(leaf, has_uvs(leaf)));
        if (first) members[it->second].push_back(leaf.mesh);
    }

    std::map<std::tuple<std::uint32_t, int, bool>, std::size_t> bucket_of;  // (lot, material, uvs)
    std::map<std::tuple<std::int32_t, int, bool>, std::size_t> group_of;    // (mesh, material, mirrored)
    std::map<FamilyKey, std::size_t> family_of;
    for (std::size_t i = 0; i < model_.leaves.size(); ++i) {
        const Leaf& leaf = model_.leaves[i];
        if (!usable(leaf)) continue;
        const bool uvs = has_uvs(leaf);
        const int material = material_for(leaf.material, uvs);
        const auto index = static_cast<std::uint32_t>(i);
        const FamilyKey& fkey = family_of_mesh.at(leaf.mesh);
        if (uses_[static_cast<std::size_t>(leaf.mesh)] == 1 && members[fkey].size() == 1) {
            const auto [it, inserted] = bucket_of.try_emplace({leaf.lot, material, uvs}, buckets_.size());
            if (inserted) {
                buckets_.push_back(Bucket{material, uvs, {}});
                lot_buckets_[leaf.lot].push_back(it->second);
            }
            buckets_[it->second].leaves.push_back(index);
            continue;
        }
        bool mirrored = false;
        if (!is_identity(leaf.transform)) {
            glm::mat4 matrix;
            if (!trs_matrix(leaf.transform, matrix)) {
                baked_.push_back(index);
                continue;
            }
            mirrored = glm::determinant(glm::mat3(matrix)) < 0.0f;
        }
        const auto [git, fresh] = group_of.try_emplace({leaf.mesh, material, mirrored}, groups_.size());
        if (fresh) {
            InstanceGroup g;
            g.mesh = leaf.mesh;
            g.material = material;
            g.mirrored = mirrored;
            const auto [fit, new_family] = family_of.try_emplace(fkey, families_.size());
            if (new_family) {
                families_.emplace_back();
                families_.back().uvs = uvs;
                families_.back().members = members[fkey];
            }
            g.family = fit->second;
            groups_.push_back(std::move(g));
        }
        groups_[git->second].leaves.push_back(index);
    }
}

void GltfBuilder::write_nodes() {
    if (binary_) head_.assign(20, '\0');  // GLB header and JSON chunk header, patched in finish()
    head_ += R"({"asset":{"version":"2.0","generator":"proclod"},"scene":0,)";
    head_ += R"("scenes":[{"name":"proclod","nodes":[0]}],"nodes":[{"name":"proclod")";
    const std::size_t children = lot_buckets_.size() + groups_.size() + baked_.size();
    if (children > 0) {
        head_ += ",\"children\":[";
        for (std::size_t i = 1; i <= children; ++i) {
            if (i > 1) head_ += ',';
            append_uint(head_, i);
        }
        head_ += ']';
    }
    head_ += '}';
    for (const auto& [lot, buckets] : lot_buckets_) write_lot_node(lot, buckets);
    for (const InstanceGroup& g : groups_) write_instance_node(g);
    for (std::uint32_t leaf : baked_) write_baked_node(leaf);
    head_ += ']';
}

void GltfBuilder::write_lot_node(std::uint32_t lot, const std::vector<std::size_t>& buckets) {
    std::string& mesh = meshes_.next();
    mesh += "{\"name\":\"lot_";
    append_uint(mesh, lot);
    mesh += "\",\"primitives\":[";
    // The primitives with uvs share one set of vertex accessors, those
    // without another; each has its own indices. In first-use order.
    std::vector<std::string> primitives(buckets.size());
    for (const bool uvs : {false, true}) {
        std::vector<const Bucket*> set;
        std::vector<std::size_t> at;
        for (std::size_t k = 0; k < buckets.size(); ++k)
            if (buckets_[buckets[k]].uvs == uvs) {
                set.push_back(&buckets_[buckets[k]]);
                at.push_back(k);
            }
        if (set.empty()) continue;
        std::vector<std::string> made;
        merged_primitives(set, made);
        for (std::size_t k = 0; k < made.size(); ++k) primitives[at[k]] = std::move(made[k]);
    }
    bool first = true;
    for (const std::string& primitive : primitives) {
        if (primitive.empty()) continue;
        if (!first) mesh += ',';
        first = false;
        mesh += primitive;
    }
    mesh += "]}";
    head_ += ",{\"name\":\"lot_";
    append_uint(head_, lot);
    head_ += "\",\"mesh\":";
    append_uint(head_, meshes_.size - 1);
    head_ += ",\"extras\":{\"lot\":";
    append_uint(head_, lot);
    head_ += "}}";
}

void GltfBuilder::write_baked_node(std::uint32_t index) {
    const Leaf& leaf = model_.leaves[index];
    const TriMesh& m = model_.meshes[static_cast<std::size_t>(leaf.mesh)];
    const bool uvs = m.uvs.size() == m.positions.size();
    const Bucket alone{material_for(leaf.material, uvs), uvs, {index}};
    std::vector<std::string> primitive;
    merged_primitives({&alone}, primitive);
    const bool stored = !primitive.empty() && !primitive[0].empty();
    if (stored) meshes_.next() += "{\"primitives\":[" + primitive[0] + "]}";
    // Name "Rule_index": the quoted rule name without its closing quote.
    head_ += ",{\"name\":";
    if (leaf.rule < quoted_names_.size()) head_.append(quoted_names_[leaf.rule], 0, quoted_names_[leaf.rule].size() - 1);
    else head_ += "\"leaf";
    head_ += '_';
    append_uint(head_, index);
    head_ += '"';
    if (stored) {
        head_ += ",\"mesh\":";
        append_uint(head_, meshes_.size - 1);
    }
    head_ += '}';
}

// The primitives that merge each bucket's leaves in world space (their
// transforms applied), all over one set of vertex accessors (the buckets all
// have uvs or all have none) with indices of their own: out[k] is bucket k's
// JSON, empty when it stored nothing.
void GltfBuilder::merged_primitives(const std::vector<const Bucket*>& buckets, std::vector<std::string>& out) {
    scratch_positions_.clear();
    scratch_normals_.clear();
    scratch_uvs_.clear();
    scratch_features_.clear();
    scratch_indices_.clear();
    out.assign(buckets.size(), std::string());
    const bool features = !row_of_leaf_.empty();
    const bool uvs = !buckets.empty() && buckets.front()->uvs;
    std::vector<glm::vec3> normals;
    std::vector<std::size_t> first_index(buckets.size() + 1, 0);
    for (std::size_t b = 0; b < buckets.size(); ++b) {
        first_index[b] = scratch_indices_.size();
        for (std::uint32_t index : buckets[b]->leaves) {
            const Leaf& leaf = model_.leaves[index];
            const TriMesh& source = model_.meshes[static_cast<std::size_t>(leaf.mesh)];
            const bool identity = is_identity(leaf.transform);
            TriMesh baked;
            if (!identity) baked = bake(source, leaf.transform);
            const TriMesh& mesh = identity ? source : baked;
            const std::size_t index_count = mesh.indices.size() / 3 * 3;
            output_normals(mesh, normals);
            const auto base = static_cast<std::uint32_t>(scratch_positions_.size());
            scratch_positions_.insert(scratch_positions_.end(), mesh.positions.begin(), mesh.positions.end());
            scratch_normals_.insert(scratch_normals_.end(), normals.begin(), normals.end());
            if (uvs) scratch_uvs_.insert(scratch_uvs_.end(), mesh.uvs.begin(), mesh.uvs.end());
            for (std::size_t k = 0; k < index_count; ++k) scratch_indices_.push_back(base + mesh.indices[k]);
            if (features)
                scratch_features_.insert(scratch_features_.end(), mesh.positions.size(),
                                         static_cast<float>(row_of_leaf_[index]));
        }
    }
    first_index[buckets.size()] = scratch_indices_.size();
    if (scratch_positions_.empty() || scratch_indices_.empty()) return;
    const std::size_t n = scratch_positions_.size();
    Geometry g;
    g.position = add_positions(scratch_positions_);
    g.normal = add_accessor(kNormals, scratch_normals_.data(), n * sizeof(glm::vec3), kComponentFloat, n, "VEC3");
    if (uvs && scratch_uvs_.size() == n)
        g.texcoord = add_accessor(kTexcoords, scratch_uvs_.data(), n * sizeof(glm::vec2), kComponentFloat, n, "VEC2");
    if (features) {
        g.feature = add_accessor(kFeatureIds, scratch_features_.data(), n * sizeof(float), kComponentFloat, n, "SCALAR");
        has_mesh_features_ = true;
    }
    // featureCount is the number of distinct IDs in the attribute, which the
    // primitives share: count them exactly.
    std::size_t distinct = 0;
    if (features) {
        std::vector<std::uint32_t> ids;
        for (const Bucket* bucket : buckets)
            for (std::uint32_t index : bucket->leaves) ids.push_back(row_of_leaf_[index]);
        std::sort(ids.begin(), ids.end());
        distinct = static_cast<std::size_t>(std::unique(ids.begin(), ids.end()) - ids.begin());
    }
    for (std::size_t b = 0; b < buckets.size(); ++b) {
        const std::size_t count = first_index[b + 1] - first_index[b];
        if (count == 0) continue;
        g.indices = add_indices(scratch_indices_.data() + first_index[b], count, n);
        append_primitive(out[b], g, buckets[b]->material, distinct);
    }
}

// The vertex accessors of a family (all its members' vertices, duplicates
// once), mirrored (x negated) or not; built on first use.
const VertexSet& GltfBuilder::family_vertices(std::size_t index, bool mirrored) {
    Family& family = families_[index];
    int& slot = family.vertices[mirrored ? 1 : 0];
    if (slot >= 0) return vertex_sets_[static_cast<std::size_t>(slot)];
    if (!family.built) {
        family.built = true;
        struct Key {
            std::array<float, 8> v;
            bool operator==(const Key& o) const { return std::memcmp(v.data(), o.v.data(), sizeof v) == 0; }
        };
        struct Hash {
            std::size_t operator()(const Key& k) const {
                std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the bit patterns
                for (float f : k.v) {
                    std::uint32_t b;
                    std::memcpy(&b, &f, 4);
                    h = (h ^ b) * 1099511628211ull;
                }
                return static_cast<std::size_t>(h);
            }
        };
        std::unordered_map<Key, std::uint32_t, Hash> vertex_of;
        std::vector<glm::vec3> normals;
        for (std::int32_t member : family.members) {
            const TriMesh& mesh = model_.meshes[static_cast<std::size_t>(member)];
            output_normals(mesh, normals);
            std::vector<std::uint32_t>& remap = family_remap_[static_cast<std::size_t>(member)];
            remap.resize(mesh.positions.size());
            for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
                const glm::vec3 p = mesh.positions[v], n = normals[v];
                const glm::vec2 t = family.uvs ? mesh.uvs[v] : glm::vec2(0.0f);
                const Key key{{p.x, p.y, p.z, n.x, n.y, n.z, t.x, t.y}};
                const auto [it, inserted] =
                    vertex_of.try_emplace(key, static_cast<std::uint32_t>(family.positions.size()));
                if (inserted) {
                    family.positions.push_back(p);
                    family.normals.push_back(n);
                    if (family.uvs) family.uvs_data.push_back(t);
                }
                remap[v] = it->second;
            }
        }
    }
    scratch_positions_ = family.positions;
    scratch_normals_ = family.normals;
    if (mirrored)
        for (std::size_t v = 0; v < scratch_positions_.size(); ++v) {
            scratch_positions_[v].x = -scratch_positions_[v].x;
            scratch_normals_[v].x = -scratch_normals_[v].x;
        }
    VertexSet set;
    const std::size_t n = scratch_positions_.size();
    set.count = n;
    set.accessors.position = add_positions(scratch_positions_);
    set.accessors.normal =
        add_accessor(kNormals, scratch_normals_.data(), n * sizeof(glm::vec3), kComponentFloat, n, "VEC3");
    if (family.uvs)
        set.accessors.texcoord =
            add_accessor(kTexcoords, family.uvs_data.data(), n * sizeof(glm::vec2), kComponentFloat, n, "VEC2");
    vertex_sets_.push_back(set);
    slot = static_cast<int>(vertex_sets_.size() - 1);
    return vertex_sets_.back();
}

void GltfBuilder::write_instance_node(const InstanceGroup& group) {
    const VertexSet& set = family_vertices(group.family, group.mirrored);
    Geometry g = set.accessors;
    // The member's triangles in family vertex numbers (flipped for a mirror),
    // stored once for all its materials.
    const auto [cached, fresh] = indices_of_mesh_.try_emplace({group.mesh, group.mirrored}, -1);
    if (fresh) {
        const TriMesh& mesh = model_.meshes[static_cast<std::size_t>(group.mesh)];
        const std::vector<std::uint32_t>& remap = family_remap_[static_cast<std::size_t>(group.mesh)];
        scratch_indices_.clear();
        const std::size_t index_count = mesh.indices.size() / 3 * 3;
        for (std::size_t k = 0; k < index_count; k += 3) {
            const std::uint32_t a = remap[mesh.indices[k]], b = remap[mesh.indices[k + 1]],
                                c = remap[mesh.indices[k + 2]];
            if (group.mirrored) scratch_indices_.insert(scratch_indices_.end(), {a, c, b});
            else scratch_indices_.insert(scratch_indices_.end(), {a, b, c});
        }
        cached->second = add_indices(scratch_indices_.data(), scratch_indices_.size(), set.count);
    }
    g.indices = cached->second;

    const Leaf& first = model_.leaves[group.leaves.front()];
    std::string name;
    if (first.asset >= 0 && static_cast<std::size_t>(first.asset) < model_.assets.size())
        name = portable_path(model_.assets[static_cast<std::size_t>(first.asset)]);
    else name = "mesh_" + std::to_string(group.mesh);
    if (first.lod_kind == Leaf::LodKind::Impostor) name += " impostor";
    else if (first.lod_kind == Leaf::LodKind::Reduced) name += " level " + std::to_string(first.level);
    if (group.mirrored) name += " mirrored";
    const std::string quoted = json_quoted(name);

    std::string& out = meshes_.next();
    out += "{\"name\":" + quoted + ",\"primitives\":[";
    append_primitive(out, g, group.material, 0);
    out += ']';
    if (group.mirrored) out += ",\"extras\":{\"mirrored\":true}";
    out += '}';

    // Instance attributes, one element per leaf.
    const std::size_t n = group.leaves.size();
    std::vector<glm::vec3> translations(n), scales(n);
    std::vector<glm::quat> rotations(n);
    std::vector<float> ids;
    for (std::size_t i = 0; i < n; ++i) {
        const Leaf& leaf = model_.leaves[group.leaves[i]];
        glm::mat4 m(1.0f);
        if (!is_identity(leaf.transform)) trs_matrix(leaf.transform, m);
        if (group.mirrored) m = m * kMirror;
        const Trs t = decompose(m);
        translations[i] = t.translation;
        rotations[i] = t.rotation;
        scales[i] = t.scale;
        if (!row_of_leaf_.empty()) ids.push_back(static_cast<float>(row_of_leaf_[group.leaves[i]]));
    }
    const int t = add_accessor(kInstanceVec3, translations.data(), n * sizeof(glm::vec3), kComponentFloat, n, "VEC3");
    // glm::quat is stored x, y, z, w (GLM_FORCE_QUAT_DATA_XYZW is not needed:
    // write the components explicitly).
    std::vector<float> xyzw(4 * n);
    for (std::size_t i = 0; i < n; ++i) {
        xyzw[4 * i] = rotations[i].x;
        xyzw[4 * i + 1] = rotations[i].y;
        xyzw[4 * i + 2] = rotations[i].z;
        xyzw[4 * i + 3] = rotations[i].w;
    }
    const int r = add_accessor(kInstanceVec4, xyzw.data(), n * 4 * sizeof(float), kComponentFloat, n, "VEC4");
    const int s = add_accessor(kInstanceVec3, scales.data(), n * sizeof(glm::vec3), kComponentFloat, n, "VEC3");
    int f = -1;
    std::size_t distinct = 0;
    if (!ids.empty()) {
        f = add_accessor(kFeatureIds, ids.data(), n * sizeof(float), kComponentFloat, n, "SCALAR");
        has_instance_features_ = true;
        std::sort(ids.begin(), ids.end());
        distinct = static_cast<std::size_t>(std::unique(ids.begin(), ids.end()) - ids.begin());
    }

    head_ += ",{\"name\":" + quoted + ",\"mesh\":";
    append_uint(head_, meshes_.size - 1);
    head_ += ",\"extensions\":{\"EXT_mesh_gpu_instancing\":{\"attributes\":{\"TRANSLATION\":";
    append_uint(head_, static_cast<std::uint64_t>(t));
    head_ += ",\"ROTATION\":";
    append_uint(head_, static_cast<std::uint64_t>(r));
    head_ += ",\"SCALE\":";
    append_uint(head_, static_cast<std::uint64_t>(s));
    if (f >= 0) {
        head_ += ",\"_FEATURE_ID_0\":";
        append_uint(head_, static_cast<std::uint64_t>(f));
    }
    head_ += "}}";
    if (f >= 0) {
        head_ += ",\"EXT_instance_features\":";
        append_feature_ids(head_, distinct);
    }
    head_ += "}}";
}

// {"featureIds":[...]} of EXT_mesh_features and EXT_instance_features: the
// _FEATURE_ID_0 attribute, rows of property table 0.
void GltfBuilder::append_feature_ids(std::string& out, std::size_t features) const {
    out += "{\"featureIds\":[{\"featureCount\":";
    append_uint(out, std::max<std::size_t>(features, 1));
    out += ",\"attribute\":0,\"propertyTable\":0}]}";
}

void GltfBuilder::append_primitive(std::string& out, const Geometry& g, int material, std::size_t features) const {
    out += "{\"attributes\":{\"POSITION\":";
    append_uint(out, static_cast<std::uint64_t>(g.position));
    out += ",\"NORMAL\":";
    append_uint(out, static_cast<std::uint64_t>(g.normal));
    if (g.texcoord >= 0) {
        out += ",\"TEXCOORD_0\":";
        append_uint(out, static_cast<std::uint64_t>(g.texcoord));
    }
    if (g.feature >= 0) {
        out += ",\"_FEATURE_ID_0\":";
        append_uint(out, static_cast<std::uint64_t>(g.feature));
    }
    out += "},\"indices\":";
    append_uint(out, static_cast<std::uint64_t>(g.indices));
    out += ",\"material\":";
    append_uint(out, static_cast<std::uint64_t>(material));
    if (g.feature >= 0) {
        out += ",\"extensions\":{\"EXT_mesh_features\":";
        append_feature_ids(out, features);
        out += '}';
    }
    out += '}';
}

// A POSITION accessor, with the min/max glTF requires. They must equal the
// stored float32 values exactly (the validator checks): each float is written
// widened to double, whose shortest text reads back as exactly that float.
int GltfBuilder::add_positions(const std::vector<glm::vec3>& positions) {
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const glm::vec3& p : positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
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
    return add_accessor(kPositions, positions.data(), positions.size() * sizeof(glm::vec3), kComponentFloat,
                        positions.size(), "VEC3", bounds);
}

// 16-bit indices halve the index data of small meshes; 65535 is the
// primitive restart value and must not occur, hence the strict bound.
int GltfBuilder::add_indices(const std::uint32_t* indices, std::size_t count, std::size_t vertex_count) {
    if (vertex_count <= 65535) {
        scratch_indices16_.assign(indices, indices + count);
        return add_accessor(kIndices16, scratch_indices16_.data(), count * sizeof(std::uint16_t),
                            kComponentUnsignedShort, count, "SCALAR");
    }
    return add_accessor(kIndices32, indices, count * sizeof(std::uint32_t), kComponentUnsignedInt, count, "SCALAR");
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

// A bufferView of its own after the sections; returns its blob index (the
// view's index is known once the sections are laid out).
int GltfBuilder::add_blob(std::string bytes) {
    Blob blob;
    blob.size = bytes.size();
    blob.bytes = std::move(bytes);
    blob.bytes.resize(round_up4(blob.size), '\0');
    blobs_.push_back(std::move(blob));
    return static_cast<int>(blobs_.size() - 1);
}

// glTF material for a model material index, for a primitive with or without
// uvs; an index past the table (which a well-formed model never has) gets a
// default material.
int GltfBuilder::material_for(std::uint32_t material, bool has_uvs) {
    const std::size_t slot = std::min<std::size_t>(material, model_.materials.size());
    std::array<int, 2>& variants = material_of_slot_[slot];
    const auto has_images = [](const Material& m) {
        return !m.texture_file.empty() || m.texture_image || !m.normal_file.empty() || !m.emissive_file.empty() ||
               !m.occlusion_file.empty() || !m.metallic_file.empty() || !m.roughness_file.empty() ||
               !m.opacity_file.empty();
    };
    if (!has_uvs || slot == model_.materials.size() || !has_images(model_.materials[slot])) {
        if (variants[0] < 0) variants[0] = add_material(slot, -1, false);
        return variants[0];
    }
    if (variants[1] < 0) {
        // Unusable files are reported (once each) and left out.
        const Material& m = model_.materials[slot];
        const int texture = m.texture_file.empty() && !m.texture_image && m.opacity_file.empty() ? -1 : texture_for(m);
        const bool other = !m.normal_file.empty() || !m.emissive_file.empty() || !m.occlusion_file.empty() ||
                           !m.metallic_file.empty() || !m.roughness_file.empty();
        variants[1] = texture < 0 && !other ? material_for(material, false) : add_material(slot, texture, true);
    }
    return variants[1];
}

// Writes one glTF material; `texture` is its base colour texture or -1;
// `channels`: with the material's other texture channels (a primitive with
// uvs). CGA's channels go to glTF's slots as the CGA reference maps them:
// normalmap -> normalTexture, emissivemap -> emissiveTexture, occlusionmap
// -> occlusionTexture (R), metallicmap (B) and roughnessmap (G) ->
// metallicRoughnessTexture, which is one image: they are written when they
// name the same file or only one is set. A map replaces its scalar (CGA:
// "if a map is present the corresponding scalar value is ignored"): its
// factor is written as 1.
int GltfBuilder::add_material(std::size_t slot, int texture, bool channels) {
    const Material m = slot < model_.materials.size() ? model_.materials[slot] : Material{};
    const auto unit = [](float v, float fallback) { return std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : fallback; };
    std::string& out = materials_.next();
    // The material's own name (from the asset's MTL), else its number.
    out += "{\"name\":";
    out += slot == model_.materials.size() ? json_quoted("default")
           : !m.name.empty()               ? json_quoted(m.name)
                                           : json_quoted("material_" + std::to_string(slot));
    out += ",\"pbrMetallicRoughness\":{\"baseColorFactor\":[";
    for (int k = 0; k < 4; ++k) {
        if (k) out += ',';
        append_real(out, unit(m.color[k], 1.0f));
    }
    out += ']';
    // The base colour texture is placed as the colour map (as the opacity
    // map when it stands alone).
    const bool color_map = !m.texture_file.empty() || m.texture_image;
    if (color_map && !m.opacity_file.empty() && texture >= 0 &&
        m.transforms[kColorMap] != m.transforms[kOpacityMap])
        diags_.warning({}, "material '" + (m.name.empty() ? "material_" + std::to_string(slot) : m.name) +
                               "': the opacitymap is placed unlike the colormap (su, sv, tu, tv, rw), and glTF has the "
                               "opacity in the base colour texture's alpha; it is written with the colormap's placement");
    if (texture >= 0) append_texture_info(out, "baseColorTexture", texture, m.transforms[color_map ? kColorMap : kOpacityMap]);
    const auto channel = [&](const std::string& file) {
        if (!channels || file.empty()) return -1;
        const int image = image_for_file(file);
        return image < 0 ? -1 : texture_of_image(image, false);
    };
    std::string mr_file = m.metallic_file.empty() ? m.roughness_file : m.metallic_file;
    if (channels && !m.metallic_file.empty() && !m.roughness_file.empty() && m.metallic_file != m.roughness_file) {
        diags_.warning({}, "material '" + (m.name.empty() ? "material_" + std::to_string(slot) : m.name) +
                               "': metallicmap '" + m.metallic_file + "' and roughnessmap '" + m.roughness_file +
                               "' are different images, and glTF has one metallicRoughnessTexture; both left out");
        mr_file.clear();
    }
    const int metal_rough = channel(mr_file);
    const bool metal_map = metal_rough >= 0 && (m.metallic_file == mr_file);
    const bool rough_map = metal_rough >= 0 && (m.roughness_file == mr_file);
    if (metal_rough >= 0)
        append_texture_info(out, "metallicRoughnessTexture", metal_rough,
                            m.transforms[metal_map ? kMetallicMap : kRoughnessMap]);
    out += ",\"metallicFactor\":";
    append_real(out, metal_map ? 1.0f : unit(m.metallic, 0.0f));
    out += ",\"roughnessFactor\":";
    append_real(out, rough_map ? 1.0f : unit(m.roughness, 0.8f));
    out += '}';
    append_texture_info(out, "normalTexture", channel(m.normal_file), m.transforms[kNormalMap]);
    append_texture_info(out, "occlusionTexture", channel(m.occlusion_file), m.transforms[kOcclusionMap]);
    const int emissive = channel(m.emissive_file);
    append_texture_info(out, "emissiveTexture", emissive, m.transforms[kEmissiveMap]);
    const glm::vec3 e = emissive >= 0 ? glm::vec3(1.0f) : m.emissive;
    if (e != glm::vec3(0.0f)) {
        out += ",\"emissiveFactor\":[";
        for (int k = 0; k < 3; ++k) {
            if (k) out += ',';
            append_real(out, unit(e[k], 0.0f));
        }
        out += ']';
    }
    // Alpha-tested (impostor quads, seen from both sides) wins over blending.
    if (m.alpha_mask) {
        out += ",\"alphaMode\":\"MASK\",\"alphaCutoff\":";
        append_real(out, unit(m.alpha_cutoff, 0.5f));
        out += ",\"doubleSided\":true";
    } else if (unit(m.color.w, 1.0f) < 1.0f || (texture >= 0 && !m.opacity_file.empty())) {
        out += ",\"alphaMode\":\"BLEND\"";
    }
    // The colormap path as written in the rules is kept for tools (as a file
    // name when it is absolute: no host path in the file).
    if (!m.texture.empty()) out += ",\"extras\":{\"texture\":" + json_quoted(portable_path(m.texture)) + "}";
    out += '}';
    return static_cast<int>(materials_.size - 1);
}

// The glTF texture of a material's texture_file (else its texture_image),
// or -1 when the image is not usable (reported once per file).
int GltfBuilder::texture_for(const Material& material) {
    int image = -1;
    if (!material.opacity_file.empty()) image = image_with_opacity(material);
    if (image < 0 && !material.texture_file.empty()) image = image_for_file(material.texture_file);
    else if (image < 0 && material.texture_image) image = image_for_bytes(material.texture_image);
    if (image < 0) return -1;
    return texture_of_image(image, material.alpha_mask);
}

// The glTF texture of an image with the clamped or repeating sampler.
int GltfBuilder::texture_of_image(int image, bool clamp) {
    const int sampler = sampler_for(clamp);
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

// The glTF image of encoded bytes in memory (an image read back from a glTF
// file), embedding them on first use; -1 (and a warning) when they are not
// a PNG or JPEG image.
int GltfBuilder::image_for_bytes(const std::shared_ptr<const std::string>& bytes) {
    if (!bytes) return -1;
    const auto [it, inserted] = image_of_bytes_.try_emplace(bytes.get(), -1);
    if (!inserted) return it->second;
    EmbeddedImage image;
    image.bytes = *bytes;
    image.size = bytes->size();
    image.mime = image_mime_type(image.bytes);
    if (!image.mime || image.size > kMaxImageBytes) {
        diags_.warning({}, "an embedded texture image is not a PNG or JPEG image of at most 64 MiB; material "
                           "written untextured");
        return -1;
    }
    image.bytes.resize(round_up4(image.size), '\0');
    images_.push_back(std::move(image));
    it->second = static_cast<int>(images_.size() - 1);
    return it->second;
}

// A textureInfo member `name` of texture `texture` (nothing when it is -1),
// with its map's placement as KHR_texture_transform. CGA's texture
// coordinates have v up, glTF's v down (g = (u, 1 - v)); CGA's
// uv' = R(rw) S uv + t is, in glTF's, uv' = R'(rw) S uv + o with the
// extension's rotation R' (clockwise in math terms: its "counter-clockwise"
// is in the image, v down) and o = (tu - sv sin rw, 1 - tv - sv cos rw).
void GltfBuilder::append_texture_info(std::string& out, const char* name, int texture, const TextureTransform& t) {
    if (texture < 0) return;
    out += ",\"";
    out += name;
    out += "\":{\"index\":";
    append_uint(out, static_cast<std::uint64_t>(texture));
    const auto finite = [](float v, float fallback) { return std::isfinite(v) ? v : fallback; };
    const TextureTransform p{finite(t.su, 1.0f), finite(t.sv, 1.0f), finite(t.tu, 0.0f), finite(t.tv, 0.0f),
                             finite(t.rw, 0.0f)};
    if (!p.identity()) {
        has_texture_transform_ = true;
        const double r = double(p.rw) * std::numbers::pi / 180.0;
        const double ox = double(p.tu) - double(p.sv) * std::sin(r), oy = 1.0 - double(p.tv) - double(p.sv) * std::cos(r);
        out += ",\"extensions\":{\"KHR_texture_transform\":{\"offset\":[";
        append_real(out, float(ox));
        out += ',';
        append_real(out, float(oy));
        out += "],\"rotation\":";
        append_real(out, float(r));
        out += ",\"scale\":[";
        append_real(out, p.su);
        out += ',';
        append_real(out, p.sv);
        out += "]}}";
    }
    out += '}';
}

// The colour map (file or bytes; white without one) with the opacity map
// in its alpha (assets::with_opacity), embedded as a PNG once per pair; -1
// (and a warning, once) when either image cannot be read or decoded (the
// colour map alone is used then).
int GltfBuilder::image_with_opacity(const Material& m) {
    const std::string color_key = !m.texture_file.empty() ? "file:" + m.texture_file
                                  : m.texture_image         ? "bytes:" + std::to_string(reinterpret_cast<std::uintptr_t>(m.texture_image.get()))
                                                            : std::string("none");
    const auto [it, inserted] = image_of_opacity_.try_emplace(color_key + "\n" + m.opacity_file, -1);
    if (!inserted) return it->second;
    assets::RgbaImage color, opacity;
    std::string why;
    EmbeddedImage raw;
    if (!read_image(m.opacity_file, raw, why) ||
        !assets::decode_image(std::string_view(raw.bytes).substr(0, raw.size), opacity, why)) {
        diags_.warning({}, "opacity map '" + m.opacity_file + "' " + why + "; material written without it");
        return -1;
    }
    if (!m.texture_file.empty() || m.texture_image) {
        std::string bytes;
        if (!m.texture_file.empty()) {
            EmbeddedImage c;
            if (!read_image(m.texture_file, c, why)) return -1;  // image_for_file says why
            bytes = c.bytes.substr(0, c.size);
        } else {
            bytes = *m.texture_image;
        }
        if (!assets::decode_image(bytes, color, why)) {
            diags_.warning({}, "texture '" + (m.texture_file.empty() ? std::string("(embedded)") : m.texture_file) +
                                   "' " + why + "; its opacity map is not applied");
            return -1;
        }
    }
    EmbeddedImage image;
    image.bytes = assets::encode_png(assets::with_opacity(color, opacity));
    image.size = image.bytes.size();
    image.mime = "image/png";
    if (image.size == 0 || image.size > kMaxImageBytes) return -1;
    image.bytes.resize(round_up4(image.size), '\0');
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

// ---------------------------------------------------------------- metadata

template <class T>
void append_pod(std::string& out, T v) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    out.append(bytes, sizeof(T));
}

// Enum values {"name":..., "value":...}: names must be unique and non-empty,
// so an empty or repeated one gets " #index" (a well-formed Model has none).
std::string enum_values(const std::vector<std::string>& names) {
    std::unordered_set<std::string> taken;
    std::string out;
    for (std::size_t i = 0; i < names.size(); ++i) {
        std::string name = names[i];
        if (name.empty() || !taken.insert(name).second) {
            name = names[i] + " #" + std::to_string(i);
            while (!taken.insert(name).second) name += "'";
        }
        if (i) out += ',';
        out += "{\"name\":" + json_quoted(name) + ",\"value\":" + std::to_string(i) + "}";
    }
    return out;
}

// The product rows as an EXT_structural_metadata property table (see the
// file header); its JSON is completed in finish(), once view numbers are known.
void GltfBuilder::write_metadata() {
    const std::size_t rows = row_leaf_.size();
    if (rows == 0) return;
    const bool wide_names = model_.names.size() + 1 > 65535;
    bool bad_rule = false;
    bool lod = false;
    std::string lot, rule, tag_values, tag_offsets, asset, kind, level, keep;
    std::uint32_t tag_count = 0;
    const auto name_value = [&](std::string& out, std::uint32_t v) {
        if (wide_names) append_pod<std::uint32_t>(out, v);
        else append_pod<std::uint16_t>(out, static_cast<std::uint16_t>(v));
    };
    for (std::uint32_t leaf_index : row_leaf_) {
        const Leaf& l = model_.leaves[leaf_index];
        append_pod<std::uint32_t>(lot, l.lot);
        if (l.rule >= model_.names.size()) bad_rule = true;
        name_value(rule, std::min<std::size_t>(l.rule, model_.names.size()));
        append_pod<std::uint32_t>(tag_offsets, tag_count);
        if (l.tags < model_.tag_sets.size())
            for (std::uint32_t t : model_.tag_sets[l.tags])
                if (t < model_.names.size()) {
                    name_value(tag_values, t);
                    ++tag_count;
                }
        const bool has_asset = l.asset >= 0 && static_cast<std::size_t>(l.asset) < model_.assets.size();
        append_pod<std::int32_t>(asset, has_asset ? l.asset : -1);
        append_pod<std::uint8_t>(kind, static_cast<std::uint8_t>(l.lod_kind));
        append_pod<std::int32_t>(level, l.level);
        append_pod<float>(keep, std::isfinite(l.keep) ? l.keep : -1.0f);
        lod = lod || l.lod_kind != Leaf::LodKind::None || l.level != -1 || l.keep >= 0;
    }
    append_pod<std::uint32_t>(tag_offsets, tag_count);
    if (tag_values.empty()) tag_values.assign(4, '\0');  // a bufferView has at least one byte; no array uses it

    std::vector<std::string> names = model_.names;
    if (bad_rule) names.push_back("(unknown)");
    std::vector<std::string> assets;
    for (const std::string& a : model_.assets) assets.push_back(portable_path(a));
    std::string& schema = metadata_schema_;
    schema = R"J({"schema":{"id":"proclod","name":"proclod products","classes":{"product":{"name":"product",)J";
    schema += R"J("description":"A product of the rules: a leaf shape (metadata leaves), or the leaves of one lot )J";
    schema += R"J(with the same rule, tags, asset and LoD form (metadata lots)","properties":{)J";
    schema += R"J("lot":{"description":"index of the lot in the input","type":"SCALAR","componentType":"UINT32"},)J";
    schema += R"J("rule":{"description":"the rule (shape symbol) that made it","type":"ENUM","enumType":"name"},)J";
    schema += R"J("tags":{"description":"semantic tags of the rules above it","type":"ENUM","enumType":"name",)J";
    schema += R"J("array":true},"asset":{"description":"inserted asset, as the rules name it","type":"ENUM",)J";
    schema += R"J("enumType":"asset","noData":"(none)"})J";
    if (lod) {
        schema += R"J(,"lod":{"description":"what the LoD frame made of it","type":"ENUM","enumType":"lodKind"},)J";
        schema += R"J("level":{"description":"LoD level (-1: none)","type":"SCALAR","componentType":"INT32",)J";
        schema += R"J("noData":-1},"keep":{"description":"LoD keep factor in percent (-1: none)","type":"SCALAR",)J";
        schema += R"J("componentType":"FLOAT32","noData":-1})J";
    }
    schema += R"J(}}},"enums":{"name":{"valueType":")J";
    schema += wide_names ? "UINT32" : "UINT16";
    schema += R"J(","values":[)J" + enum_values(names) + "]}";
    schema += R"J(,"asset":{"valueType":"INT32","values":[{"name":"(none)","value":-1})J";
    if (!assets.empty()) {
        // "(none)" must stay unique: an asset of that name (unlikely) is renamed.
        for (std::string& a : assets)
            if (a == "(none)") a += " #";
        schema += "," + enum_values(assets);
    }
    schema += "]}";
    if (lod)
        schema += R"J(,"lodKind":{"valueType":"UINT8","values":[{"name":"none","value":0},{"name":"full","value":1},)J"
                  R"J({"name":"reduced","value":2},{"name":"impostor","value":3}]})J";
    schema += "}}";  // enums, schema; the extension object stays open for the table
    table_rows_ = rows;
    columns_.clear();
    columns_.push_back({"lot", add_blob(std::move(lot)), -1});
    columns_.push_back({"rule", add_blob(std::move(rule)), -1});
    const int offsets = add_blob(std::move(tag_offsets));
    columns_.push_back({"tags", add_blob(std::move(tag_values)), offsets});
    columns_.push_back({"asset", add_blob(std::move(asset)), -1});
    if (lod) {
        columns_.push_back({"lod", add_blob(std::move(kind)), -1});
        columns_.push_back({"level", add_blob(std::move(level)), -1});
        columns_.push_back({"keep", add_blob(std::move(keep)), -1});
    }
}

// Pads the sections, describes them and the blobs and images as bufferViews;
// returns the buffer size.
std::size_t GltfBuilder::layout_sections() {
    std::size_t offset = 0;
    for (std::size_t v = 0; v < view_order_.size(); ++v) {
        std::string& bytes = sections_[view_order_[v]];
        if (v > 0) views_json_ += ',';
        const Section section = view_order_[v];
        views_json_ += "{\"buffer\":0,\"byteOffset\":" + std::to_string(offset) +
                       ",\"byteLength\":" + std::to_string(bytes.size());
        if (kSectionStride[section] > 0) views_json_ += ",\"byteStride\":" + std::to_string(kSectionStride[section]);
        if (kSectionTarget[section] > 0) views_json_ += ",\"target\":" + std::to_string(kSectionTarget[section]);
        views_json_ += "}";
        bytes.resize(round_up4(bytes.size()), '\0');
        offset += bytes.size();
    }
    // Property table columns, then images, one view each (no target: not vertex data).
    const auto own_view = [&](std::size_t size, std::size_t padded) {
        if (!views_json_.empty()) views_json_ += ',';
        views_json_ += "{\"buffer\":0,\"byteOffset\":" + std::to_string(offset) +
                       ",\"byteLength\":" + std::to_string(size) + "}";
        offset += padded;
    };
    for (const Blob& blob : blobs_) own_view(blob.size, blob.bytes.size());
    for (std::size_t i = 0; i < images_.size(); ++i) {
        const EmbeddedImage& image = images_[i];
        if (i > 0) images_json_ += ',';
        images_json_ += "{\"bufferView\":" + std::to_string(view_order_.size() + blobs_.size() + i) +
                        ",\"mimeType\":\"" + image.mime + "\"}";
        own_view(image.size, image.bytes.size());
    }
    // The property table, now that its views have numbers.
    if (!columns_.empty()) {
        extensions_json_ = ",\"extensions\":{\"EXT_structural_metadata\":" + metadata_schema_;
        extensions_json_ += ",\"propertyTables\":[{\"name\":\"products\",\"class\":\"product\",\"count\":" +
                            std::to_string(table_rows_) + ",\"properties\":{";
        for (std::size_t c = 0; c < columns_.size(); ++c) {
            const Column& col = columns_[c];
            if (c) extensions_json_ += ',';
            extensions_json_ += "\"" + col.name + "\":{\"values\":" +
                                std::to_string(view_order_.size() + static_cast<std::size_t>(col.values));
            if (col.offsets >= 0)
                extensions_json_ += ",\"arrayOffsets\":" +
                                    std::to_string(view_order_.size() + static_cast<std::size_t>(col.offsets)) +
                                    ",\"arrayOffsetType\":\"UINT32\"";
            extensions_json_ += '}';
        }
        extensions_json_ += "}}]}}";
    }
    return offset;
}

std::vector<std::string_view> GltfBuilder::finish(const std::string& path) {
    const std::size_t bin_size = layout_sections();
    // Extensions in use (instancing required: see the file header).
    std::string used, required;
    const auto use = [&](const char* name, bool needed) {
        if (!needed) return;
        used += used.empty() ? "\"" : ",\"";
        used += name;
        used += '"';
    };
    use("EXT_mesh_gpu_instancing", !groups_.empty());
    use("EXT_mesh_features", has_mesh_features_);
    use("EXT_instance_features", has_instance_features_);
    use("EXT_structural_metadata", !columns_.empty());
    use("KHR_texture_transform", has_texture_transform_);
    if (!used.empty()) extensions_used_ = ",\"extensionsUsed\":[" + used + "]";
    if (!groups_.empty()) extensions_used_ += ",\"extensionsRequired\":[\"EXT_mesh_gpu_instancing\"]";

    std::vector<std::string_view> parts{head_};
    parts.push_back(extensions_used_);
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
    if (!view_order_.empty() || !blobs_.empty() || !images_.empty()) {
        buffer_json_ = ",\"buffers\":[{\"byteLength\":" + std::to_string(bin_size);
        if (!binary_) {
            buffer_json_.reserve(bin_size / 3 * 4 + 128);
            buffer_json_ += ",\"uri\":\"data:application/octet-stream;base64,";
            Base64Writer base64(buffer_json_);
            for (Section s : view_order_) base64.add(sections_[s]);
            for (const Blob& blob : blobs_) base64.add(blob.bytes);
            for (const EmbeddedImage& image : images_) base64.add(image.bytes);
            base64.finish();
            buffer_json_ += '"';
        }
        buffer_json_ += "}]";
        parts.push_back(buffer_json_);
    }
    parts.push_back(extensions_json_);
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
    for (const Blob& blob : blobs_) parts.push_back(blob.bytes);
    for (const EmbeddedImage& image : images_) parts.push_back(image.bytes);
    return parts;
}

}  // namespace

bool parse_gltf_metadata(const std::string& text, GltfMetadata& out) {
    if (text == "none") out = GltfMetadata::None;
    else if (text == "lots") out = GltfMetadata::Lots;
    else if (text == "leaves") out = GltfMetadata::Leaves;
    else return false;
    return true;
}

bool stage_gltf(const Model& model, const std::string& path, StagedFiles& out, Diagnostics& diags,
                const GltfOptions& options) {
    try {
        if (!check_model_numbers(model, path, diags)) return false;
        // An error while building (a mesh that cannot be written) writes
        // nothing: never a file with part of the model missing.
        const int errors = diags.error_count();
        GltfBuilder builder(model, diags, lower_extension(path) == ".glb", options);
        builder.build();
        const std::vector<std::string_view> parts = builder.finish(path);
        if (diags.error_count() > errors) {
            diags.error({}, "cannot write '" + path + "': the model has errors (above); nothing written");
            return false;
        }
        return !parts.empty() && out.add(path, parts, diags);
    } catch (const std::bad_alloc&) {
        diags.error({}, "cannot write '" + path + "': out of memory");
        return false;
    }
}

bool write_gltf(const Model& model, const std::string& path, Diagnostics& diags, const GltfOptions& options) {
    StagedFiles staged;
    return stage_gltf(model, path, staged, diags, options) && staged.commit(diags);
}

}  // namespace proclod
