#pragma once

#include "solver/flow_solver.h"
#include "solver/model/flow_model.h"
#include "solver/shear_band.h"
#include "solver/solver_parameters.h"

#include "core/parameter_input.h"

#include <deal.II/base/mpi.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace granflow::solver
{
/**
 * @brief What one `granflow solve` produced (also returned to tests and the refinement study).
 */
struct SolveReport
{
  SolveStatistics           statistics;
  Torques                   torques;
  std::vector<ShearBandRow> bands;
  unsigned int              n_cells             = 0;
  unsigned int              n_dofs              = 0;
  unsigned int              mpi_ranks           = 1;
  unsigned int              pressure_iterations = 0; ///< volume-fraction closure iterations
  double                    h_min               = 0.0;
  double                    wall_time           = 0.0;
  double                    bottom_pressure     = 0.0;
};



/**
 * @brief `granflow solve` for every cell x flow model: the cell of 'Cell' (make_cell()) with the
 * flow model of 'Flow model' (create_flow_model()); writes the run directory (summary.json last,
 * shear_band.csv, convergence.csv, solution.pvtu/.vtu, solution.h5/.xdmf, original.prm,
 * parameters.prm). Result files of an earlier run in the same directory are removed first, so a
 * failed run leaves none that look valid.
 *
 * @param[in] prm   the ParameterHandler the parameters were read from (for parameters.prm)
 * @param[in] input the file and overrides as given (for original.prm)
 * @throws ComputationError if the nonlinear solver does not converge
 */
SolveReport solve_split_bottom(const SolverParameters         &parameters,
                               const dealii::ParameterHandler &prm,
                               const ParameterInput           &input,
                               MPI_Comm                        communicator);



/**
 * @brief The run driver (solver/run.cc) with the flow model @p model (not yet set up) instead of
 * the registered one: staging, parameter record, the solve, failed_convergence.csv on failure,
 * fields, shear_band.csv, the cell's velocity profiles, convergence.csv and summary.json
 * (common part + the cell's and the model's entries, written last).
 */
SolveReport run_solve(const SolverParameters         &parameters,
                      std::unique_ptr<FlowModel>      model,
                      const dealii::ParameterHandler &prm,
                      const ParameterInput           &input,
                      MPI_Comm                        communicator);


/** @brief One solve of a refinement study: the parameters of the level (mesh, directory). */
using LevelSolve = std::function<SolveReport(const SolverParameters &level)>;

/**
 * @brief `granflow refine`: @p levels solves with 0, 1, ..., levels-1 extra global refinements,
 * each in `level_K/`, and `refinement.csv` with one row per level and the observed orders.
 * Each level is solved by @p solve; the overload without it uses solve_split_bottom() (every
 * cell and flow model).
 */
std::vector<SolveReport> refine_split_bottom(const SolverParameters         &parameters,
                                             const dealii::ParameterHandler &prm,
                                             const ParameterInput           &input,
                                             unsigned int                    levels,
                                             MPI_Comm                        communicator,
                                             const LevelSolve               &solve);

/** @brief The same with solve_split_bottom() for every level. */
std::vector<SolveReport> refine_split_bottom(const SolverParameters         &parameters,
                                             const dealii::ParameterHandler &prm,
                                             const ParameterInput           &input,
                                             unsigned int                    levels,
                                             MPI_Comm                        communicator);
} // namespace granflow::solver
