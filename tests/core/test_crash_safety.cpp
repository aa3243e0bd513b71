// Crash safety of what proclod writes: a process killed with SIGKILL in the
// middle of writing a reduced-asset cache entry (src/lod/level_cache.cpp) or
// an output file (src/io/atomic_file.cpp) must leave nothing a later run
// takes for a whole file. A forked child writes; the writer's test hook
// (src/io/write_hooks.hpp) stops it halfway through the temporary file and
// tells the parent, which kills it there. A second test kills writers at
// random moments, without the hook.
#include "core/write_hooks.hpp"
#include "core/files.hpp"
#include "proclod/diagnostics.hpp"
#include "proclod/io.hpp"
#include "simplify/level_cache.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

using namespace proclod;
namespace fs = std::filesystem;

constexpr std::uint64_t kHash = 0x5eed5eed5eed5eedull;

// n x n quads of gentle waves over a flat border: reduction has work to do.
TriMesh wavy_grid(int n) {
    TriMesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const bool border = i == 0 || j == 0 || i == n || j == n;
            const float y = border ? 0.0f : 0.5f * std::sin(0.7f * float(i)) * std::sin(0.5f * float(j));
            m.positions.emplace_back(float(i), y, float(j));
            m.normals.emplace_back(0.0f, 1.0f, 0.0f);
        }
    const auto at = [n](int i, int j) { return std::uint32_t(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
            for (std::uint32_t v : {at(i, j), at(i, j + 1), at(i + 1, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)})
                m.indices.push_back(v);
    return m;
}

struct TempDir {
    fs::path path;
    explicit TempDir(const std::string& name) {
        path = fs::temp_directory_path() / ("proclod_crash_" + name + "_" + std::to_string(::getpid()));
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    std::string str() const { return path.string(); }
};

std::string read_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

void write_bytes(const fs::path& p, const std::string& bytes) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out << bytes;
}

std::vector<fs::path> files_in(const fs::path& dir) {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path());
    return out;
}

bool is_temp(const fs::path& p) { return p.filename().string().find(".tmp.") != std::string::npos; }

void expect_same_mesh(const TriMesh& a, const TriMesh& b) {
    EXPECT_EQ(a.positions, b.positions);
    EXPECT_EQ(a.normals, b.normals);
    EXPECT_EQ(a.uvs, b.uvs);
    EXPECT_EQ(a.indices, b.indices);
}

// The child's end of the pipe the hook reports on.
int g_hook_fd = -1;

// Tells the parent the temporary file is half written, then waits to be killed.
void report_and_wait(const std::string&) {
    const char c = 'h';
    (void)!::write(g_hook_fd, &c, 1);
    for (;;) ::pause();
}

// Forks a child that runs `write` with the hook set, waits until the hook
// fires, kills the child with SIGKILL and reaps it. False (with a failure
// recorded) if the hook never fired.
template <class Write>
bool kill_mid_write(Write write) {
    int fds[2];
    if (::pipe(fds) != 0) {
        ADD_FAILURE() << "pipe failed";
        return false;
    }
    const pid_t child = ::fork();
    if (child < 0) {
        ADD_FAILURE() << "fork failed";
        return false;
    }
    if (child == 0) {
        ::close(fds[0]);
        g_hook_fd = fds[1];
        write_hooks::after_partial_write = report_and_wait;
        write();
        ::_exit(3);  // the hook did not fire: the write finished
    }
    ::close(fds[1]);
    pollfd p{fds[0], POLLIN, 0};
    const bool fired = ::poll(&p, 1, 60000) == 1 && (p.revents & POLLIN);
    char c = 0;
    const bool got = fired && ::read(fds[0], &c, 1) == 1;
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    ::close(fds[0]);
    EXPECT_TRUE(got) << "the writer never reached the hook (exit status " << status << ")";
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "status " << status;
    return got;
}

}  // namespace

