// Loading a rule program: imports, name registration and resolution.
//
// Every namespace (the main file, each import under its prefix) registers its
// rules, attributes and functions under "prefix + name". A rule the importer
// defines as `alias.Name` has the same key as the imported file's `Name` and
// replaces it, as CGA's rule extension does. An imported attribute takes the
// value of the importer's attribute of the same name unless protected in
// the import's parenthesised list, or overridden there with `= value`.
#include "resolve/program.hpp"

#include "core/files.hpp"
#include "core/paths.hpp"

#include "core/names.hpp"
#include "grammar/parser.hpp"
#include "resolve/builtins.hpp"
#include "resolve/comp_selectors.hpp"

#include <sys/stat.h>

#include <filesystem>
#include <functional>
#include <map>
#include <set>

namespace proclod {

using namespace ast;
namespace fs = std::filesystem;

static std::string key(const std::string& qname, int arity) { return qname + "/" + std::to_string(arity); }

std::string Program::canonical(const std::string& qname) const {
    if (alias_prefixes.empty()) return qname;
    std::string q = qname;
    // Left to right: after a replacement the canonical part needs no more,
    // but what follows may name an alias inside it.
    for (std::size_t from = 0;;) {
        const std::size_t dot = q.find('.', from);
        if (dot == std::string::npos) return q;
        auto it = alias_prefixes.find(q.substr(0, dot + 1));
        if (it == alias_prefixes.end()) {
            from = dot + 1;
            continue;
        }
        q = it->second + q.substr(dot + 1);
        from = it->second.size();
    }
}

int Program::find_rule(const std::string& qname, int arity) const {
    auto it = rule_index.find(key(canonical(qname), arity));
    return it == rule_index.end() ? -1 : it->second;
}

int Program::find_rule_any_arity(const std::string& qname) const {
    for (int a = 0; a < 16; ++a)
        if (int r = find_rule(qname, a); r >= 0) return r;
    return -1;
}

int Program::find_attr(const std::string& qname) const {
    auto it = attr_index.find(canonical(qname));
    return it == attr_index.end() ? -1 : it->second;
}

int Program::find_function(const std::string& qname, int arity) const {
    auto it = function_index.find(key(canonical(qname), arity));
    return it == function_index.end() ? -1 : it->second;
}

std::uint32_t Program::intern_name(const std::string& name) {
    auto [it, inserted] = name_index.emplace(name, std::uint32_t(names.size()));
    if (inserted) names.push_back(name);
    return it->second;
}

int Program::find_name(const std::string& name) const {
    auto it = name_index.find(name);
    return it == name_index.end() ? -1 : int(it->second);
}

int Program::start_rule(const std::string& start, Diagnostics& diags) const {
    if (!start.empty()) {
        int r = find_rule(start, 0);
        if (r < 0) r = find_rule_any_arity(start);
        if (r < 0)
            diags.error(SourceLoc{intern_path(main_path), 0, 0}, "start rule '" + start + "' is not defined");
        return r;
    }
    if (files.empty()) return -1;
    const File& main = *files.front();
    for (const Rule& r : main.rules)
        for (const Annotation& a : r.annotations)
            if (a.name == "StartRule") return find_rule(r.name, int(r.params.size()));
    if (int r = find_rule("Lot", 0); r >= 0) return r;
    for (const Rule& r : main.rules)
        if (r.params.empty()) return find_rule(r.name, 0);
    return main.rules.empty() ? -1 : find_rule(main.rules.front().name, int(main.rules.front().params.size()));
}

namespace {

std::string unqualified(const std::string& qname) {
    auto dot = qname.rfind('.');
    return dot == std::string::npos ? qname : qname.substr(dot + 1);
}

/// Identifiers that operations take as keywords (axes, selectors, modes).
bool is_keyword_symbol(const std::string& s) {
    static const std::set<std::string, std::less<>> words = {
        "x", "y", "z", "xy", "xz", "yx", "yz", "zx", "zy", "xyz", "f", "e", "v", "fe", "u",
        "adjust", "noAdjust", "front", "back", "left", "right", "top", "bottom", "side",
        "all", "vertical", "horizontal", "aslant", "nutant", "inside", "border", "remainder",
        "shape", "edge", "edges", "faces", "vertices", "uvSpace", "unitSpace", "uniform",
        "gaussian", "random", "byHeight", "byAngle", "scopeCenter", "scopeOrigin", "abs", "rel",
        "keepSizeAdjustSize", "keepSizeAndPosition", "keepSize", "fitSize", "zeroScope",
        "zeroScopeCenter", "lowest", "highest", "world", "object", "scope", "pivot", "xyCenter",
        "both", "none", "seedian", "isConcave", "strict", "merge", "mergeAll", "cut", "keep",
        "straight", "curved", "orientation", "distance", "intra", "inter", "normal", "up",
        "sx", "sy", "sz", "first", "last", "even", "odd", "length", "width", "height", "area",
        "true", "false", "yUp", "zUp", "xUp", "max", "min", "doubled", "exact", "position",
        "rgb", "hsv", "triangle", "quad", "upAxis", "unit", "inherit", "nearest", "farthest",
        "center", "origin", "elevation", "street", "streetSide", "streetSides", "noStreetSide",
        "byLongestEdge", "byStreetWidth", "flatTop", "centered", "everyVertex", "extend",
        "longest", "shortest", "occlude", "intersect", "line", "auto", "segment", "corner",
        "ridge", "gable", "hip", "eave", "valley", "xzUp", "surface", "volume", "largestArea", "any", "zDown",
        "noStreetSides", "yDown", "scopeOrigin.x", "cornerCenter", "localScope", "largest",
        "smallest", "collectiveAllFaces", "separatePerFace", "uv", "uvUniform", "maxSlope", "azimuth",
        "zenith", "pos", "dir", "orient", "nonManifold", "kept", "trimmed",
        // setupProjection's axes in the scope (scope.* is otherwise shape attributes)
        "scope.xy", "scope.xz", "scope.yx", "scope.yz", "scope.zx", "scope.zy"};
    if (words.count(s)) return true;
    // Namespaces of keywords; scope., split., comp., material., pivot., trim.
    // and initialShape. hold shape attributes instead (is_shape_attribute).
    for (const char* prefix : {"world.", "object.", "face.", "vertex.", "street.", "edge.",
                               "horizontal.", "vertical.", "uv.", "UV."})
        if (s.rfind(prefix, 0) == 0) return true;
    return false;
}

/// The namespaces of CGA's shape attributes: a name in one of them that is
/// not a known attribute is a typo, not a keyword.
bool in_shape_attribute_namespace(const std::string& s) {
    for (const char* prefix : {"scope.", "split.", "comp.", "material.", "pivot.", "trim.", "initialShape."})
        if (s.rfind(prefix, 0) == 0) return true;
    return false;
}

/// Names CGA defines that the interpreter does not model: shape attributes
/// it has no query for (builtins has the rest) and geometry functions it
/// lacks. Rules that read them still check, as in CityEngine; they read as
/// their own name.
const std::vector<std::string>& unmodelled_cga_names() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> n = {
            "initialShape.startRule",
            "material.shader", "material.shininess", "material.reflectivity", "material.bumpValue",
            "material.opacitymap.mode", "material.opacitymap.cutoff",
            "material.ambient.r", "material.ambient.g", "material.ambient.b",
            "material.diffuse.r", "material.diffuse.g", "material.diffuse.b",
            "material.specular.r", "material.specular.g", "material.specular.b",
            "material.emissive.r", "material.emissive.g", "material.emissive.b", "material.color", "material.map",
            // CGA's geometry functions that the interpreter does not have,
            // written without parentheses (the others are built-ins).
            "geometry.uMin", "geometry.uMax", "geometry.vMin", "geometry.vMax", "geometry.volume",
            "geometry.nEdges", "geometry.nHoles", "geometry.isOriented", "geometry.isInside",
            "geometry.isClosedSurface", "geometry.boundaryLength"};
        for (const char* map : {"colormap", "bumpmap", "dirtmap", "specularmap", "opacitymap", "normalmap",
                                "emissivemap", "occlusionmap", "roughnessmap", "metallicmap"}) {
            const std::string m = std::string("material.") + map;
            if (m != "material.colormap") n.push_back(m);  // material.colormap is a query
            for (const char* t : {".su", ".sv", ".tu", ".tv", ".rw"}) n.push_back(m + t);
        }
        return n;
    }();
    return names;
}

