// Continuum commands: `granflow solve` and `granflow refine` (thin: the work is in solver/).
#include "app/commands.h"

#include "solver/planar_run.h"
#include "solver/solver_parameters.h"
#include "solver/split_bottom_run.h"
#ifdef GRANFLOW_WITH_NONLOCAL
#include "solver/nonlocal/nonlocal_run.h"
#endif

#include "core/build_info.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <filesystem>

namespace granflow::app
{
namespace
{
/**
 * @brief band.png of the run in @p run (scripts/plot_band.py), with the bands of the runs in
 * @p others overlaid; rank 0 only. A plot never fails the run.
 */
void plot_band(const std::string              &who,
               const std::string              &run,
               const std::vector<std::string> &others,
               const std::string              &png)
{
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) != 0)
    return;
  // A band.png of an earlier run must not survive as this run's picture.
  std::error_code ec;
  std::filesystem::remove(png, ec);
  std::vector<std::string> arguments = {"--out", png};
  for (const auto &o : others)
  {
    arguments.push_back("--compare");
    arguments.push_back(o);
  }
  arguments.push_back(run);
  run_plot_script(who, "plot_band.py", arguments, "band.png", "the result files are complete.");
}

} // namespace



const std::vector<PathEntry> &solve_input_paths()
{
  static const std::vector<PathEntry> paths{{"Mesh/File", PathKind::input}};
  return paths;
}



void declare_solve_parameters(dealii::ParameterHandler &prm)
{
#ifdef GRANFLOW_WITH_NONLOCAL
  // adds `subsection Nonlocal solver` for Flow model = nonlocal
  solver::nonlocal::declare_nonlocal_solve_parameters(prm);
#else
  solver::SolverParameters::declare_parameters(prm);
#endif
}



namespace
{
std::optional<solver::SolverParameters> read_solve_parameters(const ParameterOptions   &options,
                                                              dealii::ParameterHandler &prm)
{
  return read_command_parameters<solver::SolverParameters>(
      options, prm, solve_input_paths(), declare_solve_parameters);
}
} // namespace



void add_solver_commands(CLI::App &app)
{
  {
    const auto sub = add_parameter_command(
        app,
        "solve",
        "Continuum flow in the split-bottom cell (steady; axisymmetric ring or, with Cell = "
        "planar, the linear cell of Ch. 6; generalized rheology); writes summary.json, "
        "shear_band.csv, convergence.csv, fields.");
    sub.command->callback(
        [options = sub.options]()
        {
          dealii::ParameterHandler prm;
          const auto               read = read_solve_parameters(*options, prm);
          if (!read)
            return;
          const auto &parameters = *read;
          // Cell = planar: the linear split-bottom cell of Ch. 6 (solver/planar_run.h).
          const std::string &directory = parameters.output.directory;
          if (parameters.cell == solver::SolverParameters::Cell::planar)
            solver::solve_planar_split_bottom(parameters, prm, options->input, MPI_COMM_WORLD);
#ifdef GRANFLOW_WITH_NONLOCAL
          else if (parameters.flow_model == solver::SolverParameters::FlowModel::nonlocal)
            solver::nonlocal::solve_split_bottom_nonlocal(
                parameters, prm, options->input, MPI_COMM_WORLD);
#endif
          else
            solver::solve_split_bottom(parameters, prm, options->input, MPI_COMM_WORLD);
          if (parameters.output.plot)
            plot_band("granflow solve", directory, {}, directory + "/band.png");
        });
  }
  {
    const auto sub = add_parameter_command(
        app,
        "refine",
        "Refinement study: one solve per level (level_K/) and refinement.csv with "
        "observed convergence orders.");
    auto levels = std::make_shared<unsigned int>(3);
    sub.command->add_option("--levels", *levels, "Number of refinement levels (default 3)")
        ->check(CLI::Range(1u, 8u));
    sub.command->callback(
        [options = sub.options, levels]()
        {
          dealii::ParameterHandler prm;
          const auto               read = read_solve_parameters(*options, prm);
          if (!read)
            return;
          const auto                      &parameters = *read;
          std::vector<solver::SolveReport> reports;
#ifdef GRANFLOW_WITH_NONLOCAL
          if (parameters.flow_model == solver::SolverParameters::FlowModel::nonlocal)
          {
            solver::nonlocal::NonlocalSolverParameters nonlocal;
            nonlocal.parse_parameters(prm);
            reports = solver::refine_split_bottom(
                parameters,
                prm,
                options->input,
                *levels,
                MPI_COMM_WORLD,
                [&](const solver::SolverParameters &level)
                {
                  return solver::nonlocal::solve_split_bottom_nonlocal(
                      level, nonlocal, prm, options->input, MPI_COMM_WORLD);
                });
          }
          else
#endif
            reports = solver::refine_split_bottom(
                parameters, prm, options->input, *levels, MPI_COMM_WORLD);
          if (parameters.output.plot && !reports.empty())
          {
            // The finest level with the band of every coarser level over it.
            const auto level = [&](const std::size_t k)
            { return parameters.output.directory + "/level_" + std::to_string(k); };
            std::vector<std::string> coarser;
            for (std::size_t k = 0; k + 1 < reports.size(); ++k)
              coarser.push_back(level(k));
            plot_band("granflow refine",
                      level(reports.size() - 1),
                      coarser,
                      parameters.output.directory + "/band.png");
          }
        });
  }
}
} // namespace granflow::app
