#include "pmfbc_motion/design/state_space.hpp"

#include <algorithm>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {

StateSpace toStateSpace(const TransferFunction& tf_in) {
  const TransferFunction tf = tf_in.normalized();
  const std::size_t n = std::max(tf.num().trimmed().degree(), tf.den().trimmed().degree());
  const auto ni = static_cast<Eigen::Index>(n);
  StateSpace ss;
  ss.sample_time = tf.sampleTime();
  ss.d = tf.num()[0];
  ss.a = Eigen::MatrixXd::Zero(ni, ni);
  ss.b = Eigen::VectorXd::Zero(ni);
  ss.c = Eigen::RowVectorXd::Zero(ni);
  if (n == 0) return ss;
  for (std::size_t j = 0; j < n; ++j) {
    ss.a(0, static_cast<Eigen::Index>(j)) = -tf.den()[j + 1];
    // H - D = (num - D·den) / den; its numerator starts at z^-1.
    ss.c(static_cast<Eigen::Index>(j)) = tf.num()[j + 1] - ss.d * tf.den()[j + 1];
  }
  for (Eigen::Index i = 1; i < ni; ++i) ss.a(i, i - 1) = 1.0;
  ss.b(0) = 1.0;
  return ss;
}

TransferFunction toTransferFunction(const StateSpace& ss) {
  const Eigen::Index n = ss.order();
  std::vector<Complex> eig;
  if (n > 0) {
    Eigen::EigenSolver<Eigen::MatrixXd> solver(ss.a, false);
    if (solver.info() != Eigen::Success) throw DesignError("state space: eigenvalue solver failed");
    for (Eigen::Index i = 0; i < n; ++i) eig.push_back(solver.eigenvalues()(i));
  }
  const Polynomial den = Polynomial::fromRoots(eig);
  // num_k = sum_j den_{k-j} h_j, with the Markov parameters h_0 = D, h_j = C A^{j-1} B.
  std::vector<double> h(static_cast<std::size_t>(n) + 1, 0.0);
  h[0] = ss.d;
  Eigen::VectorXd x = ss.b;
  for (Eigen::Index j = 1; j <= n; ++j) {
    h[static_cast<std::size_t>(j)] = ss.c.dot(x);
    x = ss.a * x;
  }
  std::vector<double> num(h.size(), 0.0);
  for (std::size_t k = 0; k < h.size(); ++k)
    for (std::size_t j = 0; j <= k; ++j) num[k] += den[k - j] * h[j];
  return TransferFunction(Polynomial(std::move(num)), den, ss.sample_time);
}

Eigen::MatrixXd solveDiscreteLyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q) {
  const Eigen::Index n = a.rows();
  const Eigen::Index n2 = n * n;
  // vec(A X A') = (A kron A) vec(X) for column-major vec.
  Eigen::MatrixXd m = Eigen::MatrixXd::Identity(n2, n2);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) m.block(i * n, j * n, n, n) -= a(i, j) * a;
  const Eigen::Map<const Eigen::VectorXd> vq(q.data(), n2);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(m);
  if (!lu.isInvertible())
    throw DesignError("discrete Lyapunov equation: A has reciprocal eigenvalues (not stable)");
  Eigen::VectorXd vx = lu.solve(vq);
  Eigen::MatrixXd x = Eigen::Map<Eigen::MatrixXd>(vx.data(), n, n);
  return 0.5 * (x + x.transpose());
}

}  // namespace pmfbc_motion
