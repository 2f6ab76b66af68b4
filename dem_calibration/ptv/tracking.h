#pragma once

#include "dem_calibration/ptv/detections.h"

#include <cstddef>
#include <vector>

namespace granflow::ptv
{
/** @brief A 2-D point or vector in the plane of the free surface. */
struct Vec2
{
  double c[2] = {0.0, 0.0}; ///< components (x, y)

  constexpr Vec2() = default;
  /** @brief The vector (@p x, @p y). */
  constexpr Vec2(double x, double y)
      : c{x, y}
  {
  }
  /** @brief Component @p i (0 = x, 1 = y). */
  double &operator[](std::size_t i) { return c[i]; }
  /** @brief Component @p i (0 = x, 1 = y). */
  double operator[](std::size_t i) const { return c[i]; }
};



/**
 * @brief One tracer followed over consecutive frames.
 */
struct Track
{
  int                      first_frame = 0; ///< frame of positions[0]
  std::vector<Vec2>        positions;       ///< one position per frame, no gaps [px]
  std::vector<std::size_t> detections;      ///< index of each position in the input detections

  /** @brief Number of frames the track spans. */
  std::size_t length() const { return positions.size(); }
};



/**
 * @brief Link detections of consecutive frames into trajectories.
 *
 * Rule (forward-backward uniqueness, as the tracker of Crocker & Grier used in thesis
 * Sec. 7.3.1): a detection i of frame n and a detection j of frame n + 1 are linked if and only
 * if j is the *only* detection of frame n + 1 within @p max_displacement of i, and i is the only
 * detection of frame n within @p max_displacement of j. Every ambiguous case is left unlinked
 * (the track ends, a new one starts); frames without detections end all tracks. Consequently
 * no false link is made as long as every tracer moves less than @p max_displacement per frame
 * and its own detection is present; if detections can be missing, no false link is made when in
 * addition tracers stay further apart than @p max_displacement plus the largest step per frame.
 *
 * @param detections     all detections, any order
 * @param max_displacement  search radius per frame [px], > 0
 * @param min_length     tracks shorter than this (frames) are dropped, >= 2
 * @return tracks ordered by first frame
 */
std::vector<Track> link_tracks(const std::vector<Detection> &detections,
                               double                        max_displacement,
                               std::size_t                   min_length);



/**
 * @brief A tracer velocity sample: position and velocity in physical units.
 */
struct VelocitySample
{
  Vec2        position; ///< position [m]
  Vec2        velocity; ///< velocity [m/s]
  std::size_t track;    ///< index of the track it comes from
};



/**
 * @brief Conversion from image to physical coordinates: x_m = s x_px, y_m = -s y_px when the
 * image row axis points down (the usual camera convention; keeps the frame right-handed,
 * counterclockwise positive as seen by the camera), y_m = s y_px otherwise.
 */
struct ImageScale
{
  double pixel_size  = 1.0;  ///< size of one pixel on the surface [m]
  bool   y_axis_down = true; ///< image rows grow downwards

  /** @brief Physical position [m] of an image point [px]. */
  Vec2 to_physical(const Vec2 &p) const
  {
    return {pixel_size * p[0], (y_axis_down ? -1.0 : 1.0) * pixel_size * p[1]};
  }
  /** @brief Image point [px] of a physical position [m]. */
  Vec2 to_image(const Vec2 &p) const
  {
    return {p[0] / pixel_size, (y_axis_down ? -1.0 : 1.0) * p[1] / pixel_size};
  }
};



/**
 * @brief Velocities by central finite differences over @p step frames on each side,
 * v_n = (x_{n+k} - x_{n-k}) / (2 k dt), attached to x_n (interior points only, so every sample
 * has a symmetric stencil: for circular motion the chord is exactly perpendicular to the radius
 * at x_n, which keeps Eq. 7.2 and v_theta free of stencil bias in direction).
 *
 * @param frame_rate frames per second [1/s]
 */
std::vector<VelocitySample> velocity_samples(const std::vector<Track> &tracks,
                                             const ImageScale         &scale,
                                             double                    frame_rate,
                                             std::size_t               step);
} // namespace granflow::ptv
