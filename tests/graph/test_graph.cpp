// Tests for the rule graph (src/graph): nodes and edges from every place a
// successor can be written, SCCs of recursive grammars, the topological
// order, may/must tag sets, Focus placement queries, and DOT output. The
// expected values are worked out by hand from the grammars below (the main
// one is the paper's Fig. 1 building written in CGA).
#include "graph/graph.hpp"
#include "grammar/parser.hpp"
#include "resolve/program.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace proclod {
namespace {

// A program built from CGA text, with its diagnostics.
struct Built {
    Diagnostics diags;
    std::unique_ptr<Program> program;

    int rule(const std::string& name) const { return program->find_rule(name, 0); }
    std::uint32_t name(const std::string& n) const {
        int id = program->find_name(n);
        EXPECT_GE(id, 0) << "no name " << n;
        return std::uint32_t(id);
    }
    // Sorted name ids of `ns`, comparable with tags_may / tags_must.
    std::vector<std::uint32_t> tags(const std::vector<std::string>& ns) const {
        std::vector<std::uint32_t> out;
        for (const auto& n : ns) out.push_back(name(n));
        std::sort(out.begin(), out.end());
        return out;
    }
    std::vector<std::string> names_of(const std::vector<std::uint32_t>& ids) const {
        std::vector<std::string> out;
        for (auto id : ids) out.push_back(program->names[id]);
        std::sort(out.begin(), out.end());
        return out;
    }
};

std::unique_ptr<Built> build(const std::string& text) {
    auto b = std::make_unique<Built>();
    auto file = parse_source(text, "graph_test.cga", b->diags);
    b->program = build_program(std::move(file), b->diags);
    EXPECT_FALSE(b->diags.has_errors());
    if (b->diags.has_errors()) b->diags.print(std::cerr);
    return b;
}

// The paper's Fig. 1. Sides is an explicit leaf, Roof an undefined rule (a
// leaf with a warning).
const char* kFig1 = R"(
Lot --> extrude(10) Mass
Mass --> comp(f) { front: Facade | side: Sides. | top: Roof }
Facade --> split(y) { ~1: Bottom | ~3: Middle }
Bottom --> split(x) { ~1: Floor | 2: Door }
Middle --> split(y) { { ~3: Floor }* }
Floor --> split(x) { { ~2: Window }* }
Door --> i("door.obj")
Window --> Glass Frame
Glass --> i("a.obj")
Frame --> i("b.obj")
)";

struct Fig1 {
    std::unique_ptr<Built> b = build(kFig1);
    RuleGraph g = RuleGraph::build(*b->program, b->rule("Lot"));
    int n(const std::string& rule) const { return g.node_of_rule(b->rule(rule)); }
    int leaf(const std::string& sym) const { return g.node_of_leaf(b->name(sym)); }
    const GraphNode& node(const std::string& rule) const { return g.nodes()[n(rule)]; }
};

int edge_count(const RuleGraph& g) {
    int e = 0;
    for (const auto& n : g.nodes()) e += int(n.succ.size());
    return e;
}

// Every edge goes forward in the order or stays inside an SCC.
void expect_order_respects_edges(const RuleGraph& g, bool skip_unreachable_sources) {
    std::vector<int> order = g.topological_order();
    ASSERT_EQ(order.size(), g.nodes().size());
    std::vector<int> pos(order.size(), -1);
    for (int i = 0; i < int(order.size()); ++i) pos[order[i]] = i;
    for (int v = 0; v < int(g.nodes().size()); ++v) {
        ASSERT_GE(pos[v], 0) << "node " << v << " missing from the order";
        if (skip_unreachable_sources && !g.reachable(v)) continue;
        for (int w : g.nodes()[v].succ) {
            if (g.nodes()[v].scc == g.nodes()[w].scc) continue;
            EXPECT_LT(pos[v], pos[w]) << v << " -> " << w;
            EXPECT_LT(g.nodes()[v].topo, g.nodes()[w].topo);
        }
    }
}

