// What a run writes: every output checked against every input and every
// other output by file identity, all of a run's outputs renamed into place
// together or not at all, one file per frame, nothing outside the named
// outputs with --no-cache, and no temporary file left by SIGINT or SIGTERM.
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using proclod::test::read_file;
using proclod::test::run_cli;
using proclod::test::shell_quote;

const std::string kRules = "Lot --> extrude(6) comp(f) { front : Facade | all : Wall }\n"
                           "Facade --> split(x) { ~3 : Window }*\n"
                           "Window --> s('1, '1, 0.2) i(\"assets/box.obj\")\n"
                           "Wall --> color(\"#cccccc\")\n";

void put(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

/// A folder with r.cga, c.toml (a 10-frame path) and assets/box.obj.
fs::path scene_dir(const std::string& name) {
    const fs::path d = proclod::test::fresh_temp_dir("cli", name);
    put(d / "r.cga", kRules);
    fs::copy_file(fs::path(PROCLOD_SOURCE_DIR) / "tests/bad_inputs/64-usage-out-pattern-without-number/lod.toml",
                  d / "c.toml");
    fs::create_directory(d / "assets");
    fs::copy_file(fs::path(PROCLOD_SOURCE_DIR) / "tests/bad_inputs/64-usage-out-pattern-without-number/assets/box.obj",
                  d / "assets/box.obj");
    return d;
}

std::vector<std::string> names_in(const fs::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir)) out.push_back(fs::relative(e.path(), dir).string());
    std::sort(out.begin(), out.end());
    return out;
}

bool has_temp(const fs::path& dir) {
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.path().filename().string().find(".tmp.") != std::string::npos) return true;
    return false;
}

TEST(CliOutputs, AnOutputThatIsAnInputOrAnotherOutputIsAUsageErrorNamingBoth) {
    const fs::path d = scene_dir("identity");
    fs::create_directory(d / "sub");
    fs::create_hard_link(d / "r.cga", d / "hard.cga");
    const std::vector<std::string> before = names_in(d);
    struct Case {
        std::string args, first, second;
    };
    const std::vector<Case> cases = {
        {"derive r.cga -o a.glb --stats a.glb", "--stats 'a.glb'", "-o 'a.glb'"},
        {"derive r.cga -o a.glb --stats sub/../a.glb", "--stats 'sub/../a.glb'", "-o 'a.glb'"},
        {"derive r.cga -o a.obj --stats a.mtl", "--stats 'a.mtl'", "-o's MTL 'a.mtl'"},
        {"derive r.cga --stats r.cga", "--stats 'r.cga'", "the rule file 'r.cga'"},
        {"derive r.cga --stats hard.cga", "--stats 'hard.cga'", "the rule file 'r.cga'"},
        {"derive r.cga -o assets/box.obj", "-o 'assets/box.obj'", "asset '"},
        {"graph r.cga -o ./r.cga", "-o './r.cga'", "the rule file 'r.cga'"},
        {"derive r.cga --lots c.toml --stats c.toml", "--stats 'c.toml'", "--lots 'c.toml'"},
        {"derive r.cga --lot-map c.toml --stats c.toml", "--stats 'c.toml'", "--lot-map 'c.toml'"},
        {"graph r.cga --config c.toml --dot c.toml", "--dot 'c.toml'", "--config 'c.toml'"},
        {"bench r.cga --config c.toml --json c.toml --strategies ours", "--json 'c.toml'", "--config 'c.toml'"},
        {"lod r.cga --config c.toml --no-cache --stats c.toml", "--stats 'c.toml'", "--config 'c.toml'"},
        {"lod r.cga --config c.toml --no-cache -o x.glb --rewritten x.glb", "--rewritten 'x.glb'", "-o 'x.glb'"},
        {"lod r.cga --config c.toml --no-cache --frames 0:1 --out-pattern f_%d.glb --stats f_1.glb",
         "f_1.glb", "--stats 'f_1.glb'"},
    };
    for (const Case& c : cases) {
        const auto r = run_cli(c.args, d);
        EXPECT_EQ(r.code, 2) << c.args << "\n" << r.out;
        EXPECT_NE(r.out.find(c.first), std::string::npos) << c.args << "\n" << r.out;
        EXPECT_NE(r.out.find(c.second), std::string::npos) << c.args << "\n" << r.out;
        EXPECT_EQ(names_in(d), before) << c.args;
        EXPECT_EQ(read_file(d / "r.cga"), kRules) << c.args;
    }
    fs::remove_all(d);
}

