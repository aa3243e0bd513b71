// Lexer, parser and pretty-printer tests (the resolver's are tests/resolve/).
#include "grammar/lexer.hpp"
#include "grammar/parser.hpp"
#include "resolve/program.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

using namespace proclod;

namespace {

std::unique_ptr<ast::File> parse(const std::string& text, Diagnostics& d) { return parse_source(text, "t.cga", d); }

}  // namespace

TEST(Lexer, TokensAndPositions) {
    Diagnostics d;
    auto toks = grammar::tokenize("Lot --> extrude(10) Mass.\n  s('1, ~2, 0.5e1) # c\n", intern_path("x"), d);
    ASSERT_FALSE(d.has_errors());
    std::vector<grammar::Tok> kinds;
    for (auto& t : toks) kinds.push_back(t.kind);
    using grammar::Tok;
    std::vector<Tok> want = {Tok::Ident, Tok::Arrow, Tok::Ident, Tok::LParen, Tok::Number, Tok::RParen, Tok::Ident,
                             Tok::Dot, Tok::Ident, Tok::LParen, Tok::Quote, Tok::Number, Tok::Comma, Tok::Tilde,
                             Tok::Number, Tok::Comma, Tok::Number, Tok::RParen, Tok::End};
    EXPECT_EQ(kinds, want);
    EXPECT_EQ(toks[8].loc.line, 2);
    EXPECT_EQ(toks[8].loc.column, 3);
    EXPECT_DOUBLE_EQ(toks[16].number, 5.0);
}

TEST(Lexer, DottedNamesAndComments) {
    Diagnostics d;
    auto toks = grammar::tokenize("scope.sx /* a\nb */ // x\nalias.Rule", intern_path("x"), d);
    ASSERT_EQ(toks.size(), 3u);
    EXPECT_EQ(toks[0].text, "scope.sx");
    EXPECT_EQ(toks[1].text, "alias.Rule");
    EXPECT_EQ(toks[1].loc.line, 3);
}

TEST(Lexer, Latin1AndUtf8Columns) {
    // "é" in Latin-1 is one byte 0xE9; converted to UTF-8 it is two bytes but one column.
    std::string latin1 = "attr n = \"caf\xE9\" x";
    std::string utf8 = grammar::to_utf8(latin1);
    EXPECT_EQ(utf8, "attr n = \"caf\xC3\xA9\" x");
    Diagnostics d;
    auto toks = grammar::tokenize(utf8, intern_path("x"), d);
    EXPECT_EQ(toks[3].text, "caf\xC3\xA9");
    EXPECT_EQ(toks[4].loc.column, 17);
    EXPECT_EQ(grammar::to_utf8("\xEF\xBB\xBFok"), "ok");  // BOM dropped
}

TEST(Lexer, LoneCarriageReturnsEndLines) {
    // Old Mac files (CR only), Windows (CRLF) and Unix (LF): each break is one line.
    Diagnostics d;
    auto toks = grammar::tokenize("A\rB // c\rC\r\nD\nE", intern_path("x"), d);
    ASSERT_FALSE(d.has_errors());
    ASSERT_EQ(toks.size(), 6u);
    for (int i = 0; i < 5; ++i) {
        EXPECT_EQ(toks[std::size_t(i)].loc.line, i + 1) << toks[std::size_t(i)].text;
        EXPECT_EQ(toks[std::size_t(i)].loc.column, 1);
    }
    // A string does not run over a lone CR either.
    Diagnostics d2;
    grammar::tokenize("attr a = \"x\ry\"", intern_path("x"), d2);
    ASSERT_TRUE(d2.has_errors());
    EXPECT_NE(d2.all()[0].message.find("newline in string"), std::string::npos);
    // An error after CR-only lines is reported on its own line.
    Diagnostics d3;
    parse("Lot --> A\r\rA --> split(x) { 1 : B(\r", d3);
    ASSERT_TRUE(d3.has_errors());
    EXPECT_EQ(d3.all()[0].loc.line, 4);
}

