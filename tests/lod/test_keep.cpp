// Keep expression language (compile errors, semantics, laziness) and LoD
// criteria, on hand-computed cases.
#include "lod/keep.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

using namespace proclod;

namespace {

constexpr double kPi = std::numbers::pi;
const double kTan30 = std::tan(kPi / 6.0);

Camera camera_at(vec3 position, vec3 look_at, int width = 1920, int height = 1080) {
    Camera c;
    c.position = position;
    c.look_at = look_at;
    c.fov_y = 60.0;
    c.width = width;
    c.height = height;
    return c;
}

LodProduct product(vec3 center, vec3 half) {
    LodProduct p;
    p.center = center;
    p.half_size = half;
    return p;
}

KeepSymbols focus_symbols() {
    KeepSymbols s;
    s.focus = {"door", "ground_windows"};
    return s;
}

struct Compiled {
    std::optional<KeepProgram> prog;
    std::vector<Diagnostic> diags;
};

Compiled compile(std::string_view text, const KeepSymbols& sym = focus_symbols()) {
    Diagnostics d;
    auto prog = compile_keep(text, sym, {}, d);
    return {std::move(prog), d.all()};
}

/// Compiles (expecting success without errors) and evaluates once.
double eval_text(std::string_view text, const LodProduct& p = {}, const Camera* cam = nullptr,
                 std::span<const FocusIndex> focus = {}, const KeepSymbols& sym = focus_symbols()) {
    Compiled c = compile(text, sym);
    for (const Diagnostic& d : c.diags) ADD_FAILURE() << text << ": " << d.str();
    if (!c.prog) return std::nan("");
    return c.prog->eval(p, KeepEnv(cam, focus));
}

const Diagnostic* first_of(const Compiled& c, Severity s) {
    for (const Diagnostic& d : c.diags)
        if (d.severity == s) return &d;
    return nullptr;
}

void expect_error(std::string_view text, int line, int column, std::string_view message,
                  const KeepSymbols& sym = focus_symbols()) {
    SCOPED_TRACE(std::string(text.substr(0, 80)));
    Compiled c = compile(text, sym);
    EXPECT_FALSE(c.prog.has_value());
    const Diagnostic* e = first_of(c, Severity::Error);
    ASSERT_NE(e, nullptr);
    EXPECT_EQ(e->loc.line, line);
    EXPECT_EQ(e->loc.column, column);
    EXPECT_EQ(e->message, message);
}

void expect_warning(std::string_view text, int line, int column, std::string_view message,
                    const KeepSymbols& sym = focus_symbols()) {
    SCOPED_TRACE(std::string(text));
    Compiled c = compile(text, sym);
    EXPECT_TRUE(c.prog.has_value());
    const Diagnostic* w = first_of(c, Severity::Warning);
    ASSERT_NE(w, nullptr);
    EXPECT_EQ(w->loc.line, line);
    EXPECT_EQ(w->loc.column, column);
    EXPECT_EQ(w->message, message);
}

}  // namespace

// ---------------------------------------------------------------------------
// Language

TEST(Keep, ArithmeticAndPrecedence) {
    const std::pair<const char*, double> cases[] = {
        {"1 + 2 * 3", 7.0},        {"(1 + 2) * 3", 9.0},      {"10 - 4 - 3", 3.0},
        {"2 * 3 % 4", 2.0},        {"-2 * 3 + 10", 4.0},      {"7 / 2", 3.5},
        {"--4", 4.0},              {"+3", 3.0},               {"1.5e1 + .5", 15.5},
        {"1 + 2 < 4", 1.0},        {"2 * 3 >= 7", 0.0},       {"3 == 3", 1.0},
        {"3 != 3", 0.0},           {"2 <= 2", 1.0},           {"2 > 1", 1.0},
        {"1 or 0 and 0", 1.0},     {"not 0 and 0", 0.0},      {"not 1 < 2", 0.0},
        {"true + true", 2.0},      {"false or 3", 1.0},       {"5 # comment\n + 1 // more", 6.0},
    };
    for (const auto& [text, want] : cases) EXPECT_DOUBLE_EQ(eval_text(text), want) << text;
}

TEST(Keep, ConstantsFoldToNoCode) {
    Compiled c = compile("let a = 2; min(a * 10, 50) + if(a > 1, 3, 4)");
    ASSERT_TRUE(c.prog);
    EXPECT_EQ(c.prog->size(), 0u);
    EXPECT_DOUBLE_EQ(c.prog->eval({}, KeepEnv()), 23.0);
    EXPECT_FALSE(c.prog->uses_camera());
}

TEST(Keep, LetBindings) {
    const LodProduct p = product({1.0, 2.0, 3.0}, {0.5, 1.0, 2.0});
    EXPECT_DOUBLE_EQ(eval_text("let a = 2;\nlet b = a * 3;\na + b", p), 8.0);
    EXPECT_DOUBLE_EQ(eval_text("let a = 2; a + 1;", p), 3.0);
    EXPECT_DOUBLE_EQ(eval_text("let c = prod.center; c.y * 10", p), 20.0);
    // Used twice: evaluated once into a slot, read twice.
    EXPECT_DOUBLE_EQ(eval_text("let r = prod.size.z; r * r + r", p), 20.0);
    {  // a binding may name a focus
        LodProduct q = p;
        q.focus_mask = 2;
        EXPECT_DOUBLE_EQ(eval_text("let f = ground_windows; Semantic_LoD(f, prod, 70)", q), 70.0);
    }
}

