// Recursive-descent parser for CGA, the CityEngine rule language.
//
// Grammar sketch (CityEngine CGA):
//   file     := { annotation* decl }
//   decl     := 'version' STRING | 'import' id ['(' ids ')'] ':' STRING ['(' overrides ')']
//             | 'attr' id '=' value | 'const' id ['(' params ')'] '=' value
//             | id ['(' params ')'] '=' value              (function)
//             | id ['(' params ')'] '-->' body             (rule)
//   body     := seq | case-chain | stochastic-chain
//   seq      := { stmt }
//   stmt     := 'NIL' | '[' seq ']' | id ['(' args ')'] ['{' parts '}' ['*']] ['.']
//   parts    := part { '|' part };  part := key (':' | '=') seq | '{' parts '}' ['*']
//   value    := 'case' expr ':' value {'case' ...} 'else' ':' value
//             | NUMBER '%' ':' value {...} ['else' ':' value] | expr
// Expressions use C-like precedence: || && (== !=) (< > <= >=) (+ -) (* / %) unary.
// Errors throw an internal ParseError caught per declaration; the parser then
// skips to the next declaration so one run reports several errors.
// Nesting (brackets, parentheses, blocks, chains, unary operators) is limited
// to kMaxNesting levels and an expression's tree to kMaxExprHeight levels, so
// a generated or corrupted file is an error, not a stack overflow here or in
// the passes that walk the tree.
#include "grammar/parser.hpp"
#include "core/files.hpp"

#include "grammar/lexer.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

namespace proclod {

using namespace ast;
using grammar::Tok;
using grammar::Token;

namespace {

struct ParseError {
    ParseError(SourceLoc l, std::string m) : loc(l), message(std::move(m)) {}
    SourceLoc loc;
    std::string message;
    SourceLoc note_loc;  ///< with `note`: where the construct left open began
    std::string note;
};

constexpr int kMaxNesting = 256;
constexpr int kMaxExprHeight = 1024;

/// Height of an expression tree (1 for a leaf). Trees are built at most
/// kMaxExprHeight high, so the recursion is bounded.
int expr_height(const ast::Expr& e) {
    int h = 0;
    for (const ast::ExprPtr& k : e.kids)
        if (k) h = std::max(h, expr_height(*k));
    return h + 1;
}

class Parser {
public:
    Parser(std::vector<Token> toks, std::string_view text, Diagnostics& diags)
        : t_(std::move(toks)), text_(text), diags_(diags) {}

    void parse_file(File& f) {
        while (!at(Tok::End)) {
            std::size_t start = p_;
            try {
                parse_decl(f);
            } catch (const ParseError& e) {
                diags_.error(e.loc, e.message);
                if (!e.note.empty()) diags_.note(e.note_loc, e.note);
                recover(start);
            }
        }
    }

private:
    // ---- token helpers -------------------------------------------------
    const Token& cur() const { return t_[p_]; }
    const Token& ahead(std::size_t k) const { return t_[std::min(p_ + k, t_.size() - 1)]; }
    bool at(Tok k) const { return cur().kind == k; }
    bool at_ident(std::string_view s) const { return at(Tok::Ident) && cur().text == s; }
    const Token& take() {
        const Token& t = t_[p_];
        if (p_ + 1 < t_.size()) ++p_;
        return t;
    }
    bool accept(Tok k) {
        if (!at(k)) return false;
        take();
        return true;
    }
    [[noreturn]] void fail(const std::string& what) const {
        std::string found = at(Tok::End) ? "end of file"
                            : at(Tok::Error) ? "invalid character"
                                             : "'" + cur().text + "'";
        throw ParseError{cur().loc, "expected " + what + ", found " + found};
    }
    const Token& expect(Tok k, const char* what) {
        if (!at(k)) fail(what);
        return take();
    }
    /// Like fail(), with a note at the bracket the construct opened with.
    [[noreturn]] void fail_open(const std::string& what, const Token& open) const {
        try {
            fail(what);
        } catch (ParseError& e) {
            e.note_loc = open.loc;
            e.note = "to match this '" + open.text + "'";
            throw;
        }
    }
    const Token& expect_closing(Tok k, const char* what, const Token& open) {
        if (!at(k)) fail_open(what, open);
        return take();
    }

