#include "solver/migration/analytic.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_sf_expint.h>

#include <cmath>
#include <stdexcept>

namespace granflow::migration::analytic
{
namespace
{
constexpr double sqrt_pi = 1.7724538509055160273;



// int_a^b e^s/s ds for 0 < a < b close to each other (8-point Gauss-Legendre, relative error
// far below 1e-14 when b - a << a).
double ei_difference(const double a, const double b)
{
  static const double xg[4] = {
      0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
  static const double wg[4] = {
      0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
  const double m = 0.5 * (a + b), h = 0.5 * (b - a);
  double       sum = 0.0;
  for (int k = 0; k < 4; ++k)
    for (const double s : {m - h * xg[k], m + h * xg[k]})
      sum += wg[k] * std::exp(s - b) / s; // scaled by e^-b against overflow
  return sum * h;                         // times e^b by the caller
}
} // namespace



double exponential_integral(const double u)
{
  gsl_sf_result        result;
  gsl_error_handler_t *old    = gsl_set_error_handler_off();
  const int            status = gsl_sf_expint_Ei_e(u, &result);
  gsl_set_error_handler(old);
  if (status != GSL_SUCCESS)
    throw std::domain_error("Ei(" + std::to_string(u) + ") failed");
  return result.val;
}



double inverse_exponential_integral(const double y)
{
  // Bracket in log u, bisect, then Newton (Ei'(u) = e^u / u).
  double lo = -700.0, hi = std::log(700.0);
  for (int k = 0; k < 200 && hi - lo > 1e-15 * std::max(1.0, std::abs(hi)); ++k)
  {
    const double mid = 0.5 * (lo + hi);
    if (exponential_integral(std::exp(mid)) < y)
      lo = mid;
    else
      hi = mid;
  }
  double u = std::exp(0.5 * (lo + hi));
  for (int k = 0; k < 3; ++k)
    u -= (exponential_integral(u) - y) * u * std::exp(-u);
  return u;
}



double drift_characteristic_foot(const double x, const double t, const double W, const double C)
{
  const double ax = std::abs(x);
  const double u  = ax * ax / (W * W);
  const double dy = 2.0 * C * t / (W * W * W); // Ei(u) - Ei(u_0), Eq. 6.9
  if (ax == 0.0)
    return 0.0;
  if (u < 30.0)
    return W * std::sqrt(inverse_exponential_integral(exponential_integral(u) - dy));
  // Far out Ei(u) is huge and the difference dy tiny: solve int_{u-d}^u e^s/s ds = dy for d by
  // Newton, without forming Ei(u) - dy.
  double d = dy * u * std::exp(-u);
  for (int k = 0; k < 30; ++k)
  {
    if (d >= u)
      d = 0.5 * u;
    const double f    = ei_difference(u - d, u) - dy * std::exp(-u);
    const double df   = std::exp(-d) / (u - d);
    const double step = f / df;
    d -= step;
    if (std::abs(step) <= 1e-16 * std::max(d, 1e-300))
      break;
  }
  return W * std::sqrt(u - d);
}



double drift_only_density(const double x,
                          const double t,
                          const double W,
                          const double v,
                          const double D_liq,
                          const double Q_0)
{
  const double C  = D_liq * v / sqrt_pi;
  const double ax = std::abs(x);
  if (ax < 1e-9 * W)
    return Q_0 * std::exp(-C * t / (W * W * W)); // x_0 = x exp(-C t/W^3) near the centre
  const double x0 = drift_characteristic_foot(ax, t, W, C);
  // Eq. 6.13: Q_0 x_0 exp(-x_0^2/W^2) / (x exp(-x^2/W^2)).
  return Q_0 * (x0 / ax) * std::exp((ax * ax - x0 * x0) / (W * W));
}



double spreading_gaussian(const double       r2,
                          const double       t,
                          const double       D,
                          const double       sigma0,
                          const double       A,
                          const double       Q_0,
                          const unsigned int n)
{
  const double s2 = sigma0 * sigma0 + 2.0 * D * t;
  return Q_0 + A * std::pow(sigma0 * sigma0 / s2, 0.5 * n) * std::exp(-r2 / (2.0 * s2));
}



double initial_peak_position(const double W)
{
  return std::sqrt(1.5) * W;
}



double initial_centroid_position(const double W)
{
  return std::sqrt(2.0) * W;
}
} // namespace granflow::migration::analytic
