// Coarse-graining: static bed under gravity (lithostatic stress), uniform velocity, mass
// conservation and the branch-vector line integral against hand computation.
#include "dem_calibration/calibration/coarse_graining.h"
#include "snapshot_builders.h"

#include <deal.II/base/utilities.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

using namespace granflow;
using namespace granflow::calibration;
using namespace granflow::calibration::testing;

namespace
{
constexpr double d     = 2.2e-3;
constexpr double rho_p = 2000.0;
constexpr double g     = 9.81;

// Columns of touching equal spheres on rings r_k = R_i + (k + 1/2) d, each resting on a fixed
// wall particle, with the equilibrium contact forces: the contact below layer l carries the
// weight of the layers l..N-1.
dem::Snapshot static_bed(double wedge_deg, double R_i, double R_o, int n_layers)
{
  dem::Snapshot s;
  s.geometry.wedge_angle = wedge_deg;
  const double theta_w   = wedge_deg * M_PI / 180.0;
  const double m         = rho_p * M_PI * d * d * d / 6.0;
  std::int64_t id        = 0;
  const int    n_rings   = static_cast<int>(std::floor((R_o - R_i) / d));
  for (int k = 0; k < n_rings; ++k)
  {
    const double r   = R_i + (k + 0.5) * d;
    const int    n_c = std::max(1, static_cast<int>(std::lround(theta_w * r / d)));
    for (int c = 0; c < n_c; ++c)
    {
      const double    theta   = (c + 0.5) * theta_w / n_c;
      const dem::Vec3 wall    = cartesian(r, theta, -0.5 * d);
      const auto      wall_id = id++;
      add_particle(s, wall_id, wall, 0.5 * d, rho_p, dem::particle_flags::fixed);
      std::int64_t below = wall_id;
      for (int l = 0; l < n_layers; ++l)
      {
        const dem::Vec3 x = cartesian(r, theta, (l + 0.5) * d);
        add_particle(s, id, x, 0.5 * d, rho_p);
        add_contact(s, id, below, x, {{0, 0, d}}, {{0, 0, m * g * (n_layers - l)}}, 0.5 * d);
        below = id++;
      }
    }
  }
  return s;
}



CGSettings settings_for(double wedge_deg, double R_i, double R_o, double H)
{
  CGSettings st;
  st.width                      = d;
  st.wedge_angle                = wedge_deg * M_PI / 180.0;
  st.grid                       = {R_i, R_o, 0.0, H, 47, 47};
  st.material.particle_diameter = d;
  st.material.particle_density  = rho_p;
  st.material.gravity           = g;
  return st;
}
} // namespace



// sigma_zz = -rho_b g (H - z) (tension positive) with rho_b the coarse-grained bulk density,
// within 2% away from the walls, bottom and surface; full cell, where rho_b must also match
// the lattice value m / d^3 within 2%.
TEST(CoarseGraining, StaticBedIsLithostaticFullCell)
{
  const double  R_i = 0.02, R_o = 0.06;
  const int     N = 20;
  const double  H = N * d;
  CoarseGrainer cg(settings_for(360.0, R_i, R_o, H));
  cg.add(static_bed(360.0, R_i, R_o, N));
  const CGFields f = cg.fields();

  const double rho_lattice = rho_p * M_PI / 6.0; // m / d^3
  double       worst = 0.0, worst_rho = 0.0;
  int          checked = 0;
  for (const CGNode &n : f.nodes)
  {
    if (n.r < R_i + 3 * d || n.r > R_i + 18 * d - 3 * d || n.z < 3 * d || n.z > H - 3 * d)
      continue;
    const double expected = -n.density * g * (H - n.z);
    worst                 = std::max(worst, std::abs(n.stress[component::zz] / expected - 1.0));
    worst_rho             = std::max(worst_rho, std::abs(n.density / rho_lattice - 1.0));
    EXPECT_NEAR(n.stress[component::rr], 0.0, 1e-9 * std::abs(expected));
    EXPECT_NEAR(n.kinetic_stress[component::zz], 0.0, 1e-12);
    ++checked;
  }
  EXPECT_GT(checked, 100);
  EXPECT_LT(worst, 0.02) << "sigma_zz vs rho_b g (H - z)";
  EXPECT_LT(worst_rho, 0.02) << "bulk density vs lattice";
  std::cout << "static bed (360 deg): max rel. error sigma_zz " << worst << ", rho_b " << worst_rho
            << " over " << checked << " nodes\n";
}



