#include "dem_calibration/calibration/cg_run.h"

#include "core/build_info.h"
#include "core/erf_profile_fit.h"
#include "core/input_error.h"
#include "core/parameter_helpers.h"
#include "core/progress.h"
#include "core/run_directory.h"
#include "dem_calibration/calibration/liquid_front.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <nlohmann/json.hpp>

#include <glob.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>
#include <regex>
#include <sstream>

namespace granflow::calibration
{
namespace
{
using dealii::Patterns::Bool;
using dealii::Patterns::Double;
using dealii::Patterns::FileName;
using dealii::Patterns::Integer;
using dealii::Patterns::List;
using dealii::Patterns::Selection;

// Parameter-file spelling of the choices, in the order the Selection patterns list them.
const std::vector<std::pair<std::string, CGRunParameters::Format>> format_names{
    {"granflow", CGRunParameters::Format::granflow},
    {"lammps", CGRunParameters::Format::lammps},
    {"mercury", CGRunParameters::Format::mercury}};
const std::vector<std::pair<std::string, bool>> normal_force_only_names{
    {"normal and tangential", false}, {"normal only", true}};
const std::vector<std::pair<std::string, bool>> cylindrical_velocity_names{{"cartesian", false},
                                                                           {"cylindrical", true}};
const std::vector<std::pair<std::string, bool>> width_in_diameters_names{{"diameters", true},
                                                                         {"metres", false}};
const std::vector<std::pair<std::string, bool>> time_averaged_velocity_names{
    {"time-averaged", true}, {"instantaneous", false}};
} // namespace



void CGRunParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  const CGRunParameters   d;
  const dem::CellGeometry g;
  prm.enter_subsection("Input");
  {
    prm.declare_entry("Format",
                      "granflow",
                      Selection(selection_of(format_names)),
                      "Where the snapshots come from: 'granflow' (HDF5 snapshots of granflow dem), "
                      "'lammps' (LAMMPS/LIGGGHTS text dumps) or 'mercury' (MercuryDPM .data + "
                      ".fstat).");
    prm.declare_entry("Snapshot files",
                      "snapshots/*.h5",
                      List(dealii::Patterns::Anything()),
                      "Format granflow: comma-separated glob patterns of snapshot files; all "
                      "matches are read in name order.");
    prm.declare_entry("Particle file",
                      "",
                      dealii::Patterns::Anything(),
                      "Format lammps: the particle dump (dump custom with id type x y z vx vy vz "
                      "radius omegax omegay omegaz); format mercury: the .data file.");
    prm.declare_entry("Contact file",
                      "",
                      dealii::Patterns::Anything(),
                      "Format lammps: the dump local file of pair forces; format mercury: the "
                      ".fstat file. Empty: no contacts (no contact stress).");
    prm.declare_entry("Contact columns",
                      "c_1[1], c_1[2], c_2[1], c_2[2], c_2[3], c_2[4], c_2[5], c_2[6]",
                      List(dealii::Patterns::Anything(), 5, 8),
                      "Format lammps: names of the local-dump columns with the id of atom 1, the "
                      "id of atom 2, the normal force (fx, fy, fz of compute pair/local) and the "
                      "tangential force (p1, p2, p3 of compute pair/local for the granular pair "
                      "styles) on atom 1 by atom 2 [N]: 8 names; 5 (no tangential force) only "
                      "with 'Contact force = normal only'.");
    prm.declare_entry("Contact force",
                      "normal and tangential",
                      Selection(selection_of(normal_force_only_names)),
                      "Format lammps: 'normal only' accepts a contact dump without the tangential "
                      "force (LAMMPS' fx fy fz of the granular styles): the contact stress then "
                      "misses friction.");
    prm.declare_entry("Mean velocity columns",
                      "",
                      List(dealii::Patterns::Anything(), 0, 3),
                      "Format lammps: three particle-dump columns with the velocity averaged "
                      "since the previous dump (fix ave/atom 1 N N vx vy vz) [m/s], in 'Mean "
                      "velocity frame'; empty: none (the instantaneous velocities are "
                      "averaged).");
    prm.declare_entry("Mean velocity frame",
                      "cartesian",
                      Selection(selection_of(cylindrical_velocity_names)),
                      "Format lammps: the 'Mean velocity columns' are Cartesian (vx, vy, vz) or "
                      "cylindrical (v_r, v_theta, v_z about the z axis, e.g. averaged from "
                      "atom-style variables).");
    prm.declare_entry("Fixed types",
                      "",
                      List(Integer()),
                      "Formats lammps/mercury: atom types (LAMMPS) or species (MercuryDPM info "
                      "column) of fixed wall particles.");
    prm.declare_entry("Time step",
                      "0",
                      Double(0),
                      "Format lammps: simulated time per step [s], used when the dump has no "
                      "'ITEM: TIME' (0: time = step number).");
    prm.declare_entry("Start time",
                      "0",
                      Double(),
                      "Average over snapshots with shear time (granflow) or time (imports) >= "
                      "this [s] (the thesis uses 80 s).");
    prm.declare_entry("End time", "1e30", Double(), "... and <= this [s].");
  }
  prm.leave_subsection();

