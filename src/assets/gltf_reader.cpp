// glTF 2.0 reader (Khronos glTF 2.0 specification; parsing by tinygltf).
//
// The default scene's node tree is walked depth first, node transforms
// (matrix, or translation * rotation * scale) composed from the root down.
// Every mesh primitive of every node becomes one Leaf with the node's world
// transform; the geometry of a primitive is stored once however many nodes
// instance it: one Model mesh per distinct (POSITION, NORMAL, TEXCOORD_0,
// indices, mode) accessor set, so glTF meshes that share accessors (proclod
// writes one glTF mesh per (mesh, material) pair over shared accessors) share
// a Model mesh too.
//
// Only triangles are read: TRIANGLES as they are, TRIANGLE_STRIP and
// TRIANGLE_FAN converted to lists (3.7.2.1), points and lines skipped with a
// warning. Attributes of any component type the specification allows are
// read (normalized integers included, KHR_mesh_quantization style), sparse
// accessors too; indices may be 8, 16 or 32 bit or absent. Normals are
// computed (area weighted) when a primitive has none.
//
// Materials: name, baseColorFactor, metallicFactor, roughnessFactor, alphaMode MASK,
// and the base colour texture's name: Material::texture is the material's
// extras.texture (what proclod writes: the colormap as written in the rules),
// else the image's name, else its URI; texture_file is the resolved path of
// an external image file and empty for an embedded one. A primitive without
// a material gets glTF's default material (white, metallic 1, roughness 1).
//
// GPU instancing (EXT_mesh_gpu_instancing): a node with instance attributes
// is one leaf per instance and primitive, its transform the node's world
// transform times the instance's translation * rotation * scale.
//
// proclod's own layout (gltf_writer.cpp) is read back: a mesh with extras
// {"mirrored": true} is a mirrored copy and comes back as the original mesh
// under a mirroring transform; a node with extras {"lot": N} is lot N's
// merged geometry. With proclod's product table (EXT_structural_metadata,
// schema "proclod"), a primitive with feature IDs (EXT_mesh_features) is
// split into one leaf per product row, and an instance's row comes from its
// instance feature ID (EXT_instance_features); rows restore the leaf's lot,
// rule, tags, asset, LoD kind, level and keep, and the leaves are put in row
// order (metadata "leaves": the order of the model that was written).
// Unused vertices of a primitive are dropped (the writer shares one vertex
// set among an asset's levels). Older proclod files, with a node per leaf,
// have that data in node extras {rule, tags, asset, keep, level}, which are
// read too; a leaf without a rule is named after its node (or its mesh).
// Parts and LoD groups are not written, so none is inferred, except that the
// primitives of one plain node are the parts of one product.
//
// Robustness: the file is at most 1 GiB; a GLB's chunk lengths are checked
// before tinygltf sees them, the JSON's nesting depth too (tinygltf converts
// extras recursively); every accessor, view and buffer range, every index and
// every node reference is checked here, counts above 2^28 elements are
// refused, and so are models that would expand beyond 2^28 vertices or
// indices in total or 2^25 leaves. Problems are diagnostics on the file,
// never a crash. External files are looked up only relative to the glTF
// file's folder (not the working directory), only from under the allowed
// folders (assets: the rule file's and --assets folders; a model read by
// read_gltf: its own folder), and capped at 1 GiB as well (assets: at
// --max-asset-bytes). An image file outside those folders is refused too, so
// no writer embeds a file the rules could not read.
// Files that require compressed geometry (Draco, meshopt) are refused.
#include "assets/gltf_reader.hpp"

#include "assets/assets.hpp"
#include "core/files.hpp"
#include "core/paths.hpp"
#include "core/text.hpp"
#include "geometry/mesh.hpp"

#include <tiny_gltf.h>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <new>
#include <tuple>
#include <unordered_map>

namespace proclod {

namespace {

namespace fs = std::filesystem;

constexpr std::uintmax_t kMaxFileBytes = kMaxGltfFileBytes;
constexpr std::size_t kMaxElements = std::size_t{1} << 28;         // per accessor
constexpr std::size_t kMaxZeroElements = std::size_t{1} << 20;     // accessor without bufferView
constexpr std::size_t kMaxTotalVertices = kMaxGltfVertices;
constexpr std::size_t kMaxTotalIndices = std::size_t{1} << 28;
constexpr std::size_t kMaxLeaves = std::size_t{1} << 25;
constexpr int kMaxJsonDepth = 256;
constexpr std::uint32_t kNoRow = std::numeric_limits<std::uint32_t>::max();

constexpr int kByte = TINYGLTF_COMPONENT_TYPE_BYTE;
constexpr int kUnsignedByte = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
constexpr int kShort = TINYGLTF_COMPONENT_TYPE_SHORT;
constexpr int kUnsignedShort = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
constexpr int kUnsignedInt = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;

SourceLoc file_loc(const std::string& path) { return SourceLoc{intern_path(path), 0, 0}; }

// tinygltf's messages are lines ending in '\n': one line, "; " between.
std::string one_line(const std::string& text) {
    std::string out;
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        std::string line = text.substr(start, end - start);
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
        if (!line.empty()) {
            if (!out.empty()) out += "; ";
            out += line;
        }
        start = end + 1;
    }
    return out;
}

// ---------------------------------------------------------------- files

// Reads a whole regular file of at most `max_bytes`; `why` says what went wrong.
bool read_bytes(const std::string& file, std::vector<unsigned char>& out, std::string& why,
                std::uintmax_t max_bytes = kMaxFileBytes) {
    InputReadOptions read;
    read.max_bytes = max_bytes;
    read.limit_name = max_bytes == kMaxFileBytes ? "glTF file size limit" : "asset size limit";
    read.raise_with = max_bytes == kMaxFileBytes ? nullptr : "--max-asset-bytes";
    const InputStatus status = read_input_file(file, out, why, read);
    if (status == InputStatus::TooLarge && max_bytes == kMaxFileBytes) why = "is larger than 1 GiB";
    return status == InputStatus::Ok;
}

// What the file system callbacks may read: files under `roots`, of at most
// `max_bytes`; the first file refused for lying elsewhere (or being too
// large) is kept for the error.
struct FsGuard {
    std::vector<std::string> roots;
    std::uintmax_t max_bytes = kMaxFileBytes;
    std::string refused;
    std::vector<std::string>* files_read = nullptr;  ///< files read, appended
};

// File system callbacks for tinygltf. Candidates are absolute (base_dir is),
// so a relative candidate is tinygltf's fallback to the working directory,
// which a file's references must not reach.
bool fs_file_exists(const std::string& path, void* user) {
    if (path.empty() || path[0] != '/') return false;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return false;
    auto* guard = static_cast<FsGuard*>(user);
    if (guard && !path_within(path, guard->roots)) {
        if (guard->refused.empty())
            guard->refused = "its external file '" + path + "' is outside the folders assets may be read from (" +
                             roots_text(guard->roots) + "); refused";
        return false;
    }
    return true;
}

std::string fs_expand(const std::string& path, void*) { return path; }

bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    auto* guard = static_cast<FsGuard*>(user);
    if (guard && !fs_file_exists(path, user)) {
        if (err) *err += "'" + path + "' cannot be read\n";
        return false;
    }
    std::string why;
    if (read_bytes(path, *out, why, guard ? guard->max_bytes : kMaxFileBytes)) {
        if (guard && guard->files_read) guard->files_read->push_back(path);
        return true;
    }
    if (guard && guard->max_bytes != kMaxFileBytes && why.find("--max-asset-bytes") != std::string::npos &&
        guard->refused.empty())
        guard->refused = "its external file '" + path + "' " + why;
    if (err) *err += "'" + path + "' " + why + "\n";
    return false;
}

bool fs_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err += "writing is not supported\n";
    return false;
}

// Images are not decoded: only their names and files are used.
bool keep_image_undecoded(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*,
                          int, void*) {
    return true;
}

std::uint32_t u32_at(const std::vector<unsigned char>& bytes, std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;  // little endian host (as gltf_writer.cpp asserts)
}

