#pragma once

#include "dem_calibration/dem/snapshot.h"

#include <functional>
#include <string>
#include <vector>

namespace granflow::calibration
{
/**
 * @brief What the external formats do not carry: the cell, which particles are walls, the time
 * step. Positions etc. are taken as SI (LAMMPS `units si`; MercuryDPM in SI).
 */
struct ImportOptions
{
  /** @brief Geometry and material of the run (particle density for masses, wedge angle, ...). */
  dem::CellGeometry geometry;
  /** @brief LAMMPS atom types / MercuryDPM species (`info` column) of fixed wall particles. */
  std::vector<int> fixed_types;
  /** @brief LAMMPS: time per step (s) when the dump has no `ITEM: TIME` (0: time = step). */
  double time_step = 0.0;
  /**
   * @brief LAMMPS contacts: names of the local-dump columns holding the id of atom 1, of atom 2,
   * the normal force on atom 1 by atom 2 (fx, fy, fz) and the tangential force on atom 1
   * (p1, p2, p3), e.g. from `compute 1 all property/local patom1 patom2 cutoff radius` and
   * `compute 2 all pair/local fx fy fz p1 p2 p3 cutoff radius` dumped as
   * `dump 1 all local N file c_1[1] c_1[2] c_2[1] c_2[2] c_2[3] c_2[4] c_2[5] c_2[6]`.
   * For LAMMPS' granular pair styles (gran/\*, granular) `fx fy fz` of compute pair/local are
   * the normal force only: the tangential (friction) force is in p1-p3. Five names (no
   * tangential columns) are accepted only with normal_force_only.
   */
  std::vector<std::string> contact_columns = {
      "c_1[1]", "c_1[2]", "c_2[1]", "c_2[2]", "c_2[3]", "c_2[4]", "c_2[5]", "c_2[6]"};
  /** @brief Accept a contact dump with the normal force only (a contact stress without
   * friction). */
  bool normal_force_only = false;
  /**
   * @brief LAMMPS particles: names of three dump columns with the velocity averaged over the
   * steps since the previous dump (`fix ave/atom 1 N N vx vy vz`); empty: none.
   */
  std::vector<std::string> mean_velocity_columns;
  /** @brief The mean velocity columns are cylindrical (v_r, v_theta, v_z) about the z axis
   * (averaged from atom-style variables) rather than Cartesian (vx, vy, vz). */
  bool mean_velocity_cylindrical = false;
};

/** @brief Called once per imported snapshot, in time order. */
using SnapshotCallback = std::function<void(const dem::Snapshot &)>;

/**
 * @brief Read a LAMMPS/LIGGGHTS text dump of particles (`dump custom ... id type x y z vx vy vz
 * radius omegax omegay omegaz`, any column order, `mass` optional) and, if @p contact_file is
 * not empty, a `dump local` file of pair contacts with matching time steps. Contacts are those
 * of the local dump: branch x_i - x_j (minimum image in periodic `pp` box directions), contact
 * point on the line of centres at r_i - overlap/2 from i.
 * @throws granflow::InputError for missing files, missing columns or inconsistent data.
 */
void read_lammps(const std::string      &particle_file,
                 const std::string      &contact_file,
                 const ImportOptions    &options,
                 const SnapshotCallback &callback);

/**
 * @brief Read MercuryDPM output: the `.data` file (3D: per time step a header
 * `N time xmin ymin zmin xmax ymax zmax`, then N lines `x y z vx vy vz radius alpha beta gamma
 * omega_x omega_y omega_z info`) and, if @p fstat_file is not empty, the `.fstat` file (per time
 * step three header lines starting with `#`, the first `# time ...`, then one line per contact
 * side `time i j cx cy cz delta delta_t f_n f_t nx ny nz tx ty tz`, force on i = f_n n + f_t t,
 * j < 0 a wall -(index + 1)). Particle ids are the line indices of the `.data` block. Each
 * particle pair is kept once; the sign of wall normals is taken from the geometry (pointing
 * from the contact point to the particle), since MercuryDPM flips wall normals in `.fstat`.
 * @throws granflow::InputError for missing files or malformed lines.
 */
void read_mercury(const std::string      &data_file,
                  const std::string      &fstat_file,
                  const ImportOptions    &options,
                  const SnapshotCallback &callback);
} // namespace granflow::calibration