bool is_unmodelled_cga_name(const std::string& s) {
    static const std::set<std::string, std::less<>> known(unmodelled_cga_names().begin(),
                                                           unmodelled_cga_names().end());
    return known.count(s) > 0;
}

class Resolver {
public:
    Resolver(Program& p, Diagnostics& d, std::vector<std::string> roots, ImportOverrides overrides)
        : p_(p), d_(d), roots_(std::move(roots)), overrides_(std::move(overrides)) {}

    void load(std::unique_ptr<File> main) {
        p_.main_path = main->path;
        // Imports are read from the main file's folder and the allowed roots only.
        roots_.insert(roots_.begin(), fs::path(main->path).parent_path().string());
        add_namespace(std::move(main), "", -1, nullptr, 0);
        register_names();
        link_attrs();
        for (std::size_t i = 0; i < p_.rules.size(); ++i) resolve_rule(int(i));
        for (std::size_t i = 0; i < p_.functions.size(); ++i) resolve_function(int(i));
        for (std::size_t i = 0; i < p_.attrs.size(); ++i) resolve_attr(int(i));
        for (std::size_t n = 0; n < p_.namespaces.size(); ++n) resolve_import_overrides(int(n));
    }

private:
    // ---- loading -----------------------------------------------------------
    /// Identity of the file at `path` (device and inode), or its normalized
    /// absolute path when it cannot be had.
    static std::string file_identity(const std::string& path) {
        struct stat st {};
        if (::stat(path.c_str(), &st) == 0)
            return std::to_string(std::uint64_t(st.st_dev)) + ":" + std::to_string(std::uint64_t(st.st_ino));
        std::error_code ec;
        return fs::weakly_canonical(path, ec).string();
    }

