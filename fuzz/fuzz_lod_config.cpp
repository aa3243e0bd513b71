// LoD configurations (TOML): parse_lod_config, then what `proclod lod` does
// with a configuration that reads: the focus selects parsed as tag
// expressions, the keep expression compiled with the configuration's
// locator and evaluated on a fixed scene, and the camera path sampled.
#include "fuzz_common.hpp"
#include "fuzz_keep_common.hpp"

#include "grammar/lod_config.hpp"
#include "grammar/tag_expr.hpp"

#include <cmath>

namespace {
constexpr std::size_t kMaxInput = 16 * 1024;

void check_loc(const proclod::SourceLoc& loc) {
    if (loc.line < 0 || loc.column < 0) __builtin_trap();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace proclod;
    if (size > kMaxInput) return 0;
    LodConfig cfg;
    Diagnostics diags;
    const bool ok = parse_lod_config(proclod_fuzz::as_text(data, size), "/nonexistent-proclod-fuzz/lod.toml", cfg, diags);
    if (ok == diags.has_errors()) __builtin_trap();  // false exactly when an error was reported
    if (!ok) return 0;

    // Locations of every byte of the keep text and of the selects.
    for (std::size_t i = 0; i <= cfg.keep.size(); ++i) check_loc(cfg.keep_location(i));
    std::vector<std::string> focus_names;
    for (const FocusSpec& f : cfg.focus) {
        focus_names.push_back(f.name);
        for (std::size_t i = 0; i <= f.select.size(); ++i) check_loc(f.select_location(i));
        std::string error;
        std::size_t at = 0;
        auto e = TagExpr::parse(f.select, error, at);
        if (e) {
            e->bind([](std::string_view n) -> std::int64_t { return std::int64_t(n.size() % 3) - 1; });
            const std::uint32_t tags[] = {0, 1};
            (void)e->eval(tags);
            std::string too_complex;
            if (!e->positive_conjuncts(too_complex) && too_complex.empty()) __builtin_trap();  // a refusal says why
        } else {
            check_loc(f.select_location(at));
        }
    }
    for (const std::string& t : cfg.targets) (void)glob_match(t, "Window");

    // The camera path: frames in range, finite cameras.
    const int frames = cfg.frame_count();
    if (frames < 1) __builtin_trap();
    for (int i : {0, frames / 2, frames - 1}) {
        const Camera c = cfg.camera_at_frame(i);
        if (!std::isfinite(c.position.x) || !std::isfinite(c.look_at.z)) __builtin_trap();
    }

    const auto& scene = proclod_fuzz::keep_scene();
    // The scene has indices for two foci; KeepEnv allows fewer than the symbols.
    const KeepSymbols symbols = scene.symbols(focus_names);
    const LodConfig* c = &cfg;
    Diagnostics keep_diags;
    auto prog = compile_keep(cfg.keep, symbols, [c](std::size_t o) { return c->keep_location(o); }, keep_diags);
    if (prog) scene.evaluate(*prog);
    return 0;
}
