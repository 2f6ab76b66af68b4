// granflow side of the DEM benchmark against LAMMPS (run_benchmark.sh): a dense bed of about
// 11,000 spheres of the thesis material in a box periodic in x and y on a rough bottom whose
// half y >= L_y/2 moves slowly in x (a linear split-bottom shear). The bed is settled, written
// as a LAMMPS data file + input script with the same contact law, dt and skin, then timed in
// granflow on 1 and 2 threads, dry and with liquid bridges and migration.
// Every configuration is timed REPEATS times (one line each); particle-steps count every atom,
// free and wall, as LAMMPS' "Loop time ... with N atoms" does.
//   dem_benchmark OUTDIR [STEPS] [REPEATS] [CASES]
// CASES: comma-separated of dry:THREADS and wet:THREADS (default dry:1,dry:2,wet:1,wet:2).
// The settled bed is kept in OUTDIR/settled_bed.chk: a second call with the same OUTDIR times
// the same bed without settling again (so two builds can be compared on one bed).
#include "dem_calibration/dem/force_loop.h"
#include "dem_calibration/dem/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace granflow::dem;

namespace
{
/** @brief FNV-1a hash of the positions and velocities: equal hashes = bitwise equal runs. */
unsigned long long state_hash(const Engine &e)
{
  std::uint64_t h    = 1469598103934665603ull;
  auto          feed = [&](const std::vector<V3> &v)
  {
    const auto *bytes = reinterpret_cast<const unsigned char *>(v.data());
    for (std::size_t k = 0; k < v.size() * sizeof(V3); ++k)
      h = (h ^ bytes[k]) * 1099511628211ull;
  };
  // in id order: the engine re-sorts its arrays
  std::vector<std::size_t> by_id(e.size());
  for (std::size_t i = 0; i < e.size(); ++i)
    by_id[e.id[i]] = i;
  std::vector<V3> x(e.size()), v(e.size());
  for (std::size_t k = 0; k < e.size(); ++k)
    x[k] = e.position[by_id[k]], v[k] = e.velocity[by_id[k]];
  feed(x);
  feed(v);
  return h;
}
/** @brief CPU time of the process (s), all threads: on a busy machine a 1-thread run's CPU
 * time is what it would take alone, its wall time is not. */
double cpu_seconds()
{
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}
} // namespace

