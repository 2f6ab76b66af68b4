// Angular velocity profile omega(r) / (2 pi f) of a split-bottom DEM run, averaged over the
// snapshots given, in height slices: a quick check that a shear band formed (outer material
// rotating with the wall, inner material static). Coarse-graining proper is `granflow cg`.
//   dem_band_profile OUT/snapshots/snapshot_0000{40..59}.h5
#include "dem_calibration/dem/snapshot.h"

#include <cmath>
#include <cstdio>
#include <vector>

int main(int argc, char **argv)
{
  using namespace granflow::dem;
  if (argc < 2)
  {
    std::fprintf(stderr, "usage: %s SNAPSHOT.h5...\n", argv[0]);
    return 2;
  }
  const int           n_r = 16, n_z = 3;
  std::vector<double> sum(n_r * n_z), count(n_r * n_z);
  CellGeometry        g;
  for (int a = 1; a < argc; ++a)
  {
    const Snapshot s   = read_snapshot_hdf5(argv[a]);
    g                  = s.geometry;
    const double omega = 2 * M_PI * g.rotation_frequency;
    for (std::size_t i = 0; i < s.n_particles(); ++i)
    {
      if (s.flags[i])
        continue;
      const auto  &x  = s.position[i];
      const auto  &v  = s.velocity[i];
      const double r  = std::hypot(x[0], x[1]);
      const int    ir = int((r - g.inner_radius) / (g.outer_radius - g.inner_radius) * n_r);
      const int    iz = int(x[2] / g.fill_height * n_z);
      if (ir < 0 || ir >= n_r || iz < 0 || iz >= n_z)
        continue;
      const double vtheta = (-x[1] * v[0] + x[0] * v[1]) / r;
      sum[iz * n_r + ir] += vtheta / (omega * r);
      count[iz * n_r + ir] += 1;
    }
  }
  std::printf("# omega / (2 pi f) by radius (columns: height slices z/H)\n# r_m");
  for (int iz = 0; iz < n_z; ++iz)
    std::printf("  z=%.2f-%.2f", double(iz) / n_z, double(iz + 1) / n_z);
  std::printf("\n");
  for (int ir = 0; ir < n_r; ++ir)
  {
    std::printf("%.4f", g.inner_radius + (ir + 0.5) * (g.outer_radius - g.inner_radius) / n_r);
    for (int iz = 0; iz < n_z; ++iz)
    {
      const int k = iz * n_r + ir;
      std::printf("  %10.3f", count[k] > 0 ? sum[k] / count[k] : NAN);
    }
    std::printf("\n");
  }
  return 0;
}
