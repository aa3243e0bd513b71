// The LoD pipeline in one place, for the CLI, the benchmarks and tests:
// load the rules and the LoD configuration, rewrite the rule graph, resolve
// the rewritten rules and compile the keep expression.
#pragma once

#include "proclod/diagnostics.hpp"
#include "lod/keep.hpp"
#include "grammar/lod_config.hpp"
#include "resolve/program.hpp"
#include "rewrite/rewrite.hpp"

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace proclod {

struct LodPipeline {
    LodConfig config;
    std::unique_ptr<Program> original;
    std::unique_ptr<Program> rewritten;   ///< resolved rewritten rules
    std::string rewritten_text;           ///< the rewritten main file as CGA text
    /// Every imported rule file by its path: the rewritten CGA text, or empty
    /// when the rewrite left the file unchanged.
    std::map<std::string, std::string> rewritten_imports;
    /// Files imported more than once whose imports were rewritten differently
    /// (each runs rewritten in memory, but one file cannot hold both).
    std::set<std::string> rewrite_conflicts;
    std::vector<InsertGroup> groups;      ///< report of the rewrite
    std::vector<FocusPlacement> focus;
    int inserts_replaced = 0;
    std::optional<KeepProgram> keep;
};

/// Loads `rules` and `config_path`, rewrites and compiles. Every problem goes
/// to `diags`; returns false when anything failed (then `out` is partial).
bool prepare_lod(const std::string& rules, const std::string& config_path, const std::string& start_rule,
                 LodPipeline& out, Diagnostics& diags, const std::vector<std::string>& allowed_roots = {},
                 const Limits& limits = {});

/// The same with a configuration already loaded (used by prepare_lod).
bool prepare_lod(const std::string& rules, LodConfig config, const std::string& start_rule, LodPipeline& out,
                 Diagnostics& diags, const std::vector<std::string>& allowed_roots = {},
                 const Limits& limits = {});

/// Writes the rewritten rules as a rule set that runs on its own: the main
/// file to `out_main`, and every imported file at its path relative to the
/// original main file's folder, under `out_main`'s folder (the rewritten text
/// for the files the rewrite changed, a copy for the others). Refuses to
/// replace an original rule file, or to place a changed import outside the
/// output folder. Each file is written atomically.
/// The files write_rewritten_rules writes, (target, text) in order, decided
/// and checked without writing anything (for callers that stage them with
/// their other outputs). False (reported) when the set cannot be written.
bool rewritten_rule_files(const LodPipeline& lp, const std::string& out_main,
                          std::vector<std::pair<std::string, std::string>>& files, Diagnostics& diags);
bool write_rewritten_rules(const LodPipeline& lp, const std::string& out_main, Diagnostics& diags);

}  // namespace proclod
