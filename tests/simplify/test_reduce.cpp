// Boundary-preserving reduction and the level cache (paper §5.1). Meshes are
// built here with integer coordinates, so every expected count and position
// below follows from the construction, not from a previous run.

#include "simplify/level_cache.hpp"

#include <gtest/gtest.h>

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <chrono>
#include <fstream>
#include <latch>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace {

using namespace proclod;
namespace fs = std::filesystem;

// n x n quads on the xz-plane, x and z in 0..n, y = height(x, z), facing +y,
// vertices shared (no splits). With uvs = (x, z) / n when asked.
template <class Height>
TriMesh grid(int n, Height height, bool uvs = false) {
    TriMesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            m.positions.emplace_back(float(i), height(i, j), float(j));
            m.normals.emplace_back(0.0f, 1.0f, 0.0f);
            if (uvs) m.uvs.emplace_back(float(i) / float(n), float(j) / float(n));
        }
    const auto at = [n](int i, int j) { return std::uint32_t(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
            for (std::uint32_t v : {at(i, j), at(i, j + 1), at(i + 1, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)})
                m.indices.push_back(v);
    return m;
}

TriMesh flat_grid(int n) { return grid(n, [](int, int) { return 0.0f; }); }

// Gentle waves (slopes well under the 60 degree hard angle) over a flat border.
TriMesh wavy_grid(int n, bool uvs = false) {
    return grid(n, [n](int i, int j) {
        if (i == 0 || j == 0 || i == n || j == n) return 0.0f;
        return 0.5f * std::sin(0.7f * float(i)) * std::sin(0.5f * float(j));
    }, uvs);
}

struct CubeFace {
    glm::vec3 n, u, v;  // u x v = n
};
const CubeFace kFaces[6] = {
    {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},  {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
    {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}},  {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
    {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}},
};

// A closed cube from -n to n, each face an n x n grid with its own vertices
// (split normals at the 12 hard edges, as exporters write them) and, when
// asked, its own uv chart (s, t) in [0, 1]^2.
TriMesh split_cube(int n, bool uvs) {
    TriMesh m;
    for (const CubeFace& f : kFaces) {
        const auto base = std::uint32_t(m.positions.size());
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) {
                m.positions.push_back(float(n) * f.n + float(2 * i - n) * f.u + float(2 * j - n) * f.v);
                m.normals.push_back(f.n);
                if (uvs) m.uvs.emplace_back(float(i) / float(n), float(j) / float(n));
            }
        const auto at = [&](int i, int j) { return base + std::uint32_t(j * (n + 1) + i); };
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                for (std::uint32_t v : {at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)})
                    m.indices.push_back(v);
    }
    return m;
}

using Point = std::tuple<float, float, float>;
using Edge = std::pair<Point, Point>;

Point key(const glm::vec3& p) { return {p.x, p.y, p.z}; }

// Edges used by exactly one triangle, compared by position (not vertex index,
// so that vertex splits do not count as borders).
std::set<Edge> border_edges(const TriMesh& m) {
    std::map<Edge, int> uses;
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
        for (int k = 0; k < 3; ++k) {
            Point a = key(m.positions[m.indices[3 * t + k]]);
            Point b = key(m.positions[m.indices[3 * t + (k + 1) % 3]]);
            ++uses[std::minmax(a, b)];
        }
    std::set<Edge> out;
    for (const auto& [e, count] : uses)
        if (count == 1) out.insert(e);
    return out;
}

std::size_t distinct_positions(const TriMesh& m) {
    std::set<Point> s;
    for (const glm::vec3& p : m.positions) s.insert(key(p));
    return s.size();
}

void expect_same_mesh(const TriMesh& a, const TriMesh& b) {
    EXPECT_EQ(a.positions, b.positions);
    EXPECT_EQ(a.normals, b.normals);
    EXPECT_EQ(a.uvs, b.uvs);
    EXPECT_EQ(a.indices, b.indices);
}

void expect_same(const ReducedMesh& a, const ReducedMesh& b) {
    expect_same_mesh(a.mesh, b.mesh);
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.keep_percent, b.keep_percent);
    EXPECT_EQ(a.source_triangles, b.source_triangles);
    EXPECT_EQ(a.relative_error, b.relative_error);
    EXPECT_EQ(a.error, b.error);
}

// ---------------------------------------------------------------- reduction

