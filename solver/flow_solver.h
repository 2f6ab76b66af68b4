#pragma once

#include <deal.II/base/point.h>

#include <functional>
#include <string>
#include <vector>

namespace granflow::solver
{
/**
 * @brief One line of convergence.csv: one Picard or Newton step of one continuation stage.
 */
struct IterationRecord
{
  unsigned int stage             = 0;   ///< continuation stage (0 = first)
  double       strain_rate_floor = 0.0; ///< gdot_0 of the stage [1/s]
  unsigned int iteration         = 0;   ///< step within the stage
  std::string  kind;                    ///< "newtonian", "picard" or "newton"
  double       residual          = 0.0; ///< residual ratio before the step (see Tolerance)
  double       step_length       = 0.0; ///< line-search step length taken
  unsigned int linear_iterations = 0;
  double       time              = 0.0; ///< wall time since the start of the solve [s]
};



/**
 * @brief What a nonlinear solve did.
 */
struct SolveStatistics
{
  bool                         converged               = false;
  unsigned int                 newton_iterations       = 0;
  unsigned int                 picard_iterations       = 0;
  unsigned int                 stages                  = 0;
  unsigned int                 total_linear_iterations = 0;
  double                       final_residual          = 0.0;
  unsigned int                 step_converged_stages   = 0; ///< stages ended by the step criterion
  std::vector<IterationRecord> history;
};



/**
 * @brief Torques for the full 2 pi cell [N m]: from the boundary reactions of the discrete
 * residual (consistent; balance to solver tolerance) and from the face integral
 * 2 pi int r^2 s_theta_n dl (diagnostic, less accurate at the split singularity). Positive on the
 * rotating boundaries means the drive puts power into the material.
 */
struct Torques
{
  double rotating      = 0.0;
  double stationary    = 0.0;
  double rotating_flux = 0.0;
  double static_flux   = 0.0;

  /** @brief |T_rot + T_static| / |T_rot|. */
  double relative_imbalance() const;
};



/**
 * @brief Shear viscosity at one point, with the derivative the Newton Jacobian needs.
 */
struct ViscosityValue
{
  double eta        = 0.0; ///< eta_s [Pa s]
  double deta_dgdot = 0.0; ///< d eta_s / d gdot [Pa s^2]
  double deta_dp    = 0.0; ///< d eta_s / d p [s] (mechanical pressure, full mode)
};

/**
 * @brief eta_s(gdot, p, x; gdot_0): strain rate [1/s], rheology pressure [Pa], point (r, z) and
 * the strain-rate floor of the current continuation stage.
 */
using ViscosityFunction =
    std::function<ViscosityValue(double gdot, double p, const dealii::Point<2> &x, double floor)>;
} // namespace granflow::solver
