// The check-time analysis of comp's selectors: a selector made only of
// selector keywords, !, && and || (or an index) that no component can
// satisfy is a warning at its position, not a part that silently makes
// nothing.
#pragma once

#include "grammar/ast.hpp"
#include "proclod/diagnostics.hpp"

#include <string_view>

namespace proclod::builtins {

/// Warns at each part of the comp call `st` whose selector can never match
/// a component of the kind st.args[0] names (comp(f), comp(e) ...).
void check_comp_selectors(const ast::Stmt& st, Diagnostics& diags);

/// The direction keyword a world.* selector means in the world's frame:
/// north = back (-z), south = front (+z), east = right (+x), west = left
/// (-x), up = top, down = bottom; any other keyword as it is.
std::string_view world_alias(std::string_view k);

}  // namespace proclod::builtins
