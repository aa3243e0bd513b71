#include "outputs.hpp"

#include "cli.hpp"
#include "core/paths.hpp"
#include "io/stage.hpp"

#include <cctype>
#include <cmath>
#include <fstream>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <set>

namespace proclod::cli {

namespace {

namespace fs = std::filesystem;

// Whether a JSON document holds a NaN or an infinity (dump() would write
// null). Iterative: documents can be deep.
bool has_nonfinite(const nlohmann::ordered_json& root) {
    std::vector<const nlohmann::ordered_json*> todo{&root};
    while (!todo.empty()) {
        const nlohmann::ordered_json* j = todo.back();
        todo.pop_back();
        if (j->is_number_float() && !std::isfinite(j->get<double>())) return true;
        if (j->is_structured())
            for (const auto& item : *j) todo.push_back(&item);
    }
    return false;
}

std::string folder_of(const std::string& path) {
    const fs::path p(path);
    return p.has_parent_path() ? p.parent_path().string() : std::string(".");
}

}  // namespace

std::string file_label(const std::string& what, const std::string& path) { return what + " '" + path + "'"; }

void declare_inputs(RunFiles& files, const std::string& what, const std::string& main, const LotOptions& lots) {
    files.input(what, main);
    files.input("--lots", lots.lots_file);
    files.input("--lot-map", lots.lot_map);
}

int stage_rewritten(const LodPipeline& lp, const std::string& out_main, RunFiles& files, Diagnostics& diags) {
    if (out_main.empty()) return 0;
    std::vector<std::pair<std::string, std::string>> set;
    if (!rewritten_rule_files(lp, out_main, set, diags)) return 1;
    for (std::size_t i = 1; i < set.size(); ++i)
        files.output("the rewritten import beside --rewritten '" + out_main + "'", set[i].first, RunFiles::kSideFile);
    if (int rc = files.check()) return rc;
    for (const auto& [target, text] : set)
        if (!files.stage_bytes(target, text, diags)) return 1;
    return 0;
}

std::vector<std::string> program_files(const Program& program) {
    std::vector<std::string> out;
    for (const auto& f : program.files)
        if (f) out.push_back(f->path);
    return out;
}

std::vector<std::string> asset_files(const Model& model) {
    // What the derivation read for the assets, and the images the writers
    // read to embed textures.
    std::vector<std::string> out = model.asset_files;
    for (const Material& m : model.materials)
        for (const std::string* f : {&m.texture_file, &m.normal_file, &m.emissive_file, &m.occlusion_file,
                                     &m.metallic_file, &m.roughness_file})
            if (!f->empty()) out.push_back(*f);
    return out;
}

void RunFiles::input(const std::string& what, const std::string& path) {
    if (!path.empty()) inputs_.push_back({what, path, kFile, false, false});
}

void RunFiles::output(const std::string& option, const std::string& path, Kind kind) {
    if (path.empty()) return;
    outputs_.push_back({option, path, kind, true, kind == kSideFile});
    if (kind == kModel)
        for (const std::string& side : model_side_files(path))
            outputs_.push_back({option + "'s MTL", side, kFile, true, true});
}

int RunFiles::clash(const Named& out, const Named& other) {
    if (other.is_output)
        std::cerr << "proclod: error: " << out.name << " '" << out.path << "' and " << other.name << " '" << other.path
                  << "' are the same file; give each output a file of its own\n";
    else
        std::cerr << "proclod: error: " << out.name << " '" << out.path << "' is " << file_label(other.name, other.path)
                  << ", which the run reads; write the output to another file\n";
    return 2;
}

int RunFiles::check() {
    for (; checked_inputs_ < inputs_.size(); ++checked_inputs_) {
        const Named& in = inputs_[checked_inputs_];
        const auto [at, fresh] = seen_.try_emplace(file_identity(in.path), in);
        if (!fresh && at->second.is_output) return clash(at->second, in);
    }
    std::set<std::string> swept;
    for (; checked_outputs_ < outputs_.size(); ++checked_outputs_) {
        const Named& out = outputs_[checked_outputs_];
        // An MTL is checked as part of its model: the model's check says it.
        if (!out.side && !output_writable(out.name, out.path, out.kind == kModel)) return 1;
        if (fs::path(out.path).filename().string().size() > 255) {
            std::cerr << "proclod: error: " << out.name << ": cannot write '" << out.path
                      << "': the file name is longer than 255 bytes\n";
            return 1;
        }
        const auto [at, fresh] = seen_.try_emplace(file_identity(out.path), out);
        if (!fresh) return clash(out, at->second);
        const std::string dir = folder_of(out.path);
        if (swept.insert(dir).second) remove_stale_temp_files(dir);
    }
    return 0;
}

int RunFiles::check_read(const std::string& what, const std::vector<std::string>& paths) {
    for (const std::string& p : paths) input(what, p);
    return check();
}

bool RunFiles::stage_model(const Model& model, const std::string& path, Diagnostics& diags, const GltfOptions& gltf) {
    if (!proclod::stage_model(model, path, staged_, diags, gltf)) return false;
    announce(path);
    return true;
}

bool RunFiles::stage_bytes(const std::string& path, std::string_view bytes, Diagnostics& diags) {
    const fs::path dir = fs::path(path).parent_path();
    std::error_code ec;
    if (!dir.empty() && !fs::exists(dir, ec)) fs::create_directories(dir, ec);
    return staged_.add(path, {bytes}, diags);
}

bool RunFiles::stage_json(const std::string& path, const nlohmann::ordered_json& json, Diagnostics& diags) {
    if (has_nonfinite(json)) {
        diags.error({}, "cannot write '" + path + "': a figure is infinite or NaN; nothing written");
        return false;
    }
    return stage_bytes(path, json.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n", diags);
}

bool RunFiles::commit(Diagnostics& diags) {
    if (diags.has_errors()) {
        staged_.discard();
        return false;
    }
    if (!staged_.commit(diags)) return false;
    for (const std::string& p : announce_) std::printf("wrote %s\n", p.c_str());
    announce_.clear();
    return true;
}

}  // namespace proclod::cli