  prm.enter_subsection("Geometry");
  {
    prm.declare_entry("Inner radius",
                      number_string(g.inner_radius),
                      Double(0),
                      "R_i [m] (imports only; "
                      "granflow snapshots carry their geometry).");
    prm.declare_entry(
        "Split radius", number_string(g.split_radius), Double(0), "R_s [m] (imports only).");
    prm.declare_entry(
        "Outer radius", number_string(g.outer_radius), Double(0), "R_o [m] (imports only).");
    prm.declare_entry(
        "Filling height", number_string(g.fill_height), Double(0), "H [m] (imports only).");
    prm.declare_entry("Wedge angle",
                      number_string(g.wedge_angle),
                      Double(0, 360),
                      "Opening angle of the simulated wedge [deg], 360 = full cell (imports "
                      "only).");
    prm.declare_entry("Rotation frequency",
                      number_string(g.rotation_frequency),
                      Double(0),
                      "f [rev/s] of the rotating parts (imports only).");
    prm.declare_entry("Gravity", number_string(g.gravity), Double(0), "g [m/s^2] (imports only).");
    prm.declare_entry("Particle density",
                      number_string(g.particle_density),
                      Double(0),
                      "rho_p [kg/m^3] (imports only; masses = rho_p 4/3 pi r^3 unless the dump "
                      "has a mass column).");
    prm.declare_entry(
        "Mean diameter", number_string(g.mean_diameter), Double(0), "d [m] (imports only).");
  }
  prm.leave_subsection();

  prm.enter_subsection("Coarse graining");
  {
    prm.declare_entry("Kernel",
                      "gaussian",
                      Selection("gaussian|lucy"),
                      "Kernel: 'gaussian' (cut off at 'Cutoff' widths) or 'lucy' (polynomial, "
                      "support sqrt(11.2) w); both have standard deviation w per coordinate.");
    prm.declare_entry(
        "Width", number_string(d.width), Double(0), "Kernel width w, in 'Width unit'.");
    prm.declare_entry("Width unit",
                      "diameters",
                      Selection(selection_of(width_in_diameters_names)),
                      "Unit of 'Width': mean particle diameters d or metres.");
    prm.declare_entry(
        "Cutoff", number_string(d.cutoff_widths), Double(0), "Gaussian cut-off [widths].");
    prm.declare_entry("Radial nodes", "47", Integer(2), "Grid nodes in r (thesis: 47).");
    prm.declare_entry("Vertical nodes", "47", Integer(2), "Grid nodes in z (thesis: 47).");
    prm.declare_entry("r min",
                      "0",
                      Double(),
                      "Grid r range [m]; r max <= r min: [R_i, R_o]. Planar split-bottom "
                      "snapshots: the x range (default [-L_x/2, L_x/2]).");
    prm.declare_entry("r max", "0", Double(), "See 'r min' [m].");
    prm.declare_entry("z min", "0", Double(), "Grid z range [m]; z max <= z min: [0, H].");
    prm.declare_entry("z max", "0", Double(), "See 'z min' [m].");
    prm.declare_entry("Line integral points per width",
                      number_string(d.line_points_per_width),
                      Double(0),
                      "Midpoint-rule points of the branch-vector line integral per kernel width.");
    prm.declare_entry("Include fixed particles",
                      "false",
                      Bool(),
                      "Average fixed (wall) particles as material too; default: they are the "
                      "boundary and their contacts are integrated from the contact point only.");
    prm.declare_entry("Velocity",
                      "time-averaged",
                      Selection(selection_of(time_averaged_velocity_names)),
                      "Particle velocities of the velocity field: 'time-averaged' (each "
                      "snapshot's velocities averaged over every step since the previous one, "
                      "where the snapshot carries them: granflow dem snapshots, LAMMPS dumps with "
                      "'Input/Mean velocity columns'; snapshots without them count with their "
                      "instantaneous velocities and cg_summary.json says how many) or "
                      "'instantaneous' (the velocities at the snapshot instants, which carry the "
                      "elastic vibrations of the packing).");
  }
  prm.leave_subsection();

  prm.enter_subsection("Material");
  {
    prm.declare_entry("Contact stiffness",
                      number_string(d.contact_stiffness),
                      Double(0),
                      "Normal contact stiffness k [N/m] for p* = p d / k.");
    prm.declare_entry("Surface tension",
                      number_string(d.surface_tension),
                      Double(0),
                      "Liquid surface tension sigma [N/m] for Bo = pi d sigma cos(theta)/(p d^2); "
                      "0 = dry.");
    prm.declare_entry("Contact angle", "20", Double(0, 90), "Contact angle theta [deg].");
  }
  prm.leave_subsection();

  prm.enter_subsection("Output");
  {
    prm.declare_entry("Directory", d.output_directory, FileName(), "Output directory.");
    prm.declare_entry("Write vtk",
                      "true",
                      Bool(),
                      "Also write cg_fields.vti (VTK XML image data for ParaView; undefined values "
                      "stay NaN).");
  }
  prm.leave_subsection();

