// Image metrics on a 1080p frame: SSIM and PSNR, as `proclod compare` runs
// them per frame of a camera path.
//
//   ./build/proclod_bench --benchmark_filter=Metrics --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "proclod/image_metrics.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

using namespace proclod;

namespace {

/// A smooth, structured 1920 x 1080 pattern, and the same with uniform noise.
Image frame(int noise) {
    Image img;
    img.width = 1920;
    img.height = 1080;
    img.rgba.resize(std::size_t(img.width) * std::size_t(img.height) * 4);
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> dist(-noise, noise);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            std::uint8_t* p = img.at(x, y);
            const int v[3] = {20 + (x * 7 + y * 3) % 200, int(120 + 100 * std::sin(0.3 * x) * std::cos(0.2 * y)),
                              20 + (x * y) % 200};
            for (int c = 0; c < 3; ++c) {
                const int n = noise > 0 ? v[c] + dist(rng) : v[c];
                p[c] = std::uint8_t(n < 0 ? 0 : (n > 255 ? 255 : n));
            }
            p[3] = 255;
        }
    return img;
}

void BM_MetricsSsim1080p(benchmark::State& state) {
    const Image a = frame(0), b = frame(20);
    double s = 0.0;
    for (auto _ : state) benchmark::DoNotOptimize(s = ssim(a, b));
    state.counters["ssim"] = s;
}
BENCHMARK(BM_MetricsSsim1080p)->Unit(benchmark::kMillisecond);

void BM_MetricsPsnr1080p(benchmark::State& state) {
    const Image a = frame(0), b = frame(20);
    double s = 0.0;
    for (auto _ : state) benchmark::DoNotOptimize(s = psnr(a, b));
    state.counters["psnr_db"] = s;
}
BENCHMARK(BM_MetricsPsnr1080p)->Unit(benchmark::kMillisecond);

}  // namespace
