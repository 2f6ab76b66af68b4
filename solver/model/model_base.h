#pragma once

// What the flow models of solver/model/ share: the discretization they own, the lithostatic
// pressure they solve with, and (local rheologies) the staged viscosity and convergence rows.
#include "solver/model/flow_model.h"
#include "solver/run.h"
#include "solver/run_output.h"

#include <memory>

namespace granflow::solver
{
/**
 * @brief A FlowModel that solves with one discretization @p SolverType (SwirlSolver, FullSolver,
 * nonlocal::NonlocalSolver; a Discretization) and the lithostatic pressure of the cell: the mesh,
 * mapping, torques and pressure come from them.
 */
template <class SolverType>
class DiscretizedFlowModel : public FlowModel
{
public:
  const dealii::Triangulation<2> &triangulation() const override { return solver->triangulation(); }
  unsigned int                    n_dofs() const override { return solver->dof_handler().n_dofs(); }
  double minimal_cell_diameter() const override { return solver->minimal_cell_diameter(); }

  Torques                       torques() const override { return solver->torques(); }
  const dealii::Mapping<2>     &mapping() const override { return solver->mapping(); }
  std::function<double(double)> pressure() const override
  {
    return [p = lithostatic](const double z) { return (*p)(z); };
  }

protected:
  DiscretizedFlowModel(const SolverParameters &parameters, const MPI_Comm comm)
      : parameters(parameters)
      , comm(comm)
  {
  }

  const SolverParameters              &parameters;
  MPI_Comm                             comm;
  std::shared_ptr<LithostaticPressure> lithostatic;
  std::unique_ptr<SolverType>          solver;
};



/**
 * @brief A local-rheology model (swirl, full): eta_s from the staged viscosity of the
 * continuation, the shared continuation-Newton statistics as convergence.csv, the local law for
 * the band rows and the LocalRheologyFields postprocessor.
 */
template <class SolverType>
class LocalRheologyModel : public DiscretizedFlowModel<SolverType>
{
public:
  std::string convergence_csv(const SolveReport &report) const override
  {
    return solver::convergence_csv(report.statistics);
  }
  std::string failed_convergence_csv() const override
  {
    return solver::convergence_csv(this->solver->solve_history());
  }

  const rheology::ShearViscosity &band_viscosity() override
  {
    return staged->at(this->parameters.rheology.regularization.strain_rate_floor);
  }

  std::string linear_solver() const override { return this->parameters.linear.type; }

protected:
  LocalRheologyModel(const SolverParameters &parameters, const MPI_Comm comm)
      : DiscretizedFlowModel<SolverType>(parameters, comm)
      , staged(std::make_shared<StagedViscosity>(parameters.rheology))
  {
  }

  std::shared_ptr<StagedViscosity>     staged;
  std::unique_ptr<LocalRheologyFields> fields;
};
} // namespace granflow::solver
