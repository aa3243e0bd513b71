// Resolver tests: names, arities, shape attributes, start rules, imports.
#include "grammar/parser.hpp"
#include "resolve/program.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>

using namespace proclod;

namespace {

std::unique_ptr<ast::File> parse(const std::string& text, Diagnostics& d) { return parse_source(text, "t.cga", d); }

std::vector<Diagnostic> errors_of(const std::string& text) {
    Diagnostics d;
    auto f = parse(text, d);
    if (!d.has_errors()) build_program(std::move(f), d);
    std::vector<Diagnostic> out;
    for (const Diagnostic& x : d.all())
        if (x.severity == Severity::Error) out.push_back(x);
    return out;
}

}  // namespace

TEST(Resolver, ArityAndUnknownNames) {
    auto errs = errors_of("A --> B(1, 2)\nB(x) --> X.\nC --> extrude(foo)\nD --> split(x, 1, 2, 3) {}\nE --> extrude(nosuch(1))");
    ASSERT_EQ(errs.size(), 4u);
    EXPECT_NE(errs[0].message.find("rule 'B' takes 1 argument(s), got 2"), std::string::npos);
    EXPECT_EQ(errs[0].loc.line, 1);
    EXPECT_EQ(errs[0].loc.column, 7);
    EXPECT_NE(errs[1].message.find("unknown identifier 'foo'"), std::string::npos);
    EXPECT_NE(errs[2].message.find("operation 'split' takes 1 to 3 argument(s), got 4"), std::string::npos);
    EXPECT_NE(errs[3].message.find("unknown function 'nosuch'"), std::string::npos);
}

TEST(Resolver, UnknownShapeAttributeIsAnErrorWithSuggestion) {
    // scope.sxx used to pass as a "scope." keyword and read as 0.
    auto errs = errors_of("Lot -->\n    s(scope.sxx, '1, '1) X.\n");
    ASSERT_EQ(errs.size(), 1u);
    EXPECT_EQ(errs[0].message, "unknown shape attribute 'scope.sxx'; did you mean 'scope.sx'?");
    EXPECT_EQ(errs[0].loc.line, 2);
    EXPECT_EQ(errs[0].loc.column, 7);
    // Wherever a value is read: conditions, attributes, keyword arguments.
    errs = errors_of("attr w = split.indx + 1\nLot --> case comp.totl > 1 : setupProjection(0, scope.sxx, 1, 1) X. else : Y.");
    ASSERT_EQ(errs.size(), 3u);
    EXPECT_EQ(errs[0].message, "unknown shape attribute 'comp.totl'; did you mean 'comp.total'?");
    EXPECT_EQ(errs[0].loc.line, 2);
    EXPECT_EQ(errs[0].loc.column, 14);
    EXPECT_EQ(errs[1].message, "unknown shape attribute 'scope.sxx'; did you mean 'scope.sx'?");
    EXPECT_EQ(errs[2].message, "unknown shape attribute 'split.indx'; did you mean 'split.index'?");
    EXPECT_EQ(errs[2].loc.line, 1);
    EXPECT_EQ(errs[2].loc.column, 10);
}

