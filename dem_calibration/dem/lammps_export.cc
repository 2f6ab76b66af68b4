#include "dem_calibration/dem/lammps_export.h"

#include "core/atomic_file.h"
#include "core/input_error.h"
#include "core/parameter_helpers.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace granflow::dem
{
namespace
{
std::uint64_t steps_of(const double interval, const double dt)
{
  return std::max<std::uint64_t>(1, std::llround(interval / dt));
}
} // namespace



std::string write_lammps_export(const Engine               &e,
                                const LammpsExportSettings &settings,
                                const std::string          &directory)
{
  const CellGeometry &g    = settings.geometry;
  const bool          ring = g.type == "split bottom";
  if (e.periodicity.kind == Periodicity::Kind::wedge)
    throw InputError("--export-lammps: LAMMPS has no periodic wedge; replicate the wedge into the "
                     "full ring first");
  if (!ring && e.periodicity.kind != Periodicity::Kind::box)
    throw InputError("--export-lammps: geometry '" + g.type + "' has no LAMMPS export");
  const ContactParameters &C = e.contact;
  if (C.tangential_damping > 0 && !(C.normal_damping > 0))
    throw InputError("--export-lammps: LAMMPS sets the tangential damping as a multiple of the "
                     "normal damping; 'DEM/Contact/Tangential damping' > 0 needs 'Normal damping' "
                     "> 0");
  std::string warnings;
  if (C.adhesion != AdhesionModel::none)
    warnings += "LAMMPS' granular pair styles have no " +
                std::string(C.adhesion == AdhesionModel::willett ? "liquid-bridge (Willett)"
                                                                 : "linear irreversible") +
                " adhesion: the deck is dry (no bridges, no liquid migration)\n";

  std::filesystem::create_directories(directory);
  const double dt = e.dt();

  // Box: the particles with a margin; the top shrink-wraps (splashing grains stay in the box).
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  double r_max = 0;
  for (std::size_t i = 0; i < e.size(); ++i)
  {
    const V3    &x    = e.position[i];
    const double c[3] = {x.x, x.y, x.z};
    for (int d = 0; d < 3; ++d)
      lo[d] = std::min(lo[d], c[d]), hi[d] = std::max(hi[d], c[d]);
    r_max = std::max(r_max, e.radius[i]);
  }
  const double margin = 4 * r_max;
  for (int d = 0; d < 3; ++d)
    lo[d] -= margin, hi[d] += margin;
  hi[2] = std::max(hi[2], e.grid_high.z);
  if (e.periodicity.kind == Periodicity::Kind::box)
    for (int d = 0; d < 3; ++d)
      if (e.periodicity.periodic[d])
        lo[d] = 0, hi[d] = e.periodicity.length[d];
  const char *axis[3]  = {"x", "y", "z"};
  auto        periodic = [&](int d)
  { return e.periodicity.kind == Periodicity::Kind::box && e.periodicity.periodic[d]; };

  // Data file (atom_style sphere: id type diameter density x y z).
  std::ostringstream data;
  data << "LAMMPS data file: granflow dem --export-lammps of " << settings.source
       << " (SI units, shear time " << number_string(settings.shear_time, 17) << " s)\n\n"
       << e.size() << " atoms\n4 atom types\n\n";
  for (int d = 0; d < 3; ++d)
    data << number_string(lo[d], 17) << ' ' << number_string(hi[d], 17) << ' ' << axis[d] << "lo "
         << axis[d] << "hi\n";
  data << "\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < e.size(); ++i)
  {
    const double r       = e.radius[i];
    const double density = e.mass_of(i) / (4.0 / 3.0 * M_PI * r * r * r);
    const V3    &x       = e.position[i];
    data << e.id[i] + 1 << ' ' << particle_flags::lammps_type(e.flags[i]) << ' '
         << number_string(2 * r, 17) << ' ' << number_string(density, 17) << ' '
         << number_string(x.x, 17) << ' ' << number_string(x.y, 17) << ' ' << number_string(x.z, 17)
         << " 0 0 0\n";
  }
  data << "\nVelocities\n\n";
  for (std::size_t i = 0; i < e.size(); ++i)
  {
    const V3 &v = e.velocity[i], &w = e.angular_velocity[i];
    data << e.id[i] + 1 << ' ' << number_string(v.x, 17) << ' ' << number_string(v.y, 17) << ' '
         << number_string(v.z, 17) << ' ' << number_string(w.x, 17) << ' ' << number_string(w.y, 17)
         << ' ' << number_string(w.z, 17) << '\n';
  }
  write_file_atomically(directory + "/data.granflow", data.str());

  // Input deck.
  const std::uint64_t dump_every   = steps_of(settings.dump_interval, dt);
  const std::uint64_t torque_every = steps_of(settings.torque_interval, dt);
  const std::uint64_t run_steps    = std::llround(settings.run_time / dt);
  const double x_gamma_t = C.normal_damping > 0 ? C.tangential_damping / C.normal_damping : 0.0;
  std::ostringstream in;
  in << "# LAMMPS input deck written by granflow dem --export-lammps (" << settings.source << ").\n"
     << "# The same particles, walls, contact law, gravity, time step and skin as the granflow "
        "run.\n"
     << "# Run in this directory:  mpirun -np N lmp -in in.granflow\n"
     << "# then coarse-grain:        granflow cg cg_lammps.prm\n"
     << "# Contact law differences that remain (LAMMPS 2021 pair granular):\n"
     << "#  - Coulomb limit mu_p |f_n| (granflow: mu_p max(f_n, 0)); they differ only while the\n"
     << "#    damped normal force is attractive at the end of a collision;\n"
     << "#  - the tangential spring is rotated into the tangent plane (granflow projects it);\n"
     << "#  - tangential springs start from zero (a data file carries no pair history).\n";
  if (!warnings.empty())
    in << "# WARNING: " << warnings;
  in << "units           si\n"
     << "atom_style      sphere\n"
     << "boundary        " << (periodic(0) ? "p" : "f") << ' ' << (periodic(1) ? "p" : "f")
     << " fm\n"
     << "newton          off\n"
     << "comm_modify     vel yes\n"
     << "# balanced: the cell is tall in no direction worth splitting; split the horizontal "
        "plane\n"
     << "processors      * * 1\n"
     << "read_data       data.granflow\n"
     << "group           free type 1\n"
     << "group           static_wall type 2\n"
     << "group           moving_wall type 3\n"
     << "group           counter_wall type 4\n"
     << "# Eq. 4.8: f_n = k delta + gamma_o d(delta)/dt (gamma_o in kg/s: damping velocity); "
        "linear history spring k_t, Coulomb mu_p\n"
     << "pair_style      granular\n"
     << "pair_coeff      * * hooke " << number_string(C.normal_stiffness, 17) << ' '
     << number_string(C.normal_damping, 17) << " tangential linear_history "
     << number_string(C.tangential_stiffness, 17) << ' ' << number_string(x_gamma_t, 17) << ' '
     << number_string(C.sliding_friction, 17) << " damping velocity\n"
     << "neighbor        " << number_string(e.skin, 17) << " bin\n"
     << "neigh_modify    delay 0 every 1 check yes exclude type 2 2 exclude type 2 3 exclude "
        "type 2 4 exclude type 3 3 exclude type 3 4 exclude type 4 4\n"
     << "timestep        " << number_string(dt, 17) << "\n"
     << "fix             integrate free nve/sphere\n"
     << "fix             gravity free gravity " << number_string(-e.gravity.z, 17)
     << " vector 0 0 -1\n";
  if (ring)
  {
    const double f = g.rotation_frequency;
    if (f > 0)
      in << "# outer wall and outer bottom (r > R_s) rotate rigidly at f = " << number_string(f, 17)
         << " rev/s about z (positions, velocities and spins)\n"
         << "fix             wall_motion moving_wall move rotate 0 0 0 0 0 1 "
         << number_string(1 / f, 17) << "\n";
  }
  else
  {
    const V3 v = e.wall_motion.velocity, vc = e.wall_motion.counter_velocity;
    in << "fix             wall_motion moving_wall move linear " << number_string(v.x, 17) << ' '
       << number_string(v.y, 17) << ' ' << number_string(v.z, 17) << "\n";
    if (vc.x != 0 || vc.y != 0 || vc.z != 0)
      in << "fix             counter_motion counter_wall move linear " << number_string(vc.x, 17)
         << ' ' << number_string(vc.y, 17) << ' ' << number_string(vc.z, 17) << "\n";
  }
  // Cartesian sums, as LAMMPS users average (atom-style variables for v_r, v_theta every step
  // would double the cost); over one dump interval the orbit shortens a mean v_theta by
  // 1 - cos(Omega dt_dump / 2), 5e-4 at 3.6 deg, against granflow's cylindrical sums
  in << "# velocities averaged over every step between dumps (Cartesian)\n"
     << "fix             mean_velocity all ave/atom 1 " << dump_every << ' ' << dump_every
     << " vx vy vz\n";
  in << "# torque about z on the wall particles: sum of (x f)_z + t_z, as granflow's torque.csv\n"
     << "compute         spin all property/atom tqx tqy tqz\n"
     << "variable        torque_z atom x*fy-y*fx+c_spin[3]\n"
     << "compute         torque_moving moving_wall reduce sum v_torque_z\n"
     << "compute         torque_static static_wall reduce sum v_torque_z\n"
     << "fix             torque all ave/time " << torque_every << " 1 " << torque_every
     << " c_torque_moving c_torque_static file torque_lammps.txt\n"
     << "# contacts: ids, the normal (fx fy fz) and the tangential force (p1 p2 p3) on atom 1\n"
     << "compute         contact_force all pair/local fx fy fz p1 p2 p3 cutoff radius\n"
     << "compute         contact_atoms all property/local patom1 patom2 cutoff radius\n"
     << "dump            particles all custom " << dump_every
     << " particles.dump id type x y z vx vy vz radius omegax omegay omegaz f_mean_velocity[1] "
        "f_mean_velocity[2] f_mean_velocity[3]\n"
     << "# no dump at step 0: the time averages start there\n"
     << "dump_modify     particles sort id time yes delay 1 format float %.16g\n"
     << "dump            contacts all local " << dump_every
     << " contacts.dump c_contact_atoms[1] c_contact_atoms[2] c_contact_force[1] "
        "c_contact_force[2] c_contact_force[3] c_contact_force[4] c_contact_force[5] "
        "c_contact_force[6]\n"
     << "dump_modify     contacts time yes delay 1 format float %.16g\n"
     << "thermo          " << torque_every << "\n"
     << "thermo_style    custom step time atoms ke c_torque_moving c_torque_static\n"
     << "run             " << run_steps << "\n";
  write_file_atomically(directory + "/in.granflow", in.str());

  // granflow cg parameter file for the dumps of this deck.
  std::ostringstream cg;
  cg << "# Coarse-grain the LAMMPS run of in.granflow (granflow dem --export-lammps of "
     << settings.source << ").\n"
     << "# LAMMPS' clock starts at the exported state (shear time "
     << number_string(settings.shear_time, 17) << " s): Start time counts from there.\n"
     << "#   granflow cg cg_lammps.prm\n"
     << "subsection Input\n"
     << "  set Format                = lammps\n"
     << "  set Particle file         = particles.dump\n"
     << "  set Contact file          = contacts.dump\n"
     << "  set Contact columns       = c_contact_atoms[1], c_contact_atoms[2], "
        "c_contact_force[1], c_contact_force[2], c_contact_force[3], c_contact_force[4], "
        "c_contact_force[5], c_contact_force[6]\n"
     << "  set Mean velocity columns = f_mean_velocity[1], f_mean_velocity[2], "
        "f_mean_velocity[3]\n"
     << "  set Mean velocity frame   = cartesian\n"
     << "  set Fixed types           = 2, 3, 4\n"
     << "  set Time step             = " << number_string(dt, 17) << "\n"
     << "  set Start time            = " << number_string(0.5 * settings.run_time, 17) << "\n"
     << "end\n"
     << "subsection Geometry\n";
  if (ring)
    cg << "  set Inner radius       = " << number_string(g.inner_radius, 17) << "\n"
       << "  set Split radius       = " << number_string(g.split_radius, 17) << "\n"
       << "  set Outer radius       = " << number_string(g.outer_radius, 17) << "\n"
       << "  set Filling height     = " << number_string(g.fill_height, 17) << "\n"
       << "  set Wedge angle        = 360\n"
       << "  set Rotation frequency = " << number_string(g.rotation_frequency, 17) << "\n";
  cg << "  set Gravity            = " << number_string(g.gravity, 17) << "\n"
     << "  set Particle density   = " << number_string(g.particle_density, 17) << "\n"
     << "  set Mean diameter      = " << number_string(g.mean_diameter, 17) << "\n"
     << "end\n"
     << "subsection Output\n"
     << "  set Directory = cg\n"
     << "end\n";
  write_file_atomically(directory + "/cg_lammps.prm", cg.str());
  return warnings;
}
} // namespace granflow::dem
