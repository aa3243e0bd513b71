// The paper's Fig. 4/5 facade in CGA, shared by the LoD tests: windows of two
// floor kinds, each a glass and a frame insert, a door inserted by its own
// rule, and explicit-terminal walls. With helpers to look at rule ASTs and
// count inserts.
#pragma once

#include "grammar/ast.hpp"
#include "proclod/model.hpp"

#include <map>
#include <string>
#include <vector>

namespace proclod::test {

inline const char* kFacadeRules = R"(
Lot --> extrude(8) comp(f){ front: Facade | all: Wall. }
Facade --> split(y){ 4: Bottom | ~4: Upper }
Bottom --> split(x){ 2: Door | { ~3: Window }* }
Upper --> split(x){ ~3.5: Window }*
Window --> s('0.6, '0.6, 0.2) center(xy) Glass Frame
Glass --> i("glass.obj")
Frame --> i("frame.obj")
Door --> i("door.obj")
)";

/// A unit box of 12 triangles, as OBJ.
inline const char* kUnitBoxObj =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 4 7 3\nf 4 8 7\nf 1 5 8\nf 1 8 4\nf 2 3 7\nf 2 7 6\n";

using Names = std::vector<std::string>;

inline const ast::Rule* find_rule(const ast::File& f, const std::string& name) {
    for (const ast::Rule& r : f.rules)
        if (r.name == name) return &r;
    return nullptr;
}

/// The names of a sequence's statements, in order.
inline Names call_names(const ast::Seq& seq) {
    Names out;
    for (const ast::Stmt& s : seq) out.push_back(s.name);
    return out;
}

/// Inserted instances per asset path (one per instance, not per material part).
inline std::map<std::string, int> insert_counts(const Model& m) {
    std::map<std::string, int> out;
    for (const Leaf& l : m.leaves)
        if (l.asset >= 0 && l.part == 0) ++out[m.assets[std::size_t(l.asset)]];
    return out;
}

}  // namespace proclod::test
