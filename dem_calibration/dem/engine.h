#pragma once

#include "dem_calibration/dem/contact_laws/contact_law.h"
#include "dem_calibration/dem/pair_batch.h"
#include "dem_calibration/dem/snapshot.h"
#include "dem_calibration/dem/vector3.h"

#include <array>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <mutex>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

namespace granflow::dem
{
class CheckpointReader;
class CheckpointWriter;
struct ForceLoop;

/**
 * @brief Periodic images: none, an angular wedge 0 <= theta < angle about the z axis, or a box
 * periodic in some of x, y, z. An image code c in [0, 27) stands for the shift
 * (k_x, k_y, k_z) = (c % 3 - 1, c / 3 % 3 - 1, c / 9 - 1); for the wedge only k_x is used and
 * means a rotation by k_x * angle about z. Code 13 is the identity.
 */
struct Periodicity
{
  /** @brief What is periodic. */
  enum class Kind
  {
    none,
    wedge,
    box
  } kind = Kind::none;
  /** @brief Wedge opening angle (rad). */
  double angle = 0;
  /** @brief Box lengths (m) and which directions are periodic. */
  std::array<double, 3> length   = {{0, 0, 0}};
  std::array<bool, 3>   periodic = {{false, false, false}};

  /** @brief The image code of the identity. */
  static constexpr int identity = 13;
  /** @brief A rigid map x -> R_z(angle) x + t (rotation about z by cos/sin, then shift). */
  struct Transform
  {
    double c = 1, s = 0;
    V3     t;
    V3     apply(const V3 &x) const
    {
      return {c * x.x - s * x.y + t.x, s * x.x + c * x.y + t.y, x.z + t.z};
    }
    V3 rotate(const V3 &v) const { return {c * v.x - s * v.y, s * v.x + c * v.y, v.z}; }
    V3 rotate_back(const V3 &v) const { return {c * v.x + s * v.y, -s * v.x + c * v.y, v.z}; }
  };
  /** @brief The transforms of all 27 codes (filled by setup()). */
  std::array<Transform, 27> transforms;
  /** @brief Fill transforms from kind, angle, length. */
  void setup();
  /** @brief Code of the composed shift k(c) + m_a - m_b (both m as codes); -1 if out of range. */
  static int compose(int c, int m_a, int m_b);
};

/** @brief Kinematics of wall particles: x(t) = R_z(angle(t)) x_ref + velocity * time. */
struct WallMotion
{
  /** @brief Angular velocity of moving wall particles about z (rad/s). */
  double angular_velocity = 0;
  /** @brief Translational velocity of moving wall particles (m/s). */
  V3 velocity;
  /** @brief Velocity of the counter-moving wall particles (flag counter_moving, m/s): they are
   * at x_ref + counter_velocity * time (the second half of the planar split bottom). */
  V3 counter_velocity;
};

/** @brief Counters of one time step or accumulated (liquid events). */
struct LiquidEventCounts
{
  std::uint64_t formations = 0;
  std::uint64_t ruptures   = 0;
};

/** @brief Energies and counts of the current state. */
struct EnergyReport
{
  double        kinetic = 0, rotational = 0, elastic = 0, gravitational = 0;
  std::uint64_t contacts = 0, bridges = 0;
  double        liquid_films = 0, liquid_bridges = 0;
};

/**
 * @brief The DEM engine: spheres with linked-cell Verlet lists (skin), velocity Verlet with
 * rotations, contact laws chosen per force pass (contact_laws/), liquid migration,
 * periodic images and kinematic wall particles, multithreaded over a fixed number of threads.
 *
 * Particles are kept as structure of arrays and re-sorted by cell now and then for cache
 * locality; every particle keeps its stable id. Results are deterministic for a given input and
 * thread count (fixed work partition, fixed reduction order, liquid events handled serially in
 * pair order).
 */
class Engine
{
public:
  /** @brief A new empty system with @p n_threads threads (>= 1). */
  explicit Engine(unsigned int n_threads = 1);
  ~Engine();
  Engine(const Engine &)            = delete;
  Engine &operator=(const Engine &) = delete;