TEST(Reduce, FlatGridKeepsItsBorderExactlyAndStaysPlanar) {
    const int n = 20;  // 400 quads = 800 triangles; border: 4n = 80 vertices and 80 unit edges
    const TriMesh full = flat_grid(n);
    ASSERT_EQ(full.triangle_count(), 800u);
    const std::set<Edge> border = border_edges(full);
    ASSERT_EQ(border.size(), 80u);

    const ReducedMesh r = reduce_mesh(full, 25.0f);
    EXPECT_EQ(r.status, ReduceStatus::Ok);
    EXPECT_EQ(r.source_triangles, 800u);
    // Target 200. A polygon with 80 boundary vertices needs at least 78 triangles.
    EXPECT_LE(r.mesh.triangle_count(), 200u);
    EXPECT_GE(r.mesh.triangle_count(), 78u);
    EXPECT_EQ(border_edges(r.mesh), border);  // so every border vertex is there too

    std::set<Point> kept;
    for (const glm::vec3& p : r.mesh.positions) kept.insert(key(p));
    for (int k = 0; k <= n; ++k)
        for (Point p : {Point{float(k), 0.f, 0.f}, Point{float(k), 0.f, float(n)}, Point{0.f, 0.f, float(k)},
                        Point{float(n), 0.f, float(k)}})
            EXPECT_TRUE(kept.count(p)) << std::get<0>(p) << "," << std::get<2>(p);

    ASSERT_EQ(r.mesh.normals.size(), r.mesh.positions.size());
    for (std::size_t i = 0; i < r.mesh.positions.size(); ++i) {
        EXPECT_EQ(r.mesh.positions[i].y, 0.0f);
        EXPECT_NEAR(glm::distance(r.mesh.normals[i], glm::vec3(0, 1, 0)), 0.0f, 1e-6f);
    }
    EXPECT_EQ(r.error, 0.0f);  // collapses within a plane cost nothing
}

TEST(Reduce, SplitNormalCubeReducesAcrossHardEdgesAndKeepsThem) {
    const int n = 8;  // 6 faces x 2 n^2 = 768 triangles, 6 x 81 = 486 vertices
    const TriMesh full = split_cube(n, false);
    ASSERT_EQ(full.triangle_count(), 768u);
    ASSERT_TRUE(border_edges(full).empty());  // closed by position

    const ReducedMesh r = reduce_mesh(full, 25.0f);
    EXPECT_EQ(r.status, ReduceStatus::Ok);
    EXPECT_LE(r.mesh.triangle_count(), 192u);  // the target, 25% of 768
    EXPECT_GE(r.mesh.triangle_count(), 12u);   // a cube needs 12
    EXPECT_TRUE(border_edges(r.mesh).empty());

    Box3 box;
    for (const glm::vec3& p : r.mesh.positions) box.extend(vec3(p));
    EXPECT_EQ(box.min, vec3(-n));
    EXPECT_EQ(box.max, vec3(n));

    // 90 degree edges exceed the 60 degree hard angle: every normal is a face normal.
    ASSERT_EQ(r.mesh.normals.size(), r.mesh.positions.size());
    for (std::size_t i = 0; i < r.mesh.normals.size(); ++i) {
        const glm::vec3 nn = r.mesh.normals[i];
        EXPECT_NEAR(glm::length(nn), 1.0f, 1e-6f);
        const bool axis = std::any_of(std::begin(kFaces), std::end(kFaces), [&](const CubeFace& f) {
            return glm::distance(nn, f.n) < 1e-5f && std::abs(glm::dot(r.mesh.positions[i], f.n) - n) < 1e-5f;
        });
        EXPECT_TRUE(axis) << "vertex " << i << " normal not the normal of a face it lies on";
    }
}

TEST(Reduce, UvChartsSurviveTheirSeams) {
    const int n = 8;
    const TriMesh full = split_cube(n, true);
    const ReducedMesh r = reduce_mesh(full, 25.0f);
    EXPECT_LT(r.mesh.triangle_count(), full.triangle_count());
    ASSERT_EQ(r.mesh.uvs.size(), r.mesh.positions.size());
    // Each vertex's uv is its own face's chart evaluated at its position.
    for (std::size_t i = 0; i < r.mesh.positions.size(); ++i) {
        const glm::vec3 p = r.mesh.positions[i];
        for (const CubeFace& f : kFaces) {
            if (glm::distance(r.mesh.normals[i], f.n) > 1e-5f) continue;
            const glm::vec2 expected((glm::dot(p, f.u) + n) / (2.0f * n), (glm::dot(p, f.v) + n) / (2.0f * n));
            EXPECT_NEAR(glm::distance(r.mesh.uvs[i], expected), 0.0f, 1e-6f) << "vertex " << i;
        }
    }
}