    /// One level of nesting while alive; beyond kMaxNesting levels, an error.
    class Nest {
    public:
        Nest(Parser& parser, const SourceLoc& loc) : parser_(parser) {
            if (parser_.depth_ >= kMaxNesting)
                throw ParseError{loc, "nested too deeply (more than " + std::to_string(kMaxNesting) +
                                          " levels of brackets, parentheses, blocks and chains)"};
            ++parser_.depth_;
        }
        ~Nest() { --parser_.depth_; }
        Nest(const Nest&) = delete;
        Nest& operator=(const Nest&) = delete;

    private:
        Parser& parser_;
    };

    /// Checks the height of an expression built by a loop (operator chains, indexes).
    static void check_height(int height, const SourceLoc& loc) {
        if (height > kMaxExprHeight)
            throw ParseError{loc, "expression nested too deeply (more than " + std::to_string(kMaxExprHeight) +
                                      " levels of operators; split it with intermediate functions)"};
    }
    std::string expect_ident(const char* what) { return expect(Tok::Ident, what).text; }

    static bool is_keyword(std::string_view s) {
        return s == "attr" || s == "const" || s == "import" || s == "version" || s == "style" ||
               s == "case" || s == "else";
    }

    /// Index just past the parenthesised group starting at `i` (t_[i] is '('),
    /// or of the '-->' or end where an unclosed group stops; `closed` says which.
    std::size_t skip_parens(std::size_t i, bool* closed = nullptr) const {
        int depth = 0;
        if (closed) *closed = false;
        for (; i < t_.size(); ++i) {
            Tok k = t_[i].kind;
            if (k == Tok::LParen) ++depth;
            else if (k == Tok::RParen && --depth == 0) {
                if (closed) *closed = true;
                return i + 1;
            } else if (k == Tok::End || k == Tok::Arrow) return i;
        }
        return i;
    }

    /// True when a declaration starts at token index i.
    bool decl_start(std::size_t i) const {
        const Token& t = t_[i];
        if (t.kind == Tok::At) return true;
        if (t.kind != Tok::Ident) return false;
        if (t.text == "attr" || t.text == "const" || t.text == "import" || t.text == "version" ||
            t.text == "style")
            return true;
        if (t.text == "start" && i + 1 < t_.size() && t_[i + 1].kind == Tok::Ident && decl_start(i + 1))
            return true;
        if (t.text == "case" || t.text == "else" || t.text == "NIL") return false;
        std::size_t j = i + 1;
        if (j < t_.size() && t_[j].kind == Tok::LParen) {
            // `name(...` whose ')' is missing before a later '-->' is an
            // operation with an unclosed argument list, not a declaration,
            // unless it begins a line with that '-->' on the same line (a
            // rule whose parameter list is unclosed).
            bool closed = false;
            j = skip_parens(j, &closed);
            const bool line_start = i == 0 || t_[i - 1].loc.line != t.loc.line;
            if (!closed && !(line_start && t_[j].kind == Tok::Arrow && t_[j].loc.line == t.loc.line)) return false;
        }
        if (j >= t_.size()) return false;
        return t_[j].kind == Tok::Arrow || t_[j].kind == Tok::Assign;
    }

    /// After an error in the declaration that began at `start`: resume at the
    /// first later declaration that begins a line (tokens the failed
    /// declaration consumed may belong to the next one), else at the next
    /// declaration start outside brackets.
    void recover(std::size_t start) {
        for (std::size_t i = start + 1; i + 1 < t_.size(); ++i) {
            bool line_start = t_[i].loc.line != t_[i - 1].loc.line;
            if (line_start && decl_start(i)) {
                p_ = i;
                return;
            }
        }
        if (p_ == start) take();
        int depth = 0;
        while (!at(Tok::End)) {
            if (at(Tok::LBrace) || at(Tok::LParen) || at(Tok::LBracket)) ++depth;
            if (at(Tok::RBrace) || at(Tok::RParen) || at(Tok::RBracket)) depth = std::max(0, depth - 1);
            if (depth == 0 && decl_start(p_)) return;
            take();
        }
    }

