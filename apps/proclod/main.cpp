// proclod: procedural architecture with customizable level of detail.
//
// Commands:
//   derive RULES.cga   derive lots with the rules and write glTF/OBJ (+ stats)
//   check FILES...     parse and resolve rule files, print diagnostics
//   graph RULES.cga    the rule graph as Graphviz DOT
//   tags RULES.cga     every semantic tag a product can carry
// Exit codes: 0 success, 1 errors in the input (diagnostics printed),
// 2 wrong command-line usage.
#include "proclod/derive.hpp"
#include "proclod/graph.hpp"
#include "proclod/io.hpp"
#include "proclod/parser.hpp"
#include "proclod/program.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <map>
#include <regex>

using namespace proclod;

namespace {

struct LotOptions {
    std::string lot = "20x30";
    std::string lots_file;
};

bool parse_lot_size(const std::string& text, double& w, double& d) {
    static const std::regex re(R"(^\s*([0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)\s*[xX]\s*([0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)\s*$)");
    std::smatch m;
    if (!std::regex_match(text, m, re)) return false;
    w = std::stod(m[1]);
    d = std::stod(m[2]);
    return w > 0 && d > 0 && std::isfinite(w) && std::isfinite(d);
}

int finish(const Diagnostics& diags) { return diags.has_errors() ? 1 : 0; }

std::vector<Lot> make_lots(const LotOptions& lo, Diagnostics& diags, bool& ok) {
    ok = true;
    if (!lo.lots_file.empty()) {
        std::vector<Lot> lots = read_lots(lo.lots_file, diags);
        if (lots.empty()) {
            diags.error(SourceLoc{intern_path(lo.lots_file), 0, 0}, "no usable lots in the file");
            ok = false;
        }
        return lots;
    }
    double w = 0, d = 0;
    if (!parse_lot_size(lo.lot, w, d)) {
        std::cerr << "proclod: error: --lot expects WIDTHxDEPTH with positive sizes in metres, e.g. 20x30 (got '"
                  << lo.lot << "')\n";
        ok = false;
        return {};
    }
    Lot lot = rectangle_lot(w, d);
    lot.name = "lot " + lo.lot;
    return {lot};
}

void print_summary(const Model& m, const std::string& out) {
    std::map<std::string, std::size_t> inserts;
    for (const Leaf& l : m.leaves)
        if (l.asset >= 0) ++inserts[m.assets[std::size_t(l.asset)]];
    Box3 b = m.bounds();
    vec3 sz = b.size();
    std::printf("derived %llu shapes, %zu leaves, %llu triangles in %.3f s\n",
                (unsigned long long)m.stats.shapes, m.leaves.size(), (unsigned long long)m.triangle_count(),
                m.stats.seconds);
    std::printf("bounding box %.2f x %.2f x %.2f m\n", sz.x, sz.y, sz.z);
    for (const auto& [path, n] : inserts) std::printf("  %6zu x %s\n", n, path.c_str());
    if (!out.empty()) std::printf("wrote %s\n", out.c_str());
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"proclod: procedural architecture with customizable level of detail"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "proclod 0.1.0");

    // derive
    auto* derive_cmd = app.add_subcommand("derive", "derive buildings from lots and write glTF/GLB or OBJ");
    std::string rules, out, stats_path;
    LotOptions lot_opts;
    DeriveOptions dopt;
    std::vector<std::string> attr_list;
    bool strict = false;
    derive_cmd->add_option("rules", rules, "CGA rule file")->required()->check(CLI::ExistingFile);
    derive_cmd->add_option("--lot", lot_opts.lot, "lot rectangle WIDTHxDEPTH in metres (default 20x30)");
    derive_cmd->add_option("--lots", lot_opts.lots_file, "lots from a GeoJSON or OBJ file")->check(CLI::ExistingFile);
    derive_cmd->add_option("-o,--output", out, "output file: .glb (default), .gltf or .obj");
    derive_cmd->add_option("--stats", stats_path, "write statistics as JSON");
    derive_cmd->add_option("--seed", dopt.seed, "random seed (default 0)");
    derive_cmd->add_option("--start", dopt.start_rule, "start rule (default: @StartRule, else Lot, else the first rule)");
    derive_cmd->add_option("--attr", attr_list, "override an attribute: name=value (repeatable)");
    derive_cmd->add_option("--max-depth", dopt.max_depth, "limit of nested rule applications (default 200)")
        ->check(CLI::Range(1, 100000));
    derive_cmd->add_option("--max-shapes", dopt.max_shapes, "limit of shapes per run (default 20000000)")
        ->check(CLI::Range(std::uint64_t(1), std::uint64_t(1) << 40));
    derive_cmd->add_option("--threads", dopt.threads, "worker threads (default: all cores)")->check(CLI::Range(0, 1024));
    derive_cmd->add_option("--assets", dopt.asset_root, "directory asset paths are relative to (default: the rule file's)");
    derive_cmd->add_flag("--strict", strict, "treat warnings as errors");