// ---------------------------------------------------------------- Fig. 1

TEST(RuleGraph, Fig1NodesAndEdges) {
    Fig1 f;
    const RuleGraph& g = f.g;
    // Ten rules and two leaf symbols (Sides, Roof).
    ASSERT_EQ(g.nodes().size(), 12u);
    for (int r = 0; r < 10; ++r) {
        EXPECT_EQ(g.node_of_rule(r), r);
        EXPECT_EQ(g.nodes()[r].kind, GraphNode::Kind::Rule);
        EXPECT_EQ(g.nodes()[r].rule, r);
    }
    EXPECT_EQ(g.node_of_rule(10), -1);
    EXPECT_EQ(g.node_of_rule(-1), -1);
    // Leaves follow the rules, in first-reference order.
    EXPECT_EQ(f.leaf("Sides"), 10);
    EXPECT_EQ(f.leaf("Roof"), 11);
    EXPECT_EQ(g.nodes()[10].kind, GraphNode::Kind::Leaf);
    EXPECT_EQ(g.nodes()[10].label, "Sides");
    EXPECT_EQ(g.nodes()[10].name, f.b->name("Sides"));
    EXPECT_EQ(g.nodes()[10].rule, -1);
    EXPECT_EQ(g.node_of_leaf(f.b->name("Window")), -1);  // a rule, never used as a leaf

    EXPECT_EQ(f.node("Lot").succ, (std::vector<int>{f.n("Mass")}));
    // comp parts, in written order
    EXPECT_EQ(f.node("Mass").succ, (std::vector<int>{f.n("Facade"), f.leaf("Sides"), f.leaf("Roof")}));
    EXPECT_EQ(f.node("Facade").succ, (std::vector<int>{f.n("Bottom"), f.n("Middle")}));
    EXPECT_EQ(f.node("Bottom").succ, (std::vector<int>{f.n("Floor"), f.n("Door")}));
    // repeat groups
    EXPECT_EQ(f.node("Middle").succ, (std::vector<int>{f.n("Floor")}));
    EXPECT_EQ(f.node("Floor").succ, (std::vector<int>{f.n("Window")}));
    EXPECT_EQ(f.node("Window").succ, (std::vector<int>{f.n("Glass"), f.n("Frame")}));
    EXPECT_TRUE(f.node("Door").succ.empty());
    EXPECT_TRUE(f.node("Glass").succ.empty());
    EXPECT_EQ(edge_count(g), 12);

    // Predecessors, by node id.
    EXPECT_EQ(f.node("Floor").pred, (std::vector<int>{f.n("Bottom"), f.n("Middle")}));
    EXPECT_TRUE(f.node("Lot").pred.empty());
    EXPECT_EQ(g.nodes()[f.leaf("Roof")].pred, (std::vector<int>{f.n("Mass")}));

    EXPECT_EQ(f.node("Lot").label, "Lot");
    EXPECT_EQ(f.node("Facade").ops, "split(y)");
    EXPECT_EQ(f.node("Window").ops, "");
}

TEST(RuleGraph, Fig1InsertsAndReachability) {
    Fig1 f;
    for (const char* r : {"Door", "Glass", "Frame"}) EXPECT_TRUE(f.node(r).inserts) << r;
    for (const char* r : {"Lot", "Mass", "Facade", "Bottom", "Middle", "Floor", "Window"})
        EXPECT_FALSE(f.node(r).inserts) << r;
    for (int v = 0; v < 12; ++v) EXPECT_TRUE(f.g.reachable(v)) << v;
    EXPECT_FALSE(f.g.reachable(12));
    EXPECT_FALSE(f.g.reachable(-1));
    EXPECT_EQ(f.g.start(), f.n("Lot"));
}

