// LoD graph rewriting (paper §5.2): insert grouping and focus placement on
// fresh ASTs of the rule files (the main file and its imports), guided by the
// resolved program and its graph.
#include "rewrite/rewrite.hpp"
#include "core/names.hpp"

#include "resolve/builtins.hpp"
#include "graph/graph.hpp"
#include "grammar/lod_config.hpp"
#include "grammar/parser.hpp"
#include "grammar/tag_expr.hpp"

#include <algorithm>
#include <map>
#include <set>

namespace proclod {

using namespace ast;

namespace {

bool is_op(const Stmt& s, builtins::Op op) {
    return s.kind == StmtKind::Call && s.res_kind == CallKind::Operation && builtins::op_info(s.res_index).op == op;
}

/// An i() of an asset file; built-in primitives are polygons, not assets,
/// and have nothing to reduce.
bool is_insert(const Stmt& s) {
    if (!is_op(s, builtins::Op::Insert)) return false;
    return s.args.empty() || s.args[0]->kind != ExprKind::String || s.args[0]->text.rfind("builtin:", 0) != 0;
}

/// Calls `fn(orig, fresh, top)` for every statement of two parallel parses of
/// the same sequence; `top` is true where the statement works on the rule's
/// own shape (the body, its [ ] copies and its case/stochastic branches), not
/// on a split or comp child.
template <class Fn>
void walk(const Seq& orig, Seq& fresh, bool top, Fn&& fn);

template <class Fn>
void walk_parts(const std::vector<Part>& orig, std::vector<Part>& fresh, Fn&& fn) {
    for (std::size_t i = 0; i < orig.size() && i < fresh.size(); ++i) {
        walk(orig[i].seq, fresh[i].seq, false, fn);
        walk_parts(orig[i].parts, fresh[i].parts, fn);
    }
}

template <class Fn>
void walk(const Seq& orig, Seq& fresh, bool top, Fn&& fn) {
    for (std::size_t i = 0, j = 0; i < orig.size() && j < fresh.size(); ++i, ++j) {
        while (j + 1 < fresh.size() && fresh[j].synthetic) ++j;
        if (fresh[j].synthetic) break;
        const Stmt& o = orig[i];
        Stmt& f = fresh[j];
        fn(o, f, top);
        walk(o.body, f.body, top, fn);
        for (std::size_t b = 0; b < o.branches.size() && b < f.branches.size(); ++b)
            walk(o.branches[b].seq, f.branches[b].seq, top, fn);
        walk_parts(o.parts, f.parts, fn);
    }
}

ExprPtr string_expr(const std::string& text, SourceLoc loc) {
    auto e = std::make_unique<Expr>();
    e->kind = ExprKind::String;
    e->text = text;
    e->loc = loc;
    return e;
}

Stmt command(const std::string& name, std::vector<std::string> args, SourceLoc loc) {
    Stmt s;
    s.kind = StmtKind::Call;
    s.name = name;
    s.has_parens = true;
    s.synthetic = true;
    s.loc = loc;
    for (const std::string& a : args) s.args.push_back(string_expr(a, loc));
    return s;
}

class Rewriter {
public:
    Rewriter(const Program& p, const LodRewriteOptions& o, LodRewrite& out, Diagnostics& d)
        : p_(p), o_(o), out_(out), d_(d) {}

    bool run() {
        const std::size_t n_ns = p_.namespaces.size();
        if (n_ns == 0 || !p_.namespaces[0].file) {
            d_.error(SourceLoc{intern_path(p_.main_path), 0, 0}, "cannot re-read the rules to rewrite them");
            return false;
        }
        // A fresh AST of every rule file, one per namespace (a file imported
        // twice is rewritten for each of its namespaces).
        fresh_.resize(n_ns);
        touched_.assign(n_ns, false);
        for (std::size_t n = 0; n < n_ns; ++n) {
            const File& orig = *p_.namespaces[n].file;
            const std::string& path = n == 0 ? p_.main_path : orig.path;
            Diagnostics scratch;  // the file was checked when the program was loaded
            fresh_[n] = parse_file(path, scratch, p_.max_input_bytes);
            if (!fresh_[n]) {
                d_.error(SourceLoc{intern_path(path), 0, 0}, "cannot re-read '" + path + "' to rewrite it");
                return false;
            }
            if (fresh_[n]->rules.size() != orig.rules.size()) {
                d_.error(SourceLoc{intern_path(path), 0, 0}, "'" + path + "' changed while it was being rewritten");
                return false;
            }
        }
        for (std::size_t id = 0; id < p_.rules.size(); ++id) {
            const RuleInfo& info = p_.rules[id];
            const File& f = *p_.namespaces[std::size_t(info.ns)].file;
            const Rule* r = info.rule;
            if (!f.rules.empty() && r >= &f.rules.front() && r <= &f.rules.back())
                fresh_of_.emplace(int(id), Slot{info.ns, std::size_t(r - &f.rules.front())});
        }
        Diagnostics quiet;
        int start = p_.start_rule(o_.start_rule, quiet);
        graph_ = RuleGraph::build(p_, start);
        group_inserts();
        const bool ok = place_focus();
        out_.file = std::move(fresh_[0]);
        for (std::size_t n = 1; n < n_ns; ++n)
            if (touched_[n]) out_.imports.emplace(int(n), std::move(fresh_[n]));
        return ok;
    }

private:
    struct Slot {
        int ns = 0;             ///< namespace whose fresh file holds the rule
        std::size_t index = 0;  ///< index in that file's rules
    };

