// Keep expressions (paper §5.3, "programmable interface"): the checker and
// compiler to register bytecode, and the interpreter (the lexer and parser
// are grammar/keep_parser.cpp).
//
// Pipeline: text -> tokens -> syntax tree (limits on size and depth) ->
// checked bytecode over a flat slot array [constants | bindings | temps].
// The compiler folds constant sub-expressions, allocates temporaries as a
// stack (the result of a sub-expression lands in the lowest free slot), and
// resolves every name, type and criterion parameter, so the interpreter is a
// plain switch over instructions with no checks left.
#include "grammar/keep_syntax.hpp"
#include "grammar/tag_expr.hpp"
#include "core/names.hpp"
#include "lod/keep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <unordered_map>

namespace proclod {

namespace {

// ===========================================================================
// Diagnostics plumbing

/// Maps byte offsets to locations and counts this compilation's errors (the
/// Diagnostics may already hold errors from elsewhere).
struct Reporter {
    std::string_view text;
    const std::function<SourceLoc(std::size_t)>& locate;
    Diagnostics& diags;
    int errors = 0;

    SourceLoc loc(std::size_t pos) const {
        pos = std::min(pos, text.size());
        if (locate) return locate(pos);
        return keep_text_locator(text.substr(0, pos), SourceLoc{nullptr, 1, 1})(pos);
    }
    void error(std::size_t pos, std::string msg) {
        ++errors;
        diags.error(loc(pos), std::move(msg));
    }
    void warning(std::size_t pos, std::string msg) { diags.warning(loc(pos), std::move(msg)); }
    void note(std::size_t pos, std::string msg) { diags.note(loc(pos), std::move(msg)); }
};

using keep_syntax::Ast;
using keep_syntax::is_comparison;
using keep_syntax::LetStmt;
using keep_syntax::NK;
using keep_syntax::Node;
using keep_syntax::quoted;
using keep_syntax::T;

/// "; did you mean 'x'?" (the nearest near name, nearest_names) or nothing.
std::string suggestion(std::string_view name, std::span<const std::string> candidates) {
    return did_you_mean(nearest_names(name, candidates, 1));
}

// ===========================================================================
// Instruction set

enum class Op : std::uint8_t {
    // pure: folded at compile time when every operand is constant
    Mov, Add, Sub, Mul, Div, Mod, Neg, Lt, Le, Gt, Ge, Eq, Ne, Not, Truthy,
    Min, Max, Abs, Floor, Ceil, Sqrt, Clamp, Lerp,
    // control
    Jump, JumpIfFalse, JumpIfTrue,
    // product and camera queries
    CenterX, CenterY, CenterZ, SizeX, SizeY, SizeZ, Radius, CamX, CamY, CamZ, CamDist, HasTag, HasFocus,
    // criteria
    DistanceLoD, ScreenSizeLoD, SilhouetteLoD, SemanticLoD, SemanticDistLoD, ScreenErrorLoD, FrustumLoD,
    Count
};

constexpr const char* kOpNames[] = {
    "mov", "add", "sub", "mul", "div", "mod", "neg", "lt", "le", "gt", "ge", "eq", "ne", "not", "truthy",
    "min", "max", "abs", "floor", "ceil", "sqrt", "clamp", "lerp",
    "jump", "jump_if_false", "jump_if_true",
    "center.x", "center.y", "center.z", "size.x", "size.y", "size.z", "radius", "camera.x", "camera.y",
    "camera.z", "distance", "has_tag", "has_focus",
    "Distance_LoD", "ScreenSize_LoD", "Silhouette_LoD", "Semantic_LoD", "SemanticDist_LoD", "ScreenError_LoD",
    "Frustum_LoD",
};
static_assert(std::size(kOpNames) == std::size_t(Op::Count));

bool is_pure(Op op) { return op <= Op::Lerp; }

/// Number of slot operands an instruction reads (for the listing).
int arity(Op op) {
    switch (op) {
    case Op::Mov: case Op::Neg: case Op::Not: case Op::Truthy: case Op::Abs: case Op::Floor: case Op::Ceil:
    case Op::Sqrt: case Op::JumpIfFalse: case Op::JumpIfTrue: case Op::SemanticLoD: case Op::ScreenErrorLoD:
        return 1;
    case Op::Clamp: case Op::Lerp: case Op::SilhouetteLoD: return 3;
    case Op::DistanceLoD: case Op::ScreenSizeLoD: case Op::SemanticDistLoD: return 2;
    default: return is_pure(op) ? 2 : 0;
    }
}

bool uses_camera_op(Op op) {
    return (op >= Op::CamX && op <= Op::CamDist) || op == Op::DistanceLoD || op == Op::ScreenSizeLoD ||
           op == Op::SilhouetteLoD || op == Op::ScreenErrorLoD || op == Op::FrustumLoD;
}

double truth(double x) { return x != 0.0 ? 1.0 : 0.0; }  // NaN is true, as in C

double apply(Op op, double a, double b, double c) {
    switch (op) {
    case Op::Mov: return a;
    case Op::Add: return a + b;
    case Op::Sub: return a - b;
    case Op::Mul: return a * b;
    case Op::Div: return a / b;
    case Op::Mod: return std::fmod(a, b);
    case Op::Neg: return -a;
    case Op::Lt: return a < b ? 1.0 : 0.0;
    case Op::Le: return a <= b ? 1.0 : 0.0;
    case Op::Gt: return a > b ? 1.0 : 0.0;
    case Op::Ge: return a >= b ? 1.0 : 0.0;
    case Op::Eq: return a == b ? 1.0 : 0.0;
    case Op::Ne: return a != b ? 1.0 : 0.0;
    case Op::Not: return 1.0 - truth(a);
    case Op::Truthy: return truth(a);
    case Op::Min: return std::fmin(a, b);
    case Op::Max: return std::fmax(a, b);
    case Op::Abs: return std::abs(a);
    case Op::Floor: return std::floor(a);
    case Op::Ceil: return std::ceil(a);
    case Op::Sqrt: return std::sqrt(a);
    case Op::Clamp: return std::fmin(std::fmax(a, b), c);
    case Op::Lerp: return a + (b - a) * c;
    default: return 0.0;
    }
}

// ===========================================================================
// Built-in tables

enum class Ty : std::uint8_t { Error, Number, Bool, Vec, String, Camera, Prod, Focus };

const char* type_name(Ty t) {
    switch (t) {
    case Ty::Error: return "an error";
    case Ty::Number: return "a number";
    case Ty::Bool: return "a boolean";
    case Ty::Vec: return "a vector";
    case Ty::String: return "a string";
    case Ty::Camera: return "the camera";
    case Ty::Prod: return "the product";
    case Ty::Focus: return "a focus";
    }
    return "?";
}

bool numeric(Ty t) { return t == Ty::Number || t == Ty::Bool; }

enum class PK : std::uint8_t { Camera, Prod, Focus, Number };

struct ParamSpec {
    const char* name = "";
    PK kind = PK::Number;
    bool has_default = false;
    double def = 0.0;
};

struct CriterionSpec {
    const char* name;
    Op op;
    std::array<ParamSpec, 5> params;
    int count;
    int smaller = -1, larger = -1;  ///< thresholds expected in this order (warned when constant and not)
};

constexpr ParamSpec kCam{"camera", PK::Camera}, kProd{"prod", PK::Prod}, kFocus{"focus", PK::Focus};
constexpr ParamSpec num(const char* name) { return {name, PK::Number}; }

const CriterionSpec kCriteria[] = {
    {"Distance_LoD", Op::DistanceLoD, {kCam, kProd, num("min_dist"), num("max_dist")}, 4, 2, 3},
    {"ScreenSize_LoD", Op::ScreenSizeLoD, {kCam, kProd, num("full_px"), num("min_px")}, 4, 3, 2},
    {"Silhouette_LoD", Op::SilhouetteLoD, {kCam, kProd, num("front"), num("back"), num("silhouette")}, 5},
    {"Semantic_LoD", Op::SemanticLoD, {kFocus, kProd, ParamSpec{"keep_max", PK::Number, true, 100.0}}, 3},
    {"SemanticDist_LoD", Op::SemanticDistLoD, {kFocus, kProd, num("near"), num("far")}, 4, 2, 3},
    {"ScreenError_LoD", Op::ScreenErrorLoD, {kCam, kProd, ParamSpec{"max_px", PK::Number, true, 1.0}}, 3},
    {"Frustum_LoD", Op::FrustumLoD, {kCam, kProd}, 2},
};

struct FunctionSpec {
    const char* name;
    int min_args, max_args;  ///< max -1: any number
    Op op;
};

const FunctionSpec kFunctions[] = {
    {"if", 3, 3, Op::Mov},     {"min", 2, -1, Op::Min},    {"max", 2, -1, Op::Max},    {"avg", 1, -1, Op::Add},
    {"clamp", 3, 3, Op::Clamp}, {"lerp", 3, 3, Op::Lerp},  {"abs", 1, 1, Op::Abs},     {"floor", 1, 1, Op::Floor},
    {"ceil", 1, 1, Op::Ceil},  {"sqrt", 1, 1, Op::Sqrt},
};

const CriterionSpec* find_criterion(std::string_view name) {
    for (const auto& c : kCriteria)
        if (name == c.name) return &c;
    return nullptr;
}

const FunctionSpec* find_function(std::string_view name) {
    for (const auto& f : kFunctions)
        if (name == f.name) return &f;
    return nullptr;
}

std::string param_list(const CriterionSpec& c) {
    std::string s;
    for (int i = 0; i < c.count; ++i) {
        if (i) s += ", ";
        s += c.params[i].name;
        if (c.params[i].has_default) s += fmt::format(" = {}", c.params[i].def);
    }
    return s;
}

bool ends_with_lod(std::string_view s) {
    return s.size() >= 4 && edit_distance(s.substr(s.size() - 4), "_lod") == 0;
}

/// A value during compilation: a constant, a slot, or a compile-time-only
/// thing (vector source, camera, product, focus, string).
struct Val {
    Ty ty = Ty::Error;
    bool is_const = false;
    double k = 0.0;
    std::uint16_t slot = 0;  ///< register, or kConstBit | constant index
    int sym = 0;             ///< Vec: VecSrc; Focus: focus index
    std::string str;         ///< String

