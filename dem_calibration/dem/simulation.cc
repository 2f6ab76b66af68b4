#include "dem_calibration/dem/simulation.h"

#include "dem_calibration/dem/lammps_export.h"

#include "core/atomic_file.h"
#include "core/build_info.h"
#include "core/input_error.h"
#include "core/parameter_entries.h"
#include "core/parameter_helpers.h"
#include "dem_calibration/dem/checkpoint_fields.h"
#include "dem_calibration/dem/contact_laws/law_table.h"

#include <deal.II/base/parameter_handler.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <unistd.h>

namespace granflow::dem
{
namespace
{
constexpr double degree = M_PI / 180.0;

using dealii::Patterns::Bool;
using dealii::Patterns::Double;
using dealii::Patterns::Integer;
using dealii::Patterns::Selection;

// Reads an entry into @p member as the number times @p factor (read when the entry is read, so
// an earlier entry of the list may be the factor).
auto times(double &member, const double &factor)
{
  return [&member, &factor](const std::string &text)
  { member = dealii::Utilities::string_to_double(text) * factor; };
}

// 'Wall lattice': the nearest-neighbour ring (false) or the dense one (true), in Selection order.
const std::vector<std::pair<std::string, bool>> wall_lattice_names{{"nearest", false},
                                                                   {"dense", true}};

/** Number-mean of d^3 for the uniform diameter distribution on [a, b]. */
double mean_cube(const double a, const double b)
{
  return b > a ? (std::pow(b, 4) - std::pow(a, 4)) / (4 * (b - a)) : a * a * a;
}
} // namespace



template <class Entries>
void entries(Entries &e, DemParameters &b);



void DemParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  declare_entries<DemParameters>(prm);
}



void DemParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  parse_entries(prm, *this);
  if (contact.linear_max_force == 0)
    contact.linear_max_force =
        M_PI * mean_diameter() * contact.surface_tension * std::cos(contact.contact_angle);
  // V_max = beta r_p^3 (Eq. 5.4) with the mean radius
  contact.max_bridge_volume = bridge_limit_factor * std::pow(0.5 * mean_diameter(), 3);
  check();
}



/**
 * The entries of `subsection DEM`, for declare_parameters and parse_parameters (core/
 * parameter_entries.h). The defaults are the texts of the thesis tables (Table 2.1), so
 * --print-parameters shows them as written there.
 */
