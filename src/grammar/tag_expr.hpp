// Boolean expressions over semantic tags, the selections of Focus (paper
// §5.1): tag names combined with `and`, `or`, `not` (also `&&` `||` `!`) and
// parentheses, e.g. "Bottom and Window", "Door or (Window and not Top)".
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace proclod {

class TagExpr {
public:
    /// Parses `text`. On a syntax error returns nullopt with `error` set and
    /// `error_offset` the byte offset in `text` where it was found.
    static std::optional<TagExpr> parse(std::string_view text, std::string& error, std::size_t& error_offset);

    /// Distinct tag names the expression mentions, in first-use order.
    const std::vector<std::string>& names() const { return names_; }
    /// Binds each name to a tag id (`id_of` returns -1 for a tag no product
    /// has: that literal is then false). Call before eval().
    void bind(const std::function<std::int64_t(std::string_view)>& id_of);
    /// Whether a product with the sorted tag ids `tags` satisfies the expression.
    bool eval(std::span<const std::uint32_t> tags) const;
    /// The positive tag names each product satisfying the expression must
    /// carry, one set per disjunct of its disjunctive normal form (negated
    /// parts require nothing). "A and (B or C)" gives {A,B}, {A,C}.
    /// The expansion is bounded (kMaxConjuncts disjuncts, kMaxConjunctTags
    /// distinct tags in all, kMaxDnfWork tag copies): beyond a bound it
    /// returns nullopt with `error` saying which, instead of growing
    /// exponentially.
    std::optional<std::vector<std::vector<std::string>>> positive_conjuncts(std::string& error) const;

    static constexpr std::size_t kMaxConjuncts = 64;
    static constexpr std::size_t kMaxConjunctTags = 256;
    static constexpr std::size_t kMaxDnfWork = std::size_t(1) << 20;
    /// Nesting of parentheses and `not` the parser accepts.
    static constexpr int kMaxDepth = 100;

private:
    enum class Op : unsigned char { Tag, And, Or, Not };
    struct Node { Op op; int a = -1, b = -1; int name = -1; };
    /// Children before parents, the last node is the root: every walk is a
    /// loop over this array, never a recursion (an `a or b or ...` chain of
    /// any length is as deep as it is long).
    std::vector<Node> nodes_;
    std::vector<std::string> names_;
    std::vector<std::int64_t> ids_;
    friend class TagExprParser;
};

}  // namespace proclod
