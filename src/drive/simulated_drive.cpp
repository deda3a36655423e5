#include "pmfbc_motion/drive/simulated_drive.hpp"

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {

SimulatedDrive::SimulatedDrive(std::vector<std::string> names,
                               const std::vector<SimulatedAxisParams>& axes)
    : names_(std::move(names)) {
  if (names_.empty() || names_.size() != axes.size())
    throw DesignError("simulated drive: need one set of parameters per axis (>= 1 axis)");
  ts_ = axes.front().velocity_loop.sampleTime();
  for (const SimulatedAxisParams& p : axes) {
    if (p.velocity_loop.sampleTime() != ts_)
      throw DesignError("simulated drive: every axis must have the same sample time");
    axes_.emplace_back(p);
  }
}

void SimulatedDrive::read(std::vector<AxisReading>& out) noexcept {
  for (std::size_t i = 0; i < axes_.size() && i < out.size(); ++i) {
    out[i].position = axes_[i].measuredPosition();
    out[i].velocity = axes_[i].measuredIncrement() / ts_;
    out[i].fault = axes_[i].driveFault();
  }
}

void SimulatedDrive::write(const std::vector<double>& velocity) noexcept {
  for (std::size_t i = 0; i < axes_.size() && i < velocity.size(); ++i)
    axes_[i].apply(enabled_ ? velocity[i] * ts_ : 0.0);
}

std::string SimulatedDrive::faultReason() const {
  for (std::size_t i = 0; i < axes_.size(); ++i)
    if (axes_[i].driveFault()) return "drive fault on axis " + names_[i];
  return "";
}

}  // namespace pmfbc_motion
