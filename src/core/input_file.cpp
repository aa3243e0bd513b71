// Whole-file reads of inputs under a size limit (Limits::max_input_bytes).
//
// Every reader of a user file (rule files, imports, the LoD configuration,
// lots, lot maps, assets and the files they name, textures, impostor
// images, level-cache entries) comes through open_input_file: the file is
// opened without blocking (a FIFO with no writer, a terminal), then fstat on
// the opened descriptor says what it is. Only a regular file is read, and
// only once its size is known to be within the limit; the read itself stops
// at the limit too (the file may grow while it is read). Checking the
// descriptor, not the name, leaves no gap between the check and the read.
#include "core/files.hpp"

#include <algorithm>
#include <cerrno>
#include <new>
#include <vector>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace proclod {

namespace {

std::string too_large(std::uint64_t size, std::uint64_t max, const char* limit, const char* raise) {
    std::string s = "is " + (size > max ? std::to_string(size) + " bytes, more" : std::string("more")) + " than the " +
                    limit + " of " + std::to_string(max) + " bytes";
    if (raise && *raise) s += std::string(" (raise it with ") + raise + ")";
    return s;
}

const char* kind_of(mode_t mode) {
    if (S_ISDIR(mode)) return "is a directory, not a regular file";
    if (S_ISFIFO(mode)) return "is a named pipe (FIFO), not a regular file";
    if (S_ISSOCK(mode)) return "is a socket, not a regular file";
    if (S_ISCHR(mode) || S_ISBLK(mode)) return "is a device, not a regular file";
    if (S_ISLNK(mode)) return "is a symbolic link (refused here)";
    return "is not a regular file";
}

struct Fd {
    int fd = -1;
    ~Fd() {
        if (fd >= 0) ::close(fd);
    }
};

template <class Buffer>
InputStatus read_into(const std::string& path, Buffer& text, std::string& error, const InputReadOptions& options) {
    text.clear();
    error.clear();
    int flags = O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY;
    if (options.no_follow) flags |= O_NOFOLLOW;
    Fd f;
    do f.fd = ::open(path.c_str(), flags);
    while (f.fd < 0 && errno == EINTR);
    if (f.fd < 0) {
        const int e = errno;
        if (e == ENOENT || e == ENOTDIR) {
            error = "does not exist";
            return InputStatus::Missing;
        }
        if (e == ELOOP && options.no_follow) {
            error = kind_of(S_IFLNK);
            return InputStatus::NotRegular;
        }
        error = std::string("cannot be opened: ") + std::strerror(e);
        return InputStatus::Unreadable;
    }
    struct stat st {};
    if (::fstat(f.fd, &st) != 0) {
        error = std::string("cannot be read: ") + std::strerror(errno);
        return InputStatus::Unreadable;
    }
    if (!S_ISREG(st.st_mode)) {
        error = kind_of(st.st_mode);
        return InputStatus::NotRegular;
    }
    const std::uint64_t max = options.max_bytes;
    const std::uint64_t size = st.st_size > 0 ? std::uint64_t(st.st_size) : 0;
    if (size > max) {
        error = too_large(size, max, options.limit_name, options.raise_with);
        return InputStatus::TooLarge;
    }
    // A regular file: clear O_NONBLOCK (it does not apply, but say so).
    if (const int fl = ::fcntl(f.fd, F_GETFL); fl >= 0) ::fcntl(f.fd, F_SETFL, fl & ~O_NONBLOCK);
    try {
        text.resize(std::size_t(size));
    } catch (const std::bad_alloc&) {
        error = "is " + std::to_string(size) + " bytes, too large to hold in memory";
        return InputStatus::TooLarge;
    }
    // Read what fstat said, then one more chunk to see whether it grew.
    std::size_t have = 0;
    for (;;) {
        if (have == text.size()) {
            if (text.size() >= max) {
                char probe;
                ssize_t n;
                do n = ::read(f.fd, &probe, 1);
                while (n < 0 && errno == EINTR);
                if (n > 0) {
                    error = too_large(0, max, options.limit_name, options.raise_with);
                    text.clear();
                    return InputStatus::TooLarge;
                }
                if (n < 0) break;
                return InputStatus::Ok;
            }
            const std::uint64_t grow = std::min<std::uint64_t>(max - text.size(), 1u << 16);
            text.resize(text.size() + std::size_t(grow));
        }
        ssize_t n;
        do n = ::read(f.fd, reinterpret_cast<char*>(text.data()) + have, text.size() - have);
        while (n < 0 && errno == EINTR);
        if (n < 0) break;
        if (n == 0) {
            text.resize(have);
            return InputStatus::Ok;
        }
        have += std::size_t(n);
    }
    error = std::string("cannot be read: ") + std::strerror(errno);
    text.clear();
    return InputStatus::Unreadable;
}

}  // namespace

InputStatus read_input_file(const std::string& path, std::string& text, std::string& error,
                            const InputReadOptions& options) {
    return read_into(path, text, error, options);
}

InputStatus read_input_file(const std::string& path, std::vector<unsigned char>& bytes, std::string& error,
                            const InputReadOptions& options) {
    return read_into(path, bytes, error, options);
}

bool read_input_file(const std::string& path, std::string& text, std::string& error, std::uint64_t max) {
    InputReadOptions options;
    options.max_bytes = max;
    return read_input_file(path, text, error, options) == InputStatus::Ok;
}

InputStatus probe_input_file(const std::string& path, std::uint64_t& size, std::string& error) {
    size = 0;
    error.clear();
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
        const int e = errno;
        error = e == ENOENT || e == ENOTDIR ? std::string("does not exist")
                                            : std::string("cannot be read: ") + std::strerror(e);
        return e == ENOENT || e == ENOTDIR ? InputStatus::Missing : InputStatus::Unreadable;
    }
    if (!S_ISREG(st.st_mode)) {
        error = kind_of(st.st_mode);
        return InputStatus::NotRegular;
    }
    size = st.st_size > 0 ? std::uint64_t(st.st_size) : 0;
    return InputStatus::Ok;
}

}  // namespace proclod
