// Expression evaluation: Deriver::eval dispatches on the expression's kind
// to one handler per kind (operators, arrays, indices, case and stochastic
// values, names and calls); built-in functions and shape attributes have
// their own handlers (fn_*.cpp, queries.cpp) and tables (fn_table.cpp).
#include "interp/fns.hpp"
#include "interp/numbers.hpp"
#include "resolve/attr_value.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace proclod::interp {

using namespace ast;

namespace {

std::uint64_t splitmix(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

}  // namespace

double Deriver::rand01(Shape& s) {
    return double(splitmix(s.rng) >> 11) * (1.0 / 9007199254740992.0);
}

Value Deriver::attr_value(int id, Shape& s) {
    if (s.overrides)
        for (const auto& [aid, v] : *s.overrides)
            if (aid == id) return v;
    if (shared_.attr_overridden[id]) return shared_.attr_overrides[id];
    const AttrInfo& info = shared_.program.attrs[id];
    if (info.forward >= 0) return attr_value(info.forward, s);
    if (attr_state_[id] == 2) return attr_cache_[id];
    if (attr_state_[id] == 1) {
        shared_.diags.error(info.attr->loc, "attribute '" + info.qname + "' depends on itself");
        return Value(0.0);
    }
    // Lot attributes (from GeoJSON properties) override rule defaults.
    auto it = lot_.attributes.find(info.qname);
    attr_state_[id] = 1;
    Value v;
    // A lot attribute typed like the declaration: a text that does not fit
    // (a number attribute given "12 m") is said, and the default used.
    AttrText lot_value;
    std::string why;
    const bool from_lot = it != lot_.attributes.end() &&
                          parse_attr_text(it->second, declared_attr_type(shared_.program, id), lot_value, why);
    if (it != lot_.attributes.end() && !from_lot)
        shared_.diags.warning(SourceLoc{intern_path(lot_.name), 0, 0},
                              "lot attribute '" + info.qname + "' " + why + "; the rule default is used");
    if (from_lot) {
        v = lot_value.type == AttrType::Number ? Value(lot_value.number)
            : lot_value.type == AttrType::Bool ? Value(lot_value.boolean)
                                               : Value(lot_value.text);
    } else if (info.value) {
        v = eval(*info.value, initial_, Frame{});
    }
    attr_cache_[id] = v;
    attr_state_[id] = 2;
    return v;
}

namespace {

// ---- operators -----------------------------------------------------------------

Value arith(BinaryOp op, const Value& a, const Value& b) {
    if (op == BinaryOp::Add) {
        if (a.is_string() || b.is_string()) return Value(a.as_string() + b.as_string());
        return Value(a.as_float() + b.as_float());
    }
    double x = a.as_float(), y = b.as_float();
    switch (op) {
    case BinaryOp::Sub: return Value(x - y);
    case BinaryOp::Mul: return Value(x * y);
    case BinaryOp::Div: return Value(x / y);
    case BinaryOp::Mod: return Value(std::fmod(x, y));
    default: return Value(0.0);
    }
}

bool is_comparison(BinaryOp op) {
    switch (op) {
    case BinaryOp::Eq: case BinaryOp::Ne: case BinaryOp::Lt: case BinaryOp::Gt: case BinaryOp::Le:
    case BinaryOp::Ge: return true;
    default: return false;
    }
}

/// `op` is a comparison (is_comparison).
Value compare(BinaryOp op, const Value& a, const Value& b) {
    if (op == BinaryOp::Eq) return Value(a == b);
    if (op == BinaryOp::Ne) return Value(!(a == b));
    if (a.is_string() && b.is_string()) {
        int c = a.as_string().compare(b.as_string());
        if (op == BinaryOp::Lt) return Value(c < 0);
        if (op == BinaryOp::Gt) return Value(c > 0);
        if (op == BinaryOp::Le) return Value(c <= 0);
        return Value(c >= 0);
    }
    double x = a.as_float(), y = b.as_float();
    if (op == BinaryOp::Lt) return Value(x < y);
    if (op == BinaryOp::Gt) return Value(x > y);
    if (op == BinaryOp::Le) return Value(x <= y);
    return Value(x >= y);
}

// ---- literals and size markers ---------------------------------------------------

using ExprHandler = Value (*)(Deriver& d, const Expr& e, Shape& s, const Frame& f);

Value number_literal(Deriver&, const Expr& e, Shape&, const Frame&) { return Value(e.number); }
Value string_literal(Deriver&, const Expr& e, Shape&, const Frame&) { return Value(e.text); }
Value bool_literal(Deriver&, const Expr& e, Shape&, const Frame&) { return Value(e.boolean); }

/// 'x and ~x: the value of x (the operation that takes the size reads the marker).
Value size_marker(Deriver& d, const Expr& e, Shape& s, const Frame& f) { return d.eval(*e.kids[0], s, f); }

// ---- operators, applied -----------------------------------------------------------

Value unary_value(Deriver& d, const Expr& e, Shape& s, const Frame& f) {
    Value v = d.eval(*e.kids[0], s, f);
    if (e.unary_op == UnaryOp::Not) return Value(!v.as_bool());
    if (e.unary_op == UnaryOp::Neg) return Value(-v.as_float());
    return Value(v.as_float());
}

Value binary_value(Deriver& d, const Expr& e, Shape& s, const Frame& f) {
    const BinaryOp op = e.binary_op;
    if (!e.elementwise) {
        if (op == BinaryOp::And) return Value(d.eval(*e.kids[0], s, f).as_bool() && d.eval(*e.kids[1], s, f).as_bool());
        if (op == BinaryOp::Or) return Value(d.eval(*e.kids[0], s, f).as_bool() || d.eval(*e.kids[1], s, f).as_bool());
    }
    Value a = d.eval(*e.kids[0], s, f);
    Value b = d.eval(*e.kids[1], s, f);
    if (e.elementwise) {
        const Array& xs = a.as_array();
        Array r;
        r.reserve(xs.size());
        for (const Value& x : xs) r.push_back(is_comparison(op) ? compare(op, x, b) : arith(op, x, b));
        return Value(std::move(r));
    }
    if (is_comparison(op)) return compare(op, a, b);
    if (op == BinaryOp::Slice) return Value(Array{a, b});
    if (op == BinaryOp::Add && (a.is_string() || b.is_string())) {
        std::string x = a.as_string();
        if (!d.string_fits(x.size(), e.loc)) return Value(std::string());
        std::string y = b.as_string();
        if (!d.string_fits(x.size() + y.size(), e.loc)) return Value(std::string());
        return Value(x + y);
    }
    return arith(op, a, b);
}

// ---- arrays and indices --------------------------------------------------------

Value array_value(Deriver& d, const Expr& e, Shape& s, const Frame& f) {
    if (!d.array_fits(e.kids.size(), e.loc)) return Value(Array{});
    Array r;
    r.reserve(e.kids.size());
    for (const auto& k : e.kids) r.push_back(d.eval(*k, s, f));
    return Value(std::move(r));
}

Value index_value(Deriver& d, const Expr& e, Shape& s, const Frame& f) {
    Value a = d.eval(*e.kids[0], s, f);
    Value i = d.eval(*e.kids[1], s, f);
    const Array& xs = a.as_array();
    if (i.is_array()) {  // slice or boolean mask: return the selected elements
        Array r;
        const Array& ix = i.as_array();
        bool mask = !ix.empty() && ix.front().is_bool();
        if (mask) {
            for (std::size_t k = 0; k < ix.size() && k < xs.size(); ++k)
                if (ix[k].as_bool()) r.push_back(xs[k]);
        } else if (ix.size() == 2) {
            // [lo:hi], both included, clamped to the array; NaN selects nothing.
            const std::int64_t n = std::int64_t(xs.size());
            const std::optional<std::int64_t> lo = to_integer(ix[0].as_float(), 0, n),
                                              hi = to_integer(ix[1].as_float(), -1, n - 1);
            if (lo && hi)
                for (std::int64_t k = *lo; k <= *hi; ++k) r.push_back(xs[std::size_t(k)]);
        }
        return Value(std::move(r));
    }
    const std::optional<std::size_t> k = to_index(i.as_float(), xs.size());
    if (!k) {
        d.shared_.diags.error(e.loc, "array index " + i.as_string() + " is out of range (size " +
                                         std::to_string(xs.size()) + ")");
        return Value(0.0);
    }
    return xs[*k];
}

// ---- case and stochastic values ------------------------------------------------

Value case_value(Deriver& d, const Expr& e, Shape& s, const Frame& f) {
    std::size_t pairs = (e.kids.size() - 1) / 2;
    for (std::size_t i = 0; i < pairs; ++i)
        if (d.eval(*e.kids[2 * i], s, f).as_bool()) return d.eval(*e.kids[2 * i + 1], s, f);
    return d.eval(*e.kids.back(), s, f);
}

Value stochastic_value(Deriver& d, const Expr& e, Shape& s, const Frame& f) {
    double r = d.rand01(s) * 100.0, acc = 0.0;
    std::size_t pairs = (e.kids.size() - (e.has_else ? 1 : 0)) / 2;
    for (std::size_t i = 0; i < pairs; ++i) {
        acc += d.eval_float(*e.kids[2 * i], s, f);
        if (r < acc) return d.eval(*e.kids[2 * i + 1], s, f);
    }
    return e.has_else ? d.eval(*e.kids.back(), s, f) : Value(0.0);
}

// ---- names and calls -----------------------------------------------------------

/// The body of user function `id` with the arguments `f`.
Value call_function(Deriver& d, const Expr& e, int id, Shape& s, const Frame& f) {
    const FunctionInfo& fi = d.shared_.program.functions[id];
    if (++d.call_depth_ > 400) {
        --d.call_depth_;
        d.shared_.diags.error(e.loc, "function '" + fi.qname + "' recurses too deeply");
        d.aborted_ = true;
        return Value(0.0);
    }
    Value v = d.aborted_ ? Value(0.0) : d.eval(*fi.fn->body, s, f);
    --d.call_depth_;
    return v;
}

Value name_value(Deriver& d, const Expr& e, Shape& s, const Frame& f) {
    switch (e.res_kind) {
    case RefKind::Param: return e.res_index < f.count ? f.args[e.res_index] : Value(0.0);
    case RefKind::Attr: return d.attr_value(e.res_index, s);
    case RefKind::Function: return call_function(d, e, e.res_index, s, Frame{});
    case RefKind::Builtin: return query_handler(builtins::Query(e.res_index))(d, s);
    case RefKind::Missing: return Value(0.0);
    default: return Value(e.text);  // a keyword symbol
    }
}

Value call_value(Deriver& d, const Expr& e, Shape& s, const Frame& f) {
    if (e.res_kind != RefKind::Function && e.res_kind != RefKind::Builtin) return Value(0.0);
    std::vector<Value> args;
    args.reserve(e.kids.size());
    for (const auto& k : e.kids) args.push_back(d.eval(*k, s, f));
    if (e.res_kind == RefKind::Function)
        return call_function(d, e, e.res_index, s, Frame{args.data(), int(args.size())});
    return fn_handler(builtins::fn_info(e.res_index).fn)(d, e, s, args);
}

struct ExprRow {
    ExprKind kind;
    ExprHandler handler;
};

/// One row per ExprKind, in the order of the enum (checked below).
constexpr ExprRow kExprHandlers[] = {
    {ExprKind::Number, number_literal},
    {ExprKind::String, string_literal},
    {ExprKind::Bool, bool_literal},
    {ExprKind::Ident, name_value},
    {ExprKind::Call, call_value},
    {ExprKind::Unary, unary_value},
    {ExprKind::Binary, binary_value},
    {ExprKind::Array, array_value},
    {ExprKind::Index, index_value},
    {ExprKind::Relative, size_marker},
    {ExprKind::Floating, size_marker},
    {ExprKind::Case, case_value},
    {ExprKind::Stochastic, stochastic_value},
};

constexpr bool one_handler_per_kind_in_order() {
    for (std::size_t i = 0; i < std::size(kExprHandlers); ++i)
        if (kExprHandlers[i].kind != ExprKind(i) || kExprHandlers[i].handler == nullptr) return false;
    return std::size(kExprHandlers) == std::size_t(ExprKind::Stochastic) + 1;
}
static_assert(one_handler_per_kind_in_order(), "kExprHandlers needs one row per ast::ExprKind, in the order of the enum");

}  // namespace

Value Deriver::eval(const Expr& e, Shape& s, const Frame& f) {
    if (aborted_) return Value(0.0);
    if (++eval_steps_ > shared_.options.limits.max_eval_steps) {
        shared_.diags.error(e.loc, "expression evaluation limit of " + std::to_string(shared_.options.limits.max_eval_steps) +
                                       " steps reached for this lot (runaway recursion? raise it with "
                                       "--max-eval-steps); derivation of this lot stopped");
        aborted_ = true;
        return Value(0.0);
    }
    if (stack_exhausted(e.loc, false)) return Value(0.0);
    return kExprHandlers[std::size_t(e.kind)].handler(*this, e, s, f);
}

}  // namespace proclod::interp
