#pragma once

#include <chrono>

namespace semloc {

// Wall-clock time since construction or the last restart() (steady clock): the one timer of
// every timed stage (frames.csv, build logs, demo.json).
class Stopwatch {
 public:
  Stopwatch() : t0_(Clock::now()) {}
  void restart() { t0_ = Clock::now(); }
  double seconds() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }
  double ms() const {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0_).count();
  }
  // ms() and restart() in one step (consecutive stages of one function).
  double lapMs() {
    const double t = ms();
    restart();
    return t;
  }
  double lapSeconds() {
    const double t = seconds();
    restart();
    return t;
  }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point t0_;
};

}  // namespace semloc
