#pragma once

// A shipped parameter file as the solver tests run it (tests/solver, tests/planar): included by
// test sources compiled with GRANFLOW_SOURCE_DIR and GRANFLOW_TEST_OUTPUT_DIR defined.
#include "core/parameter_input.h"
#include "solver/solver_parameters.h"
#include "solver/split_bottom_run.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

namespace granflow::test
{
/**
 * @brief The parameters of parameter_files/@p file with @p overrides, quiet and without field
 * files, the output in the test's build tree (directory @p name).
 */
struct Case
{
  dealii::ParameterHandler prm;
  ParameterInput           input;
  solver::SolverParameters parameters;

  Case(const std::string &file, std::vector<std::string> overrides, const std::string &name)
  {
    solver::SolverParameters::declare_parameters(prm);
    input.parameter_file = std::string(GRANFLOW_SOURCE_DIR) + "/parameter_files/" + file;
    overrides.push_back("Output/Directory=" + std::string(GRANFLOW_TEST_OUTPUT_DIR) + "/" + name);
    overrides.push_back("Output/Quiet=true");
    overrides.push_back("Output/Write fields=false");
    input.overrides = overrides;
    read_parameters(prm, input);
    parameters.parse_parameters(prm);
  }

  /** @brief `granflow solve` of these parameters (the run driver, any cell and flow model). */
  solver::SolveReport solve(MPI_Comm comm = MPI_COMM_WORLD)
  {
    return solver::solve_split_bottom(parameters, prm, input, comm);
  }
};
} // namespace granflow::test
