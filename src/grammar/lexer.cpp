// Lexer for the CGA dialect.
//
// Comments: // line, # line, /* block */. Identifiers may be dotted
// (scope.sx, alias.Rule); a dot that is not followed by an identifier
// character is its own token (the leaf marker in `Volume.`). Columns count
// Unicode code points, so positions match what an editor shows.
#include "grammar/lexer.hpp"

#include <cmath>
#include <cstdlib>

namespace proclod::grammar {

const char* tok_name(Tok t) {
    switch (t) {
    case Tok::End: return "end of file";
    case Tok::Ident: return "identifier";
    case Tok::Number: return "number";
    case Tok::String: return "string";
    case Tok::Arrow: return "'-->'";
    case Tok::LParen: return "'('";
    case Tok::RParen: return "')'";
    case Tok::LBrace: return "'{'";
    case Tok::RBrace: return "'}'";
    case Tok::LBracket: return "'['";
    case Tok::RBracket: return "']'";
    case Tok::Comma: return "','";
    case Tok::Colon: return "':'";
    case Tok::Semicolon: return "';'";
    case Tok::Pipe: return "'|'";
    case Tok::Star: return "'*'";
    case Tok::Plus: return "'+'";
    case Tok::Minus: return "'-'";
    case Tok::Slash: return "'/'";
    case Tok::Percent: return "'%'";
    case Tok::Quote: return "'''";
    case Tok::Tilde: return "'~'";
    case Tok::Bang: return "'!'";
    case Tok::Assign: return "'='";
    case Tok::Eq: return "'=='";
    case Tok::Ne: return "'!='";
    case Tok::Lt: return "'<'";
    case Tok::Gt: return "'>'";
    case Tok::Le: return "'<='";
    case Tok::Ge: return "'>='";
    case Tok::And: return "'&&'";
    case Tok::Or: return "'||'";
    case Tok::At: return "'@'";
    case Tok::Dot: return "'.'";
    case Tok::Caret: return "'^'";
    case Tok::Error: return "invalid character";
    }
    return "token";
}

static bool valid_utf8(std::string_view s) {
    for (std::size_t i = 0; i < s.size();) {
        unsigned char c = static_cast<unsigned char>(s[i]);
        int n = c < 0x80 ? 0 : (c & 0xE0) == 0xC0 ? 1 : (c & 0xF0) == 0xE0 ? 2 : (c & 0xF8) == 0xF0 ? 3 : -1;
        if (n < 0 || (n == 1 && c < 0xC2)) return false;
        if (n > 0 && i + std::size_t(n) >= s.size()) return false;
        for (int k = 1; k <= n; ++k)
            if ((static_cast<unsigned char>(s[i + k]) >> 6) != 2) return false;
        i += std::size_t(n) + 1;
    }
    return true;
}

std::size_t stray_invalid_utf8(std::string_view s) {
    bool multibyte = false;
    std::size_t first_bad = std::string_view::npos;
    for (std::size_t i = 0; i < s.size();) {
        unsigned char c = static_cast<unsigned char>(s[i]);
        int n = c < 0x80 ? 0 : (c & 0xE0) == 0xC0 ? 1 : (c & 0xF0) == 0xE0 ? 2 : (c & 0xF8) == 0xF0 ? 3 : -1;
        bool ok = n >= 0 && !(n == 1 && c < 0xC2);
        for (int k = 1; ok && k <= n; ++k) ok = i + k < s.size() && (static_cast<unsigned char>(s[i + k]) >> 6) == 2;
        if (!ok) {
            if (first_bad == std::string_view::npos) first_bad = i;
            ++i;
            continue;
        }
        multibyte |= n > 0;
        i += std::size_t(n) + 1;
    }
    return multibyte ? first_bad : std::string_view::npos;
}

std::string to_utf8(std::string_view bytes) {
    if (bytes.size() >= 3 && bytes.substr(0, 3) == "\xEF\xBB\xBF") bytes.remove_prefix(3);
    if (valid_utf8(bytes)) return std::string(bytes);
    // Valid UTF-8 sequences are kept; every other byte is read as Latin-1
    // (a Latin-1 file converts whole, a UTF-8 file with a stray byte keeps
    // its other characters).
    std::string out;
    out.reserve(bytes.size() + bytes.size() / 8);
    for (std::size_t i = 0; i < bytes.size();) {
        unsigned char c = static_cast<unsigned char>(bytes[i]);
        int n = c < 0x80 ? 0 : (c & 0xE0) == 0xC0 ? 1 : (c & 0xF0) == 0xE0 ? 2 : (c & 0xF8) == 0xF0 ? 3 : -1;
        bool ok = n > 0 && !(n == 1 && c < 0xC2);
        for (int k = 1; ok && k <= n; ++k)
            ok = i + k < bytes.size() && (static_cast<unsigned char>(bytes[i + k]) >> 6) == 2;
        if (c < 0x80) {
            out += char(c);
            ++i;
        } else if (ok) {
            out.append(bytes.substr(i, std::size_t(n) + 1));
            i += std::size_t(n) + 1;
        } else {
            out += char(0xC0 | (c >> 6));
            out += char(0x80 | (c & 0x3F));
            ++i;
        }
    }
    return out;
}

namespace {

bool ident_start(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || (static_cast<unsigned char>(c) >= 0x80);
}
bool ident_char(char c) { return ident_start(c) || (c >= '0' && c <= '9'); }

/// A C1 control character (U+0080..U+009F) at `at`: invisible, never part
/// of a name (a Latin-1 file's bytes 0x80..0x9F read as these).
bool c1_control_at(std::string_view s, std::size_t at) {
    return at + 1 < s.size() && static_cast<unsigned char>(s[at]) == 0xC2 &&
           static_cast<unsigned char>(s[at + 1]) >= 0x80 && static_cast<unsigned char>(s[at + 1]) < 0xA0;
}
bool digit(char c) { return c >= '0' && c <= '9'; }

class Lexer {
public:
    Lexer(std::string_view text, const std::string* file, Diagnostics& diags)
        : s_(text), file_(file), diags_(diags) {}

