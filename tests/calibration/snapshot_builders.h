#pragma once
// Small helpers to build hand-made DEM snapshots for the coarse-graining tests.
#include "dem_calibration/dem/snapshot.h"

#include <cmath>

namespace granflow::calibration::testing
{
inline dem::Vec3 cartesian(double r, double theta, double z)
{
  return {{r * std::cos(theta), r * std::sin(theta), z}};
}



inline void add_particle(dem::Snapshot   &s,
                         std::int64_t     id,
                         const dem::Vec3 &x,
                         double           radius,
                         double           density,
                         std::uint8_t     flags = 0,
                         const dem::Vec3 &v     = {{0, 0, 0}})
{
  s.id.push_back(id);
  s.position.push_back(x);
  s.velocity.push_back(v);
  s.angular_velocity.push_back({{0, 0, 0}});
  s.radius.push_back(radius);
  s.mass.push_back(density * 4.0 / 3.0 * M_PI * radius * radius * radius);
  s.film_volume.push_back(0.0);
  s.flags.push_back(flags);
}



inline void add_contact(dem::Snapshot   &s,
                        std::int64_t     i,
                        std::int64_t     j,
                        const dem::Vec3 &xi,
                        const dem::Vec3 &branch,
                        const dem::Vec3 &force,
                        double           ri,
                        double           overlap = 0.0)
{
  s.contact_i.push_back(i);
  s.contact_j.push_back(j);
  const double l = std::sqrt(branch[0] * branch[0] + branch[1] * branch[1] + branch[2] * branch[2]);
  const double a = (ri - 0.5 * overlap) / l;
  s.contact_point.push_back(
      {{xi[0] - a * branch[0], xi[1] - a * branch[1], xi[2] - a * branch[2]}});
  s.force.push_back(force);
  s.branch.push_back(branch);
  s.overlap.push_back(overlap);
  s.bridge_volume.push_back(0.0);
  s.wet.push_back(0);
}
} // namespace granflow::calibration::testing
