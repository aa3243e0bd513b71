// LoD graph rewriting (paper §5.2): insert grouping and focus placement on a
// fresh AST of the main file, guided by the resolved program and its graph.
#include "proclod/rewrite.hpp"

#include "derive/builtins.hpp"
#include "proclod/graph.hpp"
#include "proclod/lod_config.hpp"
#include "proclod/parser.hpp"
#include "proclod/tag_expr.hpp"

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
        Diagnostics scratch;  // the file was checked when the program was loaded
        out_.file = parse_file(p_.main_path, scratch);
        if (!out_.file || p_.namespaces.empty() || !p_.namespaces[0].file) {
            d_.error(SourceLoc{intern_path(p_.main_path), 0, 0}, "cannot re-read the rules to rewrite them");
            return false;
        }
        const File& main = *p_.namespaces[0].file;
        if (out_.file->rules.size() != main.rules.size()) {
            d_.error(SourceLoc{intern_path(p_.main_path), 0, 0}, "the rule file changed while it was being rewritten");
            return false;
        }
        for (std::size_t id = 0; id < p_.rules.size(); ++id) {
            const Rule* r = p_.rules[id].rule;
            if (!main.rules.empty() && r >= &main.rules.front() && r <= &main.rules.back())
                fresh_of_.emplace(int(id), &out_.file->rules[std::size_t(r - &main.rules.front())]);
        }
        Diagnostics quiet;
        int start = p_.start_rule(o_.start_rule, quiet);
        graph_ = RuleGraph::build(p_, start);
        group_inserts();
        return place_focus();
    }

