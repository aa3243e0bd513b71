// Parsing CGA rule files into ASTs, and printing ASTs back as CGA text.
#pragma once

#include "grammar/ast.hpp"
#include "proclod/diagnostics.hpp"
#include "proclod/limits.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace proclod {

/// Parses `text` (UTF-8 or Latin-1). Syntax errors are reported to `diags`
/// with file:line:col; the parser recovers at the next declaration, so one
/// run reports several errors. Always returns a File (possibly partial).
std::unique_ptr<ast::File> parse_source(std::string_view text, const std::string& path, Diagnostics& diags);

/// Reads (at most `max_input_bytes`) and parses a file; an unreadable file is
/// reported and gives null.
std::unique_ptr<ast::File> parse_file(const std::string& path, Diagnostics& diags,
                                      std::uint64_t max_input_bytes = Limits{}.max_input_bytes);

/// Prints a file back as CGA text that parses to the same AST.
std::string print_file(const ast::File& file);
std::string print_expr(const ast::Expr& expr);
std::string print_seq(const ast::Seq& seq);

/// Structural equality of ASTs, ignoring source locations and resolution.
bool same_ast(const ast::File& a, const ast::File& b);

}  // namespace proclod
