// A resolved rule program: the main rule file with its imports, every name
// bound to a rule, attribute, function, operation or built-in.
#pragma once

#include "grammar/ast.hpp"
#include "proclod/diagnostics.hpp"
#include "proclod/limits.hpp"

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace proclod {

/// One loaded rule file under an import prefix ("" for the main file).
struct Namespace {
    std::string prefix;     ///< "" or "alias." (nested: "a.b.")
    const ast::File* file = nullptr;
    int parent = -1;
    const ast::Import* import = nullptr;  ///< the import that created it
};

struct RuleInfo {
    const ast::Rule* rule = nullptr;
    int ns = 0;            ///< namespace whose names the body resolves in
    std::string qname;     ///< fully qualified name, e.g. "st.Facade"
    std::uint32_t tag = 0; ///< index into Program::names (the rule's unqualified name)
};

struct AttrInfo {
    const ast::Attr* attr = nullptr;
    int ns = 0;
    std::string qname;
    const ast::Expr* value = nullptr;  ///< default value expression
    int value_ns = 0;                  ///< namespace the value resolves in
    int forward = -1;                  ///< attribute of the importer whose value this one takes
    bool is_const = false;
};

struct FunctionInfo {
    const ast::Function* fn = nullptr;
    int ns = 0;
    std::string qname;
};

class Program {
public:
    std::vector<std::unique_ptr<ast::File>> files;  ///< owned ASTs (one per namespace)
    std::vector<Namespace> namespaces;
    std::vector<RuleInfo> rules;
    std::vector<AttrInfo> attrs;
    std::vector<FunctionInfo> functions;
    std::vector<std::string> names;  ///< tag and shape-symbol names
    std::string main_path;
    /// The largest rule file read (Limits::max_input_bytes), for the imports
    /// and for every later re-read (the LoD rewrite).
    std::uint64_t max_input_bytes = Limits{}.max_input_bytes;

    /// Rule id for a qualified name and arity, or -1.
    int find_rule(const std::string& qname, int arity) const;
    /// Any rule with this qualified name (first arity), or -1.
    int find_rule_any_arity(const std::string& qname) const;
    int find_attr(const std::string& qname) const;
    int find_function(const std::string& qname, int arity) const;
    std::uint32_t intern_name(const std::string& name);
    int find_name(const std::string& name) const;

    /// The start rule: `start` if given (error when unknown), else the main
    /// file's @StartRule, else "Lot", else the first rule; -1 if none.
    int start_rule(const std::string& start, Diagnostics& diags) const;

    /// The canonical spelling of a qualified name: an import that shares
    /// the namespace of an earlier one (same file, same importer, nothing
    /// that tells them apart; see load_program) is an alias of it, and
    /// "b.Rule" reads as "a.Rule". Every find_* takes names through this.
    std::string canonical(const std::string& qname) const;
    /// Import prefixes that name a shared namespace ("b." -> "a."; nested
    /// ones in their canonical spelling, "a.b." -> "a.a.").
    std::unordered_map<std::string, std::string> alias_prefixes;

    /// Keys: "qname/arity".
    std::unordered_map<std::string, int> rule_index;
    std::unordered_map<std::string, int> attr_index;
    std::unordered_map<std::string, int> function_index;
    std::unordered_map<std::string, std::uint32_t> name_index;
};

/// Loads `path` and its imports (resolved relative to the importing file),
/// binds every name, and checks arity and references. Problems go to
/// `diags`; the program is returned even with errors (for `check`), or null
/// when the main file cannot be read.
/// Imports are read only from under the main file's folder and
/// `allowed_roots` (path_within); others are refused with an error.
/// Every file is read within `limits` (max_input_bytes).
/// A file is read once however often it is imported (by file identity), and
/// the imports of one file that name the same file without overrides share
/// one namespace, so a fan-out of imports costs its number of distinct
/// files, not of paths. A cycle of imports is an error naming the cycle at
/// the import that closes it; imports nest at most kMaxImportDepth deep, and
/// a program has at most kMaxNamespaces namespaces (errors saying so). Two
/// imports of one file under the same alias are an error.
inline constexpr int kMaxImportDepth = 256;
inline constexpr int kMaxNamespaces = 4096;

std::unique_ptr<Program> load_program(const std::string& path, Diagnostics& diags,
                                      const std::vector<std::string>& allowed_roots = {},
                                      const Limits& limits = {});

/// Imported files given already parsed, keyed by the index their namespace
/// gets in Program::namespaces (the main file is 0; imports follow depth
/// first, in the order they are written). Used for rewritten imports.
using ImportOverrides = std::map<int, std::unique_ptr<ast::File>>;

/// The same for a main file already parsed (imports relative to its path).
/// An import whose namespace index is in `overrides` takes that file instead
/// of reading its path, provided the override was parsed from the same path.
std::unique_ptr<Program> build_program(std::unique_ptr<ast::File> main, Diagnostics& diags,
                                       const std::vector<std::string>& allowed_roots = {},
                                       ImportOverrides overrides = {}, const Limits& limits = {});

}  // namespace proclod