template <class Entries>
void entries(Entries &e, DemParameters &b)
{
  e.enter("DEM");
  e("Output directory",
    b.output_directory,
    "output/dem",
    dealii::Patterns::Anything(),
    "Directory for summary.json, energy.csv, torque.csv, snapshots/, checkpoint/.");
  e("End time",
    b.end_time,
    "1.0",
    Double(0),
    "Duration of shearing after the preparation (s). Snapshot and CSV times "
    "'shear_time' count from the start of shear.");
  e("Threads",
    b.threads,
    "2",
    Integer(1, 64),
    "Threads for the force computation. Results are bitwise reproducible for a "
    "given seed and thread count.");
  e("Seed", b.seed, "1", Integer(0), "Seed of the random particle sizes and positions.");
  e("Time step",
    b.time_step,
    "0",
    Double(0),
    "Time step (s); 0 means 'Collision time fraction' times the smallest-pair "
    "collision time t_c. Values above 0.1 t_c are rejected (unstable).");
  e("Collision time fraction",
    b.collision_time_fraction,
    "0.02",
    Double(1e-6, 0.1),
    "dt / t_c when 'Time step' is 0 (t_c of the lightest pair, linear "
    "spring-dashpot).");
  e("Skin",
    b.skin,
    "2.2e-4",
    Double(0),
    "Verlet list skin (m): lists are rebuilt when a particle moved skin/2.");
  e.enter("Output");
  e("Energy interval",
    b.energy_interval,
    "0.01",
    Double(0),
    "Simulated time between rows of energy.csv and torque.csv (s).");
  e("Snapshot interval",
    b.snapshot_interval,
    "0.1",
    Double(0),
    "Simulated shear time between HDF5 snapshots (s); 0: none.");
  e("Checkpoint interval",
    b.checkpoint_interval,
    "0.5",
    Double(0),
    "Simulated time between checkpoints (s); 0: only at the end.");
  e("Text dump",
    b.text_dump,
    "false",
    dealii::Patterns::Bool(),
    "Also write each snapshot's particles as a LAMMPS-style text dump "
    "(snapshots/snapshot_NNNNNN.dump: id type x y z vx vy vz radius omegax "
    "omegay omegaz and the time-averaged velocity vxm vym vzm; type 1 free, 2 "
    "static wall, 3 moving, 4 counter-moving), which OVITO and LAMMPS tools read.");
  e("Progress interval",
    b.progress_interval,
    "2",
    Double(0),
    "Wall-clock time between progress lines (s).");
  e.leave();
  e.enter("Particles");
  e("Minimum diameter",
    b.min_diameter,
    std::to_string(2.2e-3 / 1.5),
    Double(0),
    "d_min (m) of the uniform diameter distribution. Default: d_min/d_max = 1/2 "
    "with number-mean diameter (d_min + d_max)/2 = 2.2 mm (Table 2.1).");
  e("Maximum diameter",
    b.max_diameter,
    std::to_string(2 * 2.2e-3 / 1.5),
    Double(0),
    "d_max (m) of the uniform diameter distribution.");
  e("Density", b.density, "2000", Double(0), "Particle density rho_p (kg/m^3).");
  e("Number of particles",
    b.n_particles,
    "0",
    Integer(0),
    "Free particles; 0: enough to fill the cell to the fill height at the "
    "solid fraction below.");
  e("Solid fraction",
    b.solid_fraction,
    "0.6",
    Double(0.05, 0.74),
    "Solid fraction used only to compute the number of particles from the fill "
    "height.");
  e.leave();
  e.enter("Contact");
  e("Normal stiffness", b.contact.normal_stiffness, "120", Double(0), "k (N/m), Table 2.1.");
  e("Normal damping", b.contact.normal_damping, "0.5e-3", Double(0), "gamma_o (kg/s), Table 2.1.");
  e("Tangential stiffness ratio",
    std::to_string(2.0 / 7.0),
    Double(0),
    "k_t / k of the tangential history spring.",
    times(b.contact.tangential_stiffness, b.contact.normal_stiffness));
  e("Tangential damping ratio",
    "0",
    Double(0),
    "gamma_t / gamma_o.",
    times(b.contact.tangential_damping, b.contact.normal_damping));
  e("Sliding friction",
    b.contact.sliding_friction,
    "0.01",
    Double(0),
    "mu_p: |f_t| <= mu_p times the repulsive normal force (Table 2.1).");
  e.leave();
  e.enter("Adhesion");
  e("Model",
    "none",
    Selection(selection_of(adhesion_model_names())),
    "Adhesion during shear: none (dry), willett (liquid bridges, Eqs. 5.1-5.3) or "
    "linear (irreversible linear adhesion, Eqs. 4.15-4.16).",
    [&b](const std::string &v)
    { b.contact.adhesion = parse_enum("DEM/Adhesion/Model", v, adhesion_model_names()); });
  e("Surface tension", b.contact.surface_tension, "0.02", Double(0), "sigma (N/m), willett.");
  e("Contact angle",
    "20",
    Double(0, 90),
    "theta (degrees), willett.",
    times(b.contact.contact_angle, degree));
  e("Bridge volume",
    b.contact.bridge_volume,
    "75e-12",
    Double(0),
    "V_b (m^3) of every bridge without liquid migration, willett (75 nl = "
    "Table 2.1).");
  e("Linear maximum force",
    b.contact.linear_max_force,
    "0",
    Double(0),
    "(f_a^max)_lin (N), linear; 0: pi d_p sigma cos(theta) (Eq. 4.12).");
  e("Linear adhesive stiffness",
    b.contact.linear_adhesive_stiffness,
    "1",
    Double(0),
    "k_c (N/m), linear; rupture at S_c = f_a^max / k_c (Eq. 4.16).");
  e.leave();
  e.enter("Liquid migration");
  e("Enabled",
    b.contact.liquid_migration,
    "false",
    Bool(),
    "Bridge volumes from particle films (Eqs. 5.4-5.6); needs Adhesion/Model = "
    "willett.");
  e("Initial film volume",
    b.initial_film_volume,
    "50e-12",
    Double(0),
    "V_f0 (m^3) per free particle (Sec. 5.2.4).");
  e("Bridge limit factor",
    b.bridge_limit_factor,
    "0.03",
    Double(0),
    "beta: V_max = beta r_p^3 with r_p the mean radius (Eq. 5.4).");
  e("Initial condition",
    b.initial_condition,
    "A",
    Selection("A|B"),
    "A: all liquid in films; B: all liquid in bridges of all pairs within "
    "rupture distance (Sec. 5.2.4).");
  e.leave();
  e.enter("Geometry");
  e("Type",
    b.geometry,
    "split bottom",
    Selection("split bottom|planar split bottom|periodic box"),
    "split bottom: ring cell wedge (Sec. 2.2.1); planar split bottom: the "
    "linear cell of Fig. 6.1 / Table 6.1, -L_x/2 < x < L_x/2 between rough "
    "side walls, periodic in y (length L_y), bottom split at x = 0, the halves "
    "x > 0 and x < 0 (bottom and side wall) moving at +v_y/2 and -v_y/2 in y; "
    "periodic box: box periodic in x and y, bottom half y >= L_y/2 moving in x.");
  e("Inner radius", b.inner_radius, "0.0147", Double(0), "R_i (m).");
  e("Split radius", b.split_radius, "0.085", Double(0), "R_s (m).");
  e("Outer radius", b.outer_radius, "0.110", Double(0), "R_o (m).");
  e("Fill height", b.fill_height, "0.040", Double(0), "H (m).");
  e("Wedge angle", b.wedge_angle, "30", Double(), "phi_w (degrees) in (0, 360]; 360: full cell.");
  e("Wall lattice",
    "nearest",
    dealii::Patterns::Selection(selection_of(wall_lattice_names)),
    "Split bottom: how many wall particles a ring of radius r (bottom rows, "
    "cylinder layers) gets in the wedge phi_w: 'nearest' = round(phi_w r / s), "
    "so the mean spacing is s = 1.4 d_min in every wedge and in the full ring "
    "(the wedge is a faithful sector of the ring); 'dense' = ceil(phi_w r / s), "
    "the rule before: spacing <= s, so narrow wedges got denser, smoother walls "
    "near the axis (docs/dem.md, Validation in shear).",
    [&b](const std::string &v)
    { b.dense_wall_lattice = parse_enum("DEM/Geometry/Wall lattice", v, wall_lattice_names); });
  e("Rotation frequency",
    b.rotation_frequency,
    "0.01",
    Double(0),
    "f (rev/s) of the outer wall and the outer bottom r > R_s.");
  e("Gravity", b.gravity, "9.81", Double(0), "g (m/s^2), along -z.");
  e("Box length x",
    b.box_x,
    "0.02",
    Double(0),
    "L_x (m), periodic box; planar split bottom: the width between the side "
    "walls (Table 6.1: 30 d).");
  e("Box length y",
    b.box_y,
    "0.02",
    Double(0),
    "L_y (m), periodic length; planar split bottom: Table 6.1: 8 d.");
  e("Split velocity",
    b.split_velocity,
    "0.005339663",
    Double(0),
    "v_y (m/s), planar split bottom: relative speed of the two halves, which "
    "move at +-v_y/2 (Table 6.1: 0.036 sqrt(d g)).");
  e("Box wall velocity",
    b.box_wall_velocity,
    "0.01",
    Double(),
    "Velocity (m/s) in x of the moving bottom half, periodic box.");
  e.leave();
  e.enter("Preparation");
  e("Relaxation energy ratio",
    b.relaxation_ratio,
    "1e-3",
    Double(0),
    "Shearing starts when (kinetic + rotational) / gravitational energy is "
    "below this (Sec. 5.2.4).");
  e("Minimum time",
    b.min_preparation_time,
    "0.1",
    Double(0),
    "Shortest preparation (pouring) time (s).");
  e("Maximum time",
    b.max_preparation_time,
    "5",
    Double(0),
    "Longest preparation time (s); the run fails if not relaxed by then.");
  e.leave();
  e.leave();
}



