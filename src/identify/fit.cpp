#include "pmfbc_motion/identify/fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <stdexcept>

namespace pmfbc_motion {
namespace {

std::vector<double> meanFree(const std::vector<double>& x) {
  const double m = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
  std::vector<double> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = x[i] - m;
  return out;
}

void checkData(const std::vector<double>& u, const std::vector<double>& y,
               const ModelOrders& orders, const FitOptions& options) {
  if (u.size() != y.size())
    throw IdentifyError("command and measurement differ in length (" + std::to_string(u.size()) +
                        " and " + std::to_string(y.size()) + " samples)");
  if (orders.na == 0 || orders.nb == 0) throw IdentifyError("orders: na and nb must be >= 1");
  if (orders.delay == 0) throw IdentifyError("orders: the delay must be >= 1 sample");
  const std::size_t params = orders.na + orders.nb;
  const std::size_t lag = std::max(orders.na, orders.delay + orders.nb - 1);
  if (u.size() < options.skip + lag + 10 * params)
    throw IdentifyError("too few samples (" + std::to_string(u.size()) + ") for " +
                        std::to_string(params) + " parameters");
  for (std::size_t i = 0; i < u.size(); ++i)
    if (!std::isfinite(u[i]) || !std::isfinite(y[i]))
      throw IdentifyError("sample " + std::to_string(i) + " is not finite");
}

std::vector<double> cumulative(const std::vector<double>& x) {
  std::vector<double> out(x.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = sum += x[i];
  return out;
}

// Least squares of the equation error on (u, y): A and B of the given orders; with `trend`, a
// constant and a ramp are fitted beside them (and dropped).
TransferFunction leastSquares(const std::vector<double>& u, const std::vector<double>& y,
                              const ModelOrders& o, double sample_time, std::size_t skip,
                              bool trend = false) {
  const std::size_t lag = std::max(o.na, o.delay + o.nb - 1);
  const std::size_t first = std::max(skip, lag);
  const Eigen::Index rows = static_cast<Eigen::Index>(y.size() - first);
  const Eigen::Index cols = static_cast<Eigen::Index>(o.na + o.nb + (trend ? 2 : 0));
  Eigen::MatrixXd phi(rows, cols);
  Eigen::VectorXd target(rows);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const std::size_t k = first + static_cast<std::size_t>(r);
    for (std::size_t i = 0; i < o.na; ++i) phi(r, static_cast<Eigen::Index>(i)) = -y[k - 1 - i];
    for (std::size_t j = 0; j < o.nb; ++j)
      phi(r, static_cast<Eigen::Index>(o.na + j)) = u[k - o.delay - j];
    if (trend) {
      phi(r, cols - 2) = 1.0;
      phi(r, cols - 1) = static_cast<double>(k) / static_cast<double>(y.size());
    }
    target(r) = y[k];
  }
  const Eigen::VectorXd theta = phi.colPivHouseholderQr().solve(target);
  if (!theta.allFinite()) throw IdentifyError("the least-squares fit is singular: excite more");
  std::vector<double> den{1.0}, num(o.delay, 0.0);
  for (std::size_t i = 0; i < o.na; ++i) den.push_back(theta(static_cast<Eigen::Index>(i)));
  for (std::size_t j = 0; j < o.nb; ++j) num.push_back(theta(static_cast<Eigen::Index>(o.na + j)));
  return TransferFunction(Polynomial(num), Polynomial(den), sample_time);
}

}  // namespace

TransferFunction fitArx(const std::vector<double>& u, const std::vector<double>& y,
                        const ModelOrders& orders, double sample_time, const FitOptions& options) {
  checkData(u, y, orders, options);
  return leastSquares(meanFree(u), meanFree(y), orders, sample_time, options.skip);
}

TransferFunction fitOutputError(const std::vector<double>& u, const std::vector<double>& y,
                                const ModelOrders& orders, double sample_time,
                                const FitOptions& options) {
  checkData(u, y, orders, options);
  // On positions, not increments: the encoder's quantisation (and most measurement noise) is
  // white on the position, but differenced, high-pass on the increment, and the Steiglitz-McBride
  // iteration is unbiased only for white output noise. Commanded position = the sum of u, measured
  // position = the sum of y, related by V itself; a constant (friction at a bias velocity) and a
  // ramp are fitted beside.
  const std::vector<double> u0 = cumulative(u), y0 = cumulative(y);
  TransferFunction model = leastSquares(u0, y0, orders, sample_time, options.skip, true);
  for (std::size_t it = 0; it < options.iterations; ++it) {
    if (!model.isStable()) break;  // prefiltering by 1/A needs a stable A; keep the last one
    const TransferFunction prefilter(Polynomial{1.0}, model.den(), sample_time);
    const TransferFunction next = leastSquares(prefilter.simulate(u0), prefilter.simulate(y0),
                                               orders, sample_time, options.skip, true);
    double change = 0.0;
    for (std::size_t i = 0; i <= orders.na; ++i)
      change = std::max(change, std::abs(next.den()[i] - model.den()[i]));
    model = next;
    if (change < options.tolerance) break;
  }
  if (!model.isStable())
    throw IdentifyError("the fitted model is unstable (largest pole radius " +
                        std::to_string(model.maxPoleRadius()) + "): check the data or the orders");
  return model;
}

double fitPercent(const TransferFunction& model, const std::vector<double>& u,
                  const std::vector<double>& y, std::size_t skip) {
  if (u.size() != y.size() || u.size() <= skip + 1)
    throw IdentifyError("fitPercent: data too short or of different lengths");
  const std::vector<double> u0 = meanFree(u), y0 = meanFree(y);
  const std::vector<double> yhat = model.simulate(u0);
  double err = 0.0, ref = 0.0;
  for (std::size_t k = skip; k < y0.size(); ++k) {
    err += (y0[k] - yhat[k]) * (y0[k] - yhat[k]);
    ref += y0[k] * y0[k];
  }
  if (!(ref > 0.0)) throw IdentifyError("fitPercent: the measurement does not vary");
  return 100.0 * (1.0 - std::sqrt(err / ref));
}

double frequencyResponseError(const TransferFunction& model, const TransferFunction& reference,
                              double w_max, double w_min, std::size_t points) {
  if (!(w_min > 0.0) || !(w_max > w_min) || points < 2)
    throw IdentifyError("frequencyResponseError: needs 0 < w_min < w_max and 2 points");
  double worst = 0.0;
  for (std::size_t i = 0; i < points; ++i) {
    const double w =
        w_min * std::pow(w_max / w_min, static_cast<double>(i) / static_cast<double>(points - 1));
    const Complex g = reference.at(w);
    worst = std::max(worst, std::abs(model.at(w) - g) / std::abs(g));
  }
  return worst;
}

IdentifiedAxis identifyAxis(const std::vector<double>& u_estimation,
                            const std::vector<double>& y_estimation,
                            const std::vector<double>& u_validation,
                            const std::vector<double>& y_validation, std::size_t delay,
                            std::size_t max_order, double sample_time, const FitOptions& options) {
  if (max_order == 0) throw IdentifyError("max_order must be >= 1");
  std::vector<std::optional<TransferFunction>> models;  // one per order; none where it failed
  IdentifiedAxis best;
  for (std::size_t n = 1; n <= max_order; ++n) {
    const ModelOrders o{n, n, delay};
    try {
      TransferFunction m = fitOutputError(u_estimation, y_estimation, o, sample_time, options);
      const double fit = fitPercent(m, u_validation, y_validation, options.skip);
      models.emplace_back(std::move(m));
      best.fit_by_order.push_back(fit);
    } catch (const std::runtime_error&) {  // IdentifyError, DesignError: no model of this order
      models.emplace_back();
      best.fit_by_order.push_back(-1e300);
    }
  }
  const double top = *std::max_element(best.fit_by_order.begin(), best.fit_by_order.end());
  if (!(top > -1e299)) throw IdentifyError("no order gave a stable model");
  // The best validation fit; a smaller order within 0.01 points of it (no better than the noise
  // of the validation itself) wins the tie.
  std::size_t chosen = 0;
  while (best.fit_by_order[chosen] < top - 0.01) ++chosen;
  best.model = *models[chosen];  // a fit above -1e299 has its model
  best.orders = ModelOrders{chosen + 1, chosen + 1, delay};
  best.fit_validation = best.fit_by_order[chosen];
  best.fit_estimation = fitPercent(best.model, u_estimation, y_estimation, options.skip);
  return best;
}

}  // namespace pmfbc_motion
