// The built-in table (src/resolve/builtins.cpp) and the interpreter's
// handler tables: every operation, function and shape attribute has a
// handler, and every operation a name.
#include "interp/fns.hpp"
#include "interp/ops.hpp"
#include "resolve/builtins.hpp"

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
