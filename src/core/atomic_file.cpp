// Output files: the atomic write that every writer goes through, and the
// dispatch from an output path's extension to its writer.
//
// Atomicity is the classic POSIX recipe: write a uniquely named temporary
// file in the target's directory (same file system, so rename cannot copy),
// fsync it, then rename(2) it over the target, which replaces the directory
// entry in one step. Readers see the old file or the new one, never a part.
// StagedFiles splits the recipe in two so that the files of one output (an
// OBJ and its MTL) or of one run (every frame, the statistics) are all
// written before any is renamed into place, and renames them all or none.
//
// Cleanup on signals: every temporary file is listed, while it exists, in a
// fixed array of atomic pointers (no allocation, no lock in the handler). A
// handler takes each entry with an atomic exchange, so an entry is freed
// either by its owner or by nobody, and unlinks it; then the signal is raised
// again with the default disposition.
#include "core/files.hpp"
#include "core/write_hooks.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#if defined(__linux__)
#include <sys/syscall.h>
#endif

namespace proclod {

void (*write_hooks::after_partial_write)(const std::string& temp) = nullptr;

// ---- the registry of paths removed on signals ----------------------------------

namespace {

constexpr std::size_t kCleanupSlots = 8192;
// Each entry is malloc'ed: a kind byte ('f' file, 'd' folder) and the path.
std::atomic<char*> g_cleanup[kCleanupSlots];
std::atomic<std::size_t> g_cleanup_next{0};

// Removes the entries of folder `path` (one level: the private folders hold
// only files), with raw directory reads: opendir allocates, which a signal
// handler must not. Then the folder itself.
void remove_folder_now(const char* path) {
#if defined(__linux__)
    const int fd = ::open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
        struct Dirent64 {
            std::uint64_t ino;
            std::int64_t off;
            unsigned short reclen;
            unsigned char type;
            char name[1];
        };
        alignas(8) char buf[4096];
        // Unlinking while reading may skip entries: read again until a pass
        // removes nothing.
        for (int pass = 0; pass < 64; ++pass) {
            bool removed = false;
            ::lseek(fd, 0, SEEK_SET);
            for (;;) {
                const long n = ::syscall(SYS_getdents64, fd, buf, sizeof buf);
                if (n <= 0) break;
                for (long at = 0; at < n;) {
                    const auto* d = reinterpret_cast<const Dirent64*>(buf + at);
                    const char* name = d->name;
                    const bool dots = name[0] == '.' && (name[1] == 0 || (name[1] == '.' && name[2] == 0));
                    if (!dots && ::unlinkat(fd, name, 0) == 0) removed = true;
                    at += d->reclen;
                }
            }
            if (!removed) break;
        }
        ::close(fd);
    }
#endif
    ::rmdir(path);
}

void remove_registered_now() {
    for (std::atomic<char*>& slot : g_cleanup) {
        char* entry = slot.exchange(nullptr);
        if (!entry) continue;  // never freed here: the process is ending
        if (entry[0] == 'd') remove_folder_now(entry + 1);
        else ::unlink(entry + 1);
    }
}

extern "C" void proclod_cleanup_on_signal(int sig) {
    const int saved = errno;
    remove_registered_now();
    // SA_RESETHAND restored the default disposition; the raised signal is
    // delivered as the handler returns, and ends the process.
    ::raise(sig);
    errno = saved;
}

bool pid_running(long pid) { return pid > 0 && (::kill(pid_t(pid), 0) == 0 || errno == EPERM); }

}  // namespace

int register_cleanup_path(const std::string& path, bool folder) {
    char* entry = static_cast<char*>(std::malloc(path.size() + 2));
    if (!entry) return -1;
    entry[0] = folder ? 'd' : 'f';
    std::memcpy(entry + 1, path.c_str(), path.size() + 1);
    const std::size_t start = g_cleanup_next.fetch_add(1, std::memory_order_relaxed);
    for (std::size_t i = 0; i < kCleanupSlots; ++i) {
        const std::size_t slot = (start + i) % kCleanupSlots;
        char* expected = nullptr;
        if (g_cleanup[slot].compare_exchange_strong(expected, entry)) return int(slot);
    }
    std::free(entry);
    return -1;
}

