#pragma once

namespace granflow::migration::analytic
{
/** @brief Exponential integral Ei(u) (GSL). */
double exponential_integral(double u);

/** @brief The u > 0 with Ei(u) = @p y (Ei is increasing on (0, inf) from -inf to +inf). */
double inverse_exponential_integral(double y);

/**
 * @brief Drift-only solution Eq. 6.13 (Sec. 6.5.1) of the 1D planar problem with the Gaussian
 * band gdot = v/(W sqrt(pi)) exp(-(x/W)^2) and uniform Q_0 at t = 0, on the infinite line:
 * along the characteristics of Eq. 6.8, dx/dt = C x exp(-x^2/W^2) / W^3 with C = D_liq v/sqrt(pi),
 * Ei(x^2/W^2) - 2 C t/W^3 = Ei(x_0^2/W^2) and Q(x, t) = Q_0 x_0 exp(-x_0^2/W^2) / (x
 * exp(-x^2/W^2)). Defined for x != 0 (the limit at x = 0, Q_0 exp(-C t/W^3), is returned there).
 * Symmetric in x.
 */
double drift_only_density(double x, double t, double W, double v, double D_liq, double Q_0);

/** @brief The foot x_0 >= 0 of the Eq. 6.8 characteristic through (|x|, t) (Eq. 6.9). */
double drift_characteristic_foot(double x, double t, double W, double C);

/**
 * @brief Spreading Gaussian: Q_0 + A (sigma_0^2/sigma^2)^(n/2) exp(-r^2/(2 sigma^2)),
 * sigma^2 = sigma_0^2 + 2 D t, the solution of dQ/dt = D lap Q in @p n dimensions on the whole
 * space from Q_0 + A exp(-r^2/(2 sigma_0^2)); @p r2 = |x - x_0|^2.
 */
double spreading_gaussian(
    double r2, double t, double D, double sigma0, double A, double Q_0, unsigned int n);

/** @brief Sec. 6.4: peak of Q at t -> 0, where d^2 gdot/dx^2 is largest: sqrt(1.5) W. */
double initial_peak_position(double W);

/**
 * @brief Eq. 6.2 at t -> 0 on the infinite half line: the centroid of the positive part of
 * d^2 gdot/dx^2, int_{W/sqrt2}^inf x g'' / int g'' = sqrt(2) W (not sqrt(1.5) W: the centroid of
 * the positive lobe lies beyond its maximum).
 */
double initial_centroid_position(double W);
} // namespace granflow::migration::analytic