// GLB layout (4.4): the chunk lengths must lie within the file. tinygltf 2.7
// does not count the BIN chunk's 8 header bytes and would read past the end.
bool check_glb(const std::vector<unsigned char>& bytes, std::string& why, std::size_t& json_offset,
               std::size_t& json_size) {
    if (bytes.size() < 20) {
        why = "is truncated (a GLB file has a 20-byte header)";
        return false;
    }
    const std::uint32_t version = u32_at(bytes, 4);
    const std::uint64_t length = u32_at(bytes, 8);
    const std::uint64_t chunk0 = u32_at(bytes, 12);
    if (version != 2) {
        why = "is GLB version " + std::to_string(version) + " (only glTF 2.0 is supported)";
        return false;
    }
    if (length > bytes.size()) {
        why = "is truncated (the GLB header says " + std::to_string(length) + " bytes, the file has " +
              std::to_string(bytes.size()) + ")";
        return false;
    }
    if (u32_at(bytes, 16) != 0x4E4F534Au) {
        why = "is not a valid GLB file (the first chunk is not JSON)";
        return false;
    }
    if (20 + chunk0 > length) {
        why = "is truncated (the JSON chunk runs past the end of the file)";
        return false;
    }
    std::uint64_t at = 20 + chunk0;
    if (at < length) {
        if (at + 8 > length) {
            why = "is truncated (an incomplete chunk header after the JSON chunk)";
            return false;
        }
        const std::uint64_t chunk1 = u32_at(bytes, static_cast<std::size_t>(at));
        if (at + 8 + chunk1 > length) {
            why = "is truncated (the BIN chunk runs past the end of the file)";
            return false;
        }
    }
    json_offset = 20;
    json_size = static_cast<std::size_t>(chunk0);
    return true;
}

