// The files a run writes, for every command: declared before any work,
// checked against each other and against every file the run reads (by file
// identity, not spelling), staged while the run goes, and renamed into place
// together only when the whole run succeeded.
//
//   RunFiles files;
//   files.input("the rule file", rules);
//   files.output("-o", out, RunFiles::kModel);
//   files.output("--stats", stats);
//   if (int rc = files.check()) return rc;     // 1 unwritable, 2 a clash
//   ... work; files.check_read(...) for imports and assets found on the way ...
//   files.stage_model(model, out, diags, gltf); files.stage_json(...);
//   if (diags.has_errors() || !files.commit(diags)) return nothing_written(diags);
#pragma once

#include "core/files.hpp"
#include "proclod/diagnostics.hpp"
#include "proclod/io.hpp"
#include "proclod/model.hpp"
#include "interp/derive.hpp"
#include "resolve/program.hpp"
#include "lod/lod_pipeline.hpp"

#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace proclod::cli {

class RunFiles {
public:
    /// kSideFile: written with another output, in a folder made if missing
    /// (the imports beside --rewritten): its folder is not checked.
    enum Kind { kFile, kModel, kSideFile };

    /// A file the run reads: no output may be it. `what` names it in
    /// messages ("the rule file RULES.cga", "--config"). Empty paths are ignored.
    void input(const std::string& what, const std::string& path);
    /// A file the run writes, named in messages by `option` ("-o"). A model
    /// (kModel) must have a known format, and the files written beside it
    /// (an OBJ's MTL) are outputs too. Empty paths are ignored.
    void output(const std::string& option, const std::string& path, Kind kind = kFile);

    /// Checks the outputs declared since the last check: each must be
    /// writable (its folder exists and is writable, it is no folder, its
    /// name fits) and none may be an input or another output. Prints a
    /// `proclod: error:` line naming both options or files. Returns 0, 1
    /// for an unwritable output, 2 for a clash (usage). Sweeps the stale
    /// temporary files of killed runs from the outputs' folders.
    int check();
    /// Inputs found while working (the imported rule files, the assets the
    /// derivation inserted): declared as inputs, and check()ed against
    /// every output. Returns 0 or 2.
    int check_read(const std::string& what, const std::vector<std::string>& paths);

    /// Stages a model (glTF or OBJ with its MTL); false (reported) when it
    /// cannot be written whole.
    bool stage_model(const Model& model, const std::string& path, Diagnostics& diags, const GltfOptions& gltf = {});
    /// Stages bytes (creating the missing folders of `path` first).
    bool stage_bytes(const std::string& path, std::string_view bytes, Diagnostics& diags);
    /// Stages a JSON document (2-space indent); refused when it holds a
    /// non-finite number (JSON would read null).
    bool stage_json(const std::string& path, const nlohmann::ordered_json& json, Diagnostics& diags);

    /// Renames every staged file into place, all or none (StagedFiles), and
    /// prints "wrote PATH" for each model and PNG staged with `announce`.
    /// Nothing is committed when `diags` has errors. False (reported) on failure.
    bool commit(Diagnostics& diags);
    /// The paths that stage_* announce as written.
    void announce(const std::string& path) { announce_.push_back(path); }

private:
    struct Named {
        std::string name;  ///< the option or the input's description
        std::string path;
        Kind kind = kFile;
        bool is_output = false;
        bool side = false;  ///< a file written beside a model (an OBJ's MTL)
    };
    /// Prints that `out` is `other` (an input or another output); returns 2.
    static int clash(const Named& out, const Named& other);
    /// The identity (file_identity) of every input and output checked so far.
    std::map<std::string, Named> seen_;
    std::vector<Named> inputs_, outputs_;
    std::size_t checked_inputs_ = 0, checked_outputs_ = 0;
    StagedFiles staged_;
    std::vector<std::string> announce_;
};

/// "the rule file 'r.cga'", as RunFiles messages name inputs.
std::string file_label(const std::string& what, const std::string& path);

struct LotOptions;
/// Declares the rule file (or model) `main` as `what`, and the lot options'
/// files (--lots, --lot-map), as inputs.
void declare_inputs(RunFiles& files, const std::string& what, const std::string& main, const LotOptions& lots);
/// Declares the files of --rewritten `out_main` (the rewritten imports
/// beside it) as outputs, checks them and stages them all. Returns 0, or
/// the exit code (1 when the set cannot be written, 2 for a clash).
int stage_rewritten(const LodPipeline& lp, const std::string& out_main, RunFiles& files, Diagnostics& diags);

/// The files of a program: the main rule file and every import.
std::vector<std::string> program_files(const Program& program);
/// The files a model's inserts were read from (Model::asset_files: asset
/// files, material libraries, external buffers and images) and the texture
/// images its writers embed.
std::vector<std::string> asset_files(const Model& model);

}  // namespace proclod::cli
