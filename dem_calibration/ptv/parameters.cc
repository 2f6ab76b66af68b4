#include "dem_calibration/ptv/parameters.h"

#include "core/input_error.h"
#include "core/parameter_entries.h"
#include "core/parameter_helpers.h"

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <utility>
#include <vector>

namespace granflow::ptv
{
namespace
{
// Selection values and what they mean; the declared patterns are made from the same tables.
const std::vector<std::pair<std::string, bool>> y_axis_names{{"down", true}, {"up", false}};
const std::vector<std::pair<std::string, bool>> centre_method_names{{"fit", true},
                                                                    {"given", false}};
const std::vector<std::pair<std::string, bool>> profile_source_names{{"tracers", false},
                                                                     {"grid", true}};
const std::vector<std::pair<std::string, bool>> fit_model_names{{"erf", false},
                                                                {"erf with slip", true}};
const std::vector<std::pair<std::string, int>>  rotation_sense_names{
    {"auto", 0}, {"counterclockwise", 1}, {"clockwise", -1}};
} // namespace



// Every entry once: declare_parameters and parse_parameters both run this list (found by
// argument-dependent lookup from core/parameter_entries.h).
template <class Entries>
static void entries(Entries &e, PtvParameters &p)
{
  using namespace dealii::Patterns;
  e.enter("Input");
  {
    e("Detections file",
      p.detections_file,
      Anything(),
      "CSV file of tracer detections with a header naming the columns frame, x, "
      "y (pixels) and optionally intensity. A relative path is taken relative "
      "to the directory of the parameter file.");
    e("Frame rate", p.frame_rate, Double(0), "Camera frame rate [1/s] (thesis: 120). Must be > 0.");
    e("Pixel size",
      p.pixel_size,
      Double(0),
      "Size of one pixel on the free surface [m/px]. Must be > 0.");
    e("Image y axis",
      p.y_axis_down,
      y_axis_names,
      "Direction of growing pixel rows y: 'down' (usual for cameras; the "
      "physical frame is then x right, y up) or 'up'.");
  }
  e.leave();

  e.enter("Linking");
  {
    e("Maximum displacement",
      p.max_displacement,
      Double(0),
      "Search radius per frame [px]: a detection is linked to the only "
      "detection of the next frame within it, and only if that one has no other "
      "candidate either (unique matches only). Must exceed the largest tracer "
      "step per frame plus the position noise; > 0.");
    e("Minimum track length",
      p.min_track_length,
      Integer(2),
      "Tracks spanning fewer frames are dropped [frames], >= 2.");
    e("Velocity step",
      p.velocity_step,
      Integer(1),
      "k of the central difference v_n = (x_{n+k} - x_{n-k}) / (2 k dt) "
      "[frames], >= 1; larger k lowers the velocity noise.");
  }
  e.leave();

  e.enter("Centre of rotation");
  {
    e("Method",
      p.fit_centre,
      centre_method_names,
      "'fit': least squares of Eq. 7.2 over track chords; 'given': use the "
      "centre x, centre y below.");
    e("Centre x", p.centre_x_px, Double(), "Given centre, column [px].");
    e("Centre y", p.centre_y_px, Double(), "Given centre, row [px].");
    e("Chord length",
      p.segment_frames,
      Integer(2),
      "Tracks are cut into chords of this many frames for Eq. 7.2 [frames], "
      ">= 2; long chords beat the position noise.");
  }
  e.leave();

  e.enter("Coarse graining");
  {
    e("Grid points",
      p.grid_points,
      Integer(2, 10000),
      "Nodes per direction of the velocity grid over the tracer bounding box "
      "(thesis: 100 x 100).");
    e("Kernel width",
      p.kernel_width,
      Double(0),
      "Width w of the Gaussian kernel exp(-|x|^2/w^2) [m]. Must be > 0.");
    e("Cut-off", p.cutoff, Double(0), "Kernel cut-off in units of w [-]. Must be > 0.");
  }
  e.leave();

  e.enter("Profile");
  {
    e("Source",
      p.profile_from_grid,
      profile_source_names,
      "omega(r) from radial bins of the tracer samples ('tracers': independent "
      "bins, honest standard errors) or of the coarse-grained grid nodes "
      "('grid', thesis Sec. 7.3.2; the fitted W is corrected for the kernel, "
      "W = sqrt(W_fit^2 - w^2)).");
    e("Bin width", p.bin_width, Double(0), "Radial bin width [m], > 0.");
    e("Minimum radius",
      p.r_min,
      Double(0),
      "Inner end of the fitted profile [m] (e.g. to exclude the inner wall).");
    e("Maximum radius",
      p.r_max,
      Double(0),
      "Outer end of the fitted profile [m]; 0 = up to the outermost sample.");
    e("Minimum samples per bin",
      p.min_bin_samples,
      Integer(2),
      "Bins with fewer samples are left out of the profile, >= 2.");
  }
  e.leave();

  e.enter("Fit");
  {
    e("Model",
      p.fit_slip,
      fit_model_names,
      "'erf': Eq. 7.3, omega = (f/f_e) (1/2 + 1/2 erf((r - R_c)/W)); 'erf with "
      "slip': Eq. 7.6 with the wall slip s fitted as well.");
    e("Rotation frequency",
      p.rotation_frequency,
      Double(0),
      "Rotation frequency f of the outer part of the cell [rev/s]; omega = "
      "v_theta / (2 pi r f). Must be > 0.");
    e("Rotation sense",
      p.rotation_sense,
      rotation_sense_names,
      "Sense of rotation in the physical frame (see 'Input/Image y axis'); "
      "'auto' takes the sign of the mean azimuthal tracer velocity.");
    e("Filling height",
      p.filling_height,
      Double(0),
      "Filling height H [m], copied to surface_band.csv for comparisons; 0 = "
      "not given (empty column).");
    e("Maximum iterations",
      p.max_iterations,
      Integer(1),
      "Iteration cap of the trust-region least-squares solver.");
  }
  e.leave();

  e.enter("Output");
  {
    e("Directory",
      p.output_directory,
      Anything(),
      "Output directory of the run (created if needed).");
    e("Source label",
      p.source_label,
      Anything(),
      "Text of the 'source' column of surface_band.csv (e.g. the experiment "
      "name); no commas.");
  }
  e.leave();

  e.enter("Synthetic");
  {
    SyntheticSpec &s = p.synthetic;
    e("Plateau",
      s.band.amplitude,
      Double(0),
      "True f/f_e of Eq. 7.6 [-] (used only by --generate-synthetic, as is "
      "this whole subsection; frame rate, pixel size, image y axis and f come "
      "from Input and Fit).");
    e("R_c", s.band.R_c, Double(0), "True band centre R_c [m].");
    e("W", s.band.W, Double(0), "True band width W [m], > 0.");
    e("Slip", s.band.slip, Double(0, 1), "True wall slip s [-], 0..1.");
    e("Centre x", s.centre_px[0], Double(), "True centre, column [px].");
    e("Centre y", s.centre_px[1], Double(), "True centre, row [px].");
    e("Image width", s.image_size_px[0], Double(1), "Camera window [px].");
    e("Image height", s.image_size_px[1], Double(1), "Camera window [px].");
    e("Frames", s.n_frames, Integer(1), "Number of frames.");
    e("Inner radius",
      s.r_min,
      Double(0),
      "Tracer rings start half a ring spacing outside this radius [m].");
    e("Outer radius", s.r_max, Double(0), "No tracer ring beyond [m].");
    e("Ring spacing", s.ring_spacing, Double(0), "Radial distance of the tracer rings [m], > 0.");
    e("Tracers per ring", s.tracers_per_ring, Integer(1), "Tracers per ring.");
    e("Position noise",
      s.position_noise,
      Double(0),
      "Standard deviation of the detected position per coordinate [px].");
    e("Miss probability",
      s.miss_probability,
      Double(0, 1),
      "Probability that a visible tracer is not detected in a frame [-].");
    e("Seed", s.seed, Integer(0), "Random seed.");
  }
  e.leave();
}



void PtvParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  declare_entries<PtvParameters>(prm);
}



void PtvParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  parse_entries(prm, *this);

  // Checks the patterns cannot express (strictly positive, consistent ranges).
  require_positive("Input/Frame rate", frame_rate);
  require_positive("Input/Pixel size", pixel_size);
  require_positive("Linking/Maximum displacement", max_displacement);
  require_positive("Coarse graining/Kernel width", kernel_width);
  require_positive("Coarse graining/Cut-off", cutoff);
  require_positive("Profile/Bin width", bin_width);
  require_positive("Fit/Rotation frequency", rotation_frequency);
  if (r_max > 0.0 && !(r_max > r_min))
    throw_out_of_range("Profile/Maximum radius",
                       r_max,
                       "it must be 0 (no limit) or > 'Profile/Minimum radius' = " +
                           number_string(r_min));
  if (detections_file.empty())
    throw InputError("Parameter 'Input/Detections file' is empty: give the detections CSV.");
  if (output_directory.empty())
    throw InputError("Parameter 'Output/Directory' is empty: give a directory name.");
  if (source_label.find(',') != std::string::npos)
    throw InputError("Parameter 'Output/Source label' = '" + source_label +
                     "' contains a comma, which would break surface_band.csv.");
  synthetic.frame_rate         = frame_rate;
  synthetic.pixel_size         = pixel_size;
  synthetic.y_axis_down        = y_axis_down;
  synthetic.rotation_frequency = rotation_frequency;
}
} // namespace granflow::ptv
