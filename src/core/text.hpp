// Small character helpers shared by the readers of user text.
#pragma once

namespace proclod {

/// The value of hexadecimal digit `c` (0-9, a-f, A-F), or -1.
constexpr int hex_digit(char c) {
    return c >= '0' && c <= '9'   ? c - '0'
           : c >= 'a' && c <= 'f' ? c - 'a' + 10
           : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                  : -1;
}

}  // namespace proclod
