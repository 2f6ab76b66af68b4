// Flow model 'swirl': a local rheology, the out-of-plane velocity only (u_theta on the ring,
// v_y on the planar cell), SwirlSolver with the shared continuation-Newton driver; on cells
// that support it, the volume-fraction closure iterates the lithostatic pressure.
#include "core/input_error.h"
#include "solver/cell/cell.h"
#include "solver/model/model_base.h"

#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <iostream>

namespace granflow::solver
{
using namespace dealii;

ViscosityFunction staged_viscosity_function(std::shared_ptr<StagedViscosity> staged)
{
  return [staged](const double gdot, const double p, const Point<2> &, const double floor)
  {
    const auto v = staged->at(floor).evaluate(gdot, std::max(p, 0.0));
    return ViscosityValue{v.eta, v.deta_dgdot, v.deta_dp};
  };
}



std::unique_ptr<SwirlSolver> make_swirl_solver(const Cell                      &cell,
                                               const SolverParameters          &parameters,
                                               std::shared_ptr<StagedViscosity> staged,
                                               std::function<double(double)>    pressure,
                                               const MPI_Comm                   comm)
{
  auto solver = std::make_unique<SwirlSolver>(comm,
                                              cell.coordinates(),
                                              cell.mesh_generator(),
                                              parameters.mesh,
                                              parameters.nonlinear,
                                              parameters.linear,
                                              parameters.output.quiet);
  solver->set_boundary_velocity(cell.boundary_velocity(), cell.prescribed_boundaries());
  solver->set_torque_boundaries(cell.moving_boundaries(), cell.static_boundaries());
  solver->set_viscosity(staged_viscosity_function(std::move(staged)),
                        parameters.rheology.regularization.strain_rate_floor);
  solver->set_pressure(std::move(pressure));
  return solver;
}



std::unique_ptr<LocalRheologyFields>
add_local_rheology_fields(DataOut<2>                         &data_out,
                          const Cell                         &cell,
                          const rheology::ShearViscosity     &viscosity,
                          const rheology::RheologyParameters &rheology,
                          std::function<double(double)>       pressure,
                          const DoFHandler<2>                &dofs,
                          const LA::MPI::Vector              &u)
{
  auto [velocity_name, measure] = cell.normalised_velocity();
  auto fields                   = std::make_unique<LocalRheologyFields>(
      viscosity, rheology, std::move(pressure), velocity_name, measure, cell.strain_rate());
  data_out.add_data_vector(dofs, u, cell.velocity_name());
  data_out.add_data_vector(dofs, u, *fields);
  return fields;
}



void add_local_model_summary(nlohmann::json         &j,
                             const SolveReport      &report,
                             const std::string      &mode,
                             const SolverParameters &parameters)
{
  const auto        &st        = report.statistics;
  const unsigned int steps     = st.newton_iterations + st.picard_iterations;
  j["mode"]                    = mode;
  j["newton_iterations"]       = st.newton_iterations;
  j["picard_iterations"]       = st.picard_iterations;
  j["continuation_stages"]     = st.stages;
  j["linear_iterations_total"] = st.total_linear_iterations;
  j["linear_iterations_per_newton_step"] =
      steps > 0 ? static_cast<double>(st.total_linear_iterations) / steps : 0.0;
  j["final_residual"]           = st.final_residual;
  j["stages_converged_on_step"] = st.step_converged_stages;
  j["strain_rate_floor_per_s"]  = parameters.rheology.regularization.strain_rate_floor;
}



namespace
{
/** @brief Volume fraction per height, volume-weighted average of the closure over the cell. */
std::vector<double> averaged_volume_fraction(const SwirlSolver                  &solver,
                                             const Cell                         &cell,
                                             const rheology::RheologyParameters &rheology,
                                             const rheology::ShearViscosity     &viscosity,
                                             const LithostaticPressure          &pressure)
{
  const double        H = cell.height();
  const unsigned int  n = pressure.n_intervals();
  std::vector<double> sum(n + 1, 0.0), weight(n + 1, 0.0);
  solver.for_each_quadrature_point(
      [&](const Point<2> &x, double, const double gdot, const double JxW)
      {
        const auto         v   = viscosity.evaluate(gdot, std::max(pressure(x[1]), 0.0));
        const double       phi = rheology.volume_fraction(v.numbers);
        const unsigned int k   = std::min(n, static_cast<unsigned int>(std::lround(x[1] / H * n)));
        sum[k] += phi * cell.volume_weight(x) * JxW;
        weight[k] += cell.volume_weight(x) * JxW;
      });
  Utilities::MPI::sum(sum, solver.communicator(), sum);
  Utilities::MPI::sum(weight, solver.communicator(), weight);
  // Bins without quadrature points (fine table, coarse mesh) take the neighbours' values.
  std::vector<double> phi(n + 1, -1.0);
  for (unsigned int k = 0; k <= n; ++k)
    if (weight[k] > 0.0)
      phi[k] = sum[k] / weight[k];
  double last = -1.0;
  for (unsigned int k = 0; k <= n; ++k)
    if (phi[k] >= 0.0)
      last = phi[k];
    else
      phi[k] = last;
  for (unsigned int k = n + 1; k-- > 0;)
    if (phi[k] >= 0.0)
      last = phi[k];
    else
      phi[k] = last;
  return phi;
}



class SwirlModel : public LocalRheologyModel<SwirlSolver>
{
public:
  SwirlModel(const SolverParameters &parameters, const MPI_Comm comm)
      : LocalRheologyModel(parameters, comm)
      , pcout(std::cout, Utilities::MPI::this_mpi_process(comm) == 0 && !parameters.output.quiet)
  {
  }