// The 30 degree wedge: the 1/(theta_w R) normalisation makes the same local balance hold.
TEST(CoarseGraining, StaticBedIsLithostaticWedge)
{
  const double  R_i = 0.04, R_o = 0.10;
  const int     N = 16;
  const double  H = N * d;
  CoarseGrainer cg(settings_for(30.0, R_i, R_o, H));
  cg.add(static_bed(30.0, R_i, R_o, N));
  const CGFields f       = cg.fields();
  double         worst   = 0.0;
  int            checked = 0;
  for (const CGNode &n : f.nodes)
  {
    if (n.r < R_i + 3 * d || n.r > R_i + 27 * d - 3 * d || n.z < 3 * d || n.z > H - 3 * d)
      continue;
    worst = std::max(worst, std::abs(n.stress[component::zz] / (-n.density * g * (H - n.z)) - 1.0));
    ++checked;
  }
  EXPECT_GT(checked, 100);
  EXPECT_LT(worst, 0.02);
  std::cout << "static bed (30 deg): max rel. error sigma_zz " << worst << "\n";
}



namespace
{
dem::Snapshot random_particles(int              n,
                               double           R_a,
                               double           R_b,
                               double           z_a,
                               double           z_b,
                               double           wedge_deg,
                               const dem::Vec3 &v_cyl,
                               unsigned         seed)
{
  dem::Snapshot s;
  s.geometry.wedge_angle = wedge_deg;
  std::mt19937                           gen(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < n; ++k)
  {
    const double    r = std::sqrt(R_a * R_a + u(gen) * (R_b * R_b - R_a * R_a));
    const double    t = u(gen) * wedge_deg * M_PI / 180.0, z = z_a + u(gen) * (z_b - z_a);
    const double    c = std::cos(t), sn = std::sin(t);
    const dem::Vec3 v{{c * v_cyl[0] - sn * v_cyl[1], sn * v_cyl[0] + c * v_cyl[1], v_cyl[2]}};
    add_particle(s, k, cartesian(r, t, z), (0.25 + 0.5 * u(gen)) * d, rho_p, 0, v);
  }
  return s;
}
} // namespace



// A uniform velocity (in cylindrical components) is recovered exactly, with no kinetic stress
// and no vertical or radial gradients.
TEST(CoarseGraining, UniformVelocityRecoveredExactly)
{
  const dem::Vec3 v{{0.01, 0.02, -0.005}};
  CoarseGrainer   cg(settings_for(30.0, 0.04, 0.10, 0.04));
  cg.add(random_particles(3000, 0.04, 0.10, 0.0, 0.04, 30.0, v, 1));
  cg.add(random_particles(3000, 0.04, 0.10, 0.0, 0.04, 30.0, v, 2));
  const CGFields f     = cg.fields();
  int            valid = 0;
  for (const CGNode &n : f.nodes)
  {
    if (!n.valid)
      continue;
    ++valid;
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(n.velocity[a], v[a], 1e-13);
    EXPECT_NEAR(n.kinetic_stress[component::rr], 0.0, 1e-12);
    EXPECT_NEAR(n.kinetic_stress[component::rt], 0.0, 1e-12);
    EXPECT_NEAR(n.strain_rate[component::zz], 0.0, 1e-9);
    EXPECT_NEAR(n.strain_rate[component::tz], 0.0, 1e-9);
    EXPECT_NEAR(n.strain_rate[component::tt], v[0] / n.r, 1e-12); // u_r / r
  }
  EXPECT_EQ(valid, 47 * 47);
}



