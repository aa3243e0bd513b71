// Small helpers the test files share: reading a whole file and making an
// empty scratch folder per test and process (ctest runs tests in parallel).
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

namespace proclod::test {

/// The bytes of `p` (empty when it cannot be read).
inline std::string read_file(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// An empty folder `proclod_<suite>_<name>_<pid>` in the system's temp folder.
inline std::filesystem::path fresh_temp_dir(const std::string& suite, const std::string& name) {
    const std::filesystem::path d =
        std::filesystem::temp_directory_path() / ("proclod_" + suite + "_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
}

}  // namespace proclod::test
