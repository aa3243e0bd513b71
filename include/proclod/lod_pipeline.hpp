// The LoD pipeline in one place, for the CLI, the benchmarks and tests:
// load the rules and the LoD configuration, rewrite the rule graph, resolve
// the rewritten rules and compile the keep expression.
#pragma once

#include "proclod/diagnostics.hpp"
#include "proclod/keep.hpp"
#include "proclod/lod_config.hpp"
#include "proclod/program.hpp"
#include "proclod/rewrite.hpp"

#include <memory>
#include <optional>
#include <string>

namespace proclod {

struct LodPipeline {
    LodConfig config;
    std::unique_ptr<Program> original;
    std::unique_ptr<Program> rewritten;   ///< resolved rewritten rules
    std::string rewritten_text;           ///< the rewritten main file as CGA text
    std::vector<InsertGroup> groups;      ///< report of the rewrite
    std::vector<FocusPlacement> focus;
    int inserts_replaced = 0;
    std::optional<KeepProgram> keep;
};

/// Loads `rules` and `config_path`, rewrites and compiles. Every problem goes
/// to `diags`; returns false when anything failed (then `out` is partial).
bool prepare_lod(const std::string& rules, const std::string& config_path, const std::string& start_rule,
                 LodPipeline& out, Diagnostics& diags, const std::vector<std::string>& allowed_roots = {});

/// The same with a configuration already loaded (used by prepare_lod).
bool prepare_lod(const std::string& rules, LodConfig config, const std::string& start_rule, LodPipeline& out,
                 Diagnostics& diags, const std::vector<std::string>& allowed_roots = {});

}  // namespace proclod