  prm.enter_subsection("Liquid front");
  {
    prm.declare_entry("Time series window",
                      "0",
                      Double(0),
                      "Planar cell: averages over consecutive windows of this length [s] (Sec. "
                      "6.3: 0.28 s) from 'Input/Start time', written as liquid_series.csv (Q = "
                      "films + bridges per volume at every node and window) and, at the 'Front "
                      "heights', liquid_front.csv (Eq. 6.2, the columns of granflow migrate). 0: "
                      "off.");
    prm.declare_entry("Front heights",
                      "",
                      List(Double()),
                      "Heights z [m] of liquid_front.csv (Q interpolated linearly between grid "
                      "rows).");
    prm.declare_entry("Band centre", "0", Double(), "x [m] of the band centre in Eq. 6.2.");
    prm.declare_entry("Front reference",
                      "initial field",
                      Selection("initial field|initial mean"),
                      "Q_0 of Eq. 6.2: 'initial field' uses Q(x, z) of the reference window "
                      "(structure next to the walls is then no front), 'initial mean' its mean "
                      "over x at the height.");
    prm.declare_entry(
        "Front quantity",
        "liquid per volume",
        Selection("liquid per volume|liquid per particle"),
        "Q of Eq. 6.2: 'liquid per volume' = (films + bridges at the contact "
        "points) per m^3; 'liquid per particle' = the liquid the particles carry "
        "(films, half of each bridge at each partner's centre) divided by the "
        "number density, times the mean number density of the row in the "
        "reference window (same units; without the packing-density noise of the sheared "
        "band, which Eq. 6.1 does not have, and without the d/2 shift of liquid "
        "when films turn into bridges, which shows as transport near walls and "
        "the free surface).");
    prm.declare_entry("Reference time",
                      "0",
                      Double(0),
                      "Shear time [s]: the first window whose mean time is at least this gives "
                      "Q_0 (Front reference); earlier windows have no front rows. With initial "
                      "condition A the films turn into bridges during the first ~0.5 s, which "
                      "moves liquid on the grid without any shear (1 s is safe).");
    prm.declare_entry("Fold sides",
                      "false",
                      Bool(),
                      "Average Q at equal distances on both sides of the band centre before Eq. "
                      "6.2 (the cell is symmetric; halves the noise variance). Then x_c_left = "
                      "x_c_right.");
  }
  prm.leave_subsection();
}



void CGRunParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Input");
  {
    format                 = parse_enum("Input/Format", prm.get("Format"), format_names);
    snapshot_files         = split_list(prm.get("Snapshot files"));
    particle_file          = prm.get("Particle file");
    contact_file           = prm.get("Contact file");
    import.contact_columns = split_list(prm.get("Contact columns"));
    import.normal_force_only =
        parse_enum("Input/Contact force", prm.get("Contact force"), normal_force_only_names);
    import.mean_velocity_columns     = split_list(prm.get("Mean velocity columns"));
    import.mean_velocity_cylindrical = parse_enum(
        "Input/Mean velocity frame", prm.get("Mean velocity frame"), cylindrical_velocity_names);
    import.fixed_types.clear();
    for (const auto &t : split_list(prm.get("Fixed types")))
      import.fixed_types.push_back(std::stoi(t));
    import.time_step = prm.get_double("Time step");
    start_time       = prm.get_double("Start time");
    end_time         = prm.get_double("End time");
  }
  prm.leave_subsection();

  prm.enter_subsection("Geometry");
  {
    dem::CellGeometry &g = import.geometry;
    g.inner_radius       = prm.get_double("Inner radius");
    g.split_radius       = prm.get_double("Split radius");
    g.outer_radius       = prm.get_double("Outer radius");
    g.fill_height        = prm.get_double("Filling height");
    g.wedge_angle        = prm.get_double("Wedge angle");
    g.rotation_frequency = prm.get_double("Rotation frequency");
    g.gravity            = prm.get_double("Gravity");
    g.particle_density   = prm.get_double("Particle density");
    g.mean_diameter      = prm.get_double("Mean diameter");
  }
  prm.leave_subsection();

  prm.enter_subsection("Coarse graining");
  {
    kernel = Kernel::type_from_string(prm.get("Kernel"));
    width  = prm.get_double("Width");
    width_in_diameters =
        parse_enum("Coarse graining/Width unit", prm.get("Width unit"), width_in_diameters_names);
    cutoff_widths         = prm.get_double("Cutoff");
    n_r                   = prm.get_integer("Radial nodes");
    n_z                   = prm.get_integer("Vertical nodes");
    r_min                 = prm.get_double("r min");
    r_max                 = prm.get_double("r max");
    z_min                 = prm.get_double("z min");
    z_max                 = prm.get_double("z max");
    line_points_per_width = prm.get_double("Line integral points per width");
    include_fixed         = prm.get_bool("Include fixed particles");
    time_averaged_velocity =
        parse_enum("Coarse graining/Velocity", prm.get("Velocity"), time_averaged_velocity_names);
  }
  prm.leave_subsection();

  prm.enter_subsection("Material");
  {
    contact_stiffness = prm.get_double("Contact stiffness");
    surface_tension   = prm.get_double("Surface tension");
    contact_angle_deg = prm.get_double("Contact angle");
  }
  prm.leave_subsection();

  prm.enter_subsection("Output");
  {
    output_directory = prm.get("Directory");
    write_vtk        = prm.get_bool("Write vtk");
  }
  prm.leave_subsection();

  prm.enter_subsection("Liquid front");
  {
    series_window = prm.get_double("Time series window");
    front_heights.clear();
    for (const auto &z : split_list(prm.get("Front heights")))
      front_heights.push_back(std::stod(z));
    band_centre     = prm.get_double("Band centre");
    front_reference = prm.get("Front reference");
    front_quantity  = prm.get("Front quantity");
    fold_sides      = prm.get_bool("Fold sides");
    reference_time  = prm.get_double("Reference time");
  }
  prm.leave_subsection();

  require_positive("Coarse graining/Width", width);
  require_positive("Coarse graining/Cutoff", cutoff_widths);
  require_positive("Coarse graining/Line integral points per width", line_points_per_width);
  require_positive("Material/Contact stiffness", contact_stiffness);
  if (series_window > 0.0 && reference_time > end_time)
    throw InputError(
        "Parameter 'Liquid front/Reference time' = " + number_string(reference_time) +
        " s is out of range: it must be <= 'Input/End time' = " + number_string(end_time) +
        " s (the reference window lies in the snapshots read).");
  if (end_time < start_time)
    throw_out_of_range("Input/End time",
                       end_time,
                       "it must be >= 'Input/Start time' = " + number_string(start_time));
  if (format != Format::granflow)
  {
    require_positive("Geometry/Wedge angle", import.geometry.wedge_angle);
    require_positive("Geometry/Mean diameter", import.geometry.mean_diameter);
    require_positive("Geometry/Particle density", import.geometry.particle_density);
    require_positive("Geometry/Gravity", import.geometry.gravity);
    if (particle_file.empty())
      throw InputError("Parameter 'Input/Particle file' is empty: formats lammps and mercury need "
                       "the particle dump / .data file.");
  }
  if (output_directory.empty())
    throw InputError("Parameter 'Output/Directory' is empty.");
}