TEST(CliOutputs, TheFilesAnAssetNamesAreInputsToo) {
    // An OBJ's material library and texture, a .gltf's external buffer: the
    // derivation reads them (or the writer embeds them), so no output may
    // replace them.
    const fs::path d = proclod::test::fresh_temp_dir("cli", "asset-side-files");
    fs::create_directory(d / "assets");
    put(d / "r.cga", "Lot --> extrude(4) split(x) { ~5 : T | ~5 : G }*\n"
                     "T --> i(\"assets/t.obj\")\nG --> i(\"assets/g.gltf\")\n");
    put(d / "assets/t.obj", "mtllib t.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl m\nf 1/1 2/2 3/3\n");
    put(d / "assets/t.mtl", "newmtl m\nKd 1 1 1\nmap_Kd t.png\n");
    put(d / "assets/t.png", "not read before the writer embeds it");
    std::string bin(36, '\0');
    const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    std::memcpy(bin.data(), xyz, sizeof xyz);
    put(d / "assets/g.bin", bin);
    put(d / "assets/g.gltf",
        R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
        R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)"
        R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],)"
        R"("bufferViews":[{"buffer":0,"byteLength":36}],"buffers":[{"uri":"g.bin","byteLength":36}]})");
    const std::vector<std::string> before = names_in(d);
    for (const std::string name : {"assets/t.mtl", "assets/t.png", "assets/g.bin", "assets/g.gltf"}) {
        const std::string kept = read_file(d / name);
        const auto r = run_cli("derive r.cga --lot 20x10 -o x.glb --stats " + name, d);
        EXPECT_EQ(r.code, 2) << name << "\n" << r.out;
        EXPECT_NE(r.out.find("--stats '" + name + "'"), std::string::npos) << r.out;
        EXPECT_NE(r.out.find("asset '"), std::string::npos) << r.out;
        EXPECT_EQ(read_file(d / name), kept) << name;
        EXPECT_EQ(names_in(d), before) << name;
    }
    fs::remove_all(d);
}

TEST(CliOutputs, StaleTemporaryFilesOfKilledRunsBesideTheOutputsAreSwept) {
    const fs::path d = scene_dir("sweep");
    fs::create_directory(d / "out");
    // A killed writer's (pid above Linux's pid_max: no such process), and a live one's (this process).
    const std::string dead = "x.glb.tmp.4194305.0", live = "x.glb.tmp." + std::to_string(::getpid()) + ".0";
    for (const std::string& n : {dead, live}) {
        put(d / "out" / n, "partial");
        fs::last_write_time(d / "out" / n, fs::file_time_type::clock::now() - std::chrono::seconds(120));
    }
    const auto r = run_cli("derive r.cga -o out/x.obj", d);
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_EQ(names_in(d / "out"), (std::vector<std::string>{live, "x.mtl", "x.obj"}));
    EXPECT_NE(read_file(d / "out/x.obj").find("mtllib x.mtl\n"), std::string::npos);
    fs::remove_all(d);
}

TEST(CliOutputs, AFailingMultiFrameRunLeavesNoFrameAndNoStatistics) {
    const fs::path d = scene_dir("frames_fail");
    fs::create_directory(d / "f_2.glb");
    put(d / "f_0.glb", "old");
    const auto r = run_cli("lod r.cga --config c.toml --no-cache --frames 0:2 --out-pattern f_%d.glb --stats s.json", d);
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find("'f_2.glb'"), std::string::npos) << r.out;
    EXPECT_EQ(read_file(d / "f_0.glb"), "old");
    EXPECT_FALSE(fs::exists(d / "f_1.glb"));
    EXPECT_FALSE(fs::exists(d / "s.json"));
    EXPECT_FALSE(has_temp(d));
    fs::remove_all(d);
}