TEST(Resolver, KeywordNameIsNoValueWhereTheOperationTakesNone) {
    // 'height' is a keyword of some operations, not of extrude or t: with
    // `attr heigth` it is a typo, and used to extrude by 0 without a word.
    auto errs = errors_of("attr heigth = 3\nLot --> extrude(height) t(0, height + 1, 0) X.");
    ASSERT_EQ(errs.size(), 2u);
    EXPECT_EQ(errs[0].message, "unknown identifier 'height'; did you mean 'heigth'?");
    EXPECT_EQ(errs[0].loc.line, 2);
    EXPECT_EQ(errs[0].loc.column, 17);
    EXPECT_EQ(errs[1].message, "unknown identifier 'height'; did you mean 'heigth'?");
    EXPECT_EQ(errs[1].loc.column, 30);
    // And the other way round, as before.
    errs = errors_of("attr height = 3\nLot --> extrude(heigth) X.");
    ASSERT_EQ(errs.size(), 1u);
    EXPECT_EQ(errs[0].message, "unknown identifier 'heigth'; did you mean 'height'?");
    // An operation's own keywords are suggested; far-off names are not.
    errs = errors_of("Lot --> roofGable(byAngel, 30) X.\nB --> s(x, 1, 1) X.");
    ASSERT_EQ(errs.size(), 2u);
    EXPECT_EQ(errs[0].message, "unknown identifier 'byAngel'; did you mean 'byAngle'?");
    EXPECT_EQ(errs[1].message, "unknown identifier 'x'");
    errs = errors_of("Lot --> extrude(geometry.areaa) X.\nf = sqrtt(2)");
    ASSERT_EQ(errs.size(), 2u);
    EXPECT_EQ(errs[0].message, "unknown identifier 'geometry.areaa'; did you mean 'geometry.area'?");
    EXPECT_EQ(errs[1].message, "unknown function 'sqrtt'; did you mean 'sqrt'?");
}

TEST(Resolver, NamesCgaKnowsStillResolve) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("proclod_known_names_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::ofstream(dir / "sub.cga") << "attr height = 5\nLot --> extrude(height) X.\n";
    std::ofstream(dir / "main.cga") << R"(import st : "sub.cga"
attr h = st.height + 1
const tint = "#ff0000"
half(v) = v / 2 + pi - seedian * 0
Lot --> case initialShape.name == "" || initialShape.origin.px > 0 : Mass(h) else : Mass(2)
Mass(floors) -->
    extrude(world.up, half(floors) * 3 + scope.sy)
    alignScopeToGeometry(zUp, largest, longest)
    r(scopeCenter, 0, 90, 0) center(xz)
    comp(f) { front : Facade(split.index) | side : Wall | top : roofGable(byAngle, 30) Roof. }
Facade(i) --> split(x) { ~3 : Tile(comp.index + i) }*
Tile(k) --> offset(-0.2, inside) setupProjection(0, scope.xy, 1, 1)
    set(material.color.r, material.color.g) set(trim.vertical, false)
    i("w.obj", yUp, keepSizeAndPosition)
    Glass(pivot.px + geometry.area(top) + geometry.vMax + k)
Wall --> setback(2) { !street.front : alignScopeToGeometryBBox(zx) A. | remainder : color(tint) B. }
Glass(a) --> case inside(intra) : X. else : s('1, '1, a) Y.
)";
    Diagnostics d;
    auto p = load_program((dir / "main.cga").string(), d);
    ASSERT_TRUE(p);
    std::string all;
    for (const Diagnostic& x : d.all()) all += x.str() + "\n";
    EXPECT_FALSE(d.has_errors()) << all;
    fs::remove_all(dir);
}

TEST(Resolver, UndefinedRuleIsAWarningLeaf) {
    Diagnostics d;
    auto p = build_program(parse("A --> Glass", d), d);
    EXPECT_FALSE(d.has_errors());
    ASSERT_EQ(d.warning_count(), 1);
    EXPECT_NE(d.all()[0].message.find("undefined rule 'Glass'"), std::string::npos);
    EXPECT_EQ(p->files[0]->rules[0].body[0].res_kind, ast::CallKind::Leaf);
}

TEST(Resolver, StartRuleChoice) {
    Diagnostics d;
    auto p1 = build_program(parse("A --> X.\nLot --> Y.\n@StartRule\nS --> Z.", d), d);
    EXPECT_EQ(p1->rules[p1->start_rule("", d)].qname, "S");
    auto p2 = build_program(parse("A --> X.\nLot --> Y.", d), d);
    EXPECT_EQ(p2->rules[p2->start_rule("", d)].qname, "Lot");
    auto p3 = build_program(parse("A --> X.\nB --> Y.", d), d);
    EXPECT_EQ(p3->rules[p3->start_rule("", d)].qname, "A");
    EXPECT_EQ(p3->rules[p3->start_rule("B", d)].qname, "B");
    EXPECT_FALSE(d.has_errors());
    EXPECT_LT(p3->start_rule("Nope", d), 0);
    EXPECT_TRUE(d.has_errors());
}