TEST(CrashSafety, CacheWriterKilledMidWriteLeavesNoEntry) {
    TempDir dir("cache_hook");
    const TriMesh full = wavy_grid(40);
    const std::string entry = LevelCache(dir.str()).entry_path(kHash, 1, 4);

    ASSERT_TRUE(kill_mid_write([&] {
        Diagnostics diags;
        LevelCache cache(dir.str());
        cache.get(kHash, full, 1, 4, diags);
    }));
    // The child died with half a temporary file: no entry under its name.
    EXPECT_FALSE(fs::exists(entry));
    std::vector<fs::path> temps;
    for (const fs::path& f : files_in(dir.path))
        if (is_temp(f)) temps.push_back(f);
    ASSERT_EQ(temps.size(), 1u) << "one half-written temporary file";
    const std::string partial = read_bytes(temps[0]);
    EXPECT_GT(partial.size(), 0u);
    // A fresh temporary file may belong to a live writer: opening the cache keeps it.
    { LevelCache reopened(dir.str()); }
    ASSERT_TRUE(fs::exists(temps[0]));

    // A later run builds the level (the temporary file is not an entry) ...
    const ReducedMesh expected = reduce_mesh(full, 25.0f);
    Diagnostics diags;
    {
        LevelCache cache(dir.str());
        expect_same_mesh(cache.get(kHash, full, 1, 4, diags)->mesh, expected.mesh);
        EXPECT_EQ(cache.stats().builds, 1u);
        EXPECT_EQ(cache.stats().disk_hits, 0u);
    }
    // ... and writes it whole: the next run reads it from disk.
    ASSERT_TRUE(fs::exists(entry));
    {
        LevelCache cache(dir.str());
        expect_same_mesh(cache.get(kHash, full, 1, 4, diags)->mesh, expected.mesh);
        EXPECT_EQ(cache.stats().disk_hits, 1u);
        EXPECT_EQ(cache.stats().builds, 0u);
    }

    // Had the torn bytes reached the entry's name (a file system without
    // atomic rename, a copy by hand), they would be rejected and rebuilt.
    write_bytes(entry, partial);
    {
        LevelCache cache(dir.str());
        expect_same_mesh(cache.get(kHash, full, 1, 4, diags)->mesh, expected.mesh);
        EXPECT_EQ(cache.stats().corrupt_rebuilt, 1u);
        EXPECT_EQ(cache.stats().disk_hits, 0u);
    }
    {
        LevelCache cache(dir.str());
        expect_same_mesh(cache.get(kHash, full, 1, 4, diags)->mesh, expected.mesh);
        EXPECT_EQ(cache.stats().disk_hits, 1u);
    }
    // The torn entry is a miss, said once: a warning, never an error.
    EXPECT_EQ(diags.error_count(), 0);
    EXPECT_EQ(diags.warning_count(), 1);
    // Once the killed writer's file has gone unmodified for kStaleTempSeconds,
    // the next run that opens the cache removes it, and only it.
    fs::last_write_time(temps[0], fs::file_time_type::clock::now() - std::chrono::seconds(kStaleTempSeconds + 60));
    { LevelCache reopened(dir.str()); }
    EXPECT_FALSE(fs::exists(temps[0]));
    EXPECT_TRUE(fs::exists(entry));
}

TEST(CrashSafety, OnlyStaleTemporaryFilesOfTheAtomicWriterAreRemoved) {
    TempDir dir("stale_temps");
    const auto age = [&](const std::string& name, int seconds) {
        write_bytes(dir.path / name, "x");
        fs::last_write_time(dir.path / name, fs::file_time_type::clock::now() - std::chrono::seconds(seconds));
    };
    const int old = kStaleTempSeconds + 60;
    age("a.lvl.tmp.1234.0", old);     // a killed writer's: removed
    age("b.png.tmp.99.17", old);      // removed
    age("c.lvl.tmp.1234.1", 5);       // recent: its writer may be alive
    age("d.lvl", old);                // an entry
    age("e.tmp.x.1", old);            // not the writer's pattern
    age("f.tmp.12", old);
    age(".tmp.1.2", old);
    age("g.tmp.1.2.png", old);
    fs::create_directory(dir.path / "h.tmp.3.4");
    EXPECT_EQ(remove_stale_temp_files(dir.str()), 2);
    std::vector<std::string> left;
    for (const fs::path& f : files_in(dir.path)) left.push_back(f.filename().string());
    std::sort(left.begin(), left.end());
    EXPECT_EQ(left, (std::vector<std::string>{".tmp.1.2", "c.lvl.tmp.1234.1", "d.lvl", "e.tmp.x.1", "f.tmp.12",
                                              "g.tmp.1.2.png", "h.tmp.3.4"}));
    EXPECT_EQ(remove_stale_temp_files((dir.path / "missing").string()), 0);
}

