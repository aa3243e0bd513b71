// Limits and confinement (issue 6): the interpreter's limits (evaluation
// steps, string length, array size, depth on the derivation thread's stack),
// asset limits (file size, vertices), input file size, OBJ coordinates that
// are not numbers, and the files an asset names (OBJ mtllib and map_Kd, glTF
// buffers and images), which are read only from under the allowed folders.
#include "assets/assets.hpp"
#include "test_support.hpp"
#include "interp/derive.hpp"
#include "proclod/io.hpp"
#include "core/files.hpp"
#include "grammar/parser.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

using namespace proclod;
namespace fs = std::filesystem;

namespace {

using Result = test::Derived;

Result run(const std::string& src, DeriveOptions opt = {}, const std::string& path = "limits.cga") {
    return test::derive_text(src, {rectangle_lot(10, 10)}, opt, path);
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// A scratch tree: <tmp>/proclod_limits_<name>_<pid>/{root/assets, outside}.
class ConfinedSideFiles : public ::testing::Test {
protected:
    void SetUp() override {
        base_ = fs::temp_directory_path() /
                ("proclod_limits_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
                 "_" + std::to_string(::getpid()));
        fs::remove_all(base_);
        fs::create_directories(base_ / "root" / "assets");
        fs::create_directories(base_ / "outside");
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(base_, ec);
    }
    std::string write(const std::string& rel, const std::string& text) {
        const fs::path p = base_ / rel;
        fs::create_directories(p.parent_path());
        std::ofstream(p, std::ios::binary) << text;
        return p.string();
    }
    std::string root() const { return (base_ / "root").string(); }
    AssetReadOptions options() const {
        AssetReadOptions o;
        o.allowed_roots = {root()};
        return o;
    }
    fs::path base_;
};

const char* kTriangle = "v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\n";

}  // namespace

// ---------------------------------------------------------------- interpreter

TEST(InterpreterLimits, EvaluationStepsStopARunawayFunction) {
    DeriveOptions o;
    o.limits.max_eval_steps = 5000;
    // 2^60 calls without the limit.
    const Result r = run("f(n) = case n > 0 : f(n - 1) + f(n - 1) else : 1\nLot --> t(0, f(60), 0) X\n", o);
    EXPECT_EQ(r.errors, 1) << r.messages;
    EXPECT_TRUE(contains(r.messages, "limits.cga:1:")) << r.messages;
    EXPECT_TRUE(contains(r.messages, "expression evaluation limit of 5000 steps reached for this lot")) << r.messages;
    EXPECT_TRUE(contains(r.messages, "--max-eval-steps")) << r.messages;
    EXPECT_TRUE(r.model.leaves.empty());
}

TEST(InterpreterLimits, DefaultStepLimitLeavesOrdinaryRulesAlone) {
    const Result r = run("f(n) = case n > 0 : f(n - 1) + 1 else : 0\nLot --> t(0, f(300), 0) X\n");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(r.model.leaves.size(), 1u);
}

TEST(InterpreterLimits, StringLengthIsBounded) {
    DeriveOptions o;
    o.limits.max_string_length = 1000;
    const Result r = run("f(n) = case n > 0 : f(n - 1) + f(n - 1) else : \"ab\"\nLot --> t(0, len(f(30)), 0) X\n", o);
    EXPECT_EQ(r.errors, 1) << r.messages;
    EXPECT_TRUE(contains(r.messages, "string of 1024 bytes exceeds the string length limit of 1000")) << r.messages;
    EXPECT_TRUE(contains(r.messages, "--max-string-length")) << r.messages;

    // Strings that fit pass; replace() and listAdd() are bounded too.
    o.limits.max_string_length = 64;
    EXPECT_EQ(run("Lot --> t(0, len(\"abc\" + \"def\"), 0) X\n", o).errors, 0);
    const Result rep = run("Lot --> t(0, len(replace(\"aaaaaaaa\", \"a\", \"0123456789\")), 0) X\n", o);
    EXPECT_EQ(rep.errors, 1) << rep.messages;
    EXPECT_TRUE(contains(rep.messages, "limits.cga:1:18")) << rep.messages;
    const Result add = run("Lot --> t(0, len(listAdd(\"" + std::string(60, 'x') + "\", \"yyyy\")), 0) X\n", o);
    EXPECT_EQ(add.errors, 1) << add.messages;
}

TEST(InterpreterLimits, ArraySizeIsBounded) {
    DeriveOptions o;
    o.limits.max_array_size = 3;
    const Result r = run("Lot -->\n\tt(0, size([1, 2, 3, 4]), 0) X\n", o);
    EXPECT_EQ(r.errors, 1) << r.messages;
    EXPECT_TRUE(contains(r.messages, "limits.cga:2:12: error: array of 4 elements exceeds the array size limit of 3"))
        << r.messages;
    EXPECT_EQ(run("Lot --> t(0, size([1, 2, 3]), 0) X\n", o).errors, 0);
}

// The derivation runs on a thread whose stack is sized for max_depth: the
// recursive interpreter reaches the highest depth the CLI accepts.
TEST(InterpreterLimits, HighestDepthLimitIsReachedWithoutOverflow) {
    DeriveOptions o;
    o.limits.max_depth = 100000;
    const Result r = run("Lot --> Lot\n", o);
    EXPECT_EQ(r.errors, 1) << r.messages;
    EXPECT_TRUE(contains(r.messages, "derivation depth limit of 100000 reached in rule 'Lot'")) << r.messages;
}

// Function calls nest at most 400 deep, but each may nest its body's 1000
// evaluations: more than the thread's stack holds. The interpreter's stack
// check stops the lot instead of overflowing it.
TEST(InterpreterLimits, DeepFunctionRecursionStopsBeforeTheStackOverflows) {
    std::string body = "f(n - 1)";
    for (int i = 0; i < 1000; ++i) body += " + 1";
    const Result r = run("f(n) = case n > 0 : " + body + " else : 0\nLot --> t(0, f(399), 0) X\n");
    EXPECT_EQ(r.errors, 1) << r.messages;
    EXPECT_TRUE(contains(r.messages, "limits.cga:1:")) << r.messages;
    EXPECT_TRUE(contains(r.messages, "error: expression evaluation nested too deeply for the ")) << r.messages;
    EXPECT_TRUE(contains(r.messages, " MiB stack of the derivation thread")) << r.messages;
    EXPECT_TRUE(r.model.leaves.empty());
}

TEST(InterpreterLimits, SeveralLotsOnSeveralThreadsStillDerive) {
    Diagnostics d;
    auto p = build_program(parse_source("Lot --> extrude(3) X\n", "t.cga", d), d);
    std::vector<Lot> lots;
    for (int i = 0; i < 9; ++i) lots.push_back(rectangle_lot(5 + i, 5));
    DeriveOptions o;
    o.threads = 3;
    const Model m = derive(*p, lots, o, d);
    EXPECT_EQ(d.error_count(), 0);
    EXPECT_EQ(m.leaves.size(), 9u);
}

// ---------------------------------------------------------------- input files

TEST(InputLimits, LotFileLargerThanTheLimitIsAnError) {
    const fs::path file = fs::temp_directory_path() / ("proclod_limits_lots_" + std::to_string(::getpid()) + ".geojson");
    std::ofstream(file) << R"({"type": "Polygon", "coordinates": [[[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]]]})";
    Limits small;
    small.max_input_bytes = 20;
    Diagnostics d;
    EXPECT_TRUE(read_lots(file.string(), d, nullptr, small).empty());
    ASSERT_EQ(d.error_count(), 1);
    EXPECT_TRUE(contains(d.all()[0].str(), "more than the input size limit of 20 bytes (raise it with --max-input-bytes)"))
        << d.all()[0].str();
    Diagnostics ok;
    EXPECT_EQ(read_lots(file.string(), ok).size(), 1u);
    fs::remove(file);

    std::string text, why;
    EXPECT_FALSE(read_input_file(fs::temp_directory_path().string(), text, why));
    EXPECT_EQ(why, "is a directory, not a regular file");
}

// ---------------------------------------------------------------- OBJ numbers and limits

TEST_F(ConfinedSideFiles, ObjCoordinatesThatAreNotNumbersNameTheirLine) {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"v 0 0 0\nv one 0 0\nv 1 1 0\nf 1 2 3\n", "vertex coordinate 'one' is not a number (at "},
        {"v 0 0 0\nv 1 nan 0\nv 1 1 0\nf 1 2 3\n", "vertex coordinates are not finite numbers ('nan' at "},
        {"v 0 0 0\nv 1 0 -inf\nv 1 1 0\nf 1 2 3\n", "vertex coordinates are not finite numbers ('-inf' at "},
        {"v 0 0 0\nv 1e39 0 0\nv 1 1 0\nf 1 2 3\n",
         "vertex coordinates are not finite numbers ('1e39' is beyond the range of a float, at "},
        {"v 0 0 0\nv 1 0\nv 1 1 0\nf 1 2 3\n", "vertex has 2 of its 3 coordinates (at "},
        {"v 0 0 0\nvn 0 0 x1\nv 1 1 0\nf 1 2 3\n", "vertex coordinate 'x1' is not a number (at "},
        {"v 0 0 0\r\nvt 0.5 0x3\r\nv 1 1 0\r\nf 1 2 3\r\n", "vertex coordinate '0x3' is not a number (at "},
    };
    const std::vector<std::string> where = {":2:3)", ":2:5)", ":2:7)", ":2:3)", ":2)", ":2:8)", ":2:8)"};
    for (std::size_t k = 0; k < cases.size(); ++k) {
        SCOPED_TRACE(cases[k].first);
        const std::string file = write("root/assets/bad" + std::to_string(k) + ".obj", cases[k].first);
        TriMesh m;
        std::vector<AssetPart> parts;
        AssetError e;
        EXPECT_FALSE(load_obj(file, m, parts, e, options()));
        EXPECT_TRUE(contains(e.message, cases[k].second)) << e.message;
        EXPECT_TRUE(contains(e.message, file + where[k])) << e.message;
        EXPECT_FALSE(e.refused);
    }
    // Numbers in every form tinyobjloader reads are fine, and so is a comment.
    const std::string good = write("root/assets/good.obj", "v +1 -2. .5\nv 1e2 1E-2 -0\nv 3 4 5 # c\nvt 1\nf 1 2 3\n");
    TriMesh m;
    std::vector<AssetPart> parts;
    AssetError e;
    EXPECT_TRUE(load_obj(good, m, parts, e, options())) << e.message;
    EXPECT_EQ(m.positions.size(), 3u);
}

