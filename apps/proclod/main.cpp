// proclod: procedural architecture with customizable level of detail.
//
// Commands:
//   derive RULES.cga   derive lots with the rules and write glTF/OBJ (+ stats)
//   check FILES...     parse and resolve rule files, print diagnostics
//   graph RULES.cga    the rule graph as Graphviz DOT
//   tags RULES.cga     every semantic tag a product can carry
//   bench RULES.cga --config lod.toml
//                      LoD strategies side by side on the same frames
//   lod RULES.cga --config lod.toml
//                      derive the LoD-rewritten rules once and write the
//                      model for a camera frame (or report every frame)
// Exit codes: 0 success, 1 errors in the input (diagnostics printed),
// 2 wrong command-line usage.
#include "proclod/derive.hpp"
#include "proclod/graph.hpp"
#include "proclod/io.hpp"
#include "proclod/lod_bench.hpp"
#include "proclod/lod_frame.hpp"
#include "proclod/lod_pipeline.hpp"
#include "proclod/parser.hpp"
#include "proclod/program.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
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

bool parse_frames(const std::string& text, int count, int& first, int& last) {
    static const std::regex re(R"(^\s*([0-9]+)\s*(?::\s*([0-9]+))?\s*$)");
    std::smatch m;
    if (!std::regex_match(text, m, re)) return false;
    first = std::stoi(m[1]);
    last = m[2].matched ? std::stoi(m[2]) : first;
    return first <= last && last < count;
}

void print_rewrite(const LodPipeline& lp) {
    std::printf("LoD rewrite: %d insert(s) replaced, %zu group(s)\n", lp.inserts_replaced, lp.groups.size());
    for (const InsertGroup& g : lp.groups) {
        std::string members;
        for (const std::string& m : g.inserts) members += (members.empty() ? "" : ", ") + m;
        std::printf("  ConditionalLoD at %s -> InsertLoD in %s\n", g.at.c_str(), members.c_str());
    }
    for (const FocusPlacement& f : lp.focus) {
        std::string at;
        for (const std::string& r : f.rules) at += (at.empty() ? "" : ", ") + r;
        std::printf("  Focus %s (\"%s\") at %s\n", f.name.c_str(), f.select.c_str(), at.empty() ? "(nowhere)" : at.c_str());
    }
}

nlohmann::ordered_json frame_json(int frame, const FrameStats& s) {
    return {{"frame", frame},       {"triangles", s.triangles}, {"lod_triangles", s.lod_triangles},
            {"full", s.full},       {"reduced", s.reduced},     {"impostor", s.impostor},
            {"culled", s.culled},   {"groups", s.groups},       {"seconds", s.seconds}};
}

/// --assets A [--assets B ...]: A is where relative asset paths start; all
/// of them may be read from (besides the rule file's folder).
void set_asset_folders(const std::vector<std::string>& dirs, DeriveOptions& o) {
    if (dirs.empty()) return;
    o.asset_root = dirs.front();
    o.allowed_roots = dirs;
}

struct LodRun {
    std::string rules, config, out, out_pattern, stats, frames, strategy = "ours", cache, rewritten;
    LotOptions lots;
    DeriveOptions derive;
    bool no_cache = false, strict = false;
};

/// out_%04d.glb with frame 7 -> out_0007.glb (one integer conversion).
bool format_pattern(const std::string& pattern, int frame, std::string& out) {
    const auto pos = pattern.find('%');
    if (pos == std::string::npos) return false;
    std::size_t end = pos + 1;
    while (end < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[end]))) ++end;
    if (end >= pattern.size() || pattern[end] != 'd' || pattern.find('%', end) != std::string::npos) return false;
    const std::string spec = pattern.substr(pos, end - pos + 1);
    char buf[64];
    std::snprintf(buf, sizeof buf, spec.c_str(), frame);
    out = pattern.substr(0, pos) + buf + pattern.substr(end + 1);
    return true;
}

