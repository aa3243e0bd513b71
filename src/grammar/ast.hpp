// The abstract syntax tree of the CGA dialect.
//
// Every node keeps its source location. The parser fills the syntactic
// fields; the resolver (program.hpp) fills the `res_*` fields that bind names
// to rules, attributes, functions and built-ins, so the interpreter never
// looks a name up by string while deriving.
#pragma once

#include "proclod/diagnostics.hpp"

#include <memory>
#include <string>
#include <vector>

namespace proclod::ast {

enum class ExprKind : unsigned char {
    Number,      ///< number
    String,      ///< text (unescaped)
    Bool,        ///< boolean
    Ident,       ///< text = (possibly dotted) name: attr, const, param, function, query
    Call,        ///< text = function name, kids = arguments
    Unary,       ///< unary_op; kids[0]
    Binary,      ///< binary_op (elementwise for .+, .== ...); kids[0], kids[1]
    Array,       ///< kids = elements; rows > 0 for a 2D array written with ';'
    Index,       ///< kids[0][kids[1]] (kids[2] for a 2D index)
    Relative,    ///< 'kids[0]: relative to the scope size
    Floating,    ///< ~kids[0]: floating split size
    Case,        ///< kids = cond0, value0, cond1, value1, ..., elseValue
    Stochastic,  ///< kids = pct0, value0, ..., elseValue (has_else tells)
};

/// The prefix operators: -x, +x, !x.
enum class UnaryOp : unsigned char { Neg, Plus, Not };

/// The infix operators, loosest first, and the slice `a:b` of an index
/// (`xs[a:b]`). Each but Slice also has an element-wise form (`.+`, `.==`
/// ...), marked by Expr::elementwise.
enum class BinaryOp : unsigned char {
    Or, And,                 ///< ||  &&
    Eq, Ne,                  ///< ==  !=
    Lt, Gt, Le, Ge,          ///< <  >  <=  >=
    Add, Sub, Mul, Div, Mod, ///< +  -  *  /  %
    Slice,                   ///< :  (inside an index only)
};

/// How an operator is written ("-", "||", ":" ...), without the '.' of an
/// element-wise form.
constexpr const char* op_text(UnaryOp op) {
    switch (op) {
    case UnaryOp::Neg: return "-";
    case UnaryOp::Plus: return "+";
    case UnaryOp::Not: return "!";
    }
    return "?";
}
constexpr const char* op_text(BinaryOp op) {
    switch (op) {
    case BinaryOp::Or: return "||";
    case BinaryOp::And: return "&&";
    case BinaryOp::Eq: return "==";
    case BinaryOp::Ne: return "!=";
    case BinaryOp::Lt: return "<";
    case BinaryOp::Gt: return ">";
    case BinaryOp::Le: return "<=";
    case BinaryOp::Ge: return ">=";
    case BinaryOp::Add: return "+";
    case BinaryOp::Sub: return "-";
    case BinaryOp::Mul: return "*";
    case BinaryOp::Div: return "/";
    case BinaryOp::Mod: return "%";
    case BinaryOp::Slice: return ":";
    }
    return "?";
}

/// The parser's binding strength of a binary operator: a higher one binds
/// tighter (Slice 0, || 1 ... * / % 6).
constexpr int precedence(BinaryOp op) {
    switch (op) {
    case BinaryOp::Slice: return 0;
    case BinaryOp::Or: return 1;
    case BinaryOp::And: return 2;
    case BinaryOp::Eq: case BinaryOp::Ne: return 3;
    case BinaryOp::Lt: case BinaryOp::Gt: case BinaryOp::Le: case BinaryOp::Ge: return 4;
    case BinaryOp::Add: case BinaryOp::Sub: return 5;
    case BinaryOp::Mul: case BinaryOp::Div: case BinaryOp::Mod: return 6;
    }
    return 6;
}

/// What an identifier or call was bound to by the resolver.
enum class RefKind : unsigned char {
    Unresolved,
    Param,     ///< res_index = parameter slot of the enclosing rule/function
    Attr,      ///< res_index = attribute id in the Program
    Function,  ///< res_index = function id in the Program
    Builtin,   ///< res_index = built-in function or query id
    Local,     ///< res_index = local slot (reserved)
    Missing,   ///< refers into an import whose file is missing: evaluates to 0
};

struct Expr {
    ExprKind kind = ExprKind::Number;
    SourceLoc loc;
    double number = 0.0;
    bool boolean = false;
    bool has_else = false;  ///< Case / Stochastic
    UnaryOp unary_op = UnaryOp::Neg;    ///< Unary
    BinaryOp binary_op = BinaryOp::Add; ///< Binary
    bool elementwise = false;           ///< Binary: written with a leading '.' (.+, .==)
    int rows = 0;           ///< Array: rows of a 2D literal
    std::string text;
    std::vector<std::unique_ptr<Expr>> kids;

