// LoD rewriting (paper §5.2) and the LoD commands in derivation: insert
// grouping (Fig. 4), focus placement (Fig. 5), the print/parse round trip,
// and identical geometry when every keep is 100.
#include "interp/derive.hpp"
#include "core/names.hpp"
#include "graph/graph.hpp"
#include "grammar/parser.hpp"
#include "rewrite/rewrite.hpp"
#include "grammar/tag_expr.hpp"
#include "lod_facade.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

using namespace proclod;
using namespace proclod::test;
namespace fs = std::filesystem;

namespace {

class LodRewriteTest : public ::testing::Test {
protected:
    fs::path dir;
    void SetUp() override {
        dir = fs::temp_directory_path() /
              ("proclod_rewrite_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
        fs::remove_all(dir);
        fs::create_directories(dir);
        for (const char* a : {"glass.obj", "frame.obj", "door.obj"}) write(a, test::kUnitBoxObj);
    }
    void TearDown() override { fs::remove_all(dir); }
    std::string write(const std::string& name, const std::string& text) {
        std::ofstream(dir / name) << text;
        return (dir / name).string();
    }
};

std::unique_ptr<Program> load(const std::string& path, Diagnostics& d) {
    auto p = load_program(path, d);
    EXPECT_TRUE(p);
    return p;
}

TEST(TagExpr, ParsesAndEvaluates) {
    std::string err;
    std::size_t at = 0;
    auto e = TagExpr::parse("Bottom and (Window or Door) and not Top", err, at);
    ASSERT_TRUE(e) << err;
    EXPECT_EQ(e->names(), (Names{"Bottom", "Window", "Door", "Top"}));
    e->bind([](std::string_view n) -> std::int64_t {
        return n == "Bottom" ? 1 : n == "Window" ? 2 : n == "Door" ? 3 : n == "Top" ? 4 : -1;
    });
    std::vector<std::uint32_t> bw{1, 2}, bwt{1, 2, 4}, w{2}, bd{1, 3, 9};
    EXPECT_TRUE(e->eval(bw));
    EXPECT_FALSE(e->eval(bwt));
    EXPECT_FALSE(e->eval(w));
    EXPECT_TRUE(e->eval(bd));
    std::string why;
    auto conj = e->positive_conjuncts(why);
    ASSERT_TRUE(conj) << why;
    EXPECT_EQ(*conj, (std::vector<Names>{{"Bottom", "Window"}, {"Bottom", "Door"}}));
}

TEST(TagExpr, SymbolsAndCase) {
    std::string err;
    std::size_t at = 0;
    auto e = TagExpr::parse("!A && (B || c) AND d", err, at);
    ASSERT_TRUE(e) << err;
    EXPECT_EQ(e->names(), (Names{"A", "B", "c", "d"}));
}

TEST(TagExpr, ErrorsCarryOffsets) {
    std::string err;
    std::size_t at = 0;
    EXPECT_FALSE(TagExpr::parse("Bottom and", err, at));
    EXPECT_EQ(at, 10u);
    EXPECT_NE(err.find("tag name"), std::string::npos) << err;
    EXPECT_FALSE(TagExpr::parse("(A or B", err, at));
    EXPECT_EQ(err, "expected ')' in tag expression");
    EXPECT_EQ(at, 7u);
    EXPECT_FALSE(TagExpr::parse("A B", err, at));
    EXPECT_EQ(at, 2u);
    EXPECT_FALSE(TagExpr::parse("   ", err, at));
    EXPECT_EQ(err, "empty tag expression");
}

TEST(TagExpr, NearestNames) {
    EXPECT_EQ(nearest_names("windw", {"Door", "Window", "Wall", "Windows"}), (Names{"Window", "Windows"}));
    EXPECT_TRUE(nearest_names("xyzzy", {"Door", "Window"}).empty());
}

TEST_F(LodRewriteTest, InsertsSharingAPredecessorFormOneGroup) {
    Diagnostics d;
    auto p = load(write("facade.cga", kFacadeRules), d);
    LodRewriteOptions opt;
    LodRewrite out;
    ASSERT_TRUE(rewrite_for_lod(*p, opt, out, d));
    EXPECT_EQ(out.inserts_replaced, 3);
    ASSERT_EQ(out.groups.size(), 2u);
    // Door: its own group. Glass and Frame: one group at Window (Fig. 4).
    std::map<std::string, Names> groups;
    for (const InsertGroup& g : out.groups) groups[g.at] = g.inserts;
    EXPECT_EQ(groups["Window"], (Names{"Glass", "Frame"}));
    EXPECT_EQ(groups["Door"], (Names{"Door"}));

    const ast::Rule* win = find_rule(*out.file, "Window");
    ASSERT_TRUE(win);
    // The ConditionalLoD comes after the scope edits, right before the successors.
    EXPECT_EQ(call_names(win->body), (Names{"s", "center", "ConditionalLoD", "Glass", "Frame"}));
    EXPECT_EQ(call_names(find_rule(*out.file, "Glass")->body), (Names{"InsertLoD"}));
    EXPECT_EQ(call_names(find_rule(*out.file, "Door")->body), (Names{"ConditionalLoD", "InsertLoD"}));
    EXPECT_EQ(find_rule(*out.file, "Door")->body[0].args[0]->text, "Door");
}

TEST_F(LodRewriteTest, InsertsOfOneShapeInOneRuleShareAGroup) {
    // Fig. 4 written as one rule: both inserts work on the window's shape.
    Diagnostics d;
    auto p = load(write("win.cga", "Lot --> extrude(3) comp(f){ front: Row }\n"
                                   "Row --> split(x){ ~2: Window }*\n"
                                   "Window --> [ s('1, '1, 0.1) i(\"glass.obj\") ] i(\"frame.obj\")\n"),
                  d);
    LodRewrite out;
    ASSERT_TRUE(rewrite_for_lod(*p, {}, out, d));
    ASSERT_EQ(out.groups.size(), 1u);
    EXPECT_EQ(out.groups[0].at, "Window");
    const ast::Rule* win = find_rule(*out.file, "Window");
    EXPECT_EQ(call_names(win->body), (Names{"ConditionalLoD", "", "InsertLoD"}));
    EXPECT_EQ(call_names(win->body[1].body), (Names{"s", "InsertLoD"}));
    EXPECT_EQ(out.inserts_replaced, 2);
}

TEST_F(LodRewriteTest, InsertIsRewrittenLikeI) {
    // insert() is the long name of i(): the same groups, the same InsertLoD
    // calls, the same ConditionalLoD placements.
    std::string long_names = kFacadeRules;
    for (std::size_t at = long_names.find(" i(\""); at != std::string::npos; at = long_names.find(" i(\"", at))
        long_names.replace(at, 3, " insert(");
    ASSERT_NE(long_names.find("insert(\"glass.obj\")"), std::string::npos);
    Diagnostics d;
    auto short_p = load(write("short.cga", kFacadeRules), d);
    auto long_p = load(write("long.cga", long_names), d);
    LodRewrite a, b;
    ASSERT_TRUE(rewrite_for_lod(*short_p, {}, a, d));
    ASSERT_TRUE(rewrite_for_lod(*long_p, {}, b, d));
    EXPECT_EQ(b.inserts_replaced, 3);
    EXPECT_EQ(b.inserts_replaced, a.inserts_replaced);
    ASSERT_EQ(b.groups.size(), a.groups.size());
    for (std::size_t k = 0; k < a.groups.size(); ++k) {
        EXPECT_EQ(b.groups[k].at, a.groups[k].at);
        EXPECT_EQ(b.groups[k].inserts, a.groups[k].inserts);
    }
    for (const char* r : {"Lot", "Facade", "Bottom", "Upper", "Window", "Glass", "Frame", "Door"})
        EXPECT_EQ(call_names(find_rule(*b.file, r)->body), call_names(find_rule(*a.file, r)->body)) << r;
    EXPECT_EQ(call_names(find_rule(*b.file, "Door")->body), (Names{"ConditionalLoD", "InsertLoD"}));
}

TEST_F(LodRewriteTest, TargetsLimitWhichInsertsChange) {
    Diagnostics d;
    auto p = load(write("facade.cga", kFacadeRules), d);
    LodRewriteOptions opt;
    opt.targets = {"G*", "D?or"};
    LodRewrite out;
    ASSERT_TRUE(rewrite_for_lod(*p, opt, out, d));
    EXPECT_EQ(out.inserts_replaced, 2);
    EXPECT_EQ(call_names(find_rule(*out.file, "Frame")->body), (Names{"i"}));
    EXPECT_EQ(call_names(find_rule(*out.file, "Glass")->body), (Names{"InsertLoD"}));
}

TEST_F(LodRewriteTest, InsertInsideASplitGetsItsOwnConditional) {
    Diagnostics d;
    auto p = load(write("row.cga", "Lot --> extrude(3) comp(f){ front: Row }\n"
                                   "Row --> split(x){ ~2: i(\"glass.obj\") }*\n"),
                  d);
    LodRewrite out;
    ASSERT_TRUE(rewrite_for_lod(*p, {}, out, d));
    const ast::Stmt& split = find_rule(*out.file, "Row")->body[0];
    ASSERT_EQ(split.parts.size(), 1u);
    EXPECT_EQ(call_names(split.parts[0].seq), (Names{"ConditionalLoD", "InsertLoD"}));
}

TEST_F(LodRewriteTest, FocusGoesWhereTheTagsFirstMeet) {
    Diagnostics d;
    auto p = load(write("facade.cga", kFacadeRules), d);
    LodRewriteOptions opt;
    opt.focus = {{"ground_windows", "Bottom and Window", {}}, {"door", "Door", {}}};
    LodRewrite out;
    ASSERT_TRUE(rewrite_for_lod(*p, opt, out, d)) << d.all().size();
    ASSERT_EQ(out.focus.size(), 2u);
    // Windows are reached from Bottom and from Upper: the combination first
    // holds at Window (Fig. 5), which gets the Focus, before its ConditionalLoD.
    EXPECT_EQ(out.focus[0].rules, (Names{"Window"}));
    EXPECT_EQ(out.focus[1].rules, (Names{"Door"}));
    const ast::Rule* win = find_rule(*out.file, "Window");
    EXPECT_EQ(call_names(win->body), (Names{"Focus", "s", "center", "ConditionalLoD", "Glass", "Frame"}));
    EXPECT_EQ(win->body[0].args[0]->text, "Bottom and Window");
    EXPECT_EQ(win->body[0].args[1]->text, "ground_windows");
    EXPECT_EQ(d.warning_count(), 0);
}

TEST_F(LodRewriteTest, UnknownFocusTagWarnsWithNearestNames) {
    Diagnostics d;
    auto p = load(write("facade.cga", kFacadeRules), d);
    LodRewriteOptions opt;
    opt.focus = {{"w", "Windw", {}}};
    LodRewrite out;
    ASSERT_TRUE(rewrite_for_lod(*p, opt, out, d));
    bool found = false;
    for (const Diagnostic& x : d.all())
        found |= x.message.find("no product carries the tag 'Windw'; nearest tags: 'Window'") != std::string::npos;
    EXPECT_TRUE(found);
    EXPECT_TRUE(out.focus[0].rules.empty());
}

TEST_F(LodRewriteTest, BadSelectionIsAnError) {
    Diagnostics d;
    auto p = load(write("facade.cga", kFacadeRules), d);
    LodRewriteOptions opt;
    opt.focus = {{"w", "Window and", {intern_path("lod.toml"), 4, 10}}};
    LodRewrite out;
    EXPECT_FALSE(rewrite_for_lod(*p, opt, out, d));
    ASSERT_EQ(d.error_count(), 1);
    EXPECT_EQ(d.all().back().loc.column, 10 + 10 + 1);
}

TEST_F(LodRewriteTest, HugeSelectionIsAnErrorNotACrash) {
    // 30,000 terms: placement needs the selection's alternatives, which
    // are bounded; the rewrite reports it at the selection.
    Diagnostics d;
    auto p = load(write("facade.cga", kFacadeRules), d);
    std::string huge;
    for (int i = 0; i < 30000; ++i) huge += (i ? " or " : "") + std::string(i % 2 ? "Window" : "Door");
    std::string wide;
    for (int i = 0; i < 30000; ++i) wide += (i ? " or Tag" : "Tag") + std::to_string(i);
    LodRewriteOptions opt;
    opt.focus = {{"a", huge, {intern_path("lod.toml"), 4, 10}}, {"b", wide, {intern_path("lod.toml"), 6, 10}}};
    LodRewrite out;
    EXPECT_FALSE(rewrite_for_lod(*p, opt, out, d));
    ASSERT_EQ(d.error_count(), 1);
    int unknown_warnings = 0;
    for (const Diagnostic& x : d.all()) {
        if (x.severity == Severity::Error) {
            EXPECT_EQ(x.loc.line, 6);
            EXPECT_NE(x.message.find("more than 64 alternatives"), std::string::npos) << x.message;
        }
        unknown_warnings += x.message.find("no product carries the tag") != std::string::npos;
    }
    // Unknown tags are named a few at a time, then counted.
    EXPECT_EQ(unknown_warnings, 5);
    // The 30,000 terms of the first selection name two tags: placed.
    EXPECT_EQ(out.focus[0].rules, (Names{"Window", "Door"}));
}

TEST_F(LodRewriteTest, FocusOnATerminalSymbolMakesItARule) {
    Diagnostics d;
    auto p = load(write("leaf.cga", "Lot --> extrude(3) comp(f){ top: Roof | all: Wall }\n"), d);
    LodRewriteOptions opt;
    opt.focus = {{"roof", "Roof", {}}};
    LodRewrite out;
    ASSERT_TRUE(rewrite_for_lod(*p, opt, out, d));
    const ast::Rule* roof = find_rule(*out.file, "Roof");
    ASSERT_TRUE(roof);
    EXPECT_EQ(call_names(roof->body), (Names{"Focus"}));
}

TEST_F(LodRewriteTest, PrintedRewriteParsesBackToTheSameGraph) {
    Diagnostics d;
    auto p = load(write("facade.cga", kFacadeRules), d);
    LodRewriteOptions opt;
    opt.focus = {{"ground_windows", "Bottom and Window", {}}};
    LodRewrite out;
    ASSERT_TRUE(rewrite_for_lod(*p, opt, out, d));
    std::string text = print_file(*out.file);
    Diagnostics d2;
    auto reparsed = parse_source(text, out.file->path, d2);
    ASSERT_TRUE(reparsed);
    EXPECT_EQ(d2.error_count(), 0) << text;
    EXPECT_TRUE(same_ast(*out.file, *reparsed)) << text;

    auto a = build_program(std::move(out.file), d2);
    auto b = build_program(std::move(reparsed), d2);
    EXPECT_EQ(d2.error_count(), 0);
    RuleGraph ga = RuleGraph::build(*a, a->start_rule("", d2)), gb = RuleGraph::build(*b, b->start_rule("", d2));
    ASSERT_EQ(ga.nodes().size(), gb.nodes().size());
    for (std::size_t i = 0; i < ga.nodes().size(); ++i) {
        EXPECT_EQ(ga.nodes()[i].label, gb.nodes()[i].label);
        EXPECT_EQ(ga.nodes()[i].succ, gb.nodes()[i].succ);
        EXPECT_EQ(ga.nodes()[i].ops, gb.nodes()[i].ops);
    }
    EXPECT_EQ(ga.dot(), gb.dot());
}

TEST_F(LodRewriteTest, RewrittenRulesDeriveTheSameGeometry) {
    Diagnostics d;
    const std::string path = write("facade.cga", kFacadeRules);
    auto p = load(path, d);
    const std::vector<Lot> lots{rectangle_lot(14, 10)};
    Model full = derive(*p, lots, {}, d);

    LodRewriteOptions opt;
    opt.focus = {{"ground_windows", "Bottom and Window", {}}, {"door", "Door", {}}};
    LodRewrite out;
    ASSERT_TRUE(rewrite_for_lod(*p, opt, out, d));
    auto q = build_program(std::move(out.file), d);
    Model lod = derive(*q, lots, {}, d);
    EXPECT_EQ(d.error_count(), 0);

    EXPECT_GT(full.triangle_count(), 0u);
    EXPECT_EQ(lod.triangle_count(), full.triangle_count());
    EXPECT_EQ(lod.leaves.size(), full.leaves.size());
    EXPECT_EQ(insert_counts(lod), insert_counts(full));
    Box3 a = full.bounds(), b = lod.bounds();
    for (int i = 0; i < 3; ++i) {
        EXPECT_DOUBLE_EQ(a.min[i], b.min[i]);
        EXPECT_DOUBLE_EQ(a.max[i], b.max[i]);
    }
    // 14 m facade: 2 m door + 4 windows of 3 m below, 4 of 3.5 m above.
    EXPECT_EQ(insert_counts(full), (std::map<std::string, int>{{"door.obj", 1}, {"frame.obj", 8}, {"glass.obj", 8}}));

    // Groups: one per window (glass and frame share it) and one for the door.
    EXPECT_EQ(lod.lod_groups.size(), 9u);
    std::map<int, int> per_group;
    for (const Leaf& l : lod.leaves)
        if (l.asset >= 0) {
            ASSERT_GE(l.lod_group, 0);
            ++per_group[l.lod_group];
        }
    int pairs = 0, singles = 0;
    for (auto [g, n] : per_group) (n == 2 ? pairs : singles) += 1;
    EXPECT_EQ(pairs, 8);
    EXPECT_EQ(singles, 1);
    for (const Leaf& l : full.leaves) EXPECT_EQ(l.lod_group, -1);

    // Focus: the 4 ground-floor windows and the door were labelled.
    int ground = lod.find_name_id("ground_windows"), door = lod.find_name_id("door");
    ASSERT_GE(ground, 0);
    ASSERT_GE(door, 0);
    int hits_ground = 0, hits_door = 0;
    for (const FocusHit& h : lod.focus_hits) (h.tag == std::uint32_t(ground) ? hits_ground : hits_door) += 1;
    EXPECT_EQ(hits_ground, 4);
    EXPECT_EQ(hits_door, 1);
    int labelled = 0;
    for (const Leaf& l : lod.leaves) {
        const auto& t = lod.tag_sets[l.tags];
        if (std::binary_search(t.begin(), t.end(), std::uint32_t(ground))) ++labelled;
    }
    EXPECT_EQ(labelled, 8);  // glass + frame of 4 windows
    // Group boxes are the window scopes after s(): 0.6 of a 3 m or 3.5 m
    // tile wide, 0.2 m deep.
    int narrow = 0, wide = 0;
    for (const LodGroup& g : lod.lod_groups)
        if (lod.names[g.rule] == "Window") {
            narrow += std::abs(g.half_size.x - 0.9) < 1e-9;
            wide += std::abs(g.half_size.x - 1.05) < 1e-9;
            EXPECT_NEAR(g.half_size.z, 0.1, 1e-9);
        }
    EXPECT_EQ(narrow, 4);
    EXPECT_EQ(wide, 4);
}

}  // namespace
