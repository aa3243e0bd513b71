// Per-frame LoD cost on the bundled house over a 100-frame camera path:
// ours (rewritten rules derived once, ConditionalLoD re-evaluated per frame,
// levels from the cache) against the paper's standard LoD (derive and reduce
// every insert per frame). Both take the same keep decisions.
//
//   ./build/proclod_bench --benchmark_filter=Lod --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true   (one line)
#include "interp/derive.hpp"
#include "proclod/io.hpp"
#include "lod/scene.hpp"
#include "lod/lod_pipeline.hpp"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <iostream>
#include <memory>

using namespace proclod;

namespace {

constexpr int kFrames = 100;

// A drive past the house: from 80 m away on its right, along the front at
// 12 m, to 80 m on its left. Keep as in examples/house/lod.toml.
const char* kConfig = R"(
[camera]
fov_y = 50.0
resolution = [1280, 720]
frames = 100
[[camera.keys]]
t = 0.0
position = [90.0, 1.7, 40.0]
look_at = [10.0, 6.0, -7.0]
[[camera.keys]]
t = 1.0
position = [10.0, 1.7, 12.0]
look_at = [10.0, 6.0, -7.0]
[[camera.keys]]
t = 2.0
position = [-70.0, 1.7, 40.0]
look_at = [10.0, 6.0, -7.0]
[focus.door]
select = "Door"
[lod]
min_keep = 10
levels = 20
keep = """
let size = ScreenSize_LoD(camera, prod, full_px = 200, min_px = 4);
let near_door = SemanticDist_LoD(door, prod, near = 2, far = 12);
max(size, near_door)
"""
)";

struct Scene {
    LodPipeline lp;
    std::vector<Lot> lots{rectangle_lot(20, 14)};
    DeriveOptions options;
    LodSettings settings;
    LevelCache cache;  // memory only: the benchmark measures no disk
    std::unique_ptr<LodScene> scene;
    Scene() {
        Diagnostics d;
        LodConfig cfg;
        parse_lod_config(kConfig, "bench_lod.toml", cfg, d);
        prepare_lod(std::string(PROCLOD_SOURCE_DIR) + "/examples/house/house.cga", std::move(cfg), "", lp, d);
        if (d.has_errors()) {
            d.print(std::cerr);
            std::abort();
        }
        settings.min_keep = lp.config.min_keep;
        settings.levels = lp.config.levels;
        settings.focus = {"door"};
        scene = std::make_unique<LodScene>(derive(*lp.rewritten, lots, options, d), settings, cache, d);
        // Warm the cache the way a previous run would have: every level any
        // frame needs is built once, outside the measurement.
        for (int i = 0; i < kFrames; ++i) scene->evaluate(*lp.keep, lp.config.camera_at_frame(i), d);
    }
};

Scene& scene() {
    static Scene s;
    return s;
}

void BM_LodOursPerFrame(benchmark::State& state) {
    Scene& s = scene();
    Diagnostics d;
    int frame = 0;
    std::uint64_t tris = 0;
    for (auto _ : state) {
        FrameChoice c = s.scene->evaluate(*s.lp.keep, s.lp.config.camera_at_frame(frame), d);
        tris += c.stats.triangles;
        benchmark::DoNotOptimize(c);
        frame = (frame + 1) % kFrames;
    }
    state.counters["triangles/frame"] = benchmark::Counter(double(tris) / double(state.iterations()));
}
BENCHMARK(BM_LodOursPerFrame)->Unit(benchmark::kMicrosecond)->Iterations(kFrames);

void BM_LodStandardPerFrame(benchmark::State& state) {
    Scene& s = scene();
    Diagnostics d;
    int frame = 0;
    std::uint64_t tris = 0;
    for (auto _ : state) {
        FrameStats st = standard_lod_frame(*s.lp.rewritten, s.lots, s.options, *s.lp.keep,
                                           s.lp.config.camera_at_frame(frame), s.settings, d);
        tris += st.triangles;
        frame = (frame + 1) % kFrames;
    }
    state.counters["triangles/frame"] = benchmark::Counter(double(tris) / double(state.iterations()));
}
BENCHMARK(BM_LodStandardPerFrame)->Unit(benchmark::kMillisecond)->Iterations(kFrames);

}  // namespace
