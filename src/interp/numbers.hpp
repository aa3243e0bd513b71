// User numbers as integers. Every conversion of a number a rule computed
// (an index, a count, a position in a string, a segment count, a colour
// byte) to an integer type goes through these: a cast of NaN, an infinity
// or a value outside the type is undefined behaviour, so the value is
// judged in floating point first.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>

namespace proclod::interp {

/// `x` truncated toward zero and clamped to [lo, hi] (lo <= hi); nullopt when
/// `x` is NaN (the caller decides what a NaN means).
inline std::optional<std::int64_t> to_integer(double x, std::int64_t lo, std::int64_t hi) {
    if (std::isnan(x)) return std::nullopt;
    if (x <= double(lo)) return lo;
    if (x >= double(hi)) return hi;
    return std::int64_t(x);  // strictly between lo and hi: representable
}

/// `x` as an index into `size` elements: truncated toward zero; nullopt when
/// it is NaN, negative or not below `size`.
inline std::optional<std::size_t> to_index(double x, std::size_t size) {
    if (!(x >= 0.0) || !(x < double(size))) return std::nullopt;  // also NaN
    const std::size_t k = std::size_t(x);
    if (k >= size) return std::nullopt;  // (double(size) may have rounded up)
    return k;
}

}  // namespace proclod::interp
