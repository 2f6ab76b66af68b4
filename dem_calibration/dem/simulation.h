#pragma once

#include "dem_calibration/dem/engine.h"

#include <cstdint>
#include <memory>
#include <random>
#include <string>

namespace dealii
{
class ParameterHandler;
}

namespace granflow::dem
{
/**
 * @brief Everything a `granflow dem` run reads from its parameter file (`subsection DEM`).
 * Units SI; angles in degrees in the file, radians inside.
 */
struct DemParameters
{
  // run control
  std::string   output_directory        = "output/dem";
  double        end_time                = 1.0; ///< duration of shearing after preparation (s)
  unsigned int  threads                 = 2;
  std::uint64_t seed                    = 1;
  double        time_step               = 0; ///< 0: collision_time_fraction * t_c
  double        collision_time_fraction = 0.02;
  double        skin                    = 2.2e-4;
  double        energy_interval         = 0.01;
  double        snapshot_interval       = 0.1;
  double        checkpoint_interval     = 0.5;
  bool          text_dump               = false; ///< also a LAMMPS-style text dump per snapshot
  double        progress_interval       = 2.0;   ///< wall-clock seconds between progress lines

  // particles
  double       min_diameter   = 2.2e-3 / 1.5;
  double       max_diameter   = 2 * 2.2e-3 / 1.5;
  double       density        = 2000;
  unsigned int n_particles    = 0; ///< 0: from the fill height
  double       solid_fraction = 0.6;

  // contact and adhesion
  ContactParameters contact;
  // liquid migration
  double      initial_film_volume = 50e-12;
  double      bridge_limit_factor = 0.03; ///< beta, V_max = beta r_p^3
  std::string initial_condition   = "A";

  // geometry
  std::string geometry           = "split bottom";
  double      inner_radius       = 0.0147;
  double      split_radius       = 0.085;
  double      outer_radius       = 0.110;
  double      fill_height        = 0.040;
  double      wedge_angle        = 30;    ///< degrees
  bool        dense_wall_lattice = false; ///< ceil instead of round for the wall ring counts
  double      rotation_frequency = 0.01;
  double      gravity            = 9.81;
  double      box_x = 0.02, box_y = 0.02, box_wall_velocity = 0.01;
  double      split_velocity = 0.005339663; ///< v_y of the planar split bottom (Table 6.1)

  // preparation
  double relaxation_ratio     = 1e-3;
  double max_preparation_time = 5.0;
  double min_preparation_time = 0.1;

  /** @brief Declare `subsection DEM` with all entries (defaults, ranges, help with units). */
  static void declare_parameters(dealii::ParameterHandler &prm);
  /** @brief Read the entries; cross-checks throw InputError naming 'DEM/...'. */
  void parse_parameters(dealii::ParameterHandler &prm);
  /** @brief Checks patterns cannot express (d_min <= d_max, radii order, wedge, ...). */
  void check() const;
  /** @brief Number-mean diameter (d_min + d_max) / 2. */
  double mean_diameter() const { return 0.5 * (min_diameter + max_diameter); }
  /** @brief The geometry record stored in snapshots. */
  CellGeometry cell_geometry() const;
};

/**
 * @brief Set up the system of @p p in @p engine: contact law (dry; adhesion is switched on at
 * the start of shear), periodicity, rough walls of fixed particles and the free particles in a
 * loose column above the bottom, ready to be poured. Deterministic for p.seed.
 */
void build_system(Engine &engine, const DemParameters &p);

/** @brief The time step of @p p for the system in @p engine; throws InputError if an explicit
 * time step is larger than the stability limit 0.1 t_c. */
double choose_time_step(const Engine &engine, const DemParameters &p);

/**
 * @brief A complete `granflow dem` run: preparation (pouring and relaxing to
 * E_kin/E_grav < ratio), then shearing for end_time, with energy.csv, torque.csv, HDF5
 * snapshots, atomic checkpoints and summary.json in the output directory.
 */
class DemRun
{
public:
  /**
   * @brief A new run, or a continued one if @p restart_directory is not empty (its End time may
   * be later than the one the run reached: the run is extended), or a new run in
   * `Output directory` that starts from the sheared or prepared state of the run in
   * @p start_from. With @p start_from, `Geometry/Wedge angle` may be a whole multiple of that
   * run's wedge: the state is replicated (Engine::replicate_wedge), so a wider wedge or the full
   * ring holds the same particles, walls and contacts. End time counts from that run's start of
   * shear.
   */
  DemRun(const DemParameters &p,
         const std::string   &restart_directory = "",
         const std::string   &start_from        = "");
  /** @brief Run to the end; returns the summary as JSON text. If a restarted run has nothing
   * left to do, says so on stderr and returns the summary it wrote before, unchanged. */
  std::string run(bool show_progress = true);
  /**
   * @brief Export the state for LAMMPS into @p lammps_directory (write_lammps_export): after
   * the preparation (run now, with a checkpoint at the start of shear, so granflow can continue
   * from the same state) or, for a restarted/started-from run, the loaded state. A wedge is
   * exported as the full ring. The deck runs the shear time left to End time.
   * @return warnings for the user (empty if none).
   */
  std::string export_lammps(const std::string &lammps_directory, bool show_progress = true);
  /** @brief The engine (for tests). */
  Engine &engine() { return *system; }

private:
  void write_checkpoint();
  void read_checkpoint(const std::string &path);
  void record_energy();
  void write_snapshot();
  void start_shear();
  void start_from_run(const std::string &other);
  /** @brief The loop of run(); stops at the start of shear if @p stop_at_shear. */
  void        advance(bool show_progress, bool stop_at_shear);
  std::string summary(double wall_seconds) const;

  DemParameters           p;
  std::unique_ptr<Engine> system;
  std::string             directory;
  // driver state (all in the checkpoint)
  int           phase             = 0; ///< 0 preparation, 1 shear, 2 done
  std::uint64_t shear_start_step  = 0;
  std::uint64_t snapshot_count    = 0;
  double        liquid_at_start   = 0;
  double        preparation_ratio = 0;
  std::uint64_t lost_particles    = 0;
  std::string   energy_csv, torque_csv;
};
} // namespace granflow::dem
