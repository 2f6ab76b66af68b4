#include "dem_calibration/ptv/surface_band.h"

#include "core/input_error.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <string>

namespace granflow::ptv
{
double SurfaceBandModel::operator()(const double r) const
{
  // Eq. 7.6 (Eq. 7.3 for slip = 0)
  return amplitude * (0.5 * (1.0 + slip) + 0.5 * (1.0 - slip) * std::erf((r - R_c) / W));
}



namespace
{
// v_theta (counterclockwise positive) of velocity v at position p about c, and the radius.
void azimuthal(const Vec2 &p, const Vec2 &v, const Vec2 &c, double &r, double &v_theta)
{
  const double dx = p[0] - c[0], dy = p[1] - c[1];
  r       = std::hypot(dx, dy);
  v_theta = r > 0.0 ? (-dy * v[0] + dx * v[1]) / r : 0.0;
}
} // namespace



RadialSamples radial_samples(const std::vector<VelocitySample> &samples,
                             const Vec2                        &centre,
                             const double                       rotation_frequency,
                             const double                       sense)
{
  RadialSamples out;
  for (const auto &s : samples)
  {
    double r = 0.0, v_theta = 0.0;
    azimuthal(s.position, s.velocity, centre, r, v_theta);
    if (!(r > 0.0))
      continue;
    out.r.push_back(r);
    out.omega.push_back(sense * v_theta / (2.0 * M_PI * r * rotation_frequency));
    out.weight.push_back(1.0);
    out.cluster.push_back(s.track);
  }
  return out;
}



double detect_rotation_sense(const std::vector<VelocitySample> &samples, const Vec2 &centre)
{
  double sum = 0.0;
  for (const auto &s : samples)
  {
    double r = 0.0, v_theta = 0.0;
    azimuthal(s.position, s.velocity, centre, r, v_theta);
    sum += v_theta;
  }
  if (sum == 0.0)
    throw ComputationError("Rotation sense: the tracers show no net azimuthal motion; give "
                           "'Fit/Rotation sense' explicitly.");
  return sum > 0.0 ? 1.0 : -1.0;
}



OmegaProfile bin_profile(const RadialSamples &samples,
                         const double         r_min,
                         double               r_max,
                         const double         bin_width,
                         const std::size_t    min_samples)
{
  if (!(bin_width > 0.0))
    throw ComputationError("bin_profile: bin width must be > 0");
  if (!(r_max > r_min))
    r_max = samples.r.empty() ? r_min : *std::max_element(samples.r.begin(), samples.r.end());
  const std::size_t n_bins =
      r_max > r_min ? static_cast<std::size_t>(std::ceil((r_max - r_min) / bin_width)) : 0;
  const bool clustered = samples.cluster.size() == samples.r.size();

  // Sample indices per bin.
  std::vector<std::vector<std::size_t>> members(n_bins);
  for (std::size_t i = 0; i < samples.r.size(); ++i)
  {
    const double r = samples.r[i];
    if (r < r_min || r >= r_max)
      continue;
    members[std::min(n_bins - 1, static_cast<std::size_t>((r - r_min) / bin_width))].push_back(i);
  }

  OmegaProfile profile;
  for (const auto &bin : members)
  {
    if (bin.size() < std::max<std::size_t>(min_samples, 2))
      continue;
    double sw = 0.0, swr = 0.0, swx = 0.0;
    for (const auto i : bin)
    {
      sw += samples.weight[i];
      swr += samples.weight[i] * samples.r[i];
      swx += samples.weight[i] * samples.omega[i];
    }
    if (!(sw > 0.0))
      continue;
    const double mean   = swx / sw;
    const double r_mean = swr / sw;
    // Local slope d omega / d r in the bin: radius differences inside the bin (a band crossing
    // it, tracers of one ring seen at different radii about an estimated centre) explain part
    // of the spread and must not count as noise of the mean.
    double srr = 0.0, srx = 0.0;
    for (const auto i : bin)
    {
      const double dr = samples.r[i] - r_mean;
      srr += samples.weight[i] * dr * dr;
      srx += samples.weight[i] * dr * (samples.omega[i] - mean);
    }
    const double slope = srr > 0.0 ? srx / srr : 0.0;
    // Cluster sums of w (omega - mean - slope (r - r_mean)).
    std::map<std::size_t, double> cluster_sum;
    for (std::size_t k = 0; k < bin.size(); ++k)
    {
      const auto i = bin[k];
      cluster_sum[clustered ? samples.cluster[i] : k] +=
          samples.weight[i] * (samples.omega[i] - mean - slope * (samples.r[i] - r_mean));
    }
    const double C = static_cast<double>(cluster_sum.size());
    if (C < 2.0)
      continue;
    double ss = 0.0;
    for (const auto &c : cluster_sum)
      ss += c.second * c.second;
    // A floor keeps noise-free (synthetic) profiles fittable with finite weights.
    const double error = std::max(std::sqrt(C / (C - 1.0) * ss) / sw, 1e-9);
    profile.r.push_back(r_mean);
    profile.omega.push_back(mean);
    profile.error.push_back(error);
    profile.n_samples.push_back(bin.size());
  }
  return profile;
}



VelocityGrid coarse_grain(const std::vector<VelocitySample> &samples,
                          const std::size_t                  n,
                          const double                       kernel_width,
                          const double                       cutoff)
{
  if (samples.empty() || n < 2 || !(kernel_width > 0.0) || !(cutoff > 0.0))
    throw ComputationError("coarse_grain: need samples, n >= 2, kernel width and cut-off > 0");
  Vec2 lo = samples.front().position, hi = lo;
  for (const auto &s : samples)
    for (int d = 0; d < 2; ++d)
    {
      lo[d] = std::min(lo[d], s.position[d]);
      hi[d] = std::max(hi[d], s.position[d]);
    }
  VelocityGrid grid;
  grid.nx = grid.ny = n;
  grid.lower        = lo;
  for (int d = 0; d < 2; ++d)
    grid.spacing[d] = std::max(hi[d] - lo[d], 1e-12) / static_cast<double>(n - 1);
  grid.density.assign(n * n, 0.0);
  grid.velocity.assign(n * n, Vec2{0.0, 0.0});

  const double reach = cutoff * kernel_width;
  for (const auto &s : samples)
  {
    std::size_t range[2][2];
    for (int d = 0; d < 2; ++d)
    {
      const double a = std::ceil((s.position[d] - reach - lo[d]) / grid.spacing[d]);
      const double b = std::floor((s.position[d] + reach - lo[d]) / grid.spacing[d]);
      range[d][0]    = static_cast<std::size_t>(std::max(0.0, a));
      range[d][1]    = static_cast<std::size_t>(std::min<double>(n - 1, b));
    }
    for (std::size_t j = range[1][0]; j <= range[1][1]; ++j)
      for (std::size_t i = range[0][0]; i <= range[0][1]; ++i)
      {
        const Vec2   x  = grid.node(i, j);
        const double d2 = (x[0] - s.position[0]) * (x[0] - s.position[0]) +
                          (x[1] - s.position[1]) * (x[1] - s.position[1]);
        if (d2 > reach * reach)
          continue;
        const double phi = std::exp(-d2 / (kernel_width * kernel_width));
        auto        &V   = grid.velocity[j * n + i];
        grid.density[j * n + i] += phi;
        V[0] += phi * s.velocity[0];
        V[1] += phi * s.velocity[1];
      }
  }
  for (std::size_t k = 0; k < n * n; ++k)
    if (grid.density[k] > 0.0)
    {
      grid.velocity[k][0] /= grid.density[k];
      grid.velocity[k][1] /= grid.density[k];
    }
  return grid;
}



RadialSamples radial_samples(const VelocityGrid &grid,
                             const Vec2         &centre,
                             const double        rotation_frequency,
                             const double        sense,
                             const double        min_density)
{
  RadialSamples out;
  for (std::size_t j = 0; j < grid.ny; ++j)
    for (std::size_t i = 0; i < grid.nx; ++i)
    {
      const auto k = j * grid.nx + i;
      if (!(grid.density[k] > min_density))
        continue;
      double r = 0.0, v_theta = 0.0;
      azimuthal(grid.node(i, j), grid.velocity[k], centre, r, v_theta);
      if (!(r > 0.0))
        continue;
      out.r.push_back(r);
      out.omega.push_back(sense * v_theta / (2.0 * M_PI * r * rotation_frequency));
      out.weight.push_back(grid.density[k]);
    }
  return out;
}



namespace
{
struct FitData
{
  const OmegaProfile *profile;
  bool                slip;
};

SurfaceBandModel model_of(const gsl_vector *x, bool slip)
{
  return {gsl_vector_get(x, 0),
          gsl_vector_get(x, 1),
          gsl_vector_get(x, 2),
          slip ? gsl_vector_get(x, 3) : 0.0};
}

int band_residual(const gsl_vector *x, void *data, gsl_vector *f)
{
  const auto &d = *static_cast<FitData *>(data);
  const auto  m = model_of(x, d.slip);
  for (std::size_t i = 0; i < d.profile->r.size(); ++i)
    gsl_vector_set(f, i, m(d.profile->r[i]) - d.profile->omega[i]);
  return GSL_SUCCESS;
}

int band_jacobian(const gsl_vector *x, void *data, gsl_matrix *J)
{
  const auto &d = *static_cast<FitData *>(data);
  const auto  m = model_of(x, d.slip);
  for (std::size_t i = 0; i < d.profile->r.size(); ++i)
  {
    const double xi = (d.profile->r[i] - m.R_c) / m.W;
    const double E  = std::erf(xi);
    const double g  = 2.0 / std::sqrt(M_PI) * std::exp(-xi * xi);
    const double h  = 0.5 * m.amplitude * (1.0 - m.slip);
    gsl_matrix_set(J, i, 0, 0.5 * (1.0 + m.slip) + 0.5 * (1.0 - m.slip) * E);
    gsl_matrix_set(J, i, 1, -h * g / m.W);
    gsl_matrix_set(J, i, 2, -h * g * xi / m.W);
    if (d.slip)
      gsl_matrix_set(J, i, 3, 0.5 * m.amplitude * (1.0 - E));
  }
  return GSL_SUCCESS;
}
} // namespace



SurfaceBandFit
fit_surface_band(const OmegaProfile &profile, const bool fit_slip, const int max_iterations)
{
  const std::size_t n = profile.r.size();
  const std::size_t p = fit_slip ? 4 : 3;
  if (n < p + 2)
    throw ComputationError("Surface band fit (Eq. " + std::string(fit_slip ? "7.6" : "7.3") +
                           "): " + std::to_string(n) + " profile points, at least " +
                           std::to_string(p + 2) +
                           " needed; widen the radial range or "
                           "lower 'Profile/Minimum samples per bin'.");

  // Start values: plateaus from the three innermost / outermost points; centre and width from
  // how many points lie below the 25 %, 50 % and 75 % levels (robust to noise for a monotone
  // profile).
  const std::size_t k  = std::min<std::size_t>(3, n / 3);
  const double      lo = std::accumulate(profile.omega.begin(), profile.omega.begin() + k, 0.0) / k;
  const double      hi = std::accumulate(profile.omega.end() - k, profile.omega.end(), 0.0) / k;
  auto              level_radius = [&](double fraction)
  {
    const double level = lo + fraction * (hi - lo);
    std::size_t  below = 0;
    for (const double w : profile.omega)
      below += w < level ? 1 : 0;
    return profile.r[std::min(below, n - 1)];
  };
  const double spacing = (profile.r.back() - profile.r.front()) / static_cast<double>(n - 1);
  const double W0      = std::max((level_radius(0.75) - level_radius(0.25)) / 0.954, 2.0 * spacing);

  gsl_vector *x = gsl_vector_alloc(p);
  gsl_vector_set(x, 0, hi);
  gsl_vector_set(x, 1, level_radius(0.5));
  gsl_vector_set(x, 2, W0);
  if (fit_slip)
    gsl_vector_set(x, 3, hi != 0.0 ? std::clamp(lo / hi, 0.0, 0.9) : 0.0);

  gsl_vector *weights = gsl_vector_alloc(n);
  for (std::size_t i = 0; i < n; ++i)
    gsl_vector_set(weights, i, 1.0 / (profile.error[i] * profile.error[i]));

  FitData data{&profile, fit_slip};
  // f, df, fvv, n, p, params, evaluation counters
  gsl_multifit_nlinear_fdf        fdf{band_residual, band_jacobian, nullptr, n, p, &data, 0, 0, 0};
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();

  gsl_error_handler_t            *old_handler = gsl_set_error_handler_off();
  gsl_multifit_nlinear_workspace *w =
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, p);
  gsl_multifit_nlinear_winit(x, weights, &fdf, w);
  int       info = 0;
  const int status =
      gsl_multifit_nlinear_driver(max_iterations, 1e-10, 1e-10, 1e-12, nullptr, nullptr, &info, w);

