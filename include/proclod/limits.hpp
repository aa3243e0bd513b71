// Input size limits shared by the readers of whole files: rule files and
// their imports, lots (GeoJSON, OBJ), lot maps. The limit is process wide
// (the CLI sets it from --max-input-bytes); the interpreter's own limits are
// in DeriveOptions, the LoD configuration has its own 16 MiB cap.
#pragma once

#include <cstdint>
#include <string>

namespace proclod {

inline constexpr std::uint64_t kDefaultMaxInputBytes = std::uint64_t(256) << 20;  // 256 MiB

/// The largest input file read_input_file reads. Thread safe.
std::uint64_t max_input_bytes();
void set_max_input_bytes(std::uint64_t bytes);

/// Reads the whole regular file `path`, of at most max_input_bytes() bytes,
/// into `text`. On failure returns false with `error` saying why, as a phrase
/// to follow the file's name ("is 300000000 bytes, more than the input size
/// limit of 268435456 bytes (raise it with --max-input-bytes)").
bool read_input_file(const std::string& path, std::string& text, std::string& error);

}  // namespace proclod