    /// `path` as a message shows it: relative to the main file's folder when under it.
    std::string shown_path(const std::string& path) const {
        const fs::path base = fs::path(p_.main_path).parent_path();
        const fs::path rel = fs::path(path).lexically_relative(base.empty() ? fs::path(".") : base);
        if (!rel.empty() && *rel.begin() != "..") return rel.string();
        return path;
    }

    /// Whether a file above namespace `ns` (it included) defines a name under
    /// `prefix` (an extension of that import: `alias.Rule --> ...`).
    bool extended(int ns, const std::string& prefix) const {
        for (int a = ns; a >= 0; a = p_.namespaces[std::size_t(a)].parent) {
            const std::string& own = p_.namespaces[std::size_t(a)].prefix;
            if (prefix.compare(0, own.size(), own) != 0) continue;
            const std::string rel = prefix.substr(own.size());
            const File& f = *p_.namespaces[std::size_t(a)].file;
            const auto under = [&](const std::string& name) { return name.compare(0, rel.size(), rel) == 0; };
            for (const Rule& r : f.rules)
                if (under(r.name)) return true;
            for (const Attr& at : f.attrs)
                if (under(at.name)) return true;
            for (const Function& fn : f.functions)
                if (under(fn.name)) return true;
        }
        return false;
    }

    /// The file at `path` (identity `ident`), parsed; its text is read once
    /// however many namespaces take it.
    std::unique_ptr<File> read_import(const std::string& path, const std::string& ident) {
        auto it = texts_.find(ident);
        if (it == texts_.end()) {
            std::string text, why;
            if (!read_input_file(path, text, why, p_.max_input_bytes)) {
                d_.error(SourceLoc{intern_path(path), 0, 0}, "rule file " + why);
                return nullptr;
            }
            it = texts_.emplace(ident, std::move(text)).first;
        }
        return parse_source(it->second, path, d_);
    }

    void add_namespace(std::unique_ptr<File> file, std::string prefix, int parent, const Import* im, int depth) {
        int id = int(p_.namespaces.size());
        p_.namespaces.push_back(Namespace{prefix, file.get(), parent, im});
        const File* f = file.get();
        idents_.push_back(file_identity(f->path));
        p_.files.push_back(std::move(file));
        // This file's imports: alias -> (import, identity, canonical prefix), to find shared ones.
        struct Seen {
            const Import* im;
            std::string ident;
            std::string prefix;  ///< empty when the import made no namespace
        };
        std::map<std::string, Seen> seen;
        for (const Import& sub : f->imports) {
            const std::string sub_prefix = prefix + sub.alias + ".";
            if (auto dup = seen.find(sub.alias); dup != seen.end()) {
                d_.error(sub.loc, "import alias '" + sub.alias + "' is already used by the import of '" +
                                      dup->second.im->path + "' at " + dup->second.im->loc.str() +
                                      "; this import of '" + sub.path + "' is ignored");
                d_.note(dup->second.im->loc, "'" + sub.alias + "' first imported here");
                continue;
            }
            Seen& entry = seen.emplace(sub.alias, Seen{&sub, {}, {}}).first->second;
            if (depth >= kMaxImportDepth) {
                d_.error(sub.loc, "imports nested more than " + std::to_string(kMaxImportDepth) +
                                      " deep (the import depth limit); '" + sub.path + "' is not read");
                continue;
            }
            std::string path = resolve_path(f->path, sub.path);
            if (!path_within(path, roots_)) {
                d_.error(sub.loc, "import '" + sub.path + "' is outside the folders rule files may be read from (" +
                                      roots_text(roots_) + "); refused");
                missing_.insert(sub_prefix);
                continue;
            }
            std::error_code ec;
            if (!fs::exists(path, ec)) {
                // Like a missing asset: a warning; references into it evaluate to 0 / leaves.
                d_.warning(sub.loc, "imported rule file '" + sub.path + "' not found (looked for " + path +
                                        "); its rules, attributes and functions are unavailable");
                missing_.insert(sub_prefix);
                continue;
            }
            const std::string ident = file_identity(path);
            entry.ident = ident;
            std::vector<int> chain;  // the importing namespaces, innermost first
            bool cyclic = false;
            for (int a = id; a >= 0; a = p_.namespaces[std::size_t(a)].parent) {
                chain.push_back(a);
                if (idents_[std::size_t(a)] == ident) {
                    cyclic = true;
                    break;
                }
            }
            if (cyclic) {
                std::string cycle;
                for (auto a = chain.rbegin(); a != chain.rend(); ++a)
                    cycle += shown_path(p_.namespaces[std::size_t(*a)].file->path) + " -> ";
                cycle += shown_path(path);
                d_.error(sub.loc, "cyclic import: " + cycle);
                continue;
            }
            // An import of a file this file already imports, both without
            // overrides and neither extended above: the same namespace.
            const auto plain = [](const Import& i) { return !i.has_overrides && i.styles.empty(); };
            if (plain(sub) && !extended(id, sub_prefix)) {
                const Seen* same = nullptr;
                for (const auto& [alias, other] : seen)
                    if (other.im != &sub && !other.prefix.empty() && other.ident == ident && plain(*other.im) &&
                        !extended(id, other.prefix))
                        same = &other;
                if (same) {
                    p_.alias_prefixes.emplace(sub_prefix, same->prefix);
                    entry.prefix = same->prefix;
                    continue;
                }
            }
            if (int(p_.namespaces.size()) >= kMaxNamespaces) {
                d_.error(sub.loc, "more than " + std::to_string(kMaxNamespaces) +
                                      " imported namespaces (a file imported along too many paths); '" + sub.path +
                                      "' is not read");
                continue;
            }
            std::unique_ptr<File> child;
            if (auto ov = overrides_.find(int(p_.namespaces.size())); ov != overrides_.end()) {
                if (ov->second && ov->second->path == path) child = std::move(ov->second);
                else d_.error(sub.loc, "internal: the rewritten copy of '" + sub.path + "' does not match its import");
            } else {
                child = read_import(path, ident);
            }
            if (!child) continue;
            entry.prefix = sub_prefix;
            add_namespace(std::move(child), sub_prefix, id, &sub, depth + 1);
        }
    }

