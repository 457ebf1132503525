/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: SPH smoothing kernels.

   Convention (gasoline/ChaNGa, physics.md notation): the kernel support radius is H = 2h, and every
   kernel is written in q = r/H in [0,1) as
       W(r,h) = sigma / H^3 * f(q),         dW/dr = sigma / H^4 * f'(q),
   normalised in three dimensions:  4 pi int_0^H W r^2 dr = 1.
   A kernel is a linear combination sum_k a_k W_k of normalised basis kernels (sum a_k = 1); the
   standard kernels are combinations with one term. This is the form of the Wissing et al. (2025)
   optimised kernels, whose coefficients were not recoverable (see doc/kernels.rst).
------------------------------------------------------------------------- */

#ifndef LMP_HYPDIFF_KERNEL_H
#define LMP_HYPDIFF_KERNEL_H

#include <string>
#include <vector>

namespace HypDiff {

// POLYNOMIAL: f(q) = sum_n c_n q^n on [0, 1), given in a kernel file (`polynomial` lines, e.g. the
// optimised kernels of Wissing et al. 2025 as their gasoline stores them); not a name for
// `kernel NAME`, since it needs its coefficients.
enum class KernelBasis { CUBIC_M4, QUINTIC_M6, WENDLAND_C2, WENDLAND_C4, WENDLAND_C6, POLYNOMIAL };

// Names accepted in input scripts and kernel files, in the order of KernelBasis (POLYNOMIAL excluded).
const std::vector<std::string> &kernel_basis_names();
// Throws std::invalid_argument naming the allowed values if 'name' is not a basis kernel.
KernelBasis kernel_basis_from_name(const std::string &name);

namespace detail {
  inline double pos(double x) { return x > 0.0 ? x : 0.0; }
  inline double pow4(double x) { return (x * x) * (x * x); }
  inline double pow5(double x) { return pow4(x) * x; }
}    // namespace detail

// Unnormalised shape f(q) and its derivative f'(q) of one basis kernel; zero for q >= 1.
inline double basis_shape(KernelBasis b, double q)
{
  if (q >= 1.0) return 0.0;
  const double t = 1.0 - q;
  switch (b) {
    case KernelBasis::CUBIC_M4:    // M4 with support 2h: q_h = r/h = 2q
      return q < 0.5 ? 1.0 - 6.0 * q * q + 6.0 * q * q * q : 2.0 * t * t * t;
    case KernelBasis::QUINTIC_M6:    // M6 as in ChaNGa's kernelM6, support 3 h_M6 = H
      return detail::pow5(t) - 6.0 * detail::pow5(detail::pos(2.0 / 3.0 - q)) + 15.0 * detail::pow5(detail::pos(1.0 / 3.0 - q));
    case KernelBasis::WENDLAND_C2:
      return detail::pow4(t) * (1.0 + 4.0 * q);
    case KernelBasis::WENDLAND_C4:
      return detail::pow4(t) * t * t * (1.0 + 6.0 * q + 35.0 / 3.0 * q * q);
    case KernelBasis::WENDLAND_C6:
      return detail::pow4(t) * detail::pow4(t) * (1.0 + 8.0 * q + 25.0 * q * q + 32.0 * q * q * q);
    case KernelBasis::POLYNOMIAL:
      return 0.0;    // needs its coefficients: Kernel evaluates it (polynomial_shape)
  }
  return 0.0;
}

// f(q) = sum_n c[n] q^n and f'(q) for q < 1, 0 beyond (Horner).
inline void polynomial_shape(const std::vector<double> &c, double q, double &f, double &df)
{
  f = df = 0.0;
  if (q >= 1.0) return;
  for (std::size_t n = c.size(); n-- > 0;) {
    df = df * q + f;
    f = f * q + c[n];
  }
}

inline double basis_shape_derivative(KernelBasis b, double q)
{
  if (q >= 1.0) return 0.0;
  const double t = 1.0 - q;
  switch (b) {
    case KernelBasis::CUBIC_M4:
      return q < 0.5 ? -12.0 * q + 18.0 * q * q : -6.0 * t * t;
    case KernelBasis::QUINTIC_M6:
      return -5.0 * (detail::pow4(t) - 6.0 * detail::pow4(detail::pos(2.0 / 3.0 - q)) + 15.0 * detail::pow4(detail::pos(1.0 / 3.0 - q)));
    case KernelBasis::WENDLAND_C2:
      return -20.0 * q * t * t * t;
    case KernelBasis::WENDLAND_C4:
      return -56.0 / 3.0 * q * detail::pow5(t) * (1.0 + 5.0 * q);
    case KernelBasis::WENDLAND_C6:
      return -22.0 * q * detail::pow4(t) * t * t * t * (1.0 + 7.0 * q + 16.0 * q * q);
    case KernelBasis::POLYNOMIAL:
      return 0.0;
  }
  return 0.0;
}

// f(q) and f'(q) together (the h solve evaluates both for every neighbour at every Newton
// step, the density pass both for every support member): the two expressions above, inlined
// together so that the compiler shares the powers of (1 - q), and equal to them to the bit by
// construction (the passes that take one from here and the other from basis_shape agree).
inline void basis_shape_and_derivative(KernelBasis b, double q, double &f, double &df)
{
  f = basis_shape(b, q);
  df = basis_shape_derivative(b, q);
}

// 3D normalisation sigma of a basis kernel (analytic), so that sigma/H^3 f(r/H) integrates to 1.
double basis_norm_3d(KernelBasis b);
// 3D normalisation of f(q) = sum_n c_n q^n: 1/(4 pi sum_n c_n/(n + 3)).
double polynomial_norm_3d(const std::vector<double> &c);

class Kernel {
 public:
  struct Term {
    KernelBasis basis;
    double coefficient;
    std::vector<double> poly = {};    // POLYNOMIAL: c_n of f(q) = sum_n c_n q^n (unnormalised)
  };

