#ifndef HOTTEAR_MACRO_BASE_PARAMETER_CHECKS_H
#define HOTTEAR_MACRO_BASE_PARAMETER_CHECKS_H

// The always-on checks and formatting shared by the macro scene sections
// (Thermal, Mechanics, Feeding): one wording of each message everywhere.

#include <deal.II/base/utilities.h>

#include <macro/base/exceptions.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace hottear::macro::parameter_checks
{
  /** A value as the scene entry's default or in a message (12 significant digits). */
  inline std::string
  str(const double value)
  {
    std::ostringstream out;
    out.precision(12);
    out << value;
    return out.str();
  }

  /** "1, 2, 3" -> {1, 2, 3} (boundary ids). */
  inline std::vector<unsigned int>
  parse_ids(const std::string &text)
  {
    std::vector<unsigned int> ids;
    for (const int id :
         dealii::Utilities::string_to_int(dealii::Utilities::split_string_list(text)))
      ids.push_back(static_cast<unsigned int>(id));
    return ids;
  }

  /** Throws InputError naming @p entry unless @p value is finite and > 0. */
  inline void
  require_positive(const std::string &entry, const double value, const std::string &unit)
  {
    if (!(value > 0.) || !std::isfinite(value))
      throw InputError(entry + " = " + str(value) + ": it must be positive (" + unit + ")");
  }

  /** Throws InputError naming @p entry unless @p value is finite and >= 0. */
  inline void
  require_non_negative(const std::string &entry, const double value, const std::string &unit)
  {
    if (!(value >= 0.) || !std::isfinite(value))
      throw InputError(entry + " = " + str(value) + ": it must be non-negative (" + unit + ")");
  }

  /** Throws InputError naming @p entry unless 0 < @p value < 1. */
  inline void
  require_fraction(const std::string &entry, const double value)
  {
    if (!(value > 0. && value < 1.))
      throw InputError(entry + " = " + str(value) +
                       ": a solid fraction strictly between 0 and 1 is needed");
  }
} // namespace hottear::macro::parameter_checks

#endif