TEST(Keep, IfEvaluatesOnlyTheTakenBranch) {
    const Camera cam = camera_at({0, 0, 0}, {0, 0, -1});
    const LodProduct small = product({0, 0, -10}, {1, 0, 0});
    const LodProduct big = product({0, 0, -100}, {6, 8, 0});  // radius 10
    const KeepEnv env(&cam);
    for (const char* text : {"if(prod.radius > 5, ScreenSize_LoD(camera, prod, 300, 4), 7)",
                             "let s = ScreenSize_LoD(camera, prod, 300, 4);\nif(prod.radius > 5, s, 7)"}) {
        SCOPED_TRACE(text);
        Compiled c = compile(text);
        ASSERT_TRUE(c.prog);
        EXPECT_DOUBLE_EQ(c.prog->eval(small, env), 7.0);
        // big: 2 * 10 * focal / 100 px, focal = 1080 / (2 tan 30°)
        const double px = 20.0 * (1080.0 / (2.0 * kTan30)) / 100.0;
        EXPECT_NEAR(c.prog->eval(big, env), 100.0 * (px - 4.0) / 296.0, 1e-9);
        // The criterion (and its result move) is skipped for the small product.
        EXPECT_LT(c.prog->steps(small, env), c.prog->steps(big, env));
    }
    // and/or short-circuit the same way.
    Compiled c = compile("prod.radius > 5 and Distance_LoD(camera, prod, 1, 2) < 50");
    ASSERT_TRUE(c.prog);
    EXPECT_LT(c.prog->steps(small, env), c.prog->steps(big, env));
    EXPECT_DOUBLE_EQ(c.prog->eval(small, env), 0.0);
    EXPECT_DOUBLE_EQ(c.prog->eval(big, env), 1.0);
}

TEST(Keep, MinMaxAvgClampLerpAndMath) {
    // Each case twice: folded from constants, and computed from prod.radius = 5.
    const LodProduct p = product({0, 0, 0}, {3, 4, 0});
    const std::tuple<const char*, const char*, double> cases[] = {
        {"min(5, 3, 9)", "min(prod.radius, 3, 9)", 3.0},
        {"max(5, 3, 9)", "max(prod.radius, 3, 9)", 9.0},
        {"avg(10, 20, 60)", "avg(prod.radius * 2, 20, 60)", 30.0},
        {"avg(7)", "avg(prod.radius + 2)", 7.0},
        {"clamp(150, 0, 90)", "clamp(prod.radius * 30, 0, 90)", 90.0},
        {"clamp(-5, 2, 90)", "clamp(-prod.radius, 2, 90)", 2.0},
        {"lerp(10, 20, 0.25)", "lerp(10, 20, prod.radius / 20)", 12.5},
        {"abs(-5) + floor(2.5) + ceil(5 / 3) + sqrt(25)",
         "abs(-prod.radius) + floor(prod.radius / 2) + ceil(prod.radius / 3) + sqrt(prod.radius * 5)", 14.0},
        {"if(0, 1, 2) * 10", "if(prod.radius < 1, 1, 2) * 10", 20.0},
    };
    for (const auto& [folded, computed, want] : cases) {
        EXPECT_DOUBLE_EQ(eval_text(folded, p), want) << folded;
        EXPECT_DOUBLE_EQ(eval_text(computed, p), want) << computed;
        Compiled c = compile(computed);
        ASSERT_TRUE(c.prog);
        EXPECT_GT(c.prog->size(), 0u) << computed;
    }
}

TEST(Keep, ProductQueries) {
    LodProduct p = product({1.0, 2.0, 3.0}, {0.5, 1.0, 2.0});
    const std::uint32_t tags[] = {0, 1};  // Lot, Window
    p.tags = tags;
    p.focus_mask = 1;  // door
    KeepSymbols sym = focus_symbols();
    sym.known_tags = {"Lot", "Window", "Door"};
    const Camera cam = camera_at({1.0, 2.0, 13.0}, {1.0, 2.0, 3.0});
    EXPECT_DOUBLE_EQ(eval_text("prod.center.x + prod.center.y * 10 + prod.center.z * 20", p, &cam, {}, sym), 81.0);
    EXPECT_DOUBLE_EQ(eval_text("prod.size.x + prod.size.y * 10 + prod.size.z * 10", p, &cam, {}, sym), 61.0);
    EXPECT_DOUBLE_EQ(eval_text("prod.radius * prod.radius", p, &cam, {}, sym), 0.25 + 1.0 + 4.0);
    EXPECT_DOUBLE_EQ(eval_text("prod.has(\"Window\")", p, &cam, {}, sym), 1.0);
    EXPECT_DOUBLE_EQ(eval_text("prod.has('Door')", p, &cam, {}, sym), 0.0);
    EXPECT_DOUBLE_EQ(eval_text("prod.has(\"door\") * 2 + prod.has(\"ground_windows\")", p, &cam, {}, sym), 2.0);
    EXPECT_DOUBLE_EQ(eval_text("prod.distance(camera)", p, &cam, {}, sym), 10.0);
    EXPECT_DOUBLE_EQ(eval_text("camera.position.z", p, &cam, {}, sym), 13.0);
    // Ids from the tag_id callback rather than list positions.
    KeepSymbols by_id;
    by_id.tag_id = [](std::string_view t) { return t == "Window" ? 1 : -1; };
    EXPECT_DOUBLE_EQ(eval_text("prod.has(\"Window\") + prod.has(\"Roof\")", p, &cam, {}, by_id), 1.0);
}