    // ---- declarations --------------------------------------------------
    std::vector<Annotation> parse_annotations() {
        std::vector<Annotation> out;
        while (at(Tok::At)) {
            Annotation a;
            a.loc = take().loc;
            a.name = expect_ident("annotation name");
            if (at(Tok::LParen)) {
                a.has_parens = true;
                std::size_t open = p_;
                std::size_t close = skip_parens(open);
                if (close == open || t_[close - 1].kind != Tok::RParen)
                    throw ParseError{t_[open].loc, "unbalanced parentheses in annotation @" + a.name};
                a.raw = std::string(text_.substr(t_[open].end, t_[close - 1].offset - t_[open].end));
                p_ = close;
            }
            out.push_back(std::move(a));
        }
        return out;
    }

    void parse_decl(File& f) { parse_decl_with(f, parse_annotations()); }

    void parse_decl_with(File& f, std::vector<Annotation> annotations) {
        if (at(Tok::End)) {
            if (!annotations.empty())
                throw ParseError{annotations.back().loc, "annotation without a declaration"};
            return;
        }
        if (!at(Tok::Ident)) fail("a declaration (rule, attr, const, function or import)");
        const std::string& kw = cur().text;
        if (kw == "version") {
            take();
            f.version = expect(Tok::String, "version string").text;
            f.order.emplace_back(ItemKind::Version, 0);
        } else if (kw == "import") {
            f.imports.push_back(parse_import(std::move(annotations)));
            f.order.emplace_back(ItemKind::Import, int(f.imports.size()) - 1);
        } else if (kw == "style") {
            take();
            f.styles.push_back(expect_ident("style name"));
            f.order.emplace_back(ItemKind::Style, int(f.styles.size()) - 1);
        } else if (kw == "attr") {
            Attr a;
            a.loc = take().loc;
            a.annotations = std::move(annotations);
            a.name = expect_ident("attribute name");
            expect(Tok::Assign, "'=' after the attribute name");
            a.value = parse_value();
            f.attrs.push_back(std::move(a));
            f.order.emplace_back(ItemKind::Attr, int(f.attrs.size()) - 1);
        } else if (kw == "const") {
            SourceLoc loc = take().loc;
            std::string name = expect_ident("constant name");
            if (at(Tok::LParen)) {
                Function fn;
                fn.loc = loc;
                fn.annotations = std::move(annotations);
                fn.is_const = true;
                fn.name = std::move(name);
                fn.has_parens = true;
                fn.params = parse_params();
                expect(Tok::Assign, "'=' after the function parameters");
                fn.body = parse_value();
                f.functions.push_back(std::move(fn));
                f.order.emplace_back(ItemKind::Function, int(f.functions.size()) - 1);
            } else {
                Attr a;
                a.loc = loc;
                a.annotations = std::move(annotations);
                a.is_const = true;
                a.name = std::move(name);
                expect(Tok::Assign, "'=' after the constant name");
                a.value = parse_value();
                f.attrs.push_back(std::move(a));
                f.order.emplace_back(ItemKind::Attr, int(f.attrs.size()) - 1);
            }
        } else if (kw == "start" && ahead(1).kind == Tok::Ident && decl_start(p_ + 1)) {
            // Old CGA marks the start rule with a 'start' modifier: `start Lot -->`.
            take();
            Annotation a;
            a.loc = cur().loc;
            a.name = "StartRule";
            annotations.push_back(std::move(a));
            parse_decl_with(f, std::move(annotations));
        } else {
            if (is_keyword(kw)) fail("a declaration");
            SourceLoc loc = cur().loc;
            std::string name = take().text;
            bool parens = false;
            std::vector<Param> params;
            if (at(Tok::LParen)) {
                parens = true;
                params = parse_params();
            }
            if (accept(Tok::Arrow)) {
                Rule r;
                r.loc = loc;
                r.annotations = std::move(annotations);
                r.name = std::move(name);
                r.has_parens = parens;
                r.params = std::move(params);
                r.body = parse_body();
                if (!at(Tok::End) && !decl_start(p_)) fail("an operation, a successor or the next declaration");
                f.rules.push_back(std::move(r));
                f.order.emplace_back(ItemKind::Rule, int(f.rules.size()) - 1);
            } else if (accept(Tok::Assign)) {
                Function fn;
                fn.loc = loc;
                fn.annotations = std::move(annotations);
                fn.name = std::move(name);
                fn.has_parens = parens;
                fn.params = std::move(params);
                fn.body = parse_value();
                f.functions.push_back(std::move(fn));
                f.order.emplace_back(ItemKind::Function, int(f.functions.size()) - 1);
            } else {
                fail("'-->' (rule) or '=' (function) after '" + name + "'");
            }
        }
    }

