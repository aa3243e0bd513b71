// proclod derive, check, graph and tags: the rules without LoD (graph also
// shows the LoD-rewritten rules).
#include "cli.hpp"
#include "core/files.hpp"

#include "graph/graph.hpp"
#include "resolve/program.hpp"

#include <cstdio>
#include <map>

namespace proclod::cli {
namespace {

void print_summary(const Model& m, const std::string& out) {
    std::map<std::string, std::size_t> inserts;
    for (const Leaf& l : m.leaves)
        if (l.asset >= 0 && l.part == 0) ++inserts[m.assets[std::size_t(l.asset)]];
    Box3 b = m.bounds();
    vec3 sz = b.size();
    std::printf("derived %llu shapes, %zu leaves, %llu triangles in %.3f s\n",
                (unsigned long long)m.stats.shapes, m.leaves.size(), (unsigned long long)m.triangle_count(),
                m.stats.seconds);
    std::printf("bounding box %.2f x %.2f x %.2f m\n", sz.x, sz.y, sz.z);
    for (const auto& [path, n] : inserts) std::printf("  %6zu x %s\n", n, path.c_str());
    if (!out.empty()) std::printf("wrote %s\n", out.c_str());
}

class DeriveCommand : public Command {
public:
    CLI::App* add(CLI::App& app) override {
        auto* cmd = app.add_subcommand("derive", "derive buildings from lots and write glTF/GLB or OBJ");
        cmd->add_option("rules", rules_, "CGA rule file")->required()->check(CLI::ExistingFile);
        add_lot_options(cmd, lots_);
        cmd->add_option("-o,--output", out_, "output file: .glb (default), .gltf or .obj");
        cmd->add_option("--stats", stats_, "write statistics as JSON");
        add_model_options(cmd, gltf_);
        add_derive_options(cmd, derive_, kAllDeriveOptions);
        cmd->add_flag("--strict", strict_, "treat warnings as errors");
        return cmd;
    }

    int run(Diagnostics& diags) override {
        diags.set_strict(strict_);
        if (!finish_derive_args(derive_)) return 2;
        if (out_.empty()) out_ = "out.glb";
        if (!output_writable("-o", out_, true) || !output_writable("--stats", stats_)) return 1;
        int rc = 0;
        const std::vector<Lot> lots = make_lots(lots_, derive_.options.limits, diags, rc);
        if (rc) return rc;
        const DeriveOptions& o = derive_.options;
        auto program = load_program(rules_, diags, o.allowed_roots, o.limits);
        if (!program || diags.has_errors()) {
            std::fprintf(stderr, "proclod: %d error(s); nothing derived\n", diags.error_count());
            return 1;
        }
        if (!check_attr_overrides(*program, derive_)) return 2;
        Model model = derive(*program, lots, o, diags);
        // Errors in the derivation (limits, assets, --attr, --start) write nothing.
        const bool derived = !diags.has_errors();
        const bool wrote = derived && write_model(model, out_, diags, gltf_);
        const bool stats_ok = wrote && (stats_.empty() || write_stats(model, diags, stats_));
        print_summary(model, wrote ? out_ : std::string());
        if (!derived) return nothing_written(diags);
        print_counts(diags);
        return stats_ok ? finish(diags) : 1;
    }

private:
    std::string rules_, out_, stats_;
    LotOptions lots_;
    DeriveArgs derive_;
    GltfOptions gltf_;
    bool strict_ = false;
};

class CheckCommand : public Command {
public:
    CLI::App* add(CLI::App& app) override {
        auto* cmd = app.add_subcommand("check", "parse and resolve rule files without deriving");
        cmd->add_option("files", files_, "CGA rule files")->required()->check(CLI::ExistingFile);
        cmd->add_flag("--strict", strict_, "treat warnings as errors");
        return cmd;
    }