CGSettings CGRunParameters::settings(const dem::CellGeometry &g) const
{
  CGSettings s;
  s.kernel        = kernel;
  s.width         = width_in_diameters ? width * g.mean_diameter : width;
  s.cutoff_widths = cutoff_widths;
  s.grid.n_r      = n_r;
  s.grid.n_z      = n_z;
  s.grid.r_min    = r_max > r_min ? r_min : g.inner_radius;
  s.grid.r_max    = r_max > r_min ? r_max : g.outer_radius;
  s.grid.z_min    = z_max > z_min ? z_min : 0.0;
  s.grid.z_max    = z_max > z_min ? z_max : g.fill_height;
  if (g.type == "periodic box")
    throw InputError("coarse-graining of 'periodic box' snapshots is not supported: the toroidal "
                     "average needs the split-bottom cell.");
  if (g.type == "planar split bottom")
  {
    // average over the periodic y onto the x-z plane; default grid: wall to wall
    s.planar         = true;
    s.planar_length  = g.box_y;
    s.split_velocity = g.split_velocity;
    s.grid.r_min     = r_max > r_min ? r_min : -0.5 * g.box_x;
    s.grid.r_max     = r_max > r_min ? r_max : 0.5 * g.box_x;
  }
  s.wedge_angle                = g.wedge_angle * M_PI / 180.0;
  s.rotation_frequency         = g.rotation_frequency;
  s.line_points_per_width      = line_points_per_width;
  s.include_fixed_particles    = include_fixed;
  s.time_averaged_velocity     = time_averaged_velocity;
  s.material.particle_diameter = g.mean_diameter;
  s.material.particle_density  = g.particle_density;
  s.material.gravity           = g.gravity;
  s.material.contact_stiffness = contact_stiffness;
  s.material.surface_tension   = surface_tension;
  s.material.contact_angle     = contact_angle_deg * M_PI / 180.0;
  return s;
}



std::vector<std::string> expand_file_patterns(const std::vector<std::string> &patterns)
{
  std::vector<std::string> files;
  for (const auto &pattern : patterns)
  {
    glob_t result{};
    if (::glob(pattern.c_str(), 0, nullptr, &result) == 0)
      for (std::size_t k = 0; k < result.gl_pathc; ++k)
        files.emplace_back(result.gl_pathv[k]);
    ::globfree(&result);
  }
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  return files;
}



