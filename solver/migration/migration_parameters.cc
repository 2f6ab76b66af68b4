#include "solver/migration/migration_parameters.h"

#include "core/input_error.h"
#include "core/parameter_helpers.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace granflow::migration
{
namespace
{
using dealii::Patterns::Bool;
using dealii::Patterns::Double;
using dealii::Patterns::Integer;
using dealii::Patterns::List;
using dealii::Patterns::Selection;

// Parameter-file spelling of each enum, in the order the Selection patterns list them.
const std::vector<std::pair<std::string, Geometry>> geometry_names{{"planar", Geometry::planar},
                                                                   {"ring", Geometry::ring}};
const std::vector<std::pair<std::string, ShearRateSource>> source_names{
    {"prescribed", ShearRateSource::prescribed},
    {"constant", ShearRateSource::constant},
    {"shear band file", ShearRateSource::shear_band_file},
    {"solve", ShearRateSource::solve}};
const std::vector<std::pair<std::string, Equation>> equation_names{
    {"full", Equation::full}, {"drift", Equation::drift}, {"diffusion", Equation::diffusion}};
const std::vector<std::pair<std::string, Reduction>> reduction_names{{"none", Reduction::none},
                                                                     {"1d", Reduction::one_dim}};
const std::vector<std::pair<std::string, InitialCondition>> initial_condition_names{
    {"uniform", InitialCondition::uniform}, {"gaussian pulse", InitialCondition::gaussian_pulse}};
} // namespace



std::string to_string(const Geometry g)
{
  return enum_name(g, geometry_names);
}

std::string to_string(const ShearRateSource s)
{
  return enum_name(s, source_names);
}

std::string to_string(const Equation e)
{
  return enum_name(e, equation_names);
}

std::string to_string(const Reduction r)
{
  return enum_name(r, reduction_names);
}



void MigrationParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  const MigrationParameters d;
  prm.enter_subsection("Cell");
  {
    prm.declare_entry(
        "Geometry",
        to_string(d.geometry),
        Selection(selection_of(geometry_names)),
        "planar: the linear split-bottom cell of Ch. 6 (Fig. 6.1), x across the "
        "split at x = 0, z up, periodic in y. ring: the split-bottom ring cell on the "
        "r-z half plane (axisymmetric, r-weighted).");
    prm.declare_entry(
        "Width",
        number_string(d.width, 10),
        Double(0),
        "Planar cell: width L_x [m] across the split; the cell is -L_x/2 < x < L_x/2. "
        "Table 6.1: 30 d.");
    prm.declare_entry("Height",
                      number_string(d.height, 10),
                      Double(0),
                      "Filling height H [m] (both cells). Table 6.1: 8 d.");
    prm.declare_entry("Inner radius",
                      number_string(d.inner_radius, 10),
                      Double(0),
                      "Ring cell: inner radius R_i [m].");
    prm.declare_entry("Outer radius",
                      number_string(d.outer_radius, 10),
                      Double(0),
                      "Ring cell: outer radius R_o [m].");
    prm.declare_entry("Split radius",
                      number_string(d.split_radius, 10),
                      Double(0),
                      "Ring cell: radius R_s [m] of the bottom split, R_i < R_s < R_o.");
  }
  prm.leave_subsection();

  prm.enter_subsection("Shear band");
  {
    prm.declare_entry(
        "Source",
        to_string(d.source),
        Selection(selection_of(source_names)),
        "Shear rate gdot of Eq. 6.1. prescribed: Gaussian band gdot = v/(W sqrt(pi)) "
        "exp(-(x/W)^2) (Sec. 6.2.3), W(z) from Eq. 2.34, centre at the split (planar) or on the "
        "straight line from (R_s, 0) to (Top centre, H) (ring). constant: gdot = Constant shear "
        "rate everywhere (Eq. 6.1 is then plain diffusion). shear band file: the erf-consistent "
        "Gaussian from R_c, W, B per height of a shear_band.csv written by `granflow solve` "
        "(ring: jump 2 pi f r 2B with f = Rotation frequency; planar, Cell = planar solve: R_c "
        "is the band centre x_c, jump v 2B with v = Velocity jump). "
        "solve: run `granflow solve` on Flow parameter file first (outputs in <Directory>/flow), "
        "then as 'shear band file'.");
    prm.declare_entry("Velocity jump",
                      number_string(d.velocity_jump, 10),
                      Double(0),
                      "Planar cell: relative velocity v [m/s] of the two halves (Table 6.1: "
                      "0.036 sqrt(d g)); also for Source = shear band file (the jump across the "
                      "band is v 2B). Source = solve takes it from the flow.");
    prm.declare_entry("Rotation frequency",
                      number_string(d.rotation_frequency, 10),
                      Double(0),
                      "Ring cell, prescribed band: rotation frequency f [rev/s]; the velocity jump "
                      "across the band at radius r is 2 pi f r.");
    prm.declare_entry("Top width",
                      number_string(d.top_width, 10),
                      Double(0),
                      "Band width W_top [m] at the free surface (Eq. 2.34).");
    prm.declare_entry("Width exponent",
                      number_string(d.width_exponent, 10),
                      Double(0, 5),
                      "Exponent beta of Eq. 2.34: W(z) = W_top [1 - (1 - z/H)^2]^beta (0.6 dry).");
    prm.declare_entry("Minimum width",
                      number_string(d.minimum_width, 10),
                      Double(0),
                      "Floor of W(z) [m]: Eq. 2.34 gives W = 0 at z = 0, where the band would be a "
                      "delta function; W = max(W(z), Minimum width).");
    prm.declare_entry("Top centre",
                      number_string(d.top_centre, 10),
                      Double(0),
                      "Ring cell, prescribed band: band centre R_c [m] at z = H; R_c(z) is linear "
                      "from R_s at z = 0.");
    prm.declare_entry("Constant shear rate",
                      number_string(d.constant_shear_rate, 10),
                      Double(0),
                      "Source = constant: the shear rate [1/s].");
    prm.declare_entry(
        "Shear band file",
        "",
        dealii::Patterns::Anything(),
        "Source = shear band file: path of a shear_band.csv (columns z,R_c,W,A,B,...).");
    prm.declare_entry(
        "Flow parameter file",
        "",
        dealii::Patterns::Anything(),
        "Source = solve: parameter file of `granflow solve`. Its cell must match Cell/Geometry "
        "(Cell = ring or planar there); its Geometry and Rotation frequency (ring) or Planar "
        "cell Width, Height and Wall velocity (planar) replace the Cell entries and Velocity "
        "jump here.");
  }
  prm.leave_subsection();

  prm.enter_subsection("Migration");
  {
    prm.declare_entry("Equation",
                      to_string(d.equation),
                      Selection(selection_of(equation_names)),
                      "full: dQ/dt = D_liq lap(gdot Q) (Eq. 6.1; Eq. 6.3 with Reduction = 1d). "
                      "drift / diffusion: only the drift or only the diffusion term of the "
                      "transformed Eq. 6.5 (Eqs. 6.8 and 6.14), written back in x: "
                      "dQ/dt = div(Q grad(D)/2) and dQ/dt = div(sqrt(D) grad(sqrt(D) Q)), "
                      "D = D_liq gdot; their fluxes add up to the full one. Both need Reduction "
                      "= 1d (Eq. 6.5 transforms the 1D Eq. 6.3).");
    prm.declare_entry("Reduction",
                      to_string(d.reduction),
                      Selection(selection_of(reduction_names)),
                      "none: the x-z (r-z) field. 1d: x (r) only, one independent problem at each "
                      "of the Front heights (Eq. 6.3, no diffusion in z).");
    prm.declare_entry("Liquid diffusivity",
                      number_string(d.liquid_diffusivity, 10),
                      Double(),
                      "D_liq [m^2] of Eq. 6.1 (Sec. 6.3.1 fitted 2e-5). Must be > 0.");
    prm.declare_entry("Initial liquid density",
                      number_string(d.initial_density, 10),
                      Double(),
                      "Q_0 [-], liquid volume per unit volume at t = 0 (and the threshold of "
                      "Eq. 6.2). Must be > 0.");
    prm.declare_entry("Initial condition",
                      enum_name(d.initial_condition, initial_condition_names),
                      Selection(selection_of(initial_condition_names)),
                      "uniform: Q = Q_0. gaussian pulse: Q = Q_0 + A exp(-|x - x_0|^2/(2 "
                      "sigma_0^2)) (verification against the spreading Gaussian).");
    prm.declare_entry("Pulse amplitude",
                      number_string(d.pulse_amplitude, 10),
                      Double(0),
                      "Gaussian pulse: amplitude A [-].");
    prm.declare_entry(
        "Pulse width", number_string(d.pulse_width, 10), Double(0), "Gaussian pulse: sigma_0 [m].");
    prm.declare_entry(
        "Pulse x", number_string(d.pulse_x, 10), Double(), "Gaussian pulse: centre x_0 (r_0) [m].");
    prm.declare_entry("Pulse z",
                      number_string(d.pulse_z, 10),
                      Double(),
                      "Gaussian pulse: centre z_0 [m]; negative: the pulse is uniform in z.");
    prm.declare_entry("Conservation tolerance",
                      number_string(d.conservation_tolerance, 10),
                      Double(0, 1),
                      "Largest allowed relative change of the total liquid; checked at every "
                      "output time, a larger change stops the run with an error.");
  }
  prm.leave_subsection();

  prm.enter_subsection("Time");
  {
    prm.declare_entry(
        "End time", number_string(d.end_time, 10), Double(), "Simulated time [s]. Must be > 0.");
    prm.declare_entry("Time step",
                      number_string(d.time_step, 10),
                      Double(),
                      "Implicit Euler time step [s]. Must be > 0 and <= End time.");
    prm.declare_entry("Output interval",
                      number_string(d.output_interval, 10),
                      Double(),
                      "Time [s] between rows of liquid_front.csv (and conservation checks); "
                      "rounded to a whole number of time steps.");
  }
  prm.leave_subsection();

  prm.enter_subsection("Mesh");
  {
    prm.declare_entry("Cells across",
                      number_string(d.cells_across),
                      Integer(2, 100000),
                      "Uniform cells in x (r) across the cell.");
    prm.declare_entry("Cells vertical",
                      number_string(d.cells_vertical),
                      Integer(1, 100000),
                      "Uniform cells in z (unused with Reduction = 1d).");
    prm.declare_entry(
        "Degree", number_string(d.degree), Integer(1, 4), "Polynomial degree of the Q_k field.");
  }
  prm.leave_subsection();

  prm.enter_subsection("Output");
  {
    prm.declare_entry("Directory", d.directory, dealii::Patterns::Anything(), "Output directory.");
    prm.declare_entry("Front heights",
                      "0.0088, 0.0132",
                      List(Double(0)),
                      "Heights z [m] at which liquid_front.csv reports x_c (Eq. 6.2), the peak "
                      "position and Q_max (0 < z <= H). Fig. 6.3: z = 8 mm and 12 mm.");
    prm.declare_entry("Samples across",
                      number_string(d.samples_across),
                      Integer(10, 1000000),
                      "Samples of Q along x (r) per height for Eq. 6.2.");
    prm.declare_entry("Write fields", "true", Bool(), "Write Q and gdot as vtu + fields.pvd.");
    prm.declare_entry("Fields every",
                      number_string(d.fields_every),
                      Integer(1, 1000000),
                      "Write the fields at every k-th output time (and at the end).");
    prm.declare_entry("Plot",
                      "true",
                      Bool(),
                      "Make liquid_front.png with scripts/plot_liquid_front.py (python3 + "
                      "matplotlib); the CSV files are written without it.");
    prm.declare_entry("Quiet", "false", Bool(), "No progress lines on the terminal.");
  }
  prm.leave_subsection();
}



void MigrationParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Cell");
  geometry     = parse_enum("Cell/Geometry", prm.get("Geometry"), geometry_names);
  width        = prm.get_double("Width");
  height       = prm.get_double("Height");
  inner_radius = prm.get_double("Inner radius");
  outer_radius = prm.get_double("Outer radius");
  split_radius = prm.get_double("Split radius");
  prm.leave_subsection();

  prm.enter_subsection("Shear band");
  {
    source              = parse_enum("Shear band/Source", prm.get("Source"), source_names);
    velocity_jump       = prm.get_double("Velocity jump");
    rotation_frequency  = prm.get_double("Rotation frequency");
    top_width           = prm.get_double("Top width");
    width_exponent      = prm.get_double("Width exponent");
    minimum_width       = prm.get_double("Minimum width");
    top_centre          = prm.get_double("Top centre");
    constant_shear_rate = prm.get_double("Constant shear rate");
    shear_band_file     = prm.get("Shear band file");
    flow_parameter_file = prm.get("Flow parameter file");
  }
  prm.leave_subsection();

  prm.enter_subsection("Migration");
  {
    equation           = parse_enum("Migration/Equation", prm.get("Equation"), equation_names);
    reduction          = parse_enum("Migration/Reduction", prm.get("Reduction"), reduction_names);
    liquid_diffusivity = prm.get_double("Liquid diffusivity");
    initial_density    = prm.get_double("Initial liquid density");
    initial_condition  = parse_enum(
        "Migration/Initial condition", prm.get("Initial condition"), initial_condition_names);
    pulse_amplitude        = prm.get_double("Pulse amplitude");
    pulse_width            = prm.get_double("Pulse width");
    pulse_x                = prm.get_double("Pulse x");
    pulse_z                = prm.get_double("Pulse z");
    conservation_tolerance = prm.get_double("Conservation tolerance");
  }
  prm.leave_subsection();

  prm.enter_subsection("Time");
  end_time        = prm.get_double("End time");
  time_step       = prm.get_double("Time step");
  output_interval = prm.get_double("Output interval");
  prm.leave_subsection();

  prm.enter_subsection("Mesh");
  cells_across   = prm.get_integer("Cells across");
  cells_vertical = prm.get_integer("Cells vertical");
  degree         = prm.get_integer("Degree");
  prm.leave_subsection();

  prm.enter_subsection("Output");
  directory = prm.get("Directory");
  front_heights.clear();
  for (const auto &s : dealii::Utilities::split_string_list(prm.get("Front heights")))
    front_heights.push_back(dealii::Utilities::string_to_double(s));
  samples_across = prm.get_integer("Samples across");
  write_fields   = prm.get_bool("Write fields");
  fields_every   = prm.get_integer("Fields every");
  plot           = prm.get_bool("Plot");
  quiet          = prm.get_bool("Quiet");
  prm.leave_subsection();

  validate();
}



