// What the proclod commands share: the Command interface, option groups that
// several commands declare (lots, derivation, limits, assets), argument
// parsers, and the output discipline (nothing is written after an error).
//
// Exit codes: 0 success, 1 errors in the input (diagnostics printed),
// 2 wrong command-line usage.
#pragma once

#include "interp/derive.hpp"
#include "core/files.hpp"
#include "proclod/diagnostics.hpp"
#include "proclod/geometry.hpp"
#include "proclod/io.hpp"
#include "io/stage.hpp"
#include "lod/scene.hpp"
#include "lod/lod_pipeline.hpp"
#include "proclod/render.hpp"

#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace proclod::cli {

/// One subcommand: declares its options on the app, and runs when chosen.
class Command {
public:
    virtual ~Command() = default;
    /// Adds the subcommand and its options to `app`; returns it.
    virtual CLI::App* add(CLI::App& app) = 0;
    /// Runs with the parsed options; returns the exit code.
    virtual int run(Diagnostics& diags) = 0;
};

// The commands, by the file that holds them.
std::unique_ptr<Command> derive_command();   // derive_cmd.cpp
std::unique_ptr<Command> check_command();
std::unique_ptr<Command> graph_command();
std::unique_ptr<Command> tags_command();
std::unique_ptr<Command> lod_command();      // lod_cmd.cpp
std::unique_ptr<Command> bench_command();
std::unique_ptr<Command> render_command();   // render_cmd.cpp
std::unique_ptr<Command> compare_command();
std::unique_ptr<Command> bake_command();

/// "proclod: error: unknown command 'drive'; did you mean 'derive'? (commands: ...)"
std::string unknown_command_message(const std::string& word, const std::vector<std::string>& commands);

// ---- options several commands take ------------------------------------------

/// --lot, --lots and --lot-map.
struct LotOptions {
    std::string lot = "20x30";
    std::string lots_file;
    std::string lot_map;  ///< --lot-map: property names -> start rules and attributes (lot_map.hpp)
};

/// Declares --lot, --lots and --lot-map; `note` ends each help text.
void add_lot_options(CLI::App* cmd, LotOptions& lots, const std::string& note = "");

/// The lots the options name. On failure `exit_code` is 2 for a bad --lot
/// (usage) and 1 for a bad lot file (input), and the result is empty.
std::vector<Lot> make_lots(const LotOptions& lo, const Limits& limits, Diagnostics& diags, int& exit_code);

/// A derivation's options as the command line gives them.
struct DeriveArgs {
    DeriveOptions options;
    std::vector<std::string> attrs;   ///< --attr name=value
    std::vector<std::string> assets;  ///< --assets folders
};

/// What add_derive_options declares besides --assets.
enum DeriveOptionSet : unsigned {
    kSeed = 1u << 0,      ///< --seed
    kStart = 1u << 1,     ///< --start
    kAttr = 1u << 2,      ///< --attr
    kLimits = 1u << 3,    ///< --max-depth, --max-shapes, --max-triangles ... --max-input-bytes
    kThreads = 1u << 4,   ///< --threads
    kAllDeriveOptions = kSeed | kStart | kAttr | kLimits | kThreads,
};

/// Declares --metadata none|lots|leaves (what product data glTF models
/// carry; default lots), on every command that writes models.
void add_model_options(CLI::App* cmd, GltfOptions& gltf);

/// Declares --assets and the options in `set`.
void add_derive_options(CLI::App* cmd, DeriveArgs& args, unsigned set);

/// Checks every --attr value against the type its attribute's declaration
/// gives it (number, boolean, string: strictly, see parse_attr_text), before
/// any derivation. False (with a message naming --attr and the value) for a
/// value that does not fit: a usage error. Unknown names are left to derive().
bool check_attr_overrides(const Program& program, const DeriveArgs& args);

/// Moves --attr and --assets into args.options. False (with a message) for a
/// malformed --attr: a usage error.
bool finish_derive_args(DeriveArgs& args);

