#include "core/erf_profile_fit.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granflow
{
namespace
{
struct Samples
{
  const std::vector<double> *r;
  const std::vector<double> *omega;
};

// Parameters x = (A, B, R_c, log W).
int erf_residual(const gsl_vector *x, void *data, gsl_vector *f)
{
  const auto  &s = *static_cast<Samples *>(data);
  const double A = gsl_vector_get(x, 0), B = gsl_vector_get(x, 1), R_c = gsl_vector_get(x, 2),
               W = std::exp(gsl_vector_get(x, 3));
  for (std::size_t i = 0; i < s.r->size(); ++i)
    gsl_vector_set(f, i, A + B * std::erf(((*s.r)[i] - R_c) / W) - (*s.omega)[i]);
  return GSL_SUCCESS;
}



int erf_jacobian(const gsl_vector *x, void *data, gsl_matrix *J)
{
  const auto  &s = *static_cast<Samples *>(data);
  const double B = gsl_vector_get(x, 1), R_c = gsl_vector_get(x, 2),
               W = std::exp(gsl_vector_get(x, 3));
  for (std::size_t i = 0; i < s.r->size(); ++i)
  {
    const double xi = ((*s.r)[i] - R_c) / W;
    const double g  = 2.0 / std::sqrt(M_PI) * std::exp(-xi * xi);
    gsl_matrix_set(J, i, 0, 1.0);
    gsl_matrix_set(J, i, 1, std::erf(xi));
    gsl_matrix_set(J, i, 2, -B * g / W);
    gsl_matrix_set(J, i, 3, -B * g * xi); // d/d(log W)
  }
  return GSL_SUCCESS;
}
} // namespace



ErfProfileFit fit_erf_profile(const std::vector<double> &r,
                              const std::vector<double> &omega,
                              const int                  max_iterations)
{
  const std::size_t n = r.size();
  if (n < 5 || omega.size() != n)
    throw std::invalid_argument("fit_erf_profile: need at least 5 samples of (r, omega) of equal "
                                "length.");

  // Start values from the data (see header).
  const auto [lo, hi] = std::minmax_element(omega.begin(), omega.end());
  const double A0     = 0.5 * (*hi + *lo);
  const double B0     = 0.5 * (*hi - *lo);
  double       R_c0   = 0.5 * (r.front() + r.back());
  double       slope  = 0.0;
  for (std::size_t i = 0; i + 1 < n; ++i)
  {
    const double s = (omega[i + 1] - omega[i]) / (r[i + 1] - r[i]);
    if (std::abs(s) > std::abs(slope))
    {
      slope = s;
      R_c0  = 0.5 * (r[i] + r[i + 1]);
    }
    if ((omega[i] - A0) * (omega[i + 1] - A0) <= 0.0 && omega[i + 1] != omega[i])
      R_c0 = r[i] + (A0 - omega[i]) * (r[i + 1] - r[i]) / (omega[i + 1] - omega[i]);
  }
  const double span = r.back() - r.front();
  double W0 = std::abs(slope) > 0.0 ? 2.0 * B0 / (std::sqrt(M_PI) * std::abs(slope)) : 0.1 * span;
  W0        = std::clamp(W0, 1e-6 * span, span);
  const double sign = slope < 0.0 ? -1.0 : 1.0;

  Samples                         samples{&r, &omega};
  gsl_multifit_nlinear_fdf        fdf;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  fdf.f                                  = erf_residual;
  fdf.df                                 = erf_jacobian;
  fdf.fvv                                = nullptr;
  fdf.n                                  = n;
  fdf.p                                  = 4;
  fdf.params                             = &samples;

  gsl_vector *x = gsl_vector_alloc(4);
  gsl_vector_set(x, 0, A0);
  gsl_vector_set(x, 1, sign * B0);
  gsl_vector_set(x, 2, R_c0);
  gsl_vector_set(x, 3, std::log(W0));

  gsl_error_handler_t            *old_handler = gsl_set_error_handler_off();
  gsl_multifit_nlinear_workspace *w =
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, 4);
  gsl_multifit_nlinear_init(x, &fdf, w);
  int       info = 0;
  const int status =
      gsl_multifit_nlinear_driver(max_iterations, 1e-12, 1e-12, 1e-14, nullptr, nullptr, &info, w);

  ErfProfileFit     fit;
  const gsl_vector *xs = gsl_multifit_nlinear_position(w);
  fit.A                = gsl_vector_get(xs, 0);
  fit.B                = gsl_vector_get(xs, 1);
  fit.R_c              = gsl_vector_get(xs, 2);
  fit.W                = std::exp(gsl_vector_get(xs, 3));
  double chi2          = 0.0;
  gsl_blas_ddot(gsl_multifit_nlinear_residual(w), gsl_multifit_nlinear_residual(w), &chi2);
  fit.rms        = std::sqrt(chi2 / static_cast<double>(n));
  fit.iterations = static_cast<int>(gsl_multifit_nlinear_niter(w));
  fit.converged  = status == GSL_SUCCESS && std::isfinite(fit.R_c) && std::isfinite(fit.W);

  gsl_multifit_nlinear_free(w);
  gsl_vector_free(x);
  gsl_set_error_handler(old_handler);
  return fit;
}



std::string band_fit_rejection(const ErfProfileFit       &fit,
                               const std::vector<double> &x,
                               const std::vector<double> &y,
                               const double               lo,
                               const double               hi,
                               const double               min_step,
                               const unsigned int         min_plateau_samples)
{
  // Not `converged` itself: with its tight tolerances the trust region may stop without progress
  // at a good fit; the plateau checks below test the fit against the data instead.
  if (!std::isfinite(fit.R_c) || !std::isfinite(fit.W) || !std::isfinite(fit.A) ||
      !std::isfinite(fit.B) || fit.W == 0.0)
    return "no_fit";
  if (fit.R_c < lo || fit.R_c > hi)
    return "centre_outside_cell";
  const double step = 2.0 * std::abs(fit.B);
  if (!(step >= min_step))
    return "no_step";
  // Distance from the centre towards the fast side, in units of W.
  const double direction = fit.B > 0.0 ? 1.0 : -1.0;
  const double W         = std::abs(fit.W);
  unsigned int slow = 0, fast = 0;
  for (std::size_t j = 0; j < x.size() && j < y.size(); ++j)
  {
    const double s = direction * (x[j] - fit.R_c) / W;
    if (s <= -1.0 && std::abs(y[j] - (fit.A - std::abs(fit.B))) <= 0.25 * step)
      ++slow;
    else if (s >= 1.0 && std::abs(y[j] - (fit.A + std::abs(fit.B))) <= 0.25 * step)
      ++fast;
  }
  if (slow < min_plateau_samples)
    return "no_static_plateau";
  if (fast < min_plateau_samples)
    return "no_rotating_plateau";
  return "";
}
} // namespace granflow
