// Rule files: a CGA rule file with its imports, parsed, resolved and checked,
// ready to derive (derive.hpp) or to get LoD (lod.hpp).
#pragma once

#include "proclod/diagnostics.hpp"
#include "proclod/limits.hpp"

#include <memory>
#include <string>
#include <vector>

namespace proclod {

class Program;  // the resolved program (internal: src/resolve)

struct RulesOptions {
    /// Folders imports may be read from besides the rule file's own folder
    /// (which is always allowed); a path that leaves them is refused.
    std::vector<std::string> allowed_roots;
    /// Limits::max_input_bytes bounds every rule file read.
    Limits limits;
};

/// A loaded rule set. Immutable once loaded: copies share it, and any number
/// of threads may derive from one Rules at once.
class Rules {
public:
    /// An empty rule set: valid() is false.
    Rules();
    ~Rules();
    Rules(const Rules&);
    Rules& operator=(const Rules&);

    /// Reads `path` (a .cga file) and its imports, binds every name and checks
    /// arities and references. Every problem goes to `diags` with its
    /// file:line:col. The result is valid() when no error was reported.
    static Rules load(const std::string& path, Diagnostics& diags, const RulesOptions& options = {});

    /// Loaded without errors.
    bool valid() const;
    /// The main rule file's path, as given to load().
    const std::string& path() const;
    /// Fully qualified names of every rule ("Lot", "st.Facade"), in file order.
    std::vector<std::string> rule_names() const;
    /// The rule a derivation starts from without DeriveOptions::start_rule:
    /// the main file's @StartRule, else Lot, else its first rule; "" if none.
    std::string default_start_rule() const;

    /// The resolved program, for the project's own tools (its type is internal).
    /// @pre valid()
    const Program& program() const;

private:
    std::shared_ptr<const Program> program_;
    bool valid_ = false;
};

}  // namespace proclod
