// Bounded reads and atomic writes of whole files.
//
// Input size limits shared by the readers of whole files: rule files and
// their imports, lots (GeoJSON, OBJ), lot maps. The limit is process wide
// (the CLI sets it from --max-input-bytes); the interpreter's own limits are
// in DeriveOptions, the LoD configuration has its own 16 MiB cap.
//
// Every writer is atomic: it writes a temporary file beside the target and
// renames it over the target, so the target path either holds a complete
// file or is untouched.
#pragma once

#include "proclod/diagnostics.hpp"

#include <cstdint>
#include <string>
#include <string_view>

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

/// Writes `bytes` to `path` atomically. Returns false (and reports) on failure.
bool write_file_atomic(const std::string& path, std::string_view bytes, Diagnostics& diags);

/// A temporary file of write_file_atomic ("NAME.tmp.PID.N") that has not been
/// modified for this long has no live writer: writers write without pause.
inline constexpr int kStaleTempSeconds = 600;

/// Removes the temporary files of write_file_atomic directly in `dir` that
/// were left by writers killed mid-write (not modified for `min_age_seconds`;
/// live writers elsewhere, even on other hosts, are never touched). Returns
/// how many were removed; a missing or unreadable folder removes nothing.
int remove_stale_temp_files(const std::string& dir, int min_age_seconds = kStaleTempSeconds);

}  // namespace proclod
