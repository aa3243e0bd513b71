// The syntax of keep expressions (the LoD configuration's `keep`, paper
// §5.3): tokens, the syntax tree, and its parser. lod/keep.hpp has the
// language; lod/keep_expr.cpp checks and compiles the tree to bytecode.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace proclod {

/// Limits on a keep expression (reported as errors when exceeded).
inline constexpr std::size_t kKeepMaxNodes = 10000;  ///< syntax tree nodes
inline constexpr int kKeepMaxDepth = 200;            ///< nesting depth

namespace keep_syntax {

enum class T : std::uint8_t {
    End, Num, Str, Ident, LParen, RParen, Comma, Semi, Assign, Dot,
    Plus, Minus, Star, Slash, Percent, Lt, Le, Gt, Ge, EqEq, Ne,
    And, Or, Not,  // only as syntax tree operators; the lexer yields identifiers
};

enum class NK : std::uint8_t { Num, Str, Bool, Name, Unary, Binary, Call, Member, Method };

struct Node {
    NK kind = NK::Num;
    T op = T::End;                 ///< Unary / Binary operator
    std::uint32_t pos = 0;         ///< where the expression starts
    std::uint32_t op_pos = 0;      ///< operator, function or member name
    int height = 1;
    double num = 0.0;
    std::string text;              ///< name, string, function or member
    std::vector<std::uint32_t> kids;           ///< operands; Call: args; Member: base; Method: base, args
    std::vector<std::string> arg_names;        ///< per argument ("" when positional)
    std::vector<std::uint32_t> arg_pos;        ///< per argument: its name (or value) position
};

struct LetStmt {
    std::string name;
    std::uint32_t pos = 0;
    std::uint32_t body = 0;
};

struct Ast {
    std::vector<Node> nodes;
    std::vector<LetStmt> lets;
    std::uint32_t root = 0;
};

/// Whether `t` is one of the comparison operators (< <= > >= == !=).
inline bool is_comparison(T t) {
    return t == T::Lt || t == T::Le || t == T::Gt || t == T::Ge || t == T::EqEq || t == T::Ne;
}

/// Where a syntax error is reported: its byte offset in the text, and the message.
using ErrorSink = std::function<void(std::size_t, std::string)>;

/// Tokenizes and parses `text` into `out`. Stops at the first error, which
/// goes to `error`, and returns false; the tree is then incomplete.
bool parse(std::string_view text, Ast& out, const ErrorSink& error);

/// `s` in single quotes, for messages.
std::string quoted(std::string_view s);

}  // namespace keep_syntax
}  // namespace proclod
