// Tag expressions of user size: every walk (parse, evaluation, the DNF
// expansion) is a loop, never a recursion as deep as the expression, and the
// expansion stops at its bounds with an error instead of growing without end.
#include "grammar/tag_expr.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

using namespace proclod;

namespace {

std::string joined(int n, const std::string& op, const std::string& prefix = "T") {
    std::string s;
    s.reserve(std::size_t(n) * 10);
    for (int i = 0; i < n; ++i) s += (i ? " " + op + " " : "") + prefix + std::to_string(i);
    return s;
}

/// Binds T<i> to tag id i.
void bind_numbered(TagExpr& e) {
    e.bind([](std::string_view n) -> std::int64_t { return std::stoll(std::string(n.substr(1))); });
}

}  // namespace

TEST(TagExprSize, ThirtyThousandOrTermsEvaluateAndRefuseToExpand) {
    std::string err;
    std::size_t at = 0;
    auto e = TagExpr::parse(joined(30000, "or"), err, at);
    ASSERT_TRUE(e) << err;
    EXPECT_EQ(e->names().size(), 30000u);
    bind_numbered(*e);
    const std::vector<std::uint32_t> last{29999}, none{40000};
    EXPECT_TRUE(e->eval(last));
    EXPECT_FALSE(e->eval(none));
    std::string why;
    EXPECT_FALSE(e->positive_conjuncts(why));
    EXPECT_NE(why.find("more than 64 alternatives"), std::string::npos) << why;
}

TEST(TagExprSize, ThirtyThousandAndTermsEvaluateAndRefuseToExpand) {
    std::string err;
    std::size_t at = 0;
    auto e = TagExpr::parse(joined(30000, "and"), err, at);
    ASSERT_TRUE(e) << err;
    bind_numbered(*e);
    std::vector<std::uint32_t> all(30000);
    for (std::uint32_t i = 0; i < 30000; ++i) all[i] = i;
    EXPECT_TRUE(e->eval(all));
    all.pop_back();
    EXPECT_FALSE(e->eval(all));
    std::string why;
    EXPECT_FALSE(e->positive_conjuncts(why));
    EXPECT_NE(why.find("more than 256 distinct tags"), std::string::npos) << why;
    // 200 tags in one conjunct are within the bounds.
    auto small = TagExpr::parse(joined(200, "and"), err, at);
    ASSERT_TRUE(small);
    auto conj = small->positive_conjuncts(why);
    ASSERT_TRUE(conj) << why;
    ASSERT_EQ(conj->size(), 1u);
    EXPECT_EQ((*conj)[0].size(), 200u);
}

TEST(TagExprSize, ExponentialExpansionStopsQuickly) {
    // (A0 or B0) and (A1 or B1) and ... has 2^n alternatives.
    std::string text;
    for (int i = 0; i < 15000; ++i)
        text += (i ? " and " : "") + ("(A" + std::to_string(i) + " or B" + std::to_string(i) + ")");
    std::string err;
    std::size_t at = 0;
    auto e = TagExpr::parse(text, err, at);
    ASSERT_TRUE(e) << err;
    std::string why;
    EXPECT_FALSE(e->positive_conjuncts(why));
    EXPECT_NE(why.find("alternatives"), std::string::npos) << why;
    // Six pairs are 64 alternatives: the largest expansion allowed.
    std::string six;
    for (int i = 0; i < 6; ++i) six += (i ? " and " : "") + ("(A" + std::to_string(i) + " or B" + std::to_string(i) + ")");
    auto ok = TagExpr::parse(six, err, at);
    ASSERT_TRUE(ok);
    auto conj = ok->positive_conjuncts(why);
    ASSERT_TRUE(conj) << why;
    EXPECT_EQ(conj->size(), 64u);
}

TEST(TagExprSize, WhatANotCoversIsNotExpanded) {
    std::string err;
    std::size_t at = 0;
    auto e = TagExpr::parse("Door and not (" + joined(30000, "or") + ")", err, at);
    ASSERT_TRUE(e) << err;
    std::string why;
    auto conj = e->positive_conjuncts(why);
    ASSERT_TRUE(conj) << why;
    EXPECT_EQ(*conj, (std::vector<std::vector<std::string>>{{"Door"}}));
}

TEST(TagExprSize, DeepNestingIsAnErrorWithItsOffset) {
    for (const std::string& text : {std::string(100000, '(') + "A" + std::string(100000, ')'),
                                    [] {
                                        std::string s;
                                        for (int i = 0; i < 100000; ++i) s += "not ";
                                        return s + "A";
                                    }(),
                                    std::string(100000, '!') + "A"}) {
        std::string err;
        std::size_t at = 0;
        EXPECT_FALSE(TagExpr::parse(text, err, at));
        EXPECT_NE(err.find("nested too deeply (more than 100 levels"), std::string::npos) << err;
        EXPECT_GT(at, 99u);
        EXPECT_LT(at, 500u);
    }
    std::string err;
    std::size_t at = 0;
    EXPECT_TRUE(TagExpr::parse(std::string(99, '(') + "A" + std::string(99, ')'), err, at)) << err;
}
