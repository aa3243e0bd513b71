// proclod render, compare and bake: offscreen pictures of models and LoD
// frames, the fidelity of LoD frames against the full model, and impostor
// images.
#include "cli.hpp"
#include "core/files.hpp"
#include "outputs.hpp"

#include "proclod/image_metrics.hpp"
#include "resolve/program.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <iostream>
#include <optional>

namespace proclod::cli {
namespace {

/// The full model and the LoD scene of a rules + config pair.
struct LodInputs {
    LodPipeline lp;
    std::vector<Lot> lots;
    std::unique_ptr<LevelCache> cache;
    std::unique_ptr<LodScene> scene;
};

/// What render and compare share: rules (or a model), a configuration, lots,
/// derivation options and the picture's settings.
class PictureCommand : public Command {
protected:
    void add_common(CLI::App* cmd) {
        cmd->add_option("--size", size_, "image WIDTHxHEIGHT (default: the camera's resolution)");
        cmd->add_option("--cache", cache_, "level and impostor cache folder");
        add_derive_options(cmd, derive_, kAllDeriveOptions);
    }

    RenderOptions render_options(const Camera& cam) const {
        RenderOptions o;
        o.width = cam.width;
        o.height = cam.height;
        o.color_by = color_by_ == "lod" ? ColorBy::Lod : color_by_ == "tags" ? ColorBy::Tags : ColorBy::None;
        o.wireframe = wireframe_;
        if (ortho_ > 0) {
            o.projection = Projection::Orthographic;
            o.ortho_half_height = ortho_;
        }
        return o;
    }

    /// Loads the rules and configuration, derives the rewritten rules and
    /// builds the LoD scene (baking missing impostor images). Returns an exit
    /// code, 0 when everything is ready.
    /// `check` sees the configuration before anything is derived (the
    /// options that depend on it, --frame, are checked there).
    int prepare_inputs(LodInputs& in, RunFiles& files, Diagnostics& diags,
                       const std::function<int(const LodConfig&)>& check = {}) {
        int rc = 0;
        in.lots = make_lots(lots_, derive_.options.limits, diags, rc);
        if (rc) return rc;
        const DeriveOptions& o = derive_.options;
        if (!prepare_lod(input_, config_, o.start_rule, in.lp, diags, o.allowed_roots, o.limits)) return 1;
        if (int clash = files.check_read("imported rule file", program_files(*in.lp.original))) return clash;
        if (!check_attr_overrides(*in.lp.rewritten, derive_)) return 2;
        if (check)
            if (const int code = check(in.lp.config)) return code;
        LodSettings settings = lod_settings(in.lp.config);
        const std::string cache_dir = cache_folder(cache_, in.lp.config);
        settings.impostor_dir = impostor_folder(cache_dir);
        in.cache = std::make_unique<LevelCache>(cache_dir);
        Model model = derive(*in.lp.rewritten, in.lots, o, diags);
        if (int clash = files.check_read("asset", asset_files(model))) return clash;
        in.scene = std::make_unique<LodScene>(std::move(model), settings, *in.cache, diags);
        bake_missing_impostors(in.scene->model(), settings.impostor_dir, diags);
        return 0;
    }

    std::string input_, config_, out_, size_, color_by_ = "none", frames_, cache_;
    bool wireframe_ = false;
    double ortho_ = 0.0;
    LotOptions lots_;
    DeriveArgs derive_;
};

/// The GL context `command` cannot run without; nullptr after an error.
GlContext* required_gl_context(const char* command, Diagnostics& diags) {
    GlContext* ctx = gl_context(diags);
    if (!ctx) diags.error({}, std::string("proclod ") + command + " needs offscreen OpenGL (EGL); none is available");
    return ctx;
}

/// The camera of a config's frame, marked with the config's whole path.
CameraMarker camera_marker_of(const LodConfig& config, const Camera& camera) {
    CameraMarker m;
    m.camera = camera;
    if (config.frame_count() > 1)
        for (int i = 0; i < config.frame_count(); ++i) m.path.push_back(config.camera_at_frame(i).position);
    return m;
}

class RenderCommand : public PictureCommand {
public:
    CLI::App* add(CLI::App& app) override {
        auto* cmd = app.add_subcommand("render", "render a model (.glb) or rules at LoD (.cga --config) to PNG");
        cmd->add_option("input", input_, "MODEL.glb/.gltf, or RULES.cga with --config")
            ->required()->check(CLI::ExistingFile);
        cmd->add_option("--config", config_, "LoD configuration: its camera, and LoD for rules")
            ->check(CLI::ExistingFile);
        cmd->add_option("-o,--output", out_, "PNG to write")->required();
        cmd->add_option("--camera", camera_, "camera px,py,pz:lx,ly,lz[:fov_degrees]");
        cmd->add_option("--frame", frames_, "camera path frame (rules)");
        cmd->add_option("--color-by", color_by_, "none, lod or tags")->check(CLI::IsMember({"none", "lod", "tags"}));
        cmd->add_flag("--wireframe", wireframe_, "overlay the edges");
        cmd->add_flag("--full", full_, "rules: render the full model instead of the LoD frame");
        cmd->add_flag("--mark-camera", mark_camera_,
                      "draw the config's camera (its frame) and path over the picture, as in the paper's Fig. 7");
        add_real_option(cmd, "--ortho", ortho_, "orthographic view with this half height in metres", 1e-9, 1e9,
                        "a half height in metres from 1e-9 to 1e9");
        add_lot_options(cmd, lots_, " (rules)");
        add_common(cmd);
        return cmd;
    }

