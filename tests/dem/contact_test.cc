// Contact laws and time integration against analytic results.
#include "dem_calibration/dem/engine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace granflow::dem;

namespace
{
constexpr double radius  = 1.1e-3;
constexpr double density = 2000;

double sphere_mass(double r)
{
  return density * 4.0 / 3.0 * M_PI * r * r * r;
}

/** Two spheres approaching head on along x at relative speed @p speed; returns
 * (contact time, restitution coefficient). */
std::pair<double, double> head_on(const double gamma, const double speed, const double fraction)
{
  Engine e(1);
  e.gravity                      = {0, 0, 0};
  e.contact.normal_damping       = gamma;
  e.contact.tangential_stiffness = 0;
  e.contact.sliding_friction     = 0;
  e.add_particle({0, 0, 0}, radius, 0, {speed / 2, 0, 0});
  e.add_particle({2 * radius + 1e-5, 0, 0}, radius, 0, {-speed / 2, 0, 0});
  const double tc = e.smallest_collision_time();
  e.set_time_step(fraction * tc);
  std::uint64_t in_contact = 0;
  while (true)
  {
    e.step();
    const auto energy = e.energy();
    if (energy.contacts > 0)
      ++in_contact;
    else if (in_contact > 0)
      break;
  }
  const std::size_t a = e.index_of(0), b = e.index_of(1);
  const double      after = e.velocity[b].x - e.velocity[a].x;
  return {in_contact * e.dt(), after / speed};
}
} // namespace

TEST(DemContact, NormalCollisionMatchesLinearSpringDashpot)
{
  const double k = 120;
  for (const double gamma : {0.5e-3, 5e-3})
  {
    const double m_eff             = sphere_mass(radius) / 2;
    const double omega             = std::sqrt(k / m_eff - std::pow(gamma / (2 * m_eff), 2));
    const double tc                = M_PI / omega;
    const double e                 = std::exp(-gamma / (2 * m_eff) * tc);
    const auto [time, restitution] = head_on(gamma, 0.1, 1.0 / 2000);
    EXPECT_NEAR(time / tc, 1.0, 5e-3) << "gamma " << gamma;
    EXPECT_NEAR(restitution / e, 1.0, 5e-3) << "gamma " << gamma;
    EXPECT_NEAR(Engine::collision_time(k, gamma, m_eff), tc, 1e-12 * tc);
  }
}

namespace
{
struct Oblique
{
  double normal_change, tangential_change, contact_velocity_before, contact_velocity_after;
};

/** A sphere hits a large fixed (wall) sphere, locally a plane, with normal speed vn and
 * tangential speed vt. */
Oblique oblique(const double mu, const double vn, const double vt)
{
  Engine e(1);
  e.gravity                      = {0, 0, 0};
  e.contact.normal_damping       = 0;
  e.contact.tangential_damping   = 0;
  e.contact.sliding_friction     = mu;
  e.contact.tangential_stiffness = 2.0 / 7.0 * e.contact.normal_stiffness;
  const double wall              = 1.0;
  e.add_particle({0, 0, 0}, wall, particle_flags::fixed);
  e.add_particle({wall + radius + 1e-6, 0, 0}, radius, 0, {-vn, vt, 0});
  e.set_time_step(e.smallest_collision_time() / 4000);
  bool touched = false;
  for (;;)
  {
    e.step();
    const bool contact = e.energy().contacts > 0;
    if (contact)
      touched = true;
    else if (touched)
      break;
  }
  const std::size_t b = e.index_of(1);
  Oblique           o;
  o.normal_change           = e.velocity[b].x + vn;
  o.tangential_change       = e.velocity[b].y - vt;
  o.contact_velocity_before = vt;
  // surface point of b facing the wall: v + w x (-r e_x)
  o.contact_velocity_after = e.velocity[b].y - radius * e.angular_velocity[b].z;
  return o;
}
} // namespace

TEST(DemContact, ObliqueCollisionSlidingRegime)
{
  // Large tangential speed: the contact slides throughout, |dp_t| = mu |dp_n|.
  const double mu = 0.1;
  const auto   o  = oblique(mu, 0.05, 0.5);
  EXPECT_NEAR(o.normal_change, 0.1, 1e-3); // elastic: v_n reverses
  // 1%: the spring first loads (sticks) for a moment before the contact slides
  EXPECT_NEAR(-o.tangential_change / o.normal_change, mu, 1e-2 * mu);
}

TEST(DemContact, ObliqueCollisionStickingRegime)
{
  // Friction never limits: with k_t = 2/7 k the tangential spring oscillates with the normal
  // frequency, so the contact-point velocity is exactly reversed at the end of the contact.
  const auto o = oblique(100, 0.05, 0.01);
  EXPECT_NEAR(o.contact_velocity_after / o.contact_velocity_before, -1.0, 5e-3);
}

