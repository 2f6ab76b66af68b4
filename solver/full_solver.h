#pragma once

#include "solver/discretization.h"

#include <deal.II/base/tensor.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>

#include <array>
#include <functional>
#include <set>
#include <vector>

namespace granflow::solver
{
/**
 * @brief Full steady axisymmetric Navier–Stokes (Eqs. A.1–A.4): unknowns (u_r, u_theta, u_z,
 * p_dyn) on the r-z half plane, Taylor–Hood Q_k^3–Q_(k-1), r-weighted weak form
 *
 *   int [2 eta_s D(u):D(v) - p div v - q div u + rho ((u.grad)u).v - f.v] r dr dz = 0
 *
 * with the axisymmetric D (D_tt = u_r/r, D_rt = (du_t/dr - u_t/r)/2, D_tz = du_t/dz / 2, ...),
 * div u = du_r/dr + u_r/r + du_z/dz and the convective term including the centrifugal
 * -u_t^2/r and Coriolis u_r u_t/r parts. The lithostatic pressure balances gravity; p_dyn is the
 * rest (pinned to 0 at the corner (R_o, H)). Walls and bottom prescribe all velocity components,
 * the free surface u_z = 0 with zero tangential traction.
 *
 * Newton with the analytic Jacobian (rheology derivatives, linearized convection), line search,
 * continuation in the strain-rate floor; FGMRES with the block preconditioner (AMG on the
 * velocity block, 1/eta-weighted pressure mass matrix for the Schur complement).
 */
class FullSolver
    : public LocalRheologyDiscretization<LA::MPI::BlockVector, LA::MPI::BlockSparseMatrix>
{
public:
  FullSolver(MPI_Comm                         communicator,
             const CellGeometry              &geometry,
             const MeshParameters            &mesh,
             const NonlinearSolverParameters &nonlinear,
             const LinearSolverParameters    &linear,
             bool                             quiet);

  /** @brief u_theta on @p ids (u_r = u_z = 0 there); u_z = 0 on @p surface_ids. */
  void set_boundary_velocity(std::function<double(const dealii::Point<2> &)> swirl,
                             const std::set<dealii::types::boundary_id>     &ids,
                             const std::set<dealii::types::boundary_id>     &surface_ids);
  /** @brief A full velocity (u_r, u_theta, u_z) on @p ids (manufactured solutions). */
  void set_boundary_velocity_vector(
      std::function<dealii::Tensor<1, 3>(const dealii::Point<2> &)> velocity,
      const std::set<dealii::types::boundary_id>                   &ids);
  /** @brief Lithostatic p(z) [Pa]; with @p mechanical the rheology sees p(z) + p_dyn. */
  void set_pressure(std::function<double(double z)> pressure, bool mechanical);
  /** @brief Bulk density rho = rho_p phi of the inertia terms [kg/m^3]. */
  void set_density(double rho);
  /** @brief Body force (f_r, f_theta, f_z) per volume [N/m^3] (manufactured solutions). */
  void set_body_force(std::function<dealii::Tensor<1, 3>(const dealii::Point<2> &)> force);
  /** @brief Right-hand side of the continuity equation (manufactured solutions). */
  void set_mass_source(std::function<double(const dealii::Point<2> &)> source);

  void setup() override;

  /** @brief As SwirlSolver::solve(). */
  SolveStatistics solve(bool warm_start = false);
  Torques         torques() const;

  /** @brief r-weighted L2 errors of the velocity (3 components together) and of p_dyn. */
  std::array<double, 2>
  l2_errors(const std::function<dealii::Tensor<1, 3>(const dealii::Point<2> &)> &velocity,
            const std::function<double(const dealii::Point<2> &)>               &pressure) const;

  /** @brief u_theta as a scalar Q_k field on @p scalar_dofs (distributed with FE_Q(k)). */
  void extract_swirl(dealii::DoFHandler<2> &scalar_dofs, LA::MPI::Vector &u_theta) const;

  /**
   * @brief As SwirlSolver::jacobian_check(): relative difference between the assembled Newton
   * matrix applied to a fixed pseudo-random direction (zero at constrained DoFs) and the
   * central finite difference of the residual at the present solution, floor @p floor.
   */
  double jacobian_check(double floor, double epsilon) const;

private:
  void                 assemble(const LA::MPI::BlockVector &u,
                                double                      floor,
                                Linearization               linearization,
                                bool                        assemble_matrix,
                                LA::MPI::BlockVector       &rhs,
                                LA::MPI::BlockVector       &full) const override;
  unsigned int         solve_linear(LA::MPI::BlockVector       &x,
                                    const LA::MPI::BlockVector &b,
                                    double                      forcing,
                                    double                      absolute_tolerance) override;
  LA::MPI::BlockVector owned_vector() const override
  {
    return LA::MPI::BlockVector(owned_partitioning, mpi_communicator);
  }
  LA::MPI::BlockVector ghosted_vector() const override
  {
    return LA::MPI::BlockVector(owned_partitioning, relevant_partitioning, mpi_communicator);
  }

  /**
   * @brief The scaling s of the pressure unknown and the continuity rows that balances the
   * blocks of the linear system (ASPECT's reference viscosity / length scale), from the
   * diagonals of the assembled velocity block and 1/eta-weighted pressure mass matrix.
   */
  double pressure_scaling() const;

  dealii::FESystem<2> fe;

  std::set<dealii::types::boundary_id>                          surface_ids;
  bool                                                          mechanical_pressure = false;
  double                                                        density             = 0.0;
  std::function<dealii::Tensor<1, 3>(const dealii::Point<2> &)> body_force;
  std::function<double(const dealii::Point<2> &)>               mass_source;

  std::vector<dealii::IndexSet> owned_partitioning, relevant_partitioning;
  LA::MPI::BlockSparseMatrix    preconditioner_matrix;
};
} // namespace granflow::solver
