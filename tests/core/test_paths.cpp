// Confined paths: imports and assets are read only from the rule file's
// folder and the folders the user allowed.
#include "interp/derive.hpp"
#include "core/paths.hpp"
#include "resolve/program.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

using namespace proclod;
namespace fs = std::filesystem;

namespace {

class Confined : public ::testing::Test {
protected:
    fs::path dir;
    void SetUp() override {
        // One folder per test and process: ctest runs tests in parallel.
        dir = fs::temp_directory_path() /
              ("proclod_confined_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
               "_" + std::to_string(::getpid()));
        fs::remove_all(dir);
        fs::create_directories(dir / "rules" / "assets");
        fs::create_directories(dir / "secret");
        fs::create_directories(dir / "shared");
        const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        std::ofstream(dir / "rules" / "assets" / "ok.obj") << tri;
        std::ofstream(dir / "secret" / "key.obj") << tri;
        std::ofstream(dir / "shared" / "lib.obj") << tri;
        std::ofstream(dir / "secret" / "evil.cga") << "Lot --> X.\n";
        fs::create_directory_symlink(dir / "secret", dir / "rules" / "link");
    }
    void TearDown() override { fs::remove_all(dir); }

    /// Derives `body` as rule Lot; returns the diagnostics.
    std::vector<Diagnostic> run(const std::string& body, const std::vector<std::string>& allowed = {},
                                std::size_t* inserts = nullptr) {
        std::ofstream(dir / "rules" / "main.cga") << "Lot --> " << body << "\n";
        Diagnostics d;
        auto p = load_program((dir / "rules" / "main.cga").string(), d, allowed);
        if (p) {
            DeriveOptions o;
            o.allowed_roots = allowed;
            Model m = derive(*p, {rectangle_lot(2, 2)}, o, d);
            if (inserts) {
                *inserts = 0;
                for (const Leaf& l : m.leaves) *inserts += l.asset >= 0;
            }
        }
        return d.all();
    }
};

bool has(const std::vector<Diagnostic>& ds, const std::string& text) {
    for (const Diagnostic& d : ds)
        if (d.severity == Severity::Error && d.message.find(text) != std::string::npos) return true;
    return false;
}

TEST(PathWithin, PrefixesAreWholeComponents) {
    const fs::path t = fs::temp_directory_path();
    EXPECT_TRUE(path_within((t / "a" / "b.obj").string(), {(t / "a").string()}));
    EXPECT_TRUE(path_within((t / "a" / "x" / ".." / "b.obj").string(), {(t / "a").string() + "/"}));
    EXPECT_FALSE(path_within((t / "ab" / "b.obj").string(), {(t / "a").string()}));
    EXPECT_FALSE(path_within((t / "a" / ".." / "b.obj").string(), {(t / "a").string()}));
    EXPECT_FALSE(path_within("/etc/passwd", {(t / "a").string()}));
}

TEST_F(Confined, AssetsInsideTheRuleFolderAreRead) {
    std::size_t inserts = 0;
    auto ds = run("i(\"assets/ok.obj\")", {}, &inserts);
    EXPECT_TRUE(ds.empty());
    EXPECT_EQ(inserts, 1u);
}

TEST_F(Confined, DotDotAbsoluteAndSymlinkEscapesAreRefused) {
    std::size_t inserts = 0;
    auto a = run("i(\"../secret/key.obj\")", {}, &inserts);
    EXPECT_TRUE(has(a, "asset '../secret/key.obj' is outside the folders assets may be read from"));
    EXPECT_EQ(inserts, 0u);
    auto b = run("i(\"" + (dir / "secret" / "key.obj").string() + "\")", {}, &inserts);
    EXPECT_TRUE(has(b, "is outside the folders assets may be read from"));
    EXPECT_EQ(inserts, 0u);
    auto c = run("i(\"link/key.obj\")", {}, &inserts);
    EXPECT_TRUE(has(c, "asset 'link/key.obj' is outside"));
    EXPECT_EQ(inserts, 0u);
}

TEST_F(Confined, AllowedFoldersCanBeAdded) {
    std::size_t inserts = 0;
    auto ds = run("i(\"../shared/lib.obj\")", {(dir / "shared").string()}, &inserts);
    EXPECT_TRUE(ds.empty());
    EXPECT_EQ(inserts, 1u);
}

TEST_F(Confined, ImportsOutsideAreRefused) {
    std::ofstream(dir / "rules" / "imp.cga") << "import e : \"../secret/evil.cga\"\nLot --> e.Lot\n";
    Diagnostics d;
    auto p = load_program((dir / "rules" / "imp.cga").string(), d);
    ASSERT_TRUE(p);
    ASSERT_EQ(d.error_count(), 1);
    EXPECT_NE(d.all()[0].message.find("import '../secret/evil.cga' is outside the folders rule files may be read from"),
              std::string::npos);
    EXPECT_EQ(d.all()[0].loc.line, 1);
    Diagnostics ok;
    load_program((dir / "rules" / "imp.cga").string(), ok, {(dir / "secret").string()});
    EXPECT_EQ(ok.error_count(), 0);
}

}  // namespace
