// Fixed-capacity history of the last samples of a signal, newest first: h[0] is the latest.
// Realtime: push() and operator[] are noexcept and never allocate.
#pragma once

#include <array>
#include <cstddef>

namespace pmfbc_motion {

template <std::size_t Capacity>
class History {
 public:
  static constexpr std::size_t kCapacity = Capacity;

  void push(double x) noexcept {
    head_ = (head_ + 1) % Capacity;
    data_[head_] = x;
  }
  // i = 0 is the newest sample; i must be < Capacity.
  double operator[](std::size_t i) const noexcept {
    return data_[(head_ + Capacity - i) % Capacity];
  }
  void fill(double x) noexcept { data_.fill(x); }
  void overwriteNewest(double x) noexcept { data_[head_] = x; }

 private:
  std::array<double, Capacity> data_{};
  std::size_t head_ = 0;
};

}  // namespace pmfbc_motion