// Integral of the density over the wedge volume = total mass, for both kernels.
TEST(CoarseGraining, MassIsConserved)
{
  for (const auto type : {Kernel::Type::gaussian, Kernel::Type::lucy})
  {
    CGSettings st = settings_for(30.0, 0.03, 0.11, 0.05);
    st.kernel     = type;
    st.grid.n_r   = 121;
    st.grid.n_z   = 81;
    CoarseGrainer cg(st);
    // Particles at least one support radius inside the grid.
    const double cut = Kernel(type, d).cutoff();
    cg.add(random_particles(2000, 0.03 + cut, 0.11 - cut, cut, 0.05 - cut, 30.0, {{0, 0, 0}}, 7));
    const CGFields f        = cg.fields();
    const Grid    &G        = f.grid;
    double         integral = 0.0;
    for (unsigned kz = 0; kz < G.n_z; ++kz)
      for (unsigned kr = 0; kr < G.n_r; ++kr)
      {
        const double w =
            (kr == 0 || kr + 1 == G.n_r ? 0.5 : 1.0) * (kz == 0 || kz + 1 == G.n_z ? 0.5 : 1.0);
        integral += w * f.at(kr, kz).density * st.wedge_angle * G.r(kr) * G.dr() * G.dz();
      }
    EXPECT_NEAR(integral / f.total_mass, 1.0, 2e-3)
        << (type == Kernel::Type::gaussian ? "gaussian" : "lucy");
    std::cout << "mass conservation: integral/total - 1 = " << integral / f.total_mass - 1.0
              << "\n";
  }
}



// Two particles stacked vertically with a repulsive force F: at nodes whose support contains
// the whole branch, sigma_zz = -F d / (theta_w R) C exp(-dr^2/2w^2) (w sqrt(pi/2)/d)
// [erf((Z - z_j)/(sqrt 2 w)) - erf((Z - z_j - d)/(sqrt 2 w))].
TEST(CoarseGraining, ContactStressLineIntegralTwoParticles)
{
  const double r0 = 0.0605, t0 = 0.2, zj = 0.010, F = 0.37;
  CGSettings   st          = settings_for(30.0, 0.04, 0.08, 0.03);
  st.line_points_per_width = 400;
  st.cutoff_widths         = 6.0; // the whole branch inside the support of the checked nodes
  CoarseGrainer   cg(st);
  dem::Snapshot   s;
  const dem::Vec3 xj = cartesian(r0, t0, zj), xi = cartesian(r0, t0, zj + d);
  add_particle(s, 1, xj, 0.5 * d, rho_p);
  add_particle(s, 2, xi, 0.5 * d, rho_p);
  add_contact(s, 2, 1, xi, {{0, 0, d}}, {{0, 0, F}}, 0.5 * d);
  cg.add(s);
  const CGFields f = cg.fields();
  const double   w = d, C = 1.0 / (2 * M_PI * w * w * (1 - std::exp(-18.0)));
  int            checked = 0;
  for (const CGNode &n : f.nodes)
  {
    const double dr = n.r - r0;
    if (std::hypot(dr, n.z - zj - 0.5 * d) > 2 * d)
      continue;
    const double integral = C * std::exp(-dr * dr / (2 * w * w)) * w * std::sqrt(M_PI / 2) / d *
                            (std::erf((n.z - zj) / (std::sqrt(2.0) * w)) -
                             std::erf((n.z - zj - d) / (std::sqrt(2.0) * w)));
    const double expected = -F * d * integral / (st.wedge_angle * n.r);
    EXPECT_NEAR(n.contact_stress[component::zz], expected, 1e-5 * std::abs(expected));
    EXPECT_NEAR(n.contact_stress[component::rr], 0.0, 1e-12 * std::abs(expected));
    ++checked;
  }
  EXPECT_GT(checked, 10);
}



