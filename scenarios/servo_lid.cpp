#include "scenarios/servo_lid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace furrow::scenarios {

namespace {

void require(bool ok, const char* name, double value, const char* what) {
  if (!ok)
    throw std::invalid_argument(std::string("ServoLid: ") + name + " = " + std::to_string(value) +
                                ": " + what);
}

}  // namespace

ServoLid::ServoLid(ServoLidSettings settings) : settings_(settings) {
  require(std::isfinite(settings_.target_force) && settings_.target_force > 0, "target_force",
          settings_.target_force, "it must be > 0");
  require(std::isfinite(settings_.gain) && settings_.gain > 0, "gain", settings_.gain,
          "it must be > 0");
  require(std::isfinite(settings_.max_speed) && settings_.max_speed > 0, "max_speed",
          settings_.max_speed, "it must be > 0");
  require(std::isfinite(settings_.filter_time) && settings_.filter_time >= 0, "filter_time",
          settings_.filter_time, "it must be >= 0");
}

double ServoLid::update(double measured_force, double dt) {
  if (!started_) {
    filtered_ = measured_force;  // no start-up transient from an arbitrary initial value
    started_ = true;
  } else {
    filtered_ += (measured_force - filtered_) * dt / (settings_.filter_time + dt);
  }
  const double v = settings_.gain * (settings_.target_force - filtered_) / settings_.target_force;
  return std::clamp(v, -settings_.max_speed, settings_.max_speed);
}

double ServoLid::relative_error() const {
  return (filtered_ - settings_.target_force) / settings_.target_force;
}

}  // namespace furrow::scenarios