    static Val constant(double v, Ty t) { Val x; x.ty = t; x.is_const = true; x.k = v; return x; }
    static Val reg(std::uint16_t r, Ty t) { Val x; x.ty = t; x.slot = r; return x; }
    static Val of(Ty t, int sym = 0) { Val x; x.ty = t; x.sym = sym; return x; }
};

enum VecSrc { kCenter, kSize, kCamPos };

constexpr std::uint16_t kConstBit = 0x8000;

}  // namespace

// ===========================================================================
// Compiler (a named class: KeepProgram befriends it)

class KeepCompiler {
public:
    KeepCompiler(const Ast& ast, const KeepSymbols& sym, Reporter& rep) : ast_(ast), sym_(sym), rep_(rep) {
        prog_.consts_.clear();  // drop the default program's constant
    }

    std::optional<KeepProgram> run() {
        declare_lets();
        plan_lets();
        for (std::size_t i = 0; i < lets_.size(); ++i) gen_let(i);
        scope_ = lets_.size();
        const Node& root = ast_.nodes[ast_.root];
        stmt_pos_ = root.pos;
        Val v = gen(ast_.root);
        if (v.ty != Ty::Error && !numeric(v.ty))
            error(root.pos, fmt::format("the keep expression must be a number, got {}", type_name(v.ty)));
        if (rep_.errors > 0) return std::nullopt;
        return finish(v);
    }

private:
    struct Binding {
        std::string name;
        std::uint32_t pos = 0, body = 0;
        int uses = 0;
        int eff_height = 0;   ///< height of the body with inlined bindings expanded
        bool inlined = false; ///< used once: generated where it is used, so if() can skip it
        Val val;              ///< value of a binding generated in place
    };

    // ---- diagnostics

