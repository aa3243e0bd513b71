// Keep expressions: compile_keep on arbitrary text (foci "door" and
// "ground_windows", a few known tags), then evaluation of what compiles on a
// fixed set of products, with and without a camera.
#include "fuzz_common.hpp"
#include "fuzz_keep_common.hpp"

namespace {
constexpr std::size_t kMaxInput = 4 * 1024;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace proclod;
    if (size > kMaxInput) return 0;
    const auto& scene = proclod_fuzz::keep_scene();
    static const KeepSymbols symbols = scene.symbols({"door", "ground_windows"});
    Diagnostics diags;
    std::optional<KeepProgram> prog = compile_keep(proclod_fuzz::as_text(data, size), symbols, {}, diags);
    if (prog.has_value() == diags.has_errors()) __builtin_trap();  // nullopt exactly when there was an error
    if (prog) scene.evaluate(*prog);
    return 0;
}
