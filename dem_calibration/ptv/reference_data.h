#pragma once

#include <string>
#include <vector>

namespace granflow::ptv
{
/**
 * @brief One measured surface shear band of thesis Tables 7.1-7.4 (glass beads, d = 1.70 mm),
 * in SI units.
 */
struct ReferenceSurfaceBand
{
  std::string series;           ///< e.g. filling_height_exp1, rotation_rate, glycerol
  std::string liquid;           ///< dry, glycerol 80%, silicon oil 1000 St
  double      saturation = 0.0; ///< liquid saturation S* (Eq. 7.1) [-]
  double      f          = 0.0; ///< rotation frequency [rev/s]
  double      H          = 0.0; ///< filling height [m]
  double      W          = 0.0; ///< band width [m]
  double      R_c        = 0.0; ///< band centre [m]
  double      slip       = 0.0; ///< wall slip s (Eq. 7.6); NaN where the table gives none
  std::string source;           ///< table of the thesis
};



/**
 * @brief Read the reference table (columns series, liquid, saturation, f_rev_per_s, H_mm,
 * W_mm, R_c_mm, slip, source; lengths in mm in the file, converted to m).
 * @throws InputError naming the file and line for a missing column or a bad number.
 */
std::vector<ReferenceSurfaceBand> read_reference_surface_bands(const std::string &path);
} // namespace granflow::ptv
