// The rule graph (paper §3, §5.2): nodes for rules and leaf symbols, edges for
// successor references found anywhere in a rule body, then
//  - strongly connected components by Tarjan's algorithm (R. Tarjan, "Depth-
//    first search and linear graph algorithms", SIAM J. Comput. 1972), run
//    with an explicit stack so deep grammars cannot overflow the call stack;
//  - a topological order of the condensation by Kahn's algorithm (A. Kahn,
//    "Topological sorting of large networks", CACM 1962), ties broken by the
//    smallest node id through a min-heap so the order is deterministic;
//  - tag sets: tags_may is a union over predecessors in topological order
//    (one value per SCC, since any member of a reachable SCC can lie on a path
//    to any other); tags_must is the classic intersection data-flow problem
//    (gen-only, hence distributive, so the maximal fixpoint equals the
//    meet over all paths), solved per SCC with a worklist from an optimistic
//    "all tags" start, the roots fixed at their own name. The sets are
//    handles into one hash-consed trie table (core/id_sets.hpp): a node's
//    set shares all but a few trie paths with its predecessors', so a chain
//    of n rules, where node i carries i names, costs O(n log n) memory.
#include "graph/graph.hpp"

#include "resolve/builtins.hpp"
#include "grammar/parser.hpp"

#include <algorithm>
#include <cassert>
#include <deque>
#include <functional>
#include <queue>
#include <sstream>

namespace proclod {

using TagSet = IdSets::Set;

namespace {

// DOT string escaping: quotes and backslashes escaped, line breaks as \n
// (a centred line in Graphviz labels), other control characters dropped.
std::string dot_escape(const std::string& s) {
    std::string out;
    out.reserve(s.size());
    for (char c : s) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (c == '\n') {
            out += "\\n";
        } else if (static_cast<unsigned char>(c) >= 0x20) {
            out += c;
        }
    }
    return out;
}

// "split(y)" for one operation call; long argument text is cut short.
std::string op_summary(const ast::Stmt& s) {
    std::string text = s.name;
    if (s.args.empty()) return text;
    std::string arg = print_expr(*s.args[0]);
    constexpr std::size_t max_arg = 16;
    if (arg.size() > max_arg) arg = arg.substr(0, max_arg - 3) + "...";
    text += "(" + arg + (s.args.size() > 1 ? ", ...)" : ")");
    return text;
}

bool is_lod_command(const ast::Stmt& s) {
    return s.name == "Focus" || s.name == "ConditionalLoD" || s.name == "InsertLoD";
}

// The top-level operations of a rule body, one per line: at most three,
// but the LoD commands (what a rewrite added) always.
std::string ops_summary(const ast::Seq& body) {
    constexpr int max_ops = 3;
    std::string out;
    int n = 0;
    bool cut = false;
    for (const ast::Stmt& s : body) {
        if (s.kind != ast::StmtKind::Call || s.res_kind != ast::CallKind::Operation) continue;
        if (n >= max_ops && !is_lod_command(s)) {
            if (!cut) out += " ...";
            cut = true;
            continue;
        }
        if (n++) out += '\n';
        out += op_summary(s);
    }
    return out;
}

}  // namespace

// Builds a RuleGraph in stages; each stage reads what the previous one filled.
class RuleGraphBuilder {
public:
    RuleGraphBuilder(const Program& p, int start, RuleGraph& g) : p_(p), g_(g) {
        g_.start_ = start;
        g_.rule_count_ = int(p.rules.size());
        g_.names_ = p.names;
        g_.leaf_of_name_.assign(p.names.size(), -1);
        g_.sets_ = IdSets(std::uint32_t(p.names.size()));
    }

    void run() {
        make_nodes();
        link();
        mark_reachable();
        find_sccs();
        order_sccs();
        compute_tags_may();
        compute_tags_must();
    }

private:
    const Program& p_;
    RuleGraph& g_;
    std::vector<std::vector<int>> refs_;       ///< per rule: successor nodes as referenced (with repeats)
    std::vector<std::vector<int>> members_;    ///< per SCC: nodes by id
    std::vector<int> scc_order_;               ///< SCC ids in topological order
    std::vector<char> in_work_;                ///< tags_must worklist membership, reused across SCCs

    std::vector<GraphNode>& nodes() { return g_.nodes_; }
    int node_count() const { return int(g_.nodes_.size()); }
    bool is_root(int v) const {
        return g_.start_ >= 0 ? v == g_.start_ : g_.nodes_[v].kind == GraphNode::Kind::Rule;
    }

    // ---- nodes and edges -------------------------------------------------

