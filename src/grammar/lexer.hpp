// Lexer for the CGA dialect: UTF-8 or Latin-1 text to tokens with positions.
#pragma once

#include "proclod/diagnostics.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace proclod::grammar {

enum class Tok : unsigned char {
    End, Ident, Number, String,
    Arrow,      // -->
    LParen, RParen, LBrace, RBrace, LBracket, RBracket,
    Comma, Colon, Semicolon, Pipe, Star, Plus, Minus, Slash, Percent,
    Quote,      // '  (relative size)
    Tilde,      // ~  (floating size)
    Bang, Assign, Eq, Ne, Lt, Gt, Le, Ge, And, Or, At, Dot, Caret,
    Error,
};

const char* tok_name(Tok t);

struct Token {
    Tok kind = Tok::End;
    SourceLoc loc;
    std::string text;      ///< identifier name, unescaped string, or the spelling
    double number = 0.0;
    std::size_t offset = 0;   ///< byte offset of the token's first character
    std::size_t end = 0;      ///< byte offset just past the token
};

/// Converts `bytes` to UTF-8: valid UTF-8 is kept (a BOM is dropped),
/// every byte outside a valid sequence is read as Latin-1.
std::string to_utf8(std::string_view bytes);

/// The offset of the first byte that is not UTF-8 in a file that is UTF-8
/// elsewhere (it has a valid multi-byte sequence, or a BOM), or npos: such
/// a byte is a corruption, not Latin-1 text.
std::size_t stray_invalid_utf8(std::string_view bytes);

/// Splits UTF-8 `text` into tokens; the last token is End. Lexical errors are
/// reported to `diags` and produce Error tokens, and lexing goes on.
std::vector<Token> tokenize(std::string_view text, const std::string* file, Diagnostics& diags);

}  // namespace proclod::grammar
