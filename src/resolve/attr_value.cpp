// Typed, strict parsing of attribute values given as text.
#include "resolve/attr_value.hpp"

#include "core/text.hpp"
#include "resolve/builtins.hpp"

#include <charconv>
#include <cmath>

namespace proclod {

namespace {

using ast::BinaryOp;
using ast::Expr;
using ast::ExprKind;
using builtins::Fn;

AttrType builtin_result(Fn fn) {
    switch (fn) {
    case Fn::Rand: case Fn::Rint: case Fn::Floor: case Fn::Ceil: case Fn::Round: case Fn::Min: case Fn::Max:
    case Fn::Abs: case Fn::Sqrt: case Fn::Pow: case Fn::Exp: case Fn::Ln: case Fn::Log10: case Fn::Sin:
    case Fn::Cos: case Fn::Tan: case Fn::Asin: case Fn::Acos: case Fn::Atan: case Fn::Atan2: case Fn::Sign:
    case Fn::Clamp: case Fn::Fract: case Fn::Float: case Fn::Len: case Fn::Find: case Fn::Count:
        return AttrType::Number;
    case Fn::P: case Fn::IsNan: case Fn::IsInf: case Fn::Bool: case Fn::StartsWith: case Fn::EndsWith:
    case Fn::FileExists:
        return AttrType::Bool;
    case Fn::Str: case Fn::Substring: case Fn::Replace: case Fn::ToUpper: case Fn::ToLower: case Fn::Trim:
    case Fn::FileBasename: case Fn::FileName: case Fn::FileDirectory: case Fn::FileExtension:
        return AttrType::String;
    default:
        return AttrType::Unknown;
    }
}

// `depth` bounds the walk: a default value is user-sized, and attributes may
// name each other in a long chain (or a cycle the resolver reports).
AttrType type_of(const Program& program, const Expr& e, int depth) {
    if (depth > 64) return AttrType::Unknown;
    const auto kid = [&](std::size_t i) { return type_of(program, *e.kids[i], depth + 1); };
    switch (e.kind) {
    case ExprKind::Number: return AttrType::Number;
    case ExprKind::String: return AttrType::String;
    case ExprKind::Bool: return AttrType::Bool;
    case ExprKind::Unary: return e.unary_op == ast::UnaryOp::Not ? AttrType::Bool : AttrType::Number;
    case ExprKind::Binary: {
        if (e.elementwise || e.kids.size() != 2) return AttrType::Unknown;
        switch (e.binary_op) {
        case BinaryOp::Or: case BinaryOp::And: case BinaryOp::Eq: case BinaryOp::Ne: case BinaryOp::Lt:
        case BinaryOp::Gt: case BinaryOp::Le: case BinaryOp::Ge:
            return AttrType::Bool;
        case BinaryOp::Add: {
            const AttrType a = kid(0), b = kid(1);
            if (a == AttrType::String || b == AttrType::String) return AttrType::String;
            return a == AttrType::Number && b == AttrType::Number ? AttrType::Number : AttrType::Unknown;
        }
        case BinaryOp::Sub: case BinaryOp::Mul: case BinaryOp::Div: case BinaryOp::Mod: return AttrType::Number;
        default: return AttrType::Unknown;
        }
    }
    case ExprKind::Case:
    case ExprKind::Stochastic: {
        // The values: every second kid, and the else value last.
        AttrType t = AttrType::Unknown;
        bool first = true;
        for (std::size_t i = 1; i < e.kids.size(); i += 2) {
            const AttrType k = kid(i);
            if (first) t = k, first = false;
            else if (k != t) return AttrType::Unknown;
        }
        if (e.kids.size() % 2 == 1) {
            const AttrType k = kid(e.kids.size() - 1);
            if (first) t = k;
            else if (k != t) return AttrType::Unknown;
        }
        return t;
    }
    case ExprKind::Ident:
        if (e.res_kind == ast::RefKind::Attr && e.res_index >= 0 && std::size_t(e.res_index) < program.attrs.size()) {
            const AttrInfo& a = program.attrs[std::size_t(e.res_index)];
            return a.value ? type_of(program, *a.value, depth + 1) : AttrType::Unknown;
        }
        return AttrType::Unknown;
    case ExprKind::Call:
        if (e.res_kind == ast::RefKind::Builtin && e.res_index >= 0 && e.res_index < builtins::fn_count())
            return builtin_result(builtins::fn_info(e.res_index).fn);
        return AttrType::Unknown;
    default: return AttrType::Unknown;
    }
}

std::string quoted(std::string_view text) {
    constexpr std::size_t kMax = 80;
    std::string s(text.substr(0, kMax));
    for (char& c : s)
        if (static_cast<unsigned char>(c) < 0x20) c = '?';
    return "'" + s + (text.size() > kMax ? "...'" : "'");
}

}  // namespace

const char* attr_type_name(AttrType type) {
    switch (type) {
    case AttrType::Number: return "number";
    case AttrType::Bool: return "boolean";
    case AttrType::String: return "string";
    default: return "value";
    }
}

AttrType declared_attr_type(const Program& program, int id) {
    if (id < 0 || std::size_t(id) >= program.attrs.size()) return AttrType::Unknown;
    const AttrInfo& a = program.attrs[std::size_t(id)];
    return a.value ? type_of(program, *a.value, 0) : AttrType::Unknown;
}

bool parse_decimal_number(std::string_view t, double& out) {
    if (!is_decimal_number(t)) return false;
    const std::size_t start = t[0] == '+' || t[0] == '-' ? 1 : 0;
    double v = 0.0;
    const auto [end, ec] = std::from_chars(t.data() + start, t.data() + t.size(), v, std::chars_format::general);
    if (ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v)) return false;
    out = t[0] == '-' ? -v : v;
    return true;
}

bool parse_attr_text(std::string_view text, AttrType declared, AttrText& out, std::string& error) {
    out = AttrText{};
    double d = 0.0;
    switch (declared) {
    case AttrType::Number:
        if (!parse_decimal_number(text, d)) {
            error = "expects a number (a decimal such as 12 or -0.5e3), got " +
                    (text.empty() ? std::string("an empty value") : quoted(text));
            return false;
        }
        out.type = AttrType::Number;
        out.number = d;
        return true;
    case AttrType::Bool:
        if (text != "true" && text != "false") {
            error = "expects a boolean (true or false), got " +
                    (text.empty() ? std::string("an empty value") : quoted(text));
            return false;
        }
        out.type = AttrType::Bool;
        out.boolean = text == "true";
        return true;
    case AttrType::String: break;
    case AttrType::Unknown:
        if (parse_decimal_number(text, d)) {
            out.type = AttrType::Number;
            out.number = d;
            return true;
        }
        if (text == "true" || text == "false") {
            out.type = AttrType::Bool;
            out.boolean = text == "true";
            return true;
        }
        break;
    }
    out.type = AttrType::String;
    out.text = std::string(text.size() >= 2 && text.front() == '"' && text.back() == '"'
                               ? text.substr(1, text.size() - 2)
                               : text);
    return true;
}

}  // namespace proclod