void unregister_cleanup_path(int slot) {
    if (slot < 0 || std::size_t(slot) >= kCleanupSlots) return;
    std::free(g_cleanup[std::size_t(slot)].exchange(nullptr));
}

void install_cleanup_on_signals() {
    static std::atomic<bool> installed{false};
    if (installed.exchange(true)) return;
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
        struct sigaction old {};
        if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;  // e.g. nohup
        struct sigaction sa {};
        sa.sa_handler = proclod_cleanup_on_signal;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = SA_RESETHAND;
        ::sigaction(sig, &sa, nullptr);
    }
}

std::string file_identity(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0)
        return "inode " + std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
    std::error_code ec;
    std::filesystem::path abs = std::filesystem::absolute(path, ec);
    if (ec) abs = path;
    const std::filesystem::path canonical = std::filesystem::weakly_canonical(abs, ec);
    return "path " + (ec ? abs.lexically_normal() : canonical).string();
}

bool same_file(const std::string& a, const std::string& b) { return file_identity(a) == file_identity(b); }

// ---- private folders --------------------------------------------------------------

namespace {

// "proclod-TAG-PID-XXXXXX" folders of processes no longer running here.
void remove_dead_private_folders(const std::filesystem::path& tmp, const std::string& tag) {
    namespace fs = std::filesystem;
    const std::string prefix = "proclod-" + tag + "-";
    std::error_code ec;
    fs::directory_iterator it(tmp, ec);
    if (ec) return;
    for (const fs::directory_iterator end; it != end; it.increment(ec)) {
        if (ec) break;
        const std::string name = it->path().filename().string();
        if (name.rfind(prefix, 0) != 0) continue;
        const std::string rest = name.substr(prefix.size());
        const std::size_t dash = rest.find('-');
        if (dash == 0 || dash == std::string::npos || rest.size() - dash - 1 != 6) continue;
        if (!std::all_of(rest.begin(), rest.begin() + std::ptrdiff_t(dash),
                         [](unsigned char c) { return std::isdigit(c); }))
            continue;
        if (dash > 9 || pid_running(std::stol(rest.substr(0, dash)))) continue;
        if (!it->is_directory(ec) || it->is_symlink(ec)) continue;
        fs::remove_all(it->path(), ec);
    }
}

}  // namespace

PrivateFolder::PrivateFolder(const std::string& tag) {
    std::error_code ec;
    const std::filesystem::path tmp = std::filesystem::temp_directory_path(ec);
    if (ec) return;
    remove_dead_private_folders(tmp, tag);
    std::string templ = (tmp / ("proclod-" + tag + "-" + std::to_string(::getpid()) + "-XXXXXX")).string();
    if (!::mkdtemp(templ.data())) return;
    path_ = templ;
    slot_ = register_cleanup_path(path_, true);
}

PrivateFolder::~PrivateFolder() {
    if (path_.empty()) return;
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
    unregister_cleanup_path(slot_);
}

// ---- atomic writes ---------------------------------------------------------------

