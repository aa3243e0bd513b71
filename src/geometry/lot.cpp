#include "proclod/lot.hpp"

#include <sstream>

namespace proclod {

Lot rectangle_lot(double width, double depth) {
    Lot lot;
    lot.polygon.outer = {vec3(0.0, 0.0, 0.0), vec3(width, 0.0, 0.0), vec3(width, 0.0, -depth), vec3(0.0, 0.0, -depth)};
    std::ostringstream name;
    name << "lot " << width << "x" << depth;
    lot.name = name.str();
    lot.street_edges = {0};
    return lot;
}

}  // namespace proclod