TEST(RuleGraph, Fig1TopologicalOrder) {
    Fig1 f;
    const RuleGraph& g = f.g;
    // Acyclic: one SCC per node.
    EXPECT_EQ(g.scc_count(), 12);
    expect_order_respects_edges(g, false);
    // By hand with "smallest ready node id first": Lot, Mass, then ready
    // {Facade, Sides, Roof} -> Facade; {Bottom, Middle, ...} -> Bottom
    // (Door ready, Floor still waits for Middle); Middle (Floor ready);
    // Floor (Window ready); Door; Window; Glass; Frame; Sides; Roof.
    std::vector<int> want = {f.n("Lot"),   f.n("Mass"),   f.n("Facade"), f.n("Bottom"),
                             f.n("Middle"), f.n("Floor"), f.n("Door"),   f.n("Window"),
                             f.n("Glass"),  f.n("Frame"), f.leaf("Sides"), f.leaf("Roof")};
    EXPECT_EQ(g.topological_order(), want);
    EXPECT_EQ(f.node("Lot").topo, 0);
    EXPECT_EQ(f.node("Window").topo, 7);
}

TEST(RuleGraph, Fig1Tags) {
    Fig1 f;
    const Built& b = *f.b;
    // Floor is reached through Bottom and through Middle, so only the tags on
    // both paths are certain.
    EXPECT_EQ(f.g.tags_must(f.n("Window")), b.tags({"Lot", "Mass", "Facade", "Floor", "Window"}));
    EXPECT_EQ(f.g.tags_may(f.n("Window")),
              b.tags({"Lot", "Mass", "Facade", "Bottom", "Middle", "Floor", "Window"}));
    EXPECT_EQ(f.g.tags_must(f.n("Floor")), b.tags({"Lot", "Mass", "Facade", "Floor"}));
    EXPECT_EQ(f.g.tags_must(f.n("Door")), b.tags({"Lot", "Mass", "Facade", "Bottom", "Door"}));
    EXPECT_EQ(f.g.tags_may(f.n("Door")), f.g.tags_must(f.n("Door")));
    EXPECT_EQ(f.g.tags_must(f.n("Glass")), b.tags({"Lot", "Mass", "Facade", "Floor", "Window", "Glass"}));
    EXPECT_EQ(f.g.tags_must(f.n("Lot")), b.tags({"Lot"}));
    EXPECT_EQ(f.g.tags_must(f.leaf("Roof")), b.tags({"Lot", "Mass", "Roof"}));
    EXPECT_EQ(f.g.tags_may(f.leaf("Sides")), b.tags({"Lot", "Mass", "Sides"}));

    EXPECT_EQ(f.g.all_tags(), (std::vector<std::string>{"Bottom", "Door", "Facade", "Floor", "Frame",
                                                         "Glass", "Lot", "Mass", "Middle", "Roof",
                                                         "Sides", "Window"}));
}

TEST(RuleGraph, Fig1FocusPlacement) {
    Fig1 f;
    const Built& b = *f.b;
    const RuleGraph& g = f.g;
    // Must semantics: no node has *all* its products under Bottom and Window.
    EXPECT_EQ(g.first_node_with_tags({b.name("Bottom"), b.name("Window")}), -1);
    // May semantics: Window is the first node where the combination occurs
    // (Fig. 5); a Focus there still filters product by product.
    EXPECT_EQ(g.first_node_with_tags_may({b.name("Window"), b.name("Bottom")}), f.n("Window"));
    EXPECT_EQ(g.first_node_with_tags({b.name("Window")}), f.n("Window"));
    EXPECT_EQ(g.first_node_with_tags({b.name("Floor"), b.name("Facade"), b.name("Floor")}), f.n("Floor"));
    EXPECT_EQ(g.first_node_with_tags({b.name("Bottom")}), f.n("Bottom"));
    EXPECT_EQ(g.first_node_with_tags({b.name("Mass"), b.name("Roof")}), f.leaf("Roof"));
    EXPECT_EQ(g.first_node_with_tags({}), f.n("Lot"));
    EXPECT_EQ(g.first_node_with_tags_may({b.name("Middle")}), f.n("Middle"));
    // Door and Window never lie on one path.
    EXPECT_EQ(g.first_node_with_tags_may({b.name("Door"), b.name("Window")}), -1);
    EXPECT_EQ(g.first_node_with_tags({999999u}), -1);
}

