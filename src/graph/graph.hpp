// The rule graph of a resolved program (paper §3: the ruleset seen as a graph
// whose nodes are rules and terminal shape symbols, and whose edges are
// successor references), with its strongly connected components, a
// topological order over them, and the semantic tags that the products of
// each node carry. The LoD rewriter uses it to place Focus rules (paper §5.2)
// and to find the rules that insert assets.
//
// Recursive grammars are legal, so the graph may have cycles: they are
// condensed into SCCs and the topological order is over the SCCs.
#pragma once

#include "core/id_sets.hpp"
#include "proclod/diagnostics.hpp"
#include "resolve/program.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace proclod {

struct GraphNode {
    enum class Kind { Rule, Leaf };
    Kind kind = Kind::Rule;
    int rule = -1;              ///< Program rule id (Rule nodes), -1 for leaves
    std::uint32_t name = 0;     ///< Program::names id: the tag this node adds to its products
    std::string label;          ///< qualified rule name, or the leaf symbol
    std::string ops;            ///< short summary of the rule's top-level operations ("split(y)")
    SourceLoc loc;              ///< the rule's definition, or a leaf's first reference
    std::vector<int> succ;      ///< successor node ids, deduplicated, in first-reference order
    std::vector<int> pred;      ///< predecessor node ids, deduplicated, by node id
    int scc = -1;               ///< strongly connected component id
    int topo = -1;              ///< position of its SCC in the topological order (0 = start side)
    /// The names (Program::names ids) that *some* product of this node can
    /// carry: the union, over every derivation path from a root to this
    /// node, of the names on the path (this node's own name included); empty
    /// for unreachable nodes. A handle into RuleGraph::tag_sets(): read it
    /// with RuleGraph::tags_may(). Sets share their storage, so a chain of
    /// n rules costs O(n log n), not O(n^2).
    IdSets::Set may_set = IdSets::kEmpty;
    /// The names that *every* product of this node carries: the
    /// intersection over those paths (RuleGraph::tags_must()). Always a
    /// subset of the may set.
    IdSets::Set must_set = IdSets::kEmpty;
    bool inserts = false;       ///< the body contains an i()/insert() operation (at any depth)
};

class RuleGraph {
public:
    /// Builds the graph of `p`. With start_rule >= 0 (a rule id of `p`), the
    /// derivation starts there; with start_rule < 0 every rule is a root.
    /// Nodes 0..rules-1 are the rules (node id == rule id); leaf nodes follow,
    /// in first-reference order. Node, edge, SCC and order construction is
    /// linear in the size of the rule bodies; tag sets are shared tries
    /// (IdSets), so a chain of n rules costs O(n log n) time and memory.
    static RuleGraph build(const Program& p, int start_rule);

    const std::vector<GraphNode>& nodes() const { return nodes_; }
    /// The start node, or -1 when every rule is a root.
    int start() const { return start_; }
    int scc_count() const { return scc_count_; }

    /// Node ids, SCCs in topological order (every edge between reachable
    /// nodes, and every edge between unreachable nodes, goes forward or stays
    /// inside an SCC), nodes within an SCC by id. Reachable SCCs come first,
    /// so the start's SCC is always first; unreachable ones follow. Among
    /// SCCs ready at the same time the one with the smallest node id wins.
    std::vector<int> topological_order() const { return order_; }

    /// Whether a product can reach `node` from the start (every node is
    /// reachable from the roots when start_rule < 0, as leaves only exist
    /// when referenced). False for an invalid id.
    bool reachable(int node) const;

    /// Sorted name ids some product of `node` can carry (GraphNode::may_set).
    std::vector<std::uint32_t> tags_may(int node) const;
    /// Sorted name ids every product of `node` carries (GraphNode::must_set).
    std::vector<std::uint32_t> tags_must(int node) const;
    /// Whether some product of `node` can carry every name id of `ids`.
    bool may_carry_all(int node, std::span<const std::uint32_t> ids) const;
    const IdSets& tag_sets() const { return sets_; }

    /// Sorted, unique names of every tag a product reachable from the start can carry.
    std::vector<std::string> all_tags() const;

    /// Graphviz DOT text: `digraph rules { ... }`, nodes `n<id>` labelled
    /// with the rule name and its operations (`ops`). Rules are ellipses,
    /// leaves boxes, rules that insert assets filled, unreachable nodes
    /// dashed, the start has a double border.
    std::string dot() const;

    /// Node of a Program rule id, or -1.
    int node_of_rule(int rule) const;
    /// Node of a leaf symbol (Program::names id), or -1 when no rule references it as a leaf.
    int node_of_leaf(std::uint32_t name) const;

    /// Focus placement (paper §5.2): the first reachable node in topological
    /// order whose products *all* carry every tag in `needed` (name ids;
    /// order and duplicates do not matter), judged by tags_must; -1 if none.
    /// An empty `needed` gives the first reachable node.
    int first_node_with_tags(const std::vector<std::uint32_t>& needed) const;

    /// The same judged by tags_may: the first node where *some* product can
    /// carry every tag. A tag combination reached along only some paths
    /// (Fig. 5's "bottom and window": windows reached through the bottom
    /// floor, not through the middle) is found only this way; a Focus placed
    /// there must still test each product's actual tags at derivation time.
    int first_node_with_tags_may(const std::vector<std::uint32_t>& needed) const;

private:
    std::vector<GraphNode> nodes_;
    IdSets sets_;                     ///< the nodes' tag sets
    std::vector<std::string> names_;  ///< copy of Program::names (for all_tags)
    std::vector<int> leaf_of_name_;   ///< name id -> leaf node, -1
    std::vector<char> reachable_;
    std::vector<int> order_;
    int start_ = -1;
    int rule_count_ = 0;
    int scc_count_ = 0;

    int first_node_matching(const std::vector<std::uint32_t>& needed, bool must) const;
    friend class RuleGraphBuilder;
};

}  // namespace proclod
