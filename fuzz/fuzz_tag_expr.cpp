// Tag expressions (Focus selections): TagExpr::parse on arbitrary text; what
// parses is bound, evaluated against a few tag sets and expanded to its
// positive conjuncts. A parse error must point inside the text.
#include "fuzz_common.hpp"
#include "core/names.hpp"

#include "grammar/tag_expr.hpp"

#include <algorithm>

namespace {
constexpr std::size_t kMaxInput = 4 * 1024;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace proclod;
    if (size > kMaxInput) return 0;
    const std::string_view text = proclod_fuzz::as_text(data, size);
    std::string error;
    std::size_t at = 0;
    std::optional<TagExpr> e = TagExpr::parse(text, error, at);
    if (!e) {
        if (error.empty() || at > text.size()) __builtin_trap();
        return 0;
    }
    // Each name gets an id from its first character; some are unknown (-1).
    e->bind([](std::string_view n) -> std::int64_t {
        if (n.empty()) return -1;
        const unsigned char c = static_cast<unsigned char>(n[0]);
        return c % 5 == 0 ? -1 : std::int64_t(c % 7);
    });
    const std::vector<std::vector<std::uint32_t>> sets = {{}, {0}, {1, 2}, {0, 1, 2, 3, 4, 5, 6}, {3, 6}};
    for (const auto& s : sets) (void)e->eval(s);
    std::string too_complex;
    const auto conj = e->positive_conjuncts(too_complex);
    if (!conj) {
        if (too_complex.empty()) __builtin_trap();  // a refusal says which bound
        return 0;
    }
    if (conj->size() > TagExpr::kMaxConjuncts) __builtin_trap();  // documented cap
    for (const auto& c : *conj)
        for (const std::string& n : c)
            if (std::find(e->names().begin(), e->names().end(), n) == e->names().end()) __builtin_trap();
    (void)nearest_names(text.substr(0, 32), e->names());
    return 0;
}