TEST(Lexer, NulControlsAndStrayBytesAreErrorsShownEscaped) {
    Diagnostics d;
    parse(std::string("Lot --> A\0B\n", 12), d);
    ASSERT_EQ(d.error_count(), 1);
    EXPECT_EQ(d.all()[0].message, "unexpected character '\\x00'");
    EXPECT_EQ(d.all()[0].loc.column, 10);
    // U+0085 (a C1 control; byte 0x85 of a Latin-1 file) is no name character.
    Diagnostics c1;
    parse("Lot --> A\xC2\x85" "B\n", c1);
    ASSERT_EQ(c1.error_count(), 1);
    EXPECT_EQ(c1.all()[0].message, "unexpected character '\\u0085'");
    // A UTF-8 file (it has an "é") with a stray byte: an error where the byte is;
    // the other characters keep their meaning.
    Diagnostics u;
    auto f = parse("// caf\xC3\xA9\nLot --> Mass\xFF\n", u);
    ASSERT_EQ(u.error_count(), 1);
    EXPECT_EQ(u.all()[0].message, "invalid UTF-8 byte 0xFF (the file is UTF-8 elsewhere; save it as UTF-8)");
    EXPECT_EQ(u.all()[0].loc.line, 2);
    EXPECT_EQ(u.all()[0].loc.column, 13);
    // A Latin-1 file (no UTF-8 sequence at all) is still read as Latin-1.
    Diagnostics l;
    parse("attr n = \"caf\xE9\"\nLot --> X.\n", l);
    EXPECT_FALSE(l.has_errors());
}

TEST(Lexer, LongNamesAreCutInMessages) {
    // A 1 MB name: the message quotes its start and says how much is left out.
    Diagnostics d;
    const std::string name(1'000'000, 'N');
    build_program(parse("attr a = " + name + "\nLot --> extrude(a) X.\n", d), d);
    ASSERT_EQ(d.error_count(), 1);
    const std::string m = d.all()[0].message;
    EXPECT_LT(m.size(), 300u) << m.substr(0, 300);
    EXPECT_NE(m.find("'" + std::string(79, 'N') + "... (999921 more bytes)'"), std::string::npos) << m;
    // printable(): escapes, cuts runs and the whole.
    EXPECT_EQ(printable("a\tb\x01\xFF" "c"), "a\\tb\\x01\\xFFc");
    EXPECT_EQ(printable("x " + std::string(300, 'y') + " z"), "x " + std::string(80, 'y') + "... (220 more bytes) z");
    EXPECT_EQ(printable(std::string(150, 'p')), std::string(150, 'p'));  // a long path stays whole
    std::string words;
    for (int i = 0; i < 2000; ++i) words += "word ";
    EXPECT_LT(printable(words).size(), 2100u);
    EXPECT_NE(printable(words).find("more bytes not shown"), std::string::npos);
}

TEST(Lexer, NoBreakSpacesAndByteOrderMarksInsideAreSpace) {
    // U+00A0 (pasted from a web page) and U+FEFF (files joined after their
    // BOM) are space, one column each, and never part of a name.
    Diagnostics d;
    auto toks = grammar::tokenize("\n\xEF\xBB\xBF" "Lot\xC2\xA0-->\xC2\xA0" "A\xEF\xBB\xBF.\xC2\xA0" "B.C\xEF\xBB\xBF",
                                  intern_path("x"), d);
    ASSERT_FALSE(d.has_errors());
    ASSERT_EQ(toks.size(), 6u);
    EXPECT_EQ(toks[0].text, "Lot");
    EXPECT_EQ(toks[0].loc.column, 2);
    EXPECT_EQ(toks[1].kind, grammar::Tok::Arrow);
    EXPECT_EQ(toks[2].text, "A");
    EXPECT_EQ(toks[2].loc.column, 10);
    EXPECT_EQ(toks[3].kind, grammar::Tok::Dot);
    EXPECT_EQ(toks[4].text, "B.C");
    EXPECT_EQ(toks[5].kind, grammar::Tok::End);
    // The text prints without the marks and parses back to the same rules.
    auto f = parse("\n\xEF\xBB\xBF" "aX --> e", d);
    ASSERT_FALSE(d.has_errors());
    const std::string printed = print_file(*f);
    EXPECT_EQ(printed.find("\xEF\xBB\xBF"), std::string::npos) << printed;
    auto again = parse(printed, d);
    EXPECT_TRUE(same_ast(*f, *again)) << printed;
}

TEST(Lexer, ErrorsHavePositions) {
    Diagnostics d;
    grammar::tokenize("a\n  $ \"open", intern_path("f.cga"), d);
    auto all = d.all();
    ASSERT_EQ(all.size(), 2u);
    EXPECT_EQ(all[0].str(), "f.cga:2:3: error: unexpected character '$'");
    EXPECT_EQ(all[1].loc.line, 2);
    EXPECT_EQ(all[1].loc.column, 5);
}