TEST(Reduce, SmoothSurfaceGetsOneNormalPerPosition) {
    const ReducedMesh r = reduce_mesh(wavy_grid(30), 40.0f);
    ASSERT_FALSE(r.mesh.positions.empty());
    // No face pair of the waves meets at 60 degrees: no vertex is split.
    EXPECT_EQ(r.mesh.positions.size(), distinct_positions(r.mesh));
    for (const glm::vec3& nn : r.mesh.normals) {
        EXPECT_NEAR(glm::length(nn), 1.0f, 1e-6f);
        EXPECT_GT(nn.y, 0.5f);  // facing up, as the grid
    }
}

TEST(Reduce, TriangleCountFallsWithKeep) {
    const TriMesh full = wavy_grid(30, true);  // 1800 triangles
    std::size_t previous = full.triangle_count();
    for (float keep : {90.0f, 75.0f, 50.0f, 25.0f, 10.0f, 0.0f}) {
        const ReducedMesh r = reduce_mesh(full, keep);
        EXPECT_LT(r.mesh.triangle_count(), full.triangle_count()) << keep;
        EXPECT_LE(r.mesh.triangle_count(), previous) << keep;
        if (keep > 0.0f) {
            EXPECT_LE(r.mesh.triangle_count(), std::size_t(std::lround(18.0f * keep))) << keep;
        }
        previous = r.mesh.triangle_count();
    }
}

TEST(Reduce, ErrorIsRelativeTimesExtent) {
    const int n = 30;  // x, z span 30, waves at most 1: the largest extent is 30
    const ReducedMesh r = reduce_mesh(wavy_grid(n), 10.0f);
    EXPECT_GT(r.relative_error, 0.0f);
    EXPECT_NEAR(r.error, r.relative_error * float(n), 1e-6f * float(n));
}

TEST(Reduce, Keep100ReturnsTheInput) {
    const TriMesh full = wavy_grid(10, true);
    for (float keep : {100.0f, 250.0f, std::nanf("")}) {
        const ReducedMesh r = reduce_mesh(full, keep);
        EXPECT_EQ(r.status, ReduceStatus::Ok);
        EXPECT_EQ(r.keep_percent, 100.0f);
        EXPECT_EQ(r.error, 0.0f);
        expect_same_mesh(r.mesh, full);
    }
    EXPECT_EQ(reduce_mesh(full, -5.0f).keep_percent, 0.0f);
}

TEST(Reduce, DegenerateInputsAreReportedNotFatal) {
    TriMesh empty;
    empty.positions = {{0, 0, 0}, {1, 0, 0}};
    const ReducedMesh e = reduce_mesh(empty, 50.0f);
    EXPECT_EQ(e.status, ReduceStatus::EmptyInput);
    EXPECT_TRUE(e.ok());
    expect_same_mesh(e.mesh, empty);

    const TriMesh good = flat_grid(4);
    TriMesh nan_pos = good, out_of_range = good, ragged = good, bad_normals = good, bad_uvs = good;
    nan_pos.positions[7].y = std::nanf("");
    out_of_range.indices[5] = std::uint32_t(good.positions.size());
    ragged.indices.pop_back();
    bad_normals.normals.pop_back();
    bad_uvs.uvs.resize(3);
    for (const TriMesh* m : {&nan_pos, &out_of_range, &ragged, &bad_normals, &bad_uvs}) {
        const ReducedMesh r = reduce_mesh(*m, 50.0f);
        EXPECT_EQ(r.status, ReduceStatus::InvalidInput);
        EXPECT_FALSE(r.ok());
        EXPECT_TRUE(r.mesh.positions.empty() && r.mesh.indices.empty());
        EXPECT_TRUE(level_errors(*m, 4).empty());
    }
    TriMesh inf_pos = good;
    inf_pos.positions[0].x = INFINITY;
    EXPECT_EQ(reduce_mesh(inf_pos, 0.0f).status, ReduceStatus::InvalidInput);
    EXPECT_EQ(level_errors(empty, 4), std::vector<float>(5, 0.0f));
    EXPECT_TRUE(level_errors(good, 0).empty());

    // Zero-area triangles (all three corners on a line) get a unit normal still.
    TriMesh sliver;
    sliver.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 0, 1}};
    sliver.indices = {0, 1, 2, 0, 3, 1, 1, 3, 2};
    const ReducedMesh s = reduce_mesh(sliver, 0.0f);
    for (const glm::vec3& nn : s.mesh.normals) EXPECT_NEAR(glm::length(nn), 1.0f, 1e-6f);
}

