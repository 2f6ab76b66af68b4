// The contact-law interface: the force loop instantiated with laws defined only here.
#include "dem_calibration/dem/force_loop.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace granflow::dem;

namespace
{
constexpr double radius  = 1.1e-3;
constexpr double density = 2000;

/** Normal law of this test: an undamped linear spring of its own stiffness, f_n = k delta (the
 * engine's contact parameters are ignored). */
class PureSpring
{
public:
  explicit PureSpring(const double k)
      : stiffness(k)
  {
  }
  double force(const double delta, double) const { return stiffness * delta; }
  double energy(const double delta) const { return 0.5 * stiffness * delta * delta; }

private:
  double stiffness;
};

/** Adhesion law of this test: a constant pull while touching, none across a gap. */
class ConstantPull
{
public:
  explicit ConstantPull(const double f)
      : pull(f)
  {
  }
  double touching(PairContact &, std::uint32_t, double, double, double, BridgeEvents &) const
  {
    return pull;
  }
  double
  separated(PairContact &, std::uint32_t, double, double, double, double, BridgeEvents &) const
  {
    return 0;
  }

private:
  double pull;
};

using SpringLaws = ContactLaws<PureSpring, Frictionless, NoAdhesion>;

double sphere_mass(const double r)
{
  return density * 4.0 / 3.0 * M_PI * r * r * r;
}

Engine &two_spheres(Engine &e, const double gap, const double speed)
{
  e.gravity = {0, 0, 0};
  e.density = density;
  e.add_particle({0, 0, 0}, radius, 0, {speed / 2, 0, 0});
  e.add_particle({2 * radius + gap, 0, 0}, radius, 0, {-speed / 2, 0, 0});
  return e;
}
} // namespace

TEST(DemContactLaw, TestOnlyLawsGiveTheOverlapForce)
{
  // Two spheres at rest overlapping by delta: the force is that of the laws of this file
  // (k = 300 N/m, pull 1e-4 N), not that of the contact parameters (k = 120 N/m, dry).
  const double k = 300, pull = 1e-4, delta = 1e-5;
  Engine       e(1);
  two_spheres(e, -delta, 0);
  e.use_contact_laws(ContactLaws<PureSpring, Frictionless, ConstantPull>{
      PureSpring(k), Frictionless(e.contact, 0), ConstantPull(pull)});
  e.set_time_step(1e-7);
  e.run(0); // builds the lists and evaluates the forces of the current state
  const std::size_t a = e.index_of(0), b = e.index_of(1);
  EXPECT_NEAR(e.force[b].x, k * delta - pull, 1e-12 * k * delta);
  EXPECT_NEAR(e.force[a].x, -(k * delta - pull), 1e-12 * k * delta);
  EXPECT_EQ(e.force[b].y, 0.0);
  const auto energy = e.energy();
  EXPECT_EQ(energy.contacts, 1u);
  EXPECT_NEAR(energy.elastic, 0.5 * k * delta * delta, 1e-12 * k * delta * delta);

  // the same spheres with the table's laws: the contact parameters' spring, 120 N/m, no pull
  Engine table(1);
  two_spheres(table, -delta, 0);
  table.use_contact_laws(
      SpringLaws{PureSpring(k), Frictionless(e.contact, 0), NoAdhesion(e.contact, 0)});
  table.use_selected_contact_laws();
  table.set_time_step(1e-7);
  table.run(0);
  EXPECT_NEAR(table.force[table.index_of(1)].x, 120 * delta, 1e-12 * k * delta);
}

TEST(DemContactLaw, UndampedCollisionOfATestOnlySpringConservesEnergy)
{
  // Head-on collision with the pure spring of this file: contact time pi sqrt(m_eff / k) and,
  // with velocity Verlet at dt = t_c / 2000, kinetic energy after = before to 1e-6 and
  // kinetic + elastic energy constant to 1e-4 during the contact.
  const double k = 300, speed = 0.1;
  Engine       e(1);
  two_spheres(e, 1e-5, speed);
  e.use_contact_laws(
      SpringLaws{PureSpring(k), Frictionless(e.contact, 0), NoAdhesion(e.contact, 0)});
  const double m_eff = sphere_mass(radius) / 2;
  const double tc    = M_PI * std::sqrt(m_eff / k);
  e.set_time_step(tc / 2000);
  const double before = e.energy().kinetic;
  EXPECT_NEAR(before, 0.5 * (2 * sphere_mass(radius)) * std::pow(speed / 2, 2), 1e-15);
  std::uint64_t in_contact = 0;
  double        worst      = 0;
  for (int s = 0; s < 100000; ++s)
  {
    e.step();
    const auto energy = e.energy();
    if (energy.contacts > 0)
    {
      ++in_contact;
      worst = std::max(worst, std::abs(energy.kinetic + energy.elastic - before) / before);
    }
    else if (in_contact > 0)
      break;
  }
  EXPECT_NEAR(in_contact * e.dt() / tc, 1.0, 2e-3);
  EXPECT_LT(worst, 1e-4);
  EXPECT_NEAR(e.energy().kinetic / before, 1.0, 1e-6);
  const std::size_t a = e.index_of(0), b = e.index_of(1);
  EXPECT_NEAR((e.velocity[b].x - e.velocity[a].x) / speed, 1.0, 1e-6); // elastic: reversed
}

TEST(DemContactLaw, TableSelectsTheLawsOfTheParameters)
{
  // Adhesion names come from the table, in its order; each model and migration setting has
  // exactly one force pass.
  const auto &names = adhesion_model_names();
  ASSERT_EQ(names.size(), 3u);
  EXPECT_EQ(names[0].first, "none");
  EXPECT_EQ(names[1].first, "willett");
  EXPECT_EQ(names[2].first, "linear");
  ContactParameters c;
  c.adhesion                      = AdhesionModel::willett;
  const ForceLoop::Pass wet_fixed = ForceLoop::select(c);
  c.liquid_migration              = true;
  const ForceLoop::Pass migrating = ForceLoop::select(c);
  EXPECT_NE(wet_fixed, migrating);
  EXPECT_EQ(migrating,
            (&ForceLoop::compute_forces_for<LinearSpringDashpot,
                                            LinearHistoryFriction,
                                            WillettBridge<true>>));
  c.tangential_stiffness = 0;
  EXPECT_EQ(
      ForceLoop::select(c),
      (&ForceLoop::compute_forces_for<LinearSpringDashpot, Frictionless, WillettBridge<true>>));
  c.adhesion = AdhesionModel::linear; // migration only applies to Willett bridges
  EXPECT_EQ(ForceLoop::select(c),
            (&ForceLoop::compute_forces_for<LinearSpringDashpot, Frictionless, LinearAdhesion>));
}