TEST(Parser, RulesAttrsFunctions) {
    Diagnostics d;
    auto f = parse(R"(
version "2023.0"
@Range(min=1, max=10)
attr height = 10
const k = 2 * 3
half(x) = x / 2
@StartRule
Lot --> extrude(height) Mass
Mass(a, b) --> case a > 1 : X. case b : Y else : NIL
Pick --> 30% : A 20% : B else : C
)", d);
    ASSERT_FALSE(d.has_errors());
    EXPECT_EQ(f->version, "2023.0");
    ASSERT_EQ(f->attrs.size(), 2u);
    EXPECT_TRUE(f->attrs[1].is_const);
    EXPECT_EQ(f->attrs[0].annotations[0].raw, "min=1, max=10");
    ASSERT_EQ(f->functions.size(), 1u);
    ASSERT_EQ(f->rules.size(), 3u);
    EXPECT_EQ(f->rules[0].annotations[0].name, "StartRule");
    EXPECT_EQ(f->rules[1].params.size(), 2u);
    ASSERT_EQ(f->rules[1].body.size(), 1u);
    EXPECT_EQ(f->rules[1].body[0].kind, ast::StmtKind::Case);
    EXPECT_EQ(f->rules[1].body[0].branches.size(), 3u);
    EXPECT_EQ(f->rules[2].body[0].kind, ast::StmtKind::Stochastic);
    EXPECT_EQ(f->rules[2].body[0].branches.size(), 3u);
}

TEST(Parser, RaggedTwoDimensionalArraysAreErrors) {
    // Found by fuzz_cga_roundtrip: [1, 2; 3] has rows of 2 and 1, which the
    // AST (elements + row count) cannot hold, so it printed as [1; 2; 3].
    Diagnostics d;
    parse("attr m = [1, 2; 3, 4]\n", d);
    EXPECT_EQ(d.error_count(), 0);
    Diagnostics bad;
    parse("attr m = [1, 2; 3]\n", bad);
    ASSERT_EQ(bad.error_count(), 1);
    EXPECT_EQ(bad.all()[0].loc.str(), "t.cga:1:17");  // the short row's last element
    EXPECT_NE(bad.all()[0].message.find("rows of a 2D array must all have the same length (the first has 2)"),
              std::string::npos)
        << bad.all()[0].message;
    Diagnostics bad2;
    parse("attr m = [1; 2, 3; 4]\n", bad2);
    ASSERT_EQ(bad2.error_count(), 1);
    EXPECT_EQ(bad2.all()[0].loc.str(), "t.cga:1:17");
}

TEST(Parser, SplitBlocksAndRepeats) {
    Diagnostics d;
    auto f = parse("F --> split(y) { 4 : G | { ~3 : A | '0.5 : B }* | 0.5 : T }*", d);
    ASSERT_FALSE(d.has_errors());
    const ast::Stmt& s = f->rules[0].body[0];
    EXPECT_TRUE(s.has_block);
    EXPECT_TRUE(s.repeat);
    ASSERT_EQ(s.parts.size(), 3u);
    EXPECT_TRUE(s.parts[1].group);
    EXPECT_TRUE(s.parts[1].group_repeat);
    ASSERT_EQ(s.parts[1].parts.size(), 2u);
    EXPECT_EQ(s.parts[1].parts[0].key->kind, ast::ExprKind::Floating);
    EXPECT_EQ(s.parts[1].parts[1].key->kind, ast::ExprKind::Relative);
}

TEST(Parser, NestedCaseTakesItsOwnElse) {
    Diagnostics d;
    auto f = parse("R --> case a : case b : X. else : Y. else : Z.\nattr a = true\nattr b = false", d);
    ASSERT_FALSE(d.has_errors());
    const ast::Stmt& outer = f->rules[0].body[0];
    ASSERT_EQ(outer.branches.size(), 2u);
    EXPECT_EQ(outer.branches[0].seq[0].kind, ast::StmtKind::Case);
    EXPECT_EQ(outer.branches[1].seq[0].name, "Z");
}

