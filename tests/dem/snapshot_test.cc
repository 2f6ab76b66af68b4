// HDF5 snapshot round trip: every array and attribute comes back bit for bit.
#include "core/input_error.h"
#include "dem_calibration/dem/snapshot.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

using namespace granflow::dem;

namespace
{
std::string file_bytes(const std::string &path)
{
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
} // namespace

TEST(DemSnapshot, RoundTripIsExact)
{
  Snapshot s;
  s.time                        = 1.25;
  s.shear_time                  = 0.5;
  s.step                        = 123456789012ULL;
  s.geometry.wedge_angle        = 30;
  s.geometry.rotation_frequency = 0.2;
  s.resize_particles(3);
  for (int i = 0; i < 3; ++i)
  {
    s.id[i]               = 10 + i;
    s.position[i]         = {{0.05 + i * 1e-3, 0.01, 0.002 * i}};
    s.velocity[i]         = {{1e-3 * i, -2e-3, 3e-4}};
    s.angular_velocity[i] = {{0.1, 0.2 * i, -0.3}};
    s.radius[i]           = 1.1e-3 + 1e-5 * i;
    s.mass[i]             = 1e-5 / 3.0;
    s.film_volume[i]      = 50e-12 / 7.0;
    s.flags[i]            = i == 2 ? particle_flags::fixed | particle_flags::rotating : 0;
  }
  s.resize_contacts(2);
  s.contact_i        = {10, 11};
  s.contact_j        = {11, 12};
  s.contact_point[0] = {{0.0505, 0.01, 0.001}};
  s.force[1]         = {{1e-4, -2e-5, 3.3e-3}};
  s.branch[1]        = {{-1e-3, 0, 2e-3}};
  s.overlap          = {1e-6, -2e-5};
  s.bridge_volume    = {0, 75e-12};
  s.wet              = {0, 1};

  const std::string path = "dem_snapshot_test.h5";
  write_snapshot_hdf5(path, s);
  const Snapshot r = read_snapshot_hdf5(path);
  EXPECT_EQ(r.time, s.time);
  EXPECT_EQ(r.shear_time, s.shear_time);
  EXPECT_EQ(r.step, s.step);
  EXPECT_EQ(r.geometry.type, "split bottom");
  EXPECT_EQ(r.geometry.wedge_angle, 30);
  EXPECT_EQ(r.geometry.rotation_frequency, 0.2);
  EXPECT_EQ(r.id, s.id);
  EXPECT_EQ(r.position, s.position);
  EXPECT_EQ(r.velocity, s.velocity);
  EXPECT_EQ(r.angular_velocity, s.angular_velocity);
  EXPECT_EQ(r.radius, s.radius);
  EXPECT_EQ(r.mass, s.mass);
  EXPECT_EQ(r.film_volume, s.film_volume);
  EXPECT_EQ(r.flags, s.flags);
  EXPECT_EQ(r.contact_i, s.contact_i);
  EXPECT_EQ(r.contact_j, s.contact_j);
  EXPECT_EQ(r.contact_point, s.contact_point);
  EXPECT_EQ(r.force, s.force);
  EXPECT_EQ(r.branch, s.branch);
  EXPECT_EQ(r.overlap, s.overlap);
  EXPECT_EQ(r.bridge_volume, s.bridge_volume);
  EXPECT_EQ(r.wet, s.wet);

  // Equal content gives equal bytes (no time stamps): restarts can be compared with cmp.
  const std::string copy = "dem_snapshot_test_copy.h5";
  write_snapshot_hdf5(copy, r);
  EXPECT_EQ(file_bytes(path), file_bytes(copy));
  std::remove(path.c_str());
  std::remove(copy.c_str());
}

TEST(DemSnapshot, MissingFileIsAnInputError)
{
  EXPECT_THROW(read_snapshot_hdf5("no_such_snapshot.h5"), granflow::InputError);
}
