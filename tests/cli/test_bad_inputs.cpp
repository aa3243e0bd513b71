// The catalogue of bad inputs (tests/bad_inputs/, see its README.md): one
// test per case folder, each running the proclod command on a malformed
// input and checking its exit code, its diagnostic and where it points, that
// a failed run left nothing behind, and that the process neither crashed nor
// hung. Cases marked `known_bad` describe what the tool should do but does
// not yet; they are reported as skipped (set PROCLOD_RUN_KNOWN_BAD=1 to run
// them and see whether they pass now).
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path& catalogue_dir() {
    static const fs::path dir = fs::path(PROCLOD_SOURCE_DIR) / "tests" / "bad_inputs";
    return dir;
}

struct Expectation {
    int exit = -1;
    std::vector<std::string> messages;
    std::string location;
    bool output_written = false;
    std::string known_bad;
    std::vector<std::string> problems;  ///< lines of the expect file that do not parse
};

std::string trim(std::string s) {
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return {};
    const auto e = s.find_last_not_of(" \t\r\n");
    return s.substr(b, e - b + 1);
}

std::string read_text(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
        s.replace(at, from.size(), to);
}

Expectation read_expect(const fs::path& file) {
    Expectation e;
    std::istringstream in(read_text(file));
    int n = 0;
    for (std::string line; std::getline(in, line);) {
        ++n;
        if (trim(line).empty() || trim(line)[0] == '#') continue;
        const auto colon = line.find(':');
        if (colon == std::string::npos) {
            e.problems.push_back("line " + std::to_string(n) + ": no 'key:'");
            continue;
        }
        const std::string key = trim(line.substr(0, colon));
        const std::string value = trim(line.substr(colon + 1));
        if (key == "exit") {
            try {
                e.exit = std::stoi(value);
            } catch (...) {
                e.problems.push_back("line " + std::to_string(n) + ": exit is not a number");
            }
        } else if (key == "message") {
            e.messages.push_back(value);
        } else if (key == "location") {
            e.location = value;
        } else if (key == "output") {
            if (value == "written") e.output_written = true;
            else e.problems.push_back("line " + std::to_string(n) + ": output must be 'written'");
        } else if (key == "known_bad") {
            e.known_bad = value.empty() ? "(no reason given)" : value;
        } else {
            e.problems.push_back("line " + std::to_string(n) + ": unknown key '" + key + "'");
        }
    }
    if (e.exit < 0) e.problems.push_back("no 'exit:'");
    if (e.messages.empty()) e.problems.push_back("no 'message:'");
    return e;
}

/// Case folders (those with a cmd and an expect file), sorted by name.
std::vector<std::string> case_names() {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(catalogue_dir(), ec))
        if (entry.is_directory() && fs::exists(entry.path() / "cmd") && fs::exists(entry.path() / "expect"))
            names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

using CliResult = proclod::test::CommandResult;

/// Runs `proclod ARGS` in `dir` under a 20 s timeout (then SIGKILL 5 s later).
CliResult run_cli(const fs::path& dir, const std::string& args) { return proclod::test::run_cli(args, dir, 20); }

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    return lines;
}

/// Files left under `dir`, relative to it.
std::vector<std::string> files_under(const fs::path& dir) {
    std::vector<std::string> files;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir, ec); it != fs::recursive_directory_iterator(); ++it)
        if (!it->is_directory()) files.push_back(fs::relative(it->path(), dir).string());
    std::sort(files.begin(), files.end());
    return files;
}

std::string joined(const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
}