void DemParameters::check() const
{
  if (!(min_diameter > 0))
    throw_out_of_range("DEM/Particles/Minimum diameter", min_diameter, "must be > 0");
  if (min_diameter > max_diameter)
    throw_out_of_range("DEM/Particles/Minimum diameter",
                       min_diameter,
                       "must not exceed Particles/Maximum diameter = " +
                           std::to_string(max_diameter));
  if (!(wedge_angle > 0 && wedge_angle <= 360))
    throw_out_of_range("DEM/Geometry/Wedge angle", wedge_angle, "must be in (0, 360] degrees");
  if (contact.liquid_migration && contact.adhesion != AdhesionModel::willett)
    throw InputError("parameter 'DEM/Liquid migration/Enabled' = true needs "
                     "'DEM/Adhesion/Model' = willett");
  if (contact.adhesion == AdhesionModel::linear && !(contact.linear_adhesive_stiffness > 0))
    throw_out_of_range("DEM/Adhesion/Linear adhesive stiffness",
                       contact.linear_adhesive_stiffness,
                       "must be > 0 for the linear model");
  if (geometry == "split bottom")
  {
    if (!(inner_radius > 0))
      throw_out_of_range("DEM/Geometry/Inner radius", inner_radius, "must be > 0");
    if (!(outer_radius > inner_radius))
      throw_out_of_range("DEM/Geometry/Outer radius",
                         outer_radius,
                         "must exceed Geometry/Inner radius = " + std::to_string(inner_radius));
    if (!(split_radius > inner_radius && split_radius < outer_radius))
      throw_out_of_range(
          "DEM/Geometry/Split radius",
          split_radius,
          "must lie between Geometry/Inner radius = " + std::to_string(inner_radius) +
              " and Geometry/Outer radius = " + std::to_string(outer_radius));
    // the fixed particles of the inner and the outer wall must not overlap each other
    if (outer_radius - inner_radius < 4 * max_diameter)
      throw_out_of_range("DEM/Geometry/Outer radius",
                         outer_radius,
                         "must exceed Inner radius + 4 d_max (the walls would overlap)");
    if (wedge_angle < 360)
    {
      const double reach = 2 * max_diameter + skin + contact.max_interaction_gap();
      const double arc   = wedge_angle * degree * inner_radius;
      if (arc < reach)
        throw_out_of_range("DEM/Geometry/Wedge angle",
                           wedge_angle,
                           "too narrow: the arc at the inner radius must exceed " +
                               std::to_string(reach) +
                               " m (two particle diameters + interaction gap)");
    }
  }
  else if (geometry == "planar split bottom")
  {
    const double reach = 2 * max_diameter + skin + contact.max_interaction_gap();
    if (box_y < 2 * reach)
      throw_out_of_range("DEM/Geometry/Box length y",
                         box_y,
                         "the periodic length must exceed " + std::to_string(2 * reach) + " m");
    if (box_x < 4 * max_diameter)
      throw_out_of_range("DEM/Geometry/Box length x",
                         box_x,
                         "the width must exceed 4 d_max = " + std::to_string(4 * max_diameter) +
                             " m");
  }
  else
  {
    const double reach = 2 * max_diameter + skin + contact.max_interaction_gap();
    if (box_x < 2 * reach || box_y < 2 * reach)
      throw_out_of_range("DEM/Geometry/Box length x",
                         std::min(box_x, box_y),
                         "box lengths must exceed " + std::to_string(2 * reach) + " m");
  }
  if (!(fill_height > 2 * max_diameter))
    throw_out_of_range("DEM/Geometry/Fill height", fill_height, "must exceed 2 d_max");
  if (max_preparation_time < min_preparation_time)
    throw_out_of_range("DEM/Preparation/Maximum time",
                       max_preparation_time,
                       "must not be below Preparation/Minimum time");
}



CellGeometry DemParameters::cell_geometry() const
{
  CellGeometry g;
  g.type             = geometry;
  g.fill_height      = fill_height;
  g.gravity          = gravity;
  g.particle_density = density;
  g.mean_diameter    = mean_diameter();
  if (geometry == "split bottom")
  {
    g.inner_radius       = inner_radius;
    g.split_radius       = split_radius;
    g.outer_radius       = outer_radius;
    g.wedge_angle        = wedge_angle;
    g.rotation_frequency = rotation_frequency;
  }
  else
  {
    g.inner_radius = g.split_radius = g.outer_radius = 0;
    g.wedge_angle = g.rotation_frequency = 0;
    g.box_x                              = box_x;
    g.box_y                              = box_y;
    if (geometry == "planar split bottom")
      g.split_velocity = split_velocity;
  }
  return g;
}



