// CGA parser and pretty-printer: parse_source must never crash on any bytes,
// and when a first parse reports no error, print_file must give text that
// parses, again without error, to the same AST (same_ast). A mismatch traps.
#include "fuzz_common.hpp"

#include "grammar/parser.hpp"

namespace {
constexpr std::size_t kMaxInput = 8 * 1024;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace proclod;
    if (size > kMaxInput) return 0;
    const std::string_view text = proclod_fuzz::as_text(data, size);
    Diagnostics d1;
    std::unique_ptr<ast::File> first = parse_source(text, "fuzz.cga", d1);
    if (!first) __builtin_trap();  // documented: always returns a File
    if (d1.has_errors()) return 0;

    const std::string printed = print_file(*first);
    Diagnostics d2;
    std::unique_ptr<ast::File> second = parse_source(printed, "printed.cga", d2);
    if (!second || d2.has_errors()) {
        std::fprintf(stderr, "round trip: the printed text does not parse:\n");
        for (const Diagnostic& d : d2.all()) std::fprintf(stderr, "  %s\n", d.str().c_str());
        std::fprintf(stderr, "--- printed ---\n%s\n---\n", printed.c_str());
        __builtin_trap();
    }
    if (!same_ast(*first, *second)) {
        std::fprintf(stderr, "round trip: parse(print(parse(x))) != parse(x)\n--- printed ---\n%s\n---\n",
                     printed.c_str());
        __builtin_trap();
    }
    // Printing is a fixed point after one round.
    if (print_file(*second) != printed) {
        std::fprintf(stderr, "round trip: print(parse(print(f))) != print(f)\n");
        __builtin_trap();
    }
    return 0;
}
