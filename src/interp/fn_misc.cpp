// Built-in functions: colours (convert is in fn_frames.cpp, print in ops_report.cpp).
#include "interp/fns.hpp"

namespace proclod::interp {

using ast::Expr;
using Args = std::span<const Value>;

Value fns::color_ramp(Deriver&, const Expr&, Shape&, Args) { return Value(std::string("#ffffff")); }
Value fns::compute_color(Deriver&, const Expr&, Shape&, Args) { return Value(std::string("#ffffff")); }
Value fns::get_hue(Deriver&, const Expr&, Shape&, Args) { return Value(0.0); }

}  // namespace proclod::interp
