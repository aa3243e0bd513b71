// Tag expressions: a small recursive-descent parser into a node array, and
// evaluation by binary search in a product's sorted tag ids.
#include "grammar/tag_expr.hpp"

#include <algorithm>
#include <cctype>
#include <iterator>
#include <unordered_map>

namespace proclod {

class TagExprParser {
public:
    TagExprParser(std::string_view text, TagExpr& out) : text_(text), out_(out) {}

    bool run(std::string& error, std::size_t& offset) {
        skip();
        if (pos_ >= text_.size()) return fail("empty tag expression", error, offset);
        if (parse_or(0) < 0) {
            error = error_;
            offset = error_pos_;
            return false;
        }
        skip();
        if (pos_ < text_.size()) return fail("unexpected '" + std::string(1, text_[pos_]) + "' in tag expression", error, offset);
        return true;
    }

private:
    static constexpr int kMaxDepth = TagExpr::kMaxDepth;
    std::string_view text_;
    TagExpr& out_;
    std::size_t pos_ = 0;
    std::string error_;
    std::size_t error_pos_ = 0;
    std::unordered_map<std::string_view, int> name_ids_;  ///< views into text_

    bool fail(std::string msg, std::string& error, std::size_t& offset) {
        error = std::move(msg);
        offset = pos_;
        return false;
    }
    int set_error(std::string msg) {
        if (error_.empty()) {
            error_ = std::move(msg);
            error_pos_ = pos_;
        }
        return -1;
    }
    void skip() {
        while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    }
    static bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; }
    /// The identifier at pos_ (not consumed), or empty.
    std::string_view peek_word() {
        std::size_t e = pos_;
        while (e < text_.size() && ident_char(text_[e])) ++e;
        return text_.substr(pos_, e - pos_);
    }
    static bool word_is(std::string_view w, std::string_view kw) {
        if (w.size() != kw.size()) return false;
        for (std::size_t i = 0; i < w.size(); ++i)
            if (std::tolower(static_cast<unsigned char>(w[i])) != kw[i]) return false;
        return true;
    }
    bool accept(std::string_view word, std::string_view symbol) {
        skip();
        if (text_.substr(pos_, symbol.size()) == symbol) {
            pos_ += symbol.size();
            return true;
        }
        std::string_view w = peek_word();
        if (word_is(w, word)) {
            pos_ += w.size();
            return true;
        }
        return false;
    }
    int add(TagExpr::Op op, int a, int b, int name = -1) {
        out_.nodes_.push_back({op, a, b, name});
        return int(out_.nodes_.size()) - 1;
    }
    int parse_or(int depth) {
        int lhs = parse_and(depth);
        while (lhs >= 0 && accept("or", "||")) {
            int rhs = parse_and(depth);
            if (rhs < 0) return -1;
            lhs = add(TagExpr::Op::Or, lhs, rhs);
        }
        return lhs;
    }
    int parse_and(int depth) {
        int lhs = parse_not(depth);
        while (lhs >= 0 && accept("and", "&&")) {
            int rhs = parse_not(depth);
            if (rhs < 0) return -1;
            lhs = add(TagExpr::Op::And, lhs, rhs);
        }
        return lhs;
    }
    int parse_not(int depth) {
        if (depth > kMaxDepth) return set_error("tag expression nested too deeply (more than " + std::to_string(kMaxDepth) +
                                                  " levels of parentheses and 'not')");
        skip();
        if (pos_ < text_.size() && text_[pos_] == '!' ) {
            ++pos_;
            int a = parse_not(depth + 1);
            return a < 0 ? -1 : add(TagExpr::Op::Not, a, -1);
        }
        if (word_is(peek_word(), "not")) {
            pos_ += 3;
            int a = parse_not(depth + 1);
            return a < 0 ? -1 : add(TagExpr::Op::Not, a, -1);
        }
        return parse_atom(depth);
    }
    int parse_atom(int depth) {
        skip();
        if (pos_ >= text_.size()) return set_error("expected a tag name at the end of the tag expression");
        if (text_[pos_] == '(') {
            ++pos_;
            int inner = parse_or(depth + 1);
            if (inner < 0) return -1;
            skip();
            if (pos_ >= text_.size() || text_[pos_] != ')') return set_error("expected ')' in tag expression");
            ++pos_;
            return inner;
        }
        std::string_view w = peek_word();
        if (w.empty() || std::isdigit(static_cast<unsigned char>(w[0])))
            return set_error("expected a tag name, found '" + std::string(1, text_[pos_]) + "'");
        if (word_is(w, "and") || word_is(w, "or"))
            return set_error("expected a tag name before '" + std::string(w) + "'");
        pos_ += w.size();
        auto [it, fresh] = name_ids_.emplace(w, int(out_.names_.size()));
        if (fresh) out_.names_.emplace_back(w);
        return add(TagExpr::Op::Tag, -1, -1, it->second);
    }
};

std::optional<TagExpr> TagExpr::parse(std::string_view text, std::string& error, std::size_t& error_offset) {
    TagExpr e;
    TagExprParser p(text, e);
    if (!p.run(error, error_offset)) return std::nullopt;
    e.ids_.assign(e.names_.size(), -1);
    return e;
}

void TagExpr::bind(const std::function<std::int64_t(std::string_view)>& id_of) {
    for (std::size_t i = 0; i < names_.size(); ++i) ids_[i] = id_of(names_[i]);
}