    static std::string resolve_path(const std::string& from, const std::string& rel) {
        fs::path r(rel);
        if (r.is_absolute()) return rel;
        return (fs::path(from).parent_path() / r).lexically_normal().string();
    }

    // ---- registration ------------------------------------------------------
    void register_names() {
        // Main file first, so an importer's `alias.Rule` wins over the import's `Rule`.
        for (std::size_t n = 0; n < p_.namespaces.size(); ++n) {
            const Namespace& ns = p_.namespaces[n];
            for (const Rule& r : ns.file->rules) {
                std::string q = ns.prefix + r.name;
                std::string k = key(q, int(r.params.size()));
                auto it = p_.rule_index.find(k);
                if (it != p_.rule_index.end()) {
                    RuleInfo& old = p_.rules[it->second];
                    if (old.ns == int(n)) {
                        // Same file: the later definition wins (as in CityEngine, with a warning).
                        d_.warning(r.loc, "rule '" + r.name + "' with " + std::to_string(r.params.size()) +
                                              " parameter(s) redefined; this definition replaces the one at " +
                                              old.rule->loc.str());
                        old.rule = &r;
                    }
                    continue;  // an importer's extension keeps precedence
                }
                p_.rule_index.emplace(k, int(p_.rules.size()));
                p_.rules.push_back(RuleInfo{&r, int(n), q, p_.intern_name(unqualified(r.name))});
            }
            for (const Attr& a : ns.file->attrs) {
                std::string q = ns.prefix + a.name;
                auto it = p_.attr_index.find(q);
                if (it != p_.attr_index.end()) {
                    AttrInfo& old = p_.attrs[it->second];
                    if (old.ns == int(n)) {
                        d_.warning(a.loc, "'" + a.name + "' redefined; this definition replaces the one at " +
                                              old.attr->loc.str());
                        old.attr = &a;
                        old.value = a.value.get();
                        old.is_const = a.is_const;
                    }
                    continue;
                }
                p_.attr_index.emplace(q, int(p_.attrs.size()));
                p_.attrs.push_back(AttrInfo{&a, int(n), q, a.value.get(), int(n), -1, a.is_const});
            }
            for (const Function& f : ns.file->functions) {
                std::string q = ns.prefix + f.name;
                std::string k = key(q, int(f.params.size()));
                auto it = p_.function_index.find(k);
                if (it != p_.function_index.end()) {
                    FunctionInfo& old = p_.functions[it->second];
                    if (old.ns == int(n)) {
                        d_.warning(f.loc, "function '" + f.name + "' redefined; this definition replaces the one at " +
                                              old.fn->loc.str());
                        old.fn = &f;
                    }
                    continue;
                }
                p_.function_index.emplace(k, int(p_.functions.size()));
                p_.functions.push_back(FunctionInfo{&f, int(n), q});
            }
        }
    }

