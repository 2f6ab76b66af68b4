#pragma once

#include "dem_calibration/dem/contact_laws/law_table.h"
#include "dem_calibration/dem/engine.h"

#include <algorithm>
#include <stdexcept>
#include <type_traits>

namespace granflow::dem
{
/**
 * @brief The pair force loop of the engine, a template on the contact laws (contact_law.h):
 * one instantiation per law combination, chosen once per force pass, so the laws inline into
 * the loop and a pair costs no call or branch on the law.
 */
struct ForceLoop
{
  /** @brief A force pass of one thread over the first particles [begin, end). */
  using Pass = void (*)(Engine &, unsigned int thread, std::size_t begin, std::size_t end);

  /**
   * @brief Forces and torques of every pair whose first particle is in [begin, end) into the
   * buffers of @p thread, with the laws of @p laws (a ContactLaws); pair forces, elastic
   * energy, counts and liquid events of the thread are updated.
   */
  template <class Laws>
  static void compute_forces_with(Engine            &e,
                                  const Laws        &laws,
                                  const unsigned int thread,
                                  const std::size_t  begin,
                                  const std::size_t  end);

  /** @brief compute_forces_with for the laws built from the engine's contact parameters. */
  template <class Normal, class Tangential, class Adhesion>
  static void compute_forces_for(Engine            &e,
                                 const unsigned int thread,
                                 const std::size_t  begin,
                                 const std::size_t  end)
  {
    const ContactLaws<Normal, Tangential, Adhesion> laws{Normal(e.contact, e.time_step),
                                                         Tangential(e.contact, e.time_step),
                                                         Adhesion(e.contact, e.time_step)};
    compute_forces_with(e, laws, thread, begin, end);
  }

  /** @brief The pass of the first laws of the table (law_table.h) that @p c selects. */
  static Pass select(const ContactParameters &c)
  {
    const Pass pass = pick_normal(c, NormalLaws{});
    if (pass == nullptr)
      throw std::logic_error("no contact law of the table is selected by the contact parameters");
    return pass;
  }

private:
  template <class Normal, class Tangential, class... Adhesion>
  static Pass pick_adhesion(const ContactParameters &c, LawList<Adhesion...>)
  {
    Pass pass = nullptr;
    ((pass == nullptr && Adhesion::selected_by(c)
          ? void(pass = &compute_forces_for<Normal, Tangential, Adhesion>)
          : void()),
     ...);
    return pass;
  }
  template <class Normal, class... Tangential>
  static Pass pick_tangential(const ContactParameters &c, LawList<Tangential...>)
  {
    Pass pass = nullptr;
    ((pass == nullptr && Tangential::selected_by(c)
          ? void(pass = pick_adhesion<Normal, Tangential>(c, AdhesionLaws{}))
          : void()),
     ...);
    return pass;
  }
  template <class... Normal>
  static Pass pick_normal(const ContactParameters &c, LawList<Normal...>)
  {
    Pass pass = nullptr;
    ((pass == nullptr && Normal::selected_by(c)
          ? void(pass = pick_tangential<Normal>(c, TangentialLaws{}))
          : void()),
     ...);
    return pass;
  }
};



template <class Laws>
void Engine::use_contact_laws(const Laws &laws)
{
  custom_force_pass = [this, laws](const unsigned int t)
  { ForceLoop::compute_forces_with(*this, laws, t, partition[t], partition[t + 1]); };
}



template <class Laws>
void ForceLoop::compute_forces_with(Engine            &e,
                                    const Laws        &laws,
                                    const unsigned int thread,
                                    const std::size_t  begin,
                                    const std::size_t  end)
{
  using Pair                    = Engine::Pair;
  constexpr auto       touching = PairContact::touching;
  constexpr auto       wet      = PairContact::wet;
  Engine::ForceTorque *L        = e.thread_load[thread].data();
  Engine::ThreadSums  &sum      = e.sums[thread];
  std::fill(L + e.touched[thread].first, L + e.touched[thread].second, Engine::ForceTorque{});
  sum.elastic       = 0;
  sum.contacts      = 0;
  sum.bridges       = 0;
  sum.bridge_liquid = 0;
  sum.bridge_events.clear();

  // local copies: the laws' constants stay in registers, not re-read after every store
  const auto normal      = laws.normal;
  const auto tangential  = laws.tangential;
  const auto adhesion    = laws.adhesion;
  using Tangential       = std::decay_t<decltype(tangential)>;
  const auto &transforms = e.periodicity.transforms;

  const V3     *x          = e.position.data();
  const V3     *v          = e.velocity.data();
  const V3     *w          = e.angular_velocity.data();
  const double *R          = e.radius.data();
  Pair         *pp         = e.pairs.data();
  const auto   &first      = e.first;
  auto         &pair_force = e.pair_force;

  for (std::size_t a = begin; a < end; ++a)
  {
    const V3     xa = x[a], va = v[a], wa = w[a];
    const double ra = R[a];
    V3           fa, ta;
    for (std::uint32_t q = first[a]; q < first[a + 1]; ++q)
    {
      Pair               &p       = pp[q];
      const std::uint32_t b       = p.j;
      const bool          shifted = p.image != Periodicity::identity;
      V3                  xb      = x[b];
      if (shifted)
        xb = transforms[p.image].apply(xb);
      const V3     d  = xb - xa;
      const double r2 = dot(d, d);
      const double rb = R[b];
      const double rs = ra + rb;
      if (r2 >= rs * rs && !(p.state & wet))
      {
        if (p.state)
        {
          p.state  = 0;
          p.spring = {};
        }
        continue;
      }
      const double r     = std::sqrt(r2);
      const V3     n     = (1 / r) * d; // from a to b
      const double delta = rs - r;
      V3           fab; // force on a by b
      double       attraction = 0;
      if (delta > 0)
      {
        V3 vb = v[b], wb = w[b];
        if (shifted)
        {
          vb = transforms[p.image].rotate(vb);
          wb = transforms[p.image].rotate(wb);
        }
        const V3     dv = va - vb;
        const double vn = dot(dv, n); // rate of overlap
        const double fn = normal.force(delta, vn);
        fab             = (-fn) * n;
        double elastic  = normal.energy(delta);
        if constexpr (Tangential::active)
        {
          const V3 vrel = dv + cross(ra * wa + rb * wb, n);
          const V3 vt   = vrel - dot(vrel, n) * n;
          const V3 ft   = tangential.force(p.spring, n, vt, fn);
          elastic += tangential.energy(p.spring);
          fab += ft;
          const V3 nxf = cross(n, ft);
          ta += ra * nxf;
          const V3 tb = rb * nxf;
          L[b].torque += shifted ? transforms[p.image].rotate_back(tb) : tb;
        }
        p.state |= touching;
        sum.elastic += elastic;
        ++sum.contacts;
        attraction = adhesion.touching(p, q, ra, rb, rs, sum.bridge_events);
      }
      else
      {
        // a bridge across a gap S = -delta
        if (p.state & touching)
        {
          p.state &= ~touching;
          p.spring = {};
        }
        attraction = adhesion.separated(p, q, -delta, ra, rb, rs, sum.bridge_events);
      }
      if (p.state & wet)
      {
        ++sum.bridges;
        sum.bridge_liquid += p.bridge;
      }
      fab += attraction * n;
      pair_force[q] = fab;
      fa += fab;
      L[b].force -= shifted ? transforms[p.image].rotate_back(fab) : fab;
    }
    L[a].force += fa;
    L[a].torque += ta;
  }
}
} // namespace granflow::dem
