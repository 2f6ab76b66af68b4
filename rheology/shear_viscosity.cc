#include "rheology/shear_viscosity.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace granflow::rheology
{
ShearViscosity::ShearViscosity(const Material                    &material,
                               std::shared_ptr<const FrictionLaw> friction_law,
                               const Regularization              &regularization)
    : mat(material)
    , law(std::move(friction_law))
    , reg(regularization)
{
  if (!law)
    throw std::invalid_argument("ShearViscosity needs a friction law.");
  if (!(reg.strain_rate_floor > 0.0) || !(reg.pressure_floor > 0.0))
    throw std::invalid_argument(
        "regularization: strain rate floor and pressure floor must be > 0.");
  if (!(reg.viscosity_min > 0.0) || !(reg.viscosity_max > reg.viscosity_min))
    throw std::invalid_argument("regularization: need 0 < minimum viscosity < maximum viscosity.");
}



ViscosityResult ShearViscosity::evaluate(const double gdot, const double p) const
{
  if (!std::isfinite(gdot) || gdot < 0.0)
  {
    std::ostringstream msg;
    msg << "strain rate gdot = " << gdot << " 1/s is invalid: it must be finite and >= 0.";
    throw std::invalid_argument(msg.str());
  }
  if (!std::isfinite(p) || p < 0.0)
  {
    std::ostringstream msg;
    msg << "pressure p = " << p << " Pa is invalid: it must be finite and >= 0.";
    throw std::invalid_argument(msg.str());
  }

  ViscosityResult r;
  const double    g0 = reg.strain_rate_floor;
  r.gdot_reg         = std::sqrt(gdot * gdot + g0 * g0);
  const bool floored = p < reg.pressure_floor;
  r.p_eff            = floored ? reg.pressure_floor : p;

  const DimensionlessNumbersWithDerivatives n = dimensionless_numbers(mat, r.gdot_reg, r.p_eff);
  r.numbers                                   = n.value;
  r.friction                                  = law->evaluate(n.value);
  const double mu                             = r.friction.mu;

  // DESIGN 2: s = 2 eta_s D with eta_s = mu p / (2 gdot), so tau = sqrt(s:s/2) = mu p.
  // (Eq. 2.5/A.5 quote eta = mu p / gdot; the factor 2 is the tensor convention only.)
  const double scale = r.p_eff / (2.0 * r.gdot_reg);
  r.eta              = mu * scale;

  const double deta_dgreg = r.friction.dmu_dI * n.dI_dgdot * scale - r.eta / r.gdot_reg;
  r.deta_dgdot            = deta_dgreg * gdot / r.gdot_reg;
  if (!floored)
  {
    const double dmu_dp = r.friction.dmu_dI * n.dI_dp + r.friction.dmu_dp_star * n.dpstar_dp +
                          r.friction.dmu_dpg_star * n.dpgstar_dp + r.friction.dmu_dBo * n.dBo_dp;
    r.deta_dp = dmu_dp * scale + mu / (2.0 * r.gdot_reg);
  }

  if (r.eta < reg.viscosity_min || r.eta > reg.viscosity_max)
  {
    r.eta        = r.eta < reg.viscosity_min ? reg.viscosity_min : reg.viscosity_max;
    r.deta_dgdot = 0.0;
    r.deta_dp    = 0.0;
    r.clipped    = true;
  }
  return r;
}
} // namespace granflow::rheology
