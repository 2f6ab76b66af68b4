// Adaptive refinement of the run driver (Mesh/Adaptive refinement): the cell-wise indicators,
// where the cells sit relative to the band, and refinement.csv.
#include "solver/adaptive_refinement.h"

#include "solver/cell/cell.h"

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/numerics/error_estimator.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

namespace granflow::solver
{
using namespace dealii;

Vector<float> refinement_indicator(const AdaptiveRefinementParameters::Indicator kind,
                                   const Cell                                   &cell,
                                   const DoFHandler<2>                          &dofs,
                                   const Mapping<2>                             &mapping,
                                   const LA::MPI::Vector                        &u)
{
  const auto        &tria   = dofs.get_triangulation();
  const unsigned int degree = dofs.get_fe().degree;
  Vector<float>      indicator(tria.n_active_cells());
  using Indicator = AdaptiveRefinementParameters::Indicator;

  if (kind == Indicator::kelly)
  {
    // The free surface is traction free: a zero normal derivative of u there (Neumann).
    const Functions::ZeroFunction<2>                  zero;
    std::map<types::boundary_id, const Function<2> *> neumann;
    for (const auto id : cell.free_surface())
      neumann[id] = &zero;
    KellyErrorEstimator<2>::estimate(mapping,
                                     dofs,
                                     QGauss<1>(degree + 1),
                                     neumann,
                                     u,
                                     indicator,
                                     ComponentMask(),
                                     nullptr,
                                     numbers::invalid_unsigned_int,
                                     tria.locally_owned_subdomain());
    return indicator;
  }

  // Strain rate: Gauss points (the rms is an integral); band: Gauss-Lobatto points, which
  // include the vertices and, for Q2, are the support points of the element.
  const Quadrature<2>       quadrature = kind == Indicator::strain_rate
                                             ? Quadrature<2>(QGauss<2>(degree + 1))
                                             : Quadrature<2>(QGaussLobatto<2>(degree + 1));
  FEValues<2>               fe_values(mapping,
                        dofs.get_fe(),
                        quadrature,
                        update_values | update_gradients | update_quadrature_points |
                            update_JxW_values);
  const auto                strain_rate = cell.strain_rate();
  const auto                normalised  = cell.normalised_velocity().second;
  std::vector<double>       u_q(quadrature.size());
  std::vector<Tensor<1, 2>> grad_q(quadrature.size());
  for (const auto &c : dofs.active_cell_iterators())
    if (c->is_locally_owned())
    {
      fe_values.reinit(c);
      fe_values.get_function_values(u, u_q);
      fe_values.get_function_gradients(u, grad_q);
      double value = 0.0;
      if (kind == Indicator::strain_rate)
      {
        double sum = 0.0, area = 0.0;
        for (unsigned int q = 0; q < quadrature.size(); ++q)
        {
          const double gdot = strain_rate(fe_values.quadrature_point(q), u_q[q], grad_q[q]);
          sum += gdot * gdot * fe_values.JxW(q);
          area += fe_values.JxW(q);
        }
        value = c->diameter() * std::sqrt(sum / area);
      }
      else
      {
        double lo = std::numeric_limits<double>::max(), hi = -lo;
        for (unsigned int q = 0; q < quadrature.size(); ++q)
        {
          const double w = normalised(fe_values.quadrature_point(q), u_q[q], grad_q[q]);
          lo             = std::min(lo, w);
          hi             = std::max(hi, w);
        }
        value = hi - lo;
      }
      indicator(c->active_cell_index()) = static_cast<float>(value);
    }
  return indicator;
}



BandCells count_band_cells(const Triangulation<2>          &triangulation,
                           const std::vector<ShearBandRow> &bands,
                           const MPI_Comm                   comm)
{
  // [cells in, area in, cells out, area out]
  std::vector<double> sums(4, 0.0);
  for (const auto &c : triangulation.active_cell_iterators())
    if (c->is_locally_owned())
    {
      const Point<2>     x  = c->center();
      const ShearBandRow b  = interpolate_band(bands, x[1]);
      const bool         in = b.fit_ok && std::abs(x[0] - b.R_c) < b.W;
      const unsigned int k  = in ? 0 : 2;
      sums[k] += 1.0;
      sums[k + 1] += c->measure();
    }
  Utilities::MPI::sum(sums, comm, sums);
  BandCells result;
  result.in_band = static_cast<unsigned int>(std::lround(sums[0]));
  result.density_ratio =
      sums[1] > 0.0 && sums[2] > 0.0 ? (sums[0] / sums[1]) / (sums[2] / sums[3]) : 0.0;
  return result;
}



std::string adaptive_refinement_csv(const std::vector<AdaptiveCycle> &cycles)
{
  std::ostringstream out;
  out << "# units: cycle, n_cells, n_dofs, newton_iterations, cells_in_band [-]; h_min [m]; "
         "torque [N m] (rotating boundary, full cell; planar cell: force per length on the "
         "+v/2 boundary [N/m]); R_c_*, W_* [m] (band centre and width at H/4, H/2, 3H/4 and the "
         "surface; nan: no band); cells_in_band: active cells whose centre lies within "
         "|r - R_c(z)| < W(z); band_cell_density_ratio [-]: cells per area inside the band / "
         "outside; wall_time_s [s]: this cycle (refinement, solve, output); elapsed_s [s]: "
         "since the start\n"
      << "cycle,n_cells,n_dofs,newton_iterations,h_min,torque,R_c_quarter,W_quarter,R_c_half,"
         "W_half,R_c_three_quarter,W_three_quarter,R_c_surface,W_surface,cells_in_band,"
         "band_cell_density_ratio,wall_time_s,elapsed_s\n"
      << std::setprecision(10);
  for (const auto &c : cycles)
  {
    out << c.cycle << ',' << c.n_cells << ',' << c.n_dofs << ',' << c.newton_iterations << ','
        << c.h_min << ',' << c.torque;
    for (const auto &b : c.bands)
    {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      out << ',' << (b.fit_ok ? b.R_c : nan) << ',' << (b.fit_ok ? b.W : nan);
    }
    out << ',' << c.band_cells.in_band << ',' << c.band_cells.density_ratio << ',' << c.wall_time
        << ',' << c.elapsed << '\n';
  }
  return out.str();
}
} // namespace granflow::solver
