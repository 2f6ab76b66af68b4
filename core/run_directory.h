#pragma once

#include "parameter_input.h"

#include <string>

namespace granflow
{
/**
 * @brief The output directory of one run: created on construction, every file written into it
 * atomically, and the run's own record kept (`original.prm` verbatim, `parameters.prm` with
 * every parameter including defaults).
 */
class RunDirectory
{
public:
  /** @brief Create @p path (and parents) if needed. @throws InputError if it cannot. */
  explicit RunDirectory(std::string path);

  /** @brief Path of a file @p name inside the directory. */
  std::string file(const std::string &name) const;

  /** @brief Write @p content to file @p name atomically (temp file + rename). */
  void write(const std::string &name, const std::string &content) const;

  /**
   * @brief Keep the input: the parameter file as given (plus the --set overrides, as comments)
   * in `original.prm`, and the full parameter set in use in `parameters.prm`.
   */
  void record_parameters(const ParameterInput &input, const dealii::ParameterHandler &prm) const;

  /** @brief The directory path. */
  const std::string &path() const { return directory; }

private:
  std::string directory;
};
} // namespace granflow
