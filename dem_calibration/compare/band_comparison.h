#pragma once

#include "core/csv_table.h"
#include "dem_calibration/compare/band_table.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace granflow::compare
{
/**
 * @brief A measured surface band (PTV or a published table): centre R_c and width W at the free
 * surface with their standard errors where known (NaN otherwise). SI units.
 */
struct SurfaceBand
{
  std::string label;
  double      R_c       = 0.0;
  double      W         = 0.0;
  double      R_c_error = 0.0;
  double      W_error   = 0.0;
};



/**
 * @brief Read the surface bands of an experiment file that match filling height @p H [m]:
 * either a `granflow ptv` surface_band.csv (columns R_c, W in m, optional R_c_error, W_error,
 * source) or a reference table with columns H_mm, R_c_mm, W_mm (e.g. the thesis Tables 7.1-7.4),
 * of which only rows within 0.5 mm of @p H are used. @throws InputError if nothing matches.
 */
std::vector<SurfaceBand> read_surface_bands(const std::string &path, double H);



/**
 * @brief Continuum band vs a reference band (DEM) at common heights.
 */
struct BandComparison
{
  CsvTable       table;   ///< comparison.csv
  nlohmann::json summary; ///< comparison.json
};



/**
 * @brief Interpolate both band tables to the continuum heights inside the common height range
 * and measure the differences: max and RMS |dR_c|, mean relative width error |W_c - W_d|/W_d.
 * Either reference may be absent; @p experiment bands are compared at the continuum surface.
 * The torque ratio is that of the magnitudes, |torque_continuum| / |torque_dem|.
 */
BandComparison compare_bands(const BandTable                &continuum,
                             const std::optional<BandTable> &dem,
                             const std::vector<SurfaceBand> &experiment,
                             const std::optional<double>    &torque_continuum,
                             const std::optional<double>    &torque_dem);



/**
 * @brief The torque on the rotating boundary of a run directory [N m, full 2 pi cell]: the
 * `torque_rotating_Nm` of its summary.json or calibration.json, if any.
 */
std::optional<double> read_torque(const std::string &directory);



/** @brief Mean DEM torque of a shear window (read_dem_torque()). */
struct DemTorque
{
  double      torque_Nm = 0.0;            ///< mean |torque_rotating_full_cell| [N m]
  double      start_s = 0.0, end_s = 0.0; ///< shear-time window averaged [s]
  std::size_t n_rows = 0;
};



/**
 * @brief The torque on the rotating walls of a `granflow dem` run [N m, full 2 pi cell, as a
 * magnitude]: the mean of |torque_rotating_full_cell| in @p directory/torque.csv over the rows
 * with shear_time >= @p start_time [s]; a negative @p start_time means the second half of the
 * shear (as the validation report averages).
 * @throws InputError if the file is missing or no row lies in the window.
 */
DemTorque read_dem_torque(const std::string &directory, double start_time);
} // namespace granflow::compare
