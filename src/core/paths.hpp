// Paths. Confinement: files named by rule files (imports, assets) are read only
// from under the folders the user allowed, so a rule file from a stranger
// cannot read ~/.ssh through `..`, an absolute path or a symbolic link.
#pragma once

#include <string>
#include <vector>

namespace proclod {

/// Whether `path` (resolved: symbolic links followed, `..` removed) lies in
/// or under one of `roots` (resolved the same way). A path that does not
/// exist yet is judged by its existing parent folders.
bool path_within(const std::string& path, const std::vector<std::string>& roots);

/// The extension of `path` with its dot, in lower case ("x/A.GLB" -> ".glb";
/// "" when it has none).
std::string lower_extension(const std::string& path);

/// "a, b" of the roots for messages.
std::string roots_text(const std::vector<std::string>& roots);

}  // namespace proclod
