#pragma once

#include "dem_calibration/ptv/synthetic.h"

#include <cstddef>
#include <string>

namespace dealii
{
class ParameterHandler;
}

namespace granflow::ptv
{
/**
 * @brief All parameters of `granflow ptv` (subsections Input, Linking, Centre of rotation,
 * Coarse graining, Profile, Fit, Output, Synthetic). Lengths in SI unless the name says px.
 */
struct PtvParameters
{
  // Input
  std::string detections_file = "detections.csv"; ///< CSV frame,x,y[,intensity]
  double      frame_rate      = 120.0;            ///< [1/s]
  double      pixel_size      = 2.0e-4;           ///< [m/px]
  bool        y_axis_down     = true;             ///< image rows grow downwards

  // Linking
  double      max_displacement = 2.0; ///< [px per frame]
  std::size_t min_track_length = 5;   ///< [frames]
  std::size_t velocity_step    = 1;   ///< k of v = (x_{n+k} - x_{n-k}) / (2 k dt) [frames]

  // Centre of rotation
  bool        fit_centre     = true; ///< Eq. 7.2 (true) or the given centre
  double      centre_x_px    = 0.0;  ///< given centre [px]
  double      centre_y_px    = 0.0;  ///< given centre [px]
  std::size_t segment_frames = 50;   ///< chord length for Eq. 7.2 [frames]

  // Coarse graining
  std::size_t grid_points  = 100;    ///< nodes per direction (thesis: 100 x 100)
  double      kernel_width = 2.0e-3; ///< Gaussian width w [m]
  double      cutoff       = 3.0;    ///< kernel cut-off [w]

  // Profile
  bool        profile_from_grid = false;  ///< bin grid nodes (true) or tracer samples
  double      bin_width         = 1.0e-3; ///< [m]
  double      r_min             = 0.0;    ///< [m]
  double      r_max             = 0.0;    ///< [m], 0 = no upper limit
  std::size_t min_bin_samples   = 10;

  // Fit
  bool   fit_slip           = true; ///< Eq. 7.6 (true) or Eq. 7.3
  double rotation_frequency = 0.03; ///< f [rev/s]
  int    rotation_sense     = 0;    ///< +1 counterclockwise, -1 clockwise, 0 from the data
  double filling_height     = 0.0;  ///< H [m], reported only; 0 = not given
  int    max_iterations     = 200;

  // Output
  std::string output_directory = "output/ptv";
  std::string source_label     = "ptv";

  // Synthetic (--generate-synthetic); frame rate, pixel size, y axis and f from above
  SyntheticSpec synthetic;

  /** @brief Declare every entry with default, range and help (units). */
  static void declare_parameters(dealii::ParameterHandler &prm);

  /**
   * @brief Read the entries; range checks patterns cannot express throw InputError naming
   * 'Section/Name', the value and the range.
   */
  void parse_parameters(dealii::ParameterHandler &prm);
};
} // namespace granflow::ptv