TEST(RuleGraph, Fig1OtherStartRule) {
    Fig1 f;
    const Built& b = *f.b;
    RuleGraph g = RuleGraph::build(*b.program, b.rule("Facade"));
    for (const char* r : {"Lot", "Mass"}) EXPECT_FALSE(g.reachable(g.node_of_rule(b.rule(r)))) << r;
    EXPECT_FALSE(g.reachable(f.leaf("Sides")));
    EXPECT_TRUE(g.reachable(g.node_of_rule(b.rule("Glass"))));
    const int window = g.node_of_rule(b.rule("Window"));
    EXPECT_EQ(g.tags_must(window), b.tags({"Facade", "Floor", "Window"}));
    EXPECT_TRUE(g.tags_may(g.node_of_rule(b.rule("Lot"))).empty());
    EXPECT_EQ(g.all_tags(), (std::vector<std::string>{"Bottom", "Door", "Facade", "Floor", "Frame", "Glass",
                                                       "Middle", "Window"}));
    // Reachable SCCs first (the start's first), then Lot, Mass, Sides, Roof.
    std::vector<int> want = {f.n("Facade"), f.n("Bottom"), f.n("Middle"), f.n("Floor"),
                             f.n("Door"),   f.n("Window"), f.n("Glass"),  f.n("Frame"),
                             f.n("Lot"),    f.n("Mass"),   f.leaf("Sides"), f.leaf("Roof")};
    EXPECT_EQ(g.topological_order(), want);
    expect_order_respects_edges(g, true);
    // Focus placement ignores unreachable nodes.
    EXPECT_EQ(g.first_node_with_tags({b.name("Mass")}), -1);
}

TEST(RuleGraph, Fig1AllRulesAreRoots) {
    Fig1 f;
    const Built& b = *f.b;
    RuleGraph g = RuleGraph::build(*b.program, -1);
    EXPECT_EQ(g.start(), -1);
    for (int v = 0; v < int(g.nodes().size()); ++v) EXPECT_TRUE(g.reachable(v));
    // Every rule is also applied as a root, so a rule is sure only of its own
    // name; a leaf (never a root) also gets what all its parents are sure of.
    // May collects all ancestors.
    const int window = f.n("Window");
    EXPECT_EQ(g.tags_must(window), b.tags({"Window"}));
    EXPECT_EQ(g.tags_may(window), b.tags({"Lot", "Mass", "Facade", "Bottom", "Middle", "Floor", "Window"}));
    EXPECT_EQ(g.tags_must(f.leaf("Sides")), b.tags({"Mass", "Sides"}));
    expect_order_respects_edges(g, false);
    EXPECT_EQ(g.topological_order().front(), f.n("Lot"));
}

// ------------------------------------------------------------ recursion