int main(int argc, char **argv)
{
  if (argc < 2)
  {
    std::fprintf(stderr, "usage: %s OUTDIR [STEPS] [REPEATS]\n", argv[0]);
    return 2;
  }
  const std::string out     = argv[1];
  const long        steps   = argc > 2 ? std::atol(argv[2]) : 2000;
  const int         repeats = argc > 3 ? std::max(1, std::atoi(argv[3])) : 3;
  std::vector<std::pair<bool, unsigned int>> cases; // (wet, threads)
  {
    std::stringstream list(argc > 4 ? argv[4] : "dry:1,dry:2,wet:1,wet:2");
    std::string       item;
    while (std::getline(list, item, ','))
    {
      const auto colon = item.find(':');
      const int  n     = colon == std::string::npos ? 0 : std::atoi(item.c_str() + colon + 1);
      const auto kind  = item.substr(0, colon);
      if ((kind != "dry" && kind != "wet") || n < 1)
      {
        std::fprintf(
            stderr, "dem_benchmark: case '%s' is not dry:THREADS or wet:THREADS\n", item.c_str());
        return 2;
      }
      cases.emplace_back(kind == "wet", unsigned(n));
    }
  }
  DemParameters p;
  p.geometry          = "periodic box";
  p.box_x             = 0.05;
  p.box_y             = 0.05;
  p.fill_height       = 0.045;
  p.box_wall_velocity = 0.01;
  p.threads           = 2;
  Engine settle(2);
  build_system(settle, p);
  const double      dt     = choose_time_step(settle, p);
  const std::string cached = out + "/settled_bed.chk";
  if (std::ifstream saved{cached, std::ios::binary})
  {
    std::fprintf(stderr, "reusing the settled bed of %s\n", cached.c_str());
    settle.load(saved, cached);
  }
  else
  {
    settle.set_time_step(dt);
    settle.contact.normal_damping = 5e-3; // settle quickly; timing uses the thesis damping
    std::fprintf(stderr, "settling %zu particles (%zu free) ...\n", settle.size(), settle.n_free());
    settle.run(std::lround(0.3 / dt));
    settle.contact.normal_damping = p.contact.normal_damping;
    settle.walls_moving           = true;
    std::ofstream keep(cached, std::ios::binary);
    settle.save(keep);
  }
  std::stringstream state;
  settle.save(state);

  // LAMMPS data file and input script for the same state and contact law
  {
    std::ofstream data(out + "/bench.data");
    double        zlo = 1e300, zhi = -1e300;
    for (const V3 &x : settle.position)
      zlo = std::min(zlo, x.z), zhi = std::max(zhi, x.z);
    data.precision(17);
    data << "granflow DEM benchmark bed\n\n"
         << settle.size() << " atoms\n3 atom types\n\n"
         << "0 " << p.box_x << " xlo xhi\n0 " << p.box_y << " ylo yhi\n"
         << zlo - 0.005 << " " << zhi + 0.02 << " zlo zhi\n\nAtoms # sphere\n\n";
    for (std::size_t i = 0; i < settle.size(); ++i)
    {
      const int type = particle_flags::lammps_type(settle.flags[i]);
      const V3 &x    = settle.position[i];
      data << i + 1 << " " << type << " " << 2 * settle.radius[i] << " " << p.density << " " << x.x
           << " " << x.y << " " << x.z << "\n";
    }
    data << "\nVelocities\n\n";
    for (std::size_t i = 0; i < settle.size(); ++i)
    {
      const V3 &v = settle.velocity[i], &w = settle.angular_velocity[i];
      data << i + 1 << " " << v.x << " " << v.y << " " << v.z << " " << w.x << " " << w.y << " "
           << w.z << "\n";
    }
    // LAMMPS damps with m_eff * gamma_n; granflow with a constant gamma_o (kg/s): use the
    // mean-particle m_eff for gamma_n = gamma_o / m_eff.
    const double  mean_mass = p.density * M_PI / 6 * std::pow(p.mean_diameter(), 3);
    std::ofstream in(out + "/bench.in");
    in.precision(17);
    // processors * * 1: the bed is thin in z; LAMMPS' default grid splits the tall, mostly
    // empty z of the box and puts every particle on one rank
    in << "units si\natom_style sphere\nboundary p p f\nnewton off\ncomm_modify vel yes\n"
       << "processors * * 1\n"
       << "read_data bench.data\n"
       << "group flow type 1\ngroup wall type 2 3\ngroup moving type 3\ngroup static type 2\n"
       << "neighbor " << p.skin << " bin\nneigh_modify delay 0 every 1 check yes exclude type 2 2 "
       << "exclude type 3 3 exclude type 2 3\n"
       << "pair_style gran/hooke/history " << p.contact.normal_stiffness << " "
       << p.contact.tangential_stiffness << " " << p.contact.normal_damping / (mean_mass / 2)
       << " 0 " << p.contact.sliding_friction << " 1\npair_coeff * *\n"
       << "timestep " << dt << "\n"
       << "fix integrate flow nve/sphere\nfix gravity flow gravity 9.81 vector 0 0 -1\n"
       << "fix still static setforce 0 0 0\nvelocity static set 0 0 0\n"
       << "fix shear moving move linear " << p.box_wall_velocity << " 0 0\n"
       << "thermo 1000\nrun " << steps << "\n";
  }

  for (const auto &[wet, threads] : cases)
    for (int repeat = 0; repeat < repeats; ++repeat)
    {
      Engine e(threads);
      state.seekg(0);
      e.load(state);
      if (const char *skin = std::getenv("DEM_BENCHMARK_SKIN")) // study of the rebuild policy
        e.skin = std::atof(skin);
      // the contact kernel's instruction set (bitwise the same results): baseline or the widest
      if (const char *kernel = std::getenv("DEM_BENCHMARK_KERNEL"))
        ForceLoop::vector_kernel =
            std::string(kernel) == "baseline" ? VectorKernel::baseline : widest_vector_kernel();
      std::size_t bridges = 0;
      if (wet)
      {
        // Willett bridges and liquid migration on (Table 5.1: sigma = 0.01 N/m, theta = 20 deg,
        // V_f0 = 50 nl, beta = 0.03), every pair within its rupture distance wet at the start
        // (initial condition B, the costly end: each pair carries a bridge).
        e.contact.adhesion          = AdhesionModel::willett;
        e.contact.surface_tension   = 0.01;
        e.contact.contact_angle     = 20 * M_PI / 180;
        e.contact.liquid_migration  = true;
        e.contact.max_bridge_volume = 0.03 * std::pow(0.5 * p.mean_diameter(), 3);
        e.build_lists(); // the interaction range grows by the rupture distance
        bridges = e.set_bridges(50e-12 * e.n_free());
      }
      const auto   builds_before = e.n_list_builds();
      const auto   start         = std::chrono::steady_clock::now();
      const double cpu_start     = cpu_seconds();
      e.run(steps);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double cpu    = cpu_seconds() - cpu_start;
      const auto   events = e.liquid_events();
      std::fprintf(stderr,
                   "pairs in list %zu, contacts %llu\n",
                   e.pairs.size(),
                   (unsigned long long)e.energy().contacts);
      char liquid[160] = "";
      if (wet)
        std::snprintf(liquid,
                      sizeof liquid,
                      " bridges=%zu formations=%llu ruptures=%llu",
                      bridges,
                      (unsigned long long)events.formations,
                      (unsigned long long)events.ruptures);
      std::printf("%s threads=%u atoms=%zu%s steps=%ld list_builds=%llu state=%016llx cpu=%.3f s "
                  "wall=%.3f s particle_steps_per_s=%.4g\n",
                  wet ? "granflow-wet" : "granflow",
                  threads,
                  e.size(),
                  liquid,
                  steps,
                  (unsigned long long)(e.n_list_builds() - builds_before),
                  state_hash(e),
                  cpu,
                  wall,
                  double(e.size()) * steps / wall);
      std::fflush(stdout);
    }
  return 0;
}