TEST(Resolver, ImportsWithPrefixForwardingAndExtension) {
    namespace fs = std::filesystem;
    fs::path dir = fs::temp_directory_path() / "proclod_import_test";
    fs::create_directories(dir / "sub");
    std::ofstream(dir / "sub" / "structure.cga") << "attr height = 5\nattr color = \"#000000\"\nLot --> extrude(height) Facade\n";
    std::ofstream(dir / "main.cga") << "import st : \"sub/structure.cga\"(color)\nattr height = 10\nattr color = \"#ffffff\"\n"
                                       "Lot --> st.Lot\nst.Facade --> X.\n";
    Diagnostics d;
    auto p = load_program((dir / "main.cga").string(), d);
    ASSERT_TRUE(p);
    EXPECT_FALSE(d.has_errors()) << (d.all().empty() ? "" : d.all()[0].str());
    int inner_height = p->find_attr("st.height");
    int outer_height = p->find_attr("height");
    int inner_color = p->find_attr("st.color");
    ASSERT_GE(inner_height, 0);
    EXPECT_EQ(p->attrs[inner_height].forward, outer_height);  // forwarded
    EXPECT_EQ(p->attrs[inner_color].forward, -1);              // protected
    // The importer's st.Facade extends the imported file's Facade.
    int facade = p->find_rule("st.Facade", 0);
    ASSERT_GE(facade, 0);
    EXPECT_EQ(p->rules[facade].ns, 0);
    fs::remove_all(dir);
}

TEST(Resolver, MissingImportWarnsAndItsNamesEvaluateToZero) {
    Diagnostics d;
    auto p = build_program(parse_source("import x : \"nope.cga\"\nA --> extrude(x.height) x.Facade", "t.cga", d), d);
    EXPECT_FALSE(d.has_errors());
    auto all = d.all();
    ASSERT_EQ(all.size(), 3u);
    EXPECT_EQ(all[0].loc.line, 1);
    EXPECT_NE(all[0].message.find("not found"), std::string::npos);
    EXPECT_NE(all[1].message.find("'x.height' belongs to a missing import"), std::string::npos);
    EXPECT_NE(all[2].message.find("'x.Facade' belongs to a missing import"), std::string::npos);
    const ast::Expr& h = *p->files[0]->rules[0].body[0].args[0];
    EXPECT_EQ(h.res_kind, ast::RefKind::Missing);
    Diagnostics strict;
    strict.set_strict(true);
    build_program(parse_source("import x : \"nope.cga\"\nA --> X.", "t.cga", strict), strict);
    EXPECT_TRUE(strict.has_errors());
}

namespace {

/// A scratch folder of rule files, removed at the end.
struct ImportDir {
    std::filesystem::path dir;
    explicit ImportDir(const std::string& name) : dir(std::filesystem::temp_directory_path() / name) {
        std::filesystem::remove_all(dir);
        std::filesystem::create_directories(dir);
    }
    ~ImportDir() { std::filesystem::remove_all(dir); }
    std::string write(const std::string& name, const std::string& text) const {
        std::filesystem::create_directories((dir / name).parent_path());
        std::ofstream(dir / name) << text;
        return (dir / name).string();
    }
};

std::vector<Diagnostic> errors_in(const Diagnostics& d) {
    std::vector<Diagnostic> out;
    for (const Diagnostic& x : d.all())
        if (x.severity == Severity::Error) out.push_back(x);
    return out;
}

}  // namespace