TEST(Reduce, LevelErrorsRiseAsKeepFallsAndMatchTheLevels) {
    const TriMesh full = wavy_grid(30);
    const int levels = 10;
    const std::vector<float> errors = level_errors(full, levels);
    ASSERT_EQ(errors.size(), std::size_t(levels) + 1);
    EXPECT_EQ(errors[levels], 0.0f);
    EXPECT_GT(errors[0], 0.0f);
    float finer = 0.0f;  // running max from the full level down: what level l must report
    for (int l = levels; l >= 0; --l) {
        if (l < levels) {
            EXPECT_GE(errors[l], errors[l + 1]) << l;
        }
        finer = std::max(finer, reduce_mesh(full, float(100.0 * l / levels)).error);
        EXPECT_EQ(errors[l], finer) << l;
    }
}

// ---------------------------------------------------------------- level cache

// A fresh directory per test, removed afterwards.
struct TempDir {
    fs::path path;
    explicit TempDir(const std::string& name)
        : path(fs::temp_directory_path() / ("proclod-reduce-" + std::to_string(::getpid()) + "-" + name)) {
        fs::remove_all(path);
    }
    ~TempDir() { fs::remove_all(path); }
    std::string str() const { return path.string(); }
};

std::string test_name() { return ::testing::UnitTest::GetInstance()->current_test_info()->name(); }

std::string read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

