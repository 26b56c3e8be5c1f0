#pragma once

#include <stdexcept>
#include <string>

namespace hottear::micro
{
  /**
   * Error in what the user supplied: a parameter value, a nuclei file, a
   * combination of entries. The message names the offending entry or file,
   * shows the value and says what is allowed.
   */
  class InputError : public std::runtime_error
  {
  public:
    explicit InputError(const std::string &message) : std::runtime_error(message) {}
  };

  /**
   * The tessellation could not produce a valid grain network from valid
   * input (a degeneracy the code does not resolve). Carries the grain or
   * vertex concerned in its message.
   */
  class TessellationError : public std::runtime_error
  {
  public:
    explicit TessellationError(const std::string &message) : std::runtime_error(message) {}
  };
} // namespace hottear::micro
