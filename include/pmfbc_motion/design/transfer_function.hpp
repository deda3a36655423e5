// Discrete single-input single-output transfer function H(z^-1) = num(z^-1) / den(z^-1) with its
// sample time T [s]. Both polynomials in ascending powers of z^-1 (DESIGN.md). Frequencies are
// angular, in rad/s: H(e^{j w T}).
#pragma once

#include <vector>

#include "pmfbc_motion/design/polynomial.hpp"

namespace pmfbc_motion {

class TransferFunction {
 public:
  // Throws DesignError for empty or non-finite coefficients, a zero constant denominator term
  // (non-causal or degenerate) or a sample time that is not > 0.
  TransferFunction(Polynomial num, Polynomial den, double sample_time);

  const Polynomial& num() const { return num_; }
  const Polynomial& den() const { return den_; }
  double sampleTime() const { return sample_time_; }

  // Scaled so that den[0] == 1 (the form every runtime filter uses).
  TransferFunction normalized() const;

  Complex at(double w) const;  // H(e^{j w T})
  double dcGain() const;       // H(1); +-inf for a pole at z = 1
  std::vector<Complex> poles() const { return den_.roots(); }
  std::vector<Complex> zeros() const { return num_.roots(); }
  double maxPoleRadius() const;
  bool isStable() const { return maxPoleRadius() < 1.0; }

  TransferFunction series(const TransferFunction& o) const;    // this · o
  TransferFunction parallel(const TransferFunction& o) const;  // this + o
  // Unity negative feedback around this loop gain L: T = L / (1 + L).
  TransferFunction feedback() const;

  // Response to an input sequence from rest (direct form, for reference checks).
  std::vector<double> simulate(const std::vector<double>& input) const;

 private:
  void checkSameSampleTime(const TransferFunction& o) const;

  Polynomial num_;
  Polynomial den_;
  double sample_time_;
};

// Magnitude in dB and phase in degrees of a frequency-response value.
double magnitudeDb(Complex h);
double phaseDeg(Complex h);

}  // namespace pmfbc_motion