void write_bytes(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

const std::uint64_t kHash = 0x0123456789abcdefull;

TEST(LevelCache, SecondGetIsAMemoryHit) {
    const TriMesh full = wavy_grid(20, true);
    LevelCache cache;
    Diagnostics diags;
    const auto a = cache.get(kHash, full, 5, 20, diags);
    const auto b = cache.get(kHash, full, 5, 20, diags);
    const auto c = cache.get(kHash, full, 1, 4, diags);  // the same fraction
    EXPECT_EQ(a, b);
    EXPECT_EQ(a, c);
    expect_same(*a, reduce_mesh(full, 25.0f));
    const LevelCacheStats s = cache.stats();
    EXPECT_EQ(s.builds, 1u);
    EXPECT_EQ(s.memory_hits, 2u);
    EXPECT_EQ(s.disk_hits, 0u);
    EXPECT_TRUE(cache.entry_path(kHash, 5, 20).empty());
    EXPECT_EQ(diags.warning_count(), 0);
}

TEST(LevelCache, NewCacheOnTheSameDirectoryReadsFromDisk) {
    TempDir dir(test_name());
    const TriMesh full = wavy_grid(20, true);
    Diagnostics diags;
    LevelCache first(dir.str());
    const auto built = first.get(kHash, full, 3, 10, diags);
    EXPECT_EQ(first.stats().builds, 1u);

    const std::string file = first.entry_path(kHash, 3, 10);
    ASSERT_TRUE(fs::exists(file));
    // 72 header bytes, 32 per vertex (position, normal, uv), 4 per index, 8 checksum.
    const TriMesh& m = built->mesh;
    EXPECT_EQ(fs::file_size(file), 72 + 32 * m.positions.size() + 4 * m.indices.size() + 8);

    LevelCache second(dir.str());
    const auto read = second.get(kHash, full, 3, 10, diags);
    const LevelCacheStats s = second.stats();
    EXPECT_EQ(s.disk_hits, 1u);
    EXPECT_EQ(s.builds, 0u);
    expect_same(*read, *built);

    // Other reduction options are other entries.
    LevelCache other(dir.str(), ReduceOptions{0.5f, 45.0f});
    EXPECT_NE(other.entry_path(kHash, 3, 10), file);
    EXPECT_EQ(diags.warning_count(), 0);
}

TEST(LevelCache, FullLevelIsTheInputAndNotWritten) {
    TempDir dir(test_name());
    const TriMesh full = wavy_grid(8);
    Diagnostics diags;
    LevelCache cache(dir.str());
    expect_same_mesh(cache.get(kHash, full, 20, 20, diags)->mesh, full);
    EXPECT_FALSE(fs::exists(cache.entry_path(kHash, 20, 20)));
}

TEST(LevelCache, CorruptEntriesAreRebuiltAndRewritten) {
    const TriMesh full = wavy_grid(20, true);
    const std::vector<std::pair<const char*, void (*)(std::string&)>> damages = {
        {"payload byte flipped", [](std::string& b) { b[b.size() / 2] ^= 0x10; }},
        {"truncated", [](std::string& b) { b.resize(b.size() - 13); }},
        {"truncated into the header", [](std::string& b) { b.resize(40); }},
        {"wrong magic", [](std::string& b) { b[0] = 'X'; }},
        {"index count changed", [](std::string& b) { b[68] ^= 0x01; }},
        {"empty file", [](std::string& b) { b.clear(); }},
    };
    for (const auto& [what, damage] : damages) {
        SCOPED_TRACE(what);
        TempDir dir(test_name());
        Diagnostics diags;
        LevelCache writer(dir.str());
        const auto good = writer.get(kHash, full, 1, 4, diags);
        const std::string file = writer.entry_path(kHash, 1, 4);
        std::string bytes = read_bytes(file);
        damage(bytes);
        write_bytes(file, bytes);

        LevelCache reader(dir.str());
        expect_same(*reader.get(kHash, full, 1, 4, diags), *good);
        const LevelCacheStats s = reader.stats();
        EXPECT_EQ(s.corrupt_rebuilt, 1u);
        EXPECT_EQ(s.builds, 1u);
        EXPECT_EQ(s.disk_hits, 0u);

        LevelCache again(dir.str());  // the rebuilt entry was written back
        expect_same(*again.get(kHash, full, 1, 4, diags), *good);
        EXPECT_EQ(again.stats().disk_hits, 1u);
        // The damaged entry is a miss, said once: a warning, not an error.
        EXPECT_EQ(diags.warning_count(), 1);
        EXPECT_FALSE(diags.has_errors());
    }
}

// Repeated triangles (the same corners, any starting corner) and triangles
// with a repeated corner add no surface; the simplifier's collapse search is
// quadratic in the triangles sharing an edge, so they are dropped first.
// 1,000,000 copies of one triangle took minutes in `lod` (the test's
// timeout catches a return of that).
TEST(Reduce, RepeatedTrianglesAreDroppedBeforeSimplifying) {
    TriMesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    for (int i = 0; i < 200000; ++i) {
        const std::uint32_t r = std::uint32_t(i % 3);  // every rotation of the same triangle
        m.indices.insert(m.indices.end(), {r, (r + 1) % 3, (r + 2) % 3});
    }
    const ReducedMesh r = reduce_mesh(m, 50.0f);
    EXPECT_EQ(r.status, ReduceStatus::Ok);
    EXPECT_EQ(r.mesh.triangle_count(), 1u);
    EXPECT_EQ(r.source_triangles, 200000u);

    // A real mesh with copies of its triangles and degenerate ones added
    // reduces as the mesh alone does.
    const TriMesh grid = wavy_grid(20);
    TriMesh noisy = grid;
    for (std::size_t t = 0; t + 2 < grid.indices.size(); t += 3) {
        noisy.indices.insert(noisy.indices.end(), {grid.indices[t + 1], grid.indices[t + 2], grid.indices[t]});
        noisy.indices.insert(noisy.indices.end(), {grid.indices[t], grid.indices[t], grid.indices[t + 1]});
    }
    const ReducedMesh a = reduce_mesh(grid, 25.0f), b = reduce_mesh(noisy, 100.0f / 12.0f);  // same target count
    EXPECT_EQ(a.mesh.indices, b.mesh.indices);
    EXPECT_EQ(a.mesh.positions, b.mesh.positions);
}

// Whatever sits at an entry's name, the cache reads only a regular file of
// at most the size a level of the asset can have: a FIFO would block a plain
// open for good, a sparse file of many GB would be read into memory.
TEST(LevelCache, FifoAtAnEntryIsAMissNotAHang) {
    const TriMesh full = wavy_grid(8);
    TempDir dir(test_name());
    fs::create_directories(dir.path);
    Diagnostics diags;
    const std::string file = LevelCache(dir.str()).entry_path(kHash, 1, 2);
    ASSERT_EQ(::mkfifo(file.c_str(), 0600), 0);
    auto result = std::async(std::launch::async, [&] {
        LevelCache cache(dir.str());
        return cache.get(kHash, full, 1, 2, diags);
    });
    if (result.wait_for(std::chrono::seconds(5)) != std::future_status::ready) {
        const int fd = ::open(file.c_str(), O_WRONLY | O_NONBLOCK);  // unblock the reader, then fail
        if (fd >= 0) ::close(fd);
        result.wait();
        FAIL() << "reading a FIFO cache entry blocked";
    }
    const auto level = result.get();
    ASSERT_TRUE(level);
    EXPECT_EQ(level->status, ReduceStatus::Ok);
    EXPECT_FALSE(diags.has_errors());
    ASSERT_EQ(diags.warning_count(), 1);
    EXPECT_NE(diags.all().front().message.find("named pipe"), std::string::npos) << diags.all().front().message;
    EXPECT_TRUE(fs::is_regular_file(file));  // the rebuilt level replaced it
}

TEST(LevelCache, HugeSparseEntryIsAMissWithoutReadingIt) {
    const TriMesh full = wavy_grid(8);
    TempDir dir(test_name());
    fs::create_directories(dir.path);
    Diagnostics diags;
    const std::string file = LevelCache(dir.str()).entry_path(kHash, 1, 2);
    const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::ftruncate(fd, off_t(30) << 30), 0);  // 30 GiB, all holes
    ::close(fd);
    LevelCache cache(dir.str());
    const auto level = cache.get(kHash, full, 1, 2, diags);
    ASSERT_TRUE(level);
    EXPECT_EQ(cache.stats().corrupt_rebuilt, 1u);
    EXPECT_FALSE(diags.has_errors());
    ASSERT_EQ(diags.warning_count(), 1);
    EXPECT_NE(diags.all().front().message.find("32212254720 bytes"), std::string::npos) << diags.all().front().message;
    EXPECT_LT(fs::file_size(file), 1u << 20);  // replaced by the real entry
}

