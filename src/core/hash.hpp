// Content hashing: FNV-1a, 64 bits (Fowler, Noll, Vo). Keys of the asset and
// level caches and of impostor images; not for security.
#pragma once

#include <cstdint>
#include <string_view>

namespace proclod {

inline constexpr std::uint64_t kFnv1a64Basis = 1469598103934665603ull;

/// FNV-1a of `bytes`, continuing from `h` (the basis for a new hash).
constexpr std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h = kFnv1a64Basis) {
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

}  // namespace proclod
