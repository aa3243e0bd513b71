// Automatic LoD by graph rewriting (paper §5.2): the artist's rule set gets
// Focus, ConditionalLoD and InsertLoD commands without being touched by hand.
//
//  - Insert grouping: every i() in a target rule becomes InsertLoD. Inserts
//    whose rules share one predecessor and receive its shape unchanged (they
//    are direct successors in its top-level sequence, as in Fig. 4's
//    `Win --> Glass Frame`) form one group, with one ConditionalLoD placed in
//    the predecessor just before the first of them; any other insert rule is
//    a group of its own, its ConditionalLoD just before the InsertLoD.
//  - Focus placement: for a selection such as "Bottom and Window", a Focus is
//    placed at the start of the first rule, in topological order, whose
//    products can carry every tag the selection needs (Fig. 5). When products
//    reach that combination along other paths too, each other rule where it
//    first holds gets one as well, so no product is missed; each Focus tests
//    the product's actual tags at derivation time.
//
// Imported rule files are rewritten like the main file: the result is a new
// AST of the main file plus one of each imported file the rewrite changed.
// They print as CGA text and resolve like any other files (build_program
// takes the changed imports as overrides).
#pragma once

#include "grammar/ast.hpp"
#include "proclod/diagnostics.hpp"
#include "resolve/program.hpp"

#include <memory>
#include <string>
#include <vector>

namespace proclod {

struct FocusSelection {
    std::string name;    ///< the tag products get (a valid identifier)
    std::string select;  ///< boolean tag expression
    SourceLoc loc;       ///< where the selection is written (for diagnostics)
};

struct LodRewriteOptions {
    std::vector<std::string> targets{"*"};  ///< globs over rule names (glob_match): whose inserts get LoD
    SourceLoc targets_loc;
    std::vector<FocusSelection> focus;
    std::string start_rule;                 ///< as for derive (empty: the program's default)
};

struct InsertGroup {
    std::string at;                   ///< rule that holds the ConditionalLoD
    std::vector<std::string> inserts; ///< rules whose inserts became InsertLoD in this group
};

struct FocusPlacement {
    std::string name, select;
    std::vector<std::string> rules;   ///< where a Focus was placed, in topological order
};

struct LodRewrite {
    std::unique_ptr<ast::File> file;  ///< the rewritten main file (unresolved)
    /// The rewritten imported files the rewrite changed (unresolved), keyed by
    /// namespace index as build_program's overrides; unchanged imports are absent.
    ImportOverrides imports;
    std::vector<InsertGroup> groups;
    std::vector<FocusPlacement> focus;
    int inserts_replaced = 0;
};

/// Rewrites `program`'s rule files for LoD. `program` must have been loaded
/// from files (each is parsed again to get an AST to edit). Returns false
/// when a file cannot be re-read or a selection does not parse; unknown tags
/// in a selection are warnings naming the nearest tags.
bool rewrite_for_lod(const Program& program, const LodRewriteOptions& options, LodRewrite& out,
                     Diagnostics& diags);

}  // namespace proclod