    std::vector<Param> parse_params() {
        std::vector<Param> out;
        const Token& open = expect(Tok::LParen, "'('");
        if (accept(Tok::RParen)) return out;
        for (;;) {
            Param prm;
            prm.loc = cur().loc;
            std::string first = expect_ident("parameter name");
            if (at(Tok::LBracket) && ahead(1).kind == Tok::RBracket) {  // float[] x
                take();
                take();
                first += "[]";
            }
            if (at(Tok::Ident)) {
                prm.type = std::move(first);
                prm.name = take().text;
            } else {
                prm.name = std::move(first);
            }
            out.push_back(std::move(prm));
            if (accept(Tok::RParen)) return out;
            expect_closing(Tok::Comma, "',' or ')' in the parameter list", open);
        }
    }

    Import parse_import(std::vector<Annotation> annotations) {
        Import im;
        im.loc = take().loc;
        im.annotations = std::move(annotations);
        im.alias = expect_ident("import prefix");
        if (accept(Tok::LParen)) {
            if (!accept(Tok::RParen)) {
                for (;;) {
                    im.styles.push_back(expect_ident("style name"));
                    if (accept(Tok::RParen)) break;
                    expect(Tok::Comma, "',' or ')'");
                }
            }
        }
        expect(Tok::Colon, "':' after the import prefix");
        im.path = expect(Tok::String, "the imported file's path (a string)").text;
        if (accept(Tok::LParen)) {
            im.has_overrides = true;
            if (accept(Tok::RParen)) return im;
            for (;;) {
                ImportOverride o;
                o.loc = cur().loc;
                o.name = expect_ident("attribute or rule name");
                if (accept(Tok::Assign)) {
                    o.value = parse_value();
                } else if (accept(Tok::Arrow)) {
                    o.is_rule = true;
                    o.seq = parse_seq();
                }
                im.overrides.push_back(std::move(o));
                if (accept(Tok::RParen)) break;
                expect(Tok::Comma, "',' or ')' in the import list");
            }
        }
        return im;
    }

    // ---- rule bodies -----------------------------------------------------
    bool at_stochastic() const {
        return at(Tok::Number) && ahead(1).kind == Tok::Percent && ahead(2).kind == Tok::Colon;
    }

    Seq parse_body() { return parse_seq(); }

    Seq parse_seq() {
        Seq seq;
        for (;;) {
            // A chain nests only at the start of a sequence; after other
            // statements, 'case' continues the enclosing chain.
            if (at_ident("case")) {
                if (seq.empty()) seq.push_back(parse_case_stmt());
                return seq;
            }
            if (at_stochastic()) {
                if (seq.empty()) seq.push_back(parse_stochastic_stmt());
                return seq;
            }
            if (at(Tok::Ident)) {
                if (cur().text == "else") return seq;
                if (decl_start(p_)) return seq;
                seq.push_back(parse_call_stmt());
                continue;
            }
            if (at(Tok::LBracket)) {
                Stmt s;
                s.kind = StmtKind::Push;
                const Token& open = take();
                s.loc = open.loc;
                {
                    Nest nest(*this, open.loc);
                    s.body = parse_seq();
                }
                expect_closing(Tok::RBracket, "']' closing '['", open);
                seq.push_back(std::move(s));
                continue;
            }
            if (at(Tok::Error)) {
                take();
                continue;
            }
            return seq;
        }
    }

    Stmt parse_case_stmt() {
        Stmt s;
        s.kind = StmtKind::Case;
        s.loc = cur().loc;
        Nest nest(*this, s.loc);
        while (at_ident("case")) {
            take();
            Branch b;
            b.cond = parse_expr();
            expect(Tok::Colon, "':' after the case condition");
            b.seq = parse_seq();
            s.branches.push_back(std::move(b));
        }
        if (!at_ident("else")) fail("'case' or 'else' (a conditional rule needs an else branch)");
        take();
        expect(Tok::Colon, "':' after else");
        Branch b;
        b.seq = parse_seq();
        s.branches.push_back(std::move(b));
        s.has_else = true;
        return s;
    }

