// Flow model 'full': a local rheology with all of (u_r, u_theta, u_z, p_dyn), Eqs. A.1-A.4,
// FullSolver (Taylor-Hood) with the shared continuation-Newton driver; the ring cell only.
#include "core/input_error.h"
#include "solver/cell/cell.h"
#include "solver/full_solver.h"
#include "solver/model/model_base.h"

namespace granflow::solver
{
using namespace dealii;

namespace
{
class FullModel : public LocalRheologyModel<FullSolver>
{
public:
  FullModel(const SolverParameters &parameters, const MPI_Comm comm)
      : LocalRheologyModel(parameters, comm)
  {
  }

  std::string name() const override { return "full"; }
  std::string description() const override { return "full mode"; }

  void setup(const Cell &c, TimerOutput &timings) override
  {
    const auto &rh = parameters.rheology;
    if (c.name() != "ring")
      throw InputError("Parameter 'Flow model' = full is not available with 'Cell' = " + c.name() +
                       "; use 'Flow model' = swirl.");
    if (rh.volume_fraction_model == rheology::RheologyParameters::VolumeFractionModel::closure)
      throw InputError("Parameter 'Rheology/Volume fraction/Model' = closure is available in "
                       "swirl mode only; use 'Flow model = swirl' or a constant volume fraction.");
    lithostatic = std::make_shared<LithostaticPressure>(
        c.lithostatic_pressure(LithostaticPressure::Representation::tabulated));
    // The Taylor-Hood solver pins p_dyn at the corner (R_o, H) of the cell's mesh.
    solver = std::make_unique<FullSolver>(comm,
                                          parameters.geometry,
                                          parameters.mesh,
                                          parameters.nonlinear,
                                          parameters.linear,
                                          parameters.output.quiet);
    solver->set_boundary_velocity(
        c.boundary_velocity(), c.prescribed_boundaries(), c.free_surface());
    solver->set_torque_boundaries(c.moving_boundaries(), c.static_boundaries());
    solver->set_viscosity(staged_viscosity_function(staged), rh.regularization.strain_rate_floor);
    solver->set_pressure(pressure(),
                         parameters.pressure_model == SolverParameters::PressureModel::mechanical);
    solver->set_density(rh.material.particle_density * rh.constant_volume_fraction);
    solver->set_timer(&timings);
    solver->set_mesh_generator(c.mesh_generator());
    solver->make_mesh();
  }

  void solve(SolveReport &report) override
  {
    report.statistics = solver->solve(false);
    solver->extract_swirl(swirl_dofs, swirl_field);
  }

  const DoFHandler<2>   &velocity_dofs() const override { return swirl_dofs; }
  const LA::MPI::Vector &velocity() const override { return swirl_field; }

  void add_fields(DataOut<2> &data_out, const Cell &c) override
  {
    fields = add_local_rheology_fields(
        data_out, c, band_viscosity(), parameters.rheology, pressure(), swirl_dofs, swirl_field);
    const std::vector<std::string> names{"u_r", "u_theta_full", "u_z", "p_dyn"};
    data_out.add_data_vector(solver->dof_handler(), solver->solution(), names);
  }

  void add_summary(nlohmann::json &j, const SolveReport &report) const override
  {
    add_local_model_summary(j, report, "full", parameters);
    j["volume_fraction_iterations"] = report.pressure_iterations;
  }

private:
  DoFHandler<2>   swirl_dofs; // u_theta as a scalar field
  LA::MPI::Vector swirl_field;
};
} // namespace



std::unique_ptr<FlowModel>
make_full_model(const SolverParameters &parameters, const ParameterHandler &, const MPI_Comm comm)
{
  return std::make_unique<FullModel>(parameters, comm);
}
} // namespace granflow::solver