TEST(DemContact, FrictionlessGasConservesEnergy)
{
  Engine e(2);
  e.gravity                      = {0, 0, 0};
  e.contact.normal_damping       = 0;
  e.contact.tangential_stiffness = 0;
  e.contact.sliding_friction     = 0;
  const double L                 = 0.02;
  e.periodicity.kind             = Periodicity::Kind::box;
  e.periodicity.length           = {{L, L, L}};
  e.periodicity.periodic         = {{true, true, true}};
  e.periodicity.setup();
  std::mt19937_64                        rng(7);
  std::uniform_real_distribution<double> u(-1, 1), size(0.7e-3, 1.4e-3);
  const int                              m = 6;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < m; ++k)
        e.add_particle({(i + 0.5) * L / m, (j + 0.5) * L / m, (k + 0.5) * L / m},
                       size(rng),
                       0,
                       {0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng)});
  e.set_time_step(e.smallest_collision_time() / 50);
  e.step();
  auto          start    = e.energy();
  const double  e0       = start.kinetic + start.rotational + start.elastic;
  std::uint64_t contacts = 0;
  double        worst    = 0;
  for (int s = 0; s < 10000; ++s)
  {
    e.step();
    const auto en = e.energy();
    contacts += en.contacts;
    worst = std::max(worst, std::abs(en.kinetic + en.rotational + en.elastic - e0) / e0);
  }
  EXPECT_GT(contacts, 1000u); // it is a colliding gas
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(e.n_list_builds(), 5u);
}

// The wall torque about the z axis (Engine::wall_torques, the torque.csv column) during a
// sliding collision with a static wall particle off the axis. Two independent numbers:
// (1) the angular-momentum balance: the time integral of the wall torque equals minus the
//     change of the free particle's angular momentum about z, m (x v_y - y v_x) + I w_z, which
//     is computed from its trajectory and not from the forces (tolerance 0.2%: Verlet);
// (2) the sliding-regime impulse: normal impulse J_n = 2 m v_n (elastic), tangential impulse
//     mu J_n, applied at the contact point x_c = X_w + r_w on the line of centres, so the wall
//     receives the angular impulse x_c mu J_n; the drift of the contact point along y during
//     the contact (v_t t_c / 4, ~2%) and the initial sticking (~1%) bound the tolerance, 4%.
// The wall particle's own spin torque (r_w n x f_t) is 18% of the total here, the arm x_w the
// rest: dropping either, or the sign of the cross product, fails both checks.
TEST(DemContact, WallTorqueOfASlidingCollision)
{
  Engine e(1);
  e.gravity                      = {0, 0, 0};
  e.contact.normal_damping       = 0;
  e.contact.tangential_damping   = 0;
  e.contact.sliding_friction     = 0.1;
  e.contact.tangential_stiffness = 2.0 / 7.0 * e.contact.normal_stiffness;
  const double X_w = 0.005, vn = 0.05, vt = 0.5, mu = 0.1;
  e.add_particle({X_w, 0, 0}, radius, particle_flags::fixed);
  e.add_particle({X_w + 2 * radius + 1e-6, 0, 0}, radius, 0, {-vn, vt, 0});
  e.set_time_step(e.smallest_collision_time() / 4000);
  const double m  = e.mass_of(e.index_of(1));
  const double I  = 0.4 * m * radius * radius;
  auto         Lz = [&]
  {
    const std::size_t b = e.index_of(1); // particles are re-sorted at list builds
    const V3         &x = e.position[b], &v = e.velocity[b];
    return m * (x.x * v.y - x.y * v.x) + I * e.angular_velocity[b].z;
  };
  const double L0      = Lz();
  double       impulse = 0, moving = 0;
  bool         touched = false;
  for (;;)
  {
    e.step();
    const auto torques = e.wall_torques();
    impulse += torques.second * e.dt();
    moving += std::abs(torques.first);
    const bool contact = e.energy().contacts > 0;
    if (contact)
      touched = true;
    else if (touched)
      break;
  }
  const double J_n = 2 * m * vn, analytic = (X_w + radius) * mu * J_n;
  std::cout << "wall angular impulse " << impulse << " N m s, -dL = " << L0 - Lz() << ", analytic "
            << analytic << std::endl;
  EXPECT_NEAR(impulse, L0 - Lz(), 2e-3 * analytic);
  EXPECT_NEAR(impulse, analytic, 0.04 * analytic);
  EXPECT_EQ(moving, 0.0); // no rotating wall particle in this system
}
