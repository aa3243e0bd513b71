// Name suggestions for diagnostics ("did you mean ...").
#pragma once

#include <cstddef>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace proclod {

/// Levenshtein distance ignoring ASCII case, for "did you mean" suggestions
/// in every part that reads user names (rules, configs, keep expressions).
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The one rule for a plausible typo, used by every "did you mean": `candidate`
/// is near `name` when their edit distance d is at most max(2, |name| / 3)
/// and smaller than the length of either (so a suggestion keeps a letter of
/// each: 'fov' -> 'fov_y' and 'mx' -> 'max', but no 'pi' for 'x').
bool is_near_name(std::string_view name, std::string_view candidate);

/// Up to `count` names of `pool` near `name` (is_near_name), nearest first;
/// among equally near names the first in `pool` comes first. No duplicates.
std::vector<std::string> nearest_names(std::string_view name, std::span<const std::string> pool,
                                       std::size_t count = 3);
std::vector<std::string> nearest_names(std::string_view name, std::span<const std::string_view> pool,
                                       std::size_t count = 3);
inline std::vector<std::string> nearest_names(std::string_view name, std::initializer_list<std::string_view> pool,
                                              std::size_t count = 3) {
    return nearest_names(name, std::span<const std::string_view>(pool.begin(), pool.size()), count);
}
/// Up to `count` names of `pool` in the order of nearest_names, near or not
/// (for a list of "nearest" names when none is near).
std::vector<std::string> ranked_names(std::string_view name, std::span<const std::string> pool,
                                      std::size_t count = 3);

/// "; did you mean 'a'?" ("'a' or 'b'" for several), each name between
/// `open` and `close`; "" when `picks` is empty.
std::string did_you_mean(std::span<const std::string> picks, std::string_view open = "'",
                         std::string_view close = "'");

}  // namespace proclod
