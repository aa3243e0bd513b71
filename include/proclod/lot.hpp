// A lot: the initial shape a derivation starts from.
#pragma once

#include "proclod/geometry.hpp"

#include <map>
#include <string>

namespace proclod {

/// A lot: a planar polygon (outer loop CCW seen from above, +y) with optional
/// holes, plus per-lot attribute overrides and start rule.
struct Lot {
    Face polygon;
    std::map<std::string, std::string> attributes;  ///< name -> value text (as given to --attr)
    std::string start_rule;                          ///< empty = default start rule
    std::string name;                                ///< for diagnostics, e.g. "lots.geojson:feature 3"
};

/// A W x D rectangle in the xz-plane, first edge from the origin along +x,
/// the lot lying on the -z side so that its normal points up.
Lot rectangle_lot(double width, double depth);

}  // namespace proclod
