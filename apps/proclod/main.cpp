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
#include "proclod/lot_map.hpp"
#include "proclod/lod_bench.hpp"
#include "proclod/lod_frame.hpp"
#include "proclod/lod_pipeline.hpp"
#include "proclod/tag_expr.hpp"
#include "proclod/image_metrics.hpp"
#include "proclod/render.hpp"
#include "proclod/parser.hpp"
#include "proclod/program.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <regex>

#include <unistd.h>

using namespace proclod;

namespace {

struct LotOptions {
    std::string lot = "20x30";
    std::string lots_file;
    std::string lot_map;  ///< --lot-map: property names -> start rules and attributes (lot_map.hpp)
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

/// "proclod: error: unknown command 'drive'; did you mean 'derive'? (commands: ...)"
std::string unknown_command_message(const std::string& word, const std::vector<std::string>& commands) {
    std::string best, list;
    std::size_t best_distance = std::string::npos;
    for (const std::string& c : commands) {
        list += (list.empty() ? "" : ", ") + c;
        const std::size_t d = edit_distance(word, c);
        if (d < best_distance) {
            best_distance = d;
            best = c;
        }
    }
    std::string message = "proclod: error: unknown command '" + word + "'";
    // Close: at most 2 edits, and fewer than half the letters of the word.
    if (!best.empty() && best_distance <= 2 && 2 * best_distance < word.size())
        message += "; did you mean '" + best + "'?";
    return message + " (commands: " + list + "; see proclod --help)";
}

// ---- outputs ----------------------------------------------------------------
// A run with errors writes no output: every target keeps the file it held
// (or stays absent). Targets are checked before any work, and written only
// once everything succeeded, each atomically (write_file_atomic).

/// Says that a failed run wrote nothing; returns the exit code 1.
int nothing_written(const Diagnostics& diags) {
    std::fflush(stdout);
    std::fprintf(stderr, "proclod: %d error(s), %d warning(s); no output written\n", diags.error_count(),
                 diags.warning_count());
    return 1;
}

/// Can `path` (the value of `option`) be written? Its folder must exist and
/// be writable, and a model needs a known format. Checked before any work
/// and reported as the command's own error: no input is at fault.
bool output_writable(const std::string& option, const std::string& path, bool model = false) {
    namespace fs = std::filesystem;
    if (path.empty()) return true;
    std::error_code ec;
    if (fs::is_directory(fs::status(path, ec))) {
        std::cerr << "proclod: error: " << option << ": cannot write '" << path << "': " << std::strerror(EISDIR)
                  << "\n";
        return false;
    }
    if (model) {
        std::string ext = fs::path(path).extension().string();
        for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        if (ext != ".glb" && ext != ".gltf" && ext != ".obj") {
            std::cerr << "proclod: error: " << option << " " << path << ": "
                      << (ext.empty() ? std::string("the file name has no extension")
                                      : "unknown output format '" + ext + "'")
                      << " (use .glb, .gltf or .obj)\n";
            return false;
        }
    }
    const fs::path dir = fs::path(path).has_parent_path() ? fs::path(path).parent_path() : fs::path(".");
    const fs::file_status st = fs::status(dir, ec);
    int err = 0;
    std::string why;
    if (ec && ec != std::errc::no_such_file_or_directory) {
        err = ec.value();
    } else if (!fs::exists(st)) {
        err = ENOENT;
        why = " (there is no folder '" + dir.string() + "')";
    } else if (!fs::is_directory(st)) {
        err = ENOTDIR;
        why = " ('" + dir.string() + "' is not a folder)";
    } else if (::access(dir.c_str(), W_OK | X_OK) != 0) {
        err = errno;
    }
    if (err == 0) return true;
    std::cerr << "proclod: error: " << option << ": cannot write '" << path << "': " << std::strerror(err) << why
              << "\n";
    return false;
}

/// Models written under temporary names beside their targets and renamed
/// over them by commit(), once the whole run succeeded; dropped otherwise.
class StagedModels {
public:
    StagedModels() = default;
    StagedModels(const StagedModels&) = delete;
    StagedModels& operator=(const StagedModels&) = delete;
    ~StagedModels() {
        for (const auto& f : files_) ::unlink(f.first.c_str());
    }

