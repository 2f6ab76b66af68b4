// Adhesion laws (Willett, linear), liquid migration bookkeeping and the periodic wedge.
#include "dem_calibration/dem/engine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace granflow::dem;

namespace
{
constexpr double r1 = 1.0e-3, r2 = 1.3e-3;

ContactParameters willett()
{
  ContactParameters c;
  c.normal_damping       = 0;
  c.tangential_stiffness = 0;
  c.adhesion             = AdhesionModel::willett;
  c.surface_tension      = 0.02;
  c.contact_angle        = 20 * M_PI / 180;
  c.bridge_volume        = 75e-12;
  return c;
}

// A fixed particle 0 and a free particle 1 on the x axis; force_at(S) places particle 1 at
// the surface gap S (the integrator would move it, so it is put back every step) and returns
// the force on it towards particle 0 (attraction > 0).
class PairProbe
{
public:
  PairProbe(const ContactParameters &c, const double initial_gap)
      : e(1)
  {
    e.contact = c;
    e.gravity = {0, 0, 0};
    e.add_particle({0, 0, 0}, r1, particle_flags::fixed);
    e.add_particle({r1 + r2 + initial_gap, 0, 0}, r2);
    e.skin = 4e-3;
    e.set_time_step(1e-7);
  }
  double force_at(const double S)
  {
    const std::size_t b = e.index_of(1);
    e.position[b]       = {r1 + r2 + S, 0, 0};
    e.velocity[b]       = {};
    e.force[b]          = {}; // no half kick: the particle stays where we put it
    e.step();
    return -e.force[e.index_of(1)].x;
  }

private:
  Engine e;
};
} // namespace

TEST(DemLiquidBridge, WillettForceRuptureAndHysteresis)
{
  // fixed particles never interact, so make the pair one wall and one free particle that we
  // place by hand (the integrator would move it: undo with the reference each step)
  const ContactParameters c = willett();
  PairProbe               probe(c, 2e-4);
  auto                    force_at = [&](double S) { return probe.force_at(S); };
  const double            reff     = 2 * r1 * r2 / (r1 + r2);
  const double            fmax = 2 * M_PI * reff * c.surface_tension * std::cos(c.contact_angle);
  const double            Sc   = (1 + c.contact_angle / 2) * std::cbrt(c.bridge_volume);
  // approach: no force before contact (no bridge yet)
  EXPECT_EQ(force_at(1e-4), 0.0);
  EXPECT_EQ(force_at(1e-6), 0.0);
  // contact: repulsion k delta minus f_max
  const double delta = 1e-6;
  EXPECT_NEAR(force_at(-delta), fmax - c.normal_stiffness * delta, 1e-12);
  // separation: Willett decay (Eq. 5.1 with S' = S sqrt(r_eff / V_b))
  for (const double S : {1e-6, 1e-5, 1e-4, 0.5 * Sc, 0.999 * Sc})
  {
    const double s = S * std::sqrt(reff / c.bridge_volume);
    EXPECT_NEAR(force_at(S), fmax / (1 + 1.05 * s + 2.5 * s * s), 1e-12 * fmax) << S;
  }
  // rupture exactly at S_c, and no force on re-approach until contact
  EXPECT_EQ(force_at(Sc * (1 + 1e-9)), 0.0);
  EXPECT_EQ(force_at(0.5 * Sc), 0.0);
  EXPECT_GT(force_at(-delta), 0.0);
}

TEST(DemLiquidBridge, LinearIrreversibleAdhesion)
{
  ContactParameters c;
  c.normal_damping            = 0;
  c.tangential_stiffness      = 0;
  c.adhesion                  = AdhesionModel::linear;
  c.linear_max_force          = 1e-4;
  c.linear_adhesive_stiffness = 0.5;
  PairProbe    probe(c, 1e-4);
  auto         force_at = [&](double S) { return probe.force_at(S); };
  const double Sc       = c.linear_max_force / c.linear_adhesive_stiffness; // Eq. 4.16
  EXPECT_EQ(force_at(0.5 * Sc), 0.0);                                       // approach: nothing
  EXPECT_NEAR(force_at(-1e-6), c.linear_max_force - c.normal_stiffness * 1e-6, 1e-15);
  for (const double S : {0.1 * Sc, 0.5 * Sc, 0.99 * Sc}) // Eq. 4.15, delta = -S
    EXPECT_NEAR(force_at(S), c.linear_max_force - c.linear_adhesive_stiffness * S, 1e-15);
  EXPECT_EQ(force_at(1.001 * Sc), 0.0);
  EXPECT_EQ(force_at(0.5 * Sc), 0.0);
}

