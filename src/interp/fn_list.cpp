// Built-in functions: CGA's string lists ("a;b;c;", the utility library's
// list* functions) and arrays.
#include "interp/fns.hpp"
#include "interp/numbers.hpp"

#include <algorithm>

namespace proclod::interp {

using ast::Expr;
using Args = std::span<const Value>;

// ---- string lists ----------------------------------------------------------------

Value fns::list_size(Deriver&, const Expr&, Shape&, Args a) {
    std::string x = str_arg(a, 0);
    if (x.empty()) return Value(0.0);
    return Value(double(std::count(x.begin(), x.end(), ';') + (x.back() == ';' ? 0 : 1)));
}

namespace {

std::vector<std::string> list_items(const std::string& x) {
    std::vector<std::string> items;
    std::string cur;
    for (char c : x) {
        if (c == ';') { items.push_back(cur); cur.clear(); } else cur += c;
    }
    if (!cur.empty()) items.push_back(cur);
    return items;
}

}  // namespace

Value fns::list_item(Deriver&, const Expr&, Shape&, Args a) {
    std::vector<std::string> items = list_items(str_arg(a, 0));
    if (items.empty()) return Value(std::string());
    const std::optional<std::size_t> k = to_index(num_arg(a, 1), items.size());
    return Value(k ? items[*k] : std::string());
}

Value fns::list_random(Deriver& d, const Expr&, Shape& s, Args a) {
    std::vector<std::string> items = list_items(str_arg(a, 0));
    if (items.empty()) return Value(std::string());
    std::size_t k = std::size_t(d.rand01(s) * double(items.size())) % items.size();
    return Value(k < items.size() ? items[k] : std::string());
}

Value fns::list_index(Deriver&, const Expr&, Shape&, Args a) {
    std::string x = str_arg(a, 0), y = str_arg(a, 1), cur;
    int i = 0;
    for (char c : x + ";") {
        if (c == ';') {
            if (cur == y) return Value(double(i));
            ++i;
            cur.clear();
        } else {
            cur += c;
        }
    }
    return Value(-1.0);
}

Value fns::list_add(Deriver& d, const Expr& call, Shape&, Args a) {
    std::string x = str_arg(a, 0), y = str_arg(a, 1);
    if (!d.string_fits(x.size() + y.size() + 1, call.loc)) return Value(std::string());
    return Value(x + y + ";");
}

Value fns::list_range(Deriver&, const Expr&, Shape&, Args a) { return Value(str_arg(a, 0)); }
Value fns::list_remove(Deriver&, const Expr&, Shape&, Args a) { return Value(str_arg(a, 0)); }

Value fns::list_first(Deriver&, const Expr&, Shape&, Args a) {
    std::string x = str_arg(a, 0);
    if (!x.empty() && x.back() == ';') x.pop_back();
    std::size_t cut = x.find(';');
    if (cut == std::string::npos) return Value(x);
    return Value(x.substr(0, cut));
}

Value fns::list_last(Deriver&, const Expr&, Shape&, Args a) {
    std::string x = str_arg(a, 0);
    if (!x.empty() && x.back() == ';') x.pop_back();
    std::size_t cut = x.rfind(';');
    if (cut == std::string::npos) return Value(x);
    return Value(x.substr(cut + 1));
}

// ---- arrays ----------------------------------------------------------------------

Value fns::find_first(Deriver&, const Expr&, Shape&, Args a) {
    const Array& xs = a.empty() ? Array{} : a[0].as_array();
    for (std::size_t k = 0; k < xs.size(); ++k)
        if (xs[k] == a[1]) return Value(double(k));
    return Value(-1.0);
}

Value fns::size(Deriver&, const Expr&, Shape&, Args a) {
    return Value(double(a.empty() ? 0 : a[0].is_array() ? a[0].as_array().size() : 1));
}

Value fns::index(Deriver&, const Expr&, Shape&, Args a) {
    if (a.empty()) return Value(-1.0);
    const Array& xs = a[0].as_array();
    for (std::size_t k = 0; k < xs.size(); ++k)
        if (xs[k] == a[1]) return Value(double(k));
    return Value(-1.0);
}

Value fns::n_rows(Deriver&, const Expr&, Shape&, Args a) { return Value(double(a.empty() ? 0 : a[0].as_array().size())); }
Value fns::n_columns(Deriver&, const Expr&, Shape&, Args) { return Value(1.0); }
Value fns::transpose(Deriver&, const Expr&, Shape&, Args a) { return a.empty() ? Value(0.0) : a[0]; }

namespace {

double total(Args a, std::size_t& n) {
    double t = 0;
    const Array& xs = a.empty() ? Array{} : a[0].as_array();
    for (const Value& x : xs) t += x.as_float();
    n = xs.size();
    return t;
}

}  // namespace

Value fns::sum(Deriver&, const Expr&, Shape&, Args a) {
    std::size_t n = 0;
    return Value(total(a, n));
}

Value fns::avg(Deriver&, const Expr&, Shape&, Args a) {
    std::size_t n = 0;
    const double t = total(a, n);
    return Value(n == 0 ? 0.0 : t / double(n));
}

}  // namespace proclod::interp
