#pragma once

#include "dem_calibration/ptv/centre_fit.h"
#include "dem_calibration/ptv/detections.h"
#include "dem_calibration/ptv/parameters.h"
#include "dem_calibration/ptv/surface_band.h"

#include <cstddef>
#include <string>
#include <vector>

namespace granflow
{
class RunDirectory;
}

namespace granflow::ptv
{
/**
 * @brief Everything `granflow ptv` computes from one set of detections.
 */
struct PtvResult
{
  std::size_t    n_detections = 0, n_frames = 0, n_tracks = 0, n_samples = 0;
  double         mean_track_length = 0.0; ///< [frames]
  RotationCentre centre;                  ///< [m] (physical frame)
  Vec2           centre_px{0, 0};         ///< the same in image coordinates [px]
  Vec2           centre_px_error{0, 0};   ///< its standard errors [px]
  double         sense = 1.0;             ///< +1 counterclockwise, -1 clockwise
  VelocityGrid   grid;                    ///< coarse-grained surface velocity
  OmegaProfile   profile;                 ///< omega(r) used in the fit
  SurfaceBandFit fit;                     ///< as fitted to the profile (fit errors only)
  double         W = 0.0;                 ///< reported width (kernel-corrected for grid profiles)

  /**
   * @brief Standard errors reported: the fit's, combined in quadrature with the part that the
   * uncertainty of a fitted centre causes (re-fits with the centre moved by +-1 standard error
   * in x and in y; zero for a given centre).
   */
  double amplitude_error = 0.0, R_c_error = 0.0, W_error = 0.0, slip_error = 0.0;
  /** @brief The centre-of-rotation part of those errors alone. */
  double amplitude_error_centre = 0.0, R_c_error_centre = 0.0, W_error_centre = 0.0,
         slip_error_centre = 0.0;
};



/**
 * @brief The pipeline: link, differentiate, centre (Eq. 7.2), coarse-grain, profile, fit
 * (Eq. 7.3/7.6).
 * @throws ComputationError when too little data survives a step (named in the message).
 */
PtvResult analyse_detections(const std::vector<Detection> &detections,
                             const PtvParameters          &parameters);



/**
 * @brief surface_band.csv: header and one row (columns in docs/ptv.md).
 */
std::string surface_band_csv(const PtvResult &result, const PtvParameters &parameters);



/**
 * @brief Write surface_band.csv, omega_profile.csv, surface_velocity.csv and summary.json
 * into @p directory (each atomically).
 */
void write_results(const RunDirectory  &directory,
                   const PtvResult     &result,
                   const PtvParameters &parameters);
} // namespace granflow::ptv
