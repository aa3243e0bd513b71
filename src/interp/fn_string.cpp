// Built-in functions: conversions and strings.
#include "interp/fns.hpp"
#include "interp/numbers.hpp"

#include <algorithm>
#include <cctype>

namespace proclod::interp {

using ast::Expr;
using Args = std::span<const Value>;

Value fns::str(Deriver& d, const Expr& call, Shape&, Args a) {
    std::string x = str_arg(a, 0);
    return d.string_fits(x.size(), call.loc) ? Value(std::move(x)) : Value(std::string());
}

Value fns::to_float(Deriver&, const Expr&, Shape&, Args a) { return Value(num_arg(a, 0)); }
Value fns::to_bool(Deriver&, const Expr&, Shape&, Args a) { return Value(a.empty() ? false : a[0].as_bool()); }

Value fns::len(Deriver&, const Expr&, Shape&, Args a) { return Value(double(str_arg(a, 0).size())); }

Value fns::find(Deriver&, const Expr&, Shape&, Args a) {
    std::string hay = str_arg(a, 0), needle = str_arg(a, 1);
    // The nth match (from 0); a negative or NaN nth matches nothing.
    const std::optional<std::int64_t> nth =
        a.size() > 2 ? to_integer(num_arg(a, 2), -1, std::int64_t(hay.size())) : std::optional<std::int64_t>(0);
    if (!nth || *nth < 0) return Value(-1.0);
    std::size_t pos = 0;
    for (std::int64_t k = 0;; ++k) {
        pos = hay.find(needle, pos);
        if (pos == std::string::npos) return Value(-1.0);
        if (k == nth) return Value(double(pos));
        ++pos;
    }
}

Value fns::count(Deriver&, const Expr&, Shape&, Args a) {
    std::string hay = str_arg(a, 0), needle = str_arg(a, 1);
    if (needle.empty()) return Value(0.0);
    double n = 0;
    for (std::size_t pos = hay.find(needle); pos != std::string::npos; pos = hay.find(needle, pos + needle.size())) ++n;
    return Value(n);
}

Value fns::substring(Deriver&, const Expr&, Shape&, Args a) {
    std::string x = str_arg(a, 0);
    // Positions are clamped to the string; a NaN one gives the empty string.
    const std::int64_t n = std::int64_t(x.size());
    const std::optional<std::int64_t> lo = to_integer(num_arg(a, 1), 0, n), hi = to_integer(num_arg(a, 2), 0, n);
    if (!lo || !hi || *lo >= *hi) return Value(std::string());
    return Value(x.substr(std::size_t(*lo), std::size_t(*hi - *lo)));
}

Value fns::replace(Deriver& d, const Expr& call, Shape&, Args a) {
    std::string x = str_arg(a, 0), from = str_arg(a, 1), to = str_arg(a, 2);
    if (from.empty()) return Value(x);
    for (std::size_t pos = x.find(from); pos != std::string::npos; pos = x.find(from, pos + to.size())) {
        if (to.size() > from.size() && !d.string_fits(x.size() + (to.size() - from.size()), call.loc))
            return Value(std::string());
        x.replace(pos, from.size(), to);
    }
    return Value(x);
}

Value fns::to_upper(Deriver&, const Expr&, Shape&, Args a) {
    std::string x = str_arg(a, 0);
    for (char& c : x) c = char(std::toupper(static_cast<unsigned char>(c)));
    return Value(x);
}

Value fns::to_lower(Deriver&, const Expr&, Shape&, Args a) {
    std::string x = str_arg(a, 0);
    for (char& c : x) c = char(std::tolower(static_cast<unsigned char>(c)));
    return Value(x);
}

Value fns::starts_with(Deriver&, const Expr&, Shape&, Args a) { return Value(str_arg(a, 0).rfind(str_arg(a, 1), 0) == 0); }

Value fns::ends_with(Deriver&, const Expr&, Shape&, Args a) {
    std::string x = str_arg(a, 0), y = str_arg(a, 1);
    return Value(x.size() >= y.size() && x.compare(x.size() - y.size(), y.size(), y) == 0);
}

Value fns::trim(Deriver&, const Expr&, Shape&, Args a) {
    std::string x = str_arg(a, 0);
    std::size_t lo = x.find_first_not_of(" \t\n"), hi = x.find_last_not_of(" \t\n");
    return Value(lo == std::string::npos ? std::string() : x.substr(lo, hi - lo + 1));
}

// CGA's getRange takes the text between two matches; this is a numeric clamp.
Value fns::get_range(Deriver&, const Expr&, Shape&, Args a) {
    return Value(std::clamp(num_arg(a, 0), num_arg(a, 1), num_arg(a, 2)));
}

}  // namespace proclod::interp