TEST(CliOutputs, OutPatternGivesOneFilePerFrameOrIsAUsageError) {
    const fs::path d = scene_dir("pattern");
    for (const std::string& bad : {"f_%99999999999d.glb", "f_%0300d.glb", "f.glb", "f_%d/../f.glb", "f_%d_%d.glb"}) {
        const auto r = run_cli("lod r.cga --config c.toml --no-cache --frames 0:2 --out-pattern " + shell_quote(bad), d);
        EXPECT_EQ(r.code, 2) << bad << "\n" << r.out;
        EXPECT_NE(r.out.find("--out-pattern"), std::string::npos) << bad << "\n" << r.out;
    }
    EXPECT_EQ(names_in(d), (std::vector<std::string>{"assets", "assets/box.obj", "c.toml", "r.cga"}));
    // A wide field is not truncated: three frames, three files.
    const auto ok = run_cli("lod r.cga --config c.toml --no-cache --frames 0:2 --out-pattern f_%070d.glb", d);
    ASSERT_EQ(ok.code, 0) << ok.out;
    for (int i = 0; i <= 2; ++i)
        EXPECT_TRUE(fs::exists(d / ("f_" + std::string(69, '0') + std::to_string(i) + ".glb"))) << ok.out;
    fs::remove_all(d);
}

TEST(CliOutputs, DeriveWritesOnlyWhatIsNamedAndOutGlbWhenNothingIs) {
    const fs::path d = proclod::test::fresh_temp_dir("cli", "named-only");
    put(d / "r.cga", "Lot --> extrude(5)\n");
    const auto stats = run_cli("derive r.cga --lot 10x10 --stats s.json", d);
    ASSERT_EQ(stats.code, 0) << stats.out;
    EXPECT_EQ(names_in(d), (std::vector<std::string>{"r.cga", "s.json"}));
    fs::remove(d / "s.json");
    const auto none = run_cli("derive r.cga --lot 10x10", d);
    ASSERT_EQ(none.code, 0) << none.out;
    EXPECT_EQ(names_in(d), (std::vector<std::string>{"out.glb", "r.cga"}));
}

TEST(CliOutputs, NoCacheWritesNothingButTheNamedOutputs) {
    // The house's path frames have impostors; with --no-cache their images
    // are baked into a private folder of TMPDIR that is gone at exit.
    const fs::path d = proclod::test::fresh_temp_dir("cli", "nocache");
    fs::create_directories(d / "work");
    fs::create_directories(d / "tmp");
    fs::create_directories(d / "out");
    const std::string house = std::string(PROCLOD_SOURCE_DIR) + "/examples/house/";
    const std::string env = "TMPDIR=" + shell_quote((d / "tmp").string()) + " XDG_CACHE_HOME=" +
                            shell_quote((d / "cache").string()) + " ";
    const std::string cmd = "cd " + shell_quote((d / "work").string()) + " && " + env + shell_quote(PROCLOD_CLI) +
                            " lod " + house + "house.cga --lot 20x14 --config " + house + "lod_path.toml --frames 0 ";
    const auto glb = proclod::test::run_command(cmd + "--no-cache -o ../out/x.glb --stats ../out/s.json");
    ASSERT_EQ(glb.code, 0) << glb.out;
    EXPECT_EQ(names_in(d / "out"), (std::vector<std::string>{"s.json", "x.glb"}));
    const auto obj = proclod::test::run_command(cmd + "--no-cache -o ../out/x.obj");
    ASSERT_EQ(obj.code, 0) << obj.out;
    EXPECT_EQ(read_file(d / "out/x.mtl").find(d.string()), std::string::npos);  // no path into a temporary folder
    EXPECT_EQ(read_file(d / "out/x.mtl").find("/tmp"), std::string::npos);
    // Without --no-cache, statistics only: the cache is the documented one, never ./impostors.
    const auto stats = proclod::test::run_command(cmd + "--stats ../out/t.json");
    ASSERT_EQ(stats.code, 0) << stats.out;
    EXPECT_TRUE(fs::is_empty(d / "work"));
    EXPECT_TRUE(fs::is_empty(d / "tmp"));
    EXPECT_FALSE(fs::exists(d / "out" / "impostors"));
    EXPECT_EQ(names_in(d / "out"), (std::vector<std::string>{"s.json", "t.json", "x.glb", "x.mtl", "x.obj"}));
    fs::remove_all(d);
}

