#pragma once

#include "solver/linear_algebra.h"
#include "solver/shear_band.h"
#include "solver/solver_parameters.h"

#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/vector.h>

#include <string>
#include <vector>

namespace granflow::solver
{
class Cell;

/**
 * @brief The cell-wise refinement indicator 'Mesh/Adaptive refinement/Indicator' of the
 * out-of-plane velocity @p u (u_theta or v_y, ghosted) on @p dofs: one entry per active cell of
 * the triangulation, set on the locally owned cells (0 elsewhere). Collective.
 *  - kelly: KellyErrorEstimator of u, zero normal derivative on the cell's free surface;
 *  - strain rate: h_K (rms of gdot over K), gdot of the cell (Eq. 2.4): a velocity difference;
 *  - band: max - min over K of the normalised velocity (omega or v_y / v) at the Gauss-Lobatto
 *    points of the element (vertices included).
 */
dealii::Vector<float> refinement_indicator(AdaptiveRefinementParameters::Indicator indicator,
                                           const Cell                             &cell,
                                           const dealii::DoFHandler<2>            &dofs,
                                           const dealii::Mapping<2>               &mapping,
                                           const LA::MPI::Vector                  &u);



/** @brief How the active cells sit relative to the band (refinement.csv). */
struct BandCells
{
  unsigned int in_band       = 0; ///< cells whose centre has |x - R_c(z)| < W(z)
  double       density_ratio = 0; ///< cells per area inside the band / outside it [-]
};

/**
 * @brief Count the active cells inside the band of @p bands (R_c, W interpolated at the
 * height of each cell centre; heights without a band count as outside). Collective.
 */
BandCells count_band_cells(const dealii::Triangulation<2>  &triangulation,
                           const std::vector<ShearBandRow> &bands,
                           MPI_Comm                         communicator);



/** @brief One row of refinement.csv of an adaptive run. */
struct AdaptiveCycle
{
  unsigned int              cycle             = 0;
  unsigned int              n_cells           = 0;
  unsigned int              n_dofs            = 0;
  unsigned int              newton_iterations = 0;
  double                    h_min             = 0; ///< [m]
  double                    torque            = 0; ///< rotating boundary [N m] (planar: [N/m])
  std::vector<ShearBandRow> bands;                 ///< at H/4, H/2, 3H/4, H
  BandCells                 band_cells;
  double                    wall_time = 0; ///< this cycle: refinement, solve, output [s]
  double                    elapsed   = 0; ///< since the start of the run [s]
};

/** @brief refinement.csv of an adaptive run: a units line, the header, one row per cycle. */
std::string adaptive_refinement_csv(const std::vector<AdaptiveCycle> &cycles);
} // namespace granflow::solver
