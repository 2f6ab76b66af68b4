// Continuum commands: `granflow solve` and `granflow refine` (thin: the work is in solver/).
#include "app/commands.h"

#include "solver/planar_run.h"
#include "solver/solver_parameters.h"
#include "solver/split_bottom_run.h"
#ifdef GRANFLOW_WITH_NONLOCAL
#include "solver/nonlocal/nonlocal_run.h"
#endif

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

namespace granflow::app
{
void declare_solve_parameters(dealii::ParameterHandler &prm)
{
#ifdef GRANFLOW_WITH_NONLOCAL
  // adds `subsection Nonlocal solver` for Rheology/Model = nonlocal
  solver::nonlocal::declare_nonlocal_solve_parameters(prm);
#else
  solver::SolverParameters::declare_parameters(prm);
#endif
}



void add_solver_commands(CLI::App &app)
{
  {
    CLI::App *sub = app.add_subcommand(
        "solve",
        "Continuum flow in the split-bottom cell (steady; axisymmetric ring or, with Cell = "
        "planar, the linear cell of Ch. 6; generalized rheology); writes summary.json, "
        "shear_band.csv, convergence.csv, fields.");
    auto options = add_parameter_options(*sub, true);
    sub->callback(
        [options]()
        {
          dealii::ParameterHandler prm;
          if (!prepare_parameters(*options, prm, declare_solve_parameters))
            return;
          solver::SolverParameters parameters;
          parameters.parse_parameters(prm);
          // Cell = planar: the linear split-bottom cell of Ch. 6 (solver/planar_run.h).
          if (parameters.cell == solver::SolverParameters::Cell::planar)
          {
            solver::solve_planar_split_bottom(parameters, prm, options->input, MPI_COMM_WORLD);
            return;
          }
#ifdef GRANFLOW_WITH_NONLOCAL
          if (parameters.rheology.is_nonlocal())
          {
            solver::nonlocal::solve_split_bottom_nonlocal(
                parameters, prm, options->input, MPI_COMM_WORLD);
            return;
          }
#endif
          solver::solve_split_bottom(parameters, prm, options->input, MPI_COMM_WORLD);
        });
  }
  {
    CLI::App *sub = app.add_subcommand(
        "refine",
        "Refinement study: one solve per level (level_K/) and refinement.csv with "
        "observed convergence orders.");
    auto options = add_parameter_options(*sub, true);
    auto levels  = std::make_shared<unsigned int>(3);
    sub->add_option("--levels", *levels, "Number of refinement levels (default 3)")
        ->check(CLI::Range(1u, 8u));
    sub->callback(
        [options, levels]()
        {
          dealii::ParameterHandler prm;
          if (!prepare_parameters(*options, prm, solver::SolverParameters::declare_parameters))
            return;
          solver::SolverParameters parameters;
          parameters.parse_parameters(prm);
          solver::refine_split_bottom(parameters, prm, options->input, *levels, MPI_COMM_WORLD);
        });
  }
}
} // namespace granflow::app