TEST(Keep, NamedAndPositionalParameters) {
    const Camera cam = camera_at({0, 0, 0}, {0, 0, -1});
    const LodProduct p = product({0, 0, -10}, {1, 1, 1});
    for (const char* text : {"Distance_LoD(camera, prod, 5, 15)",
                             "Distance_LoD(camera, prod, max_dist = 15, min_dist = 5)",
                             "Distance_LoD(prod = prod, camera = camera, min_dist = 5, max_dist = 15)",
                             "Distance_LoD(camera, prod, 5, max_dist = 15)"})
        EXPECT_DOUBLE_EQ(eval_text(text, p, &cam), 50.0) << text;
    LodProduct door = p;
    door.focus_mask = 1;
    EXPECT_DOUBLE_EQ(eval_text("Semantic_LoD(door, prod)", door), 100.0);  // keep_max defaults to 100
    EXPECT_DOUBLE_EQ(eval_text("Semantic_LoD(door, prod, keep_max = 40)", door), 40.0);
    EXPECT_DOUBLE_EQ(eval_text("Semantic_LoD(prod = prod, focus = door)", p), 0.0);
}

TEST(Keep, ResultIsClampedAndNegativeMeansCulled) {
    EXPECT_DOUBLE_EQ(eval_text("250"), 100.0);
    EXPECT_DOUBLE_EQ(eval_text("-5"), -1.0);
    EXPECT_DOUBLE_EQ(eval_text("-0.5"), -0.5);
    EXPECT_DOUBLE_EQ(eval_text("sqrt(-1)"), 100.0);  // NaN never hides geometry
    const double zero = eval_text("0 * -1");
    EXPECT_EQ(zero, 0.0);
    EXPECT_FALSE(std::signbit(zero));
    // Computed at run time too.
    const LodProduct p = product({0, 0, 0}, {3, 4, 0});
    EXPECT_DOUBLE_EQ(eval_text("prod.radius * 100", p), 100.0);
    EXPECT_DOUBLE_EQ(eval_text("-prod.radius", p), -1.0);
    EXPECT_DOUBLE_EQ(eval_text("sqrt(-prod.radius)", p), 100.0);
    EXPECT_DOUBLE_EQ(eval_text("if(prod.has(\"x\"), 50, -1)", p), -1.0);
}

