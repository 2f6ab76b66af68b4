#include "solver/discretization.h"

#include "solver/split_bottom_mesh.h"

#include <deal.II/base/utilities.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>

#include <cmath>

namespace granflow::solver
{
using namespace dealii;

double Torques::relative_imbalance() const
{
  return std::abs(rotating + stationary) / std::max(std::abs(rotating), 1e-300);
}



Discretization::Discretization(MPI_Comm                          communicator,
                               const bool                        quiet,
                               const MeshParameters::Partitioner partitioner)
    : mpi_communicator(communicator)
    , pcout(std::cout, !quiet && Utilities::MPI::this_mpi_process(communicator) == 0)
    , tria(make_distributed_triangulation(communicator, partitioner))
    , map(1)
    , dofs(*tria)
{
}



void Discretization::set_torque_boundaries(const std::set<types::boundary_id> &rotating,
                                           const std::set<types::boundary_id> &stationary)
{
  rotating_ids   = rotating;
  stationary_ids = stationary;
}



double Discretization::minimal_cell_diameter() const
{
  return GridTools::minimal_cell_diameter(*tria);
}



void Discretization::prescribe_velocity(std::shared_ptr<const Function<2>>  velocity,
                                        const std::set<types::boundary_id> &ids)
{
  boundary_velocity = std::move(velocity);
  dirichlet_ids     = ids;
}



void Discretization::make_constraints(const ComponentMask                                    &mask,
                                      const std::function<void(AffineConstraints<double> &)> &extra,
                                      const ComponentMask                           &reaction_mask,
                                      const std::function<double(const Point<2> &)> &arm)
{
  AssertThrow(boundary_velocity,
              ExcMessage("no boundary velocity set (set_boundary_velocity() before setup())."));
  locally_owned    = dofs.locally_owned_dofs();
  locally_relevant = DoFTools::extract_locally_relevant_dofs(dofs);

  hanging_constraints.clear();
  hanging_constraints.reinit(locally_relevant);
  DoFTools::make_hanging_node_constraints(dofs, hanging_constraints);
  hanging_constraints.close();

  make_velocity_constraints(map,
                            dofs,
                            locally_relevant,
                            hanging_constraints,
                            dirichlet_ids,
                            *boundary_velocity,
                            mask,
                            extra,
                            nonzero_boundary_constraints,
                            zero_boundary_constraints);

  // The prescribed DoFs and their torque weights (arm r, or 1 for the planar forces).
  dirichlet_dofs = DoFTools::extract_boundary_dofs(dofs, mask, dirichlet_ids);
  reaction_weights.reinit(
      map, dofs, reaction_mask, rotating_ids, stationary_ids, locally_owned, arm);
}



void Discretization::reinit_system(LA::MPI::SparseMatrix                &matrix,
                                   LA::MPI::Vector                      &ghosted,
                                   const std::vector<LA::MPI::Vector *> &owned) const
{
  DynamicSparsityPattern dsp(locally_relevant);
  DoFTools::make_sparsity_pattern(dofs, dsp, zero_boundary_constraints, false);
  SparsityTools::distribute_sparsity_pattern(
      dsp, locally_owned, mpi_communicator, locally_relevant);
  matrix.reinit(locally_owned, locally_owned, dsp, mpi_communicator);
  ghosted.reinit(locally_owned, locally_relevant, mpi_communicator);
  for (LA::MPI::Vector *v : owned)
    v->reinit(locally_owned, mpi_communicator);
}



template <typename VectorType, typename MatrixType>
LocalRheologyDiscretization<VectorType, MatrixType>::LocalRheologyDiscretization(
    MPI_Comm                         communicator,
    const bool                       quiet,
    const CellGeometry              &geometry_,
    const MeshParameters            &mesh,
    const NonlinearSolverParameters &nonlinear_,
    const LinearSolverParameters    &linear_)
    : Discretization(communicator, quiet, mesh.partitioner)
    , geometry(geometry_)
    , mesh_parameters(mesh)
    , nonlinear(nonlinear_)
    , linear(linear_)
    , pressure_function([](double) { return 0.0; })
{
}



template <typename VectorType, typename MatrixType>
void LocalRheologyDiscretization<VectorType, MatrixType>::set_viscosity(
    ViscosityFunction f, const double final_strain_rate_floor)
{
  viscosity   = std::move(f);
  final_floor = final_strain_rate_floor;
}



template <typename VectorType, typename MatrixType>
void LocalRheologyDiscretization<VectorType, MatrixType>::make_mesh()
{
  if (mesh_generator)
    fill_distributed_triangulation(*tria, mesh_generator);
  else
  {
    // R_i = 0 (the axis) needs a mesh with it, i.e. a generator (a mesh file).
    geometry.validate(false);
    fill_distributed_triangulation(
        *tria, [&](Triangulation<2> &t) { make_split_bottom_mesh(t, geometry, mesh_parameters); });
  }
  setup();
}



template <typename VectorType, typename MatrixType>
void LocalRheologyDiscretization<VectorType, MatrixType>::refine_global()
{
  refine_distributed_triangulation(*tria);
  have_solution = false;
  setup();
}



template <typename VectorType, typename MatrixType>
SolveStatistics LocalRheologyDiscretization<VectorType, MatrixType>::solve_stages(
    const bool warm_start, const ContinuationOptions &options, const char *solver)
{
  AssertThrow(viscosity, ExcMessage(std::string(solver) + ": no viscosity set."));
  last_stats = SolveStatistics();
  try
  {
    solve_continuation<VectorType>(
        *this,
        {present_solution, system_rhs, full_residual, newton_update, have_solution},
        nonlinear,
        final_floor,
        warm_start,
        options,
        pcout,
        last_stats);
  }
  catch (const ComputationError &)
  {
    have_solution = false;
    throw;
  }
  return last_stats;
}



template <typename VectorType, typename MatrixType>
std::pair<double, double> LocalRheologyDiscretization<VectorType, MatrixType>::reaction_moments(
    const double cell_factor) const
{
  // Reactions: R_i at the prescribed DoFs is the discrete boundary traction moment.
  VectorType rhs = this->owned_vector(), full = this->owned_vector();
  this->assemble(present_solution, final_floor, Linearization::newton, false, rhs, full);
  return reaction_weights.moments(full, cell_factor, mpi_communicator);
}



template <typename VectorType, typename MatrixType>
double LocalRheologyDiscretization<VectorType, MatrixType>::check_jacobian(const double floor,
                                                                           const double epsilon,
                                                                           const double scale) const
{
  return solver::jacobian_check<VectorType>(*this, present_solution, floor, epsilon, scale);
}



template class LocalRheologyDiscretization<LA::MPI::Vector, LA::MPI::SparseMatrix>;
template class LocalRheologyDiscretization<LA::MPI::BlockVector, LA::MPI::BlockSparseMatrix>;
} // namespace granflow::solver
