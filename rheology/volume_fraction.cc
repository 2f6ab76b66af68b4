#include "rheology/volume_fraction.h"

#include <cmath>
#include <limits>

namespace granflow::rheology
{
VolumeFractionResult volume_fraction(const VolumeFractionCoefficients &c,
                                     const DimensionlessNumbers       &n)
{
  VolumeFractionResult r;
  r.f_I = 1.0 - n.I / c.I_c;
  // Eq. 3.2: the softness factor sees the repulsive pressure p_rep* = (1 + Bo) p*
  r.f_p = 1.0 + (1.0 + n.Bo) * n.p_star / c.p_c_star;
  // Eq. 3.3
  const double x = n.Bo / c.Bo_c;
  const double y = std::pow(x, c.alpha_phi);
  r.f_c          = 1.0 - y;
  // Eq. 3.4
  r.phi          = c.phi_o * r.f_I * r.f_p * r.f_c;
  r.dphi_dI      = -c.phi_o / c.I_c * r.f_p * r.f_c;
  r.dphi_dp_star = c.phi_o * r.f_I * (1.0 + n.Bo) / c.p_c_star * r.f_c;
  double dfc_dBo;
  if (x > 0.0)
    dfc_dBo = -c.alpha_phi * y / n.Bo;
  else
    dfc_dBo = c.alpha_phi > 1.0 ? 0.0
              : c.alpha_phi == 1.0
                  ? -1.0 / c.Bo_c
                  : -std::numeric_limits<double>::infinity(); // vertical tangent at Bo = 0
  r.dphi_dBo = c.phi_o * r.f_I * (n.p_star / c.p_c_star * r.f_c + r.f_p * dfc_dBo);
  return r;
}
} // namespace granflow::rheology