TEST(Keep, CompileErrorsNameLineAndColumn) {
    expect_error("let a = 1;\nScreenSiz_LoD(camera, prod, 300, 4) + a", 2, 1,
                 "unknown criterion 'ScreenSiz_LoD'; did you mean 'ScreenSize_LoD'?");
    expect_error("mx(1, 2)", 1, 1, "unknown function 'mx'; did you mean 'max'?");
    expect_error("SemanticDist_LoD(dor, prod, near = 2, far = 25)", 1, 18, "unknown focus 'dor'; did you mean 'door'?");
    expect_error("Semantic_LoD(door, prod)", 1, 14, "unknown focus 'door' (no focus is defined)", KeepSymbols{});
    expect_error("Distance_LoD(camera, prod, min_dist = 5)", 1, 1,
                 "Distance_LoD: missing parameter 'max_dist' (parameters: camera, prod, min_dist, max_dist)");
    expect_error("Distance_LoD(camera, prod, min_dist = 5, min_dist = 6)", 1, 42,
                 "Distance_LoD: parameter 'min_dist' is given twice");
    expect_error("Distance_LoD(camera, prod, min_dist = 5, maxdist = 9)", 1, 42,
                 "Distance_LoD has no parameter 'maxdist'; did you mean 'max_dist'? "
                 "(parameters: camera, prod, min_dist, max_dist)");
    expect_error("Distance_LoD(camera, prod, min_dist = 5, 9)", 1, 42,
                 "Distance_LoD: positional argument after named ones");
    expect_error("Frustum_LoD(camera, prod, 3)", 1, 27,
                 "Frustum_LoD takes 2 arguments, got 3 (parameters: camera, prod)");
    expect_error("Semantic_LoD(door)", 1, 1,
                 "Semantic_LoD: missing parameter 'prod' (parameters: focus, prod, keep_max = 100)");
    expect_error("Distance_LoD(prod, camera, 1, 2)", 1, 14,
                 "Distance_LoD: 'camera' must be the camera ('camera'), got the product");
    expect_error("1 + prod.center", 1, 5, "expected a number, got a vector; use .x, .y or .z");
    expect_error("prod.center", 1, 1, "the keep expression must be a number, got a vector");
    expect_error("if(1, prod.center, 2)", 1, 7, "if() branches must be numbers or booleans, got a vector");
    expect_error("min(3)", 1, 1, "min() takes at least 2 arguments, got 1");
    expect_error("clamp(1, lo = 2, 3)", 1, 10, "clamp() takes no named arguments");
    expect_error("prod.has(\"Window)", 1, 10, "unterminated string");
    expect_error("let a = 1;\n  prod.has(\"Win\n) + a", 2, 12, "unterminated string");
    expect_error("let radius = 3;\nradiuss * 2", 2, 1, "unknown name 'radiuss'; did you mean 'radius'?");
    expect_error("prod.sise.x", 1, 6,
                 "prod has no member 'sise'; did you mean 'size'? "
                 "(members: center, size, radius, has(\"Tag\"), distance(camera))");
    expect_error("prod.center.w", 1, 13, "a vector has no member 'w' (members: x, y, z)");
    expect_error("prod.has(door)", 1, 10, "prod.has() takes a tag name string, got a focus; write prod.has(\"door\")");
    expect_error("1 < 2 < 3", 1, 7, "comparisons cannot be chained; combine them with 'and'");
    expect_error("1 & 2", 1, 3, "unexpected character '&'; use 'and'");
    expect_error("1 +", 1, 4, "expected an expression, got the end of the text");
    expect_error("max(1, 2", 1, 9, "expected ',' or ')' in the argument list, got the end of the text");
    expect_error("let a = 1\na", 2, 1, "expected ';' after the definition of 'a', got 'a'");
    expect_error("let a = 1;", 1, 11, "missing the final expression after the let bindings");
    expect_error("  ", 1, 3, "empty keep expression");
    expect_error("1; let a = 2; a", 1, 4, "'let' bindings must come before the final expression");
    expect_error("let prod = 1; prod", 1, 5, "'prod' is a built-in name and cannot be redefined");
    expect_error("let door = 1; 2", 1, 5, "'door' is a focus name and cannot be redefined");
    expect_error("max + 1", 1, 1, "'max' is a function; call it with arguments: max(...)");
    expect_error("1e+", 1, 1, "malformed number '1e+'");
}

TEST(Keep, RedefinitionPointsAtBothDefinitions) {
    Compiled c = compile("let a = 1;\nlet a = 2;\na");
    EXPECT_FALSE(c.prog);
    ASSERT_GE(c.diags.size(), 2u);  // then: the first 'a' is never used
    EXPECT_EQ(c.diags[0].message, "'a' is already defined");
    EXPECT_EQ(c.diags[0].loc.line, 2);
    EXPECT_EQ(c.diags[0].loc.column, 5);
    EXPECT_EQ(c.diags[1].severity, Severity::Note);
    EXPECT_EQ(c.diags[1].loc.line, 1);
    EXPECT_EQ(c.diags[1].loc.column, 5);
}

TEST(Keep, UserSizedExpressionsAreErrorsNotCrashes) {
    // 30,000 terms and 100,000 levels: the parser's limits stop them where
    // they are passed, before any recursive pass sees the tree.
    std::string terms = "true";
    for (int i = 1; i < 30000; ++i) terms += " or true";
    expect_error(terms, 1, 1598, "expression nested too deeply (more than 200 levels)");
    expect_error(std::string(100000, '(') + "1" + std::string(100000, ')'), 1, 201,
                 "expression nested too deeply (more than 200 levels)");
    std::string nots;
    for (int i = 0; i < 100000; ++i) nots += "not ";
    expect_error(nots + "true", 1, 797, "expression nested too deeply (more than 200 levels)");
    expect_error(std::string(100000, '-') + "1", 1, 200, "expression nested too deeply (more than 200 levels)");
    // 1,000 bindings each built on the last: deeper than the limit once
    // inlined, so they are computed one by one instead.
    std::string lets;
    for (int i = 0; i < 1000; ++i)
        lets += "let a" + std::to_string(i) + " = " + (i ? "a" + std::to_string(i - 1) : std::string("1")) + " + 1;\n";
    EXPECT_TRUE(compile(lets + "a999").prog);
}

TEST(Keep, SemanticErrorsAreAllReported) {
    // Errors in different statements, and inside the arguments of a bad call.
    Compiled c = compile("let a = prod.center + 1;\nlet b = nope;\nfoo(a + b, prod.radius.x)");
    EXPECT_FALSE(c.prog);
    int errors = 0;
    for (const Diagnostic& d : c.diags) errors += d.severity == Severity::Error;
    EXPECT_EQ(errors, 4);  // vector + 1, nope, '.x' on a number, foo
}