    const Program& p_;
    const LodRewriteOptions& o_;
    LodRewrite& out_;
    Diagnostics& d_;
    RuleGraph graph_;
    std::vector<std::unique_ptr<File>> fresh_;  ///< fresh AST per namespace
    std::vector<bool> touched_;                 ///< namespaces whose fresh AST was edited
    std::map<int, Slot> fresh_of_;              ///< rule id -> its rule in the fresh ASTs

    /// The rule in the fresh ASTs, to read.
    Rule& fresh(int rule) const {
        const Slot& s = fresh_of_.at(rule);
        return fresh_[std::size_t(s.ns)]->rules[s.index];
    }

    /// The rule in the fresh ASTs, to edit: its file is written out.
    Rule& edit(int rule) {
        touched_[std::size_t(fresh_of_.at(rule).ns)] = true;
        return fresh(rule);
    }

    bool is_target(int rule) const {
        const std::string& name = p_.rules[std::size_t(rule)].rule->name;
        for (const std::string& t : o_.targets)
            if (glob_match(t, name)) return true;
        return false;
    }

    bool has_insert(int rule) const {
        bool found = false;
        walk(p_.rules[std::size_t(rule)].rule->body, fresh(rule).body, true,
             [&](const Stmt& o, Stmt&, bool) { found |= is_insert(o); });
        return found;
    }

    /// The rule whose ConditionalLoD an insert rule's products share.
    int group_point(int rule) const {
        int node = graph_.node_of_rule(rule);
        if (node < 0) return rule;
        std::vector<int> preds;
        for (int pn : graph_.nodes()[std::size_t(node)].pred) {
            const GraphNode& n = graph_.nodes()[std::size_t(pn)];
            if (n.kind == GraphNode::Kind::Rule && graph_.reachable(pn)) preds.push_back(n.rule);
        }
        if (preds.size() != 1 || preds[0] == rule || !fresh_of_.count(preds[0])) return rule;
        int pred = preds[0];
        bool direct = true, any = false;
        walk(p_.rules[std::size_t(pred)].rule->body, fresh(pred).body, true,
             [&](const Stmt& o, Stmt&, bool top) {
                 if (o.kind == StmtKind::Call && o.res_kind == CallKind::Rule && o.res_index == rule) {
                     any = true;
                     direct &= top;
                 }
             });
        return any && direct ? pred : rule;
    }

    void group_inserts() {
        std::map<int, std::vector<int>> groups;  // group point -> member insert rules
        for (const auto& [id, slot] : fresh_of_) {
            (void)slot;
            if (is_target(id) && has_insert(id)) groups[group_point(id)].push_back(id);
        }
        for (auto& [at, members] : groups) {
            std::set<int> member_set(members.begin(), members.end());
            const std::string label = p_.rules[std::size_t(at)].rule->name;
            const bool own = member_set.count(at) > 0;
            place_conditional(p_.rules[std::size_t(at)].rule->body, edit(at).body, true, member_set, own, label);
            InsertGroup g;
            g.at = p_.rules[std::size_t(at)].qname;
            for (int m : members) g.inserts.push_back(p_.rules[std::size_t(m)].qname);
            out_.groups.push_back(std::move(g));
        }
        for (const auto& [id, members] : groups) {
            (void)id;
            for (int m : members) {
                walk(p_.rules[std::size_t(m)].rule->body, edit(m).body, true, [&](const Stmt& o, Stmt& f, bool) {
                    if (!is_insert(o)) return;
                    f.name = "InsertLoD";
                    ++out_.inserts_replaced;
                });
            }
        }
    }

