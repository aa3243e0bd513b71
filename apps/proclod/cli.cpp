#include "cli.hpp"
#include "core/names.hpp"

#include "core/files.hpp"
#include "proclod/lot_map.hpp"
#include "simplify/level_cache.hpp"
#include "grammar/tag_expr.hpp"
#include "resolve/attr_value.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <charconv>
#include <limits>

#include <unistd.h>

namespace proclod::cli {

std::string unknown_command_message(const std::string& word, const std::vector<std::string>& commands) {
    std::string list;
    for (const std::string& c : commands) list += (list.empty() ? "" : ", ") + c;
    return "proclod: error: unknown command '" + word + "'" + did_you_mean(nearest_names(word, commands, 1)) +
           " (commands: " + list + "; see proclod --help)";
}

// ---- strict numbers ----------------------------------------------------------
// Every numeric option value is read whole, in decimal, and range-checked:
// no hex or octal ("0x10", "010"), no digit separators, no sign wrapping
// ("-1" for an unsigned), no saturation (18446744073709551616), no trailing
// text. The error names the option, the value and the range (exit 2).

namespace {

std::string shown(const std::string& text) {
    constexpr std::size_t kMax = 80;
    std::string s = text.substr(0, kMax);
    for (char& c : s)
        if (static_cast<unsigned char>(c) < 0x20) c = '?';
    return "'" + s + (text.size() > kMax ? "...'" : "'");
}

}  // namespace

bool parse_uint(const std::string& text, std::uint64_t min, std::uint64_t max, std::uint64_t& out) {
    if (text.empty() || !std::isdigit(static_cast<unsigned char>(text[0]))) return false;
    std::uint64_t v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v, 10);
    if (ec != std::errc() || end != text.data() + text.size() || v < min || v > max) return false;
    out = v;
    return true;
}

bool parse_int(const std::string& text, std::int64_t min, std::int64_t max, std::int64_t& out) {
    const std::size_t digits = !text.empty() && text[0] == '-' ? 1 : 0;
    if (text.size() <= digits || !std::isdigit(static_cast<unsigned char>(text[digits]))) return false;
    std::int64_t v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v, 10);
    if (ec != std::errc() || end != text.data() + text.size() || v < min || v > max) return false;
    out = v;
    return true;
}

bool parse_real(const std::string& text, double min, double max, double& out) {
    double v = 0;
    if (!parse_decimal_number(text, v) || !(v >= min) || !(v <= max)) return false;
    out = v;
    return true;
}

std::string option_value_error(const std::string& option, const std::string& what, const std::string& value) {
    return "proclod: error: " + option + " expects " + what + " (got " + shown(value) + ")";
}

namespace {

/// An option whose value `parse` checks and stores; a value it refuses is a
/// usage error naming the option, what it expects and the value.
template <class Parse>
CLI::Option* add_parsed_option(CLI::App* cmd, const std::string& name, const std::string& help, const char* type,
                               const std::string& what, Parse parse) {
    return cmd
        ->add_option_function<std::string>(
            name,
            [name, what, parse](const std::string& v) {
                if (!parse(v)) throw CLI::ValidationError(option_value_error(name, what, v), 2);
            },
            help)
        ->type_name(type);
}

}  // namespace

CLI::Option* add_uint_option(CLI::App* cmd, const std::string& name, std::uint64_t& target, const std::string& help,
                             std::uint64_t min, std::uint64_t max) {
    return add_parsed_option(cmd, name, help, "UINT",
                             "an integer from " + std::to_string(min) + " to " + std::to_string(max),
                             [&target, min, max](const std::string& v) { return parse_uint(v, min, max, target); });
}

CLI::Option* add_int_option(CLI::App* cmd, const std::string& name, int& target, const std::string& help, int min,
                            int max) {
    return add_parsed_option(cmd, name, help, "INT",
                             "an integer from " + std::to_string(min) + " to " + std::to_string(max),
                             [&target, min, max](const std::string& v) {
                                 std::int64_t x = 0;
                                 if (!parse_int(v, min, max, x)) return false;
                                 target = int(x);
                                 return true;
                             });
}

CLI::Option* add_real_option(CLI::App* cmd, const std::string& name, double& target, const std::string& help,
                             double min, double max, const std::string& what) {
    return add_parsed_option(cmd, name, help, "NUMBER", what,
                             [&target, min, max](const std::string& v) { return parse_real(v, min, max, target); });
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
    const std::size_t x = text.find_first_of("xX");
    if (x == std::string::npos) return false;
    return parse_real(text.substr(0, x), 0, 1e9, w) && parse_real(text.substr(x + 1), 0, 1e9, d) && w > 0 && d > 0;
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
        std::cerr << "proclod: error: --lot expects WIDTHxDEPTH with positive sizes in metres, e.g. 20x30 (got "
                  << shown(lo.lot) << "); each size is a decimal number up to 1e9\n";
        exit_code = 2;
        return {};
    }
    Lot lot = rectangle_lot(w, d);
    lot.name = "lot " + lo.lot;
    return {lot};
}

