// The checker: parse, then resolve names (build_program), then build the rule
// graph (what `proclod check`, `graph` and `tags` do). The rule file sits in
// a folder that does not exist, so imports resolve to nothing on disk.
#include "fuzz_common.hpp"

#include "graph/graph.hpp"
#include "grammar/parser.hpp"
#include "resolve/program.hpp"

namespace {
constexpr std::size_t kMaxInput = 8 * 1024;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace proclod;
    if (size > kMaxInput) return 0;
    Diagnostics diags;
    auto file = parse_source(proclod_fuzz::as_text(data, size), proclod_fuzz::phantom_rule_path(), diags);
    if (!file) __builtin_trap();
    std::unique_ptr<Program> program = build_program(std::move(file), diags);
    if (!program) return 0;
    if (diags.has_errors()) return 0;
    Diagnostics quiet;
    const int start = program->start_rule("", quiet);
    RuleGraph graph = RuleGraph::build(*program, start);
    (void)graph.all_tags();
    (void)graph.dot();
    (void)graph.topological_order();
    RuleGraph all = RuleGraph::build(*program, -1);
    (void)all.dot();
    return 0;
}
