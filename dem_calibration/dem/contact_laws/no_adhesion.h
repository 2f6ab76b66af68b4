#pragma once

#include "dem_calibration/dem/contact_laws/contact_law.h"

namespace granflow::dem
{
/** @brief Adhesion law of dry particles: no attraction (Adhesion/Model = none). */
class NoAdhesion
{
public:
  static constexpr const char   *name  = "none";
  static constexpr AdhesionModel model = AdhesionModel::none;
  static bool selected_by(const ContactParameters &c) { return c.adhesion == AdhesionModel::none; }

  NoAdhesion(const ContactParameters &, double) {}
  double touching(PairContact &, std::uint32_t, double, double, double, BridgeEvents &) const
  {
    return 0;
  }
  double
  separated(PairContact &, std::uint32_t, double, double, double, double, BridgeEvents &) const
  {
    return 0;
  }
};
} // namespace granflow::dem
