// Built-in functions: files, assets and images.
//
// Every function that names a file goes through one confinement, the one
// i() and assetInfo() use (AssetLibrary, core/paths.hpp): a path outside the
// folders the rules may read from is an error at the call and the function
// gives its "nothing" value (false, 0, an empty array), so a rule file cannot
// probe the file system outside them.
#include "interp/fns.hpp"

#include "core/paths.hpp"

#include <filesystem>
#include <optional>

namespace proclod::interp {

using ast::Expr;
using Args = std::span<const Value>;

namespace {

/// The file `path` names (resolved as an asset path is), or nullopt (with an
/// error at the call) when it lies outside Shared::file_roots.
std::optional<std::string> confined_file(Deriver& d, const Expr& call, const std::string& path) {
    std::string resolved = d.shared_.assets.resolve(path);
    if (path_within(resolved, d.shared_.file_roots)) return resolved;
    d.shared_.diags.error(call.loc, "'" + call.text + "': file '" + path +
                                        "' is outside the folders files may be read from (" +
                                        roots_text(d.shared_.file_roots) + "); refused");
    return std::nullopt;
}

}  // namespace

// Search patterns are kept as they are; the insert reports a missing file.
Value fns::file_random(Deriver& d, const Expr& call, Shape&, Args a) {
    std::string pattern = str_arg(a, 0);
    return confined_file(d, call, pattern) ? Value(std::move(pattern)) : Value(std::string());
}
Value fns::file_search(Deriver& d, const Expr& call, Shape&, Args a) {
    std::string pattern = str_arg(a, 0);
    return confined_file(d, call, pattern) ? Value(std::move(pattern)) : Value(std::string());
}

Value fns::file_exists(Deriver& d, const Expr& call, Shape&, Args a) {
    const std::string path = str_arg(a, 0);
    if (path.empty()) return Value(false);
    const std::optional<std::string> file = confined_file(d, call, path);
    std::error_code ec;
    return Value(file && std::filesystem::is_regular_file(*file, ec));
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

// Images and tables are not read yet; the path is still judged, so that a
// rule's use of them fails the same way as fileExists's and i()'s.
Value fns::image_info(Deriver& d, const Expr& call, Shape&, Args a) {
    (void)confined_file(d, call, str_arg(a, 0));
    return Value(0.0);
}
Value fns::read_text_file(Deriver& d, const Expr& call, Shape&, Args a) {
    (void)confined_file(d, call, str_arg(a, 0));
    return Value(Array{});
}
Value fns::read_string_table(Deriver& d, const Expr& call, Shape&, Args a) {
    (void)confined_file(d, call, str_arg(a, 0));
    return Value(Array{});
}
Value fns::read_float_table(Deriver& d, const Expr& call, Shape&, Args a) {
    (void)confined_file(d, call, str_arg(a, 0));
    return Value(Array{});
}

}  // namespace proclod::interp