    /// Attribute forwarding from importer to import, and `attr = value` overrides.
    void link_attrs() {
        for (std::size_t n = 1; n < p_.namespaces.size(); ++n) {
            const Namespace& ns = p_.namespaces[n];
            const Namespace& parent = p_.namespaces[ns.parent];
            const Import& im = *ns.import;
            for (const Attr& a : ns.file->attrs) {
                if (a.is_const) continue;
                int id = p_.find_attr(ns.prefix + a.name);
                if (id < 0) continue;
                const ImportOverride* ov = nullptr;
                for (const ImportOverride& o : im.overrides)
                    if (!o.is_rule && o.name == a.name) ov = &o;
                if (ov && ov->value) {
                    p_.attrs[id].value = ov->value.get();
                    p_.attrs[id].value_ns = ns.parent;
                    continue;
                }
                if (ov || (im.has_overrides && im.overrides.empty())) continue;  // protected
                int from = p_.find_attr(parent.prefix + a.name);
                if (from >= 0 && !p_.attrs[from].is_const) p_.attrs[id].forward = from;
            }
            for (const ImportOverride& o : im.overrides) {
                if (o.is_rule || p_.find_attr(ns.prefix + o.name) >= 0) continue;
                d_.warning(o.loc, "'" + o.name + "' is not an attribute of '" + im.path + "'");
            }
        }
    }

    // ---- resolution --------------------------------------------------------
    struct Scope {
        int ns = 0;
        const std::vector<Param>* params = nullptr;
    };

    void resolve_rule(int id) {
        const RuleInfo& ri = p_.rules[id];
        Scope sc{ri.ns, &ri.rule->params};
        check_params(ri.rule->params);
        resolve_seq(const_cast<Seq&>(ri.rule->body), sc);
    }

    void resolve_function(int id) {
        const FunctionInfo& fi = p_.functions[id];
        Scope sc{fi.ns, &fi.fn->params};
        check_params(fi.fn->params);
        resolve_expr(*const_cast<Function*>(fi.fn)->body, sc);
    }

    void resolve_attr(int id) {
        const AttrInfo& ai = p_.attrs[id];
        Scope sc{ai.value_ns, nullptr};
        if (ai.value) resolve_expr(*const_cast<Expr*>(ai.value), sc);
    }

    void resolve_import_overrides(int n) {
        const Namespace& ns = p_.namespaces[n];
        if (!ns.import) return;
        for (const ImportOverride& o : ns.import->overrides)
            if (o.is_rule) resolve_seq(const_cast<Seq&>(o.seq), Scope{ns.parent, nullptr});
    }

    void check_params(const std::vector<Param>& ps) {
        for (std::size_t i = 0; i < ps.size(); ++i)
            for (std::size_t j = 0; j < i; ++j)
                if (ps[i].name == ps[j].name) d_.error(ps[i].loc, "duplicate parameter '" + ps[i].name + "'");
    }

    void resolve_seq(Seq& seq, const Scope& sc) {
        for (Stmt& s : seq) resolve_stmt(s, sc);
    }