WindowFields window_fields(const CGFields &f, const double time)
{
  WindowFields w;
  w.time              = time;
  w.n_snapshots       = f.n_snapshots;
  w.grid              = f.grid;
  const std::size_t n = f.nodes.size();
  w.films.resize(n);
  w.bridges.resize(n);
  w.carried.resize(n);
  w.volume_fraction.resize(n);
  w.number_density.resize(n);
  w.omega.resize(n);
  for (std::size_t k = 0; k < n; ++k)
  {
    w.films[k]           = f.nodes[k].liquid_films;
    w.bridges[k]         = f.nodes[k].liquid_bridges;
    w.carried[k]         = f.nodes[k].liquid_carried;
    w.volume_fraction[k] = f.nodes[k].volume_fraction;
    w.number_density[k]  = f.nodes[k].number_density;
    w.omega[k]           = f.nodes[k].omega;
  }
  return w;
}



std::string liquid_series_csv(const std::vector<WindowFields> &windows)
{
  std::ostringstream out;
  out << "# units: t [s]; x, z [m]; Q, liquid_films, liquid_bridges, liquid_carried [m^3/m^3]; "
         "phi [-]; number_density [1/m^3]; omega [-] (u_y / v_y); snapshots [-]\n"
      << "# liquid content per time window (planar average over y): t = mean shear time of the "
         "window [s], x, z [m],\n# Q = liquid_films + liquid_bridges [m^3 liquid / m^3], phi "
         "[-], number_density [1/m^3], omega = u_y / v_y [-];\n# liquid_carried: films and half of "
         "each bridge at the particle centres [m^3 / m^3]\n"
      << "t,x,z,Q,liquid_films,liquid_bridges,liquid_carried,phi,number_density,omega,"
         "snapshots\n"
      << std::setprecision(10);
  for (const WindowFields &w : windows)
    for (unsigned int kz = 0; kz < w.grid.n_z; ++kz)
      for (unsigned int kx = 0; kx < w.grid.n_r; ++kx)
      {
        const std::size_t k = static_cast<std::size_t>(kz) * w.grid.n_r + kx;
        out << w.time << ',' << w.grid.r(kx) << ',' << w.grid.z(kz) << ','
            << w.films[k] + w.bridges[k] << ',' << w.films[k] << ',' << w.bridges[k] << ','
            << w.carried[k] << ',' << w.volume_fraction[k] << ',' << w.number_density[k] << ',';
        if (std::isfinite(w.omega[k]))
          out << w.omega[k];
        else
          out << "nan";
        out << ',' << w.n_snapshots << '\n';
      }
  return out.str();
}



namespace
{
// Row of a field along x at height z, linear between the grid rows around z.
template <typename Value>
std::vector<double> field_row(const WindowFields &w, const double z, const Value &value)
{
  const Grid         &g  = w.grid;
  const double        t  = std::clamp((z - g.z_min) / g.dz(), 0.0, double(g.n_z - 1));
  const auto          k0 = std::min(static_cast<unsigned int>(t), g.n_z - 2);
  const double        a  = t - k0;
  std::vector<double> q(g.n_r);
  for (unsigned int i = 0; i < g.n_r; ++i)
  {
    const std::size_t lo = static_cast<std::size_t>(k0) * g.n_r + i, hi = lo + g.n_r;
    q[i] = (1 - a) * value(lo) + a * value(hi);
  }
  return q;
}



// Q along x at height z: films + bridges per volume, or carried liquid per particle times n_ref.
std::vector<double>
liquid_row(const WindowFields &w, const double z, const bool per_particle, const double n_ref)
{
  if (!per_particle)
    return field_row(w, z, [&](const std::size_t k) { return w.films[k] + w.bridges[k]; });
  std::vector<double>       q = field_row(w, z, [&](const std::size_t k) { return w.carried[k]; });
  const std::vector<double> n =
      field_row(w, z, [&](const std::size_t k) { return w.number_density[k]; });
  for (std::size_t i = 0; i < q.size(); ++i)
    q[i] = n[i] > 0.0 ? q[i] / n[i] * n_ref : 0.0;
  return q;
}



// (Q(c + s) + Q(c - s)) / 2 at every sample whose mirror image lies on the grid (linear
// interpolation), Q elsewhere.
std::vector<double> folded(const std::vector<double> &x, const std::vector<double> &q, double c)
{
  std::vector<double> f = q;
  for (std::size_t i = 0; i < x.size(); ++i)
  {
    const double m = 2.0 * c - x[i];
    if (m < x.front() || m > x.back())
      continue;
    const std::size_t j =
        std::min<std::size_t>(std::upper_bound(x.begin(), x.end(), m) - x.begin(), x.size() - 1);
    const std::size_t i0 = j == 0 ? 0 : j - 1;
    const double      a  = x[j] > x[i0] ? (m - x[i0]) / (x[j] - x[i0]) : 0.0;
    f[i]                 = 0.5 * (q[i] + (1 - a) * q[i0] + a * q[j]);
  }
  return f;
}



// The erf fit of omega(x) of grid row kz (nodes with phi > 0.3) under the band-fit rule of
// shear_band.csv: "" when it is a band inside the cell, else the reason (band_fit_rejection).
std::string band_fit(const CGFields &f, const unsigned int kz, ErfProfileFit &fit)
{
  std::vector<double> x, omega;
  for (unsigned int kx = 0; kx < f.grid.n_r; ++kx)
  {
    const CGNode &n = f.at(kx, kz);
    if (n.valid && n.volume_fraction > 0.3 && std::isfinite(n.omega))
    {
      x.push_back(n.r);
      omega.push_back(n.omega);
    }
  }
  if (x.size() < 5)
    return "no_fit";
  try
  {
    fit = fit_erf_profile(x, omega);
  }
  catch (const std::exception &)
  {
    return "no_fit";
  }
  if (!fit.converged || !(fit.W > 0) || !(fit.W < x.back() - x.front()))
    return "no_fit";
  return band_fit_rejection(fit, x, omega, f.grid.r_min, f.grid.r_max);
}
} // namespace



