// The cache of reduced asset levels (paper §5.1): in memory, and on disk.
#pragma once

#include "proclod/diagnostics.hpp"
#include "simplify/reduce.hpp"

#include <cstdint>
#include <memory>
#include <string>

namespace proclod {

/// Where the CLI keeps reduced levels: $XDG_CACHE_HOME/proclod when that is set
/// to an absolute path (the XDG spec says to ignore a relative one), else
/// $HOME/.cache/proclod; empty (memory only) when neither is set.
std::string default_cache_dir();

struct LevelCacheStats {
    std::uint64_t memory_hits = 0;      ///< served from memory (including waits for another thread's build)
    std::uint64_t disk_hits = 0;        ///< read from a valid disk entry
    std::uint64_t builds = 0;           ///< reductions computed
    std::uint64_t corrupt_rebuilt = 0;  ///< disk entries rejected (corrupt, truncated, stale), rebuilt and rewritten
    std::uint64_t write_failures = 0;   ///< disk writes that failed (the cache then stays in memory)
};

/// Reduced levels of assets, keyed by (asset content hash, level / levels),
/// the fraction reduced to lowest terms (level 10 of 20 is level 1 of 2).
///
/// Thread safe: any number of threads may call get() at once. Each key is built
/// once; a thread asking for a key being built waits for that key only, and no
/// lock shared between keys is held while simplifying.
///
/// With a directory, entries are also kept on disk, one file per key, written
/// atomically (unique temporary file + rename), so several processes may share
/// the directory. Every entry read is checked (magic, version, key, reduction
/// options, a fingerprint of the source mesh, sizes, checksum, index range);
/// a bad one is rebuilt and rewritten, never used. When the directory cannot be
/// written, the cache works in memory only and says so once, as a warning.
class LevelCache {
public:
    /// `directory` empty: memory only. It is created on first write.
    explicit LevelCache(std::string directory = {}, ReduceOptions options = {});
    ~LevelCache();
    LevelCache(const LevelCache&) = delete;
    LevelCache& operator=(const LevelCache&) = delete;

    /// `full` reduced to keep = 100 level / levels %. `asset_hash` must identify
    /// `full` (Asset::hash). Requires levels >= 1 and 0 <= level <= levels;
    /// other values are clamped into that range. Never null; the status of the
    /// result tells whether `full` could be reduced. Diagnostics: one warning
    /// for an unwritable directory, for the cache's lifetime.
    std::shared_ptr<const ReducedMesh> get(std::uint64_t asset_hash, const TriMesh& full, int level,
                                           int levels, Diagnostics& diags);

    LevelCacheStats stats() const;
    const std::string& directory() const;
    /// The file that holds (asset_hash, level, levels); empty for memory only.
    std::string entry_path(std::uint64_t asset_hash, int level, int levels) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace proclod
