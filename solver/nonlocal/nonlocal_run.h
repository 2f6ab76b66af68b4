#pragma once

#include "solver/nonlocal/nonlocal_parameters.h"
#include "solver/nonlocal/nonlocal_solver.h"
#include "solver/run.h"
#include "solver/solver_parameters.h"

#include "core/parameter_input.h"

#include <deal.II/base/mpi.h>

namespace granflow::solver::nonlocal
{
/**
 * @brief `granflow solve` for Flow model = nonlocal (the run driver of solver/run.cc with the
 * model of solver/model/nonlocal.cc): the split-bottom cell of @p parameters
 * (geometry, mesh, operating point, rheology, output) with the nonlocal fluidity model in swirl
 * form, and the same run directory as the local solve: summary.json (written last),
 * shear_band.csv, convergence.csv (both residuals per step), solution.pvtu/.vtu (+ .h5/.xdmf)
 * with u_theta, g, omega, gdot, p, mu, mu_s, xi, g_loc, eta_s, I, original.prm and
 * parameters.prm. The iteration is configured by `subsection Nonlocal solver` of @p prm
 * (NonlocalSolverParameters; defaults if that subsection is not declared).
 *
 * @throws InputError for settings the nonlocal solver does not support (full mode, mechanical
 *         pressure, volume-fraction closure) and ComputationError if it does not converge.
 */
SolveReport solve_split_bottom_nonlocal(const SolverParameters         &parameters,
                                        const dealii::ParameterHandler &prm,
                                        const ParameterInput           &input,
                                        MPI_Comm                        communicator);

/** @brief The same with the nonlocal iteration parameters given explicitly. */
SolveReport solve_split_bottom_nonlocal(const SolverParameters         &parameters,
                                        const NonlocalSolverParameters &nonlocal,
                                        const dealii::ParameterHandler &prm,
                                        const ParameterInput           &input,
                                        MPI_Comm                        communicator);

/** @brief Declare everything the nonlocal solve reads: SolverParameters + Nonlocal solver. */
void declare_nonlocal_solve_parameters(dealii::ParameterHandler &prm);

/** @brief The floors of the pointwise model from the two parameter sets. */
FluidityFloors fluidity_floors(const rheology::RheologyParameters &rheology,
                               const NonlocalSolverParameters     &nonlocal);
} // namespace granflow::solver::nonlocal

namespace granflow::solver
{
/** @brief The nonlocal flow model with its iteration parameters given explicitly. */
std::unique_ptr<FlowModel> make_nonlocal_model(const SolverParameters                   &parameters,
                                               const nonlocal::NonlocalSolverParameters &nonlocal,
                                               MPI_Comm communicator);
} // namespace granflow::solver
