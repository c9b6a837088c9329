#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "semloc/synth/scene.h"
#include "semloc/synth/synth_options.h"
#include "semloc/synth/texture_gen.h"
#include "semloc/synth/trajectories.h"

namespace semloc {

// How often rack-front regions change in a session of one change level (probabilities per
// region or per panel). The defaults of each level are `forLevel(level)`.
struct RackChangeOptions {
  double cell = 0;           // a drawer / sub-panel cell re-drawn or swapped
  double swap_share = 0.4;   // of changed cells: a drawer from another rack instead of new content
  double label_removed = 0;  // an existing label taken off
  double cable = 0;          // the panel's cable run re-routed
  double label_added = 0;    // per panel, each of up to 3 new labels
  double tape_added = 0;     // per panel: a strip of tape
  double paper_added = 0;    // per panel: a sheet of paper (procedure, checklist)
  double strapped = 0;       // per panel near the view: a stowage bundle strapped on
  double radius_m = 3.5;     // panels whose centre is this close to the sequence's camera

  static RackChangeOptions forLevel(ChangeLevel level);
  void Check() const;  // throws OptionError
  nlohmann::json toJson() const;
};

// One changed rack-front region of a session. Apart from `strapped` (a stowage object added on
// the rack), it is a flush `rack_change` object carrying the region's new texels.
struct RegionChange {
  int id = 0;  // object id of the overlay (or of the strapped stowage)
  int wall = 0, panel = 0;
  std::string wall_name;
  int region = -1;          // index in the panel's regions; -1 = a new item
  std::string region_kind;  // drawer sub_panel label cable_run, or "new"
  std::string change;  // redrawn drawer_swapped label_removed cable_rerouted label_added tape_added
                       // paper_added strapped
  Eigen::Vector4d rect_m = Eigen::Vector4d::Zero();  // u0 v0 u1 v1 on the wall (metres)

  nlohmann::json toJson() const;
};

// Changes the rack fronts near the camera path of a session: adds the overlay (and strapped
// stowage) objects to `state` and their textures to `world`, returns what changed. Overlays never
// overlap one another; everything outside them renders exactly as in year 0.
std::vector<RegionChange> applyRackChanges(SynthWorld& world, const TextureFactory& textures,
                                           const SequencePath& path, const RackChangeOptions& opt,
                                           SceneState& state, SynthRng& rng);

}  // namespace semloc