TEST_F(ConfinedSideFiles, ObjVertexAndSizeLimitsAreRefusals) {
    const std::string file = write("root/assets/t.obj", std::string(kTriangle) + "v 2 2 0\nf 1 2 3\n");
    TriMesh m;
    std::vector<AssetPart> parts;
    AssetError e;
    AssetReadOptions o = options();
    o.max_vertices = 3;
    EXPECT_FALSE(load_obj(file, m, parts, e, o));
    EXPECT_TRUE(e.refused);
    EXPECT_TRUE(contains(e.message, "more than 3 vertices (at " + file + ":7; the asset vertex limit")) << e.message;
    o = options();
    o.max_bytes = 10;
    EXPECT_FALSE(load_obj(file, m, parts, e, o));
    EXPECT_TRUE(e.refused);
    EXPECT_TRUE(contains(e.message, "more than the asset size limit of 10 bytes (raise it with --max-asset-bytes)"))
        << e.message;
    EXPECT_TRUE(load_obj(file, m, parts, e, options())) << e.message;
}

TEST_F(ConfinedSideFiles, AssetLimitsInADerivationAreErrorsAtTheInsert) {
    write("root/assets/t.obj", std::string(kTriangle) + "f 1 2 3\n");
    const std::string rules = write("root/r.cga", "Lot -->\n\ti(\"assets/t.obj\")\n");
    Diagnostics d;
    auto p = load_program(rules, d);
    ASSERT_TRUE(p);
    DeriveOptions o;
    o.limits.max_asset_vertices = 2;
    derive(*p, {rectangle_lot(5, 5)}, o, d);
    ASSERT_EQ(d.error_count(), 1);
    EXPECT_TRUE(contains(d.all()[0].str(), "r.cga:2:2: error: asset 'assets/t.obj' cannot be read: more than 2 vertices"))
        << d.all()[0].str();

    Diagnostics d2;
    o = {};
    o.limits.max_asset_bytes = 16;
    derive(*p, {rectangle_lot(5, 5)}, o, d2);
    ASSERT_EQ(d2.error_count(), 1);
    const std::string size = std::to_string(fs::file_size(base_ / "root" / "assets" / "t.obj"));
    EXPECT_TRUE(contains(d2.all()[0].str(), "asset 'assets/t.obj' is " + size +
                                                " bytes, more than the asset size limit of 16 bytes"))
        << d2.all()[0].str();
}