std::string planar_band_csv(const CGFields &f)
{
  std::ostringstream out;
  out << "# units: z, R_c, W [m]; A, B, fit_rms [-]; reason [-]\n"
      << "# erf fit omega = A + B erf((x - R_c)/W) of the time-averaged u_y / v_y per grid "
         "row (Eq. 2.28 in x; halves at -+1/2, so B = 1/2); R_c (band centre x), W [m]; rows "
         "without a band (the rule of shear_band.csv) have nan and the reason; readable as Shear "
         "band file of granflow migrate\n"
      << "z,R_c,W,A,B,fit_rms,reason\n"
      << std::setprecision(10);
  for (unsigned int kz = 0; kz < f.grid.n_z; ++kz)
  {
    ErfProfileFit     fit;
    const std::string reason = band_fit(f, kz, fit);
    out << f.grid.z(kz) << ',';
    if (reason.empty())
      out << fit.R_c << ',' << fit.W << ',' << fit.A << ',' << fit.B << ',' << fit.rms << ",\n";
    else
      out << "nan,nan,nan,nan,nan," << reason << '\n';
  }
  return out.str();
}



LiquidFrontTables liquid_front_tables(const std::vector<WindowFields> &windows,
                                      const CGFields                  &averaged,
                                      const std::vector<double>       &heights,
                                      const LiquidFrontOptions        &options)
{
  const double       centre          = options.band_centre;
  const bool         reference_field = options.reference_field;
  std::ostringstream out, profiles;
  profiles << "# units: t [s]; z, x [m]; Q [m^3/m^3]\n"
           << "# Q along x at the front heights per window, as Eq. 6.2 sees it (Q - Q_0(x) + mean "
              "Q_0 with the initial-field reference); the columns of granflow migrate's "
              "liquid_profiles.csv\n"
           << "t,z,x,Q\n"
           << std::setprecision(10);
  out << "# units: t, t_reference [s]; z, band_centre, W, x_c_left, x_c_right, x_peak_left, "
         "x_peak_right [m]; Q_max, Q_min, Q_0 [m^3/m^3]\n"
      << "# Eq. 6.2 on the coarse-grained DEM liquid content per time window; x_c, x_peak as "
         "distances from band_centre [m]; W of the time-averaged velocity profile (erf fit, "
         "interpolated to z); Q_0 = "
      << (reference_field ? "Q(x, z) of the reference window (t_reference)"
                          : "mean Q of the reference window at z")
      << " (column Q_0: its mean); Q = "
      << (options.per_particle ? "liquid per particle x mean number density of the reference window"
                               : "liquid (films + bridges) per volume")
      << (options.fold_sides ? ", averaged over both sides of the centre" : "") << "\n"
      << "t,z,band_centre,W,x_c_left,x_c_right,x_peak_left,x_peak_right,Q_max,Q_min,Q_0,"
         "t_reference\n"
      << std::setprecision(10);
  auto put = [&](const double v)
  {
    if (std::isfinite(v))
      out << v;
    else
      out << "nan";
  };
  // W(z) of the time average, linear between the rows with a fit
  std::vector<double> zw, ww;
  for (unsigned int kz = 0; kz < averaged.grid.n_z; ++kz)
  {
    ErfProfileFit fit;
    if (band_fit(averaged, kz, fit).empty())
    {
      zw.push_back(averaged.grid.z(kz));
      ww.push_back(fit.W);
    }
  }
  auto width_at = [&](const double z)
  {
    if (zw.empty())
      return std::numeric_limits<double>::quiet_NaN();
    if (z <= zw.front())
      return ww.front();
    if (z >= zw.back())
      return ww.back();
    const std::size_t j = std::upper_bound(zw.begin(), zw.end(), z) - zw.begin();
    return ww[j - 1] + (z - zw[j - 1]) / (zw[j] - zw[j - 1]) * (ww[j] - ww[j - 1]);
  };
  const Grid         &g = windows.front().grid;
  std::vector<double> x(g.n_r);
  for (unsigned int i = 0; i < g.n_r; ++i)
    x[i] = g.r(i);
  const auto reference =
      std::find_if(windows.begin(),
                   windows.end(),
                   [&](const WindowFields &w) { return w.time >= options.reference_time; });
  if (reference == windows.end())
    throw InputError(
        "Parameter 'Liquid front/Reference time' = " + number_string(options.reference_time) +
        " s is out of range: it must not exceed the mean time of the last window, " +
        number_string(windows.back().time) + " s.");
  for (const double z : heights)
  {
    double n_ref = 0.0;
    for (const double n : field_row(
             *reference, z, [&](const std::size_t k) { return reference->number_density[k]; }))
      n_ref += n / g.n_r;
    auto row = [&](const WindowFields &w)
    {
      const std::vector<double> q = liquid_row(w, z, options.per_particle, n_ref);
      return options.fold_sides ? folded(x, q, centre) : q;
    };
    const std::vector<double> initial = row(*reference);
    double                    Q_0     = 0.0;
    for (const double q : initial)
      Q_0 += q / initial.size();
    const double W = width_at(z);
    for (auto window = reference; window != windows.end(); ++window)
    {
      const WindowFields &w = *window;
      std::vector<double> q = row(w);
      if (reference_field) // Q - Q_0(x) + mean Q_0 against the mean: Qt = max(Q - Q_0(x), 0)
        for (std::size_t i = 0; i < q.size(); ++i)
          q[i] += Q_0 - initial[i];
      for (std::size_t i = 0; i < q.size(); ++i)
        profiles << w.time << ',' << z << ',' << x[i] << ',' << q[i] << '\n';
      const LiquidFrontRow r = liquid_front_eq62(x, q, centre, Q_0);
      out << w.time << ',' << z << ',' << centre << ',';
      put(W);
      for (const double v : {r.left.centroid, r.right.centroid, r.left.peak, r.right.peak})
        out << ',', put(v);
      out << ',';
      put(r.Q_max);
      out << ',';
      put(r.Q_min);
      out << ',' << Q_0 << ',' << reference->time << '\n';
    }
  }
  return {out.str(), profiles.str()};
}