    void resolve_stmt(Stmt& s, const Scope& sc) {
        switch (s.kind) {
        case StmtKind::Nil: return;
        case StmtKind::Push: resolve_seq(s.body, sc); return;
        case StmtKind::Case:
        case StmtKind::Stochastic:
            for (Branch& b : s.branches) {
                if (b.cond) resolve_expr(*b.cond, sc);
                resolve_seq(b.seq, sc);
            }
            return;
        case StmtKind::Call: break;
        }
        const Namespace& ns = p_.namespaces[sc.ns];
        int arity = int(s.args.size());
        int op = s.name.find('.') == std::string::npos && !s.dot ? builtins::find_op(s.name) : -1;
        if (op >= 0) {
            const builtins::OpInfo& info = builtins::op_info(op);
            s.res_kind = CallKind::Operation;
            s.res_index = op;
            warn_if_unsupported(s.loc, s.name, info.support, info.note);
            if (arity < info.min_args || (info.max_args >= 0 && arity > info.max_args)) {
                std::string want = info.min_args == info.max_args ? std::to_string(info.min_args)
                                   : info.max_args < 0 ? std::to_string(info.min_args) + " or more"
                                   : std::to_string(info.min_args) + " to " + std::to_string(info.max_args);
                d_.error(s.loc, "operation '" + s.name + "' takes " + want + " argument(s), got " +
                                    std::to_string(arity));
            }
            if (s.has_block && !info.block) d_.error(s.loc, "operation '" + s.name + "' takes no { } block");
            // Keywords are bare arguments (split(x)), each operation its own.
            for (auto& a : s.args) resolve_expr(*a, sc, info.keywords);
            for (Part& part : s.parts)
                resolve_part(part, sc, info.op == builtins::Op::Split || info.op == builtins::Op::SplitArea);
            if (info.op == builtins::Op::Comp) builtins::check_comp_selectors(s, d_);
            if (info.op == builtins::Op::Set) warn_unwritten_map(s);
            if (info.op == builtins::Op::ProjectUV) warn_unwritten_uv_set(s);
            // A Focus label becomes a tag: give it a name id before derivation.
            if (info.op == builtins::Op::Focus && arity == 2 && s.args[1]->kind == ExprKind::String)
                p_.intern_name(s.args[1]->text);
            return;
        }
        if (s.has_block) d_.error(s.loc, "'" + s.name + "' is not an operation that takes a { } block");
        int r = s.dot ? -1 : p_.find_rule(ns.prefix + s.name, arity);
        // Arguments of a rule are values; of a leaf or an undefined rule
        // (an operation proclod does not know, say), they may be keywords.
        for (auto& a : s.args) resolve_expr(*a, sc, r >= 0 ? std::string_view() : builtins::kAnyKeyword);
        if (s.dot) {
            s.res_kind = CallKind::Leaf;
            s.res_index = int(p_.intern_name(unqualified(s.name)));
            return;
        }
        if (!s.import_args.empty()) resolve_import_args(s, sc, r);
        if (r >= 0) {
            s.res_kind = CallKind::Rule;
            s.res_index = r;
            return;
        }
        int other = p_.find_rule_any_arity(ns.prefix + s.name);
        if (other >= 0) {
            d_.error(s.loc, "rule '" + s.name + "' takes " + std::to_string(p_.rules[other].rule->params.size()) +
                                " argument(s), got " + std::to_string(arity) + " (defined at " +
                                p_.rules[other].rule->loc.str() + ")");
        } else if (builtins::find_fn(s.name) >= 0) {
            d_.error(s.loc, "'" + s.name + "' is a function, not a shape operation or rule");
        } else if (!in_missing_import(ns.prefix + s.name, s.loc, "rule")) {
            d_.warning(s.loc, "undefined rule '" + s.name + "'; the shape is kept as a leaf");
        }
        s.res_kind = CallKind::Leaf;
        s.res_index = int(p_.intern_name(unqualified(s.name)));
    }

    /// alias(attr = value, ...).Rule: each attr must be one of the import's.
    void resolve_import_args(Stmt& s, const Scope& sc, int rule) {
        const Namespace& ns = p_.namespaces[sc.ns];
        const std::string alias = s.import_alias.empty() ? s.name.substr(0, s.name.rfind('.')) : s.import_alias;
        s.import_arg_attrs.clear();
        for (auto& [name, value] : s.import_args) {
            resolve_expr(*value, sc);
            int a = p_.find_attr(ns.prefix + alias + "." + name);
            if (a < 0 && rule >= 0)
                d_.error(value->loc, "import '" + alias + "' has no attribute '" + name + "'");
            s.import_arg_attrs.push_back(a);
        }
    }

    void resolve_part(Part& part, const Scope& sc, bool is_split) {
        // Split sizes are expressions; comp/setback selectors are keywords.
        if (part.key) resolve_expr(*part.key, sc, is_split ? std::string_view() : builtins::kAnyKeyword);
        if (part.depth) resolve_expr(*part.depth, sc);
        resolve_seq(part.seq, sc);
        for (Part& p : part.parts) resolve_part(p, sc, is_split);
    }

    /// `keywords`: the keyword symbols `e` may be when it is a name (an
    /// argument of an operation or built-in function that takes keywords,
    /// see builtins::OpInfo::keywords, or an operand of one); arrays, indices,
    /// case values and call arguments inside it take their own.
    void resolve_expr(Expr& e, const Scope& sc, std::string_view keywords = {}) {
        switch (e.kind) {
        case ExprKind::Ident: resolve_ident(e, sc, keywords); return;
        case ExprKind::Call: resolve_call(e, sc); return;
        case ExprKind::Binary:
        case ExprKind::Unary:
        case ExprKind::Relative:
        case ExprKind::Floating:  // setback(d) { !street.front : ... }
            for (auto& k : e.kids) resolve_expr(*k, sc, keywords);
            return;
        default:
            for (auto& k : e.kids) resolve_expr(*k, sc);
            return;
        }
    }

    static bool takes_keyword(std::string_view keywords, const std::string& name) {
        if (keywords == builtins::kAnyKeyword) return is_keyword_symbol(name);
        return builtins::keyword_listed(keywords, name);
    }

