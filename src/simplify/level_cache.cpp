// The cache of reduced asset levels (paper §5.1: "a cache system that reuses
// already computed assets"): in memory for the run, on disk between runs.
//
// Disk entry, one file per key, host byte order (an entry from a machine of
// the other order fails the version check and is rebuilt):
//
//   char[8] magic "PLODLVL\0"   u32 version         u32 flags (1 normals, 2 uvs)
//   u64 asset hash              u32 keep numerator  u32 keep denominator
//   u64 options fingerprint     u64 source fingerprint
//   u32 source triangles        f32 keep percent    f32 relative error  f32 error
//   u32 vertex count            u32 index count
//   positions f32[3 V], normals f32[3 V], uvs f32[2 V] (when flagged), indices u32[I]
//   u64 FNV-1a 64 of every byte before it
//
// The checksum covers the header too, so no field can be wrong unnoticed; the
// fingerprints make an entry stale when the reduction options, meshoptimizer,
// or the mesh the loader made of the file change.
#include "core/files.hpp"
#include "simplify/level_cache.hpp"

#include "core/hash.hpp"

#include <meshoptimizer.h>

#include <algorithm>
#include <cstdlib>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <numeric>
#include <optional>
#include <sstream>
#include <unordered_map>

namespace proclod {

namespace {

namespace fs = std::filesystem;

constexpr char kMagic[8] = {'P', 'L', 'O', 'D', 'L', 'V', 'L', '\0'};
constexpr std::uint32_t kVersion = 1;
constexpr std::uint32_t kHasNormals = 1, kHasUvs = 2;
constexpr std::size_t kHeaderSize = 8 + 4 + 4 + 8 + 4 + 4 + 8 + 8 + 4 + 4 + 4 + 4 + 4 + 4;

// A level as a fraction in lowest terms: levels 10/20 and 1/2 are one entry.
struct Key {
    std::uint64_t hash;
    std::uint32_t num, den;
    bool operator==(const Key&) const = default;
};

struct KeyHash {
    std::size_t operator()(const Key& k) const {
        return static_cast<std::size_t>(k.hash ^ (std::uint64_t(k.num) << 32 | k.den) * 0x9E3779B97F4A7C15ull);
    }
};

Key make_key(std::uint64_t hash, int level, int levels) {
    const int den = std::max(levels, 1);
    const int num = std::clamp(level, 0, den);
    const int g = std::gcd(num, den);  // gcd(0, den) = den: level 0 is 0/1
    return {hash, static_cast<std::uint32_t>(num / g), static_cast<std::uint32_t>(den / g)};
}

float keep_of(const Key& k) { return static_cast<float>(100.0 * k.num / k.den); }

std::string_view bytes_of(const void* p, std::size_t n) { return {static_cast<const char*>(p), n}; }

// The vector's length, then its elements.
template <class T>
std::uint64_t hash_vector(const std::vector<T>& v, std::uint64_t h) {
    return fnv1a64_span(v, fnv1a64_value(std::uint64_t(v.size()), h));
}

std::uint64_t options_fingerprint(const ReduceOptions& o) {
    const std::uint32_t versions[2] = {kVersion, MESHOPTIMIZER_VERSION};
    std::uint64_t h = fnv1a64_span(versions);
    h = fnv1a64_value(o.max_relative_error, h);
    return fnv1a64_value(o.hard_angle_degrees, h);
}

// What reduction reads of the source: positions, uvs, triangles, each with
// its length; not normals, which reduction recomputes (hence not
// geometry::content_hash, which hashes them too).
std::uint64_t source_fingerprint(const TriMesh& m) {
    return hash_vector(m.indices, hash_vector(m.uvs, hash_vector(m.positions, kFnv1a64Basis)));
}

// Appends plain values to a byte string.
struct Writer {
    std::string out;
    template <class... T>
    void put(const T&... v) { (out.append(bytes_of(&v, sizeof v)), ...); }
    template <class... T>
    void put_all(const std::vector<T>&... v) { (out.append(bytes_of(v.data(), v.size() * sizeof(T))), ...); }
};

// Reads plain values from a byte string; reading past the end only sets `failed`.
struct Reader {
    std::string_view in;
    std::size_t at = 0;
    bool failed = false;
    template <class T>
    T get() {
        T v{};
        if (in.size() - at < sizeof v) { failed = true; return v; }
        std::memcpy(&v, in.data() + at, sizeof v);
        at += sizeof v;
        return v;
    }
    template <class T>
    void get_all(std::vector<T>& v, std::size_t n) {
        if ((in.size() - at) / sizeof(T) < n) { failed = true; return; }
        v.resize(n);
        if (n == 0) return;  // v.data() may be null: memcpy must not see it
        std::memcpy(v.data(), in.data() + at, n * sizeof(T));
        at += n * sizeof(T);
    }
};

struct EntryId {
    Key key;
    std::uint64_t options;
    std::uint64_t source;
};

std::string encode(const ReducedMesh& r, const EntryId& id) {
    const TriMesh& m = r.mesh;
    Writer w;
    w.out.append(kMagic, sizeof kMagic);
    w.put(kVersion);
    w.put((m.normals.empty() ? 0u : kHasNormals) | (m.uvs.empty() ? 0u : kHasUvs));
    w.put(id.key.hash, id.key.num, id.key.den, id.options, id.source);
    w.put(r.source_triangles, r.keep_percent, r.relative_error, r.error);
    w.put(static_cast<std::uint32_t>(m.positions.size()), static_cast<std::uint32_t>(m.indices.size()));
    w.put_all(m.positions, m.normals, m.uvs, m.indices);
    w.put(fnv1a64(w.out));
    return std::move(w.out);
}

// The header fields that must equal what we ask for, and the sizes they imply.
bool header_matches(Reader& r, const EntryId& id, std::uint32_t& flags) {
    char magic[sizeof kMagic];
    for (char& c : magic) c = r.get<char>();
    if (std::memcmp(magic, kMagic, sizeof kMagic) != 0 || r.get<std::uint32_t>() != kVersion) return false;
    flags = r.get<std::uint32_t>();
    if ((flags & ~(kHasNormals | kHasUvs)) != 0) return false;
    const Key key{r.get<std::uint64_t>(), r.get<std::uint32_t>(), r.get<std::uint32_t>()};
    const std::uint64_t options = r.get<std::uint64_t>();
    const std::uint64_t source = r.get<std::uint64_t>();
    return !r.failed && key == id.key && options == id.options && source == id.source;
}

bool sizes_match(std::size_t file_size, std::uint32_t flags, std::uint64_t vertices, std::uint64_t indices) {
    const std::uint64_t per_vertex = 12 + ((flags & kHasNormals) ? 12 : 0) + ((flags & kHasUvs) ? 8 : 0);
    return indices % 3 == 0 && kHeaderSize + per_vertex * vertices + 4 * indices + 8 == file_size;
}

bool contents_valid(const ReducedMesh& r) {
    const TriMesh& m = r.mesh;
    for (std::uint32_t i : m.indices)
        if (i >= m.positions.size()) return false;
    for (const glm::vec3& p : m.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return false;
    return std::isfinite(r.error) && std::isfinite(r.relative_error);
}

// The entry in `bytes`, or nothing when any check fails. `garbage` says
// whether the bytes are no entry at all (damaged, truncated, not ours)
// rather than a sound entry made for another mesh or another version.
std::optional<ReducedMesh> decode(std::string_view bytes, const EntryId& id, bool& garbage) {
    garbage = true;
    if (bytes.size() < kHeaderSize + 8) return std::nullopt;
    std::uint64_t stored_sum = 0;
    std::memcpy(&stored_sum, bytes.data() + bytes.size() - 8, 8);
    if (fnv1a64(bytes.substr(0, bytes.size() - 8)) != stored_sum) return std::nullopt;
    if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) return std::nullopt;
    garbage = false;  // checksummed and ours: a mismatch below is a stale entry

    Reader rd{bytes.substr(0, bytes.size() - 8)};
    std::uint32_t flags = 0;
    if (!header_matches(rd, id, flags)) return std::nullopt;
    garbage = true;
    ReducedMesh r;
    r.source_triangles = rd.get<std::uint32_t>();
    r.keep_percent = rd.get<float>();
    r.relative_error = rd.get<float>();
    r.error = rd.get<float>();
    const std::uint32_t vertices = rd.get<std::uint32_t>();
    const std::uint32_t indices = rd.get<std::uint32_t>();
    if (rd.failed || !sizes_match(bytes.size(), flags, vertices, indices)) return std::nullopt;
    rd.get_all(r.mesh.positions, vertices);
    rd.get_all(r.mesh.normals, (flags & kHasNormals) ? vertices : 0);
    rd.get_all(r.mesh.uvs, (flags & kHasUvs) ? vertices : 0);
    rd.get_all(r.mesh.indices, indices);
    if (rd.failed || !contents_valid(r)) return std::nullopt;
    garbage = false;
    return r;
}

// The largest entry a level of `full` can be: a reduced mesh has no more
// vertices and indices than the mesh it reduces.
std::uint64_t max_entry_bytes(const TriMesh& full) {
    return kHeaderSize + 32 * std::uint64_t(full.positions.size()) + 4 * std::uint64_t(full.indices.size()) + 8;
}

std::string hex(std::uint64_t v, int digits) {
    static const char* kDigits = "0123456789abcdef";
    std::string s(static_cast<std::size_t>(digits), '0');
    for (int i = digits - 1; i >= 0; --i, v >>= 4) s[static_cast<std::size_t>(i)] = kDigits[v & 15];
    return s;
}

// One key's result; its mutex is what a second asker of the key waits on.
struct Slot {
    std::mutex mutex;
    std::shared_ptr<const ReducedMesh> value;
};

}  // namespace

struct LevelCache::Impl {
    std::string dir;
    ReduceOptions options;
    std::uint64_t options_fp = 0;