// ---- argument parsers ---------------------------------------------------------
// Values are read whole and strictly: decimal only (no hex, octal, digit
// separators, signs on unsigned values, trailing text), range-checked.

/// A decimal integer in [min, max].
bool parse_uint(const std::string& text, std::uint64_t min, std::uint64_t max, std::uint64_t& out);
bool parse_int(const std::string& text, std::int64_t min, std::int64_t max, std::int64_t& out);
/// A finite decimal number in [min, max].
bool parse_real(const std::string& text, double min, double max, double& out);

/// "proclod: error: OPTION expects WHAT (got 'VALUE')".
std::string option_value_error(const std::string& option, const std::string& what, const std::string& value);

/// Numeric options parsed with the functions above; a bad value is a usage
/// error (exit 2) naming the option, the value and the range.
CLI::Option* add_uint_option(CLI::App* cmd, const std::string& name, std::uint64_t& target, const std::string& help,
                             std::uint64_t min, std::uint64_t max);
CLI::Option* add_int_option(CLI::App* cmd, const std::string& name, int& target, const std::string& help, int min,
                            int max);
CLI::Option* add_real_option(CLI::App* cmd, const std::string& name, double& target, const std::string& help,
                             double min, double max, const std::string& what);


/// N, A:B, or A:B:STEP (only with `step`): frames within [0, count).
bool parse_frames(const std::string& text, int count, int& first, int& last, int* step = nullptr);
/// WIDTHxHEIGHT in pixels, each 1..kMaxPngSide.
bool parse_size(const std::string& text, int& w, int& h);
/// The usage error of a bad WIDTHxHEIGHT `text` of `option`, with the range.
std::string size_usage(const std::string& option, const std::string& text);
/// "px,py,pz:lx,ly,lz[:fov]" -> camera.
bool parse_camera(const std::string& text, Camera& cam);
/// Widest field format_pattern takes (%0200d): a file name holds 255 bytes.
inline constexpr int kMaxPatternWidth = 200;
/// out_%04d.glb with frame 7 -> out_0007.glb: one %d, with an optional
/// width of at most kMaxPatternWidth (a leading 0 pads with zeros); false
/// for anything else. Never truncates.
bool format_pattern(const std::string& pattern, int frame, std::string& out);

// ---- outputs -----------------------------------------------------------------
// A run with errors writes no output: every target keeps the file it held
// (or stays absent). Targets are checked before any work, against each other
// and the inputs (RunFiles, outputs.hpp), staged, and renamed into place
// together only once everything succeeded.

/// 1 with errors, else 0.
int finish(const Diagnostics& diags);

/// Says that a failed run wrote nothing; returns the exit code 1.
int nothing_written(const Diagnostics& diags);

/// Prints "N warning(s), M error(s)" to stderr when there were any.
void print_counts(const Diagnostics& diags);

/// Writes the model's print(value) lines to stderr, in derivation order,
/// each as "file:line:col: print: VALUE".
void write_prints(const Model& model);

/// Can `path` (the value of `option`) be written? Its folder must exist and
/// be writable, and a model needs a known format. Checked before any work
/// and reported as the command's own error: no input is at fault.
bool output_writable(const std::string& option, const std::string& path, bool model = false);

// ---- LoD and rendering -----------------------------------------------------------

/// The report of the LoD rewrite: groups and focus placements.
void print_rewrite(const LodPipeline& lp);

/// --cache, else the configuration's cache_dir, else the default cache folder.
std::string cache_folder(const std::string& option, const LodConfig& config);

/// Impostor images live in the cache's impostors/ folder, keyed by asset
/// content hash; empty without a cache (the caller bakes into a private
/// folder then, never into the working folder).
std::string impostor_folder(const std::string& cache_dir);

/// The offscreen GL context, made on first use (nullptr with one warning
/// when there is none: impostors stay untextured, renders are impossible).
GlContext* gl_context(Diagnostics& diags);

/// Bakes the images of the model's assets that are not in `dir` yet.
void bake_missing_impostors(const Model& model, const std::string& dir, Diagnostics& diags);

}  // namespace proclod::cli
