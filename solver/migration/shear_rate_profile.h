#pragma once

#include "solver/migration/migration_parameters.h"

#include <vector>

namespace granflow::migration
{
/**
 * @brief The shear band of Eq. 6.1 at one height: centre, width and amplitude of the Gaussian.
 */
struct BandSlice
{
  double z      = 0.0; ///< height [m]
  double centre = 0.0; ///< x (r) of the band centre [m]
  double width  = 0.0; ///< W [m]
  double B      = 0.5; ///< erf amplitude of Eq. 2.28 (ring, from a fit); 0.5 = full velocity jump
};



/**
 * @brief The shear-rate field gdot(x, z) that drives Eq. 6.1.
 *
 * gdot here is the shear rate of Ch. 6 (Sec. 6.2.3): the full velocity gradient across the band,
 * gdot = v/(W sqrt(pi)) exp(-(x/W)^2) for a velocity profile (v/2) erf(x/W). That is twice the
 * strain-rate measure of Eq. 2.4 (simple shear du/dy = s has sqrt(D:D/2) = s/2); D_liq of
 * Sec. 6.3.1 belongs to this definition, so every source below uses it:
 * - prescribed planar: v constant, centre x = 0, W(z) from Eq. 2.34 with a floor;
 * - prescribed ring: local velocity jump 2 pi f r, centre on the straight line from (R_s, 0) to
 *   (Top centre, H), W(z) from Eq. 2.34;
 * - band rows (shear_band.csv): omega = A + B erf((r - R_c)/W) gives
 *   r d(u_theta/r)/dr = 2 pi f r 2B/(W sqrt(pi)) exp(-((r - R_c)/W)^2): the Gaussian with jump
 *   2 pi f r 2B; R_c, W, B are interpolated linearly in z (held constant below the lowest and
 *   above the highest row; W never below Minimum width);
 * - planar band rows (a `granflow solve` with Cell = planar): v_y / v = A + B erf((x - x_c)/W),
 *   R_c column = x_c, so gdot = v 2B/(W sqrt(pi)) exp(-((x - x_c)/W)^2), v = Velocity jump.
 */
class ShearRateProfile
{
public:
  /** @brief Prescribed or constant shear rate from @p parameters. */
  explicit ShearRateProfile(const MigrationParameters &parameters);

  /** @brief Gaussian band from fitted rows (ring cell, f = @p rotation_frequency). */
  ShearRateProfile(const MigrationParameters    &parameters,
                   const std::vector<BandSlice> &rows,
                   double                        rotation_frequency);

  /** @brief gdot [1/s] at (x, z) (x = r for the ring cell). */
  double shear_rate(double x, double z) const;

  /** @brief The band at height @p z (centre and width; for a constant rate: mid-cell, NaN). */
  BandSlice band(double z) const;

  /** @brief Velocity jump across the band at (x, z) [m/s] (NaN for a constant rate). */
  double velocity_jump(double x, double z) const;

  /** @brief True for the constant-rate source (no band). */
  bool is_constant() const { return constant; }

private:
  MigrationParameters    p;
  std::vector<BandSlice> table;
  double                 frequency = 0.0;
  bool                   constant  = false;
  bool                   tabulated = false;
};



/**
 * @brief Read the rows of a shear_band.csv (columns z, R_c, W, B; rows with non-finite or
 * non-positive W are skipped). @throws InputError if the file cannot be read or has no valid row.
 */
std::vector<BandSlice> read_band_slices(const std::string &path);
} // namespace granflow::migration
