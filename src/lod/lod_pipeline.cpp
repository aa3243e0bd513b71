#include "proclod/lod_pipeline.hpp"

#include "proclod/graph.hpp"
#include "proclod/parser.hpp"

#include <algorithm>

namespace proclod {

bool prepare_lod(const std::string& rules, const std::string& config_path, const std::string& start_rule,
                 LodPipeline& out, Diagnostics& diags, const std::vector<std::string>& allowed_roots) {
    LodConfig config;
    if (!load_lod_config(config_path, config, diags)) return false;
    return prepare_lod(rules, std::move(config), start_rule, out, diags, allowed_roots);
}

bool prepare_lod(const std::string& rules, LodConfig config, const std::string& start_rule, LodPipeline& out,
                 Diagnostics& diags, const std::vector<std::string>& allowed_roots) {
    out = LodPipeline{};
    out.config = std::move(config);
    const int errors_before = diags.error_count();
    out.original = load_program(rules, diags, allowed_roots);
    if (!out.original || diags.error_count() > errors_before) return false;

    LodRewriteOptions ro;
    ro.targets = out.config.targets;
    ro.targets_loc = out.config.targets_loc;
    ro.start_rule = start_rule;
    for (const FocusSpec& f : out.config.focus) ro.focus.push_back({f.name, f.select, f.loc});
    LodRewrite rw;
    if (!rewrite_for_lod(*out.original, ro, rw, diags)) return false;
    out.groups = rw.groups;
    out.focus = rw.focus;
    out.inserts_replaced = rw.inserts_replaced;
    if (rw.inserts_replaced == 0)
        diags.warning(out.config.targets_loc, "no i() insert in the rules matches lod.targets; nothing gets LoD");
    out.rewritten_text = print_file(*rw.file);
    out.rewritten = build_program(std::move(rw.file), diags, allowed_roots);
    if (!out.rewritten || diags.error_count() > errors_before) return false;

    // Tags the keep expression may ask about: every tag of the rewritten
    // graph (rules, leaves) and the focus labels.
    Diagnostics quiet;
    RuleGraph graph = RuleGraph::build(*out.rewritten, out.rewritten->start_rule(start_rule, quiet));
    KeepSymbols symbols;
    for (const FocusSpec& f : out.config.focus) symbols.focus.push_back(f.name);
    symbols.known_tags = graph.all_tags();
    for (const std::string& f : symbols.focus)
        if (std::find(symbols.known_tags.begin(), symbols.known_tags.end(), f) == symbols.known_tags.end())
            symbols.known_tags.push_back(f);
    const Program* p = out.rewritten.get();
    symbols.tag_id = [p](std::string_view name) { return p->find_name(std::string(name)); };
    const LodConfig* cfg = &out.config;
    out.keep = compile_keep(out.config.keep, symbols,
                            [cfg](std::size_t offset) { return cfg->keep_location(offset); }, diags);
    return out.keep.has_value() && diags.error_count() == errors_before;
}

}  // namespace proclod
