// Flow model 'nonlocal': nonlocal granular fluidity in swirl form, unknowns (u_theta, g), the
// staggered/Newton iteration of NonlocalSolver with its continuation in A and delta_0.
#include "core/input_error.h"
#include "solver/cell/cell.h"
#include "solver/model/model_base.h"
#include "solver/nonlocal/nonlocal_run.h"
#include "solver/nonlocal/nonlocal_solver.h"
#include <deal.II/numerics/data_postprocessor.h>

#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>

namespace granflow::solver
{
using namespace dealii;

namespace
{
/** @brief Derived NGF fields for ParaView; the names are get_names(). */
class FluidityFields : public DataPostprocessor<2>
{
public:
  FluidityFields(const nonlocal::NonlocalSolver &solver,
                 const rheology::Material       &material,
                 const Cell                     &cell)
      : solver(solver)
      , material(material)
      , velocity(cell.normalised_velocity())
      , strain_rate(cell.strain_rate())
  {
  }

  std::vector<std::string> get_names() const override
  {
    return {"g", velocity.first, "gdot", "p", "mu", "mu_s", "xi", "g_loc", "eta_s", "I"};
  }

  std::vector<DataComponentInterpretation::DataComponentInterpretation>
  get_data_component_interpretation() const override
  {
    return std::vector<DataComponentInterpretation::DataComponentInterpretation>(
        get_names().size(), DataComponentInterpretation::component_is_scalar);
  }

  UpdateFlags get_needed_update_flags() const override
  {
    return update_values | update_gradients | update_quadrature_points;
  }

  void evaluate_vector_field(const DataPostprocessorInputs::Vector<2> &in,
                             std::vector<Vector<double>>              &out) const override
  {
    for (unsigned int q = 0; q < in.solution_values.size(); ++q)
    {
      const Point<2> &x = in.evaluation_points[q];
      const double    u = in.solution_values[q](0), g = in.solution_values[q](1);
      const double    gdot = strain_rate(x, u, in.solution_gradients[q][0]);
      const double    p    = solver.pressure(x);
      const auto      v    = solver.model().evaluate(gdot, g, p);
      const double    I    = rheology::dimensionless_numbers(material, gdot, v.p_eff).value.I;
      const std::vector<double> values{g,
                                       velocity.second(x, u, in.solution_gradients[q][0]),
                                       gdot,
                                       p,
                                       v.mu,
                                       v.mu_s,
                                       v.xi,
                                       v.g_loc,
                                       v.eta,
                                       I};
      for (unsigned int c = 0; c < values.size(); ++c)
        out[q](c) = values[c];
    }
  }

private:
  const nonlocal::NonlocalSolver                              &solver;
  const rheology::Material                                    &material;
  std::pair<std::string, LocalRheologyFields::VelocityMeasure> velocity;
  LocalRheologyFields::StrainRate                              strain_rate;
};



std::string nonlocal_convergence_csv(const nonlocal::NonlocalStatistics &stats)
{
  std::ostringstream out;
  out << "# units: stage, iteration [-]; amplitude [-] (nonlocal A of the stage); friction_floor "
         "[-] (delta_0); kind [-]; residual, residual_u, residual_g [-] (residual ratios); "
         "step_length, damping [-]; time_s [s] (wall time since the start of the solve)\n"
      << "stage,amplitude,friction_floor,iteration,kind,residual,residual_u,residual_g,step_length,"
         "damping,time_s\n"
      << std::setprecision(8);
  for (const auto &r : stats.history)
    out << r.stage << ',' << r.amplitude << ',' << r.friction_floor << ',' << r.iteration << ','
        << r.kind << ',' << std::max(r.residual_u, r.residual_g) << ',' << r.residual_u << ','
        << r.residual_g << ',' << r.step_length << ',' << r.damping << ',' << r.time << '\n';
  return out.str();
}



SolveStatistics as_solve_statistics(const nonlocal::NonlocalStatistics &n)
{
  SolveStatistics s;
  s.converged         = n.converged;
  s.newton_iterations = n.newton_iterations;
  s.picard_iterations = n.staggered_iterations;
  s.stages            = n.stages;
  s.final_residual    = n.final_residual;
  for (const auto &r : n.history)
    s.history.push_back({r.stage,
                         r.friction_floor,
                         r.iteration,
                         r.kind,
                         std::max(r.residual_u, r.residual_g),
                         r.step_length,
                         0,
                         r.time});
  return s;
}



class NonlocalModel : public DiscretizedFlowModel<nonlocal::NonlocalSolver>
{
public:
  NonlocalModel(const SolverParameters                   &parameters,
                const nonlocal::NonlocalSolverParameters &nonlocal,
                const MPI_Comm                            comm)
      : DiscretizedFlowModel(parameters, comm)
      , nonlocal(nonlocal)
  {
  }

  std::string name() const override { return "nonlocal"; }
  std::string description() const override
  {
    std::ostringstream s;
    s << "nonlocal fluidity (local law " << parameters.rheology.nonlocal.local_law
      << ", A = " << parameters.rheology.nonlocal.A << "), swirl mode";
    return s.str();
  }