// The deepest nesting of arrays and objects in JSON text (strings skipped).
int json_depth(const unsigned char* text, std::size_t size) {
    int depth = 0, deepest = 0;
    bool in_string = false;
    for (std::size_t i = 0; i < size; ++i) {
        const unsigned char c = text[i];
        if (in_string) {
            if (c == '\\') ++i;
            else if (c == '"') in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            deepest = std::max(deepest, ++depth);
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
    return deepest;
}

// ---------------------------------------------------------------- accessors

int component_size(int type) {
    switch (type) {
        case kByte:
        case kUnsignedByte: return 1;
        case kShort:
        case kUnsignedShort: return 2;
        case kUnsignedInt:
        case kFloat: return 4;
        default: return 0;
    }
}

int component_count(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return 1;
        case TINYGLTF_TYPE_VEC2: return 2;
        case TINYGLTF_TYPE_VEC3: return 3;
        case TINYGLTF_TYPE_VEC4: return 4;
        case TINYGLTF_TYPE_MAT2: return 4;
        case TINYGLTF_TYPE_MAT3: return 9;
        case TINYGLTF_TYPE_MAT4: return 16;
        default: return 0;
    }
}

const char* type_name(int components) {
    switch (components) {
        case 1: return "SCALAR";
        case 2: return "VEC2";
        case 3: return "VEC3";
        case 4: return "VEC4";
        default: return "matrix";
    }
}

float decode_float(const unsigned char* p, int type, bool normalized) {
    switch (type) {
        case kFloat: {
            float v;
            std::memcpy(&v, p, 4);
            return v;
        }
        case kUnsignedByte: return normalized ? float(p[0]) / 255.0f : float(p[0]);
        case kByte: {
            const auto v = static_cast<std::int8_t>(p[0]);
            return normalized ? std::max(float(v) / 127.0f, -1.0f) : float(v);
        }
        case kUnsignedShort: {
            std::uint16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? float(v) / 65535.0f : float(v);
        }
        case kShort: {
            std::int16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? std::max(float(v) / 32767.0f, -1.0f) : float(v);
        }
        case kUnsignedInt: {
            std::uint32_t v;
            std::memcpy(&v, p, 4);
            return normalized ? float(double(v) / 4294967295.0) : float(v);
        }
        default: return 0.0f;
    }
}

std::uint32_t decode_uint(const unsigned char* p, int type) {
    switch (type) {
        case kUnsignedByte: return p[0];
        case kUnsignedShort: {
            std::uint16_t v;
            std::memcpy(&v, p, 2);
            return v;
        }
        case kUnsignedInt: {
            std::uint32_t v;
            std::memcpy(&v, p, 4);
            return v;
        }
        default: return 0;
    }
}

// Elements `stride` bytes apart from `data`.
struct Strided {
    const unsigned char* data = nullptr;
    std::size_t stride = 0;
};

glm::dmat4 trs(const tinygltf::Node& node) {
    glm::dmat4 m(1.0);
    if (node.translation.size() == 3)
        m = glm::translate(m, glm::dvec3(node.translation[0], node.translation[1], node.translation[2]));
    if (node.rotation.size() == 4) {
        glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);  // w, x, y, z
        const double len = glm::length(q);
        if (len > 0 && std::isfinite(len)) m = m * glm::mat4_cast(q / len);
    }
    if (node.scale.size() == 3) m = glm::scale(m, glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
    return m;
}

bool all_finite(const glm::dmat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

// ---------------------------------------------------------------- converter

class Converter {
public:
    Converter(const tinygltf::Model& g, const std::string& path, const std::string& base_dir, Diagnostics& diags,
              Model& out)
        : g_(g), loc_(file_loc(path)), base_dir_(base_dir), diags_(diags), out_(out) {}

    bool run();
    int default_material() const { return default_material_; }

private:
    bool fail(const std::string& message) {
        diags_.error(loc_, message);
        return false;
    }
    void warn(const std::string& message) { diags_.warning(loc_, message); }

    bool view_span(int view, std::size_t offset, std::size_t count, std::size_t element, bool strided,
                   Strided& out, const std::string& what);
    template <class Sink>
    bool gather(int accessor, int components, bool integer, const std::string& what, std::size_t& count,
                Sink&& sink);
    bool read_vectors(int accessor, int components, const std::string& what, std::vector<float>& out,
                      std::size_t& count);
    bool read_indices(int accessor, const std::string& what, std::vector<std::uint32_t>& out);

    /// The Model mesh of a primitive (un-mirrored when `mirrored`, unused
    /// vertices dropped); -1 when it adds nothing (skipped). `ok` turns false
    /// on a fatal problem (already reported).
    int mesh_for(int mesh, int primitive, bool mirrored, bool& ok);
    bool read_primitive(int mesh, int primitive, bool mirrored, TriMesh& out, bool& ok);
    int add_mesh(TriMesh&& m, bool& ok);
    /// proclod's product table (EXT_structural_metadata, schema "proclod"),
    /// if the file has one; a malformed one is warned about and ignored.
    void read_products();
    bool table_column(const tinygltf::Value& view, const std::string& type, std::size_t count,
                      std::vector<double>& out, const std::string& what);
    /// The product-table feature-ID attribute named by an EXT_mesh_features
    /// or EXT_instance_features object, or "" when there is none to use.
    std::string feature_attribute(const tinygltf::ExtensionMap& extensions, const char* extension) const;
    /// Instance transforms (and product rows) of a node: its world transform
    /// alone, or one per GPU instance. False on a fatal problem.
    bool instances_of(const tinygltf::Node& node, int index, const glm::dmat4& world, std::vector<glm::dmat4>& out,
                      std::vector<std::uint32_t>& rows);
    /// Splits a primitive by its feature IDs (one part per product row).
    bool split_by_feature(int mesh, int primitive, bool mirrored, const std::string& attribute,
                          std::vector<std::pair<int, std::uint32_t>>& parts);
    void apply_row(std::uint32_t row, Leaf& leaf) const;
    std::uint32_t material_for(int material);
    /// The bytes of image `image` when it lies in a bufferView (null when
    /// they are out of bounds), shared by every material that uses it.
    std::shared_ptr<const std::string> embedded_image(int image);
    std::uint32_t name_id(const std::string& name);
    std::uint32_t tag_set_id(std::vector<std::uint32_t> tags);
    std::int32_t asset_id(const std::string& asset);
    void apply_extras(const tinygltf::Node& node, int index, Leaf& leaf);
    bool local_matrix(const tinygltf::Node& node, int index, glm::dmat4& out);
    void finish_hashes();

    const tinygltf::Model& g_;
    const SourceLoc loc_;
    const std::string base_dir_;
    Diagnostics& diags_;
    Model& out_;

    std::map<std::tuple<int, int, int, int, int, bool>, int> mesh_of_accessors_;  ///< -1: skipped
    /// A row of proclod's product table, names as Model ids.
    struct ProductRow {
        std::uint32_t lot = 0;
        std::uint32_t rule = 0;
        bool has_rule = false;
        std::uint32_t tags = 0;
        std::int32_t asset = -1;
        Leaf::LodKind lod_kind = Leaf::LodKind::None;
        std::int32_t level = -1;
        float keep = -1.0f;
    };
    std::vector<ProductRow> rows_;
    std::vector<std::uint32_t> leaf_rows_;  ///< per leaf made: its row, or kNoRow
    std::vector<int> material_of_gltf_;  ///< glTF material -> Model material; -1 not yet
    std::map<std::tuple<float, float, float, float, float, float, std::string, std::string, bool, std::string,
                        const std::string*>,
             std::uint32_t>
        material_ids_;
    /// Embedded image bytes by glTF image index (Material::texture_image), read once.
    std::map<int, std::shared_ptr<const std::string>> image_bytes_;
    int default_material_ = -1;
    std::unordered_map<std::string, std::uint32_t> name_ids_;
    std::map<std::vector<std::uint32_t>, std::uint32_t> tag_set_ids_;
    std::unordered_map<std::string, std::int32_t> asset_ids_;
    std::size_t total_vertices_ = 0, total_indices_ = 0;
    bool warned_modes_[8] = {};
};

// A bufferView's bytes for `count` elements from `offset`, checked against
// the view and the view against its buffer.
bool Converter::view_span(int view, std::size_t offset, std::size_t count, std::size_t element, bool strided,
                          Strided& out, const std::string& what) {
    if (view < 0 || static_cast<std::size_t>(view) >= g_.bufferViews.size())
        return fail(what + " refers to bufferView " + std::to_string(view) + ", which does not exist");
    const tinygltf::BufferView& v = g_.bufferViews[static_cast<std::size_t>(view)];
    if (v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= g_.buffers.size())
        return fail("bufferView " + std::to_string(view) + " refers to buffer " + std::to_string(v.buffer) +
                    ", which does not exist");
    const std::size_t size = g_.buffers[static_cast<std::size_t>(v.buffer)].data.size();
    if (v.byteOffset > size || v.byteLength > size - v.byteOffset)
        return fail("bufferView " + std::to_string(view) + " (bytes " + std::to_string(v.byteOffset) + " + " +
                    std::to_string(v.byteLength) + ") runs past the end of buffer " + std::to_string(v.buffer) +
                    " (" + std::to_string(size) + " bytes)");
    const std::size_t stride = strided && v.byteStride != 0 ? v.byteStride : element;
    if (stride < element)
        return fail(what + ": bufferView " + std::to_string(view) + " has byteStride " + std::to_string(stride) +
                    ", less than the element size " + std::to_string(element));
    if (count > 0) {
        const std::size_t length = v.byteLength;
        if (offset > length || element > length - offset || (count - 1) > (length - offset - element) / stride)
            return fail(what + " (" + std::to_string(count) + " elements from byte " + std::to_string(offset) +
                        ") runs past the end of bufferView " + std::to_string(view));
    }
    out.data = g_.buffers[static_cast<std::size_t>(v.buffer)].data.data() + v.byteOffset + offset;
    out.stride = stride;
    return true;
}

// Calls sink(i, element bytes, component type) for every element of an
// accessor (zeros where it has no bufferView, sparse substitutions applied).
template <class Sink>
bool Converter::gather(int accessor, int components, bool integer, const std::string& what, std::size_t& count,
                       Sink&& sink) {
    if (accessor < 0 || static_cast<std::size_t>(accessor) >= g_.accessors.size())
        return fail(what + " refers to accessor " + std::to_string(accessor) + ", which does not exist");
    const tinygltf::Accessor& a = g_.accessors[static_cast<std::size_t>(accessor)];
    const std::string label = what + " (accessor " + std::to_string(accessor) + ")";
    if (component_count(a.type) != components)
        return fail(label + " is " + (component_count(a.type) ? type_name(component_count(a.type)) : "of no known type") +
                    ", expected " + type_name(components));
    const int csize = component_size(a.componentType);
    const bool ok_type = integer ? (a.componentType == kUnsignedByte || a.componentType == kUnsignedShort ||
                                    a.componentType == kUnsignedInt)
                                 : csize > 0;
    if (!ok_type)
        return fail(label + " has component type " + std::to_string(a.componentType) + ", which is not allowed here");
    if (a.count > kMaxElements)
        return fail(label + " has " + std::to_string(a.count) + " elements, more than the limit of 2^28");
    count = a.count;
    const std::size_t element = static_cast<std::size_t>(csize) * static_cast<std::size_t>(components);
    if (a.bufferView >= 0) {
        Strided span;
        if (!view_span(a.bufferView, a.byteOffset, a.count, element, true, span, label)) return false;
        for (std::size_t i = 0; i < a.count; ++i) sink(i, span.data + i * span.stride, a.componentType);
    } else {
        // No data: all zeros (3.6.2.1), filled in by sparse values if any.
        // Refused when large: a few bytes of JSON must not cost gigabytes.
        if (a.count > kMaxZeroElements)
            return fail(label + " has no bufferView and " + std::to_string(a.count) +
                        " elements, more than the limit of 2^20 for one without data");
        static const unsigned char zeros[16 * 4] = {};
        for (std::size_t i = 0; i < a.count; ++i) sink(i, zeros, a.componentType);
    }
    if (a.sparse.isSparse) {
        const auto& sp = a.sparse;
        if (sp.count < 0 || static_cast<std::size_t>(sp.count) > a.count)
            return fail(label + " has " + std::to_string(sp.count) + " sparse elements but " +
                        std::to_string(a.count) + " elements");
        const int itype = sp.indices.componentType;
        if (itype != kUnsignedByte && itype != kUnsignedShort && itype != kUnsignedInt)
            return fail(label + ": sparse indices have component type " + std::to_string(itype) +
                        ", which is not allowed");
        if (sp.indices.byteOffset < 0 || sp.values.byteOffset < 0)
            return fail(label + ": a sparse byteOffset is negative");
        const auto n = static_cast<std::size_t>(sp.count);
        Strided indices, values;
        if (!view_span(sp.indices.bufferView, static_cast<std::size_t>(sp.indices.byteOffset), n,
                       static_cast<std::size_t>(component_size(itype)), false, indices, label + " sparse indices") ||
            !view_span(sp.values.bufferView, static_cast<std::size_t>(sp.values.byteOffset), n, element, false,
                       values, label + " sparse values"))
            return false;
        for (std::size_t k = 0; k < n; ++k) {
            const std::uint32_t i = decode_uint(indices.data + k * indices.stride, itype);
            if (i >= a.count)
                return fail(label + ": sparse index " + std::to_string(i) + " is out of range (" +
                            std::to_string(a.count) + " elements)");
            sink(i, values.data + k * values.stride, a.componentType);
        }
    }
    return true;
}

bool Converter::read_vectors(int accessor, int components, const std::string& what, std::vector<float>& out,
                             std::size_t& count) {
    const bool normalized =
        accessor >= 0 && static_cast<std::size_t>(accessor) < g_.accessors.size() &&
        g_.accessors[static_cast<std::size_t>(accessor)].normalized;
    const std::size_t n = static_cast<std::size_t>(components);
    int csize = 0;
    if (accessor >= 0 && static_cast<std::size_t>(accessor) < g_.accessors.size()) {
        const tinygltf::Accessor& a = g_.accessors[static_cast<std::size_t>(accessor)];
        csize = component_size(a.componentType);
        if (a.count <= kMaxElements) out.assign(a.count * n, 0.0f);
    }
    return gather(accessor, components, false, what, count, [&](std::size_t i, const unsigned char* p, int type) {
        for (std::size_t k = 0; k < n; ++k)
            out[i * n + k] = decode_float(p + k * static_cast<std::size_t>(csize), type, normalized);
    });
}

bool Converter::read_indices(int accessor, const std::string& what, std::vector<std::uint32_t>& out) {
    if (accessor >= 0 && static_cast<std::size_t>(accessor) < g_.accessors.size()) {
        const tinygltf::Accessor& a = g_.accessors[static_cast<std::size_t>(accessor)];
        if (a.count <= kMaxElements) out.assign(a.count, 0);
    }
    std::size_t count = 0;
    return gather(accessor, 1, true, what, count,
                  [&](std::size_t i, const unsigned char* p, int type) { out[i] = decode_uint(p, type); });
}

// Keeps the vertices the triangles use (a proclod file stores the levels of
// an asset over one vertex set), in their order.
void compact(TriMesh& m) {
    std::vector<std::uint32_t> remap(m.positions.size(), std::numeric_limits<std::uint32_t>::max());
    for (std::uint32_t i : m.indices) remap[i] = 0;
    std::uint32_t next = 0;
    for (std::uint32_t& r : remap)
        if (r == 0) r = next++;
    if (next == m.positions.size()) return;
    TriMesh out;
    out.positions.reserve(next);
    for (std::size_t v = 0; v < remap.size(); ++v) {
        if (remap[v] == std::numeric_limits<std::uint32_t>::max()) continue;
        out.positions.push_back(m.positions[v]);
        if (m.normals.size() == m.positions.size()) out.normals.push_back(m.normals[v]);
        if (m.uvs.size() == m.positions.size()) out.uvs.push_back(m.uvs[v]);
    }
    out.indices.reserve(m.indices.size());
    for (std::uint32_t i : m.indices) out.indices.push_back(remap[i]);
    m = std::move(out);
}

int Converter::mesh_for(int mesh_index, int primitive_index, bool mirrored, bool& ok) {
    const tinygltf::Primitive& p =
        g_.meshes[static_cast<std::size_t>(mesh_index)].primitives[static_cast<std::size_t>(primitive_index)];
    const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    const auto attribute = [&p](const char* name) {
        const auto it = p.attributes.find(name);
        return it == p.attributes.end() ? -1 : it->second;
    };
    const auto key = std::make_tuple(attribute("POSITION"), attribute("NORMAL"), attribute("TEXCOORD_0"), p.indices,
                                     mode, mirrored);
    if (const auto it = mesh_of_accessors_.find(key); it != mesh_of_accessors_.end()) return it->second;
    int& result = mesh_of_accessors_[key];
    result = -1;
    TriMesh m;
    if (!read_primitive(mesh_index, primitive_index, mirrored, m, ok)) return -1;
    compact(m);
    result = add_mesh(std::move(m), ok);
    return result;
}

// Adds a mesh to the model within the totals; its index, or -1 (and `ok`
// false) past them.
int Converter::add_mesh(TriMesh&& m, bool& ok) {
    total_vertices_ += m.positions.size();
    total_indices_ += m.indices.size();
    if (total_vertices_ > kMaxTotalVertices || total_indices_ > kMaxTotalIndices) {
        fail("the model has more than 2^28 vertices or indices; refused");
        return ok = false, -1;
    }
    out_.meshes.push_back(std::move(m));
    out_.mesh_keys.push_back(0);
    return static_cast<int>(out_.meshes.size() - 1);
}

// Reads one primitive as triangles, every vertex kept, x negated when
// `mirrored` (a proclod mirrored copy back to its original). False when it
// adds nothing (skipped, reported if not simply empty) or failed (`ok` false).
bool Converter::read_primitive(int mesh_index, int primitive_index, bool mirrored, TriMesh& m, bool& ok) {
    const tinygltf::Primitive& p =
        g_.meshes[static_cast<std::size_t>(mesh_index)].primitives[static_cast<std::size_t>(primitive_index)];
    const std::string what = "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(primitive_index);
    const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    const auto attribute = [&p](const char* name) {
        const auto it = p.attributes.find(name);
        return it == p.attributes.end() ? -1 : it->second;
    };
    const int position = attribute("POSITION"), normal = attribute("NORMAL"), texcoord = attribute("TEXCOORD_0");

    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        const char* kind = mode == TINYGLTF_MODE_POINTS ? "points" : mode <= TINYGLTF_MODE_LINE_STRIP ? "lines" : nullptr;
        bool& warned = warned_modes_[std::clamp(mode, 0, 7)];
        if (!warned) {
            warned = true;
            warn(what + (kind ? std::string(" draws ") + kind : " has unknown mode " + std::to_string(mode)) +
                 "; only triangles are read, skipped (and any more like it)");
        }
        return false;
    }
    if (position < 0) {
        warn(what + " has no POSITION attribute; skipped");
        return false;
    }

    m = TriMesh{};
    std::vector<float> values;
    std::size_t vertices = 0;
    if (!read_vectors(position, 3, what + " POSITION", values, vertices)) return ok = false;
    if (vertices == 0) return false;
    m.positions.resize(vertices);
    for (std::size_t i = 0; i < vertices; ++i) {
        m.positions[i] = glm::vec3(values[3 * i], values[3 * i + 1], values[3 * i + 2]);
        if (!std::isfinite(values[3 * i]) || !std::isfinite(values[3 * i + 1]) || !std::isfinite(values[3 * i + 2])) {
            fail(what + " has a NaN or infinite vertex position");
            return ok = false;
        }
    }
    if (normal >= 0) {
        std::size_t count = 0;
        if (!read_vectors(normal, 3, what + " NORMAL", values, count)) return ok = false;
        if (count == vertices) {
            m.normals.resize(vertices);
            for (std::size_t i = 0; i < vertices; ++i)
                m.normals[i] = glm::vec3(values[3 * i], values[3 * i + 1], values[3 * i + 2]);
        } else {
            warn(what + " has " + std::to_string(count) + " normals for " + std::to_string(vertices) +
                 " vertices; normals computed instead");
        }
    }
    if (texcoord >= 0) {
        std::size_t count = 0;
        if (!read_vectors(texcoord, 2, what + " TEXCOORD_0", values, count)) return ok = false;
        if (count == vertices) {
            m.uvs.resize(vertices);
            for (std::size_t i = 0; i < vertices; ++i) m.uvs[i] = glm::vec2(values[2 * i], values[2 * i + 1]);
        } else {
            warn(what + " has " + std::to_string(count) + " texture coordinates for " + std::to_string(vertices) +
                 " vertices; ignored");
        }
    }
    values = {};

    std::vector<std::uint32_t> order;
    if (p.indices >= 0) {
        if (!read_indices(p.indices, what + " indices", order)) return ok = false;
        for (std::uint32_t i : order)
            if (i >= vertices) {
                fail(what + " has vertex index " + std::to_string(i) + " but " + std::to_string(vertices) +
                     " vertices");
                return ok = false;
            }
    } else {
        order.resize(vertices);
        for (std::size_t i = 0; i < vertices; ++i) order[i] = static_cast<std::uint32_t>(i);
    }

    if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (order.size() % 3 != 0)
            warn(what + " has " + std::to_string(order.size()) + " indices, not a multiple of 3; the last " +
                 std::to_string(order.size() % 3) + " ignored");
        order.resize(order.size() / 3 * 3);
        m.indices = std::move(order);
    } else {
        // 3.7.2.1: strip triangle i is (v_i, v_{i+1+i%2}, v_{i+2-i%2}); fan
        // triangle i is (v_{i+1}, v_{i+2}, v_0). Degenerate ones (strip joins) dropped.
        const bool strip = mode == TINYGLTF_MODE_TRIANGLE_STRIP;
        const std::size_t n = order.size() >= 3 ? order.size() - 2 : 0;
        m.indices.reserve(3 * n);
        for (std::size_t i = 0; i < n; ++i) {
            const std::uint32_t a = strip ? order[i] : order[i + 1];
            const std::uint32_t b = strip ? order[i + 1 + i % 2] : order[i + 2];
            const std::uint32_t c = strip ? order[i + 2 - i % 2] : order[0];
            if (a == b || b == c || a == c) continue;
            m.indices.insert(m.indices.end(), {a, b, c});
        }
    }
    if (m.indices.empty()) return false;
    if (m.normals.empty()) geometry::compute_normals(m);
    if (mirrored) {
        for (glm::vec3& v : m.positions) v.x = -v.x;
        for (glm::vec3& n : m.normals) n.x = -n.x;
        for (std::size_t i = 0; i + 2 < m.indices.size(); i += 3) std::swap(m.indices[i + 1], m.indices[i + 2]);
    }
    return true;
}

