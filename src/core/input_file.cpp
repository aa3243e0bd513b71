// Whole-file reads of inputs under a size limit (Limits::max_input_bytes).
#include "core/files.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

namespace proclod {

namespace {

std::string too_large(std::uint64_t size, std::uint64_t max) {
    return "is " + (size > max ? std::to_string(size) + " bytes, more" : std::string("more")) +
           " than the input size limit of " + std::to_string(max) + " bytes (raise it with --max-input-bytes)";
}

}  // namespace

bool read_input_file(const std::string& path, std::string& text, std::string& error, std::uint64_t max) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
        error = "is a directory";
        return false;
    }
    // A regular file says its size; a pipe or device is read up to the limit.
    if (const std::uintmax_t size = fs::file_size(path, ec); !ec && size > max) {
        error = too_large(size, max);
        return false;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        error = std::string("cannot be opened: ") + std::strerror(errno);
        return false;
    }
    text.clear();
    std::vector<char> buf(1 << 16);
    while (in.read(buf.data(), std::streamsize(buf.size())) || in.gcount() > 0) {
        text.append(buf.data(), std::size_t(in.gcount()));
        if (text.size() > max) {
            error = too_large(0, max);
            text.clear();
            return false;
        }
    }
    if (in.bad()) {
        error = std::string("cannot be read: ") + std::strerror(errno);
        return false;
    }
    return true;
}

}  // namespace proclod
