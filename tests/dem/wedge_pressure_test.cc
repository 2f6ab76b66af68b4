// The periodic wedge is a faithful part of the full cell: a 30 degree wedge and the 360 degree
// cell, settled under gravity, carry the same vertical stress profile sigma_zz(z).
#include "dem_calibration/dem/simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

using namespace granflow::dem;

namespace
{
constexpr double R_i = 0.015, R_s = 0.0225, R_o = 0.030, H = 0.008, slab = 0.002;
constexpr int    n_slabs = 4; // [0, 8 mm] in slabs of ~1 d

struct Profile
{
  std::vector<double> sigma_zz;            ///< contact stress per slab (Pa, compression positive)
  double              weight_per_area = 0; ///< free weight / bottom area (Pa)
};

/**
 * Settle the split-bottom cell of wedge angle @p wedge_deg (walls at rest) and return the
 * slab-averaged contact stress sigma_zz = (1/V) sum_c f_z b_z l_c / |b_z| over the pairs in
 * contact, l_c the length of the branch's z-extent inside the slab, V the slab volume of the
 * wedge. Kinetic stress is negligible at rest (E_kin/E_grav < 1e-6).
 */
Profile settled_profile(const double wedge_deg)
{
  DemParameters p;
  p.inner_radius             = R_i;
  p.split_radius             = R_s;
  p.outer_radius             = R_o;
  p.fill_height              = H;
  p.wedge_angle              = wedge_deg;
  p.rotation_frequency       = 0;
  p.contact.normal_damping   = 5e-3; // settles fast; the static profile does not depend on it
  p.contact.sliding_friction = 0.3;
  p.seed                     = 3;
  p.check();
  Engine e(2);
  build_system(e, p);
  e.set_time_step(choose_time_step(e, p));
  for (int k = 0; k < 400; ++k)
  {
    e.run(500);
    const auto en = e.energy();
    if (en.kinetic + en.rotational < 1e-6 * en.gravitational && e.time() > 0.1)
      break;
  }
  const auto en = e.energy();
  EXPECT_LT(en.kinetic + en.rotational, 1e-5 * en.gravitational) << "not settled";

  const double phi  = wedge_deg * M_PI / 180;
  const double area = 0.5 * phi * (R_o * R_o - R_i * R_i);
  Profile      result;
  result.sigma_zz.assign(n_slabs, 0.0);
  for (std::size_t i = 0; i < e.size(); ++i)
    if (!(e.flags[i] & particle_flags::fixed))
      result.weight_per_area += e.mass_of(i) * p.gravity / area;

  for (std::size_t a = 0; a < e.size(); ++a)
    for (std::uint32_t q = e.first[a]; q < e.first[a + 1]; ++q)
    {
      const Engine::Pair &pair = e.pairs[q];
      if (!(pair.state & Engine::touching))
        continue;
      // only the z coordinates matter and periodic images keep z
      const double za = e.position[a].z, zb = e.position[pair.j].z;
      const double bz = za - zb, fz = e.pair_force[q].z;
      if (std::abs(bz) < 1e-12)
        continue;
      const double lo = std::min(za, zb), hi = std::max(za, zb);
      for (int s = 0; s < n_slabs; ++s)
      {
        const double l = std::min(hi, (s + 1) * slab) - std::max(lo, s * slab);
        if (l > 0)
          result.sigma_zz[s] += fz * bz * l / std::abs(bz) / (area * slab);
      }
    }
  return result;
}
} // namespace

TEST(DemPeriodicWedge, WedgeAndFullCellGiveTheSameStaticPressureProfile)
{
  const Profile wedge = settled_profile(30);
  const Profile full  = settled_profile(360);
  // the same fill per area
  EXPECT_NEAR(wedge.weight_per_area / full.weight_per_area, 1.0, 0.03);
  const double bottom = full.sigma_zz[0];
  EXPECT_GT(bottom, 0.5 * full.weight_per_area);
  for (int s = 0; s < n_slabs; ++s)
  {
    std::printf("z = %.1f-%.1f mm: sigma_zz wedge %.2f Pa, full %.2f Pa\n",
                1e3 * s * slab,
                1e3 * (s + 1) * slab,
                wedge.sigma_zz[s],
                full.sigma_zz[s]);
    // tolerance: 5% of the bottom stress (the 30 degree wedge holds only ~130 particles; the
    // largest difference seen is 2.5%)
    EXPECT_NEAR(wedge.sigma_zz[s], full.sigma_zz[s], 0.05 * bottom) << "slab " << s;
  }
}