    Stmt parse_stochastic_stmt() {
        Stmt s;
        s.kind = StmtKind::Stochastic;
        s.loc = cur().loc;
        Nest nest(*this, s.loc);
        while (at_stochastic()) {
            Branch b;
            b.cond = number_expr(take());
            take();  // %
            take();  // :
            b.seq = parse_seq();
            s.branches.push_back(std::move(b));
        }
        if (at_ident("else")) {
            take();
            expect(Tok::Colon, "':' after else");
            Branch b;
            b.seq = parse_seq();
            s.branches.push_back(std::move(b));
            s.has_else = true;
        }
        return s;
    }

    Stmt parse_call_stmt() {
        Stmt s;
        s.kind = StmtKind::Call;
        s.loc = cur().loc;
        s.name = take().text;
        if (s.name == "NIL") {
            s.kind = StmtKind::Nil;
            return s;
        }
        if (at(Tok::LParen) && ahead(1).kind == Tok::Ident && ahead(2).kind == Tok::Assign &&
            s.name.find('.') == std::string::npos) {
            parse_import_call(s);
            return s;
        }
        if (at(Tok::LParen)) {
            s.has_parens = true;
            s.args = parse_args();
        }
        if (at(Tok::LBrace)) {
            s.has_block = true;
            const Token& open = take();
            {
                Nest nest(*this, open.loc);
                s.parts = parse_parts();
            }
            expect_closing(Tok::RBrace, "'}' closing the operation block", open);
            if (accept(Tok::Star)) s.repeat = true;
            // A second block: splitAndSetbackPerimeter(...) { ... } { remainder : ... }.
            if (at(Tok::LBrace)) {
                const Token& open2 = take();
                std::vector<Part> more;
                {
                    Nest nest(*this, open2.loc);
                    more = parse_parts();
                }
                expect_closing(Tok::RBrace, "'}' closing the operation's second block", open2);
                for (Part& p : more) {
                    p.second_block = true;
                    s.parts.push_back(std::move(p));
                }
            }
        }
        if (at(Tok::Dot)) {
            take();
            s.dot = true;
        }
        return s;
    }

    /// `alias(attr = value, ...).Rule[(args)]`: a rule of an import derived
    /// with some of the import's attributes set (CGA's dynamic imports).
    void parse_import_call(Stmt& s) {
        take();  // (
        for (;;) {
            std::string attr = expect_ident("an attribute name in the import's attribute list");
            expect(Tok::Assign, "'=' after the attribute name");
            s.import_args.emplace_back(std::move(attr), parse_value());
            if (accept(Tok::RParen)) break;
            expect(Tok::Comma, "',' or ')' in the import's attribute list");
        }
        expect(Tok::Dot, "'.' and a rule name after the import's attributes");
        s.import_alias = s.name;
        s.name += "." + expect_ident("a rule name after the import's attributes");
        if (at(Tok::LParen)) {
            s.has_parens = true;
            s.args = parse_args();
        }
    }

    std::vector<Part> parse_parts() {
        std::vector<Part> parts;
        if (at(Tok::RBrace)) return parts;
        for (;;) {
            parts.push_back(parse_part());
            if (!accept(Tok::Pipe)) return parts;
        }
    }

    Part parse_part() {
        Part part;
        part.loc = cur().loc;
        if (at(Tok::LBrace)) {
            const Token& open = take();
            part.group = true;
            {
                Nest nest(*this, open.loc);
                part.parts = parse_parts();
            }
            expect_closing(Tok::RBrace, "'}' closing the repeat group", open);
            if (accept(Tok::Star)) part.group_repeat = true;
            return part;
        }
        if (at(Tok::Ident)) {
            // A part without a key: `scatter(...) { Rule }`.
            std::size_t j = p_ + 1;
            if (t_[j].kind == Tok::LParen) j = skip_parens(j);
            Tok k = t_[j].kind;
            if (k == Tok::Pipe || k == Tok::RBrace || k == Tok::Ident || k == Tok::LBracket || k == Tok::Dot) {
                part.seq = parse_seq();
                return part;
            }
        }
        part.key = parse_expr();
        if (accept(Tok::Assign)) {
            part.merge = true;
            // '=:' (comp's connecting operator) lexes as '=' then ':'.
            if (accept(Tok::Colon)) part.connect = true;
        } else {
            expect(Tok::Colon, "':' after the split size or component selector");
            if (at_part_depth()) {
                part.depth = parse_expr();
                expect(Tok::Colon, "':' after the section's setback depth");
            }
        }
        part.seq = parse_seq();
        return part;
    }