std::uint32_t Converter::material_for(int material) {
    const auto unit = [](double v, float fallback) {
        return std::isfinite(v) ? std::clamp(static_cast<float>(v), 0.0f, 1.0f) : fallback;
    };
    if (material < 0 || static_cast<std::size_t>(material) >= g_.materials.size()) {
        if (material >= 0)
            warn("a primitive refers to material " + std::to_string(material) +
                 ", which does not exist; the default material used");
        if (default_material_ < 0) {
            Material m;  // glTF's default material (3.9.6)
            m.metallic = 1.0f;
            m.roughness = 1.0f;
            default_material_ = static_cast<int>(out_.materials.size());
            out_.materials.push_back(m);
        }
        return static_cast<std::uint32_t>(default_material_);
    }
    int& known = material_of_gltf_[static_cast<std::size_t>(material)];
    if (known >= 0) return static_cast<std::uint32_t>(known);

    const tinygltf::Material& gm = g_.materials[static_cast<std::size_t>(material)];
    const tinygltf::PbrMetallicRoughness& pbr = gm.pbrMetallicRoughness;
    Material m;
    m.name = gm.name;
    for (int k = 0; k < 4; ++k)
        m.color[k] = static_cast<std::size_t>(k) < pbr.baseColorFactor.size() ? unit(pbr.baseColorFactor[std::size_t(k)], 1.0f)
                                                                             : 1.0f;
    m.metallic = unit(pbr.metallicFactor, 1.0f);
    m.roughness = unit(pbr.roughnessFactor, 1.0f);
    m.alpha_mask = gm.alphaMode == "MASK";
    if (gm.extras.IsObject() && gm.extras.Has("texture") && gm.extras.Get("texture").IsString())
        m.texture = gm.extras.Get("texture").Get<std::string>();
    const int texture = pbr.baseColorTexture.index;
    if (texture >= 0) {
        if (static_cast<std::size_t>(texture) >= g_.textures.size()) {
            warn("material " + std::to_string(material) + " refers to texture " + std::to_string(texture) +
                 ", which does not exist; ignored");
        } else {
            const int source = g_.textures[static_cast<std::size_t>(texture)].source;
            if (source >= 0 && static_cast<std::size_t>(source) < g_.images.size()) {
                const tinygltf::Image& image = g_.images[static_cast<std::size_t>(source)];
                // tinygltf keeps `uri` only for external images, not data URIs.
                const bool external = image.bufferView < 0 && !image.uri.empty() && image.uri.rfind("data:", 0) != 0;
                if (m.texture.empty()) m.texture = !image.name.empty() ? image.name : external ? image.uri : "";
                if (image.bufferView >= 0) m.texture_image = embedded_image(source);
                if (external) {
                    std::string decoded;  // percent-decoded (RFC 3986), as tinygltf looks it up
                    for (std::size_t i = 0; i < image.uri.size(); ++i) {
                        if (image.uri[i] == '%' && i + 2 < image.uri.size() && hex_digit(image.uri[i + 1]) >= 0 &&
                            hex_digit(image.uri[i + 2]) >= 0) {
                            decoded += static_cast<char>(hex_digit(image.uri[i + 1]) * 16 + hex_digit(image.uri[i + 2]));
                            i += 2;
                        } else {
                            decoded += image.uri[i];
                        }
                    }
                    m.texture_file = (fs::path(base_dir_) / fs::path(decoded).relative_path()).lexically_normal().string();
                }
            }
        }
    }
    const auto key = std::make_tuple(m.color.r, m.color.g, m.color.b, m.color.a, m.metallic, m.roughness, m.texture,
                                     m.texture_file, m.alpha_mask, m.name, m.texture_image.get());
    const auto [it, inserted] = material_ids_.emplace(key, static_cast<std::uint32_t>(out_.materials.size()));
    if (inserted) out_.materials.push_back(std::move(m));
    known = static_cast<int>(it->second);
    return it->second;
}