    void error(std::size_t pos, std::string msg) { rep_.error(pos, std::move(msg)); }
    void warning(std::size_t pos, std::string msg) { rep_.warning(pos, std::move(msg)); }

    // ---- let bindings

    bool is_builtin_name(std::string_view n) const {
        return n == "camera" || n == "prod" || find_function(n) || find_criterion(n);
    }

    int find_focus(std::string_view n) const {
        for (std::size_t i = 0; i < sym_.focus.size(); ++i)
            if (sym_.focus[i] == n) return int(i);
        return -1;
    }

    /// The binding `name` refers to within the first `scope` bindings, or -1.
    int find_let(std::string_view name, std::size_t scope) const {
        for (std::size_t i = scope; i-- > 0;)
            if (lets_[i].name == name) return int(i);
        return -1;
    }

    void declare_lets() {
        for (const LetStmt& s : ast_.lets) {
            if (is_builtin_name(s.name)) {
                error(s.pos, fmt::format("'{}' is a built-in name and cannot be redefined", s.name));
            } else if (find_focus(s.name) >= 0) {
                error(s.pos, fmt::format("'{}' is a focus name and cannot be redefined", s.name));
            } else if (int prev = find_let(s.name, lets_.size()); prev >= 0) {
                error(s.pos, fmt::format("'{}' is already defined", s.name));
                rep_.note(lets_[prev].pos, fmt::format("'{}' was first defined here", s.name));
            }
            Binding b;
            b.name = s.name;
            b.pos = s.pos;
            b.body = s.body;
            lets_.push_back(std::move(b));
        }
    }

    void count_uses(std::uint32_t n, std::size_t scope) {
        const Node& node = ast_.nodes[n];
        if (node.kind == NK::Name)
            if (int j = find_let(node.text, scope); j >= 0) ++lets_[j].uses;
        for (std::uint32_t k : node.kids) count_uses(k, scope);
    }

    int eff_height(std::uint32_t n, std::size_t scope) const {
        const Node& node = ast_.nodes[n];
        if (node.kind == NK::Name)
            if (int j = find_let(node.text, scope); j >= 0) return lets_[j].inlined ? lets_[j].eff_height : 1;
        int h = 1;
        for (std::uint32_t k : node.kids) h = std::max(h, eff_height(k, scope) + 1);
        return h;
    }

    /// Decides which bindings are inlined: those used once, unless inlining
    /// would make code generation recurse deeper than the parser allowed.
    void plan_lets() {
        for (std::size_t i = 0; i < lets_.size(); ++i) count_uses(lets_[i].body, i);
        count_uses(ast_.root, lets_.size());
        for (std::size_t i = 0; i < lets_.size(); ++i) {
            lets_[i].eff_height = eff_height(lets_[i].body, i);
            lets_[i].inlined = lets_[i].uses == 1 && lets_[i].eff_height <= kKeepMaxDepth;
        }
    }

    void gen_let(std::size_t i) {
        Binding& b = lets_[i];
        scope_ = i;
        stmt_pos_ = b.pos;
        if (b.uses == 0) {
            discard([&] { return gen(b.body); });  // still checked
            warning(b.pos, fmt::format("'{}' is defined but never used", b.name));
        } else if (!b.inlined) {
            const std::uint16_t mark = next_reg_;
            b.val = gen(b.body);
            keep_result(b.val, mark);
        }
    }

    Val let_value(int j) {
        Binding& b = lets_[j];
        if (!b.inlined) return b.val;
        const std::size_t saved = scope_;
        scope_ = std::size_t(j);
        Val v = gen(b.body);
        scope_ = saved;
        return v;
    }

    // ---- slots and emission

    /// Notes the first place where the slots run out (reported in finish()).
    void check_slots() {
        if (overflow_pos_ < 0 && prog_.consts_.size() + next_reg_ > KeepProgram::kMaxSlots) overflow_pos_ = stmt_pos_;
    }

    std::uint16_t alloc() {
        if (next_reg_ >= kConstBit - 1) return next_reg_;  // already over the limit: only keep going for diagnostics
        const std::uint16_t r = next_reg_++;
        max_reg_ = std::max(max_reg_, next_reg_);
        check_slots();
        return r;
    }

    /// Frees the temporaries above `mark` except the one holding v.
    void keep_result(const Val& v, std::uint16_t mark) {
        const bool temp = numeric(v.ty) && !v.is_const && v.slot >= mark;
        next_reg_ = temp ? std::uint16_t(v.slot + 1) : mark;
    }

    std::uint16_t operand(const Val& v) {
        if (!v.is_const) return v.slot;
        const std::uint64_t bits = std::bit_cast<std::uint64_t>(v.k);
        auto [it, added] = const_index_.try_emplace(bits, std::uint16_t(prog_.consts_.size()));
        if (added) {
            prog_.consts_.push_back(v.k);
            check_slots();
        }
        return std::uint16_t(kConstBit | it->second);
    }

    std::size_t emit(Op op, std::uint16_t dst, std::uint16_t a = 0, std::uint16_t b = 0, std::uint16_t c = 0,
                     std::uint32_t aux = 0) {
        prog_.code_.push_back({std::uint8_t(op), dst, a, b, c, aux});
        return prog_.code_.size() - 1;
    }

    void patch_to_here(std::size_t jump) { prog_.code_[jump].aux = std::uint32_t(prog_.code_.size()); }

    /// Runs a generator whose code is dropped (type checking of dead branches
    /// and unused bindings); returns the value it produced.
    template <class F>
    Val discard(F&& f) {
        const std::size_t size = prog_.code_.size();
        const std::uint16_t mark = next_reg_;
        Val v = f();
        prog_.code_.resize(size);
        next_reg_ = mark;
        if (!v.is_const && numeric(v.ty)) v = Val::constant(0.0, v.ty);  // its slot is gone
        return v;
    }