void build_system(Engine &e, const DemParameters &p)
{
  p.check();
  std::mt19937_64                        rng(p.seed);
  std::uniform_real_distribution<double> unit(0, 1);
  const double                           rmin = 0.5 * p.min_diameter, rmax = 0.5 * p.max_diameter;
  auto random_radius = [&] { return rmin + (rmax - rmin) * unit(rng); };

  e.contact                  = p.contact;
  e.contact.adhesion         = AdhesionModel::none; // dry preparation (Sec. 5.2.4)
  e.contact.liquid_migration = false;
  e.density                  = p.density;
  e.gravity                  = {0, 0, -p.gravity};
  e.skin                     = p.skin;

  // Wall lattice spacing: small enough that no free particle passes between wall particles.
  const double s           = 1.4 * p.min_diameter;
  const double row         = s * std::sqrt(3.0) / 2;
  const double spacing     = 1.02 * p.max_diameter; // loose lattice of the free particles
  const double mean_volume = M_PI / 6 * mean_cube(p.min_diameter, p.max_diameter);

  if (p.geometry == "split bottom")
  {
    const double phi = p.wedge_angle * degree;
    if (p.wedge_angle < 360)
    {
      e.periodicity.kind  = Periodicity::Kind::wedge;
      e.periodicity.angle = phi;
    }
    else
      e.periodicity.kind = Periodicity::Kind::none;
    e.periodicity.setup();
    e.average_frame                = Engine::AverageFrame::cylindrical;
    e.wall_motion.angular_velocity = 2 * M_PI * p.rotation_frequency;
    const double Ri = p.inner_radius, Rs = p.split_radius, Ro = p.outer_radius;

    const double      volume = 0.5 * phi * (Ro * Ro - Ri * Ri) * p.fill_height;
    const std::size_t n =
        p.n_particles > 0 ? p.n_particles : std::size_t(p.solid_fraction * volume / mean_volume);
    // loose ring lattice for the free particles, filled from the bottom
    std::vector<V3> sites;
    double          z = rmax * 1.01;
    while (sites.size() < n)
    {
      for (double r = Ri + 1.01 * rmax; r <= Ro - 1.01 * rmax && sites.size() < n; r += spacing)
      {
        const int    m     = std::max(1, int(std::floor(phi * r / (spacing * 1.01))));
        const double shift = unit(rng);
        for (int j = 0; j < m && sites.size() < n; ++j)
        {
          const double a = (j + 0.5 + 0.1 * (shift - 0.5)) * phi / m;
          sites.push_back({r * std::cos(a), r * std::sin(a), z});
        }
        if (phi * r < spacing * 1.01 && p.wedge_angle < 360)
          break;
      }
      z += spacing;
    }
    // The nearly elastic beads (e ~ 0.97) splash while pouring and some rise well above their
    // starting height, so the cylinder walls reach twice the top of the loose lattice: a wall
    // only 3 d_max above it let a few beads escape over the rim.
    const double top = 2 * z + 3 * p.max_diameter;

    // rough walls: bottom (tops at z = 0), inner cylinder (surface at R_i), outer (at R_o)
    // the bottom reaches under both cylinder walls, so the corners have no gaps
    // wall particles on a ring of radius R in the wedge (Wall lattice)
    auto ring_count = [&](const double R)
    {
      const double arcs = phi * R / s;
      return std::max(1, int(p.dense_wall_lattice ? std::ceil(arcs) : std::lround(arcs)));
    };
    for (double r = Ri - rmax + 0.5 * row; r < Ro + rmax; r += row)
    {
      const int    m     = ring_count(r);
      const double shift = unit(rng);
      for (int j = 0; j < m; ++j)
      {
        const double a  = (j + shift) * phi / m;
        const double rw = random_radius();
        e.add_particle({r * std::cos(a), r * std::sin(a), -rw},
                       rw,
                       particle_flags::fixed | (r > Rs ? particle_flags::rotating : 0));
      }
    }
    for (const bool outer : {false, true})
    {
      const double R = outer ? Ro : Ri;
      const int    m = ring_count(R);
      int          l = 0;
      for (double zw = 0.5 * row; zw < top; zw += row, ++l)
        for (int j = 0; j < m; ++j)
        {
          const double a  = (j + 0.5 * (l % 2)) * phi / m;
          const double rw = random_radius();
          const double rc = outer ? R + rw : R - rw;
          e.add_particle({rc * std::cos(a), rc * std::sin(a), zw},
                         rw,
                         particle_flags::fixed | (outer ? particle_flags::rotating : 0));
        }
    }
    std::uniform_real_distribution<double> jitter(-0.01, 0.01);
    for (const V3 &x : sites)
      e.add_particle(x, random_radius(), 0, {jitter(rng), jitter(rng), 0});
  }
  else if (p.geometry == "planar split bottom")
  {
    // Fig. 6.1: two 'L' shapes (bottom half + side wall) sliding past each other in y.
    e.periodicity.kind     = Periodicity::Kind::box;
    e.periodicity.length   = {{0, p.box_y, 0}};
    e.periodicity.periodic = {{false, true, false}};
    e.periodicity.setup();
    e.wall_motion.velocity         = {0, 0.5 * p.split_velocity, 0};
    e.wall_motion.counter_velocity = {0, -0.5 * p.split_velocity, 0};
    const double half              = 0.5 * p.box_x;
    auto         half_flag         = [](const double x)
    {
      return std::uint8_t(particle_flags::fixed |
                          (x > 0 ? particle_flags::rotating : particle_flags::counter_moving));
    };
    const double      volume = p.box_x * p.box_y * p.fill_height;
    const std::size_t n =
        p.n_particles > 0 ? p.n_particles : std::size_t(p.solid_fraction * volume / mean_volume);
    // loose lattice of the free particles between the side walls, filled from the bottom
    const int    mx = std::max(1, int(std::floor((p.box_x - 2.02 * rmax) / spacing)) + 1);
    const int    my = std::max(1, int(p.box_y / spacing));
    const double dx = mx > 1 ? (p.box_x - 2.02 * rmax) / (mx - 1) : 0;
    std::uniform_real_distribution<double> jitter(-0.01, 0.01);
    std::vector<V3>                        sites;
    double                                 z = rmax * 1.01;
    for (; sites.size() < n; z += spacing)
      for (int j = 0; j < my && sites.size() < n; ++j)
        for (int i = 0; i < mx && sites.size() < n; ++i)
          sites.push_back({-half + 1.01 * rmax + i * dx, (j + 0.5) * p.box_y / my, z});
    // as for the ring: the side walls reach twice the loose lattice, so no splashing bead escapes
    const double top = 2 * z + 3 * p.max_diameter;
    // rough bottom: columns along x (spacing 'row', symmetric about the split, none at x = 0),
    // each with ny particles spaced L_y/ny (periodic), alternate columns shifted by half
    const int ny = std::max(1, int(std::round(p.box_y / s)));
    const int kx = int(std::ceil((half + rmax) / row));
    for (int k = -kx; k < kx; ++k)
    {
      const double x = (k + 0.5) * row;
      for (int j = 0; j < ny; ++j)
      {
        const double y  = (j + 0.5 * ((k + kx) % 2) + 0.25) * p.box_y / ny;
        const double rw = random_radius();
        e.add_particle({x, y, -rw}, rw, half_flag(x));
      }
    }
    // rough side walls (surfaces at x = -+L_x/2), hexagonal in y-z
    for (const double side : {-1.0, 1.0})
    {
      int l = 0;
      for (double zw = 0.5 * row; zw < top; zw += row, ++l)
        for (int j = 0; j < ny; ++j)
        {
          const double rw = random_radius();
          const double y  = (j + 0.5 * (l % 2) + 0.25) * p.box_y / ny;
          e.add_particle({side * (half + rw), y, zw}, rw, half_flag(side));
        }
    }
    for (const V3 &x : sites)
      e.add_particle(x, random_radius(), 0, {jitter(rng), jitter(rng), 0});
  }
  else
  {
    e.periodicity.kind     = Periodicity::Kind::box;
    e.periodicity.length   = {{p.box_x, p.box_y, 0}};
    e.periodicity.periodic = {{true, true, false}};
    e.periodicity.setup();
    e.wall_motion.velocity   = {p.box_wall_velocity, 0, 0};
    const double      volume = p.box_x * p.box_y * p.fill_height;
    const std::size_t n =
        p.n_particles > 0 ? p.n_particles : std::size_t(p.solid_fraction * volume / mean_volume);
    const int nx = std::max(1, int(std::round(p.box_x / s)));
    const int ny = 2 * std::max(1, int(std::round(p.box_y / row / 2)));
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
      {
        const double x  = (i + 0.5 * (j % 2) + 0.25) * p.box_x / nx;
        const double y  = (j + 0.5) * p.box_y / ny;
        const double rw = random_radius();
        e.add_particle({x, y, -rw},
                       rw,
                       particle_flags::fixed | (y >= 0.5 * p.box_y ? particle_flags::rotating : 0));
      }
    const int                              mx = std::max(1, int(p.box_x / spacing));
    const int                              my = std::max(1, int(p.box_y / spacing));
    std::uniform_real_distribution<double> jitter(-0.01, 0.01);
    std::size_t                            placed = 0;
    for (int k = 0; placed < n; ++k)
      for (int j = 0; j < my && placed < n; ++j)
        for (int i = 0; i < mx && placed < n; ++i, ++placed)
          e.add_particle(
              {(i + 0.5) * p.box_x / mx, (j + 0.5) * p.box_y / my, rmax * 1.01 + k * spacing},
              random_radius(),
              0,
              {jitter(rng), jitter(rng), 0});
  }
}



