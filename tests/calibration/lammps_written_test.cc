// The LAMMPS importer on dumps that LAMMPS itself writes in the test: a sliding contact between
// two spheres with pair_style granular (hooke, linear_history, Coulomb mu = 0.05). LAMMPS'
// compute pair/local puts only the normal force in fx fy fz; the friction force is in p1-p3,
// and the importer must add both.
#include "dem_calibration/calibration/importers.h"

#include "core/input_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

using namespace granflow;
using namespace granflow::calibration;

#ifndef GRANFLOW_LAMMPS
#define GRANFLOW_LAMMPS "lmp"
#endif
#ifndef GRANFLOW_TEST_WORK
#define GRANFLOW_TEST_WORK "."
#endif

namespace
{
constexpr double d = 2.2e-3, k = 120, kt = 2.0 / 7.0 * 120, mu = 0.05, z2 = 2.1e-3;
constexpr double v_slide = 0.01, dt = 1e-6;
constexpr int    steps = 5000, every = 100;

/** Run the two-sphere deck once per test binary; returns the work directory. */
const std::string &lammps_run()
{
  static const std::string dir = []
  {
    const std::string w = std::string(GRANFLOW_TEST_WORK) + "/lammps_two_spheres";
    std::filesystem::create_directories(w);
    std::ofstream in(w + "/in.two_spheres");
    in << "units si\natom_style sphere\nboundary f f f\n"
       << "region box block -0.01 0.01 -0.01 0.01 -0.01 0.01\ncreate_box 2 box\n"
       << "create_atoms 1 single 0 0 0\ncreate_atoms 2 single 0 0 " << z2 << "\n"
       << "set type * diameter " << d << "\nset type * density 2000\n"
       << "group lower type 1\ngroup upper type 2\n"
       << "pair_style granular\n"
       << "pair_coeff * * hooke " << k << " 0 tangential linear_history " << kt << " 0 " << mu
       << " damping velocity\n"
       << "comm_modify vel yes\nneighbor 0.0002 bin\ntimestep " << dt << "\n"
       << "# the upper sphere slides in x over the lower, which is held (not integrated)\n"
       << "fix slide upper move linear " << v_slide << " 0 0\n"
       << "fix mean all ave/atom 1 " << every << ' ' << every << " vx vy vz\n"
       << "compute force all pair/local fx fy fz p1 p2 p3 cutoff radius\n"
       << "compute atoms all property/local patom1 patom2 cutoff radius\n"
       << "dump p all custom " << every
       << " particles.dump id type x y z vx vy vz radius omegax omegay omegaz f_mean[1] f_mean[2] "
          "f_mean[3]\n"
       << "dump_modify p sort id time yes delay 1 format float %.16g\n"
       << "dump c all local " << every
       << " contacts.dump c_atoms[1] c_atoms[2] c_force[1] c_force[2] c_force[3] c_force[4] "
          "c_force[5] c_force[6]\n"
       << "dump_modify c time yes delay 1 format float %.16g\n"
       << "run " << steps << "\n";
    in.close();
    const std::string command = "cd '" + w + "' && '" + GRANFLOW_LAMMPS +
                                "' -in in.two_spheres -log log.lammps -screen none";
    const int status = std::system(command.c_str());
    if (status != 0)
      ADD_FAILURE() << "LAMMPS failed (" << status << "): " << command
                    << " (install the Debian package lammps: scripts/install_dependencies.sh)";
    return w;
  }();
  return dir;
}

std::vector<dem::Snapshot> import(const ImportOptions &o)
{
  const std::string         &w = lammps_run();
  std::vector<dem::Snapshot> v;
  read_lammps(w + "/particles.dump",
              w + "/contacts.dump",
              o,
              [&](const dem::Snapshot &s) { v.push_back(s); });
  return v;
}

ImportOptions options()
{
  ImportOptions o;
  o.geometry.type         = "periodic box"; // Cartesian mean velocities
  o.fixed_types           = {1, 2};
  o.contact_columns       = {"c_atoms[1]",
                             "c_atoms[2]",
                             "c_force[1]",
                             "c_force[2]",
                             "c_force[3]",
                             "c_force[4]",
                             "c_force[5]",
                             "c_force[6]"};
  o.mean_velocity_columns = {"f_mean[1]", "f_mean[2]", "f_mean[3]"};
  return o;
}
} // namespace



TEST(LammpsWrittenDumps, ContactForceIsNormalPlusFriction)
{
  const auto v = import(options());
  ASSERT_EQ(v.size(), std::size_t(steps / every));
  const dem::Snapshot &s = v.back();
  ASSERT_EQ(s.n_contacts(), 1u);
  EXPECT_NEAR(s.time, steps * dt, 1e-12);
  // force on the lower sphere (id 1) by the upper one (id 2)
  const double sign = s.contact_i[0] == 1 ? 1.0 : -1.0;
  const auto  &f    = s.force[0];
  // geometry from the dumped positions: the upper sphere has slid v t in x
  const double x2 = v_slide * steps * dt, dist = std::hypot(x2, z2);
  const double overlap = d - dist, fn = k * overlap;
  EXPECT_NEAR(s.overlap[0], overlap, 1e-12);
  const double n[3] = {x2 / dist, 0, z2 / dist}; // from 1 to 2
  double       f1[3], f_n = 0;
  for (int a = 0; a < 3; ++a)
    f1[a] = sign * f[a], f_n += f1[a] * n[a];
  // normal: repulsion k delta (no damping); tangential: sliding at mu f_n along the motion
  EXPECT_NEAR(f_n, -fn, 1e-9 * fn);
  double t[3], ft = 0;
  for (int a = 0; a < 3; ++a)
    t[a] = f1[a] - f_n * n[a], ft += t[a] * t[a];
  ft = std::sqrt(ft);
  EXPECT_NEAR(ft, mu * fn, 1e-6 * mu * fn) << "the friction force is missing or wrong";
  EXPECT_GT(t[0], 0.99 * ft) << "friction drags the lower sphere along +x";
  // mean velocities over the 100 steps before each dump
  EXPECT_EQ(s.mean_velocity_samples, std::uint64_t(every));
  ASSERT_EQ(s.mean_velocity.size(), 2u);
  const std::size_t upper = s.id[0] == 2 ? 0 : 1;
  EXPECT_NEAR(s.mean_velocity[upper][0], v_slide, 1e-12);
  EXPECT_NEAR(s.mean_velocity[1 - upper][0], 0.0, 1e-15);
}



TEST(LammpsWrittenDumps, NormalOnlyColumnsAreRefusedUnlessAllowed)
{
  ImportOptions o = options();
  o.contact_columns.resize(5);
  EXPECT_THROW(import(o), InputError);
  o.normal_force_only = true;
  const auto v        = import(o);
  // with the normal part only, the force has no tangential component: friction is lost
  const auto  &s  = v.back();
  const double x2 = v_slide * steps * dt, dist = std::hypot(x2, z2);
  const double cross = s.force[0][0] * z2 / dist - s.force[0][2] * x2 / dist;
  EXPECT_NEAR(cross, 0.0, 1e-12);
}
