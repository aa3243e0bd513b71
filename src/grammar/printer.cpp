// Pretty-printer: ASTs back to CGA text, and structural AST comparison.
//
// The printer is the inverse of the parser up to layout and comments:
// parse(print(f)) is the same AST as f (tested). Expressions are printed
// with the minimal parentheses the parser's precedence needs.
#include "grammar/parser.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace proclod {

using namespace ast;

namespace {

std::string number_text(const Expr& e) {
    if (!e.text.empty()) return e.text;
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", e.number);
    // Prefer the shortest text that reads back to the same double.
    for (int prec = 1; prec <= 17; ++prec) {
        char b2[40];
        std::snprintf(b2, sizeof b2, "%.*g", prec, e.number);
        if (std::strtod(b2, nullptr) == e.number) return b2;
    }
    return buf;
}

std::string quote(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        switch (c) {
        case '"': out += "\\\""; break;
        case '\n': out += "\\n"; break;
        case '\t': out += "\\t"; break;
        case '\r': out += "\\r"; break;
        case '\\': out += "\\\\"; break;
        default: out += c;
        }
    }
    return out + "\"";
}

/// The context of a value (attribute, function body, argument of an import,
/// the inside of parentheses): a case or stochastic chain may stand bare.
constexpr int kValue = -1;

std::string wrap_prefix(std::string s, int min_prec) { return min_prec > 7 ? "(" + s + ")" : s; }

class Printer {
public:
    /// `e` where the parser reads an operand binding at least as tight as
    /// `min_prec` (0: any expression; 8: the operand of an index), or a value.
    std::string expr(const Expr& e, int min_prec = 0) {
        switch (e.kind) {
        case ExprKind::Number: return number_text(e);
        case ExprKind::String: return quote(e.text);
        case ExprKind::Bool: return e.boolean ? "true" : "false";
        case ExprKind::Ident: return e.text;
        case ExprKind::Call: return e.text + "(" + args(e.kids) + ")";
        // A prefix operator binds looser than an index: (-b)[1] keeps its parentheses.
        case ExprKind::Unary: return wrap_prefix(op_text(e.unary_op) + expr(*e.kids[0], 7), min_prec);
        case ExprKind::Relative: return wrap_prefix("'" + expr(*e.kids[0], 7), min_prec);
        case ExprKind::Floating: return wrap_prefix("~" + expr(*e.kids[0], 7), min_prec);
        case ExprKind::Binary: {
            int p = precedence(e.binary_op);
            std::string s = expr(*e.kids[0], p) + (e.elementwise ? " ." : " ") + op_text(e.binary_op) + " " +
                            expr(*e.kids[1], p + 1);
            return p < min_prec ? "(" + s + ")" : s;
        }
        case ExprKind::Array: {
            std::string s = "[";
            std::size_t per_row = e.rows > 0 ? e.kids.size() / std::size_t(e.rows) : 0;
            for (std::size_t i = 0; i < e.kids.size(); ++i) {
                if (i > 0) s += (per_row > 0 && i % per_row == 0) ? "; " : ", ";
                s += expr(*e.kids[i]);
            }
            return s + "]";
        }
        case ExprKind::Index: {
            std::string s = expr(*e.kids[0], 8) + "[" + expr(*e.kids[1]);
            if (e.kids.size() > 2) s += ", " + expr(*e.kids[2]);
            return s + "]";
        }
        case ExprKind::Case:
        case ExprKind::Stochastic: {
            // A chain stands bare only where the parser reads a value; in
            // an operand, condition, index, array or split key it needs parentheses.
            return min_prec == kValue ? chain(e) : "(" + chain(e) + ")";
        }
        }
        return "";
    }