TEST(Keep, LimitsOnDepthAndSize) {
    // Depth: the outermost expression is level 1 and each '(' opens one more,
    // so the 200th '(' starts level 201, at column 201.
    expect_error(std::string(201, '(') + "1" + std::string(201, ')'), 1, 201,
                 "expression nested too deeply (more than 200 levels)");
    EXPECT_TRUE(compile(std::string(199, '(') + "1" + std::string(199, ')')).prog);
    // A chain of 201 terms is a tree 201 high: the 200th '+' (column 400) exceeds it.
    std::string chain = "1";
    for (int i = 0; i < 200; ++i) chain += "+1";
    expect_error(chain, 1, 400, "expression nested too deeply (more than 200 levels)");
    // Size: 10,000 number nodes fit; the call node around them is one too many.
    std::string wide = "max(";
    for (int i = 0; i < 9999; ++i) wide += "1,";
    wide += "1)";
    expect_error(wide, 1, 1, "keep expression too large (more than 10000 nodes)");
    // Slots: each binding used twice keeps one; with the two constants 0.01
    // and 0 the 1,024 slots are full after a1021, so a1022 (line 1023) overflows.
    std::string lets = "let a0 = prod.radius + 0.01;\n";
    for (int i = 1; i < 1100; ++i)
        lets += "let a" + std::to_string(i) + " = a" + std::to_string(i - 1) + " * 0 + a" + std::to_string(i - 1) +
                ";\n";
    expect_error(lets + "a1099 + a1099", 1023, 5,
                 "keep expression too large (it needs more than 1024 constants, bindings and intermediate values)");
}

TEST(Keep, ColumnsCountCharactersAndFollowTheLocator) {
    // "é" is two bytes but one column.
    expect_error("prod.has(\"é\") + prod.center", 1, 17, "expected a number, got a vector; use .x, .y or .z");
    const std::string* file = intern_path("lod.toml");
    const std::string text = "prod.center\n  + 1";
    Diagnostics d;
    EXPECT_FALSE(compile_keep(text, {}, keep_text_locator(text, SourceLoc{file, 12, 8}), d));
    ASSERT_EQ(d.all().size(), 1u);
    EXPECT_EQ(d.all()[0].loc.str(), "lod.toml:12:8");
    Diagnostics d2;
    const std::string text2 = "1\n  + prod.center";
    EXPECT_FALSE(compile_keep(text2, {}, keep_text_locator(text2, SourceLoc{file, 12, 8}), d2));
    ASSERT_EQ(d2.all().size(), 1u);
    EXPECT_EQ(d2.all()[0].loc.str(), "lod.toml:13:5");
}

TEST(Keep, Warnings) {
    KeepSymbols sym = focus_symbols();
    sym.known_tags = {"Window", "Wall", "Door"};
    expect_warning("prod.has(\"Windw\")", 1, 10,
                   "unknown tag 'Windw' (prod.has is always false); did you mean 'Window'?", sym);
    expect_warning("prod.has(\"Xyzzy\")", 1, 10,
                   "unknown tag 'Xyzzy' (prod.has is always false); nearest tags: 'Wall', 'Door', 'Window'", sym);
    expect_warning("let a = 1;\n2", 1, 5, "'a' is defined but never used");
    expect_warning("Distance_LoD(camera, prod, 30, 10)", 1, 1,
                   "Distance_LoD: min_dist (30) is greater than max_dist (10)");
    expect_warning("ScreenSize_LoD(camera, prod, full_px = 4, min_px = 300)", 1, 1,
                   "ScreenSize_LoD: min_px (300) is greater than full_px (4)");
    expect_warning("prod.radius / 0", 1, 13, "division by zero");
    // No warning without a tag list; the test is simply false.
    Compiled c = compile("prod.has(\"Windw\")", KeepSymbols{});
    ASSERT_TRUE(c.prog);
    EXPECT_TRUE(c.diags.empty());
    EXPECT_DOUBLE_EQ(c.prog->eval({}, KeepEnv()), 0.0);
}

TEST(Keep, ReportsWhatItUses) {
    Compiled semantic = compile("Semantic_LoD(door, prod) + SemanticDist_LoD(ground_windows, prod, 1, 2)");
    ASSERT_TRUE(semantic.prog);
    EXPECT_FALSE(semantic.prog->uses_camera());
    EXPECT_EQ(semantic.prog->focus_indices_used(), 2u);
    Compiled view = compile("prod.distance(camera)");
    ASSERT_TRUE(view.prog);
    EXPECT_TRUE(view.prog->uses_camera());
    EXPECT_EQ(view.prog->focus_indices_used(), 0u);
}

TEST(Keep, ExampleCompilesToThreeInstructions) {
    Compiled c = compile(
        "let a = ScreenSize_LoD(camera, prod, full_px = 300, min_px = 4);\n"
        "let b = SemanticDist_LoD(door, prod, near = 2, far = 25);\n"
        "max(a, b)\n");
    ASSERT_TRUE(c.prog);
    EXPECT_TRUE(c.diags.empty());
    EXPECT_EQ(c.prog->size(), 3u) << c.prog->disassemble();
    // A product 10 m away with radius 1, not near a door and without an index:
    // ScreenSize gives 100 (187 px - 4) / 296, SemanticDist 0.
    const Camera cam = camera_at({0, 0, 0}, {0, 0, -1});
    const double px = 2.0 * 1080.0 / (2.0 * 10.0 * kTan30);
    EXPECT_NEAR(c.prog->eval(product({0, 0, -10}, {1, 0, 0}), KeepEnv(&cam)), 100.0 * (px - 4.0) / 296.0, 1e-9);
}