  Kernel() = default;
  // A single standard kernel by name (e.g. "wendland/c4"); with its Dehnen & Aly (2012)
  // self-contribution parameters where the literature gives them.
  static Kernel from_name(const std::string &name);
  // A kernel file (format in potentials/README.md). Throws std::runtime_error with the line number.
  static Kernel from_file(const std::string &path);
  static Kernel from_text(const std::string &text, const std::string &source = "<text>");

  const std::string &name() const { return name_; }
  const std::vector<Term> &terms() const { return terms_; }

  // Shape of the combination in q (normalisation folded in: W = shape(q)/H^3). Inline: these
  // sit in every neighbour loop.
  double shape(double q) const
  {
    // one standard basis (every named kernel): no loop, no polynomial test; 0.0 + x keeps the
    // loop's arithmetic to the bit (its sign of zero too)
    if (single_) return 0.0 + norm0_ * basis_shape(basis0_, q);
    double s = 0.0;
    for (std::size_t k = 0; k < terms_.size(); ++k) {
      double f = basis_shape(terms_[k].basis, q);
      if (terms_[k].basis == KernelBasis::POLYNOMIAL) {
        double df;
        polynomial_shape(terms_[k].poly, q, f, df);
      }
      s += norm_[k] * f;
    }
    return s;
  }
  double shape_derivative(double q) const
  {
    if (single_) return 0.0 + norm0_ * basis_shape_derivative(basis0_, q);
    double s = 0.0;
    for (std::size_t k = 0; k < terms_.size(); ++k) {
      double df = basis_shape_derivative(terms_[k].basis, q);
      if (terms_[k].basis == KernelBasis::POLYNOMIAL) {
        double f;
        polynomial_shape(terms_[k].poly, q, f, df);
      }
      s += norm_[k] * df;
    }
    return s;
  }

  void shape_and_derivative(double q, double &s, double &ds) const
  {
    if (single_) {
      double f, df;
      basis_shape_and_derivative(basis0_, q, f, df);
      s = 0.0 + norm0_ * f, ds = 0.0 + norm0_ * df;
      return;
    }
    s = ds = 0.0;
    for (std::size_t k = 0; k < terms_.size(); ++k) {
      double f, df;
      if (terms_[k].basis == KernelBasis::POLYNOMIAL) polynomial_shape(terms_[k].poly, q, f, df);
      else basis_shape_and_derivative(terms_[k].basis, q, f, df);
      s += norm_[k] * f;
      ds += norm_[k] * df;
    }
  }

  static double support(double h) { return 2.0 * h; }
  double w(double r, double h) const
  {
    const double iH = 0.5 / h;
    return shape(r * iH) * iH * iH * iH;
  }
  double dw_dr(double r, double h) const { return dw_dr_ih(r, 0.5 / h); }
  // the same from iH = 0.5/h = 1/H, formed once per particle by a loop over its pairs
  double dw_dr_ih(double r, double iH) const
  {
    return shape_derivative(r * iH) * (iH * iH) * (iH * iH);
  }
  // dW/dh at fixed r (used by the Newton iteration for h and by tests).
  double dw_dh(double r, double h) const;
  // W and dW/dr together, for the neighbour loops.
  void w_and_dw_dr(double r, double h, double &w, double &dwdr) const;

  // Dehnen & Aly (2012) self-contribution correction W(0) -> W(0) * factor, factor =
  // 1 - a (N/100)^-b. Returns 1 when the kernel defines none.
  double self_factor(double nngb) const;
  bool has_self_correction() const { return self_a_ != 0.0; }
  double self_a() const { return self_a_; }
  double self_b() const { return self_b_; }

 private:
  std::string name_;
  std::vector<Term> terms_;
  std::vector<double> norm_;    // coefficient x normalisation of each term
  bool single_ = false;         // one term of a standard basis: shape() without the loop
  KernelBasis basis0_ = KernelBasis::WENDLAND_C4;
  double norm0_ = 0.0;
  double self_a_ = 0.0, self_b_ = 0.0;
  void finalise();
  void validate(const std::string &source) const;
};

}    // namespace HypDiff

#endif
