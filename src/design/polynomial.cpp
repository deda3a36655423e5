#include "pmfbc_motion/design/polynomial.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {

Polynomial::Polynomial(std::initializer_list<double> coefficients) : c_(coefficients) {}

Polynomial::Polynomial(std::vector<double> coefficients) : c_(std::move(coefficients)) {}

Polynomial Polynomial::delay(std::size_t d) {
  std::vector<double> c(d + 1, 0.0);
  c[d] = 1.0;
  return Polynomial(std::move(c));
}

Polynomial Polynomial::fromRoots(const std::vector<Complex>& roots) {
  std::vector<Complex> c{1.0};
  for (const Complex& r : roots) {
    std::vector<Complex> next(c.size() + 1, 0.0);
    for (std::size_t i = 0; i < c.size(); ++i) {
      next[i] += c[i];
      next[i + 1] -= r * c[i];
    }
    c = std::move(next);
  }
  std::vector<double> real(c.size());
  std::transform(c.begin(), c.end(), real.begin(), [](const Complex& x) { return x.real(); });
  return Polynomial(std::move(real));
}

std::size_t Polynomial::degree() const {
  for (std::size_t i = c_.size(); i > 0; --i) {
    if (c_[i - 1] != 0.0) return i - 1;
  }
  return 0;
}

std::size_t Polynomial::delay() const {
  for (std::size_t i = 0; i < c_.size(); ++i) {
    if (c_[i] != 0.0) return i;
  }
  return 0;
}

bool Polynomial::isZero() const {
  return std::all_of(c_.begin(), c_.end(), [](double x) { return x == 0.0; });
}

bool Polynomial::allFinite() const {
  return std::all_of(c_.begin(), c_.end(), [](double x) { return std::isfinite(x); });
}

Polynomial Polynomial::trimmed(double relative_tolerance) const {
  double scale = 0.0;
  for (double x : c_) scale = std::max(scale, std::abs(x));
  std::size_t n = c_.size();
  while (n > 1 && std::abs(c_[n - 1]) <= relative_tolerance * scale) --n;
  if (n == 0) return Polynomial({0.0});
  return Polynomial(std::vector<double>(c_.begin(), c_.begin() + static_cast<std::ptrdiff_t>(n)));
}

Polynomial Polynomial::withoutDelay() const {
  if (isZero()) return Polynomial({0.0});
  const std::size_t d = delay();
  return Polynomial(std::vector<double>(c_.begin() + static_cast<std::ptrdiff_t>(d), c_.end()))
      .trimmed();
}

Polynomial Polynomial::reflected() const {
  std::vector<double> c = withoutDelay().c_;
  std::reverse(c.begin(), c.end());
  return Polynomial(std::move(c));
}

Complex Polynomial::evaluate(Complex z_inverse) const {
  Complex acc = 0.0;
  for (std::size_t i = c_.size(); i > 0; --i) acc = acc * z_inverse + c_[i - 1];
  return acc;
}

Complex Polynomial::onUnitCircle(double w, double sample_time) const {
  return evaluate(std::polar(1.0, -w * sample_time));
}

double Polynomial::sum() const {
  double s = 0.0;
  for (double x : c_) s += x;
  return s;
}