TEST(LevelCache, SymlinkAtAnEntryIsNotFollowed) {
    const TriMesh full = wavy_grid(8);
    TempDir dir(test_name());
    fs::create_directories(dir.path);
    Diagnostics diags;
    const std::string file = LevelCache(dir.str()).entry_path(kHash, 1, 2);
    fs::create_symlink("/dev/zero", file);
    LevelCache cache(dir.str());
    ASSERT_TRUE(cache.get(kHash, full, 1, 2, diags));
    EXPECT_EQ(cache.stats().corrupt_rebuilt, 1u);
    EXPECT_EQ(diags.warning_count(), 1);
}

TEST(LevelCache, EntryOfAnotherSourceMeshIsStale) {
    TempDir dir(test_name());
    Diagnostics diags;
    LevelCache(dir.str()).get(kHash, wavy_grid(20), 1, 2, diags);
    // Same hash, different mesh (a changed loader would do this): not used.
    const TriMesh other = flat_grid(20);
    LevelCache cache(dir.str());
    const auto r = cache.get(kHash, other, 1, 2, diags);
    EXPECT_EQ(cache.stats().corrupt_rebuilt, 1u);
    expect_same(*r, reduce_mesh(other, 50.0f));
}

TEST(LevelCache, ConcurrentGetsOfOneKeyBuildOnce) {
    TempDir dir(test_name());
    const TriMesh full = wavy_grid(100);  // 20000 triangles: a build long enough to overlap
    LevelCache cache(dir.str());
    Diagnostics diags;
    constexpr int kThreads = 8;
    std::latch start(kThreads);
    std::vector<std::shared_ptr<const ReducedMesh>> got(kThreads);
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
        threads.emplace_back([&, t] {
            start.arrive_and_wait();
            got[t] = cache.get(kHash, full, 1, 4, diags);
        });
    for (std::thread& t : threads) t.join();
    for (const auto& g : got) EXPECT_EQ(g, got[0]);
    const LevelCacheStats s = cache.stats();
    EXPECT_EQ(s.builds, 1u);
    EXPECT_EQ(s.memory_hits, 7u);
    EXPECT_EQ(s.disk_hits, 0u);
}

