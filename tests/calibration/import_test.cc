// Importers: LAMMPS/LIGGGHTS text dumps and MercuryDPM .data/.fstat into Snapshot, on small
// hand-written files (tests/calibration/data).
#include "dem_calibration/calibration/importers.h"

#include "core/input_error.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace granflow;
using namespace granflow::calibration;

#ifndef GRANFLOW_TEST_DATA
#define GRANFLOW_TEST_DATA "."
#endif

namespace
{
std::vector<dem::Snapshot> read_all_lammps(const ImportOptions &o)
{
  std::vector<dem::Snapshot> v;
  read_lammps(GRANFLOW_TEST_DATA "/lammps_particles.dump",
              GRANFLOW_TEST_DATA "/lammps_contacts.dump",
              o,
              [&](const dem::Snapshot &s) { v.push_back(s); });
  return v;
}
} // namespace



TEST(Importers, LammpsDump)
{
  ImportOptions o;
  o.fixed_types       = {2};
  o.time_step         = 1e-5;
  o.contact_columns   = {"c_1[1]", "c_1[2]", "c_2[1]", "c_2[2]", "c_2[3]"};
  o.normal_force_only = true; // the hand-written dump has no tangential columns
  const auto v        = read_all_lammps(o);
  ASSERT_EQ(v.size(), 2u);
  const auto &s = v[0];
  EXPECT_EQ(s.step, 1000u);
  EXPECT_DOUBLE_EQ(s.time, 0.01);
  ASSERT_EQ(s.n_particles(), 3u);
  EXPECT_EQ(s.id[1], 2);
  EXPECT_DOUBLE_EQ(s.position[1][2], 0.0032);
  EXPECT_DOUBLE_EQ(s.velocity[1][0], 0.01);
  EXPECT_DOUBLE_EQ(s.angular_velocity[1][2], 0.5);
  EXPECT_DOUBLE_EQ(s.radius[0], 0.0011);
  EXPECT_NEAR(s.mass[0], 2000 * 4.0 / 3.0 * M_PI * std::pow(0.0011, 3), 1e-15);
  EXPECT_EQ(s.flags[2], dem::particle_flags::fixed);
  EXPECT_EQ(s.flags[0], 0);
  ASSERT_EQ(s.n_contacts(), 2u);
  // Pair 2-1: branch x_2 - x_1, overlap r_1 + r_2 - |b|, contact point r_2 - overlap/2 below 2.
  EXPECT_EQ(s.contact_i[0], 2);
  EXPECT_EQ(s.contact_j[0], 1);
  EXPECT_NEAR(s.branch[0][2], 0.0021, 1e-15);
  EXPECT_NEAR(s.overlap[0], 0.0001, 1e-15);
  EXPECT_NEAR(s.contact_point[0][2], 0.0032 - 0.00105, 1e-15);
  EXPECT_DOUBLE_EQ(s.force[0][2], 0.024);
  // Pair 3-1 across the periodic x boundary: minimum image.
  EXPECT_NEAR(s.branch[1][0], 0.0012, 1e-15);
  EXPECT_NEAR(s.overlap[1], 0.001, 1e-15);
  EXPECT_EQ(v[1].n_contacts(), 1u);
  EXPECT_DOUBLE_EQ(v[1].force[0][2], 0.030);
}



TEST(Importers, LammpsMissingColumnIsInputError)
{
  ImportOptions o;
  o.contact_columns   = {"id1", "id2", "fx", "fy", "fz"};
  o.normal_force_only = true;
  EXPECT_THROW(read_all_lammps(o), InputError);
}



TEST(Importers, MercuryDataAndFstat)
{
  ImportOptions o;
  o.fixed_types = {1};
  std::vector<dem::Snapshot> v;
  read_mercury(GRANFLOW_TEST_DATA "/mercury.data",
               GRANFLOW_TEST_DATA "/mercury.fstat",
               o,
               [&](const dem::Snapshot &s) { v.push_back(s); });
  ASSERT_EQ(v.size(), 2u);
  const auto &s = v[0];
  EXPECT_DOUBLE_EQ(s.time, 0.5);
  ASSERT_EQ(s.n_particles(), 3u);
  EXPECT_DOUBLE_EQ(s.position[1][2], 0.0032);
  EXPECT_DOUBLE_EQ(s.velocity[1][0], 0.01);
  EXPECT_DOUBLE_EQ(s.angular_velocity[1][2], 0.25);
  EXPECT_EQ(s.flags[2], dem::particle_flags::fixed);
  // The pair 1-0 is written from both sides; kept once, force on 1 = f_n n + f_t t.
  ASSERT_EQ(s.n_contacts(), 2u);
  EXPECT_EQ(s.contact_i[0], 1);
  EXPECT_EQ(s.contact_j[0], 0);
  EXPECT_DOUBLE_EQ(s.force[0][2], 0.024);
  EXPECT_DOUBLE_EQ(s.force[0][0], 0.001);
  EXPECT_NEAR(s.branch[0][2], 0.0021, 1e-15);
  // Wall contact of particle 0: the flipped wall normal is oriented towards the particle.
  EXPECT_EQ(s.contact_j[1], -1);
  EXPECT_DOUBLE_EQ(s.force[1][2], 0.05);
  EXPECT_NEAR(s.branch[1][2], 0.0011, 1e-15);
  EXPECT_EQ(v[1].n_contacts(), 1u);
  EXPECT_DOUBLE_EQ(v[1].force[0][2], 0.030);
}
