#pragma once

// JSON text of single values, for the summary and sweep files.

#include <cmath>
#include <sstream>
#include <string>

namespace hottear::coupling
{
  /** @p text as a JSON string (quotes and backslashes escaped). */
  inline std::string
  json_string(const std::string &text)
  {
    std::string quoted = "\"";
    for (const char c : text)
    {
      if (c == '"' || c == '\\')
        quoted += '\\';
      quoted += c;
    }
    return quoted + "\"";
  }

  /** @p value with 15 significant digits; null when it is not finite (JSON has no NaN). */
  inline std::string
  json_number(const double value)
  {
    if (!std::isfinite(value))
      return "null";
    std::ostringstream s;
    s.precision(15);
    s << value;
    return s.str();
  }
} // namespace hottear::coupling