TEST(Resolver, ImportFanOutIsReadAndResolvedOncePerFile) {
    // 40 files, each importing the next twice: 2^39 paths, 40 files.
    ImportDir t("proclod_import_fanout_" + std::to_string(::getpid()));
    constexpr int n = 40;
    for (int i = 0; i < n; ++i) {
        std::string text;
        const std::string next = std::to_string(i + 1);
        if (i + 1 < n) text += "import a : \"f" + next + ".cga\"\nimport b : \"f" + next + ".cga\"\n";
        text += "attr h" + std::to_string(i) + " = " + std::to_string(i) + "\n";
        text += "R" + std::to_string(i) + " --> extrude(1) " + (i + 1 < n ? "a.R" + next + " b.R" + next : "X.") + "\n";
        t.write("f" + std::to_string(i) + ".cga", text);
    }
    Diagnostics d;
    auto p = load_program((t.dir / "f0.cga").string(), d);
    ASSERT_TRUE(p);
    EXPECT_FALSE(d.has_errors()) << (d.all().empty() ? "" : d.all()[0].str());
    EXPECT_EQ(p->namespaces.size(), std::size_t(n));
    EXPECT_EQ(p->rules.size(), std::size_t(n));
    // Both spellings name the one rule and the one attribute.
    EXPECT_EQ(p->find_rule("b.R1", 0), p->find_rule("a.R1", 0));
    EXPECT_GE(p->find_rule("a.b.a.R3", 0), 0);
    EXPECT_EQ(p->find_rule("a.b.a.R3", 0), p->find_rule("b.a.b.R3", 0));
    EXPECT_EQ(p->find_attr("b.b.h2"), p->find_attr("a.a.h2"));
    const ast::Stmt& call_b = p->files[0]->rules[0].body[2];
    EXPECT_EQ(call_b.res_kind, ast::CallKind::Rule);
    EXPECT_EQ(call_b.res_index, p->find_rule("a.R1", 0));
}

TEST(Resolver, ImportsThatCanDifferKeepTheirOwnNamespaces) {
    // Overrides or an extension of one alias make the two imports differ.
    ImportDir t("proclod_import_differ_" + std::to_string(::getpid()));
    t.write("lib.cga", "attr height = 5\nLot --> extrude(height) Facade\nFacade --> X.\n");
    t.write("main.cga",
            "import a : \"lib.cga\"\nimport b : \"lib.cga\"(height = 9)\nimport c : \"lib.cga\"\nimport e : \"lib.cga\"\n"
            "e.Facade --> Y.\nLot --> a.Lot b.Lot c.Lot e.Lot\n");
    Diagnostics d;
    auto p = load_program((t.dir / "main.cga").string(), d);
    ASSERT_TRUE(p);
    EXPECT_FALSE(d.has_errors()) << (d.all().empty() ? "" : d.all()[0].str());
    EXPECT_EQ(p->namespaces.size(), 4u);  // main, a (c shares it), b, e
    EXPECT_EQ(p->find_attr("c.height"), p->find_attr("a.height"));
    EXPECT_NE(p->find_attr("b.height"), p->find_attr("a.height"));
    EXPECT_NE(p->find_rule("e.Facade", 0), p->find_rule("a.Facade", 0));
    EXPECT_EQ(p->rules[std::size_t(p->find_rule("e.Facade", 0))].ns, 0);
}

