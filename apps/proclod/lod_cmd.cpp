// proclod lod and bench: the LoD-rewritten rules derived once and
// re-evaluated per camera frame, and the LoD strategies side by side.
#include "cli.hpp"
#include "core/files.hpp"
#include "core/paths.hpp"
#include "outputs.hpp"

#include "lod_bench.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <optional>

namespace proclod::cli {
namespace {

nlohmann::ordered_json frame_json(int frame, const FrameStats& s) {
    return {{"frame", frame},       {"triangles", s.triangles}, {"lod_triangles", s.lod_triangles},
            {"full", s.full},       {"reduced", s.reduced},     {"impostor", s.impostor},
            {"culled", s.culled},   {"groups", s.groups},       {"seconds", s.seconds}};
}

/// Triangles per LoD level and a histogram of group keeps (10 bins).
void add_frame_detail(nlohmann::ordered_json& j, const Model& frame, const FrameChoice& choice) {
    std::map<std::int32_t, std::uint64_t> per_level;
    std::optional<std::uint64_t> impostor;
    for (const Leaf& l : frame.leaves) {
        if (l.lod_kind == Leaf::LodKind::None || l.mesh < 0) continue;
        const std::uint64_t tris = frame.meshes[std::size_t(l.mesh)].triangle_count();
        if (l.lod_kind == Leaf::LodKind::Impostor) impostor = impostor.value_or(0) + tris;
        else per_level[l.level] += tris;
    }
    nlohmann::ordered_json levels = nlohmann::ordered_json::object();
    if (impostor) levels["impostor"] = *impostor;
    for (const auto& [level, tris] : per_level) levels[std::to_string(level)] = tris;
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

/// The usage error of a bad --frames; returns the exit code 2.
int frames_usage(const std::string& frames, const LodConfig& config) {
    std::cerr << "proclod: error: --frames expects N or A:B within the camera path's " << config.frame_count()
              << " frame(s) (got '" << frames << "')\n";
    return 2;
}

class LodCommand : public Command {
public:
    CLI::App* add(CLI::App& app) override {
        auto* cmd = app.add_subcommand("lod", "derive with automatic LoD for a camera (or a camera path)");
        cmd->add_option("rules", rules_, "CGA rule file")->required()->check(CLI::ExistingFile);
        cmd->add_option("--config", config_, "LoD configuration (TOML)")->required()->check(CLI::ExistingFile);
        add_lot_options(cmd, lots_);
        cmd->add_option("-o,--output", out_, "write the frame's model: .glb, .gltf or .obj (one frame)");
        cmd->add_option("--out-pattern", out_pattern_, "write every frame's model, e.g. out_%04d.glb");
        add_model_options(cmd, gltf_);
        cmd->add_option("--stats", stats_, "write statistics as JSON (per frame figures under lod.frames)");
        cmd->add_option("--frames", frames_, "camera path frame N or range A:B (default: 0)");
        cmd->add_option("--strategy", strategy_,
                        "ours (default: derive once, cached levels) or standard "
                        "(derive and reduce everything per frame)")
            ->check(CLI::IsMember({"ours", "standard"}));
        cmd->add_option("--cache", cache_, "directory of reduced assets (default $XDG_CACHE_HOME/proclod)");
        cmd->add_flag("--no-cache", no_cache_, "keep reduced assets in memory only");
        cmd->add_option("--rewritten", rewritten_,
                        "also write the rewritten rules as CGA (and the imported rule files beside it, at their "
                        "relative paths)");
        add_derive_options(cmd, derive_, kAllDeriveOptions);
        cmd->add_flag("--strict", strict_, "treat warnings as errors");
        return cmd;
    }

    int run(Diagnostics& diags) override;

private:
    std::string rules_, config_, out_, out_pattern_, stats_, frames_, strategy_ = "ours", cache_, rewritten_;
    LotOptions lots_;
    DeriveArgs derive_;
    GltfOptions gltf_;
    bool no_cache_ = false, strict_ = false;
};

/// The name of every frame's file (--out-pattern), one distinct file per
/// frame; false (a usage error printed, naming the frames that clash) when
/// two frames would write the same file.
bool frame_paths(const std::string& pattern, int first, int last, std::vector<std::string>& out) {
    std::map<std::string, int> frame_of;  // file identity -> first frame
    for (int i = first; i <= last; ++i) {
        std::string path;
        if (!format_pattern(pattern, i, path)) return false;
        const auto [at, fresh] = frame_of.try_emplace(file_identity(path), i);
        if (!fresh) {
            std::cerr << "proclod: error: --out-pattern '" << pattern << "' gives frames " << at->second << " and "
                      << i << " the same file '" << path
                      << "'; it needs a %d that tells every frame apart (e.g. out_%04d.glb)\n";
            return false;
        }
        out.push_back(std::move(path));
    }
    return true;
}

int LodCommand::run(Diagnostics& diags) {
    if (!finish_derive_args(derive_)) return 2;
    const DeriveOptions& o = derive_.options;
    diags.set_strict(strict_);
    std::string probe;
    if (!out_pattern_.empty() && !format_pattern(out_pattern_, 0, probe)) {
        std::cerr << "proclod: error: --out-pattern needs one %d (e.g. out_%04d.glb), got '" << out_pattern_
                  << "' (a width of at most " << kMaxPatternWidth << ")\n";
        return 2;
    }
    // Every output against every input and every other output, before any work.
    RunFiles files;
    declare_inputs(files, "the rule file", rules_, lots_);
    files.input("--config", config_);
    files.output("-o", out_, RunFiles::kModel);
    files.output("--stats", stats_);
    files.output("--rewritten", rewritten_);
    if (int rc = files.check()) return rc;
    int rc = 0;
    const std::vector<Lot> lots = make_lots(lots_, derive_.options.limits, diags, rc);
    if (rc) return rc;
    LodPipeline lp;
    if (!prepare_lod(rules_, config_, o.start_rule, lp, diags, o.allowed_roots, o.limits)) {
        std::fprintf(stderr, "proclod: %d error(s); nothing derived\n", diags.error_count());
        return 1;
    }
    if (!check_attr_overrides(*lp.rewritten, derive_)) return 2;
    int first = 0, last = 0;
    if (!frames_.empty() && !parse_frames(frames_, lp.config.frame_count(), first, last))
        return frames_usage(frames_, lp.config);
    if (!out_.empty() && last > first) {
        std::cerr << "proclod: error: -o writes one frame; pick it with --frames N, or use --out-pattern\n";
        return 2;
    }
    std::vector<std::string> frame_files;  // per frame, first..last
    if (!out_pattern_.empty()) {
        if (!frame_paths(out_pattern_, first, last, frame_files)) return 2;
        for (int i = first; i <= last; ++i)
            files.output("--out-pattern (frame " + std::to_string(i) + ")", frame_files[std::size_t(i - first)],
                         RunFiles::kModel);
    }
    if (int clash = files.check_read("imported rule file", program_files(*lp.original))) return clash;
    print_rewrite(lp);

    LodSettings settings = lod_settings(lp.config);
    const std::string cache_dir = no_cache_ ? std::string() : cache_folder(cache_, lp.config);
    // Impostor images: in the cache; with --no-cache, baked into a private
    // folder removed at exit (glTF embeds them). An OBJ's MTL names its
    // images by path, which that folder would not keep: untextured then.
    const bool obj_output = lower_extension(out_.empty() ? out_pattern_ : out_) == ".obj";
    std::unique_ptr<PrivateFolder> private_impostors;
    if (!cache_dir.empty()) {
        settings.impostor_dir = impostor_folder(cache_dir);
    } else if (!obj_output) {  // --no-cache, or no cache folder at all (no HOME)
        private_impostors = std::make_unique<PrivateFolder>("impostors");
        settings.impostor_dir = private_impostors->path();
    }
    bool warned_untextured = false;
    LevelCache cache(strategy_ == "ours" ? cache_dir : std::string());
    std::unique_ptr<LodScene> scene;
    double setup = 0.0;
    if (strategy_ == "ours") {
        const auto t0 = std::chrono::steady_clock::now();
        Model model = derive(*lp.rewritten, lots, o, diags);
        write_prints(model);
        std::printf("derived %llu shapes, %zu leaves, %zu LoD groups in %.3f s (once for every frame)\n",
                    (unsigned long long)model.stats.shapes, model.leaves.size(), model.lod_groups.size(),
                    model.stats.seconds);
        if (int clash = files.check_read("asset", asset_files(model))) return clash;
        scene = std::make_unique<LodScene>(std::move(model), settings, cache, diags);
        setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    if (diags.has_errors()) return nothing_written(diags);

    nlohmann::ordered_json frames = nlohmann::ordered_json::array();
    nlohmann::ordered_json detail;
    Model last_model;
    // Every frame's model, the statistics and the rewritten rules are staged
    // in `files` and renamed into place together once all frames succeeded.
    for (int i = first; i <= last; ++i) {
        const Camera cam = lp.config.camera_at_frame(i);
        const std::string path = !out_pattern_.empty() ? frame_files[std::size_t(i - first)] : out_;
        const bool want_model = !path.empty() || (!stats_.empty() && i == last);
        FrameStats s;
        Model frame;
        FrameChoice choice;
        if (scene) {
            choice = scene->evaluate(*lp.keep, cam, diags);
            s = choice.stats;
            // Images only for a model that is written (not for statistics).
            if (!path.empty() && s.impostor > 0 && !settings.impostor_dir.empty())
                bake_missing_impostors(scene->model(), settings.impostor_dir, diags);
            if (want_model) frame = scene->build(choice, diags);
        } else {
            s = standard_lod_frame(*lp.rewritten, lots, o, *lp.keep, cam, settings, diags,
                                   want_model ? &frame : nullptr);
            if (want_model)
                if (int clash = files.check_read("asset", asset_files(frame))) return clash;
            // Every frame derives again: its prints are said once, with the first frame's model.
            if (want_model && i == first) write_prints(frame);
        }
        if (!path.empty() && s.impostor > 0 && settings.impostor_dir.empty() && !warned_untextured) {
            warned_untextured = true;
            diags.warning({}, std::string(no_cache_ ? "--no-cache" : "no cache folder") +
                                  " with OBJ output: impostor images are not kept, so the impostors are written "
                                  "untextured (use --cache DIR, or .glb/.gltf, which embed the images)");
        }
        std::printf("frame %d: %llu triangles (%llu in LoD products): %llu full, %llu reduced, %llu impostor, "
                    "%llu culled; %.2f ms\n",
                    i, (unsigned long long)s.triangles, (unsigned long long)s.lod_triangles,
                    (unsigned long long)s.full, (unsigned long long)s.reduced, (unsigned long long)s.impostor,
                    (unsigned long long)s.culled, s.seconds * 1e3);
        frames.push_back(frame_json(i, s));
        if (!path.empty() && !diags.has_errors()) files.stage_model(frame, path, diags, gltf_);
        if (diags.has_errors()) break;
        if (i == last && !stats_.empty()) {
            if (scene) add_frame_detail(detail, frame, choice);
            last_model = std::move(frame);
        }
    }
    if (diags.has_errors()) return nothing_written(diags);
    if (!stats_.empty() && check_model_numbers(last_model, stats_, diags)) {
        auto j = nlohmann::ordered_json::parse(stats_json(last_model, diags));
        nlohmann::ordered_json lod = frames.back();
        lod.erase("frame");
        lod["strategy"] = strategy_;
        lod["setup_seconds"] = setup;
        for (auto it = detail.begin(); it != detail.end(); ++it) lod[it.key()] = it.value();
        lod["frames"] = frames;
        j["lod"] = lod;
        files.stage_json(stats_, j, diags);
    }
    if (diags.has_errors()) return nothing_written(diags);
    if (int rc = stage_rewritten(lp, rewritten_, files, diags)) return rc == 1 ? nothing_written(diags) : rc;
    if (!files.commit(diags)) return nothing_written(diags);
    if (scene) {
        const LevelCacheStats cs = cache.stats();
        std::printf("reduction cache: %llu built, %llu from disk, %llu from memory%s%s\n",
                    (unsigned long long)cs.builds, (unsigned long long)cs.disk_hits,
                    (unsigned long long)cs.memory_hits, cache_dir.empty() ? "" : " in ", cache_dir.c_str());
    }
    print_counts(diags);
    return finish(diags);
}

class BenchCommand : public Command {
public:
    CLI::App* add(CLI::App& app) override {
        auto* cmd = app.add_subcommand("bench", "LoD strategies side by side on the same camera frames");
        cmd->add_option("rules", rules_, "CGA rule file")->required()->check(CLI::ExistingFile);
        cmd->add_option("--config", config_, "LoD configuration (TOML)")->required()->check(CLI::ExistingFile);
        add_lot_options(cmd, lots_);
        cmd->add_option("--frames", frames_, "frames A:B of the camera path (default: all)");
        cmd->add_option("--strategies", strategies_,
                        "comma-separated: ours,standard,engine (default), and draw (a frame's draw list) or build "
                        "(a frame's model, meshes copied)");
        add_int_option(cmd, "--standard-frames", standard_frames_, "frames the standard strategy runs (default: all)",
                       1, 1000000);
        cmd->add_option("--json", json_, "write the figures as JSON");
        cmd->add_option("--cache", cache_, "level cache folder for ours (default: memory only)");
        add_derive_options(cmd, derive_, kAllDeriveOptions);
        return cmd;
    }

    int run(Diagnostics& diags) override;

private:
    std::string rules_, config_, frames_, json_, strategies_ = "ours,standard,engine", cache_;
    int standard_frames_ = -1;
    LotOptions lots_;
    DeriveArgs derive_;
};

int BenchCommand::run(Diagnostics& diags) {
    if (!finish_derive_args(derive_)) return 2;
    BenchOptions bo;
    bo.strategies.clear();
    for (std::size_t a = 0; a <= strategies_.size();) {
        std::size_t b = strategies_.find(',', a);
        if (b == std::string::npos) b = strategies_.size();
        const std::string s = strategies_.substr(a, b - a);
        if (s != "ours" && s != "standard" && s != "engine" && s != "draw" && s != "build") {
            std::cerr << "proclod: error: --strategies takes ours, standard, engine, draw and build (got '" << s
                      << "')\n";
            return 2;
        }
        bo.strategies.push_back(s);
        a = b + 1;
    }
    const DeriveOptions& o = derive_.options;
    RunFiles files;
    declare_inputs(files, "the rule file", rules_, lots_);
    files.input("--config", config_);
    files.output("--json", json_);
    if (int rc = files.check()) return rc;
    int rc = 0;
    const std::vector<Lot> lots = make_lots(lots_, derive_.options.limits, diags, rc);
    if (rc) return rc;
    LodPipeline lp;
    if (!prepare_lod(rules_, config_, o.start_rule, lp, diags, o.allowed_roots, o.limits)) return 1;
    if (int clash = files.check_read("imported rule file", program_files(*lp.original))) return clash;
    if (!check_attr_overrides(*lp.rewritten, derive_)) return 2;
    int first = 0, last = lp.config.frame_count() - 1;
    if (!frames_.empty() && !parse_frames(frames_, lp.config.frame_count(), first, last))
        return frames_usage(frames_, lp.config);
    bo.first_frame = first;
    bo.last_frame = last;
    bo.standard_frames = standard_frames_;
    LevelCache cache(cache_);
    const std::vector<StrategyResult> results =
        run_lod_bench(lp, lots, o, lod_settings(lp.config), cache, bo, diags);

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
    if (diags.has_errors()) return nothing_written(diags);
    if (!json_.empty()) {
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
        if (!files.stage_json(json_, j, diags)) return nothing_written(diags);
    }
    if (!files.commit(diags)) return nothing_written(diags);
    return finish(diags);
}

}  // namespace

std::unique_ptr<Command> lod_command() { return std::make_unique<LodCommand>(); }
std::unique_ptr<Command> bench_command() { return std::make_unique<BenchCommand>(); }

}  // namespace proclod::cli