/// Triangles per LoD level and a histogram of group keeps (10 bins).
void add_frame_detail(nlohmann::ordered_json& j, const Model& frame, const FrameChoice& choice) {
    std::map<std::int32_t, std::uint64_t> per_level;
    for (const Leaf& l : frame.leaves)
        if (l.lod_kind != Leaf::LodKind::None && l.mesh >= 0)
            per_level[l.level] += frame.meshes[std::size_t(l.mesh)].triangle_count();
    nlohmann::ordered_json levels = nlohmann::ordered_json::object();
    for (const auto& [level, tris] : per_level)
        levels[level == LodScene::kImpostor ? std::string("impostor") : std::to_string(level)] = tris;
    j["triangles_per_level"] = levels;
    std::vector<std::uint64_t> bins(11, 0);  // [0,10) ... [90,100), 100; culled apart
    std::uint64_t culled = 0;
    for (float k : choice.keep) {
        if (k < 0) ++culled;
        else ++bins[std::size_t(std::min(10.0f, std::floor(k / 10.0f)))];
    }
    nlohmann::ordered_json hist = nlohmann::ordered_json::object();
    for (int b = 0; b < 10; ++b) hist[std::to_string(b * 10) + "-" + std::to_string(b * 10 + 10)] = bins[std::size_t(b)];
    hist["100"] = bins[10];
    hist["culled"] = culled;
    j["keep_histogram"] = hist;
}

struct BenchRun {
    std::string rules, config, frames, json, strategies = "ours,standard,engine", cache;
    int standard_frames = -1;
    LotOptions lots;
    DeriveOptions derive;
};

int run_bench(BenchRun& r, Diagnostics& diags) {
    bool lots_ok = true;
    std::vector<Lot> lots = make_lots(r.lots, diags, lots_ok);
    if (!lots_ok) return r.lots.lots_file.empty() ? 2 : 1;
    LodPipeline lp;
    if (!prepare_lod(r.rules, r.config, r.derive.start_rule, lp, diags, r.derive.allowed_roots)) return 1;
    BenchOptions bo;
    bo.strategies.clear();
    for (std::size_t a = 0; a <= r.strategies.size();) {
        std::size_t b = r.strategies.find(',', a);
        if (b == std::string::npos) b = r.strategies.size();
        std::string s = r.strategies.substr(a, b - a);
        if (s != "ours" && s != "standard" && s != "engine") {
            std::cerr << "proclod: error: --strategies takes ours, standard and engine (got '" << s << "')\n";
            return 2;
        }
        bo.strategies.push_back(s);
        a = b + 1;
    }
    int first = 0, last = lp.config.frame_count() - 1;
    if (!r.frames.empty() && !parse_frames(r.frames, lp.config.frame_count(), first, last)) {
        std::cerr << "proclod: error: --frames expects N or A:B within the camera path's " << lp.config.frame_count()
                  << " frame(s) (got '" << r.frames << "')\n";
        return 2;
    }
    bo.first_frame = first;
    bo.last_frame = last;
    bo.standard_frames = r.standard_frames;
    LodSettings settings;
    settings.min_keep = lp.config.min_keep;
    settings.levels = lp.config.levels;
    for (const FocusSpec& f : lp.config.focus) settings.focus.push_back(f.name);
    settings.need_level_errors = lp.config.keep.find("ScreenError_LoD") != std::string::npos;
    LevelCache cache(r.cache);
    std::vector<StrategyResult> results = run_lod_bench(lp, lots, r.derive, settings, cache, bo, diags);

    std::printf("%-9s %8s %7s %12s %12s %12s %10s %14s\n", "strategy", "setup s", "frames", "median ms",
                "p10 ms", "p90 ms", "peak MB", "triangles/fr");
    const StrategyResult* ours = nullptr;
    for (const StrategyResult& s : results) {
        if (s.name == "ours") ours = &s;
        std::printf("%-9s %8.3f %7zu %12.4f %12.4f %12.4f %10.1f %14.0f\n", s.name.c_str(), s.setup_seconds,
                    s.frame_seconds.size(), s.median() * 1e3, s.percentile(0.1) * 1e3, s.percentile(0.9) * 1e3,
                    double(s.peak_rss_bytes) / (1 << 20), s.mean_triangles());
    }
    if (ours && ours->median() > 0)
        for (const StrategyResult& s : results)
            if (&s != ours)
                std::printf("%s / ours: %.1fx per frame (medians)\n", s.name.c_str(), s.median() / ours->median());
    if (!r.json.empty()) {
        nlohmann::ordered_json j = nlohmann::ordered_json::array();
        for (const StrategyResult& s : results)
            j.push_back({{"strategy", s.name},
                         {"setup_seconds", s.setup_seconds},
                         {"frames", s.frame_seconds.size()},
                         {"median_seconds", s.median()},
                         {"p10_seconds", s.percentile(0.1)},
                         {"p90_seconds", s.percentile(0.9)},
                         {"peak_rss_bytes", s.peak_rss_bytes},
                         {"mean_triangles", s.mean_triangles()},
                         {"frame_seconds", s.frame_seconds},
                         {"frame_triangles", s.frame_triangles}});
        if (!write_file_atomic(r.json, j.dump(2) + "\n", diags)) return 1;
    }
    return finish(diags);
}

