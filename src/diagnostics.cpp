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
    std::string s = file ? *file : std::string("<input>");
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
    for (const Diagnostic& d : items_)
        if (d.severity == s && d.loc.file == loc.file && d.loc.line == loc.line &&
            d.loc.column == loc.column && d.message == message)
            return;
    items_.push_back({s, loc, std::move(message)});
    if (echo_) *echo_ << items_.back().str() << '\n';
}

int Diagnostics::error_count() const {
    std::lock_guard lock(mutex_);
    return int(std::count_if(items_.begin(), items_.end(),
                             [](const Diagnostic& d) { return d.severity == Severity::Error; }));
}

int Diagnostics::warning_count() const {
    std::lock_guard lock(mutex_);
    return int(std::count_if(items_.begin(), items_.end(),
                             [](const Diagnostic& d) { return d.severity == Severity::Warning; }));
}

std::vector<Diagnostic> Diagnostics::all() const {
    std::lock_guard lock(mutex_);
    return items_;
}

void Diagnostics::print(std::ostream& os) const {
    for (const Diagnostic& d : all()) os << d.str() << '\n';
}

}  // namespace proclod
