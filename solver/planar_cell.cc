#include "solver/planar_cell.h"

#include "core/input_error.h"
#include "core/parameter_entries.h"
#include "core/parameter_helpers.h"
#include "solver/planar_mesh.h"
#include "solver/split_bottom_mesh.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria_accessor.h>
#include <deal.II/grid/tria_iterator.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace granflow::solver
{



// Every entry once: declare_parameters and parse_parameters both run this list (found by
// argument-dependent lookup from core/parameter_entries.h).
template <class Entries>
static void entries(Entries &e, PlanarCellGeometry &p)
{
  using namespace dealii::Patterns;
  e.enter("Planar cell");
  {
    e("Width",
      p.width,
      Double(),
      "Cell = planar: width L_x of the linear split-bottom cell across the split "
      "[m]; the material fills -L_x/2 < x < L_x/2 (Table 6.1: 30 d). Must be > 0.");
    e("Height",
      p.height,
      Double(),
      "Cell = planar: filling height H [m]; flat free surface at z = H (Table 6.1: "
      "8 d). Must be > 0.");
    e("Wall velocity",
      p.wall_velocity,
      Double(),
      "Cell = planar: relative velocity v of the two 'L' shapes [m/s]; the bottom "
      "x < 0 and the wall x = -L_x/2 move with v_y = -v/2, the bottom x > 0 and "
      "the wall x = +L_x/2 with +v/2 (Fig. 6.1; Table 6.1: 0.036 sqrt(d g)). "
      "Must be > 0.");
  }
  e.leave();
}



void PlanarCellGeometry::declare_parameters(dealii::ParameterHandler &prm)
{
  declare_entries<PlanarCellGeometry>(prm);
}



void PlanarCellGeometry::parse_parameters(dealii::ParameterHandler &prm)
{
  parse_entries(prm, *this);
  validate();
}



void PlanarCellGeometry::validate() const
{
  require_positive("Planar cell/Width", width);
  require_positive("Planar cell/Height", height);
  require_positive("Planar cell/Wall velocity", wall_velocity);
}



double PlanarCellGeometry::wall_velocity_at(const dealii::Point<2> &x) const
{
  // The split vertex (0, 0) belongs to both 'L' shapes: the mean of the two, 0.
  const double tol = 1e-9 * width;
  if (std::abs(x[0]) < tol)
    return 0.0;
  return x[0] > 0.0 ? 0.5 * wall_velocity : -0.5 * wall_velocity;
}



void make_planar_split_bottom_mesh(dealii::Triangulation<2> &triangulation,
                                   const PlanarCellGeometry &geometry,
                                   const MeshParameters     &mesh)
{
  const double half = 0.5 * geometry.width, H = geometry.height;
  // Half the cells on each side, smallest at the split, the left half the mirror image.
  const unsigned int  n_half = std::max(1u, mesh.radial_cells / 2);
  std::vector<double> right  = graded_steps(half, n_half, mesh.radial_grading);
  std::vector<double> positions{0.0};
  for (const double h : right)
    positions.push_back(positions.back() + h);
  positions.back() = half;

  std::vector<std::vector<double>> steps(2);
  steps[0].assign(right.rbegin(), right.rend());
  steps[0].insert(steps[0].end(), right.begin(), right.end());
  steps[1] = graded_steps(H, mesh.vertical_cells, mesh.vertical_grading);
  dealii::GridGenerator::subdivided_hyper_rectangle(
      triangulation, steps, dealii::Point<2>(-half, 0.0), dealii::Point<2>(half, H), false);

  // The cumulative sums from -L_x/2 do not mirror those from 0 exactly: snap every vertex to the
  // symmetric table, so that the discrete problem (and the band centre) is symmetric to round-off.
  dealii::GridTools::transform(
      [&positions](const dealii::Point<2> &p)
      {
        const double a  = std::abs(p[0]);
        const auto   it = std::min_element(positions.begin(),
                                         positions.end(),
                                         [a](const double u, const double v)
                                         { return std::abs(u - a) < std::abs(v - a); });
        return dealii::Point<2>(p[0] < 0.0 ? -*it : *it, p[1]);
      },
      triangulation);

  const double tol = 1e-9 * geometry.width;
  for (const auto &cell : triangulation.active_cell_iterators())
    for (const auto &face : cell->face_iterators())
      if (face->at_boundary())
      {
        const dealii::Point<2> c = face->center();
        if (std::abs(c[0] + half) < tol)
          face->set_boundary_id(planar_boundary_id::left_wall);
        else if (std::abs(c[0] - half) < tol)
          face->set_boundary_id(planar_boundary_id::right_wall);
        else if (std::abs(c[1]) < tol)
          face->set_boundary_id(c[0] < 0.0 ? planar_boundary_id::left_bottom
                                           : planar_boundary_id::right_bottom);
        else
          face->set_boundary_id(planar_boundary_id::free_surface);
      }

  if (mesh.global_refinements > 0)
    triangulation.refine_global(mesh.global_refinements);
  // Extra refinements at the velocity jump (0, 0).
  const dealii::Point<2> split(0.0, 0.0);
  for (unsigned int k = 0; k < mesh.split_refinements; ++k)
    refine_at_vertex(triangulation, split, tol);
}
} // namespace granflow::solver
