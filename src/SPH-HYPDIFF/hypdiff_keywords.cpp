/* ----------------------------------------------------------------------
   SPH-HYPDIFF: the one keyword parser of every style (see hypdiff_keywords.h).
------------------------------------------------------------------------- */

#include "hypdiff_keywords.h"

#include "error.h"
#include "utils.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace LAMMPS_NS::HypDiffKeywords;

namespace {

// Every enumerated keyword of every style, keyed by the keyword alone: a keyword that two styles
// share has one value set.  The order of the values is the index choice() returns.
const std::vector<std::pair<std::string, std::vector<std::string>>> ENUMS = {
    // operators: the same two values wherever an operator is chosen
    {"gradient", {"sph", "lesph"}},          // pair styles, compute hypdiff/gradient
    {"recon_gradient", {"sph", "lesph"}},    // fix hypdiff/diffusion: the reconstruction slope
    {"diss_gradient", {"sph", "lesph"}},     // fix hypdiff/diffusion: the Eq. 11 geometry
    {"hdef", {"smooth", "count"}},
    {"density", {"number", "mass"}},           // pair styles (engine)
    {"mode", {"hyperbolic", "parabolic"}},     // fix hypdiff/diffusion, compute hypdiff/error
    {"align", {"field", "fixed", "isotropic"}},
    {"bzero", {"none", "isotropic"}},
    {"dtensor", {"harmonic", "mean", "own"}},
    {"volume", {"rhoj", "rhoi"}},
    {"pairs", {"auto", "full", "compact", "shared", "fused"}},
    {"pair_density", {"harmonic", "own"}},
    {"divergence", {"sum", "conjugate"}},
    {"vdiss", {"min", "sound", "signal", "kappa"}},
    {"diss_select", {"all", "extrema"}},
    {"sts", {"none", "rkl2"}},
    {"av_switch", {"balsara", "none", "gasoline2"}},
    {"resist_speed", {"cross", "fast"}},
    {"mhd_energy", {"exact", "gdsph"}},
    {"dt", {"auto", "fixed"}},    // fix hypdiff/fluid
    {"axis", {"x", "y", "z"}},    // compute hypdiff/error
};

// issue 23 §4: the old spellings; "kw value" entries rename a value of that keyword
const std::vector<Rename> RENAMES = {
    {"pair_style hypdiff/hydro", "balsara", "av_switch", " (balsara yes = av_switch balsara, no = av_switch none)"},
    {"fix hypdiff/diffusion", "alpha", "diss_alpha", ""},
    {"fix hypdiff/diffusion", "beta", "diss_beta", ""},
    {"fix hypdiff/diffusion", "dtensor pair", "dtensor harmonic", ""},
    {"fix hypdiff/diffusion", "diss_gradient kernel", "diss_gradient sph", ""},
    {"fix hypdiff/diffusion", "diss_gradient pair", "diss_gradient lesph", ""},
    {"compute hypdiff/error", "model", "mode", ""},
    {"compute hypdiff/error", "kappa", "kappa_par", ""},
    {"compute hypdiff/gradient", "operator", "gradient", " (operator pair: leave it out, the pair style's gradient is the default)"},
};

std::string join(const std::vector<std::string> &v)
{
  std::string s;
  for (const auto &x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::string num_text(double v) { return fmt::format("{}", v); }

// a rename's style is the command and style ("compute hypdiff/error"); the parser's may go on
// with a positional word ("compute hypdiff/error slab")
bool style_matches(const std::string &style, const char *rename_style)
{
  const size_t n = strlen(rename_style);
  return style.compare(0, n, rename_style) == 0 && (style.size() == n || style[n] == ' ');
}

}    // namespace

/* ---------------------------------------------------------------------- */

std::string Range::text() const
{
  if (std::isinf(hi)) return (lo_open ? "> " : ">= ") + num_text(lo);
  return fmt::format("in {}{}, {}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
}

bool Range::contains(double v) const
{
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

Range HypDiffKeywords::above(double lo) { return {lo, INFINITY, true, true}; }
Range HypDiffKeywords::at_least(double lo) { return {lo, INFINITY, false, true}; }
Range HypDiffKeywords::within(double lo, double hi) { return {lo, hi, false, false}; }

const std::vector<std::pair<std::string, std::vector<std::string>>> &HypDiffKeywords::enum_table()
{
  return ENUMS;
}

const std::vector<std::string> &HypDiffKeywords::enum_values(const std::string &keyword)
{
  for (const auto &e : ENUMS)
    if (e.first == keyword) return e.second;
  static const std::vector<std::string> none;
  return none;
}

const std::vector<Rename> &HypDiffKeywords::renames() { return RENAMES; }

std::string HypDiffKeywords::field_name(const char *arg, const char *prefix)
{
  const size_t n = strlen(prefix);
  return strncmp(arg, prefix, n) == 0 ? std::string(arg + n) : std::string(arg);
}

/* ---------------------------------------------------------------------- */

Parser::Parser(LAMMPS *lmp, std::string style_, int narg_, char **arg_, int first) :
    Pointers(lmp), style(std::move(style_)), narg(narg_), iarg(first), arg(arg_)
{
}

bool Parser::is(const char *kw)
{
  tried.emplace_back(kw);
  return strcmp(arg[iarg], kw) == 0;
}

void Parser::need(int n)
{
  if (iarg + n + 1 > narg) utils::missing_cmd_args(FLERR, fmt::format("{} {}", style, arg[iarg]), error);
}

const char *Parser::value(int k)
{
  need(k);
  return arg[iarg + k];
}

void Parser::skip(int n)
{
  iarg += n + 1;
  tried.clear();    // the next keyword's own list
}

bool Parser::logical()
{
  const bool v = utils::logical(FLERR, value(1), false, lmp);
  skip(1);
  return v;
}

void Parser::check(const char *kw, const char *text, double v, const Range &r)
{
  if (!r.contains(v)) error->all(FLERR, "{} {} must be {}, got {}", style, kw, r.text(), text);
}

double Parser::number(const Range &r)
{
  const char *text = value(1);
  const double v = utils::numeric(FLERR, text, false, lmp);
  check(arg[iarg], text, v, r);
  skip(1);
  return v;
}

bool Parser::optional_number(double &v, const Range &r)
{
  if (iarg >= narg || !utils::is_double(arg[iarg])) return false;
  v = utils::numeric(FLERR, arg[iarg], false, lmp);
  if (!r.contains(v)) error->all(FLERR, "{}: the value {} must be {}", style, arg[iarg], r.text());
  ++iarg;
  tried.clear();
  return true;
}

int Parser::integer(int lo, int hi)
{
  const char *text = value(1);
  if (!utils::is_integer(text))
    error->all(FLERR, "{} {} must be an integer in [{}, {}], got {}", style, arg[iarg], lo, hi, text);
  const bigint v = utils::bnumeric(FLERR, text, false, lmp);
  if (v < lo || v > hi)
    error->all(FLERR, "{} {} must be an integer in [{}, {}], got {}", style, arg[iarg], lo, hi, text);
  skip(1);
  return static_cast<int>(v);
}

void Parser::renamed_value_check(const std::string &kw, const char *val)
{
  const std::string old = kw + " " + val;
  for (const auto &r : RENAMES)
    if (style_matches(style, r.style) && old == r.old_name)
      error->all(FLERR, "Illegal {} value '{}': renamed to '{}'{}", style, old, r.new_name, r.note);
}

int Parser::choice()
{
  const std::string kw = arg[iarg];
  const auto &values = enum_values(kw);
  if (values.empty()) error->all(FLERR, "{} {}: not an enumerated keyword (internal error)", style, kw);
  const char *val = value(1);
  for (size_t k = 0; k < values.size(); ++k)
    if (values[k] == val) {
      skip(1);
      return static_cast<int>(k);
    }
  renamed_value_check(kw, val);
  error->all(FLERR, "{} {}: unknown value '{}' (allowed: {})", style, kw, val, join(values));
}

std::string Parser::field(const char *prefix)
{
  const std::string name = field_name(value(1), prefix);
  skip(1);
  return name;
}

void Parser::unknown()
{
  const std::string kw = arg[iarg];
  for (const auto &r : RENAMES)
    if (style_matches(style, r.style) && kw == r.old_name)
      error->all(FLERR, "Illegal {} keyword '{}': renamed to '{}'{}", style, kw, r.new_name, r.note);
  error->all(FLERR, "Unknown {} keyword '{}' (allowed: {})", style, kw, join(tried));
}