/// Checks one case; returns the failures (empty: it behaves as expected).
std::vector<std::string> check_case(const std::string& name, const Expectation& want, CliResult& got) {
    const fs::path dir = catalogue_dir() / name;
    const fs::path out = fs::temp_directory_path() / ("proclod_bad_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(out);
    fs::create_directories(out);

    std::string args = trim(read_text(dir / "cmd"));
    replace_all(args, "$OUT", proclod::test::shell_quote(out.string()));
    got = run_cli(dir, args);

    std::vector<std::string> failures;
    if (got.code == 124 || got.code == 128 + 9)
        failures.push_back("timed out after 20 s (a hang)");
    else if (got.code >= 128)
        failures.push_back("crashed: killed by signal " + std::to_string(got.code - 128));
    else if (got.code < 0)
        failures.push_back("could not be run");
    if (got.code != want.exit)
        failures.push_back("exit code " + std::to_string(got.code) + ", expected " + std::to_string(want.exit));

    const std::vector<std::string> lines = lines_of(got.out);
    for (std::size_t i = 0; i < want.messages.size(); ++i) {
        std::string message = want.messages[i];
        replace_all(message, "$OUT", out.string());
        const bool located = i == 0 && !want.location.empty();
        // "FILE:LINE" also matches a report at FILE:LINE:COL; "proclod: error" the CLI's own messages.
        const std::string& prefix = want.location;
        bool found = false, found_elsewhere = false;
        for (const std::string& l : lines) {
            if (l.find(message) == std::string::npos) continue;
            if (!located || (l.rfind(prefix, 0) == 0 && l.size() > prefix.size() && l[prefix.size()] == ':'))
                found = true;
            else found_elsewhere = true;
        }
        if (!found)
            failures.push_back(found_elsewhere ? "'" + message + "' is not reported at " + want.location
                                               : "no diagnostic says '" + message + "'");
    }

    const std::vector<std::string> left = files_under(out);
    if (got.code != 0 && !want.output_written && !left.empty())
        failures.push_back("the failed run left files in $OUT: " + joined(left));
    for (const std::string& f : left)
        if (f.find(".tmp") != std::string::npos || fs::path(f).filename().string().rfind(".", 0) == 0)
            failures.push_back("a temporary file was left behind: " + f);
    fs::remove_all(out);
    return failures;
}

class Catalogue : public ::testing::TestWithParam<std::string> {};

TEST_P(Catalogue, Case) {
    const std::string name = GetParam();
    const Expectation want = read_expect(catalogue_dir() / name / "expect");
    ASSERT_TRUE(want.problems.empty()) << name << "/expect: " << joined(want.problems);
    const char* run_known = std::getenv("PROCLOD_RUN_KNOWN_BAD");
    const bool run_known_bad = run_known && *run_known && std::string(run_known) != "0";
    if (!want.known_bad.empty() && !run_known_bad) GTEST_SKIP() << "known bad: " << want.known_bad;

    CliResult got;
    const std::vector<std::string> failures = check_case(name, want, got);
    if (!want.known_bad.empty()) {
        if (failures.empty())
            GTEST_SKIP() << "known bad, but it passes now: remove 'known_bad' from " << name << "/expect";
        GTEST_SKIP() << "known bad: " << want.known_bad << "\n  still: " << joined(failures);
    }
    for (const std::string& f : failures) ADD_FAILURE() << f;
    if (!failures.empty()) std::cerr << "--- proclod output (exit " << got.code << ") ---\n" << got.out << "---\n";
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
    std::string s = info.param;
    for (char& c : s)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return s;
}

INSTANTIATE_TEST_SUITE_P(BadInput, Catalogue, ::testing::ValuesIn(case_names()), test_name);

// The catalogue itself: large enough, every expect file well formed, and
// every kind of input represented.
TEST(BadInputCatalogue, CoversEveryInputKind) {
    const std::vector<std::string> names = case_names();
    EXPECT_GE(names.size(), 40u);
    int exit2 = 0, located = 0;
    for (const std::string& n : names) {
        const Expectation e = read_expect(catalogue_dir() / n / "expect");
        EXPECT_TRUE(e.problems.empty()) << n << "/expect: " << joined(e.problems);
        if (e.exit == 2) ++exit2;
        if (!e.location.empty()) ++located;
    }
    EXPECT_GE(exit2, 5) << "command-line usage errors";
    EXPECT_GE(located, 30) << "cases that check where the problem is reported";
    for (const char* kind : {"rules.cga", "lots.geojson", "lots.obj", ".obj", "lod.toml"}) {
        bool any = false;
        for (const std::string& n : names)
            for (const auto& f : fs::recursive_directory_iterator(catalogue_dir() / n))
                if (f.path().filename().string().find(kind) != std::string::npos) any = true;
        EXPECT_TRUE(any) << "no case with a " << kind << " input";
    }
}

}  // namespace
