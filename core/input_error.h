#pragma once

#include <stdexcept>
#include <string>

namespace granflow
{
/**
 * @brief Error in user input (parameter file, command-line value, input file).
 *
 * Thrown for everything a user can fix by changing the input. The command line turns it into
 * a one-paragraph message on stderr and a non-zero exit code; the message names the parameter,
 * the offending value and the allowed range.
 */
class InputError : public std::runtime_error
{
public:
  explicit InputError(const std::string &message)
      : std::runtime_error(message)
  {
  }
};



/**
 * @brief A computation that did not reach its goal (e.g. a nonlinear solver that did not
 * converge). The command line exits non-zero; no result file is left looking valid.
 */
class ComputationError : public std::runtime_error
{
public:
  explicit ComputationError(const std::string &message)
      : std::runtime_error(message)
  {
  }
};
} // namespace granflow