  /** @name Set-up */
  ///@{
  /** @brief Contact parameters; they select the contact laws of each force pass from the
   * table (contact_laws/law_table.h). Set before the first step. */
  ContactParameters contact;
  /** @brief Periodic images (call periodicity.setup() after changing it). */
  Periodicity periodicity;
  /** @brief Wall particle motion. */
  WallMotion wall_motion;
  /** @brief Gravity vector (m/s^2). */
  V3 gravity{0, 0, -9.81};
  /** @brief Particle density (kg/m^3), for masses of added particles. */
  double density = 2000;
  /** @brief Verlet skin (m): lists are rebuilt when a particle moved more than skin/2. */
  double skin = 2e-4;
  /** @brief Re-sort particles by cell every this many list builds (0: never). */
  unsigned int sort_interval = 20;

  /** @brief If set, the cell grid covers [grid_low, grid_high] (particles outside go to the
   * border cells) instead of the bounding box of the particles. */
  bool fixed_grid = false;
  V3   grid_low, grid_high;
  /** @brief Free particles outside [low, high] (escaped from the cell) become fixed at rest and
   * no longer move; returns the indices of those frozen now. */
  std::vector<std::size_t> freeze_outside(const V3 &low, const V3 &high);

  /** @brief Add a particle; returns its index. Wall particles carry particle_flags. */
  std::size_t add_particle(const V3    &position,
                           double       radius,
                           std::uint8_t flags            = 0,
                           const V3    &velocity         = {},
                           const V3    &angular_velocity = {});
  /** @brief Set the time step (s). */
  void set_time_step(double dt) { time_step = dt; }
  ///@}

  /** @brief The collision time of the linear spring-dashpot for two particles of mass m_i,
   * m_j (infinite mass: pass 0 inverse): pi / sqrt(k/m_eff - (gamma/(2 m_eff))^2). */
  static double collision_time(double k, double gamma, double m_eff);
  /** @brief The smallest collision time over all pairs of free particles (and free-wall). */
  double smallest_collision_time() const;

  /** @brief Advance @p n steps. */
  void run(std::uint64_t n);
  /** @brief Advance one step. */
  void step() { run(1); }

  /** @name Liquid */
  ///@{
  /** @brief Initial condition A: every free particle gets film volume @p v, no bridges. */
  void set_films(double v);
  /** @brief Initial condition B: @p total liquid spread evenly over all pairs within their
   * rupture distance (the distance fixed-point iterated, bridges capped at V_max, the rest to
   * films evenly); returns the number of bridges made. */
  std::size_t set_bridges(double total);
  /** @brief Liquid in films and in bridges (m^3). */
  std::pair<double, double> liquid() const;
  /** @brief Bridge formations and ruptures so far. */
  const LiquidEventCounts &liquid_events() const { return events; }
  ///@}

  /** @name State */
  ///@{
  double        time() const { return current_time; }
  std::uint64_t steps() const { return n_steps; }
  double        dt() const { return time_step; }
  std::size_t   size() const { return position.size(); }
  std::size_t   n_free() const;
  std::uint64_t n_list_builds() const { return list_builds; }
  /** @brief Energies and counts; elastic energy and counts are those of the last force
   * evaluation (i.e. the current state after a step). */
  EnergyReport energy();
  /** @brief Torque about the z axis on moving and on static wall particles (N m), from the
   * forces of the last step: sum over wall particles of (x cross f + t)_z. */
  std::pair<double, double> wall_torques() const;
  /** @brief Sum of the forces on moving and on static wall particles (N). */
  std::pair<V3, V3> wall_forces() const;
  /** @brief Fill the particle and contact arrays of @p s (geometry and times untouched). */
  void fill_snapshot(Snapshot &s);
  /** @brief Index of the particle with @p id (linear search; for tests). */
  std::size_t index_of(std::int64_t id) const;
  /** @brief Mass of the particles with index @p i. */
  double mass_of(std::size_t i) const { return mass[i]; }
  ///@}

