#include "solver/split_bottom_mesh.h"

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria_accessor.h>
#include <deal.II/grid/tria_iterator.h>

#include <algorithm>
#include <cmath>

namespace granflow::solver
{
std::vector<double> graded_steps(const double length, const unsigned int n, const double ratio)
{
  std::vector<double> steps(n);
  const double        h0  = std::abs(ratio - 1.0) < 1e-12
                                ? length / n
                                : length * (ratio - 1.0) / (std::pow(ratio, n) - 1.0);
  double              sum = 0.0;
  for (unsigned int k = 0; k < n; ++k)
  {
    steps[k] = h0 * std::pow(ratio, k);
    sum += steps[k];
  }
  // Remove round-off so the last vertex lands exactly on the boundary.
  for (auto &h : steps)
    h *= length / sum;
  return steps;
}



void make_split_bottom_mesh(dealii::Triangulation<2> &triangulation,
                            const CellGeometry       &geometry,
                            const MeshParameters     &mesh)
{
  const double R_i = geometry.inner_radius, R_o = geometry.outer_radius,
               R_s = geometry.split_radius, H = geometry.filling_height;

  // Cells on either side of the split in proportion to the lengths, at least one each.
  const unsigned int n_total = std::max(2u, mesh.radial_cells);
  unsigned int n_in = static_cast<unsigned int>(std::lround(n_total * (R_s - R_i) / (R_o - R_i)));
  n_in              = std::clamp(n_in, 1u, n_total - 1);
  const unsigned int n_out = n_total - n_in;

  std::vector<std::vector<double>> steps(2);
  // Inner part: smallest cell at R_s, so reverse the growing sequence.
  steps[0] = graded_steps(R_s - R_i, n_in, mesh.radial_grading);
  std::reverse(steps[0].begin(), steps[0].end());
  const std::vector<double> outer = graded_steps(R_o - R_s, n_out, mesh.radial_grading);
  steps[0].insert(steps[0].end(), outer.begin(), outer.end());
  steps[1] = graded_steps(H, mesh.vertical_cells, mesh.vertical_grading);

  dealii::GridGenerator::subdivided_hyper_rectangle(
      triangulation, steps, dealii::Point<2>(R_i, 0.0), dealii::Point<2>(R_o, H), false);

  // Boundary ids (meshes/README.md); the split is a vertex by construction.
  const double tol = 1e-9 * (R_o - R_i);
  for (const auto &cell : triangulation.active_cell_iterators())
    for (const auto &face : cell->face_iterators())
      if (face->at_boundary())
      {
        const dealii::Point<2> c = face->center();
        if (std::abs(c[0] - R_i) < tol)
          face->set_boundary_id(boundary_id::inner_wall);
        else if (std::abs(c[0] - R_o) < tol)
          face->set_boundary_id(boundary_id::outer_wall);
        else if (std::abs(c[1]) < tol)
          face->set_boundary_id(c[0] < R_s ? boundary_id::inner_bottom : boundary_id::outer_bottom);
        else
          face->set_boundary_id(boundary_id::free_surface);
      }

  if (mesh.global_refinements > 0)
    triangulation.refine_global(mesh.global_refinements);
  for (unsigned int k = 0; k < mesh.split_refinements; ++k)
    refine_at_split(triangulation, geometry);
}



void refine_at_split(dealii::Triangulation<2> &triangulation, const CellGeometry &geometry)
{
  refine_at_vertex(triangulation,
                   dealii::Point<2>(geometry.split_radius, 0.0),
                   1e-9 * (geometry.outer_radius - geometry.inner_radius));
}



void refine_at_vertex(dealii::Triangulation<2> &triangulation,
                      const dealii::Point<2>   &point,
                      const double              tol)
{
  for (const auto &cell : triangulation.active_cell_iterators())
    if (cell->is_locally_owned())
      for (const unsigned int v : cell->vertex_indices())
        if (cell->vertex(v).distance(point) < tol)
        {
          cell->set_refine_flag();
          break;
        }
  triangulation.execute_coarsening_and_refinement();
}
} // namespace granflow::solver