    /// Whether `o` feeds the group: a member rule reference on the rule's own
    /// shape, one of the rule's own inserts, or a [ ] copy or case branch
    /// holding one.
    static bool feeds(const Stmt& o, bool top, const std::set<int>& members, bool own) {
        if (own && is_insert(o)) return true;
        if (top && o.kind == StmtKind::Call && o.res_kind == CallKind::Rule && members.count(o.res_index) > 0)
            return true;
        for (const Stmt& s : o.body)
            if (feeds(s, top, members, own)) return true;
        for (const Branch& b : o.branches)
            for (const Stmt& s : b.seq)
                if (feeds(s, top, members, own)) return true;
        return false;
    }

    /// Puts ConditionalLoD(label) before the first statement of `fresh` that
    /// feeds the group, so everything after it on the same shape shares one
    /// keep; split and comp children (other shapes) get their own.
    void place_conditional(const Seq& orig, Seq& fresh, bool top, const std::set<int>& members, bool own,
                           const std::string& label) {
        for (std::size_t i = 0, j = 0; i < orig.size() && j < fresh.size(); ++i, ++j) {
            while (j + 1 < fresh.size() && fresh[j].synthetic) ++j;
            if (fresh[j].synthetic) break;
            const Stmt& o = orig[i];
            Stmt& f = fresh[j];
            if (feeds(o, top, members, own)) {
                if (o.kind == StmtKind::Case || o.kind == StmtKind::Stochastic) {
                    // A case or stochastic choice is a whole rule body in CGA, so
                    // nothing can come before it: each branch that feeds the group
                    // gets the ConditionalLoD instead (a shape takes one branch).
                    for (std::size_t b = 0; b < o.branches.size() && b < f.branches.size(); ++b)
                        place_conditional(o.branches[b].seq, f.branches[b].seq, top, members, own, label);
                    return;
                }
                fresh.insert(fresh.begin() + std::ptrdiff_t(j), command("ConditionalLoD", {label}, f.loc));
                return;  // everything after it in this sequence shares the group
            }
            if (own) {
                place_conditional(o.body, f.body, false, members, own, label);
                place_in_parts(o.parts, f.parts, members, label);
            }
        }
    }

    void place_in_parts(const std::vector<Part>& orig, std::vector<Part>& fresh, const std::set<int>& members,
                        const std::string& label) {
        for (std::size_t i = 0; i < orig.size() && i < fresh.size(); ++i) {
            place_conditional(orig[i].seq, fresh[i].seq, false, members, true, label);
            place_in_parts(orig[i].parts, fresh[i].parts, members, label);
        }
    }

    bool place_focus() {
        bool ok = true;
        std::vector<std::string> known = graph_.all_tags();
        for (const FocusSelection& sel : o_.focus) {
            std::string error;
            std::size_t at = 0;
            auto expr = TagExpr::parse(sel.select, error, at);
            if (!expr) {
                SourceLoc loc = sel.loc;
                if (loc.column > 0) loc.column += int(at) + 1;
                d_.error(loc, "focus '" + sel.name + "': " + error);
                ok = false;
                continue;
            }
            constexpr int kMaxUnknownShown = 5;
            int unknown = 0;
            for (const std::string& n : expr->names()) {
                if (std::binary_search(known.begin(), known.end(), n)) continue;
                if (++unknown > kMaxUnknownShown) continue;
                auto near = nearest_names(n, known);
                std::string hint;
                for (const std::string& c : near) hint += (hint.empty() ? "" : ", ") + ("'" + c + "'");
                d_.warning(sel.loc, "focus '" + sel.name + "': no product carries the tag '" + n + "'" +
                                        (hint.empty() ? "" : "; nearest tags: " + hint));
            }
            if (unknown > kMaxUnknownShown)
                d_.warning(sel.loc, "focus '" + sel.name + "': " + std::to_string(unknown - kMaxUnknownShown) +
                                        " more tags that no product carries");
            FocusPlacement placed{sel.name, sel.select, {}};
            std::vector<int> nodes;
            if (!focus_nodes(*expr, nodes, error)) {
                d_.error(sel.loc, "focus '" + sel.name + "': " + error);
                ok = false;
                continue;
            }
            for (int node : nodes) {
                const GraphNode& gn = graph_.nodes()[std::size_t(node)];
                std::vector<std::pair<Rule*, std::string>> sites;  // rule to edit, its qualified name
                if (gn.kind == GraphNode::Kind::Rule) {
                    if (fresh_of_.count(gn.rule)) sites.emplace_back(&edit(gn.rule), gn.label);
                } else {
                    sites = leaf_rules(gn);
                }
                for (auto& [rule, label] : sites) {
                    SourceLoc loc = rule->body.empty() ? rule->loc : rule->body.front().loc;
                    rule->body.insert(rule->body.begin(), command("Focus", {sel.select, sel.name}, loc));
                    placed.rules.push_back(label);
                }
            }
            if (placed.rules.empty())
                d_.warning(sel.loc, "focus '" + sel.name + "': no rule's products can satisfy \"" + sel.select +
                                        "\"; no Focus placed");
            out_.focus.push_back(std::move(placed));
        }
        return ok;
    }

