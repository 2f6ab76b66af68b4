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
 * @brief The planar analogue of extract_shear_bands(): at the heights z = H k / n_heights,
 * k = 1..n_heights, sample v_y / v on @p n_across uniform points in [-L_x/2, L_x/2] and fit
 * A + B erf((x - x_c)/W) (Eq. 2.28 with x for r). The rows keep the ring columns: R_c holds the
 * band centre x_c (0 at the split), A and B refer to v_y / v (A = 0, B = 1/2 for the full jump),
 * gdot_max is the largest |grad v_y| / 2 (Eq. 2.4). Collective; every rank gets all rows.
 */
std::vector<ShearBandRow> extract_planar_shear_bands(const dealii::DoFHandler<2> &dof_handler,
                                                     const dealii::Mapping<2>    &mapping,
                                                     const LA::MPI::Vector       &v_y,
                                                     const PlanarCellGeometry    &geometry,
                                                     unsigned int                 n_heights,
                                                     unsigned int                 n_across,
                                                     const std::function<double(double)> &pressure,
                                                     const rheology::ShearViscosity &viscosity);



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
