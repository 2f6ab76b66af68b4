#include "dem_calibration/dem/engine.h"

#include "core/input_error.h"
#include "core/parameter_helpers.h"
#include "dem_calibration/dem/checkpoint_fields.h"
#include "dem_calibration/dem/force_loop.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <istream>
#include <limits>
#include <numeric>
#include <ostream>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace granflow::dem
{
namespace
{
inline int code_x(const int c)
{
  return c % 3 - 1;
}
inline int code_y(const int c)
{
  return c / 3 % 3 - 1;
}
inline int code_z(const int c)
{
  return c / 9 - 1;
}
inline int make_code(const int kx, const int ky, const int kz)
{
  return (kx + 1) + 3 * (ky + 1) + 9 * (kz + 1);
}

/** Euclidean distance of @p x to the half plane {theta = alpha, r >= 0} (all z). */
double distance_to_half_plane(const V3 &x, const double alpha)
{
  const double c = std::cos(alpha), s = std::sin(alpha);
  const double along         = x.x * c + x.y * s;
  const double perpendicular = -x.x * s + x.y * c;
  return along >= 0 ? std::abs(perpendicular) : std::sqrt(x.x * x.x + x.y * x.y);
}
} // namespace



double ContactParameters::max_interaction_gap() const
{
  switch (adhesion)
  {
    case AdhesionModel::none:
      return 0;
    case AdhesionModel::willett:
    {
      const double v = liquid_migration ? max_bridge_volume : bridge_volume;
      return (1 + contact_angle / 2) * std::cbrt(v); // Eq. 5.3
    }
    case AdhesionModel::linear:
      return linear_adhesive_stiffness > 0 ? linear_max_force / linear_adhesive_stiffness : 0;
  }
  return 0;
}



void Periodicity::setup()
{
  for (int c = 0; c < 27; ++c)
  {
    Transform t;
    if (kind == Kind::wedge)
    {
      const double a = code_x(c) * angle;
      t.c            = std::cos(a);
      t.s            = std::sin(a);
      if (code_x(c) == 0)
        t.c = 1, t.s = 0;
    }
    else if (kind == Kind::box)
      t.t = {code_x(c) * length[0], code_y(c) * length[1], code_z(c) * length[2]};
    transforms[c] = t;
  }
}



int Periodicity::compose(const int c, const int m_a, const int m_b)
{
  const int kx = code_x(c) + code_x(m_a) - code_x(m_b);
  const int ky = code_y(c) + code_y(m_a) - code_y(m_b);
  const int kz = code_z(c) + code_z(m_a) - code_z(m_b);
  if (std::abs(kx) > 1 || std::abs(ky) > 1 || std::abs(kz) > 1)
    return -1;
  return make_code(kx, ky, kz);
}



Engine::Engine(const unsigned int n_threads_)
    : n_threads(std::max(1u, n_threads_))
{
  periodicity.setup();
  sums.resize(n_threads);
  thread_hits.resize(n_threads);
  pair_batches.resize(n_threads);
  thread_load.resize(n_threads);
  touched.assign(n_threads, {0, 0});
  thread_pairs.resize(n_threads);
  for (unsigned int t = 1; t < n_threads; ++t)
    workers.emplace_back(&Engine::worker, this, t);
}



Engine::~Engine()
{
  stopping.store(true, std::memory_order_release);
  {
    std::lock_guard<std::mutex> lock(mutex);
    job_generation.fetch_add(1, std::memory_order_release);
  }
  wake.notify_all();
  for (auto &w : workers)
    w.join();
}



namespace
{
/** @brief One spin of a wait loop: tells the core that this is a spin (frees the pipeline for
 * the other hardware thread, saves power). */
inline void spin_pause()
{
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

/** @brief How long a thread spins for the next job or for the others to finish before it
 * sleeps: a time step of a small system is shorter than waking a sleeping thread. */
constexpr auto spin_time = std::chrono::microseconds(200);
} // namespace



void Engine::worker(const unsigned int thread)
{
  std::uint64_t seen = 0;
  for (;;)
  {
    // Spin for the next job, then sleep until it comes.
    const auto start = std::chrono::steady_clock::now();
    for (unsigned int k = 1; job_generation.load(std::memory_order_acquire) == seen; ++k)
    {
      spin_pause();
      if (k % 256 == 0 && std::chrono::steady_clock::now() - start > spin_time)
      {
        std::unique_lock<std::mutex> lock(mutex);
        wake.wait(lock, [&] { return job_generation.load(std::memory_order_acquire) != seen; });
        break;
      }
    }
    seen = job_generation.load(std::memory_order_acquire);
    if (stopping.load(std::memory_order_acquire))
      return;
    job(job_context, thread);
    if (busy.fetch_sub(1, std::memory_order_acq_rel) == 1)
    {
      std::lock_guard<std::mutex> lock(mutex); // the caller may be about to sleep
      done.notify_one();
    }
  }
}



void Engine::run_parallel(void (*work)(void *, unsigned int), void *context)
{
  job         = work;
  job_context = context;
  busy.store(n_threads - 1, std::memory_order_relaxed);
  {
    std::lock_guard<std::mutex> lock(mutex); // a worker may be about to sleep
    job_generation.fetch_add(1, std::memory_order_release);
  }
  wake.notify_all();
  work(context, 0);
  const auto start = std::chrono::steady_clock::now();
  for (unsigned int k = 1; busy.load(std::memory_order_acquire) != 0; ++k)
  {
    spin_pause();
    if (k % 256 == 0 && std::chrono::steady_clock::now() - start > spin_time)
    {
      std::unique_lock<std::mutex> lock(mutex);
      done.wait(lock, [&] { return busy.load(std::memory_order_acquire) == 0; });
      break;
    }
  }
}



std::size_t
Engine::add_particle(const V3 &x, const double r, const std::uint8_t f, const V3 &v, const V3 &w)
{
  const std::size_t i = position.size();
  position.push_back(x);
  reference.push_back(x);
  velocity.push_back(v);
  angular_velocity.push_back(w);
  force.push_back({});
  torque.push_back({});
  radius.push_back(r);
  const double m = density * 4.0 / 3.0 * M_PI * r * r * r;
  mass.push_back(m);
  const bool fixed = f & particle_flags::fixed;
  inverse_mass.push_back(fixed ? 0.0 : 1.0 / m);
  inverse_inertia.push_back(fixed ? 0.0 : 1.0 / (0.4 * m * r * r));
  film.push_back(0);
  id.push_back(static_cast<std::int64_t>(i)); // particles are never removed: ids stay unique
  flags.push_back(f);
  velocity_sum.push_back({});
  lists_valid = false;
  return i;
}



std::vector<std::size_t> Engine::freeze_outside(const V3 &low, const V3 &high)
{
  std::vector<std::size_t> frozen;
  for (std::size_t i = 0; i < size(); ++i)
  {
    const V3 &x = position[i];
    if ((flags[i] & particle_flags::fixed) || (x.x >= low.x && x.y >= low.y && x.z >= low.z &&
                                               x.x <= high.x && x.y <= high.y && x.z <= high.z))
      continue;
    flags[i] |= particle_flags::fixed;
    flags[i] &= ~(particle_flags::rotating | particle_flags::counter_moving);
    inverse_mass[i] = inverse_inertia[i] = 0;
    velocity[i] = angular_velocity[i] = {};
    reference[i]                      = x;
    frozen.push_back(i);
  }
  return frozen;
}



std::size_t Engine::n_free() const
{
  return std::count_if(
      flags.begin(), flags.end(), [](std::uint8_t f) { return !(f & particle_flags::fixed); });
}



std::size_t Engine::index_of(const std::int64_t i) const
{
  const auto it = std::find(id.begin(), id.end(), i);
  if (it == id.end())
    throw std::out_of_range("no particle with id " + std::to_string(i));
  return it - id.begin();
}



double Engine::collision_time(const double k, const double gamma, const double m_eff)
{
  const double w2 = k / m_eff - std::pow(gamma / (2 * m_eff), 2);
  return w2 > 0 ? M_PI / std::sqrt(w2) : std::numeric_limits<double>::infinity();
}



double Engine::smallest_collision_time() const
{
  // The lightest pair: the two lightest free particles, or the lightest against a wall.
  double m1 = std::numeric_limits<double>::infinity(), m2 = m1;
  bool   has_wall = false;
  for (std::size_t i = 0; i < size(); ++i)
  {
    if (flags[i] & particle_flags::fixed)
    {
      has_wall = true;
      continue;
    }
    if (mass[i] < m1)
      m2 = m1, m1 = mass[i];
    else if (mass[i] < m2)
      m2 = mass[i];
  }
  double       t = std::numeric_limits<double>::infinity();
  const double k = contact.normal_stiffness, g = contact.normal_damping;
  if (std::isfinite(m2))
    t = std::min(t, collision_time(k, g, m1 * m2 / (m1 + m2)));
  if (has_wall && std::isfinite(m1))
    t = std::min(t, collision_time(k, g, m1));
  if (std::isfinite(m1) && !std::isfinite(m2))
    t = std::min(t, collision_time(k, g, m1 / 2));
  // the tangential spring oscillates too; its period must be resolved as well
  if (contact.tangential_stiffness > 0 && std::isfinite(m1))
    t = std::min(t, collision_time(contact.tangential_stiffness, 0, m1 / 2) * std::sqrt(2.0 / 7.0));
  return t;
}



double Engine::interaction_range() const
{
  return contact.max_interaction_gap();
}



void Engine::update_partition()
{
  partition.assign(n_threads + 1, 0);
  const std::size_t n     = size();
  const std::size_t total = pairs.size();
  std::size_t       i     = 0;
  for (unsigned int t = 1; t < n_threads; ++t)
  {
    const std::size_t target = total * t / n_threads;
    while (i < n && first[i] < target)
      ++i;
    partition[t] = i;
  }
  partition[n_threads] = n;
  // the particles each thread's pairs reach
  for (unsigned int t = 0; t < n_threads; ++t)
  {
    std::size_t low = partition[t], high = partition[t + 1];
    for (std::size_t q = first[partition[t]]; q < first[partition[t + 1]]; ++q)
    {
      low  = std::min<std::size_t>(low, pairs[q].j);
      high = std::max<std::size_t>(high, pairs[q].j + 1);
    }
    touched[t] = {low, high};
  }
}



void Engine::sort_particles(const std::vector<std::uint32_t> &order)
{
  auto permute = [&](auto &v)
  {
    auto copy = v;
    for (std::size_t k = 0; k < order.size(); ++k)
      v[k] = copy[order[k]];
  };
  permute(position);
  permute(reference);
  permute(velocity);
  permute(angular_velocity);
  permute(force);
  permute(torque);
  permute(radius);
  permute(mass);
  permute(inverse_mass);
  permute(inverse_inertia);
  permute(film);
  permute(id);
  permute(flags);
  permute(velocity_sum);
}



// The pairs in which each particle is j (a counting sort by j), for liquid redistribution.
void Engine::build_reverse_index()
{
  const std::size_t n = size();
  reverse_first.assign(n + 1, 0);
  for (const Pair &p : pairs)
    ++reverse_first[p.j + 1];
  for (std::size_t i = 0; i < n; ++i)
    reverse_first[i + 1] += reverse_first[i];
  reverse_pairs.resize(pairs.size());
  {
    std::vector<std::uint32_t> fill(reverse_first.begin(), reverse_first.end() - 1);
    for (std::size_t k = 0; k < pairs.size(); ++k)
      reverse_pairs[fill[pairs[k].j]++] = k;
  }
  reverse_valid = true;
}



void Engine::build_lists()
{
  const std::size_t  n = size();
  const Periodicity &P = periodicity;

  // 1. Bring every particle back into the domain; remember the image shift applied.
  std::vector<std::uint8_t> &shift = build_shift;
  shift.assign(n, Periodicity::identity);
  parallel(
      [&](const unsigned int t)
      {
        const std::size_t begin = n * t / n_threads, end = n * (t + 1) / n_threads;
        if (P.kind == Periodicity::Kind::wedge)
          for (std::size_t i = begin; i < end; ++i)
          {
            double theta = std::atan2(position[i].y, position[i].x);
            if (theta < 0)
              theta += 2 * M_PI;
            if (theta < P.angle)
              continue;
            const double middle = 0.5 * (P.angle + 2 * M_PI);
            shift[i]            = make_code(theta < middle ? -1 : 1, 0, 0);
          }
        else if (P.kind == Periodicity::Kind::box)
          for (std::size_t i = begin; i < end; ++i)
          {
            int          k[3] = {0, 0, 0};
            const double x[3] = {position[i].x, position[i].y, position[i].z};
            for (int d = 0; d < 3; ++d)
              if (P.periodic[d])
                k[d] = x[d] < 0 ? 1 : (x[d] >= P.length[d] ? -1 : 0);
            shift[i] = make_code(k[0], k[1], k[2]);
          }
        for (std::size_t i = begin; i < end; ++i)
          if (shift[i] != Periodicity::identity)
          {
            const auto &T       = P.transforms[shift[i]];
            position[i]         = T.apply(position[i]);
            reference[i]        = T.apply(reference[i]);
            velocity[i]         = T.rotate(velocity[i]);
            angular_velocity[i] = T.rotate(angular_velocity[i]);
          }
      });

  // 2. Keep the history of active pairs, keyed by ids and image (composed with the shifts).
  std::vector<History> old;
  if (!lists_valid && !pending_history.empty())
  {
    old.swap(pending_history);
    std::unordered_map<std::int64_t, std::size_t> index;
    index.reserve(2 * n);
    for (std::size_t i = 0; i < n; ++i)
      index.emplace(id[i], i);
    for (History &h : old)
    {
      // the pending keys are in the frame before step 1 mapped the particles back
      const std::size_t ia = index.at(h.a), ib = index.at(h.b);
      h.image  = Periodicity::compose(h.image, shift[ia], shift[ib]);
      h.spring = P.transforms[shift[ia]].rotate(h.spring);
    }
    std::sort(old.begin(), old.end());
  }
  // otherwise the previous lists themselves are the history: a pair keeps its owner (the
  // particle of smaller id), so step 7 matches the pairs of each owner only
  const bool carry_lists = lists_valid && old.empty();
  if (carry_lists)
  {
    old_first.swap(first);
    old_pairs.swap(pairs);
  }

  const double range = interaction_range();
  double       r_max = 0;
  for (std::size_t i = 0; i < n; ++i)
    r_max = std::max(r_max, radius[i]);
  const double cut    = 2 * r_max + range + skin;
  const double margin = cut;

  // 3. Ghost images near the periodic boundaries.
  ghost_position.clear();
  ghost_index.clear();
  ghost_image.clear();
  if (P.kind == Periodicity::Kind::wedge)
  {
    for (std::size_t i = 0; i < n; ++i)
    {
      if (distance_to_half_plane(position[i], 0) <= margin)
      {
        const int c = make_code(1, 0, 0);
        ghost_position.push_back(P.transforms[c].apply(position[i]));
        ghost_index.push_back(i);
        ghost_image.push_back(c);
      }
      if (distance_to_half_plane(position[i], P.angle) <= margin)
      {
        const int c = make_code(-1, 0, 0);
        ghost_position.push_back(P.transforms[c].apply(position[i]));
        ghost_index.push_back(i);
        ghost_image.push_back(c);
      }
    }
  }
  else if (P.kind == Periodicity::Kind::box)
  {
    for (std::size_t i = 0; i < n; ++i)
    {
      const double x[3] = {position[i].x, position[i].y, position[i].z};
      int          low[3], high[3];
      for (int d = 0; d < 3; ++d)
      {
        low[d] = high[d] = 0;
        if (P.periodic[d])
        {
          if (x[d] < margin)
            high[d] = 1;
          if (x[d] > P.length[d] - margin)
            low[d] = -1;
        }
      }
      for (int kz = low[2]; kz <= high[2]; ++kz)
        for (int ky = low[1]; ky <= high[1]; ++ky)
          for (int kx = low[0]; kx <= high[0]; ++kx)
          {
            const int c = make_code(kx, ky, kz);
            if (c == Periodicity::identity)
              continue;
            ghost_position.push_back(P.transforms[c].apply(position[i]));
            ghost_index.push_back(i);
            ghost_image.push_back(c);
          }
    }
  }

  // 4. Linked cells over the bounding box of particles and ghosts.
  const std::size_t n_ghosts = ghost_position.size();
  V3                lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  auto              extend = [&](const V3 &x)
  {
    lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
    hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
  };
  for (std::size_t i = 0; i < n; ++i)
  {
    if (!std::isfinite(position[i].x + position[i].y + position[i].z))
      throw ComputationError("particle " + std::to_string(id[i]) +
                             " has a non-finite position: the time step is too large or the "
                             "contact parameters are unstable");
    extend(position[i]);
  }
  for (const V3 &x : ghost_position)
    extend(x);
  if (fixed_grid)
    lo = grid_low, hi = grid_high;
  double h = cut;
  int    nc[3];
  for (;;)
  {
    nc[0] = std::max(1, static_cast<int>((hi.x - lo.x) / h));
    nc[1] = std::max(1, static_cast<int>((hi.y - lo.y) / h));
    nc[2] = std::max(1, static_cast<int>((hi.z - lo.z) / h));
    if (double(nc[0]) * nc[1] * nc[2] <= 4e6)
      break;
    h *= 1.5;
  }
  const double inv_h[3] = {nc[0] / std::max(hi.x - lo.x, 1e-300) * (1 - 1e-12),
                           nc[1] / std::max(hi.y - lo.y, 1e-300) * (1 - 1e-12),
                           nc[2] / std::max(hi.z - lo.z, 1e-300) * (1 - 1e-12)};
  auto         cell_of  = [&](const V3 &x, int &cx, int &cy, int &cz)
  {
    cx = std::min(nc[0] - 1, std::max(0, static_cast<int>((x.x - lo.x) * inv_h[0])));
    cy = std::min(nc[1] - 1, std::max(0, static_cast<int>((x.y - lo.y) * inv_h[1])));
    cz = std::min(nc[2] - 1, std::max(0, static_cast<int>((x.z - lo.z) * inv_h[2])));
    return cx + nc[0] * (cy + nc[1] * cz);
  };
  const std::size_t n_cells = std::size_t(nc[0]) * nc[1] * nc[2];

  // 5. Now and then, sort the particles by cell for locality (ghosts refer to indices: redo).
  // old_index[new] and new_index[old] map the indices of the previous lists.
  std::vector<std::uint32_t> &old_index = build_old_index, &new_index = build_new_index;
  old_index.resize(n);
  new_index.resize(n);
  std::iota(old_index.begin(), old_index.end(), 0);
  std::iota(new_index.begin(), new_index.end(), 0);
  if (sort_interval > 0 && list_builds % sort_interval == 0)
  {
    std::vector<std::uint64_t> key(n);
    int                        cx, cy, cz;
    for (std::size_t i = 0; i < n; ++i)
      key[i] = cell_of(position[i], cx, cy, cz);
    std::stable_sort(old_index.begin(),
                     old_index.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
    for (std::size_t k = 0; k < n; ++k)
      new_index[old_index[k]] = k;
    sort_particles(old_index);
    for (auto &g : ghost_index)
      g = new_index[g];
  }

  // The entries (particles, then ghosts) in cell order, with what the pair search reads, so
  // that the candidates of a row of three cells are contiguous in memory.
  std::vector<std::uint32_t> &entry_cell = build_entry_cell;
  entry_cell.resize(n + n_ghosts);
  cell_start.assign(n_cells + 1, 0);
  parallel(
      [&](const unsigned int t)
      {
        const std::size_t m     = n + n_ghosts;
        const std::size_t begin = m * t / n_threads, end = m * (t + 1) / n_threads;
        int               cx, cy, cz;
        for (std::size_t e = begin; e < end; ++e)
          entry_cell[e] = cell_of(e < n ? position[e] : ghost_position[e - n], cx, cy, cz);
      });
  for (std::size_t e = 0; e < n + n_ghosts; ++e)
    ++cell_start[entry_cell[e] + 1];
  for (std::size_t c = 0; c < n_cells; ++c)
    cell_start[c + 1] += cell_start[c];
  const std::size_t n_entries = n + n_ghosts;
  cell_entry.resize(n_entries);
  {
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t e = 0; e < n_entries; ++e)
    {
      CellEntry &c = cell_entry[fill[entry_cell[e]]++];
      if (e < n)
        c.x = position[e], c.index = e, c.image = Periodicity::identity;
      else
        c.x = ghost_position[e - n], c.index = ghost_index[e - n], c.image = ghost_image[e - n];
      c.radius = radius[c.index];
      c.id     = id[c.index];
      c.fixed  = flags[c.index] & particle_flags::fixed;
    }
  }

  // 6. Pairs (id[i] < id[j], not both walls) within r_i + r_j + range + skin, each thread
  // over a range of first particles; concatenated in particle order (independent of threads).
  const auto search = [&](const unsigned int t)
  {
    const std::size_t           begin = n * t / n_threads, end = n * (t + 1) / n_threads;
    std::vector<Pair>          &found = thread_pairs[t];
    std::vector<std::uint32_t> &hits  = thread_hits[t];
    found.clear();
    for (std::size_t a = begin; a < end; ++a)
    {
      const V3           xa      = position[a];
      const double       ra      = radius[a];
      const std::int64_t ida     = id[a];
      const bool         a_fixed = flags[a] & particle_flags::fixed;
      int                cx, cy, cz;
      cell_of(xa, cx, cy, cz);
      const int x_low = std::max(cx - 1, 0), x_high = std::min(cx + 1, nc[0] - 1);
      for (int dz = -1; dz <= 1; ++dz)
      {
        const int z = cz + dz;
        if (z < 0 || z >= nc[2])
          continue;
        for (int dy = -1; dy <= 1; ++dy)
        {
          const int y = cy + dy;
          if (y < 0 || y >= nc[1])
            continue;
          const std::size_t   row     = nc[0] * (y + nc[1] * std::size_t(z));
          const std::uint32_t k_begin = cell_start[row + x_low];
          const std::uint32_t k_end   = cell_start[row + x_high + 1];
          // Candidates marked without a branch (whether a candidate is kept is a coin toss
          // for the branch predictor), then the kept ones appended in order.
          hits.resize(std::max<std::size_t>(hits.size(), k_end - k_begin));
          std::uint32_t kept = 0;
          for (std::uint32_t k = k_begin; k < k_end; ++k)
          {
            const CellEntry &c     = cell_entry[k];
            const V3         d     = c.x - xa;
            const double     reach = ra + c.radius + range + skin;
            hits[kept]             = k;
            kept += (dot(d, d) < reach * reach) & (c.id > ida) & !(a_fixed & c.fixed);
          }
          for (std::uint32_t h = 0; h < kept; ++h)
          {
            const CellEntry &c = cell_entry[hits[h]];
            Pair             p;
            p.j      = c.index;
            p.image  = c.image;
            p.state  = 0;
            p.spring = {};
            p.bridge = 0;
            found.push_back(p);
          }
        }
      }
      thread_first[a + 1] = found.size();
    }
  };
  thread_first.resize(n + 1);
  parallel(search);
  first.resize(n + 1);
  first[0]            = 0;
  std::size_t n_pairs = 0;
  for (unsigned int t = 0; t < n_threads; ++t)
  {
    const std::size_t begin = n * t / n_threads, end = n * (t + 1) / n_threads;
    for (std::size_t a = begin; a < end; ++a)
      first[a + 1] = n_pairs + thread_first[a + 1];
    n_pairs += thread_pairs[t].size();
  }
  pairs.resize(n_pairs);
  parallel(
      [&](const unsigned int t)
      {
        const std::size_t begin = n * t / n_threads;
        std::copy(thread_pairs[t].begin(), thread_pairs[t].end(), pairs.begin() + first[begin]);
      });

  // 7. Restore the history.
  pair_owner.resize(pairs.size());
  parallel(
      [&](const unsigned int t)
      {
        const std::size_t begin = n * t / n_threads, end = n * (t + 1) / n_threads;
        for (std::size_t a = begin; a < end; ++a)
          for (std::uint32_t k = first[a]; k < first[a + 1]; ++k)
            pair_owner[k] = a;
      });
  std::size_t restored = 0, expected = old.size();
  if (carry_lists)
  {
    // the old pairs of each owner (old indices), matched by second particle and image
    std::vector<std::size_t> found(n_threads, 0), active(n_threads, 0);
    std::vector<char>        spans(n_threads, 0);
    parallel(
        [&](const unsigned int t)
        {
          const std::size_t begin = n * t / n_threads, end = n * (t + 1) / n_threads;
          // counted locally: the threads' entries of found/active share a cache line
          std::size_t found_here = 0, active_here = 0;
          bool        spans_here = false;
          for (std::size_t a = begin; a < end; ++a)
          {
            const std::uint32_t ao = old_index[a];
            for (std::uint32_t q = old_first[ao]; q < old_first[ao + 1]; ++q)
            {
              const Pair &o = old_pairs[q];
              if (!o.state)
                continue;
              ++active_here;
              const int image = Periodicity::compose(o.image, shift[ao], shift[o.j]);
              if (image < 0)
              {
                spans_here = true;
                continue;
              }
              const std::uint32_t j = new_index[o.j];
              for (std::uint32_t k = first[a]; k < first[a + 1]; ++k)
              {
                Pair &p = pairs[k];
                if (p.j == j && p.image == image)
                {
                  p.state  = o.state;
                  p.spring = P.transforms[shift[ao]].rotate(o.spring);
                  p.bridge = o.bridge;
                  ++found_here;
                  break;
                }
              }
            }
          }
          found[t]  = found_here;
          active[t] = active_here;
          spans[t]  = spans_here;
        });
    for (unsigned int t = 0; t < n_threads; ++t)
    {
      if (spans[t])
        throw ComputationError("a contact spans more than one periodic image; the periodic "
                               "domain is too small for the particle size");
      restored += found[t];
      expected += active[t];
    }
  }
  else if (!old.empty())
    for (std::size_t k = 0; k < pairs.size(); ++k)
    {
      Pair         &p = pairs[k];
      const History key{id[pair_owner[k]], id[p.j], p.image, 0, {}, 0};
      const auto    it = std::lower_bound(old.begin(), old.end(), key);
      if (it != old.end() && it->a == key.a && it->b == key.b && it->image == key.image)
      {
        p.state  = it->state;
        p.spring = it->spring;
        p.bridge = it->bridge;
        ++restored;
      }
    }
  if (restored != expected)
    throw ComputationError("neighbour list lost " + std::to_string(expected - restored) +
                           " active contacts (a particle moved more than the skin in one step)");

  // 8. The reverse index (pairs in which a particle is j) is made when liquid moves.
  reverse_valid = false;

  pair_force.assign(pairs.size(), V3{});
  list_position = position;
  for (unsigned int t = 0; t < n_threads; ++t)
    thread_load[t].resize(n);
  update_partition();
  lists_valid = true;
  ++list_builds;
}



void Engine::compute_all_forces()
{
  if (custom_force_pass)
  {
    parallel(custom_force_pass);
    return;
  }
  // the laws are chosen once per pass; the pass is the loop instantiated for them
  const ForceLoop::Pass pass = ForceLoop::select(contact);
  parallel([&](unsigned int t) { pass(*this, t, partition[t], partition[t + 1]); });
}



void Engine::process_liquid_events()
{
  if (!reverse_valid)
    build_reverse_index();
  const double vmax = contact.max_bridge_volume;
  // Wet bridges of particle m other than pair `skip`: its own pairs and those where it is j.
  auto for_wet_pairs = [&](std::uint32_t m, auto &&f)
  {
    for (std::uint32_t q = first[m]; q < first[m + 1]; ++q)
      if (pairs[q].state & wet)
        f(pairs[q]);
    for (std::uint32_t r = reverse_first[m]; r < reverse_first[m + 1]; ++r)
      if (pairs[reverse_pairs[r]].state & wet)
        f(pairs[reverse_pairs[r]]);
  };
  // Ruptures (Eq. 5.6): half the volume to each side, V_b/(2 N_c^m) to each wet bridge of m,
  // capped at V_max; what does not fit, and everything if m has no bridge, goes to m's film.
  for (unsigned int t = 0; t < n_threads; ++t)
  {
    const ThreadSums &s = sums[t];
    for (std::size_t e = 0; e < s.bridge_events.ruptures.size(); ++e)
    {
      const std::uint32_t q       = s.bridge_events.ruptures[e];
      const double        volume  = s.bridge_events.rupture_volumes[e];
      const double        half[2] = {0.5 * volume, volume - 0.5 * volume};
      const std::uint32_t ends[2] = {pair_owner[q], pairs[q].j};
      ++events.ruptures;
      for (int side = 0; side < 2; ++side)
      {
        const std::uint32_t m     = ends[side];
        std::size_t         count = 0;
        for_wet_pairs(m, [&](Pair &) { ++count; });
        if (count == 0)
        {
          film[m] += half[side];
          continue;
        }
        const double share = half[side] / count;
        double       left  = half[side];
        std::size_t  k     = 0;
        for_wet_pairs(m,
                      [&](Pair &p)
                      {
                        const double give = ++k == count ? left : share;
                        left -= give;
                        const double added = std::min(give, std::max(0.0, vmax - p.bridge));
                        p.bridge += added;
                        film[m] += give - added;
                      });
      }
    }
  }
  // Formations (Eq. 5.4): V_b = min(V_f^i + V_f^j, V_max), the rest stays on the films in
  // proportion to what each had.
  for (unsigned int t = 0; t < n_threads; ++t)
    for (const std::uint32_t q : sums[t].bridge_events.formations)
    {
      Pair               &p     = pairs[q];
      const std::uint32_t a     = pair_owner[q];
      const std::uint32_t b     = p.j;
      const double        total = film[a] + film[b];
      if ((p.state & wet) || !(total > 0))
        continue;
      const double bridge = std::min(total, vmax);
      const double rest   = total - bridge;
      const double fa     = rest * (film[a] / total);
      film[a]             = fa;
      film[b]             = rest - fa;
      p.bridge            = bridge;
      p.state |= wet;
      ++events.formations;
    }
}



void Engine::run(const std::uint64_t n_run)
{
  if (!lists_valid)
  {
    build_lists();
    compute_all_forces();
    const std::size_t nn = size();
    for (std::size_t i = 0; i < nn; ++i)
    {
      V3 f, t; // the threads whose pairs reach i, in thread order
      for (unsigned int th = 0; th < n_threads; ++th)
        if (touched[th].first <= i && i < touched[th].second)
          f += thread_load[th][i].force, t += thread_load[th][i].torque;
      if (!(flags[i] & particle_flags::fixed))
        f += mass[i] * gravity;
      force[i] = f, torque[i] = t;
    }
  }
  const std::size_t n           = size();
  const double      dt          = time_step;
  const bool        cylindrical = average_frame == AverageFrame::cylindrical;
  const bool migration = contact.liquid_migration && contact.adhesion == AdhesionModel::willett;
  velocity_sum.resize(n);
  std::vector<double> &max_move = thread_max_move;
  max_move.assign(n_threads, 0);

  // Wall kinematics of the step about to be taken (after wall_time advanced).
  struct WallState
  {
    double ca, sa, omega;
    V3     shift, velocity, counter_shift, counter_velocity;
  } walls;
  const auto advance_walls = [&]
  {
    if (walls_moving)
      wall_time += dt;
    const double angle     = wall_motion.angular_velocity * wall_time;
    walls.ca               = std::cos(angle);
    walls.sa               = std::sin(angle);
    walls.shift            = wall_time * wall_motion.velocity;
    walls.omega            = walls_moving ? wall_motion.angular_velocity : 0.0;
    walls.velocity         = walls_moving ? wall_motion.velocity : V3{};
    walls.counter_shift    = wall_time * wall_motion.counter_velocity;
    walls.counter_velocity = walls_moving ? wall_motion.counter_velocity : V3{};
  };
  // First half kick and drift of particle i; kinematic walls. Returns |x - x_list|^2.
  const auto kick_drift = [&](const std::size_t i)
  {
    const std::uint8_t f = flags[i];
    if (!(f & particle_flags::fixed))
    {
      velocity[i] += (0.5 * dt * inverse_mass[i]) * force[i];
      angular_velocity[i] += (0.5 * dt * inverse_inertia[i]) * torque[i];
      position[i] += dt * velocity[i];
    }
    else if ((f & particle_flags::rotating) && walls_moving)
    {
      const V3 &r = reference[i];
      position[i] =
          V3{walls.ca * r.x - walls.sa * r.y, walls.sa * r.x + walls.ca * r.y, r.z} + walls.shift;
      velocity[i] =
          V3{-walls.omega * position[i].y, walls.omega * position[i].x, 0} + walls.velocity;
      angular_velocity[i] = V3{0, 0, walls.omega};
    }
    else if ((f & particle_flags::counter_moving) && walls_moving)
    {
      position[i]         = reference[i] + walls.counter_shift;
      velocity[i]         = walls.counter_velocity;
      angular_velocity[i] = {};
    }
    else if (f & (particle_flags::rotating | particle_flags::counter_moving))
    {
      velocity[i]         = {};
      angular_velocity[i] = {};
    }
    const V3 m = position[i] - list_position[i];
    return dot(m, m);
  };
  // Reduce the thread buffers of particle i in a fixed order; second half kick; velocity sum.
  const auto reduce_kick = [&](const std::size_t i)
  {
    // the threads whose pairs reach i, in thread order
    V3 f, tq;
    for (unsigned int th = 0; th < n_threads; ++th)
      if (touched[th].first <= i && i < touched[th].second)
        f += thread_load[th][i].force, tq += thread_load[th][i].torque;
    force[i]  = f;
    torque[i] = tq;
    if (!(flags[i] & particle_flags::fixed))
    {
      force[i] += mass[i] * gravity;
      velocity[i] += (0.5 * dt * inverse_mass[i]) * force[i];
      angular_velocity[i] += (0.5 * dt * inverse_inertia[i]) * torque[i];
    }
    const V3 &u = velocity[i];
    if (cylindrical)
    {
      const V3    &x = position[i];
      const double r = std::sqrt(x.x * x.x + x.y * x.y);
      const double c = r > 0 ? x.x / r : 1.0, s = r > 0 ? x.y / r : 0.0;
      velocity_sum[i] += V3{c * u.x + s * u.y, c * u.y - s * u.x, u.z};
    }
    else
      velocity_sum[i] += u;
  };

  // Per step two passes over the threads: forces, then the second half kick of this step fused
  // with the first half kick and drift of the next (one synchronisation less per step; liquid
  // events, handled serially between the two, keep them apart).
  const auto kick_drift_pass = [&]
  {
    advance_walls();
    parallel(
        [&](const unsigned int t)
        {
          const std::size_t begin = n * t / n_threads, end = n * (t + 1) / n_threads;
          double            m2 = 0;
          for (std::size_t i = begin; i < end; ++i)
            m2 = std::max(m2, kick_drift(i));
          max_move[t] = m2;
        });
  };
  if (n_run > 0)
    kick_drift_pass();
  for (std::uint64_t s = 0; s < n_run; ++s)
  {
    const double moved = *std::max_element(max_move.begin(), max_move.end());
    if (4 * moved > skin * skin)
      build_lists();
    compute_all_forces();
    const bool fuse = !migration && s + 1 < n_run;
    if (fuse)
      advance_walls();
    parallel(
        [&](const unsigned int t)
        {
          const std::size_t begin = n * t / n_threads, end = n * (t + 1) / n_threads;
          double            m2 = 0;
          if (fuse)
            for (std::size_t i = begin; i < end; ++i)
            {
              reduce_kick(i);
              m2 = std::max(m2, kick_drift(i));
            }
          else
            for (std::size_t i = begin; i < end; ++i)
              reduce_kick(i);
          max_move[t] = m2;
        });
    ++velocity_samples;
    if (migration)
      process_liquid_events();
    ++n_steps;
    current_time = n_steps * dt; // no drift from summing dt
    if (!fuse && s + 1 < n_run)
      kick_drift_pass();
  }
}



void Engine::set_films(const double v)
{
  for (std::size_t i = 0; i < size(); ++i)
    film[i] = (flags[i] & particle_flags::fixed) ? 0.0 : v;
  for (Pair &p : pairs)
    p.state &= ~wet, p.bridge = 0;
}



std::size_t Engine::set_bridges(const double total)
{
  if (!lists_valid)
    build_lists();
  const double vmax   = contact.max_bridge_volume;
  const double factor = 1 + contact.contact_angle / 2;
  // gap of every free-free pair
  std::vector<std::pair<double, std::uint32_t>> gaps;
  for (std::size_t a = 0; a < size(); ++a)
  {
    if (flags[a] & particle_flags::fixed)
      continue;
    for (std::uint32_t q = first[a]; q < first[a + 1]; ++q)
    {
      const Pair &p = pairs[q];
      if (flags[p.j] & particle_flags::fixed)
        continue;
      V3 xb = position[p.j];
      if (p.image != Periodicity::identity)
        xb = periodicity.transforms[p.image].apply(xb);
      const V3 d = xb - position[a];
      gaps.push_back({std::sqrt(dot(d, d)) - radius[a] - radius[p.j], q});
    }
  }
  std::sort(gaps.begin(), gaps.end());
  auto count_within = [&](double volume)
  {
    const double sc = factor * std::cbrt(volume);
    return std::size_t(std::lower_bound(gaps.begin(), gaps.end(), std::make_pair(sc, 0u)) -
                       gaps.begin());
  };
  std::size_t count = count_within(vmax);
  for (int iteration = 0; iteration < 100 && count > 0; ++iteration)
  {
    const std::size_t next = count_within(std::min(vmax, total / count));
    if (next == count || next == 0)
      break;
    count = next;
  }
  set_films(0);
  if (count == 0)
  {
    set_films(total / std::max<std::size_t>(1, n_free()));
    return 0;
  }
  const double each = std::min(vmax, total / count);
  for (std::size_t k = 0; k < count; ++k)
  {
    Pair &p = pairs[gaps[k].second];
    p.state |= wet;
    p.bridge = each;
  }
  const double rest = total - each * count;
  if (rest > 0)
  {
    const double per = rest / n_free();
    for (std::size_t i = 0; i < size(); ++i)
      if (!(flags[i] & particle_flags::fixed))
        film[i] = per;
  }
  return count;
}



std::pair<double, double> Engine::liquid() const
{
  double films = 0, bridges = 0;
  for (const double f : film)
    films += f;
  for (const Pair &p : pairs)
    if (p.state & wet)
      bridges += p.bridge;
  return {films, bridges};
}



EnergyReport Engine::energy()
{
  EnergyReport e;
  for (std::size_t i = 0; i < size(); ++i)
  {
    if (flags[i] & particle_flags::fixed)
      continue;
    e.kinetic += 0.5 * mass[i] * dot(velocity[i], velocity[i]);
    e.rotational += 0.5 / inverse_inertia[i] * dot(angular_velocity[i], angular_velocity[i]);
    e.gravitational -= mass[i] * dot(gravity, position[i]);
  }
  for (const ThreadSums &s : sums)
  {
    e.elastic += s.elastic;
    e.contacts += s.contacts;
    e.bridges += s.bridges;
  }
  const auto l     = liquid();
  e.liquid_films   = l.first;
  e.liquid_bridges = l.second;
  return e;
}



std::pair<double, double> Engine::wall_torques() const
{
  double moving = 0, fixed = 0;
  for (std::size_t i = 0; i < size(); ++i)
    if (flags[i] & particle_flags::fixed)
    {
      const double tz = position[i].x * force[i].y - position[i].y * force[i].x + torque[i].z;
      (flags[i] & particle_flags::rotating ? moving : fixed) += tz;
    }
  return {moving, fixed};
}



std::pair<V3, V3> Engine::wall_forces() const
{
  V3 moving, fixed;
  for (std::size_t i = 0; i < size(); ++i)
    if (flags[i] & particle_flags::fixed)
      (flags[i] & particle_flags::rotating ? moving : fixed) += force[i];
  return {moving, fixed};
}



void Engine::fill_snapshot(Snapshot &s)
{
  const std::size_t n = size();
  s.resize_particles(n);
  s.mean_velocity.resize(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    s.id[i]               = id[i];
    s.position[i]         = {{position[i].x, position[i].y, position[i].z}};
    s.velocity[i]         = {{velocity[i].x, velocity[i].y, velocity[i].z}};
    s.angular_velocity[i] = {{angular_velocity[i].x, angular_velocity[i].y, angular_velocity[i].z}};
    s.radius[i]           = radius[i];
    s.mass[i]             = mass[i];
    s.film_volume[i]      = film[i];
    s.flags[i]            = flags[i];
    const V3 u            = mean_velocity(i);
    s.mean_velocity[i]    = {{u.x, u.y, u.z}};
  }
  s.mean_velocity_samples = velocity_samples;
  s.resize_contacts(0);
  for (std::size_t a = 0; a < n; ++a)
    for (std::uint32_t q = first[a]; q < first[a + 1]; ++q)
    {
      const Pair &p = pairs[q];
      if (!p.state)
        continue;
      V3 xb = position[p.j];
      if (p.image != Periodicity::identity)
        xb = periodicity.transforms[p.image].apply(xb);
      const V3     d       = xb - position[a];
      const double r       = std::sqrt(dot(d, d));
      const double overlap = radius[a] + radius[p.j] - r;
      const V3     c       = position[a] + ((radius[a] - 0.5 * overlap) / r) * d;
      const V3    &f       = pair_force[q];
      s.contact_i.push_back(id[a]);
      s.contact_j.push_back(id[p.j]);
      s.contact_point.push_back({{c.x, c.y, c.z}});
      s.force.push_back({{f.x, f.y, f.z}});
      s.branch.push_back({{-d.x, -d.y, -d.z}});
      s.overlap.push_back(overlap);
      s.bridge_volume.push_back((p.state & wet) ? p.bridge : 0.0);
      s.wet.push_back((p.state & wet) ? 1 : 0);
    }
}



void Engine::reset_velocity_average()
{
  velocity_samples = 0;
  velocity_sum.assign(size(), V3{});
}



V3 Engine::mean_velocity(const std::size_t i) const
{
  if (velocity_samples == 0 || velocity_sum.size() != size())
    return velocity[i];
  const V3 m = (1.0 / double(velocity_samples)) * velocity_sum[i];
  if (average_frame == AverageFrame::cartesian)
    return m;
  const V3    &x = position[i];
  const double r = std::sqrt(x.x * x.x + x.y * x.y);
  const double c = r > 0 ? x.x / r : 1.0, s = r > 0 ? x.y / r : 0.0;
  return {c * m.x - s * m.y, s * m.x + c * m.y, m.z};
}



void Engine::replicate_wedge(const unsigned int copies)
{
  if (periodicity.kind != Periodicity::Kind::wedge)
    throw InputError("replicate_wedge: the state is not a periodic wedge");
  const double phi       = periodicity.angle;
  const double new_angle = copies * phi;
  if (copies < 1 || new_angle > 2 * M_PI * (1 + 1e-9))
    throw InputError("replicate_wedge: " + std::to_string(copies) + " copies of a " +
                     std::to_string(phi * 180 / M_PI) + " deg wedge exceed 360 deg");
  const bool full = std::abs(new_angle - 2 * M_PI) < 1e-9 * 2 * M_PI;
  if (!lists_valid)
    build_lists();
  const std::size_t n      = size();
  std::int64_t      stride = 0;
  for (const std::int64_t k : id)
    stride = std::max(stride, k + 1);

  // Contacts of every copy, keyed by the new ids; copy k of particle a sits at R(k phi) x_a.
  std::vector<History> history;
  for (std::size_t q = 0; q < pairs.size(); ++q)
  {
    const Pair &p = pairs[q];
    if (!p.state)
      continue;
    const std::uint32_t a  = pair_owner[q];
    const int           kx = p.image % 3 - 1; // the wedge uses only k_x
    for (unsigned int c = 0; c < copies; ++c)
    {
      const Periodicity::Transform R{std::cos(c * phi), std::sin(c * phi), {}};
      int                          cb    = int(c) + kx;
      int                          image = Periodicity::identity;
      if (cb < 0 || cb >= int(copies))
      {
        // across the planes of the wider wedge (none for the full cell: the partner copy wraps)
        const int wrap = cb < 0 ? 1 : -1;
        cb += wrap * int(copies);
        if (!full)
          image = Periodicity::identity - wrap; // code of k_x = -wrap
      }
      History h{
          id[a] + c * stride, id[p.j] + cb * stride, image, p.state, R.rotate(p.spring), p.bridge};
      if (h.a > h.b)
      {
        // owned by the partner: the spring seen from it is reversed, in its frame
        std::swap(h.a, h.b);
        const int k = h.image % 3 - 1;
        h.image     = Periodicity::identity - k;
        const Periodicity::Transform back{std::cos(-k * new_angle), std::sin(-k * new_angle), {}};
        h.spring = (-1.0) * back.rotate(h.spring);
      }
      history.push_back(h);
    }
  }

  auto replicate = [&](auto &v, auto &&map)
  {
    const auto base = v;
    v.resize(n * copies);
    for (unsigned int c = 0; c < copies; ++c)
      for (std::size_t i = 0; i < n; ++i)
        v[c * n + i] = map(base[i], c);
  };
  auto same   = [](const auto &x, unsigned int) { return x; };
  auto rotate = [&](const V3 &x, unsigned int c) {
    return Periodicity::Transform{std::cos(c * phi), std::sin(c * phi), {}}.rotate(x);
  };
  replicate(position, rotate);
  replicate(reference, rotate);
  replicate(velocity, rotate);
  replicate(angular_velocity, rotate);
  replicate(force, rotate);
  replicate(torque, rotate);
  replicate(radius, same);
  replicate(mass, same);
  replicate(inverse_mass, same);
  replicate(inverse_inertia, same);
  replicate(film, same);
  replicate(id, [&](std::int64_t k, unsigned int c) { return k + c * stride; });
  replicate(flags, same);
  velocity_sum.resize(n);
  if (average_frame == AverageFrame::cylindrical)
    replicate(velocity_sum, same);
  else
    replicate(velocity_sum, rotate);

  if (full)
  {
    periodicity.kind  = Periodicity::Kind::none;
    periodicity.angle = 0;
  }
  else
    periodicity.angle = new_angle;
  periodicity.setup();
  if (fixed_grid)
  {
    // the grid covers the wider cell: x, y from the particles with the old margin, z as before
    const double margin = 6 * *std::max_element(radius.begin(), radius.end());
    double       lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300;
    for (const V3 &x : position)
    {
      lo_x = std::min(lo_x, x.x), hi_x = std::max(hi_x, x.x);
      lo_y = std::min(lo_y, x.y), hi_y = std::max(hi_y, x.y);
    }
    grid_low  = {lo_x - margin, lo_y - margin, grid_low.z};
    grid_high = {hi_x + margin, hi_y + margin, grid_high.z};
  }
  // Build the lists now: the next step then starts from the replicated forces, as a continued
  // run does (a fresh force evaluation would advance every tangential spring once more).
  pending_history = std::move(history);
  lists_valid     = false;
  build_lists();
}



namespace
{
/**
 * The layouts of versions 2 and 3, frozen: the contact parameters, wall motion and pairs were
 * written as raw structs, so these copies keep old files readable whatever the live structs
 * become.
 */
struct FixedLayoutContact
{
  double       normal_stiffness, normal_damping, tangential_stiffness, tangential_damping;
  double       sliding_friction;
  std::int32_t adhesion; // 0 none, 1 willett, 2 linear
  double       surface_tension, contact_angle, bridge_volume, linear_max_force;
  double       linear_adhesive_stiffness;
  bool         liquid_migration;
  double       max_bridge_volume;

  ContactParameters parameters() const
  {
    static const AdhesionModel models[] = {
        AdhesionModel::none, AdhesionModel::willett, AdhesionModel::linear};
    if (adhesion < 0 || adhesion > 2)
      throw InputError("DEM checkpoint is corrupt (adhesion model " + std::to_string(adhesion) +
                       ")");
    ContactParameters c;
    c.normal_stiffness          = normal_stiffness;
    c.normal_damping            = normal_damping;
    c.tangential_stiffness      = tangential_stiffness;
    c.tangential_damping        = tangential_damping;
    c.sliding_friction          = sliding_friction;
    c.adhesion                  = models[adhesion];
    c.surface_tension           = surface_tension;
    c.contact_angle             = contact_angle;
    c.bridge_volume             = bridge_volume;
    c.linear_max_force          = linear_max_force;
    c.linear_adhesive_stiffness = linear_adhesive_stiffness;
    c.liquid_migration          = liquid_migration;
    c.max_bridge_volume         = max_bridge_volume;
    return c;
  }
};
static_assert(sizeof(FixedLayoutContact) == 104, "layout of checkpoint versions 2 and 3");

struct FixedLayoutWallMotion
{
  double angular_velocity;
  V3     velocity, counter_velocity;
};
static_assert(sizeof(FixedLayoutWallMotion) == 56, "layout of checkpoint versions 2 and 3");

struct FixedLayoutPair
{
  std::uint32_t j;
  std::uint8_t  image, state;
  std::uint16_t pad;
  V3            spring;
  double        bridge;
};
static_assert(sizeof(FixedLayoutPair) == 40, "layout of checkpoint versions 2 and 3");

template <typename T>
void get(std::istream &in, T &value)
{
  in.read(reinterpret_cast<char *>(&value), sizeof(T));
  if (!in)
    throw InputError("checkpoint is truncated or corrupt");
}
template <typename T>
void get(std::istream &in, std::vector<T> &v)
{
  std::uint64_t n = 0;
  get(in, n);
  if (n > (std::uint64_t(1) << 36))
    throw InputError("checkpoint is corrupt (array size)");
  v.resize(n);
  in.read(reinterpret_cast<char *>(v.data()), sizeof(T) * n);
  if (!in)
    throw InputError("checkpoint is truncated or corrupt");
}
} // namespace



namespace
{
const std::vector<std::pair<std::string, Periodicity::Kind>> &periodicity_names()
{
  static const std::vector<std::pair<std::string, Periodicity::Kind>> names = {
      {"none", Periodicity::Kind::none},
      {"wedge", Periodicity::Kind::wedge},
      {"box", Periodicity::Kind::box}};
  return names;
}
const std::vector<std::pair<std::string, Engine::AverageFrame>> &average_frame_names()
{
  static const std::vector<std::pair<std::string, Engine::AverageFrame>> names = {
      {"cartesian", Engine::AverageFrame::cartesian},
      {"cylindrical", Engine::AverageFrame::cylindrical}};
  return names;
}
/** An enum stored by name: an unknown name is an InputError naming the checkpoint field. */
template <typename Enum>
Enum enum_field(CheckpointReader                                &in,
                const std::string                               &name,
                const std::vector<std::pair<std::string, Enum>> &names)
{
  return parse_enum(
      "field '" + name + "' of DEM checkpoint " + in.source(), in.get_text(name), names);
}
} // namespace



/**
 * The fields of the checkpoint that are one member each, in one list for writing and reading:
 * @p f is a CheckpointWriter (e a const Engine) or a CheckpointReader (e an Engine), both
 * with field(name, member). A new state member is one line here.
 */
template <class Fields, class Self>
void Engine::plain_fields(Fields &f, Self &e)
{
  f.field("contact/normal_stiffness", e.contact.normal_stiffness);
  f.field("contact/normal_damping", e.contact.normal_damping);
  f.field("contact/tangential_stiffness", e.contact.tangential_stiffness);
  f.field("contact/tangential_damping", e.contact.tangential_damping);
  f.field("contact/sliding_friction", e.contact.sliding_friction);
  f.field("contact/surface_tension", e.contact.surface_tension);
  f.field("contact/contact_angle", e.contact.contact_angle);
  f.field("contact/bridge_volume", e.contact.bridge_volume);
  f.field("contact/linear_max_force", e.contact.linear_max_force);
  f.field("contact/linear_adhesive_stiffness", e.contact.linear_adhesive_stiffness);
  f.field("contact/liquid_migration", e.contact.liquid_migration);
  f.field("contact/max_bridge_volume", e.contact.max_bridge_volume);

  f.field("periodicity/angle", e.periodicity.angle);
  f.field("wall_motion/angular_velocity", e.wall_motion.angular_velocity);
  f.field("wall_motion/velocity", e.wall_motion.velocity);
  f.field("wall_motion/counter_velocity", e.wall_motion.counter_velocity);
  f.field("wall_motion/wall_time", e.wall_time);
  f.field("wall_motion/walls_moving", e.walls_moving);

  f.field("setup/gravity", e.gravity);
  f.field("setup/density", e.density);
  f.field("setup/skin", e.skin);
  f.field("setup/sort_interval", e.sort_interval);
  f.field("setup/fixed_grid", e.fixed_grid);
  f.field("setup/grid_low", e.grid_low);
  f.field("setup/grid_high", e.grid_high);

  f.field("time/time_step", e.time_step);
  f.field("time/current_time", e.current_time);
  f.field("time/steps", e.n_steps);
  f.field("lists/builds", e.list_builds);
  f.field("lists/valid", e.lists_valid);
  f.field("liquid/formations", e.events.formations);
  f.field("liquid/ruptures", e.events.ruptures);

  f.field("particles/position", e.position);
  f.field("particles/reference", e.reference);
  f.field("particles/velocity", e.velocity);
  f.field("particles/angular_velocity", e.angular_velocity);
  f.field("particles/force", e.force);
  f.field("particles/torque", e.torque);
  f.field("particles/radius", e.radius);
  f.field("particles/mass", e.mass);
  f.field("particles/inverse_mass", e.inverse_mass);
  f.field("particles/inverse_inertia", e.inverse_inertia);
  f.field("particles/film", e.film);
  f.field("particles/id", e.id);
  f.field("particles/flags", e.flags);
  f.field("particles/list_position", e.list_position);
  f.field("pairs/first", e.first);
  f.field("pairs/force", e.pair_force);
  f.field("average/samples", e.velocity_samples);
  f.field("average/velocity_sum", e.velocity_sum);
}



void Engine::save(CheckpointWriter &out) const
{
  plain_fields(out, *this);
  out.add_text("contact/adhesion", enum_name(contact.adhesion, adhesion_model_names()));
  out.add_text("periodicity/kind", enum_name(periodicity.kind, periodicity_names()));
  out.add_text("average/frame", enum_name(average_frame, average_frame_names()));
  out.add("periodicity/length",
          std::vector<double>(periodicity.length.begin(), periodicity.length.end()));
  out.add("periodicity/periodic",
          std::vector<std::uint8_t>(periodicity.periodic.begin(), periodicity.periodic.end()));

  // the pairs as one array per member (no struct layout in the file)
  std::vector<std::uint32_t> j(pairs.size());
  std::vector<std::uint8_t>  image(pairs.size()), state(pairs.size());
  std::vector<V3>            spring(pairs.size());
  std::vector<double>        bridge(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k)
  {
    j[k]      = pairs[k].j;
    image[k]  = pairs[k].image;
    state[k]  = pairs[k].state;
    spring[k] = pairs[k].spring;
    bridge[k] = pairs[k].bridge;
  }
  out.add("pairs/j", j);
  out.add("pairs/image", image);
  out.add("pairs/state", state);
  out.add("pairs/spring", spring);
  out.add("pairs/bridge", bridge);

  // sums of the last evaluation (energies of the current state), in the order energy() adds
  double        elastic  = 0;
  std::uint64_t contacts = 0, bridges = 0;
  for (const ThreadSums &s : sums)
  {
    elastic += s.elastic;
    contacts += s.contacts;
    bridges += s.bridges;
  }
  out.add("last_forces/elastic_energy", elastic);
  out.add("last_forces/contacts", contacts);
  out.add("last_forces/bridges", bridges);
}



void Engine::save(std::ostream &out) const
{
  CheckpointWriter fields;
  save(fields);
  fields.write(out);
}



void Engine::load(CheckpointReader &in)
{
  plain_fields(in, *this);
  contact.adhesion    = enum_field(in, "contact/adhesion", adhesion_model_names());
  periodicity.kind    = enum_field(in, "periodicity/kind", periodicity_names());
  average_frame       = enum_field(in, "average/frame", average_frame_names());
  const auto length   = in.get_array<double>("periodicity/length");
  const auto periodic = in.get_array<std::uint8_t>("periodicity/periodic");
  if (length.size() != 3 || periodic.size() != 3)
    throw InputError("DEM checkpoint " + in.source() +
                     ": fields 'periodicity/length' and 'periodicity/periodic' need 3 entries");
  for (int k = 0; k < 3; ++k)
    periodicity.length[k] = length[k], periodicity.periodic[k] = periodic[k] != 0;
  periodicity.setup();

  // every array has its length (lists and averages may be empty before the first step)
  const std::size_t n    = size();
  const auto        each = [&](const std::string &name,
                        const std::size_t  length,
                        const std::size_t  expected,
                        const bool         may_be_empty = false)
  {
    if (length != expected && !(may_be_empty && length == 0))
      throw InputError("DEM checkpoint " + in.source() + ": field '" + name + "' has " +
                       std::to_string(length) + " entries, expected " + std::to_string(expected));
  };
  each("particles/reference", reference.size(), n);
  each("particles/velocity", velocity.size(), n);
  each("particles/angular_velocity", angular_velocity.size(), n);
  each("particles/force", force.size(), n);
  each("particles/torque", torque.size(), n);
  each("particles/radius", radius.size(), n);
  each("particles/mass", mass.size(), n);
  each("particles/inverse_mass", inverse_mass.size(), n);
  each("particles/inverse_inertia", inverse_inertia.size(), n);
  each("particles/film", film.size(), n);
  each("particles/id", id.size(), n);
  each("particles/flags", flags.size(), n);
  each("particles/list_position", list_position.size(), n, true);
  each("average/velocity_sum", velocity_sum.size(), n, true);
  each("pairs/first", first.size(), n + 1, true);

  const auto        j       = in.get_array<std::uint32_t>("pairs/j");
  const auto        image   = in.get_array<std::uint8_t>("pairs/image");
  const auto        state   = in.get_array<std::uint8_t>("pairs/state");
  const auto        spring  = in.get_array<V3>("pairs/spring");
  const auto        bridge  = in.get_array<double>("pairs/bridge");
  const std::size_t n_pairs = j.size();
  each("pairs/image", image.size(), n_pairs);
  each("pairs/state", state.size(), n_pairs);
  each("pairs/spring", spring.size(), n_pairs);
  each("pairs/bridge", bridge.size(), n_pairs);
  each("pairs/force", pair_force.size(), n_pairs);
  if (!first.empty() && first.back() != n_pairs)
    throw InputError("DEM checkpoint " + in.source() + ": field 'pairs/first' ends at " +
                     std::to_string(first.back()) + ", not at the " + std::to_string(n_pairs) +
                     " pairs");
  pairs.resize(n_pairs);
  for (std::size_t k = 0; k < n_pairs; ++k)
  {
    if (j[k] >= n)
      throw InputError("DEM checkpoint " + in.source() + ": pair " + std::to_string(k) +
                       " refers to particle " + std::to_string(j[k]) + " of " + std::to_string(n));
    pairs[k] = Pair{j[k], image[k], state[k], 0, spring[k], bridge[k]};
  }

  for (ThreadSums &s : sums)
    s.elastic = 0, s.contacts = 0, s.bridges = 0;
  sums[0].elastic  = in.get<double>("last_forces/elastic_energy");
  sums[0].contacts = in.get<std::uint64_t>("last_forces/contacts");
  sums[0].bridges  = in.get<std::uint64_t>("last_forces/bridges");
  restore_derived_state();
}



void Engine::load(std::istream &in, const std::string &source)
{
  std::uint64_t magic   = 0;
  std::uint32_t version = 0;
  get(in, magic);
  get(in, version);
  if (magic != checkpoint::magic)
    throw InputError(source + " is not a granflow DEM checkpoint");
  if (version == checkpoint::version)
  {
    CheckpointReader fields(in, source);
    load(fields);
    fields.finish();
  }
  else if (version == 2 || version == 3)
    load_fixed_layout(in, version);
  else
    throw InputError("DEM checkpoint " + source + " has format version " + std::to_string(version) +
                     ", which this granflow does not read (supported "
                     "versions: " +
                     checkpoint::supported_versions + ")");
}



void Engine::load_fixed_layout(std::istream &in, const std::uint32_t version)
{
  FixedLayoutContact c;
  get(in, c);
  contact = c.parameters();
  get(in, periodicity.kind);
  get(in, periodicity.angle);
  get(in, periodicity.length);
  get(in, periodicity.periodic);
  periodicity.setup();
  FixedLayoutWallMotion motion;
  get(in, motion);
  wall_motion.angular_velocity = motion.angular_velocity;
  wall_motion.velocity         = motion.velocity;
  wall_motion.counter_velocity = motion.counter_velocity;
  get(in, gravity);
  get(in, density);
  get(in, skin);
  get(in, sort_interval);
  get(in, fixed_grid);
  get(in, grid_low);
  get(in, grid_high);
  get(in, wall_time);
  get(in, walls_moving);
  get(in, time_step);
  get(in, current_time);
  get(in, n_steps);
  get(in, list_builds);
  get(in, lists_valid);
  get(in, events);
  get(in, position);
  get(in, reference);
  get(in, velocity);
  get(in, angular_velocity);
  get(in, force);
  get(in, torque);
  get(in, radius);
  get(in, mass);
  get(in, inverse_mass);
  get(in, inverse_inertia);
  get(in, film);
  get(in, id);
  get(in, flags);
  get(in, list_position);
  get(in, first);
  std::vector<FixedLayoutPair> fixed_pairs;
  get(in, fixed_pairs);
  pairs.resize(fixed_pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k)
  {
    const FixedLayoutPair &f = fixed_pairs[k];
    pairs[k]                 = Pair{f.j, f.image, f.state, 0, f.spring, f.bridge};
  }
  get(in, pair_force);
  for (ThreadSums &s : sums)
    s.elastic = 0, s.contacts = 0, s.bridges = 0;
  get(in, sums[0].elastic);
  get(in, sums[0].contacts);
  get(in, sums[0].bridges);
  const std::size_t n = size();
  if (version >= 3)
  {
    get(in, average_frame);
    get(in, velocity_samples);
    get(in, velocity_sum);
  }
  else
  {
    // version 2 had no averaging: the window starts now
    velocity_samples = 0;
    velocity_sum.assign(n, V3{});
  }
  restore_derived_state();
}



void Engine::restore_derived_state()
{
  const std::size_t n = size();
  pending_history.clear();
  pair_owner.resize(pairs.size());
  for (std::size_t a = 0; a < n; ++a)
    for (std::uint32_t k = first[a]; k < first[a + 1]; ++k)
      pair_owner[k] = a;
  reverse_valid = false;
  for (unsigned int t = 0; t < n_threads; ++t)
    thread_load[t].assign(n, ForceTorque{});
  update_partition();
}
} // namespace granflow::dem
