// `granflow cg FILE.prm` and `granflow calibrate FILE.prm`: DEM snapshots -> continuum fields ->
// rheology coefficients (the work is in granflow_calibration).
#include "app/commands.h"

#include "dem_calibration/calibration/calibration_run.h"
#include "dem_calibration/calibration/cg_run.h"

#include <deal.II/base/parameter_handler.h>

namespace granflow::app
{
void add_calibration_commands(CLI::App &app)
{
  add_parameter_command<calibration::CGRunParameters>(
      app,
      "cg",
      "Coarse-grain DEM snapshots (granflow HDF5, LAMMPS/LIGGGHTS dumps or MercuryDPM output) "
      "onto an r-z grid, time-averaged; writes cg_fields.csv, cg_fields.vti, cg_summary.json.",
      {{"Input/Snapshot files", PathKind::input},
       {"Input/Particle file", PathKind::input},
       {"Input/Contact file", PathKind::input}},
      [](const auto &parameters, const ParameterOptions &options, dealii::ParameterHandler &prm)
      { calibration::run_coarse_graining(parameters, options.input, prm); });

  add_parameter_command<calibration::CalibrationParameters>(
      app,
      "calibrate",
      "Fit the generalized rheology (Eq. 2.22) and Mohr-Coulomb (Eq. 4.17) to coarse-grained "
      "DEM fields and extract the DEM shear bands; writes calibration.json, "
      "calibrated_rheology.prm, dem_shear_band.csv, calibration_data.csv (and PNG plots).",
      {{"Input/Dry runs", PathKind::input_list},
       {"Input/Wet runs", PathKind::input_list},
       {"Input/Band run", PathKind::input},
       {"Nonlocal fit/Continuum parameter file", PathKind::input}},
      [](const auto &parameters, const ParameterOptions &options, dealii::ParameterHandler &prm)
      { calibration::run_calibration(parameters, options.input, prm); });
}
} // namespace granflow::app
