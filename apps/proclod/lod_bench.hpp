// Side-by-side LoD strategies on the same frames, in one process (paper §6):
//
//  - ours: the rewritten rules derived once; per frame the ConditionalLoD
//    groups are re-evaluated and every InsertLoD product takes its level
//    from the cache;
//  - standard: per frame the whole model is derived and every insert reduced
//    from scratch (the paper's "standard LoD", 8.84 s/frame);
//  - engine: what a game-engine user does today: the full model derived once
//    and exported, a LoD chain precomputed for every asset (set-up, reported
//    apart), and per frame each instance's level picked by the same keep
//    expression, evaluated on the instance's own box.
#pragma once

#include "interp/derive.hpp"
#include "lod/scene.hpp"
#include "lod/lod_pipeline.hpp"

#include <string>
#include <vector>

namespace proclod {

struct StrategyResult {
    std::string name;
    double setup_seconds = 0.0;           ///< derivation and caches before the first frame
    std::vector<double> frame_seconds;    ///< per frame
    std::vector<std::uint64_t> frame_triangles;
    std::uint64_t peak_rss_bytes = 0;     ///< peak resident memory while it ran (0 if unknown)

    double median() const;
    double percentile(double p) const;    ///< p in [0, 1], of frame_seconds
    double mean_triangles() const;
};

struct BenchOptions {
    std::vector<std::string> strategies{"ours", "standard", "engine"};
    int first_frame = 0, last_frame = -1;  ///< -1: the path's last frame
    int standard_frames = -1;              ///< frames the (slow) standard strategy runs; -1: all
};

/// Runs the strategies one after another on the same frames. `lp` is a
/// prepared pipeline (prepare_lod); `cache` serves ours and engine.
std::vector<StrategyResult> run_lod_bench(const LodPipeline& lp, const std::vector<Lot>& lots,
                                          const DeriveOptions& derive_options, const LodSettings& settings,
                                          LevelCache& cache, const BenchOptions& options, Diagnostics& diags);

/// The engine strategy's per-instance products: one per InsertLoD leaf
/// (its first material part), the box of its asset placed by its transform.
std::vector<LodProduct> instance_products(const Model& model, std::vector<std::vector<std::uint32_t>>& tag_storage,
                                          const std::vector<std::string>& focus);

}  // namespace proclod
