// Derivation of a resolved program (the public entry point, derive(Rules),
// is in proclod/derive.hpp).
#pragma once

#include "proclod/derive.hpp"
#include "resolve/program.hpp"

#include <vector>

namespace proclod {

/// Derives every lot with the program. Results do not depend on the thread
/// count: each lot derives independently from a seed made of (seed, lot index)
/// and lots are merged in order. Problems are reported to `diags` (an error
/// in one lot does not stop the others); what was derived is returned.
Model derive(const Program& program, const std::vector<Lot>& lots, const DeriveOptions& options,
             Diagnostics& diags);

}  // namespace proclod
