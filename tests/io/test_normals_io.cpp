// The normals the writers emit: flat faces as derived, and the corner
// normals of setNormals / softenNormals (read back from the GLB's NORMAL
// accessor and the OBJ's vn lines).
#include "proclod/io.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>

using namespace proclod;
using json = nlohmann::json;

namespace {

std::uint32_t u32_at(const std::string& s, std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, s.data() + at, 4);
    return v;
}

/// Every NORMAL of every primitive of a GLB file, three floats each.
std::vector<glm::vec3> glb_normals(const std::string& bytes) {
    const std::uint32_t json_length = u32_at(bytes, 12);
    const json doc = json::parse(bytes.substr(20, json_length));
    const std::size_t bin_at = 20 + json_length;
    const std::string bin = bytes.substr(bin_at + 8, u32_at(bytes, bin_at));
    std::vector<glm::vec3> out;
    for (const json& mesh : doc["meshes"])
        for (const json& prim : mesh["primitives"]) {
            const json& a = doc["accessors"][prim["attributes"]["NORMAL"].get<int>()];
            const json& v = doc["bufferViews"][a["bufferView"].get<int>()];
            const std::size_t n = a["count"].get<std::size_t>();
            const std::size_t at = v["byteOffset"].get<std::size_t>() + a.value("byteOffset", std::size_t(0));
            for (std::size_t i = 0; i < n; ++i) {
                glm::vec3 p;
                std::memcpy(&p, bin.data() + at + 12 * i, 12);
                out.push_back(p);
            }
        }
    return out;
}

/// The vn lines of an OBJ file.
std::vector<glm::vec3> obj_normals(const std::string& text) {
    std::vector<glm::vec3> out;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("vn ", 0) == 0) {
            glm::vec3 n;
            std::istringstream(line.substr(3)) >> n.x >> n.y >> n.z;
            out.push_back(n);
        }
    return out;
}

bool corner_like(const glm::vec3& n) {
    const float k = 1.0f / std::sqrt(3.0f);
    return std::fabs(std::fabs(n.x) - k) < 1e-4f && std::fabs(std::fabs(n.y) - k) < 1e-4f &&
           std::fabs(std::fabs(n.z) - k) < 1e-4f;
}

bool axis_like(const glm::vec3& n) {
    const glm::vec3 a = glm::abs(n);
    const float big = std::max({a.x, a.y, a.z});
    return std::fabs(big - 1.0f) < 1e-4f && a.x + a.y + a.z - big < 1e-4f;
}

}  // namespace

TEST(NormalsIo, GlbAndObjCarryTheSoftenedNormals) {
    const auto dir = test::fresh_temp_dir("NormalsIo", "Soft");
    for (const bool soft : {false, true}) {
        test::Derived r = test::derive_text(std::string("Lot --> extrude(5) ") + (soft ? "setNormals(soft) " : "") + "Box.",
                                            {rectangle_lot(20, 30)});
        ASSERT_EQ(r.errors, 0) << r.messages;
        Diagnostics d;
        const std::string glb = (dir / "m.glb").string(), obj = (dir / "m.obj").string();
        ASSERT_TRUE(write_gltf(r.model, glb, d));
        ASSERT_TRUE(write_obj(r.model, obj, d));
        const std::vector<glm::vec3> g = glb_normals(test::read_file(glb));
        const std::vector<glm::vec3> o = obj_normals(test::read_file(obj));
        // 6 faces x 4 corners, in both files.
        ASSERT_EQ(g.size(), 24u);
        ASSERT_EQ(o.size(), 24u);
        for (std::size_t i = 0; i < 24; ++i) {
            EXPECT_EQ(corner_like(g[i]), soft) << i;
            EXPECT_EQ(axis_like(g[i]), !soft) << i;
            EXPECT_EQ(corner_like(o[i]), soft) << i;
            EXPECT_EQ(axis_like(o[i]), !soft) << i;
        }
    }
    std::filesystem::remove_all(dir);
}
