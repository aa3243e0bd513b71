// Stats JSON: what a derivation produced, for people and for scripts that
// track model size across LoD settings. Keys keep a fixed, documented order.
#include "proclod/io.hpp"
#include "core/files.hpp"
#include "io/stage.hpp"

#include <nlohmann/json.hpp>

#include <charconv>
#include <iostream>
#include <new>

namespace proclod {

namespace {

using ordered_json = nlohmann::ordered_json;

// asset path -> number of leaves that insert it, sorted by path.
ordered_json insert_counts(const Model& model) {
    std::vector<std::uint64_t> per_asset(model.assets.size(), 0);
    for (const Leaf& leaf : model.leaves)
        if (leaf.asset >= 0 && leaf.part == 0 && static_cast<std::size_t>(leaf.asset) < per_asset.size())
            ++per_asset[static_cast<std::size_t>(leaf.asset)];
    // Two asset entries may spell the same path; a map merges them.
    std::map<std::string, std::uint64_t> by_path;
    for (std::size_t i = 0; i < per_asset.size(); ++i)
        if (per_asset[i] > 0) by_path[model.assets[i]] += per_asset[i];
    ordered_json out = ordered_json::object();
    for (const auto& [path, count] : by_path) out[path] = count;
    return out;
}

// tag name -> number of leaves carrying it. Leaves are counted per tag set
// first: a city has ~1M leaves but only a few hundred distinct tag sets.
ordered_json tag_counts(const Model& model) {
    std::vector<std::uint64_t> per_set(model.tag_sets.size(), 0);
    for (const Leaf& leaf : model.leaves)
        if (leaf.tags < per_set.size()) ++per_set[leaf.tags];
    std::map<std::string, std::uint64_t> by_name;
    for (std::size_t s = 0; s < per_set.size(); ++s) {
        if (per_set[s] == 0) continue;
        for (std::uint32_t tag : model.tag_sets[s])
            if (tag < model.names.size()) by_name[model.names[tag]] += per_set[s];
    }
    ordered_json out = ordered_json::object();
    for (const auto& [name, count] : by_name) out[name] = count;
    return out;
}

// LoD level -> number of leaves (only leaves the LoD stage has seen).
ordered_json level_counts(const Model& model) {
    std::map<std::int32_t, std::uint64_t> by_level;
    for (const Leaf& leaf : model.leaves)
        if (leaf.level >= 0) ++by_level[leaf.level];
    ordered_json out = ordered_json::object();
    for (const auto& [level, count] : by_level) out[std::to_string(level)] = count;
    return out;
}

// Vertices are single precision: print the box at that precision, so that
// 0.7f reads "0.7", not "0.699999988079071".
double at_float_precision(double v) {
    char text[32];
    const auto end = std::to_chars(text, text + sizeof text, static_cast<float>(v)).ptr;
    double out = 0.0;
    std::from_chars(text, end, out);
    return out;
}

ordered_json bbox_json(const Box3& box) {
    const vec3 lo = box.empty() ? vec3(0.0) : box.min;
    const vec3 hi = box.empty() ? vec3(0.0) : box.max;
    const auto xyz = [](const vec3& p) {
        return ordered_json::array({at_float_precision(p.x), at_float_precision(p.y), at_float_precision(p.z)});
    };
    return {{"min", xyz(lo)}, {"max", xyz(hi)}};
}

// report(key, value) by key: n, sum, avg, min and max of the numeric values
// (avg, min and max are null when there are none), and, when the key had
// string values, how often each text was reported.
ordered_json reports_json(const Model& model) {
    ordered_json out = ordered_json::object();
    for (const auto& [key, r] : model.stats.reports) {
        ordered_json e;
        e["n"] = r.n;
        e["sum"] = r.sum;
        if (r.n) {
            e["avg"] = r.sum / double(r.n);
            e["min"] = r.min;
            e["max"] = r.max;
        } else {
            e["avg"] = nullptr;
            e["min"] = nullptr;
            e["max"] = nullptr;
        }
        if (!r.strings.empty()) {
            ordered_json texts = ordered_json::object();
            for (const auto& [text, count] : r.strings) texts[text] = count;
            e["strings"] = texts;
        }
        out[key] = e;
    }
    return out;
}

}  // namespace

std::string stats_json(const Model& model, const Diagnostics& diags) {
    ordered_json j;
    j["triangles"] = model.triangle_count();
    j["faces"] = model.face_count();
    j["vertices"] = model.vertex_count();
    j["shapes"] = model.stats.shapes;
    j["leaves"] = model.leaves.size();
    j["inserts"] = insert_counts(model);
    j["tags"] = tag_counts(model);
    j["levels"] = level_counts(model);
    j["bbox"] = bbox_json(model.bounds());
    j["reports"] = reports_json(model);
    ordered_json prints = ordered_json::array();
    for (const PrintRecord& p : model.stats.prints) prints.push_back(p.text);
    j["prints"] = prints;
    j["warnings"] = diags.warning_count();
    j["errors"] = diags.error_count();
    j["seconds"] = model.stats.seconds;
    // `replace`: names from a Latin-1 rule file must not make dump() throw.
    return j.dump(2, ' ', false, ordered_json::error_handler_t::replace) + "\n";
}

bool write_stats(const Model& model, const Diagnostics& diags, const std::string& path) {
    // `diags` is const here, so a failed write cannot be reported into it:
    // it is collected locally and printed to stderr, so the reason is not lost.
    Diagnostics local;
    bool ok = false;
    try {
        // A bounding box of infinities would read null: refused instead.
        ok = check_model_numbers(model, path, local) && write_file_atomic(path, stats_json(model, diags), local);
    } catch (const std::bad_alloc&) {
        local.error({}, "cannot write '" + path + "': out of memory");
    }
    local.print(std::cerr);
    return ok;
}

}  // namespace proclod
