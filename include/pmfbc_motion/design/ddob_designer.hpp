// Digital disturbance observer for nonminimum-phase discrete plants (paper Sec. 3, eq. 9-12).
//
// With the nominal velocity loop N_n / D_n and N_n = N_n^a · N_n^u (N_n^u holding the delay and the
// zeros outside the unit circle), the Q filter is
//   Q = LPF / (N_n^a · [N^_n^u(z)]*)                                            (eq. 11-12)
// so that Q N_n = (N_n^u / [N^_n^u]*) · LPF is an all-pass times the low-pass: |Q N_n| = |LPF| and
// Q N_n(1) = 1. Only zeros outside the unit circle can be reflected stably (the reflection puts a
// pole at 1/z); zeros inside it, including "nearly unstable" ones, are cancelled, which is the only
// stable choice for Q. A zero on the unit circle cannot be handled and is rejected.
#pragma once

#include <string>

#include "pmfbc_motion/design/transfer_function.hpp"
#include "pmfbc_motion/design/zero_split.hpp"

namespace pmfbc_motion {

struct DdobOptions {
  int lpf_order = 5;          // Butterworth order
  double lpf_cutoff = 500.0;  // [rad/s]
};

struct DdobDesign {
  TransferFunction q;        // den[0] = 1
  TransferFunction lpf;      // the embedded low-pass
  TransferFunction nominal;  // N_n / D_n, normalised (D_n[0] = 1)
  ZeroSplit split;           // N_n^a (acceptable, gain) and N_n^u (reflected), at the unit circle
};

// Throws DesignError for an unstable nominal plant, a zero on the unit circle, a bad LPF or an
// unstable Q.
DdobDesign designDdob(const TransferFunction& nominal_velocity_loop, const DdobOptions& options);

// Lemma 3.1: the DDOB of Fig. 7 is internally stable if the equivalent loop S of Fig. 8, Q in
// feedback with R = D_n N / D - N_n, is internally stable. Checked on the characteristic
// polynomial Q_den·D + Q_num·(D_n N - N_n D) together with the stability of Q and of N / D.
struct Lemma31Result {
  bool stable = false;
  double max_pole_radius = 0.0;  // of the equivalent loop S
  std::string reason;            // why not, when !stable
};
Lemma31Result checkLemma31(const DdobDesign& ddob, const TransferFunction& true_velocity_loop);

}  // namespace pmfbc_motion