int run_lod(LodRun& r, Diagnostics& diags) {
    diags.set_strict(r.strict);
    bool lots_ok = true;
    std::vector<Lot> lots = make_lots(r.lots, diags, lots_ok);
    if (!lots_ok) return r.lots.lots_file.empty() ? 2 : 1;
    LodPipeline lp;
    if (!prepare_lod(r.rules, r.config, r.derive.start_rule, lp, diags, r.derive.allowed_roots)) {
        std::cerr << "proclod: " << diags.error_count() << " error(s); nothing derived\n";
        return 1;
    }
    int first = 0, last = 0;
    if (!r.frames.empty() && !parse_frames(r.frames, lp.config.frame_count(), first, last)) {
        std::cerr << "proclod: error: --frames expects N or A:B within the camera path's " << lp.config.frame_count()
                  << " frame(s) (got '" << r.frames << "')\n";
        return 2;
    }
    if (!r.out.empty() && last > first) {
        std::cerr << "proclod: error: -o writes one frame; pick it with --frames N, or use --out-pattern\n";
        return 2;
    }
    std::string probe;
    if (!r.out_pattern.empty() && !format_pattern(r.out_pattern, 0, probe)) {
        std::cerr << "proclod: error: --out-pattern needs one %d (e.g. out_%04d.glb), got '" << r.out_pattern << "'\n";
        return 2;
    }
    if (!r.rewritten.empty() && !write_file_atomic(r.rewritten, lp.rewritten_text, diags)) return 1;
    print_rewrite(lp);

    LodSettings settings;
    settings.min_keep = lp.config.min_keep;
    settings.levels = lp.config.levels;
    for (const FocusSpec& f : lp.config.focus) settings.focus.push_back(f.name);
    settings.need_level_errors = lp.config.keep.find("ScreenError_LoD") != std::string::npos;
    const std::string first_out = !r.out.empty() ? r.out : probe;
    if (!first_out.empty())
        settings.impostor_dir = (std::filesystem::path(first_out).parent_path() / "impostors").string();

    const std::string cache_dir = r.no_cache ? std::string()
                                  : !r.cache.empty() ? r.cache
                                  : lp.config.cache_dir ? *lp.config.cache_dir
                                                        : default_cache_dir();
    LevelCache cache(r.strategy == "ours" ? cache_dir : std::string());
    std::unique_ptr<LodScene> scene;
    double setup = 0.0;
    if (r.strategy == "ours") {
        const auto t0 = std::chrono::steady_clock::now();
        Model model = derive(*lp.rewritten, lots, r.derive, diags);
        std::printf("derived %llu shapes, %zu leaves, %zu LoD groups in %.3f s (once for every frame)\n",
                    (unsigned long long)model.stats.shapes, model.leaves.size(), model.lod_groups.size(),
                    model.stats.seconds);
        scene = std::make_unique<LodScene>(std::move(model), settings, cache, diags);
        setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }

    nlohmann::ordered_json frames = nlohmann::ordered_json::array();
    nlohmann::ordered_json detail;
    Model last_model;
    for (int i = first; i <= last; ++i) {
        const Camera cam = lp.config.camera_at_frame(i);
        const bool want_model = !r.out.empty() || !r.out_pattern.empty() || (!r.stats.empty() && i == last);
        FrameStats s;
        Model frame;
        FrameChoice choice;
        if (scene) {
            choice = scene->evaluate(*lp.keep, cam, diags);
            s = choice.stats;
            if (want_model) frame = scene->build(choice, diags);
        } else {
            s = standard_lod_frame(*lp.rewritten, lots, r.derive, *lp.keep, cam, settings, diags,
                                   want_model ? &frame : nullptr);
        }
        std::printf("frame %d: %llu triangles (%llu in LoD products): %llu full, %llu reduced, %llu impostor, "
                    "%llu culled; %.2f ms\n",
                    i, (unsigned long long)s.triangles, (unsigned long long)s.lod_triangles,
                    (unsigned long long)s.full, (unsigned long long)s.reduced, (unsigned long long)s.impostor,
                    (unsigned long long)s.culled, s.seconds * 1e3);
        frames.push_back(frame_json(i, s));
        std::string path = r.out;
        if (!r.out_pattern.empty()) format_pattern(r.out_pattern, i, path);
        if (!path.empty()) {
            if (write_model(frame, path, diags)) std::printf("wrote %s\n", path.c_str());
        }
        if (i == last && !r.stats.empty()) {
            if (scene) add_frame_detail(detail, frame, choice);
            last_model = std::move(frame);
        }
    }
    if (!r.stats.empty()) {
        auto j = nlohmann::ordered_json::parse(stats_json(last_model, diags));
        nlohmann::ordered_json lod = frames.back();
        lod.erase("frame");
        lod["strategy"] = r.strategy;
        lod["setup_seconds"] = setup;
        for (auto it = detail.begin(); it != detail.end(); ++it) lod[it.key()] = it.value();
        lod["frames"] = frames;
        j["lod"] = lod;
        write_file_atomic(r.stats, j.dump(2) + "\n", diags);
    }
    if (scene) {
        const LevelCacheStats cs = cache.stats();
        std::printf("reduction cache: %llu built, %llu from disk, %llu from memory%s%s\n",
                    (unsigned long long)cs.builds, (unsigned long long)cs.disk_hits,
                    (unsigned long long)cs.memory_hits, cache_dir.empty() ? "" : " in ", cache_dir.c_str());
    }
    if (diags.warning_count() || diags.error_count())
        std::fprintf(stderr, "%d warning(s), %d error(s)\n", diags.warning_count(), diags.error_count());
    return finish(diags);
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
    std::vector<std::string> derive_assets;
    derive_cmd->add_option("--assets", derive_assets,
                           "folder asset paths are relative to (default: the rule file's); repeat to allow more "
                           "folders to read assets and imports from");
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
    graph_cmd->add_option("rules", graph_rules, "CGA rule file")->required()->check(CLI::ExistingFile);
    std::string graph_config, graph_rewritten, graph_dot_file;
    graph_cmd->add_option("--dot", graph_dot_file, "print Graphviz DOT (the default format), or write it to a file")
        ->expected(0, 1);
    graph_cmd->add_option("-o,--output", graph_out, "write to a file instead of standard output");
    graph_cmd->add_option("--start", graph_start, "start rule");
    graph_cmd->add_option("--config", graph_config, "LoD configuration (TOML): show the LoD-rewritten graph")
        ->check(CLI::ExistingFile);
    graph_cmd->add_option("--rewritten", graph_rewritten, "with --config: write the rewritten rules as CGA");

    // tags
    auto* tags_cmd = app.add_subcommand("tags", "list every semantic tag a product can carry");
    std::string tags_rules, tags_start;
    tags_cmd->add_option("rules", tags_rules, "CGA rule file")->required()->check(CLI::ExistingFile);
    tags_cmd->add_option("--start", tags_start, "start rule");

    // lod
    auto* lod_cmd = app.add_subcommand("lod", "derive with automatic LoD for a camera (or a camera path)");
    LodRun lod;
    DeriveOptions& lod_dopt = lod.derive;
    std::vector<std::string> lod_attrs;
    lod_cmd->add_option("rules", lod.rules, "CGA rule file")->required()->check(CLI::ExistingFile);
    lod_cmd->add_option("--config", lod.config, "LoD configuration (TOML)")->required()->check(CLI::ExistingFile);
    lod_cmd->add_option("--lot", lod.lots.lot, "lot rectangle WIDTHxDEPTH in metres (default 20x30)");
    lod_cmd->add_option("--lots", lod.lots.lots_file, "lots from a GeoJSON or OBJ file")->check(CLI::ExistingFile);
    lod_cmd->add_option("-o,--output", lod.out, "write the frame's model: .glb, .gltf or .obj (one frame)");
    lod_cmd->add_option("--out-pattern", lod.out_pattern, "write every frame's model, e.g. out_%04d.glb");
    lod_cmd->add_option("--stats", lod.stats, "write statistics as JSON (per frame figures under lod.frames)");
    lod_cmd->add_option("--frames", lod.frames, "camera path frame N or range A:B (default: 0)");
    lod_cmd->add_option("--strategy", lod.strategy, "ours (default: derive once, cached levels) or standard "
                                                    "(derive and reduce everything per frame)")
        ->check(CLI::IsMember({"ours", "standard"}));
    lod_cmd->add_option("--cache", lod.cache, "directory of reduced assets (default $XDG_CACHE_HOME/proclod)");
    lod_cmd->add_flag("--no-cache", lod.no_cache, "keep reduced assets in memory only");
    lod_cmd->add_option("--rewritten", lod.rewritten, "also write the rewritten rules as CGA");
    lod_cmd->add_option("--seed", lod_dopt.seed, "random seed (default 0)");
    lod_cmd->add_option("--start", lod_dopt.start_rule, "start rule");
    lod_cmd->add_option("--attr", lod_attrs, "override an attribute: name=value (repeatable)");
    lod_cmd->add_option("--max-depth", lod_dopt.max_depth, "limit of nested rule applications (default 200)")
        ->check(CLI::Range(1, 100000));
    lod_cmd->add_option("--max-shapes", lod_dopt.max_shapes, "limit of shapes per run (default 20000000)")
        ->check(CLI::Range(std::uint64_t(1), std::uint64_t(1) << 40));
    lod_cmd->add_option("--threads", lod_dopt.threads, "worker threads (default: all cores)")->check(CLI::Range(0, 1024));
    std::vector<std::string> lod_assets;
    lod_cmd->add_option("--assets", lod_assets, "folder asset paths are relative to; repeat to allow more folders");
    lod_cmd->add_flag("--strict", lod.strict, "treat warnings as errors");

    // bench
    auto* bench_cmd = app.add_subcommand("bench", "LoD strategies side by side on the same camera frames");
    BenchRun bench;
    std::vector<std::string> bench_assets;
    bench_cmd->add_option("rules", bench.rules, "CGA rule file")->required()->check(CLI::ExistingFile);
    bench_cmd->add_option("--config", bench.config, "LoD configuration (TOML)")->required()->check(CLI::ExistingFile);
    bench_cmd->add_option("--lot", bench.lots.lot, "lot rectangle WIDTHxDEPTH in metres (default 20x30)");
    bench_cmd->add_option("--lots", bench.lots.lots_file, "lots from a GeoJSON or OBJ file")->check(CLI::ExistingFile);
    bench_cmd->add_option("--frames", bench.frames, "frames A:B of the camera path (default: all)");
    bench_cmd->add_option("--strategies", bench.strategies, "comma-separated: ours,standard,engine (default: all)");
    bench_cmd->add_option("--standard-frames", bench.standard_frames, "frames the standard strategy runs (default: all)")
        ->check(CLI::Range(1, 1000000));
    bench_cmd->add_option("--json", bench.json, "write the figures as JSON");
    bench_cmd->add_option("--cache", bench.cache, "level cache folder for ours (default: memory only)");
    bench_cmd->add_option("--seed", bench.derive.seed, "random seed (default 0)");
    bench_cmd->add_option("--threads", bench.derive.threads, "worker threads (default: all cores)")
        ->check(CLI::Range(0, 1024));
    bench_cmd->add_option("--assets", bench_assets, "folder asset paths are relative to; repeat to allow more");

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
        set_asset_folders(derive_assets, dopt);
        bool lots_ok = true;
        std::vector<Lot> lots = make_lots(lot_opts, diags, lots_ok);
        if (!lots_ok) return lot_opts.lots_file.empty() ? 2 : 1;
        auto program = load_program(rules, diags, dopt.allowed_roots);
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

    if (*graph_cmd && !graph_config.empty()) {
        LodPipeline lp;
        if (!prepare_lod(graph_rules, graph_config, graph_start, lp, diags)) return 1;
        if (!graph_rewritten.empty() && !write_file_atomic(graph_rewritten, lp.rewritten_text, diags)) return 1;
        RuleGraph g = RuleGraph::build(*lp.rewritten, lp.rewritten->start_rule(graph_start, diags));
        std::string dot = g.dot();
        const std::string& target = !graph_dot_file.empty() ? graph_dot_file : graph_out;
        if (target.empty()) {
            std::fwrite(dot.data(), 1, dot.size(), stdout);
        } else {
            if (!write_file_atomic(target, dot, diags)) return 1;
            print_rewrite(lp);
        }
        return finish(diags);
    }

    if (*bench_cmd) {
        set_asset_folders(bench_assets, bench.derive);
        return run_bench(bench, diags);
    }

    if (*lod_cmd) {
        for (const std::string& a : lod_attrs) {
            auto eq = a.find('=');
            if (eq == std::string::npos || eq == 0) {
                std::cerr << "proclod: error: --attr expects name=value (got '" << a << "')\n";
                return 2;
            }
            lod_dopt.attrs[a.substr(0, eq)] = a.substr(eq + 1);
        }
        set_asset_folders(lod_assets, lod_dopt);
        return run_lod(lod, diags);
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
        const std::string& target = !graph_dot_file.empty() ? graph_dot_file : graph_out;
        if (target.empty()) {
            std::fwrite(dot.data(), 1, dot.size(), stdout);
            return 0;
        }
        return write_file_atomic(target, dot, diags) ? 0 : 1;
    }
    return 0;
}
