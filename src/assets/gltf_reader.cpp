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
// Materials: baseColorFactor, metallicFactor, roughnessFactor, alphaMode MASK,
// and the base colour texture's name: Material::texture is the material's
// extras.texture (what proclod writes: the colormap as written in the rules),
// else the image's name, else its URI; texture_file is the resolved path of
// an external image file and empty for an embedded one. A primitive without
// a material gets glTF's default material (white, metallic 1, roughness 1).
//
// Node extras as gltf_writer.cpp writes them restore a leaf's rule, tags,
// asset, keep and level; a node without a rule in its extras is named after
// the node (or its mesh). The writer writes no LoD kind, part or group, so
// none is inferred.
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
#include <fstream>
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
    std::error_code ec;
    const fs::file_status status = fs::status(file, ec);
    if (status.type() == fs::file_type::not_found) {
        why = "does not exist";
        return false;
    }
    if (ec) {
        why = "cannot be read (" + ec.message() + ")";
        return false;
    }
    if (!fs::is_regular_file(status)) {
        why = "is not a regular file";
        return false;
    }
    const std::uintmax_t size = fs::file_size(file, ec);
    if (ec) {
        why = "cannot be read (" + ec.message() + ")";
        return false;
    }
    if (size > max_bytes) {
        why = max_bytes == kMaxFileBytes ? std::string("is larger than 1 GiB")
                                         : "is " + std::to_string(size) + " bytes, more than the asset size limit of " +
                                               std::to_string(max_bytes) + " bytes (raise it with --max-asset-bytes)";
        return false;
    }
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        why = "cannot be opened";
        return false;
    }
    out.resize(static_cast<std::size_t>(size));
    if (size > 0) in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(size));
    if (static_cast<std::uintmax_t>(in.gcount()) != size) {
        why = "cannot be read (short read)";
        return false;
    }
    return true;
}

// What the file system callbacks may read: files under `roots`, of at most
// `max_bytes`; the first file refused for lying elsewhere (or being too
// large) is kept for the error.
struct FsGuard {
    std::vector<std::string> roots;
    std::uintmax_t max_bytes = kMaxFileBytes;
    std::string refused;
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
    if (read_bytes(path, *out, why, guard ? guard->max_bytes : kMaxFileBytes)) return true;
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

    /// The Model mesh of a primitive; -1 when it adds nothing (skipped). `ok`
    /// turns false on a fatal problem (already reported).
    int mesh_for(int mesh, int primitive, bool& ok);
    std::uint32_t material_for(int material);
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

    std::map<std::tuple<int, int, int, int, int>, int> mesh_of_accessors_;  ///< -1: skipped
    std::vector<int> material_of_gltf_;  ///< glTF material -> Model material; -1 not yet
    std::map<std::tuple<float, float, float, float, float, float, std::string, std::string, bool>, std::uint32_t>
        material_ids_;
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

int Converter::mesh_for(int mesh_index, int primitive_index, bool& ok) {
    const tinygltf::Primitive& p =
        g_.meshes[static_cast<std::size_t>(mesh_index)].primitives[static_cast<std::size_t>(primitive_index)];
    const std::string what = "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(primitive_index);
    const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    const auto attribute = [&p](const char* name) {
        const auto it = p.attributes.find(name);
        return it == p.attributes.end() ? -1 : it->second;
    };
    const int position = attribute("POSITION"), normal = attribute("NORMAL"), texcoord = attribute("TEXCOORD_0");
    const auto key = std::make_tuple(position, normal, texcoord, p.indices, mode);
    if (const auto it = mesh_of_accessors_.find(key); it != mesh_of_accessors_.end()) return it->second;
    int& result = mesh_of_accessors_[key];
    result = -1;

    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        const char* kind = mode == TINYGLTF_MODE_POINTS ? "points" : mode <= TINYGLTF_MODE_LINE_STRIP ? "lines" : nullptr;
        bool& warned = warned_modes_[std::clamp(mode, 0, 7)];
        if (!warned) {
            warned = true;
            warn(what + (kind ? std::string(" draws ") + kind : " has unknown mode " + std::to_string(mode)) +
                 "; only triangles are read, skipped (and any more like it)");
        }
        return -1;
    }
    if (position < 0) {
        warn(what + " has no POSITION attribute; skipped");
        return -1;
    }

