// The one run driver of `granflow solve` and `granflow refine`: any Cell (solver/cell/) with
// any FlowModel (solver/model/).
#include "solver/run.h"

#include "core/build_info.h"
#include "core/input_error.h"
#include "core/parameter_helpers.h"
#include "core/progress.h"
#include "core/run_directory.h"
#include "solver/adaptive_refinement.h"
#include "solver/backend.h"
#include "solver/cell/cell.h"
#include "solver/distributed_mesh.h"
#include "solver/run_output.h"

#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>
#include <deal.II/numerics/data_out.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

namespace granflow::solver
{
using namespace dealii;

SolveReport solve_split_bottom(const SolverParameters &parameters,
                               const ParameterHandler &prm,
                               const ParameterInput   &input,
                               const MPI_Comm          comm)
{
  return run_solve(parameters, create_flow_model(parameters, prm, comm), prm, input, comm);
}



SolveReport run_solve(const SolverParameters    &parameters,
                      std::unique_ptr<FlowModel> model,
                      const ParameterHandler    &prm,
                      const ParameterInput      &input,
                      const MPI_Comm             comm)
{
  Timer timer;
  // Totals of assembly, linear solve and output for summary.json (never printed).
  std::ostringstream timer_sink;
  TimerOutput        timings(timer_sink, TimerOutput::never, TimerOutput::wall_times);
  const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
  ConditionalOStream pcout(std::cout, rank == 0 && !parameters.output.quiet);

  const std::unique_ptr<Cell>         cell     = make_cell(parameters);
  const AdaptiveRefinementParameters &adaptive = parameters.adaptive_refinement;
  if (adaptive.cycles > 0 && !model->supports_adaptive_refinement())
    throw InputError(
        "Parameter 'Mesh/Adaptive refinement/Cycles' = " + std::to_string(adaptive.cycles) +
        " is not available with 'Flow model' = " + model->name() +
        ": adaptive refinement is implemented for 'Flow model' = swirl. Set Cycles "
        "= 0 (graded and split refinement, or 'granflow refine' for global "
        "refinement).");
  if (adaptive.cycles > 0 && parameters.mesh.partitioner == MeshParameters::Partitioner::metis)
    throw InputError(
        "Parameter 'Mesh/Adaptive refinement/Cycles' = " + std::to_string(adaptive.cycles) +
        " needs 'Mesh/Partitioner' = p4est: a METIS (fullydistributed) mesh is not "
        "refined after partitioning. Set Partitioner = p4est or Cycles = 0.");
  model->setup(*cell, timings);

  const RunDirectory output(parameters.output.directory);
  // Everything goes to a hidden folder first and replaces the previous results only when this
  // run is done (or has failed): a run killed on the way leaves the old results intact.
  const RunDirectory dir = begin_staged_results(output, comm);
  remove_old_results(dir, comm);
  if (rank == 0)
    dir.record_parameters(input, prm);

  SolveReport report;
  report.mpi_ranks = Utilities::MPI::n_mpi_processes(comm);
  // The partition (Mesh/Partitioner) for summary.json: owned active cells of every rank.
  std::vector<unsigned int> rank_cells;
  auto                      mesh_statistics = [&]()
  {
    report.n_cells = model->triangulation().n_global_active_cells();
    report.n_dofs  = model->n_dofs();
    report.h_min   = model->minimal_cell_diameter();
    const auto *distributed =
        dynamic_cast<const parallel::DistributedTriangulationBase<2> *>(&model->triangulation());
    rank_cells = distributed != nullptr
                     ? cells_per_rank(*distributed)
                     : std::vector<unsigned int>{model->triangulation().n_active_cells()};
  };
  mesh_statistics();
  pcout << "granflow solve: " << model->description() << ", " << cell->description() << ", "
        << report.n_cells << " cells, " << report.n_dofs << " DoFs, " << report.mpi_ranks
        << " MPI rank(s) (partitioner "
        << enum_name(parameters.mesh.partitioner, MeshParameters::partitioner_names()) << "), "
        << linear_algebra_name() << " linear algebra" << std::endl;

  // The fields of the present solution (velocity, the model's derived fields, the rank).
  auto write_fields = [&](const std::string &name, const bool hdf5)
  {
    DataOut<2> data_out;
    data_out.attach_triangulation(model->triangulation());
    model->add_fields(data_out, *cell);
    Vector<float> subdomain(model->triangulation().n_active_cells());
    for (auto &s : subdomain)
      s = model->triangulation().locally_owned_subdomain();
    data_out.add_data_vector(subdomain, "subdomain");
    Vector<float> level(model->triangulation().n_active_cells());
    if (adaptive.cycles > 0)
    {
      for (const auto &c : model->triangulation().active_cell_iterators())
        level(c->active_cell_index()) = c->level();
      data_out.add_data_vector(level, "level");
    }
    data_out.build_patches(model->mapping(),
                           model->velocity_dofs().get_fe().degree,
                           cell->curved() ? DataOut<2>::curved_inner_cells
                                          : DataOut<2>::no_curved_cells);
    write_field_files(data_out, dir, hdf5, comm, name);
  };

  // Solve; with 'Mesh/Adaptive refinement/Cycles' > 0 then estimate, refine and coarsen, and
  // solve again from the transferred solution, each cycle one row of refinement.csv and its
  // fields solution_cycle_K.pvtu (solution_cycles.pvd: all of them, time = cycle).
  const auto                                  pressure = model->pressure();
  std::vector<AdaptiveCycle>                  cycles;
  std::vector<std::pair<double, std::string>> pvd;
  double                                      cycle_start = 0.0;
  unsigned int                                newton_all  = 0;
  const double                                H           = cell->height();
  for (unsigned int cycle = 0;; ++cycle)
  {
    if (cycle > 0)
      pcout << "granflow solve: adaptive cycle " << cycle << " / " << adaptive.cycles << ": "
            << report.n_cells << " cells, " << report.n_dofs << " DoFs" << std::endl;
    try
    {
      model->solve(report);
    }
    catch (const ComputationError &e)
    {
      record_failed_run(output, dir, model->failed_convergence_csv(), comm);
      if (adaptive.cycles == 0)
        throw;
      throw ComputationError("adaptive refinement cycle " + std::to_string(cycle) + " of " +
                             std::to_string(adaptive.cycles) + " (" +
                             std::to_string(report.n_dofs) + " DoFs): " + e.what());
    }
    newton_all += report.statistics.newton_iterations;
    report.torques = model->torques();
    std::optional<TimerOutput::Scope> cycle_output(std::in_place, timings, "output");
    report.bands = cell->shear_bands(model->velocity_dofs(),
                                     model->mapping(),
                                     model->velocity(),
                                     pressure,
                                     model->band_viscosity());
    if (adaptive.cycles == 0)
      break;

    const std::string name = "solution_cycle_" + std::to_string(cycle);
    if (parameters.output.write_fields)
    {
      write_fields(name, false);
      pvd.emplace_back(cycle, name + ".pvtu");
      if (rank == 0)
      {
        std::ostringstream record;
        DataOutBase::write_pvd_record(record, pvd);
        dir.write("solution_cycles.pvd", record.str());
      }
    }
    AdaptiveCycle row;
    row.cycle             = cycle;
    row.n_cells           = report.n_cells;
    row.n_dofs            = report.n_dofs;
    row.newton_iterations = report.statistics.newton_iterations;
    row.h_min             = report.h_min;
    row.torque            = report.torques.rotating;
    for (const double z : {0.25 * H, 0.5 * H, 0.75 * H})
      row.bands.push_back(interpolate_band(report.bands, z));
    row.bands.push_back(report.bands.back());
    row.band_cells = count_band_cells(model->triangulation(), report.bands, comm);
    row.elapsed    = timer.wall_time();
    row.wall_time  = row.elapsed - cycle_start;
    cycles.push_back(row);
    if (rank == 0)
      dir.write("refinement.csv", adaptive_refinement_csv(cycles));
    if (cycle == adaptive.cycles)
      break;
    cycle_output.reset();

    cycle_start = timer.wall_time();
    model->refine_mesh(
        refinement_indicator(
            adaptive.indicator, *cell, model->velocity_dofs(), model->mapping(), model->velocity()),
        adaptive);
    mesh_statistics();
  }

  std::optional<TimerOutput::Scope> output_timing(std::in_place, timings, "output");
  report.bottom_pressure = pressure(0.0);
  const auto profiles =
      cell->velocity_profiles(model->velocity_dofs(), model->mapping(), model->velocity());
  if (parameters.output.write_fields)
    write_fields("solution", parameters.output.write_hdf5);
  output_timing.reset();
  report.wall_time = timer.wall_time();

  if (rank == 0)
  {
    dir.write("convergence.csv", model->convergence_csv(report));
    dir.write("shear_band.csv", shear_bands_csv(report.bands, cell->band_centre_note()));
    for (const auto &[file, text] : profiles)
      dir.write(file, text);
    nlohmann::json j;
    j["converged"]   = report.statistics.converged;
    j["n_cells"]     = report.n_cells;
    j["n_dofs"]      = report.n_dofs;
    j["h_min_m"]     = report.h_min;
    j["mpi_ranks"]   = report.mpi_ranks;
    j["partitioner"] = enum_name(parameters.mesh.partitioner, MeshParameters::partitioner_names());
    j["cells_per_rank"]       = rank_cells;
    j["mesh_file"]            = parameters.mesh.file;
    j["wall_time_s"]          = report.wall_time;
    j["bottom_pressure_Pa"]   = report.bottom_pressure;
    j["heights_without_band"] = heights_without_band(report.bands);
    cell->add_summary(j, report);
    model->add_summary(j, report);
    if (adaptive.cycles > 0)
    {
      nlohmann::json a;
      a["cycles"] = adaptive.cycles;
      a["indicator"] =
          enum_name(adaptive.indicator, AdaptiveRefinementParameters::indicator_names());
      a["strategy"] = enum_name(adaptive.strategy, AdaptiveRefinementParameters::strategy_names());
      a["refine_fraction"]              = adaptive.refine_fraction;
      a["coarsen_fraction"]             = adaptive.coarsen_fraction;
      a["maximum_level"]                = adaptive.maximum_level;
      a["newton_iterations_all_cycles"] = newton_all;
      std::vector<unsigned int> dofs;
      for (const auto &c : cycles)
        dofs.push_back(c.n_dofs);
      a["n_dofs_per_cycle"]    = dofs;
      j["adaptive_refinement"] = a;
    }
    add_linear_algebra(j, model->linear_solver());
    add_timings(j, timings);
    add_build_info(j);
    // Written last: its presence marks a complete run.
    dir.write("summary.json", j.dump(2) + "\n");
  }
  commit_staged_results(output, dir, comm);
  pcout << "granflow solve: " << (cell->name() == "ring" ? "" : cell->name() + " ")
        << model->result_prefix() << "converged in " << report.statistics.newton_iterations
        << " Newton steps" << model->iteration_text(report) << ", " << cell->result_text(report)
        << ", " << report.wall_time << " s" << std::endl;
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
