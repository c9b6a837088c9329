#include "semloc/synth/sessions.h"

#include <Eigen/Geometry>
#include <algorithm>

namespace semloc {

namespace {

Eigen::Vector3d objectCentre(const SceneObject& o) { return o.pose.translation(); }

Lighting sessionLighting(SynthRng& rng, const SceneState& state, ChangeLevel level, bool year0) {
  Lighting l;
  if (year0) return l;
  const double spread = level == ChangeLevel::kHeavy   ? 0.25
                        : level == ChangeLevel::kLight ? 0.12
                                                       : 0.06;
  l.gain = 1.0 + uniform(rng, -spread, spread);
  const double gz = uniform(rng, -1, 1) * spread * 0.1;  // last argument first
  const double gy = uniform(rng, -1, 1) * spread * 0.1;
  l.gradient = Eigen::Vector3d(uniform(rng, -1, 1) * spread * 0.12, gy, gz);
  l.ambient = 0.42 * (1.0 + uniform(rng, -spread, spread) * 0.5);
  if (level != ChangeLevel::kNone) {
    std::vector<int> lights;
    for (const auto& o : state.objects)
      if (o.kind == "light") lights.push_back(o.id);
    // Lights fail or are switched off now and then; one at most, never all of one wall.
    const int off = chance(rng, level == ChangeLevel::kHeavy ? 0.5 : 0.2) ? 1 : 0;
    for (int i = 0; i < off && !lights.empty(); ++i) {
      const int k = uniformInt(rng, 0, static_cast<int>(lights.size()) - 1);
      l.lights_off.push_back(lights[k]);
      lights.erase(lights.begin() + k);
    }
    std::sort(l.lights_off.begin(), l.lights_off.end());
  }
  return l;
}

}  // namespace

std::set<int> Session::changedIds() const {
  std::set<int> ids;
  for (const auto& c : changes) ids.insert(c.id);
  for (const auto& r : regions) ids.insert(r.id);
  return ids;
}

std::set<int> Session::rackChangeIds() const {
  std::set<int> ids;
  for (const auto& r : regions) ids.insert(r.id);
  return ids;
}

nlohmann::json Session::changesJson() const {
  const ClassSet classes = ClassSet::defaultIss();
  nlohmann::json objs = nlohmann::json::array();
  for (const auto& c : changes) {
    const SemanticClass* cls = classes.findById(c.class_id);
    nlohmann::json j = {{"id", c.id},
                        {"name", c.name},
                        {"kind", c.kind},
                        {"class", cls ? nlohmann::json(cls->name) : nlohmann::json(nullptr)},
                        {"change", c.change}};
    if (c.before) j["pose_year0"] = poseJson(*c.before);
    if (c.after) j["pose"] = poseJson(*c.after);
    objs.push_back(j);
  }
  nlohmann::json regs = nlohmann::json::array();
  for (const auto& r : regions) regs.push_back(r.toJson());
  return {{"sequence", name},
          {"year", year},
          {"level", changeLevelName(level)},
          {"lighting", lighting.toJson()},
          {"objects", objs},
          {"regions", regs}};
}

Session makeMapSession(const SynthWorld& world, uint64_t /*seed*/) {
  Session s;
  s.name = kMapSequenceName;
  s.year = 0;
  s.state = world.year0;
  return s;
}

Session makeQuerySession(SynthWorld& world, const TextureFactory& textures,
                         const SequencePath& path, ChangeLevel level, uint64_t seed) {
  SynthRng rng(seed);
  Session s;
  s.name = path.name;
  s.year = level == ChangeLevel::kNone ? 1 : level == ChangeLevel::kLight ? 2 : 4;
  s.level = level;
  s.state = world.year0;
  s.lighting = sessionLighting(rng, s.state, level, false);
  if (level == ChangeLevel::kNone) return s;

  ObjectFactory factory(world, textures);
  const int fw = path.focus_wall;
  const Eigen::Vector2d fuv = path.focus_uv;
  const Eigen::Vector3d focus = world.wallPoint(fw, fuv.x(), fuv.y());
  const bool heavy = level == ChangeLevel::kHeavy;

  auto record = [&](const SceneObject& o, const std::string& change, std::optional<Rigid3> before,
                    std::optional<Rigid3> after) {
    s.changes.push_back({o.id, o.name, o.kind, o.class_id, change, before, after});
  };
  auto far_from_focus = [&](const SceneObject& o, double d) {
    return (objectCentre(o) - focus).norm() > d;
  };
  // Moves: bags from far away into the view (the map saw them at their old place, so their
  // features match consistently at the wrong place); a laptop too when heavy.
  std::vector<int> moved;
  auto move_into_view = [&](const std::string& kind, int count, double radius) {
    std::vector<int> cands;
    for (const auto& o : s.state.objects)
      if (o.kind == kind && far_from_focus(o, 2.5)) cands.push_back(o.id);
    for (int i = 0; i < count && !cands.empty(); ++i) {
      const int k = uniformInt(rng, 0, static_cast<int>(cands.size()) - 1);
      SceneObject* o = s.state.find(cands[k]);
      cands.erase(cands.begin() + k);
      SceneObject trial = *o;
      if (!factory.placeNear(rng, trial, s.state, fw, fuv.x(), fuv.y(), radius, o->id)) continue;
      record(*o, "moved", o->pose, trial.pose);
      *o = trial;
      moved.push_back(o->id);
    }
  };
  move_into_view("cargo_bag", heavy ? 2 : 1, heavy ? 0.55 : 0.7);
  if (heavy) move_into_view("laptop", 1, 0.8);

  // Removals: movable objects (not moved ones, not the flag) near the view when heavy, anywhere
  // when light.
  {
    std::vector<int> cands;
    for (const auto& o : s.state.objects) {
      if (!(o.kind == "cargo_bag" || o.kind == "laptop" || o.kind == "stowage")) continue;
      if (std::find(moved.begin(), moved.end(), o.id) != moved.end()) continue;
      if (heavy ? far_from_focus(o, 1.6) : !far_from_focus(o, 2.5)) continue;
      cands.push_back(o.id);
    }
    const int n = heavy ? 2 : 1;
    for (int i = 0; i < n && !cands.empty(); ++i) {
      const int k = uniformInt(rng, 0, static_cast<int>(cands.size()) - 1);
      const int id = cands[k];
      cands.erase(cands.begin() + k);
      auto it = std::find_if(s.state.objects.begin(), s.state.objects.end(),
                             [id](const SceneObject& o) { return o.id == id; });
      record(*it, "removed", it->pose, std::nullopt);
      s.state.objects.erase(it);
    }
  }
  // Additions: a new cargo bag, and new stowage covering parts of the wall (heavy).
  auto add_near = [&](const std::string& kind, double radius) {
    SceneObject o = factory.make(rng, kind);
    if (kind == "stowage" && heavy) {  // big bundles
      for (auto& p : o.parts) p.half.head<2>() *= 1.4;
      o.footprint_half *= 1.4;
    }
    if (factory.placeNear(rng, o, s.state, fw, fuv.x(), fuv.y(), radius)) {
      record(o, "added", std::nullopt, o.pose);
      s.state.objects.push_back(std::move(o));
    }
  };
  add_near("cargo_bag", heavy ? 0.8 : 1.0);
  // The rack fronts: drawers, labels, cables, papers, tape, strapped stowage.
  s.regions =
      applyRackChanges(world, textures, path, RackChangeOptions::forLevel(level), s.state, rng);
  if (heavy) {
    add_near("stowage", 1.0);
    // Elsewhere: a few more movables shuffled along their walls.
    std::vector<int> cands;
    for (const auto& o : s.state.objects)
      if ((o.kind == "cargo_bag" || o.kind == "laptop") &&
          std::find(moved.begin(), moved.end(), o.id) == moved.end() && far_from_focus(o, 3.0))
        cands.push_back(o.id);
    for (int id : cands) {
      if (!chance(rng, 0.4)) continue;
      SceneObject* o = s.state.find(id);
      SceneObject trial = *o;
      if (!factory.placeNear(rng, trial, s.state, o->wall, o->footprint_center.x(),
                             o->footprint_center.y(), 1.0, o->id))
        continue;
      record(*o, "moved", o->pose, trial.pose);
      *o = trial;
    }
    // The flag, upside down.
    for (auto& o : s.state.objects)
      if (o.kind == "flag") {
        const Rigid3 before = o.pose;
        o.pose.linear() =
            o.pose.linear() * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).matrix();
        record(o, "flipped", before, o.pose);
      }
  }
  return s;
}

}  // namespace semloc