    TriMesh m;
    std::vector<float> values;
    std::size_t vertices = 0;
    if (!read_vectors(position, 3, what + " POSITION", values, vertices)) return ok = false, -1;
    if (vertices == 0) return -1;
    m.positions.resize(vertices);
    for (std::size_t i = 0; i < vertices; ++i) {
        m.positions[i] = glm::vec3(values[3 * i], values[3 * i + 1], values[3 * i + 2]);
        if (!std::isfinite(values[3 * i]) || !std::isfinite(values[3 * i + 1]) || !std::isfinite(values[3 * i + 2])) {
            fail(what + " has a NaN or infinite vertex position");
            return ok = false, -1;
        }
    }
    if (normal >= 0) {
        std::size_t count = 0;
        if (!read_vectors(normal, 3, what + " NORMAL", values, count)) return ok = false, -1;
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
        if (!read_vectors(texcoord, 2, what + " TEXCOORD_0", values, count)) return ok = false, -1;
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
        if (!read_indices(p.indices, what + " indices", order)) return ok = false, -1;
        for (std::uint32_t i : order)
            if (i >= vertices) {
                fail(what + " has vertex index " + std::to_string(i) + " but " + std::to_string(vertices) +
                     " vertices");
                return ok = false, -1;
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
    if (m.indices.empty()) return -1;
    if (m.normals.empty()) geometry::compute_normals(m);

    total_vertices_ += m.positions.size();
    total_indices_ += m.indices.size();
    if (total_vertices_ > kMaxTotalVertices || total_indices_ > kMaxTotalIndices) {
        fail("the model has more than 2^28 vertices or indices; refused");
        return ok = false, -1;
    }
    out_.meshes.push_back(std::move(m));
    out_.mesh_keys.push_back(0);
    result = static_cast<int>(out_.meshes.size() - 1);
    return result;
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
                                     m.texture_file, m.alpha_mask);
    const auto [it, inserted] = material_ids_.emplace(key, static_cast<std::uint32_t>(out_.materials.size()));
    if (inserted) out_.materials.push_back(std::move(m));
    known = static_cast<int>(it->second);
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

bool Converter::run() {
    // Compressed geometry has no readable accessors (their fallback, if any,
    // is only there when the extension is not required).
    for (const std::string& ext : g_.extensionsRequired) {
        if (ext == "KHR_draco_mesh_compression" || ext == "EXT_meshopt_compression" || ext == "KHR_meshopt_compression")
            return fail("the file requires " + ext + " (compressed geometry), which is not supported");
        if (ext != "KHR_mesh_quantization" && ext != "KHR_texture_transform" && ext.rfind("KHR_materials_", 0) != 0)
            warn("the file requires extension " + ext + ", which is ignored");
    }
    out_.tag_sets.push_back({});  // id 0: no tags
    material_of_gltf_.assign(g_.materials.size(), -1);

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
            Leaf proto;
            apply_extras(node, item.node, proto);
            proto.transform = glm::mat4(world);
            const std::size_t first = out_.leaves.size();
            for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
                bool ok = true;
                const int m = mesh_for(node.mesh, static_cast<int>(p), ok);
                if (!ok) return false;
                if (m < 0) continue;
                if (out_.leaves.size() >= kMaxLeaves) return fail("the model has more than 2^25 mesh instances; refused");
                Leaf leaf = proto;
                leaf.mesh = m;
                leaf.material = material_for(mesh.primitives[p].material);
                out_.leaves.push_back(leaf);
            }
            // Several primitives of one node: parts of one product, like a
            // multi-material asset's.
            const std::size_t made = out_.leaves.size() - first;
            if (made > 1 && made <= 65535)
                for (std::size_t k = 0; k < made; ++k) {
                    out_.leaves[first + k].part = static_cast<std::uint16_t>(k);
                    out_.leaves[first + k].parts = static_cast<std::uint16_t>(made);
                }
        }
        for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back({*it, world});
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