    std::vector<Token> run() {
        std::vector<Token> out;
        out.reserve(s_.size() / 3 + 1);
        for (;;) {
            skip_space_and_comments();
            Token t;
            t.loc = here();
            t.offset = i_;
            if (i_ >= s_.size()) {
                t.kind = Tok::End;
                t.end = i_;
                out.push_back(std::move(t));
                return out;
            }
            lex_one(t);
            t.end = i_;
            out.push_back(std::move(t));
        }
    }

private:
    SourceLoc here() const { return SourceLoc{file_, line_, col_}; }

    void advance() {
        if (i_ >= s_.size()) return;
        char c = s_[i_++];
        // "\n", "\r\n" and a lone "\r" (old Mac files) each end a line.
        if (c == '\n' || (c == '\r' && peek() != '\n')) {
            ++line_;
            col_ = 1;
        } else if (c == '\r') {
            // the '\n' that follows ends the line
        } else if ((static_cast<unsigned char>(c) >> 6) != 2) {
            ++col_;  // count code points, not continuation bytes
        }
    }
    char peek(std::size_t k = 0) const { return i_ + k < s_.size() ? s_[i_ + k] : '\0'; }
    bool at_line_end() const { return peek() == '\n' || peek() == '\r'; }

    /// Bytes of a no-break space at `at`: U+00A0 (text pasted from web pages)
    /// or U+FEFF (a byte order mark left where files were joined); 0 if none.
    /// Both are space, and end a name: inside one they would print as
    /// invisible parts of it.
    std::size_t space_mark_at(std::size_t at) const {
        const auto b = [&](std::size_t k) { return at + k < s_.size() ? static_cast<unsigned char>(s_[at + k]) : 0u; };
        if (b(0) == 0xC2 && b(1) == 0xA0) return 2;
        if (b(0) == 0xEF && b(1) == 0xBB && b(2) == 0xBF) return 3;
        return 0;
    }

    void skip_space_and_comments() {
        for (;;) {
            char c = peek();
            if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v') {
                advance();
            } else if (c == '/' && peek(1) == '/') {
                while (i_ < s_.size() && !at_line_end()) advance();
            } else if (c == '#') {
                while (i_ < s_.size() && !at_line_end()) advance();
            } else if (c == '/' && peek(1) == '*') {
                SourceLoc start = here();
                advance();
                advance();
                while (i_ < s_.size() && !(peek() == '*' && peek(1) == '/')) advance();
                if (i_ >= s_.size()) {
                    diags_.error(start, "unterminated block comment");
                } else {
                    advance();
                    advance();
                }
            } else if (const std::size_t n = space_mark_at(i_)) {
                for (std::size_t k = 0; k < n; ++k) advance();
            } else {
                return;
            }
        }
    }