TEST(RuleGraph, RecursiveGrammarIsOneScc) {
    auto b = build(R"(
attr deep = true
A --> B
B --> case deep: A else: C.
Unused --> Orphan.
)");
    RuleGraph g = RuleGraph::build(*b->program, b->rule("A"));
    int a = g.node_of_rule(b->rule("A")), bb = g.node_of_rule(b->rule("B"));
    int unused = g.node_of_rule(b->rule("Unused"));
    int c = g.node_of_leaf(b->name("C")), orphan = g.node_of_leaf(b->name("Orphan"));
    ASSERT_EQ(g.nodes().size(), 5u);
    ASSERT_GE(c, 0);
    ASSERT_GE(orphan, 0);
    EXPECT_EQ(g.nodes()[a].scc, g.nodes()[bb].scc);
    EXPECT_NE(g.nodes()[a].scc, g.nodes()[c].scc);
    EXPECT_EQ(g.scc_count(), 4);  // {A, B}, {C}, {Unused}, {Orphan}
    EXPECT_EQ(g.nodes()[bb].succ, (std::vector<int>{a, c}));  // both case branches

    EXPECT_EQ(g.tags_may(c), b->tags({"A", "B", "C"}));
    EXPECT_EQ(g.tags_must(c), b->tags({"A", "B", "C"}));
    // The start's own application carries only A.
    EXPECT_EQ(g.tags_must(a), b->tags({"A"}));
    EXPECT_EQ(g.tags_must(bb), b->tags({"A", "B"}));
    EXPECT_EQ(g.tags_may(a), b->tags({"A", "B"}));

    EXPECT_TRUE(g.reachable(c));
    EXPECT_FALSE(g.reachable(unused));
    EXPECT_FALSE(g.reachable(orphan));
    EXPECT_TRUE(g.tags_may(orphan).empty());
    EXPECT_EQ(g.all_tags(), (std::vector<std::string>{"A", "B", "C"}));
    EXPECT_EQ(g.topological_order(), (std::vector<int>{a, bb, c, unused, orphan}));
    EXPECT_EQ(g.nodes()[a].topo, 0);
    EXPECT_EQ(g.nodes()[bb].topo, 0);
    EXPECT_EQ(g.nodes()[c].topo, 1);
}

TEST(RuleGraph, SelfLoop) {
    auto b = build(R"(
Floors --> split(y) { 3: Floor. | ~1: Floors }
)");
    RuleGraph g = RuleGraph::build(*b->program, b->rule("Floors"));
    int fl = g.node_of_rule(b->rule("Floors")), leaf = g.node_of_leaf(b->name("Floor"));
    EXPECT_EQ(g.nodes()[fl].succ, (std::vector<int>{leaf, fl}));
    EXPECT_EQ(g.nodes()[fl].pred, (std::vector<int>{fl}));
    EXPECT_EQ(g.scc_count(), 2);
    EXPECT_EQ(g.tags_must(leaf), b->tags({"Floors", "Floor"}));
    EXPECT_EQ(g.topological_order(), (std::vector<int>{fl, leaf}));
}

// A cycle entered at two points: the must fixpoint has to drop the tag of
// the entry that is not on every path.
TEST(RuleGraph, MustTagsOnCycleWithTwoEntries) {
    auto b = build(R"(
attr deep = true
S --> [ P ] Q
P --> 50%: A else: NIL
Q --> B
A --> case deep: B else: X.
B --> A
)");
    RuleGraph g = RuleGraph::build(*b->program, b->rule("S"));
    auto n = [&](const char* r) { return g.node_of_rule(b->rule(r)); };
    int x = g.node_of_leaf(b->name("X"));
    EXPECT_EQ(g.nodes()[n("S")].succ, (std::vector<int>{n("P"), n("Q")}));  // push body
    EXPECT_EQ(g.nodes()[n("P")].succ, (std::vector<int>{n("A")}));          // stochastic branch
    EXPECT_EQ(g.nodes()[n("A")].scc, g.nodes()[n("B")].scc);
    // Paths to A: S P A and S Q B A (and longer ones around the cycle).
    EXPECT_EQ(g.tags_must(n("A")), b->tags({"S", "A"}));
    EXPECT_EQ(g.tags_must(n("B")), b->tags({"S", "B"}));
    EXPECT_EQ(g.tags_may(n("A")), b->tags({"S", "P", "Q", "A", "B"}));
    EXPECT_EQ(g.tags_must(x), b->tags({"S", "A", "X"}));
    EXPECT_EQ(g.tags_may(x), b->tags({"S", "P", "Q", "A", "B", "X"}));
    expect_order_respects_edges(g, false);
    EXPECT_EQ(g.first_node_with_tags({b->name("A"), b->name("S")}), n("A"));
    EXPECT_EQ(g.first_node_with_tags({b->name("B"), b->name("X")}), -1);
    EXPECT_EQ(g.first_node_with_tags_may({b->name("B"), b->name("X")}), x);
}

// --------------------------------------------------------- other shapes

