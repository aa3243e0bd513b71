// Derivation: running rules on lots to get a Model (every leaf product with
// its geometry, material, rule and tags).
#pragma once

#include "proclod/diagnostics.hpp"
#include "proclod/limits.hpp"
#include "proclod/lot.hpp"
#include "proclod/model.hpp"
#include "proclod/rules.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace proclod {

struct DeriveOptions {
    std::string start_rule;                     ///< empty: @StartRule, else Lot, else the first rule
    std::uint64_t seed = 0;                     ///< seeds rand() and stochastic rules
    Limits limits;                              ///< every bound of the run (limits.hpp)
    std::map<std::string, std::string> attrs;   ///< --attr name=value overrides
    std::string asset_root;                     ///< empty: the main rule file's directory
    /// Folders assets may be read from besides the rule file's folder and
    /// asset_root (which are always allowed).
    std::vector<std::string> allowed_roots;
    int threads = 0;                            ///< 0: all cores; lots derive in parallel
};

/// Derives every lot with `rules`. Results do not depend on the thread count:
/// each lot derives independently from a seed made of (seed, lot index) and
/// lots are merged in order. Problems are reported to `diags` with their
/// file:line:col (an error in one lot does not stop the others); what was
/// derived is returned. Thread safe: several derivations may share `rules`.
/// @pre rules.valid() (in release builds, invalid rules derive nothing and
/// say so in `diags`)
Model derive(const Rules& rules, const std::vector<Lot>& lots, const DeriveOptions& options, Diagnostics& diags);

}  // namespace proclod
