// User-facing diagnostics: collected, printed like a compiler, never an abort.
#pragma once

#include <string>
#include <string_view>
#include <vector>
#include <iosfwd>
#include <mutex>
#include <unordered_set>

namespace proclod {

/// A position in a source file. `file` points to an interned path that lives
/// as long as the program (see intern_path), so locations are cheap to copy.
struct SourceLoc {
    const std::string* file = nullptr;
    int line = 0;    ///< 1-based; 0 = unknown
    int column = 0;  ///< 1-based, in characters; 0 = unknown

    std::string str() const;  ///< "file:line:col", or what of it is known
};

/// Returns a stable pointer to a copy of `path` (same pointer for equal paths).
const std::string* intern_path(std::string_view path);

/// `text` as a diagnostic shows it: bytes that are not UTF-8 as \xNN,
/// control characters as \n, \t, \r, \xNN or \uNNNN; a run of more than
/// `max_run` code points without a space (a 10 MB name) keeps its first 80
/// and says how many bytes are left out (max_run 0: no cut), and the whole
/// is cut after about `max_bytes` bytes. Diagnostics::report applies it to
/// every message.
std::string printable(std::string_view text, std::size_t max_run = 200, std::size_t max_bytes = 2000);

enum class Severity { Note, Warning, Error };

struct Diagnostic {
    Severity severity = Severity::Error;
    SourceLoc loc;
    std::string message;

    std::string str() const;  ///< "file:line:col: error: message"
};

/// Collects diagnostics; thread safe. Duplicate diagnostics (same severity,
/// location and text) are kept once, so a problem hit by every shape of a
/// derivation is reported once.
class Diagnostics {
public:
    void report(Severity s, SourceLoc loc, std::string message);
    void error(SourceLoc loc, std::string message) { report(Severity::Error, loc, std::move(message)); }
    void warning(SourceLoc loc, std::string message) { report(Severity::Warning, loc, std::move(message)); }
    void note(SourceLoc loc, std::string message) { report(Severity::Note, loc, std::move(message)); }

    int error_count() const;
    int warning_count() const;
    bool has_errors() const { return error_count() > 0; }
    std::vector<Diagnostic> all() const;

    /// With strict set, warnings are reported as errors.
    void set_strict(bool strict) { strict_ = strict; }
    /// Echo each new diagnostic to `os` as it is reported (nullptr: off).
    void set_echo(std::ostream* os) { echo_ = os; }
    void print(std::ostream& os) const;

private:
    static constexpr std::size_t kMaxKept = 2000;
    mutable std::mutex mutex_;
    std::vector<Diagnostic> items_;
    std::unordered_set<std::string> seen_;
    int counts_[3] = {0, 0, 0};
    bool strict_ = false;
    std::ostream* echo_ = nullptr;
};

}  // namespace proclod