// ---------------------------------------------------------------- confinement

TEST_F(ConfinedSideFiles, MaterialLibraryOutsideTheRootsIsRefused) {
    write("outside/x.mtl", "newmtl m\nKd 1 0 0\n");
    const std::string file = write("root/assets/a.obj", "mtllib ../../outside/x.mtl\n" + std::string(kTriangle) +
                                                            "usemtl m\nf 1 2 3\n");
    TriMesh m;
    std::vector<AssetPart> parts;
    AssetError e;
    EXPECT_FALSE(load_obj(file, m, parts, e, options()));
    EXPECT_TRUE(e.refused);
    EXPECT_TRUE(contains(e.message, "its material library '../../outside/x.mtl' is outside the folders")) << e.message;

    // Absolute, and through a symbolic link inside the root: refused too.
    const std::string abs = write("root/assets/b.obj", "mtllib " + (base_ / "outside" / "x.mtl").string() + "\n" +
                                                           kTriangle + "f 1 2 3\n");
    EXPECT_FALSE(load_obj(abs, m, parts, e, options()));
    EXPECT_TRUE(e.refused) << e.message;
    fs::create_symlink(base_ / "outside" / "x.mtl", base_ / "root" / "assets" / "link.mtl");
    const std::string link = write("root/assets/c.obj", "mtllib link.mtl\n" + std::string(kTriangle) + "f 1 2 3\n");
    EXPECT_FALSE(load_obj(link, m, parts, e, options()));
    EXPECT_TRUE(e.refused) << e.message;

    // Without allowed folders, the asset's own folder is the root.
    write("root/y.mtl", "newmtl m\nKd 1 0 0\n");
    const std::string up = write("root/assets/d.obj", "mtllib ../y.mtl\n" + std::string(kTriangle) + "f 1 2 3\n");
    EXPECT_FALSE(load_obj(up, m, parts, e, AssetReadOptions{}));
    EXPECT_TRUE(e.refused) << e.message;
    EXPECT_TRUE(load_obj(up, m, parts, e, options())) << e.message;  // under root/
}