void add_derive_options(CLI::App* cmd, DeriveArgs& args, unsigned set) {
    DeriveOptions& o = args.options;
    if (set & kSeed)
        add_uint_option(cmd, "--seed", o.seed, "random seed (default 0)", 0, std::numeric_limits<std::uint64_t>::max());
    if (set & kStart)
        cmd->add_option("--start", o.start_rule, "start rule (default: @StartRule, else Lot, else the first rule)");
    if (set & kAttr) cmd->add_option("--attr", args.attrs, "override an attribute: name=value (repeatable)");
    if (set & kLimits) {
        add_int_option(cmd, "--max-depth", o.limits.max_depth, "limit of nested rule applications (default 200)", 1,
                       100000);
        add_uint_option(cmd, "--max-shapes", o.limits.max_shapes, "limit of shapes per run (default 1000000)", 1,
                        std::uint64_t(1) << 40);
        const std::uint64_t lo = 1, hi = std::uint64_t(1) << 62;
        add_uint_option(cmd, "--max-shape-vertices", o.limits.max_shape_vertices,
                        "limit of one shape's geometry vertices (default 4194304)", lo, hi);
        add_uint_option(cmd, "--max-model-bytes", o.limits.max_model_bytes,
                        "limit of the model's size in bytes: leaves and their own geometry (default 536870912)", lo,
                        hi);
        add_uint_option(cmd, "--max-triangles", o.limits.max_triangles,
                        "limit of triangles per run, inserted assets included (default 1000000000)", lo, hi);
        add_uint_option(cmd, "--max-eval-steps", o.limits.max_eval_steps,
                        "limit of expression evaluation steps per lot (default 1000000000)", lo, hi);
        add_uint_option(cmd, "--max-string-length", o.limits.max_string_length,
                        "limit of a string value's length in bytes (default 16777216)", lo, hi);
        add_uint_option(cmd, "--max-array-size", o.limits.max_array_size,
                        "limit of an array value's elements (default 16777216)", lo, hi);
        add_uint_option(cmd, "--max-asset-bytes", o.limits.max_asset_bytes,
                        "limit of an asset file's size, and of each file it names (default 268435456)", lo, hi);
        add_uint_option(cmd, "--max-asset-vertices", o.limits.max_asset_vertices,
                        "limit of an asset's vertices (default 16777216)", lo, hi);
        add_uint_option(cmd, "--max-input-bytes", o.limits.max_input_bytes,
                        "limit of an input file's size: rule files, lots, lot maps (default 268435456)", lo, hi);
    }
    if (set & kThreads)
        add_int_option(cmd, "--threads", o.threads, "worker threads (default: all cores)", 0, 1024);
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

namespace {

// An attribute's (possibly qualified) name: ident(.ident)*.
bool attr_name_syntax(const std::string& name) {
    bool start = true;
    for (char c : name) {
        const bool letter = std::isalpha(static_cast<unsigned char>(c)) || c == '_';
        if (start ? !letter : !(letter || std::isdigit(static_cast<unsigned char>(c)) || c == '.')) return false;
        start = c == '.';
    }
    return !start;
}

}  // namespace

bool check_attr_overrides(const Program& program, const DeriveArgs& args) {
    for (const std::string& a : args.attrs) {
        const auto eq = a.find('=');
        if (eq == std::string::npos) continue;  // refused by finish_derive_args
        const std::string name = a.substr(0, eq), value = a.substr(eq + 1);
        const int id = program.find_attr(name);
        if (id < 0) continue;  // derive() names the rule file that lacks it
        AttrText parsed;
        std::string why;
        const AttrType type = declared_attr_type(program, id);
        if (!parse_attr_text(value, type, parsed, why)) {
            std::cerr << "proclod: error: --attr " << shown(a) << ": attribute '" << name << "' " << why << "\n";
            return false;
        }
    }
    return true;
}

bool finish_derive_args(DeriveArgs& args) {
    for (const std::string& a : args.attrs) {
        const auto eq = a.find('=');
        if (eq == std::string::npos || eq == 0) {
            std::cerr << "proclod: error: --attr expects name=value (got " << shown(a) << ")\n";
            return false;
        }
        if (!attr_name_syntax(a.substr(0, eq))) {
            std::cerr << "proclod: error: --attr expects name=value with an attribute name (letters, digits, '_', "
                         "'.' between names), got " << shown(a) << "\n";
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
    std::vector<std::string> parts;
    for (std::size_t a = 0;;) {
        const std::size_t b = text.find(':', a);
        parts.push_back(text.substr(a, b == std::string::npos ? std::string::npos : b - a));
        if (b == std::string::npos) break;
        a = b + 1;
    }
    if (parts.size() > (step ? 3u : 2u)) return false;
    std::uint64_t v[3] = {0, 0, 1};
    for (std::size_t i = 0; i < parts.size(); ++i)
        if (!parse_uint(parts[i], i == 2 ? 1 : 0, std::numeric_limits<int>::max(), v[i])) return false;
    first = int(v[0]);
    last = parts.size() > 1 ? int(v[1]) : first;
    if (step) *step = int(v[2]);
    return first <= last && last < count;
}

bool parse_size(const std::string& text, int& w, int& h) {
    const std::size_t x = text.find_first_of("xX");
    if (x == std::string::npos) return false;
    std::uint64_t a = 0, b = 0;
    if (!parse_uint(text.substr(0, x), 1, kMaxPngSide, a) || !parse_uint(text.substr(x + 1), 1, kMaxPngSide, b))
        return false;
    w = int(a);
    h = int(b);
    return true;
}

std::string size_usage(const std::string& option, const std::string& text) {
    return option_value_error(option, "WIDTHxHEIGHT in pixels, each from 1 to " + std::to_string(kMaxPngSide), text);
}

bool parse_camera(const std::string& text, Camera& cam) {
    std::vector<std::string> groups;
    for (std::size_t a = 0;;) {
        const std::size_t b = text.find(':', a);
        groups.push_back(text.substr(a, b == std::string::npos ? std::string::npos : b - a));
        if (b == std::string::npos) break;
        a = b + 1;
    }
    if (groups.size() != 2 && groups.size() != 3) return false;
    const auto point = [](const std::string& g, vec3& p) {
        double v[3];
        std::size_t a = 0;
        for (int i = 0; i < 3; ++i) {
            const std::size_t b = i < 2 ? g.find(',', a) : g.size();
            if (b == std::string::npos || !parse_real(g.substr(a, b - a), -1e9, 1e9, v[i])) return false;
            a = b + 1;
        }
        p = vec3(v[0], v[1], v[2]);
        return true;
    };
    Camera c = cam;
    if (!point(groups[0], c.position) || !point(groups[1], c.look_at)) return false;
    if (groups.size() == 3 && !parse_real(groups[2], 0, 180, c.fov_y)) return false;
    if (!(c.fov_y > 0 && c.fov_y < 180) || !(glm::length(c.look_at - c.position) > 0)) return false;
    cam = c;
    return true;
}

bool format_pattern(const std::string& pattern, int frame, std::string& out) {
    const auto pos = pattern.find('%');
    if (pos == std::string::npos) return false;
    std::size_t end = pos + 1;
    while (end < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[end]))) ++end;
    if (end >= pattern.size() || pattern[end] != 'd' || pattern.find('%', end) != std::string::npos) return false;
    const std::string digits = pattern.substr(pos + 1, end - pos - 1);
    if (digits.size() > 3 || (!digits.empty() && std::stoi(digits) > kMaxPatternWidth)) return false;
    const std::size_t width = digits.empty() ? 0 : std::size_t(std::stoi(digits));
    std::string number = std::to_string(frame);
    if (number.size() < width) number.insert(0, width - number.size(), digits[0] == '0' ? '0' : ' ');
    out = pattern.substr(0, pos) + number + pattern.substr(end + 1);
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

void write_prints(const Model& model) {
    if (model.stats.prints.empty()) return;
    std::fflush(stdout);
    std::string out;
    for (const PrintRecord& p : model.stats.prints) out += p.at + ": print: " + printable(p.text, 0, std::string::npos) + "\n";
    std::fwrite(out.data(), 1, out.size(), stderr);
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

std::string impostor_folder(const std::string& cache_dir) {
    return cache_dir.empty() ? std::string() : (std::filesystem::path(cache_dir) / "impostors").string();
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
    if (dir.empty()) return;  // no cache folder: the impostors stay untextured
    GlContext* ctx = gl_context(diags);
    if (!ctx) return;
    const int n = bake_impostors(*ctx, model, dir, ImpostorOptions{}, diags);
    if (n > 0) std::printf("baked %d impostor image(s) into %s\n", n, dir.c_str());
}

}  // namespace proclod::cli
