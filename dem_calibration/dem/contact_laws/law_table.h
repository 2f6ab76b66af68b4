#pragma once

#include "dem_calibration/dem/contact_laws/contact_law.h"
#include "dem_calibration/dem/contact_laws/frictionless.h"
#include "dem_calibration/dem/contact_laws/linear_adhesion.h"
#include "dem_calibration/dem/contact_laws/linear_history_friction.h"
#include "dem_calibration/dem/contact_laws/linear_spring_dashpot.h"
#include "dem_calibration/dem/contact_laws/no_adhesion.h"
#include "dem_calibration/dem/contact_laws/willett_bridge.h"

#include <string>
#include <utility>
#include <vector>

namespace granflow::dem
{
/** @brief A list of law classes (a table of types). */
template <class... Laws>
struct LawList
{
};

/**
 * @brief The table of contact laws the parameter file can select. The force loop is
 * instantiated for every (normal, tangential, adhesion) combination of these lists; the first
 * law of each list whose selected_by(contact parameters) holds is used. Adding a law: its
 * header in contact_laws/ and its class in one list here (an adhesion law also gets its
 * AdhesionModel enumerator, the value of `DEM/Adhesion/Model`).
 */
using NormalLaws     = LawList<LinearSpringDashpot>;
using TangentialLaws = LawList<LinearHistoryFriction, Frictionless>;
using AdhesionLaws = LawList<NoAdhesion, WillettBridge<false>, WillettBridge<true>, LinearAdhesion>;

namespace internal
{
template <class... Laws>
std::vector<std::pair<std::string, AdhesionModel>> adhesion_names(LawList<Laws...>)
{
  std::vector<std::pair<std::string, AdhesionModel>> names;
  const auto                                         add = [&](const char *name, AdhesionModel m)
  {
    for (const auto &entry : names)
      if (entry.first == name)
        return;
    names.emplace_back(name, m);
  };
  (add(Laws::name, Laws::model), ...);
  return names;
}
} // namespace internal

/** @brief Names of `DEM/Adhesion/Model` (for parse_enum, enum_name and selection_of): one per
 * adhesion law of the table. */
inline const std::vector<std::pair<std::string, AdhesionModel>> &adhesion_model_names()
{
  static const auto names = internal::adhesion_names(AdhesionLaws{});
  return names;
}
} // namespace granflow::dem
