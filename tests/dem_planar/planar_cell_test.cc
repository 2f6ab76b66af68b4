// The planar (linear) split-bottom cell of thesis Fig. 6.1 / Table 6.1: the two bottom halves
// move at +-v/2, contacts and bridges survive the periodic y boundary, liquid is conserved in a
// sheared run with migration, and the planar coarse-graining of a settled bed gives the
// lithostatic stress and the liquid content exactly.
#include "dem_calibration/calibration/coarse_graining.h"
#include "dem_calibration/dem/simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace granflow::dem;

namespace
{
constexpr double d = 2.2e-3;

// A small planar cell: 10 d wide, 6 d periodic length (> 2 x the interaction reach), 3 d fill
// height (~200 particles).
DemParameters small_cell()
{
  DemParameters p;
  p.geometry                  = "planar split bottom";
  p.min_diameter              = 0.9 * d;
  p.max_diameter              = 1.1 * d;
  p.box_x                     = 10 * d;
  p.box_y                     = 6 * d;
  p.fill_height               = 3 * d;
  p.split_velocity            = 0.05;
  p.gravity                   = 10;
  p.contact.normal_damping    = 5e-3; // settles fast
  p.contact.adhesion          = AdhesionModel::willett;
  p.contact.surface_tension   = 0.0101;
  p.contact.liquid_migration  = true;
  p.contact.max_bridge_volume = 0.006 * d * d * d;
  p.initial_film_volume       = 50e-12;
  p.threads                   = 2;
  p.seed                      = 5;
  return p;
}

// Pour and relax (dry), as the preparation of DemRun does.
void settle(Engine &e)
{
  for (int k = 0; k < 400; ++k)
  {
    e.run(500);
    const auto en = e.energy();
    if (e.time() > 0.1 && en.kinetic + en.rotational < 1e-6 * en.gravitational)
      return;
  }
  FAIL() << "the small planar cell did not settle";
}
} // namespace

TEST(DemPlanarCell, BottomHalvesAndSideWallsMoveAtPlusMinusHalfV)
{
  const DemParameters p = small_cell();
  Engine              e(1);
  build_system(e, p);
  e.set_time_step(choose_time_step(e, p));
  const double v = p.split_velocity;
  // particles are re-sorted by cell at list builds: key the start positions by id
  std::vector<V3> start(e.size());
  for (std::size_t i = 0; i < e.size(); ++i)
    start[e.id[i]] = e.position[i];
  e.walls_moving = true;
  e.run(200);
  const double t        = 200 * e.dt();
  std::size_t  n_bottom = 0, n_side = 0;
  for (std::size_t i = 0; i < e.size(); ++i)
  {
    if (!(e.flags[i] & particle_flags::fixed))
      continue;
    const double x    = e.position[i].x;
    const double sign = x > 0 ? 1.0 : -1.0;
    // positive half: flag rotating (moves at +v/2), negative half: counter_moving (-v/2)
    EXPECT_EQ(bool(e.flags[i] & particle_flags::rotating), x > 0) << i;
    EXPECT_EQ(bool(e.flags[i] & particle_flags::counter_moving), x < 0) << i;
    EXPECT_DOUBLE_EQ(e.velocity[i].y, sign * 0.5 * v);
    EXPECT_EQ(e.velocity[i].x, 0.0);
    EXPECT_EQ(e.velocity[i].z, 0.0);
    // displacement +-v t / 2 in y (modulo the periodic length: no list build wrapped it yet
    // unless it crossed, so compare modulo L_y)
    double dy = e.position[i].y - start[e.id[i]].y - sign * 0.5 * v * t;
    dy -= p.box_y * std::round(dy / p.box_y);
    EXPECT_NEAR(dy, 0.0, 1e-12);
    EXPECT_EQ(e.position[i].x, start[e.id[i]].x);
    if (e.position[i].z < 0)
      ++n_bottom;
    else
      ++n_side;
  }
  EXPECT_GT(n_bottom, 50u);
  EXPECT_GT(n_side, 50u);
  // the side walls stand at x = -+L_x/2 (surfaces), the bottom covers the whole width
  double x_min = 1, x_max = -1;
  for (std::size_t i = 0; i < e.size(); ++i)
    if ((e.flags[i] & particle_flags::fixed) && e.position[i].z > 0)
    {
      x_min = std::min(x_min, e.position[i].x - e.radius[i]);
      x_max = std::max(x_max, e.position[i].x + e.radius[i]);
    }
  EXPECT_NEAR(x_min, -0.5 * p.box_x, 2 * p.max_diameter);
  EXPECT_NEAR(x_max, 0.5 * p.box_x, 2 * p.max_diameter);
}