    RefKind res_kind = RefKind::Unresolved;
    int res_index = -1;
};
using ExprPtr = std::unique_ptr<Expr>;

struct Stmt;
using Seq = std::vector<Stmt>;

/// One entry of an operation block: `key : seq`, `key = seq`, or a nested
/// repeat group `{ ... }*` (group = true).
struct Part {
    SourceLoc loc;
    ExprPtr key;            ///< split size / comp selector / setback selector
    /// `length : depth : seq` (splitAndSetbackPerimeter): the section's depth.
    ExprPtr depth;
    bool merge = false;     ///< written with '=' (comp merge form) or '=:'
    bool connect = false;   ///< written with '=:' (merge = true too): one shape per connected set
    /// In the operation's second block, `op(...) { ... } { remainder : seq }`
    /// (splitAndSetbackPerimeter); these parts follow the first block's in Stmt::parts.
    bool second_block = false;
    Seq seq;
    bool group = false;
    bool group_repeat = false;  ///< the group was followed by '*'
    std::vector<Part> parts;    ///< group contents
};

struct Branch {
    ExprPtr cond;  ///< condition (Case) or percentage (Stochastic); null for else
    Seq seq;
};

enum class StmtKind : unsigned char {
    Call,        ///< operation or successor: name(args) [{ parts }[*]]
    Nil,         ///< NIL
    Push,        ///< [ body ]
    Case,        ///< case c: seq ... else: seq
    Stochastic,  ///< p%: seq ... else: seq
};

/// What a Call statement was bound to by the resolver.
enum class CallKind : unsigned char { Unresolved, Operation, Rule, Leaf };

struct Stmt {
    StmtKind kind = StmtKind::Call;
    SourceLoc loc;
    std::string name;
    bool has_parens = false;  ///< written name(...) rather than name
    bool dot = false;         ///< written name. (explicit leaf)
    std::vector<ExprPtr> args;
    bool has_block = false;
    bool repeat = false;      ///< block followed by '*'
    std::vector<Part> parts;
    Seq body;                 ///< Push contents
    std::vector<Branch> branches;
    bool has_else = false;

    CallKind res_kind = CallKind::Unresolved;
    int res_index = -1;       ///< operation id or rule id
    bool synthetic = false;   ///< added by the LoD rewriter (not in the parsed text)
    /// Import call with attribute values, `alias(attr = value, ...).Rule`:
    /// name is "alias.Rule"; the values hold for the rule's products.
    std::vector<std::pair<std::string, ExprPtr>> import_args;
    std::string import_alias;           ///< the alias part of name ("alias" of "alias.Rule.Sub")
    std::vector<int> import_arg_attrs;  ///< resolved attribute ids of import_args
};

struct Annotation {
    SourceLoc loc;
    std::string name;
    bool has_parens = false;
    std::string raw;   ///< argument text between the parentheses, as written
};

struct Param {
    SourceLoc loc;
    std::string type;  ///< optional declared type ("float", "string", "bool", "float[]"...)
    std::string name;
};

struct Rule {
    SourceLoc loc;
    std::vector<Annotation> annotations;
    std::string name;          ///< may be qualified (alias.Name) to extend an imported rule
    bool has_parens = false;
    std::vector<Param> params;
    Seq body;
};

struct Attr {
    SourceLoc loc;
    std::vector<Annotation> annotations;
    bool is_const = false;
    std::string name;
    ExprPtr value;
};

struct Function {
    SourceLoc loc;
    std::vector<Annotation> annotations;
    bool is_const = false;     ///< declared with 'const' (no parameters)
    std::string name;
    bool has_parens = false;
    std::vector<Param> params;
    ExprPtr body;
};

/// One entry of an import's override list.
struct ImportOverride {
    SourceLoc loc;
    std::string name;
    ExprPtr value;        ///< attr = value (null: protect only)
    bool is_rule = false; ///< extension --> seq
    Seq seq;
};

struct Import {
    SourceLoc loc;
    std::vector<Annotation> annotations;
    std::string alias;
    std::vector<std::string> styles;
    std::string path;              ///< as written
    bool has_overrides = false;    ///< a parenthesised list followed the path
    std::vector<ImportOverride> overrides;
};

enum class ItemKind : unsigned char { Version, Import, Attr, Function, Rule, Style };

/// A parsed rule file. `order` records the declarations in source order so
/// the pretty-printer reproduces the file's layout.
struct File {
    std::string path;
    std::string version;
    std::vector<Import> imports;
    std::vector<Attr> attrs;        ///< attr and const-valued declarations
    std::vector<Function> functions;
    std::vector<Rule> rules;
    std::vector<std::string> styles;
    std::vector<std::pair<ItemKind, int>> order;
};

}  // namespace proclod::ast
