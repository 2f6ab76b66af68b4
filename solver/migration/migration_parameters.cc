#include "solver/migration/migration_parameters.h"

#include "core/input_error.h"
#include "core/parameter_entries.h"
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



// Every entry once: declare_parameters and parse_parameters both run this list (found by
// argument-dependent lookup from core/parameter_entries.h).
template <class Entries>
static void entries(Entries &e, MigrationParameters &p)
{
  using namespace dealii::Patterns;
  e.enter("Cell");
  {
    e("Geometry",
      p.geometry,
      geometry_names,
      "planar: the linear split-bottom cell of Ch. 6 (Fig. 6.1), x across the "
      "split at x = 0, z up, periodic in y. ring: the split-bottom ring cell on the "
      "r-z half plane (axisymmetric, r-weighted).");
    e("Width",
      p.width,
      Double(0),
      "Planar cell: width L_x [m] across the split; the cell is -L_x/2 < x < L_x/2. "
      "Table 6.1: 30 d.");
    e("Height", p.height, Double(0), "Filling height H [m] (both cells). Table 6.1: 8 d.");
    e("Inner radius", p.inner_radius, Double(0), "Ring cell: inner radius R_i [m].");
    e("Outer radius", p.outer_radius, Double(0), "Ring cell: outer radius R_o [m].");
    e("Split radius",
      p.split_radius,
      Double(0),
      "Ring cell: radius R_s [m] of the bottom split, R_i < R_s < R_o.");
  }
  e.leave();

  e.enter("Shear band");
  {
    e("Source",
      p.source,
      source_names,
      "Shear rate gdot of Eq. 6.1. prescribed: Gaussian band gdot = v/(W sqrt(pi)) "
      "exp(-(x/W)^2) (Sec. 6.2.3), W(z) from Eq. 2.34, centre at the split (planar) or on the "
      "straight line from (R_s, 0) to (Top centre, H) (ring). constant: gdot = Constant shear "
      "rate everywhere (Eq. 6.1 is then plain diffusion). shear band file: the erf-consistent "
      "Gaussian from R_c, W, B per height of a shear_band.csv written by `granflow solve` "
      "(ring: jump 2 pi f r 2B with f = Rotation frequency; planar, Cell = planar solve: R_c "
      "is the band centre x_c, jump v 2B with v = Velocity jump). "
      "solve: run `granflow solve` on Flow parameter file first (outputs in <Directory>/flow), "
      "then as 'shear band file'.");
    e("Velocity jump",
      p.velocity_jump,
      Double(0),
      "Planar cell: relative velocity v [m/s] of the two halves (Table 6.1: "
      "0.036 sqrt(d g)); also for Source = shear band file (the jump across the "
      "band is v 2B). Source = solve takes it from the flow.");
    e("Rotation frequency",
      p.rotation_frequency,
      Double(0),
      "Ring cell, prescribed band: rotation frequency f [rev/s]; the velocity jump "
      "across the band at radius r is 2 pi f r.");
    e("Top width", p.top_width, Double(0), "Band width W_top [m] at the free surface (Eq. 2.34).");
    e("Width exponent",
      p.width_exponent,
      Double(0, 5),
      "Exponent beta of Eq. 2.34: W(z) = W_top [1 - (1 - z/H)^2]^beta (0.6 dry).");
    e("Minimum width",
      p.minimum_width,
      Double(0),
      "Floor of W(z) [m]: Eq. 2.34 gives W = 0 at z = 0, where the band would be a "
      "delta function; W = max(W(z), Minimum width).");
    e("Top centre",
      p.top_centre,
      Double(0),
      "Ring cell, prescribed band: band centre R_c [m] at z = H; R_c(z) is linear "
      "from R_s at z = 0.");
    e("Constant shear rate",
      p.constant_shear_rate,
      Double(0),
      "Source = constant: the shear rate [1/s].");
    e("Shear band file",
      p.shear_band_file,
      dealii::Patterns::Anything(),
      "Source = shear band file: path of a shear_band.csv (columns z,R_c,W,A,B,...).");
    e("Flow parameter file",
      p.flow_parameter_file,
      dealii::Patterns::Anything(),
      "Source = solve: parameter file of `granflow solve`. Its cell must match Cell/Geometry "
      "(Cell = ring or planar there); its Geometry and Rotation frequency (ring) or Planar "
      "cell Width, Height and Wall velocity (planar) replace the Cell entries and Velocity "
      "jump here.");
  }
  e.leave();

  e.enter("Migration");
  {
    e("Equation",
      p.equation,
      equation_names,
      "full: dQ/dt = D_liq lap(gdot Q) (Eq. 6.1; Eq. 6.3 with Reduction = 1d). "
      "drift / diffusion: only the drift or only the diffusion term of the "
      "transformed Eq. 6.5 (Eqs. 6.8 and 6.14), written back in x: "
      "dQ/dt = div(Q grad(D)/2) and dQ/dt = div(sqrt(D) grad(sqrt(D) Q)), "
      "D = D_liq gdot; their fluxes add up to the full one. Both need Reduction "
      "= 1d (Eq. 6.5 transforms the 1D Eq. 6.3).");
    e("Reduction",
      p.reduction,
      reduction_names,
      "none: the x-z (r-z) field. 1d: x (r) only, one independent problem at each "
      "of the Front heights (Eq. 6.3, no diffusion in z).");
    e("Liquid diffusivity",
      p.liquid_diffusivity,
      Double(),
      "D_liq [m^2] of Eq. 6.1 (Sec. 6.3.1 fitted 2e-5). Must be > 0.");
    e("Initial liquid density",
      p.initial_density,
      Double(),
      "Q_0 [-], liquid volume per unit volume at t = 0 (and the threshold of "
      "Eq. 6.2). Must be > 0.");
    e("Initial condition",
      p.initial_condition,
      initial_condition_names,
      "uniform: Q = Q_0. gaussian pulse: Q = Q_0 + A exp(-|x - x_0|^2/(2 "
      "sigma_0^2)) (verification against the spreading Gaussian).");
    e("Pulse amplitude", p.pulse_amplitude, Double(0), "Gaussian pulse: amplitude A [-].");
    e("Pulse width", p.pulse_width, Double(0), "Gaussian pulse: sigma_0 [m].");
    e("Pulse x", p.pulse_x, Double(), "Gaussian pulse: centre x_0 (r_0) [m].");
    e("Pulse z",
      p.pulse_z,
      Double(),
      "Gaussian pulse: centre z_0 [m]; negative: the pulse is uniform in z.");
    e("Conservation tolerance",
      p.conservation_tolerance,
      Double(0, 1),
      "Largest allowed relative change of the total liquid; checked at every "
      "output time, a larger change stops the run with an error.");
  }
  e.leave();

  e.enter("Time");
  {
    e("End time", p.end_time, Double(), "Simulated time [s]. Must be > 0.");
    e("Time step",
      p.time_step,
      Double(),
      "Implicit Euler time step [s]. Must be > 0 and <= End time.");
    e("Output interval",
      p.output_interval,
      Double(),
      "Time [s] between rows of liquid_front.csv (and conservation checks); "
      "rounded to a whole number of time steps.");
  }
  e.leave();

  e.enter("Mesh");
  {
    e("Cells across",
      p.cells_across,
      Integer(2, 100000),
      "Uniform cells in x (r) across the cell.");
    e("Cells vertical",
      p.cells_vertical,
      Integer(1, 100000),
      "Uniform cells in z (unused with Reduction = 1d).");
    e("Degree", p.degree, Integer(1, 4), "Polynomial degree of the Q_k field.");
  }
  e.leave();

  e.enter("Output");
  {
    e("Directory", p.directory, dealii::Patterns::Anything(), "Output directory.");
    e("Front heights",
      p.front_heights,
      List(Double(0)),
      "Heights z [m] at which liquid_front.csv reports x_c (Eq. 6.2), the peak "
      "position and Q_max (0 < z <= H). Fig. 6.3: z = 8 mm and 12 mm.");
    e("Samples across",
      p.samples_across,
      Integer(10, 1000000),
      "Samples of Q along x (r) per height for Eq. 6.2.");
    e("Write fields", p.write_fields, Bool(), "Write Q and gdot as vtu + fields.pvd.");
    e("Fields every",
      p.fields_every,
      Integer(1, 1000000),
      "Write the fields at every k-th output time (and at the end).");
    e("Plot",
      p.plot,
      Bool(),
      "Make liquid_front.png with scripts/plot_liquid_front.py (python3 + "
      "matplotlib); the CSV files are written without it.");
    e("Quiet", p.quiet, Bool(), "No progress lines on the terminal.");
  }
  e.leave();
}



void MigrationParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  declare_entries<MigrationParameters>(prm, 10);
}



void MigrationParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  parse_entries(prm, *this);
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
