// LoD strategies side by side: ours, standard, engine-style.
#include "lod_bench.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <string>

namespace proclod {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// Resets the kernel's peak-RSS mark for this process (Linux: writing 5 to
/// clear_refs), so each strategy's peak can be read on its own.
void reset_peak_rss() {
    std::ofstream f("/proc/self/clear_refs");
    if (f) f << "5";
}

std::uint64_t peak_rss() {
    std::ifstream f("/proc/self/status");
    std::string line;
    while (std::getline(f, line))
        if (line.rfind("VmHWM:", 0) == 0) return std::stoull(line.substr(6)) * 1024;
    return 0;
}

int frame_levels(const LodSettings& s) { return s.levels > 0 ? s.levels : 20; }

StrategyResult run_ours(const LodPipeline& lp, const std::vector<Lot>& lots, const DeriveOptions& dopt,
                        const LodSettings& settings, LevelCache& cache, int first, int last, Diagnostics& diags) {
    StrategyResult r;
    r.name = "ours";
    const auto t0 = Clock::now();
    LodScene scene(derive(*lp.rewritten, lots, dopt, diags), settings, cache, diags);
    r.setup_seconds = since(t0);
    for (int i = first; i <= last; ++i) {
        const auto t = Clock::now();
        FrameChoice c = scene.evaluate(*lp.keep, lp.config.camera_at_frame(i), diags);
        r.frame_seconds.push_back(since(t));
        r.frame_triangles.push_back(c.stats.triangles);
    }
    return r;
}

/// What an engine or a writer does with a frame of ours: "draw" makes the
/// frame's draw list (reusing one list: no mesh copied), "build" the frame's
/// self-contained Model (every mesh copied, as the writers need).
StrategyResult run_frames_as(const std::string& name, const LodPipeline& lp, const std::vector<Lot>& lots,
                             const DeriveOptions& dopt, const LodSettings& settings, LevelCache& cache, int first,
                             int last, Diagnostics& diags) {
    StrategyResult r;
    r.name = name;
    const auto t0 = Clock::now();
    LodScene scene(derive(*lp.rewritten, lots, dopt, diags), settings, cache, diags);
    r.setup_seconds = since(t0);
    DrawList list;
    for (int i = first; i <= last; ++i) {
        const auto t = Clock::now();
        const FrameChoice c = scene.choose(*lp.keep, lp.config.camera_at_frame(i));
        std::uint64_t tris = 0;
        if (name == "draw") {
            scene.draw(c, list, diags);
            tris = list.stats.triangles;
        } else {
            tris = scene.build(c, diags).triangle_count();
        }
        r.frame_seconds.push_back(since(t));
        r.frame_triangles.push_back(tris);
    }
    return r;
}

StrategyResult run_standard(const LodPipeline& lp, const std::vector<Lot>& lots, const DeriveOptions& dopt,
                            const LodSettings& settings, int first, int last, Diagnostics& diags) {
    StrategyResult r;
    r.name = "standard";
    for (int i = first; i <= last; ++i) {
        const auto t = Clock::now();
        FrameStats s = standard_lod_frame(*lp.rewritten, lots, dopt, *lp.keep, lp.config.camera_at_frame(i), settings,
                                          diags);
        r.frame_seconds.push_back(since(t));
        r.frame_triangles.push_back(s.triangles);
    }
    return r;
}

StrategyResult run_engine(const LodPipeline& lp, const std::vector<Lot>& lots, const DeriveOptions& dopt,
                          const LodSettings& settings, int first, int last, Diagnostics& diags) {
    StrategyResult r;
    r.name = "engine";
    const auto t0 = Clock::now();
    // Export once: the whole model, every instance at full detail.
    const Model model = derive(*lp.rewritten, lots, dopt, diags);
    std::vector<std::vector<std::uint32_t>> tags;
    const std::vector<LodProduct> products = instance_products(model, tags, settings.focus);
    const std::vector<FocusIndex> focus = focus_indices(model, settings.focus);
    // A LoD chain per asset mesh: triangles of every level, computed up front.
    const int levels = frame_levels(settings);
    LevelCache chain_cache;  // memory only: the engine's own build step
    std::map<std::int32_t, std::vector<std::uint64_t>> chain;
    for (const Leaf& l : model.leaves) {
        if (l.lod_group < 0 || l.mesh < 0 || chain.count(l.mesh)) continue;
        std::vector<std::uint64_t>& tris = chain[l.mesh];
        const std::uint64_t key = std::max<std::uint64_t>(1, model.mesh_keys[std::size_t(l.mesh)]);
        for (int lv = 0; lv < levels; ++lv)
            tris.push_back(chain_cache.get(key, model.meshes[std::size_t(l.mesh)], lv, levels, diags)->mesh.triangle_count());
        tris.push_back(model.meshes[std::size_t(l.mesh)].triangle_count());
    }
    // Instances (first parts) and their parts, for the per-frame pass.
    std::vector<std::vector<std::int32_t>> parts_of;  // per product: leaf indices
    {
        std::int32_t product = -1;
        for (std::size_t i = 0; i < model.leaves.size(); ++i) {
            const Leaf& l = model.leaves[i];
            if (l.lod_group < 0 || l.mesh < 0) continue;
            if (l.part == 0) {
                ++product;
                parts_of.emplace_back();
            }
            if (product >= 0) parts_of[std::size_t(product)].push_back(std::int32_t(i));
        }
    }
    std::uint64_t static_tris = 0;
    for (const Leaf& l : model.leaves)
        if (l.lod_group < 0 && l.mesh >= 0) static_tris += model.meshes[std::size_t(l.mesh)].triangle_count();
    r.setup_seconds = since(t0);

    std::vector<LodForm> form(products.size());
    for (int i = first; i <= last; ++i) {
        const auto t = Clock::now();
        const Camera cam = lp.config.camera_at_frame(i);
        const KeepEnv env(&cam, focus);
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, products.size(), 1024),
                          [&](const tbb::blocked_range<std::size_t>& rg) {
                              for (std::size_t p = rg.begin(); p != rg.end(); ++p) {
                                  form[p] = lod_form(lp.keep->eval(products[p], env), settings.min_keep, levels);
                              }
                          });
        std::uint64_t tris = static_tris;
        for (std::size_t p = 0; p < products.size(); ++p) {
            if (form[p].kind == Leaf::LodKind::Culled) continue;
            if (form[p].kind == Leaf::LodKind::Impostor) {
                tris += 2;
                continue;
            }
            for (std::int32_t li : parts_of[p])
                tris += chain[model.leaves[std::size_t(li)].mesh][std::size_t(form[p].level)];
        }
        r.frame_seconds.push_back(since(t));
        r.frame_triangles.push_back(tris);
    }
    return r;
}

}  // namespace

