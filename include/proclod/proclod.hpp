// proclod: procedural architecture with automatic, customizable level of
// detail. The whole public API; each header can also be included alone:
//
//   rules.hpp    load CGA rule files (Rules)
//   derive.hpp   derive rules on lots into a Model (DeriveOptions, Limits)
//   lod.hpp      the LoD runtime: rules + lots + configuration -> per-frame draw lists
//   io.hpp       lots in (GeoJSON, OBJ), models out (glTF, OBJ), stats; lot_map.hpp
//   render.hpp   offscreen rendering, impostor baking; image_metrics.hpp
//
// Errors in the input are never exceptions or aborts: every entry point that
// reads user input reports to a Diagnostics (file:line:col) and says by its
// result whether it succeeded. Preconditions (@pre) are programming errors,
// checked by assertions in debug builds.
#pragma once

#include "proclod/version.hpp"

#include "proclod/camera.hpp"
#include "proclod/derive.hpp"
#include "proclod/diagnostics.hpp"
#include "proclod/geometry.hpp"
#include "proclod/image.hpp"
#include "proclod/image_metrics.hpp"
#include "proclod/io.hpp"
#include "proclod/limits.hpp"
#include "proclod/lod.hpp"
#include "proclod/lot.hpp"
#include "proclod/lot_map.hpp"
#include "proclod/model.hpp"
#include "proclod/render.hpp"
#include "proclod/rules.hpp"
