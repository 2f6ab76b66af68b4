#include "solver/split_bottom_run.h"

#include "core/build_info.h"
#include "core/input_error.h"
#include "core/progress.h"
#include "core/run_directory.h"
#include "solver/full_solver.h"
#include "solver/planar_run.h"
#include "solver/run_output.h"
#include "solver/split_bottom_mesh.h"
#include "solver/staged_viscosity.h"
#include "solver/swirl_solver.h"

#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

namespace granflow::solver
{
using namespace dealii;

namespace
{
/** @brief The full-mode unknowns for write_fields(). */
struct SystemFields
{
  const DoFHandler<2>        *dofs     = nullptr;
  const LA::MPI::BlockVector *solution = nullptr;
};



void write_fields(const DoFHandler<2>       &scalar_dofs,
                  const Mapping<2>          &mapping,
                  const LA::MPI::Vector     &u_theta,
                  const LocalRheologyFields &fields,
                  const SystemFields        &system,
                  const RunDirectory        &dir,
                  const bool                 hdf5,
                  const MPI_Comm             comm)
{
  DataOut<2> data_out;
  data_out.attach_triangulation(scalar_dofs.get_triangulation());
  data_out.add_data_vector(scalar_dofs, u_theta, "u_theta");
  data_out.add_data_vector(scalar_dofs, u_theta, fields);
  if (system.dofs != nullptr)
  {
    const std::vector<std::string> names{"u_r", "u_theta_full", "u_z", "p_dyn"};
    data_out.add_data_vector(*system.dofs, *system.solution, names);
  }
  Vector<float> subdomain(scalar_dofs.get_triangulation().n_active_cells());
  for (auto &s : subdomain)
    s = scalar_dofs.get_triangulation().locally_owned_subdomain();
  data_out.add_data_vector(subdomain, "subdomain");
  const unsigned int degree = scalar_dofs.get_fe().degree;
  data_out.build_patches(mapping, degree, DataOut<2>::curved_inner_cells);
  write_field_files(data_out, dir, hdf5, comm);
}
/** @brief Volume fraction per height, r-weighted average of the closure over the cell. */
std::vector<double> averaged_volume_fraction(const SwirlSolver                  &solver,
                                             const rheology::RheologyParameters &rheology,
                                             const rheology::ShearViscosity     &viscosity,
                                             const LithostaticPressure          &pressure,
                                             const double                        H)
{
  const unsigned int  n = pressure.n_intervals();
  std::vector<double> sum(n + 1, 0.0), weight(n + 1, 0.0);
  solver.for_each_quadrature_point(
      [&](const Point<2> &x, double, const double gdot, const double JxW)
      {
        const auto         v   = viscosity.evaluate(gdot, std::max(pressure(x[1]), 0.0));
        const double       phi = rheology.volume_fraction(v.numbers);
        const unsigned int k   = std::min(n, static_cast<unsigned int>(std::lround(x[1] / H * n)));
        sum[k] += phi * x[0] * JxW;
        weight[k] += x[0] * JxW;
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
} // namespace



SolveReport solve_split_bottom(const SolverParameters &parameters,
                               const ParameterHandler &prm,
                               const ParameterInput   &input,
                               const MPI_Comm          comm)
{
  if (parameters.cell == SolverParameters::Cell::planar)
    return solve_planar_split_bottom(parameters, prm, input, comm);
  Timer timer;
  // Totals of assembly, linear solve and output for summary.json (never printed).
  std::ostringstream timer_sink;
  TimerOutput        timings(timer_sink, TimerOutput::never, TimerOutput::wall_times);
  const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
  ConditionalOStream pcout(std::cout, rank == 0 && !parameters.output.quiet);
  const bool         full_mode = parameters.mode == SolverParameters::Mode::full;
  if (parameters.flow_model == SolverParameters::FlowModel::nonlocal)
    throw InputError("Parameter 'Flow model' = nonlocal needs the nonlocal fluidity solver "
                     "(granflow solve); this local-rheology solver takes 'swirl' or 'full'.");
  if (full_mode && parameters.rheology.volume_fraction_model ==
                       rheology::RheologyParameters::VolumeFractionModel::closure)
    throw InputError("Parameter 'Rheology/Volume fraction/Model' = closure is available in "
                     "swirl mode only; use 'Flow model = swirl' or a constant volume fraction.");

  const RunDirectory output(parameters.output.directory);
  // Everything goes to a hidden folder first and replaces the previous results only when this
  // run is done (or has failed): a run killed on the way leaves the old results intact.
  const RunDirectory dir = begin_staged_results(output, comm);
  remove_old_results(dir, comm);
  if (rank == 0)
    dir.record_parameters(input, prm);

  const CellGeometry &geo = parameters.geometry;
  const double        f   = parameters.rotation_frequency;
  const double        H   = geo.filling_height;
  const auto         &rh  = parameters.rheology;

  auto staged = std::make_shared<StagedViscosity>(rh);
  // Tabulated: the table is what the volume-fraction closure iterates (for a constant volume
  // fraction it equals rho_p g phi (H - z) up to round-off).
  auto pressure = std::make_shared<LithostaticPressure>(
      rh.material, H, rh.constant_volume_fraction, LithostaticPressure::Representation::tabulated);

  const double R_s = geo.split_radius;
  // DESIGN 3.2: static inner wall and inner bottom, rotating outer wall and outer bottom; the
  // split vertex itself gets the mean of the two sides.
  const auto swirl_bc = [=](const Point<2> &x)
  {
    const double tol = 1e-9 * geo.outer_radius;
    const double u   = 2.0 * M_PI * f * x[0];
    if (std::abs(x[0] - geo.outer_radius) < tol)
      return u;
    if (std::abs(x[1]) < tol)
      return std::abs(x[0] - R_s) < tol ? 0.5 * u : (x[0] > R_s ? u : 0.0);
    return 0.0;
  };
  const std::set<types::boundary_id> walls{boundary_id::inner_wall,
                                           boundary_id::outer_wall,
                                           boundary_id::inner_bottom,
                                           boundary_id::outer_bottom};
  const std::set<types::boundary_id> rotating{boundary_id::outer_wall, boundary_id::outer_bottom};
  const std::set<types::boundary_id> stationary{boundary_id::inner_wall, boundary_id::inner_bottom};
  const auto eta = [staged](const double gdot, const double p, const Point<2> &, const double floor)
  {
    const auto v = staged->at(floor).evaluate(gdot, std::max(p, 0.0));
    return ViscosityValue{v.eta, v.deta_dgdot, v.deta_dp};
  };
  const auto p_lith = [pressure](const double z) { return (*pressure)(z); };

  SolveReport report;
  report.mpi_ranks                                = Utilities::MPI::n_mpi_processes(comm);
  const rheology::ShearViscosity &final_viscosity = staged->at(rh.regularization.strain_rate_floor);

  std::unique_ptr<SwirlSolver> swirl;
  std::unique_ptr<FullSolver>  full;
  DoFHandler<2>                swirl_dofs; // full mode: u_theta as a scalar field
  LA::MPI::Vector              swirl_field;
  if (!full_mode)
  {
    swirl = std::make_unique<SwirlSolver>(comm,
                                          geo,
                                          parameters.mesh,
                                          parameters.nonlinear,
                                          parameters.linear,
                                          parameters.output.quiet);
    swirl->set_boundary_velocity(swirl_bc, walls);
    swirl->set_torque_boundaries(rotating, stationary);
    swirl->set_viscosity(eta, rh.regularization.strain_rate_floor);
    swirl->set_pressure(p_lith);
    swirl->set_timer(&timings);
    swirl->make_mesh();
    report.n_cells = swirl->triangulation().n_global_active_cells();
    report.n_dofs  = swirl->dof_handler().n_dofs();
    report.h_min   = swirl->minimal_cell_diameter();
  }
  else
  {
    full = std::make_unique<FullSolver>(comm,
                                        geo,
                                        parameters.mesh,
                                        parameters.nonlinear,
                                        parameters.linear,
                                        parameters.output.quiet);
    full->set_boundary_velocity(swirl_bc, walls, {boundary_id::free_surface});
    full->set_torque_boundaries(rotating, stationary);
    full->set_viscosity(eta, rh.regularization.strain_rate_floor);
    full->set_pressure(p_lith,
                       parameters.pressure_model == SolverParameters::PressureModel::mechanical);
    full->set_density(rh.material.particle_density * rh.constant_volume_fraction);
    full->set_timer(&timings);
    full->make_mesh();
    report.n_cells = full->triangulation().n_global_active_cells();
    report.n_dofs  = full->dof_handler().n_dofs();
    report.h_min   = full->minimal_cell_diameter();
  }
  pcout << "granflow solve: " << (full_mode ? "full" : "swirl") << " mode, " << report.n_cells
        << " cells, " << report.n_dofs << " DoFs, " << report.mpi_ranks << " MPI rank(s)"
        << std::endl;

  try
  {
    if (full_mode)
      report.statistics = full->solve(false);
    else
      report.statistics = swirl->solve(false);
    if (!full_mode &&
        rh.volume_fraction_model == rheology::RheologyParameters::VolumeFractionModel::closure)
    {
      bool converged = false;
      for (unsigned int k = 0; k < parameters.nonlinear.pressure_iterations; ++k)
      {
        const double old_bottom = pressure->bottom();
        pressure->set_volume_fraction(
            averaged_volume_fraction(*swirl, rh, final_viscosity, *pressure, H));
        ++report.pressure_iterations;
        const double change = std::abs(pressure->bottom() - old_bottom) / old_bottom;
        pcout << "  volume-fraction iteration " << k + 1 << ": bottom pressure "
              << pressure->bottom() << " Pa, relative change " << change << std::endl;
        if (change < parameters.nonlinear.pressure_tolerance)
        {
          converged = true;
          break;
        }
        const SolveStatistics st = swirl->solve(true);
        report.statistics.newton_iterations += st.newton_iterations;
        report.statistics.total_linear_iterations += st.total_linear_iterations;
        report.statistics.final_residual = st.final_residual;
        report.statistics.history.insert(
            report.statistics.history.end(), st.history.begin(), st.history.end());
      }
      if (!converged)
        throw ComputationError(
            "the lithostatic pressure did not become consistent with the volume-fraction "
            "closure within 'Nonlinear solver/Pressure iterations' = " +
            std::to_string(parameters.nonlinear.pressure_iterations) +
            " (criterion 'Nonlinear solver/Pressure tolerance'). Try more iterations, a "
            "looser tolerance, or 'Rheology/Volume fraction/Model = constant'.");
    }
  }
  catch (const ComputationError &)
  {
    record_failed_run(output,
                      dir,
                      convergence_csv(full_mode ? full->solve_history() : swirl->solve_history()),
                      comm);
    throw;
  }

  if (full_mode)
    full->extract_swirl(swirl_dofs, swirl_field);
  const DoFHandler<2>   &band_dofs  = full_mode ? swirl_dofs : swirl->dof_handler();
  const LA::MPI::Vector &band_field = full_mode ? swirl_field : swirl->solution();
  const Mapping<2>      &mapping    = full_mode ? full->mapping() : swirl->mapping();
  report.torques                    = full_mode ? full->torques() : swirl->torques();
  std::optional<TimerOutput::Scope> output_timing(std::in_place, timings, "output");

  report.bottom_pressure = pressure->bottom();
  report.bands           = extract_shear_bands(band_dofs,
                                     mapping,
                                     band_field,
                                     geo,
                                     f,
                                     parameters.output.band_heights,
                                     parameters.output.radial_samples,
                                     p_lith,
                                     final_viscosity);
  // omega(r) at the rotating bottom (z = 0), H/4, H/2 and the free surface, for granflow compare.
  const std::string omega_profiles = omega_profiles_csv(band_dofs,
                                                        mapping,
                                                        band_field,
                                                        geo,
                                                        {0.0, 0.25 * H, 0.5 * H, H},
                                                        parameters.output.radial_samples);
  // omega on a regular r-z grid (for band.png and quick looks without ParaView).
  const std::string omega_field = omega_profiles_csv(
      band_dofs, mapping, band_field, geo, field_heights(H), parameters.output.radial_samples);
  if (parameters.output.write_fields)
  {
    const LocalRheologyFields fields(
        final_viscosity,
        rh,
        p_lith,
        "omega",
        [f](const Point<2> &x, const double u) { return u / (2.0 * M_PI * x[0] * f); },
        [](const Point<2> &x, const double u, const Tensor<1, 2> &grad)
        { return 0.5 * std::hypot(grad[0] - u / x[0], grad[1]); });
    SystemFields system;
    if (full_mode)
      system = {&full->dof_handler(), &full->solution()};
    write_fields(
        band_dofs, mapping, band_field, fields, system, dir, parameters.output.write_hdf5, comm);
  }
  output_timing.reset();
  report.wall_time = timer.wall_time();

  if (rank == 0)
  {
    dir.write("convergence.csv", convergence_csv(report.statistics));
    dir.write("shear_band.csv", shear_bands_csv(report.bands));
    dir.write("omega_profiles.csv", omega_profiles);
    dir.write("omega_field.csv", omega_field);
    const auto     mid     = interpolate_band(report.bands, 0.5 * H);
    const auto    &surface = report.bands.back();
    const auto    &st      = report.statistics;
    nlohmann::json j;
    j["converged"]                         = st.converged;
    j["mode"]                              = full_mode ? "full" : "swirl";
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
    j["torque_rotating_Nm"]                = report.torques.rotating;
    j["torque_static_Nm"]                  = report.torques.stationary;
    j["torque_relative_imbalance"]         = report.torques.relative_imbalance();
    j["torque_rotating_face_integral_Nm"]  = report.torques.rotating_flux;
    j["torque_static_face_integral_Nm"]    = report.torques.static_flux;
    j["bottom_pressure_Pa"]                = report.bottom_pressure;
    j["volume_fraction_iterations"]        = report.pressure_iterations;
    j["strain_rate_floor_per_s"]           = rh.regularization.strain_rate_floor;
    j["rotation_frequency_rps"]            = f;
    j["inner_radius_m"]                    = geo.inner_radius;
    j["split_radius_m"]                    = geo.split_radius;
    j["outer_radius_m"]                    = geo.outer_radius;
    j["filling_height_m"]                  = H;
    j["shear_band_heights"]                = report.bands.size();
    j["heights_without_band"]              = heights_without_band(report.bands);
    j["R_c_mid_height_m"]                  = mid.R_c;
    j["W_mid_height_m"]                    = mid.W;
    j["R_c_surface_m"]                     = surface.R_c;
    j["W_surface_m"]                       = surface.W;
    add_linear_algebra(j, parameters.linear.type);
    add_timings(j, timings);
    add_build_info(j);
    // Written last: its presence marks a complete run.
    dir.write("summary.json", j.dump(2) + "\n");
  }
  commit_staged_results(output, dir, comm);
  pcout << "granflow solve: converged in " << report.statistics.newton_iterations
        << " Newton steps, torque " << report.torques.rotating << " N m (imbalance "
        << report.torques.relative_imbalance()
        << "), R_c(H/2) = " << band_length_text(interpolate_band(report.bands, 0.5 * H).R_c)
        << ", R_c(H) = " << band_length_text(report.bands.back().R_c) << ", " << report.wall_time
        << " s" << std::endl;
  if (const unsigned int n = heights_without_band(report.bands); n > 0)
    pcout << "granflow solve: no band at " << n << " of " << report.bands.size()
          << " heights (reason column of shear_band.csv)" << std::endl;
  return report;
}



std::vector<SolveReport> refine_split_bottom(const SolverParameters &parameters,
                                             const ParameterHandler &prm,
                                             const ParameterInput   &input,
                                             const unsigned int      levels,
                                             const MPI_Comm          comm)
{
  return refine_split_bottom(parameters,
                             prm,
                             input,
                             levels,
                             comm,
                             [&](const SolverParameters &level)
                             { return solve_split_bottom(level, prm, input, comm); });
}



std::vector<SolveReport> refine_split_bottom(const SolverParameters &parameters,
                                             const ParameterHandler &prm,
                                             const ParameterInput   &input,
                                             const unsigned int      levels,
                                             const MPI_Comm          comm,
                                             const LevelSolve       &solve)
{
  if (levels < 1)
    throw InputError("refine: --levels must be >= 1.");
  const RunDirectory dir(parameters.output.directory);
  if (Utilities::MPI::this_mpi_process(comm) == 0)
  {
    std::filesystem::remove(dir.file("refinement.csv"));
    dir.record_parameters(input, prm);
  }
  std::vector<SolveReport> reports;
  const bool               root = Utilities::MPI::this_mpi_process(comm) == 0;
  const Progress           progress("refine", levels, "levels");
  for (unsigned int level = 0; level < levels; ++level)
  {
    SolverParameters p = parameters;
    p.mesh.global_refinements += level;
    p.output.directory = dir.file("level_" + std::to_string(level));
    reports.push_back(solve(p));
    // One line per level (a level takes seconds to hours, so no in-place redraw). A global
    // refinement multiplies the unknowns by 4 and, observed, the time by about as much:
    // the ETA extrapolates the last level's time with the growth seen so far.
    if (root)
    {
      const double last   = reports.back().wall_time;
      double       growth = 4.0;
      if (reports.size() >= 2 && reports[reports.size() - 2].wall_time > 0.0)
        growth = std::clamp(last / reports[reports.size() - 2].wall_time, 1.0, 16.0);
      double eta = 0.0, t = last;
      for (unsigned int k = level + 1; k < levels; ++k)
        eta += (t *= growth);
      std::ostringstream line;
      line << "refine: level " << level + 1 << " / " << levels << " done (" << reports.back().n_dofs
           << " DoFs, " << format_duration(last) << ") | elapsed "
           << format_duration(progress.elapsed());
      if (level + 1 < levels)
        line << " | ETA " << format_duration(eta) << " (each level ~" << std::setprecision(2)
             << growth << "x the previous)";
      std::cerr << line.str() << std::endl;
    }
  }

  const double H     = parameters.geometry.filling_height;
  auto         order = [&](const unsigned int k, auto quantity) -> std::string
  {
    if (k < 2)
      return "";
    const double d1 = quantity(reports[k - 1]) - quantity(reports[k - 2]);
    const double d2 = quantity(reports[k]) - quantity(reports[k - 1]);
    if (d1 == 0.0 || d2 == 0.0)
      return "";
    std::ostringstream s;
    s << std::log(std::abs(d1 / d2)) / std::log(2.0);
    return s.str();
  };
  auto torque = [](const SolveReport &r) { return r.torques.rotating; };
  auto rc_mid = [H](const SolveReport &r) { return interpolate_band(r.bands, 0.5 * H).R_c; };
  auto w_mid  = [H](const SolveReport &r) { return interpolate_band(r.bands, 0.5 * H).W; };

  std::ostringstream out;
  out << "# units: level, n_cells, n_dofs, newton_iterations, linear_iterations_per_step [-]; "
         "h_min [m]; wall_time_s [s]; torque [N m] (rotating boundary, full cell); R_c_*, W_* "
         "[m] (at H/4, H/2, 3H/4 and the surface; nan: no band); *_order [-] (observed order, "
         "empty below level 2)\n"
      << "level,n_cells,n_dofs,h_min,newton_iterations,linear_iterations_per_step,wall_time_s,"
         "torque,R_c_quarter,W_quarter,R_c_half,W_half,R_c_three_quarter,W_three_quarter,"
         "R_c_surface,W_surface,torque_order,R_c_half_order,W_half_order\n"
      << std::setprecision(10);
  for (unsigned int k = 0; k < reports.size(); ++k)
  {
    const auto  &r     = reports[k];
    const auto  &s     = r.statistics;
    const double steps = s.newton_iterations + s.picard_iterations;
    out << k << ',' << r.n_cells << ',' << r.n_dofs << ',' << r.h_min << ',' << s.newton_iterations
        << ',' << (steps > 0 ? s.total_linear_iterations / steps : 0.0) << ',' << r.wall_time << ','
        << r.torques.rotating;
    for (const double z : {0.25 * H, 0.5 * H, 0.75 * H})
    {
      const auto b = interpolate_band(r.bands, z);
      out << ',' << b.R_c << ',' << b.W;
    }
    out << ',' << r.bands.back().R_c << ',' << r.bands.back().W << ',' << order(k, torque) << ','
        << order(k, rc_mid) << ',' << order(k, w_mid) << '\n';
  }
  if (Utilities::MPI::this_mpi_process(comm) == 0)
    dir.write("refinement.csv", out.str());
  return reports;
}
} // namespace granflow::solver