TEST_F(ConfinedSideFiles, MaterialLibraryInsideTheRootsIsRead) {
    write("root/mtl/x.mtl", "newmtl m\nKd 1 0 0\nmap_Kd ../assets/t.png\n");
    write("root/assets/t.png", "png");
    const std::string file = write("root/assets/a.obj", "mtllib ../mtl/x.mtl\n" + std::string(kTriangle) +
                                                            "usemtl m\nf 1/1 2/2 3/3\n");
    TriMesh m;
    std::vector<AssetPart> parts;
    AssetError e;
    ASSERT_TRUE(load_obj(file, m, parts, e, options())) << e.message;
    ASSERT_EQ(parts.size(), 1u);
    EXPECT_TRUE(parts[0].has_material);
    EXPECT_EQ(parts[0].material.color.r, 1.0f);
    EXPECT_EQ(parts[0].material.texture, "../assets/t.png");
}

TEST_F(ConfinedSideFiles, TextureOutsideTheRootsIsRefused) {
    write("outside/secret.png", "png");
    write("root/assets/a.mtl", "newmtl m\nmap_Kd ../../outside/secret.png\n");
    const std::string file = write("root/assets/a.obj", "mtllib a.mtl\n" + std::string(kTriangle) +
                                                            "usemtl m\nf 1/1 2/2 3/3\n");
    TriMesh m;
    std::vector<AssetPart> parts;
    AssetError e;
    EXPECT_FALSE(load_obj(file, m, parts, e, options()));
    EXPECT_TRUE(e.refused);
    EXPECT_TRUE(contains(e.message, "its texture '../../outside/secret.png' is outside the folders")) << e.message;
    EXPECT_TRUE(parts.empty());
    write("root/assets/b.mtl", "newmtl m\nmap_Kd " + (base_ / "outside" / "secret.png").string() + "\n");
    const std::string abs = write("root/assets/b.obj", "mtllib b.mtl\n" + std::string(kTriangle) +
                                                           "usemtl m\nf 1/1 2/2 3/3\n");
    EXPECT_FALSE(load_obj(abs, m, parts, e, options()));
    EXPECT_TRUE(e.refused) << e.message;
}

namespace {

// A one-triangle glTF whose buffer is `buffer_uri` and, when given, whose
// material's base colour image is `image_uri`.
std::string triangle_gltf(const std::string& buffer_uri, const std::string& image_uri = {}) {
    nlohmann::json doc = nlohmann::json::parse(R"({
      "asset": {"version": "2.0"},
      "scenes": [{"nodes": [0]}],
      "nodes": [{"mesh": 0}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}}]}],
      "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
        {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"}
      ],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 24}],
      "buffers": [{"byteLength": 60}]
    })");
    doc["buffers"][0]["uri"] = buffer_uri;
    if (!image_uri.empty()) {
        doc["meshes"][0]["primitives"][0]["material"] = 0;
        doc["materials"] = nlohmann::json::parse(R"([{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}])");
        doc["textures"] = nlohmann::json::parse(R"([{"source": 0}])");
        doc["images"] = nlohmann::json::array({nlohmann::json{{"uri", image_uri}}});
    }
    return doc.dump();
}

