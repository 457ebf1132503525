/* ----------------------------------------------------------------------
   SPH-HYPDIFF: SPH smoothing kernels (see hypdiff_kernel.h for the convention).
------------------------------------------------------------------------- */

#include "hypdiff_kernel.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace HypDiff {

namespace {
constexpr double PI = 3.14159265358979323846;
}    // namespace

const std::vector<std::string> &kernel_basis_names()
{
  static const std::vector<std::string> names = {"cubic", "quintic", "wendland/c2", "wendland/c4",
                                                 "wendland/c6"};
  return names;
}

KernelBasis kernel_basis_from_name(const std::string &name)
{
  const auto &names = kernel_basis_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<KernelBasis>(i);
  std::string allowed;
  for (const auto &n : names) allowed += (allowed.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown kernel '" + name + "' (allowed: " + allowed + ")");
}

double basis_norm_3d(KernelBasis b)
{
  switch (b) {
    case KernelBasis::CUBIC_M4:
      return 8.0 / PI;
    case KernelBasis::QUINTIC_M6:
      return 2187.0 / (40.0 * PI);
    case KernelBasis::WENDLAND_C2:
      return 21.0 / (2.0 * PI);
    case KernelBasis::WENDLAND_C4:
      return 495.0 / (32.0 * PI);
    case KernelBasis::WENDLAND_C6:
      return 1365.0 / (64.0 * PI);
    case KernelBasis::POLYNOMIAL:
      return 0.0;    // per term, from its coefficients (polynomial_norm_3d)
  }
  return 0.0;
}

double polynomial_norm_3d(const std::vector<double> &c)
{
  // 4 pi sigma int_0^1 f q^2 dq = 1 with f = sum_n c_n q^n
  double m = 0.0;
  for (std::size_t n = 0; n < c.size(); ++n) m += c[n] / (n + 3.0);
  return 1.0 / (4.0 * PI * m);
}

Kernel Kernel::from_name(const std::string &name)
{
  Kernel k;
  k.name_ = name;
  k.terms_.push_back({kernel_basis_from_name(name), 1.0});
  // Dehnen & Aly (2012) self-contribution fits; C2 reproduces gasoline's "1-0.0454684 at Ns=64",
  // C4 is ChaNGa's smooth.h value, C6 is the published fit.
  switch (k.terms_[0].basis) {
    case KernelBasis::WENDLAND_C2:
      k.self_a_ = 0.0294, k.self_b_ = 0.977;
      break;
    case KernelBasis::WENDLAND_C4:
      k.self_a_ = 0.01342, k.self_b_ = 1.579;
      break;
    case KernelBasis::WENDLAND_C6:
      k.self_a_ = 0.0116, k.self_b_ = 2.236;
      break;
    default:
      break;
  }
  k.finalise();
  return k;
}

Kernel Kernel::from_file(const std::string &path)
{
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open kernel file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return from_text(ss.str(), path);
}

Kernel Kernel::from_text(const std::string &text, const std::string &source)
{
  Kernel k;
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  bool have_self = false;
  auto fail = [&](const std::string &msg) {
    throw std::runtime_error(source + ":" + std::to_string(lineno) + ": " + msg);
  };
  auto number = [&](std::istringstream &ls, const char *what) {
    std::string tok;
    if (!(ls >> tok)) fail(std::string("missing ") + what);
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(tok, &used);
    } catch (const std::exception &) {
      used = 0;
    }
    if (used != tok.size() || !std::isfinite(v)) fail(std::string("bad ") + what + " '" + tok + "'");
    return v;
  };
  while (std::getline(in, line)) {
    ++lineno;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream ls(line);
    std::string key;
    if (!(ls >> key)) continue;
    if (key == "name") {
      if (!(ls >> k.name_)) fail("missing kernel name after 'name'");
    } else if (key == "basis") {
      std::string b;
      if (!(ls >> b)) fail("missing basis kernel after 'basis'");
      KernelBasis basis;
      try {
        basis = kernel_basis_from_name(b);
      } catch (const std::invalid_argument &e) {
        fail(e.what());
      }
      k.terms_.push_back({basis, number(ls, "coefficient")});
    } else if (key == "polynomial") {
      // polynomial a c0 c1 ... cn: a normalised term a W with W proportional to sum_n c_n q^n
      Term t{KernelBasis::POLYNOMIAL, number(ls, "coefficient")};
      std::string tok;
      while (ls >> tok) {
        std::istringstream one(tok);
        t.poly.push_back(number(one, "polynomial coefficient"));
      }
      if (t.poly.size() < 2) fail("a polynomial term needs its coefficient and at least c0 c1");
      double m = 0.0;
      for (std::size_t n = 0; n < t.poly.size(); ++n) m += t.poly[n] / (n + 3.0);
      if (!(m > 0.0)) fail("the polynomial has no positive volume integral (int f q^2 dq <= 0)");
      k.terms_.push_back(t);
    } else if (key == "self_correction") {
      k.self_a_ = number(ls, "self_correction a");
      k.self_b_ = number(ls, "self_correction b");
      have_self = true;
    } else {
      fail("unknown keyword '" + key + "' (allowed: name, basis, polynomial, self_correction)");
    }
    std::string extra;
    if (ls >> extra) fail("unexpected '" + extra + "' at end of line");
  }
  lineno = 0;
  if (k.terms_.empty()) fail("no 'basis' line");
  if (k.name_.empty()) k.name_ = source;
  if (!have_self && k.terms_.size() == 1 && k.terms_[0].basis != KernelBasis::POLYNOMIAL) {
    Kernel std_kernel = from_name(kernel_basis_names()[static_cast<int>(k.terms_[0].basis)]);
    k.self_a_ = std_kernel.self_a_, k.self_b_ = std_kernel.self_b_;
  }
  k.finalise();
  k.validate(source);
  return k;
}

