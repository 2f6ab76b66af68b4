#pragma once

#include "solver/migration/liquid_front.h"
#include "solver/migration/migration_parameters.h"

#include "core/parameter_input.h"

#include <string>
#include <vector>

namespace dealii
{
class ParameterHandler;
}

namespace granflow::migration
{
/** @brief One row of liquid_front.csv. */
struct FrontRecord
{
  double   t      = 0.0; ///< [s]
  double   z      = 0.0; ///< [m]
  double   centre = 0.0; ///< band centre x (r) [m]
  double   width  = 0.0; ///< W(z) [m]
  FrontRow front;
};



/** @brief What one `granflow migrate` run produced. */
struct MigrationReport
{
  std::vector<FrontRecord> fronts;
  double       max_conservation_error = 0.0; ///< max over outputs of |total/total_0 - 1|
  double       initial_total          = 0.0; ///< total liquid at t = 0 (sum over 1D problems)
  double       final_total            = 0.0;
  double       drift_analytic_error   = -1.0; ///< max |Q - Q_Eq.6.13| / Q_0 (drift, 1d, planar)
  unsigned int n_dofs                 = 0;
  unsigned int n_cells                = 0;
  unsigned int n_steps                = 0;
  double       wall_time              = 0.0;
  std::string  directory;
};



/**
 * @brief `granflow migrate`: integrate Eq. 6.1 (or the chosen variant) and write, in the output
 * directory, liquid_front.csv, conservation.csv, fields.pvd with the fields/ vtu files,
 * drift_analytic.csv (drift-only planar 1D runs), original.prm, parameters.prm and summary.json
 * (last). Result files of an earlier run in the directory are removed first.
 *
 * @throws InputError for inconsistent input (e.g. a shear band file that cannot be read)
 * @throws ComputationError if the total liquid changes by more than the conservation tolerance
 */
MigrationReport run_migration(const MigrationParameters      &parameters,
                              const dealii::ParameterHandler &prm,
                              const ParameterInput           &input);

/** @brief liquid_front.csv text of @p rows (header and '#' unit lines). */
std::string liquid_front_csv(const std::vector<FrontRecord> &rows);
} // namespace granflow::migration
