// LoD rewriting across imported rule files: inserts and focus placements in
// an imported grammar are rewritten in that file, the rewritten files resolve
// together, derive the original geometry at keep 100, and are written as a
// rule set that runs on its own (write_rewritten_rules).
#include "interp/derive.hpp"
#include "graph/graph.hpp"
#include "lod/lod_pipeline.hpp"
#include "grammar/parser.hpp"
#include "rewrite/rewrite.hpp"
#include "lod_facade.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace proclod;
using namespace proclod::test;
namespace fs = std::filesystem;

namespace {

// The facade (lod_facade.hpp) as an imported grammar.
const char* kMain = R"(
import fac : "rules/facade.cga"
Lot --> fac.Lot
)";

class LodRewriteImports : public ::testing::Test {
protected:
    fs::path dir;
    void SetUp() override {
        dir = fs::temp_directory_path() /
              ("proclod_rwimp_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
        fs::remove_all(dir);
        fs::create_directories(dir / "rules");
        for (const char* a : {"glass.obj", "frame.obj", "door.obj"}) write(a, test::kUnitBoxObj);
        write("rules/facade.cga", kFacadeRules);
        write("main.cga", kMain);
    }
    void TearDown() override { fs::remove_all(dir); }
    std::string write(const std::string& name, const std::string& text) {
        std::ofstream(dir / name) << text;
        return (dir / name).string();
    }
    static std::string read(const fs::path& p) {
        std::ifstream in(p);
        std::stringstream s;
        s << in.rdbuf();
        return s.str();
    }
    bool prepare(LodPipeline& lp, Diagnostics& d, const std::string& focus = "") {
        std::string cfg = "[camera]\nposition = [7.0, 4.0, 20.0]\nlook_at = [7.0, 4.0, 0.0]\nfov_y = 60\n"
                          "resolution = [1000, 1000]\n" + focus +
                          "[lod]\nmin_keep = 10\nlevels = 20\nkeep = \"100\"\n";
        LodConfig config;
        if (!parse_lod_config(cfg, (dir / "lod.toml").string(), config, d)) return false;
        return prepare_lod((dir / "main.cga").string(), std::move(config), "", lp, d);
    }
};

TEST_F(LodRewriteImports, InsertsOfAnImportedGrammarAreGroupedInItsFile) {
    Diagnostics d;
    auto p = load_program((dir / "main.cga").string(), d);
    ASSERT_TRUE(p);
    ASSERT_EQ(p->namespaces.size(), 2u);
    LodRewrite out;
    ASSERT_TRUE(rewrite_for_lod(*p, {}, out, d));
    EXPECT_EQ(out.inserts_replaced, 3);
    ASSERT_EQ(out.imports.size(), 1u);
    ASSERT_TRUE(out.imports.count(1));
    const ast::File& fac = *out.imports.at(1);
    EXPECT_EQ(fac.path, p->namespaces[1].file->path);

    // Fig. 4: one ConditionalLoD at Window for Glass and Frame; Door alone.
    EXPECT_EQ(call_names(find_rule(fac, "Window")->body), (Names{"s", "center", "ConditionalLoD", "Glass", "Frame"}));
    EXPECT_EQ(call_names(find_rule(fac, "Glass")->body), (Names{"InsertLoD"}));
    EXPECT_EQ(call_names(find_rule(fac, "Frame")->body), (Names{"InsertLoD"}));
    EXPECT_EQ(call_names(find_rule(fac, "Door")->body), (Names{"ConditionalLoD", "InsertLoD"}));
    std::map<std::string, Names> groups;
    for (const InsertGroup& g : out.groups) groups[g.at] = g.inserts;
    EXPECT_EQ(groups, (std::map<std::string, Names>{{"fac.Door", {"fac.Door"}},
                                                    {"fac.Window", {"fac.Glass", "fac.Frame"}}}));
    // The main file has no inserts and is left as it was.
    EXPECT_EQ(call_names(find_rule(*out.file, "Lot")->body), (Names{"fac.Lot"}));
}

TEST_F(LodRewriteImports, FocusOnAnImportedRuleAndOnAnExplicitTerminal) {
    Diagnostics d;
    LodPipeline lp;
    ASSERT_TRUE(prepare(lp, d,
                        "[focus.ground_windows]\nselect = \"Bottom and Window\"\n"
                        "[focus.walls]\nselect = \"Wall\"\n"))
        << d.all().size();
    std::map<std::string, Names> placed;
    for (const FocusPlacement& f : lp.focus) placed[f.name] = f.rules;
    EXPECT_EQ(placed["ground_windows"], (Names{"fac.Window"}));
    EXPECT_EQ(placed["walls"], (Names{"fac.Wall"}));
    // `all: Wall.` became a reference to a new rule holding the Focus.
    const std::string text = lp.rewritten_imports.at(lp.original->namespaces[1].file->path);
    EXPECT_NE(text.find("| all : Wall\n"), std::string::npos) << text;
    EXPECT_EQ(text.find("Wall."), std::string::npos) << text;
    EXPECT_NE(text.find("Wall -->\n    Focus(\"Wall\", \"walls\")"), std::string::npos) << text;

    const std::vector<Lot> lots{rectangle_lot(14, 10)};
    Model lod = derive(*lp.rewritten, lots, {}, d);
    EXPECT_EQ(d.error_count(), 0);
    int ground = lod.find_name_id("ground_windows"), walls = lod.find_name_id("walls");
    ASSERT_GE(ground, 0);
    ASSERT_GE(walls, 0);
    int hits_ground = 0, hits_walls = 0;
    for (const FocusHit& h : lod.focus_hits) {
        hits_ground += h.tag == std::uint32_t(ground);
        hits_walls += h.tag == std::uint32_t(walls);
    }
    EXPECT_EQ(hits_ground, 4);  // the 4 ground-floor windows of a 14 m facade
    EXPECT_EQ(hits_walls, 5);   // every face of the mass but the front
}

TEST_F(LodRewriteImports, RewrittenSetDerivesTheOriginalGeometryAtKeep100) {
    Diagnostics d;
    LodPipeline lp;
    ASSERT_TRUE(prepare(lp, d, "[focus.door]\nselect = \"Door\"\n")) << d.all().size();
    const std::vector<Lot> lots{rectangle_lot(14, 10)};
    Model full = derive(*lp.original, lots, {}, d);
    Model lod = derive(*lp.rewritten, lots, {}, d);
    EXPECT_EQ(d.error_count(), 0);
    EXPECT_GT(full.triangle_count(), 0u);
    EXPECT_EQ(lod.triangle_count(), full.triangle_count());
    EXPECT_EQ(insert_counts(lod), insert_counts(full));
    EXPECT_EQ(insert_counts(full), (std::map<std::string, int>{{"door.obj", 1}, {"frame.obj", 8}, {"glass.obj", 8}}));
    EXPECT_EQ(lod.lod_groups.size(), 9u);  // 8 windows + 1 door
    for (const Leaf& l : lod.leaves)
        if (l.asset >= 0) {
            EXPECT_GE(l.lod_group, 0);
        }
    Box3 a = full.bounds(), b = lod.bounds();
    for (int i = 0; i < 3; ++i) {
        EXPECT_DOUBLE_EQ(a.min[i], b.min[i]);
        EXPECT_DOUBLE_EQ(a.max[i], b.max[i]);
    }
}

TEST_F(LodRewriteImports, WrittenSetRunsOnItsOwnAndParsesBackToTheSameGraph) {
    Diagnostics d;
    LodPipeline lp;
    ASSERT_TRUE(prepare(lp, d, "[focus.door]\nselect = \"Door\"\n")) << d.all().size();
    // An unchanged import is copied beside the rewritten one.
    const fs::path out = dir / "out";
    ASSERT_TRUE(write_rewritten_rules(lp, (out / "main.cga").string(), d)) << d.all().size();
    ASSERT_TRUE(fs::exists(out / "main.cga"));
    ASSERT_TRUE(fs::exists(out / "rules" / "facade.cga"));
    EXPECT_NE(read(out / "rules" / "facade.cga").find("InsertLoD(\"glass.obj\")"), std::string::npos);
    EXPECT_EQ(read(dir / "rules" / "facade.cga"), kFacadeRules);  // the original is untouched

    Diagnostics d2;
    auto again = load_program((out / "main.cga").string(), d2, {dir.string()});
    ASSERT_TRUE(again);
    EXPECT_EQ(d2.error_count(), 0);
    ASSERT_EQ(again->namespaces.size(), 2u);
    EXPECT_TRUE(same_ast(*again->namespaces[1].file, *lp.rewritten->namespaces[1].file));
    RuleGraph ga = RuleGraph::build(*lp.rewritten, lp.rewritten->start_rule("", d2));
    RuleGraph gb = RuleGraph::build(*again, again->start_rule("", d2));
    EXPECT_EQ(ga.dot(), gb.dot());

    const std::vector<Lot> lots{rectangle_lot(14, 10)};
    DeriveOptions opt;
    opt.asset_root = dir.string();  // the assets stay beside the original rules
    opt.allowed_roots = {dir.string()};
    Model a = derive(*lp.original, lots, {}, d2), b = derive(*again, lots, opt, d2);
    EXPECT_EQ(d2.error_count(), 0);
    EXPECT_EQ(a.triangle_count(), b.triangle_count());
    EXPECT_EQ(insert_counts(a), insert_counts(b));
    EXPECT_EQ(b.lod_groups.size(), 9u);
}

TEST_F(LodRewriteImports, WritingRefusesToReplaceOriginalsAndWritesNothing) {
    Diagnostics d;
    LodPipeline lp;
    ASSERT_TRUE(prepare(lp, d)) << d.all().size();
    // Beside the original main file, the rewritten import would replace
    // rules/facade.cga: refused, and not even the main file is written.
    Diagnostics d1;
    EXPECT_FALSE(write_rewritten_rules(lp, (dir / "main_lod.cga").string(), d1));
    ASSERT_EQ(d1.error_count(), 1);
    EXPECT_NE(d1.all()[0].message.find("would replace the original"), std::string::npos) << d1.all()[0].message;
    EXPECT_FALSE(fs::exists(dir / "main_lod.cga"));
    EXPECT_EQ(read(dir / "rules" / "facade.cga"), kFacadeRules);
    // Over the main file itself: refused.
    Diagnostics d2;
    EXPECT_FALSE(write_rewritten_rules(lp, (dir / "main.cga").string(), d2));
    EXPECT_EQ(d2.error_count(), 1);
    EXPECT_EQ(read(dir / "main.cga"), kMain);
}

TEST_F(LodRewriteImports, AFileImportedTwiceIsRewrittenPerImport) {
    // Two aliases of one grammar, nothing telling them apart: one namespace
    // (read and resolved once), rewritten once, the file written once.
    write("main.cga", "import a : \"rules/facade.cga\"\nimport b : \"rules/facade.cga\"\n"
                      "Lot --> split(x){ ~1: a.Lot | ~1: b.Lot }\n");
    Diagnostics d;
    LodPipeline lp;
    ASSERT_TRUE(prepare(lp, d)) << d.all().size();
    EXPECT_EQ(lp.inserts_replaced, 3);
    EXPECT_TRUE(lp.rewrite_conflicts.empty());
    Model lod = derive(*lp.rewritten, {rectangle_lot(28, 10)}, {}, d);
    for (const Leaf& l : lod.leaves)
        if (l.asset >= 0) {
            EXPECT_GE(l.lod_group, 0);
        }
    EXPECT_TRUE(write_rewritten_rules(lp, (dir / "out" / "main.cga").string(), d));

    // Shared, a focus that holds under one alias is placed once: the Focus
    // tests each product's tags, so only b's windows are hit.
    write("main.cga", "import a : \"rules/facade.cga\"\nimport b : \"rules/facade.cga\"\n"
                      "Lot --> split(x){ ~1: a.Lot | ~1: Left }\nLeft --> b.Lot\n");
    {
        Diagnostics ds;
        LodPipeline shared;
        ASSERT_TRUE(prepare(shared, ds, "[focus.x]\nselect = \"Left and Window\"\n")) << ds.all().size();
        ASSERT_EQ(shared.focus.size(), 1u);
        EXPECT_EQ(shared.focus[0].rules, (Names{"a.Window"}));
        EXPECT_TRUE(shared.rewrite_conflicts.empty());
        Model m = derive(*shared.rewritten, {rectangle_lot(28, 10)}, {}, ds);
        EXPECT_EQ(ds.error_count(), 0);
        EXPECT_EQ(m.focus_hits.size(), 8u);
    }

    // With an attribute list (here protecting every attribute) the imports
    // are two namespaces, and a focus that holds under one alias only
    // rewrites them differently: deriving works, writing one file for both
    // is refused.
    write("main.cga", "import a : \"rules/facade.cga\"\nimport b : \"rules/facade.cga\"()\n"
                      "Lot --> split(x){ ~1: a.Lot | ~1: Left }\nLeft --> b.Lot\n");
    Diagnostics d2;
    LodPipeline lp2;
    ASSERT_TRUE(prepare(lp2, d2, "[focus.x]\nselect = \"Left and Window\"\n")) << d2.all().size();
    ASSERT_EQ(lp2.focus.size(), 1u);
    EXPECT_EQ(lp2.focus[0].rules, (Names{"b.Window"}));
    EXPECT_EQ(lp2.rewrite_conflicts.size(), 1u);
    Model m = derive(*lp2.rewritten, {rectangle_lot(28, 10)}, {}, d2);
    EXPECT_EQ(d2.error_count(), 0);
    EXPECT_EQ(m.focus_hits.size(), 8u);  // b's 8 windows, none of a's
    Diagnostics d3;
    EXPECT_FALSE(write_rewritten_rules(lp2, (dir / "out2" / "main.cga").string(), d3));
    ASSERT_EQ(d3.error_count(), 1);
    EXPECT_NE(d3.all()[0].message.find("imported more than once"), std::string::npos) << d3.all()[0].message;
    EXPECT_FALSE(fs::exists(dir / "out2" / "main.cga"));
}

}  // namespace
