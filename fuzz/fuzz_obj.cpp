// OBJ files, both ways proclod reads them: load_obj (inserted assets, with
// MTL materials) and read_lots (lots from the faces of an .obj file).
//
// The input is the OBJ text, optionally followed by a line "#MTL" and the
// text of a material library, which is written beside it as "m.mtl" (so
// "mtllib m.mtl" in the OBJ part finds it).
//
// tinyobjloader is compiled into this target (TINYOBJLOADER_IMPLEMENTATION)
// so that its parser is instrumented too; these definitions take the place of
// the shared library's for the whole executable.
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>

#include "fuzz_common.hpp"

#include "assets/assets.hpp"
#include "proclod/io.hpp"

#include <cmath>

namespace {
constexpr std::size_t kMaxInput = 32 * 1024;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace proclod;
    if (size > kMaxInput) return 0;
    std::string_view text = proclod_fuzz::as_text(data, size);
    std::string_view mtl;
    if (const std::size_t at = text.find("\n#MTL\n"); at != std::string_view::npos) {
        mtl = text.substr(at + 6);
        text = text.substr(0, at + 1);
    }
    proclod_fuzz::scratch_file("m.mtl", mtl);
    const std::string path = proclod_fuzz::scratch_file("asset.obj", text);

    TriMesh mesh;
    std::vector<AssetPart> parts;
    std::string error;
    if (load_obj(path, mesh, parts, error)) {
        // What the rest of proclod relies on: indices in range, finite
        // positions, unit normals per vertex, parts covering every triangle.
        if (mesh.indices.size() % 3 != 0) __builtin_trap();
        for (std::uint32_t i : mesh.indices)
            if (i >= mesh.positions.size()) __builtin_trap();
        for (const glm::vec3& p : mesh.positions)
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) __builtin_trap();
        if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size()) __builtin_trap();
        if (!mesh.uvs.empty() && mesh.uvs.size() != mesh.positions.size()) __builtin_trap();
        std::size_t triangles = 0;
        for (const AssetPart& part : parts) {
            triangles += part.mesh.triangle_count();
            for (std::uint32_t i : part.mesh.indices)
                if (i >= part.mesh.positions.size()) __builtin_trap();
        }
        if (triangles != mesh.triangle_count()) __builtin_trap();
    } else if (error.empty()) {
        __builtin_trap();  // a failure must say why
    }

    Diagnostics diags;
    std::vector<Lot> lots = read_lots(path, diags);
    for (const Lot& lot : lots) {
        if (lot.polygon.outer.size() < 3) __builtin_trap();
        for (const vec3& p : lot.polygon.outer)
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) __builtin_trap();
    }
    return 0;
}