    /// Emits `op` over numeric operands into a fresh temporary, or folds it.
    Val op_val(Op op, Ty ty, std::uint16_t mark, std::initializer_list<const Val*> args, std::uint32_t aux = 0) {
        bool all_const = true;
        std::array<double, 3> k{};
        std::size_t i = 0;
        for (const Val* a : args) {
            if (a->ty == Ty::Error) return Val{};
            all_const = all_const && a->is_const;
            k[i++] = a->k;
        }
        if (is_pure(op) && all_const) return Val::constant(apply(op, k[0], k[1], k[2]), ty);
        std::array<std::uint16_t, 3> s{};
        i = 0;
        for (const Val* a : args) s[i++] = operand(*a);
        next_reg_ = mark;
        const std::uint16_t dst = alloc();
        emit(op, dst, s[0], s[1], s[2], aux);
        return Val::reg(dst, ty);
    }

    Val load(Op op, std::uint32_t aux = 0) {
        const std::uint16_t dst = alloc();
        emit(op, dst, 0, 0, 0, aux);
        return Val::reg(dst, op == Op::HasTag || op == Op::HasFocus ? Ty::Bool : Ty::Number);
    }

    // ---- type checks

    Val need_number(Val v, const Node& at) {
        if (v.ty == Ty::Error || numeric(v.ty)) return v;
        std::string hint;
        if (v.ty == Ty::Vec) hint = "; use .x, .y or .z";
        if (v.ty == Ty::Focus) hint = "; a focus is an argument of Semantic_LoD or SemanticDist_LoD";
        if (v.ty == Ty::Prod) hint = "; e.g. prod.radius";
        error(at.pos, fmt::format("expected a number, got {}{}", type_name(v.ty), hint));
        return Val{};
    }

    Val gen_number(std::uint32_t n) { return need_number(gen(n), ast_.nodes[n]); }

    // ---- expressions

    Val gen(std::uint32_t n) {
        const Node& node = ast_.nodes[n];
        switch (node.kind) {
        case NK::Num: return Val::constant(node.num, Ty::Number);
        case NK::Bool: return Val::constant(node.num, Ty::Bool);
        case NK::Str: { Val v = Val::of(Ty::String); v.str = node.text; return v; }
        case NK::Name: return gen_name(node);
        case NK::Unary: return gen_unary(node);
        case NK::Binary: return gen_binary(node);
        case NK::Call: return gen_call(node);
        case NK::Member: return gen_member(node);
        case NK::Method: return gen_method(node);
        }
        return Val{};
    }

    std::vector<std::string> names_in_scope() const {
        std::vector<std::string> names{"camera", "prod"};
        for (std::size_t i = 0; i < scope_; ++i) names.push_back(lets_[i].name);
        names.insert(names.end(), sym_.focus.begin(), sym_.focus.end());
        return names;
    }

    Val gen_name(const Node& node) {
        if (int j = find_let(node.text, scope_); j >= 0) return let_value(j);
        if (node.text == "camera") return Val::of(Ty::Camera);
        if (node.text == "prod") return Val::of(Ty::Prod);
        if (int f = find_focus(node.text); f >= 0) return Val::of(Ty::Focus, f);
        if (find_function(node.text) || find_criterion(node.text)) {
            error(node.pos, fmt::format("'{}' is a function; call it with arguments: {}(...)", node.text, node.text));
            return Val{};
        }
        error(node.pos, fmt::format("unknown name '{}'{}", node.text, suggestion(node.text, names_in_scope())));
        return Val{};
    }

    Val gen_unary(const Node& node) {
        const std::uint16_t mark = next_reg_;
        Val x = gen_number(node.kids[0]);
        if (node.op == T::Plus) {
            if (x.ty != Ty::Error) x.ty = Ty::Number;
            return x;
        }
        if (node.op == T::Minus) return op_val(Op::Neg, Ty::Number, mark, {&x});
        return op_val(Op::Not, Ty::Bool, mark, {&x});
    }

    static Op binary_op(T t) {
        switch (t) {
        case T::Plus: return Op::Add;
        case T::Minus: return Op::Sub;
        case T::Star: return Op::Mul;
        case T::Slash: return Op::Div;
        case T::Percent: return Op::Mod;
        case T::Lt: return Op::Lt;
        case T::Le: return Op::Le;
        case T::Gt: return Op::Gt;
        case T::Ge: return Op::Ge;
        case T::EqEq: return Op::Eq;
        default: return Op::Ne;
        }
    }

    Val gen_binary(const Node& node) {
        if (node.op == T::And || node.op == T::Or) return gen_logic(node);
        const std::uint16_t mark = next_reg_;
        Val a = gen_number(node.kids[0]);
        Val b = gen_number(node.kids[1]);
        const Op op = binary_op(node.op);
        if ((op == Op::Div || op == Op::Mod) && b.is_const && b.k == 0.0) warning(node.op_pos, "division by zero");
        return op_val(op, is_comparison(node.op) ? Ty::Bool : Ty::Number, mark, {&a, &b});
    }

    /// `a and b` / `a or b`, evaluating b only when needed; the result is 1/0.
    Val gen_logic(const Node& node) {
        const bool is_and = node.op == T::And;
        const std::uint16_t mark = next_reg_;
        Val a = gen_number(node.kids[0]);
        if (a.ty == Ty::Error) {
            discard([&] { return gen_number(node.kids[1]); });
            return a;
        }
        if (a.is_const) {
            if ((truth(a.k) != 0.0) != is_and) {  // decided by a
                Val b = discard([&] { return gen_number(node.kids[1]); });
                return b.ty == Ty::Error ? b : Val::constant(truth(a.k), Ty::Bool);
            }
            Val b = gen_number(node.kids[1]);
            return op_val(Op::Truthy, Ty::Bool, mark, {&b});
        }
        const std::uint16_t sa = operand(a);
        next_reg_ = mark;
        const std::uint16_t dst = alloc();
        emit(Op::Truthy, dst, sa);
        const std::size_t jump = emit(is_and ? Op::JumpIfFalse : Op::JumpIfTrue, 0, dst);
        Val b = gen_number(node.kids[1]);
        if (b.ty == Ty::Error) return b;
        emit(Op::Truthy, dst, operand(b));
        next_reg_ = std::uint16_t(dst + 1);
        patch_to_here(jump);
        return Val::reg(dst, Ty::Bool);
    }