struct Started {
    pid_t pid = -1;
    int err = -1;  ///< read end of the child's standard error
};

// Runs `proclod args` in `dir` with PROCLOD_TEST_HOLD_WRITE=hold (the hold-th
// file written stops halfway), standard error piped back.
Started start_cli(const std::vector<std::string>& args, const fs::path& dir, int hold) {
    int fds[2];
    if (::pipe(fds) != 0) return {};
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::dup2(fds[1], 2);
        ::close(fds[0]);
        ::close(fds[1]);
        if (::chdir(dir.c_str()) != 0) ::_exit(127);
        ::setenv("PROCLOD_TEST_HOLD_WRITE", std::to_string(hold).c_str(), 1);
        ::setenv("TMPDIR", (dir / "tmp").c_str(), 1);
        const int null = ::open("/dev/null", O_WRONLY);
        ::dup2(null, 1);
        std::vector<char*> argv{const_cast<char*>(PROCLOD_CLI)};
        for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        ::execv(PROCLOD_CLI, argv.data());
        ::_exit(127);
    }
    ::close(fds[1]);
    return {pid, fds[0]};
}

// Reads the child's standard error until it says it holds a write (true) or ends.
bool wait_for_hold(int fd, std::string& text) {
    char buf[512];
    ssize_t n;
    while ((n = ::read(fd, buf, sizeof buf)) > 0) {
        text.append(buf, std::size_t(n));
        if (text.find("proclod: holding the write of ") != std::string::npos) return true;
    }
    return false;
}

TEST(CliSignals, InterruptedWritesLeaveNoTemporaryFileAndTheStatusReportsTheSignal) {
    const fs::path d = scene_dir("signals");
    struct Case {
        std::vector<std::string> args;
        int hold, sig;
    };
    const std::vector<Case> cases = {
        // The model staged, the statistics half written.
        {{"derive", "r.cga", "--lot", "60x40", "-o", "out/t.glb", "--stats", "out/t.json"}, 2, SIGTERM},
        {{"derive", "r.cga", "--lot", "60x40", "-o", "out/t.obj"}, 1, SIGINT},
        // Frame 0 staged, frame 1 half written.
        {{"lod", "r.cga", "--config", "c.toml", "--no-cache", "--frames", "0:2", "--out-pattern", "out/f_%d.glb"}, 2,
         SIGINT},
        {{"lod", "r.cga", "--config", "c.toml", "--no-cache", "--frames", "0:2", "--out-pattern", "out/f_%d.glb"}, 3,
         SIGTERM},
    };
    for (const Case& c : cases) {
        fs::remove_all(d / "out");
        fs::create_directory(d / "out");
        fs::remove_all(d / "tmp");
        fs::create_directory(d / "tmp");
        const Started s = start_cli(c.args, d, c.hold);
        ASSERT_GT(s.pid, 0);
        std::string text;
        const bool held = wait_for_hold(s.err, text);
        EXPECT_TRUE(held) << c.args[0] << ": " << text;
        if (held) {  // the write really is under way
            const std::size_t at = text.find("holding the write of ") + 21;
            const fs::path temp = d / text.substr(at, text.find('\n', at) - at);
            EXPECT_TRUE(fs::exists(temp)) << temp;
        }
        ::kill(s.pid, c.sig);
        int status = 0;
        ASSERT_EQ(::waitpid(s.pid, &status, 0), s.pid);
        ::close(s.err);
        EXPECT_TRUE(WIFSIGNALED(status)) << text;
        if (WIFSIGNALED(status)) EXPECT_EQ(WTERMSIG(status), c.sig);
        EXPECT_TRUE(fs::is_empty(d / "out")) << c.args[0] << " hold " << c.hold;
        EXPECT_TRUE(fs::is_empty(d / "tmp")) << c.args[0] << " hold " << c.hold;
    }
    fs::remove_all(d);
}

}  // namespace
