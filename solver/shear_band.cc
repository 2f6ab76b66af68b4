#include "solver/shear_band.h"

#include "core/erf_profile_fit.h"
#include "core/input_error.h"

#include <deal.II/base/mpi_remote_point_evaluation.h>
#include <deal.II/numerics/vector_tools_evaluate.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace granflow::solver
{
using namespace dealii;

bool apply_band_rule(ShearBandRow              &row,
                     const ErfProfileFit       &fit,
                     const std::vector<double> &x,
                     const std::vector<double> &y,
                     const double               lo,
                     const double               hi)
{
  row.A             = fit.A;
  row.B             = fit.B;
  row.R_c           = fit.R_c;
  row.W             = std::abs(fit.W);
  row.fit_rms       = fit.rms;
  row.fit_converged = fit.converged;
  row.reason        = band_fit_rejection(fit, x, y, lo, hi);
  row.fit_ok        = row.reason.empty();
  if (!row.fit_ok)
  {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    row.R_c = row.W = row.A = row.B = row.I_centre = nan;
  }
  return row.fit_ok;
}



std::vector<double> field_heights(const double H, const unsigned int n)
{
  std::vector<double> z(n + 1);
  for (unsigned int k = 0; k <= n; ++k)
    z[k] = H * k / n;
  return z;
}



unsigned int heights_without_band(const std::vector<ShearBandRow> &rows)
{
  return std::count_if(rows.begin(), rows.end(), [](const auto &r) { return !r.fit_ok; });
}



std::string band_length_text(const double value)
{
  if (!std::isfinite(value))
    return "no band";
  std::ostringstream s;
  s << value << " m";
  return s.str();
}



std::string shear_bands_csv(const std::vector<ShearBandRow> &rows, const std::string &centre_name)
{
  std::ostringstream out;
  out << "# units: z [m]; R_c [m] (" << centre_name
      << "); W [m]; A, B [-]; gdot_max [1/s]; p [Pa]; I_centre [-]; fit_rms [-]; reason [-] "
         "(empty: a band; else why there is none at this height, R_c to I_centre are nan)\n"
      << "z,R_c,W,A,B,gdot_max,p,I_centre,fit_rms,reason\n"
      << std::setprecision(10);
  for (const auto &r : rows)
    out << r.z << ',' << r.R_c << ',' << r.W << ',' << r.A << ',' << r.B << ',' << r.gdot_max << ','
        << r.p << ',' << r.I_centre << ',' << r.fit_rms << ',' << r.reason << '\n';
  return out.str();
}



std::string omega_profiles_csv(const DoFHandler<2>       &dof_handler,
                               const Mapping<2>          &mapping,
                               const LA::MPI::Vector     &u_theta,
                               const CellGeometry        &geometry,
                               const std::vector<double> &heights,
                               const unsigned int         n_radial)
{
  AssertThrow(n_radial >= 2, ExcMessage("omega_profiles_csv: need at least two radii."));
  const double R_i = geometry.inner_radius, R_o = geometry.outer_radius,
               H = geometry.filling_height;
  // As Cell::shear_bands(): a hair inside the domain so every point has an owning cell.
  const double          eps = 1e-9 * (R_o - R_i);
  std::vector<Point<2>> points;
  points.reserve(n_radial * heights.size());
  for (const double z : heights)
    for (unsigned int j = 0; j < n_radial; ++j)
      points.emplace_back(R_i + eps + (R_o - R_i - 2 * eps) * j / (n_radial - 1.0),
                          std::clamp(z, eps, H - eps));

  Utilities::MPI::RemotePointEvaluation<2> cache;
  const auto values = VectorTools::point_values<1>(mapping, dof_handler, u_theta, points, cache);
  if (!cache.all_points_found())
    throw ComputationError("omega profiles: some sample points lie outside the mesh.");

  std::ostringstream out;
  out << "# units: z [m]; r [m]; omega [rad/s] (omega = u_theta / r)\n"
      << "z,r,omega\n"
      << std::setprecision(10);
  for (std::size_t m = 0; m < points.size(); ++m)
    out << heights[m / n_radial] << ',' << points[m][0] << ',' << values[m] / points[m][0] << '\n';
  return out.str();
}



ShearBandRow interpolate_band(const std::vector<ShearBandRow> &rows, const double z)
{
  if (rows.empty())
    return {};
  if (z <= rows.front().z)
    return rows.front();
  for (std::size_t k = 0; k + 1 < rows.size(); ++k)
    if (z <= rows[k + 1].z)
    {
      const double t = (z - rows[k].z) / (rows[k + 1].z - rows[k].z);
      ShearBandRow r = rows[k];
      r.z            = z;
      r.R_c          = rows[k].R_c + t * (rows[k + 1].R_c - rows[k].R_c);
      r.W            = rows[k].W + t * (rows[k + 1].W - rows[k].W);
      r.fit_ok       = rows[k].fit_ok && rows[k + 1].fit_ok;
      r.reason       = rows[k].fit_ok ? rows[k + 1].reason : rows[k].reason;
      return r;
    }
  return rows.back();
}
} // namespace granflow::solver
