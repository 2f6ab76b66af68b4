// DEM cost over system size (benchmarks/dem/scaling.sh): the dense sheared bed of
// dem_benchmark.cc (thesis material, fill height 45 mm, rough bottom whose half y >= L_y/2 moves
// in x at 1 cm/s, box periodic in x and y), in boxes of k x k tiles of a settled base bed of
// 15 mm x 15 mm (~1,000 spheres). Tiling the settled periodic bed gives every size the same
// packing, so the time per particle-step measures the algorithm, not a different bed; the
// moving half is re-assigned to y >= L_y/2 of the tiled box. Every size starts from the tiled
// state without tangential history and is timed over the same number of steps (the same number
// of list rebuilds per step); small sizes are repeated from the same state to time >= 3 s.
//   dem_scaling STEPS THREADS TILES...    e.g. dem_scaling 1000 2 1 2 3 5 7 10
#include "dem_calibration/dem/simulation.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

using namespace granflow::dem;

namespace
{
/** @brief A k x k tiling of the settled periodic bed @p base, ready to shear. */
std::unique_ptr<Engine> tiled(const Engine        &base,
                              const DemParameters &p,
                              const int            k,
                              const unsigned int   threads,
                              const double         dt)
{
  auto e                  = std::make_unique<Engine>(threads);
  e->contact              = base.contact;
  e->density              = base.density;
  e->gravity              = base.gravity;
  e->skin                 = base.skin;
  e->wall_motion          = base.wall_motion;
  e->periodicity.kind     = Periodicity::Kind::box;
  e->periodicity.length   = {{k * p.box_x, k * p.box_y, 0}};
  e->periodicity.periodic = {{true, true, false}};
  e->periodicity.setup();
  const double Ly = k * p.box_y;
  for (int ty = 0; ty < k; ++ty)
    for (int tx = 0; tx < k; ++tx)
      for (std::size_t i = 0; i < base.size(); ++i)
      {
        const V3     x{base.position[i].x + tx * p.box_x,
                   base.position[i].y + ty * p.box_y,
                   base.position[i].z};
        std::uint8_t f = base.flags[i];
        if (f & particle_flags::fixed)
          f = particle_flags::fixed | (x.y >= 0.5 * Ly ? particle_flags::rotating : 0);
        e->add_particle(x, base.radius[i], f, base.velocity[i], base.angular_velocity[i]);
      }
  e->set_time_step(dt);
  e->walls_moving = true;
  return e;
}
} // namespace

int main(int argc, char **argv)
{
  if (argc < 4)
  {
    std::fprintf(stderr, "usage: %s STEPS THREADS TILES...\n", argv[0]);
    return 2;
  }
  const long         steps   = std::atol(argv[1]);
  const unsigned int threads = std::atoi(argv[2]);
  if (steps < 1 || threads < 1)
  {
    std::fprintf(stderr, "dem_scaling: STEPS and THREADS must be >= 1\n");
    return 2;
  }
  DemParameters p;
  p.geometry          = "periodic box";
  p.box_x             = 0.015;
  p.box_y             = 0.015;
  p.fill_height       = 0.045;
  p.box_wall_velocity = 0.01;
  Engine settle(2);
  build_system(settle, p);
  const double dt = choose_time_step(settle, p);
  settle.set_time_step(dt);
  settle.contact.normal_damping = 5e-3; // settle quickly; timing uses the thesis damping
  std::fprintf(stderr, "settling the base bed of %zu particles ...\n", settle.size());
  settle.run(std::lround(0.3 / dt));
  settle.contact.normal_damping = p.contact.normal_damping;

  for (int a = 3; a < argc; ++a)
  {
    const int k = std::atoi(argv[a]);
    if (k < 1)
    {
      std::fprintf(stderr, "dem_scaling: TILES must be >= 1\n");
      return 2;
    }
    const std::size_t n    = settle.size() * k * k;
    const int         reps = std::max(1L, std::lround(3e7 / (double(n) * steps)));
    double            wall = 0;
    std::size_t       free = 0, pairs = 0;
    for (int r = 0; r < reps; ++r)
    {
      auto e = tiled(settle, p, k, threads, dt);
      e->build_lists(); // list set-up before the clock, as a continued run has it
      const auto start = std::chrono::steady_clock::now();
      e->run(steps);
      wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      free  = e->n_free();
      pairs = e->pairs.size();
    }
    std::printf("tiles=%d particles=%zu free=%zu pairs=%zu threads=%u steps=%ld reps=%d "
                "wall=%.3f ns_per_particle_step=%.2f\n",
                k,
                n,
                free,
                pairs,
                threads,
                steps,
                reps,
                wall,
                1e9 * wall / (double(n) * steps * reps));
    std::fflush(stdout);
  }
  return 0;
}