  /** @name Time-averaged velocities (what coarse-graining of a steady flow should average) */
  ///@{
  /** @brief Frame in which velocities are summed every step: cylindrical (v_r, v_theta, v_z)
   * about the z axis for the ring cell, so that a particle moving along its orbit keeps its
   * azimuthal speed in the mean; Cartesian for boxes. */
  enum class AverageFrame : std::uint8_t
  {
    cartesian,
    cylindrical
  } average_frame = AverageFrame::cartesian;
  /** @brief Sum of the velocities of every particle (in average_frame) since the last reset. */
  std::vector<V3> velocity_sum;
  /** @brief Number of steps summed into velocity_sum. */
  std::uint64_t velocity_samples = 0;
  /** @brief Start a new averaging window (after a snapshot). */
  void reset_velocity_average();
  /** @brief Cartesian velocity of particle @p i averaged over the window, expressed at its
   * current position; the instantaneous velocity if the window is empty. */
  V3 mean_velocity(std::size_t i) const;
  ///@}

  /**
   * @brief Replace the wedge state by @p copies copies rotated by k phi_w (k = 0 .. copies-1):
   * the same particles, walls and contacts (with their tangential springs and bridges) in a
   * wedge @p copies times wider, or the full cell when copies phi_w = 360 deg (periodicity
   * none). Copy k has ids id + k (max id + 1).
   * @throws granflow::InputError if the state is not a wedge or copies phi_w exceeds 360 deg.
   */
  void replicate_wedge(unsigned int copies);

  /** @name Wall motion control */
  ///@{
  /** @brief Elapsed time of wall motion (s): moving walls are at R_z(omega tau) x_ref + v tau. */
  double wall_time = 0;
  /** @brief Whether walls move (false during preparation). */
  bool walls_moving = false;
  ///@}

  /** @name Checkpoints: the complete state, so that a continued run is bitwise identical */
  ///@{
  /** @brief The state as named fields (checkpoint_fields.h), version 4. */
  void save(std::ostream &out) const;
  /** @brief Add the state's fields to @p out (a run adds its own fields to the same file). */
  void save(CheckpointWriter &out) const;
  /**
   * @brief Read a checkpoint of version 4 (named fields) or of the fixed layouts of versions 2
   * and 3. @p source names the file in messages.
   * @throws granflow::InputError naming @p source for another format, another version (naming
   * it and the supported ones), a missing or ill-typed field, or an unknown field.
   */
  void load(std::istream &in, const std::string &source = "(stream)");
  /** @brief Read the state's fields from @p in (the caller checks for unread fields). */
  void load(CheckpointReader &in);
  ///@}

  /** @name Contact laws (contact_laws/): by default the table's laws that `contact` selects */
  ///@{
  /** @brief Use @p laws (a ContactLaws of a normal, tangential and adhesion law, see
   * contact_laws/contact_law.h) in every force pass from now on instead of the laws `contact`
   * selects, e.g. a law outside the table; defined in force_loop.h. */
  template <class Laws>
  void use_contact_laws(const Laws &laws);
  /** @brief Back to the laws `contact` selects from the table (law_table.h). */
  void use_selected_contact_laws() { custom_force_pass = nullptr; }
  ///@}

  /** @name Per-particle arrays (structure of arrays; index order changes on re-sorting) */
  ///@{
  std::vector<V3>           position, velocity, angular_velocity, force, torque;
  std::vector<V3>           reference; ///< wall particles: x_ref; others unused
  std::vector<double>       radius, mass, inverse_mass, inverse_inertia, film;
  std::vector<std::int64_t> id;
  std::vector<std::uint8_t> flags;
  ///@}

  /** @brief One pair of the neighbour list, with its contact history. */
  using Pair                             = PairContact;
  static constexpr std::uint8_t touching = PairContact::touching, wet = PairContact::wet;

  /** @brief Force on i by j of each pair at the last force evaluation. */
  std::vector<V3> pair_force;
  /** @brief CSR neighbour list: pairs of particle i are pairs[first[i] .. first[i+1]). */
  std::vector<std::uint32_t> first;
  std::vector<Pair>          pairs;

  /** @brief Build the neighbour list now (also done automatically). */
  void build_lists();

private:
  /** @brief The pairs in which each particle is j (reverse_first, reverse_pairs). */
  void build_reverse_index();
  /** @brief An active pair carried over a list build, keyed by ids and image. */
  struct History
  {
    std::int64_t a, b;
    int          image;
    std::uint8_t state;
    V3           spring;
    double       bridge;
    bool         operator<(const History &o) const
    {
      return a != o.a ? a < o.a : (b != o.b ? b < o.b : image < o.image);
    }
  };
  /** @brief Pair history to restore at the next list build when the lists are invalid (set by
   * replicate_wedge). */
  std::vector<History> pending_history;

