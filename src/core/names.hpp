// Name suggestions for diagnostics ("did you mean ...").
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace proclod {

/// Levenshtein distance ignoring ASCII case, for "did you mean" suggestions
/// in every part that reads user names (rules, configs, keep expressions).
std::size_t edit_distance(std::string_view a, std::string_view b);
/// Up to `count` names of `pool` nearest to `name` (case-insensitive edit
/// distance at most max(2, |name|/2)), nearest first.
std::vector<std::string> nearest_names(std::string_view name, const std::vector<std::string>& pool,
                                       std::size_t count = 3);

}  // namespace proclod
