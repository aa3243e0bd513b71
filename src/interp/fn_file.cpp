// Built-in functions: files, assets and images.
#include "interp/fns.hpp"

#include <filesystem>

namespace proclod::interp {

using ast::Expr;
using Args = std::span<const Value>;

// Search patterns are kept as they are; the insert reports a missing file.
Value fns::file_random(Deriver&, const Expr&, Shape&, Args a) { return Value(str_arg(a, 0)); }
Value fns::file_search(Deriver&, const Expr&, Shape&, Args a) { return Value(str_arg(a, 0)); }

Value fns::file_exists(Deriver& d, const Expr&, Shape&, Args a) {
    std::error_code ec;
    return Value(std::filesystem::exists(d.shared_.assets.resolve(str_arg(a, 0)), ec));
}

Value fns::file_basename(Deriver&, const Expr&, Shape&, Args a) {
    return Value(std::filesystem::path(str_arg(a, 0)).stem().string());
}
Value fns::file_name(Deriver&, const Expr&, Shape&, Args a) {
    return Value(std::filesystem::path(str_arg(a, 0)).filename().string());
}
Value fns::file_directory(Deriver&, const Expr&, Shape&, Args a) {
    return Value(std::filesystem::path(str_arg(a, 0)).parent_path().string());
}
Value fns::file_extension(Deriver&, const Expr&, Shape&, Args a) {
    return Value(std::filesystem::path(str_arg(a, 0)).extension().string());
}

Value fns::asset_info(Deriver& d, const Expr& call, Shape&, Args a) {
    auto asset = d.shared_.assets.get(str_arg(a, 0), call.loc, d.shared_.diags);
    std::string what = str_arg(a, 1);
    if (!asset) return Value(0.0);
    vec3 sz = asset->bounds.size();
    if (what == "sx") return Value(sz.x);
    if (what == "sy") return Value(sz.y);
    if (what == "sz") return Value(sz.z);
    if (what == "tx") return Value(asset->bounds.min.x);
    if (what == "ty") return Value(asset->bounds.min.y);
    if (what == "tz") return Value(asset->bounds.min.z);
    return Value(0.0);
}

Value fns::image_info(Deriver&, const Expr&, Shape&, Args) { return Value(0.0); }
Value fns::read_text_file(Deriver&, const Expr&, Shape&, Args) { return Value(Array{}); }
Value fns::read_string_table(Deriver&, const Expr&, Shape&, Args) { return Value(Array{}); }
Value fns::read_float_table(Deriver&, const Expr&, Shape&, Args) { return Value(Array{}); }

}  // namespace proclod::interp