    int run(Diagnostics& diags) override;

private:
    std::string camera_;
    bool full_ = false, mark_camera_ = false;
};

int RenderCommand::run(Diagnostics& diags) {
    if (!finish_derive_args(derive_)) return 2;
    // Every option is checked before any work: the ones that need the
    // configuration (--frame) as soon as it is read.
    Camera given;
    if (!camera_.empty() && !parse_camera(camera_, given)) {
        std::cerr << option_value_error("--camera",
                                        "px,py,pz:lx,ly,lz[:fov_degrees] with decimal numbers, two distinct points "
                                        "and a field of view between 0 and 180 degrees",
                                        camera_)
                  << "\n";
        return 2;
    }
    int width = 0, height = 0;
    if (!size_.empty() && !parse_size(size_, width, height)) {
        std::cerr << size_usage("--size", size_) << "\n";
        return 2;
    }
    if (!frames_.empty()) {
        int f = 0, l = 0;
        if (!parse_frames(frames_, std::numeric_limits<int>::max(), f, l) || l != f) {
            std::cerr << option_value_error("--frame", "one frame number of the camera path", frames_) << "\n";
            return 2;
        }
    }
    RunFiles files;
    declare_inputs(files, "the input", input_, lots_);
    files.input("--config", config_);
    files.output("-o", out_);
    if (int rc = files.check()) return rc;
    GlContext* ctx = nullptr;  // once every option is known to be good
    Camera cam;
    Model model;
    std::optional<CameraMarker> marker;  // --mark-camera: the config's camera (and path)
    const bool is_rules = std::filesystem::path(input_).extension() == ".cga";
    if (is_rules) {
        if (config_.empty()) {
            std::cerr << "proclod: error: rendering rules needs --config lod.toml (or render a .glb)\n";
            return 2;
        }
        LodInputs in;
        int frame = 0;
        const auto check_frame = [&](const LodConfig& config) {
            int last = 0;
            if (!frames_.empty() && (!parse_frames(frames_, config.frame_count(), frame, last) || last != frame)) {
                std::cerr << option_value_error("--frame",
                                                "one frame number from 0 to " +
                                                    std::to_string(config.frame_count() - 1) + " (the camera path has " +
                                                    std::to_string(config.frame_count()) + " frame(s))",
                                                frames_)
                          << "\n";
                return 2;
            }
            ctx = required_gl_context("render", diags);
            return ctx ? 0 : 1;
        };
        if (int rc = prepare_inputs(in, files, diags, check_frame)) return rc;
        cam = in.lp.config.camera_at_frame(frame);
        if (mark_camera_) marker = camera_marker_of(in.lp.config, cam);
        if (full_) {
            model = derive(*in.lp.original, in.lots, derive_.options, diags);
        } else {
            FrameChoice c = in.scene->evaluate(*in.lp.keep, cam, diags);
            model = in.scene->build(c, diags);
            std::printf("frame %d: %llu triangles\n", frame, (unsigned long long)c.stats.triangles);
        }
    } else {
        if (!(ctx = required_gl_context("render", diags))) return 1;
        if (!read_gltf(input_, model, diags)) return 1;
        if (!config_.empty()) {
            LodConfig cfg;
            if (!load_lod_config(config_, cfg, diags)) return 1;
            cam = cfg.camera;
            if (mark_camera_) marker = camera_marker_of(cfg, cam);
        }
    }
    if (!camera_.empty()) parse_camera(camera_, cam);  // checked above
    if (!is_rules && config_.empty() && camera_.empty()) {
        // Look at the model from the front-right, a little above.
        const Box3 b = model.bounds();
        const vec3 c = (b.min + b.max) * 0.5, s = b.size();
        const double d = std::max({s.x, s.y, s.z}) * 1.6 + 1.0;
        cam.position = c + glm::normalize(vec3(0.8, 0.45, 1.0)) * d;
        cam.look_at = c;
    }
    if (width > 0) {
        cam.width = width;
        cam.height = height;
    }
    if (mark_camera_ && !marker) {
        std::cerr << "proclod: error: --mark-camera needs --config (the camera to mark)\n";
        return 2;
    }
    RenderOptions options = render_options(cam);
    options.marker = marker;
    Image img = render_model(*ctx, model, cam, options, diags);
    if (img.empty()) return 1;
    if (diags.has_errors()) return nothing_written(diags);
    std::string error;
    const std::string png = encode_png(img, &error);
    if (png.empty()) {
        diags.error({}, "cannot write '" + out_ + "': " + error);
        return nothing_written(diags);
    }
    if (!files.stage_bytes(out_, png, diags) || !files.commit(diags)) return nothing_written(diags);
    std::printf("wrote %s (%dx%d, %llu triangles)\n", out_.c_str(), img.width, img.height,
                (unsigned long long)model.triangle_count());
    return finish(diags);
}

class CompareCommand : public PictureCommand {
public:
    CLI::App* add(CLI::App& app) override {
        auto* cmd = app.add_subcommand("compare", "fidelity of the LoD model against the full model, per frame");
        cmd->add_option("rules", input_, "CGA rule file")->required()->check(CLI::ExistingFile);
        cmd->add_option("--config", config_, "LoD configuration (TOML)")->required()->check(CLI::ExistingFile);
        cmd->add_option("--frames", frames_, "frames A:B or A:B:STEP (default: all)");
        cmd->add_option("--json", json_, "write per-frame and mean figures as JSON");
        add_lot_options(cmd, lots_);
        add_common(cmd);
        return cmd;
    }