namespace
{
/** A dense, shaken wet gas in a periodic box with liquid migration. */
void wet_gas(Engine &e, double vmax)
{
  e.gravity                   = {0, 0, 0};
  e.contact                   = willett();
  e.contact.normal_damping    = 1e-4;
  e.contact.sliding_friction  = 0.3;
  e.contact.liquid_migration  = true;
  e.contact.max_bridge_volume = vmax;
  e.contact.surface_tension   = 0.002;
  const double L              = 0.012;
  e.periodicity.kind          = Periodicity::Kind::box;
  e.periodicity.length        = {{L, L, L}};
  e.periodicity.periodic      = {{true, true, true}};
  e.periodicity.setup();
  std::mt19937_64                        rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const int                              m = 5;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < m; ++k)
        e.add_particle({(i + 0.5) * L / m, (j + 0.5) * L / m, (k + 0.5) * L / m},
                       0.9e-3 + 0.3e-3 * u(rng),
                       0,
                       {0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng)});
  e.set_time_step(e.smallest_collision_time() / 30);
}
} // namespace

TEST(DemLiquidMigration, TotalLiquidIsConservedOverManyEvents)
{
  Engine       e(2);
  const double vmax = 20e-12;
  wet_gas(e, vmax);
  e.set_films(50e-12);
  const auto   start = e.liquid();
  const double total = start.first + start.second;
  double       worst = 0, largest_bridge = 0;
  while (e.liquid_events().ruptures < 10000 && e.steps() < 400000)
  {
    e.run(200);
    const auto l = e.liquid();
    worst        = std::max(worst, std::abs(l.first + l.second - total) / total);
    for (const auto &p : e.pairs)
      largest_bridge = std::max(largest_bridge, p.bridge);
  }
  EXPECT_GE(e.liquid_events().ruptures, 10000u);
  EXPECT_GE(e.liquid_events().formations, 10000u);
  EXPECT_LT(worst, 1e-12);
  EXPECT_LE(largest_bridge, vmax * (1 + 1e-15)); // the V_max cap (Eqs. 5.4, 5.6)
  EXPECT_GT(e.liquid().second, 0.0);
}

// One rupture by hand (Eq. 5.6): A - B - C in a row, bridges A-B and B-C of volume V each.
// C is moved just beyond the rupture distance of B-C: half of V goes to B's other wet bridge
// (A-B: 1.5 V), half to C, which has no other bridge, as film (0.5 V); nothing else changes.
TEST(DemLiquidMigration, RuptureSplitsTheBridgeHalfToEachSide)
{
  Engine e(1);
  e.gravity                   = {0, 0, 0};
  e.contact                   = willett();
  e.contact.liquid_migration  = true;
  e.contact.max_bridge_volume = 200e-12;
  e.skin                      = 4e-3;
  const double x_B = r1 + r2 - 1e-7, x_C = x_B + r2 + r1 - 1e-7, V = 60e-12;
  e.add_particle({0, 0, 0}, r1);
  e.add_particle({x_B, 0, 0}, r2);
  e.add_particle({x_C, 0, 0}, r1);
  e.set_time_step(1e-7);
  e.step();
  ASSERT_EQ(e.set_bridges(2 * V), 2u);
  const double      Sc = (1 + e.contact.contact_angle / 2) * std::cbrt(V); // Eq. 5.3
  const std::size_t c  = e.index_of(2);
  e.position[c]        = {x_B + r2 + r1 + 1.2 * Sc, 0, 0};
  e.velocity[c]        = {};
  e.step();
  EXPECT_EQ(e.liquid_events().ruptures, 1u);
  std::size_t wet = 0;
  for (const auto &p : e.pairs)
    if (p.state & Engine::wet)
    {
      ++wet;
      EXPECT_NEAR(p.bridge, 1.5 * V, 1e-12 * V); // A-B
    }
  EXPECT_EQ(wet, 1u);
  EXPECT_NEAR(e.film[e.index_of(2)], 0.5 * V, 1e-12 * V);
  EXPECT_EQ(e.film[e.index_of(0)], 0.0);
  EXPECT_EQ(e.film[e.index_of(1)], 0.0);
}

TEST(DemLiquidMigration, InitialConditionsAandB)
{
  Engine e(1);
  wet_gas(e, 40e-12);
  e.run(10);
  const std::size_t n = e.n_free();
  e.set_films(50e-12); // A: everything in films
  auto a = e.liquid();
  EXPECT_NEAR(a.first, n * 50e-12, 1e-22);
  EXPECT_EQ(a.second, 0.0);
  const std::size_t bridges = e.set_bridges(n * 50e-12); // B: in bridges within rupture distance
  auto              b       = e.liquid();
  EXPECT_GT(bridges, 0u);
  EXPECT_NEAR(b.first + b.second, n * 50e-12, 1e-12 * n * 50e-12);
  // every bridge has the same volume, capped at V_max; the rest is spread evenly on the films
  double v = -1;
  for (const auto &p : e.pairs)
    if (p.state & Engine::wet)
    {
      if (v < 0)
        v = p.bridge;
      EXPECT_EQ(p.bridge, v);
    }
  EXPECT_LE(v, 40e-12);
}

