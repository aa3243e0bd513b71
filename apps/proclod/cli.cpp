#include "cli.hpp"
#include "core/names.hpp"

#include "core/files.hpp"
#include "proclod/lot_map.hpp"
#include "simplify/level_cache.hpp"
#include "grammar/tag_expr.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <regex>

#include <unistd.h>

namespace proclod::cli {

std::string unknown_command_message(const std::string& word, const std::vector<std::string>& commands) {
    std::string list;
    for (const std::string& c : commands) list += (list.empty() ? "" : ", ") + c;
    return "proclod: error: unknown command '" + word + "'" + did_you_mean(nearest_names(word, commands, 1)) +
           " (commands: " + list + "; see proclod --help)";
}

// ---- options several commands take ------------------------------------------

void add_lot_options(CLI::App* cmd, LotOptions& lots, const std::string& note) {
    cmd->add_option("--lot", lots.lot, "lot rectangle WIDTHxDEPTH in metres (default 20x30)" + note);
    cmd->add_option("--lots", lots.lots_file, "lots from a GeoJSON or OBJ file" + note)->check(CLI::ExistingFile);
    cmd->add_option("--lot-map", lots.lot_map, "map lot properties to start rules and attributes (TOML)" + note)
        ->check(CLI::ExistingFile);
}

namespace {

bool parse_lot_size(const std::string& text, double& w, double& d) {
    static const std::regex re(R"(^\s*([0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)\s*[xX]\s*([0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)\s*$)");
    std::smatch m;
    if (!std::regex_match(text, m, re)) return false;
    w = std::stod(m[1]);
    d = std::stod(m[2]);
    return w > 0 && d > 0 && std::isfinite(w) && std::isfinite(d);
}

}  // namespace

std::vector<Lot> make_lots(const LotOptions& lo, const Limits& limits, Diagnostics& diags, int& exit_code) {
    exit_code = 0;
    if (!lo.lots_file.empty()) {
        LotSource source;
        std::vector<Lot> lots = read_lots(lo.lots_file, diags, &source, limits);
        if (!lo.lot_map.empty()) {
            LotMap map;
            if (!load_lot_map(lo.lot_map, map, diags, limits)) {
                exit_code = 1;
                return {};
            }
            apply_lot_map(map, lots, diags, source.streets);
        }
        if (lots.empty()) {
            diags.error(SourceLoc{intern_path(lo.lots_file), 0, 0}, "no usable lots in the file");
            exit_code = 1;
        }
        return lots;
    }
    double w = 0, d = 0;
    if (!parse_lot_size(lo.lot, w, d)) {
        std::cerr << "proclod: error: --lot expects WIDTHxDEPTH with positive sizes in metres, e.g. 20x30 (got '"
                  << lo.lot << "')\n";
        exit_code = 2;
        return {};
    }
    Lot lot = rectangle_lot(w, d);
    lot.name = "lot " + lo.lot;
    return {lot};
}

void add_derive_options(CLI::App* cmd, DeriveArgs& args, unsigned set) {
    DeriveOptions& o = args.options;
    if (set & kSeed) cmd->add_option("--seed", o.seed, "random seed (default 0)");
    if (set & kStart)
        cmd->add_option("--start", o.start_rule, "start rule (default: @StartRule, else Lot, else the first rule)");
    if (set & kAttr) cmd->add_option("--attr", args.attrs, "override an attribute: name=value (repeatable)");
    if (set & kLimits) {
        cmd->add_option("--max-depth", o.limits.max_depth, "limit of nested rule applications (default 200)")
            ->check(CLI::Range(1, 100000));
        cmd->add_option("--max-shapes", o.limits.max_shapes, "limit of shapes per run (default 1000000)")
            ->check(CLI::Range(std::uint64_t(1), std::uint64_t(1) << 40));
        const auto range = CLI::Range(std::uint64_t(1), std::uint64_t(1) << 62);
        cmd->add_option("--max-shape-vertices", o.limits.max_shape_vertices,
                        "limit of one shape's geometry vertices (default 4194304)")->check(range);
        cmd->add_option("--max-model-bytes", o.limits.max_model_bytes, "limit of the model's size in bytes: leaves and their own geometry (default 536870912)")->check(range);
        cmd->add_option("--max-triangles", o.limits.max_triangles,
                        "limit of triangles per run, inserted assets included (default 1000000000)")->check(range);
        cmd->add_option("--max-eval-steps", o.limits.max_eval_steps,
                        "limit of expression evaluation steps per lot (default 1000000000)")->check(range);
        cmd->add_option("--max-string-length", o.limits.max_string_length,
                        "limit of a string value's length in bytes (default 16777216)")->check(range);
        cmd->add_option("--max-array-size", o.limits.max_array_size,
                        "limit of an array value's elements (default 16777216)")->check(range);
        cmd->add_option("--max-asset-bytes", o.limits.max_asset_bytes,
                        "limit of an asset file's size, and of each file it names (default 268435456)")->check(range);
        cmd->add_option("--max-asset-vertices", o.limits.max_asset_vertices,
                        "limit of an asset's vertices (default 16777216)")->check(range);
        cmd->add_option("--max-input-bytes", o.limits.max_input_bytes,
                        "limit of an input file's size: rule files, lots, lot maps (default 268435456)")->check(range);
    }
    if (set & kThreads)
        cmd->add_option("--threads", o.threads, "worker threads (default: all cores)")->check(CLI::Range(0, 1024));
    cmd->add_option("--assets", args.assets,
                    "folder asset paths are relative to (default: the rule file's); repeat to allow more "
                    "folders to read assets and imports from");
}

void add_model_options(CLI::App* cmd, GltfOptions& gltf) {
    cmd->add_option_function<std::string>(
           "--metadata", [&gltf](const std::string& v) { parse_gltf_metadata(v, gltf.metadata); },
           "product data in glTF output: none, lots (default: rule and tags per lot and product kind) or "
           "leaves (one row per leaf)")
        ->check(CLI::IsMember({"none", "lots", "leaves"}));
}

bool finish_derive_args(DeriveArgs& args) {
    for (const std::string& a : args.attrs) {
        const auto eq = a.find('=');
        if (eq == std::string::npos || eq == 0) {
            std::cerr << "proclod: error: --attr expects name=value (got '" << a << "')\n";
            return false;
        }
        args.options.attrs[a.substr(0, eq)] = a.substr(eq + 1);
    }
    // --assets A [--assets B ...]: A is where relative asset paths start; all
    // of them may be read from (besides the rule file's folder).
    if (!args.assets.empty()) {
        args.options.asset_root = args.assets.front();
        args.options.allowed_roots = args.assets;
    }
    return true;
}

// ---- argument parsers ---------------------------------------------------------

bool parse_frames(const std::string& text, int count, int& first, int& last, int* step) {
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

bool parse_size(const std::string& text, int& w, int& h) {
    static const std::regex re(R"(^\s*([0-9]+)\s*[xX]\s*([0-9]+)\s*$)");
    std::smatch m;
    if (!std::regex_match(text, m, re)) return false;
    w = std::stoi(m[1]);
    h = std::stoi(m[2]);
    return w > 0 && h > 0 && w <= kMaxPngSide && h <= kMaxPngSide;
}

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

// ---- outputs -----------------------------------------------------------------

int finish(const Diagnostics& diags) { return diags.has_errors() ? 1 : 0; }

int nothing_written(const Diagnostics& diags) {
    std::fflush(stdout);
    std::fprintf(stderr, "proclod: %d error(s), %d warning(s); no output written\n", diags.error_count(),
                 diags.warning_count());
    return 1;
}

void print_counts(const Diagnostics& diags) {
    if (diags.warning_count() || diags.error_count())
        std::fprintf(stderr, "%d warning(s), %d error(s)\n", diags.warning_count(), diags.error_count());
}

bool output_writable(const std::string& option, const std::string& path, bool model) {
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

bool StagedModels::write(const Model& model, const std::string& target, Diagnostics& diags, const GltfOptions& gltf) {
    if (!stage_model(model, target, files_, diags, gltf)) return false;
    targets_.push_back(target);
    return true;
}

bool StagedModels::commit(Diagnostics& diags) {
    if (!files_.commit(diags)) return false;
    for (const std::string& t : targets_) std::printf("wrote %s\n", t.c_str());
    targets_.clear();
    return true;
}

// ---- LoD and rendering -----------------------------------------------------------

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

std::string cache_folder(const std::string& option, const LodConfig& config) {
    if (!option.empty()) return option;
    return config.cache_dir ? *config.cache_dir : default_cache_dir();
}

std::string impostor_folder(const std::string& cache_dir, const std::string& output) {
    if (!cache_dir.empty()) return (std::filesystem::path(cache_dir) / "impostors").string();
    return (std::filesystem::path(output).parent_path() / "impostors").string();
}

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

void bake_missing_impostors(const Model& model, const std::string& dir, Diagnostics& diags) {
    GlContext* ctx = gl_context(diags);
    if (!ctx) return;
    const int n = bake_impostors(*ctx, model, dir, ImpostorOptions{}, diags);
    if (n > 0) std::printf("baked %d impostor image(s) into %s\n", n, dir.c_str());
}

}  // namespace proclod::cli