    void resolve_ident(Expr& e, const Scope& sc, std::string_view keywords) {
        if (sc.params) {
            for (std::size_t i = 0; i < sc.params->size(); ++i)
                if ((*sc.params)[i].name == e.text) {
                    e.res_kind = RefKind::Param;
                    e.res_index = int(i);
                    return;
                }
        }
        const Namespace& ns = p_.namespaces[sc.ns];
        if (int a = p_.find_attr(ns.prefix + e.text); a >= 0) {
            e.res_kind = RefKind::Attr;
            e.res_index = a;
            return;
        }
        if (int f = p_.find_function(ns.prefix + e.text, 0); f >= 0) {
            e.res_kind = RefKind::Function;
            e.res_index = f;
            return;
        }
        if (int q = builtins::find_query(e.text); q >= 0) {
            e.res_kind = RefKind::Builtin;
            e.res_index = q;
            const builtins::QueryInfo& info = builtins::query_info(builtins::Query(q));
            warn_if_unsupported(e.loc, e.text, info.support, info.note);
            return;
        }
        // In operation arguments and block selectors, keywords come before
        // built-in functions of the same name (`inside`, `border`).
        if (takes_keyword(keywords, e.text)) return;  // evaluates to its own name
        // A zero-argument built-in function written without parentheses (geometry.area).
        if (int fn = builtins::find_fn(e.text); fn >= 0 && builtins::fn_info(fn).min_args == 0) {
            e.kind = ExprKind::Call;
            resolve_call(e, sc);
            return;
        }
        if (is_unmodelled_cga_name(e.text)) return;  // known to CGA, not modelled: its own name
        if (in_missing_import(ns.prefix + e.text, e.loc, "attribute")) {
            e.res_kind = RefKind::Missing;
            return;
        }
        const bool shape_attr = in_shape_attribute_namespace(e.text);
        std::vector<std::string> pool = names_in_scope(sc);
        if (!shape_attr && !keywords.empty() && keywords != builtins::kAnyKeyword)
            for (std::size_t at = 0; at < keywords.size();) {
                std::size_t end = std::min(keywords.find(' ', at), keywords.size());
                if (keywords[end - 1] != '.') pool.emplace_back(keywords.substr(at, end - at));
                at = end + 1;
            }
        d_.error(e.loc, std::string(shape_attr ? "unknown shape attribute '" : "unknown identifier '") + e.text +
                            "'" + did_you_mean(nearest_names(e.text, pool, 1)));
    }

    /// Every shape attribute and query a rule can read.
    static std::vector<std::string> shape_attribute_names() {
        std::vector<std::string> pool = unmodelled_cga_names();
        for (std::string_view q : builtins::query_names()) pool.emplace_back(q);
        return pool;
    }

    /// The names a bare identifier in `sc` can refer to, for suggestions:
    /// parameters, attributes and functions (imported ones as alias.name),
    /// shape attributes and zero-argument built-in functions.
    std::vector<std::string> names_in_scope(const Scope& sc) const {
        std::vector<std::string> pool;
        if (sc.params)
            for (const Param& prm : *sc.params) pool.push_back(prm.name);
        const std::string& prefix = p_.namespaces[sc.ns].prefix;
        auto visible = [&](const std::string& qname) {
            if (qname.size() > prefix.size() && qname.compare(0, prefix.size(), prefix) == 0)
                pool.push_back(qname.substr(prefix.size()));
        };
        for (const AttrInfo& a : p_.attrs) visible(a.qname);
        for (const FunctionInfo& f : p_.functions) visible(f.qname);
        for (std::string& n : shape_attribute_names()) pool.push_back(std::move(n));
        for (int i = 0; i < builtins::fn_count(); ++i)
            if (builtins::fn_info(i).min_args == 0) pool.emplace_back(builtins::fn_info(i).name);
        return pool;
    }

    void resolve_call(Expr& e, const Scope& sc) {
        const Namespace& ns = p_.namespaces[sc.ns];
        int arity = int(e.kids.size());
        if (int f = p_.find_function(ns.prefix + e.text, arity); f >= 0) {
            for (auto& k : e.kids) resolve_expr(*k, sc);
            e.res_kind = RefKind::Function;
            e.res_index = f;
            return;
        }
        if (int fn = builtins::find_fn(e.text); fn >= 0) {
            const builtins::FnInfo& info = builtins::fn_info(fn);
            for (auto& k : e.kids) resolve_expr(*k, sc, info.keywords);
            e.res_kind = RefKind::Builtin;
            e.res_index = fn;
            warn_if_unsupported(e.loc, e.text, info.support, info.note);
            if (arity < info.min_args || (info.max_args >= 0 && arity > info.max_args))
                d_.error(e.loc, "function '" + e.text + "' takes " + std::to_string(info.min_args) +
                                    (info.max_args == info.min_args ? "" :
                                     info.max_args < 0 ? " or more" : " to " + std::to_string(info.max_args)) +
                                    " argument(s), got " + std::to_string(arity));
            return;
        }
        for (auto& k : e.kids) resolve_expr(*k, sc);
        for (int a = 0; a < 12; ++a)
            if (a != arity && p_.find_function(ns.prefix + e.text, a) >= 0) {
                d_.error(e.loc, "function '" + e.text + "' takes " + std::to_string(a) + " argument(s), got " +
                                    std::to_string(arity));
                return;
            }
        if (in_missing_import(ns.prefix + e.text, e.loc, "function")) {
            e.res_kind = RefKind::Missing;
            return;
        }
        if (is_unmodelled_cga_name(e.text)) {  // geometry.vMax(): CGA has it, the interpreter does not
            d_.error(e.loc, "function '" + e.text + "' is not supported");
            return;
        }
        std::vector<std::string> pool;
        const std::string& prefix = ns.prefix;
        for (const FunctionInfo& f : p_.functions)
            if (f.qname.size() > prefix.size() && f.qname.compare(0, prefix.size(), prefix) == 0)
                pool.push_back(f.qname.substr(prefix.size()));
        for (int i = 0; i < builtins::fn_count(); ++i) pool.emplace_back(builtins::fn_info(i).name);
        d_.error(e.loc, "unknown function '" + e.text + "'" + did_you_mean(nearest_names(e.text, pool, 1)));
    }