namespace
{
Engine &wedge(Engine &e, double degrees)
{
  e.gravity                = {0, 0, 0};
  e.contact.normal_damping = 1e-3;
  e.periodicity.kind       = Periodicity::Kind::wedge;
  e.periodicity.angle      = degrees * M_PI / 180;
  e.periodicity.setup();
  return e;
}
} // namespace

TEST(DemPeriodicWedge, CrossingKeepsRadiusHeightAndSpeed)
{
  Engine e(1);
  wedge(e, 30);
  const double r = 0.05, a = 29.9 * M_PI / 180;
  e.add_particle({r * std::cos(a), r * std::sin(a), 0.01},
                 1e-3,
                 0,
                 {-2 * std::sin(a), 2 * std::cos(a), 0.1},
                 {1, 2, 3});
  e.step();
  e.run(300); // crosses theta = 30 deg and re-enters at 0
  const V3     x     = e.position[0];
  const double theta = std::atan2(x.y, x.x);
  EXPECT_GE(theta, 0.0);
  EXPECT_LT(theta, 30 * M_PI / 180);
  // straight flight: r grows as sqrt(r^2 + (v t)^2); compare with the unfolded trajectory
  const double t  = e.time();
  const double ru = std::hypot(r, 2 * t);
  EXPECT_NEAR(std::hypot(x.x, x.y), ru, 1e-12);
  EXPECT_NEAR(x.z, 0.01 + 0.1 * t, 1e-12);
  EXPECT_NEAR(std::sqrt(dot(e.velocity[0], e.velocity[0])), std::sqrt(4 + 0.01), 1e-12);
  EXPECT_NEAR(std::sqrt(dot(e.angular_velocity[0], e.angular_velocity[0])), std::sqrt(14.0), 1e-12);
  EXPECT_NEAR(e.angular_velocity[0].z, 3, 1e-12); // spin rotated about z with the particle
}

// A rotating wall particle (bottom or outer wall of the wedge cell) moves on its circle
// R_z(Omega t) x_ref and is folded back by the wedge angle at the list builds after it crossed
// theta = phi_w: at every step its polar angle is (theta_0 + Omega t) modulo phi_w (up to the
// skin it may run ahead of a list build), its radius and height are unchanged, and its
// velocity is Omega e_z x x of the folded position. Unfolded without the wrap, it would leave
// the wedge and no longer meet the particles it should.
TEST(DemPeriodicWedge, RotatingWallParticlesWrapAcrossThePlanes)
{
  Engine e(1);
  wedge(e, 30);
  const double phi_w = 30 * M_PI / 180, r = 0.05, theta0 = 29.9 * M_PI / 180, Omega = 2.0;
  e.add_particle({r * std::cos(theta0), r * std::sin(theta0), 0.003},
                 1e-3,
                 particle_flags::fixed | particle_flags::rotating);
  e.wall_motion.angular_velocity = Omega;
  e.walls_moving                 = true;
  e.set_time_step(1e-5);
  bool wrapped = false;
  for (int s = 0; s < 600; ++s)
  {
    e.step();
    const V3     x        = e.position[0];
    const double theta    = std::atan2(x.y, x.x);
    const double expected = theta0 + Omega * e.time();
    // the folded angle differs from the unfolded one by a whole number of wedge angles
    const double turns = (expected - theta) / phi_w;
    ASSERT_NEAR(turns, std::round(turns), 1e-9) << "step " << s;
    ASSERT_GT(theta, -1e-12);
    ASSERT_LT(theta, phi_w + e.skin / r);
    wrapped = wrapped || std::round(turns) == 1;
    EXPECT_NEAR(std::hypot(x.x, x.y), r, 1e-12);
    EXPECT_EQ(x.z, 0.003);
    const V3 v = e.velocity[0];
    EXPECT_NEAR(v.x, -Omega * x.y, 1e-12);
    EXPECT_NEAR(v.y, Omega * x.x, 1e-12);
  }
  // 600 steps turn it by 0.69 deg: past the plane at 30 deg, and folded back near 0
  EXPECT_TRUE(wrapped);
  EXPECT_LT(std::atan2(e.position[0].y, e.position[0].x), 1 * M_PI / 180);
}