TEST(Keep, DefaultProgramKeepsEverything) {
    const KeepProgram none;
    EXPECT_DOUBLE_EQ(none.eval(product({0, 0, 0}, {1, 1, 1}), KeepEnv()), 100.0);
    EXPECT_EQ(none.size(), 0u);
}

TEST(Keep, WithoutCameraViewCriteriaKeepEverything) {
    const LodProduct p = product({0, 0, -1000}, {1, 1, 1});
    EXPECT_DOUBLE_EQ(eval_text("Distance_LoD(camera, prod, 1, 2)", p), 100.0);
    EXPECT_DOUBLE_EQ(eval_text("Frustum_LoD(camera, prod)", p), 100.0);
    EXPECT_DOUBLE_EQ(eval_text("prod.distance(camera)", p), 0.0);
}

// ---------------------------------------------------------------------------
// Criteria

TEST(Criteria, DistanceIsLinearBetweenThresholds) {
    const CameraView view(camera_at({0, 0, 0}, {0, 0, -1}));
    EXPECT_DOUBLE_EQ(distance_lod(view, product({0, 0, -10}, {1, 1, 1}), 5, 15), 50.0);
    EXPECT_DOUBLE_EQ(distance_lod(view, product({0, 0, -12.5}, {1, 1, 1}), 5, 15), 25.0);
    EXPECT_DOUBLE_EQ(distance_lod(view, product({3, 0, -4}, {1, 1, 1}), 5, 15), 100.0);  // exactly 5 m
    EXPECT_DOUBLE_EQ(distance_lod(view, product({0, 20, 0}, {1, 1, 1}), 5, 15), 0.0);
}

TEST(Criteria, ScreenSizeProjectsTheBoundingSphere) {
    const CameraView view(camera_at({0, 0, 0}, {0, 0, -1}));
    // 10 m away, radius 1, 1080 px tall at 60°: 2 * 1080 / (2 * 10 * tan 30°) = 187.06 px.
    const LodProduct p = product({0, 0, -10}, {1, 0, 0});
    const double px = 2.0 * 1080.0 / (2.0 * 10.0 * kTan30);
    EXPECT_NEAR(projected_size_px(view, p), px, 1e-9);
    EXPECT_NEAR(screen_size_lod(view, p, 300, 4), 100.0 * (px - 4.0) / 296.0, 1e-9);
    EXPECT_DOUBLE_EQ(screen_size_lod(view, p, 150, 4), 100.0);
    EXPECT_DOUBLE_EQ(screen_size_lod(view, p, 900, 200), 0.0);
    // Camera inside the bounding sphere: fills the screen.
    EXPECT_DOUBLE_EQ(screen_size_lod(view, product({0, 0, -0.5}, {1, 0, 0}), 300, 4), 100.0);
}

TEST(Criteria, SilhouetteOfAFlatProduct) {
    // A flat window at the origin facing +z (its scope z axis).
    const LodProduct window = product({0, 0, 0}, {1, 1, 0});
    auto facing = [&](vec3 eye) { return classify_facing(CameraView(camera_at(eye, {0, 0, 0})), window); };
    EXPECT_EQ(facing({0, 0, 10}), Facing::Front);       // face on
    EXPECT_EQ(facing({10, 0, 0}), Facing::Silhouette);  // edge on
    EXPECT_EQ(facing({0, 0, -10}), Facing::Back);       // from behind
    // 20 m away the viewing cone is asin(sqrt 2 / 20) = 4.05°: 80° off the
    // normal is still wholly front-facing, 87° is not.
    const double a80 = 80.0 * kPi / 180.0, a87 = 87.0 * kPi / 180.0;
    EXPECT_EQ(facing({20 * std::sin(a80), 0, 20 * std::cos(a80)}), Facing::Front);
    EXPECT_EQ(facing({20 * std::sin(a87), 0, 20 * std::cos(a87)}), Facing::Silhouette);
    const CameraView behind(camera_at({0, 0, -10}, {0, 0, 0}));
    EXPECT_DOUBLE_EQ(silhouette_lod(behind, window, 20, -1, 100), -1.0);
    const Camera face_on = camera_at({0, 0, 10}, {0, 0, 0});
    EXPECT_DOUBLE_EQ(eval_text("Silhouette_LoD(camera, prod, front = 20, back = -1, silhouette = 100)", window,
                               &face_on),
                     20.0);
}

TEST(Criteria, SilhouetteOfADeepProductHasAWiderCone) {
    // A cube: normal cone half angle atan(1/1) = 45°; from 20 m the viewing
    // cone is asin(sqrt 3 / 20) = 4.97°.
    const LodProduct cube = product({0, 0, 0}, {1, 1, 1});
    auto facing = [&](double degrees) {
        const double a = degrees * kPi / 180.0;
        return classify_facing(CameraView(camera_at({20 * std::sin(a), 0, 20 * std::cos(a)}, {0, 0, 0})), cube);
    };
    EXPECT_EQ(facing(0), Facing::Front);        // 0 + 45 + 4.97 < 90
    EXPECT_EQ(facing(30), Facing::Front);       // 79.97 < 90
    EXPECT_EQ(facing(60), Facing::Silhouette);  // 109.97 > 90
    EXPECT_EQ(facing(120), Facing::Silhouette); // 120 - 49.97 < 90
    EXPECT_EQ(facing(180), Facing::Back);       // 130.03 > 90
    // Inside the bounding sphere everything may be silhouette.
    EXPECT_EQ(classify_facing(CameraView(camera_at({0, 0, 1}, {0, 0, 0})), cube), Facing::Silhouette);
}