TEST(DemPlanarCell, ContactAndBridgeSurviveThePeriodicBoundary)
{
  // Two touching wet particles straddle y = L_y and drift together across it: the pair keeps
  // its tangential spring, its bridge volume and its state; no rupture, no second formation.
  Engine e(1);
  e.contact.normal_damping    = 0;
  e.contact.adhesion          = AdhesionModel::willett;
  e.contact.surface_tension   = 0.0101;
  e.contact.liquid_migration  = true;
  e.contact.max_bridge_volume = 64e-12;
  e.gravity                   = {0, 0, 0};
  const double L = 10 * d, r = 0.5 * d;
  e.periodicity.kind     = Periodicity::Kind::box;
  e.periodicity.length   = {{0, L, 0}};
  e.periodicity.periodic = {{false, true, false}};
  e.periodicity.setup();
  const double drift = 0.02; // m/s in +y
  // a: just below L_y, b: its partner across the boundary (image distance 2 r - 1e-6)
  const std::size_t a = e.add_particle({0, L - 0.6 * r, 0}, r, 0, {0, drift, 0}, {0, 0, 3.0});
  const std::size_t b =
      e.add_particle({0, 1.4 * r - 1e-6 - L + L, 0}, r, 0, {0, drift, 0}, {0, 0, -3.0});
  (void)a;
  (void)b;
  e.set_films(20e-12);
  e.set_time_step(1e-6);
  e.step();
  ASSERT_EQ(e.liquid_events().formations, 1u);
  auto bridge_state = [&]
  {
    for (std::size_t i = 0; i < e.size(); ++i)
      for (std::uint32_t k = e.first[i]; k < e.first[i + 1]; ++k)
        if (e.pairs[k].state & Engine::wet)
          return std::make_pair(e.pairs[k].bridge, e.pairs[k].state);
    return std::make_pair(-1.0, std::uint8_t(0));
  };
  const auto before = bridge_state();
  const auto l0     = e.liquid();
  EXPECT_NEAR(before.first, 40e-12, 1e-24);
  bool crossed = false;
  for (int k = 0; k < 2000 && !crossed; ++k)
  {
    e.run(50);
    const std::size_t ia = e.index_of(0);
    crossed              = e.position[ia].y < 0.5 * L; // a was wrapped to the bottom of the box
  }
  ASSERT_TRUE(crossed);
  e.run(500);
  const auto after = bridge_state();
  EXPECT_EQ(after.first, before.first); // bridge volume kept exactly
  EXPECT_TRUE(after.second & Engine::touching);
  EXPECT_EQ(e.liquid_events().formations, 1u);
  EXPECT_EQ(e.liquid_events().ruptures, 0u);
  const auto l1 = e.liquid();
  EXPECT_EQ(l1.first + l1.second, l0.first + l0.second);
  // the rolling pair is held together by the bridge (spins opposite: their tangential spring is
  // loaded and carried across the boundary); the gap is still closed
  const std::size_t ia = e.index_of(0), ib = e.index_of(1);
  double            dy = e.position[ib].y - e.position[ia].y;
  dy -= L * std::round(dy / L);
  EXPECT_LT(std::abs(dy), 2 * r);
}