TEST(DemPeriodicWedge, ContactAcrossThePlaneEqualsContactInside)
{
  // the same colliding pair (with friction, so the spring matters), once straddling theta = 0
  // and once in the middle of the wedge: the forces agree after rotating by the angle
  auto run = [](double centre)
  {
    Engine e(1);
    wedge(e, 30);
    e.contact.sliding_friction = 0.5;
    const double r = 0.04, h = 1.05e-3;
    const V3     c{r * std::cos(centre), r * std::sin(centre), 0};
    const V3     t{-std::sin(centre), std::cos(centre), 0}; // tangential direction at centre
    const V3     n{std::cos(centre), std::sin(centre), 0};
    e.add_particle(c - h * t, 1e-3, 0, 0.05 * t + 0.02 * n);
    e.add_particle(c + h * t, 1.1e-3, 0, (-0.05) * t);
    e.set_time_step(e.smallest_collision_time() / 100);
    V3 sum{};
    for (int s = 0; s < 60; ++s)
    {
      e.step();
      // force on particle id 0 in its own polar frame (e_r, e_theta, e_z): invariant under
      // the rotation by the wedge angle when it is mapped across the periodic plane
      const std::size_t i  = e.index_of(0);
      const V3         &f  = e.force[i];
      const double      th = std::atan2(e.position[i].y, e.position[i].x);
      sum += V3{
          std::cos(th) * f.x + std::sin(th) * f.y, -std::sin(th) * f.x + std::cos(th) * f.y, f.z};
    }
    return sum;
  };
  const V3     across = run(0.0);
  const V3     inside = run(15 * M_PI / 180);
  const double scale  = std::sqrt(dot(inside, inside));
  EXPECT_GT(scale, 0.0);
  EXPECT_NEAR(across.x, inside.x, 1e-9 * scale);
  EXPECT_NEAR(across.y, inside.y, 1e-9 * scale);
  EXPECT_NEAR(across.z, inside.z, 1e-9 * scale);
}

#include "dem_calibration/dem/simulation.h"

TEST(DemStaticBed, BottomReactionEqualsWeight)
{
  DemParameters p;
  p.geometry                 = "periodic box";
  p.box_x                    = 0.015;
  p.box_y                    = 0.015;
  p.fill_height              = 0.008;
  p.box_wall_velocity        = 0;
  p.contact.normal_damping   = 5e-3; // settles fast
  p.contact.sliding_friction = 0.3;
  Engine e(2);
  build_system(e, p);
  e.set_time_step(choose_time_step(e, p));
  double weight = 0;
  for (std::size_t i = 0; i < e.size(); ++i)
    if (!(e.flags[i] & particle_flags::fixed))
      weight += e.mass_of(i) * p.gravity;
  for (int k = 0; k < 200; ++k)
  {
    e.run(500);
    const auto en = e.energy();
    if (en.kinetic + en.rotational < 1e-9 * en.gravitational && e.time() > 0.1)
      break;
  }
  const auto   f        = e.wall_forces();
  const double reaction = -(f.first.z + f.second.z);
  EXPECT_NEAR(reaction / weight, 1.0, 5e-3);
}

#include "dem_calibration/dem/force_loop.h"

// The contact kernel of the force pass runs on the widest instruction set of the processor
// (force_loop.h); every lane does the operations of the baseline, so a wet, frictional,
// periodic run with migration (many batches of pairs, sliding and sticking contacts, bridges
// forming and rupturing) is bitwise the same with either.
TEST(DemForceKernel, InstructionSetsGiveBitwiseEqualRuns)
{
  if (widest_vector_kernel() == VectorKernel::baseline)
    GTEST_SKIP() << "the processor has no wider kernel than the baseline";
  const auto run = [](const VectorKernel kernel)
  {
    ForceLoop::vector_kernel = kernel;
    Engine e(2);
    wet_gas(e, 20e-12);
    e.set_films(50e-12);
    e.run(3000);
    ForceLoop::vector_kernel = widest_vector_kernel();
    EXPECT_GT(e.liquid_events().ruptures, 100u);
    std::vector<double> state;
    for (std::size_t i = 0; i < e.size(); ++i)
      for (const V3 &u : {e.position[i], e.velocity[i], e.angular_velocity[i]})
        state.insert(state.end(), {u.x, u.y, u.z});
    return state;
  };
  const std::vector<double> baseline = run(VectorKernel::baseline);
  const std::vector<double> widest   = run(widest_vector_kernel());
  ASSERT_EQ(baseline.size(), widest.size());
  std::size_t different = 0;
  for (std::size_t k = 0; k < baseline.size(); ++k)
    different += baseline[k] != widest[k];
  EXPECT_EQ(different, 0u);
}