  friend struct ForceLoop;
  void compute_all_forces();
  void process_liquid_events();
  /** @brief Run @p work(thread) on every thread (this one is thread 0) and wait for all. */
  template <class Work>
  void parallel(Work &&work)
  {
    if (n_threads == 1)
      work(0u);
    else
      run_parallel([](void *w, unsigned int t) { (*static_cast<std::decay_t<Work> *>(w))(t); },
                   const_cast<void *>(static_cast<const void *>(&work)));
  }
  void   run_parallel(void (*work)(void *, unsigned int), void *context);
  void   worker(unsigned int thread);
  void   sort_particles(const std::vector<std::uint32_t> &order);
  void   update_partition();
  double interaction_range() const;
  /** @brief Write (Fields = CheckpointWriter) or read the checkpoint fields that are one
   * member each. */
  template <class Fields, class Self>
  static void plain_fields(Fields &f, Self &e);
  /** @brief The version 2 and 3 layouts (raw values in a fixed order). */
  void load_fixed_layout(std::istream &in, std::uint32_t version);
  /** @brief Owners, reverse index, thread buffers and partition of loaded pairs. */
  void restore_derived_state();

  /** @brief A force pass that replaces the table's (use_contact_laws), or empty. */
  std::function<void(unsigned int)> custom_force_pass;

  unsigned int             n_threads;
  std::vector<std::thread> workers;
  // the team: workers spin, then sleep, until job_generation changes
  std::mutex                 mutex;
  std::condition_variable    wake, done;
  std::atomic<std::uint64_t> job_generation{0};
  std::atomic<unsigned int>  busy{0};
  std::atomic<bool>          stopping{false};
  void (*job)(void *, unsigned int) = nullptr;
  void *job_context                 = nullptr;

  double          time_step    = 1e-6;
  double          current_time = 0;
  std::uint64_t   n_steps      = 0;
  std::uint64_t   list_builds  = 0;
  bool            lists_valid  = false;
  std::vector<V3> list_position; ///< positions at the last list build

  // per-thread force and torque buffers, the index range [first, second) each thread's pairs
  // reach (only that range is cleared and reduced), partial sums
  struct ForceTorque
  {
    V3 force, torque;
  };
  std::vector<std::vector<ForceTorque>>            thread_load;
  std::vector<std::pair<std::size_t, std::size_t>> touched;
  struct ThreadSums
  {
    double        elastic  = 0;
    std::uint64_t contacts = 0, bridges = 0;
    double        bridge_liquid     = 0;
    double        max_displacement2 = 0;
    BridgeEvents  bridge_events;
    char          pad[64];
  };
  std::vector<ThreadSums>          sums;
  std::vector<internal::PairBatch> pair_batches; ///< per thread (force_loop.h)
  std::vector<double>              thread_max_move;
  std::vector<std::size_t>         partition;
  std::vector<std::uint32_t>       pair_owner;                   ///< first particle of each pair
  std::vector<std::uint32_t>       reverse_first, reverse_pairs; ///< pairs where a particle is j
  bool                             reverse_valid = false;        ///< reverse_* match the lists
  LiquidEventCounts                events;

  // scratch for list builds (kept to avoid reallocation)
  /** @brief A particle or ghost in cell order, with what the pair search reads. */
  struct CellEntry
  {
    V3            x;
    double        radius;
    std::int64_t  id;
    std::uint32_t index; ///< the particle (of a ghost: its original)
    std::uint8_t  image, fixed;
  };
  std::vector<CellEntry>                  cell_entry;
  std::vector<std::uint32_t>              cell_start, build_entry_cell;
  std::vector<std::uint8_t>               build_shift;
  std::vector<std::uint32_t>              build_old_index, build_new_index;
  std::vector<std::uint32_t>              old_first, thread_first;
  std::vector<std::vector<std::uint32_t>> thread_hits; ///< per thread: kept candidates of a row
  std::vector<Pair>                       old_pairs;
  std::vector<std::vector<Pair>>          thread_pairs;
  std::vector<V3>                         ghost_position;
  std::vector<std::uint32_t>              ghost_index;
  std::vector<std::uint8_t>               ghost_image;
};
} // namespace granflow::dem
