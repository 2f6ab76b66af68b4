#pragma once

#include "solver/migration/migration_parameters.h"

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace granflow::migration
{
/**
 * @brief What one finite-element migration problem needs: the rectangle (x, z) or the interval x
 * (at the fixed height z of the 1D reduction), mesh, weight, equation and fields.
 */
struct ProblemSetup
{
  unsigned int dim                = 2;   ///< 2: x-z (r-z) field; 1: x (r) only at height z_fixed
  double       x_min              = 0.0; ///< [m]
  double       x_max              = 1.0;
  double       z_min              = 0.0;
  double       z_max              = 1.0;
  double       z_fixed            = 0.0; ///< height of the 1D problem [m]
  unsigned int cells_x            = 64;
  unsigned int cells_z            = 16;
  unsigned int degree             = 1;
  bool         axisymmetric       = false; ///< r-weighted integrals (x = r)
  Equation     equation           = Equation::full;
  double       liquid_diffusivity = 1.0;                ///< D_liq [m^2]
  std::function<double(double x, double z)> shear_rate; ///< gdot [1/s]
  std::function<double(double x, double z)> initial;    ///< Q at t = 0
};



/**
 * @brief Eq. 6.1 (or its drift or diffusion part, Eq. 6.5) by continuous Q_k finite elements and
 * implicit Euler, with no-flux (natural) boundaries.
 *
 * With D = D_liq gdot held in its nodal interpolant (the product D Q is interpolated, which is the
 * finite-element analogue of the thesis' central differences on D Q), the weak forms are
 *   full:      (dQ/dt, v) + (grad(I_h(D Q)), grad v) = 0                       (Eq. 6.1)
 *   drift:     (dQ/dt, v) + (Q grad(D_h) / 2, grad v) = 0                     (Eqs. 6.6-6.8)
 *   diffusion: (dQ/dt, v) + (sqrt(D)_h grad(I_h(sqrt(D) Q)), grad v) = 0        (Eq. 6.14)
 * all r-weighted in the ring cell. Every stiffness term has the form (F_j, grad v_i), so the sum
 * over the test functions (sum_i v_i = 1) vanishes: the total liquid int Q (r) is conserved by
 * the scheme up to round-off. gdot does not change in time, so the matrix M + dt K is factorised
 * once (UMFPACK, direct: an iterative solver's residual would break conservation at its
 * tolerance); each step is one forward/backward substitution.
 */
class MigrationProblem
{
public:
  /** @brief Build mesh, dofs, nodal fields and Q(t = 0). */
  explicit MigrationProblem(const ProblemSetup &setup);
  ~MigrationProblem();
  MigrationProblem(const MigrationProblem &)            = delete;
  MigrationProblem &operator=(const MigrationProblem &) = delete;

  /** @brief Assemble M + dt K and factorise it (call before step(), again to change dt). */
  void set_time_step(double dt);

  /** @brief One implicit Euler step. */
  void step();

  /** @brief Simulated time [s]. */
  double time() const;

  /** @brief int Q dx dz (planar, per unit depth) or int Q r dr dz (ring, per radian). */
  double total_liquid() const;

  /** @brief Q at (x_k, z) (z ignored in 1D); samples are clamped into the domain. */
  std::vector<double> sample(const std::vector<double> &x, double z) const;

  /** @brief L2 norm (unweighted) of Q - @p exact over the domain. */
  double l2_error(const std::function<double(double x, double z)> &exact) const;

  /** @brief Support points (x, z) and the nodal values of Q there. */
  std::vector<std::pair<double, double>> support_points() const;
  std::vector<double>                    nodal_values() const;

  /** @brief The fields Q, gdot, D Q as a .vtu file (text), stamped with the present time. */
  std::string vtu() const;

  unsigned int n_dofs() const;
  unsigned int n_cells() const;
  /** @brief Smallest cell diameter [m]. */
  double h_min() const;

  /** @brief Dimension-specific implementation (in migration_problem.cc). */
  struct Implementation;

private:
  std::unique_ptr<Implementation> impl;
};
} // namespace granflow::migration
