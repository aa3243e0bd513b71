// Content hashing: FNV-1a, 64 bits (Fowler, Noll, Vo). Keys of the asset and
// level caches and of impostor images; not for security.
#pragma once

#include <cstdint>
#include <ranges>
#include <string_view>
#include <type_traits>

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

/// FNV-1a of the object representation of `value` (trivially copyable, no
/// padding that matters to the caller), continuing from `h`.
template <class T>
    requires std::is_trivially_copyable_v<T> && (!std::ranges::range<T>)
std::uint64_t fnv1a64_value(const T& value, std::uint64_t h = kFnv1a64Basis) {
    return fnv1a64(std::string_view(reinterpret_cast<const char*>(&value), sizeof value), h);
}

/// FNV-1a of the bytes of a contiguous range of trivially copyable elements
/// (a vector, an array, a span), continuing from `h`. The length is not
/// hashed: prefix it (fnv1a64_value of the size) where ranges follow each other
/// and their boundary matters.
template <std::ranges::contiguous_range R>
    requires std::is_trivially_copyable_v<std::ranges::range_value_t<R>>
std::uint64_t fnv1a64_span(const R& values, std::uint64_t h = kFnv1a64Basis) {
    return fnv1a64(std::string_view(reinterpret_cast<const char*>(std::ranges::data(values)),
                                    std::ranges::size(values) * sizeof(std::ranges::range_value_t<R>)),
                   h);
}

}  // namespace proclod
