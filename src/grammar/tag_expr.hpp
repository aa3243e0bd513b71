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
    /// parts require nothing). "A and (B or C)" gives {A,B}, {A,C}. Capped at
    /// 64 disjuncts (later ones are dropped).
    std::vector<std::vector<std::string>> positive_conjuncts() const;

private:
    enum class Op : unsigned char { Tag, And, Or, Not };
    struct Node { Op op; int a = -1, b = -1; int name = -1; };
    std::vector<Node> nodes_;   ///< children before parents; the last node is the root
    std::vector<std::string> names_;
    std::vector<std::int64_t> ids_;
    bool eval_node(int i, std::span<const std::uint32_t> tags) const;
    std::vector<std::vector<int>> conjuncts(int i) const;
    friend class TagExprParser;
};

}  // namespace proclod