bool TagExpr::eval(std::span<const std::uint32_t> tags) const {
    if (nodes_.empty()) return false;
    // Children come before parents: one pass up the array, no recursion.
    thread_local std::vector<char> value;
    value.resize(nodes_.size());
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
        const Node& n = nodes_[i];
        switch (n.op) {
        case Op::Tag: {
            const std::int64_t id = ids_[std::size_t(n.name)];
            value[i] = id >= 0 && std::binary_search(tags.begin(), tags.end(), std::uint32_t(id));
            break;
        }
        case Op::And: value[i] = value[std::size_t(n.a)] && value[std::size_t(n.b)]; break;
        case Op::Or: value[i] = value[std::size_t(n.a)] || value[std::size_t(n.b)]; break;
        case Op::Not: value[i] = !value[std::size_t(n.a)]; break;
        }
    }
    return value.back() != 0;
}

std::optional<std::vector<std::vector<std::string>>> TagExpr::positive_conjuncts(std::string& error) const {
    using Conj = std::vector<int>;  // sorted, unique name indices
    using Dnf = std::vector<Conj>;
    std::vector<std::vector<std::string>> out;
    if (nodes_.empty()) return out;
    std::size_t work = 0;
    const auto too_many = [&](std::size_t n) {
        error = "the selection's disjunctive normal form has more than " + std::to_string(kMaxConjuncts) +
                " alternatives (" + std::to_string(n) + " or more); simplify it or split it into several focus entries";
        return std::nullopt;
    };
    const auto too_wide = [&] {
        error = "the selection needs more than " + std::to_string(kMaxConjunctTags) +
                " distinct tags in its alternatives; simplify it";
        return std::nullopt;
    };
    const auto too_much = [&] {
        error = "the selection is too large to expand into alternatives of tags (more than " +
                std::to_string(kMaxDnfWork) + " steps); simplify it";
        return std::nullopt;
    };
    // Bottom up over the node array (children before parents; each node is
    // the child of at most one parent, so its value is moved, not copied).
    // What lies under a `not` requires nothing and is not expanded.
    std::vector<char> skip(nodes_.size(), 0);
    for (std::size_t i = nodes_.size(); i-- > 0;) {
        const Node& n = nodes_[i];
        if (!skip[i] && n.op != Op::Not) continue;
        if (n.a >= 0) skip[std::size_t(n.a)] = 1;
        if (n.b >= 0) skip[std::size_t(n.b)] = 1;
    }
    std::vector<Dnf> dnf(nodes_.size());
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
        const Node& n = nodes_[i];
        if (skip[i]) continue;
        switch (n.op) {
        case Op::Tag: dnf[i] = {{n.name}}; break;
        case Op::Not: dnf[i] = {{}}; break;
        case Op::Or: {
            Dnf a = std::move(dnf[std::size_t(n.a)]), b = std::move(dnf[std::size_t(n.b)]);
            for (Conj& c : b) {
                // `A or A or ...` stays one alternative.
                work += a.size() + 1;
                if (work > kMaxDnfWork) return too_much();
                if (std::find(a.begin(), a.end(), c) != a.end()) continue;
                if (a.size() == kMaxConjuncts) return too_many(a.size() + 1);
                a.push_back(std::move(c));
            }
            dnf[i] = std::move(a);
            break;
        }
        case Op::And: {
            Dnf a = std::move(dnf[std::size_t(n.a)]), b = std::move(dnf[std::size_t(n.b)]);
            // Both sides hold at most kMaxConjuncts: the product is bounded
            // before deduplication, and checked after it.
            if (a.size() == 1 && b.size() == 1) {
                // A chain `x and y and ...`: grow the larger conjunct in place.
                Conj& big = a[0].size() >= b[0].size() ? a[0] : b[0];
                const Conj& small = a[0].size() >= b[0].size() ? b[0] : a[0];
                for (int t : small) {
                    auto pos = std::lower_bound(big.begin(), big.end(), t);
                    if (pos == big.end() || *pos != t) big.insert(pos, t);
                }
                work += small.size() + 1;
                if (work > kMaxDnfWork) return too_much();
                if (big.size() > kMaxConjunctTags) return too_wide();
                dnf[i] = {std::move(big)};
                break;
            }
            Dnf r;
            r.reserve(a.size() * b.size());
            for (const Conj& x : a)
                for (const Conj& y : b) {
                    Conj c;
                    c.reserve(x.size() + y.size());
                    std::set_union(x.begin(), x.end(), y.begin(), y.end(), std::back_inserter(c));
                    work += c.size() + r.size() + 1;
                    if (work > kMaxDnfWork) return too_much();
                    if (c.size() > kMaxConjunctTags) return too_wide();
                    if (std::find(r.begin(), r.end(), c) == r.end()) r.push_back(std::move(c));
                }
            if (r.size() > kMaxConjuncts) return too_many(r.size());
            dnf[i] = std::move(r);
            break;
        }
        }
    }
    std::vector<char> used(names_.size(), 0);
    std::size_t distinct = 0;
    for (const Conj& c : dnf.back()) {
        std::vector<std::string> names;
        for (int t : c) {
            if (!used[std::size_t(t)]) {
                used[std::size_t(t)] = 1;
                if (++distinct > kMaxConjunctTags) return too_wide();
            }
            names.push_back(names_[std::size_t(t)]);
        }
        if (std::find(out.begin(), out.end(), names) == out.end()) out.push_back(std::move(names));
    }
    return out;
}

}  // namespace proclod
