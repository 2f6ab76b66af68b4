#include "dem_calibration/compare/band_table.h"

#include "core/csv_table.h"
#include "core/input_error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace granflow::compare
{
double interpolate(const std::vector<double> &x, const std::vector<double> &y, const double x0)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (x.empty() || !(x0 >= x.front() - 1e-12 * std::abs(x.front())) ||
      !(x0 <= x.back() + 1e-12 * std::abs(x.back())))
    return nan;
  if (x.size() == 1)
    return y.front();
  const auto   it = std::upper_bound(x.begin(), x.end(), x0);
  std::size_t  i = std::min<std::size_t>(std::max<std::ptrdiff_t>(it - x.begin(), 1), x.size() - 1);
  const double t = (x0 - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + std::clamp(t, 0.0, 1.0) * (y[i] - y[i - 1]);
}



BandTable BandTable::read(const std::string &path)
{
  const CsvTable      table = CsvTable::read(path);
  const auto          z     = table.column("z");
  const auto          R_c   = table.column("R_c");
  const auto          W     = table.column("W");
  const std::size_t   n     = z.size();
  const double        nan   = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> R_c_error(n, nan), W_error(n, nan);
  if (table.has_column("R_c_error"))
    R_c_error = table.column("R_c_error");
  if (table.has_column("W_error"))
    W_error = table.column("W_error");

  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return z[a] < z[b]; });
  BandTable band;
  for (const auto i : order)
    if (std::isfinite(z[i]) && std::isfinite(R_c[i]) && std::isfinite(W[i]))
    {
      band.z.push_back(z[i]);
      band.R_c.push_back(R_c[i]);
      band.W.push_back(W[i]);
      band.R_c_error.push_back(R_c_error[i]);
      band.W_error.push_back(W_error[i]);
    }
  if (band.z.empty())
    throw InputError("Band table '" + path + "' has no height with a finite R_c and W.");
  return band;
}



double BandTable::z_min() const
{
  return z.front();
}



double BandTable::z_max() const
{
  return z.back();
}



double BandTable::R_c_at(const double height) const
{
  return interpolate(z, R_c, height);
}



double BandTable::W_at(const double height) const
{
  return interpolate(z, W, height);
}



double BandTable::R_c_error_at(const double height) const
{
  return interpolate(z, R_c_error, height);
}



double BandTable::W_error_at(const double height) const
{
  return interpolate(z, W_error, height);
}
} // namespace granflow::compare
