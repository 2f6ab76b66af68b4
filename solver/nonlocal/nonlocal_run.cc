#include "solver/nonlocal/nonlocal_run.h"

#include "core/build_info.h"
#include "core/input_error.h"
#include "core/run_directory.h"
#include "solver/run_output.h"
#include "solver/shear_band.h"
#include "solver/split_bottom_mesh.h"

#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

namespace granflow::solver::nonlocal
{
using namespace dealii;

namespace
{
/** @brief Derived NGF fields for ParaView. */
class FluidityFields : public DataPostprocessor<2>
{
public:
  FluidityFields(const NonlocalSolver &solver, const rheology::Material &material, const double f)
      : solver(solver)
      , material(material)
      , f(f)
  {
  }

  std::vector<std::string> get_names() const override
  {
    return {"g", "omega", "gdot", "p", "mu", "mu_s", "xi", "g_loc", "eta_s", "I"};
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
      const double    gdot   = 0.5 * std::hypot(in.solution_gradients[q][0][0] - u / x[0],
                                           in.solution_gradients[q][0][1]);
      const double    p      = solver.pressure(x);
      const auto      v      = solver.model().evaluate(gdot, g, p);
      const double    I      = rheology::dimensionless_numbers(material, gdot, v.p_eff).value.I;
      const double    vals[] = {
             g, u / (2.0 * M_PI * x[0] * f), gdot, p, v.mu, v.mu_s, v.xi, v.g_loc, v.eta, I};
      for (unsigned int c = 0; c < 10; ++c)
        out[q](c) = vals[c];
    }
  }

private:
  const NonlocalSolver     &solver;
  const rheology::Material &material;
  double                    f;
};



std::string convergence_csv(const NonlocalStatistics &stats)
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



void write_fields(const NonlocalSolver     &solver,
                  const rheology::Material &material,
                  const double              f,
                  const RunDirectory       &dir,
                  const bool                hdf5,
                  const MPI_Comm            comm)
{
  const FluidityFields fields(solver, material, f);
  DataOut<2>           data_out;
  data_out.attach_dof_handler(solver.dof_handler());
  data_out.add_data_vector(solver.solution(), std::vector<std::string>{"u_theta", "g_unknown"});
  data_out.add_data_vector(solver.solution(), fields);
  const unsigned int degree = solver.dof_handler().get_fe().degree;
  data_out.build_patches(solver.mapping(), degree, DataOut<2>::curved_inner_cells);
  write_field_files(data_out, dir, hdf5, comm);
}
SolveStatistics as_solve_statistics(const NonlocalStatistics &n)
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
} // namespace



FluidityFloors fluidity_floors(const rheology::RheologyParameters &rheology,
                               const NonlocalSolverParameters     &nonlocal)
{
  FluidityFloors floors;
  floors.fluidity         = nonlocal.fluidity_floor;
  floors.friction         = nonlocal.friction_floor;
  floors.strain_rate      = nonlocal.strain_rate_floor;
  floors.minimum_friction = nonlocal.minimum_friction;
  floors.pressure         = rheology.regularization.pressure_floor;
  return floors;
}



void declare_nonlocal_solve_parameters(ParameterHandler &prm)
{
  SolverParameters::declare_parameters(prm);
  NonlocalSolverParameters::declare_parameters(prm);
}



SolveReport solve_split_bottom_nonlocal(const SolverParameters &parameters,
                                        const ParameterHandler &prm,
                                        const ParameterInput   &input,
                                        const MPI_Comm          comm)
{
  NonlocalSolverParameters nonlocal;
  nonlocal.parse_parameters(prm);
  return solve_split_bottom_nonlocal(parameters, nonlocal, prm, input, comm);
}



