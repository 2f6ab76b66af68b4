#include "solver/cell/cell.h"

#include "core/erf_profile_fit.h"
#include "core/input_error.h"
#include "core/parameter_helpers.h"

#include <deal.II/base/mpi_remote_point_evaluation.h>
#include <deal.II/numerics/vector_tools_evaluate.h>

#include <algorithm>

namespace granflow::solver
{
using namespace dealii;

std::vector<ShearBandRow> Cell::shear_bands(const DoFHandler<2>                 &dofs,
                                            const Mapping<2>                    &mapping,
                                            const LA::MPI::Vector               &velocity,
                                            const std::function<double(double)> &pressure,
                                            const rheology::ShearViscosity      &viscosity) const
{
  const unsigned int  n_heights = parameters.output.band_heights;
  const unsigned int  n_across  = parameters.output.radial_samples;
  const BandSamples   samples   = band_samples(n_across);
  const auto         &xs        = samples.across;
  const double        H = height(), eps = samples.eps;
  std::vector<double> heights(n_heights);
  for (unsigned int k = 0; k < n_heights; ++k)
    heights[k] = std::min(H * (k + 1.0) / n_heights, H - eps);

  std::vector<Point<2>> points;
  points.reserve(n_across * n_heights);
  for (const double z : heights)
    for (const double x : xs)
      points.emplace_back(x, z);
  Utilities::MPI::RemotePointEvaluation<2> cache;
  const auto values = VectorTools::point_values<1>(mapping, dofs, velocity, points, cache);
  const auto grads  = VectorTools::point_gradients<1>(cache, dofs, velocity);
  if (!cache.all_points_found())
    throw ComputationError("shear-band extraction ('Cell' = " + name() +
                           "): some sample points lie outside the mesh.");

  const LocalRheologyFields::VelocityMeasure measure = normalised_velocity().second;
  const LocalRheologyFields::StrainRate      rate    = strain_rate();
  std::vector<ShearBandRow>                  rows(n_heights);
  for (unsigned int k = 0; k < n_heights; ++k)
  {
    ShearBandRow &row = rows[k];
    row.z             = heights[k] < H - 2 * eps ? heights[k] : H;
    row.p             = pressure(row.z);
    std::vector<double> u(n_across), gdot(n_across);
    for (unsigned int j = 0; j < n_across; ++j)
    {
      const unsigned int m = k * n_across + j;
      u[j]                 = measure(points[m], values[m], grads[m]);
      gdot[j]              = rate(points[m], values[m], grads[m]);
      row.gdot_max         = std::max(row.gdot_max, gdot[j]);
    }
    if (!apply_band_rule(row, fit_erf_profile(xs, u), xs, u, samples.lo, samples.hi))
      continue;

    // Strain rate at the centre, linearly interpolated between samples.
    const double s  = std::clamp((row.R_c - xs[0]) / (xs[1] - xs[0]), 0.0, n_across - 1.000001);
    const auto   j0 = static_cast<unsigned int>(s);
    const double gc = gdot[j0] + (s - j0) * (gdot[j0 + 1] - gdot[j0]);
    row.I_centre    = viscosity.evaluate(gc, std::max(row.p, 0.0)).numbers.I;
  }
  return rows;
}



std::unique_ptr<Cell> make_cell(const SolverParameters &parameters)
{
  // One line per cell (the library is static: an explicit table, no self-registration).
  switch (parameters.cell)
  {
    case SolverParameters::Cell::ring:
      return make_ring_cell(parameters);
    case SolverParameters::Cell::planar:
      return make_planar_cell(parameters);
  }
  throw std::logic_error("make_cell: unknown cell");
}
} // namespace granflow::solver