TEST(Parser, Precedence) {
    Diagnostics d;
    auto f = parse("f = 1 + 2 * 3 - 4 / 2 == 5 || !x && y < 2", d);
    ASSERT_FALSE(d.has_errors());
    EXPECT_EQ(print_expr(*f->functions[0].body), "1 + 2 * 3 - 4 / 2 == 5 || !x && y < 2");
    const ast::Expr& e = *f->functions[0].body;
    EXPECT_EQ(e.binary_op, ast::BinaryOp::Or);
    EXPECT_EQ(e.kids[0]->binary_op, ast::BinaryOp::Eq);
    EXPECT_EQ(e.kids[0]->kids[0]->binary_op, ast::BinaryOp::Sub);
}

TEST(Parser, SeveralErrorsReportedWithPositions) {
    Diagnostics d;
    auto f = parse("A --> split(x) { 1 : B \nC --> extrude(\nD --> X\nE = ", d);
    std::vector<Diagnostic> all;  // the errors, without their notes
    for (const Diagnostic& x : d.all())
        if (x.severity == Severity::Error) all.push_back(x);
    ASSERT_GE(all.size(), 3u);
    EXPECT_EQ(all[0].loc.line, 2);
    EXPECT_NE(all[0].message.find("'}'"), std::string::npos);
    EXPECT_EQ(all[1].loc.line, 3);
    // The rule after the errors is still parsed.
    bool has_d = false;
    for (auto& r : f->rules) has_d |= r.name == "D";
    EXPECT_TRUE(has_d);
}

TEST(Parser, UnclosedArgumentListIsNotTakenForADeclaration) {
    // The look-ahead for '-->' after `extrude(` must not make the operation a rule declaration.
    Diagnostics d;
    auto f = parse("Lot --> extrude((height + 2) Mass\nMass --> X\nattr height = 10", d);
    std::vector<Diagnostic> all = d.all();
    ASSERT_EQ(all.size(), 2u);
    EXPECT_EQ(all[0].severity, Severity::Error);
    EXPECT_EQ(all[0].message, "expected ',' or ')' in the argument list, found 'Mass'");
    EXPECT_EQ(all[0].loc.line, 1);
    EXPECT_EQ(all[0].loc.column, 30);
    EXPECT_EQ(all[1].severity, Severity::Note);
    EXPECT_EQ(all[1].message, "to match this '('");
    EXPECT_EQ(all[1].loc.column, 16);
    // Recovery resumes at the next line's rule.
    ASSERT_EQ(f->rules.size(), 1u);
    EXPECT_EQ(f->rules[0].name, "Mass");
    EXPECT_EQ(f->attrs.size(), 1u);

    Diagnostics d2;
    parse("Lot --> extrude(height\nMass --> X", d2);
    ASSERT_FALSE(d2.all().empty());
    EXPECT_EQ(d2.all()[0].message, "expected ',' or ')' in the argument list, found 'Mass'");
    EXPECT_EQ(d2.all()[0].loc.line, 2);

    // A line beginning `Name(... -->` is still a rule with an unclosed parameter list.
    Diagnostics d3;
    parse("Lot --> A\nFoo(a, b --> X", d3);
    ASSERT_FALSE(d3.all().empty());
    EXPECT_EQ(d3.all()[0].message, "expected ',' or ')' in the parameter list, found '-->'");
    EXPECT_EQ(d3.all()[0].loc.line, 2);
}

TEST(Parser, NestingLimit) {
    const auto first_error = [](const std::string& text) {
        Diagnostics d;
        parse(text, d);
        for (const Diagnostic& x : d.all())
            if (x.severity == Severity::Error) return x;
        return Diagnostic{Severity::Note, {}, "no error"};
    };
    const int n = 40000;
    const std::string deep[] = {
        "Lot --> " + std::string(n, '[') + "X" + std::string(n, ']'),
        "attr a = " + std::string(n, '(') + "1" + std::string(n, ')'),
        "attr a = " + std::string(n, '-') + "1",
        "attr a = " + std::string(n, '[') + "1" + std::string(n, ']'),
    };
    for (const std::string& text : deep) {
        const Diagnostic e = first_error(text);
        EXPECT_NE(e.message.find("nested too deeply"), std::string::npos) << e.message;
        EXPECT_EQ(e.loc.line, 1);
    }
    std::string cases = "attr a = ", blocks = "Lot --> split(x) ", sum = "attr a = 1";
    for (int i = 0; i < n; ++i) {
        cases += "case true : ";
        blocks += "{ 1 : split(x) ";
    }
    for (int i = 0; i < 100000; ++i) sum += " + 1";
    EXPECT_NE(first_error(cases + "1").message.find("nested too deeply"), std::string::npos);
    EXPECT_NE(first_error(blocks + "X").message.find("nested too deeply"), std::string::npos);
    // A long operator chain is a deep tree too (built by a loop, not by recursion).
    EXPECT_NE(first_error(sum).message.find("expression nested too deeply"), std::string::npos);
    // Within the limits: 200 levels, a 1000-term sum.
    std::string ok = "attr a = " + std::string(200, '(') + "1";
    for (int i = 0; i < 1000; ++i) ok += " + 1";
    ok += std::string(200, ')') + "\nLot --> " + std::string(200, '[') + "X" + std::string(200, ']');
    EXPECT_EQ(first_error(ok).message, "no error");
}