    Val gen_call(const Node& node) {
        if (const FunctionSpec* f = find_function(node.text)) return gen_function(*f, node);
        if (const CriterionSpec* c = find_criterion(node.text)) return gen_criterion(*c, node);
        check_all_args(node);
        if (find_let(node.text, scope_) >= 0 || node.text == "camera" || node.text == "prod" ||
            find_focus(node.text) >= 0) {
            error(node.pos, fmt::format("'{}' is not a function", node.text));
            return Val{};
        }
        std::vector<std::string> names;
        for (const auto& c : kCriteria) names.emplace_back(c.name);
        for (const auto& f : kFunctions) names.emplace_back(f.name);
        const std::vector<std::string> best = nearest_names(node.text, names, 1);
        const bool criterion = ends_with_lod(node.text) || (!best.empty() && find_criterion(best[0]));
        error(node.pos, fmt::format("unknown {} '{}'{}", criterion ? "criterion" : "function", node.text,
                                    suggestion(node.text, names)));
        return Val{};
    }

    /// Checks arguments of a call that cannot be compiled, for their own errors.
    void check_all_args(const Node& node, std::size_t first = 0) {
        for (std::size_t i = first; i < node.kids.size(); ++i) discard([&] { return gen(node.kids[i]); });
    }

    bool check_arity(const Node& node, std::size_t first, int min_args, int max_args, std::string_view what) {
        for (std::size_t i = first; i < node.kids.size(); ++i) {
            if (!node.arg_names[i].empty()) {
                error(node.arg_pos[i], fmt::format("{} takes no named arguments", what));
                return false;
            }
        }
        const int n = int(node.kids.size() - first);
        if (n >= min_args && (max_args < 0 || n <= max_args)) return true;
        const char* s = (max_args < 0 ? min_args : max_args) == 1 ? "" : "s";
        if (max_args < 0)
            error(node.op_pos, fmt::format("{} takes at least {} argument{}, got {}", what, min_args, s, n));
        else
            error(node.op_pos, fmt::format("{} takes {} argument{}, got {}", what, max_args, s, n));
        return false;
    }

    Val gen_function(const FunctionSpec& f, const Node& node) {
        if (!check_arity(node, 0, f.min_args, f.max_args, fmt::format("{}()", f.name))) {
            check_all_args(node);
            return Val{};
        }
        if (f.name == std::string_view("if")) return gen_if(node);
        const std::uint16_t mark = next_reg_;
        if (f.max_args < 0) return gen_fold(f, node, mark);
        std::array<Val, 3> v;
        v.fill(Val::constant(0.0, Ty::Number));  // unused operands
        for (std::size_t i = 0; i < node.kids.size(); ++i) v[i] = gen_number(node.kids[i]);
        return op_val(f.op, Ty::Number, mark, {&v[0], &v[1], &v[2]});
    }

    /// min/max/avg over any number of arguments, as a chain of binary ops.
    Val gen_fold(const FunctionSpec& f, const Node& node, std::uint16_t mark) {
        Val acc = gen_number(node.kids[0]);
        bool bad = acc.ty == Ty::Error;
        for (std::size_t i = 1; i < node.kids.size(); ++i) {
            Val v = gen_number(node.kids[i]);
            bad = bad || v.ty == Ty::Error;
            if (!bad) acc = op_val(f.op, Ty::Number, mark, {&acc, &v});
        }
        if (bad) return Val{};
        if (f.op != Op::Add) return acc;
        const Val inv = Val::constant(1.0 / double(node.kids.size()), Ty::Number);
        return op_val(Op::Mul, Ty::Number, mark, {&acc, &inv});
    }

    Val branch_value(Val v, const Node& at) {
        if (v.ty == Ty::Error || numeric(v.ty)) return v;
        error(at.pos, fmt::format("if() branches must be numbers or booleans, got {}", type_name(v.ty)));
        return Val{};
    }

    /// A branch of if(), generated or (when `keep` is false) only checked.
    Val gen_branch(std::uint32_t n, bool keep) {
        Val v = keep ? gen(n) : discard([&] { return gen(n); });
        return branch_value(std::move(v), ast_.nodes[n]);
    }

    /// if(c, a, b): only the taken branch runs; a constant condition keeps
    /// only that branch's code (the other is still checked).
    Val gen_if(const Node& node) {
        const std::uint16_t mark = next_reg_;
        Val c = gen_number(node.kids[0]);
        if (c.ty == Ty::Error || c.is_const) {
            const bool take_a = c.ty != Ty::Error && truth(c.k) != 0.0;
            Val a = gen_branch(node.kids[1], take_a);
            Val b = gen_branch(node.kids[2], !take_a);
            if (c.ty == Ty::Error || a.ty == Ty::Error || b.ty == Ty::Error) return Val{};
            Val r = take_a ? a : b;
            if (a.ty != b.ty) r.ty = Ty::Number;
            return r;
        }
        const std::uint16_t sc = operand(c);
        next_reg_ = mark;
        const std::uint16_t dst = alloc();
        const std::size_t to_else = emit(Op::JumpIfFalse, 0, sc);
        Val a = gen_branch(node.kids[1], true);
        if (a.ty != Ty::Error) emit(Op::Mov, dst, operand(a));
        next_reg_ = std::uint16_t(dst + 1);
        const std::size_t to_end = emit(Op::Jump, 0);
        patch_to_here(to_else);
        Val b = gen_branch(node.kids[2], true);
        if (b.ty != Ty::Error) emit(Op::Mov, dst, operand(b));
        next_reg_ = std::uint16_t(dst + 1);
        patch_to_here(to_end);
        if (a.ty == Ty::Error || b.ty == Ty::Error) return Val{};
        return Val::reg(dst, a.ty == Ty::Bool && b.ty == Ty::Bool ? Ty::Bool : Ty::Number);
    }

    // ---- criteria

