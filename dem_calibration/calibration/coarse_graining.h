#pragma once

#include "dem_calibration/calibration/kernel.h"
#include "dem_calibration/dem/snapshot.h"
#include "rheology/material.h"

#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace granflow::calibration
{
/** @brief Components of a symmetric tensor in cylindrical coordinates: rr, tt, zz, rt, rz, tz. */
using SymTensor = std::array<double, 6>;

/** @brief Index names of SymTensor. */
namespace component
{
constexpr int rr = 0, tt = 1, zz = 2, rt = 3, rz = 4, tz = 5;
}

/**
 * @brief A regular r-z grid of nodes (n_r x n_z, corners included): r_k = r_min + k dr.
 * Nodes are numbered z-major (index = k_z n_r + k_r), the order of the rows of cg_fields.csv.
 */
struct Grid
{
  double       r_min = 0, r_max = 1, z_min = 0, z_max = 1;
  unsigned int n_r = 47, n_z = 47;

  /** @brief Radial spacing (m). */
  double dr() const { return n_r > 1 ? (r_max - r_min) / (n_r - 1) : 0.0; }
  /** @brief Vertical spacing (m). */
  double dz() const { return n_z > 1 ? (z_max - z_min) / (n_z - 1) : 0.0; }
  /** @brief Radius of column @p k (m). */
  double r(unsigned int k) const { return r_min + k * dr(); }
  /** @brief Height of row @p k (m). */
  double z(unsigned int k) const { return z_min + k * dz(); }
  /** @brief Number of nodes. */
  std::size_t size() const { return static_cast<std::size_t>(n_r) * n_z; }
};

/** @brief What coarse-graining needs to know, all SI. */
struct CGSettings
{
  /** @brief Kernel shape. */
  Kernel::Type kernel = Kernel::Type::gaussian;
  /** @brief Kernel width w (m). */
  double width = 2.2e-3;
  /** @brief Gaussian cut-off in units of w. */
  double cutoff_widths = 3.0;
  /** @brief The output grid. */
  Grid grid;
  /** @brief Opening angle theta_w of the simulated wedge (rad); 2 pi for the full cell. */
  double wedge_angle = M_PI / 6.0;
  /** @brief Rotation frequency f (rev/s) for omega = u_theta / (2 pi r f); 0: omega = 0. */
  double rotation_frequency = 0.01;
  /** @brief Quadrature points of the branch-vector line integral per kernel width. */
  double line_points_per_width = 8.0;
  /** @brief Treat fixed (wall) particles as material: their mass and velocity are averaged and
   * their contacts integrated over the whole branch. Default: they are the boundary. */
  bool include_fixed_particles = false;
  /** @brief Material for I, p*, p_g*, Bo (d, rho_p, k, g, sigma, theta). */
  rheology::Material material;
  /** @brief Planar averaging (planar split-bottom cell, Fig. 6.1): the grid is the x-z plane
   * (Grid::r is x, may be negative), fields are averaged over the periodic y with the volume
   * factor 1/L_y, components are Cartesian (r -> x, theta -> y). */
  bool planar = false;
  /** @brief Periodic length L_y (m) of the planar average. */
  double planar_length = 0;
  /** @brief Only mass, momentum and liquid: skip the contact stress (the branch line integrals,
   * most of the cost), e.g. for the many short windows of a liquid time series. */
  bool skip_contact_stress = false;
  /** @brief Relative wall speed v_y (m/s) of the planar cell for omega = u_y / v_y; 0: 0. */
  double split_velocity = 0;
  /** @brief Momentum from the snapshots' time-averaged particle velocities where they carry
   * them (dem::Snapshot::mean_velocity); the kinetic stress keeps the instantaneous ones. */
  bool time_averaged_velocity = true;
};

/** @brief The coarse-grained, time-averaged continuum fields at one grid node (SI). */
struct CGNode
{
  double r = 0, z = 0;
  /** @brief Number of particles per volume (1/m^3). */
  double number_density = 0;
  /** @brief Bulk density rho (kg/m^3) and solid volume fraction phi. */
  double density = 0, volume_fraction = 0;
  /** @brief Mass-averaged velocity (u_r, u_theta, u_z) (m/s). */
  std::array<double, 3> velocity{};
  /** @brief omega = u_theta / (2 pi r f) (Eq. 2.28). */
  double omega = 0;
  /** @brief Total, kinetic and contact stress (Pa; tension positive, DESIGN 2). */
  SymTensor stress{}, kinetic_stress{}, contact_stress{};
  /** @brief p = -tr(sigma)/3, tau = sqrt(s:s/2), mu = tau/p. */
  double pressure = 0, shear_stress = 0, friction = 0;
  /** @brief Strain-rate tensor D of the coarse-grained velocity (1/s). */
  SymTensor strain_rate{};
  /** @brief gdot = sqrt(D:D/2) (Eq. 2.4). */
  double gdot = 0;
  /** @brief I, p*, p_g*, Bo (Table 3.1); NaN where p <= 0. */
  double I = 0, p_star = 0, pg_star = 0, Bo = 0;
  /** @brief Liquid volume per volume in films and in bridges (-). */
  double liquid_films = 0, liquid_bridges = 0;
  /** @brief Liquid volume per volume carried by the particles (-): each film at its particle's
   * centre, each bridge half at each partner's centre (films + bridges placed at contact points
   * shift liquid by d/2 where bridges form, which shows as transport near walls and the free
   * surface). Divided by number_density: the mean liquid per particle. */
  double liquid_carried = 0;
  /** @brief Mean number of touching contacts and of liquid bridges per particle. */
  double contact_number = 0, wet_contact_number = 0;
  /** @brief Whether particles contributed to this node (density > 0). */
  bool valid = false;
};

/** @brief The result of coarse-graining: nodes on the grid and what was averaged. */
struct CGFields
{
  Grid                grid;
  std::vector<CGNode> nodes;
  /** @brief Number of snapshots averaged. */
  std::size_t n_snapshots = 0;
  /** @brief How many of them contributed time-averaged velocities, and the mean number of
   * steps averaged per such snapshot. */
  std::size_t n_time_averaged     = 0;
  double      mean_velocity_steps = 0;
  /** @brief First and last time averaged (s). */
  double time_begin = 0, time_end = 0;
  /** @brief Total particle mass in the snapshots, averaged (kg). */
  double total_mass = 0;
  /** @brief Planar (x-z, averaged over y) rather than toroidal fields. */
  bool planar = false;

  /** @brief Node at (k_r, k_z). */
  const CGNode &at(unsigned int k_r, unsigned int k_z) const { return nodes[k_z * grid.n_r + k_r]; }
};

/**
 * @brief Axisymmetric (toroidal) coarse-graining of DEM snapshots after Weinhart et al.
 * (MercuryCG), time-averaged over all snapshots added.
 *
 * Every particle and contact is mapped to the r-z half plane and spread with the kernel, with
 * the volume factor 1/(theta_w R) of the wedge (Kernel). Densities of mass, momentum, momentum
 * flux and the contact stress are accumulated per snapshot and averaged; velocities are
 * mass-weighted (momentum / mass), the velocity gradient is the analytic gradient of that ratio,
 * and the kinetic stress uses the fluctuation about the averaged velocity.
 *
 * Contact stress: sigma_c = -sum_c f_c (x) b_c int_0^1 psi(x - x_i + s b_c) ds / (theta_w R)
 * (branch-vector line integral, force on i, b = x_i - x_j), integrated by the midpoint rule
 * with CGSettings::line_points_per_width points per width, each point rotated into its own
 * cylindrical frame. A contact with the boundary (a fixed particle or a wall) is integrated
 * only from the contact point to the centre of the flowing particle, so the wall force appears
 * as a traction at the boundary. Only the symmetric part of f (x) b is kept.
 */
class CoarseGrainer
{
public:
  /** @brief @throws granflow::InputError for an empty grid or non-positive width/angle. */
  explicit CoarseGrainer(const CGSettings &settings);

  /** @brief Add one snapshot to the time average. */
  void add(const dem::Snapshot &snapshot);

  /** @brief Number of snapshots added. */
  std::size_t n_snapshots() const { return snapshots; }
  /** @brief Whether this is a planar (x-z) average. */
  bool fields_are_planar() const { return settings.planar; }

  /** @brief The averaged fields (derived quantities evaluated from the averaged sums). */
  CGFields fields() const;

private:
  struct Sums
  {
    double                mass = 0, number = 0, volume = 0;
    std::array<double, 2> mass_gradient{};
    std::array<double, 3> momentum{};
    std::array<double, 6> momentum_gradient{}; ///< d(P_c)/dR, d(P_c)/dZ for c = r, t, z
    SymTensor             momentum_flux{};
    SymTensor             contact{};
    double                films = 0, bridges = 0, carried = 0, contacts = 0, wet_contacts = 0;
  };

  struct NodeWindow
  {
    int i0 = 0, i1 = -1, k0 = 0, k1 = -1;
  };
  NodeWindow kernel_window(double r, double z) const;
  template <typename F>
  void deposit(double r, double z, const F &f);
  template <typename F>
  void deposit_with_gradient(double r, double z, const F &f);

  CGSettings        settings;
  Kernel            kernel;
  std::vector<Sums> sums;
  std::size_t       snapshots  = 0;
  double            first_time = 0, last_time = 0, mass_sum = 0;
  std::size_t       time_averaged_snapshots = 0;
  double            mean_velocity_steps     = 0;
};

/** @brief cg_fields.csv: header comment with units, a header row of names, one row per node. */
std::string cg_fields_csv(const CGFields &fields);

/**
 * @brief cg_fields.vti: a VTK XML ImageData file of the r-z plane (x = r, y = z), every field as
 * raw little-endian Float64 in base64, so undefined values stay NaN (ParaView shows them in its
 * NaN colour) instead of becoming numbers.
 */
std::string cg_fields_vti(const CGFields &fields);

/** @brief Names of the columns of cg_fields.csv, in order; @p planar: Cartesian names (x, u_x,
 * u_y, sigma_xx, ..., omega = u_y / v_y). */
std::vector<std::string> cg_field_names(bool planar = false);
} // namespace granflow::calibration
