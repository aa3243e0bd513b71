// Diagnostics collection and formatting.
#include "proclod/diagnostics.hpp"

#include <algorithm>
#include <memory>
#include <ostream>
#include <set>
#include <unordered_set>

namespace proclod {

const std::string* intern_path(std::string_view path) {
    static std::mutex mutex;
    static std::set<std::string, std::less<>> paths;
    std::lock_guard lock(mutex);
    auto it = paths.find(path);
    if (it == paths.end()) it = paths.emplace(path).first;
    return &*it;
}

std::string SourceLoc::str() const {
    std::string s = file ? *file : std::string("proclod");  // no input is at fault
    if (line > 0) {
        s += ':' + std::to_string(line);
        if (column > 0) s += ':' + std::to_string(column);
    }
    return s;
}

static const char* severity_name(Severity s) {
    switch (s) {
    case Severity::Note: return "note";
    case Severity::Warning: return "warning";
    case Severity::Error: return "error";
    }
    return "error";
}

std::string Diagnostic::str() const {
    return loc.str() + ": " + severity_name(severity) + ": " + message;
}

void Diagnostics::report(Severity s, SourceLoc loc, std::string message) {
    if (strict_ && s == Severity::Warning) s = Severity::Error;
    std::lock_guard lock(mutex_);
    std::string key = std::to_string(int(s)) + '\0' + loc.str() + '\0' + message;
    if (!seen_.insert(std::move(key)).second) return;
    counts_[int(s)]++;
    // Counts stay exact; beyond kMaxKept the texts are dropped (one note says so).
    if (items_.size() == kMaxKept) {
        items_.push_back({Severity::Note, loc, "too many diagnostics; further ones are counted but not shown"});
        if (echo_) *echo_ << items_.back().str() << '\n';
    }
    if (items_.size() > kMaxKept) return;
    items_.push_back({s, loc, std::move(message)});
    if (echo_) *echo_ << items_.back().str() << '\n';
}

int Diagnostics::error_count() const {
    std::lock_guard lock(mutex_);
    return counts_[int(Severity::Error)];
}

int Diagnostics::warning_count() const {
    std::lock_guard lock(mutex_);
    return counts_[int(Severity::Warning)];
}

std::vector<Diagnostic> Diagnostics::all() const {
    std::lock_guard lock(mutex_);
    return items_;
}

void Diagnostics::print(std::ostream& os) const {
    for (const Diagnostic& d : all()) os << d.str() << '\n';
}

}  // namespace proclod