TEST(LevelCache, TwoCachesWritingOneDirectoryLeaveValidEntries) {
    TempDir dir(test_name());
    const TriMesh full = wavy_grid(30, true);
    constexpr int kLevels = 20;
    Diagnostics diags;
    {
        LevelCache a(dir.str()), b(dir.str());
        std::vector<std::thread> threads;
        for (int t = 0; t < 8; ++t)
            threads.emplace_back([&, t] {
                LevelCache& cache = t % 2 ? a : b;
                for (int k = 0; k < kLevels; ++k) cache.get(kHash, full, (k + 3 * t) % kLevels, kLevels, diags);
            });
        for (std::thread& t : threads) t.join();
        EXPECT_EQ(a.stats().builds + a.stats().disk_hits, std::uint64_t(kLevels));
        EXPECT_EQ(b.stats().builds + b.stats().disk_hits, std::uint64_t(kLevels));
    }
    LevelCache reader(dir.str());
    for (int l = 0; l < kLevels; ++l) reader.get(kHash, full, l, kLevels, diags);
    const LevelCacheStats s = reader.stats();
    EXPECT_EQ(s.disk_hits, std::uint64_t(kLevels));
    EXPECT_EQ(s.corrupt_rebuilt, 0u);
    EXPECT_EQ(s.builds, 0u);
    // One file per level (levels 0..19 of 20 are 20 distinct fractions), no temporaries left.
    std::size_t files = 0;
    for (const auto& e : fs::directory_iterator(dir.path)) {
        ++files;
        EXPECT_EQ(e.path().extension(), ".lvl") << e.path();
    }
    EXPECT_EQ(files, std::size_t(kLevels));
    EXPECT_EQ(diags.warning_count(), 0);
}

TEST(LevelCache, UnwritableDirectoryFallsBackToMemoryWithOneWarning) {
    TempDir dir(test_name());
    fs::create_directories(dir.path);
    write_bytes((dir.path / "file").string(), "x");  // a file where the cache's parent should be
    const TriMesh full = wavy_grid(20);
    Diagnostics diags;
    LevelCache cache((dir.path / "file" / "cache").string());
    for (int l = 0; l < 5; ++l) {
        const auto r = cache.get(kHash, full, l, 10, diags);
        EXPECT_EQ(r->status, ReduceStatus::Ok);
        EXPECT_LT(r->mesh.triangle_count(), full.triangle_count());
    }
    EXPECT_EQ(cache.get(kHash, full, 2, 10, diags), cache.get(kHash, full, 2, 10, diags));
    const LevelCacheStats s = cache.stats();
    EXPECT_EQ(s.builds, 5u);
    EXPECT_EQ(s.write_failures, 1u);  // then the disk side is off
    EXPECT_EQ(diags.warning_count(), 1);
    EXPECT_EQ(diags.error_count(), 0);
}

// Sets or clears an environment variable for one scope.
struct EnvVar {
    std::string name;
    std::optional<std::string> saved;
    EnvVar(const char* n, const char* value) : name(n) {
        if (const char* old = std::getenv(n)) saved = old;
        value ? ::setenv(n, value, 1) : ::unsetenv(n);
    }
    ~EnvVar() { saved ? ::setenv(name.c_str(), saved->c_str(), 1) : ::unsetenv(name.c_str()); }
};

TEST(LevelCache, DefaultDirectoryFollowsXdg) {
    {
        EnvVar xdg("XDG_CACHE_HOME", "/x/cache"), home("HOME", "/home/u");
        EXPECT_EQ(default_cache_dir(), "/x/cache/proclod");
    }
    {
        EnvVar xdg("XDG_CACHE_HOME", "relative/cache"), home("HOME", "/home/u");
        EXPECT_EQ(default_cache_dir(), "/home/u/.cache/proclod");
    }
    {
        EnvVar xdg("XDG_CACHE_HOME", nullptr), home("HOME", "/home/u");
        EXPECT_EQ(default_cache_dir(), "/home/u/.cache/proclod");
    }
    {
        EnvVar xdg("XDG_CACHE_HOME", ""), home("HOME", nullptr);
        EXPECT_EQ(default_cache_dir(), "");
    }
}

}  // namespace
