// Name suggestions for diagnostics ("did you mean ...").
#include "core/names.hpp"

#include <algorithm>
#include <utility>

namespace proclod {

std::size_t edit_distance(std::string_view a, std::string_view b) {
    auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? char(c - 'A' + 'a') : c; };
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diag = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1)});
            diag = up;
        }
    }
    return row[b.size()];
}

namespace {

bool near_at(std::size_t d, std::string_view name, std::string_view candidate) {
    return d <= std::max<std::size_t>(2, name.size() / 3) && d < std::min(name.size(), candidate.size());
}

/// Names of `pool` by distance to `name` (stable: pool order among equals),
/// only the near ones when `near_only`; at most `count`, no duplicates.
template <class S>
std::vector<std::string> ranked(std::string_view name, std::span<const S> pool, std::size_t count, bool near_only) {
    std::vector<std::pair<std::size_t, std::string_view>> scored;
    // A name of thousands of characters is no typo of a known one: scoring
    // looks at its start only, so a 10 MB name costs no more than a short one.
    constexpr std::size_t kMaxScored = 256;
    if (!near_only && name.size() > kMaxScored) name = name.substr(0, kMaxScored);
    for (const S& p : pool) {
        const std::string_view c(p);
        // The distance is at least the difference in length: skip what cannot be near.
        const std::size_t diff = name.size() > c.size() ? name.size() - c.size() : c.size() - name.size();
        if (near_only && (diff >= std::min(name.size(), c.size()) || diff > std::max<std::size_t>(2, name.size() / 3)))
            continue;
        const std::size_t d = edit_distance(name.substr(0, kMaxScored * 4), c.substr(0, kMaxScored * 4));
        if (!near_only || near_at(d, name, p)) scored.emplace_back(d, p);
    }
    std::stable_sort(scored.begin(), scored.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    std::vector<std::string> out;
    for (const auto& [d, p] : scored) {
        if (out.size() >= count) break;
        if (std::find(out.begin(), out.end(), p) == out.end()) out.emplace_back(p);
    }
    return out;
}

}  // namespace

bool is_near_name(std::string_view name, std::string_view candidate) {
    return near_at(edit_distance(name, candidate), name, candidate);
}

std::vector<std::string> nearest_names(std::string_view name, std::span<const std::string> pool, std::size_t count) {
    return ranked(name, pool, count, true);
}

std::vector<std::string> nearest_names(std::string_view name, std::span<const std::string_view> pool,
                                       std::size_t count) {
    return ranked(name, pool, count, true);
}

std::vector<std::string> ranked_names(std::string_view name, std::span<const std::string> pool, std::size_t count) {
    return ranked(name, pool, count, false);
}

std::string did_you_mean(std::span<const std::string> picks, std::string_view open, std::string_view close) {
    if (picks.empty()) return {};
    std::string out = "; did you mean ";
    for (std::size_t i = 0; i < picks.size(); ++i) {
        if (i > 0) out += " or ";
        out.append(open).append(picks[i]).append(close);
    }
    return out + "?";
}

}  // namespace proclod