TEST(RuleGraph, InsertsFoundAtAnyDepthAndLeafSharedWithRuleName) {
    auto b = build(R"(
attr deep = true
Lot --> R1 R2 R3 Window.
R1 --> case deep: [ i("x.obj") ] else: NIL
R2 --> split(x) { 1: i("y.obj") | ~1: Window }
R3 --> extrude(1) Window. Window.
Window --> color("#ff0000")
)");
    RuleGraph g = RuleGraph::build(*b->program, b->rule("Lot"));
    auto n = [&](const char* r) { return g.node_of_rule(b->rule(r)); };
    EXPECT_TRUE(g.nodes()[n("R1")].inserts);
    EXPECT_TRUE(g.nodes()[n("R2")].inserts);
    EXPECT_FALSE(g.nodes()[n("R3")].inserts);
    EXPECT_FALSE(g.nodes()[n("Lot")].inserts);
    // The explicit leaf Window. is its own node, shared by every reference,
    // carrying the same name as the rule Window.
    int leaf = g.node_of_leaf(b->name("Window"));
    ASSERT_GE(leaf, 0);
    EXPECT_NE(leaf, n("Window"));
    EXPECT_EQ(g.nodes()[leaf].name, g.nodes()[n("Window")].name);
    EXPECT_EQ(g.nodes().size(), 6u);
    EXPECT_EQ(g.nodes()[n("Lot")].succ, (std::vector<int>{n("R1"), n("R2"), n("R3"), leaf}));
    EXPECT_EQ(g.nodes()[n("R3")].succ, (std::vector<int>{leaf}));  // deduplicated
    EXPECT_EQ(g.nodes()[leaf].pred, (std::vector<int>{n("Lot"), n("R3")}));
    EXPECT_EQ(g.nodes()[n("R2")].succ, (std::vector<int>{n("Window")}));
    EXPECT_EQ(g.nodes()[n("R1")].ops, "");  // the insert is nested, not top level
    EXPECT_EQ(g.nodes()[n("R3")].ops, "extrude(1)");
}

// insert() is i() under its long name: both mark the rule as inserting, and
// no other operation does (the flag once compared a table index with an
// operation id, which only i's index happened to equal).
TEST(RuleGraph, InsertUnderEitherNameMarksTheRule) {
    auto b = build(R"(
Lot --> Short Long Scaled Box
Short --> i("x.obj")
Long --> insert("x.obj")
Scaled --> s(1, 1, 1) t(0, 0, 0) r(0, 0, 0) Box.
Box --> extrude(1) comp(f) { all: X. }
)");
    RuleGraph g = RuleGraph::build(*b->program, b->rule("Lot"));
    auto inserts = [&](const char* r) { return g.nodes()[std::size_t(g.node_of_rule(b->rule(r)))].inserts; };
    EXPECT_TRUE(inserts("Short"));
    EXPECT_TRUE(inserts("Long"));
    EXPECT_FALSE(inserts("Scaled"));
    EXPECT_FALSE(inserts("Box"));
    EXPECT_FALSE(inserts("Lot"));
}

// ------------------------------------------------------------------ DOT

// Braces and brackets balance outside quoted strings, strings close, and
// no raw newline sits inside a string.
void expect_dot_structure(const std::string& dot) {
    ASSERT_EQ(dot.rfind("digraph rules {", 0), 0u);
    ASSERT_GE(dot.size(), 2u);
    EXPECT_EQ(dot.substr(dot.size() - 2), "}\n");
    int braces = 0, brackets = 0;
    bool in_string = false;
    for (std::size_t i = 0; i < dot.size(); ++i) {
        char c = dot[i];
        if (in_string) {
            if (c == '\\') ++i;
            else if (c == '"') in_string = false;
            else EXPECT_NE(c, '\n') << "raw newline in a DOT string";
            continue;
        }
        if (c == '"') in_string = true;
        else if (c == '{') ++braces;
        else if (c == '}') --braces;
        else if (c == '[') ++brackets;
        else if (c == ']') --brackets;
        EXPECT_GE(braces, 0);
        EXPECT_GE(brackets, 0);
    }
    EXPECT_FALSE(in_string);
    EXPECT_EQ(braces, 0);
    EXPECT_EQ(brackets, 0);
}