TEST(Parser, UserSizedExpressionsAreErrorsWithTheirPlace) {
    // 30,000 '||' terms and 100,000 parentheses (the sizes that overflowed
    // the stack in other languages): errors at file:line:col, no recursion
    // as deep as the input.
    Diagnostics d;
    std::string terms = "attr a = true";
    for (int i = 1; i < 30000; ++i) terms += " || true";
    parse(terms, d);
    ASSERT_GE(d.error_count(), 1);
    EXPECT_NE(d.all()[0].message.find("expression nested too deeply (more than 1024 levels"), std::string::npos)
        << d.all()[0].message;
    EXPECT_EQ(d.all()[0].loc.line, 1);
    EXPECT_EQ(d.all()[0].loc.column, 14 + 8 * 1023 + 1);
    Diagnostics d2;
    parse("attr a = " + std::string(100000, '(') + "1" + std::string(100000, ')'), d2);
    ASSERT_GE(d2.error_count(), 1);
    EXPECT_NE(d2.all()[0].message.find("nested too deeply (more than 256 levels"), std::string::npos);
    EXPECT_EQ(d2.all()[0].loc.column, 10 + 256);
}

TEST(Printer, RoundTripSameAst) {
    const char* src = R"(
version "2023.0"
import st : "structure.cga"(height, color = "#ff0000")
attr h = case rand(0, 1) > 0.5 : 10 else : 20
const colors = ["#ff0000", "#00ff00"]
f(x, y) = (x + y) * -x % 3
@StartRule
Lot --> extrude(world.up, h) comp(f) { front : Facade | side = Side | top : Roof. }
Facade --> split(y, noAdjust) { 4 : G | { ~3 : Floor(split.index) }* | 0.5 : T. }*
Floor(i) --> case i == 0 : [ t(0, '1, 0) i("a.obj") ] X. else : 50% : NIL else : Y
G --> s('1, '0.5, 0.2) color(colors[1]) r(scopeCenter, 0, 90, 0)
)";
    Diagnostics d;
    auto f = parse(src, d);
    ASSERT_FALSE(d.has_errors());
    std::string printed = print_file(*f);
    Diagnostics d2;
    auto g = parse_source(printed, "printed.cga", d2);
    ASSERT_FALSE(d2.has_errors()) << printed;
    EXPECT_TRUE(same_ast(*f, *g)) << printed;
    EXPECT_EQ(print_file(*g), printed);
}

namespace {

/// parse(print(parse(src))) is parse(src), and printing is then a fixed point.
void expect_round_trip(const std::string& src) {
    Diagnostics d;
    auto f = parse(src, d);
    ASSERT_FALSE(d.has_errors()) << src;
    const std::string printed = print_file(*f);
    Diagnostics d2;
    auto g = parse_source(printed, "printed.cga", d2);
    ASSERT_FALSE(d2.has_errors()) << src << "\nprinted as:\n" << printed;
    EXPECT_TRUE(same_ast(*f, *g)) << src << "\nprinted as:\n" << printed;
    EXPECT_EQ(print_file(*g), printed) << src;
}

}  // namespace

TEST(Printer, RoundTripIndexedPrefixOperators) {
    // (-b)[1] is not -(b[1]): the parentheses stay (fuzz/crashes/fuzz_cga_roundtrip-index-of-unary).
    expect_round_trip("attr a = (-b)[1]\nattr b = [1, 2]");
    expect_round_trip("attr a = (!b)[0] + (-c[1])[0]\nattr b = [true]\nattr c = [[1]]");
    expect_round_trip("Lot --> s(('1)[0], (~2)[0], 1) X.");
    expect_round_trip("attr a = -b[1] - -b[0]\nattr b = [1, 2]");
    Diagnostics d;
    auto f = parse("attr a = (-b)[1]", d);
    ASSERT_FALSE(d.has_errors());
    EXPECT_EQ(print_expr(*f->attrs[0].value), "(-b)[1]");
}

TEST(Printer, RoundTripChainsInsideChains) {
    // A stochastic chain without else inside a case keeps its parentheses
    // (fuzz/crashes/fuzz_cga_roundtrip-stochastic-without-else-in-case).
    expect_round_trip("attr a = case x : (50% : 1) else : 2\nattr x = true");
    expect_round_trip("attr a = 50% : (30% : 1) 20% : 3");
    expect_round_trip("attr a = 50% : (30% : 1 else : 2) else : (case x : 3 else : 4)\nattr x = true");
    expect_round_trip("attr a = case x : 1 else : 50% : 2 else : case x : 3 else : 4\nattr x = true");
    // Chains where the parser reads an expression: conditions, arrays, indexes, split sizes.
    expect_round_trip("attr a = case (case x : true else : false) : 1 else : 2\nattr x = true");
    expect_round_trip("attr a = [(case x : 1 else : 2), (50% : 3 else : 4)][(50% : 0 else : 1)]\nattr x = true");
    expect_round_trip("Lot --> split(x) { (case x : 1 else : 2) : A | (50% : 1) : B }\nattr x = true");
    // Stochastic rules inside case branches (statements).
    expect_round_trip("Lot --> case x : 50% : A else : B else : C\nattr x = true");
    expect_round_trip("Lot --> case x : 50% : A 20% : B case !x : C else : 30% : D else : E\nattr x = true");
    expect_round_trip("Lot --> case (50% : x else : !x) : A else : B\nattr x = true");
    expect_round_trip("Lot --> 50% : case x : A else : B 20% : [ 10% : C ] D else : E\nattr x = true");
}

TEST(Printer, SameAstDetectsDifferences) {
    Diagnostics d;
    auto a = parse("A --> s(1, 2, 3) B", d);
    auto b = parse("A --> s(1, 2, 4) B", d);
    auto c = parse("A --> s(1, 2, 3) C", d);
    EXPECT_FALSE(same_ast(*a, *b));
    EXPECT_FALSE(same_ast(*a, *c));
    EXPECT_TRUE(same_ast(*a, *a));
}

TEST(Printer, EveryOperatorRoundTripsAndSameAstTellsThemApart) {
    // Every binary operator, its element-wise form, the slice of an index
    // and the three prefix operators.
    expect_round_trip(
        "f(a, b) = [a || b, a && b, a == b, a != b, a < b, a > b, a <= b, a >= b, a + b, a - b, a * b, a / b, "
        "a % b]\n"
        "g(a, b) = [a .|| b, a .&& b, a .== b, a .!= b, a .< b, a .> b, a .<= b, a .>= b, a .+ b, a .- b, a .* b, "
        "a ./ b, a .% b]\n"
        "h(a) = [a[0:2], -a[0], +a[1], !a[2], -(-a[0]), (a[0] + a[1]) * a[2]]");
    Diagnostics d;
    auto plus = parse("f(a, b) = a + b", d);
    auto minus = parse("f(a, b) = a - b", d);
    auto each = parse("f(a, b) = a .+ b", d);
    auto neg = parse("f(a) = -a", d);
    auto pos = parse("f(a) = +a", d);
    auto slice = parse("f(a) = a[0:1]", d);
    auto pair = parse("f(a) = a[0]", d);
    ASSERT_FALSE(d.has_errors());
    EXPECT_FALSE(same_ast(*plus, *minus));
    EXPECT_FALSE(same_ast(*plus, *each));
    EXPECT_FALSE(same_ast(*neg, *pos));
    EXPECT_FALSE(same_ast(*slice, *pair));
    EXPECT_TRUE(same_ast(*each, *each));
    const ast::Expr& e = *each->functions[0].body;
    EXPECT_EQ(e.kind, ast::ExprKind::Binary);
    EXPECT_EQ(e.binary_op, ast::BinaryOp::Add);
    EXPECT_TRUE(e.elementwise);
    EXPECT_EQ(neg->functions[0].body->unary_op, ast::UnaryOp::Neg);
    EXPECT_EQ(slice->functions[0].body->kids[1]->binary_op, ast::BinaryOp::Slice);
}
