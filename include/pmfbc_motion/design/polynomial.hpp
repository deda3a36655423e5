// Polynomial in the backward shift z^-1, the building block of every transfer function in the
// paper (eq. 1-14).
//
// Convention (DESIGN.md): coefficients in ascending powers of z^-1,
//   p(z^-1) = c[0] + c[1] z^-1 + ... + c[n] z^-n.
// Leading zero coefficients are a pure delay z^-d; `delay()` counts them. The roots of p are the
// values of z where p vanishes, i.e. the roots of z^n p(z^-1) = c[0] z^n + ... + c[n] after the
// delay is stripped and trailing zeros are trimmed (so a delay is never reported as a root).
#pragma once

#include <complex>
#include <cstddef>
#include <initializer_list>
#include <vector>

namespace pmfbc_motion {

using Complex = std::complex<double>;

class Polynomial {
 public:
  Polynomial() = default;
  Polynomial(std::initializer_list<double> coefficients);
  explicit Polynomial(std::vector<double> coefficients);
  static Polynomial constant(double value) { return Polynomial({value}); }
  // z^-d
  static Polynomial delay(std::size_t d);
  // prod_i (1 - r_i z^-1): constant term 1. Complex roots must come in conjugate pairs; the
  // imaginary residue of the product (rounding only) is dropped.
  static Polynomial fromRoots(const std::vector<Complex>& roots);

  const std::vector<double>& coefficients() const { return c_; }
  double operator[](std::size_t i) const { return i < c_.size() ? c_[i] : 0.0; }
  std::size_t size() const { return c_.size(); }
  bool empty() const { return c_.empty(); }
  // Highest power of z^-1 with a nonzero coefficient; 0 for a constant or the zero polynomial.
  std::size_t degree() const;
  // Number of leading (lowest-power) zero coefficients.
  std::size_t delay() const;
  bool isZero() const;
  bool allFinite() const;

  // Drops trailing zero coefficients (|c| <= tolerance·max|c|); keeps at least one coefficient.
  Polynomial trimmed(double relative_tolerance = 0.0) const;
  // Removes the leading delay: p = z^-delay() · withoutDelay().
  Polynomial withoutDelay() const;
  // The reflection [·]* of eq. (12): for p = z^-d (b_0 + b_1 z^-1 + ... + b_m z^-m), returns
  // b_m + b_{m-1} z^-1 + ... + b_0 z^-m. Its roots are the reciprocals of p's roots, and
  // p(z^-1) / p*(z^-1) is all-pass (times a delay) on the unit circle.
  Polynomial reflected() const;

  Complex evaluate(Complex z_inverse) const;
  // p(e^{-j w T}): the value on the unit circle at angular frequency w [rad/s], sample time T [s].
  Complex onUnitCircle(double w, double sample_time) const;
  double sum() const;  // p(1), the DC value

  // Roots in z (see the header comment), from the companion matrix (Eigen).
  std::vector<Complex> roots() const;

  Polynomial operator+(const Polynomial& o) const;
  Polynomial operator-(const Polynomial& o) const;
  Polynomial operator*(const Polynomial& o) const;  // convolution
  Polynomial operator*(double s) const;
  Polynomial operator-() const { return *this * -1.0; }
  Polynomial& operator+=(const Polynomial& o) { return *this = *this + o; }
  Polynomial& operator*=(const Polynomial& o) { return *this = *this * o; }

  // Exact division p = q·divisor + remainder in ascending powers (series division, stable when
  // divisor(z^-1) has its roots inside the unit circle). Returns q of degree degree()-
  // divisor.degree(); `remainder_norm` (optional) receives max|remainder| / max|p|.
  Polynomial dividedBy(const Polynomial& divisor, double* remainder_norm = nullptr) const;

 private:
  std::vector<double> c_;
};

inline Polynomial operator*(double s, const Polynomial& p) {
  return p * s;
}

// Product of a list of polynomials (1 for an empty list).
Polynomial product(const std::vector<Polynomial>& factors);

}  // namespace pmfbc_motion
