#pragma once
// Reads the components' option structs from a Config, section by section, and checks them.
// Range errors name the full key path ("overlap.near must be > 0 (got -1)").

#include "app/config.h"
#include "data/dataset.h"
#include "data/pair_mining.h"
#include "geometry/frustum.h"
#include "util/error.h"

namespace rpr {

// dataset.format, root, name, train_file, test_file, image_root, max_abs_translation,
// rotation_tolerance, camera.{fx, fy, cx, cy, width, height}.
DatasetOptions read_dataset_options(Config& config);

// overlap.{near, far, grid_u, grid_v, grid_depth, max_rotation_deg, symmetric}; defaults are
// OverlapOptions::outdoor() for Cambridge, OverlapOptions::indoor() otherwise.
OverlapOptions read_overlap_options(Config& config, DatasetFormat format);

// pairs.{min_score, max_score} plus the overlap section and the top-level threads key.
PairMiningOptions read_pair_mining_options(Config& config, DatasetFormat format);

// Runs `check` and rethrows its ConfigError with "<section>." prefixed to the message.
template <typename Check>
void check_section(const std::string& section, Check&& check) {
  try {
    check();
  } catch (const ConfigError& e) {
    throw ConfigError(section + "." + e.what());
  }
}

}  // namespace rpr