double choose_time_step(const Engine &engine, const DemParameters &p)
{
  const double tc = engine.smallest_collision_time();
  if (p.time_step > 0)
  {
    if (p.time_step > 0.1 * tc)
    {
      std::ostringstream msg;
      msg << "parameter 'DEM/Time step' = " << p.time_step
          << " s is too large for a stable integration: it must not exceed 0.1 t_c = " << 0.1 * tc
          << " s (t_c = " << tc << " s, smallest-pair collision time)";
      throw InputError(msg.str());
    }
    return p.time_step;
  }
  return p.collision_time_fraction * tc;
}



// ---------------------------------------------------------------------------------------------

namespace
{
std::string get_string(std::istream &in)
{
  std::uint64_t n = 0;
  in.read(reinterpret_cast<char *>(&n), sizeof n);
  if (!in || n > (1ull << 34))
    throw InputError("checkpoint is truncated or corrupt");
  std::string s(n, '\0');
  in.read(s.data(), n);
  return s;
}
template <typename T>
void get_value(std::istream &in, T &v)
{
  in.read(reinterpret_cast<char *>(&v), sizeof v);
  if (!in)
    throw InputError("checkpoint is truncated or corrupt");
}
std::uint64_t steps_of(const double interval, const double dt)
{
  return interval > 0 ? std::max<std::uint64_t>(1, std::llround(interval / dt)) : 0;
}
std::string format_duration(double s)
{
  char       buffer[64];
  const long t = long(s + 0.5);
  if (t >= 3600)
    std::snprintf(buffer, sizeof buffer, "%ldh%02ldm", t / 3600, t / 60 % 60);
  else
    std::snprintf(buffer, sizeof buffer, "%ldm%02lds", t / 60, t % 60);
  return buffer;
}
} // namespace



namespace
{
const char *energy_csv_header =
    "# granflow dem energies of the simulated cell (the wedge for a wedge), one row per Energy "
    "interval\n"
    "# units: t, shear_time [s]; kinetic, rotational, elastic, gravitational [J]; n_contacts, "
    "n_bridges [-]; liquid_films, liquid_bridges [m^3]; phase: preparation | shear\n"
    "t,kinetic,rotational,elastic,gravitational,n_contacts,n_bridges,liquid_films,"
    "liquid_bridges,shear_time,phase\n";
const char *torque_csv_header =
    "# granflow dem torque about z on the wall particles (sum of (x f)_z + t_z), one row per "
    "Energy interval; *_full_cell: x 360/phi_w\n"
    "# units: t, shear_time [s]; torque_* [N m]\n"
    "t,torque_rotating,torque_static,torque_rotating_full_cell,torque_static_full_cell,"
    "shear_time\n";

/** Bytes per particle (free or wall) of a run: the engine's arrays, neighbour pairs with their
 * history, thread buffers and a snapshot's particle and contact arrays (measured: 6.4 kB per
 * particle resident for a 34,686-particle ring on one thread, libraries included). */
constexpr double bytes_per_particle = 3000;

/** Particles (free + wall) the set-up of @p p will make, without making them. */
double estimated_particles(const DemParameters &p)
{
  const double mean_volume = M_PI / 6 * mean_cube(p.min_diameter, p.max_diameter);
  const double s = 1.4 * p.min_diameter, row = s * std::sqrt(3.0) / 2,
               loose = 1.02 * p.max_diameter;
  double area = 0, rim = 0; // bottom area and wall length (m^2, m)
  if (p.geometry == "split bottom")
  {
    const double phi = p.wedge_angle * degree;
    area = 0.5 * phi * (p.outer_radius * p.outer_radius - p.inner_radius * p.inner_radius);
    rim  = phi * (p.inner_radius + p.outer_radius);
  }
  else
  {
    area = p.box_x * p.box_y;
    rim  = 2 * p.box_y;
  }
  const double n_free = p.n_particles > 0 ? double(p.n_particles)
                                          : p.solid_fraction * area * p.fill_height / mean_volume;
  const double top    = 2 * (n_free * loose * loose * loose / std::max(area, 1e-300)) +
                     3 * p.max_diameter; // walls reach twice the loose lattice
  return n_free + area / (s * row) + rim * top / (s * row);
}



/** Memory the system may still take (bytes): MemAvailable of /proc/meminfo, or physical RAM. */
double available_memory()
{
  std::ifstream in("/proc/meminfo");
  std::string   key;
  double        kb = 0;
  while (in >> key >> kb)
  {
    if (key == "MemAvailable:")
      return kb * 1024;
    in.ignore(256, '\n');
  }
  return double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
}
} // namespace