    /// Matches arguments to parameters; fills `bound` (argument index per
    /// parameter, -1 = default). False after reporting a mismatch.
    bool bind_params(const CriterionSpec& c, const Node& node, std::array<int, 5>& bound) {
        bound.fill(-1);
        bool ok = true, named = false;
        std::size_t positional = 0;
        for (std::size_t j = 0; j < node.kids.size(); ++j) {
            const std::string& name = node.arg_names[j];
            if (name.empty()) {
                if (named) {
                    error(node.arg_pos[j], fmt::format("{}: positional argument after named ones", c.name));
                    return false;
                }
                if (positional >= std::size_t(c.count)) {
                    error(node.arg_pos[j], fmt::format("{} takes {} arguments, got {} (parameters: {})", c.name,
                                                       c.count, node.kids.size(), param_list(c)));
                    return false;
                }
                bound[positional++] = int(j);
                continue;
            }
            named = true;
            int p = -1;
            for (int i = 0; i < c.count; ++i)
                if (name == c.params[i].name) p = i;
            if (p < 0) {
                std::vector<std::string> names;
                for (int i = 0; i < c.count; ++i) names.emplace_back(c.params[i].name);
                error(node.arg_pos[j], fmt::format("{} has no parameter '{}'{} (parameters: {})", c.name, name,
                                                   suggestion(name, names), param_list(c)));
                ok = false;
            } else if (bound[p] >= 0) {
                error(node.arg_pos[j], fmt::format("{}: parameter '{}' is given twice", c.name, name));
                ok = false;
            } else {
                bound[p] = int(j);
            }
        }
        for (int i = 0; i < c.count && ok; ++i) {
            if (bound[i] < 0 && !c.params[i].has_default) {
                error(node.op_pos, fmt::format("{}: missing parameter '{}' (parameters: {})", c.name,
                                               c.params[i].name, param_list(c)));
                ok = false;
            }
        }
        return ok;
    }

    Val gen_focus_arg(const CriterionSpec& c, std::uint32_t n) {
        const Node& node = ast_.nodes[n];
        const bool plain_name = node.kind == NK::Name && find_let(node.text, scope_) < 0 &&
                                node.text != "camera" && node.text != "prod";
        if (plain_name && find_focus(node.text) < 0) {
            std::string hint = sym_.focus.empty() ? " (no focus is defined)" : suggestion(node.text, sym_.focus);
            error(node.pos, fmt::format("unknown focus '{}'{}", node.text, hint));
            return Val{};
        }
        Val v = gen(n);
        if (v.ty != Ty::Focus && v.ty != Ty::Error) {
            error(node.pos, fmt::format("{}: 'focus' must be a focus name, got {}", c.name, type_name(v.ty)));
            return Val{};
        }
        if (v.ty == Ty::Focus && std::size_t(v.sym) >= kFocusBits) {
            error(node.pos, fmt::format("focus '{}' is number {}; at most {} foci can be used", sym_.focus[v.sym],
                                        v.sym + 1, kFocusBits));
            return Val{};
        }
        return v;
    }

    Val gen_param(const CriterionSpec& c, const ParamSpec& p, std::uint32_t n) {
        if (p.kind == PK::Focus) return gen_focus_arg(c, n);
        if (p.kind == PK::Number) return gen_number(n);
        const Ty want = p.kind == PK::Camera ? Ty::Camera : Ty::Prod;
        Val v = gen(n);
        if (v.ty != want && v.ty != Ty::Error) {
            error(ast_.nodes[n].pos, fmt::format("{}: '{}' must be {} ('{}'), got {}", c.name, p.name,
                                                 type_name(want), p.name, type_name(v.ty)));
            return Val{};
        }
        return v;
    }

    void check_threshold_order(const CriterionSpec& c, const std::array<Val, 5>& v, const Node& node) {
        if (c.smaller < 0) return;
        const Val& lo = v[c.smaller];
        const Val& hi = v[c.larger];
        if (lo.is_const && hi.is_const && lo.k > hi.k)
            warning(node.op_pos, fmt::format("{}: {} ({}) is greater than {} ({})", c.name, c.params[c.smaller].name,
                                             lo.k, c.params[c.larger].name, hi.k));
    }

    Val gen_criterion(const CriterionSpec& c, const Node& node) {
        std::array<int, 5> bound;
        if (!bind_params(c, node, bound)) {
            check_all_args(node);
            return Val{};
        }
        const std::uint16_t mark = next_reg_;
        std::array<Val, 5> v;
        bool bad = false;
        for (int i = 0; i < c.count; ++i) {
            const ParamSpec& p = c.params[i];
            v[i] = bound[i] < 0 ? Val::constant(p.def, Ty::Number) : gen_param(c, p, node.kids[bound[i]]);
            bad = bad || v[i].ty == Ty::Error;
        }
        if (bad) return Val{};
        check_threshold_order(c, v, node);
        std::array<const Val*, 3> nums{};
        std::size_t k = 0;
        std::uint32_t aux = 0;
        for (int i = 0; i < c.count; ++i) {
            if (c.params[i].kind == PK::Number) nums[k++] = &v[i];
            if (c.params[i].kind == PK::Focus) aux = std::uint32_t(v[i].sym);
        }
        const Val zero = Val::constant(0.0, Ty::Number);
        for (std::size_t i = k; i < 3; ++i) nums[i] = &zero;
        return op_val(c.op, Ty::Number, mark, {nums[0], nums[1], nums[2]}, aux);
    }

    // ---- members and methods

    static constexpr const char* kProdMembers = "center, size, radius, has(\"Tag\"), distance(camera)";

    Val gen_member(const Node& node) {
        Val base = gen(node.kids[0]);
        const std::string& m = node.text;
        switch (base.ty) {
        case Ty::Error: return base;
        case Ty::Prod: return prod_member(node);
        case Ty::Camera:
            if (m == "position") return Val::of(Ty::Vec, kCamPos);
            error(node.op_pos, fmt::format("camera has no member '{}' (members: position)", m));
            return Val{};
        case Ty::Vec:
            if (m == "x" || m == "y" || m == "z") return vec_component(base.sym, m[0] - 'x');
            error(node.op_pos, fmt::format("a vector has no member '{}' (members: x, y, z)", m));
            return Val{};
        default:
            error(node.op_pos, fmt::format("'.{}' cannot be applied to {}", m, type_name(base.ty)));
            return Val{};
        }
    }

