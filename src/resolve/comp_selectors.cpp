// Satisfiability of comp selectors by enumeration: every consistent class a
// component can have (its quadrant and angle class in the scope, world and
// object frames, its street class, inside or border, its roof-edge class)
// is tried; a selector no assignment satisfies can never match.
#include "resolve/comp_selectors.hpp"

#include "grammar/parser.hpp"

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

namespace proclod::builtins {

using namespace ast;

namespace {

// Quadrant x angle class pairs a direction can have: a top normal is
// horizontal or aslant (its angle to the xz-plane is at least 35.26
// degrees), a bottom one horizontal or nutant, a side one aslant, vertical
// or nutant (below 45 degrees).
enum Quad { Top, Bottom, Front, Back, Left, Right };
enum Slope { Horizontal, Aslant, Vertical, Nutant };
struct Dir {
    Quad q;
    Slope s;
};
constexpr Dir kDirs[] = {{Top, Horizontal}, {Top, Aslant}, {Bottom, Horizontal}, {Bottom, Nutant},
                         {Front, Aslant}, {Front, Vertical}, {Front, Nutant}, {Back, Aslant}, {Back, Vertical},
                         {Back, Nutant}, {Left, Aslant}, {Left, Vertical}, {Left, Nutant}, {Right, Aslant},
                         {Right, Vertical}, {Right, Nutant}};
constexpr int kNDirs = int(std::size(kDirs));

enum Roof { RNone, Eave, Hip, Valley, Ridge };

struct World {
    Dir scope, world, object;
    int street;  // 0 front, 1 back, 2 left, 3 right, 4 none (horizontal)
    bool border;
    Roof roof;
};

/// The value of keyword `k` in a frame; nullopt: not a word of that frame.
std::optional<bool> frame_word(std::string_view k, const Dir& d) {
    static constexpr std::string_view quads[] = {"top", "bottom", "front", "back", "left", "right"};
    for (int i = 0; i < 6; ++i)
        if (k == quads[i]) return d.q == Quad(i);
    if (k == "side") return d.s != Horizontal;
    if (k == "horizontal") return d.s == Horizontal;
    if (k == "aslant") return d.s == Aslant;
    if (k == "vertical") return d.s == Vertical;
    if (k == "nutant") return d.s == Nutant;
    return std::nullopt;
}

/// nullopt: the expression is not made of selector keywords only.
std::optional<bool> eval(const Expr& e, const World& w, bool edges) {
    switch (e.kind) {
    case ExprKind::Bool: return e.boolean;
    case ExprKind::Unary:
        if (e.unary_op == UnaryOp::Not) {
            auto v = eval(*e.kids[0], w, edges);
            if (!v) return std::nullopt;
            return !*v;
        }
        return std::nullopt;
    case ExprKind::Binary: {
        if (e.elementwise || (e.binary_op != BinaryOp::Or && e.binary_op != BinaryOp::And)) return std::nullopt;
        auto a = eval(*e.kids[0], w, edges), b = eval(*e.kids[1], w, edges);
        if (!a || !b) return std::nullopt;
        return e.binary_op == BinaryOp::Or ? (*a || *b) : (*a && *b);
    }
    case ExprKind::Ident: {
        if (e.res_kind != RefKind::Unresolved) return std::nullopt;
        std::string_view k = e.text;
        if (k == "all") return true;
        if (k == "inside") return !w.border;
        if (k == "border") return w.border;
        if (k == "eave") return edges && w.roof == Eave;
        if (k == "hip") return edges && w.roof == Hip;
        if (k == "valley") return edges && w.roof == Valley;
        if (k == "ridge") return edges && w.roof == Ridge;
        if (k.substr(0, 6) == "world.") return frame_word(world_alias(k.substr(6)), w.world).value_or(false);
        if (k.substr(0, 7) == "object.") return frame_word(k.substr(7), w.object).value_or(false);
        if (k.substr(0, 7) == "street.") {
            // street.* without street edges is object.*: either may hold.
            const std::string_view s = k.substr(7);
            static constexpr std::string_view names[] = {"front", "back", "left", "right"};
            bool street = false;
            for (int i = 0; i < 4; ++i)
                if (s == names[i]) street = w.street == i;
            if (s == "side") street = w.street == 2 || w.street == 3;
            return street || frame_word(s, w.object).value_or(false);
        }
        // Any other keyword never selects (e.g. remainder, a setback selector).
        return frame_word(k, w.scope).value_or(false);
    }
    default: return std::nullopt;
    }
}

/// Whether some consistent component satisfies `e` (nullopt: not decidable here).
std::optional<bool> satisfiable(const Expr& e, bool edges, bool uses_world, bool uses_object) {
    World w{kDirs[0], kDirs[0], kDirs[0], 0, false, RNone};
    for (int a = 0; a < kNDirs; ++a)
        for (int b = 0; b < (uses_world ? kNDirs : 1); ++b)
            for (int c = 0; c < (uses_object ? kNDirs : 1); ++c)
                for (int st = 0; st < (uses_object ? 5 : 1); ++st)
                    for (int br = 0; br < 2; ++br)
                        for (int r = 0; r < (edges ? 5 : 1); ++r) {
                            w.scope = kDirs[a];
                            w.world = kDirs[b];
                            w.object = kDirs[c];
                            w.street = st;
                            w.border = br != 0;
                            w.roof = Roof(r);
                            auto v = eval(e, w, edges);
                            if (!v) return std::nullopt;
                            if (*v) return true;
                        }
    return false;
}

/// Where the expression starts (a binary expression's own location is its operator's).
SourceLoc start_of(const Expr& e) {
    const Expr* x = &e;
    while ((x->kind == ExprKind::Binary || x->kind == ExprKind::Index) && !x->kids.empty()) x = x->kids[0].get();
    return x->loc;
}

bool mentions(const Expr& e, std::string_view prefix) {
    if (e.kind == ExprKind::Ident && std::string_view(e.text).substr(0, prefix.size()) == prefix) return true;
    for (const auto& k : e.kids)
        if (mentions(*k, prefix)) return true;
    return false;
}

}  // namespace

void check_comp_selectors(const Stmt& st, Diagnostics& diags) {
    if (st.args.empty()) return;
    const Expr& kind = *st.args[0];
    std::string k = kind.kind == ExprKind::Ident ? kind.text : std::string();
    const bool edges = k == "e" || k == "edges";
    for (const Part& p : st.parts) {
        if (!p.key) continue;
        const Expr& e = *p.key;
        const bool negated = e.kind == ExprKind::Unary && e.unary_op == UnaryOp::Neg &&
                             e.kids[0]->kind == ExprKind::Number && e.kids[0]->number != 0;
        if (e.kind == ExprKind::Number || negated) {
            if (negated || !(e.number >= 0) || e.number != std::floor(e.number))
                diags.warning(e.loc, "comp selector " + print_expr(e) +
                                         " is not a component index (0, 1, 2 ...); it never matches");
            continue;
        }
        const bool world = mentions(e, "world."), object = mentions(e, "object.") || mentions(e, "street.");
        const std::optional<bool> ok = satisfiable(e, edges, world, object);
        if (ok && !*ok) {
            std::string why;
            if (!edges && (mentions(e, "eave") || mentions(e, "hip") || mentions(e, "valley") || mentions(e, "ridge")))
                why = " (eave, hip, valley and ridge select edges of comp(e) only)";
            diags.warning(start_of(e), "comp selector '" + print_expr(e) + "' can never match a component" + why +
                                     "; this part makes no shapes");
        }
    }
}

std::string_view world_alias(std::string_view k) {
    if (k == "north") return "back";
    if (k == "south") return "front";
    if (k == "east") return "right";
    if (k == "west") return "left";
    if (k == "up") return "top";
    if (k == "down") return "bottom";
    return k;
}

}  // namespace proclod::builtins
