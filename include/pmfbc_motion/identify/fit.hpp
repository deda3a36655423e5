// Fits of an axis's velocity loop V(z^-1) = z^-d B(z^-1) / A(z^-1) from a recorded command u (per
// sample, as the drive takes it) and measured velocity y, ROS-free:
//   fitArx         least squares on y(k) + a1 y(k-1) + ... = b0 u(k-d) + ... (equation error);
//   fitOutputError the Steiglitz-McBride iteration: on the commanded and measured positions (the
//                  sums of u and y, where encoder noise is white), least squares with a constant
//                  and a ramp beside, then again on both prefiltered by the last 1/A, until A
//                  settles: the output-error model, not biased by measurement noise the way the
//                  equation error is;
//   identifyAxis   both, for orders 1..max_order on the estimation data, the order chosen on the
//                  validation data (the best; a smaller one within 0.01 points of it wins).
// A constant disturbance such as Coulomb friction at a bias velocity adds a constant to u: the
// ARX fit removes the means, the output-error fit a constant and a ramp of the positions. Quality:
// NRMSE fit in % of the simulated model output on data it was not fitted to, and the largest
// relative frequency-response difference to another model up to a frequency. Bad data or orders
// throw IdentifyError (excitation.hpp).
#pragma once

#include <cstddef>
#include <vector>

#include "pmfbc_motion/design/transfer_function.hpp"
#include "pmfbc_motion/identify/excitation.hpp"

namespace pmfbc_motion {

struct ModelOrders {
  std::size_t na = 3;     // poles
  std::size_t nb = 3;     // numerator coefficients after the delay
  std::size_t delay = 1;  // samples (>= 1 for a sampled velocity loop)
};

struct FitOptions {
  std::size_t skip = 50;        // samples left out of the criterion (initial transient)
  std::size_t iterations = 40;  // Steiglitz-McBride, at most
  double tolerance = 1e-10;     // on the change of A's coefficients
};

TransferFunction fitArx(const std::vector<double>& u, const std::vector<double>& y,
                        const ModelOrders& orders, double sample_time,
                        const FitOptions& options = {});
TransferFunction fitOutputError(const std::vector<double>& u, const std::vector<double>& y,
                                const ModelOrders& orders, double sample_time,
                                const FitOptions& options = {});

// 100 (1 - |y - y_model| / |y - mean y|) over samples [skip, n), the model simulated from rest
// on the mean-free u (so a perfect model gives 100, the mean of y gives 0).
double fitPercent(const TransferFunction& model, const std::vector<double>& u,
                  const std::vector<double>& y, std::size_t skip);

// max |H(w) - G(w)| / |G(w)| over `points` frequencies spaced logarithmically in [w_min, w_max].
double frequencyResponseError(const TransferFunction& model, const TransferFunction& reference,
                              double w_max, double w_min = 1.0, std::size_t points = 400);

struct IdentifiedAxis {
  TransferFunction model{{0.0, 1.0}, {1.0}, 1.0};
  ModelOrders orders;
  double fit_estimation = 0.0;       // [%]
  double fit_validation = 0.0;       // [%]
  std::vector<double> fit_by_order;  // validation fit of orders 1..max_order [%]
};

IdentifiedAxis identifyAxis(const std::vector<double>& u_estimation,
                            const std::vector<double>& y_estimation,
                            const std::vector<double>& u_validation,
                            const std::vector<double>& y_validation, std::size_t delay,
                            std::size_t max_order, double sample_time,
                            const FitOptions& options = {});

}  // namespace pmfbc_motion
