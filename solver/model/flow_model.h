#pragma once

#include "solver/flow_solver.h"
#include "solver/linear_algebra.h"
#include "solver/run_output.h"
#include "solver/solver_parameters.h"
#include "solver/staged_viscosity.h"
#include "solver/swirl_solver.h"

#include "rheology/shear_viscosity.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>

#include <nlohmann/json.hpp>

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace granflow::solver
{
class Cell;
struct SolveReport;

/**
 * @brief A flow model ('Flow model' = swirl, full, nonlocal): the unknowns, their discretization
 * and the nonlinear solve on a Cell. The run driver (solver/run.cc) calls, in this order,
 * setup(), solve(), then the accessors and add_fields(); everything about files and summaries
 * outside the model's own entries lives there. Implementations: solver/model/swirl.cc,
 * full.cc, nonlocal.cc; the table in solver/model/registry.cc registers them by name.
 */
class FlowModel
{
public:
  virtual ~FlowModel() = default;

  /** @brief The 'Flow model' value. */
  virtual std::string name() const = 0;
  /** @brief One phrase for the console ("swirl mode", "nonlocal fluidity (...)"). */
  virtual std::string description() const = 0;

  /**
   * @brief Check the options against @p cell (InputError naming the parameter), build the
   * discretization on the cell's mesh and set up the unknowns; sections "assembly" and
   * "linear solve" of @p timings are timed.
   */
  virtual void setup(const Cell &cell, dealii::TimerOutput &timings) = 0;

  /** @brief Mesh and unknowns after setup(). */
  virtual const dealii::Triangulation<2> &triangulation() const         = 0;
  virtual unsigned int                    n_dofs() const                = 0;
  virtual double                          minimal_cell_diameter() const = 0;

  /**
   * @brief Solve (continuation, and the model's outer iterations such as the volume-fraction
   * closure); fills statistics and pressure_iterations of @p report.
   * @throws ComputationError if it does not converge (then failed_convergence_csv() applies)
   */
  virtual void solve(SolveReport &report) = 0;
  /** @brief Whether refine_mesh() is implemented ('Mesh/Adaptive refinement/Cycles' > 0). */
  virtual bool supports_adaptive_refinement() const { return false; }
  /**
   * @brief After solve(): refine and coarsen the mesh by the cell-wise @p indicator
   * (triangulation().n_active_cells() entries, the locally owned ones set) as @p refinement
   * says and transfer the solution onto the new mesh; the next solve() starts Newton from it.
   * @throws std::logic_error unless supports_adaptive_refinement()
   */
  virtual void refine_mesh(const dealii::Vector<float>        &indicator,
                           const AdaptiveRefinementParameters &refinement)
  {
    (void)indicator;
    (void)refinement;
    throw std::logic_error("FlowModel '" + name() + "': no adaptive refinement");
  }
  /** @brief convergence.csv of the completed solve of @p report. */
  virtual std::string convergence_csv(const SolveReport &report) const = 0;
  /** @brief failed_convergence.csv: the iterations of the solve that failed. */
  virtual std::string failed_convergence_csv() const = 0;

  /** @brief Reaction torques (wall forces) and face integrals on the cell's boundaries. */
  virtual Torques torques() const = 0;
  /** @brief The out-of-plane velocity (u_theta or v_y) as a scalar field, after solve(). */
  virtual const dealii::DoFHandler<2> &velocity_dofs() const = 0;
  virtual const LA::MPI::Vector       &velocity() const      = 0;
  virtual const dealii::Mapping<2>    &mapping() const       = 0;
  /** @brief The rheology pressure p(z) [Pa] the model solved with. */
  virtual std::function<double(double)> pressure() const = 0;
  /** @brief The local viscosity law of the band rows (I at the band centre). */
  virtual const rheology::ShearViscosity &band_viscosity() = 0;

  /**
   * @brief Add the model's fields to @p data_out (triangulation attached): the velocity named
   * by the cell and the model's named derived fields. The model keeps the postprocessors alive
   * until it is destroyed.
   */
  virtual void add_fields(dealii::DataOut<2> &data_out, const Cell &cell) = 0;
  /** @brief The model's entries of summary.json (mode, iteration counts, its parameters). */
  virtual void add_summary(nlohmann::json &summary, const SolveReport &report) const = 0;
  /** @brief 'Linear solver/Type' as used (summary.json). */
  virtual std::string linear_solver() const = 0;
  /** @brief Console: what goes before "converged" ("nonlocal " or empty). */
  virtual std::string result_prefix() const { return ""; }
  /** @brief Console: what follows "converged in N Newton steps" (e.g. "(+3 staggered)"). */
  virtual std::string iteration_text(const SolveReport &) const { return ""; }
};



/**
 * @brief Builds a flow model from the parsed parameters and the ParameterHandler (for
 * subsections only that model reads, e.g. 'Nonlocal solver').
 */
using FlowModelFactory = std::function<std::unique_ptr<FlowModel>(
    const SolverParameters &, const dealii::ParameterHandler &, MPI_Comm)>;

/** @brief One registered flow model. */
struct FlowModelEntry
{
  std::string      name;
  std::string      description;
  FlowModelFactory factory;
};

/** @brief The registered flow models (solver/model/registry.cc). */
const std::vector<FlowModelEntry> &flow_models();

/**
 * @brief The flow model 'Flow model' of @p parameters.
 * @throws InputError if no model of that name is registered (naming the registered ones)
 */
std::unique_ptr<FlowModel> create_flow_model(const SolverParameters         &parameters,
                                             const dealii::ParameterHandler &prm,
                                             MPI_Comm                        communicator);

/** @brief The factories of the built-in models (swirl.cc, full.cc, nonlocal.cc). */
std::unique_ptr<FlowModel>
make_swirl_model(const SolverParameters &, const dealii::ParameterHandler &, MPI_Comm);
std::unique_ptr<FlowModel>
make_full_model(const SolverParameters &, const dealii::ParameterHandler &, MPI_Comm);
std::unique_ptr<FlowModel>
make_nonlocal_model(const SolverParameters &, const dealii::ParameterHandler &, MPI_Comm);

/**
 * @brief The SwirlSolver of a local rheology on @p cell: its coordinates and mesh, boundary
 * velocity, moving / static boundaries, eta_s of @p staged and the pressure @p pressure.
 * The mesh is not made yet (make_mesh()).
 */
std::unique_ptr<SwirlSolver> make_swirl_solver(const Cell                      &cell,
                                               const SolverParameters          &parameters,
                                               std::shared_ptr<StagedViscosity> staged,
                                               std::function<double(double)>    pressure,
                                               MPI_Comm                         communicator);

/** @brief eta_s(gdot, p; floor) of @p staged as a ViscosityFunction (p clipped at 0). */
ViscosityFunction staged_viscosity_function(std::shared_ptr<StagedViscosity> staged);

/**
 * @brief The fields of a local rheology: the velocity @p u (named by @p cell) and
 * LocalRheologyFields (normalised velocity, gdot, p, mu and its factors, ...) on @p dofs;
 * returns the postprocessor, which must live until the patches are built.
 */
std::unique_ptr<LocalRheologyFields>
add_local_rheology_fields(dealii::DataOut<2>                 &data_out,
                          const Cell                         &cell,
                          const rheology::ShearViscosity     &viscosity,
                          const rheology::RheologyParameters &rheology,
                          std::function<double(double)>       pressure,
                          const dealii::DoFHandler<2>        &dofs,
                          const LA::MPI::Vector              &u);

/** @brief The summary.json entries of the local-rheology models (swirl, full). */
void add_local_model_summary(nlohmann::json         &summary,
                             const SolveReport      &report,
                             const std::string      &mode,
                             const SolverParameters &parameters);
} // namespace granflow::solver
