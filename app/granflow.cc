// granflow: one executable, one subcommand per task (DESIGN section 5).
#include "app/commands.h"

#include "core/build_info.h"
#include "core/input_error.h"

#ifdef GRANFLOW_WITH_SOLVER
#include "solver/backend.h"
#endif

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>

#include <CLI/CLI.hpp>

#include <iostream>
#include <string>

namespace
{
// Exit codes users can script against.
constexpr int exit_input_error       = 2; // bad parameter file, value or option
constexpr int exit_computation_error = 3; // e.g. nonlinear solver did not converge
constexpr int exit_internal_error    = 1;

// The message and exit code of an error that ended @p command: its kind decides both.
int report_error(const std::string &command, const std::exception &e)
{
  const bool  input       = dynamic_cast<const granflow::InputError *>(&e) != nullptr;
  const bool  computation = !input && dynamic_cast<const granflow::ComputationError *>(&e);
  const bool  internal    = dynamic_cast<const dealii::ExceptionBase *>(&e) != nullptr;
  const char *kind        = input         ? ": input error: "
                            : computation ? ": failed: "
                            : internal    ? ": internal error:\n"
                                          : ": error: ";
  std::cerr << "granflow " << command << kind << e.what() << "\n";
  return input ? exit_input_error : computation ? exit_computation_error : exit_internal_error;
}
} // namespace



int main(int argc, char **argv)
{
  // MPI for the distributed solver; one TBB thread per rank (DEM uses its own threads).
  dealii::Utilities::MPI::MPI_InitFinalize mpi_initialization(argc, argv, 1);
  // deal.II's Assert banner is for developers; users get granflow's messages.
  dealii::deal_II_exceptions::disable_abort_on_exception();

  CLI::App app{"granflow: continuum and DEM prediction of dry and wet granular flow in "
               "split-bottom shear cells (generalized local rheology).",
               "granflow"};
  app.require_subcommand(1);
  std::string version = granflow::version_string();
#ifdef GRANFLOW_WITH_SOLVER
  // "granflow 0.1.0 (git 0123456789ab, Trilinos)": the solver's linear-algebra backend.
  version.insert(version.size() - 1, std::string(", ") + granflow::solver::linear_algebra_name());
#endif
  app.set_version_flag("--version", version, "Print version, git hash and linear-algebra backend");
  app.footer("Run 'granflow <command> --help' for the options of one command, and "
             "'granflow <command> --print-parameters' for all its parameters.\n"
             "Exit codes: 0 success, 2 bad input, 3 computation failed (e.g. not converged), "
             "1 internal error.");

  granflow::app::add_rheology_command(app);
  granflow::app::add_compare_command(app);
#ifdef GRANFLOW_WITH_SOLVER
  granflow::app::add_solver_commands(app);
  granflow::app::add_sweep_command(app);
#ifdef GRANFLOW_WITH_MIGRATION
  granflow::app::add_migrate_command(app);
#endif
#endif
#ifdef GRANFLOW_WITH_DEM
  granflow::app::add_dem_commands(app);
#endif
#ifdef GRANFLOW_WITH_CALIBRATION
  granflow::app::add_calibration_commands(app);
#endif
#ifdef GRANFLOW_WITH_PTV
  granflow::app::add_ptv_commands(app);
#endif
#ifdef GRANFLOW_WITH_STUDY
  granflow::app::add_study_command(app);
#endif

  const std::string command_name = argc > 1 ? argv[1] : "";
  try
  {
    app.parse(argc, argv);
  }
  catch (const CLI::Success &e) // --help, --help-all, --version
  {
    return app.exit(e);
  }
  catch (const CLI::ParseError &e)
  {
    std::cerr << "granflow: error: " << e.what() << "\n"
              << "Run 'granflow --help' for usage.\n";
    return exit_input_error;
  }
  catch (const std::exception &e)
  {
    return report_error(command_name, e);
  }
  return 0;
}
