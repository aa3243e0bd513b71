// The keep expression's lexer and recursive-descent parser (keep_syntax.hpp).
#include "grammar/keep_syntax.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>

namespace proclod::keep_syntax {

std::string quoted(std::string_view s) { return fmt::format("'{}'", s); }

namespace {

/// Where the lexer and the parser report their (first) error.
struct Reporter {
    const ErrorSink& sink;
    void error(std::size_t pos, std::string msg) { sink(pos, std::move(msg)); }
};

// ===========================================================================
// Lexer



struct Token {
    T kind = T::End;
    std::uint32_t pos = 0, len = 0;
    double num = 0.0;
    std::string text;  ///< identifier, unescaped string, or spelling
};

bool is_ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool is_ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

class Lexer {
public:
    Lexer(std::string_view text, Reporter& rep) : s_(text), rep_(rep) {}

    /// Tokens ending with End, or false after reporting the first error.
    bool run(std::vector<Token>& out) {
        for (;;) {
            skip_space();
            if (i_ >= s_.size()) {
                out.push_back({T::End, std::uint32_t(i_), 0, 0.0, {}});
                return true;
            }
            Token t;
            if (!next(t)) return false;
            out.push_back(std::move(t));
        }
    }

private:
    void skip_space() {
        while (i_ < s_.size()) {
            const char c = s_[i_];
            if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
                ++i_;
            } else if (c == '#' || (c == '/' && i_ + 1 < s_.size() && s_[i_ + 1] == '/')) {
                while (i_ < s_.size() && s_[i_] != '\n' && s_[i_] != '\r') ++i_;
            } else {
                break;
            }
        }
    }

    bool next(Token& t) {
        const char c = s_[i_];
        t.pos = std::uint32_t(i_);
        if (is_digit(c) || (c == '.' && i_ + 1 < s_.size() && is_digit(s_[i_ + 1]))) return number(t);
        if (is_ident_start(c)) {
            while (i_ < s_.size() && is_ident_char(s_[i_])) ++i_;
            return finish(t, T::Ident);
        }
        if (c == '"' || c == '\'') return string(t, c);
        return punct(t);
    }

    bool finish(Token& t, T kind) {
        t.kind = kind;
        t.len = std::uint32_t(i_ - t.pos);
        if (kind != T::Str) t.text = std::string(s_.substr(t.pos, t.len));
        return true;
    }

    bool number(Token& t) {
        auto digits = [&] { while (i_ < s_.size() && is_digit(s_[i_])) ++i_; };
        digits();
        if (i_ < s_.size() && s_[i_] == '.') { ++i_; digits(); }
        if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
            std::size_t j = i_ + 1;
            if (j < s_.size() && (s_[j] == '+' || s_[j] == '-')) ++j;
            if (j >= s_.size() || !is_digit(s_[j])) {
                rep_.error(t.pos, fmt::format("malformed number '{}'", s_.substr(t.pos, j - t.pos)));
                return false;
            }
            i_ = j;
            digits();
        }
        const char* first = s_.data() + t.pos;
        std::from_chars(first, s_.data() + i_, t.num);
        return finish(t, T::Num);
    }

    bool string(Token& t, char quote) {
        ++i_;
        while (i_ < s_.size() && s_[i_] != quote && s_[i_] != '\n') {
            if (s_[i_] == '\\' && i_ + 1 < s_.size() && s_[i_ + 1] != '\n') ++i_;  // \" and \\ stand for themselves
            t.text += s_[i_++];
        }
        if (i_ >= s_.size() || s_[i_] != quote) {
            rep_.error(t.pos, "unterminated string");
            return false;
        }
        ++i_;
        return finish(t, T::Str);
    }

    bool punct(Token& t) {
        static constexpr struct { const char* s; T kind; } kPunct[] = {
            {"<=", T::Le}, {">=", T::Ge}, {"==", T::EqEq}, {"!=", T::Ne}, {"(", T::LParen}, {")", T::RParen},
            {",", T::Comma}, {";", T::Semi}, {"=", T::Assign}, {".", T::Dot}, {"+", T::Plus}, {"-", T::Minus},
            {"*", T::Star}, {"/", T::Slash}, {"%", T::Percent}, {"<", T::Lt}, {">", T::Gt},
        };
        for (const auto& p : kPunct) {
            if (s_.substr(i_).starts_with(p.s)) {
                i_ += std::char_traits<char>::length(p.s);
                return finish(t, p.kind);
            }
        }
        bad_char(t.pos);
        return false;
    }

    void bad_char(std::size_t pos) {
        // Show the whole UTF-8 character, and the word for C-style operators.
        const unsigned char lead = static_cast<unsigned char>(s_[pos]);
        const std::size_t len = lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : lead >= 0xC0 ? 2 : 1;
        std::string msg = fmt::format("unexpected character '{}'", s_.substr(pos, len));
        if (lead == '!') msg += "; use 'not'";
        if (lead == '&') msg += "; use 'and'";
        if (lead == '|') msg += "; use 'or'";
        rep_.error(pos, std::move(msg));
    }