DemRun::DemRun(const DemParameters &parameters,
               const std::string   &restart_directory,
               const std::string   &start_from)
    : p(parameters)
    , system(std::make_unique<Engine>(parameters.threads))
    , directory(restart_directory.empty() ? parameters.output_directory : restart_directory)
{
  p.check();
  if (!restart_directory.empty() && !start_from.empty())
    throw InputError("--restart and --start-from exclude each other: --restart continues a run "
                     "in its own directory, --start-from starts a new one from its state");
  std::filesystem::create_directories(directory + "/snapshots");
  std::filesystem::create_directories(directory + "/checkpoint");
  if (!start_from.empty())
  {
    start_from_run(start_from);
    return;
  }
  if (!restart_directory.empty())
  {
    const std::string path = directory + "/checkpoint/checkpoint.bin";
    if (!std::filesystem::exists(path))
      throw InputError("--restart " + restart_directory + ": no checkpoint " + path);
    read_checkpoint(path);
    return;
  }
  {
    const double n = estimated_particles(p), need = n * bytes_per_particle,
                 have = available_memory();
    if (need > have)
    {
      std::ostringstream msg;
      msg << "the run would need about " << need / 1e9 << " GB for about " << n
          << " particles (free and wall; 'DEM/Particles/Number of particles' = " << p.n_particles
          << ", 0: from the fill height), but " << have / 1e9
          << " GB are available: give fewer particles or a smaller cell";
      throw InputError(msg.str());
    }
  }
  build_system(*system, p);
  system->set_time_step(choose_time_step(*system, p));
  // The cell grid covers the cell (walls included) with a margin; particles that leave it
  // have escaped and are frozen (counted in summary.json as lost_particles).
  {
    Engine &e = *system;
    V3      lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (const V3 &x : e.position)
    {
      lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
      hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
    }
    const double margin = 3 * p.max_diameter;
    e.grid_low          = lo - V3{margin, margin, margin};
    e.grid_high         = hi + V3{margin, margin, margin};
    e.fixed_grid        = true;
  }
  energy_csv = energy_csv_header;
  torque_csv = torque_csv_header;
}



void DemRun::start_from_run(const std::string &other)
{
  if (std::filesystem::exists(other) &&
      std::filesystem::equivalent(std::filesystem::path(other), std::filesystem::path(directory)))
    throw InputError("--start-from " + other +
                     " is the output directory of this run; give "
                     "another 'DEM/Output directory' (or use --restart to continue that run)");
  const std::string path = other + "/checkpoint/checkpoint.bin";
  if (!std::filesystem::exists(path))
    throw InputError("--start-from " + other + ": no checkpoint " + path);
  read_checkpoint(path);
  if (phase == 0)
    throw InputError("--start-from " + other +
                     ": that run has not finished its preparation "
                     "(its checkpoint is from the pouring phase)");
  Engine &e = *system;
  if (p.geometry == "split bottom")
  {
    const double old_angle =
        e.periodicity.kind == Periodicity::Kind::wedge ? e.periodicity.angle / degree : 360.0;
    const double ratio  = p.wedge_angle / old_angle;
    const long   copies = std::lround(ratio);
    if (copies < 1 || std::abs(ratio - copies) > 1e-9 * ratio)
      throw InputError("parameter 'DEM/Geometry/Wedge angle' = " + std::to_string(p.wedge_angle) +
                       " deg must be a whole multiple of the wedge of the run in " + other + " (" +
                       std::to_string(old_angle) + " deg) to start from its state");
    if (copies > 1)
    {
      e.replicate_wedge(static_cast<unsigned int>(copies));
      liquid_at_start *= copies;
      lost_particles *= copies;
    }
  }
  // a new run: its own files, shear time counted on from the other run's start of shear
  phase          = 1;
  snapshot_count = 0;
  energy_csv     = energy_csv_header;
  torque_csv     = torque_csv_header;
  e.reset_velocity_average();
  write_snapshot();
}



std::string DemRun::export_lammps(const std::string &lammps_directory, const bool show_progress)
{
  if (phase == 0)
  {
    advance(show_progress, true);
    write_checkpoint();
  }
  Engine copy(1);
  {
    std::ostringstream out(std::ios::binary);
    system->save(out);
    std::istringstream in(out.str(), std::ios::binary);
    copy.load(in);
  }
  if (copy.periodicity.kind == Periodicity::Kind::wedge)
  {
    const double ratio  = 2 * M_PI / copy.periodicity.angle;
    const long   copies = std::lround(ratio);
    if (std::abs(ratio - copies) > 1e-9 * ratio)
      throw InputError("--export-lammps: LAMMPS has no periodic wedge, and a wedge of " +
                       std::to_string(p.wedge_angle) +
                       " deg does not tile the full ring (360 / angle must be whole)");
    copy.replicate_wedge(static_cast<unsigned int>(copies));
  }
  LammpsExportSettings settings;
  settings.geometry             = p.cell_geometry();
  settings.geometry.wedge_angle = 360;
  const double shear_time       = (copy.steps() - shear_start_step) * copy.dt();
  settings.shear_time           = shear_time;
  settings.run_time             = std::max(0.0, p.end_time - shear_time);
  settings.dump_interval        = p.snapshot_interval;
  settings.torque_interval      = p.energy_interval;
  settings.source               = directory;
  return write_lammps_export(copy, settings, lammps_directory);
}