    std::mutex mutex;  // guards `slots` only: never held while building
    std::unordered_map<Key, std::shared_ptr<Slot>, KeyHash> slots;

    std::atomic<std::uint64_t> memory_hits{0}, disk_hits{0}, builds{0}, corrupt{0}, write_failures{0};
    std::atomic<bool> writable{true};
    std::atomic<bool> warned{false};

    std::shared_ptr<Slot> slot(const Key& key) {
        std::lock_guard lock(mutex);
        std::shared_ptr<Slot>& s = slots[key];
        if (!s) s = std::make_shared<Slot>();
        return s;
    }

    std::string path(const Key& k) const {
        return dir + "/" + hex(k.hash, 16) + "-" + std::to_string(k.num) + "of" + std::to_string(k.den) + "-" +
               hex(options_fp, 8) + ".lvl";
    }

    std::shared_ptr<const ReducedMesh> load_or_build(const Key& key, const TriMesh& full, Diagnostics& diags);
    void store(const std::string& file, const std::string& bytes, Diagnostics& diags);
};

// Keep 100 is the asset itself: not worth a file.
std::shared_ptr<const ReducedMesh> LevelCache::Impl::load_or_build(const Key& key, const TriMesh& full,
                                                                   Diagnostics& diags) {
    const bool on_disk = !dir.empty() && key.num != key.den;
    EntryId id{key, options_fp, 0};
    std::string bytes;
    if (on_disk) {
        id.source = source_fingerprint(full);
        // Whatever sits at the entry's name is read only if it is a regular
        // file no larger than the level can be; anything else (a FIFO, a
        // huge or damaged file) is a miss, said once per entry, and the
        // rebuilt level replaces it.
        const std::string file = path(key);
        InputReadOptions read;
        read.max_bytes = max_entry_bytes(full);
        read.limit_name = "largest possible entry for this asset";
        read.raise_with = nullptr;
        read.no_follow = true;
        std::string why;
        const InputStatus status = read_input_file(file, bytes, why, read);
        if (status == InputStatus::Ok) {
            bool garbage = false;
            if (std::optional<ReducedMesh> r = decode(bytes, id, garbage)) {
                ++disk_hits;
                return std::make_shared<const ReducedMesh>(std::move(*r));
            }
            ++corrupt;
            if (garbage) diags.warning({}, "asset level cache entry '" + file + "' is damaged or not a cache entry; "
                                           "ignored, the level is rebuilt");
        } else if (status != InputStatus::Missing) {
            ++corrupt;
            diags.warning({}, "asset level cache entry '" + file + "' " + why + "; ignored, the level is rebuilt");
        }
        bytes.clear();
    }
    auto built = std::make_shared<const ReducedMesh>(reduce_mesh(full, keep_of(key), options));
    ++builds;
    if (on_disk && built->status == ReduceStatus::Ok) store(path(key), encode(*built, id), diags);
    return built;
}

// A failed write turns the disk side off for the cache's lifetime: one
// warning, rather than one per level, and no further futile attempts.
void LevelCache::Impl::store(const std::string& file, const std::string& bytes, Diagnostics& diags) {
    if (!writable) return;
    std::error_code ec;
    fs::create_directories(dir, ec);
    Diagnostics scratch;  // write_file_atomic reports errors; for a cache this is only a warning
    if (!ec && write_file_atomic(file, bytes, scratch)) return;
    ++write_failures;
    writable = false;
    if (warned.exchange(true)) return;
    const std::string why = ec ? ec.message() : (scratch.all().empty() ? "" : scratch.all().front().message);
    diags.warning({}, "asset level cache '" + dir + "' is not writable (" + why +
                          "); reduced assets are kept in memory only");
}

LevelCache::LevelCache(std::string directory, ReduceOptions options) : impl_(std::make_unique<Impl>()) {
    while (directory.size() > 1 && directory.back() == '/') directory.pop_back();
    impl_->dir = std::move(directory);
    impl_->options = options;
    impl_->options_fp = options_fingerprint(options);
    // Writers killed mid-write leave temporary files that are never entries;
    // clear the old ones so they do not pile up.
    if (!impl_->dir.empty()) remove_stale_temp_files(impl_->dir);
}

LevelCache::~LevelCache() = default;

std::shared_ptr<const ReducedMesh> LevelCache::get(std::uint64_t asset_hash, const TriMesh& full, int level,
                                                   int levels, Diagnostics& diags) {
    const Key key = make_key(asset_hash, level, levels);
    const std::shared_ptr<Slot> slot = impl_->slot(key);
    std::lock_guard lock(slot->mutex);
    if (slot->value) {
        ++impl_->memory_hits;
        return slot->value;
    }
    slot->value = impl_->load_or_build(key, full, diags);
    return slot->value;
}

LevelCacheStats LevelCache::stats() const {
    return {impl_->memory_hits.load(), impl_->disk_hits.load(), impl_->builds.load(), impl_->corrupt.load(),
            impl_->write_failures.load()};
}

const std::string& LevelCache::directory() const { return impl_->dir; }

std::string LevelCache::entry_path(std::uint64_t asset_hash, int level, int levels) const {
    return impl_->dir.empty() ? std::string() : impl_->path(make_key(asset_hash, level, levels));
}

std::string default_cache_dir() {
    const char* xdg = std::getenv("XDG_CACHE_HOME");
    if (xdg && xdg[0] == '/') return std::string(xdg) + "/proclod";
    const char* home = std::getenv("HOME");
    if (home && home[0] != '\0') return std::string(home) + "/.cache/proclod";
    return {};
}

}  // namespace proclod