double StrategyResult::percentile(double p) const {
    if (frame_seconds.empty()) return 0.0;
    std::vector<double> v = frame_seconds;
    std::sort(v.begin(), v.end());
    const double pos = std::clamp(p, 0.0, 1.0) * double(v.size() - 1);
    const std::size_t lo = std::size_t(std::floor(pos)), hi = std::size_t(std::ceil(pos));
    return v[lo] + (v[hi] - v[lo]) * (pos - double(lo));
}

double StrategyResult::median() const { return percentile(0.5); }

double StrategyResult::mean_triangles() const {
    if (frame_triangles.empty()) return 0.0;
    double s = 0;
    for (std::uint64_t t : frame_triangles) s += double(t);
    return s / double(frame_triangles.size());
}

std::vector<LodProduct> instance_products(const Model& model, std::vector<std::vector<std::uint32_t>>& tag_storage,
                                          const std::vector<std::string>& focus) {
    std::vector<int> focus_tag;
    for (const std::string& f : focus) focus_tag.push_back(model.find_name_id(f));
    std::vector<LodProduct> out;
    tag_storage.clear();
    for (const Leaf& l : model.leaves)
        if (l.lod_group >= 0 && l.mesh >= 0 && l.part == 0) tag_storage.push_back(model.tag_sets[l.tags]);
    std::size_t k = 0;
    for (std::size_t i = 0; i < model.leaves.size(); ++i) {
        const Leaf& l = model.leaves[i];
        if (l.lod_group < 0 || l.mesh < 0 || l.part != 0) continue;
        // The box around all the asset's parts (consecutive leaves), in the asset frame.
        glm::vec3 lo(1e30f), hi(-1e30f);
        for (std::size_t q = i; q < model.leaves.size() && q < i + l.parts; ++q) {
            const std::int32_t mesh = model.leaves[q].mesh;
            if (mesh < 0) continue;
            for (const glm::vec3& v : model.meshes[std::size_t(mesh)].positions) {
                lo = glm::min(lo, v);
                hi = glm::max(hi, v);
            }
        }
        LodProduct p;
        const glm::mat4& t = l.transform;
        const glm::vec3 c = (lo + hi) * 0.5f, h = (hi - lo) * 0.5f;
        p.center = vec3(t * glm::vec4(c, 1.0f));
        for (int a = 0; a < 3; ++a) {
            const vec3 axis = vec3(glm::vec3(t[a]));
            const double len = glm::length(axis);
            p.axes[a] = len > 0 ? axis / len : vec3(a == 0, a == 1, a == 2);
            p.half_size[a] = double(h[a]) * len;
        }
        p.tags = tag_storage[k++];
        for (std::size_t f = 0; f < focus_tag.size() && f < kFocusBits; ++f)
            if (focus_tag[f] >= 0 && std::binary_search(p.tags.begin(), p.tags.end(), std::uint32_t(focus_tag[f])))
                p.focus_mask |= focus_bit(f);
        out.push_back(p);
    }
    return out;
}

std::vector<StrategyResult> run_lod_bench(const LodPipeline& lp, const std::vector<Lot>& lots,
                                          const DeriveOptions& derive_options, const LodSettings& settings,
                                          LevelCache& cache, const BenchOptions& options, Diagnostics& diags) {
    const int last = options.last_frame >= 0 ? options.last_frame : lp.config.frame_count() - 1;
    const int first = std::clamp(options.first_frame, 0, last);
    std::vector<StrategyResult> out;
    for (const std::string& s : options.strategies) {
        reset_peak_rss();
        StrategyResult r;
        if (s == "ours") {
            r = run_ours(lp, lots, derive_options, settings, cache, first, last, diags);
        } else if (s == "standard") {
            const int n = options.standard_frames;
            r = run_standard(lp, lots, derive_options, settings, first, n >= 0 ? std::min(last, first + n - 1) : last,
                             diags);
        } else if (s == "draw" || s == "build") {
            r = run_frames_as(s, lp, lots, derive_options, settings, cache, first, last, diags);
        } else if (s == "engine") {
            r = run_engine(lp, lots, derive_options, settings, first, last, diags);
        } else {
            continue;
        }
        r.peak_rss_bytes = peak_rss();
        out.push_back(std::move(r));
    }
    return out;
}

}  // namespace proclod