    int run(Diagnostics& diags) override {
        diags.set_strict(strict_);
        for (const std::string& f : files_) load_program(f, diags);
        std::fprintf(stderr, "checked %zu file(s): %d error(s), %d warning(s)\n", files_.size(), diags.error_count(),
                     diags.warning_count());
        return finish(diags);
    }

private:
    std::vector<std::string> files_;
    bool strict_ = false;
};

class GraphCommand : public Command {
public:
    CLI::App* add(CLI::App& app) override {
        auto* cmd = app.add_subcommand("graph", "print the rule graph");
        cmd->add_option("rules", rules_, "CGA rule file")->required()->check(CLI::ExistingFile);
        cmd->add_option("--dot", dot_file_, "print Graphviz DOT (the default format), or write it to a file")
            ->expected(0, 1);
        cmd->add_option("-o,--output", out_, "write to a file instead of standard output");
        cmd->add_option("--start", start_, "start rule");
        cmd->add_option("--config", config_, "LoD configuration (TOML): show the LoD-rewritten graph")
            ->check(CLI::ExistingFile);
        cmd->add_option("--rewritten", rewritten_,
                        "with --config: write the rewritten rules as CGA (and the imported rule files beside it, "
                        "at their relative paths)");
        return cmd;
    }

    int run(Diagnostics& diags) override {
        const std::string& target = !dot_file_.empty() ? dot_file_ : out_;
        if (!output_writable(dot_file_.empty() ? "-o" : "--dot", target) ||
            !output_writable("--rewritten", rewritten_))
            return 1;
        if (config_.empty()) {
            auto program = load_program(rules_, diags);
            if (!program || diags.has_errors()) return 1;
            const int start = program->start_rule(start_, diags);
            if (diags.has_errors()) return 1;
            return emit(RuleGraph::build(*program, start).dot(), target, diags) ? 0 : 1;
        }
        LodPipeline lp;
        if (!prepare_lod(rules_, config_, start_, lp, diags)) return 1;
        const int start = lp.rewritten->start_rule(start_, diags);
        if (diags.has_errors()) return nothing_written(diags);
        if (!rewritten_.empty() && !write_rewritten_rules(lp, rewritten_, diags)) return 1;
        if (!emit(RuleGraph::build(*lp.rewritten, start).dot(), target, diags)) return 1;
        if (!target.empty()) print_rewrite(lp);
        return finish(diags);
    }

private:
    /// The DOT text to standard output, or atomically to `target`.
    static bool emit(const std::string& dot, const std::string& target, Diagnostics& diags) {
        if (!target.empty()) return write_file_atomic(target, dot, diags);
        std::fwrite(dot.data(), 1, dot.size(), stdout);
        return true;
    }

    std::string rules_, out_, start_, config_, rewritten_, dot_file_;
};

class TagsCommand : public Command {
public:
    CLI::App* add(CLI::App& app) override {
        auto* cmd = app.add_subcommand("tags", "list every semantic tag a product can carry");
        cmd->add_option("rules", rules_, "CGA rule file")->required()->check(CLI::ExistingFile);
        cmd->add_option("--start", start_, "start rule");
        return cmd;
    }

    int run(Diagnostics& diags) override {
        auto program = load_program(rules_, diags);
        if (!program || diags.has_errors()) return 1;
        const int start = program->start_rule(start_, diags);
        if (diags.has_errors()) return 1;
        for (const std::string& t : RuleGraph::build(*program, start).all_tags()) std::printf("%s\n", t.c_str());
        return 0;
    }

private:
    std::string rules_, start_;
};

}  // namespace

std::unique_ptr<Command> derive_command() { return std::make_unique<DeriveCommand>(); }
std::unique_ptr<Command> check_command() { return std::make_unique<CheckCommand>(); }
std::unique_ptr<Command> graph_command() { return std::make_unique<GraphCommand>(); }
std::unique_ptr<Command> tags_command() { return std::make_unique<TagsCommand>(); }

}  // namespace proclod::cli