    /// The branches of a case or stochastic chain. A chain nested in another
    /// one keeps its parentheses unless it is the last value, where nothing
    /// follows that it could take for a branch of its own: bare,
    /// `case x : (50% : 1) else : 2` would give the else to the stochastic chain.
    std::string chain(const Expr& e) {
        std::string s;
        auto branch_value = [&](const Expr& v, bool last) { return expr(v, last ? kValue : 0); };
        std::size_t pairs = (e.kids.size() - (e.has_else ? 1 : 0)) / 2;
        for (std::size_t i = 0; i < pairs; ++i) {
            if (e.kind == ExprKind::Case)
                s += "case " + expr(*e.kids[2 * i]) + " : ";
            else
                s += expr(*e.kids[2 * i]) + "% : ";
            s += branch_value(*e.kids[2 * i + 1], !e.has_else && i + 1 == pairs);
            if (i + 1 < pairs || e.has_else) s += " ";
        }
        if (e.has_else) s += "else : " + branch_value(*e.kids.back(), true);
        return s;
    }

    std::string args(const std::vector<ExprPtr>& a) {
        std::string s;
        for (std::size_t i = 0; i < a.size(); ++i) {
            if (i) s += ", ";
            s += value_arg(*a[i]);
        }
        return s;
    }
    std::string value_arg(const Expr& e) { return expr(e); }  // a chain in parentheses

    void seq(const Seq& s, int indent) {
        bool first = true;
        for (const Stmt& st : s) {
            if (!first) out_ << ' ';
            first = false;
            stmt(st, indent);
        }
    }

    void stmt(const Stmt& s, int indent) {
        switch (s.kind) {
        case StmtKind::Nil: out_ << "NIL"; return;
        case StmtKind::Push:
            out_ << "[ ";
            seq(s.body, indent);
            out_ << " ]";
            return;
        case StmtKind::Case:
        case StmtKind::Stochastic: {
            std::size_t n = s.branches.size();
            for (std::size_t i = 0; i < n; ++i) {
                const Branch& b = s.branches[i];
                newline(indent + 1);
                if (!b.cond) out_ << "else :";
                else if (s.kind == StmtKind::Case) out_ << "case " << expr(*b.cond) << " :";
                else out_ << expr(*b.cond) << "% :";
                newline(indent + 2);
                seq(b.seq, indent + 2);
            }
            return;
        }
        case StmtKind::Call:
            if (!s.import_args.empty()) {
                // alias(attr = value, ...).Rule
                const std::size_t dot = s.import_alias.empty() ? s.name.rfind('.') : s.import_alias.size();
                out_ << s.name.substr(0, dot) << '(';
                for (std::size_t i = 0; i < s.import_args.size(); ++i)
                    out_ << (i ? ", " : "") << s.import_args[i].first << " = "
                         << expr(*s.import_args[i].second, kValue);
                out_ << ')' << s.name.substr(dot);
            } else {
                out_ << s.name;
            }
            if (s.has_parens) out_ << '(' << args(s.args) << ')';
            if (s.has_block) {
                // Parts of a second block (splitAndSetbackPerimeter) follow the first's.
                std::size_t split = 0;
                while (split < s.parts.size() && !s.parts[split].second_block) ++split;
                std::vector<const Part*> first, second;
                for (std::size_t i = 0; i < s.parts.size(); ++i) (i < split ? first : second).push_back(&s.parts[i]);
                out_ << " {";
                parts(first, indent + 1);
                newline(indent);
                out_ << '}';
                if (s.repeat) out_ << '*';
                if (!second.empty()) {
                    out_ << " {";
                    parts(second, indent + 1);
                    newline(indent);
                    out_ << '}';
                }
            }
            if (s.dot) out_ << '.';
            return;
        }
    }

    void parts(const std::vector<Part>& ps, int indent) {
        std::vector<const Part*> all;
        for (const Part& p : ps) all.push_back(&p);
        parts(all, indent);
    }

    void parts(const std::vector<const Part*>& ps, int indent) {
        for (std::size_t i = 0; i < ps.size(); ++i) {
            newline(indent);
            out_ << (i ? "| " : "  ");
            const Part& p = *ps[i];
            if (p.group) {
                out_ << '{';
                parts(p.parts, indent + 1);
                newline(indent);
                out_ << "  }";
                if (p.group_repeat) out_ << '*';
            } else if (!p.key) {
                seq(p.seq, indent + 1);
            } else {
                out_ << expr(*p.key) << (p.connect ? " =: " : p.merge ? " = " : " : ");
                if (p.depth) out_ << expr(*p.depth) << " : ";
                seq(p.seq, indent + 1);
            }
        }
    }