    void make_nodes() {
        nodes().reserve(p_.rules.size());
        refs_.resize(p_.rules.size());
        for (std::size_t r = 0; r < p_.rules.size(); ++r) {
            const RuleInfo& info = p_.rules[r];
            GraphNode n;
            n.kind = GraphNode::Kind::Rule;
            n.rule = int(r);
            n.name = info.tag;
            n.label = info.qname;
            if (info.rule) {
                n.loc = info.rule->loc;
                n.ops = ops_summary(info.rule->body);
            }
            nodes().push_back(std::move(n));
        }
        // Leaves are created on first reference, after all rule nodes.
        for (std::size_t r = 0; r < p_.rules.size(); ++r) {
            if (!p_.rules[r].rule) continue;
            bool inserts = false;
            collect_seq(p_.rules[r].rule->body, refs_[r], inserts);
            nodes()[r].inserts = inserts;
        }
    }

    int leaf_node(int name, SourceLoc loc) {
        if (name < 0 || name >= int(g_.leaf_of_name_.size())) {
            assert(!"leaf name id out of range");
            return -1;
        }
        int& slot = g_.leaf_of_name_[name];
        if (slot < 0) {
            GraphNode n;
            n.kind = GraphNode::Kind::Leaf;
            n.name = std::uint32_t(name);
            n.label = p_.names[name];
            n.loc = loc;
            slot = node_count();
            nodes().push_back(std::move(n));
        }
        return slot;
    }

    void collect_seq(const ast::Seq& seq, std::vector<int>& refs, bool& inserts) {
        for (const ast::Stmt& s : seq) {
            switch (s.kind) {
            case ast::StmtKind::Nil: break;
            case ast::StmtKind::Push: collect_seq(s.body, refs, inserts); break;
            case ast::StmtKind::Case:
            case ast::StmtKind::Stochastic:
                for (const ast::Branch& b : s.branches) collect_seq(b.seq, refs, inserts);
                break;
            case ast::StmtKind::Call: collect_call(s, refs, inserts); break;
            }
        }
    }

    void collect_call(const ast::Stmt& s, std::vector<int>& refs, bool& inserts) {
        switch (s.res_kind) {
        case ast::CallKind::Rule:
            if (s.res_index >= 0 && s.res_index < g_.rule_count_) refs.push_back(s.res_index);
            else assert(!"rule id out of range");
            break;
        case ast::CallKind::Leaf:
            if (int leaf = leaf_node(s.res_index, s.loc); leaf >= 0) refs.push_back(leaf);
            break;
        case ast::CallKind::Operation:
            // res_index is the operation's row in the built-in table (i and
            // insert are two rows), not an Op value.
            if (s.res_index >= 0 && builtins::op_info(s.res_index).op == builtins::Op::Insert) inserts = true;
            break;
        case ast::CallKind::Unresolved: break;  // already reported by the resolver
        }
        for (const ast::Part& part : s.parts) collect_part(part, refs, inserts);
    }

    void collect_part(const ast::Part& part, std::vector<int>& refs, bool& inserts) {
        collect_seq(part.seq, refs, inserts);
        for (const ast::Part& sub : part.parts) collect_part(sub, refs, inserts);
    }

    // Deduplicates references into succ (a stamp per target avoids a set per
    // node) and fills pred, which thereby comes out sorted by source id.
    void link() {
        std::vector<int> stamp(node_count(), -1);
        for (int r = 0; r < g_.rule_count_; ++r) {
            for (int w : refs_[r]) {
                if (stamp[w] == r) continue;
                stamp[w] = r;
                nodes()[r].succ.push_back(w);
            }
        }
        refs_.clear();
        for (int v = 0; v < node_count(); ++v)
            for (int w : nodes()[v].succ) nodes()[w].pred.push_back(v);
    }

    void mark_reachable() {
        g_.reachable_.assign(node_count(), 0);
        std::vector<int> stack;
        for (int v = 0; v < node_count(); ++v)
            if (is_root(v)) {
                g_.reachable_[v] = 1;
                stack.push_back(v);
            }
        while (!stack.empty()) {
            int v = stack.back();
            stack.pop_back();
            for (int w : nodes()[v].succ)
                if (!g_.reachable_[w]) {
                    g_.reachable_[w] = 1;
                    stack.push_back(w);
                }
        }
    }

    // ---- strongly connected components (Tarjan, iterative) ---------------

