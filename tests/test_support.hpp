// Small helpers the test files share: reading a whole file, an empty scratch
// folder per test and process (ctest runs tests in parallel), running a
// command or the CLI, and deriving rule text.
#pragma once

#include "grammar/parser.hpp"
#include "interp/derive.hpp"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace proclod::test {

/// The bytes of `p` (empty when it cannot be read).
inline std::string read_file(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// An empty folder `proclod_<suite>_<name>_<pid>` in the system's temp folder.
inline std::filesystem::path fresh_temp_dir(const std::string& suite, const std::string& name) {
    const std::filesystem::path d =
        std::filesystem::temp_directory_path() / ("proclod_" + suite + "_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
}

/// What a command did.
struct CommandResult {
    int code = -1;    ///< exit code; 128 + N for a death by signal N (as a shell reports it)
    std::string out;  ///< standard output and standard error
};

/// Runs `command` with /bin/sh, standard error joined to standard output.
inline CommandResult run_command(const std::string& command) {
    CommandResult r;
    FILE* p = ::popen((command + " 2>&1").c_str(), "r");
    if (!p) return r;
    std::array<char, 4096> buf;
    std::size_t n;
    while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
    const int status = ::pclose(p);
    if (WIFEXITED(status)) r.code = WEXITSTATUS(status);
    else if (WIFSIGNALED(status)) r.code = 128 + WTERMSIG(status);
    return r;
}

/// `s` quoted for /bin/sh.
inline std::string shell_quote(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

#ifdef PROCLOD_CLI
/// Runs `proclod ARGS` (ARGS as shell words), in `dir` when given, and under
/// a timeout of `timeout_seconds` when positive (SIGKILL 5 s after it).
inline CommandResult run_cli(const std::string& args, const std::filesystem::path& dir = {},
                             int timeout_seconds = 0) {
    std::string cmd;
    if (!dir.empty()) cmd = "cd " + shell_quote(dir.string()) + " && exec ";
    if (timeout_seconds > 0) cmd += "timeout -k 5 " + std::to_string(timeout_seconds) + " ";
    return run_command(cmd + shell_quote(PROCLOD_CLI) + " " + args);
}
#endif

/// What deriving a rule text gave.
struct Derived {
    Model model;
    std::vector<Diagnostic> diags;
    std::string messages;  ///< every diagnostic, one "file:line:col: ..." line each
    int errors = 0, warnings = 0;
};

/// Parses, resolves and derives `text` (named `path` in diagnostics) on `lots`.
inline Derived derive_text(const std::string& text, const std::vector<Lot>& lots, const DeriveOptions& options = {},
                           const std::string& path = "test.cga") {
    Diagnostics d;
    auto program = build_program(parse_source(text, path, d), d);
    Derived r;
    r.model = derive(*program, lots, options, d);
    r.diags = d.all();
    for (const Diagnostic& x : r.diags) r.messages += x.str() + "\n";
    r.errors = d.error_count();
    r.warnings = d.warning_count();
    return r;
}

/// The leaves that rule `name` made, in model order.
inline std::vector<const Leaf*> leaves_named(const Model& m, const std::string& name) {
    std::vector<const Leaf*> out;
    for (const Leaf& l : m.leaves)
        if (m.names[l.rule] == name) out.push_back(&l);
    return out;
}

/// How many leaves rule `name` made.
inline std::size_t count_named(const Model& m, const std::string& name) { return leaves_named(m, name).size(); }

}  // namespace proclod::test