    void newline(int indent) {
        out_ << '\n';
        for (int i = 0; i < indent; ++i) out_ << "    ";
    }

    void annotations(const std::vector<Annotation>& as) {
        for (const Annotation& a : as) {
            out_ << '@' << a.name;
            if (a.has_parens) out_ << '(' << a.raw << ')';
            out_ << '\n';
        }
    }

    std::string params(const std::vector<Param>& ps) {
        std::string s = "(";
        for (std::size_t i = 0; i < ps.size(); ++i) {
            if (i) s += ", ";
            if (!ps[i].type.empty()) s += ps[i].type + " ";
            s += ps[i].name;
        }
        return s + ")";
    }

    std::string file(const File& f) {
        for (auto [kind, i] : f.order) {
            switch (kind) {
            case ItemKind::Version: out_ << "version " << quote(f.version) << "\n\n"; break;
            case ItemKind::Style: out_ << "style " << f.styles[i] << "\n\n"; break;
            case ItemKind::Import: import(f.imports[i]); break;
            case ItemKind::Attr: {
                const Attr& a = f.attrs[i];
                annotations(a.annotations);
                out_ << (a.is_const ? "const " : "attr ") << a.name << " = " << expr(*a.value, kValue) << "\n\n";
                break;
            }
            case ItemKind::Function: {
                const Function& fn = f.functions[i];
                annotations(fn.annotations);
                if (fn.is_const) out_ << "const ";
                out_ << fn.name;
                if (fn.has_parens) out_ << params(fn.params);
                out_ << " = " << expr(*fn.body, kValue) << "\n\n";
                break;
            }
            case ItemKind::Rule: {
                const Rule& r = f.rules[i];
                annotations(r.annotations);
                out_ << r.name;
                if (r.has_parens) out_ << params(r.params);
                out_ << " -->";
                if (!r.body.empty() && r.body.front().kind != StmtKind::Case &&
                    r.body.front().kind != StmtKind::Stochastic) {
                    newline(1);
                }
                seq(r.body, 1);
                out_ << "\n\n";
                break;
            }
            }
        }
        return out_.str();
    }

    void import(const Import& im) {
        annotations(im.annotations);
        out_ << "import " << im.alias;
        if (!im.styles.empty()) {
            out_ << '(';
            for (std::size_t i = 0; i < im.styles.size(); ++i) out_ << (i ? ", " : "") << im.styles[i];
            out_ << ')';
        }
        out_ << " : " << quote(im.path);
        if (im.has_overrides) {
            out_ << '(';
            for (std::size_t i = 0; i < im.overrides.size(); ++i) {
                const ImportOverride& o = im.overrides[i];
                out_ << (i ? ", " : "") << o.name;
                if (o.value) out_ << " = " << expr(*o.value, kValue);
                if (o.is_rule) {
                    out_ << " --> ";
                    seq(o.seq, 1);
                }
            }
            out_ << ')';
        }
        out_ << "\n\n";
    }

    std::string take() { return out_.str(); }

private:
    std::ostringstream out_;
};

// ---- structural equality ---------------------------------------------------

bool same(const Expr* a, const Expr* b);
bool same(const Seq& a, const Seq& b);

bool same_list(const std::vector<ExprPtr>& a, const std::vector<ExprPtr>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!same(a[i].get(), b[i].get())) return false;
    return true;
}

bool same(const Expr* a, const Expr* b) {
    if (!a || !b) return a == b;
    if (a->kind != b->kind || a->has_else != b->has_else || a->rows != b->rows) return false;
    switch (a->kind) {
    case ExprKind::Number: if (a->number != b->number) return false; break;
    case ExprKind::Bool: if (a->boolean != b->boolean) return false; break;
    case ExprKind::Unary: if (a->unary_op != b->unary_op) return false; break;
    case ExprKind::Binary:
        if (a->binary_op != b->binary_op || a->elementwise != b->elementwise) return false;
        break;
    default: if (a->text != b->text) return false;
    }
    return same_list(a->kids, b->kids);
}