    std::string_view s_;
    Reporter& rep_;
    std::size_t i_ = 0;
};

// ===========================================================================
// Syntax tree and parser

constexpr int kNone = -1;

bool is_keyword(std::string_view s) {
    return s == "let" || s == "and" || s == "or" || s == "not" || s == "true" || s == "false";
}


/// Recursive descent; stops at the first error (later errors would mostly be
/// consequences of it).
class Parser {
public:
    Parser(std::vector<Token> toks, Reporter& rep, Ast& ast) : toks_(std::move(toks)), rep_(rep), ast_(ast) {}

    bool parse() {
        while (at_word("let")) {
            if (!let_stmt()) return false;
        }
        if (at(T::End))
            return fail(ast_.lets.empty() ? "empty keep expression"
                                          : "missing the final expression after the let bindings");
        const int root = expr();
        if (root == kNone) return false;
        ast_.root = std::uint32_t(root);
        if (at(T::Semi)) advance();
        if (at_word("let")) return fail("'let' bindings must come before the final expression");
        if (!at(T::End)) return fail("expected the end of the expression, got " + describe(cur()));
        return true;
    }

private:
    struct DepthGuard {
        int& depth;
        bool ok;
        explicit DepthGuard(int& d) : depth(d), ok(++d <= kKeepMaxDepth) {}
        ~DepthGuard() { --depth; }
    };

    const Token& cur() const { return toks_[i_]; }
    const Token& peek() const { return toks_[std::min(i_ + 1, toks_.size() - 1)]; }
    bool at(T k) const { return cur().kind == k; }
    bool at_word(std::string_view w) const { return at(T::Ident) && cur().text == w; }
    void advance() { if (i_ + 1 < toks_.size()) ++i_; }

    bool fail_at(std::size_t pos, std::string msg) {
        if (!failed_) rep_.error(pos, std::move(msg));
        failed_ = true;
        return false;
    }
    bool fail(std::string msg) { return fail_at(cur().pos, std::move(msg)); }
    int fail_deep() {
        fail(fmt::format("expression nested too deeply (more than {} levels)", kKeepMaxDepth));
        return kNone;
    }

    static std::string describe(const Token& t) {
        if (t.kind == T::End) return "the end of the text";
        if (t.kind == T::Str) return "a string";
        return quoted(t.text);
    }

    bool let_stmt() {
        advance();  // let
        if (!at(T::Ident) || is_keyword(cur().text)) return fail("expected a name after 'let', got " + describe(cur()));
        LetStmt let{cur().text, cur().pos, 0};
        advance();
        if (!at(T::Assign)) return fail(fmt::format("expected '=' after 'let {}', got {}", let.name, describe(cur())));
        advance();
        const int body = expr();
        if (body == kNone) return false;
        if (!at(T::Semi))
            return fail(fmt::format("expected ';' after the definition of '{}', got {}", let.name, describe(cur())));
        advance();
        let.body = std::uint32_t(body);
        ast_.lets.push_back(std::move(let));
        return true;
    }

    /// Adds a node after checking the size and depth limits.
    int make(Node n) {
        for (std::uint32_t k : n.kids) n.height = std::max(n.height, ast_.nodes[k].height + 1);
        if (ast_.nodes.size() >= kKeepMaxNodes) {
            fail_at(n.pos, fmt::format("keep expression too large (more than {} nodes)", kKeepMaxNodes));
            return kNone;
        }
        if (n.height > kKeepMaxDepth) {
            fail_at(n.op_pos, fmt::format("expression nested too deeply (more than {} levels)", kKeepMaxDepth));
            return kNone;
        }
        ast_.nodes.push_back(std::move(n));
        return int(ast_.nodes.size() - 1);
    }

    int binary(T op, std::uint32_t op_pos, int l, int r) {
        if (l == kNone || r == kNone) return kNone;
        Node n;
        n.kind = NK::Binary;
        n.op = op;
        n.pos = ast_.nodes[l].pos;
        n.op_pos = op_pos;
        n.kids = {std::uint32_t(l), std::uint32_t(r)};
        return make(std::move(n));
    }

    int unary(T op, std::uint32_t pos, int x) {
        if (x == kNone) return kNone;
        Node n;
        n.kind = NK::Unary;
        n.op = op;
        n.pos = n.op_pos = pos;
        n.kids = {std::uint32_t(x)};
        return make(std::move(n));
    }

    int expr() {
        DepthGuard g(depth_);
        if (!g.ok) return fail_deep();
        return or_expr();
    }

    int or_expr() {
        int l = and_expr();
        while (l != kNone && at_word("or")) {
            const std::uint32_t p = cur().pos;
            advance();
            l = binary(T::Or, p, l, and_expr());
        }
        return l;
    }

    int and_expr() {
        int l = not_expr();
        while (l != kNone && at_word("and")) {
            const std::uint32_t p = cur().pos;
            advance();
            l = binary(T::And, p, l, not_expr());
        }
        return l;
    }

