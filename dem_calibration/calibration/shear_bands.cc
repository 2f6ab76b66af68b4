#include "dem_calibration/calibration/shear_bands.h"

#include "core/erf_profile_fit.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

namespace granflow::calibration
{
namespace
{
double interpolate(const std::vector<double> &x, const std::vector<double> &y, double at)
{
  if (at <= x.front())
    return y.front();
  for (std::size_t k = 0; k + 1 < x.size(); ++k)
    if (at <= x[k + 1])
      return y[k] + (at - x[k]) / (x[k + 1] - x[k]) * (y[k + 1] - y[k]);
  return y.back();
}



// Standard errors of R_c and W of the erf fit omega = A + B erf((r - R_c)/W) (Eq. 2.28) from the
// Gauss-Newton covariance s^2 (J^T J)^-1, s^2 = chi^2/(n - 4); NaN if J^T J is singular.
void erf_fit_errors(const std::vector<double> &r, const ErfProfileFit &fit, DemBandRow &band)
{
  const double n   = static_cast<double>(r.size());
  const double s2  = fit.rms * fit.rms * n / std::max(n - 4.0, 1.0);
  gsl_matrix  *JtJ = gsl_matrix_calloc(4, 4);
  for (const double ri : r)
  {
    const double x = (ri - fit.R_c) / fit.W, g = 2.0 / std::sqrt(M_PI) * std::exp(-x * x);
    const double J[4] = {1.0, std::erf(x), -fit.B * g / fit.W, -fit.B * g * x / fit.W};
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        *gsl_matrix_ptr(JtJ, a, b) += J[a] * J[b];
  }
  gsl_error_handler_t *old    = gsl_set_error_handler_off();
  const int            status = gsl_linalg_cholesky_decomp1(JtJ);
  if (status == GSL_SUCCESS)
    gsl_linalg_cholesky_invert(JtJ);
  gsl_set_error_handler(old);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  band.R_c_error   = status == GSL_SUCCESS ? std::sqrt(s2 * gsl_matrix_get(JtJ, 2, 2)) : nan;
  band.W_error     = status == GSL_SUCCESS ? std::sqrt(s2 * gsl_matrix_get(JtJ, 3, 3)) : nan;
  gsl_matrix_free(JtJ);
}
} // namespace



std::vector<DemBandRow> extract_dem_shear_bands(const CGTable           &t,
                                                const double             r_min,
                                                const double             r_max,
                                                const double             min_phi,
                                                std::vector<DemBandRow> *without_band)
{
  const auto &r = t["r"], &z = t["z"], &omega = t["omega"], &phi = t["phi"], &gdot = t["gdot"],
             &p = t["p"], &I = t["I"];
  struct Row
  {
    std::vector<double> r, omega, gdot, p, I;
  };
  std::map<double, Row> rows;
  for (std::size_t k = 0; k < t.rows; ++k)
    if (r[k] >= r_min && r[k] <= r_max && phi[k] >= min_phi && std::isfinite(omega[k]))
    {
      Row &row = rows[z[k]];
      row.r.push_back(r[k]);
      row.omega.push_back(omega[k]);
      row.gdot.push_back(gdot[k]);
      row.p.push_back(p[k]);
      row.I.push_back(I[k]);
    }
  std::vector<DemBandRow> out;
  for (const auto &[height, row] : rows)
  {
    if (row.r.size() < 5)
      continue;
    const ErfProfileFit fit = fit_erf_profile(row.r, row.omega);
    const double        W   = std::abs(fit.W);
    std::string         reason =
        fit.converged ? band_fit_rejection(fit, row.r, row.omega, r_min, r_max) : "no_fit";
    if (reason.empty() && !(W < r_max - r_min))
      reason = "width_exceeds_cell";
    if (!reason.empty())
    {
      if (without_band)
      {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        DemBandRow   b;
        b.z   = height;
        b.R_c = b.W = b.A = b.B = b.p = b.I_centre = b.R_c_error = b.W_error = nan;
        for (double g : row.gdot)
          if (std::isfinite(g))
            b.gdot_max = std::max(b.gdot_max, g);
        b.fit_rms = fit.rms;
        b.reason  = reason;
        without_band->push_back(b);
      }
      continue;
    }
    DemBandRow b;
    b.z   = height;
    b.R_c = fit.R_c;
    b.W   = W;
    b.A   = fit.A;
    b.B   = fit.B;
    for (double g : row.gdot)
      if (std::isfinite(g))
        b.gdot_max = std::max(b.gdot_max, g);
    b.p        = interpolate(row.r, row.p, fit.R_c);
    b.I_centre = interpolate(row.r, row.I, fit.R_c);
    b.fit_rms  = fit.rms;
    erf_fit_errors(row.r, fit, b);
    out.push_back(b);
  }
  return out;
}



std::string dem_shear_band_csv(const std::vector<DemBandRow> &rows)
{
  std::vector<DemBandRow> sorted = rows;
  std::stable_sort(
      sorted.begin(), sorted.end(), [](const auto &a, const auto &b) { return a.z < b.z; });
  std::ostringstream out;
  out << "# units: z [m]; R_c [m] (band centre); W [m]; A, B [-]; gdot_max [1/s]; p [Pa]; "
         "I_centre [-]; fit_rms [-]; R_c_error, W_error [m] (standard errors of the erf fit); "
         "reason [-] (empty: a band; else why there is none at this height, its fit values are "
         "nan)\n"
      << "z,R_c,W,A,B,gdot_max,p,I_centre,fit_rms,R_c_error,W_error,reason\n"
      << std::setprecision(10);
  for (const auto &b : sorted)
    out << b.z << ',' << b.R_c << ',' << b.W << ',' << b.A << ',' << b.B << ',' << b.gdot_max << ','
        << b.p << ',' << b.I_centre << ',' << b.fit_rms << ',' << b.R_c_error << ',' << b.W_error
        << ',' << b.reason << '\n';
  return out.str();
}



std::string dem_omega_profiles_csv(const CGTable                 &t,
                                   const std::vector<DemBandRow> &bands,
                                   const double                   H,
                                   const double                   f,
                                   const double                   min_phi)
{
  std::vector<double> heights;
  if (!bands.empty())
  {
    auto nearest = [&](const double z)
    {
      return std::min_element(bands.begin(),
                              bands.end(),
                              [z](const DemBandRow &a, const DemBandRow &b)
                              { return std::abs(a.z - z) < std::abs(b.z - z); })
          ->z;
    };
    heights = {nearest(0.25 * H), nearest(0.5 * H), bands.back().z};
  }
  const auto        &r = t["r"], &z = t["z"], &omega = t["omega"], &phi = t["phi"];
  std::ostringstream out;
  out << "# units: z [m]; r [m]; omega [rad/s] (omega = u_theta / r, coarse-grained DEM)\n"
      << "z,r,omega\n"
      << std::setprecision(10);
  for (std::size_t h = 0; h < heights.size(); ++h)
  {
    if (h > 0 && heights[h] == heights[h - 1])
      continue;
    for (std::size_t k = 0; k < t.rows; ++k)
      if (z[k] == heights[h] && phi[k] >= min_phi && std::isfinite(omega[k]))
        out << z[k] << ',' << r[k] << ',' << 2.0 * M_PI * f * omega[k] << '\n';
  }
  return out.str();
}



FitReport fit_width_profile(const std::vector<DemBandRow> &rows,
                            const double                   H,
                            const double                   z_min,
                            const double                   z_max,
                            const FitOptions              &options)
{
  std::vector<double> zs, W;
  double              W_max = 0.0;
  for (const auto &b : rows)
    if (b.z >= z_min && b.z <= z_max && b.z > 0.0 && b.z <= H)
    {
      zs.push_back(b.z);
      W.push_back(b.W);
      W_max = std::max(W_max, b.W);
    }
  return least_squares(
      "band width W(z)",
      "W = W_top [1 - (1 - z/H)^2]^beta (Eq. 2.34)",
      {{"W_top", W_max > 0 ? W_max : 0.01, true, true}, {"beta", 0.6, true, true}},
      W,
      [&](std::size_t i, const std::vector<double> &x)
      {
        const double s = 1.0 - zs[i] / H;
        return x[0] * std::pow(std::max(1.0 - s * s, 0.0), x[1]);
      },
      options);
}
} // namespace granflow::calibration
