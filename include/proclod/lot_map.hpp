// Mapping a lot file's properties onto a grammar's start rules and attributes.
//
// read_lots keeps every GeoJSON property as an attribute under its own name,
// which is right for files written for the rules (gen_city writes
// "apt.floors") but not for footprints from elsewhere: an OpenStreetMap export
// says building = "apartments", building:levels = 5, height = "17 m". A lot
// map, a small TOML file beside the rules, says what those mean for them:
//
//   [start_rule]
//   property = "building"              # the property that picks the start rule
//   default = ""                       # for other values ("": leave it unset)
//   [start_rule.values]
//   apartments = "Apartment"
//   house = "RowHouse"
//
//   [[attribute]]                      # entries run in order; the first that
//   rule = "Apartment"                 # sets an attribute wins, and an attribute
//   name = "apt.floors"                # the file sets itself is never replaced
//   from = "building:levels"
//   round = true                       # number: offset + scale * value, rounded,
//   min = 2                            # then clamped to [min, max]
//   max = 10
//
//   [[attribute]]
//   name = "shop.roof_type"
//   from = "roof:shape"
//   values = { hipped = "hip", flat = "flat" }   # text: mapped (unlisted: skipped)
//
//   [[attribute]]
//   name = "apt.wall_color"
//   from = "building:colour"
//   color = true                       # "#rrggbb", "#rgb" or a colour name -> "#rrggbb"
//
//   [footprint]
//   first_edge = "street"              # which outer edge comes first: "as_given",
//                                      # "longest", or "street" (see below)
//
// The city grammars take a lot's first edge for its street front; a real
// footprint's first vertex is arbitrary. first_edge = "street" rotates each
// outer ring so that it starts with the edge (of 1 m or more) whose outward
// normal, cast from its midpoint, meets a street centre line
// (LotSource::streets: the file's highway=* lines) soonest, within 60 m and
// before it crosses the footprint itself; a lot with no such edge keeps its
// first edge. "longest" takes the longest edge. A lot's street edges
// (Lot::street_edges) are renumbered with its ring.
//
// Numbers are read from the property's text like OSM writes them: "17",
// "17.5", "17 m", "56 ft", "3;4" (the first value); a text that is no number is
// warned about and skipped, and so is a colour that is neither hex nor one of
// the common names OSM uses (white, grey, red, brown, beige, ...). An
// attribute entry is a number when it has scale, offset, round, min or max, a
// colour with color = true, text otherwise (copied unless `values` is given).
//
// The functions keep no state: any number may run at once on different data.
#pragma once

#include "proclod/diagnostics.hpp"
#include "proclod/io.hpp"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace proclod {

struct LotMapAttribute {
    std::string rule;  ///< start rule the entry applies to; empty: every lot
    std::string name;  ///< attribute to set, e.g. "apt.floors"
    std::string from;  ///< property to read, e.g. "building:levels"
    bool number = false;
    double scale = 1.0, offset = 0.0;
    bool round = false;
    std::optional<double> min, max;
    bool color = false;  ///< text read as a colour, written "#rrggbb" (parse_color)
    std::map<std::string, std::string> values;  ///< text: property value -> attribute text (empty: copy)
};

struct LotMap {
    std::string start_property;                        ///< empty: no start rule mapping
    std::map<std::string, std::string> start_values;  ///< property value -> start rule
    std::string start_default;                         ///< start rule for unlisted values; empty: unset
    std::vector<LotMapAttribute> attributes;
    /// Which outer edge a lot's ring starts with (see above).
    enum class FirstEdge { AsGiven, Longest, Street };
    FirstEdge first_edge = FirstEdge::AsGiven;
};

/// Street fronts are looked for this far from a footprint, in metres.
inline constexpr double kStreetFrontReach = 60.0;

/// Reads and checks a lot map; problems go to `diags` (file:line:col).
/// Returns false when the file is unreadable or has errors.
bool load_lot_map(const std::string& path, LotMap& out, Diagnostics& diags, const Limits& limits = {});

/// Applies `map` to each lot: start rule (when the lot has none), attributes
/// (when the lot has none of that name), first edge (street fronts from
/// `streets`, world coordinates; without streets "street" keeps the edge as
/// given). Values that cannot be read are warned about, naming the lot.
void apply_lot_map(const LotMap& map, std::vector<Lot>& lots, Diagnostics& diags,
                   const std::vector<std::vector<vec3>>& streets = {});

/// The index of the outer edge of `lot` that faces a street soonest (as for
/// first_edge = "street"), or -1 when none does within `reach` metres.
int street_front_edge(const Face& lot, const std::vector<std::vector<vec3>>& streets,
                      double reach = kStreetFrontReach);

/// Street edges are found this far from a footprint (edge to centre line), in metres.
inline constexpr double kStreetEdgeReach = 25.0;

/// Gives each lot that has none (Lot::street_edges empty) the outer edges
/// that face a street centre line of `streets` (world coordinates): an edge
/// of 1 m or more faces a street when the ray cast from its midpoint along
/// its outward normal meets a centre-line segment within `reach` metres,
/// that segment runs along the edge (within 30 degrees of parallel), and the
/// ray crosses neither the lot itself nor another lot before it. Several
/// edges of a lot may face streets (a corner lot, a curved street).
void assign_street_edges(std::vector<Lot>& lots, const std::vector<std::vector<vec3>>& streets,
                         double reach = kStreetEdgeReach);

/// "#rrggbb" of "#RRGGBB", "#rgb" or a common colour name (case and
/// spaces ignored: "Light Grey"); nullopt for anything else.
std::optional<std::string> parse_color(const std::string& text);

/// Reads OSM-style numbers: "17", "17.5 m", "17m", "56 ft", "56'", "3;4"
/// (first value), " 5 ". Feet become metres. nullopt for anything else.
std::optional<double> parse_osm_number(const std::string& text);

}  // namespace proclod