    void find_sccs() {
        const int n = node_count();
        std::vector<int> index(n, -1), low(n, 0);
        std::vector<char> on_stack(n, 0);
        std::vector<int> stack;
        std::vector<std::pair<int, std::size_t>> calls;  // (node, next successor position)
        int counter = 0;
        auto enter = [&](int v) {
            index[v] = low[v] = counter++;
            stack.push_back(v);
            on_stack[v] = 1;
            calls.emplace_back(v, 0);
        };
        for (int root = 0; root < n; ++root) {
            if (index[root] >= 0) continue;
            enter(root);
            while (!calls.empty()) {
                int v = calls.back().first;
                std::size_t& next = calls.back().second;
                const std::vector<int>& succ = nodes()[v].succ;
                if (next < succ.size()) {
                    int w = succ[next++];
                    if (index[w] < 0) enter(w);  // invalidates `next`; not used again
                    else if (on_stack[w]) low[v] = std::min(low[v], index[w]);
                    continue;
                }
                calls.pop_back();
                if (!calls.empty()) {
                    int parent = calls.back().first;
                    low[parent] = std::min(low[parent], low[v]);
                }
                if (low[v] == index[v]) pop_scc(v, stack, on_stack);
            }
        }
        g_.scc_count_ = int(members_.size());
        for (auto& m : members_) std::sort(m.begin(), m.end());
    }

    void pop_scc(int v, std::vector<int>& stack, std::vector<char>& on_stack) {
        int id = int(members_.size());
        members_.emplace_back();
        int w;
        do {
            w = stack.back();
            stack.pop_back();
            on_stack[w] = 0;
            nodes()[w].scc = id;
            members_[id].push_back(w);
        } while (w != v);
    }

    // ---- topological order (Kahn over the condensation) ------------------

    // Reachable SCCs first, then unreachable ones; edges from unreachable to
    // reachable nodes are ignored, so the start's SCC (the only reachable
    // source) comes first.
    void order_sccs() {
        const int k = g_.scc_count_;
        std::vector<int> indegree(k, 0);
        for (int v = 0; v < node_count(); ++v)
            for (int w : nodes()[v].succ)
                if (scc_of(v) != scc_of(w) && g_.reachable_[v] == g_.reachable_[w]) ++indegree[scc_of(w)];
        kahn(indegree, true);
        kahn(indegree, false);
        assert(int(scc_order_.size()) == k);
        for (int pos = 0; pos < int(scc_order_.size()); ++pos)
            for (int v : members_[scc_order_[pos]]) {
                nodes()[v].topo = pos;
                g_.order_.push_back(v);
            }
    }

    int scc_of(int v) const { return g_.nodes_[v].scc; }
    bool scc_reachable(int c) const { return g_.reachable_[members_[c].front()]; }

    void kahn(std::vector<int>& indegree, bool reachable) {
        using Entry = std::pair<int, int>;  // (smallest node id, SCC)
        std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> ready;
        for (int c = 0; c < g_.scc_count_; ++c)
            if (scc_reachable(c) == reachable && indegree[c] == 0) ready.emplace(members_[c].front(), c);
        while (!ready.empty()) {
            int c = ready.top().second;
            ready.pop();
            scc_order_.push_back(c);
            for (int v : members_[c])
                for (int w : nodes()[v].succ) {
                    int d = scc_of(w);
                    if (d == c || scc_reachable(d) != reachable) continue;
                    if (--indegree[d] == 0) ready.emplace(members_[d].front(), d);
                }
        }
    }

    // ---- tags ------------------------------------------------------------

    void compute_tags_may() {
        IdSets& sets = g_.sets_;
        for (int c : scc_order_) {
            if (!scc_reachable(c)) continue;
            TagSet acc = IdSets::kEmpty;
            for (int v : members_[c]) {
                acc = sets.insert(acc, nodes()[v].name);
                for (int u : nodes()[v].pred)
                    if (scc_of(u) != c && g_.reachable_[u]) acc = sets.unite(acc, nodes()[u].may_set);
            }
            for (int v : members_[c]) nodes()[v].may_set = acc;
        }
    }

    // The meet over reachable predecessors whose value is known (`known`
    // false means "all tags", the identity of intersection), plus the own name.
    bool meet_preds(int v, const std::vector<char>& known, TagSet& out) {
        IdSets& sets = g_.sets_;
        bool any = false;
        for (int u : nodes()[v].pred) {
            if (!g_.reachable_[u] || !known[u]) continue;
            out = any ? sets.intersect(out, nodes()[u].must_set) : nodes()[u].must_set;
            any = true;
        }
        if (!any) return false;
        out = sets.insert(out, nodes()[v].name);
        return true;
    }

    void compute_tags_must() {
        std::vector<char> known(node_count(), 0);
        in_work_.assign(node_count(), 0);
        for (int c : scc_order_) {
            if (!scc_reachable(c)) continue;
            solve_must_scc(c, known);
        }
    }

