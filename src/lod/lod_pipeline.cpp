#include "lod/lod_pipeline.hpp"
#include "core/files.hpp"

#include "graph/graph.hpp"
#include "grammar/parser.hpp"


#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace proclod {

bool prepare_lod(const std::string& rules, const std::string& config_path, const std::string& start_rule,
                 LodPipeline& out, Diagnostics& diags, const std::vector<std::string>& allowed_roots,
                 const Limits& limits) {
    LodConfig config;
    if (!load_lod_config(config_path, config, diags)) return false;
    return prepare_lod(rules, std::move(config), start_rule, out, diags, allowed_roots, limits);
}

bool prepare_lod(const std::string& rules, LodConfig config, const std::string& start_rule, LodPipeline& out,
                 Diagnostics& diags, const std::vector<std::string>& allowed_roots, const Limits& limits) {
    out = LodPipeline{};
    out.config = std::move(config);
    const int errors_before = diags.error_count();
    out.original = load_program(rules, diags, allowed_roots, limits);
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
    for (std::size_t n = 1; n < out.original->namespaces.size(); ++n) {
        const auto changed = rw.imports.find(int(n));
        std::string text = changed == rw.imports.end() ? std::string() : print_file(*changed->second);
        auto [at, added] = out.rewritten_imports.emplace(out.original->namespaces[n].file->path, text);
        if (!added && at->second != text) out.rewrite_conflicts.insert(at->first);
    }
    out.rewritten = build_program(std::move(rw.file), diags, allowed_roots, std::move(rw.imports), limits);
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

bool rewritten_rule_files(const LodPipeline& lp, const std::string& out_main,
                          std::vector<std::pair<std::string, std::string>>& files, Diagnostics& diags) {
    namespace fs = std::filesystem;
    std::error_code ec;
    auto same_file = [&](const fs::path& a, const fs::path& b) { return fs::exists(a, ec) && fs::equivalent(a, b, ec); };
    auto here = [](const std::string& path) { return SourceLoc{intern_path(path), 0, 0}; };
    const std::string& main_path = lp.original->main_path;
    if (same_file(out_main, main_path)) {
        diags.error(here(out_main), "the rewritten rules would replace the original rule file '" + main_path +
                                        "'; write them to another file");
        return false;
    }
    const fs::path main_dir = fs::absolute(main_path).lexically_normal().parent_path();
    const fs::path out_dir = fs::absolute(out_main).lexically_normal().parent_path();

    // Every file to write, decided before anything is written, so a refusal
    // leaves nothing half done.
    std::vector<std::pair<fs::path, std::string>> writes{{fs::path(out_main), lp.rewritten_text}};
    bool ok = true;
    for (const auto& [path, text] : lp.rewritten_imports) {
        const fs::path rel = fs::absolute(path).lexically_normal().lexically_relative(main_dir);
        const bool outside = rel.empty() || *rel.begin() == "..";
        const fs::path target = out_dir / rel;
        if (lp.rewrite_conflicts.count(path)) {
            diags.error(here(path), "'" + path + "' is imported more than once and the LoD rewrite changes its imports "
                                    "differently; one rewritten file cannot hold both");
            ok = false;
        } else if (text.empty()) {  // unchanged: a copy, unless it is already there
            if (outside) {
                diags.warning(here(path), "imported rule file '" + path + "' is not under the main file's folder; "
                                          "the rewritten rules still import it by the same relative path (not copied)");
            } else if (!same_file(target, path)) {
                std::string bytes, why;
                if (!read_input_file(path, bytes, why, lp.original->max_input_bytes)) {
                    diags.error(here(path), "cannot read imported rule file '" + path + "' to copy it: it " + why);
                    ok = false;
                } else {
                    writes.emplace_back(target, std::move(bytes));
                }
            }
        } else if (outside) {
            diags.error(here(path), "the LoD rewrite changes imported rule file '" + path +
                                    "', which is not under the main file's folder, so its rewritten copy has no place "
                                    "beside '" + out_main + "'");
            ok = false;
        } else if (same_file(target, path)) {
            diags.error(here(out_main), "the rewritten copy of imported rule file '" + path +
                                            "' would replace the original; write the rewritten rules to another folder");
            ok = false;
        } else {
            writes.emplace_back(target, text);
        }
    }
    if (!ok) return false;
    files.clear();
    for (auto& [target, text] : writes) files.emplace_back(target.string(), std::move(text));
    return true;
}

bool write_rewritten_rules(const LodPipeline& lp, const std::string& out_main, Diagnostics& diags) {
    namespace fs = std::filesystem;
    std::vector<std::pair<std::string, std::string>> files;
    if (!rewritten_rule_files(lp, out_main, files, diags)) return false;
    StagedFiles staged;  // the whole set or nothing
    std::error_code ec;
    for (const auto& [target, text] : files) {
        if (fs::path(target).has_parent_path()) fs::create_directories(fs::path(target).parent_path(), ec);
        if (!staged.add(target, {text}, diags)) return false;
    }
    return staged.commit(diags);
}

}  // namespace proclod
