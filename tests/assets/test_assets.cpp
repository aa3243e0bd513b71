// Checks the example house's committed assets (examples/house/assets/*.obj): they load
// with tinyobjloader, are detailed enough, have unit normals that agree with the
// triangles' winding, are closed surfaces, sit with their bounding-box minimum at the
// origin, have the proportions house.cga relies on, and are exactly what
// tools/gen_assets writes (when the build tells us where that binary is).

#include <gtest/gtest.h>
#include <tiny_obj_loader.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;

const fs::path kAssetDir = fs::path(PROCLOD_SOURCE_DIR) / "examples" / "house" / "assets";

struct Expected {
    const char* file;
    std::size_t min_triangles;
};

// Lower bounds by design: every asset is several hundred triangles of real detail.
const Expected kAssets[] = {
    {"window.obj", 400},  {"window_frame.obj", 300}, {"door.obj", 600},
    {"balcony.obj", 1000}, {"cornice.obj", 300},     {"chimney.obj", 300},
};

struct Mesh {
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
};

// Loads without triangulation, so a face that is not a triangle stays visible.
Mesh load(const std::string& file)
{
    tinyobj::ObjReaderConfig config;
    config.triangulate = false;
    config.mtl_search_path = kAssetDir.string();
    tinyobj::ObjReader reader;
    const bool ok = reader.ParseFromFile((kAssetDir / file).string(), config);
    EXPECT_TRUE(ok) << file << ": " << reader.Error();
    EXPECT_EQ(reader.Warning(), "") << file;
    return {reader.GetAttrib(), reader.GetShapes(), reader.GetMaterials()};
}

using Vec = std::array<double, 3>;

Vec position(const Mesh& m, int index)
{
    return {m.attrib.vertices[3 * index], m.attrib.vertices[3 * index + 1], m.attrib.vertices[3 * index + 2]};
}

Vec normal(const Mesh& m, int index)
{
    return {m.attrib.normals[3 * index], m.attrib.normals[3 * index + 1], m.attrib.normals[3 * index + 2]};
}