    void solve_must_scc(int c, std::vector<char>& known) {
        std::deque<int> work(members_[c].begin(), members_[c].end());
        std::vector<char>& queued = in_work_;
        for (int v : work) queued[v] = 1;
        TagSet next = IdSets::kEmpty;
        while (!work.empty()) {
            int v = work.front();
            work.pop_front();
            queued[v] = 0;
            if (is_root(v)) {
                // The root's own application carries only its name, and
                // every product of it carries at least that.
                if (known[v]) continue;
                next = g_.sets_.insert(IdSets::kEmpty, nodes()[v].name);
            } else if (!meet_preds(v, known, next)) {
                continue;  // no known predecessor yet: stays "all tags"
            }
            if (known[v] && next == nodes()[v].must_set) continue;  // equal sets, equal handles
            nodes()[v].must_set = next;
            known[v] = 1;
            for (int w : nodes()[v].succ)
                if (scc_of(w) == c && !queued[w]) {
                    queued[w] = 1;
                    work.push_back(w);
                }
        }
        for (int v : members_[c]) {
            // A reachable SCC always has a root or an entry edge, so every
            // member gets a value; guard against a broken invariant anyway.
            assert(known[v]);
            if (!known[v]) {
                nodes()[v].must_set = g_.sets_.insert(IdSets::kEmpty, nodes()[v].name);
                known[v] = 1;
            }
        }
    }
};

RuleGraph RuleGraph::build(const Program& p, int start_rule) {
    assert(start_rule < int(p.rules.size()));
    if (start_rule >= int(p.rules.size())) start_rule = -1;
    RuleGraph g;
    RuleGraphBuilder(p, start_rule < 0 ? -1 : start_rule, g).run();
    return g;
}

bool RuleGraph::reachable(int node) const {
    return node >= 0 && node < int(reachable_.size()) && reachable_[node];
}

std::vector<std::uint32_t> RuleGraph::tags_may(int node) const {
    if (node < 0 || node >= int(nodes_.size())) return {};
    return sets_.elements(nodes_[std::size_t(node)].may_set);
}

std::vector<std::uint32_t> RuleGraph::tags_must(int node) const {
    if (node < 0 || node >= int(nodes_.size())) return {};
    return sets_.elements(nodes_[std::size_t(node)].must_set);
}

bool RuleGraph::may_carry_all(int node, std::span<const std::uint32_t> ids) const {
    if (node < 0 || node >= int(nodes_.size())) return false;
    return sets_.contains_all(nodes_[std::size_t(node)].may_set, ids);
}

std::vector<std::string> RuleGraph::all_tags() const {
    // Every tag a product can carry is the name of a reachable node on its
    // path, and every reachable node's name is in its own may set.
    std::vector<char> seen(names_.size(), 0);
    std::vector<std::string> out;
    for (int v = 0; v < int(nodes_.size()); ++v) {
        const std::uint32_t t = nodes_[std::size_t(v)].name;
        if (!reachable_[std::size_t(v)] || t >= seen.size() || seen[t]) continue;
        seen[t] = 1;
        out.push_back(names_[t]);
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::string RuleGraph::dot() const {
    std::ostringstream os;
    os << "digraph rules {\n";
    os << "  node [fontname=\"Helvetica\"];\n";
    for (int v = 0; v < int(nodes_.size()); ++v) {
        const GraphNode& n = nodes_[v];
        std::string label = n.ops.empty() ? n.label : n.label + "\n" + n.ops;
        os << "  n" << v << " [label=\"" << dot_escape(label) << "\"";
        os << ", shape=" << (n.kind == GraphNode::Kind::Leaf ? "box" : "ellipse");
        if (n.inserts || !reachable_[v]) {
            os << ", style=\"" << (n.inserts ? "filled" : "") << (n.inserts && !reachable_[v] ? "," : "")
               << (reachable_[v] ? "" : "dashed") << "\"";
            if (n.inserts) os << ", fillcolor=\"lightgoldenrod\"";
        }
        if (v == start_) os << ", peripheries=2";
        os << "];\n";
    }
    for (int v = 0; v < int(nodes_.size()); ++v)
        for (int w : nodes_[v].succ) os << "  n" << v << " -> n" << w << ";\n";
    os << "}\n";
    return os.str();
}

int RuleGraph::node_of_rule(int rule) const {
    return rule >= 0 && rule < rule_count_ ? rule : -1;
}

int RuleGraph::node_of_leaf(std::uint32_t name) const {
    return name < leaf_of_name_.size() ? leaf_of_name_[name] : -1;
}

int RuleGraph::first_node_matching(const std::vector<std::uint32_t>& needed, bool must) const {
    std::vector<std::uint32_t> want(needed);
    std::sort(want.begin(), want.end());
    want.erase(std::unique(want.begin(), want.end()), want.end());
    for (int v : order_) {
        if (!reachable_[v]) continue;
        if (sets_.contains_all(must ? nodes_[v].must_set : nodes_[v].may_set, want)) return v;
    }
    return -1;
}

int RuleGraph::first_node_with_tags(const std::vector<std::uint32_t>& needed) const {
    return first_node_matching(needed, true);
}

int RuleGraph::first_node_with_tags_may(const std::vector<std::uint32_t>& needed) const {
    return first_node_matching(needed, false);
}

}  // namespace proclod
