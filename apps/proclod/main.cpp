// proclod: procedural architecture with customizable level of detail.
//
// Commands (each in the file named):
//   derive RULES.cga   derive lots with the rules and write glTF/OBJ (+ stats)   derive_cmd.cpp
//   check FILES...     parse and resolve rule files, print diagnostics
//   graph RULES.cga    the rule graph as Graphviz DOT (--config: LoD-rewritten)
//   tags RULES.cga     every semantic tag a product can carry
//   lod RULES.cga --config lod.toml                                            lod_cmd.cpp
//                      derive the LoD-rewritten rules once and write the
//                      model for a camera frame (or report every frame)
//   bench RULES.cga --config lod.toml
//                      LoD strategies side by side on the same frames
//   render MODEL.glb | RULES.cga --config lod.toml                             render_cmd.cpp
//                      a picture of a model, or of a LoD frame
//   compare RULES.cga --config lod.toml
//                      PSNR/SSIM of LoD frames against the full model
//   bake RULES.cga     impostor images of every asset the rules insert
// Exit codes: 0 success, 1 errors in the input (diagnostics printed),
// 2 wrong command-line usage.
#include "cli.hpp"
#include "core/files.hpp"
#include "core/write_hooks.hpp"
#include "proclod/version.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include <unistd.h>

using namespace proclod;

namespace {

// PROCLOD_TEST_HOLD_WRITE=N (tests/cli/test_outputs.cpp only): the Nth file
// written stops halfway, says so on standard error and waits for a signal,
// so a test can interrupt a write at a known point.
std::atomic<long> g_hold_countdown{0};

void hold_write(const std::string& temp) {
    if (g_hold_countdown.fetch_sub(1) != 1) return;
    std::fprintf(stderr, "proclod: holding the write of %s\n", temp.c_str());
    std::fflush(stderr);
    for (;;) ::pause();
}

}  // namespace

int main(int argc, char** argv) {
    // Interrupted runs remove their temporary files (core/files.hpp).
    install_cleanup_on_signals();
    if (const char* hold = std::getenv("PROCLOD_TEST_HOLD_WRITE"); hold && std::atol(hold) > 0) {
        g_hold_countdown = std::atol(hold);
        write_hooks::after_partial_write = hold_write;
    }

    CLI::App app{"proclod: procedural architecture with customizable level of detail"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "proclod " PROCLOD_VERSION);

    std::vector<std::unique_ptr<cli::Command>> commands;
    commands.push_back(cli::derive_command());
    commands.push_back(cli::check_command());
    commands.push_back(cli::graph_command());
    commands.push_back(cli::tags_command());
    commands.push_back(cli::lod_command());
    commands.push_back(cli::render_command());
    commands.push_back(cli::compare_command());
    commands.push_back(cli::bake_command());
    commands.push_back(cli::bench_command());
    std::vector<CLI::App*> subcommands;
    std::vector<std::string> names;
    for (const auto& c : commands) {
        subcommands.push_back(c->add(app));
        names.push_back(subcommands.back()->get_name());
    }

    // An unknown command: CLI11 would say only "A subcommand is required".
    if (argc > 1 && argv[1][0] != '-' && std::find(names.begin(), names.end(), argv[1]) == names.end()) {
        std::cerr << cli::unknown_command_message(argv[1], names) << "\n";
        return 2;
    }

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }

    Diagnostics diags;
    diags.set_echo(&std::cerr);
    for (std::size_t i = 0; i < commands.size(); ++i)
        if (*subcommands[i]) return commands[i]->run(diags);
    return 0;
}