// The volume integral of tr(sigma_c) is -f . b for an oblique contact with a tangential force,
// and -f . (x_i - c) for a particle touching a fixed wall particle (integrated from the contact
// point only).
TEST(CoarseGraining, ContactStressVolumeIntegral)
{
  CGSettings st = settings_for(30.0, 0.03, 0.09, 0.04);
  st.grid.n_r   = 161;
  st.grid.n_z   = 121;
  for (const bool wall : {false, true})
  {
    CoarseGrainer   cg(st);
    dem::Snapshot   s;
    const dem::Vec3 xi = cartesian(0.06, 0.25, 0.02);
    const dem::Vec3 b{{0.0011, -0.0012, 0.0015}};
    const double    l = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    const dem::Vec3 xj{{xi[0] - b[0], xi[1] - b[1], xi[2] - b[2]}};
    const dem::Vec3 force{{0.2, 0.05, 0.3}};
    add_particle(s, 1, xj, 0.5 * l, rho_p, wall ? dem::particle_flags::fixed : 0);
    add_particle(s, 2, xi, 0.5 * l, rho_p);
    add_contact(s, 2, 1, xi, b, force, 0.5 * l);
    cg.add(s);
    const CGFields f        = cg.fields();
    const Grid    &G        = f.grid;
    double         integral = 0.0;
    for (unsigned kz = 0; kz < G.n_z; ++kz)
      for (unsigned kr = 0; kr < G.n_r; ++kr)
      {
        const auto &n = f.at(kr, kz);
        integral += (n.contact_stress[0] + n.contact_stress[1] + n.contact_stress[2]) *
                    st.wedge_angle * n.r * G.dr() * G.dz();
      }
    const double fb       = force[0] * b[0] + force[1] * b[1] + force[2] * b[2];
    const double expected = wall ? -0.5 * fb : -fb; // contact point at the middle of the branch
    EXPECT_NEAR(integral, expected, 1e-4 * std::abs(expected)) << (wall ? "wall" : "pair");
  }
}



namespace
{
// The Float64 values of the DataArray named @p name in a .vti text.
std::vector<double> vti_array(const std::string &vti, const std::string &name)
{
  const auto tag = vti.find("Name=\"" + name + "\"");
  EXPECT_NE(tag, std::string::npos) << name;
  const auto  begin = vti.find('>', tag) + 1;
  const auto  end   = vti.find("</DataArray>", begin);
  std::string text  = vti.substr(begin, end - begin);
  text.erase(
      std::remove_if(text.begin(), text.end(), [](unsigned char c) { return std::isspace(c); }),
      text.end());
  const auto    bytes   = dealii::Utilities::decode_base64(text);
  std::uint32_t n_bytes = 0;
  std::memcpy(&n_bytes, bytes.data(), sizeof n_bytes);
  EXPECT_EQ(bytes.size(), sizeof n_bytes + n_bytes) << name;
  std::vector<double> values(n_bytes / sizeof(double));
  std::memcpy(values.data(), bytes.data() + sizeof n_bytes, n_bytes);
  return values;
}
} // namespace

// cg_fields.vti keeps every value exactly, and an undefined value stays NaN (the legacy VTK file
// it replaces wrote 0, indistinguishable from a real zero stress).
TEST(CoarseGraining, VtiKeepsValuesAndNaN)
{
  CGFields f;
  f.grid.n_r   = 3;
  f.grid.n_z   = 2;
  f.grid.r_min = 0.02;
  f.grid.r_max = 0.04;
  f.grid.z_max = 0.01;
  f.nodes.resize(6);
  for (std::size_t i = 0; i < f.nodes.size(); ++i)
  {
    f.nodes[i].valid    = true;
    f.nodes[i].friction = 0.1 + i / 3.0;
    f.nodes[i].velocity = {{1e-3 * i, -2e-3 * i, 0.5 + i}};
  }
  f.nodes[4].friction   = std::numeric_limits<double>::quiet_NaN();
  const std::string vti = cg_fields_vti(f);
  EXPECT_NE(vti.find("WholeExtent=\"0 2 0 1 0 0\""), std::string::npos);
  const auto mu = vti_array(vti, "mu");
  ASSERT_EQ(mu.size(), 6u);
  for (std::size_t i = 0; i < mu.size(); ++i)
    if (i == 4)
      EXPECT_TRUE(std::isnan(mu[i]));
    else
      EXPECT_EQ(mu[i], 0.1 + i / 3.0);       // bit for bit
  const auto v = vti_array(vti, "velocity"); // (u_r, u_z, u_theta): the r-z plane first
  ASSERT_EQ(v.size(), 18u);
  EXPECT_EQ(v[3 * 5 + 0], 5e-3);
  EXPECT_EQ(v[3 * 5 + 1], 0.5 + 5);
  EXPECT_EQ(v[3 * 5 + 2], -1e-2);
}
