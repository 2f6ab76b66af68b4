#pragma once

#include "dem_calibration/dem/contact_laws/law_table.h"
#include "dem_calibration/dem/engine.h"

#include <algorithm>
#include <stdexcept>
#include <type_traits>

namespace granflow::dem
{
/** @brief Instruction sets of the contact kernel (bitwise the same results). */
enum class VectorKernel
{
  /** @brief What the build targets (SSE2 on x86-64: two lanes). */
  baseline,
  /** @brief AVX2 without FMA (four lanes), when the processor has it. */
  avx2
};

/** @brief The widest kernel this processor runs. */
inline VectorKernel widest_vector_kernel()
{
#if defined(__x86_64__) && defined(__GNUC__)
  if (__builtin_cpu_supports("avx2"))
    return VectorKernel::avx2;
#endif
  return VectorKernel::baseline;
}

/**
 * @brief The pair force loop of the engine, a template on the contact laws (contact_law.h):
 * one instantiation per law combination, chosen once per force pass, so the laws inline into
 * the loop and a pair costs no call or branch on the law.
 */
struct ForceLoop
{
  /** @brief The kernel of every force pass (the widest by default; benchmarks may choose). */
  static inline VectorKernel vector_kernel = widest_vector_kernel();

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



namespace internal
{
/** @brief The lane loop of PairBatch (inlined into one function per instruction set). */
template <class Laws>
[[gnu::always_inline]] inline void
contact_kernel(const Laws &laws, PairBatch &batch, const unsigned int lanes)
{
  const auto normal     = laws.normal;
  const auto tangential = laws.tangential;
  using Tangential      = std::decay_t<decltype(tangential)>;
  PairBatch &B          = batch;
#pragma GCC ivdep
  for (unsigned int k = 0; k < lanes; ++k)
  {
    const double r     = std::sqrt(B.r2[k]);
    const double inv_r = 1 / r;
    const V3     n{inv_r * B.dx[k], inv_r * B.dy[k], inv_r * B.dz[k]}; // from a to b
    const double delta = B.rs[k] - r;
    const V3     dv{B.dvx[k], B.dvy[k], B.dvz[k]};
    const double vn      = dot(dv, n); // rate of overlap
    const double fn      = normal.force(delta, vn);
    V3           fab     = (-fn) * n; // force on a by b
    double       elastic = normal.energy(delta);
    V3           nxf;
    if constexpr (Tangential::active)
    {
      V3       spring{B.sx[k], B.sy[k], B.sz[k]};
      const V3 vrel = dv + cross(V3{B.wx[k], B.wy[k], B.wz[k]}, n);
      const V3 vt   = vrel - dot(vrel, n) * n;
      const V3 ft   = tangential.force(spring, n, vt, fn);
      elastic += tangential.energy(spring);
      fab += ft;
      nxf     = cross(n, ft);
      B.sx[k] = spring.x, B.sy[k] = spring.y, B.sz[k] = spring.z;
    }
    B.nx[k] = n.x, B.ny[k] = n.y, B.nz[k] = n.z, B.delta[k] = delta;
    B.fx[k] = fab.x, B.fy[k] = fab.y, B.fz[k] = fab.z;
    B.tx[k] = nxf.x, B.ty[k] = nxf.y, B.tz[k] = nxf.z, B.elastic[k] = elastic;
  }
}

template <class Laws>
void contact_kernel_baseline(const Laws &laws, PairBatch &batch, const unsigned int lanes)
{
  contact_kernel(laws, batch, lanes);
}

#if defined(__x86_64__) && defined(__GNUC__)
// AVX2 without FMA: four lanes per instruction, the same roundings as the baseline
template <class Laws>
[[gnu::target("avx2")]] void
contact_kernel_avx2(const Laws &laws, PairBatch &batch, const unsigned int lanes)
{
  contact_kernel(laws, batch, lanes);
}
#endif
} // namespace internal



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

  const auto adhesion = laws.adhesion;
  using Tangential    = std::decay_t<decltype(laws.tangential)>;
  void (*kernel)(const Laws &, internal::PairBatch &, unsigned int) =
      &internal::contact_kernel_baseline<Laws>;
#if defined(__x86_64__) && defined(__GNUC__)
  if (vector_kernel == VectorKernel::avx2)
    kernel = &internal::contact_kernel_avx2<Laws>;
#endif
  const auto &transforms = e.periodicity.transforms;

