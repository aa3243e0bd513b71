// The built-in table (src/resolve/builtins.cpp) and the interpreter's
// handler tables: every operation has a handler and a name.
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
