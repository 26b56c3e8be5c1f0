#pragma once

#include <sstream>
#include <string>

namespace hottear::micro
{
  /**
   * A number as messages show it: 10 significant digits, enough to tell
   * nearby values apart and short enough to read ("0.0005", not
   * "0.00050000000000000001").
   */
  inline std::string
  format_number(const double value)
  {
    std::ostringstream s;
    s.precision(10);
    s << value;
    return s.str();
  }
} // namespace hottear::micro