bool same_parts(const std::vector<Part>& a, const std::vector<Part>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const Part &x = a[i], &y = b[i];
        if (x.group != y.group || x.group_repeat != y.group_repeat || x.merge != y.merge ||
            x.connect != y.connect || x.second_block != y.second_block)
            return false;
        if (!same(x.key.get(), y.key.get()) || !same(x.depth.get(), y.depth.get()) || !same(x.seq, y.seq) ||
            !same_parts(x.parts, y.parts))
            return false;
    }
    return true;
}

bool same(const Stmt& a, const Stmt& b) {
    if (a.kind != b.kind || a.name != b.name || a.has_parens != b.has_parens || a.dot != b.dot ||
        a.has_block != b.has_block || a.repeat != b.repeat || a.has_else != b.has_else)
        return false;
    if (!same_list(a.args, b.args) || !same_parts(a.parts, b.parts) || !same(a.body, b.body)) return false;
    if (a.import_args.size() != b.import_args.size()) return false;
    for (std::size_t i = 0; i < a.import_args.size(); ++i)
        if (a.import_args[i].first != b.import_args[i].first ||
            !same(a.import_args[i].second.get(), b.import_args[i].second.get()))
            return false;
    if (a.branches.size() != b.branches.size()) return false;
    for (std::size_t i = 0; i < a.branches.size(); ++i)
        if (!same(a.branches[i].cond.get(), b.branches[i].cond.get()) ||
            !same(a.branches[i].seq, b.branches[i].seq))
            return false;
    return true;
}

bool same(const Seq& a, const Seq& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!same(a[i], b[i])) return false;
    return true;
}

bool same_annotations(const std::vector<Annotation>& a, const std::vector<Annotation>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (a[i].name != b[i].name || a[i].has_parens != b[i].has_parens || a[i].raw != b[i].raw) return false;
    return true;
}

bool same_params(const std::vector<Param>& a, const std::vector<Param>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (a[i].name != b[i].name || a[i].type != b[i].type) return false;
    return true;
}

}  // namespace

std::string print_expr(const Expr& e) { return Printer().expr(e, kValue); }

std::string print_seq(const Seq& s) {
    Printer p;
    p.seq(s, 0);
    return p.take();
}

std::string print_file(const File& f) { return Printer().file(f); }

bool same_ast(const File& a, const File& b) {
    if (a.version != b.version || a.order != b.order || a.styles != b.styles) return false;
    if (a.imports.size() != b.imports.size() || a.attrs.size() != b.attrs.size() ||
        a.functions.size() != b.functions.size() || a.rules.size() != b.rules.size())
        return false;
    for (std::size_t i = 0; i < a.imports.size(); ++i) {
        const Import &x = a.imports[i], &y = b.imports[i];
        if (x.alias != y.alias || x.path != y.path || x.styles != y.styles ||
            x.has_overrides != y.has_overrides || x.overrides.size() != y.overrides.size() ||
            !same_annotations(x.annotations, y.annotations))
            return false;
        for (std::size_t k = 0; k < x.overrides.size(); ++k) {
            const ImportOverride &o = x.overrides[k], &p = y.overrides[k];
            if (o.name != p.name || o.is_rule != p.is_rule || !same(o.value.get(), p.value.get()) ||
                !same(o.seq, p.seq))
                return false;
        }
    }
    for (std::size_t i = 0; i < a.attrs.size(); ++i) {
        const Attr &x = a.attrs[i], &y = b.attrs[i];
        if (x.name != y.name || x.is_const != y.is_const || !same(x.value.get(), y.value.get()) ||
            !same_annotations(x.annotations, y.annotations))
            return false;
    }
    for (std::size_t i = 0; i < a.functions.size(); ++i) {
        const Function &x = a.functions[i], &y = b.functions[i];
        if (x.name != y.name || x.is_const != y.is_const || x.has_parens != y.has_parens ||
            !same_params(x.params, y.params) || !same(x.body.get(), y.body.get()) ||
            !same_annotations(x.annotations, y.annotations))
            return false;
    }
    for (std::size_t i = 0; i < a.rules.size(); ++i) {
        const Rule &x = a.rules[i], &y = b.rules[i];
        if (x.name != y.name || x.has_parens != y.has_parens || !same_params(x.params, y.params) ||
            !same(x.body, y.body) || !same_annotations(x.annotations, y.annotations))
            return false;
    }
    return true;
}

}  // namespace proclod