    Val vec_component(int src, int axis) {
        const Op first = src == kCenter ? Op::CenterX : src == kSize ? Op::SizeX : Op::CamX;
        return load(Op(int(first) + axis));
    }

    Val prod_member(const Node& node) {
        const std::string& m = node.text;
        if (m == "center") return Val::of(Ty::Vec, kCenter);
        if (m == "size") return Val::of(Ty::Vec, kSize);
        if (m == "radius") return load(Op::Radius);
        if (m == "has" || m == "distance") {
            error(node.op_pos, fmt::format("'prod.{}' is a method; call it: prod.{}", m,
                                           m == "has" ? "has(\"Tag\")" : "distance(camera)"));
            return Val{};
        }
        static const std::vector<std::string> names{"center", "size", "radius", "has", "distance"};
        error(node.op_pos,
              fmt::format("prod has no member '{}'{} (members: {})", m, suggestion(m, names), kProdMembers));
        return Val{};
    }

    Val gen_method(const Node& node) {
        Val base = gen(node.kids[0]);
        const std::string& m = node.text;
        if (base.ty == Ty::Prod && m == "has") return gen_has(node);
        if (base.ty == Ty::Prod && m == "distance") return gen_distance(node);
        check_all_args(node, 1);
        if (base.ty == Ty::Prod) {
            static const std::vector<std::string> names{"has", "distance"};
            error(node.op_pos, fmt::format("prod has no method '{}'{} (members: {})", m, suggestion(m, names),
                                           kProdMembers));
        } else if (base.ty != Ty::Error) {
            error(node.op_pos, fmt::format("'{}' is not a method of {}", m, type_name(base.ty)));
        }
        return Val{};
    }

    Val gen_distance(const Node& node) {
        if (!check_arity(node, 1, 1, 1, "prod.distance()")) {
            check_all_args(node, 1);
            return Val{};
        }
        Val cam = gen(node.kids[1]);
        if (cam.ty == Ty::Error) return cam;
        if (cam.ty != Ty::Camera) {
            error(ast_.nodes[node.kids[1]].pos,
                  fmt::format("prod.distance() takes the camera, got {}", type_name(cam.ty)));
            return Val{};
        }
        return load(Op::CamDist);
    }

    Val gen_has(const Node& node) {
        if (!check_arity(node, 1, 1, 1, "prod.has()")) {
            check_all_args(node, 1);
            return Val{};
        }
        const Node& arg = ast_.nodes[node.kids[1]];
        Val v = gen(node.kids[1]);
        if (v.ty == Ty::Error) return v;
        if (v.ty != Ty::String) {
            std::string hint = v.ty == Ty::Focus ? fmt::format("; write prod.has(\"{}\")", sym_.focus[v.sym]) : "";
            error(arg.pos, fmt::format("prod.has() takes a tag name string, got {}{}", type_name(v.ty), hint));
            return Val{};
        }
        if (int f = find_focus(v.str); f >= 0 && std::size_t(f) < kFocusBits) return load(Op::HasFocus, std::uint32_t(f));
        const int id = tag_id(v.str, arg.pos);
        if (id < 0) return Val::constant(0.0, Ty::Bool);  // no product carries an unknown tag
        return load(Op::HasTag, std::uint32_t(id));
    }

    /// The tag's id (-1: unknown), warning about names not among the model's tags.
    int tag_id(const std::string& name, std::uint32_t pos) {
        const auto& known = sym_.known_tags;
        const auto it = std::find(known.begin(), known.end(), name);
        if (!known.empty() && it == known.end()) warning(pos, unknown_tag_message(name));
        if (sym_.tag_id) return sym_.tag_id(name);
        return it == known.end() ? -1 : int(it - known.begin());
    }

    std::string unknown_tag_message(const std::string& name) const {
        std::string msg = fmt::format("unknown tag '{}' (prod.has is always false)", name);
        const std::vector<std::string> near = nearest_names(name, sym_.known_tags, 3);
        if (!near.empty()) return msg + did_you_mean(near);
        std::vector<std::string> picks;
        for (const std::string& t : ranked_names(name, sym_.known_tags, 3)) picks.push_back(quoted(t));
        return msg + "; nearest tags: " + fmt::format("{}", fmt::join(picks, ", "));
    }

    // ---- output

    std::optional<KeepProgram> finish(const Val& v) {
        const std::uint16_t result = operand(v);
        const std::size_t nc = prog_.consts_.size();
        if (overflow_pos_ >= 0 || nc + max_reg_ > KeepProgram::kMaxSlots) {
            error(std::size_t(std::max<std::int64_t>(overflow_pos_, 0)),
                  fmt::format("keep expression too large (it needs more than {} constants, bindings and "
                              "intermediate values)",
                              KeepProgram::kMaxSlots));
            return std::nullopt;
        }
        auto remap = [nc](std::uint16_t s) {
            return std::uint16_t(s & kConstBit ? s & ~kConstBit : nc + s);
        };
        for (KeepInstr& in : prog_.code_) {
            in.dst = remap(in.dst);
            in.a = remap(in.a);
            in.b = remap(in.b);
            in.c = remap(in.c);
            const Op op = Op(in.op);
            prog_.uses_camera_ = prog_.uses_camera_ || uses_camera_op(op);
            if (op == Op::SemanticDistLoD) prog_.focus_used_ |= focus_bit(in.aux);
        }
        prog_.result_ = remap(result);
        prog_.slot_count_ = std::uint16_t(nc + max_reg_);
        return std::move(prog_);
    }