std::string temp_path_for(const std::string& path) {
    // pid + counter: unique across processes and across threads of this one.
    static std::atomic<unsigned> counter{0};
    return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

namespace {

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
void sync_directory(std::string dir) {
    if (dir.empty()) dir = ".";
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    ::fsync(fd);
    ::close(fd);
}

}  // namespace

StagedFiles::~StagedFiles() { discard(); }

void StagedFiles::discard() {
    for (const auto& f : files_) {
        ::unlink(f.temp.c_str());
        unregister_cleanup_path(f.slot);
    }
    files_.clear();
}

std::vector<std::string> StagedFiles::targets() const {
    std::vector<std::string> out;
    for (const Staged& f : files_) out.push_back(f.target);
    return out;
}

// The pieces are written one after the other, so a writer with a large
// binary part (GLB) need not copy everything into one buffer first.
bool StagedFiles::add(const std::string& target, const std::vector<std::string_view>& parts, Diagnostics& diags) {
    const std::string temp = temp_path_for(target);
    const int slot = register_cleanup_path(temp);  // before it exists: a signal may come at any time
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
        const int err = errno;
        unregister_cleanup_path(slot);
        report_os_error(diags, target, "", err);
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
    if (err != 0) {
        ::unlink(temp.c_str());
        unregister_cleanup_path(slot);
        report_os_error(diags, target, stage, err);
        return false;
    }
    files_.push_back({temp, target, slot});
    return true;
}

bool StagedFiles::commit(Diagnostics& diags) {
    // A folder in a target's place would fail its rename: before any.
    for (const Staged& f : files_) {
        struct stat st {};
        if (::stat(f.target.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
            report_os_error(diags, f.target, "", EISDIR);
            discard();
            return false;
        }
    }
    // What each rename replaces, kept as a hard link until all succeeded.
    struct Undo {
        std::string backup;  ///< empty: no copy of the old file (none, or no hard links here)
        int slot = -1;
        bool existed = false;
    };
    std::vector<Undo> undo(files_.size());
    for (std::size_t i = 0; i < files_.size(); ++i) {
        struct stat st {};
        if (::lstat(files_[i].target.c_str(), &st) != 0) continue;
        undo[i].existed = true;
        std::string backup = temp_path_for(files_[i].target);
        const int slot = register_cleanup_path(backup);
        if (::link(files_[i].target.c_str(), backup.c_str()) == 0) {
            undo[i].backup = std::move(backup);
            undo[i].slot = slot;
        } else {
            unregister_cleanup_path(slot);
        }
    }
    const auto drop_backups = [&] {
        for (Undo& u : undo)
            if (!u.backup.empty()) {
                ::unlink(u.backup.c_str());
                unregister_cleanup_path(u.slot);
            }
    };
    std::vector<std::string> dirs;
    for (std::size_t done = 0; done < files_.size(); ++done) {
        const Staged& f = files_[done];
        if (::rename(f.temp.c_str(), f.target.c_str()) != 0) {
            report_os_error(diags, f.target, "rename: ", errno);
            // Put back what the earlier renames replaced, newest first.
            for (std::size_t j = done; j-- > 0;) {
                const Staged& g = files_[j];
                if (!undo[j].backup.empty()) {
                    if (::rename(undo[j].backup.c_str(), g.target.c_str()) == 0) {
                        unregister_cleanup_path(undo[j].slot);
                        undo[j].backup.clear();
                    }
                } else if (!undo[j].existed) {
                    ::unlink(g.target.c_str());
                }
                unregister_cleanup_path(g.slot);
                files_[j].slot = -1;
            }
            drop_backups();
            files_.erase(files_.begin(), files_.begin() + std::ptrdiff_t(done));
            discard();
            return false;
        }
        std::string dir = std::filesystem::path(f.target).parent_path().string();
        if (std::find(dirs.begin(), dirs.end(), dir) == dirs.end()) dirs.push_back(std::move(dir));
    }
    for (const Staged& f : files_) unregister_cleanup_path(f.slot);
    files_.clear();
    drop_backups();
    for (const std::string& dir : dirs) sync_directory(dir);
    return true;
}

bool write_file_atomic(const std::string& path, std::string_view bytes, Diagnostics& diags) {
    StagedFiles staged;
    return staged.add(path, {bytes}, diags) && staged.commit(diags);
}

namespace {

// NAME.tmp.PID.N, as temp_path_for makes them; `pid` gets PID (0 when it
// does not fit a long).
bool is_temp_name(const std::string& name, long& pid) {
    const std::size_t at = name.rfind(".tmp.");
    if (at == std::string::npos || at == 0) return false;
    const std::string rest = name.substr(at + 5);
    const std::size_t dot = rest.find('.');
    if (dot == 0 || dot == std::string::npos || dot + 1 == rest.size()) return false;
    for (std::size_t i = 0; i < rest.size(); ++i)
        if (i != dot && !std::isdigit(static_cast<unsigned char>(rest[i]))) return false;
    pid = dot <= 9 ? std::stol(rest.substr(0, dot)) : 0;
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
        long pid = 0;
        if (!is_temp_name(p.filename().string(), pid) || !it->is_regular_file(ec)) continue;
        const fs::file_time_type t = fs::last_write_time(p, ec);
        if (ec) continue;
        const auto age = now - t;
        const bool dead_writer = pid > 0 && !pid_running(pid) && age >= std::chrono::seconds(kDeadWriterTempSeconds);
        if (age < std::chrono::seconds(min_age_seconds) && !dead_writer) continue;
        if (fs::remove(p, ec)) ++removed;
    }
    return removed;
}

}  // namespace proclod