    /// After `length :`, whether a depth and a second ':' follow
    /// (`length : depth : seq`): a ':' before the part ends, outside
    /// brackets, where the part's sequence does not start a case or
    /// stochastic chain (whose branches have colons of their own).
    bool at_part_depth() const {
        if (at_ident("case") || at_stochastic() || at(Tok::LBracket)) return false;
        int depth = 0;
        for (std::size_t i = p_; i < t_.size(); ++i) {
            const Tok k = t_[i].kind;
            // A declaration ends the (unclosed) block: no depth.
            if (i > p_ && decl_start(i)) return false;
            if (k == Tok::LParen || k == Tok::LBracket || k == Tok::LBrace) ++depth;
            else if (k == Tok::RParen || k == Tok::RBracket || k == Tok::RBrace) {
                if (--depth < 0) return false;
            } else if (depth == 0 && (k == Tok::Pipe || k == Tok::End || k == Tok::Arrow)) return false;
            else if (depth == 0 && k == Tok::Colon) return true;
        }
        return false;
    }

    std::vector<ExprPtr> parse_args() {
        std::vector<ExprPtr> args;
        const Token& open = expect(Tok::LParen, "'('");
        if (accept(Tok::RParen)) return args;
        Nest nest(*this, open.loc);
        for (;;) {
            args.push_back(parse_value());
            if (accept(Tok::RParen)) return args;
            expect_closing(Tok::Comma, "',' or ')' in the argument list", open);
        }
    }

    // ---- expressions -----------------------------------------------------
    static ExprPtr make(ExprKind k, SourceLoc loc) {
        auto e = std::make_unique<Expr>();
        e->kind = k;
        e->loc = loc;
        return e;
    }
    static ExprPtr number_expr(const Token& t) {
        ExprPtr e = make(ExprKind::Number, t.loc);
        e->number = t.number;
        e->text = t.text;
        return e;
    }

    /// A value: a case chain, a stochastic chain, or an expression.
    ExprPtr parse_value() {
        if (at_ident("case")) {
            Nest nest(*this, cur().loc);
            ExprPtr e = make(ExprKind::Case, cur().loc);
            while (at_ident("case")) {
                take();
                e->kids.push_back(parse_expr());
                expect(Tok::Colon, "':' after the case condition");
                e->kids.push_back(parse_value());
            }
            if (!at_ident("else")) fail("'case' or 'else'");
            take();
            expect(Tok::Colon, "':' after else");
            e->kids.push_back(parse_value());
            e->has_else = true;
            return e;
        }
        if (at_stochastic()) {
            Nest nest(*this, cur().loc);
            ExprPtr e = make(ExprKind::Stochastic, cur().loc);
            while (at_stochastic()) {
                e->kids.push_back(number_expr(take()));
                take();
                take();
                e->kids.push_back(parse_value());
            }
            if (at_ident("else")) {
                take();
                expect(Tok::Colon, "':' after else");
                e->kids.push_back(parse_value());
                e->has_else = true;
            }
            return e;
        }
        return parse_expr();
    }

    ExprPtr parse_expr() { return parse_binary(0); }

    /// The binary operator token `k` spells, if it is one.
    static bool binary_op_of(Tok k, BinaryOp& op) {
        switch (k) {
        case Tok::Or: op = BinaryOp::Or; return true;
        case Tok::And: op = BinaryOp::And; return true;
        case Tok::Eq: op = BinaryOp::Eq; return true;
        case Tok::Ne: op = BinaryOp::Ne; return true;
        case Tok::Lt: op = BinaryOp::Lt; return true;
        case Tok::Gt: op = BinaryOp::Gt; return true;
        case Tok::Le: op = BinaryOp::Le; return true;
        case Tok::Ge: op = BinaryOp::Ge; return true;
        case Tok::Plus: op = BinaryOp::Add; return true;
        case Tok::Minus: op = BinaryOp::Sub; return true;
        case Tok::Star: op = BinaryOp::Mul; return true;
        case Tok::Slash: op = BinaryOp::Div; return true;
        case Tok::Percent: op = BinaryOp::Mod; return true;
        default: return false;
        }
    }

