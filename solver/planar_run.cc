#include "solver/planar_run.h"

#include "core/build_info.h"
#include "core/erf_profile_fit.h"
#include "core/input_error.h"
#include "core/run_directory.h"
#include "solver/planar_mesh.h"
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
#include <sstream>

namespace granflow::solver
{
using namespace dealii;

namespace
{
/** @brief Lithostatic pressure of a constant volume fraction, p = rho_p phi g (H - z) (App. A). */
std::function<double(double)> planar_pressure(const SolverParameters &parameters)
{
  const auto  &m = parameters.rheology.material;
  const double rho_g =
      m.particle_density * parameters.rheology.constant_volume_fraction * m.gravity;
  const double H = parameters.planar.height;
  return [rho_g, H](const double z) { return rho_g * std::max(H - z, 0.0); };
}



/**
 * @brief Derived fields for ParaView: v_y / v, gdot, p, mu and its five factors, eta_s, I, p*,
 * p_g*, Bo, phi (DESIGN 3.3, planar).
 */
class PlanarFields : public DataPostprocessor<2>
{
public:
  PlanarFields(const rheology::ShearViscosity     &viscosity,
               const rheology::RheologyParameters &rheology,
               std::function<double(double)>       pressure,
               const double                        v)
      : viscosity(viscosity)
      , rheology(rheology)
      , pressure(std::move(pressure))
      , v(v)
  {
  }

  std::vector<std::string> get_names() const override
  {
    return {"v_y_over_v",
            "gdot",
            "p",
            "mu",
            "mu_I",
            "f_q",
            "f_p",
            "f_g",
            "f_c",
            "eta_s",
            "I",
            "p_star",
            "pg_star",
            "Bo",
            "phi"};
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

  void evaluate_scalar_field(const DataPostprocessorInputs::Scalar<2> &in,
                             std::vector<Vector<double>>              &out) const override
  {
    for (unsigned int q = 0; q < in.solution_values.size(); ++q)
    {
      const Point<2> &x      = in.evaluation_points[q];
      const double    gdot   = 0.5 * in.solution_gradients[q].norm(); // Eq. 2.4, planar
      const double    p      = std::max(pressure(x[1]), 0.0);
      const auto      r      = viscosity.evaluate(gdot, p);
      const auto     &fr     = r.friction;
      const double    vals[] = {in.solution_values[q] / v,
                                gdot,
                                p,
                                fr.mu,
                                fr.mu_I,
                                fr.f_q,
                                fr.f_p,
                                fr.f_g,
                                fr.f_c,
                                r.eta,
                                r.numbers.I,
                                r.numbers.p_star,
                                r.numbers.pg_star,
                                r.numbers.Bo,
                                rheology.volume_fraction(r.numbers)};
      for (unsigned int c = 0; c < 15; ++c)
        out[q](c) = vals[c];
    }
  }

private:
  const rheology::ShearViscosity     &viscosity;
  const rheology::RheologyParameters &rheology;
  std::function<double(double)>       pressure;
  double                              v;
};



std::string convergence_csv(const SolveStatistics &stats)
{
  std::ostringstream out;
  out << "# units: stage, iteration [-]; strain_rate_floor [1/s]; kind [-] (newtonian, picard "
         "or newton); residual [-] (residual ratio before the step); step_length [-]; "
         "linear_iterations [-]; time_s [s] (wall time since the start of the solve)\n"
      << "stage,strain_rate_floor,iteration,kind,residual,step_length,linear_iterations,time_s\n"
      << std::setprecision(8);
  for (const auto &r : stats.history)
    out << r.stage << ',' << r.strain_rate_floor << ',' << r.iteration << ',' << r.kind << ','
        << r.residual << ',' << r.step_length << ',' << r.linear_iterations << ',' << r.time
        << '\n';
  return out.str();
}



void write_planar_fields(const SwirlSolver  &solver,
                         const PlanarFields &fields,
                         const RunDirectory &dir,
                         const bool          hdf5,
                         const MPI_Comm      comm)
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