    bool write(const Model& model, const std::string& target, Diagnostics& diags) {
        const std::filesystem::path t(target);
        // Same folder (rename cannot copy) and same extension (it picks the format).
        const std::string temp = (t.parent_path() / (".proclod-" + std::to_string(::getpid()) + "-" +
                                                     std::to_string(files_.size()) + "-" + t.filename().string()))
                                     .string();
        if (!write_model(model, temp, diags)) return false;
        files_.emplace_back(temp, target);
        return true;
    }

    bool commit() {
        for (std::size_t i = 0; i < files_.size(); ++i) {
            const auto& [temp, target] = files_[i];
            if (std::rename(temp.c_str(), target.c_str()) != 0) {
                std::cerr << "proclod: error: cannot write '" << target << "': rename: " << std::strerror(errno)
                          << "\n";
                files_.erase(files_.begin(), files_.begin() + std::ptrdiff_t(i));
                return false;
            }
            std::printf("wrote %s\n", target.c_str());
        }
        files_.clear();
        return true;
    }

private:
    std::vector<std::pair<std::string, std::string>> files_;  ///< temporary, target
};

std::vector<Lot> make_lots(const LotOptions& lo, Diagnostics& diags, bool& ok) {
    ok = true;
    if (!lo.lots_file.empty()) {
        LotSource source;
        std::vector<Lot> lots = read_lots(lo.lots_file, diags, &source);
        if (!lo.lot_map.empty()) {
            LotMap map;
            if (!load_lot_map(lo.lot_map, map, diags)) {
                ok = false;
                return {};
            }
            apply_lot_map(map, lots, diags, source.streets);
        }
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

/// N, A:B, or A:B:STEP (compare: every STEP-th frame).
bool parse_frames(const std::string& text, int count, int& first, int& last, int* step = nullptr) {
    static const std::regex re(R"(^\s*([0-9]{1,9})\s*(?::\s*([0-9]{1,9})(?:\s*:\s*([0-9]{1,9}))?)?\s*$)");
    std::smatch m;
    if (!std::regex_match(text, m, re)) return false;
    first = std::stoi(m[1]);
    last = m[2].matched ? std::stoi(m[2]) : first;
    if (m[3].matched) {
        if (!step) return false;
        *step = std::stoi(m[3]);
        if (*step < 1) return false;
    }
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

std::string impostor_folder(const std::string& cache_dir, const std::string& output) {
    if (!cache_dir.empty()) return (std::filesystem::path(cache_dir) / "impostors").string();
    return (std::filesystem::path(output).parent_path() / "impostors").string();
}

/// The offscreen GL context, made on first use (nullptr with one warning
/// when there is none: impostors stay untextured, renders are impossible).
GlContext* gl_context(Diagnostics& diags) {
    static std::unique_ptr<GlContext> ctx;
    static bool tried = false;
    if (!tried) {
        tried = true;
        std::string error;
        ctx = GlContext::create(&error);
        if (!ctx) diags.warning({}, "no offscreen OpenGL (" + error + ")");
    }
    return ctx.get();
}

/// Bakes the images of the model's assets that are not in `dir` yet.
void bake_missing_impostors(const Model& model, const std::string& dir, Diagnostics& diags) {
    GlContext* ctx = gl_context(diags);
    if (!ctx) return;
    const int n = bake_impostors(*ctx, model, dir, ImpostorOptions{}, diags);
    if (n > 0) std::printf("baked %d impostor image(s) into %s\n", n, dir.c_str());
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

bool parse_size(const std::string& text, int& w, int& h) {
    static const std::regex re(R"(^\s*([0-9]+)\s*[xX]\s*([0-9]+)\s*$)");
    std::smatch m;
    if (!std::regex_match(text, m, re)) return false;
    w = std::stoi(m[1]);
    h = std::stoi(m[2]);
    return w > 0 && h > 0 && w <= kMaxPngSide && h <= kMaxPngSide;
}

/// "px,py,pz:lx,ly,lz[:fov]" -> camera.
bool parse_camera(const std::string& text, Camera& cam) {
    static const std::regex num(R"([-+]?[0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)");
    std::vector<double> v;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), num); it != std::sregex_iterator(); ++it)
        v.push_back(std::stod(it->str()));
    if (v.size() != 6 && v.size() != 7) return false;
    cam.position = vec3(v[0], v[1], v[2]);
    cam.look_at = vec3(v[3], v[4], v[5]);
    if (v.size() == 7) cam.fov_y = v[6];
    return cam.fov_y > 0 && cam.fov_y < 180 && glm::length(cam.look_at - cam.position) > 0;
}

struct RenderRun {
    std::string input, config, out, size, color_by = "none", camera, frames, json, cache;
    bool wireframe = false, full = false, mark_camera = false;
    double ortho = 0.0;
    LotOptions lots;
    DeriveOptions derive;
};

RenderOptions render_options(const RenderRun& r, const Camera& cam) {
    RenderOptions o;
    o.width = cam.width;
    o.height = cam.height;
    o.color_by = r.color_by == "lod" ? ColorBy::Lod : r.color_by == "tags" ? ColorBy::Tags : ColorBy::None;
    o.wireframe = r.wireframe;
    if (r.ortho > 0) {
        o.projection = Projection::Orthographic;
        o.ortho_half_height = r.ortho;
    }
    return o;
}

/// The full model and the LoD scene of a rules + config pair, for render and compare.
struct LodInputs {
    LodPipeline lp;
    std::vector<Lot> lots;
    std::unique_ptr<LevelCache> cache;
    std::unique_ptr<LodScene> scene;
    LodSettings settings;
};

int prepare_inputs(RenderRun& r, LodInputs& in, Diagnostics& diags) {
    bool lots_ok = true;
    in.lots = make_lots(r.lots, diags, lots_ok);
    if (!lots_ok) return r.lots.lots_file.empty() ? 2 : 1;
    if (!prepare_lod(r.input, r.config, r.derive.start_rule, in.lp, diags, r.derive.allowed_roots)) return 1;
    in.settings.min_keep = in.lp.config.min_keep;
    in.settings.levels = in.lp.config.levels;
    for (const FocusSpec& f : in.lp.config.focus) in.settings.focus.push_back(f.name);
    in.settings.need_level_errors = in.lp.config.keep.find("ScreenError_LoD") != std::string::npos;
    const std::string cache_dir = !r.cache.empty() ? r.cache : in.lp.config.cache_dir ? *in.lp.config.cache_dir
                                                                                       : default_cache_dir();
    in.settings.impostor_dir = impostor_folder(cache_dir, r.out.empty() ? std::string("x") : r.out);
    in.cache = std::make_unique<LevelCache>(cache_dir);
    in.scene = std::make_unique<LodScene>(derive(*in.lp.rewritten, in.lots, r.derive, diags), in.settings, *in.cache,
                                          diags);
    bake_missing_impostors(in.scene->model(), in.settings.impostor_dir, diags);
    return 0;
}

/// The camera of a config's frame, marked with the config's whole path.
CameraMarker camera_marker_of(const LodConfig& config, const Camera& camera) {
    CameraMarker m;
    m.camera = camera;
    if (config.frame_count() > 1)
        for (int i = 0; i < config.frame_count(); ++i) m.path.push_back(config.camera_at_frame(i).position);
    return m;
}

int run_render(RenderRun& r, Diagnostics& diags) {
    if (!output_writable("-o", r.out)) return 1;
    GlContext* ctx = gl_context(diags);
    if (!ctx) {
        diags.error({}, "proclod render needs offscreen OpenGL (EGL); none is available");
        return 1;
    }
    Camera cam;
    Model model;
    std::optional<CameraMarker> marker;  // --mark-camera: the config's camera (and path)
    const bool is_rules = std::filesystem::path(r.input).extension() == ".cga";
    if (is_rules) {
        if (r.config.empty()) {
            std::cerr << "proclod: error: rendering rules needs --config lod.toml (or render a .glb)\n";
            return 2;
        }
        LodInputs in;
        if (int rc = prepare_inputs(r, in, diags)) return rc;
        int frame = 0;
        if (!r.frames.empty()) {
            int last = 0;
            if (!parse_frames(r.frames, in.lp.config.frame_count(), frame, last) || last != frame) {
                std::cerr << "proclod: error: --frame expects one frame of the camera path\n";
                return 2;
            }
        }
        cam = in.lp.config.camera_at_frame(frame);
        if (r.mark_camera) marker = camera_marker_of(in.lp.config, cam);
        if (r.full) {
            model = derive(*in.lp.original, in.lots, r.derive, diags);
        } else {
            FrameChoice c = in.scene->evaluate(*in.lp.keep, cam, diags);
            model = in.scene->build(c, diags);
            std::printf("frame %d: %llu triangles\n", frame, (unsigned long long)c.stats.triangles);
        }
    } else {
        if (!read_gltf(r.input, model, diags)) return 1;
        if (!r.config.empty()) {
            LodConfig cfg;
            if (!load_lod_config(r.config, cfg, diags)) return 1;
            cam = cfg.camera;
            if (r.mark_camera) marker = camera_marker_of(cfg, cam);
        }
    }
    if (!r.camera.empty() && !parse_camera(r.camera, cam)) {
        std::cerr << "proclod: error: --camera expects px,py,pz:lx,ly,lz[:fov_degrees] (got '" << r.camera << "')\n";
        return 2;
    }
    if (!is_rules && r.config.empty() && r.camera.empty()) {
        // Look at the model from the front-right, a little above.
        const Box3 b = model.bounds();
        const vec3 c = (b.min + b.max) * 0.5, s = b.size();
        const double d = std::max({s.x, s.y, s.z}) * 1.6 + 1.0;
        cam.position = c + glm::normalize(vec3(0.8, 0.45, 1.0)) * d;
        cam.look_at = c;
    }
    if (!r.size.empty() && !parse_size(r.size, cam.width, cam.height)) {
        std::cerr << "proclod: error: --size expects WIDTHxHEIGHT (got '" << r.size << "')\n";
        return 2;
    }
    if (r.mark_camera && !marker) {
        std::cerr << "proclod: error: --mark-camera needs --config (the camera to mark)\n";
        return 2;
    }
    RenderOptions options = render_options(r, cam);
    options.marker = marker;
    Image img = render_model(*ctx, model, cam, options, diags);
    if (img.empty()) return 1;
    if (diags.has_errors()) return nothing_written(diags);
    if (!write_png(img, r.out, diags)) return 1;
    std::printf("wrote %s (%dx%d, %llu triangles)\n", r.out.c_str(), img.width, img.height,
                (unsigned long long)model.triangle_count());
    return finish(diags);
}

int run_compare(RenderRun& r, Diagnostics& diags) {
    if (!output_writable("--json", r.json)) return 1;
    GlContext* ctx = gl_context(diags);
    if (!ctx) {
        diags.error({}, "proclod compare needs offscreen OpenGL (EGL); none is available");
        return 1;
    }
    LodInputs in;
    if (int rc = prepare_inputs(r, in, diags)) return rc;
    int first = 0, last = in.lp.config.frame_count() - 1;
    int step = 1;
    if (!r.frames.empty() && !parse_frames(r.frames, in.lp.config.frame_count(), first, last, &step)) {
        std::cerr << "proclod: error: --frames expects N, A:B or A:B:STEP within the camera path's "
                  << in.lp.config.frame_count() << " frame(s)\n";
        return 2;
    }
    const Model full = derive(*in.lp.original, in.lots, r.derive, diags);
    const std::uint64_t full_tris = full.triangle_count();
    std::printf("%6s %10s %8s %8s %8s %10s\n", "frame", "PSNR dB", "SSIM", "IoU", "tri %", "triangles");
    nlohmann::ordered_json frames = nlohmann::ordered_json::array();
    double sum_psnr = 0, sum_ssim = 0, sum_iou = 0, sum_ratio = 0;
    int finite = 0, n = 0;
    for (int i = first; i <= last; i += step) {
        Camera cam = in.lp.config.camera_at_frame(i);
        if (!r.size.empty() && !parse_size(r.size, cam.width, cam.height)) {
            std::cerr << "proclod: error: --size expects WIDTHxHEIGHT\n";
            return 2;
        }
        FrameChoice c = in.scene->evaluate(*in.lp.keep, cam, diags);
        const Model lod = in.scene->build(c, diags);
        RenderOptions o = render_options(r, cam);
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
    if (!r.json.empty()) {
        nlohmann::ordered_json j;
        j["frames"] = frames;
        j["mean"] = {{"psnr", finite ? nlohmann::ordered_json(sum_psnr / finite) : nullptr},
                     {"ssim", n ? sum_ssim / n : 0.0}, {"iou", n ? sum_iou / n : 0.0},
                     {"triangle_ratio", n ? sum_ratio / n : 0.0}};
        if (!write_file_atomic(r.json, j.dump(2) + "\n", diags)) return 1;
    }
    return finish(diags);
}

struct BenchRun {
    std::string rules, config, frames, json, strategies = "ours,standard,engine", cache;
    int standard_frames = -1;
    LotOptions lots;
    DeriveOptions derive;
};

int run_bench(BenchRun& r, Diagnostics& diags) {
    if (!output_writable("--json", r.json)) return 1;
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
    if (diags.has_errors()) return nothing_written(diags);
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
    if (!output_writable("-o", r.out, true) || !output_writable("--out-pattern", probe, true) ||
        !output_writable("--stats", r.stats) || !output_writable("--rewritten", r.rewritten))
        return 1;
    print_rewrite(lp);

    LodSettings settings;
    settings.min_keep = lp.config.min_keep;
    settings.levels = lp.config.levels;
    for (const FocusSpec& f : lp.config.focus) settings.focus.push_back(f.name);
    settings.need_level_errors = lp.config.keep.find("ScreenError_LoD") != std::string::npos;
    const std::string first_out = !r.out.empty() ? r.out : probe;
    const std::string cache_dir = r.no_cache ? std::string()
                                  : !r.cache.empty() ? r.cache
                                  : lp.config.cache_dir ? *lp.config.cache_dir
                                                        : default_cache_dir();
    // Impostor images live in the cache, keyed by asset content hash; with no
    // cache, beside the output.
    settings.impostor_dir = impostor_folder(cache_dir, first_out);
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
    if (diags.has_errors()) return nothing_written(diags);

    nlohmann::ordered_json frames = nlohmann::ordered_json::array();
    nlohmann::ordered_json detail;
    Model last_model;
    StagedModels staged;  // every frame's model, renamed into place if all frames succeed
    for (int i = first; i <= last; ++i) {
        const Camera cam = lp.config.camera_at_frame(i);
        const bool want_model = !r.out.empty() || !r.out_pattern.empty() || (!r.stats.empty() && i == last);
        FrameStats s;
        Model frame;
        FrameChoice choice;
        if (scene) {
            choice = scene->evaluate(*lp.keep, cam, diags);
            s = choice.stats;
            if (want_model && s.impostor > 0) bake_missing_impostors(scene->model(), settings.impostor_dir, diags);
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
        if (!path.empty() && !diags.has_errors()) staged.write(frame, path, diags);
        if (diags.has_errors()) break;
        if (i == last && !r.stats.empty()) {
            if (scene) add_frame_detail(detail, frame, choice);
            last_model = std::move(frame);
        }
    }
    if (diags.has_errors()) return nothing_written(diags);
    if (!r.stats.empty()) {
        auto j = nlohmann::ordered_json::parse(stats_json(last_model, diags));
        nlohmann::ordered_json lod = frames.back();
        lod.erase("frame");
        lod["strategy"] = r.strategy;
        lod["setup_seconds"] = setup;
        for (auto it = detail.begin(); it != detail.end(); ++it) lod[it.key()] = it.value();
        lod["frames"] = frames;
        j["lod"] = lod;
        if (!write_file_atomic(r.stats, j.dump(2) + "\n", diags)) return nothing_written(diags);
    }
    // The rewritten rules too only once every frame succeeded.
    if (!r.rewritten.empty() && !write_rewritten_rules(lp, r.rewritten, diags)) return nothing_written(diags);
    if (!staged.commit()) return 1;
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

/// --lot, --lots and --lot-map of a command that derives rules; `note` ends each help text.
void add_lot_options(CLI::App* cmd, LotOptions& lots, const std::string& note = "") {
    cmd->add_option("--lot", lots.lot, "lot rectangle WIDTHxDEPTH in metres (default 20x30)" + note);
    cmd->add_option("--lots", lots.lots_file, "lots from a GeoJSON or OBJ file" + note)->check(CLI::ExistingFile);
    cmd->add_option("--lot-map", lots.lot_map, "map lot properties to start rules and attributes (TOML)" + note)
        ->check(CLI::ExistingFile);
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
    add_lot_options(derive_cmd, lot_opts);
    derive_cmd->add_option("-o,--output", out, "output file: .glb (default), .gltf or .obj");
    derive_cmd->add_option("--stats", stats_path, "write statistics as JSON");
    derive_cmd->add_option("--seed", dopt.seed, "random seed (default 0)");
    derive_cmd->add_option("--start", dopt.start_rule, "start rule (default: @StartRule, else Lot, else the first rule)");
    derive_cmd->add_option("--attr", attr_list, "override an attribute: name=value (repeatable)");
    derive_cmd->add_option("--max-depth", dopt.max_depth, "limit of nested rule applications (default 200)")
        ->check(CLI::Range(1, 100000));
    derive_cmd->add_option("--max-shapes", dopt.max_shapes, "limit of shapes per run (default 20000000)")
        ->check(CLI::Range(std::uint64_t(1), std::uint64_t(1) << 40));
    // The other limits of a derivation (DeriveOptions) and of input files (limits.hpp).
    const auto add_limit_options = [](CLI::App* cmd, DeriveOptions& o) {
        const auto range = CLI::Range(std::uint64_t(1), std::uint64_t(1) << 62);
        cmd->add_option("--max-shape-vertices", o.max_shape_vertices,
                        "limit of one shape's geometry vertices (default 4194304)")->check(range);
        cmd->add_option("--max-triangles", o.max_triangles,
                        "limit of triangles per run, inserted assets included (default 1000000000)")->check(range);
        cmd->add_option("--max-eval-steps", o.max_eval_steps,
                        "limit of expression evaluation steps per lot (default 1000000000)")->check(range);
        cmd->add_option("--max-string-length", o.max_string_length,
                        "limit of a string value's length in bytes (default 16777216)")->check(range);
        cmd->add_option("--max-array-size", o.max_array_size,
                        "limit of an array value's elements (default 16777216)")->check(range);
        cmd->add_option("--max-asset-bytes", o.max_asset_bytes,
                        "limit of an asset file's size, and of each file it names (default 268435456)")->check(range);
        cmd->add_option("--max-asset-vertices", o.max_asset_vertices,
                        "limit of an asset's vertices (default 16777216)")->check(range);
        cmd->add_option_function<std::uint64_t>(
               "--max-input-bytes", [](const std::uint64_t& v) { set_max_input_bytes(v); },
               "limit of an input file's size: rule files, lots, lot maps (default 268435456)")->check(range);
    };
    add_limit_options(derive_cmd, dopt);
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
    graph_cmd->add_option("--rewritten", graph_rewritten, "with --config: write the rewritten rules as CGA (and the imported rule files beside it, at their relative paths)");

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
    add_lot_options(lod_cmd, lod.lots);
    lod_cmd->add_option("-o,--output", lod.out, "write the frame's model: .glb, .gltf or .obj (one frame)");
    lod_cmd->add_option("--out-pattern", lod.out_pattern, "write every frame's model, e.g. out_%04d.glb");
    lod_cmd->add_option("--stats", lod.stats, "write statistics as JSON (per frame figures under lod.frames)");
    lod_cmd->add_option("--frames", lod.frames, "camera path frame N or range A:B (default: 0)");
    lod_cmd->add_option("--strategy", lod.strategy, "ours (default: derive once, cached levels) or standard "
                                                    "(derive and reduce everything per frame)")
        ->check(CLI::IsMember({"ours", "standard"}));
    lod_cmd->add_option("--cache", lod.cache, "directory of reduced assets (default $XDG_CACHE_HOME/proclod)");
    lod_cmd->add_flag("--no-cache", lod.no_cache, "keep reduced assets in memory only");
    lod_cmd->add_option("--rewritten", lod.rewritten, "also write the rewritten rules as CGA (and the imported rule files beside it, at their relative paths)");
    lod_cmd->add_option("--seed", lod_dopt.seed, "random seed (default 0)");
    lod_cmd->add_option("--start", lod_dopt.start_rule, "start rule");
    lod_cmd->add_option("--attr", lod_attrs, "override an attribute: name=value (repeatable)");
    lod_cmd->add_option("--max-depth", lod_dopt.max_depth, "limit of nested rule applications (default 200)")
        ->check(CLI::Range(1, 100000));
    lod_cmd->add_option("--max-shapes", lod_dopt.max_shapes, "limit of shapes per run (default 20000000)")
        ->check(CLI::Range(std::uint64_t(1), std::uint64_t(1) << 40));
    add_limit_options(lod_cmd, lod_dopt);
    lod_cmd->add_option("--threads", lod_dopt.threads, "worker threads (default: all cores)")->check(CLI::Range(0, 1024));
    std::vector<std::string> lod_assets;
    lod_cmd->add_option("--assets", lod_assets, "folder asset paths are relative to; repeat to allow more folders");
    lod_cmd->add_flag("--strict", lod.strict, "treat warnings as errors");

    // render, compare, bake
    auto* render_cmd = app.add_subcommand("render", "render a model (.glb) or rules at LoD (.cga --config) to PNG");
    RenderRun render;
    std::vector<std::string> render_assets;
    render_cmd->add_option("input", render.input, "MODEL.glb/.gltf, or RULES.cga with --config")
        ->required()->check(CLI::ExistingFile);
    render_cmd->add_option("--config", render.config, "LoD configuration: its camera, and LoD for rules")
        ->check(CLI::ExistingFile);
    render_cmd->add_option("-o,--output", render.out, "PNG to write")->required();
    render_cmd->add_option("--camera", render.camera, "camera px,py,pz:lx,ly,lz[:fov_degrees]");
    render_cmd->add_option("--frame", render.frames, "camera path frame (rules)");
    render_cmd->add_option("--size", render.size, "image WIDTHxHEIGHT (default: the camera's resolution)");
    render_cmd->add_option("--color-by", render.color_by, "none, lod or tags")
        ->check(CLI::IsMember({"none", "lod", "tags"}));
    render_cmd->add_flag("--wireframe", render.wireframe, "overlay the edges");
    render_cmd->add_flag("--full", render.full, "rules: render the full model instead of the LoD frame");
    render_cmd->add_flag("--mark-camera", render.mark_camera,
                         "draw the config's camera (its frame) and path over the picture, as in the paper's Fig. 7");
    render_cmd->add_option("--ortho", render.ortho, "orthographic view with this half height in metres");
    add_lot_options(render_cmd, render.lots, " (rules)");
    render_cmd->add_option("--cache", render.cache, "level and impostor cache folder");
    render_cmd->add_option("--assets", render_assets, "asset folders (rules)");

    auto* compare_cmd = app.add_subcommand("compare", "fidelity of the LoD model against the full model, per frame");
    RenderRun compare;
    std::vector<std::string> compare_assets;
    compare_cmd->add_option("rules", compare.input, "CGA rule file")->required()->check(CLI::ExistingFile);
    compare_cmd->add_option("--config", compare.config, "LoD configuration (TOML)")->required()->check(CLI::ExistingFile);
    compare_cmd->add_option("--frames", compare.frames, "frames A:B or A:B:STEP (default: all)");
    compare_cmd->add_option("--size", compare.size, "render size WIDTHxHEIGHT (default: the camera's)");
    compare_cmd->add_option("--json", compare.json, "write per-frame and mean figures as JSON");
    add_lot_options(compare_cmd, compare.lots);
    compare_cmd->add_option("--cache", compare.cache, "level and impostor cache folder");
    compare_cmd->add_option("--assets", compare_assets, "asset folders");

    auto* bake_cmd = app.add_subcommand("bake", "bake the impostor images of every asset the rules insert");
    RenderRun bake;
    int bake_size = 256;
    bool bake_force = false;
    bake_cmd->add_option("rules", bake.input, "CGA rule file")->required()->check(CLI::ExistingFile);
    add_lot_options(bake_cmd, bake.lots);
    bake_cmd->add_option("--cache", bake.cache, "cache folder (default $XDG_CACHE_HOME/proclod)");
    bake_cmd->add_option("--size", bake_size, "image size in texels (default 256)")->check(CLI::Range(8, 4096));
    bake_cmd->add_flag("--force", bake_force, "bake again images already there");

    // bench
    auto* bench_cmd = app.add_subcommand("bench", "LoD strategies side by side on the same camera frames");
    BenchRun bench;
    std::vector<std::string> bench_assets;
    bench_cmd->add_option("rules", bench.rules, "CGA rule file")->required()->check(CLI::ExistingFile);
    bench_cmd->add_option("--config", bench.config, "LoD configuration (TOML)")->required()->check(CLI::ExistingFile);
    add_lot_options(bench_cmd, bench.lots);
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

    // An unknown command: CLI11 would say only "A subcommand is required".
    if (argc > 1 && argv[1][0] != '-') {
        std::vector<std::string> commands;
        for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
            commands.push_back(sub->get_name());
        if (std::find(commands.begin(), commands.end(), argv[1]) == commands.end()) {
            std::cerr << unknown_command_message(argv[1], commands) << "\n";
            return 2;
        }
    }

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
        if (!output_writable("-o", out, true) || !output_writable("--stats", stats_path)) return 1;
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
        // Errors in the derivation (limits, assets, --attr, --start) write nothing.
        const bool derived = !diags.has_errors();
        const bool wrote = derived && write_model(model, out, diags);
        const bool stats_ok = wrote && (stats_path.empty() || write_stats(model, diags, stats_path));
        print_summary(model, wrote ? out : std::string());
        if (!derived) return nothing_written(diags);
        if (diags.warning_count() || diags.error_count())
            std::fprintf(stderr, "%d warning(s), %d error(s)\n", diags.warning_count(), diags.error_count());
        return stats_ok ? finish(diags) : 1;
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

    if (*graph_cmd && (!output_writable(graph_dot_file.empty() ? "-o" : "--dot",
                                        graph_dot_file.empty() ? graph_out : graph_dot_file) ||
                       !output_writable("--rewritten", graph_rewritten)))
        return 1;

    if (*graph_cmd && !graph_config.empty()) {
        LodPipeline lp;
        if (!prepare_lod(graph_rules, graph_config, graph_start, lp, diags)) return 1;
        const int graph_start_rule = lp.rewritten->start_rule(graph_start, diags);
        if (diags.has_errors()) return nothing_written(diags);
        if (!graph_rewritten.empty() && !write_rewritten_rules(lp, graph_rewritten, diags)) return 1;
        RuleGraph g = RuleGraph::build(*lp.rewritten, graph_start_rule);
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

    if (*render_cmd) {
        set_asset_folders(render_assets, render.derive);
        return run_render(render, diags);
    }
    if (*compare_cmd) {
        set_asset_folders(compare_assets, compare.derive);
        return run_compare(compare, diags);
    }
    if (*bake_cmd) {
        bool lots_ok = true;
        std::vector<Lot> lots = make_lots(bake.lots, diags, lots_ok);
        if (!lots_ok) return 2;
        auto original = load_program(bake.input, diags);
        if (!original || diags.has_errors()) return 1;
        // The assets an InsertLoD may replace: every i() once rewritten for LoD.
        LodRewrite rw;
        if (!rewrite_for_lod(*original, LodRewriteOptions{}, rw, diags)) return 1;
        auto program = build_program(std::move(rw.file), diags);
        if (!program || diags.has_errors()) return 1;
        const Model model = derive(*program, lots, bake.derive, diags);
        GlContext* ctx = gl_context(diags);
        if (!ctx) {
            diags.error({}, "proclod bake needs offscreen OpenGL (EGL); none is available");
            return 1;
        }
        const std::string dir = impostor_folder(bake.cache.empty() ? default_cache_dir() : bake.cache, "x");
        ImpostorOptions io;
        io.size = bake_size;
        const int n = bake_impostors(*ctx, model, dir, io, diags, bake_force);
        std::printf("baked %d impostor image(s) of %zu asset(s) into %s\n", n, model.assets.size(), dir.c_str());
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
