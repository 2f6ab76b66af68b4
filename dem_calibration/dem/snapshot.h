#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace granflow::dem
{
/** @brief A Cartesian vector (x, y, z) in m, m/s, rad/s or N. */
using Vec3 = std::array<double, 3>;

/** @brief Bits of Snapshot::flags (one byte per particle). */
namespace particle_flags
{
/** @brief The particle is part of a wall: fixed, moved kinematically, not integrated. */
constexpr std::uint8_t fixed = 1;
/** @brief A wall particle on the rotating part (outer wall, outer bottom r > R_s). */
constexpr std::uint8_t rotating = 2;
/** @brief A wall particle on the counter-moving part of the planar split-bottom cell (the half
 * x < 0 with its side wall), translated at WallMotion::counter_velocity. */
constexpr std::uint8_t counter_moving = 4;

/** @brief The LAMMPS atom type of a particle with these flags, as the LAMMPS export and the text
 * dumps write it: 1 free, 2 static wall, 3 moving wall, 4 counter-moving wall. */
constexpr int lammps_type(const std::uint8_t flags)
{
  return !(flags & fixed) ? 1 : (flags & counter_moving) ? 4 : (flags & rotating) ? 3 : 2;
}
} // namespace particle_flags

/**
 * @brief The geometry of the simulated system, as needed to coarse-grain its snapshots.
 *
 * For `type == "split bottom"`: a ring cell R_i < r < R_o, bottom at z = 0, filled to H, bottom
 * split at R_s; the outer wall and the outer bottom (r > R_s) rotate at @p rotation_frequency
 * (rev/s) about the z axis, the rest is static. Only the wedge 0 <= theta < wedge_angle is
 * simulated, with angular periodic boundaries (360 deg = the full cell). For
 * `type == "periodic box"`: 0 <= x < box_x, 0 <= y < box_y periodic, walls at the bottom and top.
 * For `type == "planar split bottom"` (Fig. 6.1): -box_x/2 < x < box_x/2 between rough side
 * walls, 0 <= y < box_y periodic, bottom split at x = 0; the half x > 0 (bottom and wall) moves
 * at +split_velocity/2 in y, the half x < 0 at -split_velocity/2.
 */
struct CellGeometry
{
  /** @brief "split bottom" or "periodic box". */
  std::string type = "split bottom";
  /** @brief Inner cylinder radius R_i (m). */
  double inner_radius = 0.0147;
  /** @brief Split radius R_s (m). */
  double split_radius = 0.085;
  /** @brief Outer cylinder radius R_o (m). */
  double outer_radius = 0.110;
  /** @brief Filling height H (m), the nominal free surface. */
  double fill_height = 0.040;
  /** @brief Opening angle of the simulated wedge (degrees, in (0, 360]). */
  double wedge_angle = 30.0;
  /** @brief Rotation frequency f of the outer wall and outer bottom (rev/s); omega = 2 pi f. */
  double rotation_frequency = 0.01;
  /** @brief Gravity g (m/s^2), acting in -z. */
  double gravity = 9.81;
  /** @brief Particle density rho_p (kg/m^3). */
  double particle_density = 2000;
  /** @brief Number-mean particle diameter (d_min + d_max)/2 (m). */
  double mean_diameter = 2.2e-3;
  /** @brief Box lengths (m) for "periodic box" (zero otherwise). */
  double box_x = 0, box_y = 0, box_z = 0;
  /** @brief Relative speed v_y of the two halves of the "planar split bottom" cell (m/s). */
  double split_velocity = 0;
};

/**
 * @brief One instant of a DEM run: every particle and every interacting pair.
 *
 * Particles are stored as structure of arrays, all of length n_particles(); contacts likewise,
 * all of length n_contacts(). A contact is every pair with a non-zero force: overlapping pairs
 * and pairs held by a liquid bridge (wet, possibly not touching). Pairs with a wall particle are
 * included (see flags of particle j).
 *
 * Conventions for contact c between particles i = contact_i[c] and j = contact_j[c] (ids):
 * - force[c] is the total force on i exerted by j (normal + tangential + adhesive); j gets the
 *   opposite (rotated back if j is a periodic image, see below).
 * - branch[c] = x_i - x_j' (m), the vector from the centre of j' to the centre of i, where j' is
 *   the periodic image of j closest to i (the one that interacts); |branch| = r_i + r_j - overlap.
 * - contact_point[c] lies on the line of centres at distance r_i - overlap/2 from the centre of
 *   i, in the frame of i (for an image pair it may be slightly outside the wedge).
 * - overlap[c] > 0 for touching pairs, < 0 (minus the gap S) for a bridge across a gap.
 * The contact stress of coarse-graining is then sigma_c = -(1/V) sum f_c (x) b_c (line integral).
 */
struct Snapshot
{
  /** @brief Simulated time since the start of the run, preparation included (s). */
  double time = 0;
  /** @brief Time since the start of shearing (s); negative during preparation. */
  double shear_time = 0;
  /** @brief Time step number. */
  std::uint64_t step = 0;
  /** @brief The cell the particles live in. */
  CellGeometry geometry;

  /** @name Particles (length n_particles()) */
  ///@{
  /** @brief Stable particle id (unchanged over the run, unique). */
  std::vector<std::int64_t> id;
  /** @brief Centre position (m). */
  std::vector<Vec3> position;
  /** @brief Translational velocity (m/s). */
  std::vector<Vec3> velocity;
  /** @brief Angular velocity (rad/s). */
  std::vector<Vec3> angular_velocity;
  /** @brief Radius (m). */
  std::vector<double> radius;
  /** @brief Mass rho_p pi d^3 / 6 (kg), also given for wall particles. */
  std::vector<double> mass;
  /** @brief Liquid film volume on the particle (m^3); zero without liquid migration. */
  std::vector<double> film_volume;
  /** @brief Bit set of particle_flags (0 = a free, flowing particle). */
  std::vector<std::uint8_t> flags;
  /** @brief Optional (empty or length n_particles()): the velocity averaged over every time step
   * since the previous snapshot (m/s), Cartesian at the current position (for the ring summed in
   * cylindrical components, so the orbit does not shorten it). Instantaneous velocities carry
   * the elastic vibrations of the packing; this is what a steady flow field is made of. */
  std::vector<Vec3> mean_velocity;
  /** @brief Number of time steps averaged into mean_velocity (0: it is the instantaneous one). */
  std::uint64_t mean_velocity_samples = 0;
  ///@}

  /** @name Contacts (length n_contacts()) */
  ///@{
  /** @brief Id of particle i. */
  std::vector<std::int64_t> contact_i;
  /** @brief Id of particle j (may be a wall particle). */
  std::vector<std::int64_t> contact_j;
  /** @brief Contact point (m). */
  std::vector<Vec3> contact_point;
  /** @brief Force on i by j (N). */
  std::vector<Vec3> force;
  /** @brief Branch vector x_i - x_j' (m). */
  std::vector<Vec3> branch;
  /** @brief Overlap r_i + r_j - |x_i - x_j'| (m); negative: gap of a bridge. */
  std::vector<double> overlap;
  /** @brief Liquid bridge volume (m^3); zero for a dry contact. */
  std::vector<double> bridge_volume;
  /** @brief 1 if a liquid bridge exists, else 0. */
  std::vector<std::uint8_t> wet;
  ///@}

  /** @brief Number of particles. */
  std::size_t n_particles() const { return id.size(); }
  /** @brief Number of contacts. */
  std::size_t n_contacts() const { return contact_i.size(); }
  /** @brief Resize all particle arrays to @p n. */
  void resize_particles(std::size_t n);
  /** @brief Resize all contact arrays to @p n. */
  void resize_contacts(std::size_t n);
};

/**
 * @brief Write @p snapshot to the HDF5 file @p path (atomically: temp file + rename).
 *
 * Layout (all datasets little-endian native doubles unless said otherwise; N particles,
 * M contacts; vectors are N x 3 or M x 3 row-major):
 * - root attributes: `format` = "granflow-dem-snapshot" (string), `version` = 1 (int),
 *   `time`, `shear_time` (s), `step` (uint64), and the geometry: `geometry_type` (string),
 *   `R_i`, `R_s`, `R_o`, `H` (m), `wedge_angle` (deg), `rotation_frequency` (rev/s),
 *   `gravity` (m/s^2), `particle_density` (kg/m^3), `mean_diameter` (m),
 *   `box_x`, `box_y`, `box_z` (m).
 * - `/particles/`: `id` (int64, N), `position`, `velocity`, `angular_velocity` (N x 3),
 *   `radius`, `mass`, `film_volume` (N), `flags` (uint8, N); optional `mean_velocity` (N x 3,
 *   with the attribute `samples`, uint64: the number of steps averaged).
 * - `/contacts/`: `i`, `j` (int64 ids, M), `contact_point`, `force`, `branch` (M x 3),
 *   `overlap`, `bridge_volume` (M), `wet` (uint8, M).
 * No time stamps are stored, so equal snapshots give byte-identical files.
 * @throws std::runtime_error if the file cannot be written.
 */
void write_snapshot_hdf5(const std::string &path, const Snapshot &snapshot);

/**
 * @brief Write the XDMF sidecar of the snapshot @p h5_name (a file name relative to the sidecar)
 * to @p xmf_path (atomically): a Polyvertex grid of the particles at time shear_time with the
 * attributes id, radius, mass, velocity, mean_velocity (if present), angular_velocity,
 * film_volume and flags, all referring to the HDF5 datasets, so ParaView (Xdmf reader) and
 * other XDMF readers open the particles directly.
 */
void write_snapshot_xdmf(const std::string &xmf_path,
                         const std::string &h5_name,
                         const Snapshot    &snapshot);

/**
 * @brief Write the particles of @p snapshot as one LAMMPS-style text dump block to @p path
 * (atomically): `ITEM: TIME`, `TIMESTEP`, `NUMBER OF ATOMS`, `BOX BOUNDS` (the particles'
 * bounding box, `ff ff ff`) and `ATOMS id type x y z vx vy vz radius omegax omegay omegaz vxm vym
 * vzm` (ids + 1; type 1 free, 2 static wall, 3 moving, 4 counter-moving; vxm vym vzm the
 * time-averaged velocity), 17 significant digits. OVITO and LAMMPS tools read it, and so does
 * `granflow cg` (Format lammps).
 */
void write_snapshot_text_dump(const std::string &path, const Snapshot &snapshot);

/**
 * @brief Rebuild `snapshots.xmf` in @p directory: one temporal collection of the grids of every
 * `snapshot_*.xmf` sidecar there, in name order (atomically).
 */
void write_snapshot_series_xdmf(const std::string &directory);

/**
 * @brief Read a file written by write_snapshot_hdf5().
 * @throws granflow::InputError if the file is missing, not a granflow snapshot, or inconsistent.
 */
Snapshot read_snapshot_hdf5(const std::string &path);
} // namespace granflow::dem
