// The writers are the last line of defence against non-finite geometry: a
// model with an infinite or NaN number fails to write, with an error naming
// the file, and leaves nothing behind (never "v 0 0 0" with success).
#include "io/stage.hpp"
#include "proclod/io.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

namespace {

using namespace proclod;
namespace fs = std::filesystem;

Model triangle_model() {
    Model m;
    m.names = {"Lot"};
    m.tag_sets = {{}};
    TriMesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    mesh.indices = {0, 1, 2};
    m.meshes.push_back(mesh);
    m.mesh_keys.push_back(0);
    m.materials.push_back(Material{});
    Leaf l;
    l.mesh = 0;
    m.leaves.push_back(l);
    return m;
}

bool has_error(const Diagnostics& d, const std::string& text) {
    for (const Diagnostic& x : d.all())
        if (x.severity == Severity::Error && x.message.find(text) != std::string::npos) return true;
    return false;
}

struct Broken {
    const char* what;
    Model model;
};

std::vector<Broken> broken_models() {
    const float inf = std::numeric_limits<float>::infinity();
    std::vector<Broken> out;
    Model a = triangle_model();
    a.meshes[0].positions[1].y = inf;
    out.push_back({"infinite vertex", a});
    Model b = triangle_model();
    b.meshes[0].positions[2].x = std::nanf("");
    out.push_back({"NaN vertex", b});
    Model c = triangle_model();
    c.meshes[0].normals = {{0, 0, 1}, {0, 0, 1}, {0, std::nanf(""), 1}};
    out.push_back({"NaN normal", c});
    Model d = triangle_model();
    d.leaves[0].transform[3][0] = inf;
    out.push_back({"infinite transform", d});
    Model e = triangle_model();  // finite parts, infinite once placed in the world (float)
    e.leaves[0].transform[0][0] = 1e30f;
    e.meshes[0].positions[1].x = 1e30f;
    out.push_back({"overflowing placement", e});
    return out;
}

TEST(WriterNumbers, NonFiniteModelsAreRefusedByEveryWriterAndNothingIsWritten) {
    const fs::path d = proclod::test::fresh_temp_dir("io", "nonfinite");
    for (const Broken& b : broken_models()) {
        for (const char* name : {"m.obj", "m.glb", "m.gltf"}) {
            Diagnostics diags;
            const std::string path = (d / name).string();
            EXPECT_FALSE(write_model(b.model, path, diags)) << b.what << " " << name;
            EXPECT_TRUE(has_error(diags, "cannot write '" + path + "'")) << b.what << " " << name;
            EXPECT_TRUE(has_error(diags, "non-finite")) << b.what << " " << name;
        }
        Diagnostics diags;
        EXPECT_FALSE(write_stats(b.model, diags, (d / "s.json").string())) << b.what;
        EXPECT_TRUE(fs::is_empty(d)) << b.what;
    }
    fs::remove_all(d);
}

TEST(WriterNumbers, AFiniteModelIsWritten) {
    const fs::path d = proclod::test::fresh_temp_dir("io", "finite");
    Diagnostics diags;
    Model m = triangle_model();
    EXPECT_TRUE(check_model_numbers(m, "x", diags));
    EXPECT_TRUE(write_model(m, (d / "m.obj").string(), diags));
    EXPECT_TRUE(write_model(m, (d / "m.glb").string(), diags));
    EXPECT_TRUE(write_stats(m, diags, (d / "s.json").string()));
    EXPECT_FALSE(diags.has_errors());
    EXPECT_TRUE(fs::exists(d / "m.mtl"));
    fs::remove_all(d);
}

TEST(WriterNumbers, AMeshThatCannotBeWrittenFailsTheWholeFile) {
    const fs::path d = proclod::test::fresh_temp_dir("io", "badindex");
    Model m = triangle_model();
    m.meshes[0].indices = {0, 1, 7};  // out of range
    for (const char* name : {"m.obj", "m.glb"}) {
        Diagnostics diags;
        EXPECT_FALSE(write_model(m, (d / name).string(), diags)) << name;
        EXPECT_TRUE(has_error(diags, "nothing written")) << name;
    }
    EXPECT_TRUE(fs::is_empty(d));
    fs::remove_all(d);
}

}  // namespace