  const V3            *x          = e.position.data();
  const V3            *v          = e.velocity.data();
  const V3            *w          = e.angular_velocity.data();
  const double        *R          = e.radius.data();
  Pair                *pp         = e.pairs.data();
  const auto          &first      = e.first;
  V3                  *pair_force = e.pair_force.data();
  internal::PairBatch &B          = e.pair_batches[thread];

  // The force and torque on the current first particle are summed apart and added once after
  // its last pair, as one particle at a time did (the order of the sums decides the bits).
  std::size_t owner = end;
  V3          fa, ta;
  const auto  flush = [&]()
  {
    if (owner != end)
    {
      L[owner].force += fa;
      L[owner].torque += ta;
    }
  };
  const auto scatter = [&](const unsigned int lanes)
  {
    kernel(laws, B, lanes);
    for (unsigned int k = 0; k < lanes; ++k)
    {
      const std::uint32_t q = B.pair[k], a = B.first[k];
      if (a != owner)
      {
        flush();
        owner = a;
        fa = ta = V3{};
      }
      Pair               &p       = pp[q];
      const std::uint32_t b       = p.j;
      const bool          shifted = p.image != Periodicity::identity;
      const double        ra = R[a], rb = R[b], rs = B.rs[k];
      const V3            n{B.nx[k], B.ny[k], B.nz[k]};
      const double        delta = B.delta[k];
      V3                  fab;
      double              attraction = 0;
      if (delta > 0)
      {
        fab = V3{B.fx[k], B.fy[k], B.fz[k]};
        if constexpr (Tangential::active)
        {
          p.spring = V3{B.sx[k], B.sy[k], B.sz[k]};
          const V3 nxf{B.tx[k], B.ty[k], B.tz[k]};
          ta += ra * nxf;
          const V3 tb = rb * nxf;
          L[b].torque += shifted ? transforms[p.image].rotate_back(tb) : tb;
        }
        p.state |= touching;
        sum.elastic += B.elastic[k];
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
  };

  // The lanes of a batch are written for every pair and kept (lanes += keep) only for pairs
  // that need a law: whether a pair in a dense bed touches is a coin toss for a branch.
  // The velocities and springs of the kept lanes are read when the batch is full.
  const auto complete = [&](const unsigned int lanes)
  {
    for (unsigned int k = 0; k < lanes; ++k)
    {
      const Pair         &p = pp[B.pair[k]];
      const std::uint32_t a = B.first[k], b = p.j;
      V3                  vb = v[b], wb = w[b];
      if (p.image != Periodicity::identity)
      {
        vb = transforms[p.image].rotate(vb);
        wb = transforms[p.image].rotate(wb);
      }
      const V3 dv = v[a] - vb;
      const V3 ws = R[a] * w[a] + R[b] * wb;
      B.dvx[k] = dv.x, B.dvy[k] = dv.y, B.dvz[k] = dv.z;
      B.wx[k] = ws.x, B.wy[k] = ws.y, B.wz[k] = ws.z;
      B.sx[k] = p.spring.x, B.sy[k] = p.spring.y, B.sz[k] = p.spring.z;
    }
    scatter(lanes);
  };
  unsigned int lanes = 0;
  for (std::size_t a = begin; a < end; ++a)
  {
    const V3     xa = x[a];
    const double ra = R[a];
    for (std::uint32_t q = first[a]; q < first[a + 1]; ++q)
    {
      Pair               &p  = pp[q];
      const std::uint32_t b  = p.j;
      V3                  xb = x[b];
      if (p.image != Periodicity::identity)
        xb = transforms[p.image].apply(xb);
      const V3     d    = xb - xa;
      const double r2   = dot(d, d);
      const double rs   = ra + R[b];
      const bool   keep = (r2 < rs * rs) | ((p.state & wet) != 0);
      B.dx[lanes] = d.x, B.dy[lanes] = d.y, B.dz[lanes] = d.z, B.r2[lanes] = r2;
      B.rs[lanes]    = rs;
      B.pair[lanes]  = q;
      B.first[lanes] = static_cast<std::uint32_t>(a);
      lanes += keep;
      if (!keep && p.state) // a contact that just ended loses its history
      {
        p.state  = 0;
        p.spring = {};
      }
      if (lanes == internal::PairBatch::capacity)
      {
        complete(lanes);
        lanes = 0;
      }
    }
  }
  complete(lanes);
  flush();
}
} // namespace granflow::dem