void MigrationParameters::validate() const
{
  require_positive("Migration/Liquid diffusivity", liquid_diffusivity);
  require_positive("Migration/Initial liquid density", initial_density);
  require_positive("Time/Time step", time_step);
  require_positive("Time/End time", end_time);
  if (time_step > end_time * (1 + 1e-12))
    throw_out_of_range(
        "Time/Time step", time_step, "must be <= End time = " + number_string(end_time, 10));
  require_positive("Time/Output interval", output_interval);
  require_positive("Cell/Height", height);
  if (geometry == Geometry::planar)
    require_positive("Cell/Width", width);
  else
  {
    require_positive("Cell/Inner radius", inner_radius);
    if (!(split_radius > inner_radius))
      throw_out_of_range("Cell/Split radius",
                         split_radius,
                         "must be > Inner radius = " + number_string(inner_radius, 10));
    if (!(outer_radius > split_radius))
      throw_out_of_range("Cell/Outer radius",
                         outer_radius,
                         "must be > Split radius = " + number_string(split_radius, 10));
  }
  if (source == ShearRateSource::prescribed)
  {
    require_positive("Shear band/Top width", top_width);
    require_positive("Shear band/Minimum width", minimum_width);
    if (geometry == Geometry::planar)
      require_positive("Shear band/Velocity jump", velocity_jump);
    else
    {
      require_positive("Shear band/Rotation frequency", rotation_frequency);
      if (!(top_centre > inner_radius && top_centre < outer_radius))
        throw_out_of_range("Shear band/Top centre",
                           top_centre,
                           "must lie inside the cell, " + number_string(inner_radius, 10) +
                               " < R_c < " + number_string(outer_radius, 10));
    }
  }
  if (source == ShearRateSource::constant)
    require_positive("Shear band/Constant shear rate", constant_shear_rate);
  if (source == ShearRateSource::shear_band_file || source == ShearRateSource::solve)
  {
    // Both cells: a planar shear_band.csv holds x_c in its R_c column and B of v_y / v.
    if (source == ShearRateSource::shear_band_file && shear_band_file.empty())
      throw InputError("Parameter 'Shear band/Shear band file' is empty but 'Shear band/Source' = "
                       "shear band file: give the path of a shear_band.csv.");
    if (source == ShearRateSource::solve && flow_parameter_file.empty())
      throw InputError("Parameter 'Shear band/Flow parameter file' is empty but 'Shear "
                       "band/Source' = solve.");
    if (source == ShearRateSource::shear_band_file && geometry == Geometry::planar)
      require_positive("Shear band/Velocity jump", velocity_jump);
  }
  // Eq. 6.5 transforms the 1D Eq. 6.3; in x-z the drift part alone is not well posed with
  // this scheme (d D/dz near the bottom compresses the liquid without bound).
  if (equation != Equation::full && reduction != Reduction::one_dim)
    throw InputError("Parameter 'Migration/Equation' = " + to_string(equation) +
                     " needs 'Migration/Reduction' = 1d: the drift-diffusion form (Eq. 6.5) is "
                     "the transformation of the 1D Eq. 6.3.");
  if (initial_condition == InitialCondition::gaussian_pulse)
    require_positive("Migration/Pulse width", pulse_width);
  if (front_heights.empty())
    throw InputError("Parameter 'Output/Front heights' is empty: give at least one height.");
  for (const double z : front_heights)
    if (!(z > 0.0 && z <= height * (1 + 1e-12)))
      throw_out_of_range("Output/Front heights",
                         z,
                         "each height must satisfy 0 < z <= H = " + number_string(height, 10));
}



unsigned int MigrationParameters::n_steps() const
{
  return std::max(1u, static_cast<unsigned int>(std::lround(end_time / time_step)));
}



unsigned int MigrationParameters::steps_per_output() const
{
  return std::max(1u, static_cast<unsigned int>(std::lround(output_interval / time_step)));
}



double MigrationParameters::x_min() const
{
  return geometry == Geometry::planar ? -0.5 * width : inner_radius;
}



double MigrationParameters::x_max() const
{
  return geometry == Geometry::planar ? 0.5 * width : outer_radius;
}
} // namespace granflow::migration