    ExprPtr parse_binary(int min_prec) {
        ExprPtr lhs = parse_unary();
        int height = 0;  // of lhs, once the chain has begun
        for (;;) {
            // '.==', '.*' ...: element-wise array operators.
            BinaryOp bop = BinaryOp::Add;
            bool elementwise = at(Tok::Dot) && binary_op_of(ahead(1).kind, bop);
            if (!elementwise && !binary_op_of(cur().kind, bop)) return lhs;
            if (precedence(bop) < min_prec) return lhs;
            // '%' directly followed by ':' ends a stochastic percentage, not a modulo.
            if (at(Tok::Percent) && ahead(1).kind == Tok::Colon) return lhs;
            if (elementwise) take();
            const Token& op = take();
            ExprPtr e = make(ExprKind::Binary, op.loc);
            e->binary_op = bop;
            e->elementwise = elementwise;
            e->kids.push_back(std::move(lhs));
            e->kids.push_back(parse_binary(precedence(bop) + 1));
            // a + b + c ... is built by this loop, not by recursion: its height is checked.
            if (height == 0) height = expr_height(*e->kids[0]);
            height = std::max(height, expr_height(*e->kids[1])) + 1;
            check_height(height, e->loc);
            lhs = std::move(e);
        }
    }

    ExprPtr parse_unary() {
        if (at(Tok::Minus) || at(Tok::Plus) || at(Tok::Bang)) {
            const Token& op = take();
            Nest nest(*this, op.loc);
            ExprPtr e = make(ExprKind::Unary, op.loc);
            e->unary_op = op.kind == Tok::Minus ? UnaryOp::Neg : op.kind == Tok::Plus ? UnaryOp::Plus : UnaryOp::Not;
            e->kids.push_back(parse_unary());
            return e;
        }
        if (at(Tok::Quote) || at(Tok::Tilde)) {
            const Token& op = take();
            Nest nest(*this, op.loc);
            ExprPtr e = make(op.kind == Tok::Quote ? ExprKind::Relative : ExprKind::Floating, op.loc);
            e->kids.push_back(parse_unary());
            return e;
        }
        return parse_postfix(parse_primary());
    }

    ExprPtr parse_postfix(ExprPtr e) {
        int height = 0;
        while (at(Tok::LBracket)) {
            const Token& open = take();
            Nest nest(*this, open.loc);
            ExprPtr ix = make(ExprKind::Index, open.loc);
            ix->kids.push_back(std::move(e));
            ix->kids.push_back(parse_index_item());
            if (accept(Tok::Comma)) ix->kids.push_back(parse_index_item());
            expect_closing(Tok::RBracket, "']' closing the index", open);
            // a[0][0][0] ... is built by this loop: its height is checked.
            if (height == 0) height = expr_height(*ix->kids[0]);
            for (std::size_t k = 1; k < ix->kids.size(); ++k) height = std::max(height, expr_height(*ix->kids[k]));
            check_height(++height, ix->loc);
            e = std::move(ix);
        }
        return e;
    }

    /// An index or a slice `a:b` (the slice is a Binary ':').
    ExprPtr parse_index_item() {
        ExprPtr e = parse_expr();
        if (at(Tok::Colon)) {
            ExprPtr r = make(ExprKind::Binary, take().loc);
            r->binary_op = BinaryOp::Slice;
            r->kids.push_back(std::move(e));
            r->kids.push_back(parse_expr());
            return r;
        }
        return e;
    }