private:
    const Program& p_;
    const LodRewriteOptions& o_;
    LodRewrite& out_;
    Diagnostics& d_;
    RuleGraph graph_;
    std::map<int, Rule*> fresh_of_;  ///< rule id -> its rule in the fresh main-file AST

    bool is_target(int rule) const {
        const std::string& name = p_.rules[std::size_t(rule)].rule->name;
        for (const std::string& t : o_.targets)
            if (glob_match(t, name)) return true;
        return false;
    }

    bool has_insert(int rule) const {
        bool found = false;
        Rule* fresh = fresh_of_.at(rule);
        walk(p_.rules[std::size_t(rule)].rule->body, fresh->body, true,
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
        walk(p_.rules[std::size_t(pred)].rule->body, fresh_of_.at(pred)->body, true,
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
        for (const auto& [id, fresh] : fresh_of_) {
            (void)fresh;
            if (is_target(id) && has_insert(id)) groups[group_point(id)].push_back(id);
        }
        for (auto& [at, members] : groups) {
            std::set<int> member_set(members.begin(), members.end());
            const std::string label = p_.rules[std::size_t(at)].rule->name;
            const bool own = member_set.count(at) > 0;
            place_conditional(p_.rules[std::size_t(at)].rule->body, fresh_of_.at(at)->body, true, member_set, own,
                              label);
            InsertGroup g;
            g.at = p_.rules[std::size_t(at)].qname;
            for (int m : members) g.inserts.push_back(p_.rules[std::size_t(m)].qname);
            out_.groups.push_back(std::move(g));
        }
        for (const auto& [id, members] : groups) {
            (void)id;
            for (int m : members) {
                walk(p_.rules[std::size_t(m)].rule->body, fresh_of_.at(m)->body, true, [&](const Stmt& o, Stmt& f, bool) {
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
            if (feeds(o, top, members, own)) {
                fresh.insert(fresh.begin() + std::ptrdiff_t(j), command("ConditionalLoD", {label}, fresh[j].loc));
                return;  // everything after it in this sequence shares the group
            }
            Stmt& f = fresh[j];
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
            for (const std::string& n : expr->names()) {
                if (std::binary_search(known.begin(), known.end(), n)) continue;
                auto near = nearest_names(n, known);
                std::string hint;
                for (const std::string& c : near) hint += (hint.empty() ? "" : ", ") + ("'" + c + "'");
                d_.warning(sel.loc, "focus '" + sel.name + "': no product carries the tag '" + n + "'" +
                                        (hint.empty() ? "" : "; nearest tags: " + hint));
            }
            FocusPlacement placed{sel.name, sel.select, {}};
            for (int node : focus_nodes(*expr)) {
                const GraphNode& gn = graph_.nodes()[std::size_t(node)];
                Rule* rule = gn.kind == GraphNode::Kind::Rule ? rule_for(gn.rule) : leaf_rule(gn);
                if (!rule) continue;
                SourceLoc loc = rule->body.empty() ? rule->loc : rule->body.front().loc;
                rule->body.insert(rule->body.begin(), command("Focus", {sel.select, sel.name}, loc));
                placed.rules.push_back(gn.label);
            }
            if (placed.rules.empty())
                d_.warning(sel.loc, "focus '" + sel.name + "': no rule's products can satisfy \"" + sel.select +
                                        "\"; no Focus placed");
            out_.focus.push_back(std::move(placed));
        }
        return ok;
    }

    Rule* rule_for(int rule) {
        auto it = fresh_of_.find(rule);
        return it == fresh_of_.end() ? nullptr : it->second;
    }

    /// A terminal symbol referenced as a successor gets a rule of its own
    /// holding the Focus (its products are otherwise unchanged).
    Rule* leaf_rule(const GraphNode& leaf) {
        if (leaf.label.find('.') != std::string::npos) return nullptr;
        File& f = *out_.file;
        for (Rule& r : f.rules)
            if (r.name == leaf.label && r.params.empty()) return &r;
        Rule r;
        r.name = leaf.label;
        r.loc = leaf.loc;
        f.order.emplace_back(ItemKind::Rule, int(f.rules.size()));
        // Growing the vector moves the rules: refresh the rule map after.
        std::vector<std::pair<int, std::size_t>> index;
        for (auto& [id, ptr] : fresh_of_) index.emplace_back(id, std::size_t(ptr - f.rules.data()));
        f.rules.push_back(std::move(r));
        for (auto& [id, k] : index) fresh_of_[id] = &f.rules[k];
        return &f.rules.back();
    }

    /// Every reachable node where a product first satisfies one of the
    /// selection's conjuncts: nodes named by a needed tag whose products can
    /// carry all of the conjunct's tags; in topological order.
    std::vector<int> focus_nodes(TagExpr& expr) {
        expr.bind([&](std::string_view n) { return std::int64_t(p_.find_name(std::string(n))); });
        std::vector<int> order = graph_.topological_order();
        std::vector<int> out;
        for (const auto& conj : expr.positive_conjuncts()) {
            std::vector<std::uint32_t> ids;
            bool known = true;
            for (const std::string& n : conj) {
                int id = p_.find_name(n);
                if (id < 0) known = false;
                ids.push_back(std::uint32_t(id));
            }
            if (!known) continue;
            for (int node : order) {
                const GraphNode& gn = graph_.nodes()[std::size_t(node)];
                if (!graph_.reachable(node)) continue;
                bool names_needed = ids.empty() ? node == order.front()
                                                : std::find(ids.begin(), ids.end(), gn.name) != ids.end();
                if (!names_needed) continue;
                bool carries = std::all_of(ids.begin(), ids.end(), [&](std::uint32_t t) {
                    return std::binary_search(gn.tags_may.begin(), gn.tags_may.end(), t);
                });
                if (carries && std::find(out.begin(), out.end(), node) == out.end()) out.push_back(node);
            }
        }
        std::vector<int> pos(graph_.nodes().size(), 0);
        for (std::size_t i = 0; i < order.size(); ++i) pos[std::size_t(order[i])] = int(i);
        std::sort(out.begin(), out.end(), [&](int a, int b) { return pos[std::size_t(a)] < pos[std::size_t(b)]; });
        return out;
    }
};

}  // namespace

bool rewrite_for_lod(const Program& program, const LodRewriteOptions& options, LodRewrite& out, Diagnostics& diags) {
    out = LodRewrite{};
    return Rewriter(program, options, out, diags).run();
}

}  // namespace proclod
