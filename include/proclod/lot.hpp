// A lot: the initial shape a derivation starts from.
#pragma once

#include "proclod/geometry.hpp"

#include <map>
#include <string>
#include <vector>

namespace proclod {

/// A lot: a planar polygon (outer loop CCW seen from above, +y) with optional
/// holes, plus per-lot attribute overrides and start rule.
struct Lot {
    Face polygon;
    std::map<std::string, std::string> attributes;  ///< name -> value text (as given to --attr)
    std::string start_rule;                          ///< empty = default start rule
    std::string name;                                ///< for diagnostics, e.g. "lots.geojson:feature 3"
    /// The outer edges that face a street (edge i runs from outer[i] to
    /// outer[i + 1]), ascending: what CGA's street.* selectors select by.
    /// Empty: unknown (street.* selectors then act as object.*). Read from a
    /// GeoJSON lot's "streetEdges" or "streetWidth" property, else found
    /// from the file's street centre lines (assign_street_edges, lot_map.hpp);
    /// a W x D rectangle's is {0}. A "streetWidth" attribute holding numbers
    /// (one street width per edge, as CityEngine's) takes precedence.
    std::vector<int> street_edges;
};

/// A W x D rectangle in the xz-plane, first edge from the origin along +x,
/// the lot lying on the -z side so that its normal points up. Its first edge
/// is its street front (street_edges = {0}), as CityEngine takes the first
/// edge of a lot made from a block.
Lot rectangle_lot(double width, double depth);

}  // namespace proclod
