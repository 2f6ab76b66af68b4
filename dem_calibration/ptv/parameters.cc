#include "dem_calibration/ptv/parameters.h"

#include "core/input_error.h"
#include "core/parameter_helpers.h"

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <utility>
#include <vector>

namespace granflow::ptv
{
namespace
{
using dealii::Patterns::Anything;
using dealii::Patterns::Bool;
using dealii::Patterns::Double;
using dealii::Patterns::Integer;
using dealii::Patterns::Selection;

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



void PtvParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  const PtvParameters d;
  prm.enter_subsection("Input");
  {
    prm.declare_entry("Detections file",
                      d.detections_file,
                      Anything(),
                      "CSV file of tracer detections with a header naming the columns frame, x, "
                      "y (pixels) and optionally intensity. A relative path is taken relative "
                      "to the directory of the parameter file.");
    prm.declare_entry("Frame rate",
                      number_string(d.frame_rate),
                      Double(0),
                      "Camera frame rate [1/s] (thesis: 120). Must be > 0.");
    prm.declare_entry("Pixel size",
                      number_string(d.pixel_size),
                      Double(0),
                      "Size of one pixel on the free surface [m/px]. Must be > 0.");
    prm.declare_entry("Image y axis",
                      enum_name(d.y_axis_down, y_axis_names),
                      Selection(selection_of(y_axis_names)),
                      "Direction of growing pixel rows y: 'down' (usual for cameras; the "
                      "physical frame is then x right, y up) or 'up'.");
  }
  prm.leave_subsection();

  prm.enter_subsection("Linking");
  {
    prm.declare_entry("Maximum displacement",
                      number_string(d.max_displacement),
                      Double(0),
                      "Search radius per frame [px]: a detection is linked to the only "
                      "detection of the next frame within it, and only if that one has no other "
                      "candidate either (unique matches only). Must exceed the largest tracer "
                      "step per frame plus the position noise; > 0.");
    prm.declare_entry("Minimum track length",
                      number_string(d.min_track_length),
                      Integer(2),
                      "Tracks spanning fewer frames are dropped [frames], >= 2.");
    prm.declare_entry("Velocity step",
                      number_string(d.velocity_step),
                      Integer(1),
                      "k of the central difference v_n = (x_{n+k} - x_{n-k}) / (2 k dt) "
                      "[frames], >= 1; larger k lowers the velocity noise.");
  }
  prm.leave_subsection();

  prm.enter_subsection("Centre of rotation");
  {
    prm.declare_entry("Method",
                      enum_name(d.fit_centre, centre_method_names),
                      Selection(selection_of(centre_method_names)),
                      "'fit': least squares of Eq. 7.2 over track chords; 'given': use the "
                      "centre x, centre y below.");
    prm.declare_entry(
        "Centre x", number_string(d.centre_x_px), Double(), "Given centre, column [px].");
    prm.declare_entry(
        "Centre y", number_string(d.centre_y_px), Double(), "Given centre, row [px].");
    prm.declare_entry("Chord length",
                      number_string(d.segment_frames),
                      Integer(2),
                      "Tracks are cut into chords of this many frames for Eq. 7.2 [frames], "
                      ">= 2; long chords beat the position noise.");
  }
  prm.leave_subsection();

  prm.enter_subsection("Coarse graining");
  {
    prm.declare_entry("Grid points",
                      number_string(d.grid_points),
                      Integer(2, 10000),
                      "Nodes per direction of the velocity grid over the tracer bounding box "
                      "(thesis: 100 x 100).");
    prm.declare_entry("Kernel width",
                      number_string(d.kernel_width),
                      Double(0),
                      "Width w of the Gaussian kernel exp(-|x|^2/w^2) [m]. Must be > 0.");
    prm.declare_entry("Cut-off",
                      number_string(d.cutoff),
                      Double(0),
                      "Kernel cut-off in units of w [-]. Must be > 0.");
  }
  prm.leave_subsection();

