#include "semloc/synth/trajectories.h"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <memory>

#include "semloc/synth/texture_gen.h"
#include "semloc/util/error.h"

namespace semloc {

using V3 = Eigen::Vector3d;

Rigid3 lookAt(const V3& position, const V3& target, const V3& up, double roll_rad) {
  const V3 z = (target - position).normalized();
  V3 x = (-up).cross(z);
  if (x.norm() < 1e-9) x = V3::UnitX().cross(z);
  x.normalize();
  const V3 y = z.cross(x);
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  Rigid3 T = Rigid3::Identity();
  T.linear() = R * Eigen::AngleAxisd(roll_rad, V3::UnitZ()).matrix();
  T.translation() = position;
  return T;
}

namespace {

// Smooth pseudo-random wobble (sum of sines with seeded phases), in [-1, 1] roughly.
struct Wobble {
  std::array<double, 6> phase{}, freq{};
  explicit Wobble(uint64_t seed) {
    SynthRng rng(seed);
    for (size_t i = 0; i < phase.size(); ++i) {
      phase[i] = uniform(rng, 0, 2 * M_PI);
      freq[i] = uniform(rng, 0.15, 0.6) * (1 + static_cast<double>(i % 3));
    }
  }
  double operator()(int channel, double t) const {
    const size_t a = (2 * channel) % phase.size(), b = (2 * channel + 1) % phase.size();
    return 0.6 * std::sin(freq[a] * t + phase[a]) + 0.4 * std::sin(freq[b] * 1.7 * t + phase[b]);
  }
};

double deg(double d) { return d * M_PI / 180.0; }

// Rotates a camera pose about its own x (pitch) and y (yaw) axes.
Rigid3 turn(const Rigid3& T, double yaw, double pitch) {
  Rigid3 out = T;
  out.linear() = T.linear() * Eigen::AngleAxisd(yaw, V3::UnitY()).matrix() *
                 Eigen::AngleAxisd(pitch, V3::UnitX()).matrix();
  return out;
}

}  // namespace

SequencePath mapSurveyPath(const SynthWorld& world, int frames, uint64_t seed) {
  SequencePath path;
  path.name = "map_survey";
  path.frames = frames;
  const double L = world.length;
  auto wob = std::make_shared<Wobble>(mixSeed(seed, 0x3A9));
  // Passes: port, starboard, overhead, deck (wall-facing at ~1.2 m) and forward/backward.
  const std::array<double, 6> share = {0.19, 0.19, 0.19, 0.19, 0.12, 0.12};
  path.pose = [=](double f) {
    const double s_all = frames > 1 ? f / (frames - 1) : 0.0;
    double acc = 0;
    int pass = 0;
    while (pass < 5 && s_all > acc + share[pass]) acc += share[pass++];
    const double s = std::clamp((s_all - acc) / share[pass], 0.0, 1.0);
    const double t = f / 5.0;
    const double x0 = 0.75, x1 = L - 0.75;
    const double yaw = deg(18) * std::sin(2 * M_PI * 3.5 * s) + deg(4) * (*wob)(0, t);
    const double pitch = deg(12) * std::sin(2 * M_PI * 2.3 * s + 1) + deg(3) * (*wob)(1, t);
    const double jitter = 0.08 * (*wob)(2, t);
    switch (pass) {
      case 0: {  // port wall (+y)
        const double x = x0 + (x1 - x0) * s;
        return turn(lookAt(V3(x, -0.15 + jitter, 0.15 * (*wob)(3, t)), V3(x, 1.05, 0), V3::UnitZ()),
                    yaw, pitch);
      }
      case 1: {  // starboard wall (-y), coming back
        const double x = x1 - (x1 - x0) * s;
        return turn(lookAt(V3(x, 0.15 + jitter, 0.15 * (*wob)(3, t)), V3(x, -1.05, 0), V3::UnitZ()),
                    yaw, pitch);
      }
      case 2: {  // overhead
        const double x = x0 + (x1 - x0) * s;
        return turn(lookAt(V3(x, 0.15 * (*wob)(3, t), -0.15 + jitter), V3(x, 0, 1.05), V3::UnitY()),
                    yaw, pitch);
      }
      case 3: {  // deck
        const double x = x1 - (x1 - x0) * s;
        return turn(lookAt(V3(x, 0.15 * (*wob)(3, t), 0.15 + jitter), V3(x, 0, -1.05), V3::UnitY()),
                    yaw, pitch);
      }
      case 4: {  // forward pass
        const double x = 0.8 + (L - 2.3) * s;
        return turn(lookAt(V3(x, 0.3 * std::sin(2 * M_PI * s), 0.2 * std::cos(2 * M_PI * s)),
                           V3(x + 3, 0, 0), V3::UnitZ()),
                    1.5 * yaw, pitch);
      }
      default: {  // backward pass
        const double x = L - 0.8 - (L - 2.3) * s;
        return turn(lookAt(V3(x, -0.3 * std::sin(2 * M_PI * s), 0.2 * std::sin(2 * M_PI * s)),
                           V3(x - 3, 0, 0), V3::UnitZ()),
                    1.5 * yaw, pitch);
      }
    }
  };
  path.focus_wall = 0;
  path.focus_uv = {L / 2, world.height / 2};
  return path;
}

SequencePath querySequencePath(const SynthWorld& world, const std::string& name, int frames,
                               uint64_t seed) {
  SequencePath path;
  path.name = name;
  path.frames = frames;
  const double L = world.length;
  uint64_t name_hash = 1469598103934665603ULL;  // FNV-1a: the same on every platform
  for (char c : name) name_hash = (name_hash ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
  auto wob = std::make_shared<Wobble>(mixSeed(seed, 0x7E1, name_hash));
  auto S = [frames](double f) { return frames > 1 ? f / (frames - 1) : 0.0; };
  // Starboard wall coordinate u of a world x.
  auto su = [L](double x) { return L - x; };
  if (name == "td_roll") {
    path.pose = [=](double f) {
      const double s = S(f), t = f / 5;
      return lookAt(V3(3.2 + 0.02 * (*wob)(0, t), -0.05, 0.05), V3(3.2, 1.05, 0.0), V3::UnitZ(),
                    deg(60) * std::sin(2 * M_PI * s));
    };
    path.focus_wall = 0;
    path.focus_uv = {3.2, 1.05};
  } else if (name == "td_pitch") {
    path.pose = [=](double f) {
      const double s = S(f), t = f / 5;
      return turn(lookAt(V3(5.2, 0.1 + 0.02 * (*wob)(0, t), 0), V3(5.2, -1.05, 0), V3::UnitZ()),
                  deg(2) * (*wob)(1, t), deg(32) * std::sin(2 * M_PI * s));
    };
    path.focus_wall = 1;
    path.focus_uv = {su(5.2), 1.05};
  } else if (name == "td_yaw") {
    path.pose = [=](double f) {
      const double s = S(f), t = f / 5;
      return turn(lookAt(V3(6.6, -0.1, 0.02 * (*wob)(0, t)), V3(6.6, 1.05, 0.1), V3::UnitZ()),
                  deg(40) * std::sin(2 * M_PI * s), deg(2) * (*wob)(1, t));
    };
    path.focus_wall = 0;
    path.focus_uv = {6.6, 0.95};
  } else if (name == "ff_return_journey_forward") {
    path.pose = [=](double f) {
      const double s = S(f), t = f / 5;
      const double x = 1.2 + 3.0 * s;
      return turn(lookAt(V3(x, 0.2 * std::sin(M_PI * s), 0.1), V3(x + 3, 0.3, 0), V3::UnitZ()),
                  deg(8) * (*wob)(0, t), deg(4) * (*wob)(1, t));
    };
    path.focus_wall = 0;
    path.focus_uv = {5.4, 1.2};
  } else if (name == "ff_return_journey_left") {
    path.pose = [=](double f) {
      const double s = S(f), t = f / 5;
      const double x = 7.4 - 3.0 * s;
      return turn(lookAt(V3(x, 0.1, 0.05 * (*wob)(0, t)), V3(x, -1.05, 0), V3::UnitZ()),
                  deg(6) * (*wob)(1, t), deg(5) * (*wob)(2, t));
    };
    path.focus_wall = 1;
    path.focus_uv = {su(5.9), 1.05};
  } else if (name == "iva_kibo_trans") {
    path.pose = [=](double f) {
      const double s = S(f), t = f / 5;
      const double x = 2.0 + 1.6 * s + 0.02 * (*wob)(0, t);
      return turn(lookAt(V3(x, -0.25 + 0.03 * (*wob)(1, t), 0.03 * (*wob)(2, t)), V3(x, -1.05, 0),
                         V3::UnitZ(), deg(4) * (*wob)(3, t)),
                  deg(3) * (*wob)(4, t), deg(3) * (*wob)(5, t));
    };
    path.focus_wall = 1;
    path.focus_uv = {su(2.8), 1.05};
  } else if (name == "iva_kibo_rot") {
    path.pose = [=](double f) {
      const double s = S(f), t = f / 5;
      return turn(lookAt(V3(8.0 + 0.03 * (*wob)(0, t), 0.15, -0.1 + 0.03 * (*wob)(1, t)),
                         V3(8.0, 1.05, 0), V3::UnitZ(), deg(10) * (*wob)(2, t)),
                  deg(35) * std::sin(2 * M_PI * s), deg(20) * std::sin(4 * M_PI * s));
    };
    path.focus_wall = 0;
    path.focus_uv = {8.0, 1.15};
  } else if (name == "iva_ARtag") {
    path.pose = [=](double f) {
      const double s = S(f), t = f / 5;
      const V3 dock(8.7, -1.0, -0.1);
      return turn(lookAt(V3(8.7 + 0.15 * std::sin(2 * M_PI * s), -0.4 + 0.03 * (*wob)(0, t),
                            -0.1 + 0.08 * std::sin(4 * M_PI * s)),
                         dock, V3::UnitZ(), deg(5) * (*wob)(1, t)),
                  deg(4) * (*wob)(2, t), deg(4) * (*wob)(3, t));
    };
    path.focus_wall = 1;
    path.focus_uv = {su(8.7), 1.15};
  } else {
    throw OptionError("synth: unknown sequence '" + name + "'");
  }
  return path;
}

}  // namespace semloc
