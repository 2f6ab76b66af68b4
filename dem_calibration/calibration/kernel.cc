#include "dem_calibration/calibration/kernel.h"

#include <cmath>
#include <stdexcept>

namespace granflow::calibration
{
Kernel::Kernel(const Type type, const double width, const double cutoff_widths)
    : kind(type)
    , w(width)
{
  if (!(width > 0.0) || !std::isfinite(width))
    throw std::invalid_argument("Kernel: the width must be a positive number.");
  if (kind == Type::gaussian)
  {
    if (!(cutoff_widths > 0.0))
      throw std::invalid_argument("Kernel: the Gaussian cut-off must be positive.");
    support = cutoff_widths * w;
    // Renormalise over the disc rho < c w so the truncated kernel still integrates to one.
    normalisation =
        1.0 / (2.0 * M_PI * w * w * (1.0 - std::exp(-0.5 * cutoff_widths * cutoff_widths)));
  }
  else
  {
    // Second moment per coordinate of the 2D Lucy kernel is 5 h^2 / 56; matching it to w^2.
    support       = std::sqrt(11.2) * w;
    normalisation = 5.0 / (M_PI * support * support);
  }
}



double Kernel::value(const double dr, const double dz) const
{
  const double rho2 = dr * dr + dz * dz;
  if (rho2 >= support * support)
    return 0.0;
  if (kind == Type::gaussian)
    return normalisation * std::exp(-0.5 * rho2 / (w * w));
  const double x = std::sqrt(rho2) / support;
  const double y = 1.0 - x;
  return normalisation * (1.0 + 3.0 * x) * y * y * y;
}



void Kernel::value_and_gradient(
    const double dr, const double dz, double &psi, double &dpsi_dR, double &dpsi_dZ) const
{
  const double rho2 = dr * dr + dz * dz;
  if (rho2 >= support * support)
  {
    psi = dpsi_dR = dpsi_dZ = 0.0;
    return;
  }
  if (kind == Type::gaussian)
  {
    psi             = normalisation * std::exp(-0.5 * rho2 / (w * w));
    const double dg = -psi / (w * w);
    dpsi_dR         = dg * dr;
    dpsi_dZ         = dg * dz;
    return;
  }
  const double x = std::sqrt(rho2) / support;
  const double y = 1.0 - x;
  psi            = normalisation * (1.0 + 3.0 * x) * y * y * y;
  // d/d rho of (1 + 3x)(1 - x)^3 = -12 x (1 - x)^2 / h, and d rho / dR = dr / rho.
  const double dg = -12.0 * normalisation * y * y / (support * support);
  dpsi_dR         = dg * dr;
  dpsi_dZ         = dg * dz;
}



Kernel::Type Kernel::type_from_string(const std::string &name)
{
  if (name == "gaussian")
    return Type::gaussian;
  if (name == "lucy")
    return Type::lucy;
  throw std::invalid_argument("Kernel: unknown type '" + name + "' (gaussian|lucy).");
}
} // namespace granflow::calibration
