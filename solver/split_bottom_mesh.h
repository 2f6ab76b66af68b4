#pragma once

#include "solver/solver_parameters.h"

#include <deal.II/base/types.h>
#include <deal.II/grid/tria.h>

#include <vector>

namespace granflow::solver
{
/**
 * @brief Boundary ids of the generated split-bottom mesh (documented in meshes/README.md).
 * Points are (r, z).
 */
namespace boundary_id
{
constexpr dealii::types::boundary_id inner_wall   = 0; ///< r = R_i, static
constexpr dealii::types::boundary_id outer_wall   = 1; ///< r = R_o, rotating
constexpr dealii::types::boundary_id inner_bottom = 2; ///< z = 0, r < R_s, static
constexpr dealii::types::boundary_id outer_bottom = 3; ///< z = 0, r > R_s, rotating
constexpr dealii::types::boundary_id free_surface = 4; ///< z = H, traction free (u_z = 0)
constexpr dealii::types::boundary_id axis         = 5; ///< r = 0 (mesh files, R_i = 0), u_theta = 0
} // namespace boundary_id



/**
 * @brief Geometric step sizes that fill @p length with @p n cells, the first of size h0 and each
 * next one @p ratio times larger (sum h0 ratio^k = length).
 */
std::vector<double> graded_steps(double length, unsigned int n, double ratio);



/**
 * @brief Fill the (empty) @p triangulation with the r-z half plane of the cell: a
 * subdivided_hyper_rectangle graded towards the split (R_s, 0) in r and towards the bottom in z,
 * boundary ids as in boundary_id, then the global and split refinements of @p mesh.
 */
void make_split_bottom_mesh(dealii::Triangulation<2> &triangulation,
                            const CellGeometry       &geometry,
                            const MeshParameters     &mesh);



/**
 * @brief Refine once every locally owned active cell that has a vertex at the split (R_s, 0).
 */
void refine_at_split(dealii::Triangulation<2> &triangulation, const CellGeometry &geometry);

/** @brief Refine once every locally owned active cell with a vertex within @p tol of @p point. */
void refine_at_vertex(dealii::Triangulation<2> &triangulation,
                      const dealii::Point<2>   &point,
                      double                    tol);
} // namespace granflow::solver
