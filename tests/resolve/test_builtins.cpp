// The built-in table (src/resolve/builtins.cpp) and the interpreter's
// handler tables: every operation, function and shape attribute has a
// handler, and every operation a name; the support status of each row and
// the resolver's warnings at every use of what is not supported yet.
#include "interp/fns.hpp"
#include "interp/ops.hpp"
#include "grammar/parser.hpp"
#include "resolve/builtins.hpp"
#include "resolve/program.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

using namespace proclod;
using builtins::Op;

TEST(Builtins, EveryOperationHasAHandler) {
    for (int op = 0; op < int(Op::Count); ++op) EXPECT_NE(interp::op_handler(Op(op)), nullptr) << "Op " << op;
    for (int id = 0; id < builtins::op_count(); ++id) {
        const builtins::OpInfo& info = builtins::op_info(id);
        ASSERT_GE(int(info.op), 0) << info.name;
        ASSERT_LT(int(info.op), int(Op::Count)) << info.name;
        EXPECT_NE(interp::op_handler(info.op), nullptr) << info.name;
    }
}

TEST(Builtins, EveryOperationHasOneRowPerName) {
    std::vector<bool> named(std::size_t(Op::Count), false);
    for (int id = 0; id < builtins::op_count(); ++id) {
        const builtins::OpInfo& info = builtins::op_info(id);
        EXPECT_EQ(builtins::find_op(info.name), id) << "'" << info.name << "' has two rows";
        named[std::size_t(info.op)] = true;
    }
    for (int op = 0; op < int(Op::Count); ++op) EXPECT_TRUE(named[std::size_t(op)]) << "Op " << op << " has no name";
}

TEST(Builtins, EveryFunctionAndShapeAttributeHasAHandler) {
    for (int fn = 0; fn < int(builtins::Fn::Count_); ++fn)
        EXPECT_NE(interp::fn_handler(builtins::Fn(fn)), nullptr) << "Fn " << fn;
    for (int id = 0; id < builtins::fn_count(); ++id) {
        const builtins::FnInfo& info = builtins::fn_info(id);
        ASSERT_GE(int(info.fn), 0) << info.name;
        ASSERT_LT(int(info.fn), int(builtins::Fn::Count_)) << info.name;
        EXPECT_EQ(builtins::find_fn(info.name), id) << "'" << info.name << "' has two rows";
    }
    for (int q = 0; q < int(builtins::Query::Count_); ++q)
        EXPECT_NE(interp::query_handler(builtins::Query(q)), nullptr) << "Query " << q;
    for (std::string_view name : builtins::query_names()) {
        const int q = builtins::find_query(name);
        ASSERT_GE(q, 0) << name;
        EXPECT_LT(q, int(builtins::Query::Count_)) << name;
    }
}

// ---- support status ----------------------------------------------------------------

namespace {

struct Checked {
    std::vector<Diagnostic> diags;
    int errors = 0, warnings = 0;
};

Checked check(const std::string& src, bool strict = false) {
    Diagnostics d;
    d.set_strict(strict);
    auto f = parse_source(src, "support.cga", d);
    auto p = build_program(std::move(f), d);
    return Checked{d.all(), d.error_count(), d.warning_count()};
}

std::string text(const Checked& c) {
    std::string s;
    for (const Diagnostic& x : c.diags) s += x.str() + "\n";
    return s;
}

}  // namespace

