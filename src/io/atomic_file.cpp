// Output files: the atomic write that every writer goes through, and the
// dispatch from an output path's extension to its writer.
//
// Atomicity is the classic POSIX recipe: write a uniquely named temporary
// file in the target's directory (same file system, so rename cannot copy),
// fsync it, then rename(2) it over the target, which replaces the directory
// entry in one step. Readers see the old file or the new one, never a part.
#include "proclod/io.hpp"
#include "write_hooks.hpp"

#include <atomic>
#include <chrono>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

namespace proclod {

void (*write_hooks::after_partial_write)(const std::string& temp) = nullptr;

namespace {

std::string temp_path_for(const std::string& path) {
    // pid + counter: unique across processes and across threads of this one.
    static std::atomic<unsigned> counter{0};
    return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

void report_os_error(Diagnostics& diags, const std::string& path, const char* what, int err) {
    diags.error({}, "cannot write '" + path + "': " + what + std::strerror(err));
}

// Writes all of `bytes`, retrying short writes and EINTR. Returns 0 or errno.
int write_all(int fd, std::string_view bytes) {
    const char* data = bytes.data();
    std::size_t left = bytes.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, data, left);
        if (n < 0) {
            if (errno == EINTR) continue;
            return errno;
        }
        data += n;
        left -= static_cast<std::size_t>(n);
    }
    return 0;
}

// Makes the rename durable too; failure here loses nothing already visible,
// so it is not reported.
void sync_directory_of(const std::string& path) {
    std::string dir = std::filesystem::path(path).parent_path().string();
    if (dir.empty()) dir = ".";
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    ::fsync(fd);
    ::close(fd);
}

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

}  // namespace

// The pieces are written one after the other, so a writer with a large
// binary part (GLB) need not copy everything into one buffer first.
// Declared where it is used (gltf_writer.cpp): it is internal to src/io.
bool write_file_atomic_parts(const std::string& path, const std::vector<std::string_view>& parts,
                             Diagnostics& diags) {
    const std::string temp = temp_path_for(path);
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
        report_os_error(diags, path, "", errno);
        return false;
    }
    int err = 0;
    if (write_hooks::after_partial_write && !parts.empty()) {  // crash tests only
        const std::size_t half = parts[0].size() / 2;
        err = write_all(fd, parts[0].substr(0, half));
        if (err == 0) write_hooks::after_partial_write(temp);
        if (err == 0) err = write_all(fd, parts[0].substr(half));
        for (std::size_t i = 1; i < parts.size() && err == 0; ++i) err = write_all(fd, parts[i]);
    } else {
        for (std::size_t i = 0; i < parts.size() && err == 0; ++i) err = write_all(fd, parts[i]);
    }
    const char* stage = "";
    if (err == 0 && ::fsync(fd) != 0) { err = errno; stage = "fsync: "; }
    if (::close(fd) != 0 && err == 0) { err = errno; stage = "close: "; }
    if (err == 0 && ::rename(temp.c_str(), path.c_str()) != 0) { err = errno; stage = "rename: "; }
    if (err != 0) {
        ::unlink(temp.c_str());
        report_os_error(diags, path, stage, err);
        return false;
    }
    sync_directory_of(path);
    return true;
}

bool write_file_atomic(const std::string& path, std::string_view bytes, Diagnostics& diags) {
    return write_file_atomic_parts(path, {bytes}, diags);
}

namespace {

// NAME.tmp.PID.N, as temp_path_for makes them.
bool is_temp_name(const std::string& name) {
    const std::size_t at = name.rfind(".tmp.");
    if (at == std::string::npos || at == 0) return false;
    const std::string rest = name.substr(at + 5);
    const std::size_t dot = rest.find('.');
    if (dot == 0 || dot == std::string::npos || dot + 1 == rest.size()) return false;
    for (std::size_t i = 0; i < rest.size(); ++i)
        if (i != dot && !std::isdigit(static_cast<unsigned char>(rest[i]))) return false;
    return true;
}

}  // namespace

int remove_stale_temp_files(const std::string& dir, int min_age_seconds) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::directory_iterator it(dir.empty() ? "." : dir, ec);
    if (ec) return 0;
    const auto now = fs::file_time_type::clock::now();
    int removed = 0;
    for (const fs::directory_iterator end; it != end; it.increment(ec)) {
        if (ec) break;
        const fs::path& p = it->path();
        if (!is_temp_name(p.filename().string()) || !it->is_regular_file(ec)) continue;
        const fs::file_time_type t = fs::last_write_time(p, ec);
        if (ec || now - t < std::chrono::seconds(min_age_seconds)) continue;
        if (fs::remove(p, ec)) ++removed;
    }
    return removed;
}

bool write_model(const Model& model, const std::string& path, Diagnostics& diags, const GltfOptions& gltf) {
    const std::string ext = lower_extension(path);
    if (ext == ".glb" || ext == ".gltf") return write_gltf(model, path, diags, gltf);
    if (ext == ".obj") return write_obj(model, path, diags);
    if (ext.empty())
        diags.error({}, "output file '" + path + "' has no extension (use .glb, .gltf or .obj)");
    else
        diags.error({}, "unknown output format '" + ext + "' (use .glb, .gltf or .obj)");
    return false;
}

}  // namespace proclod
