#pragma once

#include "solver/continuation_newton.h"
#include "solver/distributed_mesh.h"
#include "solver/flow_solver.h"
#include "solver/linear_algebra.h"
#include "solver/reactions.h"
#include "solver/solver_parameters.h"

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/function.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria_base.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/component_mask.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <functional>
#include <memory>
#include <set>
#include <utility>
#include <vector>

namespace granflow::solver
{
/** @brief Volume weight of the half plane at @p x: r (axisymmetric) or 1 (planar). */
inline double volume_weight(const bool axisymmetric, const dealii::Point<2> &x)
{
  return axisymmetric ? x[0] : 1.0;
}



/**
 * @brief The shear vector of an out-of-plane velocity u with gradient @p grad at @p x:
 * (du/dr - u/r, du/dz) for the swirl u_theta(r, z) (Eq. A.3), grad u for the planar v_y(x, z);
 * gdot = |g| / 2 (Eq. 2.4).
 */
inline dealii::Tensor<1, 2> shear_vector(const bool                  axisymmetric,
                                         const dealii::Point<2>     &x,
                                         const double                u,
                                         const dealii::Tensor<1, 2> &grad)
{
  dealii::Tensor<1, 2> g = grad;
  if (axisymmetric)
    g[0] -= u / x[0];
  return g;
}



/**
 * @brief What every discretization of the half plane shares (swirl, full, nonlocal): the
 * distributed mesh with a linear mapping and the DoF handler, the prescribed velocity and its
 * boundaries, the hanging-node and the nonzero / zero prescribed-velocity constraints, the
 * prescribed DoFs with their reaction-torque weights, the console of rank 0 and the timer.
 */
class Discretization
{
public:
  /** @brief Which prescribed boundaries count as rotating / static for the torques. */
  void set_torque_boundaries(const std::set<dealii::types::boundary_id> &rotating,
                             const std::set<dealii::types::boundary_id> &stationary);

  /** @brief Time assembly and linear solves in the sections "assembly" and "linear solve" of
   * @p timer (none: nullptr). */
  void set_timer(dealii::TimerOutput *t) { timer = t; }

  /** @brief The mesh: p4est or METIS-partitioned (Mesh/Partitioner), by its base class. */
  const dealii::parallel::DistributedTriangulationBase<2> &triangulation() const { return *tria; }
  dealii::parallel::DistributedTriangulationBase<2>       &triangulation() { return *tria; }
  const dealii::DoFHandler<2>                             &dof_handler() const { return dofs; }
  const dealii::Mapping<2>                                &mapping() const { return map; }

  /** @brief Smallest cell diameter [m]. */
  double minimal_cell_diameter() const;

protected:
  /** @brief An empty mesh of @p partitioner on @p communicator; console output unless @p quiet. */
  Discretization(MPI_Comm communicator, bool quiet, MeshParameters::Partitioner partitioner);
  ~Discretization() = default;

  /**
   * @brief Prescribe @p velocity (a function with the components of the finite element) on the
   * boundaries @p ids; the other boundaries are traction free.
   */
  void prescribe_velocity(std::shared_ptr<const dealii::Function<2>>  velocity,
                          const std::set<dealii::types::boundary_id> &ids);

  /**
   * @brief After the DoFs are distributed: the locally owned and relevant DoFs, the hanging-node
   * constraints, the nonzero and zero constraints of the prescribed velocity on the components
   * @p mask (plus what @p extra adds to each), the prescribed DoFs, and the reaction weights of
   * the components @p reaction_mask with the moment arm @p arm (r, or 1 for the planar forces).
   */
  /**
   * @brief A scalar-block system (one sparse matrix): the sparsity of the zero constraints in
   * @p matrix, @p ghosted with ghosts and each of @p owned on the locally owned DoFs.
   */
  void reinit_system(LA::MPI::SparseMatrix                &matrix,
                     LA::MPI::Vector                      &ghosted,
                     const std::vector<LA::MPI::Vector *> &owned) const;

  /**
   * @brief The finished cell: -@p cell_residual into @p rhs (zero constraints; with
   * @p cell_matrix also the matrix), @p cell_residual into @p full (hanging nodes only: the
   * prescribed DoFs keep their reactions).
   */
  template <typename MatrixType, typename VectorType>
  void add_cell(const std::vector<dealii::types::global_dof_index> &indices,
                const dealii::Vector<double>                       &cell_residual,
                const dealii::FullMatrix<double>                   *cell_matrix,
                MatrixType                                         &matrix,
                VectorType                                         &rhs,
                VectorType                                         &full) const
  {
    dealii::Vector<double> cell_rhs(cell_residual);
    cell_rhs *= -1.0;
    if (cell_matrix == nullptr)
      zero_boundary_constraints.distribute_local_to_global(cell_rhs, indices, rhs);
    else
      zero_boundary_constraints.distribute_local_to_global(
          *cell_matrix, cell_rhs, indices, matrix, rhs);
    hanging_constraints.distribute_local_to_global(cell_residual, indices, full);
  }

