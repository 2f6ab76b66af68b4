// `granflow dem FILE.prm [--restart DIR | --start-from DIR] [--export-lammps DIR]`: a DEM run of
// the split-bottom cell (or a periodic box).
#include "app/commands.h"

#include "core/build_info.h"
#include "core/run_directory.h"
#include "dem_calibration/dem/simulation.h"

#include <deal.II/base/parameter_handler.h>

#include <iostream>

namespace granflow::app
{
void add_dem_commands(CLI::App &app)
{
  auto      restart       = std::make_shared<std::string>();
  auto      start_from    = std::make_shared<std::string>();
  auto      export_lammps = std::make_shared<std::string>();
  CLI::App *dem           = add_parameter_command<dem::DemParameters>(
      app,
      "dem",
      "DEM simulation of the split-bottom ring shear cell: pouring, relaxing, shearing. "
                "Writes summary.json, energy.csv, torque.csv, snapshots/*.h5, checkpoint/ and "
                "energy.png, torque.png.",
      {},
      [restart, start_from, export_lammps](
          const auto &parameters, const ParameterOptions &options, dealii::ParameterHandler &prm)
      {
        RunDirectory directory(restart->empty() ? parameters.output_directory : *restart);
        if (restart->empty())
          directory.record_parameters(options.input, prm);
        dem::DemRun run(parameters, *restart, *start_from);
        if (!export_lammps->empty())
        {
          const std::string warnings = run.export_lammps(*export_lammps, true);
          if (!warnings.empty())
            std::cerr << "dem: warning: " << warnings;
          std::cout << "dem: LAMMPS deck written to " << *export_lammps
                    << "/in.granflow (data.granflow, cg_lammps.prm); run it there with "
                                 "'mpirun -np N lmp -in in.granflow'\n";
          return;
        }
        std::cout << run.run(true);
        // energy.png / torque.png: did the pour settle, is the shear steady? (never fails the run)
        run_plot_script("granflow dem",
                        "plot_dem.py",
                        {directory.path()},
                        "energy.png, torque.png",
                        "the result files are complete.");
      });
  dem->add_option("--restart",
                  *restart,
                  "Continue the run whose output directory (with checkpoint/) is DIR; the same "
                  "parameter file must be given. Bitwise identical to an uninterrupted run with "
                  "the same thread count.")
      ->type_name("DIR");
  dem->add_option("--start-from",
                  *start_from,
                  "Start a new run (in 'DEM/Output directory') from the sheared or prepared "
                  "state of the run in DIR. 'DEM/Geometry/Wedge angle' may be a whole multiple "
                  "of that run's wedge (e.g. 360 for a 60 deg run): the state is replicated, so "
                  "the wider wedge or full ring has the same particles, walls and contacts. "
                  "End time counts from that run's start of shear.")
      ->type_name("DIR");
  dem->add_option("--export-lammps",
                  *export_lammps,
                  "Write the state as a LAMMPS data file, input deck and granflow cg parameter "
                  "file into DIR instead of shearing: after the preparation (which is run, and "
                  "checkpointed, so --restart can shear the same state in granflow), or the "
                  "state of --restart/--start-from. A wedge is exported as the full ring.")
      ->type_name("DIR");
}
} // namespace granflow::app