void DemRun::start_shear()
{
  Engine &e        = *system;
  phase            = 1;
  shear_start_step = e.steps();
  e.contact        = p.contact; // adhesion and liquid from now on (Sec. 5.2.4)
  e.walls_moving   = true;
  e.wall_time      = 0;
  e.build_lists(); // the interaction range may have grown
  if (p.contact.liquid_migration)
  {
    const double total = p.initial_film_volume * e.n_free();
    if (p.initial_condition == "A")
      e.set_films(p.initial_film_volume);
    else
      e.set_bridges(total);
  }
  const auto l    = e.liquid();
  liquid_at_start = l.first + l.second;
  write_snapshot();
}



void DemRun::record_energy()
{
  Engine &e = *system;
  // above the cell is fine (a particle bouncing up while pouring falls back)
  for (const std::size_t i : e.freeze_outside(e.grid_low, V3{e.grid_high.x, e.grid_high.y, 1e300}))
  {
    ++lost_particles;
    const V3 &x = e.position[i];
    std::fprintf(stderr,
                 "\ndem: warning: particle %lld left the cell at t = %g s (x, y, z = %g, %g, %g m) "
                 "and is frozen there\n",
                 (long long)e.id[i],
                 e.time(),
                 x.x,
                 x.y,
                 x.z);
  }
  const EnergyReport r  = e.energy();
  const double       t  = e.time();
  const double       ts = phase == 0 ? 0.0 : (e.steps() - shear_start_step) * e.dt();
  char               line[512];
  std::snprintf(line,
                sizeof line,
                "%.10g,%.10g,%.10g,%.10g,%.10g,%llu,%llu,%.10g,%.10g,%.10g,%s\n",
                t,
                r.kinetic,
                r.rotational,
                r.elastic,
                r.gravitational,
                (unsigned long long)r.contacts,
                (unsigned long long)r.bridges,
                r.liquid_films,
                r.liquid_bridges,
                ts,
                phase == 0 ? "preparation" : "shear");
  energy_csv += line;
  const auto   tq    = e.wall_torques();
  const double scale = p.geometry == "split bottom" ? 360.0 / p.wedge_angle : 1.0;
  std::snprintf(line,
                sizeof line,
                "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n",
                t,
                tq.first,
                tq.second,
                tq.first * scale,
                tq.second * scale,
                ts);
  torque_csv += line;
  if (phase == 0)
  {
    preparation_ratio = (r.kinetic + r.rotational) / std::max(r.gravitational, 1e-300);
    if (t >= p.min_preparation_time && preparation_ratio < p.relaxation_ratio)
      start_shear();
    else if (t > p.max_preparation_time)
    {
      std::ostringstream msg;
      msg << "the packing did not relax within DEM/Preparation/Maximum time = "
          << p.max_preparation_time << " s: E_kin/E_grav = " << preparation_ratio << " > "
          << p.relaxation_ratio << "; raise the maximum time or the ratio";
      throw ComputationError(msg.str());
    }
  }
}



void DemRun::write_snapshot()
{
  Engine  &e = *system;
  Snapshot s;
  s.time       = e.time();
  s.shear_time = (e.steps() - shear_start_step) * e.dt();
  s.step       = e.steps();
  s.geometry   = p.cell_geometry();
  e.fill_snapshot(s);
  e.reset_velocity_average();
  char name[64];
  std::snprintf(name, sizeof name, "snapshot_%06llu", (unsigned long long)snapshot_count++);
  write_snapshot_hdf5(directory + "/snapshots/" + name + ".h5", s);
  write_snapshot_xdmf(directory + "/snapshots/" + name + ".xmf", std::string(name) + ".h5", s);
  if (p.text_dump)
    write_snapshot_text_dump(directory + "/snapshots/" + name + ".dump", s);
}



void DemRun::write_checkpoint()
{
  CheckpointWriter fields;
  fields.add("run/phase", std::int64_t(phase));
  fields.add("run/shear_start_step", shear_start_step);
  fields.add("run/snapshot_count", snapshot_count);
  fields.add("run/liquid_at_start", liquid_at_start);
  fields.add("run/preparation_ratio", preparation_ratio);
  fields.add("run/lost_particles", lost_particles);
  fields.add_text("run/energy_csv", energy_csv);
  fields.add_text("run/torque_csv", torque_csv);
  system->save(fields);
  std::ostringstream out(std::ios::binary);
  fields.write(out);
  write_file_atomically(directory + "/checkpoint/checkpoint.bin", out.str());
  write_snapshot_series_xdmf(directory + "/snapshots");
  write_file_atomically(directory + "/energy.csv", energy_csv);
  write_file_atomically(directory + "/torque.csv", torque_csv);
}



void DemRun::read_checkpoint(const std::string &path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError("cannot open the DEM checkpoint " + path);
  std::uint64_t start = 0;
  get_value(in, start);
  if (start == checkpoint::magic)
  {
    // version 4 on: the run's and the engine's fields in one file of named fields
    std::uint32_t version = 0;
    get_value(in, version);
    if (version != checkpoint::version)
      throw InputError("DEM checkpoint " + path + " has format version " + std::to_string(version) +
                       ", which this granflow does not read " +
                       "(supported versions: " + checkpoint::supported_versions + ")");
    CheckpointReader fields(in, path);
    phase             = int(fields.get<std::int64_t>("run/phase"));
    shear_start_step  = fields.get<std::uint64_t>("run/shear_start_step");
    snapshot_count    = fields.get<std::uint64_t>("run/snapshot_count");
    liquid_at_start   = fields.get<double>("run/liquid_at_start");
    preparation_ratio = fields.get<double>("run/preparation_ratio");
    lost_particles    = fields.get<std::uint64_t>("run/lost_particles");
    energy_csv        = fields.get_text("run/energy_csv");
    torque_csv        = fields.get_text("run/torque_csv");
    system->load(fields);
    fields.finish();
    return;
  }
  // versions 2 and 3: the run's values in a fixed order, then the engine's state
  in.seekg(0);
  if (get_string(in) != "granflow-dem-run-1")
    throw InputError(path + " is not a granflow DEM checkpoint");
  get_value(in, phase);
  get_value(in, shear_start_step);
  get_value(in, snapshot_count);
  get_value(in, liquid_at_start);
  get_value(in, preparation_ratio);
  get_value(in, lost_particles);
  energy_csv = get_string(in);
  torque_csv = get_string(in);
  system->load(in, path);
}