    int run(Diagnostics& diags) override;

private:
    std::string json_;
};

int CompareCommand::run(Diagnostics& diags) {
    if (!finish_derive_args(derive_)) return 2;
    int width = 0, height = 0;
    if (!size_.empty() && !parse_size(size_, width, height)) {
        std::cerr << size_usage("--size", size_) << "\n";
        return 2;
    }
    RunFiles files;
    declare_inputs(files, "the rule file", input_, lots_);
    files.input("--config", config_);
    files.output("--json", json_);
    if (int rc = files.check()) return rc;
    GlContext* ctx = nullptr;
    LodInputs in;
    int first = 0, last = 0, step = 1;
    const auto check_frames = [&](const LodConfig& config) {
        last = config.frame_count() - 1;
        if (!frames_.empty() && !parse_frames(frames_, config.frame_count(), first, last, &step)) {
            std::cerr << option_value_error("--frames",
                                            "N, A:B or A:B:STEP within the camera path's " +
                                                std::to_string(config.frame_count()) + " frame(s)",
                                            frames_)
                      << "\n";
            return 2;
        }
        ctx = required_gl_context("compare", diags);
        return ctx ? 0 : 1;
    };
    if (int rc = prepare_inputs(in, files, diags, check_frames)) return rc;
    const Model full = derive(*in.lp.original, in.lots, derive_.options, diags);
    const std::uint64_t full_tris = full.triangle_count();
    std::printf("%6s %10s %8s %8s %8s %10s\n", "frame", "PSNR dB", "SSIM", "IoU", "tri %", "triangles");
    nlohmann::ordered_json frames = nlohmann::ordered_json::array();
    double sum_psnr = 0, sum_ssim = 0, sum_iou = 0, sum_ratio = 0;
    int finite = 0, n = 0;
    for (int i = first; i <= last; i += step) {
        Camera cam = in.lp.config.camera_at_frame(i);
        if (width > 0) {
            cam.width = width;
            cam.height = height;
        }
        FrameChoice c = in.scene->evaluate(*in.lp.keep, cam, diags);
        const Model lod = in.scene->build(c, diags);
        RenderOptions o = render_options(cam);
        o.background = {0, 0, 0, 0};
        const Image a = render_model(*ctx, full, cam, o, diags), b = render_model(*ctx, lod, cam, o, diags);
        const ImageDiff d = compare_images(a, b);
        const double ratio = full_tris ? double(c.stats.triangles) / double(full_tris) : 0.0;
        std::printf("%6d %10.2f %8.4f %8.4f %8.2f %10llu\n", i, d.psnr, d.ssim, d.coverage_iou, ratio * 100,
                    (unsigned long long)c.stats.triangles);
        frames.push_back({{"frame", i}, {"psnr", std::isfinite(d.psnr) ? nlohmann::ordered_json(d.psnr) : nullptr},
                          {"ssim", d.ssim}, {"iou", d.coverage_iou}, {"triangle_ratio", ratio},
                          {"triangles", c.stats.triangles}, {"full_triangles", full_tris}});
        if (std::isfinite(d.psnr)) {
            sum_psnr += d.psnr;
            ++finite;
        }
        sum_ssim += d.ssim;
        sum_iou += d.coverage_iou;
        sum_ratio += ratio;
        ++n;
    }
    if (n > 0)
        std::printf("%6s %10.2f %8.4f %8.4f %8.2f   (PSNR mean over %d finite frames)\n", "mean",
                    finite ? sum_psnr / finite : INFINITY, sum_ssim / n, sum_iou / n, sum_ratio / n * 100, finite);
    if (diags.has_errors()) return nothing_written(diags);
    if (!json_.empty()) {
        nlohmann::ordered_json j;
        j["frames"] = frames;
        j["mean"] = {{"psnr", finite ? nlohmann::ordered_json(sum_psnr / finite) : nullptr},
                     {"ssim", n ? sum_ssim / n : 0.0}, {"iou", n ? sum_iou / n : 0.0},
                     {"triangle_ratio", n ? sum_ratio / n : 0.0}};
        if (!files.stage_json(json_, j, diags)) return nothing_written(diags);
    }
    if (!files.commit(diags)) return nothing_written(diags);
    return finish(diags);
}

class BakeCommand : public Command {
public:
    CLI::App* add(CLI::App& app) override {
        auto* cmd = app.add_subcommand("bake", "bake the impostor images of every asset the rules insert");
        cmd->add_option("rules", rules_, "CGA rule file")->required()->check(CLI::ExistingFile);
        add_lot_options(cmd, lots_);
        cmd->add_option("--cache", cache_, "cache folder (default $XDG_CACHE_HOME/proclod)");
        add_int_option(cmd, "--size", size_, "image size in texels (default 256)", 8, 4096);
        cmd->add_flag("--force", force_, "bake again images already there");
        add_derive_options(cmd, derive_, kAllDeriveOptions);
        return cmd;
    }