TEST(Criteria, SemanticUsesTheFocusBit) {
    LodProduct p = product({0, 0, 0}, {1, 1, 1});
    p.focus_mask = 0b10;
    EXPECT_DOUBLE_EQ(semantic_lod(p, 1, 80), 80.0);
    EXPECT_DOUBLE_EQ(semantic_lod(p, 0, 80), 0.0);
}

TEST(Criteria, FocusIndexBeyondTheMaskIsNoFocus) {
    // focus_mask has 64 bits: index 64 names no focus. Shifting by it was
    // undefined behaviour (on x86 a shift by 64 is a shift by 0, so bit 0
    // answered). Now it is a debug assertion and, without one, no focus.
    LodProduct p = product({0, 0, 0}, {1, 1, 1});
    p.focus_mask = ~std::uint64_t(0);
    EXPECT_TRUE(p.has_focus(63));
    EXPECT_EQ(focus_bit(63), std::uint64_t(1) << 63);
    double semantic = -1.0, dist = -1.0;
    bool has = true;
    std::uint64_t bit = 1;
    EXPECT_DEBUG_DEATH(semantic = semantic_lod(p, 64, 80), "focus");
    EXPECT_DEBUG_DEATH(dist = semantic_dist_lod(p, 64, nullptr, 2, 25), "focus");
    EXPECT_DEBUG_DEATH(has = p.has_focus(200), "focus");
    EXPECT_DEBUG_DEATH(bit = focus_bit(64), "focus");
#ifdef NDEBUG
    EXPECT_DOUBLE_EQ(semantic, 0.0);
    EXPECT_DOUBLE_EQ(dist, 0.0);
    EXPECT_FALSE(has);
    EXPECT_EQ(bit, 0u);
#endif
    // build_all makes at most one index per bit.
    EXPECT_EQ(FocusIndex::build_all(std::span(&p, 1), 70).size(), kFocusBits);
}

TEST(Criteria, SemanticDistToTheNearestFocusedBox) {
    const LodProduct door = product({10, 0, 0}, {1, 1, 1});
    const FocusIndex index(std::span(&door, 1));
    const LodProduct p = product({0, 0, 0}, {0.5, 0.5, 0.5});
    // Centre to the door's box: 10 - 1 = 9 m; near 2, far 25: 100 (25 - 9) / 23.
    EXPECT_NEAR(semantic_dist_lod(p, 0, &index, 2, 25), 100.0 * 16.0 / 23.0, 1e-9);
    EXPECT_DOUBLE_EQ(semantic_dist_lod(product({10, 2.5, 0}, {1, 1, 1}), 0, &index, 2, 25), 100.0);  // 1.5 m
    EXPECT_DOUBLE_EQ(semantic_dist_lod(product({40, 0, 0}, {1, 1, 1}), 0, &index, 2, 25), 0.0);
    LodProduct focused = product({100, 0, 0}, {1, 1, 1});
    focused.focus_mask = 1;
    EXPECT_DOUBLE_EQ(semantic_dist_lod(focused, 0, &index, 2, 25), 100.0);
    EXPECT_DOUBLE_EQ(semantic_dist_lod(p, 0, nullptr, 2, 25), 0.0);  // nothing focused
    const FocusIndex empty;
    EXPECT_DOUBLE_EQ(semantic_dist_lod(p, 0, &empty, 2, 25), 0.0);
    // Through the language, with the index in the environment.
    const std::vector<FocusIndex> indices = FocusIndex::build_all(std::span(&door, 1), 2);
    ASSERT_EQ(indices.size(), 2u);
    EXPECT_TRUE(indices[0].empty());  // the door product has no focus bit set
    std::vector<LodProduct> all = {p, focused};
    const std::vector<FocusIndex> built = FocusIndex::build_all(all, 2);
    EXPECT_EQ(built[0].size(), 1u);
    EXPECT_EQ(built[1].size(), 0u);
    // p is 100 - 1 = 99 m from the focused box.
    EXPECT_DOUBLE_EQ(eval_text("SemanticDist_LoD(door, prod, near = 2, far = 200)", p, nullptr, built),
                     100.0 * (200.0 - 99.0) / 198.0);
}