std::shared_ptr<const std::string> Converter::embedded_image(int image) {
    const auto [it, fresh] = image_bytes_.try_emplace(image);
    if (!fresh) return it->second;
    const int view = g_.images[static_cast<std::size_t>(image)].bufferView;
    if (view < 0 || static_cast<std::size_t>(view) >= g_.bufferViews.size()) return nullptr;
    const tinygltf::BufferView& v = g_.bufferViews[static_cast<std::size_t>(view)];
    if (v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= g_.buffers.size()) return nullptr;
    const std::vector<unsigned char>& data = g_.buffers[static_cast<std::size_t>(v.buffer)].data;
    if (v.byteOffset > data.size() || v.byteLength > data.size() - v.byteOffset) {
        warn("image " + std::to_string(image) + " runs past the end of its buffer; ignored");
        return nullptr;
    }
    it->second = std::make_shared<const std::string>(reinterpret_cast<const char*>(data.data()) + v.byteOffset,
                                                     v.byteLength);
    return it->second;
}

std::uint32_t Converter::name_id(const std::string& name) {
    const auto [it, inserted] = name_ids_.try_emplace(name, static_cast<std::uint32_t>(out_.names.size()));
    if (inserted) out_.names.push_back(name);
    return it->second;
}

std::uint32_t Converter::tag_set_id(std::vector<std::uint32_t> tags) {
    std::sort(tags.begin(), tags.end());
    tags.erase(std::unique(tags.begin(), tags.end()), tags.end());
    const auto [it, inserted] = tag_set_ids_.try_emplace(tags, static_cast<std::uint32_t>(out_.tag_sets.size()));
    if (inserted) out_.tag_sets.push_back(std::move(tags));
    return it->second;
}

std::int32_t Converter::asset_id(const std::string& asset) {
    const auto [it, inserted] = asset_ids_.try_emplace(asset, static_cast<std::int32_t>(out_.assets.size()));
    if (inserted) out_.assets.push_back(asset);
    return it->second;
}

// Restores what gltf_writer.cpp's append_extras wrote; the rule falls back to
// the node's (or its mesh's) name.
void Converter::apply_extras(const tinygltf::Node& node, int index, Leaf& leaf) {
    const tinygltf::Value& x = node.extras;
    const bool has = x.IsObject();
    const auto field = [&](const char* name) -> const tinygltf::Value* {
        return has && x.Has(name) ? &x.Get(name) : nullptr;
    };
    if (const tinygltf::Value* rule = field("rule"); rule && rule->IsString()) {
        leaf.rule = name_id(rule->Get<std::string>());
    } else {
        std::string name = node.name;
        if (name.empty() && node.mesh >= 0) name = g_.meshes[static_cast<std::size_t>(node.mesh)].name;
        if (name.empty()) name = "node_" + std::to_string(index);
        leaf.rule = name_id(name);
    }
    if (const tinygltf::Value* tags = field("tags"); tags && tags->IsArray()) {
        std::vector<std::uint32_t> ids;
        for (std::size_t i = 0; i < tags->ArrayLen(); ++i) {
            const tinygltf::Value& t = tags->Get(static_cast<int>(i));
            if (t.IsString()) ids.push_back(name_id(t.Get<std::string>()));
        }
        leaf.tags = tag_set_id(std::move(ids));
    }
    if (const tinygltf::Value* asset = field("asset"); asset && asset->IsString())
        leaf.asset = asset_id(asset->Get<std::string>());
    if (const tinygltf::Value* keep = field("keep"); keep && keep->IsNumber()) {
        const double v = keep->GetNumberAsDouble();
        if (std::isfinite(v) && v >= 0 && v <= std::numeric_limits<float>::max()) leaf.keep = static_cast<float>(v);
    }
    if (const tinygltf::Value* level = field("level"); level && level->IsNumber()) {
        const double v = level->GetNumberAsDouble();
        if (std::isfinite(v) && v >= -1 && v <= std::numeric_limits<std::int32_t>::max() && v == std::floor(v))
            leaf.level = static_cast<std::int32_t>(v);
    }
}

bool Converter::local_matrix(const tinygltf::Node& node, int index, glm::dmat4& out) {
    const std::string what = "node " + std::to_string(index);
    if (!node.matrix.empty()) {
        if (node.matrix.size() != 16) {
            warn(what + " has a matrix of " + std::to_string(node.matrix.size()) + " numbers (16 expected); ignored");
            out = glm::dmat4(1.0);
        } else {
            out = glm::make_mat4(node.matrix.data());  // column major, as glTF
        }
    } else {
        if ((!node.translation.empty() && node.translation.size() != 3) ||
            (!node.rotation.empty() && node.rotation.size() != 4) || (!node.scale.empty() && node.scale.size() != 3))
            warn(what + " has a translation, rotation or scale of the wrong length; that part ignored");
        out = trs(node);
    }
    if (!all_finite(out)) {
        warn(what + " has a NaN or infinite transform; identity used");
        out = glm::dmat4(1.0);
    }
    return true;
}

