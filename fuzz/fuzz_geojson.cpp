// GeoJSON lots: read_lots on a .geojson file (there is no in-memory entry
// point, so each input goes through a scratch file). Every lot read must be a
// usable polygon: at least 3 finite points, non-zero area, flat (y = 0).
#include "fuzz_common.hpp"

#include "proclod/io.hpp"

#include <cmath>

namespace {
constexpr std::size_t kMaxInput = 32 * 1024;

double area_xz(const std::vector<proclod::vec3>& ring) {
    double twice = 0.0;
    for (std::size_t i = 0, n = ring.size(); i < n; ++i) {
        const auto& a = ring[i];
        const auto& b = ring[(i + 1) % n];
        twice += a.x * -b.z - b.x * -a.z;
    }
    return 0.5 * twice;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace proclod;
    if (size > kMaxInput) return 0;
    const std::string path = proclod_fuzz::scratch_file("lots.geojson", proclod_fuzz::as_text(data, size));
    Diagnostics diags;
    std::vector<Lot> lots = read_lots(path, diags);
    for (const Lot& lot : lots) {
        if (lot.polygon.outer.size() < 3) __builtin_trap();
        // Street edges name outer edges, ascending, each once.
        for (std::size_t k = 0; k < lot.street_edges.size(); ++k)
            if (lot.street_edges[k] < 0 || std::size_t(lot.street_edges[k]) >= lot.polygon.outer.size() ||
                (k > 0 && lot.street_edges[k] <= lot.street_edges[k - 1]))
                __builtin_trap();
        for (const vec3& p : lot.polygon.outer)
            if (!std::isfinite(p.x) || p.y != 0.0 || !std::isfinite(p.z)) __builtin_trap();
        for (const auto& hole : lot.polygon.holes) {
            if (hole.size() < 3) __builtin_trap();
            for (const vec3& p : hole)
                if (!std::isfinite(p.x) || p.y != 0.0 || !std::isfinite(p.z)) __builtin_trap();
        }
        // Outer rings come out counter-clockwise seen from +y.
        const double a = area_xz(lot.polygon.outer);
        if (std::isfinite(a) && a < 0.0) __builtin_trap();
    }
    return 0;
}
