// proclod derive, check, graph and tags: the rules without LoD (graph also
// shows the LoD-rewritten rules).
#include "cli.hpp"
#include "core/files.hpp"
#include "outputs.hpp"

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
        cmd->add_option("-o,--output", out_,
                        "output file: .glb, .gltf or .obj (default out.glb, none when only --stats is given)");
        cmd->add_option("--stats", stats_, "write statistics as JSON");
        add_model_options(cmd, gltf_);
        add_derive_options(cmd, derive_, kAllDeriveOptions);
        cmd->add_flag("--strict", strict_, "treat warnings as errors");
        return cmd;
    }

    int run(Diagnostics& diags) override {
        diags.set_strict(strict_);
        if (!finish_derive_args(derive_)) return 2;
        // Only what is named is written: out.glb when no output is named at all.
        if (out_.empty() && stats_.empty()) out_ = "out.glb";
        RunFiles files;
        declare_inputs(files, "the rule file", rules_, lots_);
        files.output("-o", out_, RunFiles::kModel);
        files.output("--stats", stats_);
        if (int rc = files.check()) return rc;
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
        if (int clash = files.check_read("imported rule file", program_files(*program))) return clash;
        Model model = derive(*program, lots, o, diags);
        write_prints(model);
        if (int clash = files.check_read("asset", asset_files(model))) return clash;
        // Errors in the derivation (limits, assets, --attr, --start) write
        // nothing; neither does a model or statistics that cannot be written
        // whole: the model and the statistics are renamed into place together.
        if (!diags.has_errors() && (out_.empty() || files.stage_model(model, out_, diags, gltf_)) &&
            !stats_.empty()) {
            if (check_model_numbers(model, stats_, diags))
                files.stage_json(stats_, nlohmann::ordered_json::parse(stats_json(model, diags)), diags);
        }
        print_summary(model, std::string());
        if (!files.commit(diags)) return nothing_written(diags);
        print_counts(diags);
        return finish(diags);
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
        RunFiles files;
        files.input("the rule file", rules_);
        files.input("--config", config_);
        files.output(dot_file_.empty() ? "-o" : "--dot", target);
        files.output("--rewritten", rewritten_);
        if (int rc = files.check()) return rc;
        if (config_.empty()) {
            auto program = load_program(rules_, diags);
            if (!program || diags.has_errors()) return 1;
            if (int clash = files.check_read("imported rule file", program_files(*program))) return clash;
            const int start = program->start_rule(start_, diags);
            if (diags.has_errors()) return 1;
            return emit(RuleGraph::build(*program, start).dot(), target, files, diags) ? 0 : 1;
        }
        LodPipeline lp;
        if (!prepare_lod(rules_, config_, start_, lp, diags)) return 1;
        if (int clash = files.check_read("imported rule file", program_files(*lp.original))) return clash;
        const int start = lp.rewritten->start_rule(start_, diags);
        if (diags.has_errors()) return nothing_written(diags);
        if (int rc = stage_rewritten(lp, rewritten_, files, diags)) return rc;
        if (!emit(RuleGraph::build(*lp.rewritten, start).dot(), target, files, diags)) return nothing_written(diags);
        if (!target.empty()) print_rewrite(lp);
        return finish(diags);
    }

private:
    /// The DOT text to standard output, or to `target` with the other
    /// outputs of the run (committed here).
    static bool emit(const std::string& dot, const std::string& target, RunFiles& files, Diagnostics& diags) {
        if (!target.empty()) return files.stage_bytes(target, dot, diags) && files.commit(diags);
        if (!files.commit(diags)) return false;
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
