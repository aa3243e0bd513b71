// Expression evaluation's handlers: one per expression kind (eval.cpp), per
// built-in function (fn_*.cpp, by family) and per shape attribute
// (queries.cpp); the tables that dispatch to them are in eval.cpp and
// fn_table.cpp.
//
// Adding a built-in function: its row in the built-in table
// (src/resolve/builtins.cpp) and an Fn value, a handler declared here and
// defined in its family's file, and the (Fn, handler) row in kFnHandlers
// (fn_table.cpp), which the compiler checks covers every Fn in order. A shape
// attribute is the same with kQueries, Query and kQueryHandlers.
#pragma once

#include "interp/interp.hpp"

#include <cstddef>
#include <span>
#include <string>

namespace proclod::interp {

/// A built-in function: `call` is the call (for its location), `args` its
/// arguments, evaluated on `s` in order.
using FnHandler = Value (*)(Deriver& d, const ast::Expr& call, Shape& s, std::span<const Value> args);
/// A shape attribute or constant read by name (scope.sx, material.name, pi).
using QueryHandler = Value (*)(Deriver& d, Shape& s);

/// The handlers of `fn` (fn < Fn::Count_) and `q` (q < Query::Count_); never null.
FnHandler fn_handler(builtins::Fn fn);
QueryHandler query_handler(builtins::Query q);

/// Argument `i` as a number (0 when absent) or a string ("" when absent).
inline double num_arg(std::span<const Value> args, std::size_t i) {
    return i < args.size() ? args[i].as_float() : 0.0;
}
inline std::string str_arg(std::span<const Value> args, std::size_t i) {
    return i < args.size() ? args[i].as_string() : std::string();
}

// Geometry measures shared by functions and shape attributes (fn_geometry.cpp).
double geometry_area(const Geometry& g);
bool is_rectangular(const Geometry& g);
/// The corners of the faces' outer loops, summed.
std::size_t corner_count(const Geometry& g);

namespace fns {

#define PROCLOD_FN(name) Value name(Deriver& d, const ast::Expr& call, Shape& s, std::span<const Value> args)

// ---- math and randomness (fn_math.cpp) ----
PROCLOD_FN(rand);
PROCLOD_FN(p);
PROCLOD_FN(rint);
PROCLOD_FN(floor);
PROCLOD_FN(ceil);
PROCLOD_FN(round);
PROCLOD_FN(min);
PROCLOD_FN(max);
PROCLOD_FN(abs);
PROCLOD_FN(sqrt);
PROCLOD_FN(pow);
PROCLOD_FN(exp);
PROCLOD_FN(ln);
PROCLOD_FN(log10);
PROCLOD_FN(sin);
PROCLOD_FN(cos);
PROCLOD_FN(tan);
PROCLOD_FN(asin);
PROCLOD_FN(acos);
PROCLOD_FN(atan);
PROCLOD_FN(atan2);
PROCLOD_FN(sign);
PROCLOD_FN(clamp);
PROCLOD_FN(fract);
PROCLOD_FN(is_nan);
PROCLOD_FN(is_inf);

// ---- strings and conversions (fn_string.cpp) ----
PROCLOD_FN(str);
PROCLOD_FN(to_float);
PROCLOD_FN(to_bool);
PROCLOD_FN(len);
PROCLOD_FN(find);
PROCLOD_FN(count);
PROCLOD_FN(substring);
PROCLOD_FN(replace);
PROCLOD_FN(to_upper);
PROCLOD_FN(to_lower);
PROCLOD_FN(starts_with);
PROCLOD_FN(ends_with);
PROCLOD_FN(trim);
PROCLOD_FN(get_range);

// ---- string lists ("a;b;c;") and arrays (fn_list.cpp) ----
PROCLOD_FN(list_size);
PROCLOD_FN(list_item);
PROCLOD_FN(list_index);
PROCLOD_FN(list_random);
PROCLOD_FN(list_add);
PROCLOD_FN(list_range);
PROCLOD_FN(list_remove);
PROCLOD_FN(list_first);
PROCLOD_FN(list_last);
PROCLOD_FN(find_first);
PROCLOD_FN(size);
PROCLOD_FN(index);
PROCLOD_FN(n_rows);
PROCLOD_FN(n_columns);
PROCLOD_FN(transpose);
PROCLOD_FN(sum);
PROCLOD_FN(avg);

// ---- files, assets and images (fn_file.cpp) ----
PROCLOD_FN(file_random);
PROCLOD_FN(file_exists);
PROCLOD_FN(file_search);
PROCLOD_FN(file_basename);
PROCLOD_FN(file_name);
PROCLOD_FN(file_directory);
PROCLOD_FN(file_extension);
PROCLOD_FN(asset_info);
PROCLOD_FN(image_info);
PROCLOD_FN(read_text_file);
PROCLOD_FN(read_string_table);
PROCLOD_FN(read_float_table);

// ---- geometry, occlusion and context (fn_geometry.cpp) ----
PROCLOD_FN(geometry_area);
PROCLOD_FN(geometry_height);
PROCLOD_FN(geometry_du);
PROCLOD_FN(geometry_dv);
PROCLOD_FN(geometry_n_vertices);
PROCLOD_FN(geometry_n_faces);
PROCLOD_FN(geometry_is_rectangular);
PROCLOD_FN(geometry_is_planar);
PROCLOD_FN(geometry_is_closed);
PROCLOD_FN(geometry_angle);
PROCLOD_FN(inside);
PROCLOD_FN(overlaps);
PROCLOD_FN(touches);
PROCLOD_FN(context_count);
PROCLOD_FN(occlusion_query);
PROCLOD_FN(minimum_distance);

// ---- colours, print, convert (fn_misc.cpp) ----
PROCLOD_FN(color_ramp);
PROCLOD_FN(compute_color);
PROCLOD_FN(get_hue);
PROCLOD_FN(print);
PROCLOD_FN(convert);

// ---- component tags (ops_comp.cpp) ----
PROCLOD_FN(is_tagged);
// geometry.hasTags, geometry.tags (ops_tags.cpp)
PROCLOD_FN(geometry_has_tags);
PROCLOD_FN(geometry_tags);

#undef PROCLOD_FN

}  // namespace fns

namespace queries {

#define PROCLOD_QUERY(name) Value name(Deriver& d, Shape& s)

// ---- shape attributes and constants (queries.cpp) ----
PROCLOD_QUERY(scope_sx);
PROCLOD_QUERY(scope_sy);
PROCLOD_QUERY(scope_sz);
PROCLOD_QUERY(scope_tx);
PROCLOD_QUERY(scope_ty);
PROCLOD_QUERY(scope_tz);
PROCLOD_QUERY(scope_rx);
PROCLOD_QUERY(scope_ry);
PROCLOD_QUERY(scope_rz);
PROCLOD_QUERY(scope_elevation);
PROCLOD_QUERY(pivot_px);
PROCLOD_QUERY(pivot_py);
PROCLOD_QUERY(pivot_pz);
PROCLOD_QUERY(pivot_ox);
PROCLOD_QUERY(pivot_oy);
PROCLOD_QUERY(pivot_oz);
PROCLOD_QUERY(initial_shape_origin_px);
PROCLOD_QUERY(initial_shape_origin_py);
PROCLOD_QUERY(initial_shape_origin_pz);
PROCLOD_QUERY(initial_shape_origin_ox);
PROCLOD_QUERY(initial_shape_origin_oy);
PROCLOD_QUERY(initial_shape_origin_oz);
PROCLOD_QUERY(split_index);
PROCLOD_QUERY(split_total);
PROCLOD_QUERY(comp_index);
PROCLOD_QUERY(comp_total);
PROCLOD_QUERY(comp_sel);
PROCLOD_QUERY(initial_shape_origin);
PROCLOD_QUERY(initial_shape_name);
PROCLOD_QUERY(material_name);
PROCLOD_QUERY(material_color_r);
PROCLOD_QUERY(material_color_g);
PROCLOD_QUERY(material_color_b);
PROCLOD_QUERY(material_color_rgb);
PROCLOD_QUERY(material_opacity);
PROCLOD_QUERY(material_colormap);
PROCLOD_QUERY(material_metallic);
PROCLOD_QUERY(material_roughness);
PROCLOD_QUERY(geometry_area);
PROCLOD_QUERY(geometry_height);
PROCLOD_QUERY(geometry_n_vertices);
PROCLOD_QUERY(geometry_n_faces);
PROCLOD_QUERY(geometry_is_rectangular);
PROCLOD_QUERY(geometry_is_planar);
PROCLOD_QUERY(geometry_is_closed);
PROCLOD_QUERY(geometry_is_concave);
PROCLOD_QUERY(seedian);
PROCLOD_QUERY(pi);
PROCLOD_QUERY(nan);
PROCLOD_QUERY(inf);
PROCLOD_QUERY(shape_symbol);
PROCLOD_QUERY(shape_tags);
// the trim attribute (ops_trim.cpp)
PROCLOD_QUERY(trim_horizontal);
PROCLOD_QUERY(trim_vertical);

#undef PROCLOD_QUERY

}  // namespace queries

}  // namespace proclod::interp