TEST(Resolver, DeepImportChainIsNoCycle) {
    // 40 files in a line: more than the old limit of 17, no error.
    ImportDir t("proclod_import_chain_" + std::to_string(::getpid()));
    for (int i = 0; i < 40; ++i)
        t.write("l" + std::to_string(i) + ".cga",
                (i + 1 < 40 ? "import n : \"l" + std::to_string(i + 1) + ".cga\"\n" : std::string()) + "L" +
                    std::to_string(i) + " --> X.\n");
    Diagnostics d;
    auto p = load_program((t.dir / "l0.cga").string(), d);
    ASSERT_TRUE(p);
    EXPECT_FALSE(d.has_errors()) << (d.all().empty() ? "" : d.all()[0].str());
    EXPECT_EQ(p->namespaces.size(), 40u);
    EXPECT_GE(p->find_rule(std::string("n.n.n.n.n.n.n.n.n.n.n.n.n.n.n.n.n.n.n.L19"), 0), 0);
    // Past the depth limit: an error that says it is the depth limit.
    ImportDir deep("proclod_import_deep_" + std::to_string(::getpid()));
    const int n = kMaxImportDepth + 2;
    for (int i = 0; i < n; ++i)
        deep.write("l" + std::to_string(i) + ".cga",
                   (i + 1 < n ? "import n : \"l" + std::to_string(i + 1) + ".cga\"\n" : std::string()) + "L --> X.\n");
    Diagnostics dd;
    load_program((deep.dir / "l0.cga").string(), dd);
    const auto errs = errors_in(dd);
    ASSERT_EQ(errs.size(), 1u);
    EXPECT_NE(errs[0].message.find("the import depth limit"), std::string::npos) << errs[0].message;
    EXPECT_EQ(errs[0].message.find("cyclic"), std::string::npos) << errs[0].message;
    EXPECT_NE(errs[0].loc.file->find("l" + std::to_string(kMaxImportDepth) + ".cga"), std::string::npos);
}

TEST(Resolver, CyclicImportNamesTheCycleAtTheImport) {
    ImportDir t("proclod_import_cycle_" + std::to_string(::getpid()));
    t.write("a.cga", "import b : \"sub/b.cga\"\nA --> b.B\n");
    t.write("sub/b.cga", "\nimport c : \"../c.cga\"\nB --> X.\n");
    t.write("c.cga", "// back to the start\n  import a : \"a.cga\"\nC --> X.\n");
    Diagnostics d;
    load_program((t.dir / "a.cga").string(), d);
    const auto errs = errors_in(d);
    ASSERT_EQ(errs.size(), 1u);
    EXPECT_EQ(errs[0].message, "cyclic import: a.cga -> sub/b.cga -> c.cga -> a.cga");
    EXPECT_NE(errs[0].loc.file->find("c.cga"), std::string::npos);
    EXPECT_EQ(errs[0].loc.line, 2);
    EXPECT_EQ(errs[0].loc.column, 3);
}

TEST(Resolver, DuplicateImportAliasIsAnErrorNamingBoth) {
    ImportDir t("proclod_import_dup_" + std::to_string(::getpid()));
    t.write("one.cga", "R --> X.\n");
    t.write("two.cga", "R --> Y.\n");
    t.write("main.cga", "import x : \"one.cga\"\nimport x : \"two.cga\"\nLot --> x.R\n");
    Diagnostics d;
    load_program((t.dir / "main.cga").string(), d);
    const auto errs = errors_in(d);
    ASSERT_EQ(errs.size(), 1u);
    EXPECT_EQ(errs[0].loc.line, 2);
    EXPECT_NE(errs[0].message.find("import alias 'x' is already used by the import of 'one.cga'"), std::string::npos)
        << errs[0].message;
    EXPECT_NE(errs[0].message.find("two.cga"), std::string::npos);
}

TEST(Resolver, ImportsAlongTooManyPathsAreAnError) {
    // Two files a layer, each importing both of the next layer: different
    // importers keep their own namespaces, 2^layers of them, so the count
    // is bounded with an error instead of growing without end.
    ImportDir t("proclod_import_lattice_" + std::to_string(::getpid()));
    constexpr int layers = 13;
    for (int i = 0; i < layers; ++i)
        for (const char* side : {"x", "y"}) {
            const std::string next = std::to_string(i + 1);
            std::string text = i + 1 < layers ? "import p : \"x" + next + ".cga\"\nimport q : \"y" + next + ".cga\"\n" : "";
            t.write(side + std::to_string(i) + ".cga", text + "attr h = 1\nR --> X.\n");
        }
    Diagnostics d;
    load_program((t.dir / "x0.cga").string(), d);
    const auto errs = errors_in(d);
    ASSERT_GE(errs.size(), 1u);
    EXPECT_NE(errs[0].message.find("more than 4096 imported namespaces"), std::string::npos) << errs[0].message;
}