TEST(DemPlanarCell, LiquidConservedInAShortShearedRunWithMigration)
{
  const std::string dir = std::filesystem::temp_directory_path().string() + "/granflow_planar_" +
                          std::to_string(::getpid());
  DemParameters p          = small_cell();
  p.output_directory       = dir;
  p.end_time               = 0.3;
  p.snapshot_interval      = 0.1;
  p.checkpoint_interval    = 0;
  p.min_preparation_time   = 0.05;
  p.relaxation_ratio       = 1e-3;
  p.contact.normal_damping = 5e-3;
  DemRun     run(p);
  const auto json = run.run(false);
  auto       get  = [&](const std::string &key)
  {
    const auto at = json.find("\"" + key + "\"");
    EXPECT_NE(at, std::string::npos) << key;
    return std::stod(json.substr(json.find(':', at) + 1));
  };
  const double start = get("total_liquid_start_m3"), end = get("total_liquid_end_m3");
  EXPECT_NEAR(start, p.initial_film_volume * get("particles"), 1e-9 * start);
  EXPECT_LT(std::abs(end - start), 1e-12 * start);
  EXPECT_GT(get("bridge_ruptures"), 20);
  EXPECT_EQ(get("lost_particles"), 0);
  // the snapshots carry the planar geometry
  const Snapshot s = read_snapshot_hdf5(dir + "/snapshots/snapshot_000001.h5");
  EXPECT_EQ(s.geometry.type, "planar split bottom");
  EXPECT_DOUBLE_EQ(s.geometry.split_velocity, p.split_velocity);
  EXPECT_DOUBLE_EQ(s.geometry.box_y, p.box_y);
  std::filesystem::remove_all(dir);
}

TEST(DemPlanarCoarseGraining, SettledBedGivesLithostaticStressAndTheLiquidContent)
{
  DemParameters p            = small_cell();
  p.box_x                    = 12 * d;
  p.fill_height              = 5 * d;
  p.contact.adhesion         = AdhesionModel::none;
  p.contact.liquid_migration = false;
  p.contact.sliding_friction = 0.3;
  Engine e(2);
  build_system(e, p);
  e.set_time_step(choose_time_step(e, p));
  settle(e);
  const double Vf = 30e-12;
  e.set_films(Vf); // uniform films, no bridges: Q = n V_f
  e.run(1);
  Snapshot s;
  s.geometry = p.cell_geometry();
  e.fill_snapshot(s);

  granflow::calibration::CGSettings cg;
  cg.planar         = true;
  cg.planar_length  = p.box_y;
  cg.split_velocity = p.split_velocity;
  cg.width          = 0.5 * d;
  cg.grid.r_min     = -0.5 * p.box_x - 4 * d;
  cg.grid.r_max     = 0.5 * p.box_x + 4 * d;
  cg.grid.z_min     = -4 * d;
  cg.grid.z_max     = 10 * d;
  cg.grid.n_r       = 113;
  cg.grid.n_z       = 99;
  granflow::calibration::CoarseGrainer grainer(cg);
  grainer.add(s);
  const auto f = grainer.fields();
  ASSERT_TRUE(f.planar);

  // 1. liquid: Q = liquid_films exactly n V_f at every node, and int Q dx dz L_y = total
  double total_film = 0, free_mass = 0;
  for (std::size_t i = 0; i < e.size(); ++i)
    if (!(e.flags[i] & particle_flags::fixed))
      total_film += e.film[i], free_mass += e.mass[i];
  double       integral = 0, mass = 0;
  const double cell = f.grid.dr() * f.grid.dz();
  for (const auto &n : f.nodes)
  {
    EXPECT_NEAR(n.liquid_films, n.number_density * Vf, 1e-9 * n.number_density * Vf + 1e-300);
    EXPECT_EQ(n.liquid_bridges, 0.0);
    integral += n.liquid_films * cell * p.box_y;
    mass += n.density * cell * p.box_y;
  }
  // 1e-4: the node sum samples the truncated Gaussian at 0.36 w spacing (seen: 1.3e-5)
  EXPECT_NEAR(integral / total_film, 1.0, 1e-4);
  EXPECT_NEAR(mass / free_mass, 1.0, 1e-4);

  // 2. lithostatic: sigma_zz(x = 0, z) = -g int_z^top rho dz' (tension positive) in the bulk
  //    (more than 1 d from the bottom and the surface; x-averaged over the middle 6 d)
  auto row_mean = [&](unsigned int kz, auto value)
  {
    double sum = 0;
    int    m   = 0;
    for (unsigned int kx = 0; kx < f.grid.n_r; ++kx)
      if (std::abs(f.grid.r(kx)) <= 3 * d)
        sum += value(f.at(kx, kz)), ++m;
    return sum / m;
  };
  const double        dz         = f.grid.dz();
  double              top_weight = 0; // g int_z^top rho dz, accumulated from the top down
  std::vector<double> weight(f.grid.n_z);
  for (unsigned int kz = f.grid.n_z; kz-- > 0;)
  {
    weight[kz] = top_weight;
    top_weight += p.gravity * row_mean(kz, [](const auto &n) { return n.density; }) * dz;
  }
  int checked = 0;
  for (unsigned int kz = 0; kz < f.grid.n_z; ++kz)
  {
    const double z = f.grid.z(kz);
    if (z < 1.5 * d || z > 3.0 * d)
      continue;
    const double szz = row_mean(kz, [](const auto &n) { return n.stress[2]; });
    // trapezoid correction: half of this row belongs above z
    const double w =
        weight[kz] + 0.5 * p.gravity * row_mean(kz, [](const auto &n) { return n.density; }) * dz;
    EXPECT_NEAR(-szz / w, 1.0, 0.1) << "z = " << z;
    ++checked;
  }
  EXPECT_GE(checked, 5);
}