    // check
    auto* check_cmd = app.add_subcommand("check", "parse and resolve rule files without deriving");
    std::vector<std::string> check_files;
    bool check_strict = false;
    check_cmd->add_option("files", check_files, "CGA rule files")->required()->check(CLI::ExistingFile);
    check_cmd->add_flag("--strict", check_strict, "treat warnings as errors");

    // graph
    auto* graph_cmd = app.add_subcommand("graph", "print the rule graph");
    std::string graph_rules, graph_out, graph_start;
    bool graph_dot = false;
    graph_cmd->add_option("rules", graph_rules, "CGA rule file")->required()->check(CLI::ExistingFile);
    graph_cmd->add_flag("--dot", graph_dot, "print Graphviz DOT (the default format)");
    graph_cmd->add_option("-o,--output", graph_out, "write to a file instead of standard output");
    graph_cmd->add_option("--start", graph_start, "start rule");

    // tags
    auto* tags_cmd = app.add_subcommand("tags", "list every semantic tag a product can carry");
    std::string tags_rules, tags_start;
    tags_cmd->add_option("rules", tags_rules, "CGA rule file")->required()->check(CLI::ExistingFile);
    tags_cmd->add_option("--start", tags_start, "start rule");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }

    Diagnostics diags;
    diags.set_echo(&std::cerr);

    if (*derive_cmd) {
        diags.set_strict(strict);
        for (const std::string& a : attr_list) {
            auto eq = a.find('=');
            if (eq == std::string::npos || eq == 0) {
                std::cerr << "proclod: error: --attr expects name=value (got '" << a << "')\n";
                return 2;
            }
            dopt.attrs[a.substr(0, eq)] = a.substr(eq + 1);
        }
        if (out.empty()) out = "out.glb";
        bool lots_ok = true;
        std::vector<Lot> lots = make_lots(lot_opts, diags, lots_ok);
        if (!lots_ok) return lot_opts.lots_file.empty() ? 2 : 1;
        auto program = load_program(rules, diags);
        if (!program || diags.has_errors()) {
            std::cerr << "proclod: " << diags.error_count() << " error(s); nothing derived\n";
            return 1;
        }
        Model model = derive(*program, lots, dopt, diags);
        bool wrote = write_model(model, out, diags);
        if (!stats_path.empty()) write_stats(model, diags, stats_path);
        print_summary(model, wrote ? out : std::string());
        if (diags.warning_count() || diags.error_count())
            std::fprintf(stderr, "%d warning(s), %d error(s)\n", diags.warning_count(), diags.error_count());
        return finish(diags);
    }

    if (*check_cmd) {
        diags.set_strict(check_strict);
        int files_with_errors = 0;
        for (const std::string& f : check_files) {
            int before = diags.error_count();
            load_program(f, diags);
            if (diags.error_count() > before) ++files_with_errors;
        }
        std::fprintf(stderr, "checked %zu file(s): %d error(s), %d warning(s)\n", check_files.size(),
                     diags.error_count(), diags.warning_count());
        return finish(diags);
    }

    if (*graph_cmd || *tags_cmd) {
        const std::string& path = *graph_cmd ? graph_rules : tags_rules;
        auto program = load_program(path, diags);
        if (!program || diags.has_errors()) return 1;
        int start = program->start_rule(*graph_cmd ? graph_start : tags_start, diags);
        if (diags.has_errors()) return 1;
        RuleGraph g = RuleGraph::build(*program, start);
        if (*tags_cmd) {
            for (const std::string& t : g.all_tags()) std::printf("%s\n", t.c_str());
            return 0;
        }
        std::string dot = g.dot();
        if (graph_out.empty()) {
            std::fwrite(dot.data(), 1, dot.size(), stdout);
            return 0;
        }
        return write_file_atomic(graph_out, dot, diags) ? 0 : 1;
    }
    return 0;
}
