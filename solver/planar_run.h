#pragma once

#include "solver/run.h"
#include "solver/shear_band.h"
#include "solver/solver_parameters.h"
#include "solver/swirl_solver.h"

#include "core/parameter_input.h"

#include <deal.II/base/mpi.h>

#include <memory>
#include <string>
#include <vector>

namespace granflow::solver
{
/**
 * @brief The solver of the planar (linear) split-bottom cell (Ch. 6, Fig. 6.1), set up from
 * @p parameters (Cell = planar): Cartesian SwirlSolver for v_y(x, z) on the mesh of
 * make_planar_split_bottom_mesh(), walls and bottom at sign(x) v/2, free surface traction free,
 * eta_s of the rheology block with the lithostatic pressure p(z) = rho_p phi g (H - z), the "+v/2"
 * boundaries as "rotating" ones for the forces. Mesh and DoFs are set up; call solve().
 * @throws InputError for options the planar cell does not support (full mode, nonlocal
 * rheology, the volume-fraction closure).
 */
std::unique_ptr<SwirlSolver> make_planar_solver(const SolverParameters &parameters,
                                                MPI_Comm                communicator);



/**
 * @brief `granflow solve` for Cell = planar: solve the planar cell and write the run directory as
 * solve_split_bottom() does (summary.json last, shear_band.csv with R_c = x_c, convergence.csv,
 * solution.pvtu/.vtu [+ .h5/.xdmf], original.prm, parameters.prm). summary.json reports the wall
 * shear forces per unit length in y [N/m] instead of torques.
 * @throws ComputationError if the nonlinear solver does not converge
 */
SolveReport solve_planar_split_bottom(const SolverParameters         &parameters,
                                      const dealii::ParameterHandler &prm,
                                      const ParameterInput           &input,
                                      MPI_Comm                        communicator);
} // namespace granflow::solver
