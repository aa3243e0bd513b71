// LoD scene: products of the ConditionalLoD groups, per-frame keep
// evaluation, and assembly of a frame's model from full, reduced and
// impostor meshes.
#include "lod/scene.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <unordered_map>

namespace proclod {

namespace {

/// Levels used internally when the configuration asks for continuous keep
/// (levels = 0): keep in hundredths of a percent.
constexpr int kContinuousSteps = 10000;

double max_scale(const glm::mat4& m) {
    return std::max({glm::length(glm::vec3(m[0])), glm::length(glm::vec3(m[1])), glm::length(glm::vec3(m[2]))});
}

/// A quad on the front (+z) face of the box lo..hi, uv 0..1 with the image
/// upright (glTF's convention: v = 0 at the top edge).
TriMesh front_quad(const glm::vec3& lo, const glm::vec3& hi) {
    TriMesh q;
    if (lo.x > hi.x) return q;
    q.positions = {{lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
    q.normals.assign(4, glm::vec3(0, 0, 1));
    q.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    q.indices = {0, 1, 2, 0, 2, 3};
    q.polygons = 1;  // one quad (the stats count faces as generated)
    return q;
}

}  // namespace

std::string impostor_file(const std::string& dir, std::uint64_t asset_hash) {
    char name[24];
    // "-2": images stored top row first (earlier caches held them bottom row
    // first, and would be drawn upside down now).
    std::snprintf(name, sizeof name, "%016llx-2.png", static_cast<unsigned long long>(asset_hash));
    return (std::filesystem::path(dir) / name).string();
}

std::vector<FocusIndex> focus_indices(const Model& model, const std::vector<std::string>& focus) {
    std::vector<FocusIndex> out;
    for (const std::string& name : focus) {
        const int tag = model.find_name_id(name);
        std::vector<LodProduct> hits;
        for (const FocusHit& h : model.focus_hits) {
            if (int(h.tag) != tag || h.box.empty()) continue;
            LodProduct fp;
            fp.center = (h.box.min + h.box.max) * 0.5;
            fp.half_size = (h.box.max - h.box.min) * 0.5;
            hits.push_back(fp);
        }
        out.emplace_back(hits);
    }
    return out;
}

std::int32_t keep_level(double keep, int levels) {
    if (levels <= 0) levels = kContinuousSteps;
    if (!(keep > 0.0)) return 0;
    if (keep >= 100.0) return levels;
    // Round up, with a little slack so that 25.000000001 % of 20 levels is 5.
    double l = std::ceil(keep * levels / 100.0 - 1e-9);
    return std::int32_t(std::clamp(l, 0.0, double(levels)));
}

LodForm lod_form(double keep, double min_keep, int levels) {
    const std::int32_t full = levels > 0 ? levels : kContinuousSteps;
    if (keep < 0.0) return {Leaf::LodKind::Culled, -1};
    if (keep >= 100.0) return {Leaf::LodKind::Full, full};
    if (keep < min_keep) return {Leaf::LodKind::Impostor, -1};
    // Just under 100 may round up to the full level.
    const std::int32_t level = keep_level(keep, levels);
    return {level >= full ? Leaf::LodKind::Full : Leaf::LodKind::Reduced, level};
}

LodScene::LodScene(Model model, LodSettings settings, LevelCache& cache, Diagnostics& diags)
    : model_(std::move(model)), settings_(std::move(settings)), cache_(cache) {
    const std::size_t meshes = model_.meshes.size();
    mesh_hash_.assign(meshes, 0);
    // The impostor stands for the whole asset (every material part): a quad
    // on the front of the box around all its parts.
    std::vector<glm::vec3> lo(model_.assets.size(), glm::vec3(1e30f)), hi(model_.assets.size(), glm::vec3(-1e30f));
    std::vector<char> seen(meshes, 0);
    for (const Leaf& l : model_.leaves) {
        if (l.lod_group < 0 || l.mesh < 0 || l.asset < 0) continue;
        const std::size_t m = std::size_t(l.mesh);
        if (seen[m]) continue;
        seen[m] = 1;
        mesh_hash_[m] = m < model_.mesh_keys.size() && model_.mesh_keys[m] != 0
                            ? model_.mesh_keys[m]
                            : std::max<std::uint64_t>(1, model_.asset_hashes[std::size_t(l.asset)]);
        for (const glm::vec3& p : model_.meshes[m].positions) {
            lo[std::size_t(l.asset)] = glm::min(lo[std::size_t(l.asset)], p);
            hi[std::size_t(l.asset)] = glm::max(hi[std::size_t(l.asset)], p);
        }
    }
    impostor_quads_.resize(model_.assets.size());
    for (std::size_t a = 0; a < model_.assets.size(); ++a) impostor_quads_[a] = front_quad(lo[a], hi[a]);
    const int steps = settings_.levels > 0 ? settings_.levels : kContinuousSteps;
    const std::size_t slots = settings_.levels > 0 ? meshes * std::size_t(steps + 1) : 0;
    level_tris_ = std::make_unique<std::atomic<std::int64_t>[]>(slots);
    for (std::size_t i = 0; i < slots; ++i) level_tris_[i].store(-1, std::memory_order_relaxed);
    level_mesh_ = std::make_unique<std::atomic<std::shared_ptr<const ReducedMesh>>[]>(slots);
    build_products();
    std::map<std::pair<std::int32_t, std::uint32_t>, std::uint32_t> pair_ids;
    shows_asset_.assign(model_.assets.size(), 0);
    for (std::size_t i = 0; i < model_.leaves.size(); ++i) {
        const Leaf& l = model_.leaves[i];
        if (l.mesh < 0) continue;
        const std::uint32_t tris = std::uint32_t(model_.meshes[std::size_t(l.mesh)].triangle_count());
        if (l.lod_group < 0) {
            static_tris_ += tris;
            static_leaves_.push_back(std::uint32_t(i));
            continue;
        }
        const auto [at, fresh] = pair_ids.emplace(std::make_pair(l.mesh, l.material), std::uint32_t(pairs_.size()));
        if (fresh) pairs_.push_back(at->first);
        lod_leaves_.push_back({l.mesh, l.lod_group, tris, std::uint32_t(i), at->second, l.asset, l.part == 0});
        if (l.asset >= 0) shows_asset_[std::size_t(l.asset)] = 1;
    }
    impostor_materials_.resize(model_.assets.size());
    for (Material& m : impostor_materials_) m.alpha_mask = true;
    reload_impostor_images();
    if (settings_.need_level_errors && settings_.levels > 0) build_level_errors(diags);
}

void LodScene::reload_impostor_images() {
    for (std::size_t a = 0; a < impostor_materials_.size(); ++a) {
        Material& m = impostor_materials_[a];
        m.texture = settings_.impostor_dir.empty() ? std::string() : impostor_image(std::int32_t(a));
        std::error_code ec;
        m.texture_file = !m.texture.empty() && std::filesystem::exists(m.texture, ec) ? m.texture : std::string();
    }
}

int LodScene::missing_impostor_images() const {
    int missing = 0;
    for (std::size_t a = 0; a < impostor_materials_.size(); ++a)
        if (shows_asset_[a] && impostor_materials_[a].texture_file.empty()) ++missing;
    return missing;
}

std::shared_ptr<const ReducedMesh> LodScene::level_mesh(std::int32_t mesh, std::int32_t level, Diagnostics& diags) const {
    if (settings_.levels <= 0) return reduced(mesh, level, diags);
    std::atomic<std::shared_ptr<const ReducedMesh>>& slot =
        level_mesh_[std::size_t(mesh) * std::size_t(settings_.levels + 1) + std::size_t(level)];
    std::shared_ptr<const ReducedMesh> r = slot.load(std::memory_order_acquire);
    if (!r) {
        // The cache builds each level once, so two threads racing here agree.
        r = reduced(mesh, level, diags);
        slot.store(r, std::memory_order_release);
    }
    return r;
}

void LodScene::draw(const FrameChoice& choice, DrawList& out, Diagnostics& diags) const {
    const auto t0 = std::chrono::steady_clock::now();
    const int levels = settings_.levels > 0 ? settings_.levels : kContinuousSteps;
    out.static_leaves = static_leaves_;
    FrameStats& st = out.stats;
    st = choice.stats;
    st.triangles = static_tris_;
    st.lod_triangles = st.full = st.reduced = st.impostor = st.culled = 0;
    // Batch of each (pair, level) and of each asset's impostor: dense when
    // the levels are quantized, hashed for continuous keep.
    const std::size_t stride = std::size_t(levels) + 1;
    const bool dense = settings_.levels > 0;
    std::vector<std::int32_t> slot(dense ? pairs_.size() * stride : 0, -1);
    std::unordered_map<std::uint64_t, std::int32_t> sparse;
    std::vector<std::int32_t> impostor_slot(model_.assets.size(), -1);
    std::vector<std::uint64_t> batch_tris;  // triangles of each batch's mesh
    std::size_t used = 0;
    auto batch_for = [&](std::int32_t& index, auto&& fill) -> std::size_t {
        if (index < 0) {
            index = std::int32_t(used);
            if (used == out.batches.size()) out.batches.emplace_back();
            DrawBatch& b = out.batches[used++];
            b.instances.clear();
            fill(b);
            batch_tris.push_back(b.mesh->triangle_count());
        }
        return std::size_t(index);
    };
    for (const LodLeaf& l : lod_leaves_) {
        const Leaf::LodKind kind = choice.kind[std::size_t(l.group)];
        const std::int32_t level = choice.level[std::size_t(l.group)];
        if (kind == Leaf::LodKind::Culled) {
            ++st.culled;
            continue;
        }
        std::size_t b = 0;
        if (kind == Leaf::LodKind::Impostor) {
            // One quad per asset instance, carried by its first part.
            if (!l.first_part) continue;
            ++st.impostor;
            b = batch_for(impostor_slot[std::size_t(l.asset)], [&](DrawBatch& nb) {
                nb.kind = Leaf::LodKind::Impostor;
                nb.level = -1;
                nb.asset = l.asset;
                nb.mesh = std::shared_ptr<const TriMesh>(std::shared_ptr<const TriMesh>(),
                                                         &impostor_quads_[std::size_t(l.asset)]);
                nb.material = &impostor_materials_[std::size_t(l.asset)];
            });
        } else {
            const bool full = kind == Leaf::LodKind::Full;
            if (full) ++st.full;
            else ++st.reduced;
            std::int32_t& index = dense ? slot[std::size_t(l.pair) * stride + std::size_t(std::min(level, levels))]
                                        : sparse.try_emplace(std::uint64_t(l.pair) * stride + std::uint64_t(level), -1)
                                              .first->second;
            b = batch_for(index, [&](DrawBatch& nb) {
                nb.kind = full ? Leaf::LodKind::Full : Leaf::LodKind::Reduced;
                nb.level = full ? -1 : level;
                nb.asset = l.asset;
                nb.material = &model_.materials[pairs_[l.pair].second];
                if (full) {
                    nb.mesh = std::shared_ptr<const TriMesh>(std::shared_ptr<const TriMesh>(),
                                                             &model_.meshes[std::size_t(l.mesh)]);
                } else {
                    std::shared_ptr<const ReducedMesh> r = level_mesh(l.mesh, level, diags);
                    nb.mesh = std::shared_ptr<const TriMesh>(r, &r->mesh);
                }
            });
        }
        out.batches[b].instances.push_back(l.leaf);
        st.triangles += batch_tris[b];
        st.lod_triangles += batch_tris[b];
    }
    out.batches.resize(used);
    st.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void LodScene::build_products() {
    const std::size_t n = model_.lod_groups.size();
    group_leaves_.assign(n, {});
    for (std::size_t i = 0; i < model_.leaves.size(); ++i) {
        const Leaf& l = model_.leaves[i];
        if (l.lod_group >= 0 && std::size_t(l.lod_group) < n) group_leaves_[std::size_t(l.lod_group)].push_back(std::int32_t(i));
    }
    // Focus tag ids, by focus bit.
    std::vector<int> focus_tag;
    for (const std::string& f : settings_.focus) focus_tag.push_back(model_.find_name_id(f));

    products_.resize(n);
    product_tags_.resize(n);
    for (std::size_t g = 0; g < n; ++g) {
        const LodGroup& grp = model_.lod_groups[g];
        // A group carries its shape's tags and those of its products (a
        // Focus may sit below the ConditionalLoD).
        std::vector<std::uint32_t> tags = model_.tag_sets[grp.tags];
        for (std::int32_t li : group_leaves_[g]) {
            const auto& t = model_.tag_sets[model_.leaves[std::size_t(li)].tags];
            tags.insert(tags.end(), t.begin(), t.end());
        }
        std::sort(tags.begin(), tags.end());
        tags.erase(std::unique(tags.begin(), tags.end()), tags.end());
        product_tags_[g] = std::move(tags);

        LodProduct& p = products_[g];
        p.center = grp.center;
        for (int a = 0; a < 3; ++a) p.axes[a] = grp.axes[a];
        p.half_size = grp.half_size;
        p.tags = product_tags_[g];
        for (std::size_t f = 0; f < focus_tag.size() && f < kFocusBits; ++f)
            if (focus_tag[f] >= 0 && std::binary_search(p.tags.begin(), p.tags.end(), std::uint32_t(focus_tag[f])))
                p.focus_mask |= focus_bit(f);
    }

    focus_ = proclod::focus_indices(model_, settings_.focus);
}

void LodScene::build_level_errors(Diagnostics& diags) {
    (void)diags;
    const int levels = settings_.levels;
    const std::size_t stride = std::size_t(levels + 1);
    std::map<std::int32_t, std::vector<float>> per_mesh;
    for (std::size_t m = 0; m < mesh_hash_.size(); ++m)
        if (mesh_hash_[m] != 0) per_mesh[std::int32_t(m)] = level_errors(model_.meshes[m], levels);
    level_error_.assign(products_.size() * stride, 0.0f);
    for (std::size_t g = 0; g < products_.size(); ++g) {
        float* row = &level_error_[g * stride];
        for (std::int32_t li : group_leaves_[g]) {
            const Leaf& l = model_.leaves[std::size_t(li)];
            auto it = per_mesh.find(l.mesh);
            if (it == per_mesh.end() || it->second.size() != stride) continue;
            const double s = max_scale(l.transform);
            for (std::size_t k = 0; k < stride; ++k) row[k] = std::max(row[k], float(it->second[k] * s));
        }
        products_[g].level_error = std::span<const float>(row, stride);
    }
}

LodSettings lod_settings(const LodConfig& config) {
    LodSettings s;
    s.min_keep = config.min_keep;
    s.levels = config.levels;
    for (const FocusSpec& f : config.focus) s.focus.push_back(f.name);
    s.need_level_errors = config.keep.find("ScreenError_LoD") != std::string::npos;
    return s;
}

FrameStats standard_lod_frame(const Program& rewritten, const std::vector<Lot>& lots, const DeriveOptions& options,
                              const KeepProgram& keep, const Camera& camera, const LodSettings& settings,
                              Diagnostics& diags, Model* model_out) {
    const auto t0 = std::chrono::steady_clock::now();
    LevelCache unused;  // the scene only decides; nothing is fetched from it
    LodSettings s = settings;
    s.need_level_errors = settings.need_level_errors;
    LodScene scene(derive(rewritten, lots, options, diags), s, unused, diags);
    FrameChoice choice = scene.choose(keep, camera);
    const Model& m = scene.model();
    FrameStats st = choice.stats;
    if (model_out) *model_out = scene.build(choice, diags);  // for writing; not part of the baseline's work
    for (const Leaf& l : m.leaves) {
        if (l.mesh < 0) continue;
        const TriMesh& full = m.meshes[std::size_t(l.mesh)];
        if (l.lod_group < 0) {
            st.triangles += full.triangle_count();
            continue;
        }
        const Leaf::LodKind kind = choice.kind[std::size_t(l.lod_group)];
        const std::int32_t level = choice.level[std::size_t(l.lod_group)];
        std::uint64_t tris = 0;
        if (kind == Leaf::LodKind::Culled) ++st.culled;
        else if (kind == Leaf::LodKind::Impostor) {
            if (l.part != 0) continue;
            ++st.impostor;
            tris = 2;
        } else if (kind == Leaf::LodKind::Full) {
            ++st.full;
            tris = full.triangle_count();
        } else {
            // Every instance reduced from scratch: what LoD costs without the cache.
            ++st.reduced;
            tris = reduce_mesh(full, level_keep(level, settings.levels)).mesh.triangle_count();
        }
        st.triangles += tris;
        st.lod_triangles += tris;
    }
    st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return st;
}

std::shared_ptr<const ReducedMesh> LodScene::reduced(std::int32_t mesh, std::int32_t level, Diagnostics& diags) const {
    const TriMesh& full = model_.meshes[std::size_t(mesh)];
    if (settings_.levels > 0)
        return cache_.get(mesh_hash_[std::size_t(mesh)], full, level, settings_.levels, diags);
    // Continuous keep bypasses the cache (a level per frame would flood it).
    return std::make_shared<const ReducedMesh>(reduce_mesh(full, level_keep(level, 0)));
}

std::int64_t LodScene::level_triangles(std::int32_t mesh, std::int32_t level, Diagnostics& diags) const {
    const std::size_t m = std::size_t(mesh);
    if (settings_.levels <= 0) {
        // Continuous: the simplifier meets its target unless the locked
        // border stops it; count exactly only when building the frame.
        return std::int64_t(std::ceil(double(model_.meshes[m].triangle_count()) * level / kContinuousSteps));
    }
    const std::size_t slot = m * std::size_t(settings_.levels + 1) + std::size_t(level);
    const std::int64_t known = level_tris_[slot].load(std::memory_order_acquire);
    if (known >= 0) return known;
    // The cache builds each level once, so two threads racing here agree.
    const std::int64_t tris = std::int64_t(reduced(mesh, level, diags)->mesh.triangle_count());
    level_tris_[slot].store(tris, std::memory_order_release);
    return tris;
}

const TriMesh& LodScene::impostor_quad(std::int32_t asset) const { return impostor_quads_[std::size_t(asset)]; }

std::string LodScene::impostor_image(std::int32_t asset) const {
    const std::uint64_t hash = model_.asset_hashes[std::size_t(asset)];
    return impostor_file(settings_.impostor_dir, hash);
}

float level_keep(std::int32_t level, int levels) {
    if (levels <= 0) return float(100.0 * level / kContinuousSteps);
    return float(100.0 * level / levels);
}

FrameChoice LodScene::evaluate(const KeepProgram& keep, const Camera& camera, Diagnostics& diags) const {
    const auto t0 = std::chrono::steady_clock::now();
    FrameChoice out = choose(keep, camera);
    FrameStats& st = out.stats;
    st.triangles = static_tris_;
    for (const LodLeaf& l : lod_leaves_) {
        const Leaf::LodKind kind = out.kind[std::size_t(l.group)];
        const std::int32_t level = out.level[std::size_t(l.group)];
        std::uint64_t tris = 0;
        if (kind == Leaf::LodKind::Culled) ++st.culled;
        else if (kind == Leaf::LodKind::Impostor) {
            // One quad per asset instance, carried by its first part.
            if (!l.first_part) continue;
            ++st.impostor;
            tris = 2;
        }
        else if (kind == Leaf::LodKind::Full) { ++st.full; tris = l.full_tris; }
        else { ++st.reduced; tris = std::uint64_t(level_triangles(l.mesh, level, diags)); }
        st.triangles += tris;
        st.lod_triangles += tris;
    }
    st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

FrameChoice LodScene::choose(const KeepProgram& keep, const Camera& camera) const {
    const auto t0 = std::chrono::steady_clock::now();
    FrameChoice out;
    const std::size_t n = products_.size();
    out.keep.resize(n);
    out.kind.resize(n);
    out.level.resize(n);
    const KeepEnv env(&camera, focus_);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t g = r.begin(); g != r.end(); ++g) {
            const double k = keep.eval(products_[g], env);
            out.keep[g] = float(k);
            const LodForm form = lod_form(k, settings_.min_keep, settings_.levels);
            out.kind[g] = form.kind;
            out.level[g] = form.level;
        }
    });
    out.stats.groups = n;
    out.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

Model LodScene::build(const FrameChoice& choice, Diagnostics& diags) const {
    Model out;
    out.names = model_.names;
    out.tag_sets = model_.tag_sets;
    out.meshes = model_.meshes;
    out.mesh_keys = model_.mesh_keys;
    out.mesh_keys.resize(out.meshes.size(), 0);
    out.materials = model_.materials;
    out.assets = model_.assets;
    out.asset_hashes = model_.asset_hashes;
    out.asset_files = model_.asset_files;
    out.lod_groups = model_.lod_groups;
    out.focus_hits = model_.focus_hits;
    out.stats = model_.stats;

    std::map<std::pair<std::int32_t, std::int32_t>, std::int32_t> reduced_mesh;  // (mesh, level) -> out mesh
    std::map<std::int32_t, std::int32_t> quad_mesh;                              // mesh -> out mesh
    std::map<std::int32_t, std::uint32_t> impostor_material;                     // mesh -> material
    out.leaves.reserve(model_.leaves.size());
    for (const Leaf& src : model_.leaves) {
        Leaf l = src;
        if (l.lod_group < 0 || l.mesh < 0) {
            out.leaves.push_back(l);
            continue;
        }
        const std::size_t g = std::size_t(l.lod_group);
        const Leaf::LodKind kind = choice.kind[g];
        const std::int32_t level = choice.level[g];
        l.keep = choice.keep[g];
        if (kind == Leaf::LodKind::Culled) continue;
        if (kind == Leaf::LodKind::Impostor) {
            if (l.part != 0) continue;
            auto [qi, fresh] = quad_mesh.emplace(l.asset, std::int32_t(out.meshes.size()));
            if (fresh) {
                out.meshes.push_back(impostor_quad(l.asset));
                out.mesh_keys.push_back(0);
            }
            auto [mi, mfresh] = impostor_material.emplace(l.asset, std::uint32_t(out.materials.size()));
            if (mfresh) {
                Material m;
                m.name = "impostor " + std::filesystem::path(model_.assets[std::size_t(l.asset)]).filename().string();
                // No impostor folder: no image (never a name in the working folder).
                if (!settings_.impostor_dir.empty()) m.texture = impostor_image(l.asset);
                if (!m.texture.empty() && std::filesystem::exists(m.texture)) m.texture_file = m.texture;
                m.alpha_mask = true;
                out.materials.push_back(m);
            }
            l.mesh = qi->second;
            l.material = mi->second;
            l.level = -1;
            l.lod_kind = Leaf::LodKind::Impostor;
            l.part = 0;
            l.parts = 1;
        } else if (kind == Leaf::LodKind::Full) {
            l.level = settings_.levels > 0 ? level : 100;
            l.lod_kind = Leaf::LodKind::Full;
        } else {
            auto [ri, fresh] = reduced_mesh.emplace(std::make_pair(l.mesh, level), std::int32_t(out.meshes.size()));
            if (fresh) {
                out.meshes.push_back(reduced(l.mesh, level, diags)->mesh);
                out.mesh_keys.push_back(0);
            }
            l.mesh = ri->second;
            l.level = level;
            l.lod_kind = Leaf::LodKind::Reduced;
        }
        out.leaves.push_back(l);
    }
    return out;
}

}  // namespace proclod
