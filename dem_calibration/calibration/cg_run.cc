#include "dem_calibration/calibration/cg_run.h"

#include "core/input_error.h"
#include "core/run_directory.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <nlohmann/json.hpp>

#include <glob.h>

#include <algorithm>
#include <cmath>
#include <iostream>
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

std::vector<std::string> split_list(const std::string &s)
{
  std::vector<std::string> out;
  for (const auto &x : dealii::Utilities::split_string_list(s, ','))
    if (!x.empty())
      out.push_back(x);
  return out;
}



std::string number(const double x)
{
  std::ostringstream s;
  s.precision(12);
  s << x;
  return s.str();
}
} // namespace



void CGRunParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  const CGRunParameters   d;
  const dem::CellGeometry g;
  prm.enter_subsection("Input");
  {
    prm.declare_entry("Format",
                      "granflow",
                      Selection("granflow|lammps|mercury"),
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
                      "c_1[1], c_1[2], c_2[1], c_2[2], c_2[3]",
                      List(dealii::Patterns::Anything(), 5, 5),
                      "Format lammps: names of the local-dump columns with the id of atom 1, the "
                      "id of atom 2 and the force (fx, fy, fz) on atom 1 by atom 2 [N].");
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
                      number(g.inner_radius),
                      Double(0),
                      "R_i [m] (imports only; "
                      "granflow snapshots carry their geometry).");
    prm.declare_entry("Split radius", number(g.split_radius), Double(0), "R_s [m] (imports only).");
    prm.declare_entry("Outer radius", number(g.outer_radius), Double(0), "R_o [m] (imports only).");
    prm.declare_entry("Filling height", number(g.fill_height), Double(0), "H [m] (imports only).");
    prm.declare_entry("Wedge angle",
                      number(g.wedge_angle),
                      Double(0, 360),
                      "Opening angle of the simulated wedge [deg], 360 = full cell (imports "
                      "only).");
    prm.declare_entry("Rotation frequency",
                      number(g.rotation_frequency),
                      Double(0),
                      "f [rev/s] of the rotating parts (imports only).");
    prm.declare_entry("Gravity", number(g.gravity), Double(0), "g [m/s^2] (imports only).");
    prm.declare_entry("Particle density",
                      number(g.particle_density),
                      Double(0),
                      "rho_p [kg/m^3] (imports only; masses = rho_p 4/3 pi r^3 unless the dump "
                      "has a mass column).");
    prm.declare_entry("Mean diameter", number(g.mean_diameter), Double(0), "d [m] (imports only).");
  }
  prm.leave_subsection();

  prm.enter_subsection("Coarse graining");
  {
    prm.declare_entry("Kernel",
                      "gaussian",
                      Selection("gaussian|lucy"),
                      "Kernel: 'gaussian' (cut off at 'Cutoff' widths) or 'lucy' (polynomial, "
                      "support sqrt(11.2) w); both have standard deviation w per coordinate.");
    prm.declare_entry("Width", number(d.width), Double(0), "Kernel width w, in 'Width unit'.");
    prm.declare_entry("Width unit",
                      "diameters",
                      Selection("diameters|metres"),
                      "Unit of 'Width': mean particle diameters d or metres.");
    prm.declare_entry("Cutoff", number(d.cutoff_widths), Double(0), "Gaussian cut-off [widths].");
    prm.declare_entry("Radial nodes", "47", Integer(2), "Grid nodes in r (thesis: 47).");
    prm.declare_entry("Vertical nodes", "47", Integer(2), "Grid nodes in z (thesis: 47).");
    prm.declare_entry("r min", "0", Double(0), "Grid r range [m]; r max <= r min: [R_i, R_o].");
    prm.declare_entry("r max", "0", Double(0), "See 'r min' [m].");
    prm.declare_entry("z min", "0", Double(), "Grid z range [m]; z max <= z min: [0, H].");
    prm.declare_entry("z max", "0", Double(), "See 'z min' [m].");
    prm.declare_entry("Line integral points per width",
                      number(d.line_points_per_width),
                      Double(0),
                      "Midpoint-rule points of the branch-vector line integral per kernel width.");
    prm.declare_entry("Include fixed particles",
                      "false",
                      Bool(),
                      "Average fixed (wall) particles as material too; default: they are the "
                      "boundary and their contacts are integrated from the contact point only.");
  }
  prm.leave_subsection();

  prm.enter_subsection("Material");
  {
    prm.declare_entry("Contact stiffness",
                      number(d.contact_stiffness),
                      Double(0),
                      "Normal contact stiffness k [N/m] for p* = p d / k.");
    prm.declare_entry("Surface tension",
                      number(d.surface_tension),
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
                      "Also write cg_fields.vtk (legacy VTK, readable by ParaView).");
  }
  prm.leave_subsection();
}



void CGRunParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Input");
  {
    const std::string f = prm.get("Format");
    format = f == "granflow" ? Format::granflow : f == "lammps" ? Format::lammps : Format::mercury;
    snapshot_files         = split_list(prm.get("Snapshot files"));
    particle_file          = prm.get("Particle file");
    contact_file           = prm.get("Contact file");
    import.contact_columns = split_list(prm.get("Contact columns"));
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
    kernel                = Kernel::type_from_string(prm.get("Kernel"));
    width                 = prm.get_double("Width");
    width_in_diameters    = prm.get("Width unit") == "diameters";
    cutoff_widths         = prm.get_double("Cutoff");
    n_r                   = prm.get_integer("Radial nodes");
    n_z                   = prm.get_integer("Vertical nodes");
    r_min                 = prm.get_double("r min");
    r_max                 = prm.get_double("r max");
    z_min                 = prm.get_double("z min");
    z_max                 = prm.get_double("z max");
    line_points_per_width = prm.get_double("Line integral points per width");
    include_fixed         = prm.get_bool("Include fixed particles");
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

  auto positive = [](const double v, const std::string &entry)
  {
    if (!(v > 0.0))
      throw InputError("Parameter '" + entry + "' = " + number(v) +
                       " is out of range: it must be "
                       "> 0.");
  };
  positive(width, "Coarse graining/Width");
  positive(cutoff_widths, "Coarse graining/Cutoff");
  positive(line_points_per_width, "Coarse graining/Line integral points per width");
  positive(contact_stiffness, "Material/Contact stiffness");
  if (end_time < start_time)
    throw InputError("Parameter 'Input/End time' = " + number(end_time) +
                     " is out of range: it must be >= 'Input/Start time' = " + number(start_time) +
                     ".");
  if (format != Format::granflow)
  {
    positive(import.geometry.wedge_angle, "Geometry/Wedge angle");
    positive(import.geometry.mean_diameter, "Geometry/Mean diameter");
    positive(import.geometry.particle_density, "Geometry/Particle density");
    positive(import.geometry.gravity, "Geometry/Gravity");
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
  s.wedge_angle                = g.wedge_angle * M_PI / 180.0;
  s.rotation_frequency         = g.rotation_frequency;
  s.line_points_per_width      = line_points_per_width;
  s.include_fixed_particles    = include_fixed;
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



CGRunResult run_coarse_graining(const CGRunParameters          &parameters,
                                const ParameterInput           &input,
                                const dealii::ParameterHandler &prm)
{
  CGRunResult                    result;
  std::unique_ptr<CoarseGrainer> cg;
  std::size_t                    in_window = 0;
  auto                           consume   = [&](const dem::Snapshot &s)
  {
    ++result.snapshots_read;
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
    if (in_window % 50 == 0)
      std::cout << "cg: " << in_window << " snapshots averaged (t = " << s.shear_time << " s)"
                << std::endl;
  };

  switch (parameters.format)
  {
    case CGRunParameters::Format::granflow:
    {
      const auto files = expand_file_patterns(parameters.snapshot_files);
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
                     " snapshots read lies in the time window [" + number(parameters.start_time) +
                     ", " + number(parameters.end_time) +
                     "] s ('Input/Start time', 'Input/End "
                     "time').");
  result.fields = cg->fields();

  RunDirectory dir(parameters.output_directory);
  dir.record_parameters(input, prm);
  dir.write("cg_fields.csv", cg_fields_csv(result.fields));
  if (parameters.write_vtk)
    dir.write("cg_fields.vtk", cg_fields_vtk(result.fields));

  const CGSettings s = parameters.settings(result.geometry);
  const auto      &g = result.geometry;
  nlohmann::json   j;
  j["snapshots_read"]     = result.snapshots_read;
  j["snapshots_averaged"] = result.fields.n_snapshots;
  j["time_begin_s"]       = result.fields.time_begin;
  j["time_end_s"]         = result.fields.time_end;
  j["total_mass_kg"]      = result.fields.total_mass;
  j["kernel"]             = s.kernel == Kernel::Type::gaussian ? "gaussian" : "lucy";
  j["width_m"]            = s.width;
  j["grid"]               = {{"r_min", s.grid.r_min},
                             {"r_max", s.grid.r_max},
                             {"z_min", s.grid.z_min},
                             {"z_max", s.grid.z_max},
                             {"n_r", s.grid.n_r},
                             {"n_z", s.grid.n_z}};
  j["geometry"]           = {{"type", g.type},
                             {"R_i", g.inner_radius},
                             {"R_s", g.split_radius},
                             {"R_o", g.outer_radius},
                             {"H", g.fill_height},
                             {"wedge_angle_deg", g.wedge_angle},
                             {"rotation_frequency", g.rotation_frequency},
                             {"gravity", g.gravity},
                             {"particle_density", g.particle_density},
                             {"mean_diameter", g.mean_diameter}};
  j["material"]           = {{"contact_stiffness", s.material.contact_stiffness},
                             {"surface_tension", s.material.surface_tension},
                             {"contact_angle_deg", parameters.contact_angle_deg}};
  dir.write("cg_summary.json", j.dump(2) + "\n");
  std::cout << "cg: averaged " << result.fields.n_snapshots << " of " << result.snapshots_read
            << " snapshots onto " << s.grid.n_r << " x " << s.grid.n_z << " nodes; wrote "
            << dir.file("cg_fields.csv") << std::endl;
  return result;
}
} // namespace granflow::calibration