int count_of(const std::string& text, const std::string& what) {
    int n = 0;
    for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
    return n;
}

TEST(RuleGraph, DotHasEveryNodeAndEdge) {
    Fig1 f;
    std::string dot = f.g.dot();
    expect_dot_structure(dot);
    for (int v = 0; v < 12; ++v) EXPECT_EQ(count_of(dot, "  n" + std::to_string(v) + " [label="), 1) << v;
    EXPECT_EQ(count_of(dot, " -> "), 12);
    for (const auto& n : f.g.nodes())
        for (int w : n.succ) {
            int v = int(&n - f.g.nodes().data());
            EXPECT_EQ(count_of(dot, "  n" + std::to_string(v) + " -> n" + std::to_string(w) + ";\n"), 1);
        }
    // Rule label with its operation on a second line; quotes escaped.
    EXPECT_NE(dot.find("[label=\"Facade\\nsplit(y)\", shape=ellipse"), std::string::npos) << dot;
    EXPECT_NE(dot.find("Door\\ni(\\\"door.obj\\\")"), std::string::npos) << dot;
    // Leaves are boxes, inserting rules filled, the start double.
    EXPECT_EQ(count_of(dot, "shape=box"), 2);
    EXPECT_EQ(count_of(dot, "style=\"filled\""), 3);
    EXPECT_EQ(count_of(dot, "peripheries=2"), 1);
    EXPECT_NE(dot.find("n0 [label=\"Lot\\nextrude(10)\", shape=ellipse, peripheries=2]"), std::string::npos);
}

TEST(RuleGraph, DotEscapesBackslashesAndMarksUnreachable) {
    auto b = build(R"(
Lot --> i("a\\b\"c.obj")
Unused --> X.
Dead --> i("d.obj")
)");
    RuleGraph g = RuleGraph::build(*b->program, b->rule("Lot"));
    std::string dot = g.dot();
    expect_dot_structure(dot);
    // The op summary prints the string as CGA text ("a\\b\"c.obj"), then
    // DOT escaping doubles each backslash and escapes each quote.
    std::string cga = print_expr(*b->program->rules[b->rule("Lot")].rule->body[0].args[0]);
    std::string escaped;
    for (char c : cga) {
        if (c == '\\' || c == '"') escaped += '\\';
        escaped += c;
    }
    EXPECT_NE(dot.find("Lot\\ni(" + escaped + ")"), std::string::npos) << dot;
    EXPECT_EQ(count_of(dot, "style=\"dashed\""), 2);  // Unused and X
    EXPECT_EQ(count_of(dot, "style=\"filled,dashed\""), 1);  // Dead inserts but is unreachable
    EXPECT_EQ(count_of(dot, "style=\"filled\""), 1);  // Lot
}

// ------------------------------------------------------------ big graphs