std::vector<Complex> Polynomial::roots() const {
  const Polynomial p = withoutDelay();
  const std::size_t n = p.degree();
  if (n == 0) return {};
  // z^n p(z^-1) = c0 z^n + c1 z^(n-1) + ... + cn; monic companion matrix of that.
  Eigen::MatrixXd companion =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  for (std::size_t j = 0; j < n; ++j) companion(0, static_cast<Eigen::Index>(j)) = -p[j + 1] / p[0];
  for (std::size_t i = 1; i < n; ++i)
    companion(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i - 1)) = 1.0;
  Eigen::EigenSolver<Eigen::MatrixXd> solver(companion, false);
  if (solver.info() != Eigen::Success)
    throw DesignError("polynomial roots: eigenvalue solver failed");
  std::vector<Complex> r(n);
  for (std::size_t i = 0; i < n; ++i) r[i] = solver.eigenvalues()(static_cast<Eigen::Index>(i));
  // Newton polishing on q(z) = c0 z^n + ... + cn with the original coefficients: the eigenvalues
  // are accurate to ~1e-12 relative, a few steps bring simple roots to rounding, so that products
  // of split factors reproduce the polynomial (Q·N_n all-pass to 1e-12 rather than 1e-9).
  const auto value = [&p, n](Complex z, Complex* derivative) {
    Complex q = 0.0;
    Complex dq = 0.0;
    for (std::size_t k = 0; k <= n; ++k) {
      dq = dq * z + q;
      q = q * z + p[k];
    }
    *derivative = dq;
    return q;
  };
  for (Complex& z : r) {
    Complex dq;
    Complex q = value(z, &dq);
    for (int it = 0; it < 4 && std::abs(dq) > 0.0; ++it) {
      const Complex candidate = z - q / dq;
      Complex dc;
      const Complex qc = value(candidate, &dc);
      if (!(std::abs(qc) < std::abs(q))) break;
      z = candidate;
      q = qc;
      dq = dc;
    }
  }
  // Keep real roots real and conjugate pairs exact after polishing.
  for (Complex& z : r) {
    if (std::abs(z.imag()) <= 1e-14 * std::max(1.0, std::abs(z))) z = Complex(z.real(), 0.0);
  }
  return r;
}

Polynomial Polynomial::operator+(const Polynomial& o) const {
  std::vector<double> c(std::max(c_.size(), o.c_.size()), 0.0);
  for (std::size_t i = 0; i < c.size(); ++i) c[i] = (*this)[i] + o[i];
  return Polynomial(std::move(c));
}

Polynomial Polynomial::operator-(const Polynomial& o) const {
  return *this + o * -1.0;
}

Polynomial Polynomial::operator*(const Polynomial& o) const {
  if (c_.empty() || o.c_.empty()) return Polynomial();
  std::vector<double> c(c_.size() + o.c_.size() - 1, 0.0);
  for (std::size_t i = 0; i < c_.size(); ++i)
    for (std::size_t j = 0; j < o.c_.size(); ++j) c[i + j] += c_[i] * o.c_[j];
  return Polynomial(std::move(c));
}

Polynomial Polynomial::operator*(double s) const {
  std::vector<double> c = c_;
  for (double& x : c) x *= s;
  return Polynomial(std::move(c));
}

Polynomial Polynomial::dividedBy(const Polynomial& divisor, double* remainder_norm) const {
  const Polynomial d = divisor.trimmed();
  if (d[0] == 0.0) throw DesignError("polynomial division: divisor has a zero constant term");
  const Polynomial p = trimmed();
  if (d.degree() > p.degree()) throw DesignError("polynomial division: divisor degree too high");
  const std::size_t nq = p.degree() - d.degree() + 1;
  std::vector<double> q(nq, 0.0);
  std::vector<double> r = p.c_;
  for (std::size_t k = 0; k < nq; ++k) {
    q[k] = r[k] / d[0];
    for (std::size_t j = 0; j <= d.degree(); ++j) r[k + j] -= q[k] * d[j];
  }
  if (remainder_norm != nullptr) {
    double scale = 0.0;
    double rest = 0.0;
    for (double x : p.c_) scale = std::max(scale, std::abs(x));
    for (double x : r) rest = std::max(rest, std::abs(x));
    *remainder_norm = scale > 0.0 ? rest / scale : rest;
  }
  return Polynomial(std::move(q));
}

Polynomial product(const std::vector<Polynomial>& factors) {
  Polynomial p({1.0});
  for (const Polynomial& f : factors) p *= f;
  return p;
}

}  // namespace pmfbc_motion