SolveReport solve_split_bottom_nonlocal(const SolverParameters         &parameters,
                                        const NonlocalSolverParameters &nonlocal,
                                        const ParameterHandler         &prm,
                                        const ParameterInput           &input,
                                        const MPI_Comm                  comm)
{
  Timer timer;
  // Totals of assembly, linear solve and output for summary.json (never printed).
  std::ostringstream timer_sink;
  TimerOutput        timings(timer_sink, TimerOutput::never, TimerOutput::wall_times);
  const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
  ConditionalOStream pcout(std::cout, rank == 0 && !parameters.output.quiet);
  const auto        &rh = parameters.rheology;
  if (parameters.mode != SolverParameters::Mode::swirl)
    throw InputError("Parameter 'Flow model' = full is not the nonlocal fluidity model, which "
                     "is swirl-only: use 'Flow model' = nonlocal.");
  if (parameters.pressure_model != SolverParameters::PressureModel::lithostatic)
    throw InputError("Parameter 'Rheology pressure' must be lithostatic with 'Rheology/Model' = "
                     "nonlocal.");
  if (rh.volume_fraction_model != rheology::RheologyParameters::VolumeFractionModel::constant)
    throw InputError("Parameter 'Rheology/Volume fraction/Model' = closure is not available "
                     "with 'Rheology/Model' = nonlocal; use a constant volume fraction.");
  nonlocal.validate();
  const FluidityModel model(rh, fluidity_floors(rh, nonlocal));

  const RunDirectory output(parameters.output.directory);
  // Results go to a hidden folder and replace the previous ones only when this run ends: a run
  // killed on the way leaves the old results intact.
  const RunDirectory dir = begin_staged_results(output, comm);
  remove_old_results(dir, comm);
  if (rank == 0)
    dir.record_parameters(input, prm);

  const CellGeometry &geo = parameters.geometry;
  const double        f   = parameters.rotation_frequency;
  const double        H   = geo.filling_height;
  const double        R_s = geo.split_radius;
  // Lithostatic pressure, exact for a constant volume fraction (App. A).
  const LithostaticPressure pressure(
      rh.material, H, rh.constant_volume_fraction, LithostaticPressure::Representation::exact);
  const auto p_lith = [pressure](const double z) { return pressure(z); };

  NonlocalSolver solver(comm,
                        Geometry::axisymmetric,
                        parameters.mesh.velocity_degree,
                        model,
                        nonlocal,
                        parameters.output.quiet);
  make_split_bottom_mesh(solver.triangulation(), geo, parameters.mesh);
  // DESIGN 3.2: static inner wall and inner bottom, rotating outer wall and outer bottom; the
  // split vertex gets the mean of the two sides.
  solver.set_boundary_velocity(
      [=](const Point<2> &x)
      {
        const double tol = 1e-9 * geo.outer_radius;
        const double u   = 2.0 * M_PI * f * x[0];
        if (std::abs(x[0] - geo.outer_radius) < tol)
          return u;
        if (std::abs(x[1]) < tol)
          return std::abs(x[0] - R_s) < tol ? 0.5 * u : (x[0] > R_s ? u : 0.0);
        return 0.0;
      },
      {boundary_id::inner_wall,
       boundary_id::outer_wall,
       boundary_id::inner_bottom,
       boundary_id::outer_bottom});
  solver.set_torque_boundaries({boundary_id::outer_wall, boundary_id::outer_bottom},
                               {boundary_id::inner_wall, boundary_id::inner_bottom});
  solver.set_pressure([=](const Point<2> &x) { return p_lith(x[1]); });
  solver.set_timer(&timings);
  solver.setup();

  SolveReport report;
  report.mpi_ranks = Utilities::MPI::n_mpi_processes(comm);
  report.n_cells   = solver.triangulation().n_global_active_cells();
  report.n_dofs    = solver.dof_handler().n_dofs();
  report.h_min     = GridTools::minimal_cell_diameter(solver.triangulation());
  pcout << "granflow solve: nonlocal fluidity (local law " << rh.nonlocal.local_law
        << ", A = " << rh.nonlocal.A << "), swirl mode, " << report.n_cells << " cells, "
        << report.n_dofs << " DoFs, " << report.mpi_ranks << " MPI rank(s)" << std::endl;

  NonlocalStatistics stats;
  try
  {
    stats = solver.solve();
  }
  catch (const ComputationError &)
  {
    record_failed_run(output, dir, convergence_csv(solver.solve_history()), comm);
    throw;
  }
  report.statistics = as_solve_statistics(stats);
  report.torques    = solver.torques();
  std::optional<TimerOutput::Scope> output_timing(std::in_place, timings, "output");

  report.bottom_pressure = p_lith(0.0);

  DoFHandler<2>   scalar_dofs;
  LA::MPI::Vector u_theta, g;
  solver.extract_fields(scalar_dofs, u_theta, g);
  const rheology::ShearViscosity local_viscosity = rh.create_shear_viscosity();
  report.bands                                   = extract_shear_bands(scalar_dofs,
                                     solver.mapping(),
                                     u_theta,
                                     geo,
                                     f,
                                     parameters.output.band_heights,
                                     parameters.output.radial_samples,
                                     p_lith,
                                     local_viscosity);
  const std::string omega_field                  = omega_profiles_csv(scalar_dofs,
                                                     solver.mapping(),
                                                     u_theta,
                                                     geo,
                                                     field_heights(H),
                                                     parameters.output.radial_samples);
  if (parameters.output.write_fields)
    write_fields(solver, rh.material, f, dir, parameters.output.write_hdf5, comm);
  output_timing.reset();
  report.wall_time = timer.wall_time();

  const auto mid     = interpolate_band(report.bands, 0.5 * H);
  const auto surface = report.bands.back();
  if (rank == 0)
  {
    dir.write("convergence.csv", convergence_csv(stats));
    dir.write("shear_band.csv", shear_bands_csv(report.bands));
    dir.write("omega_field.csv", omega_field);
    nlohmann::json j;
    j["converged"]                        = stats.converged;
    j["mode"]                             = "swirl";
    j["model"]                            = "nonlocal";
    j["local_law"]                        = rh.nonlocal.local_law;
    j["nonlocal_amplitude_A"]             = rh.nonlocal.A;
    j["particle_diameter_m"]              = rh.material.particle_diameter;
    j["newton_iterations"]                = stats.newton_iterations;
    j["staggered_iterations"]             = stats.staggered_iterations;
    j["continuation_stages"]              = stats.stages;
    j["final_residual"]                   = stats.final_residual;
    j["n_cells"]                          = report.n_cells;
    j["n_dofs"]                           = report.n_dofs;
    j["h_min_m"]                          = report.h_min;
    j["mpi_ranks"]                        = report.mpi_ranks;
    j["wall_time_s"]                      = report.wall_time;
    j["torque_rotating_Nm"]               = report.torques.rotating;
    j["torque_static_Nm"]                 = report.torques.stationary;
    j["torque_relative_imbalance"]        = report.torques.relative_imbalance();
    j["torque_rotating_face_integral_Nm"] = report.torques.rotating_flux;
    j["torque_static_face_integral_Nm"]   = report.torques.static_flux;
    j["bottom_pressure_Pa"]               = report.bottom_pressure;
    j["friction_floor"]                   = nonlocal.friction_floor;
    j["fluidity_floor_per_s"]             = nonlocal.fluidity_floor;
    j["rotation_frequency_rps"]           = f;
    j["filling_height_m"]                 = H;
    j["inner_radius_m"]                   = geo.inner_radius;
    j["split_radius_m"]                   = geo.split_radius;
    j["outer_radius_m"]                   = geo.outer_radius;
    j["shear_band_heights"]               = report.bands.size();
    j["heights_without_band"]             = heights_without_band(report.bands);
    j["R_c_mid_height_m"]                 = mid.R_c;
    j["W_mid_height_m"]                   = mid.W;
    j["R_c_surface_m"]                    = surface.R_c;
    j["W_surface_m"]                      = surface.W;
    add_linear_algebra(j, "direct");
    add_timings(j, timings);
    add_build_info(j);
    // Written last: its presence marks a complete run.
    dir.write("summary.json", j.dump(2) + "\n");
  }
  commit_staged_results(output, dir, comm);
  pcout << "granflow solve: nonlocal converged in " << stats.newton_iterations << " Newton steps (+"
        << stats.staggered_iterations << " staggered), torque " << report.torques.rotating
        << " N m (imbalance " << report.torques.relative_imbalance()
        << "), R_c(H) = " << band_length_text(surface.R_c)
        << ", W(H) = " << band_length_text(surface.W) << ", " << report.wall_time << " s"
        << std::endl;
  if (const unsigned int n = heights_without_band(report.bands); n > 0)
    pcout << "granflow solve: no band at " << n << " of " << report.bands.size()
          << " heights (reason column of shear_band.csv)" << std::endl;
  return report;
}
} // namespace granflow::solver::nonlocal
