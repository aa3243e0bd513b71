// What user numbers and paths may do to a derivation: numbers that become
// integers (positions, indices, counts) are judged before the conversion;
// a shape whose numbers a model cannot hold is an error at the operation
// that made it; every file function is confined like i(); the model size
// budget stops a runaway rule.
#include "interp/numbers.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <unistd.h>

using namespace proclod;
namespace fs = std::filesystem;

namespace {

test::Derived run(const std::string& src, DeriveOptions opt = {}) {
    return test::derive_text(src, {rectangle_lot(10, 8)}, opt, "hardening.cga");
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

TEST(UserNumbers, ToIntegerClampsAndRefusesNaN) {
    using interp::to_integer;
    EXPECT_FALSE(to_integer(kNaN, 0, 10));
    EXPECT_EQ(to_integer(1e300, 0, 10), 10);
    EXPECT_EQ(to_integer(kInf, -5, 5), 5);
    EXPECT_EQ(to_integer(-kInf, -5, 5), -5);
    EXPECT_EQ(to_integer(-2.7, -5, 5), -2);  // toward zero
    EXPECT_EQ(to_integer(3.9, -5, 5), 3);
    const auto big = std::numeric_limits<std::int64_t>::max();
    EXPECT_EQ(to_integer(9.3e18, 0, big), big);
    EXPECT_EQ(to_integer(-9.3e18, std::numeric_limits<std::int64_t>::min(), 0), std::numeric_limits<std::int64_t>::min());
}

TEST(UserNumbers, ToIndexIsInRangeOrNothing) {
    using interp::to_index;
    EXPECT_EQ(to_index(0.0, 3), 0u);
    EXPECT_EQ(to_index(2.9, 3), 2u);
    EXPECT_FALSE(to_index(3.0, 3));
    EXPECT_FALSE(to_index(-0.5, 3));
    EXPECT_FALSE(to_index(kNaN, 3));
    EXPECT_FALSE(to_index(1e300, 3));
    EXPECT_FALSE(to_index(kInf, 3));
    EXPECT_FALSE(to_index(0.0, 0));
    EXPECT_EQ(to_index(1e19, std::numeric_limits<std::size_t>::max()), std::size_t(1e19));
}

// The values the functions give for huge, infinite and NaN positions: the
// rule extrudes by the number of checks that hold, so each is observable.
TEST(UserNumbers, StringAndListFunctionsTakeAnyNumber) {
    const auto r = run(
        "attr s = \"a;b;c;\"\n"
        "ok(x) = case x : 1 else : 0\n"
        "Lot --> extrude(ok(find(\"abcb\", \"b\", 1e300) == -1) + ok(find(\"abcb\", \"b\", 1) == 3) +\n"
        "                ok(find(\"abc\", \"b\", 0/0) == -1) + ok(substring(\"abc\", 0/0, 3) == \"\") +\n"
        "                ok(substring(\"abc\", -1e300, 1e300) == \"abc\") + ok(substring(\"abc\", 1, 1/0) == \"bc\") +\n"
        "                ok(listItem(s, 1e300) == \"\") + ok(listItem(s, 0/0) == \"\") + ok(listItem(s, 2.5) == \"c\") +\n"
        "                ok(size([1, 2, 3][-1e300 : 1e300]) == 3) + ok(size([1, 2, 3][0/0 : 2]) == 0) +\n"
        "                ok(size([1, 2, 3][1 : 1e19]) == 2))\n");
    EXPECT_EQ(r.errors, 0) << r.messages;
    ASSERT_FALSE(r.model.meshes.empty());
    EXPECT_NEAR(r.model.bounds().size().y, 12.0, 1e-6) << "checks that failed: " << 12.0 - r.model.bounds().size().y;
}

TEST(UserNumbers, HugeOrNaNArrayIndexIsAnErrorAtTheIndex) {
    for (const char* index : {"1e300", "0/0", "-1", "1/0", "3"}) {
        const auto r = run(std::string("Lot --> extrude([1, 2, 3][") + index + "])\n");
        EXPECT_EQ(r.errors, 1) << index << "\n" << r.messages;
        EXPECT_TRUE(contains(r.messages, "hardening.cga:1:26: error: array index")) << r.messages;
        EXPECT_TRUE(contains(r.messages, "is out of range (size 3)")) << r.messages;
    }
}

TEST(UserNumbers, SegmentFaceAndEdgeIndicesTakeAnyNumber) {
    // Huge counts clamp (3..1024 segments, with a warning), indices wrap; NaN is an error at the argument.
    auto r = run("Lot --> primitiveCylinder(1e300) A\n");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_TRUE(contains(r.messages, "argument 1 of 'primitiveCylinder' is 1e+300; it is taken as 1024")) << r.messages;
    r = run("Lot --> primitiveCone(0/0) A\n");
    EXPECT_TRUE(contains(r.messages, "hardening.cga:1:24: error: argument 1 of 'primitiveCone' (a count) is not a number"))
        << r.messages;
    r = run("Lot --> extrude(2) alignScopeToGeometry(yUp, 1e300, 1e300) A\n");
    EXPECT_EQ(r.errors, 0) << r.messages;
    r = run("Lot --> extrude(2) alignScopeToGeometry(yUp, 0/0, 0) A\n");
    EXPECT_TRUE(contains(r.messages, "alignScopeToGeometry face index is not a number")) << r.messages;
    r = run("Lot --> roofShed(20, 1e300) A\nB --> roofShed(20, -1e300) A\n");
    EXPECT_EQ(r.errors, 0) << r.messages;
    r = run("Lot --> roofShed(20, 0/0) A\n");
    EXPECT_TRUE(contains(r.messages, "roofShed edge index is not a number")) << r.messages;
}

TEST(UserNumbers, ColourValuesThatAreNotNumbersAreErrors) {
    auto r = run("Lot --> color(0/0, 0, 0) A\n");
    EXPECT_TRUE(contains(r.messages, "hardening.cga:1:9: error: color component is not a finite number")) << r.messages;
    r = run("Lot --> set(material.opacity, 0/0) A\n");
    EXPECT_TRUE(contains(r.messages, "material.opacity is not a finite number")) << r.messages;
    r = run("Lot --> color(2, -1, 0.5) A\n");
    EXPECT_EQ(r.errors, 0) << r.messages;
    for (const Material& m : r.model.materials)
        for (int k = 0; k < 4; ++k) EXPECT_TRUE(std::isfinite(m.color[k]));
}

// ---- non-finite geometry ----------------------------------------------------------

TEST(NonFiniteGeometry, IsAnErrorAtTheOperationThatMadeIt) {
    struct Case {
        const char* rule;
        const char* where;
        const char* what;
    };
    const Case cases[] = {
        {"Lot --> extrude(1e308)\n", "1:9", "extrude makes a scope size of 1e+308"},
        {"Lot --> extrude(2) s(1e300, '1, '1) A\n", "1:20", "s makes a scope size of 1e+300"},
        {"Lot --> t(0, 0, -1e300) A\n", "1:9", "t makes a scope origin coordinate of -1e+300"},
        {"Lot --> translate(rel, world, 1e200, 0, 0) A\n", "1:9", "translate makes a scope origin coordinate of 1e+200"},
        {"Lot --> primitiveQuad(1e300, 1) A\n", "1:9", "primitiveQuad makes"},
        {"Lot --> extrude(2) split(y) { 1 : t(0, 2e12, 0) A }*\n", "1:35", "t makes a scope origin coordinate of 2e+12"},
        {"Lot --> roofPyramid(byHeight, 1e300) A\n", "1:9", "roofPyramid makes"},
        {"Lot --> offset(1e300) A\n", "1:9", "offset makes"},
        {"Lot --> extrude(2) i(\"builtin:cube\") s(1e300, '1, '1) A\n", "1:38", "s makes"},
    };
    for (const Case& c : cases) {
        const auto r = run(c.rule);
        EXPECT_EQ(r.errors, 1) << c.rule << r.messages;
        EXPECT_TRUE(contains(r.messages, std::string("hardening.cga:") + c.where + ": error: " + c.what))
            << c.rule << r.messages;
        EXPECT_TRUE(r.model.meshes.empty()) << c.rule;
    }
}

TEST(NonFiniteGeometry, AttributeOverrideReachesTheSameCheck) {
    DeriveOptions opt;
    opt.attrs.emplace("height", "1e308");
    const auto r = run("attr height = 10\nLot --> extrude(height) A\n", opt);
    EXPECT_TRUE(contains(r.messages, "hardening.cga:2:9: error: extrude makes a scope size of 1e+308")) << r.messages;
}

TEST(NonFiniteGeometry, OperationArgumentsThatAreNotNumbersAreNamed) {
    const struct {
        const char* rule;
        const char* what;
    } cases[] = {
        {"Lot --> setback(0/0) { front : A | remainder : B }\n", "hardening.cga:1:18: error: argument 1 of 'setback' is nan"},
        {"Lot --> offset(1/0) A\n", "argument 1 of 'offset' is inf"},
        {"Lot --> roofHip(30, 0/0) A\n", "argument 2 of 'roofHip' is nan"},
        {"Lot --> primitiveCube(1, 0/0, 1) A\n", "argument 2 of 'primitiveCube' is nan"},
        {"Lot --> shapeL(0/0, 2) { shape : A | remainder : B }\n", "argument 1 of 'shapeL' is nan"},
        {"Lot --> rotate(rel, scope, 0, 0/0, 0) A\n", "argument 4 of 'rotate' is nan"},
    };
    for (const auto& c : cases) {
        const auto r = run(c.rule);
        EXPECT_TRUE(contains(r.messages, c.what)) << c.rule << r.messages;
    }
}

TEST(NonFiniteGeometry, LargeButSaneValuesStillDerive) {
    const auto r = run("Lot --> extrude(1e6) shapeL(1e300, 1e300) { shape : A | remainder : B }\n"
                       "A --> setback(1e300) { front : C | remainder : D }\n");
    EXPECT_EQ(r.errors, 0) << r.messages;
}

// ---- file functions ----------------------------------------------------------------

TEST(FileFunctions, EveryOneIsConfinedLikeInsert) {
    const fs::path dir = test::fresh_temp_dir("hardening", "files");
    fs::create_directories(dir / "rules");
    { std::ofstream(dir / "rules" / "inside.txt") << "x"; }
    { std::ofstream(dir / "outside.txt") << "x"; }
    const std::string outside = (dir / "outside.txt").string();
    auto derive_in = [&](const std::string& text) {
        const fs::path rules = dir / "rules" / "r.cga";
        return test::derive_text(text, {rectangle_lot(10, 8)}, {}, rules.string());
    };
    // Inside: found, no error; the same file through .. or an absolute path outside: refused.
    auto r = derive_in("Lot --> case fileExists(\"inside.txt\") : extrude(7) else : extrude(1)\n");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_NEAR(r.model.bounds().size().y, 7.0, 1e-9);
    for (const std::string& path : {std::string("../outside.txt"), outside, std::string("/etc/passwd")}) {
        r = derive_in("Lot --> case fileExists(\"" + path + "\") : extrude(7) else : extrude(1)\n");
        EXPECT_EQ(r.errors, 1) << path << r.messages;
        EXPECT_TRUE(contains(r.messages, "r.cga:1:14: error: 'fileExists': file '" + path +
                                             "' is outside the folders files may be read from"))
            << r.messages;
        EXPECT_NEAR(r.model.bounds().size().y, 1.0, 1e-9) << "fileExists outside the folders must be false";
    }
    for (const char* fn : {"fileSearch(\"../*.txt\")", "fileRandom(\"../*.txt\")", "readTextFile(\"../outside.txt\")",
                           "readStringTable(\"../outside.txt\")", "readFloatTable(\"../outside.txt\")",
                           "imageInfo(\"../outside.txt\", sx)"}) {
        r = derive_in(std::string("attr v = ") + fn + "\nLot --> case v == 1 : A else : B\n");
        EXPECT_TRUE(contains(r.messages, "is outside the folders files may be read from")) << fn << r.messages;
    }
    r = derive_in("Lot --> case assetInfo(\"../outside.txt\", sx) == 0 : A else : B\n");
    EXPECT_TRUE(contains(r.messages, "is outside the folders assets may be read from")) << r.messages;
}

// ---- limits ------------------------------------------------------------------------

TEST(RunawayLimits, ModelSizeBudgetStopsManyLeaves) {
    DeriveOptions opt;
    opt.limits.max_model_bytes = 200'000;
    const auto r = run("Lot --> split(x) { 0.01 : A }*\n", opt);
    EXPECT_EQ(r.errors, 1) << r.messages;
    EXPECT_TRUE(contains(r.messages, "model size limit of 200000 bytes reached")) << r.messages;
    EXPECT_TRUE(contains(r.messages, "raise it with --max-model-bytes")) << r.messages;
    EXPECT_LT(r.model.leaves.size(), 1000u);
    // The same rule within the default budget.
    const auto ok = run("Lot --> split(x) { 0.01 : A }*\n");
    EXPECT_EQ(ok.errors, 0) << ok.messages;
    EXPECT_EQ(ok.model.leaves.size(), 1000u);
}

TEST(RunawayLimits, DefaultsStopAShapeExplosionEarly) {
    // Twice as many shapes per level: the default shape limit stops it (the
    // old default of 20 million took tens of seconds and gigabytes).
    const Limits defaults;
    EXPECT_LE(defaults.max_shapes, 1'000'000u);
    EXPECT_LE(defaults.max_model_bytes, std::uint64_t(512) << 20);
    DeriveOptions opt;
    opt.limits.max_shapes = 20'000;  // the mechanism, at a size a test can afford
    const auto r = run("Lot --> A A\nA --> A A\n", opt);
    EXPECT_TRUE(contains(r.messages, "shape limit of 20000 shapes reached")) << r.messages;
    EXPECT_TRUE(contains(r.messages, "raise it with --max-shapes")) << r.messages;
}