  void make_constraints(const dealii::ComponentMask                                    &mask,
                        const std::function<void(dealii::AffineConstraints<double> &)> &extra,
                        const dealii::ComponentMask                           &reaction_mask,
                        const std::function<double(const dealii::Point<2> &)> &arm);

  MPI_Comm                                                           mpi_communicator;
  dealii::ConditionalOStream                                         pcout;
  std::unique_ptr<dealii::parallel::DistributedTriangulationBase<2>> tria;
  dealii::MappingQ<2>                                                map;
  dealii::DoFHandler<2>                                              dofs;

  std::shared_ptr<const dealii::Function<2>> boundary_velocity;
  std::set<dealii::types::boundary_id>       dirichlet_ids, rotating_ids, stationary_ids;

  dealii::IndexSet                  locally_owned, locally_relevant, dirichlet_dofs;
  dealii::AffineConstraints<double> hanging_constraints, zero_boundary_constraints,
      nonzero_boundary_constraints;
  ReactionWeights      reaction_weights;
  dealii::TimerOutput *timer = nullptr;
};



/**
 * @brief A local-rheology discretization solved by the shared continuation-Newton driver
 * (solve_continuation()): the parameters, the mesh step (the cell's generator or the graded
 * split-bottom mesh), the viscosity law and rheology pressure, the matrix and the vectors of
 * step-57's Newton scheme, and the parts of NewtonSystem that do not depend on the element.
 * SwirlSolver (LA::MPI::Vector) and FullSolver (LA::MPI::BlockVector) derive from it; the
 * members are instantiated in discretization.cc.
 */
template <typename VectorType, typename MatrixType>
class LocalRheologyDiscretization : public Discretization, protected NewtonSystem<VectorType>
{
public:
  /** @brief Mesh the cell with @p generator instead of the generated split-bottom mesh of the
   * geometry; call before make_mesh(). */
  void set_mesh_generator(MeshGenerator generator) { mesh_generator = std::move(generator); }

  /** @brief The viscosity law and the strain-rate floor of the last continuation stage. */
  void set_viscosity(ViscosityFunction viscosity, double final_strain_rate_floor);

  /** @brief Make the mesh (the generator's, or the generated split-bottom mesh) and setup(). */
  void make_mesh();

  /** @brief Refine all cells once (keeps nothing of the solution) and setup(). */
  void refine_global();

  /** @brief Distribute DoFs, build constraints, sparsity, vectors (after any mesh change). */
  virtual void setup() = 0;

  /** @brief The statistics of the last solve() (also of one that failed). */
  const SolveStatistics &solve_history() const { return last_stats; }

  /** @brief The present solution with ghost values. */
  const VectorType &solution() const { return present_solution; }

  /** @brief The MPI communicator. */
  MPI_Comm communicator() const override { return mpi_communicator; }

protected:
  /** @brief As Discretization(), with the parameters of the cell and the solvers. */
  LocalRheologyDiscretization(MPI_Comm                         communicator,
                              bool                             quiet,
                              const CellGeometry              &geometry,
                              const MeshParameters            &mesh,
                              const NonlinearSolverParameters &nonlinear,
                              const LinearSolverParameters    &linear);
  ~LocalRheologyDiscretization() = default;

  /**
   * @brief The continuation-Newton solve with @p options (see solve_continuation()); a failure
   * drops the solution. @p solver names the class in the error without a viscosity.
   */
  SolveStatistics
  solve_stages(bool warm_start, const ContinuationOptions &options, const char *solver);

  /**
   * @brief The reaction moments {rotating, stationary} of the present solution: the residual at
   * the prescribed DoFs times their arms and @p cell_factor (2 pi for the full ring).
   */
  std::pair<double, double> reaction_moments(double cell_factor) const;

  /** @brief solver::jacobian_check() at the present solution, steps relative to @p scale. */
  double check_jacobian(double floor, double epsilon, double scale) const;

  void apply_matrix(VectorType &y, const VectorType &x) const override
  {
    system_matrix.vmult(y, x);
  }
  const dealii::IndexSet &owned_dofs() const override { return locally_owned; }
  const dealii::IndexSet &prescribed_dofs() const override { return dirichlet_dofs; }
  const dealii::AffineConstraints<double> &nonzero_constraints() const override
  {
    return nonzero_boundary_constraints;
  }
  const dealii::AffineConstraints<double> &zero_constraints() const override
  {
    return zero_boundary_constraints;
  }

  CellGeometry              geometry;
  MeshParameters            mesh_parameters;
  NonlinearSolverParameters nonlinear;
  LinearSolverParameters    linear;
  MeshGenerator             mesh_generator;

  ViscosityFunction             viscosity;
  double                        final_floor = 1e-4;
  std::function<double(double)> pressure_function;

  MatrixType      system_matrix;
  VectorType      present_solution; // ghosted
  VectorType      system_rhs, full_residual, newton_update;
  bool            have_solution = false;
  SolveStatistics last_stats;
};

extern template class LocalRheologyDiscretization<LA::MPI::Vector, LA::MPI::SparseMatrix>;
extern template class LocalRheologyDiscretization<LA::MPI::BlockVector, LA::MPI::BlockSparseMatrix>;
} // namespace granflow::solver