namespace {

/// Brute-force reference: distance from p to an oriented box, in its frame.
double brute_distance(const vec3& p, const std::vector<LodProduct>& boxes) {
    double best = INFINITY;
    for (const LodProduct& b : boxes) {
        double s = 0.0;
        for (int j = 0; j < 3; ++j) {
            const double local = glm::dot(p - b.center, b.axes[j]);
            const double clamped = std::clamp(local, -b.half_size[j], b.half_size[j]);
            s += (local - clamped) * (local - clamped);
        }
        best = std::min(best, std::sqrt(s));
    }
    return best;
}

std::vector<LodProduct> random_boxes(std::mt19937& rng, int n, double spread) {
    std::uniform_real_distribution<double> pos(-spread, spread), size(0.0, 3.0);
    std::vector<LodProduct> boxes;
    for (int i = 0; i < n; ++i) {
        LodProduct b = product({pos(rng), pos(rng), pos(rng)}, {size(rng), size(rng), i % 5 == 0 ? 0.0 : size(rng)});
        // Random orthonormal axes by Gram-Schmidt.
        const vec3 u = glm::normalize(vec3(pos(rng), pos(rng), pos(rng)) + vec3(0.1, 0.0, 0.0));
        const vec3 w = vec3(pos(rng), pos(rng), pos(rng)) + vec3(0.0, 0.1, 0.0);
        b.axes[0] = u;
        b.axes[1] = glm::normalize(w - u * glm::dot(w, u));
        b.axes[2] = glm::cross(b.axes[0], b.axes[1]);
        boxes.push_back(b);
    }
    return boxes;
}

}  // namespace

TEST(Criteria, FocusIndexMatchesBruteForce) {
    std::mt19937 rng(1234);
    std::uniform_real_distribution<double> query(-60.0, 60.0);
    for (int n : {1, 3, 5, 300}) {
        SCOPED_TRACE(n);
        const std::vector<LodProduct> boxes = random_boxes(rng, n, 40.0);
        const FocusIndex index(boxes);
        EXPECT_EQ(index.size(), std::size_t(n));
        for (int i = 0; i < 1000; ++i) {
            const vec3 p(query(rng), query(rng), query(rng));
            ASSERT_NEAR(index.distance(p), brute_distance(p, boxes), 1e-9);
        }
        EXPECT_DOUBLE_EQ(index.distance(boxes[0].center), 0.0);  // inside a box
    }
    EXPECT_TRUE(std::isinf(FocusIndex().distance(vec3(0.0))));
}

TEST(Criteria, ScreenErrorPicksTheCoarsestLevelWithinBudget) {
    const CameraView view(camera_at({0, 0, 0}, {0, 0, -1}));
    const float errors[] = {0.5f, 0.1f, 0.02f, 0.0f};  // keep 0, 33.3, 66.7, 100
    LodProduct p = product({0, 0, -100}, {1, 1, 1});
    p.level_error = errors;
    // At 100 m one metre is 1080 / (2 tan 30°) / 100 = 9.35 px: the levels
    // project to 4.68, 0.94, 0.19 and 0 px.
    EXPECT_NEAR(screen_error_lod(view, p, 1.0), 100.0 / 3.0, 1e-9);
    EXPECT_NEAR(screen_error_lod(view, p, 0.5), 200.0 / 3.0, 1e-9);
    EXPECT_DOUBLE_EQ(screen_error_lod(view, p, 0.1), 100.0);
    EXPECT_DOUBLE_EQ(screen_error_lod(view, p, 5.0), 0.0);
    const Camera cam = camera_at({0, 0, 0}, {0, 0, -1});
    EXPECT_NEAR(eval_text("ScreenError_LoD(camera, prod)", p, &cam), 100.0 / 3.0, 1e-9);  // max_px = 1
    p.level_error = {};
    EXPECT_DOUBLE_EQ(screen_error_lod(view, p, 1.0), 100.0);
}

TEST(Criteria, FrustumCullsSpheresWhollyOutside) {
    Camera cam = camera_at({0, 0, 0}, {0, 0, -1});
    cam.far_plane = 50.0;
    const CameraView view(cam);
    auto keep = [&](vec3 c) { return frustum_lod(view, product(c, {1, 0, 0})); };  // radius 1
    EXPECT_DOUBLE_EQ(keep({0, 0, -10}), 100.0);
    EXPECT_DOUBLE_EQ(keep({0, 0, 10}), -1.0);  // behind
    // Side planes at depth 10: a unit sphere leaves the frustum when its centre
    // is beyond 1 / cos(b) + 10 tan(b), b the half angle.
    const double tan_x = kTan30 * 1920.0 / 1080.0, bx = std::atan(tan_x);
    const double edge_x = 1.0 / std::cos(bx) + 10.0 * tan_x;
    EXPECT_DOUBLE_EQ(keep({edge_x - 0.01, 0, -10}), 100.0);
    EXPECT_DOUBLE_EQ(keep({-(edge_x + 0.01), 0, -10}), -1.0);
    const double edge_y = 1.0 / std::cos(kPi / 6.0) + 10.0 * kTan30;
    EXPECT_DOUBLE_EQ(keep({0, edge_y - 0.01, -10}), 100.0);
    EXPECT_DOUBLE_EQ(keep({0, edge_y + 0.01, -10}), -1.0);
    EXPECT_DOUBLE_EQ(keep({0, 0, -50.5}), 100.0);  // straddles the far plane
    EXPECT_DOUBLE_EQ(keep({0, 0, -52}), -1.0);
    EXPECT_DOUBLE_EQ(eval_text("Frustum_LoD(camera, prod)", product({0, 0, 10}, {1, 0, 0}), &cam), -1.0);
}
