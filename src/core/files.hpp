// Bounded reads and atomic writes of whole files.
//
// Every reader of a whole file goes through read_input_file: regular files
// only, opened without blocking, size checked before reading, read bounded.
// Rule files and their imports, lots and lot maps read at most
// Limits::max_input_bytes; the LoD configuration has its own 16 MiB cap
// (kMaxLodConfigBytes); assets their Limits::max_asset_bytes.
//
// Every writer is atomic: it writes a temporary file beside the target and
// renames it over the target, so the target path either holds a complete
// file or is untouched. Temporary files have one naming scheme,
// "NAME.tmp.PID.N" (temp_path_for), and live ones are listed in a fixed
// registry that the handlers of install_cleanup_on_signals() remove on
// SIGINT, SIGTERM or SIGHUP; those left by killed processes are swept by
// remove_stale_temp_files.
#pragma once

#include "proclod/diagnostics.hpp"
#include "proclod/limits.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace proclod {

/// What read_input_file found.
enum class InputStatus {
    Ok,          ///< read in full
    Missing,     ///< no such file
    NotRegular,  ///< a folder, FIFO, socket, device (or a symbolic link with no_follow)
    TooLarge,    ///< more than the limit
    Unreadable,  ///< cannot be opened or read (permissions, I/O error)
};

/// How read_input_file reads, and how its limit is named in errors.
struct InputReadOptions {
    std::uint64_t max_bytes = Limits{}.max_input_bytes;
    const char* limit_name = "input size limit";      ///< "is N bytes, more than the LIMIT_NAME of M bytes"
    const char* raise_with = "--max-input-bytes";     ///< "(raise it with RAISE_WITH)"; null or "" for none
    bool no_follow = false;                           ///< refuse a symbolic link at `path` itself
};

/// Reads the whole regular file `path`, of at most `options.max_bytes`
/// bytes, into `text`: the one way the program reads an input file. The
/// file is opened without blocking and checked on the opened descriptor
/// (fstat), so a FIFO, device or folder is refused without a wait, and the
/// size is checked before anything is read (a sparse file of many GB costs
/// nothing); the read is bounded by the limit even if the file grows. On
/// failure `error` says why, as a phrase to follow the file's name ("is
/// 300000000 bytes, more than the input size limit of 268435456 bytes (raise
/// it with --max-input-bytes)") and `text` is empty.
InputStatus read_input_file(const std::string& path, std::string& text, std::string& error,
                            const InputReadOptions& options);

/// The same, into bytes.
InputStatus read_input_file(const std::string& path, std::vector<unsigned char>& bytes, std::string& error,
                            const InputReadOptions& options);

/// read_input_file with the input size limit `max_bytes`; true when read.
bool read_input_file(const std::string& path, std::string& text, std::string& error,
                     std::uint64_t max_bytes = Limits{}.max_input_bytes);

/// What a file at `path` is without opening it (for existence checks that do
/// not read: a texture a writer names). Ok with `size` for a regular file.
InputStatus probe_input_file(const std::string& path, std::uint64_t& size, std::string& error);

/// Writes `bytes` to `path` atomically. Returns false (and reports) on failure.
bool write_file_atomic(const std::string& path, std::string_view bytes, Diagnostics& diags);

/// A fresh temporary name beside `path`: "PATH.tmp.PID.N" (unique across
/// processes and across the threads of this one). Every temporary file of an
/// atomic write has a name of this form.
std::string temp_path_for(const std::string& path);

/// Files written in full (and fsynced) under temporary names beside their
/// targets (temp_path_for), then renamed over their targets together by
/// commit(): the files of one output (an OBJ and its MTL) or of a whole run
/// appear only once all of them are written. What is not committed is
/// removed by discard() or the destructor, and by the signal handlers of
/// install_cleanup_on_signals() while it is being written or staged.
class StagedFiles {
public:
    StagedFiles() = default;
    StagedFiles(const StagedFiles&) = delete;
    StagedFiles& operator=(const StagedFiles&) = delete;
    ~StagedFiles();

    /// Writes `parts`, one after the other, to a temporary file for `target`.
    /// False (reported) on failure; nothing is left behind then.
    bool add(const std::string& target, const std::vector<std::string_view>& parts, Diagnostics& diags);
    /// Renames every staged file over its target, in the order they were
    /// added: all of them or none. A target that is a folder fails before
    /// anything is renamed; a rename that fails midway puts back what the
    /// earlier ones replaced (kept as hard links until the end) and removes
    /// what they created. Returns false (reported) on failure, with every
    /// staged file removed.
    bool commit(Diagnostics& diags);
    /// Removes the staged files.
    void discard();
    bool empty() const { return files_.empty(); }
    /// The targets staged so far, in order.
    std::vector<std::string> targets() const;

private:
    struct Staged {
        std::string temp, target;
        int slot = -1;  ///< in the temporary-file registry
    };
    std::vector<Staged> files_;
};

/// A temporary file of write_file_atomic ("NAME.tmp.PID.N") that has not been
/// modified for this long has no live writer: writers write without pause.
inline constexpr int kStaleTempSeconds = 600;
/// One whose PID is no live process on this host is stale sooner: after
/// this long without modification (so a writer of the same PID on another
/// host sharing the folder, still writing, is not touched).
inline constexpr int kDeadWriterTempSeconds = 30;

/// Removes the temporary files of write_file_atomic directly in `dir` that
/// were left by writers killed mid-write (not modified for `min_age_seconds`,
/// or for kDeadWriterTempSeconds when their PID is not running here; live
/// writers elsewhere, even on other hosts, are never touched). Returns how
/// many were removed; a missing or unreadable folder removes nothing.
int remove_stale_temp_files(const std::string& dir, int min_age_seconds = kStaleTempSeconds);

// ---- cleanup on signals ------------------------------------------------------

/// Lists `path` in the fixed registry of files the signal handlers remove
/// (a temporary file being written; with `folder`, a private folder whose
/// files and itself are removed). Returns its slot, or -1 when the registry
/// is full (the file is then only swept later as stale). Thread safe.
int register_cleanup_path(const std::string& path, bool folder = false);
/// Takes `slot` off the registry (nothing happens to the file). -1 is ignored.
void unregister_cleanup_path(int slot);

/// Installs handlers for SIGINT, SIGTERM and SIGHUP that remove every
/// registered path (async-signal-safe: unlink, rmdir and raw directory reads
/// only), then re-raise the signal with its default disposition, so the
/// process still ends by that signal. For programs (the CLI): a library
/// leaves signal dispositions to its host. Idempotent.
void install_cleanup_on_signals();

/// Whether `a` and `b` name the same file: the same device and inode when
/// both exist (hard links and symbolic links included), else the same
/// weakly canonical path (two spellings of a file not written yet).
bool same_file(const std::string& a, const std::string& b);
/// A key that two paths share exactly when same_file says they name the
/// same file ("dev:ino" of an existing file, else its weakly canonical path).
std::string file_identity(const std::string& path);

/// A private folder "proclod-TAG-PID-XXXXXX" in the system's temporary folder,
/// registered for removal on signals; removed with its files by the
/// destructor. Folders of this form left by dead processes are swept when
/// one is made.
class PrivateFolder {
public:
    explicit PrivateFolder(const std::string& tag);
    PrivateFolder(const PrivateFolder&) = delete;
    PrivateFolder& operator=(const PrivateFolder&) = delete;
    ~PrivateFolder();
    /// Empty when the folder could not be made.
    const std::string& path() const { return path_; }

private:
    std::string path_;
    int slot_ = -1;
};

}  // namespace proclod
