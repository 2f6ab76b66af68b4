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

/** No gravity, no damping, sliding friction @p mu, k_t = 2/7 k_n (the elastic tangential
 * stiffness of a solid sphere, for which the tangential rebound is undamped). */
void make_elastic_frictional(Engine &e, const double mu)
{
  e.gravity                      = {0, 0, 0};
  e.contact.normal_damping       = 0;
  e.contact.tangential_damping   = 0;
  e.contact.sliding_friction     = mu;
  e.contact.tangential_stiffness = 2.0 / 7.0 * e.contact.normal_stiffness;
}

/** A sphere hits a large fixed (wall) sphere, locally a plane, with normal speed vn and
 * tangential speed vt. */
Oblique oblique(const double mu, const double vn, const double vt)
{
  Engine e(1);
  make_elastic_frictional(e, mu);
  const double wall = 1.0;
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

namespace
{
struct WallImpulse
{
  double impulse; ///< time integral of the static wall torque about z (N m s)
  double dL;      ///< change of the free particle's angular momentum about z (N m s)
  double J_n;     ///< 2 m v_n, the normal impulse of the elastic collision (N s)
  double moving;  ///< sum of |torque| on moving wall particles (none here)
};

/** A sphere of radius `radius` hits a static wall particle of radius @p R_w centred at
 * (@p X_w, 0, 0) with normal speed v_n along -x and tangential speed v_t along y, sliding. */
WallImpulse sliding_wall_collision(const double X_w, const double R_w, const double mu)
{
  Engine e(1);
  make_elastic_frictional(e, mu);
  const double vn = 0.05, vt = 0.5;
  e.add_particle({X_w, 0, 0}, R_w, particle_flags::fixed);
  e.add_particle({X_w + R_w + radius + 1e-6, 0, 0}, radius, 0, {-vn, vt, 0});
  e.set_time_step(e.smallest_collision_time() / 4000);
  const double m  = e.mass_of(e.index_of(1));
  const double I  = 0.4 * m * radius * radius;
  auto         Lz = [&]
  {
    const std::size_t b = e.index_of(1); // particles are re-sorted at list builds
    const V3         &x = e.position[b], &v = e.velocity[b];
    return m * (x.x * v.y - x.y * v.x) + I * e.angular_velocity[b].z;
  };
  const double L0 = Lz();
  WallImpulse  w{0, 0, 2 * m * vn, 0};
  bool         touched = false;
  for (;;)
  {
    e.step();
    const auto torques = e.wall_torques();
    w.impulse += torques.second * e.dt();
    w.moving += std::abs(torques.first);
    const bool contact = e.energy().contacts > 0;
    if (contact)
      touched = true;
    else if (touched)
      break;
  }
  w.dL = Lz() - L0;
  return w;
}
} // namespace

// The wall torque about the z axis (Engine::wall_torques, the torque.csv columns) in a sliding
// collision, two ways:
// (1) analytic: a wall sphere of radius R_w = 1 m centred on the axis. The normal force passes
//     through the axis; the friction mu f_n acts at the arm R_w, so the wall receives the angular
//     impulse R_w mu J_n with J_n = 2 m v_n (elastic). 2%: the spring first sticks for a moment
//     (the 1% of ObliqueCollisionSlidingRegime). All of it is the wall particle's spin term
//     (its x cross f is 0): dropping that term gives 0.
// (2) balance: a wall particle of the particles' size off the axis (x_w = 5 mm): the time
//     integral of the wall torque equals minus the change of the free particle's angular
//     momentum m (x v_y - y v_x) + I w_z, computed from its trajectory, not from the forces.
//     Scale: the friction moment (x_w + r) mu J_n; 0.5% covers the contact-point convention
//     (each torque arm is the particle radius, not the distance to the contact point: an
//     overlap of 1.5e-5 m against the 6.1 mm arm) and the Verlet steps. Without the arm
//     x cross f, or without the spin term (18% of the scale), the balance fails.
TEST(DemContact, WallTorqueOfASlidingCollision)
{
  const double mu = 0.1;
  const auto   a  = sliding_wall_collision(0.0, 1.0, mu);
  std::cout << "wall on the axis: angular impulse " << a.impulse << " N m s, analytic "
            << 1.0 * mu * a.J_n << ", -dL " << -a.dL << std::endl;
  EXPECT_NEAR(a.impulse, 1.0 * mu * a.J_n, 0.02 * mu * a.J_n);
  EXPECT_NEAR(a.impulse, -a.dL, 0.005 * mu * a.J_n);
  EXPECT_EQ(a.moving, 0.0); // no rotating wall particle in these systems

  const double X_w   = 0.005;
  const auto   b     = sliding_wall_collision(X_w, radius, mu);
  const double scale = (X_w + radius) * mu * b.J_n;
  std::cout << "wall off the axis: angular impulse " << b.impulse << " N m s, -dL " << -b.dL
            << ", friction moment scale " << scale << std::endl;
  EXPECT_NEAR(b.impulse, -b.dL, 0.005 * scale);
}