TEST(Builtins, PartialAndUnsupportedRowsSayWhatIsMissing) {
    int counts[3] = {0, 0, 0};
    auto row = [&](std::string_view name, builtins::Support s, std::string_view note) {
        ++counts[int(s)];
        if (s == builtins::Support::Full) {
            EXPECT_TRUE(note.empty()) << name << ": a Full row has no note";
        } else {
            EXPECT_FALSE(note.empty()) << name << ": say what is missing";
        }
    };
    for (int id = 0; id < builtins::op_count(); ++id) {
        const builtins::OpInfo& info = builtins::op_info(id);
        row(info.name, info.support, info.note);
        // What the interpreter accepts without effect is never marked supported.
        if (info.op == Op::NoEffect) {
            EXPECT_EQ(info.support, builtins::Support::Unsupported) << info.name;
        }
    }
    for (int id = 0; id < builtins::fn_count(); ++id) {
        const builtins::FnInfo& info = builtins::fn_info(id);
        row(info.name, info.support, info.note);
    }
    for (int q = 0; q < int(builtins::Query::Count_); ++q) {
        const builtins::QueryInfo& info = builtins::query_info(builtins::Query(q));
        EXPECT_EQ(info.q, builtins::Query(q));
        row(info.name, info.support, info.note);
    }
    EXPECT_GT(counts[int(builtins::Support::Full)], 0);
    EXPECT_GT(counts[int(builtins::Support::Partial)], 0);
    EXPECT_GT(counts[int(builtins::Support::Unsupported)], 0);
}

TEST(Builtins, UnsupportedOperationWarnsAtTheCall) {
    Checked c = check("Lot -->\n  extrude(10)\n  comp(f) { top : bakeUV(0) Roof. | all : X. }\n");
    ASSERT_EQ(c.errors, 0) << text(c);
    ASSERT_EQ(c.warnings, 1) << text(c);
    const Diagnostic& w = c.diags[0];
    EXPECT_EQ(w.severity, Severity::Warning);
    EXPECT_EQ(w.loc.line, 3);
    EXPECT_EQ(w.loc.column, 19);
    EXPECT_EQ(w.message, "'bakeUV' is not supported yet: it has no effect (deprecated in CGA: use setupProjection and projectUV)");
    EXPECT_EQ(w.str(), "support.cga:3:19: warning: " + w.message);
}

TEST(Builtins, EveryUseOfAnUnsupportedElementWarns) {
    // Operations, functions and shape attributes; each use at its own place.
    Checked c = check(
        "attr hidden = inside()\n"
        "attr concave = geometry.isConcave\n"
        "Lot --> label(\"area\") bakeUV(\"uv\") label(\"x\") A.\n");
    ASSERT_EQ(c.errors, 0) << text(c);
    ASSERT_EQ(c.warnings, 5) << text(c);
    // Rules are resolved first, then attributes.
    EXPECT_EQ(c.diags[0].str(),
              "support.cga:3:9: warning: 'label' is not supported yet: it has no effect (there are no occlusion or "
              "context queries)");
    EXPECT_EQ(c.diags[1].str(),
              "support.cga:3:23: warning: 'bakeUV' is not supported yet: it has no effect (deprecated in CGA: use "
              "setupProjection and projectUV)");
    EXPECT_EQ(c.diags[2].loc.column, 36);
    EXPECT_EQ(c.diags[2].message, c.diags[0].message);
    EXPECT_EQ(c.diags[3].str(),
              "support.cga:1:15: warning: 'inside' is not supported yet: it is always false (no shapes are kept "
              "for occlusion queries)");
    EXPECT_EQ(c.diags[4].str(), "support.cga:2:16: warning: 'geometry.isConcave' is not supported yet: it is always false");
}

TEST(Builtins, SupportedAndPartialElementsDoNotWarn) {
    // extrude, comp, split, roofHip and geometry.area are Full or Partial.
    Checked c = check(
        "attr h = geometry.area() / 10 + scope.sx\n"
        "Lot --> extrude(h) comp(f) { top : roofHip(30) Roof. | side : split(y) { 3 : Floor | ~1 : Top. } }\n"
        "Floor --> color(\"#ff0000\") X.\n");
    EXPECT_EQ(c.errors, 0) << text(c);
    EXPECT_EQ(c.warnings, 0) << text(c);
}

TEST(Builtins, StrictTurnsTheWarningsIntoErrors) {
    Checked c = check("Lot --> extrude(5) setupUV(0, scope.xy, 1, 1) X.\n", true);
    EXPECT_EQ(c.warnings, 0) << text(c);
    ASSERT_EQ(c.errors, 1) << text(c);
    EXPECT_EQ(c.diags[0].str(),
              "support.cga:1:20: error: 'setupUV' is not supported yet: it has no effect (deprecated in CGA: use "
              "setupProjection and projectUV)");
}