    int not_expr() {
        if (!at_word("not")) return comparison();
        DepthGuard g(depth_);
        if (!g.ok) return fail_deep();
        const std::uint32_t p = cur().pos;
        advance();
        return unary(T::Not, p, not_expr());
    }

    int comparison() {
        const int l = additive();
        if (l == kNone || !is_comparison(cur().kind)) return l;
        const T op = cur().kind;
        const std::uint32_t p = cur().pos;
        advance();
        const int n = binary(op, p, l, additive());
        if (n != kNone && is_comparison(cur().kind)) {
            fail("comparisons cannot be chained; combine them with 'and'");
            return kNone;
        }
        return n;
    }

    int additive() {
        int l = multiplicative();
        while (l != kNone && (at(T::Plus) || at(T::Minus))) {
            const T op = cur().kind;
            const std::uint32_t p = cur().pos;
            advance();
            l = binary(op, p, l, multiplicative());
        }
        return l;
    }

    int multiplicative() {
        int l = prefix();
        while (l != kNone && (at(T::Star) || at(T::Slash) || at(T::Percent))) {
            const T op = cur().kind;
            const std::uint32_t p = cur().pos;
            advance();
            l = binary(op, p, l, prefix());
        }
        return l;
    }

    int prefix() {
        if (!at(T::Minus) && !at(T::Plus)) return postfix();
        DepthGuard g(depth_);
        if (!g.ok) return fail_deep();
        const T op = cur().kind;
        const std::uint32_t p = cur().pos;
        advance();
        return unary(op, p, prefix());
    }

    int postfix() {
        int base = primary();
        while (base != kNone && at(T::Dot)) {
            advance();
            if (!at(T::Ident)) {
                fail("expected a member name after '.', got " + describe(cur()));
                return kNone;
            }
            Node n;
            n.kind = NK::Member;
            n.pos = ast_.nodes[base].pos;
            n.op_pos = cur().pos;
            n.text = cur().text;
            n.kids = {std::uint32_t(base)};
            advance();
            if (at(T::LParen)) {
                n.kind = NK::Method;
                n.arg_names = {""};  // the base, so that argument lists line up with kids
                n.arg_pos = {n.pos};
                if (!arguments(n)) return kNone;
            }
            base = make(std::move(n));
        }
        return base;
    }

    int primary() {
        const Token& t = cur();
        Node n;
        n.pos = n.op_pos = t.pos;
        switch (t.kind) {
        case T::Num: n.kind = NK::Num; n.num = t.num; advance(); return make(std::move(n));
        case T::Str: n.kind = NK::Str; n.text = t.text; advance(); return make(std::move(n));
        case T::LParen: return parenthesised();
        case T::Ident: break;
        default: fail("expected an expression, got " + describe(t)); return kNone;
        }
        if (t.text == "true" || t.text == "false") {
            n.kind = NK::Bool;
            n.num = t.text == "true" ? 1.0 : 0.0;
            advance();
            return make(std::move(n));
        }
        if (is_keyword(t.text)) {
            fail("expected an expression, got " + describe(t));
            return kNone;
        }
        n.text = t.text;
        n.kind = NK::Name;
        advance();
        if (at(T::LParen)) {
            n.kind = NK::Call;
            if (!arguments(n)) return kNone;
        }
        return make(std::move(n));
    }

    int parenthesised() {
        advance();  // (
        const int e = expr();
        if (e == kNone) return kNone;
        if (!at(T::RParen)) {
            fail("expected ')', got " + describe(cur()));
            return kNone;
        }
        advance();
        return e;
    }

    /// Parses "(a, name = b, ...)" into n's kids (after any already there).
    bool arguments(Node& n) {
        advance();  // (
        if (at(T::RParen)) {
            advance();
            return true;
        }
        for (;;) {
            std::string name;
            std::uint32_t pos = cur().pos;
            if (at(T::Ident) && peek().kind == T::Assign) {
                name = cur().text;
                advance();
                advance();
            }
            const int e = expr();
            if (e == kNone) return false;
            n.kids.push_back(std::uint32_t(e));
            n.arg_names.push_back(std::move(name));
            n.arg_pos.push_back(pos);
            if (at(T::Comma)) {
                advance();
                continue;
            }
            if (at(T::RParen)) {
                advance();
                return true;
            }
            return fail("expected ',' or ')' in the argument list, got " + describe(cur()));
        }
    }

    std::vector<Token> toks_;
    Reporter& rep_;
    Ast& ast_;
    std::size_t i_ = 0;
    int depth_ = 0;
    bool failed_ = false;
};

}  // namespace

bool parse(std::string_view text, Ast& out, const ErrorSink& error) {
    Reporter rep{error};
    std::vector<Token> toks;
    if (!Lexer(text, rep).run(toks)) return false;
    return Parser(std::move(toks), rep, out).parse();
}

}  // namespace proclod::keep_syntax
