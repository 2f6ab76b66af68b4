#pragma once

#include "dem_calibration/dem/engine.h"
#include "dem_calibration/dem/snapshot.h"

#include <string>

namespace granflow::dem
{
/**
 * @brief What the LAMMPS deck needs besides the particles: the cell, the wall motion and the
 * run length, cadences and names (all SI).
 */
struct LammpsExportSettings
{
  /** @brief The cell ("split bottom", "planar split bottom" or "periodic box"). */
  CellGeometry geometry;
  /** @brief Shear time still to run (s). */
  double run_time = 1;
  /** @brief Time between particle/contact dumps (s); the dumped velocities are averaged over
   * every step of this interval (Cartesian; granflow's snapshots sum cylindrical components). */
  double dump_interval = 0.1;
  /** @brief Time between torque (wall force) samples (s). */
  double torque_interval = 0.01;
  /** @brief Shear time of the exported state (s): LAMMPS' clock starts at 0 there. */
  double shear_time = 0;
  /** @brief The parameter file the state came from (named in the deck). */
  std::string source;
};

/**
 * @brief Write @p engine's state as a LAMMPS data file `data.granflow` and an input deck
 * `in.granflow` into @p directory, together with `cg_lammps.prm`, a `granflow cg` parameter file
 * that reads the dumps the deck writes.
 *
 * Atom types: 1 free, 2 static wall, 3 moving wall (rotating ring part, or the +v_y/2 half of the
 * planar cell), 4 counter-moving wall (planar cell). LAMMPS ids are granflow ids + 1. Contact
 * law: `pair_style granular`, `hooke k gamma_o` with `damping velocity` (a constant damping
 * coefficient in kg/s, as Eq. 4.8), `tangential linear_history k_t gamma_t/gamma_o mu_p`; no
 * rolling or twisting resistance. Differences that remain and are stated in the deck: LAMMPS
 * limits the tangential force by mu_p |f_n| (granflow: mu_p max(f_n, 0)), projects the
 * tangential spring by rotation (granflow: by projection), and starts without tangential spring
 * history. LAMMPS has no liquid-bridge (Willett) or linear irreversible adhesion in its granular
 * styles: a wet state is exported dry, with a warning in the deck.
 *
 * The engine must be the full ring (Engine::replicate_wedge first: LAMMPS has no periodic wedge)
 * or a box.
 * @throws granflow::InputError if the state is a wedge or the law cannot be written.
 * @return warnings to show the user (empty if none).
 */
std::string write_lammps_export(const Engine               &engine,
                                const LammpsExportSettings &settings,
                                const std::string          &directory);
} // namespace granflow::dem