    /// Every use of a built-in that is not supported yet is a warning, so
    /// that nothing is ignored silently (--strict makes it an error).
    /// set(material.bumpmap | dirtmap | specularmap [.su ...], v): CGA's
    /// legacy maps, which glTF has no place for (the CGA reference's export
    /// table): said at the call, as the value is not written.
    void warn_unwritten_map(const Stmt& s) {
        if (s.args.empty() || s.args[0]->kind != ExprKind::Ident) return;
        const std::string& t = s.args[0]->text;
        for (const std::string_view map : {"material.bumpmap", "material.dirtmap", "material.specularmap"})
            if (t.rfind(map, 0) == 0 && (t.size() == map.size() || t[map.size()] == '.'))
                d_.warning(s.args[0]->loc, "set(" + t + ", ...): glTF has no place for CGA's " +
                                               std::string(map.substr(9)) + " (nor does proclod's OBJ output); "
                                               "the map is not written");
    }

    /// projectUV(4) / projectUV(5): the coordinates of the opacity map and
    /// the normal map (the CGA texturing page's uv sets 4 and 5). glTF output
    /// carries uv set 0 only (TEXCOORD_0), which those maps then use, as
    /// CGA does for a map whose set is not defined: said at the call.
    void warn_unwritten_uv_set(const Stmt& s) {
        if (s.args.empty() || s.args[0]->kind != ExprKind::Number) return;
        const double n = s.args[0]->number;
        if (n != 4 && n != 5) return;
        d_.warning(s.args[0]->loc, std::string("projectUV(") + (n == 4 ? "4" : "5") +
                                       "): uv set " + (n == 4 ? "4 (the opacitymap's)" : "5 (the normalmap's)") +
                                       " is not written; the glTF output has uv set 0 only, and the map is written "
                                       "with its coordinates");
    }

    void warn_if_unsupported(SourceLoc loc, const std::string& name, builtins::Support support,
                             std::string_view note) {
        if (support != builtins::Support::Unsupported) return;
        d_.warning(loc, "'" + name + "' is not supported yet: " + std::string(note));
    }

    /// True (and warns) when `qname` refers into an import whose file is missing.
    bool in_missing_import(const std::string& written, SourceLoc loc, const char* what) {
        const std::string qname = p_.canonical(written);
        for (const std::string& m : missing_)
            if (qname.rfind(m, 0) == 0) {
                d_.warning(loc, std::string(what) + " '" + qname + "' belongs to a missing import; using 0");
                return true;
            }
        return false;
    }

    Program& p_;
    Diagnostics& d_;
    std::vector<std::string> roots_;  ///< folders imports may be read from
    std::set<std::string> missing_;  ///< prefixes of imports whose files are missing
    std::vector<std::string> idents_;  ///< per namespace: its file's identity
    std::map<std::string, std::string> texts_;  ///< file identity -> text read
    ImportOverrides overrides_;      ///< pre-parsed imports by namespace index
};

}  // namespace

std::unique_ptr<Program> build_program(std::unique_ptr<File> main, Diagnostics& diags,
                                       const std::vector<std::string>& allowed_roots, ImportOverrides overrides,
                                       const Limits& limits) {
    auto p = std::make_unique<Program>();
    p->max_input_bytes = limits.max_input_bytes;
    Resolver(*p, diags, allowed_roots, std::move(overrides)).load(std::move(main));
    return p;
}

std::unique_ptr<Program> load_program(const std::string& path, Diagnostics& diags,
                                      const std::vector<std::string>& allowed_roots, const Limits& limits) {
    auto f = parse_file(path, diags, limits.max_input_bytes);
    if (!f) return nullptr;
    return build_program(std::move(f), diags, allowed_roots, {}, limits);
}

}  // namespace proclod
