#pragma once

#include <string>

namespace granflow::calibration
{
/**
 * @brief A coarse-graining kernel psi(dr, dz) on the r-z half plane, normalised so that
 * int psi dr dz = 1 (Weinhart et al. 2012, toroidal averaging): a particle at (r_i, z_i)
 * contributes q psi(R - r_i, Z - z_i) / (theta_w R) to the field density of q at (R, Z), which
 * conserves the integral of q over the wedge of opening angle theta_w exactly.
 *
 * Both kernels are radially symmetric in (dr, dz) and are parametrised by the same width w, the
 * standard deviation of each coordinate, so results with either kernel are comparable:
 * - Gaussian: psi = exp(-rho^2 / (2 w^2)) / (2 pi w^2 (1 - exp(-c^2/2))), cut off at rho = c w
 *   (c = 3 by default) and renormalised over the disc.
 * - Lucy: psi = 5 / (pi h^2) (1 + 3 x)(1 - x)^3, x = rho / h < 1, with support h = sqrt(11.2) w
 *   (its second moment per coordinate is 5 h^2 / 56 = w^2).
 */
class Kernel
{
public:
  /** @brief Kernel shapes. */
  enum class Type
  {
    gaussian,
    lucy
  };

  /**
   * @brief A kernel of @p type and width @p width (m); @p cutoff_widths is the Gaussian cut-off
   * in units of w (ignored for Lucy, whose support is fixed by w).
   */
  Kernel(Type type, double width, double cutoff_widths = 3.0);

  /** @brief Radius of the support (m): c w (Gaussian) or sqrt(11.2) w (Lucy). */
  double cutoff() const { return support; }

  /** @brief The width w (m). */
  double width() const { return w; }

  /** @brief The kernel type. */
  Type type() const { return kind; }

  /** @brief psi(dr, dz) (1/m^2), dr = R - r_i, dz = Z - z_i. */
  double value(double dr, double dz) const;

  /**
   * @brief psi and its derivatives with respect to the evaluation point (R, Z)
   * (1/m^2 and 1/m^3).
   */
  void
  value_and_gradient(double dr, double dz, double &psi, double &dpsi_dR, double &dpsi_dZ) const;

  /** @brief "gaussian" or "lucy". */
  static Type type_from_string(const std::string &name);

private:
  Type   kind;
  double w;
  double support;
  double normalisation;
};
} // namespace granflow::calibration