    int run(Diagnostics& diags) override {
        if (!finish_derive_args(derive_)) return 2;
        const DeriveOptions& o = derive_.options;
        int rc = 0;
        const std::vector<Lot> lots = make_lots(lots_, derive_.options.limits, diags, rc);
        if (rc) return rc;
        auto original = load_program(rules_, diags, o.allowed_roots, o.limits);
        if (!original || diags.has_errors()) return 1;
        if (!check_attr_overrides(*original, derive_)) return 2;
        // The assets an InsertLoD may replace: every i() once rewritten for LoD.
        LodRewrite rw;
        if (!rewrite_for_lod(*original, LodRewriteOptions{}, rw, diags)) return 1;
        auto program = build_program(std::move(rw.file), diags, o.allowed_roots, std::move(rw.imports), o.limits);
        if (!program || diags.has_errors()) return 1;
        const Model model = derive(*program, lots, o, diags);
        if (diags.has_errors()) return nothing_written(diags);  // no image of a failed derivation
        GlContext* ctx = required_gl_context("bake", diags);
        if (!ctx) return 1;
        const std::string dir = impostor_folder(cache_.empty() ? default_cache_dir() : cache_);
        ImpostorOptions io;
        io.size = size_;
        const int n = bake_impostors(*ctx, model, dir, io, diags, force_);
        std::printf("baked %d impostor image(s) of %zu asset(s) into %s\n", n, model.assets.size(), dir.c_str());
        return finish(diags);
    }

private:
    std::string rules_, cache_;
    int size_ = 256;
    bool force_ = false;
    LotOptions lots_;
    DeriveArgs derive_;
};

}  // namespace

std::unique_ptr<Command> render_command() { return std::make_unique<RenderCommand>(); }
std::unique_ptr<Command> compare_command() { return std::make_unique<CompareCommand>(); }
std::unique_ptr<Command> bake_command() { return std::make_unique<BakeCommand>(); }

}  // namespace proclod::cli