  prm.enter_subsection("Profile");
  {
    prm.declare_entry("Source",
                      enum_name(d.profile_from_grid, profile_source_names),
                      Selection(selection_of(profile_source_names)),
                      "omega(r) from radial bins of the tracer samples ('tracers': independent "
                      "bins, honest standard errors) or of the coarse-grained grid nodes "
                      "('grid', thesis Sec. 7.3.2; the fitted W is corrected for the kernel, "
                      "W = sqrt(W_fit^2 - w^2)).");
    prm.declare_entry(
        "Bin width", number_string(d.bin_width), Double(0), "Radial bin width [m], > 0.");
    prm.declare_entry("Minimum radius",
                      number_string(d.r_min),
                      Double(0),
                      "Inner end of the fitted profile [m] (e.g. to exclude the inner wall).");
    prm.declare_entry("Maximum radius",
                      number_string(d.r_max),
                      Double(0),
                      "Outer end of the fitted profile [m]; 0 = up to the outermost sample.");
    prm.declare_entry("Minimum samples per bin",
                      number_string(d.min_bin_samples),
                      Integer(2),
                      "Bins with fewer samples are left out of the profile, >= 2.");
  }
  prm.leave_subsection();

  prm.enter_subsection("Fit");
  {
    prm.declare_entry("Model",
                      enum_name(d.fit_slip, fit_model_names),
                      Selection(selection_of(fit_model_names)),
                      "'erf': Eq. 7.3, omega = (f/f_e) (1/2 + 1/2 erf((r - R_c)/W)); 'erf with "
                      "slip': Eq. 7.6 with the wall slip s fitted as well.");
    prm.declare_entry("Rotation frequency",
                      number_string(d.rotation_frequency),
                      Double(0),
                      "Rotation frequency f of the outer part of the cell [rev/s]; omega = "
                      "v_theta / (2 pi r f). Must be > 0.");
    prm.declare_entry("Rotation sense",
                      enum_name(d.rotation_sense, rotation_sense_names),
                      Selection(selection_of(rotation_sense_names)),
                      "Sense of rotation in the physical frame (see 'Input/Image y axis'); "
                      "'auto' takes the sign of the mean azimuthal tracer velocity.");
    prm.declare_entry("Filling height",
                      number_string(d.filling_height),
                      Double(0),
                      "Filling height H [m], copied to surface_band.csv for comparisons; 0 = "
                      "not given (empty column).");
    prm.declare_entry("Maximum iterations",
                      number_string(d.max_iterations),
                      Integer(1),
                      "Iteration cap of the trust-region least-squares solver.");
  }
  prm.leave_subsection();

  prm.enter_subsection("Output");
  {
    prm.declare_entry("Directory",
                      d.output_directory,
                      Anything(),
                      "Output directory of the run (created if needed).");
    prm.declare_entry("Source label",
                      d.source_label,
                      Anything(),
                      "Text of the 'source' column of surface_band.csv (e.g. the experiment "
                      "name); no commas.");
  }
  prm.leave_subsection();

  prm.enter_subsection("Synthetic");
  {
    const SyntheticSpec &s = d.synthetic;
    prm.declare_entry("Plateau",
                      number_string(s.band.amplitude),
                      Double(0),
                      "True f/f_e of Eq. 7.6 [-] (used only by --generate-synthetic, as is "
                      "this whole subsection; frame rate, pixel size, image y axis and f come "
                      "from Input and Fit).");
    prm.declare_entry("R_c", number_string(s.band.R_c), Double(0), "True band centre R_c [m].");
    prm.declare_entry("W", number_string(s.band.W), Double(0), "True band width W [m], > 0.");
    prm.declare_entry(
        "Slip", number_string(s.band.slip), Double(0, 1), "True wall slip s [-], 0..1.");
    prm.declare_entry(
        "Centre x", number_string(s.centre_px[0]), Double(), "True centre, column [px].");
    prm.declare_entry(
        "Centre y", number_string(s.centre_px[1]), Double(), "True centre, row [px].");
    prm.declare_entry(
        "Image width", number_string(s.image_size_px[0]), Double(1), "Camera window [px].");
    prm.declare_entry(
        "Image height", number_string(s.image_size_px[1]), Double(1), "Camera window [px].");
    prm.declare_entry("Frames", number_string(s.n_frames), Integer(1), "Number of frames.");
    prm.declare_entry("Inner radius",
                      number_string(s.r_min),
                      Double(0),
                      "Tracer rings start half a ring spacing outside this radius [m].");
    prm.declare_entry(
        "Outer radius", number_string(s.r_max), Double(0), "No tracer ring beyond [m].");
    prm.declare_entry("Ring spacing",
                      number_string(s.ring_spacing),
                      Double(0),
                      "Radial distance of the tracer rings [m], > 0.");
    prm.declare_entry(
        "Tracers per ring", number_string(s.tracers_per_ring), Integer(1), "Tracers per ring.");
    prm.declare_entry("Position noise",
                      number_string(s.position_noise),
                      Double(0),
                      "Standard deviation of the detected position per coordinate [px].");
    prm.declare_entry("Miss probability",
                      number_string(s.miss_probability),
                      Double(0, 1),
                      "Probability that a visible tracer is not detected in a frame [-].");
    prm.declare_entry("Seed", number_string(s.seed), Integer(0), "Random seed.");
  }
  prm.leave_subsection();
}



void PtvParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Input");
  {
    detections_file = prm.get("Detections file");
    frame_rate      = prm.get_double("Frame rate");
    pixel_size      = prm.get_double("Pixel size");
    y_axis_down     = parse_enum("Input/Image y axis", prm.get("Image y axis"), y_axis_names);
  }
  prm.leave_subsection();

