#pragma once

#include "parameter_input.h"

#include <mpi.h>

#include <functional>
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

  /**
   * @brief Move the complete results of a run from @p staging (a folder the run wrote them to)
   * into this directory, so a run killed before the end leaves the previous results intact.
   * Order: the old @p marker (e.g. `summary.json`, whose presence marks a complete run) is
   * removed first, then the old files for which @p is_result holds and that @p staging does not
   * replace, then every staged file is renamed into place (each rename is atomic), @p marker
   * last, and @p staging is removed. A crash in between leaves whole files and no @p marker.
   */
  void replace_results(const RunDirectory                             &staging,
                       const std::string                              &marker,
                       const std::function<bool(const std::string &)> &is_result) const;

  /** @brief The directory path. */
  const std::string &path() const { return directory; }

private:
  std::string directory;
};



/**
 * @brief Start a run whose results must replace those of an earlier run in @p output all at once:
 * returns the hidden folder `.incomplete/` of @p output (emptied of what a killed run left), to
 * which the run writes everything; commit_staged_results() moves it into place. Collective.
 */
RunDirectory begin_staged_results(const RunDirectory &output, MPI_Comm comm);



/**
 * @brief Wait until every rank has written its part to @p staging, then (rank 0) move the results
 * into @p output with RunDirectory::replace_results: `summary.json` last, stale result files
 * (`.csv`, `.json`, `.vtu`, `.pvtu`, `.h5`, `.xdmf` the new run did not write) removed, other
 * files (logs) kept. Collective.
 */
void commit_staged_results(const RunDirectory &output, const RunDirectory &staging, MPI_Comm comm);
} // namespace granflow