  std::string name() const override { return "swirl"; }
  std::string description() const override { return "swirl mode"; }

  void setup(const Cell &c, TimerOutput &timings) override
  {
    cell    = &c;
    closure = parameters.rheology.volume_fraction_model ==
              rheology::RheologyParameters::VolumeFractionModel::closure;
    if (closure && !c.supports_volume_fraction_closure())
      throw InputError("Parameter 'Rheology/Volume fraction/Model' = closure is not available "
                       "with 'Cell' = " +
                       c.name() + "; use 'constant'.");
    // Tabulated where the closure may iterate the table (for a constant volume fraction it
    // equals rho_p g phi (H - z) up to round-off), exact otherwise.
    lithostatic = std::make_shared<LithostaticPressure>(c.lithostatic_pressure(
        c.supports_volume_fraction_closure() ? LithostaticPressure::Representation::tabulated
                                             : LithostaticPressure::Representation::exact));
    solver      = make_swirl_solver(c, parameters, staged, pressure(), comm);
    solver->set_timer(&timings);
    solver->make_mesh();
  }

  void solve(SolveReport &report) override
  {
    // After refine_mesh() Newton starts from the transferred solution (final floor only).
    report.statistics = solver->solve(warm_start);
    if (!closure)
      return;
    const auto &nonlinear = parameters.nonlinear;
    for (unsigned int k = 0; k < nonlinear.pressure_iterations; ++k)
    {
      const double old_bottom = lithostatic->bottom();
      lithostatic->set_volume_fraction(averaged_volume_fraction(
          *solver, *cell, parameters.rheology, band_viscosity(), *lithostatic));
      ++report.pressure_iterations;
      const double change = std::abs(lithostatic->bottom() - old_bottom) / old_bottom;
      pcout << "  volume-fraction iteration " << k + 1 << ": bottom pressure "
            << lithostatic->bottom() << " Pa, relative change " << change << std::endl;
      if (change < nonlinear.pressure_tolerance)
        return;
      const SolveStatistics st = solver->solve(true);
      report.statistics.newton_iterations += st.newton_iterations;
      report.statistics.total_linear_iterations += st.total_linear_iterations;
      report.statistics.final_residual = st.final_residual;
      report.statistics.history.insert(
          report.statistics.history.end(), st.history.begin(), st.history.end());
    }
    throw ComputationError(
        "the lithostatic pressure did not become consistent with the volume-fraction "
        "closure within 'Nonlinear solver/Pressure iterations' = " +
        std::to_string(nonlinear.pressure_iterations) +
        " (criterion 'Nonlinear solver/Pressure tolerance'). Try more iterations, a "
        "looser tolerance, or 'Rheology/Volume fraction/Model = constant'.");
  }

  bool supports_adaptive_refinement() const override { return true; }
  void refine_mesh(const Vector<float>                &indicator,
                   const AdaptiveRefinementParameters &refinement) override
  {
    solver->refine_adaptively(indicator, refinement);
    warm_start = true;
  }

  const DoFHandler<2>   &velocity_dofs() const override { return solver->dof_handler(); }
  const LA::MPI::Vector &velocity() const override { return solver->solution(); }

  void add_fields(DataOut<2> &data_out, const Cell &c) override
  {
    fields = add_local_rheology_fields(data_out,
                                       c,
                                       band_viscosity(),
                                       parameters.rheology,
                                       pressure(),
                                       solver->dof_handler(),
                                       solver->solution());
  }

  void add_summary(nlohmann::json &j, const SolveReport &report) const override
  {
    add_local_model_summary(j, report, "swirl", parameters);
    if (cell->supports_volume_fraction_closure())
      j["volume_fraction_iterations"] = report.pressure_iterations;
  }

private:
  ConditionalOStream pcout;
  const Cell        *cell       = nullptr;
  bool               closure    = false;
  bool               warm_start = false;
};
} // namespace



std::unique_ptr<FlowModel>
make_swirl_model(const SolverParameters &parameters, const ParameterHandler &, const MPI_Comm comm)
{
  return std::make_unique<SwirlModel>(parameters, comm);
}
} // namespace granflow::solver