  void setup(const Cell &c, TimerOutput &timings) override
  {
    const auto &rh = parameters.rheology;
    if (parameters.mode != SolverParameters::Mode::swirl)
      throw InputError("Parameter 'Flow model' = full is not the nonlocal fluidity model, which "
                       "is swirl-only: use 'Flow model' = nonlocal.");
    if (parameters.pressure_model != SolverParameters::PressureModel::lithostatic)
      throw InputError("Parameter 'Rheology pressure' must be lithostatic with 'Rheology/Model' "
                       "= nonlocal.");
    if (rh.volume_fraction_model != rheology::RheologyParameters::VolumeFractionModel::constant)
      throw InputError("Parameter 'Rheology/Volume fraction/Model' = closure is not available "
                       "with 'Rheology/Model' = nonlocal; use a constant volume fraction.");
    if (c.coordinates() != SwirlSolver::CoordinateSystem::axisymmetric)
      throw InputError("Parameter 'Flow model' = nonlocal is not available with 'Cell' = " +
                       c.name() + "; use 'Cell' = ring.");
    nonlocal.validate();
    // Lithostatic pressure, exact for a constant volume fraction (App. A).
    lithostatic = std::make_shared<LithostaticPressure>(
        c.lithostatic_pressure(LithostaticPressure::Representation::exact));
    const nonlocal::FluidityModel model(rh, nonlocal::fluidity_floors(rh, nonlocal));
    solver = std::make_unique<nonlocal::NonlocalSolver>(comm,
                                                        nonlocal::Geometry::axisymmetric,
                                                        parameters.mesh.velocity_degree,
                                                        model,
                                                        nonlocal,
                                                        parameters.output.quiet,
                                                        parameters.mesh.partitioner);
    solver->make_mesh(c.mesh_generator());
    solver->set_boundary_velocity(c.boundary_velocity(), c.prescribed_boundaries());
    solver->set_torque_boundaries(c.moving_boundaries(), c.static_boundaries());
    solver->set_pressure([p = lithostatic](const Point<2> &x) { return (*p)(x[1]); });
    solver->set_timer(&timings);
    solver->setup();
  }

  void solve(SolveReport &report) override
  {
    stats             = solver->solve();
    report.statistics = as_solve_statistics(stats);
    solver->extract_fields(scalar_dofs, u_theta, g);
  }

  std::string convergence_csv(const SolveReport &) const override
  {
    return nonlocal_convergence_csv(stats);
  }
  std::string failed_convergence_csv() const override
  {
    return nonlocal_convergence_csv(solver->solve_history());
  }

  const DoFHandler<2>            &velocity_dofs() const override { return scalar_dofs; }
  const LA::MPI::Vector          &velocity() const override { return u_theta; }
  const rheology::ShearViscosity &band_viscosity() override
  {
    // The band rows report I of the local law at the band centre.
    if (!local_viscosity)
      local_viscosity.emplace(parameters.rheology.create_shear_viscosity());
    return *local_viscosity;
  }

  void add_fields(DataOut<2> &data_out, const Cell &c) override
  {
    fields = std::make_unique<FluidityFields>(*solver, parameters.rheology.material, c);
    data_out.add_data_vector(solver->dof_handler(),
                             solver->solution(),
                             std::vector<std::string>{c.velocity_name(), "g_unknown"});
    data_out.add_data_vector(solver->dof_handler(), solver->solution(), *fields);
  }

  void add_summary(nlohmann::json &j, const SolveReport &) const override
  {
    const auto &rh            = parameters.rheology;
    j["mode"]                 = "swirl";
    j["model"]                = "nonlocal";
    j["local_law"]            = rh.nonlocal.local_law;
    j["nonlocal_amplitude_A"] = rh.nonlocal.A;
    j["particle_diameter_m"]  = rh.material.particle_diameter;
    j["newton_iterations"]    = stats.newton_iterations;
    j["staggered_iterations"] = stats.staggered_iterations;
    j["continuation_stages"]  = stats.stages;
    j["final_residual"]       = stats.final_residual;
    j["friction_floor"]       = nonlocal.friction_floor;
    j["fluidity_floor_per_s"] = nonlocal.fluidity_floor;
  }

  std::string linear_solver() const override { return "direct"; }
  std::string result_prefix() const override { return "nonlocal "; }
  std::string iteration_text(const SolveReport &) const override
  {
    return " (+" + std::to_string(stats.staggered_iterations) + " staggered)";
  }

private:
  nonlocal::NonlocalSolverParameters      nonlocal;
  nonlocal::NonlocalStatistics            stats;
  DoFHandler<2>                           scalar_dofs;
  LA::MPI::Vector                         u_theta, g;
  std::optional<rheology::ShearViscosity> local_viscosity;
  std::unique_ptr<FluidityFields>         fields;
};
} // namespace



std::unique_ptr<FlowModel> make_nonlocal_model(const SolverParameters                   &parameters,
                                               const nonlocal::NonlocalSolverParameters &nonlocal,
                                               const MPI_Comm                            comm)
{
  return std::make_unique<NonlocalModel>(parameters, nonlocal, comm);
}



std::unique_ptr<FlowModel> make_nonlocal_model(const SolverParameters &parameters,
                                               const ParameterHandler &prm,
                                               const MPI_Comm          comm)
{
  nonlocal::NonlocalSolverParameters nonlocal;
  nonlocal.parse_parameters(prm);
  return make_nonlocal_model(parameters, nonlocal, comm);
}
} // namespace granflow::solver
