#include "pmfbc_motion/design/balanced_truncation.hpp"

#include <cmath>
#include <sstream>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {
namespace {

// A square-root factor L with X = L L'; Cholesky when X is positive definite, otherwise the
// symmetric eigen-decomposition with negative rounding residue clamped to zero.
Eigen::MatrixXd squareRootFactor(const Eigen::MatrixXd& x) {
  Eigen::LLT<Eigen::MatrixXd> llt(x);
  if (llt.info() == Eigen::Success) return llt.matrixL();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(x);
  const Eigen::VectorXd s = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return eig.eigenvectors() * s.asDiagonal();
}

struct Balancing {
  StateSpace full;
  Eigen::MatrixXd lc;
  Eigen::MatrixXd lo;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd;
};

Balancing balance(const TransferFunction& tf) {
  if (!tf.isStable()) {
    std::ostringstream msg;
    msg << "balanced truncation: the system is not stable (max pole radius " << tf.maxPoleRadius()
        << ")";
    throw DesignError(msg.str());
  }
  Balancing b;
  b.full = toStateSpace(tf);
  const Eigen::MatrixXd wc = solveDiscreteLyapunov(b.full.a, b.full.b * b.full.b.transpose());
  const Eigen::MatrixXd wo =
      solveDiscreteLyapunov(b.full.a.transpose(), b.full.c.transpose() * b.full.c);
  b.lc = squareRootFactor(wc);
  b.lo = squareRootFactor(wo);
  b.svd.compute(b.lo.transpose() * b.lc, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return b;
}

double boundFor(const Eigen::VectorXd& s, Eigen::Index order) {
  double tail = 0.0;
  for (Eigen::Index i = order; i < s.size(); ++i) tail += s(i);
  return 2.0 * tail;
}

ReducedModel truncate(const Balancing& b, std::size_t order, bool match_dc_gain, double full_dc) {
  const Eigen::VectorXd& s = b.svd.singularValues();
  const auto r = static_cast<Eigen::Index>(order);
  if (order == 0 || r > s.size()) {
    std::ostringstream msg;
    msg << "balanced truncation: order " << order << " outside [1, " << s.size() << "]";
    throw DesignError(msg.str());
  }
  if (!(s(r - 1) > 1e-14 * s(0)))
    throw DesignError("balanced truncation: requested order exceeds the minimal order");
  const Eigen::VectorXd inv_sqrt = s.head(r).cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd t = b.lc * b.svd.matrixV().leftCols(r) * inv_sqrt.asDiagonal();
  const Eigen::MatrixXd ti =
      inv_sqrt.asDiagonal() * b.svd.matrixU().leftCols(r).transpose() * b.lo.transpose();
  StateSpace red;
  red.sample_time = b.full.sample_time;
  red.a = ti * b.full.a * t;
  red.b = ti * b.full.b;
  red.c = b.full.c * t;
  red.d = b.full.d;
  TransferFunction model = toTransferFunction(red);
  if (match_dc_gain) {
    const double dc = model.dcGain();
    if (!std::isfinite(dc) || dc == 0.0 || !std::isfinite(full_dc))
      throw DesignError("balanced truncation: cannot match a zero or infinite DC gain");
    model = TransferFunction(model.num() * (full_dc / dc), model.den(), model.sampleTime());
  }
  ReducedModel out{model, {}, boundFor(s, r)};
  for (Eigen::Index i = 0; i < s.size(); ++i) out.hankel_singular_values.push_back(s(i));
  return out;
}

}  // namespace

std::vector<double> hankelSingularValues(const TransferFunction& tf) {
  const Balancing b = balance(tf);
  const Eigen::VectorXd& s = b.svd.singularValues();
  return std::vector<double>(s.data(), s.data() + s.size());
}

ReducedModel balancedTruncation(const TransferFunction& tf, std::size_t order, bool match_dc_gain) {
  return truncate(balance(tf), order, match_dc_gain, tf.dcGain());
}

ReducedModel balancedTruncationToBound(const TransferFunction& tf, double max_error,
                                       bool match_dc_gain) {
  if (!(max_error > 0.0)) throw DesignError("balanced truncation: error bound must be > 0");
  const Balancing b = balance(tf);
  const Eigen::VectorXd& s = b.svd.singularValues();
  for (Eigen::Index r = 1; r <= s.size(); ++r) {
    if (boundFor(s, r) <= max_error)
      return truncate(b, static_cast<std::size_t>(r), match_dc_gain, tf.dcGain());
  }
  return truncate(b, static_cast<std::size_t>(s.size()), match_dc_gain, tf.dcGain());
}

}  // namespace pmfbc_motion