  prm.enter_subsection("Linking");
  {
    max_displacement = prm.get_double("Maximum displacement");
    min_track_length = prm.get_integer("Minimum track length");
    velocity_step    = prm.get_integer("Velocity step");
  }
  prm.leave_subsection();

  prm.enter_subsection("Centre of rotation");
  {
    fit_centre  = parse_enum("Centre of rotation/Method", prm.get("Method"), centre_method_names);
    centre_x_px = prm.get_double("Centre x");
    centre_y_px = prm.get_double("Centre y");
    segment_frames = prm.get_integer("Chord length");
  }
  prm.leave_subsection();

  prm.enter_subsection("Coarse graining");
  {
    grid_points  = prm.get_integer("Grid points");
    kernel_width = prm.get_double("Kernel width");
    cutoff       = prm.get_double("Cut-off");
  }
  prm.leave_subsection();

  prm.enter_subsection("Profile");
  {
    profile_from_grid = parse_enum("Profile/Source", prm.get("Source"), profile_source_names);
    bin_width         = prm.get_double("Bin width");
    r_min             = prm.get_double("Minimum radius");
    r_max             = prm.get_double("Maximum radius");
    min_bin_samples   = prm.get_integer("Minimum samples per bin");
  }
  prm.leave_subsection();

  prm.enter_subsection("Fit");
  {
    fit_slip           = parse_enum("Fit/Model", prm.get("Model"), fit_model_names);
    rotation_frequency = prm.get_double("Rotation frequency");
    rotation_sense =
        parse_enum("Fit/Rotation sense", prm.get("Rotation sense"), rotation_sense_names);
    filling_height = prm.get_double("Filling height");
    max_iterations = prm.get_integer("Maximum iterations");
  }
  prm.leave_subsection();

  prm.enter_subsection("Output");
  {
    output_directory = prm.get("Directory");
    source_label     = prm.get("Source label");
  }
  prm.leave_subsection();

  prm.enter_subsection("Synthetic");
  {
    SyntheticSpec &s   = synthetic;
    s.band.amplitude   = prm.get_double("Plateau");
    s.band.R_c         = prm.get_double("R_c");
    s.band.W           = prm.get_double("W");
    s.band.slip        = prm.get_double("Slip");
    s.centre_px        = {prm.get_double("Centre x"), prm.get_double("Centre y")};
    s.image_size_px    = {prm.get_double("Image width"), prm.get_double("Image height")};
    s.n_frames         = prm.get_integer("Frames");
    s.r_min            = prm.get_double("Inner radius");
    s.r_max            = prm.get_double("Outer radius");
    s.ring_spacing     = prm.get_double("Ring spacing");
    s.tracers_per_ring = prm.get_integer("Tracers per ring");
    s.position_noise   = prm.get_double("Position noise");
    s.miss_probability = prm.get_double("Miss probability");
    s.seed             = static_cast<std::uint64_t>(prm.get_integer("Seed"));
  }
  prm.leave_subsection();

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