void Kernel::finalise()
{
  norm_.clear();
  for (const auto &t : terms_)
    norm_.push_back(t.coefficient *
                    (t.basis == KernelBasis::POLYNOMIAL ? polynomial_norm_3d(t.poly) : basis_norm_3d(t.basis)));
  single_ = terms_.size() == 1 && terms_[0].basis != KernelBasis::POLYNOMIAL;
  if (single_) basis0_ = terms_[0].basis, norm0_ = norm_[0];
}

void Kernel::validate(const std::string &source) const
{
  double sum = 0.0;
  for (const auto &t : terms_) sum += t.coefficient;
  if (std::fabs(sum - 1.0) > 1e-10)
    throw std::runtime_error(source + ": basis coefficients sum to " + std::to_string(sum) +
                             ", must sum to 1 (each basis kernel is normalised)");
  // A usable SPH kernel must be positive at the centre and decrease monotonically; test on a grid.
  // The tolerance admits the round-off of fitted polynomials (|f| ~ 1e-13 near q = 1).
  double prev = shape(0.0);
  if (!(prev > 0.0)) throw std::runtime_error(source + ": kernel is not positive at r = 0");
  const double tol = 1e-11 * shape(0.0);
  double f1, df1;
  shape_and_derivative(1.0 - 1e-12, f1, df1);
  if (std::fabs(f1) > tol)
    throw std::runtime_error(source + ": kernel does not vanish at the support radius (f(1) = " +
                             std::to_string(f1 / shape(0.0)) + " f(0))");
  for (int i = 1; i <= 1000; ++i) {
    const double q = i / 1000.0;
    const double s = shape(q);
    if (s > prev + tol || s < -tol)
      throw std::runtime_error(source + ": kernel is not monotonically decreasing and non-negative"
                               " (at q = " + std::to_string(q) + ")");
    prev = s;
  }
  if (self_a_ < 0.0 || self_a_ >= 1.0)
    throw std::runtime_error(source + ": self_correction a must be in [0,1)");
}



double Kernel::dw_dh(double r, double h) const
{
  // W = s(q)/H^3 with q = r/H, H = 2h:  dW/dH = -(3 s + q s')/H^4,  dW/dh = 2 dW/dH
  const double H = 2.0 * h;
  const double q = r / H;
  return -2.0 * (3.0 * shape(q) + q * shape_derivative(q)) / (H * H * H * H);
}

void Kernel::w_and_dw_dr(double r, double h, double &w, double &dwdr) const
{
  const double H = 2.0 * h;
  const double iH = 1.0 / H;
  const double q = r * iH;
  const double iH3 = iH * iH * iH;
  w = shape(q) * iH3;
  dwdr = shape_derivative(q) * iH3 * iH;
}

double Kernel::self_factor(double nngb) const
{
  if (self_a_ == 0.0) return 1.0;
  return 1.0 - self_a_ * std::pow(nngb / 100.0, -self_b_);
}

}    // namespace HypDiff
