// Diagnostics collection and formatting.
#include "proclod/diagnostics.hpp"

#include <algorithm>
#include <cstring>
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

namespace {

/// Length of the valid UTF-8 sequence at `i`, or 0.
std::size_t utf8_length(std::string_view s, std::size_t i) {
    const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
    const unsigned char c = b(0);
    std::size_t n = c < 0x80 ? 1 : (c & 0xE0) == 0xC0 ? 2 : (c & 0xF0) == 0xE0 ? 3 : (c & 0xF8) == 0xF0 ? 4 : 0;
    if (n == 0 || i + n > s.size()) return 0;
    for (std::size_t k = 1; k < n; ++k)
        if ((b(k) & 0xC0) != 0x80) return 0;
    // Overlong forms, surrogates and code points past U+10FFFF are not UTF-8.
    if (n == 2 && c < 0xC2) return 0;
    if (n == 3 && ((c == 0xE0 && b(1) < 0xA0) || (c == 0xED && b(1) >= 0xA0))) return 0;
    if (n == 4 && ((c == 0xF0 && b(1) < 0x90) || c > 0xF4 || (c == 0xF4 && b(1) >= 0x90))) return 0;
    return n;
}

void append_hex(std::string& out, unsigned v, int digits, const char* prefix) {
    static const char* hex = "0123456789ABCDEF";
    out += prefix;
    for (int k = digits - 1; k >= 0; --k) out += hex[(v >> (4 * k)) & 0xF];
}

}  // namespace

/// Appends the character at `i` escaped as needed; returns its length.
static std::size_t append_printable(std::string& out, std::string_view text, std::size_t i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const std::size_t n = utf8_length(text, i);
    if (n == 0) {
        append_hex(out, c, 2, "\\x");  // not UTF-8: the byte's value
        return 1;
    }
    if (c < 0x20 || c == 0x7F) {
        if (c == '\n') out += "\\n";
        else if (c == '\t') out += "\\t";
        else if (c == '\r') out += "\\r";
        else append_hex(out, c, 2, "\\x");
        return 1;
    }
    if (n == 2 && c == 0xC2 && static_cast<unsigned char>(text[i + 1]) < 0xA0) {
        append_hex(out, static_cast<unsigned char>(text[i + 1]), 4, "\\u");  // C1 control
        return 2;
    }
    out.append(text.substr(i, n));
    return n;
}

std::string printable(std::string_view text, std::size_t max_run, std::size_t max_bytes) {
    constexpr std::size_t kKeep = 80;  // code points kept of a run that is cut
    std::string out;
    out.reserve(std::min(text.size(), max_bytes) + 16);
    for (std::size_t i = 0; i < text.size();) {
        if (out.size() >= max_bytes) {
            out += "... (" + std::to_string(text.size() - i) + " more bytes not shown)";
            break;
        }
        if (text[i] == ' ') {
            out += ' ';
            ++i;
            continue;
        }
        // One run of text without spaces: shown whole unless longer than max_run.
        std::size_t end = text.find(' ', i);
        if (end == std::string_view::npos) end = text.size();
        std::size_t points = 0;
        for (std::size_t k = i; k < end && points <= max_run; ++k)
            points += (static_cast<unsigned char>(text[k]) & 0xC0) != 0x80;
        const bool cut = max_run > 0 && points > max_run;
        std::size_t shown = 0;
        while (i < end && (!cut || shown < kKeep) && out.size() < max_bytes) {
            i += append_printable(out, text, i);
            ++shown;
        }
        if (cut && i < end) {
            // Closing quotes and punctuation of the run stay: 'NNN... (N more bytes)';
            std::size_t tail = end;
            while (tail > i && end - tail < 3 && std::strchr("'\")];:,.", text[tail - 1]) && text[tail - 1] != '\0')
                --tail;
            out += "... (" + std::to_string(tail - i) + " more bytes)";
            out.append(text.substr(tail, end - tail));
            i = end;
        }
    }
    return out;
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
    // The path is the user's too: shown escaped, not cut.
    return printable(loc.str(), 0, std::string::npos) + ": " + severity_name(severity) + ": " + message;
}

void Diagnostics::report(Severity s, SourceLoc loc, std::string message) {
    if (strict_ && s == Severity::Warning) s = Severity::Error;
    // Messages quote what users wrote: names, paths, expressions. Whatever
    // the site, that text is shown escaped and cut to a readable length.
    message = printable(message);
    std::lock_guard lock(mutex_);
    std::string key = std::to_string(int(s)) + '\0' + loc.str() + '\0' + message;
    if (!seen_.insert(std::move(key)).second) return;
    counts_[int(s)]++;
    // Counts stay exact; beyond kMaxKept the texts of warnings and notes are
    // dropped (one note says so), errors are kept up to twice as many, so a
    // flood of warnings cannot hide the error that stops the run.
    if (items_.size() == kMaxKept) {
        items_.push_back({Severity::Note, loc, "too many diagnostics; further warnings and notes are counted but not shown"});
        if (echo_) *echo_ << items_.back().str() << '\n';
    }
    if (items_.size() > kMaxKept && (s != Severity::Error || items_.size() > 2 * kMaxKept)) return;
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
