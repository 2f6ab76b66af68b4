#pragma once

#include "core/parameter_input.h"

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

namespace granflow
{
/**
 * @brief Where a relative path in a parameter file points.
 *
 * One rule for every command: a relative *input* path (a file, a glob or a comma-separated list
 * of files or run directories) given in the parameter file is relative to the folder of that
 * parameter file, so a `.prm` travels with its data and the shipped files can name each other
 * (`../output/...`, `split_bottom_planar.prm`). The same entry given with `--set` on the command
 * line is relative to the working directory, as everything typed in a shell is. Output
 * directories are relative to the working directory (as in ASPECT and LAMMPS).
 */
enum class PathKind
{
  /** One file or a glob pattern. */
  input,
  /** A comma-separated list of files or directories. */
  input_list
};

/** @brief A path-valued parameter: its full name "Section/Sub/Name" and kind. */
struct PathEntry
{
  std::string entry;
  PathKind    kind;
};

/**
 * @brief Make every relative input path of @p entries absolute in @p prm, by the rule above.
 * Empty values stay empty. Called after read_parameters(), before the command parses.
 */
void resolve_input_paths(dealii::ParameterHandler     &prm,
                         const ParameterInput         &input,
                         const std::vector<PathEntry> &entries);

/** @brief @p path made absolute against @p base (unchanged if already absolute or empty). */
std::string absolute_against(const std::string &path, const std::string &base);
} // namespace granflow
