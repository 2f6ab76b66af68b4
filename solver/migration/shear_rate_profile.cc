#include "solver/migration/shear_rate_profile.h"

#include "core/csv_table.h"
#include "core/input_error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granflow::migration
{
namespace
{
constexpr double sqrt_pi = 1.7724538509055160273;
constexpr double two_pi  = 6.2831853071795864769;



// Eq. 2.34 with the floor near the bottom, where [1 - (1 - z/H)^2]^beta -> 0.
double band_width(const MigrationParameters &p, const double z)
{
  const double s = std::clamp(z / p.height, 0.0, 1.0);
  const double w = p.top_width * std::pow(1.0 - (1.0 - s) * (1.0 - s), p.width_exponent);
  return std::max(w, p.minimum_width);
}
} // namespace



ShearRateProfile::ShearRateProfile(const MigrationParameters &parameters)
    : p(parameters)
    , constant(parameters.source == ShearRateSource::constant)
{
}



ShearRateProfile::ShearRateProfile(const MigrationParameters    &parameters,
                                   const std::vector<BandSlice> &rows,
                                   const double                  rotation_frequency)
    : p(parameters)
    , table(rows)
    , frequency(rotation_frequency)
    , tabulated(true)
{
  if (table.empty())
    throw InputError("the shear band table has no rows.");
  std::sort(
      table.begin(), table.end(), [](const BandSlice &a, const BandSlice &b) { return a.z < b.z; });
}



BandSlice ShearRateProfile::band(const double z) const
{
  BandSlice b;
  b.z = z;
  if (constant)
  {
    b.centre = 0.5 * (p.x_min() + p.x_max());
    b.width  = std::numeric_limits<double>::quiet_NaN();
    return b;
  }
  if (tabulated)
  {
    if (z <= table.front().z)
      b = table.front();
    else if (z >= table.back().z)
      b = table.back();
    else
    {
      const auto hi = std::upper_bound(
          table.begin(), table.end(), z, [](double v, const BandSlice &s) { return v < s.z; });
      const auto   lo = hi - 1;
      const double t  = (z - lo->z) / (hi->z - lo->z);
      b.centre        = lo->centre + t * (hi->centre - lo->centre);
      b.width         = lo->width + t * (hi->width - lo->width);
      b.B             = lo->B + t * (hi->B - lo->B);
    }
    b.z     = z;
    b.width = std::max(b.width, p.minimum_width);
    return b;
  }
  b.width = band_width(p, z);
  if (p.geometry == Geometry::planar)
    b.centre = 0.0;
  else
  {
    const double s = std::clamp(z / p.height, 0.0, 1.0);
    b.centre       = p.split_radius + s * (p.top_centre - p.split_radius);
  }
  return b;
}



double ShearRateProfile::velocity_jump(const double x, const double z) const
{
  if (constant)
    return std::numeric_limits<double>::quiet_NaN();
  if (tabulated) // ring: omega = u_theta / (2 pi f r); planar: v_y / v (planar_run.h)
    return (p.geometry == Geometry::planar ? p.velocity_jump : two_pi * frequency * x) * 2.0 *
           band(z).B;
  if (p.geometry == Geometry::planar)
    return p.velocity_jump;
  return two_pi * p.rotation_frequency * x;
}



double ShearRateProfile::shear_rate(const double x, const double z) const
{
  if (constant)
    return p.constant_shear_rate;
  const BandSlice b = band(z);
  const double    u = (x - b.centre) / b.width;
  // Sec. 6.2.3: gdot = v / (W sqrt(pi)) exp(-(x/W)^2).
  return velocity_jump(x, z) / (b.width * sqrt_pi) * std::exp(-u * u);
}



std::vector<BandSlice> read_band_slices(const std::string &path)
{
  const CsvTable            table = CsvTable::read(path);
  const std::vector<double> z     = table.column("z");
  const std::vector<double> R_c   = table.column("R_c");
  const std::vector<double> W     = table.column("W");
  const std::vector<double> B =
      table.has_column("B") ? table.column("B") : std::vector<double>(z.size(), 0.5);
  std::vector<BandSlice> rows;
  for (std::size_t k = 0; k < z.size(); ++k)
    if (std::isfinite(z[k]) && std::isfinite(R_c[k]) && std::isfinite(W[k]) && W[k] > 0 &&
        std::isfinite(B[k]))
      rows.push_back({z[k], R_c[k], W[k], std::abs(B[k])});
  if (rows.empty())
    throw InputError("shear band file '" + path +
                     "' has no row with a finite band (z, R_c, W > 0).");
  return rows;
}
} // namespace granflow::migration
