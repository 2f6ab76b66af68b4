#pragma once

#include <cstdint>

namespace granflow::dem::internal
{
/**
 * @brief The pairs of one force batch that need a contact law (touching or wet), as a
 * structure of arrays: the gather stage fills the inputs in pair order, the kernel computes the
 * contact geometry, the normal and the tangential law lane by lane (a loop the compiler
 * vectorises), and the scatter stage adds the forces in pair order. Every lane does the same
 * operations as the scalar loop did, so results are bitwise those of one pair at a time.
 */
struct PairBatch
{
  static constexpr unsigned int capacity = 128;
  // inputs: d = x_b - x_a, dv = v_a - v_b, w = r_a w_a + r_b w_b, r_a + r_b, spring
  alignas(64) double dx[capacity], dy[capacity], dz[capacity];
  alignas(64) double dvx[capacity], dvy[capacity], dvz[capacity];
  alignas(64) double wx[capacity], wy[capacity], wz[capacity];
  alignas(64) double rs[capacity], r2[capacity];
  alignas(64) double sx[capacity], sy[capacity], sz[capacity];
  // outputs: contact normal, overlap, force on a (repulsion + friction), n x f_t, energy;
  // the updated spring overwrites sx, sy, sz
  alignas(64) double nx[capacity], ny[capacity], nz[capacity], delta[capacity];
  alignas(64) double fx[capacity], fy[capacity], fz[capacity];
  alignas(64) double tx[capacity], ty[capacity], tz[capacity], elastic[capacity];
  // pair and first particle of every lane
  std::uint32_t pair[capacity], first[capacity];
};
} // namespace granflow::dem::internal
