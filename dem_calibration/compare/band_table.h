#pragma once

#include <string>
#include <vector>

namespace granflow::compare
{
/**
 * @brief A shear-band table as written by `granflow solve` (shear_band.csv) and
 * `granflow calibrate` (dem_shear_band.csv): columns z,R_c,W,A,B,gdot_max,p,I_centre,fit_rms
 * (SI), optionally R_c_error and W_error (standard errors of the erf fit). Rows whose fit failed
 * (non-finite R_c or W) are dropped on reading.
 */
struct BandTable
{
  std::vector<double> z, R_c, W, R_c_error, W_error;

  /** @brief Read a band table. @throws InputError if the file or a needed column is missing. */
  static BandTable read(const std::string &path);

  /** @brief Number of heights. */
  std::size_t size() const { return z.size(); }

  /** @brief Lowest and highest height. */
  double z_min() const;
  double z_max() const;

  /** @brief R_c and W linearly interpolated at @p height (NaN outside [z_min, z_max]). */
  double R_c_at(double height) const;
  double W_at(double height) const;
  double R_c_error_at(double height) const;
  double W_error_at(double height) const;
};



/**
 * @brief Linear interpolation of (x, y) at @p x0 (x ascending); NaN outside the range.
 */
double interpolate(const std::vector<double> &x, const std::vector<double> &y, double x0);
} // namespace granflow::compare
