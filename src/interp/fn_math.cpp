// Built-in functions: math (angles in degrees, as in CGA) and randomness.
#include "interp/fns.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace proclod::interp {

using ast::Expr;
using Args = std::span<const Value>;

Value fns::rand(Deriver& d, const Expr&, Shape& s, Args a) {
    double lo = a.size() >= 2 ? num_arg(a, 0) : 0.0;
    double hi = a.size() >= 2 ? num_arg(a, 1) : a.size() == 1 ? num_arg(a, 0) : 1.0;
    return Value(lo + (hi - lo) * d.rand01(s));
}

Value fns::p(Deriver& d, const Expr&, Shape& s, Args a) { return Value(d.rand01(s) < num_arg(a, 0)); }

Value fns::rint(Deriver&, const Expr&, Shape&, Args a) { return Value(std::nearbyint(num_arg(a, 0))); }
Value fns::floor(Deriver&, const Expr&, Shape&, Args a) { return Value(std::floor(num_arg(a, 0))); }
Value fns::ceil(Deriver&, const Expr&, Shape&, Args a) { return Value(std::ceil(num_arg(a, 0))); }
Value fns::round(Deriver&, const Expr&, Shape&, Args a) { return Value(std::round(num_arg(a, 0))); }

namespace {

/// The numbers of the arguments, arrays flattened.
std::vector<double> numbers(Args a) {
    std::vector<double> xs;
    for (const Value& v : a) {
        if (v.is_array()) for (const Value& x : v.as_array()) xs.push_back(x.as_float());
        else xs.push_back(v.as_float());
    }
    return xs;
}

}  // namespace

Value fns::min(Deriver&, const Expr&, Shape&, Args a) {
    std::vector<double> xs = numbers(a);
    return xs.empty() ? Value(0.0) : Value(*std::min_element(xs.begin(), xs.end()));
}

Value fns::max(Deriver&, const Expr&, Shape&, Args a) {
    std::vector<double> xs = numbers(a);
    return xs.empty() ? Value(0.0) : Value(*std::max_element(xs.begin(), xs.end()));
}

Value fns::abs(Deriver&, const Expr&, Shape&, Args a) { return Value(std::fabs(num_arg(a, 0))); }
Value fns::sqrt(Deriver&, const Expr&, Shape&, Args a) { return Value(std::sqrt(num_arg(a, 0))); }
Value fns::pow(Deriver&, const Expr&, Shape&, Args a) { return Value(std::pow(num_arg(a, 0), num_arg(a, 1))); }
Value fns::exp(Deriver&, const Expr&, Shape&, Args a) { return Value(std::exp(num_arg(a, 0))); }
Value fns::ln(Deriver&, const Expr&, Shape&, Args a) { return Value(std::log(num_arg(a, 0))); }
Value fns::log10(Deriver&, const Expr&, Shape&, Args a) { return Value(std::log10(num_arg(a, 0))); }
Value fns::sin(Deriver&, const Expr&, Shape&, Args a) { return Value(std::sin(glm::radians(num_arg(a, 0)))); }
Value fns::cos(Deriver&, const Expr&, Shape&, Args a) { return Value(std::cos(glm::radians(num_arg(a, 0)))); }
Value fns::tan(Deriver&, const Expr&, Shape&, Args a) { return Value(std::tan(glm::radians(num_arg(a, 0)))); }
Value fns::asin(Deriver&, const Expr&, Shape&, Args a) { return Value(glm::degrees(std::asin(num_arg(a, 0)))); }
Value fns::acos(Deriver&, const Expr&, Shape&, Args a) { return Value(glm::degrees(std::acos(num_arg(a, 0)))); }
Value fns::atan(Deriver&, const Expr&, Shape&, Args a) { return Value(glm::degrees(std::atan(num_arg(a, 0)))); }
Value fns::atan2(Deriver&, const Expr&, Shape&, Args a) {
    return Value(glm::degrees(std::atan2(num_arg(a, 0), num_arg(a, 1))));
}
Value fns::sign(Deriver&, const Expr&, Shape&, Args a) { return Value(double((num_arg(a, 0) > 0) - (num_arg(a, 0) < 0))); }
Value fns::clamp(Deriver&, const Expr&, Shape&, Args a) {
    return Value(std::clamp(num_arg(a, 0), std::min(num_arg(a, 1), num_arg(a, 2)), std::max(num_arg(a, 1), num_arg(a, 2))));
}
Value fns::fract(Deriver&, const Expr&, Shape&, Args a) { return Value(num_arg(a, 0) - std::floor(num_arg(a, 0))); }
Value fns::is_nan(Deriver&, const Expr&, Shape&, Args a) { return Value(bool(std::isnan(num_arg(a, 0)))); }
Value fns::is_inf(Deriver&, const Expr&, Shape&, Args a) { return Value(bool(std::isinf(num_arg(a, 0)))); }

}  // namespace proclod::interp
