/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: the one keyword parser of every style (issue 23 §4).

   A keyword means one thing in every style: its values come from one table (ENUMS in
   hypdiff_keywords.cpp, keyed by the keyword alone, not by the style), logical values go
   through LAMMPS' utils::logical (yes/no, on/off, true/false, 1/0), numbers through
   utils::numeric with a range named in the message, and a field is written NAME or d_NAME
   everywhere.  A keyword or value renamed by issue 23 stops with
     "Illegal <style> keyword 'old': renamed to 'new'"
   and an unknown keyword lists the keywords the style tried (recorded by is()).
------------------------------------------------------------------------- */

#ifndef LMP_HYPDIFF_KEYWORDS_H
#define LMP_HYPDIFF_KEYWORDS_H

#include "pointers.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {
namespace HypDiffKeywords {

  // a closed or open bound of a number keyword; finite values only
  struct Range {
    double lo, hi;
    bool lo_open, hi_open;
    std::string text() const;    // "> 0", ">= 1", "in [1e-14, 0.1]"
    bool contains(double v) const;
  };
  Range above(double lo);       // (lo, inf)
  Range at_least(double lo);    // [lo, inf)
  Range within(double lo, double hi);    // [lo, hi]

  // the values of an enumerated keyword (the table's entry; throws nothing, errors via LAMMPS)
  const std::vector<std::string> &enum_values(const std::string &keyword);
  // the table itself, for the doc test: keyword -> values
  const std::vector<std::pair<std::string, std::vector<std::string>>> &enum_table();
  // the renames of issue 23: style ("pair_style hypdiff/hydro", "fix hypdiff/diffusion", ...),
  // old keyword, new keyword (a value rename is "keyword value" -> "keyword value")
  struct Rename {
    const char *style, *old_name, *new_name, *note;
  };
  const std::vector<Rename> &renames();

  // a field name written NAME or prefix NAME (prefix "d_" or "d2_"): NAME
  std::string field_name(const char *arg, const char *prefix = "d_");

  class Parser : protected Pointers {
   public:
    // style = the command and style for messages, e.g. "fix hypdiff/diffusion"; first = index of
    // the first keyword in arg
    Parser(LAMMPS *lmp, std::string style, int narg, char **arg, int first);

    bool more() const { return iarg < narg; }
    const char *key() const { return arg[iarg]; }
    // the current keyword is kw (recorded for the unknown-keyword message)
    bool is(const char *kw);
    // n values must follow the keyword
    void need(int n);
    // the k-th value after the keyword (1 = first), checked
    const char *value(int k = 1);
    // consume the keyword and n values
    void skip(int n);
    int position() const { return iarg; }

    // each consumes the keyword and its value(s)
    bool logical();
    double number(const Range &r);
    int integer(int lo, int hi);
    // the index of the value in the keyword's table entry (enum_values(key()))
    int choice();
    std::string field(const char *prefix = "d_");

    // a number that may follow (e.g. cutoff auto [factor]): consumes it if present
    bool optional_number(double &v, const Range &r);

    // the current keyword is none of those tried: a rename error if it is renamed, else
    // "Unknown <style> keyword 'x' (allowed: ...)"
    [[noreturn]] void unknown();

    // a value check of a number read elsewhere (variables: v_name or a number)
    void check(const char *kw, const char *text, double v, const Range &r);

    const std::string style;

   private:
    int narg, iarg;
    char **arg;
    std::vector<std::string> tried;
    void renamed_value_check(const std::string &kw, const char *val);
  };

}    // namespace HypDiffKeywords
}    // namespace LAMMPS_NS

#endif
