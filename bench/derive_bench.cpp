// Derivation throughput: a 12-storey tiled facade block, and its scaling with
// the number of shapes (lot width doubled per step).
//
//   ./build/proclod_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "interp/derive.hpp"
#include "grammar/parser.hpp"

#include <benchmark/benchmark.h>

#include <memory>

using namespace proclod;

namespace {

const char* kBlock = R"(
attr floors = 12
attr floor_h = 3.2
Lot --> extrude(floors * floor_h) Mass
Mass --> comp(f) { side : Facade | top : Roof. }
Facade --> split(y) { 4.2 : Ground | { ~floor_h : Floor }* }
Ground --> split(x) { { ~4 : Shop }* }
Shop --> split(x) { 0.4 : Wall | ~1 : ShopWindow | 0.4 : Wall }
ShopWindow --> s('1, '1, 0.2) t(0, 0, -0.2) i("builtin:cube") color("#99bbdd")
Floor --> split(y) { 0.9 : Wall | ~1.6 : WindowRow | ~0.7 : Wall }
WindowRow --> split(x) { 0.5 : Wall | { ~2.6 : Tile }* | 0.5 : Wall }
Tile --> split(x) { ~0.6 : Wall | 1.3 : Window | ~0.6 : Wall }
Window --> s('1, '1, 0.3) t(0, 0, -0.3) [ i("assets/window_frame.obj") Frame ] Glass
Glass --> s('1, '0.9, '1) i("assets/window.obj")
Wall --> color("#d8c8b0")
)";

struct Fixture {
    std::unique_ptr<Program> program;
    DeriveOptions options;
    Fixture() {
        Diagnostics d;
        program = build_program(parse_source(kBlock, "bench.cga", d), d);
        options.asset_root = std::string(PROCLOD_SOURCE_DIR) + "/examples/house";
        options.threads = 1;
    }
};

void run(benchmark::State& state, double width, double depth) {
    static Fixture fx;
    std::vector<Lot> lots{rectangle_lot(width, depth)};
    std::uint64_t shapes = 0, tris = 0;
    for (auto _ : state) {
        Diagnostics d;
        Model m = derive(*fx.program, lots, fx.options, d);
        shapes = m.stats.shapes;
        tris = m.triangle_count();
        benchmark::DoNotOptimize(m.leaves.data());
    }
    state.counters["shapes"] = double(shapes);
    state.counters["triangles"] = double(tris);
    state.counters["shapes_per_s"] = benchmark::Counter(double(shapes), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["triangles_per_s"] = benchmark::Counter(double(tris), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_FacadeBlock12Storeys(benchmark::State& state) { run(state, 40.0, 24.0); }
BENCHMARK(BM_FacadeBlock12Storeys)->Unit(benchmark::kMillisecond);

// Linear growth: doubling the lot width doubles the facade tiles.
void BM_FacadeBlockScaling(benchmark::State& state) { run(state, double(state.range(0)), 24.0); }
BENCHMARK(BM_FacadeBlockScaling)->RangeMultiplier(2)->Range(20, 320)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
