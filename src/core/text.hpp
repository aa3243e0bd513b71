// Small character helpers shared by the readers of user text.
#pragma once

#include <cstddef>
#include <string_view>

namespace proclod {

/// The value of hexadecimal digit `c` (0-9, a-f, A-F), or -1.
constexpr int hex_digit(char c) {
    return c >= '0' && c <= '9'   ? c - '0'
           : c >= 'a' && c <= 'f' ? c - 'a' + 10
           : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                  : -1;
}

/// Whether `t` is, whole, a plain decimal number: [+-] digits [. digits]
/// [(e|E) [+-] digits], with at least one digit before the exponent. No
/// hexadecimal, no digit separators, no "inf" or "nan", no spaces.
constexpr bool is_decimal_number(std::string_view t) {
    std::size_t i = 0, digits = 0;
    const auto digit = [&](std::size_t k) { return k < t.size() && t[k] >= '0' && t[k] <= '9'; };
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    while (digit(i)) ++i, ++digits;
    if (i < t.size() && t[i] == '.') {
        ++i;
        while (digit(i)) ++i, ++digits;
    }
    if (digits == 0) return false;
    if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
        ++i;
        if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
        if (!digit(i)) return false;
        while (digit(i)) ++i;
    }
    return i == t.size();
}

}  // namespace proclod