void Converter::finish_hashes() {
    // Asset meshes get content keys (Model::mesh_keys), each asset the hash
    // of its meshes' keys in first-use order (Model::asset_hashes).
    std::vector<std::vector<std::uint64_t>> keys_of_asset(out_.assets.size());
    for (const Leaf& leaf : out_.leaves) {
        if (leaf.asset < 0 || leaf.mesh < 0) continue;
        std::uint64_t& key = out_.mesh_keys[static_cast<std::size_t>(leaf.mesh)];
        if (key == 0) key = std::max<std::uint64_t>(1, geometry::content_hash(out_.meshes[static_cast<std::size_t>(leaf.mesh)]));
        auto& keys = keys_of_asset[static_cast<std::size_t>(leaf.asset)];
        if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
    }
    out_.asset_hashes.clear();
    for (std::size_t a = 0; a < out_.assets.size(); ++a) {
        const auto& keys = keys_of_asset[a];
        std::uint64_t h = fnv1a64(out_.assets[a]);
        h = fnv1a64_span(keys, h);
        out_.asset_hashes.push_back(std::max<std::uint64_t>(1, h));
    }
}

// ---------------------------------------------------------------- products

// Numbers from a product-table bufferView of `count` elements of `type`
// (exact for the 32-bit integers and floats the table holds).
bool Converter::table_column(const tinygltf::Value& view, const std::string& type, std::size_t count,
                             std::vector<double>& out, const std::string& what) {
    int size = 0;
    if (type == "UINT8") size = 1;
    else if (type == "UINT16") size = 2;
    else if (type == "UINT32" || type == "INT32" || type == "FLOAT32") size = 4;
    if (size == 0 || !view.IsInt()) return false;
    Strided span;
    if (!view_span(view.GetNumberAsInt(), 0, count, static_cast<std::size_t>(size), false, span,
                   "the product table's " + what))
        return false;
    out.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
        const unsigned char* p = span.data + i * static_cast<std::size_t>(size);
        if (type == "UINT8") out[i] = p[0];
        else if (type == "UINT16") out[i] = decode_uint(p, kUnsignedShort);
        else if (type == "UINT32") out[i] = decode_uint(p, kUnsignedInt);
        else if (type == "INT32") {
            std::int32_t v;
            std::memcpy(&v, p, 4);
            out[i] = v;
        } else {
            float v;
            std::memcpy(&v, p, 4);
            out[i] = v;
        }
    }
    return true;
}

void Converter::read_products() {
    const auto ext = g_.extensions.find("EXT_structural_metadata");
    if (ext == g_.extensions.end()) return;
    const tinygltf::Value& root = ext->second;
    const tinygltf::Value& schema = root.Get("schema");
    if (!schema.IsObject() || !schema.Get("id").IsString() || schema.Get("id").Get<std::string>() != "proclod") return;
    const auto malformed = [&](const std::string& why) {
        warn("its proclod product table is malformed (" + why + "); product data ignored");
        rows_.clear();
    };
    const tinygltf::Value& tables = root.Get("propertyTables");
    if (!tables.IsArray() || tables.ArrayLen() == 0) return malformed("no property table");
    const tinygltf::Value& table = tables.Get(0);
    const tinygltf::Value& count_value = table.Get("count");
    if (!count_value.IsNumber() || count_value.GetNumberAsDouble() < 1 ||
        count_value.GetNumberAsDouble() > double(kMaxLeaves))
        return malformed("no usable row count");
    const auto count = static_cast<std::size_t>(count_value.GetNumberAsDouble());

    // Enum values -> names.
    const auto enum_names = [&](const char* id, std::map<std::int64_t, std::string>& names, std::string& type) {
        const tinygltf::Value& e = schema.Get("enums").Get(id);
        type = e.Get("valueType").IsString() ? e.Get("valueType").Get<std::string>() : std::string("UINT16");
        const tinygltf::Value& values = e.Get("values");
        for (std::size_t i = 0; values.IsArray() && i < values.ArrayLen(); ++i) {
            const tinygltf::Value& v = values.Get(static_cast<int>(i));
            if (v.Get("name").IsString() && v.Get("value").IsNumber())
                names[static_cast<std::int64_t>(v.Get("value").GetNumberAsDouble())] = v.Get("name").Get<std::string>();
        }
    };
    std::map<std::int64_t, std::string> names, assets;
    std::string name_type, asset_type;
    enum_names("name", names, name_type);
    enum_names("asset", assets, asset_type);

    std::vector<double> lot, rule, asset, kind, level, keep, tag_values, tag_offsets;
    const tinygltf::Value& props = table.Get("properties");
    if (!props.IsObject()) return malformed("no properties");
    // A column of `count` values, when the table has it (false: malformed).
    const auto column = [&](const char* name, const std::string& type, std::vector<double>& out) {
        if (!props.Has(name)) return true;
        return table_column(props.Get(name).Get("values"), type, count, out, std::string("column ") + name);
    };
    if (!column("lot", "UINT32", lot) || !column("rule", name_type, rule) || !column("asset", asset_type, asset) ||
        !column("lod", "UINT8", kind) || !column("level", "INT32", level) || !column("keep", "FLOAT32", keep))
        return malformed("a column does not fit its type");
    if (props.Has("tags")) {
        const tinygltf::Value& tags = props.Get("tags");
        const std::string offset_type =
            tags.Get("arrayOffsetType").IsString() ? tags.Get("arrayOffsetType").Get<std::string>() : "UINT32";
        if (!table_column(tags.Get("arrayOffsets"), offset_type, count + 1, tag_offsets, "tags' array offsets"))
            return malformed("the tags' array offsets");
        for (std::size_t i = 0; i < count; ++i)
            if (tag_offsets[i + 1] < tag_offsets[i]) return malformed("the tags' array offsets decrease");
        const auto total = static_cast<std::size_t>(tag_offsets[count]);
        if (total > kMaxElements) return malformed("too many tags");
        if (!table_column(tags.Get("values"), name_type, total, tag_values, "tags"))
            return malformed("the tags' values");
    }
    const bool has_lot = !lot.empty(), has_rule = !rule.empty(), has_asset = !asset.empty(),
               has_kind = !kind.empty(), has_level = !level.empty(), has_keep = !keep.empty(),
               has_tags = !tag_offsets.empty();
    const auto name_of = [&](double v, std::uint32_t& id) {
        const auto it = names.find(static_cast<std::int64_t>(v));
        if (it == names.end()) return false;
        id = name_id(it->second);
        return true;
    };
    rows_.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
        ProductRow& r = rows_[i];
        if (has_lot) r.lot = static_cast<std::uint32_t>(lot[i]);
        if (has_rule) r.has_rule = name_of(rule[i], r.rule);
        if (has_tags) {
            std::vector<std::uint32_t> ids;
            for (auto k = static_cast<std::size_t>(tag_offsets[i]); k < static_cast<std::size_t>(tag_offsets[i + 1]); ++k) {
                std::uint32_t id;
                if (name_of(tag_values[k], id)) ids.push_back(id);
            }
            r.tags = tag_set_id(std::move(ids));
        }
        if (has_asset && asset[i] >= 0)
            if (const auto it = assets.find(static_cast<std::int64_t>(asset[i])); it != assets.end())
                r.asset = asset_id(it->second);
        if (has_kind && kind[i] <= 3) r.lod_kind = static_cast<Leaf::LodKind>(static_cast<int>(kind[i]));
        if (has_level) r.level = static_cast<std::int32_t>(level[i]);
        if (has_keep && std::isfinite(keep[i])) r.keep = static_cast<float>(keep[i]);
    }
}

void Converter::apply_row(std::uint32_t row, Leaf& leaf) const {
    if (row >= rows_.size()) return;
    const ProductRow& r = rows_[row];
    leaf.lot = r.lot;
    if (r.has_rule) leaf.rule = r.rule;
    leaf.tags = r.tags;
    leaf.asset = r.asset;
    leaf.lod_kind = r.lod_kind;
    leaf.level = r.level;
    leaf.keep = r.keep;
}

std::string Converter::feature_attribute(const tinygltf::ExtensionMap& extensions, const char* extension) const {
    if (rows_.empty()) return {};
    const auto it = extensions.find(extension);
    if (it == extensions.end()) return {};
    const tinygltf::Value& ids = it->second.Get("featureIds");
    for (std::size_t i = 0; ids.IsArray() && i < ids.ArrayLen(); ++i) {
        const tinygltf::Value& f = ids.Get(static_cast<int>(i));
        if (f.Get("propertyTable").IsInt() && f.Get("propertyTable").GetNumberAsInt() == 0 &&
            f.Get("attribute").IsInt() && f.Get("attribute").GetNumberAsInt() >= 0)
            return "_FEATURE_ID_" + std::to_string(f.Get("attribute").GetNumberAsInt());
    }
    return {};
}

