#pragma once

#include "rheology/rheology_parameters.h"
#include "rheology/shear_viscosity.h"

#include <map>

namespace granflow::solver
{
/**
 * @brief The rheology's shear viscosity with the strain-rate floor of each continuation stage
 * (one ShearViscosity per floor, built on first use). Shared by the ring and planar runs.
 */
class StagedViscosity
{
public:
  explicit StagedViscosity(const rheology::RheologyParameters &rheology)
      : parameters(rheology)
  {
  }

  /** @brief The viscosity law with strain-rate floor @p floor [1/s]. */
  const rheology::ShearViscosity &at(const double floor)
  {
    if (last != nullptr && floor == last_floor)
      return *last;
    auto it = cache.find(floor);
    if (it == cache.end())
    {
      rheology::Regularization reg = parameters.regularization;
      reg.strain_rate_floor        = floor;
      it                           = cache
               .emplace(floor,
                        rheology::ShearViscosity(
                            parameters.material, parameters.create_friction_law(), reg))
               .first;
    }
    last       = &it->second;
    last_floor = floor;
    return *last;
  }

private:
  rheology::RheologyParameters               parameters;
  std::map<double, rheology::ShearViscosity> cache;
  const rheology::ShearViscosity            *last       = nullptr;
  double                                     last_floor = -1.0;
};
} // namespace granflow::solver