std::string triangle_buffer() {
    const float data[15] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 1, 0, 1, 1};
    return std::string(reinterpret_cast<const char*>(data), sizeof data);
}

}  // namespace

TEST_F(ConfinedSideFiles, GltfBufferOutsideTheRootsIsRefused) {
    write("outside/tri.bin", triangle_buffer());
    write("root/assets/tri.bin", triangle_buffer());
    TriMesh m;
    std::vector<AssetPart> parts;
    AssetError e;
    const std::string inside = write("root/assets/in.gltf", triangle_gltf("tri.bin"));
    EXPECT_TRUE(load_gltf_asset(inside, m, parts, e, options())) << e.message;
    EXPECT_EQ(m.positions.size(), 3u);

    const std::string outside = write("root/assets/out.gltf", triangle_gltf("../../outside/tri.bin"));
    EXPECT_FALSE(load_gltf_asset(outside, m, parts, e, options()));
    EXPECT_TRUE(e.refused);
    EXPECT_TRUE(contains(e.message, "outside/tri.bin' is outside the folders assets may be read from")) << e.message;

    // read_gltf (a model named on the command line) keeps to the file's folder.
    const std::string model = write("root/model.gltf", triangle_gltf("../outside/tri.bin"));
    Diagnostics d;
    Model out;
    EXPECT_FALSE(read_gltf(model, out, d));
    ASSERT_GE(d.error_count(), 1);
    EXPECT_TRUE(contains(d.all()[0].message, "is outside the folders")) << d.all()[0].message;

    // A buffer larger than the asset size limit (the .gltf itself fits): refused as well.
    write("root/assets/huge.bin", triangle_buffer() + std::string(20000, '\0'));
    const std::string big = write("root/assets/big.gltf", triangle_gltf("huge.bin"));
    AssetReadOptions small = options();
    small.max_bytes = 10000;
    ASSERT_LT(fs::file_size(big), small.max_bytes);
    EXPECT_FALSE(load_gltf_asset(big, m, parts, e, small));
    EXPECT_TRUE(e.refused) << e.message;
    EXPECT_TRUE(contains(e.message, "huge.bin' is 20060 bytes, more than the asset size limit of 10000 bytes"))
        << e.message;
}

TEST_F(ConfinedSideFiles, GltfImageOutsideTheRootsIsRefused) {
    write("root/assets/tri.bin", triangle_buffer());
    write("outside/secret.png", "png");
    write("root/assets/ok.png", "png");
    TriMesh m;
    std::vector<AssetPart> parts;
    AssetError e;
    const std::string inside = write("root/assets/in.gltf", triangle_gltf("tri.bin", "ok.png"));
    ASSERT_TRUE(load_gltf_asset(inside, m, parts, e, options())) << e.message;
    ASSERT_EQ(parts.size(), 1u);
    EXPECT_EQ(parts[0].material.texture_file, (base_ / "root" / "assets" / "ok.png").string());

    for (const std::string uri : {"../../outside/secret.png", "../../outside/missing.png"}) {
        SCOPED_TRACE(uri);
        const std::string file = write("root/assets/img.gltf", triangle_gltf("tri.bin", uri));
        EXPECT_FALSE(load_gltf_asset(file, m, parts, e, options()));
        EXPECT_TRUE(e.refused);
        EXPECT_TRUE(contains(e.message, "is outside the folders assets may be read from")) << e.message;
    }
}

TEST_F(ConfinedSideFiles, GltfVertexLimit) {
    write("root/assets/tri.bin", triangle_buffer());
    const std::string file = write("root/assets/in.gltf", triangle_gltf("tri.bin"));
    TriMesh m;
    std::vector<AssetPart> parts;
    AssetError e;
    AssetReadOptions o = options();
    o.max_vertices = 2;
    EXPECT_FALSE(load_gltf_asset(file, m, parts, e, o));
    EXPECT_TRUE(e.refused);
    EXPECT_TRUE(contains(e.message, "the flattened scene has 3 vertices, more than 2")) << e.message;
}
