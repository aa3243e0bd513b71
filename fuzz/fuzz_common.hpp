// Shared helpers of the libFuzzer targets (fuzz/fuzz_*.cpp).
//
// Every target: inputs larger than its cap are skipped (return 0) so that the
// fuzzer spends its time on structure rather than size; a broken invariant is
// a __builtin_trap() so libFuzzer saves the input as a crash.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <unistd.h>

namespace proclod_fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
    return {reinterpret_cast<const char*>(data), size};
}

/// A private scratch folder for the targets that must go through files
/// (read_lots, load_obj): one per process, under $TMPDIR, made empty at start.
/// The file names inside it are fixed so that the interned paths of
/// diagnostics do not grow with the number of inputs.
inline const std::filesystem::path& scratch_dir() {
    static const std::filesystem::path dir = [] {
        std::filesystem::path d = std::filesystem::temp_directory_path() /
                                  ("proclod_fuzz_" + std::to_string(::getpid()));
        std::error_code ec;
        std::filesystem::remove_all(d, ec);
        std::filesystem::create_directories(d);
        return d;
    }();
    return dir;
}

/// Writes `bytes` to scratch_dir()/name and returns the path.
inline std::string scratch_file(const std::string& name, std::string_view bytes) {
    const std::string path = (scratch_dir() / name).string();
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    out.close();
    if (!out) __builtin_trap();  // the scratch folder must be writable
    return path;
}

/// A path inside a folder that does not exist: rule files "read" from there
/// find no imports and no assets, so a run depends on its input only.
inline const std::string& phantom_rule_path() {
    static const std::string path = "/nonexistent-proclod-fuzz/fuzz.cga";
    return path;
}

}  // namespace proclod_fuzz