  const unsigned int rank    = Utilities::MPI::this_mpi_process(comm);
  const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
  std::ostringstream piece;
  data_out.write_vtu(piece);
  dir.write("solution." + std::to_string(rank) + ".vtu", piece.str());
  if (rank == 0)
  {
    std::vector<std::string> names;
    for (unsigned int i = 0; i < n_ranks; ++i)
      names.push_back("solution." + std::to_string(i) + ".vtu");
    std::ostringstream record;
    data_out.write_pvtu_record(record, names);
    dir.write("solution.pvtu", record.str());
  }
  if (hdf5)
  {
    DataOutBase::DataOutFilter filter(DataOutBase::DataOutFilterFlags(true, true));
    data_out.write_filtered_data(filter);
    data_out.write_hdf5_parallel(filter, dir.file("solution.h5"), comm);
    const std::vector<XDMFEntry> entries{
        data_out.create_xdmf_entry(filter, "solution.h5", 0.0, comm)};
    data_out.write_xdmf_file(entries, dir.file("solution.xdmf"), comm);
  }
}
} // namespace



std::unique_ptr<SwirlSolver> make_planar_solver(const SolverParameters &parameters,
                                                const MPI_Comm          comm)
{
  const auto &rh = parameters.rheology;
  if (parameters.mode != SolverParameters::Mode::swirl)
    throw InputError("Parameter 'Mode' = full is not available with 'Cell' = planar; use 'Mode' "
                     "= swirl (the planar cell solves v_y(x, z)).");
  if (rh.is_nonlocal())
    throw InputError("Parameter 'Rheology/Model' = nonlocal is not available with 'Cell' = "
                     "planar; use 'constant', 'mu(I)' or 'generalized'.");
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
  Timer              timer;
  const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
  ConditionalOStream pcout(std::cout, rank == 0 && !parameters.output.quiet);
  const auto        &geo = parameters.planar;
  const auto        &rh  = parameters.rheology;

  auto solver = make_planar_solver(parameters, comm);

  const RunDirectory output(parameters.output.directory);
  // Results go to a hidden folder and replace the previous ones only when this run ends: a run
  // killed on the way leaves the old results intact.
  const RunDirectory dir = begin_staged_results(output, comm);
  if (rank == 0)
  {
    for (const auto &entry : std::filesystem::directory_iterator(dir.path()))
    {
      const std::string name = entry.path().filename().string();
      if (name == "summary.json" || name == "shear_band.csv" || name == "convergence.csv" ||
          name == "failed_convergence.csv" || name == "band.png" || name.rfind("solution", 0) == 0)
        std::filesystem::remove(entry.path());
    }
    dir.record_parameters(input, prm);
  }
  MPI_Barrier(comm);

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
    if (rank == 0)
      dir.write("failed_convergence.csv", convergence_csv(solver->solve_history()));
    commit_staged_results(output, dir, comm);
    throw;
  }

  StagedViscosity                 staged(rh);
  const rheology::ShearViscosity &final_viscosity = staged.at(rh.regularization.strain_rate_floor);
  const auto                      pressure        = planar_pressure(parameters);
  report.torques                                  = solver->torques();
  report.bottom_pressure                          = pressure(0.0);
  report.bands = extract_planar_shear_bands(solver->dof_handler(),
                                            solver->mapping(),
                                            solver->solution(),
                                            geo,
                                            parameters.output.band_heights,
                                            parameters.output.radial_samples,
                                            pressure,
                                            final_viscosity);
  if (parameters.output.write_fields)
    write_planar_fields(*solver,
                        PlanarFields(final_viscosity, rh, pressure, geo.wall_velocity),
                        dir,
                        parameters.output.write_hdf5,
                        comm);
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
#ifdef GRANFLOW_LA_PETSC
    j["linear_algebra"] = "PETSc";
#else
    j["linear_algebra"] = "Trilinos";
#endif
    j["linear_solver"] = parameters.linear.type;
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
