// Name suggestions for diagnostics ("did you mean ...").
#include "core/names.hpp"

#include <algorithm>
#include <cctype>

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

std::vector<std::string> nearest_names(std::string_view name, const std::vector<std::string>& pool, std::size_t count) {
    auto lower = [](std::string_view s) {
        std::string r(s);
        for (char& c : r) c = char(std::tolower(static_cast<unsigned char>(c)));
        return r;
    };
    const std::string key = lower(name);
    const std::size_t limit = std::max<std::size_t>(2, name.size() / 2);
    std::vector<std::pair<std::size_t, std::string>> scored;
    for (const std::string& p : pool) {
        std::size_t d = edit_distance(key, p);
        if (d <= limit) scored.emplace_back(d, p);
    }
    std::stable_sort(scored.begin(), scored.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    std::vector<std::string> out;
    for (auto& [d, p] : scored) {
        if (out.size() >= count) break;
        if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
    }
    return out;
}

}  // namespace proclod
