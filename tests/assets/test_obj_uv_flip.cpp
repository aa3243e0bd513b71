// OBJ texture coordinates have v = 0 at the bottom of the image, glTF's (and
// proclod's meshes') at the top: the reader turns them once, on load.
#include "assets/assets.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace proclod {
namespace {

TEST(ObjUvFlip, VIsTurnedIntoGltfConventionOnLoad) {
    const std::filesystem::path dir = test::fresh_temp_dir("assets", "obj_uv_flip");
    const std::filesystem::path file = dir / "q.obj";
    std::ofstream(file) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                           "vt 0 0\nvt 1 0\nvt 1 0.75\nvt 0 0.75\n"
                           "f 1/1 2/2 3/3 4/4\n";
    TriMesh mesh;
    std::string error;
    ASSERT_TRUE(load_obj(file.string(), mesh, error)) << error;
    ASSERT_EQ(mesh.uvs.size(), mesh.positions.size());
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        // The bottom edge (y = 0) has OBJ v = 0: glTF v = 1; the top, OBJ 0.75: 0.25.
        const float want = mesh.positions[i].y < 0.5f ? 1.0f : 0.25f;
        EXPECT_FLOAT_EQ(mesh.uvs[i].y, want) << "vertex " << i;
        EXPECT_FLOAT_EQ(mesh.uvs[i].x, mesh.positions[i].x) << "vertex " << i;
    }
}

TEST(ObjUvFlip, BuiltinCubeFacesAreUpright) {
    Diagnostics diags;
    AssetLibrary lib(".");
    const auto cube = lib.get("builtin:cube", {}, diags);
    ASSERT_TRUE(cube);
    const TriMesh& m = cube->mesh;
    ASSERT_EQ(m.uvs.size(), m.positions.size());
    // On the side faces, the top edge (y = 1) has glTF v = 0.
    for (std::size_t i = 0; i < m.positions.size(); ++i)
        if (std::abs(m.normals[i].y) < 0.5f) {
            EXPECT_FLOAT_EQ(m.uvs[i].y, 1.0f - m.positions[i].y) << "vertex " << i;
        }
}

}  // namespace
}  // namespace proclod