    /// A terminal symbol referenced as a successor gets a rule of its own
    /// holding the Focus (its products are otherwise unchanged), in every
    /// rule file that references it, under the name written there. An
    /// explicit terminal (`Wall.`) becomes a reference to that rule, unless
    /// a rule of that name exists, which the dot was there to avoid.
    std::vector<std::pair<Rule*, std::string>> leaf_rules(const GraphNode& leaf) {
        std::set<std::pair<int, std::string>> refs;  // (namespace, symbol as written)
        for (int pn : leaf.pred) {
            const GraphNode& n = graph_.nodes()[std::size_t(pn)];
            if (n.kind != GraphNode::Kind::Rule || !graph_.reachable(pn) || !fresh_of_.count(n.rule)) continue;
            const RuleInfo& info = p_.rules[std::size_t(n.rule)];
            const std::string& prefix = p_.namespaces[std::size_t(info.ns)].prefix;
            walk(info.rule->body, fresh(n.rule).body, true, [&](const Stmt& o, Stmt& f, bool) {
                if (o.kind != StmtKind::Call || o.res_kind != CallKind::Leaf || std::uint32_t(o.res_index) != leaf.name)
                    return;
                if (o.dot) {
                    if (p_.find_rule_any_arity(prefix + o.name) >= 0) return;
                    f.dot = false;
                    touched_[std::size_t(info.ns)] = true;
                }
                refs.emplace(info.ns, o.name);
            });
        }
        auto find = [](File& f, const std::string& name) {
            return std::find_if(f.rules.begin(), f.rules.end(),
                                [&](const Rule& r) { return r.name == name && r.params.empty(); });
        };
        for (const auto& [ns, name] : refs) {
            File& f = *fresh_[std::size_t(ns)];
            touched_[std::size_t(ns)] = true;
            if (find(f, name) != f.rules.end()) continue;  // made by an earlier selection
            Rule r;
            r.name = name;
            r.loc = leaf.loc;
            f.order.emplace_back(ItemKind::Rule, int(f.rules.size()));
            f.rules.push_back(std::move(r));
        }
        // Pointers only now: adding rules moves a file's rules.
        std::vector<std::pair<Rule*, std::string>> out;
        for (const auto& [ns, name] : refs)
            out.emplace_back(&*find(*fresh_[std::size_t(ns)], name), p_.namespaces[std::size_t(ns)].prefix + name);
        return out;
    }

    /// Every reachable node where a product first satisfies one of the
    /// selection's conjuncts: nodes named by a needed tag whose products can
    /// carry all of the conjunct's tags; in topological order.
    /// False with `error` set when the selection is too complex to expand.
    bool focus_nodes(TagExpr& expr, std::vector<int>& out, std::string& error) {
        expr.bind([&](std::string_view n) { return std::int64_t(p_.find_name(std::string(n))); });
        const auto conjuncts = expr.positive_conjuncts(error);
        if (!conjuncts) return false;
        std::vector<int> order = graph_.topological_order();
        std::vector<char> chosen(graph_.nodes().size(), 0), needed(p_.names.size(), 0);
        for (const auto& conj : *conjuncts) {
            std::vector<std::uint32_t> ids;
            bool known = true;
            for (const std::string& n : conj) {
                int id = p_.find_name(n);
                if (id < 0) known = false;
                ids.push_back(std::uint32_t(id));
            }
            if (!known) continue;
            for (std::uint32_t id : ids) needed[id] = 1;
            for (int node : order) {
                const GraphNode& gn = graph_.nodes()[std::size_t(node)];
                if (!graph_.reachable(node)) continue;
                bool names_needed = ids.empty() ? node == order.front() : gn.name < needed.size() && needed[gn.name];
                if (!names_needed) continue;
                if (graph_.may_carry_all(node, ids) && !chosen[std::size_t(node)]) {
                    chosen[std::size_t(node)] = 1;
                    out.push_back(node);
                }
            }
            for (std::uint32_t id : ids) needed[id] = 0;
        }
        std::vector<int> pos(graph_.nodes().size(), 0);
        for (std::size_t i = 0; i < order.size(); ++i) pos[std::size_t(order[i])] = int(i);
        std::sort(out.begin(), out.end(), [&](int a, int b) { return pos[std::size_t(a)] < pos[std::size_t(b)]; });
        return true;
    }
};

}  // namespace

bool rewrite_for_lod(const Program& program, const LodRewriteOptions& options, LodRewrite& out, Diagnostics& diags) {
    out = LodRewrite{};
    return Rewriter(program, options, out, diags).run();
}

}  // namespace proclod
