#pragma once

#include "solver/planar_cell.h"
#include "solver/solver_parameters.h"

#include <deal.II/base/types.h>
#include <deal.II/grid/tria.h>

namespace granflow::solver
{
/**
 * @brief Boundary ids of the generated planar mesh (meshes/README.md); points are (x, z). The
 * numbering mirrors the ring cell: the "static" ids carry -v/2, the "rotating" ones +v/2.
 */
namespace planar_boundary_id
{
constexpr dealii::types::boundary_id left_wall    = 0; ///< x = -L_x/2, v_y = -v/2
constexpr dealii::types::boundary_id right_wall   = 1; ///< x = +L_x/2, v_y = +v/2
constexpr dealii::types::boundary_id left_bottom  = 2; ///< z = 0, x < 0, v_y = -v/2
constexpr dealii::types::boundary_id right_bottom = 3; ///< z = 0, x > 0, v_y = +v/2
constexpr dealii::types::boundary_id free_surface = 4; ///< z = H, traction free
} // namespace planar_boundary_id



/**
 * @brief Fill the (empty) @p triangulation with the x-z section of the planar cell: a
 * subdivided_hyper_rectangle with 'Mesh/Radial cells' cells in x graded geometrically towards the
 * split x = 0 ('Radial grading'), mirror symmetric about x = 0 to the last bit, 'Vertical cells'
 * graded upwards from the bottom, boundary ids as in planar_boundary_id, then the global
 * refinements and the extra refinements of the cells at the split (0, 0).
 */
void make_planar_split_bottom_mesh(dealii::Triangulation<2> &triangulation,
                                   const PlanarCellGeometry &geometry,
                                   const MeshParameters     &mesh);
} // namespace granflow::solver