    void lex_one(Token& t) {
        char c = peek();
        if (ident_start(c) && !c1_control_at(s_, i_)) return lex_ident(t);
        if (digit(c) || (c == '.' && digit(peek(1)))) return lex_number(t);
        if (c == '"') return lex_string(t);
        auto one = [&](Tok k) {
            t.kind = k;
            t.text.assign(1, c);
            advance();
        };
        auto two = [&](Tok k) {
            t.kind = k;
            t.text = std::string(s_.substr(i_, 2));
            advance();
            advance();
        };
        switch (c) {
        case '-':
            if (peek(1) == '-' && peek(2) == '>') {
                t.kind = Tok::Arrow;
                t.text = "-->";
                advance(); advance(); advance();
                return;
            }
            return one(Tok::Minus);
        case '(': return one(Tok::LParen);
        case ')': return one(Tok::RParen);
        case '{': return one(Tok::LBrace);
        case '}': return one(Tok::RBrace);
        case '[': return one(Tok::LBracket);
        case ']': return one(Tok::RBracket);
        case ',': return one(Tok::Comma);
        case ':': return one(Tok::Colon);
        case ';': return one(Tok::Semicolon);
        case '|': return peek(1) == '|' ? two(Tok::Or) : one(Tok::Pipe);
        case '&':
            if (peek(1) == '&') return two(Tok::And);
            break;
        case '*': return one(Tok::Star);
        case '+': return one(Tok::Plus);
        case '/': return one(Tok::Slash);
        case '%': return one(Tok::Percent);
        case '\'': return one(Tok::Quote);
        case '~': return one(Tok::Tilde);
        case '!': return peek(1) == '=' ? two(Tok::Ne) : one(Tok::Bang);
        case '=': return peek(1) == '=' ? two(Tok::Eq) : one(Tok::Assign);
        case '<': return peek(1) == '=' ? two(Tok::Le) : one(Tok::Lt);
        case '>': return peek(1) == '=' ? two(Tok::Ge) : one(Tok::Gt);
        case '@': return one(Tok::At);
        case '.': return one(Tok::Dot);
        case '^': return one(Tok::Caret);
        default: break;
        }
        // Invalid character: report it once, then skip the whole code point.
        t.kind = Tok::Error;
        std::size_t start = i_;
        advance();
        while (i_ < s_.size() && (static_cast<unsigned char>(peek()) >> 6) == 2) advance();
        t.text = std::string(s_.substr(start, i_ - start));
        diags_.error(t.loc, "unexpected character '" + t.text + "'");
    }

    void lex_ident(Token& t) {
        t.kind = Tok::Ident;
        std::size_t start = i_;
        for (;;) {
            while (ident_char(peek()) && !space_mark_at(i_) && !c1_control_at(s_, i_)) advance();
            // A dot continues the name only when an identifier follows it.
            if (peek() == '.' && ident_start(peek(1)) && !space_mark_at(i_ + 1) && !c1_control_at(s_, i_ + 1)) {
                advance();
                continue;
            }
            break;
        }
        t.text = std::string(s_.substr(start, i_ - start));
    }

    void lex_number(Token& t) {
        t.kind = Tok::Number;
        std::size_t start = i_;
        while (digit(peek())) advance();
        if (peek() == '.' && digit(peek(1))) {
            advance();
            while (digit(peek())) advance();
        } else if (peek() == '.' && !ident_start(peek(1)) && peek(1) != '.') {
            // "1." is a number with an empty fraction, unless a name follows.
            advance();
        }
        if ((peek() == 'e' || peek() == 'E') &&
            (digit(peek(1)) || ((peek(1) == '-' || peek(1) == '+') && digit(peek(2))))) {
            advance();
            if (peek() == '-' || peek() == '+') advance();
            while (digit(peek())) advance();
        }
        t.text = std::string(s_.substr(start, i_ - start));
        t.number = std::strtod(t.text.c_str(), nullptr);
        if (!std::isfinite(t.number)) diags_.error(t.loc, "number '" + t.text + "' is out of range");
    }

    void lex_string(Token& t) {
        t.kind = Tok::String;
        advance();  // opening quote
        std::string value;
        for (;;) {
            if (i_ >= s_.size()) {
                diags_.error(t.loc, "unterminated string");
                break;
            }
            char c = peek();
            if (c == '"') {
                advance();
                break;
            }
            if (c == '\n' || c == '\r') {
                diags_.error(t.loc, "unterminated string (newline in string)");
                break;
            }
            if (c == '\\') {
                advance();
                char e = peek();
                advance();
                switch (e) {
                case 'n': value += '\n'; break;
                case 't': value += '\t'; break;
                case 'r': value += '\r'; break;
                case '"': value += '"'; break;
                case '\\': value += '\\'; break;
                default: value += '\\'; value += e; break;  // keep unknown escapes (Windows paths)
                }
                continue;
            }
            value += c;
            advance();
        }
        t.text = std::move(value);
    }

    std::string_view s_;
    const std::string* file_;
    Diagnostics& diags_;
    std::size_t i_ = 0;
    int line_ = 1;
    int col_ = 1;
};

}  // namespace

std::vector<Token> tokenize(std::string_view text, const std::string* file, Diagnostics& diags) {
    return Lexer(text, file, diags).run();
}

}  // namespace proclod::grammar