// A feature ID value as a product row; kNoRow when it names none.
std::uint32_t row_of_feature(float v, std::size_t rows) {
    const double row = std::round(static_cast<double>(v));
    return row >= 0 && row < static_cast<double>(rows) ? static_cast<std::uint32_t>(row) : kNoRow;
}

bool Converter::instances_of(const tinygltf::Node& node, int index, const glm::dmat4& world,
                             std::vector<glm::dmat4>& out, std::vector<std::uint32_t>& rows) {
    out.assign(1, world);
    rows.assign(1, kNoRow);
    const auto ext = node.extensions.find("EXT_mesh_gpu_instancing");
    if (ext == node.extensions.end()) return true;
    const tinygltf::Value& attributes = ext->second.Get("attributes");
    if (!attributes.IsObject()) return true;
    const std::string what = "node " + std::to_string(index) + " instance ";
    const std::string feature = feature_attribute(node.extensions, "EXT_instance_features");
    std::vector<float> t, r, s, f;
    std::size_t count = 0;
    bool any = false;
    const auto read = [&](const std::string& name, int components, std::vector<float>& values) {
        if (!attributes.Has(name) || !attributes.Get(name).IsInt()) return true;
        std::size_t n = 0;
        if (!read_vectors(attributes.Get(name).GetNumberAsInt(), components, what + name, values, n)) return false;
        if (any && n != count) return fail(what + "attributes have different counts");
        count = n;
        any = true;
        return true;
    };
    if (!read("TRANSLATION", 3, t) || !read("ROTATION", 4, r) || !read("SCALE", 3, s) ||
        (!feature.empty() && !read(feature, 1, f)))
        return false;
    if (!any) return true;
    if (count > kMaxLeaves) return fail(what + "count is more than 2^25");
    out.resize(count);
    rows.assign(count, kNoRow);
    for (std::size_t i = 0; i < count; ++i) {
        glm::dmat4 m(1.0);
        if (!t.empty()) m = glm::translate(m, glm::dvec3(t[3 * i], t[3 * i + 1], t[3 * i + 2]));
        if (!r.empty()) {
            glm::dquat q(r[4 * i + 3], r[4 * i], r[4 * i + 1], r[4 * i + 2]);  // w, x, y, z
            const double len = glm::length(q);
            if (len > 0 && std::isfinite(len)) m = m * glm::mat4_cast(q / len);
        }
        if (!s.empty()) m = glm::scale(m, glm::dvec3(s[3 * i], s[3 * i + 1], s[3 * i + 2]));
        if (!all_finite(m)) {
            warn(what + std::to_string(i) + " has a NaN or infinite transform; identity used");
            m = glm::dmat4(1.0);
        }
        out[i] = world * m;
        if (!f.empty()) rows[i] = row_of_feature(f[i], rows_.size());
    }
    return true;
}

bool Converter::split_by_feature(int mesh_index, int primitive_index, bool mirrored, const std::string& attribute,
                                 std::vector<std::pair<int, std::uint32_t>>& parts) {
    const tinygltf::Primitive& p =
        g_.meshes[static_cast<std::size_t>(mesh_index)].primitives[static_cast<std::size_t>(primitive_index)];
    bool ok = true;
    TriMesh m;
    if (!read_primitive(mesh_index, primitive_index, mirrored, m, ok)) return ok;
    std::vector<float> ids;
    std::size_t count = 0;
    const std::string what = "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(primitive_index) +
                             " " + attribute;
    if (!read_vectors(p.attributes.at(attribute), 1, what, ids, count)) return false;
    if (count != m.positions.size()) {
        warn(what + " has " + std::to_string(count) + " values for " + std::to_string(m.positions.size()) +
             " vertices; not split");
        compact(m);
        parts.emplace_back(add_mesh(std::move(m), ok), kNoRow);
        return ok;
    }
    // Triangles by the row of their first corner, rows in first-use order.
    std::map<std::uint32_t, std::size_t> part_of;
    std::vector<std::vector<std::uint32_t>> triangles;
    std::vector<std::uint32_t> part_rows;
    for (std::size_t i = 0; i + 2 < m.indices.size(); i += 3) {
        const std::uint32_t row = row_of_feature(ids[m.indices[i]], rows_.size());
        const auto [it, fresh] = part_of.try_emplace(row, triangles.size());
        if (fresh) {
            triangles.emplace_back();
            part_rows.push_back(row);
        }
        triangles[it->second].push_back(static_cast<std::uint32_t>(i));
    }
    const bool normals = m.normals.size() == m.positions.size(), uvs = m.uvs.size() == m.positions.size();
    std::vector<std::uint32_t> remap(m.positions.size(), kNoRow);
    std::vector<std::uint32_t> used;
    for (std::size_t k = 0; k < triangles.size(); ++k) {
        // The part's vertices in their order in the primitive (a leaf's own).
        used.clear();
        for (std::uint32_t first : triangles[k])
            for (std::uint32_t c = 0; c < 3; ++c) {
                const std::uint32_t v = m.indices[first + c];
                if (remap[v] == kNoRow) {
                    remap[v] = 0;
                    used.push_back(v);
                }
            }
        std::sort(used.begin(), used.end());
        TriMesh part;
        for (const std::uint32_t v : used) {
            remap[v] = static_cast<std::uint32_t>(part.positions.size());
            part.positions.push_back(m.positions[v]);
            if (normals) part.normals.push_back(m.normals[v]);
            if (uvs) part.uvs.push_back(m.uvs[v]);
        }
        for (std::uint32_t first : triangles[k])
            for (std::uint32_t c = 0; c < 3; ++c) part.indices.push_back(remap[m.indices[first + c]]);
        for (const std::uint32_t v : used) remap[v] = kNoRow;
        const int index = add_mesh(std::move(part), ok);
        if (!ok) return false;
        parts.emplace_back(index, part_rows[k]);
    }
    return true;
}

