// A periodic wedge and the same state replicated into a wider wedge or the full ring are the same
// system: run side by side they stay on the same trajectory (to round-off, before chaos grows
// it), with the torque multiplied by the number of copies. This checks the periodic images
// (positions, velocities, spins, tangential springs across the planes), the wall motion of
// particles that wrap across the planes, and Engine::replicate_wedge itself.
#include "core/input_error.h"
#include "dem_calibration/dem/simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <unordered_map>

using namespace granflow::dem;

namespace
{
/** A sheared 60 deg wedge of a small cell with contacts across both planes. */
void sheared_wedge(Engine &e)
{
  DemParameters p;
  p.inner_radius             = 0.010;
  p.split_radius             = 0.020;
  p.outer_radius             = 0.030;
  p.fill_height              = 0.008;
  p.wedge_angle              = 60;
  p.rotation_frequency       = 1.0;
  p.seed                     = 5;
  p.contact.normal_damping   = 5e-3; // settles fast
  p.contact.sliding_friction = 0.3;  // springs reach the Coulomb limit and stay below it
  p.check();
  build_system(e, p);
  e.set_time_step(choose_time_step(e, p));
  e.run(30000); // poured and mostly settled
  e.walls_moving = true;
  e.run(5000); // sheared: the walls have turned by 2 pi f t = 0.2 rad, grains crossed the planes
}

/** Copy @p from into @p to through a checkpoint. */
void clone(const Engine &from, Engine &to)
{
  std::stringstream buffer(std::ios::in | std::ios::out | std::ios::binary);
  from.save(buffer);
  to.load(buffer);
}

/** Largest distance between particle k of the wedge and each copy of it in the wider system,
 * after rotating the copy back by a whole number of wedge angles. */
struct Deviation
{
  double position = 0, velocity = 0;
  int    copies_seen = 0;
};

Deviation compare(const Engine &wedge, const Engine &wide, const double phi)
{
  std::int64_t stride = 0;
  for (const std::int64_t k : wedge.id)
    stride = std::max(stride, k + 1);
  std::unordered_map<std::int64_t, std::size_t> index;
  for (std::size_t i = 0; i < wedge.size(); ++i)
    index.emplace(wedge.id[i], i);
  Deviation        d;
  std::vector<int> seen(wedge.size(), 0);
  for (std::size_t i = 0; i < wide.size(); ++i)
  {
    const std::size_t k = index.at(wide.id[i] % stride);
    const V3         &x = wide.position[i];
    const V3         &y = wedge.position[k];
    // the copy sits a whole number of wedge angles away (grains are mapped back into the wedge
    // only at list builds, so either may be just outside it)
    const double m = std::round((std::atan2(x.y, x.x) - std::atan2(y.y, y.x)) / phi);
    const double c = std::cos(-m * phi), s = std::sin(-m * phi);
    auto         back = [&](const V3 &v) { return V3{c * v.x - s * v.y, s * v.x + c * v.y, v.z}; };
    const V3     dx   = back(x) - wedge.position[k];
    const V3     dv   = back(wide.velocity[i]) - wedge.velocity[k];
    d.position        = std::max(d.position, std::sqrt(dot(dx, dx)));
    d.velocity        = std::max(d.velocity, std::sqrt(dot(dv, dv)));
    ++seen[k];
  }
  d.copies_seen = *std::min_element(seen.begin(), seen.end());
  return d;
}
} // namespace



TEST(DemReplicateWedge, WedgeAndReplicatedRingStayOnTheSameTrajectory)
{
  Engine wedge(2);
  sheared_wedge(wedge);
  const double phi = wedge.periodicity.angle;
  for (const unsigned int copies : {2u, 6u})
  {
    SCOPED_TRACE(copies);
    Engine wide(2);
    clone(wedge, wide);
    wide.replicate_wedge(copies);
    EXPECT_EQ(wide.size(), copies * wedge.size());
    EXPECT_EQ(wide.periodicity.kind,
              copies == 6 ? Periodicity::Kind::none : Periodicity::Kind::wedge);

    Engine reference(2);
    clone(wedge, reference);
    const std::size_t steps = 1000; // 20 collision times
    reference.run(steps);
    wide.run(steps);

    // the replicated system kept every contact: the same counts and energies, times copies
    const EnergyReport a = reference.energy(), b = wide.energy();
    ASSERT_GT(a.contacts, 100u);
    EXPECT_EQ(b.contacts, copies * a.contacts);
    EXPECT_NEAR(b.elastic, copies * a.elastic, 1e-8 * copies * a.elastic);
    EXPECT_NEAR(b.kinetic, copies * a.kinetic, 1e-8 * copies * a.kinetic);
    const auto ta = reference.wall_torques(), tb = wide.wall_torques();
    ASSERT_GT(std::abs(ta.first), 1e-7);
    EXPECT_NEAR(tb.first, copies * ta.first, 1e-7 * std::abs(copies * ta.first));
    EXPECT_NEAR(tb.second, copies * ta.second, 1e-7 * std::abs(copies * ta.second));

    // every copy follows the wedge: round-off only (d = 2.2 mm, |v| ~ 0.1 m/s)
    const Deviation d = compare(reference, wide, phi);
    EXPECT_EQ(d.copies_seen, int(copies));
    EXPECT_LT(d.position, 1e-12);
    EXPECT_LT(d.velocity, 1e-9);
  }
}



TEST(DemReplicateWedge, RefusesWhatDoesNotFit)
{
  Engine wedge(1);
  sheared_wedge(wedge);
  Engine too_many(1);
  clone(wedge, too_many);
  EXPECT_THROW(too_many.replicate_wedge(7), granflow::InputError);
  Engine ring(1);
  clone(wedge, ring);
  ring.replicate_wedge(6);
  EXPECT_THROW(ring.replicate_wedge(2), granflow::InputError);
}
