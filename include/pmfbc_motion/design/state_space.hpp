// Discrete SISO state-space model x(k+1) = A x(k) + B u(k), y(k) = C x(k) + D u(k), and the
// conversions to and from TransferFunction (controllable canonical form; Markov parameters back).
#pragma once

#include <Eigen/Dense>

#include "pmfbc_motion/design/transfer_function.hpp"

namespace pmfbc_motion {

struct StateSpace {
  Eigen::MatrixXd a;
  Eigen::VectorXd b;
  Eigen::RowVectorXd c;
  double d = 0.0;
  double sample_time = 0.0;

  Eigen::Index order() const { return a.rows(); }
};

// Controllable canonical realisation of order max(deg num, deg den).
StateSpace toStateSpace(const TransferFunction& tf);
// Denominator from the eigenvalues of A (constant term 1), numerator from the Markov parameters.
TransferFunction toTransferFunction(const StateSpace& ss);

// Solves the discrete Lyapunov equation A X A' - X + Q = 0 (A stable) by the Kronecker form.
Eigen::MatrixXd solveDiscreteLyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q);

}  // namespace pmfbc_motion
