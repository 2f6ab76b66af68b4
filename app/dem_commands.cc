// `granflow dem FILE.prm [--restart DIR]`: a DEM run of the split-bottom cell (or a periodic box).
#include "app/commands.h"

#include "core/run_directory.h"
#include "dem_calibration/dem/simulation.h"

#include <deal.II/base/parameter_handler.h>

#include <iostream>

namespace granflow::app
{
void add_dem_commands(CLI::App &app)
{
  CLI::App *dem = app.add_subcommand(
      "dem",
      "DEM simulation of the split-bottom ring shear cell: pouring, relaxing, shearing. "
      "Writes summary.json, energy.csv, torque.csv, snapshots/*.h5 and checkpoint/.");
  auto options = add_parameter_options(*dem, true);
  auto restart = std::make_shared<std::string>();
  dem->add_option("--restart",
                  *restart,
                  "Continue the run whose output directory (with checkpoint/) is DIR; the same "
                  "parameter file must be given. Bitwise identical to an uninterrupted run with "
                  "the same thread count.")
      ->type_name("DIR");
  dem->callback(
      [options, restart]
      {
        dealii::ParameterHandler prm;
        if (!prepare_parameters(*options, prm, dem::DemParameters::declare_parameters))
          return;
        dem::DemParameters parameters;
        parameters.parse_parameters(prm);
        RunDirectory directory(restart->empty() ? parameters.output_directory : *restart);
        if (restart->empty())
          directory.record_parameters(options->input, prm);
        dem::DemRun run(parameters, *restart);
        std::cout << run.run(true);
      });
}
} // namespace granflow::app