// The liquid carried by the particles puts films at the centres and each bridge half at each
// partner's centre (liquid_bridges stays at the contact point): with a kernel too narrow to
// reach from one particle to the other, carried / number density at a centre is exactly that
// particle's film plus half its bridge, and the integral is the total liquid.
TEST(DemPlanarCoarseGraining, CarriedLiquidSplitsEachBridgeBetweenItsPartners)
{
  Snapshot s;
  s.geometry.type  = "planar split bottom";
  s.geometry.box_y = 6 * d;
  s.resize_particles(2);
  const double film[2] = {20e-12, 5e-12}, Vb = 30e-12;
  for (std::size_t k = 0; k < 2; ++k)
  {
    s.id[k]          = static_cast<std::int64_t>(k + 1);
    s.position[k]    = {{(k == 0 ? -0.5 : 0.5) * d, 3 * d, 3 * d}};
    s.radius[k]      = 0.5 * d;
    s.mass[k]        = 2000 * M_PI / 6 * d * d * d;
    s.film_volume[k] = film[k];
  }
  s.resize_contacts(1);
  s.contact_i[0]     = 1;
  s.contact_j[0]     = 2;
  s.contact_point[0] = {{0, 3 * d, 3 * d}};
  s.branch[0]        = {{-d, 0, 0}};
  s.bridge_volume[0] = Vb;
  s.wet[0]           = 1;

  granflow::calibration::CGSettings cg;
  cg.planar              = true;
  cg.planar_length       = s.geometry.box_y;
  cg.skip_contact_stress = true;
  cg.width               = 0.15 * d; // cutoff 3 w = 0.45 d < d / 2: a centre sees one particle
  cg.grid.r_min          = -2 * d;
  cg.grid.r_max          = 2 * d;
  cg.grid.z_min          = 1 * d;
  cg.grid.z_max          = 5 * d;
  cg.grid.n_r            = 81; // 0.05 d spacing: the centres and the contact point are nodes
  cg.grid.n_z            = 81;
  granflow::calibration::CoarseGrainer grainer(cg);
  grainer.add(s);
  const auto f = grainer.fields();

  double carried = 0, bridges = 0;
  for (const auto &n : f.nodes)
  {
    carried += n.liquid_carried * f.grid.dr() * f.grid.dz() * s.geometry.box_y;
    bridges += n.liquid_bridges * f.grid.dr() * f.grid.dz() * s.geometry.box_y;
  }
  // 2e-3: node sums of the truncated kernel at 0.33 w spacing (seen: 8e-4 for the bridge)
  EXPECT_NEAR(carried / (film[0] + film[1] + Vb), 1.0, 2e-3);
  EXPECT_NEAR(bridges / Vb, 1.0, 2e-3);
  const auto &a = f.at(30, 40), &b = f.at(50, 40), &c = f.at(40, 40); // x = -d/2, d/2, 0
  ASSERT_NEAR(a.r, -0.5 * d, 1e-12);
  ASSERT_NEAR(b.r, 0.5 * d, 1e-12);
  EXPECT_NEAR(a.liquid_carried / a.number_density, film[0] + 0.5 * Vb, 1e-9 * Vb);
  EXPECT_NEAR(b.liquid_carried / b.number_density, film[1] + 0.5 * Vb, 1e-9 * Vb);
  EXPECT_EQ(c.liquid_carried, 0.0); // 0.5 d from both centres: beyond the cutoff
  EXPECT_GT(c.liquid_bridges, 0.0); // the bridge itself sits at the contact point
}