Vec sub(Vec a, Vec b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec cross(Vec a, Vec b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
double dot(Vec a, Vec b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

std::size_t triangle_count(const Mesh& m)
{
    std::size_t n = 0;
    for (const auto& s : m.shapes) n += s.mesh.num_face_vertices.size();
    return n;
}

struct Box {
    Vec lo{1e30, 1e30, 1e30};
    Vec hi{-1e30, -1e30, -1e30};
    double size(int axis) const { return hi[axis] - lo[axis]; }
};

Box bounds(const Mesh& m)
{
    Box b;
    for (std::size_t i = 0; i < m.attrib.vertices.size() / 3; ++i) {
        const Vec p = position(m, int(i));
        for (int k = 0; k < 3; ++k) {
            b.lo[k] = std::min(b.lo[k], p[k]);
            b.hi[k] = std::max(b.hi[k], p[k]);
        }
    }
    return b;
}

std::string read_bytes(const fs::path& path)
{
    std::ifstream f(path, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

TEST(Assets, LoadAsTrianglesWithMaterialsNormalsAndUVs)
{
    const std::set<std::string> known{"glass", "wood", "paint", "stone", "metal", "brick", "terracotta"};
    for (const Expected& e : kAssets) {
        SCOPED_TRACE(e.file);
        const Mesh m = load(e.file);
        EXPECT_GE(m.shapes.size(), 2u) << "one group per part";
        for (const auto& mat : m.materials) EXPECT_TRUE(known.count(mat.name)) << mat.name;
        for (const auto& s : m.shapes) {
            for (unsigned char n : s.mesh.num_face_vertices) ASSERT_EQ(n, 3);
            for (int id : s.mesh.material_ids) ASSERT_GE(id, 0) << s.name << " has a face without usemtl";
            for (const auto& i : s.mesh.indices) {
                ASSERT_GE(i.normal_index, 0) << s.name;
                ASSERT_GE(i.texcoord_index, 0) << s.name;
            }
        }
        EXPECT_LT(fs::file_size(kAssetDir / e.file), 300u * 1024u);
    }
}

TEST(Assets, HaveTheirMinimumTriangleCounts)
{
    for (const Expected& e : kAssets) {
        const Mesh m = load(e.file);
        EXPECT_GE(triangle_count(m), e.min_triangles) << e.file;
        EXPECT_LE(triangle_count(m), 2500u) << e.file << ": an example asset should stay light";
    }
}

TEST(Assets, NormalsAreUnitLength)
{
    for (const Expected& e : kAssets) {
        const Mesh m = load(e.file);
        ASSERT_GT(m.attrib.normals.size(), 0u) << e.file;
        for (std::size_t i = 0; i < m.attrib.normals.size() / 3; ++i) {
            const Vec n = normal(m, int(i));
            ASSERT_NEAR(std::sqrt(dot(n, n)), 1.0, 1e-4) << e.file << " vn " << i + 1;
        }
    }
}

// Counter-clockwise seen from outside: the geometric normal of every triangle points to
// the same side as its vertex normals, and no triangle is degenerate.
TEST(Assets, WindingAgreesWithVertexNormals)
{
    for (const Expected& e : kAssets) {
        const Mesh m = load(e.file);
        for (const auto& s : m.shapes) {
            for (std::size_t f = 0; f < s.mesh.num_face_vertices.size(); ++f) {
                const auto& i = s.mesh.indices;
                const Vec a = position(m, i[3 * f].vertex_index), b = position(m, i[3 * f + 1].vertex_index);
                const Vec c = position(m, i[3 * f + 2].vertex_index);
                const Vec g = cross(sub(b, a), sub(c, a));
                Vec n{0, 0, 0};
                for (int k = 0; k < 3; ++k) {
                    const Vec nk = normal(m, i[3 * f + k].normal_index);
                    for (int d = 0; d < 3; ++d) n[d] += nk[d];
                }
                ASSERT_GT(std::sqrt(dot(g, g)), 1e-9) << e.file << " " << s.name << " face " << f << " is degenerate";
                ASSERT_GT(dot(g, n), 0.0) << e.file << " " << s.name << " face " << f << " is wound inward";
            }
        }
    }
}

// Every part is a closed surface: each directed edge (by position index) is matched by
// as many edges running the other way. Open seams would tear when the LoD simplifier
// locks borders; inward-facing patches would break the pairing too.
TEST(Assets, EveryPartIsClosed)
{
    for (const Expected& e : kAssets) {
        const Mesh m = load(e.file);
        for (const auto& s : m.shapes) {
            std::map<std::pair<int, int>, int> edges;
            const auto& i = s.mesh.indices;
            for (std::size_t f = 0; f < s.mesh.num_face_vertices.size(); ++f)
                for (int k = 0; k < 3; ++k) ++edges[{i[3 * f + k].vertex_index, i[3 * f + (k + 1) % 3].vertex_index}];
            std::size_t unpaired = 0;
            for (const auto& [edge, n] : edges) {
                const auto back = edges.find({edge.second, edge.first});
                if (back == edges.end() || back->second != n) ++unpaired;
            }
            EXPECT_EQ(unpaired, 0u) << e.file << " group " << s.name;
        }
    }
}

TEST(Assets, BoundingBoxMinimumIsTheOrigin)
{
    for (const Expected& e : kAssets) {
        const Box b = bounds(load(e.file));
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(b.lo[k], 0.0, 1e-4) << e.file << " axis " << k;
            EXPECT_GT(b.size(k), 0.2) << e.file << " axis " << k;
        }
    }
}

// house.cga fits each asset to a scope of its real size (its constants bay_w, door_h,
// ...), and window.obj and window_frame.obj to one bay: the same width and depth, the
// sash unit filling the lower 1.90 of the frame's 2.10 m (split ~1.9 | ~0.2).
TEST(Assets, SizesAreTheOnesTheRulesAssume)
{
    const Box w = bounds(load("window.obj"));
    const Box f = bounds(load("window_frame.obj"));
    EXPECT_NEAR(w.size(0), 1.30, 1e-4);
    EXPECT_NEAR(f.size(0), 1.30, 1e-4);
    EXPECT_NEAR(w.size(1), 1.90, 1e-4);
    EXPECT_NEAR(f.size(1), 2.10, 1e-4);
    EXPECT_NEAR(w.size(2), 0.30, 1e-4);
    EXPECT_NEAR(f.size(2), 0.30, 1e-4);
    const Box d = bounds(load("door.obj"));
    EXPECT_NEAR(d.size(0), 2.00, 1e-4);
    EXPECT_NEAR(d.size(1), 3.68, 1e-4);
    EXPECT_NEAR(d.size(2), 0.95, 1e-4);
    const Box b = bounds(load("balcony.obj"));
    EXPECT_NEAR(b.size(0), 1.80, 1e-4);
    EXPECT_NEAR(b.size(1), 1.26, 1e-4);
    EXPECT_NEAR(b.size(2), 0.70, 1e-4);
    const Box c = bounds(load("chimney.obj"));
    EXPECT_NEAR(c.size(0), 0.90, 1e-4);
    EXPECT_NEAR(c.size(1), 1.975, 1e-4);
    EXPECT_NEAR(c.size(2), 0.55, 1e-4);
    EXPECT_NEAR(bounds(load("cornice.obj")).size(2), 0.45, 1e-4);
}

TEST(Assets, HouseRulesReferenceOnlyShippedAssets)
{
    const fs::path rules = fs::path(PROCLOD_SOURCE_DIR) / "examples" / "house" / "house.cga";
    const std::string text = read_bytes(rules);
    ASSERT_FALSE(text.empty()) << rules;
    // Every string literal that names an asset: "assets/....obj".
    std::set<std::string> used;
    for (std::size_t at = text.find("\"assets/"); at != std::string::npos; at = text.find("\"assets/", at + 1)) {
        const std::size_t end = text.find('"', at + 1);
        ASSERT_NE(end, std::string::npos);
        used.insert(text.substr(at + 1, end - at - 1));
    }
    for (const char* must : {"assets/window.obj", "assets/window_frame.obj", "assets/door.obj", "assets/balcony.obj"})
        EXPECT_TRUE(used.count(must)) << must;
    for (const std::string& u : used) EXPECT_TRUE(fs::exists(rules.parent_path() / u)) << u;
}

#ifdef PROCLOD_GEN_ASSETS
// The committed files are the generator's output, byte for byte.
TEST(Assets, AreExactlyWhatGenAssetsWrites)
{
    const fs::path out = fs::path(testing::TempDir()) / ("proclod_gen_assets_" + std::to_string(::getpid()));
    fs::remove_all(out);
    const std::string command = std::string("\"") + PROCLOD_GEN_ASSETS + "\" \"" + out.string() + "\" > /dev/null";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;

    std::set<std::string> committed, generated;
    for (const auto& entry : fs::directory_iterator(kAssetDir)) committed.insert(entry.path().filename().string());
    for (const auto& entry : fs::directory_iterator(out)) generated.insert(entry.path().filename().string());
    EXPECT_EQ(committed, generated);
    for (const std::string& name : generated)
        EXPECT_TRUE(read_bytes(kAssetDir / name) == read_bytes(out / name)) << name << " differs from the generator's output";
    fs::remove_all(out);
}
#endif

}  // namespace
