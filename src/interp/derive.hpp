// Derivation: running a resolved rule program on lots to get a Model.
#pragma once

#include "proclod/diagnostics.hpp"
#include "proclod/lot.hpp"
#include "proclod/model.hpp"
#include "resolve/program.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace proclod {

struct DeriveOptions {
    std::string start_rule;                     ///< empty: @StartRule, else Lot, else the first rule
    std::uint64_t seed = 0;                     ///< seeds rand() and stochastic rules
    int max_depth = 200;                        ///< nested rule applications per branch
    std::uint64_t max_shapes = 20'000'000;      ///< shapes per run
    std::uint64_t max_triangles = 1'000'000'000; ///< triangles of the leaves per run (inserted assets included)
    /// Vertices of one shape's geometry (extrude of a solid multiplies them:
    /// `A --> extrude(2) A` grows without bound in few shapes).
    std::uint64_t max_shape_vertices = std::uint64_t(1) << 22;
    /// Expression evaluation steps per lot (each evaluated expression node is
    /// one step): stops runaway recursive functions.
    std::uint64_t max_eval_steps = 1'000'000'000;
    std::uint64_t max_string_length = std::uint64_t(1) << 24;  ///< bytes of a string value
    std::uint64_t max_array_size = std::uint64_t(1) << 24;     ///< elements of an array value
    std::uint64_t max_asset_bytes = std::uint64_t(1) << 28;    ///< size of an asset file (256 MiB)
    std::uint64_t max_asset_vertices = std::uint64_t(1) << 24; ///< vertices of an asset
    std::map<std::string, std::string> attrs;   ///< --attr name=value overrides
    std::string asset_root;                     ///< empty: the main rule file's directory
    /// Folders assets may be read from besides the rule file's folder and
    /// asset_root (which are always allowed).
    std::vector<std::string> allowed_roots;
    int threads = 0;                            ///< 0: all cores; lots derive in parallel
};

/// Derives every lot with the program. Results do not depend on the thread
/// count: each lot derives independently from a seed made of (seed, lot index)
/// and lots are merged in order. Problems are reported to `diags` (an error
/// in one lot does not stop the others); what was derived is returned.
Model derive(const Program& program, const std::vector<Lot>& lots, const DeriveOptions& options,
             Diagnostics& diags);

}  // namespace proclod
