#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "semloc/synth/rack_changes.h"
#include "semloc/synth/renderer.h"
#include "semloc/synth/scene.h"
#include "semloc/synth/synth_options.h"
#include "semloc/synth/trajectories.h"

namespace semloc {

// One object-level difference of a session from year 0.
struct ObjectChange {
  int id = 0;
  std::string name, kind;
  int class_id = -1;
  std::string change;                   // moved | removed | added | flipped
  std::optional<Rigid3> before, after;  // world_from_object in year 0 / in this session
};

// A recording session: the scene state, its lighting and what changed since year 0.
struct Session {
  std::string name;  // sequence folder
  int year = 0;
  ChangeLevel level = ChangeLevel::kNone;
  SceneState state;
  Lighting lighting;
  std::vector<ObjectChange> changes;
  std::vector<RegionChange> regions;  // changed rack-front regions (overlays, strapped stowage)

  std::set<int> changedIds() const;     // objects and regions
  std::set<int> rackChangeIds() const;  // regions only
  nlohmann::json changesJson() const;
};

// The year-0 mapping session.
Session makeMapSession(const SynthWorld& world, uint64_t seed);

// A query session of a later year for the sequence `path`: movable objects moved (some into the
// view of the sequence, where they still look plausible and match well), removed and added, the
// flag turned upside down, new stowage covering parts of the walls, lighting changed; all by the
// level and the seed. Adds the textures of new objects to `world`.
Session makeQuerySession(SynthWorld& world, const TextureFactory& textures,
                         const SequencePath& path, ChangeLevel level, uint64_t seed);

}  // namespace semloc