    ExprPtr parse_primary() {
        const Token& t = cur();
        switch (t.kind) {
        case Tok::Number: return number_expr(take());
        case Tok::String: {
            ExprPtr e = make(ExprKind::String, t.loc);
            e->text = take().text;
            return e;
        }
        case Tok::LParen: {
            const Token& open = take();
            Nest nest(*this, open.loc);
            ExprPtr e = parse_value();
            expect_closing(Tok::RParen, "')'", open);
            return e;
        }
        case Tok::LBracket: return parse_array();
        case Tok::Ident: {
            if (t.text == "true" || t.text == "false") {
                ExprPtr e = make(ExprKind::Bool, t.loc);
                e->boolean = t.text == "true";
                take();
                return e;
            }
            if (t.text == "case" || t.text == "else") fail("an expression");
            SourceLoc loc = t.loc;
            std::string name = take().text;
            if (at(Tok::LParen)) {
                ExprPtr e = make(ExprKind::Call, loc);
                e->text = std::move(name);
                e->kids = parse_args();
                return e;
            }
            ExprPtr e = make(ExprKind::Ident, loc);
            e->text = std::move(name);
            return e;
        }
        default: fail("an expression");
        }
    }

    ExprPtr parse_array() {
        const Token& open = take();
        ExprPtr e = make(ExprKind::Array, open.loc);
        if (accept(Tok::RBracket)) return e;
        Nest nest(*this, open.loc);
        int rows = 0;
        std::size_t row_start = 0, width = 0;  // a 2D literal's rows must all be `width` long
        bool ragged = false;
        SourceLoc ragged_at;
        const auto end_row = [&](const SourceLoc& at) {
            const std::size_t n = e->kids.size() - row_start;
            if (rows == 0) width = n;
            else if (n != width && !ragged) {
                ragged = true;
                ragged_at = at;
            }
            row_start = e->kids.size();
        };
        for (;;) {
            e->kids.push_back(parse_expr());
            if (accept(Tok::Comma)) continue;
            if (accept(Tok::Semicolon)) {
                end_row(e->kids.back()->loc);  // the row's last element
                ++rows;
                continue;
            }
            if (rows > 0) end_row(e->kids.back()->loc);
            expect_closing(Tok::RBracket, "',' or ']' in the array", open);
            break;
        }
        if (ragged)
            diags_.error(ragged_at, "the rows of a 2D array must all have the same length (the first has " +
                                        std::to_string(width) + ")");
        e->rows = rows > 0 ? rows + 1 : 0;
        return e;
    }

    std::vector<Token> t_;
    std::string_view text_;
    Diagnostics& diags_;
    std::size_t p_ = 0;
    int depth_ = 0;  ///< current nesting (see Nest)
};

}  // namespace

std::unique_ptr<File> parse_source(std::string_view text, const std::string& path, Diagnostics& diags) {
    auto file = std::make_unique<File>();
    file->path = path;
    const std::string* interned = intern_path(path);
    if (const std::size_t bad = grammar::stray_invalid_utf8(text); bad != std::string_view::npos) {
        // Where it is, counted like the lexer: "\n", "\r\n" or "\r" end a line.
        SourceLoc loc{interned, 1, 1};
        for (std::size_t i = 0; i < bad; ++i) {
            const char c = text[i];
            if (c == '\n' || (c == '\r' && (i + 1 >= text.size() || text[i + 1] != '\n'))) {
                ++loc.line;
                loc.column = 1;
            } else if (c != '\r' && (static_cast<unsigned char>(c) >> 6) != 2) {
                ++loc.column;
            }
        }
        static const char* hex = "0123456789ABCDEF";
        const unsigned char b = static_cast<unsigned char>(text[bad]);
        diags.error(loc, std::string("invalid UTF-8 byte 0x") + hex[b >> 4] + hex[b & 15] +
                             " (the file is UTF-8 elsewhere; save it as UTF-8)");
    }
    std::string utf8 = grammar::to_utf8(text);
    std::vector<Token> toks = grammar::tokenize(utf8, interned, diags);
    Parser(std::move(toks), utf8, diags).parse_file(*file);
    return file;
}

std::unique_ptr<File> parse_file(const std::string& path, Diagnostics& diags, std::uint64_t max_input_bytes) {
    std::string text, why;
    if (!read_input_file(path, text, why, max_input_bytes)) {
        diags.error(SourceLoc{intern_path(path), 0, 0}, "rule file " + why);
        return nullptr;
    }
    return parse_source(text, path, diags);
}

}  // namespace proclod