void DemRun::advance(const bool show_progress, const bool stop_at_shear)
{
  Engine             &e                = *system;
  const double        dt               = e.dt();
  const std::uint64_t energy_every     = steps_of(p.energy_interval, dt);
  const std::uint64_t snapshot_every   = steps_of(p.snapshot_interval, dt);
  const std::uint64_t checkpoint_every = steps_of(p.checkpoint_interval, dt);
  const std::uint64_t end_steps        = std::llround(p.end_time / dt);
  if (energy_every == 0)
    throw InputError("parameter 'DEM/Output/Energy interval' must be > 0");

  const auto          start      = std::chrono::steady_clock::now();
  auto                last       = start;
  const std::uint64_t first_step = e.steps();
  if (first_step == 0 && phase == 0)
    record_energy();
  while (phase != 2 && !(stop_at_shear && phase == 1))
  {
    const std::uint64_t s    = e.steps();
    std::uint64_t       next = (s / energy_every + 1) * energy_every;
    if (checkpoint_every > 0)
      next = std::min(next, (s / checkpoint_every + 1) * checkpoint_every);
    if (phase == 1)
    {
      const std::uint64_t into = s - shear_start_step;
      if (snapshot_every > 0)
        next = std::min(next, shear_start_step + (into / snapshot_every + 1) * snapshot_every);
      next = std::min(next, shear_start_step + std::max(end_steps, into + 1));
    }
    next = std::min(next, s + 500);
    e.run(next - s);
    const std::uint64_t now = e.steps();
    if (now % energy_every == 0)
      record_energy();
    if (phase == 1)
    {
      const std::uint64_t into = now - shear_start_step;
      if (snapshot_every > 0 && into % snapshot_every == 0 && into > 0)
        write_snapshot();
      if (into >= end_steps)
      {
        // the intervals are rounded to whole steps, so End time need not fall on a snapshot
        // step (0.1 s at dt = 7.4 us is 13,558 steps, 5 s is 677,886, the last snapshot came
        // at 4.9 s): keep the final state unless a snapshot was written less than half an
        // interval ago (a near duplicate would weigh double in time averages)
        if (snapshot_every > 0 && 2 * (into % snapshot_every) >= snapshot_every)
          write_snapshot();
        phase = 2;
      }
    }
    if (checkpoint_every > 0 && now % checkpoint_every == 0 && phase != 2)
      write_checkpoint();

    const auto   clock   = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(clock - start).count();
    if (show_progress &&
        (std::chrono::duration<double>(clock - last).count() >= p.progress_interval || phase == 2))
    {
      last               = clock;
      const double rate  = (now - first_step) / std::max(elapsed, 1e-9);
      const double shear = phase == 0 ? 0.0 : (now - shear_start_step) * dt;
      std::string  eta   = phase == 0 ? "preparing"
                                      : format_duration((shear_start_step + end_steps -
                                                      std::min(now, shear_start_step + end_steps)) /
                                                     std::max(rate, 1e-9));
      std::fprintf(stderr,
                   "\rdem: t = %.4f s, %s %.4f / %.4f s | %.0f steps/s | %.3g particle-steps/s "
                   "| ETA %s   ",
                   e.time(),
                   phase == 0 ? "preparation, E_kin/E_grav" : "shear",
                   phase == 0 ? preparation_ratio : shear,
                   p.end_time,
                   rate,
                   rate * e.size(),
                   eta.c_str());
      std::fflush(stderr);
    }
  }
  if (show_progress)
    std::fprintf(stderr, "\n");
}



std::string DemRun::run(const bool show_progress)
{
  Engine             &e          = *system;
  const double        dt         = e.dt();
  const std::uint64_t end_steps  = std::llround(p.end_time / dt);
  const auto          start      = std::chrono::steady_clock::now();
  const std::uint64_t first_step = e.steps();
  if (phase == 2)
  {
    const std::uint64_t into = e.steps() - shear_start_step;
    if (into >= end_steps)
    {
      // nothing to do: keep the summary of the run that got here
      std::fprintf(stderr,
                   "dem: nothing to do: the run in %s has %.6g s of shear, DEM/End time = %.6g s; "
                   "give a later End time to extend it\n",
                   directory.c_str(),
                   into * dt,
                   p.end_time);
      std::ifstream      in(directory + "/summary.json");
      std::ostringstream text;
      text << in.rdbuf();
      return text.str();
    }
    std::fprintf(
        stderr, "dem: extending the run from %.6g s to %.6g s of shear\n", into * dt, p.end_time);
    phase = 1;
  }
  advance(show_progress, false);
  write_checkpoint();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json j;
  const auto     l              = e.liquid();
  j["particles"]                = e.n_free();
  j["wall_particles"]           = e.size() - e.n_free();
  j["steps"]                    = e.steps();
  j["steps_this_run"]           = e.steps() - first_step;
  j["time_step_s"]              = dt;
  j["collision_time_s"]         = e.smallest_collision_time();
  j["simulated_time_s"]         = e.time();
  j["shear_start_time_s"]       = shear_start_step * dt;
  j["shear_time_s"]             = (e.steps() - shear_start_step) * dt;
  j["preparation_energy_ratio"] = preparation_ratio;
  j["wall_time_s"]              = wall;
  j["threads"]                  = p.threads;
  j["particle_steps_per_s"]     = double(e.steps() - first_step) * e.size() / std::max(wall, 1e-9);
  j["wall_time_per_simulated_second"] = wall / std::max((e.steps() - first_step) * dt, 1e-300);
  j["total_liquid_start_m3"]          = liquid_at_start;
  j["total_liquid_end_m3"]            = l.first + l.second;
  j["bridge_formations"]              = e.liquid_events().formations;
  j["bridge_ruptures"]                = e.liquid_events().ruptures;
  j["neighbour_list_builds"]          = e.n_list_builds();
  j["snapshots"]                      = snapshot_count;
  j["lost_particles"]                 = lost_particles;
  add_build_info(j);
  const std::string text = j.dump(2) + "\n";
  write_file_atomically(directory + "/summary.json", text);
  return text;
}
} // namespace granflow::dem