namespace
{
// The `Seed` of the granflow dem run whose snapshots these are: its parameters.prm sits next to
// the snapshots folder. Nothing (no error) when that file or entry is missing.
std::optional<long long> dem_seed_of(const std::string &snapshot_file)
{
  const auto    run = std::filesystem::path(snapshot_file).parent_path().parent_path();
  std::ifstream in(run / "parameters.prm");
  if (!in)
    return std::nullopt;
  const std::regex entry(R"(^\s*set\s+Seed\s*=\s*([0-9]+)\s*(#.*)?$)");
  std::string      line;
  std::smatch      m;
  while (std::getline(in, line))
    if (std::regex_match(line, m, entry))
      return std::stoll(m[1].str());
  return std::nullopt;
}
} // namespace



CGRunResult run_coarse_graining(const CGRunParameters          &parameters,
                                const ParameterInput           &input,
                                const dealii::ParameterHandler &prm)
{
  CGRunResult                    result;
  std::unique_ptr<CoarseGrainer> cg;
  std::size_t                    in_window = 0;
  // liquid content per time window (planar cell): the current window and the finished ones
  std::unique_ptr<CoarseGrainer> window_cg;
  long                           window_index = -1;
  double                         window_time  = 0.0;
  std::vector<WindowFields>      windows;
  auto                           close_window = [&]
  {
    if (!window_cg)
      return;
    windows.push_back(window_fields(window_cg->fields(), window_time / window_cg->n_snapshots()));
    window_cg.reset();
  };
  // Granflow snapshots are counted up front (ETA); imported dumps stream (count and rate only).
  std::vector<std::string> files;
  if (parameters.format == CGRunParameters::Format::granflow)
    files = expand_file_patterns(parameters.snapshot_files);
  Progress progress("cg", static_cast<double>(files.size()), "snapshots read");
  auto     consume = [&](const dem::Snapshot &s)
  {
    ++result.snapshots_read;
    {
      std::ostringstream detail;
      detail << in_window << " averaged, t = " << s.shear_time << " s";
      progress.update(result.snapshots_read, detail.str());
    }
    // A snapshot written at a nominal time k * interval carries the time of its step, which
    // the summed time steps leave a few microseconds off (e.g. 2.4999988 s for 2.5 s): widen
    // the window by 1e-5 s, far below any snapshot interval, so such a snapshot at an edge
    // of the window is not lost.
    constexpr double edge = 1e-5;
    if (s.shear_time < parameters.start_time - edge || s.shear_time > parameters.end_time + edge)
      return;
    if (!cg)
    {
      result.geometry = s.geometry;
      cg              = std::make_unique<CoarseGrainer>(parameters.settings(s.geometry));
    }
    cg->add(s);
    ++in_window;
    if (parameters.series_window > 0.0)
    {
      if (!cg->fields_are_planar())
        throw InputError("Parameter 'Liquid front/Time series window' > 0 needs planar "
                         "split-bottom snapshots (geometry '" +
                         s.geometry.type + "').");
      const long k = static_cast<long>(
          std::floor((s.shear_time - parameters.start_time + edge) / parameters.series_window));
      if (k != window_index)
      {
        close_window();
        window_index               = k;
        window_time                = 0.0;
        CGSettings liquid          = parameters.settings(s.geometry);
        liquid.skip_contact_stress = true; // the windows need liquid and velocity only
        window_cg                  = std::make_unique<CoarseGrainer>(liquid);
      }
      window_cg->add(s);
      window_time += s.shear_time;
    }
  };

  switch (parameters.format)
  {
    case CGRunParameters::Format::granflow:
    {
      if (files.empty())
      {
        std::string list;
        for (const auto &p : parameters.snapshot_files)
          list += (list.empty() ? "" : ", ") + p;
        throw InputError("Parameter 'Input/Snapshot files' = '" + list + "' matches no file.");
      }
      for (const auto &file : files)
        consume(dem::read_snapshot_hdf5(file));
      break;
    }
    case CGRunParameters::Format::lammps:
      read_lammps(parameters.particle_file, parameters.contact_file, parameters.import, consume);
      break;
    case CGRunParameters::Format::mercury:
      read_mercury(parameters.particle_file, parameters.contact_file, parameters.import, consume);
      break;
  }
  if (!cg)
    throw InputError("none of the " + std::to_string(result.snapshots_read) +
                     " snapshots read lies in the time window [" +
                     number_string(parameters.start_time) + ", " +
                     number_string(parameters.end_time) +
                     "] s ('Input/Start time', 'Input/End "
                     "time').");
  progress.finish(std::to_string(in_window) + " averaged");
  close_window();
  result.fields = cg->fields();

  RunDirectory dir(parameters.output_directory);
  dir.record_parameters(input, prm);
  dir.write("cg_fields.csv", cg_fields_csv(result.fields));
  if (parameters.write_vtk)
    dir.write("cg_fields.vti", cg_fields_vti(result.fields));
  if (result.fields.planar)
    dir.write("planar_band.csv", planar_band_csv(result.fields));
  if (!windows.empty())
  {
    dir.write("liquid_series.csv", liquid_series_csv(windows));
    if (!parameters.front_heights.empty())
    {
      const LiquidFrontTables tables =
          liquid_front_tables(windows,
                              result.fields,
                              parameters.front_heights,
                              {parameters.band_centre,
                               parameters.front_reference == "initial field",
                               parameters.front_quantity == "liquid per particle",
                               parameters.fold_sides,
                               parameters.reference_time});
      dir.write("liquid_front.csv", tables.fronts);
      dir.write("liquid_profiles.csv", tables.profiles);
    }
    std::cout << "cg: " << windows.size() << " time windows of " << parameters.series_window
              << " s; wrote " << dir.file("liquid_series.csv") << std::endl;
  }

  const CGSettings s = parameters.settings(result.geometry);
  const auto      &g = result.geometry;
  nlohmann::json   j;
  j["snapshots_read"]     = result.snapshots_read;
  j["snapshots_averaged"] = result.fields.n_snapshots;
  j["velocity"]           = s.time_averaged_velocity ? "time-averaged" : "instantaneous";
  j["snapshots_with_time_averaged_velocity"] = result.fields.n_time_averaged;
  j["mean_velocity_steps_per_snapshot"]      = result.fields.mean_velocity_steps;
  j["time_begin_s"]                          = result.fields.time_begin;
  j["time_end_s"]                            = result.fields.time_end;
  j["total_mass_kg"]                         = result.fields.total_mass;
  j["kernel"]   = s.kernel == Kernel::Type::gaussian ? "gaussian" : "lucy";
  j["width_m"]  = s.width;
  j["grid"]     = {{"r_min", s.grid.r_min},
                   {"r_max", s.grid.r_max},
                   {"z_min", s.grid.z_min},
                   {"z_max", s.grid.z_max},
                   {"n_r", s.grid.n_r},
                   {"n_z", s.grid.n_z}};
  j["geometry"] = {{"type", g.type},
                   {"R_i", g.inner_radius},
                   {"R_s", g.split_radius},
                   {"R_o", g.outer_radius},
                   {"H", g.fill_height},
                   {"wedge_angle_deg", g.wedge_angle},
                   {"rotation_frequency", g.rotation_frequency},
                   {"gravity", g.gravity},
                   {"particle_density", g.particle_density},
                   {"mean_diameter", g.mean_diameter}};
  j["material"] = {{"contact_stiffness", s.material.contact_stiffness},
                   {"surface_tension", s.material.surface_tension},
                   {"contact_angle_deg", parameters.contact_angle_deg}};
  if (!files.empty())
    if (const auto seed = dem_seed_of(files.front()))
      j["dem_seed"] = *seed; // replicas of one condition are grouped by it (calibrate)
  add_build_info(j);
  dir.write("cg_summary.json", j.dump(2) + "\n");
  std::cout << "cg: averaged " << result.fields.n_snapshots << " of " << result.snapshots_read
            << " snapshots onto " << s.grid.n_r << " x " << s.grid.n_z << " nodes ("
            << (s.time_averaged_velocity ? std::to_string(result.fields.n_time_averaged) +
                                               " with time-averaged velocities"
                                         : std::string("instantaneous velocities"))
            << "); wrote " << dir.file("cg_fields.csv") << std::endl;
  return result;
}
} // namespace granflow::calibration
