#include "pmfbc_motion/design/zpetc_designer.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <sstream>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {

Complex ZpetcDesign::at(double w) const {
  const double ts = causal.sampleTime();
  return std::polar(1.0, w * ts * static_cast<double>(preview)) * fir.onUnitCircle(w, ts) *
         causal.at(w);
}

ZpetcDesign designZpetc(const TransferFunction& closed_loop_in, const ZpetcOptions& options) {
  const TransferFunction t = closed_loop_in.normalized();
  const double ts = t.sampleTime();
  if (!t.isStable()) {
    std::ostringstream msg;
    msg << "ZPETC: closed loop is not stable (max pole radius " << t.maxPoleRadius() << ")";
    throw DesignError(msg.str());
  }
  const double radius = options.unacceptable_zero_radius;
  if (!(radius > 0.0 && radius <= 1.0)) {
    std::ostringstream msg;
    msg << "ZPETC: unacceptable_zero_radius must be in (0, 1], got " << radius;
    throw DesignError(msg.str());
  }
  const std::size_t m = options.terms;
  if (m > 0 && (!(options.band > 0.0) || !(options.band < M_PI / ts))) {
    std::ostringstream msg;
    msg << "ZPETC: band " << options.band << " rad/s must be in (0, " << M_PI / ts
        << ") for the optimal ZPETC";
    throw DesignError(msg.str());
  }
  if (m > 0 && options.grid < 2 * m + 2) throw DesignError("ZPETC: fit grid too small for terms");

  ZpetcDesign z;
  z.split = splitZeros(t.num(), radius);
  const Polynomial& bu = z.split.unacceptable;
  const double bu1 = bu.sum();
  if (std::abs(bu1) < 1e-12)
    throw DesignError("ZPETC: an unacceptable zero at z = 1 makes B^u(1) = 0");

  // Symmetric terms c_0..c_M: least squares on G(w) = |B^u|^2 / B^u(1)^2 with S(0) = 1 built in.
  std::vector<double> c(m + 1, 0.0);
  c[0] = 1.0;
  if (m > 0) {
    const auto rows = static_cast<Eigen::Index>(options.grid);
    Eigen::MatrixXd a(rows, static_cast<Eigen::Index>(m));
    Eigen::VectorXd b(rows);
    for (Eigen::Index i = 0; i < rows; ++i) {
      const double w = options.band * static_cast<double>(i) / static_cast<double>(rows - 1);
      const double g = std::norm(bu.onUnitCircle(w, ts)) / (bu1 * bu1);
      for (std::size_t k = 1; k <= m; ++k)
        a(i, static_cast<Eigen::Index>(k - 1)) =
            2.0 * (std::cos(static_cast<double>(k) * w * ts) - 1.0) * g;
      b(i) = 1.0 - g;
    }
    const Eigen::VectorXd x = a.colPivHouseholderQr().solve(b);
    if (!x.allFinite()) throw DesignError("ZPETC: least-squares fit of the symmetric terms failed");
    double tail = 0.0;
    for (std::size_t k = 1; k <= m; ++k) {
      c[k] = x(static_cast<Eigen::Index>(k - 1));
      tail += c[k];
    }
    c[0] = 1.0 - 2.0 * tail;
  }
  z.symmetric = c;

  // z^-M S(z) = c_M + ... + c_1 z^-(M-1) + c_0 z^-M + c_1 z^-(M+1) + ... + c_M z^-2M
  std::vector<double> s(2 * m + 1, 0.0);
  for (std::size_t k = 0; k <= m; ++k) {
    s[m - k] = c[k];
    s[m + k] = c[k];
  }
  z.fir = Polynomial(s) * bu.reflected() * (1.0 / (bu1 * bu1));
  z.preview = z.split.delay + bu.degree() + m;
  z.causal = TransferFunction(t.den(), z.split.acceptable, ts).normalized();
  return z;
}

}  // namespace pmfbc_motion
