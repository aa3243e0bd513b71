// Compiled by ctest's layout tests with one room's include path: the core
// room must not see the interpreter (layout_core_cannot_include_interp, which
// must fail), while the lod room may (layout_lod_includes_interp, the control).
#include "interp/derive.hpp"

int main() { return 0; }