bool Converter::run() {
    // Compressed geometry has no readable accessors (their fallback, if any,
    // is only there when the extension is not required).
    for (const std::string& ext : g_.extensionsRequired) {
        if (ext == "KHR_draco_mesh_compression" || ext == "EXT_meshopt_compression" || ext == "KHR_meshopt_compression")
            return fail("the file requires " + ext + " (compressed geometry), which is not supported");
        if (ext != "KHR_mesh_quantization" && ext != "KHR_texture_transform" && ext != "EXT_mesh_gpu_instancing" &&
            ext.rfind("KHR_materials_", 0) != 0)
            warn("the file requires extension " + ext + ", which is ignored");
    }
    out_.tag_sets.push_back({});  // id 0: no tags
    material_of_gltf_.assign(g_.materials.size(), -1);
    read_products();

    std::vector<int> roots;
    if (!g_.scenes.empty()) {
        std::size_t scene = 0;
        if (g_.defaultScene >= 0 && static_cast<std::size_t>(g_.defaultScene) < g_.scenes.size())
            scene = static_cast<std::size_t>(g_.defaultScene);
        else if (g_.defaultScene >= 0)
            warn("the default scene " + std::to_string(g_.defaultScene) + " does not exist; scene 0 read");
        roots = g_.scenes[scene].nodes;
    } else {
        // No scene: the nodes that are nobody's child.
        std::vector<bool> is_child(g_.nodes.size(), false);
        for (const tinygltf::Node& n : g_.nodes)
            for (int c : n.children)
                if (c >= 0 && static_cast<std::size_t>(c) < is_child.size()) is_child[static_cast<std::size_t>(c)] = true;
        for (std::size_t i = 0; i < g_.nodes.size(); ++i)
            if (!is_child[i]) roots.push_back(static_cast<int>(i));
    }

    struct Item {
        int node;
        glm::dmat4 parent;
    };
    std::vector<Item> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, glm::dmat4(1.0)});
    std::vector<bool> visited(g_.nodes.size(), false);
    bool warned_shared = false;
    while (!stack.empty()) {
        const Item item = stack.back();
        stack.pop_back();
        if (item.node < 0 || static_cast<std::size_t>(item.node) >= g_.nodes.size())
            return fail("a scene or node refers to node " + std::to_string(item.node) + ", which does not exist");
        const auto index = static_cast<std::size_t>(item.node);
        if (visited[index]) {
            if (!warned_shared) {
                warned_shared = true;
                warn("node " + std::to_string(item.node) +
                     " is reached more than once (the nodes do not form a tree); read once only");
            }
            continue;
        }
        visited[index] = true;
        const tinygltf::Node& node = g_.nodes[index];
        glm::dmat4 local;
        local_matrix(node, item.node, local);
        const glm::dmat4 world = item.parent * local;
        if (node.mesh >= 0) {
            if (static_cast<std::size_t>(node.mesh) >= g_.meshes.size())
                return fail("node " + std::to_string(item.node) + " refers to mesh " + std::to_string(node.mesh) +
                            ", which does not exist");
            const tinygltf::Mesh& mesh = g_.meshes[static_cast<std::size_t>(node.mesh)];
            // A mirrored copy (gltf_writer.cpp) is read back as the original
            // mesh under a mirroring transform.
            const bool mirrored = mesh.extras.IsObject() && mesh.extras.Get("mirrored").IsBool() &&
                                  mesh.extras.Get("mirrored").Get<bool>();
            Leaf proto;
            apply_extras(node, item.node, proto);
            const bool lot_node = node.extras.IsObject() && node.extras.Get("lot").IsNumber();
            if (lot_node) {
                const double lot = node.extras.Get("lot").GetNumberAsDouble();
                if (lot >= 0 && lot <= double(std::numeric_limits<std::uint32_t>::max()))
                    proto.lot = static_cast<std::uint32_t>(lot);
            }
            std::vector<glm::dmat4> instances;
            std::vector<std::uint32_t> instance_rows;
            if (!instances_of(node, item.node, world, instances, instance_rows)) return false;
            // The node's (mesh, material, product row) parts: a primitive, or
            // its pieces by feature ID.
            struct Part {
                int mesh;
                std::uint32_t material;
                std::uint32_t row;
            };
            std::vector<Part> parts;
            bool has_rows = false;
            for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
                const std::uint32_t material = material_for(mesh.primitives[p].material);
                const std::string feature = feature_attribute(mesh.primitives[p].extensions, "EXT_mesh_features");
                if (!feature.empty() && mesh.primitives[p].attributes.count(feature)) {
                    std::vector<std::pair<int, std::uint32_t>> pieces;
                    if (!split_by_feature(node.mesh, static_cast<int>(p), mirrored, feature, pieces)) return false;
                    for (const auto& [m, row] : pieces)
                        if (m >= 0) parts.push_back({m, material, row});
                    has_rows = true;
                    continue;
                }
                bool ok = true;
                const int m = mesh_for(node.mesh, static_cast<int>(p), mirrored, ok);
                if (!ok) return false;
                if (m >= 0) parts.push_back({m, material, kNoRow});
            }
            for (std::size_t i = 0; i < instances.size(); ++i) {
                glm::mat4 transform(instances[i]);
                if (mirrored) transform = transform * glm::mat4(glm::scale(glm::dmat4(1.0), glm::dvec3(-1, 1, 1)));
                const std::size_t first = out_.leaves.size();
                for (const Part& part : parts) {
                    if (out_.leaves.size() >= kMaxLeaves)
                        return fail("the model has more than 2^25 mesh instances; refused");
                    Leaf leaf = proto;
                    leaf.mesh = part.mesh;
                    leaf.material = part.material;
                    leaf.transform = transform;
                    const std::uint32_t row = part.row != kNoRow ? part.row : instance_rows[i];
                    apply_row(row, leaf);
                    has_rows = has_rows || row != kNoRow;
                    out_.leaves.push_back(leaf);
                    leaf_rows_.push_back(row);
                }
                // Several primitives of one node: parts of one product, like a
                // multi-material asset's (not so for a proclod lot's merged
                // geometry, nor for products that have rows of their own).
                const std::size_t made = out_.leaves.size() - first;
                if (made > 1 && made <= 65535 && !lot_node && !has_rows)
                    for (std::size_t k = 0; k < made; ++k) {
                        out_.leaves[first + k].part = static_cast<std::uint16_t>(k);
                        out_.leaves[first + k].parts = static_cast<std::uint16_t>(made);
                    }
            }
        }
        for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back({*it, world});
    }
    // Leaves in product-row order: with one row per leaf (metadata leaves),
    // the order the model that was written had.
    if (!rows_.empty()) {
        std::vector<std::size_t> order(out_.leaves.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
        std::stable_sort(order.begin(), order.end(),
                         [&](std::size_t a, std::size_t b) { return leaf_rows_[a] < leaf_rows_[b]; });
        std::vector<Leaf> sorted;
        sorted.reserve(order.size());
        for (std::size_t i : order) sorted.push_back(out_.leaves[i]);
        out_.leaves = std::move(sorted);
    }
    finish_hashes();
    return true;
}

}  // namespace

bool read_gltf_model(const std::string& path, Model& out, int& default_material, Diagnostics& diags,
                     const AssetReadOptions& options, bool& refused) {
    const SourceLoc loc = file_loc(path);
    out = Model{};
    default_material = -1;
    refused = false;
    try {
        std::vector<unsigned char> bytes;
        std::string why;
        const std::uintmax_t max_bytes = std::min<std::uintmax_t>(options.max_bytes, kMaxFileBytes);
        if (!read_bytes(path, bytes, why, max_bytes)) {
            refused = why.find("--max-asset-bytes") != std::string::npos;
            diags.error(loc, "cannot read glTF file: it " + why);
            return false;
        }
        const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
        std::size_t json_offset = 0, json_size = bytes.size();
        if (binary && !check_glb(bytes, why, json_offset, json_size)) {
            diags.error(loc, "cannot read glTF file: it " + why);
            return false;
        }
        if (json_depth(bytes.data() + json_offset, json_size) > kMaxJsonDepth) {
            diags.error(loc, "cannot read glTF file: its JSON nests deeper than " + std::to_string(kMaxJsonDepth) +
                                 " levels");
            return false;
        }

        std::error_code ec;
        fs::path absolute = fs::absolute(path, ec);
        if (ec) absolute = fs::path(path);
        const std::string base_dir = absolute.lexically_normal().parent_path().string();

        FsGuard guard;
        guard.roots = options.allowed_roots.empty() ? std::vector<std::string>{base_dir} : options.allowed_roots;
        guard.max_bytes = max_bytes;
        guard.files_read = options.files_read;
        tinygltf::TinyGLTF loader;
        loader.SetImageLoader(keep_image_undecoded, nullptr);
        tinygltf::FsCallbacks callbacks{};
        callbacks.FileExists = fs_file_exists;
        callbacks.ExpandFilePath = fs_expand;
        callbacks.ReadWholeFile = fs_read;
        callbacks.WriteWholeFile = fs_write;
        callbacks.user_data = &guard;
        loader.SetFsCallbacks(callbacks);

        tinygltf::Model g;
        std::string err, warn;
        const bool loaded =
            binary ? loader.LoadBinaryFromMemory(&g, &err, &warn, bytes.data(), static_cast<unsigned int>(bytes.size()),
                                                 base_dir)
                   : loader.LoadASCIIFromString(&g, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                                static_cast<unsigned int>(bytes.size()), base_dir);
        bytes = {};
        if (!guard.refused.empty()) {
            diags.error(loc, "cannot read glTF file: " + guard.refused);
            refused = true;
            return false;
        }
        if (!one_line(warn).empty()) diags.warning(loc, "glTF: " + one_line(warn));
        if (!loaded) {
            const std::string text = one_line(err);
            diags.error(loc, "cannot read glTF file: " + (text.empty() ? std::string("tinygltf failed") : text));
            return false;
        }
        if (!one_line(err).empty()) diags.warning(loc, "glTF: " + one_line(err));
        if (g.asset.version.rfind("2.", 0) != 0) {
            diags.error(loc, "cannot read glTF file: it is glTF version '" + g.asset.version +
                                 "' (only glTF 2.0 is supported)");
            return false;
        }

        Model model;
        Converter converter(g, path, base_dir, diags, model);
        if (!converter.run()) return false;
        // An external image is not read here, but a writer may embed it later.
        for (const Material& m : model.materials)
            if (!m.texture_file.empty() && !path_within(m.texture_file, guard.roots)) {
                diags.error(loc, "cannot read glTF file: its image '" + m.texture_file +
                                     "' is outside the folders assets may be read from (" + roots_text(guard.roots) +
                                     "); refused");
                refused = true;
                return false;
            }
        default_material = converter.default_material();
        out = std::move(model);
        return true;
    } catch (const std::bad_alloc&) {
        out = Model{};
        diags.error(loc, "cannot read glTF file: out of memory");
        return false;
    } catch (const std::exception& e) {
        out = Model{};
        diags.error(loc, std::string("cannot read glTF file: ") + e.what());
        return false;
    }
}

}  // namespace proclod
