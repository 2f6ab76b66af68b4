#pragma once

#include "dem_calibration/ptv/detections.h"
#include "dem_calibration/ptv/surface_band.h"
#include "dem_calibration/ptv/tracking.h"

#include <cstdint>
#include <vector>

namespace granflow::ptv
{
/**
 * @brief Specification of a synthetic tracer experiment: tracers on the free surface rotate
 * rigidly on circles about the centre with the angular velocity 2 pi f omega(r) of Eq. 7.6;
 * the camera sees a window of the surface, detects each visible tracer with Gaussian position
 * noise, and misses a detection with a given probability.
 *
 * Tracers sit on rings of radius r_min + (k + 1/2) ring spacing (k = 0, 1, ...), each ring
 * holding the same number of tracers evenly spaced in angle (random phase per ring). Tracers
 * of one ring move rigidly together and rings are one ring spacing apart, so any two tracers
 * stay at least min(ring spacing, ring-neighbour distance) apart at all times: the linking
 * guarantee of link_tracks() can be checked exactly.
 */
struct SyntheticSpec
{
  SurfaceBandModel band{0.95, 0.065, 0.012, 0.15}; ///< true omega(r) (Eq. 7.6)
  double           rotation_frequency = 0.03;      ///< f [rev/s]
  Vec2             centre_px{571.3, 380.7};        ///< centre of rotation in the image [px]
  Vec2             image_size_px{1120.0, 744.0};   ///< camera window [px]
  double           pixel_size       = 2.0e-4;      ///< [m/px]
  bool             y_axis_down      = true;        ///< image rows grow downwards
  double           frame_rate       = 120.0;       ///< [1/s]
  int              n_frames         = 60;          ///< frames 0 .. n_frames - 1
  double           r_min            = 0.018;       ///< innermost ring is r_min + spacing/2 [m]
  double           r_max            = 0.106;       ///< no ring beyond [m]
  double           ring_spacing     = 1.5e-3;      ///< radial distance of rings [m]
  int              tracers_per_ring = 4;           ///< tracers on each ring
  double           position_noise   = 0.2;         ///< standard deviation per coordinate [px]
  double           miss_probability = 0.05;        ///< chance that a detection is missing
  std::uint64_t    seed             = 20180101;    ///< random seed (results are portable)
};



/**
 * @brief Synthetic detections and the ground truth behind them.
 */
struct SyntheticData
{
  std::vector<Detection> detections; ///< ordered by frame
  std::vector<int>       tracer_id;  ///< true tracer of each detection
};



/**
 * @brief Generate detections for @p spec. Deterministic for a given seed on every platform
 * (own uniform and Box-Muller normal deviates on std::mt19937_64, whose sequence is fixed by
 * the C++ standard).
 */
SyntheticData generate_synthetic_detections(const SyntheticSpec &spec);
} // namespace granflow::ptv