TEST(CrashSafety, CacheWritersKilledAtRandomNeverLeaveABadEntry) {
    TempDir dir("cache_random");
    const TriMesh full = wavy_grid(24);
    constexpr int kLevels = 16;
    std::vector<ReducedMesh> expected;
    for (int l = 0; l <= kLevels; ++l) expected.push_back(reduce_mesh(full, 100.0f * float(l) / kLevels));

    std::mt19937 rng(12345);
    for (int round = 0; round < 8; ++round) {
        const pid_t child = ::fork();
        ASSERT_GE(child, 0);
        if (child == 0) {
            for (;;) {  // rewrite every level, over and over, until killed
                Diagnostics diags;
                LevelCache cache(dir.str());
                for (int l = 0; l < kLevels; ++l) cache.get(kHash, full, l, kLevels, diags);
                for (int l = 0; l < kLevels; ++l) fs::remove(cache.entry_path(kHash, l, kLevels));
            }
        }
        std::this_thread::sleep_for(std::chrono::microseconds(std::uniform_int_distribution<int>(500, 40000)(rng)));
        ::kill(child, SIGKILL);
        int status = 0;
        ::waitpid(child, &status, 0);
        ASSERT_TRUE(WIFSIGNALED(status)) << "status " << status;

        // Whatever the child left, every level reads back right: a whole entry
        // from disk, or a fresh build; never a torn one.
        Diagnostics diags;
        LevelCache cache(dir.str());
        for (int l = 0; l < kLevels; ++l) {
            SCOPED_TRACE("round " + std::to_string(round) + ", level " + std::to_string(l));
            expect_same_mesh(cache.get(kHash, full, l, kLevels, diags)->mesh, expected[std::size_t(l)].mesh);
        }
        EXPECT_EQ(cache.stats().corrupt_rebuilt, 0u);
        EXPECT_EQ(diags.warning_count() + diags.error_count(), 0);
        for (const fs::path& f : files_in(dir.path))
            if (is_temp(f)) fs::remove(f);
    }
}

TEST(CrashSafety, OutputWriterKilledMidWriteKeepsTheOldFile) {
    TempDir dir("output");
    const fs::path target = dir.path / "out.bin";
    const std::string old_bytes(1000, 'o');
    std::string new_bytes;
    for (int i = 0; i < 100000; ++i) new_bytes += char('a' + i % 26);
    write_bytes(target, old_bytes);

    ASSERT_TRUE(kill_mid_write([&] {
        Diagnostics diags;
        write_file_atomic(target.string(), new_bytes, diags);
    }));
    EXPECT_EQ(read_bytes(target), old_bytes) << "the target is the old file, untouched";
    std::size_t temps = 0;
    for (const fs::path& f : files_in(dir.path))
        if (is_temp(f)) {
            ++temps;
            EXPECT_EQ(read_bytes(f), new_bytes.substr(0, new_bytes.size() / 2));
            fs::remove(f);
        }
    EXPECT_EQ(temps, 1u);

    // Without a target yet, a killed write leaves no target at all.
    fs::remove(target);
    ASSERT_TRUE(kill_mid_write([&] {
        Diagnostics diags;
        write_file_atomic(target.string(), new_bytes, diags);
    }));
    EXPECT_FALSE(fs::exists(target));

    // And an undisturbed write replaces it whole.
    Diagnostics diags;
    ASSERT_TRUE(write_file_atomic(target.string(), new_bytes, diags));
    EXPECT_EQ(read_bytes(target), new_bytes);
}
