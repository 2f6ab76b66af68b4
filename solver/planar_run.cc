#include "solver/planar_run.h"

#include "core/build_info.h"
#include "core/erf_profile_fit.h"
#include "core/input_error.h"
#include "core/run_directory.h"
#include "solver/planar_mesh.h"
#include "solver/run_output.h"
#include "solver/staged_viscosity.h"

#include <deal.II/base/mpi_remote_point_evaluation.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>
#include <deal.II/numerics/vector_tools_evaluate.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <optional>
#include <sstream>

namespace granflow::solver
{
using namespace dealii;

namespace
{
/** @brief Lithostatic pressure of a constant volume fraction, p = rho_p phi g (H - z) (App. A). */
std::function<double(double)> planar_pressure(const SolverParameters &parameters)
{
  const LithostaticPressure p(parameters.rheology.material,
                              parameters.planar.height,
                              parameters.rheology.constant_volume_fraction,
                              LithostaticPressure::Representation::exact);
  return [p](const double z) { return p(z); };
}



void write_planar_fields(const SwirlSolver         &solver,
                         const LocalRheologyFields &fields,
                         const RunDirectory        &dir,
                         const bool                 hdf5,
                         const MPI_Comm             comm)
{
  DataOut<2> data_out;
  data_out.attach_dof_handler(solver.dof_handler());
  data_out.add_data_vector(solver.solution(), "v_y");
  data_out.add_data_vector(solver.solution(), fields);
  Vector<float> subdomain(solver.triangulation().n_active_cells());
  for (auto &s : subdomain)
    s = solver.triangulation().locally_owned_subdomain();
  data_out.add_data_vector(subdomain, "subdomain");
  data_out.build_patches(solver.mapping(), solver.dof_handler().get_fe().degree);
  write_field_files(data_out, dir, hdf5, comm);
}
} // namespace



std::unique_ptr<SwirlSolver> make_planar_solver(const SolverParameters &parameters,
                                                const MPI_Comm          comm)
{
  const auto &rh = parameters.rheology;
  if (parameters.mode != SolverParameters::Mode::swirl)
    throw InputError("Parameter 'Flow model' = full is not available with 'Cell' = planar; use "
                     "'Flow model' = swirl (the planar cell solves v_y(x, z)).");
  if (parameters.flow_model == SolverParameters::FlowModel::nonlocal)
    throw InputError("Parameter 'Flow model' = nonlocal is not available with 'Cell' = planar; "
                     "use 'Flow model' = swirl with 'Rheology/Model' = constant, mu(I) or "
                     "generalized.");
  if (rh.volume_fraction_model == rheology::RheologyParameters::VolumeFractionModel::closure)
    throw InputError("Parameter 'Rheology/Volume fraction/Model' = closure is available for "
                     "'Cell' = ring only; use 'constant' with 'Cell' = planar.");

  const PlanarCellGeometry geo    = parameters.planar;
  const MeshParameters     mesh   = parameters.mesh;
  auto                     solver = std::make_unique<SwirlSolver>(
      comm,
      SwirlSolver::CoordinateSystem::cartesian,
      [geo, mesh](Triangulation<2> &tria) { make_planar_split_bottom_mesh(tria, geo, mesh); },
      mesh,
      parameters.nonlinear,
      parameters.linear,
      parameters.output.quiet);
  namespace id = planar_boundary_id;
  // Fig. 6.1: the two 'L' shapes (wall + bottom half) move with -v/2 and +v/2.
  solver->set_boundary_velocity([geo](const Point<2> &x) { return geo.wall_velocity_at(x); },
                                {id::left_wall, id::right_wall, id::left_bottom, id::right_bottom});
  solver->set_torque_boundaries({id::right_wall, id::right_bottom},
                                {id::left_wall, id::left_bottom});
  auto staged = std::make_shared<StagedViscosity>(rh);
  solver->set_viscosity(
      [staged](const double gdot, const double p, const Point<2> &, const double floor)
      {
        const auto v = staged->at(floor).evaluate(gdot, std::max(p, 0.0));
        return ViscosityValue{v.eta, v.deta_dgdot, v.deta_dp};
      },
      rh.regularization.strain_rate_floor);
  solver->set_pressure(planar_pressure(parameters));
  solver->make_mesh();
  return solver;
}



std::vector<ShearBandRow> extract_planar_shear_bands(const DoFHandler<2>                 &dofs,
                                                     const Mapping<2>                    &mapping,
                                                     const LA::MPI::Vector               &v_y,
                                                     const PlanarCellGeometry            &geo,
                                                     const unsigned int                   n_heights,
                                                     const unsigned int                   n_across,
                                                     const std::function<double(double)> &pressure,
                                                     const rheology::ShearViscosity      &viscosity)
{
  const double half = 0.5 * geo.width, H = geo.height;
  // A hair inside the domain so that every point has an owning cell; symmetric about x = 0.
  const double        eps = 1e-9 * geo.width;
  std::vector<double> xs(n_across), heights(n_heights);
  for (unsigned int j = 0; j < n_across; ++j)
    xs[j] = (half - eps) * (2.0 * j / (n_across - 1.0) - 1.0);
  for (unsigned int k = 0; k < n_heights; ++k)
    heights[k] = std::min(H * (k + 1.0) / n_heights, H - eps);

  std::vector<Point<2>> points;
  points.reserve(n_across * n_heights);
  for (const double z : heights)
    for (const double x : xs)
      points.emplace_back(x, z);
  Utilities::MPI::RemotePointEvaluation<2> cache;
  const auto values = VectorTools::point_values<1>(mapping, dofs, v_y, points, cache);
  const auto grads  = VectorTools::point_gradients<1>(cache, dofs, v_y);
  if (!cache.all_points_found())
    throw ComputationError(
        "planar shear-band extraction: some sample points lie outside the mesh.");

  std::vector<ShearBandRow> rows(n_heights);
  for (unsigned int k = 0; k < n_heights; ++k)
  {
    ShearBandRow &row = rows[k];
    row.z             = heights[k] < H - 2 * eps ? heights[k] : H;
    row.p             = pressure(row.z);
    std::vector<double> u(n_across), gdot(n_across);
    for (unsigned int j = 0; j < n_across; ++j)
    {
      const unsigned int m = k * n_across + j;
      u[j]                 = values[m] / geo.wall_velocity;
      gdot[j]              = 0.5 * grads[m].norm(); // Eq. 2.4, planar
      row.gdot_max         = std::max(row.gdot_max, gdot[j]);
    }
    if (!apply_band_rule(row, fit_erf_profile(xs, u), xs, u, -half, half))
      continue;

    const double s  = std::clamp((row.R_c - xs[0]) / (xs[1] - xs[0]), 0.0, n_across - 1.000001);
    const auto   j0 = static_cast<unsigned int>(s);
    const double gc = gdot[j0] + (s - j0) * (gdot[j0 + 1] - gdot[j0]);
    row.I_centre    = viscosity.evaluate(gc, std::max(row.p, 0.0)).numbers.I;
  }
  return rows;
}



SolveReport solve_planar_split_bottom(const SolverParameters &parameters,
                                      const ParameterHandler &prm,
                                      const ParameterInput   &input,
                                      const MPI_Comm          comm)
{
  Timer timer;
  // Totals of assembly, linear solve and output for summary.json (never printed).
  std::ostringstream timer_sink;
  TimerOutput        timings(timer_sink, TimerOutput::never, TimerOutput::wall_times);
  const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
  ConditionalOStream pcout(std::cout, rank == 0 && !parameters.output.quiet);
  const auto        &geo = parameters.planar;
  const auto        &rh  = parameters.rheology;

  auto solver = make_planar_solver(parameters, comm);
  solver->set_timer(&timings);

  const RunDirectory output(parameters.output.directory);
  // Results go to a hidden folder and replace the previous ones only when this run ends: a run
  // killed on the way leaves the old results intact.
  const RunDirectory dir = begin_staged_results(output, comm);
  remove_old_results(dir, comm);
  if (rank == 0)
    dir.record_parameters(input, prm);

  SolveReport report;
  report.mpi_ranks = Utilities::MPI::n_mpi_processes(comm);
  report.n_cells   = solver->triangulation().n_global_active_cells();
  report.n_dofs    = solver->dof_handler().n_dofs();
  report.h_min     = solver->minimal_cell_diameter();
  pcout << "granflow solve: planar cell, L_x = " << geo.width << " m, H = " << geo.height
        << " m, v = " << geo.wall_velocity << " m/s, " << report.n_cells << " cells, "
        << report.n_dofs << " DoFs, " << report.mpi_ranks << " MPI rank(s)" << std::endl;
  try
  {
    report.statistics = solver->solve(false);
  }
  catch (const ComputationError &)
  {
    record_failed_run(output, dir, convergence_csv(solver->solve_history()), comm);
    throw;
  }

  StagedViscosity                 staged(rh);
  const rheology::ShearViscosity &final_viscosity = staged.at(rh.regularization.strain_rate_floor);
  const auto                      pressure        = planar_pressure(parameters);
  report.torques                                  = solver->torques();
  std::optional<TimerOutput::Scope> output_timing(std::in_place, timings, "output");

  report.bottom_pressure = pressure(0.0);
  report.bands           = extract_planar_shear_bands(solver->dof_handler(),
                                            solver->mapping(),
                                            solver->solution(),
                                            geo,
                                            parameters.output.band_heights,
                                            parameters.output.radial_samples,
                                            pressure,
                                            final_viscosity);
  if (parameters.output.write_fields)
  {
    const double v = geo.wall_velocity;
    write_planar_fields(*solver,
                        LocalRheologyFields(
                            final_viscosity,
                            rh,
                            pressure,
                            "v_y_over_v",
                            [v](const Point<2> &, const double u) { return u / v; },
                            // Eq. 2.4, planar
                            [](const Point<2> &, double, const Tensor<1, 2> &grad)
                            { return 0.5 * grad.norm(); }),
                        dir,
                        parameters.output.write_hdf5,
                        comm);
  }
  output_timing.reset();
  report.wall_time = timer.wall_time();

  const double H = geo.height;
  if (rank == 0)
  {
    dir.write("convergence.csv", convergence_csv(report.statistics));
    dir.write("shear_band.csv",
              shear_bands_csv(report.bands, "band centre x_c, 0 at the split; A, B fit v_y / v"));
    const auto     mid     = interpolate_band(report.bands, 0.5 * H);
    const auto    &surface = report.bands.back();
    const auto    &st      = report.statistics;
    nlohmann::json j;
    j["converged"]                         = st.converged;
    j["cell"]                              = "planar";
    j["mode"]                              = "swirl";
    j["newton_iterations"]                 = st.newton_iterations;
    j["picard_iterations"]                 = st.picard_iterations;
    j["continuation_stages"]               = st.stages;
    j["linear_iterations_total"]           = st.total_linear_iterations;
    j["linear_iterations_per_newton_step"] = st.newton_iterations + st.picard_iterations > 0
                                                 ? static_cast<double>(st.total_linear_iterations) /
                                                       (st.newton_iterations + st.picard_iterations)
                                                 : 0.0;
    j["final_residual"]                    = st.final_residual;
    j["n_cells"]                           = report.n_cells;
    j["n_dofs"]                            = report.n_dofs;
    j["h_min_m"]                           = report.h_min;
    j["mpi_ranks"]                         = report.mpi_ranks;
    j["wall_time_s"]                       = report.wall_time;
    // Forces per unit length in y on the two 'L' shapes (reactions of the discrete residual;
    // they balance), and the face integrals of s_yn as a diagnostic.
    j["wall_force_positive_N_per_m"]               = report.torques.rotating;
    j["wall_force_negative_N_per_m"]               = report.torques.stationary;
    j["wall_force_relative_imbalance"]             = report.torques.relative_imbalance();
    j["wall_force_positive_face_integral_N_per_m"] = report.torques.rotating_flux;
    j["wall_force_negative_face_integral_N_per_m"] = report.torques.static_flux;
    j["bottom_pressure_Pa"]                        = report.bottom_pressure;
    j["strain_rate_floor_per_s"]                   = rh.regularization.strain_rate_floor;
    j["width_m"]                                   = geo.width;
    j["height_m"]                                  = H;
    j["wall_velocity_m_per_s"]                     = geo.wall_velocity;
    j["x_c_mid_height_m"]                          = mid.R_c;
    j["W_mid_height_m"]                            = mid.W;
    j["x_c_surface_m"]                             = surface.R_c;
    j["W_surface_m"]                               = surface.W;
    j["heights_without_band"]                      = heights_without_band(report.bands);
    j["shear_band_csv_R_c"]                        = "band centre x_c [m] (0 = split)";
    add_linear_algebra(j, parameters.linear.type);
    add_timings(j, timings);
    add_build_info(j);
    // Written last: its presence marks a complete run.
    dir.write("summary.json", j.dump(2) + "\n");
  }
  commit_staged_results(output, dir, comm);
  pcout << "granflow solve: planar converged in " << report.statistics.newton_iterations
        << " Newton steps, wall force " << report.torques.rotating << " N/m (imbalance "
        << report.torques.relative_imbalance()
        << "), x_c(H/2) = " << band_length_text(interpolate_band(report.bands, 0.5 * H).R_c)
        << ", W(H/2) = " << band_length_text(interpolate_band(report.bands, 0.5 * H).W)
        << ", W(H) = " << band_length_text(report.bands.back().W) << ", " << report.wall_time
        << " s" << std::endl;
  if (const unsigned int n = heights_without_band(report.bands); n > 0)
    pcout << "granflow solve: no band at " << n << " of " << report.bands.size()
          << " heights (reason column of shear_band.csv)" << std::endl;
  return report;
}
} // namespace granflow::solver
