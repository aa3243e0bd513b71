#include "core/paths.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace proclod {

namespace fs = std::filesystem;

bool path_within(const std::string& path, const std::vector<std::string>& roots) {
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
    if (ec) return false;
    for (const std::string& r : roots) {
        std::error_code rec;
        const fs::path root = fs::weakly_canonical(fs::absolute(r.empty() ? "." : r, rec), rec);
        if (rec) continue;
        auto [pi, ri] = std::mismatch(p.begin(), p.end(), root.begin(), root.end());
        // Every component of the root matched (a trailing empty one from "dir/" too).
        if (ri == root.end() || (std::next(ri) == root.end() && ri->empty())) return true;
    }
    return false;
}

std::string roots_text(const std::vector<std::string>& roots) {
    std::vector<std::string> seen;
    std::string out;
    for (const std::string& r : roots) {
        const std::string shown = r.empty() ? std::string(".") : r;
        if (std::find(seen.begin(), seen.end(), shown) != seen.end()) continue;
        seen.push_back(shown);
        out += (out.empty() ? "" : ", ") + shown;
    }
    return out;
}

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

}  // namespace proclod