  SurfaceBandFit fit;
  fit.slip_fitted = fit_slip;
  fit.n_points    = n;
  fit.iterations  = static_cast<int>(gsl_multifit_nlinear_niter(w));
  fit.model       = model_of(gsl_multifit_nlinear_position(w), fit_slip);

  // Weighted chi^2 and the covariance (J^T W J)^-1 (the workspace Jacobian is weighted).
  double chi2 = 0.0;
  gsl_blas_ddot(gsl_multifit_nlinear_residual(w), gsl_multifit_nlinear_residual(w), &chi2);
  fit.reduced_chi2  = chi2 / static_cast<double>(n - p);
  gsl_matrix *covar = gsl_matrix_alloc(p, p);
  gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, covar);
  const double scale = std::max(1.0, fit.reduced_chi2);
  auto         se = [&](std::size_t i) { return std::sqrt(scale * gsl_matrix_get(covar, i, i)); };
  fit.amplitude_error = se(0);
  fit.R_c_error       = se(1);
  fit.W_error         = se(2);
  fit.slip_error      = fit_slip ? se(3) : 0.0;
  double ss           = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const double d = fit.model(profile.r[i]) - profile.omega[i];
    ss += d * d;
  }
  fit.rms = std::sqrt(ss / static_cast<double>(n));

  gsl_matrix_free(covar);
  gsl_multifit_nlinear_free(w);
  gsl_vector_free(weights);
  gsl_vector_free(x);
  gsl_set_error_handler(old_handler);

  const bool finite = std::isfinite(fit.model.R_c) && std::isfinite(fit.model.W) &&
                      std::isfinite(fit.R_c_error) && std::isfinite(fit.W_error);
  if (status != GSL_SUCCESS || !finite || !(fit.model.W > 0.0))
    throw ComputationError("Surface band fit (Eq. " + std::string(fit_slip ? "7.6" : "7.3") +
                           ") did not converge (status " + std::to_string(status) +
                           ", W = " + std::to_string(fit.model.W) + " m after " +
                           std::to_string(fit.iterations) +
                           " iterations); check the rotation sense and the radial range.");
  return fit;
}
} // namespace granflow::ptv
