// The simulated drives: one SimulatedAxis per configured axis, sampled and commanded together.
#pragma once

#include "pmfbc_motion/drive/drive.hpp"
#include "pmfbc_motion/plant/simulated_axis.hpp"

namespace pmfbc_motion {

class SimulatedDrive : public Drive {
 public:
  SimulatedDrive(std::vector<std::string> names, const std::vector<SimulatedAxisParams>& axes);

  double sampleTime() const { return ts_; }  // [s]
  void read(std::vector<AxisReading>& out) noexcept override;
  void write(const std::vector<double>& velocity) noexcept override;
  void enable(bool on) noexcept override { enabled_ = on && !stopped_; }
  void stop() noexcept override {
    enabled_ = false;
    stopped_ = true;
  }
  bool stopped() const noexcept { return stopped_; }
  std::string faultReason() const override;
  bool faultPresent() const override { return !faultReason().empty(); }
  const SimulatedAxis& axis(std::size_t i) const { return axes_[i]; }

 private:
  std::vector<std::string> names_;
  std::vector<SimulatedAxis> axes_;
  double ts_;
  bool enabled_ = true;
  bool stopped_ = false;
};

}  // namespace pmfbc_motion