    const Ast& ast_;
    const KeepSymbols& sym_;
    Reporter& rep_;
    std::vector<Binding> lets_;
    std::size_t scope_ = 0;  ///< bindings visible to the expression being generated
    KeepProgram prog_;
    std::unordered_map<std::uint64_t, std::uint16_t> const_index_;
    std::uint16_t next_reg_ = 0, max_reg_ = 0;
    std::uint32_t stmt_pos_ = 0;        ///< the binding or final expression being generated
    std::int64_t overflow_pos_ = -1;    ///< where the slots first ran out
};

// ===========================================================================
// Interpreter

namespace {

double finish_keep(double x) {
    if (std::isnan(x)) return 100.0;
    return std::clamp(x, -1.0, 100.0) + 0.0;  // + 0.0 turns -0 into 0
}

bool has_tag(std::span<const std::uint32_t> tags, std::uint32_t id) {
    return std::binary_search(tags.begin(), tags.end(), id);
}

}  // namespace

template <bool Count>
double KeepProgram::run(const LodProduct& p, const KeepEnv& env, std::size_t* steps) const {
    double s[kMaxSlots];
    std::copy(consts_.begin(), consts_.end(), s);
    std::fill(s + consts_.size(), s + slot_count_, 0.0);  // unused operands read slot 0 of the registers
    const CameraView& view = env.view;
    const std::size_t n = code_.size();
    std::size_t pc = 0, count = 0;
    while (pc < n) {
        const KeepInstr& in = code_[pc++];
        if constexpr (Count) ++count;
        const double a = s[in.a], b = s[in.b], c = s[in.c];
        double r;
        switch (Op(in.op)) {
        case Op::Jump: pc = in.aux; continue;
        case Op::JumpIfFalse: if (truth(a) == 0.0) pc = in.aux; continue;
        case Op::JumpIfTrue: if (truth(a) != 0.0) pc = in.aux; continue;
        case Op::CenterX: case Op::CenterY: case Op::CenterZ: r = p.center[in.op - int(Op::CenterX)]; break;
        case Op::SizeX: case Op::SizeY: case Op::SizeZ: r = 2.0 * p.half_size[in.op - int(Op::SizeX)]; break;
        case Op::Radius: r = p.radius(); break;
        case Op::CamX: case Op::CamY: case Op::CamZ: r = view.position[in.op - int(Op::CamX)]; break;
        case Op::CamDist: r = view.valid ? glm::length(p.center - view.position) : 0.0; break;
        case Op::HasTag: r = has_tag(p.tags, in.aux) ? 1.0 : 0.0; break;
        case Op::HasFocus: r = p.has_focus(in.aux) ? 1.0 : 0.0; break;
        case Op::DistanceLoD: r = distance_lod(view, p, a, b); break;
        case Op::ScreenSizeLoD: r = screen_size_lod(view, p, a, b); break;
        case Op::SilhouetteLoD: r = silhouette_lod(view, p, a, b, c); break;
        case Op::SemanticLoD: r = semantic_lod(p, in.aux, a); break;
        case Op::SemanticDistLoD:
            r = semantic_dist_lod(p, in.aux, in.aux < env.focus.size() ? &env.focus[in.aux] : nullptr, a, b);
            break;
        case Op::ScreenErrorLoD: r = screen_error_lod(view, p, a); break;
        case Op::FrustumLoD: r = frustum_lod(view, p); break;
        default: r = apply(Op(in.op), a, b, c); break;
        }
        s[in.dst] = r;
    }
    if constexpr (Count) *steps = count;
    return finish_keep(s[result_]);
}

double KeepProgram::eval(const LodProduct& prod, const KeepEnv& env) const {
    return run<false>(prod, env, nullptr);
}

std::size_t KeepProgram::steps(const LodProduct& prod, const KeepEnv& env) const {
    std::size_t n = 0;
    run<true>(prod, env, &n);
    return n;
}

std::string KeepProgram::disassemble() const {
    auto slot = [&](std::uint16_t x) {
        return x < consts_.size() ? fmt::format("{}", consts_[x]) : fmt::format("s{}", x);
    };
    std::string out;
    for (std::size_t i = 0; i < code_.size(); ++i) {
        const KeepInstr& in = code_[i];
        const Op op = Op(in.op);
        std::string line = fmt::format("{:4}  {:<16}", i, kOpNames[in.op]);
        const std::uint16_t operands[3] = {in.a, in.b, in.c};
        std::vector<std::string> args;
        for (int k = 0; k < arity(op); ++k) args.push_back(slot(operands[k]));
        if (op == Op::HasTag) args.push_back(fmt::format("tag {}", in.aux));
        if (op == Op::HasFocus || op == Op::SemanticLoD || op == Op::SemanticDistLoD)
            args.push_back(fmt::format("focus {}", in.aux));
        if (op == Op::Jump || op == Op::JumpIfFalse || op == Op::JumpIfTrue)
            line += fmt::format(" {} -> {}", fmt::join(args, ", "), in.aux);
        else
            line += fmt::format(" s{} <- {}", in.dst, fmt::join(args, ", "));
        out += line + '\n';
    }
    out += fmt::format("result {}\n", slot(result_));
    return out;
}

// ===========================================================================
// Entry points and helpers

std::optional<KeepProgram> compile_keep(std::string_view text, const KeepSymbols& symbols,
                                        const std::function<SourceLoc(std::size_t)>& locate, Diagnostics& diags) {
    Reporter rep{text, locate, diags};
    Ast ast;
    if (!keep_syntax::parse(text, ast, [&rep](std::size_t pos, std::string msg) { rep.error(pos, std::move(msg)); }))
        return std::nullopt;
    return KeepCompiler(ast, symbols, rep).run();
}

std::function<SourceLoc(std::size_t)> keep_text_locator(std::string_view text, SourceLoc start) {
    return [text = std::string(text), start](std::size_t pos) {
        SourceLoc loc = start;
        pos = std::min(pos, text.size());
        for (std::size_t i = 0; i < pos; ++i) {
            const unsigned char c = static_cast<unsigned char>(text[i]);
            if (c == '\n') {
                ++loc.line;
                loc.column = 1;
            } else if ((c & 0xC0) != 0x80) {  // count characters, not UTF-8 continuation bytes
                ++loc.column;
            }
        }
        return loc;
    };
}

}  // namespace proclod