// 10,000 rules as a binary tree (R_i -> R_2i+1, R_2i+2), each leaf rule
// ending in one of 50 shared leaf symbols, every rule with an index divisible
// by 97 calling back to its parent (a two-node cycle; no two of them touch).
TEST(RuleGraph, TenThousandRules) {
    constexpr int n = 10000;
    std::string text = "attr deep = true\n";
    for (int i = 0; i < n; ++i) {
        int l = 2 * i + 1, r = 2 * i + 2;
        std::string body;
        if (r < n) body = "split(x) { ~1: R" + std::to_string(l) + " | { ~1: R" + std::to_string(r) + " }* }";
        else if (l < n) body = "R" + std::to_string(l);
        else body = "i(\"a.obj\") L" + std::to_string(i % 50) + ".";
        if (i > 0 && i % 97 == 0) body = "case deep: " + body + " else: R" + std::to_string((i - 1) / 2);
        text += "R" + std::to_string(i) + " --> " + body + "\n";
    }
    auto b = build(text);
    RuleGraph g = RuleGraph::build(*b->program, b->rule("R0"));
    ASSERT_EQ(g.nodes().size(), std::size_t(n + 50));
    int cycles = 0;
    for (int i = 97; i < n; i += 97) ++cycles;
    EXPECT_EQ(g.scc_count(), n + 50 - cycles);
    for (int v = 0; v < int(g.nodes().size()); ++v) ASSERT_TRUE(g.reachable(v));
    expect_order_respects_edges(g, false);
    int r97 = g.node_of_rule(b->rule("R97"));
    EXPECT_EQ(g.nodes()[r97].scc, g.nodes()[g.node_of_rule(b->rule("R48"))].scc);

    // R9000's must tags are its tree ancestors: 9000, 4499, 2249, 1124, 561,
    // 280, 139, 69, 34, 16, 7, 3, 1, 0. None is a multiple of 97, so no back
    // edge adds a path: may equals must, plus nothing.
    std::vector<std::string> path;
    for (int i = 9000;; i = (i - 1) / 2) {
        path.push_back("R" + std::to_string(i));
        if (i == 0) break;
    }
    const int deep = g.node_of_rule(b->rule("R9000"));
    EXPECT_EQ(g.tags_must(deep), b->tags(path));
    EXPECT_EQ(g.tags_may(deep), b->tags(path));
    // R98 is the sibling of R97 (parent R48): its may set gains R97 through
    // the back edge R97 -> R48, its must set does not.
    const int sib = g.node_of_rule(b->rule("R98"));
    EXPECT_EQ(b->names_of(g.tags_must(sib)),
              (std::vector<std::string>{"R0", "R11", "R2", "R23", "R48", "R5", "R98"}));
    EXPECT_EQ(b->names_of(g.tags_may(sib)),
              (std::vector<std::string>{"R0", "R11", "R2", "R23", "R48", "R5", "R97", "R98"}));
    EXPECT_EQ(int(g.all_tags().size()), n + 50);
}

// A chain far deeper than a recursive Tarjan could follow on the call stack
// (kept unreachable so its quadratic tag sets are not computed), next to a
// reachable chain of 2,000 whose last node carries every name.
TEST(RuleGraph, DeepChains) {
    constexpr int deep = 100000, reach = 2000;
    std::string text;
    text.reserve(std::size_t(deep) * 24);
    for (int i = 0; i < reach; ++i)
        text += "C" + std::to_string(i) + " --> " + (i + 1 < reach ? "C" + std::to_string(i + 1) : "NIL") + "\n";
    for (int i = 0; i < deep; ++i)
        text += "D" + std::to_string(i) + " --> " + (i + 1 < deep ? "D" + std::to_string(i + 1) : "D0") + "\n";
    auto b = build(text);
    RuleGraph g = RuleGraph::build(*b->program, b->rule("C0"));
    ASSERT_EQ(g.nodes().size(), std::size_t(deep + reach));
    // The D chain closes into one cycle.
    EXPECT_EQ(g.scc_count(), reach + 1);
    int d0 = g.node_of_rule(b->rule("D0")), dlast = g.node_of_rule(b->rule("D99999"));
    EXPECT_EQ(g.nodes()[d0].scc, g.nodes()[dlast].scc);
    EXPECT_FALSE(g.reachable(d0));
    const GraphNode& last = g.nodes()[g.node_of_rule(b->rule("C1999"))];
    EXPECT_EQ(g.tags_must(g.node_of_rule(b->rule("C1999"))).size(), std::size_t(reach));
    EXPECT_EQ(last.topo, reach - 1);
    std::vector<int> order = g.topological_order();
    for (int i = 0; i < reach; ++i) EXPECT_EQ(order[i], g.node_of_rule(b->rule("C" + std::to_string(i))));
}

}  // namespace
}  // namespace proclod
