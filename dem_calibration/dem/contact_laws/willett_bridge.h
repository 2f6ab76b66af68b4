#pragma once

#include "dem_calibration/dem/contact_laws/contact_law.h"

namespace granflow::dem
{
/**
 * @brief Adhesion law of a Willett liquid bridge (DESIGN 3.5, Eqs. 5.1-5.3): the bridge forms
 * at contact and pulls with f_max = 2 pi r_eff sigma cos(theta) while the pair touches; across a
 * gap S it pulls with f_max / (1 + 1.05 S' + 2.5 S'^2), S' = S sqrt(r_eff / V_b), and ruptures
 * at S_c = (1 + theta/2) V_b^(1/3); r_eff = 2 r_a r_b / (r_a + r_b).
 *
 * Without liquid migration every bridge holds the fixed volume V_b. With @p migration
 * (Eqs. 5.4-5.6) a touching dry pair is queued for a formation from the films and a rupture
 * is queued with its volume; the engine moves the liquid after the force pass.
 */
template <bool migration>
class WillettBridge
{
public:
  static constexpr const char   *name  = "willett";
  static constexpr AdhesionModel model = AdhesionModel::willett;
  static bool                    selected_by(const ContactParameters &c)
  {
    return c.adhesion == AdhesionModel::willett && c.liquid_migration == migration;
  }

  WillettBridge(const ContactParameters &c, double /*time_step*/)
      : force_per_radius(2 * M_PI * c.surface_tension * std::cos(c.contact_angle))
      , rupture_factor(1 + c.contact_angle / 2)
      , rupture_factor_cubed(rupture_factor * rupture_factor * rupture_factor)
      , bridge_volume(c.bridge_volume)
  {
  }
  double touching(PairContact        &p,
                  const std::uint32_t pair,
                  const double        ra,
                  const double        rb,
                  const double        rs,
                  BridgeEvents       &events) const
  {
    if (p.state & PairContact::wet)
      return force_per_radius * 2 * ra * rb / rs;
    if constexpr (migration)
    {
      events.formations.push_back(pair);
      return 0;
    }
    else
    {
      p.state |= PairContact::wet;
      p.bridge = bridge_volume;
      return force_per_radius * 2 * ra * rb / rs;
    }
  }
  double separated(PairContact        &p,
                   const std::uint32_t pair,
                   const double        S,
                   const double        ra,
                   const double        rb,
                   const double        rs,
                   BridgeEvents       &events) const
  {
    const double volume = p.bridge;
    if (ruptures(S, volume)) // Eq. 5.3
    {
      p.state &= ~PairContact::wet;
      p.bridge = 0;
      if constexpr (migration)
      {
        events.ruptures.push_back(pair);
        events.rupture_volumes.push_back(volume);
      }
      return 0;
    }
    const double reff = 2 * ra * rb / rs;
    const double s    = S * std::sqrt(reff / volume);
    return force_per_radius * reff / (1 + 1.05 * s + 2.5 * s * s); // Eq. 5.1
  }

private:
  /** @brief S >= S_c = (1 + theta/2) V^(1/3) (Eq. 5.3), decided on S^3 against
   * (1 + theta/2)^3 V (no cube root per bridge and step); near the rupture distance, where the
   * two forms could round differently, by the cube root itself. */
  bool ruptures(const double S, const double volume) const
  {
    const double lhs = S * S * S, rhs = rupture_factor_cubed * volume;
    if (std::abs(lhs - rhs) > 1e-9 * rhs)
      return lhs > rhs;
    return S >= rupture_factor * std::cbrt(volume);
  }

  double force_per_radius; ///< 2 pi sigma cos(theta) (N/m)
  double rupture_factor;   ///< 1 + theta / 2
  double rupture_factor_cubed;
  double bridge_volume; ///< V_b without migration (m^3)
};
} // namespace granflow::dem
