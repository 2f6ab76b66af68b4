// `granflow migrate FILE.prm`: continuum liquid migration (thesis Ch. 6, Eq. 6.1); the work is in
// granflow_migration, this file binds the command line and makes the plot.
#include "app/commands.h"

#include "core/build_info.h"
#include "solver/migration/migration_parameters.h"
#include "solver/migration/migration_run.h"

#include <deal.II/base/parameter_handler.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace granflow::app
{
namespace
{
// The PNG of x_c(t) is optional: the CSV files are complete without Python.
void plot_front(const std::string &directory)
{
  run_plot_script("granflow migrate",
                  "plot_liquid_front.py",
                  {directory + "/liquid_front.csv", "--out", directory + "/liquid_front.png"},
                  "liquid_front.png",
                  "liquid_front.csv is complete.");
}
} // namespace



void add_migrate_command(CLI::App &app)
{
  add_parameter_command<migration::MigrationParameters>(
      app,
      "migrate",
      "Continuum liquid migration (thesis Ch. 6): dQ/dt = D_liq lap(gdot Q) (Eq. 6.1) in the "
      "planar or ring split-bottom cell, or its 1D (Eq. 6.3), drift-only (Eq. 6.8) and "
      "diffusion-only (Eq. 6.14) forms. Writes liquid_front.csv (Eq. 6.2), conservation.csv, "
      "fields.pvd, summary.json and liquid_front.png.",
      {{"Shear band/Shear band file", PathKind::input},
       {"Shear band/Flow parameter file", PathKind::input}},
      [](const auto &parameters, const ParameterOptions &options, dealii::ParameterHandler &prm)
      {
        const auto report = migration::run_migration(parameters, prm, options.input);
        std::cout << "granflow migrate: " << report.n_steps << " steps, " << report.n_dofs
                  << " unknowns, max relative change of the total liquid "
                  << report.max_conservation_error << ", " << report.wall_time << " s; results in "
                  << report.directory << "\n";
        if (parameters.plot)
          plot_front(report.directory);
      });
}
} // namespace granflow::app
