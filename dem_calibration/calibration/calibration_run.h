#pragma once

#include "core/parameter_input.h"
#include "dem_calibration/calibration/ensemble.h"
#include "dem_calibration/calibration/nonlocal_width_fit.h"
#include "dem_calibration/calibration/rheology_fits.h"
#include "dem_calibration/calibration/shear_bands.h"
#include "rheology/material.h"

#include <string>
#include <vector>

namespace dealii
{
class ParameterHandler;
}

namespace granflow::calibration
{
/**
 * @brief Parameters of `granflow calibrate`: the coarse-grained runs (output directories of
 * `granflow cg`), the critical-state selection, the fit options, the band extraction and the
 * output.
 */
struct CalibrationParameters
{
  std::vector<std::string> dry_runs, wet_runs;
  std::string              band_run; ///< empty: the first dry (else wet) run
  FitSettings              fits;
  double                   band_r_min = 0, band_r_max = 0; ///< max <= min: the grid range
  double                   band_z_min = 0, band_z_max = 0; ///< W(z) fit range; max <= min: (0, H]
  std::string              output_directory = "output/calibrate";
  bool                     plot             = true;
  std::string              python           = "/usr/bin/python3";
  std::string              plot_script;
  NonlocalFitParameters    nonlocal_fit;

  /** @brief Declare sections Input, Selection, Fits, Shear band, Nonlocal fit, Output. */
  static void declare_parameters(dealii::ParameterHandler &prm);
  /** @brief Read them; cross-checks throw granflow::InputError. */
  void parse_parameters(dealii::ParameterHandler &prm);
};

/** @brief What `granflow calibrate` produced. */
struct CalibrationRunResult
{
  CalibrationResult       rheology;
  std::vector<DemBandRow> bands;
  /// heights of the band run without a band (band-fit sanity rule; their rows in
  /// dem_shear_band.csv carry the reason)
  std::size_t            heights_without_band = 0;
  FitReport              width_fit;
  rheology::Material     material;
  std::size_t            n_dry_points = 0, n_wet_points = 0;
  bool                   has_nonlocal_fit = false;
  NonlocalWidthFitOutput nonlocal_fit; ///< the A fit (if Nonlocal fit/Enabled)
  /// operating conditions, replica sets and the seed spread of every coefficient
  EnsembleResult ensemble;
  /// I* per rotation rate and the exponent of I* ~ Omega^n
  CreepRateLawFit creep_rate_law;
};

/**
 * @brief The `subsection Rheology` block with the calibrated coefficients (comments give the
 * standard errors), parseable by rheology::RheologyParameters; @p nonlocal_block (from
 * nonlocal_rheology_block()) goes inside it when not empty. With @p creep_rate_law used, I_star
 * is I*_ref and the block sets `Creep rate exponent` and `Creep reference rate`; otherwise
 * (or nullptr) the block is that of a constant I*.
 */
std::string calibrated_rheology_prm(const CalibrationResult  &result,
                                    const rheology::Material &material,
                                    const std::string        &nonlocal_block = "",
                                    const CreepRateLawFit    *creep_rate_law = nullptr);

/** @brief The per-coefficient ensemble table printed at the end of `granflow calibrate`. */
std::string ensemble_table(const EnsembleResult &ensemble);

/**
 * @brief Run the calibration: read each run's cg_fields.csv and cg_summary.json, select the
 * critical state, fit, extract the DEM bands and write calibration.json,
 * calibrated_rheology.prm, dem_shear_band.csv, calibration_data.csv (and PNG plots if Python
 * with matplotlib is available); with Nonlocal fit/Enabled also fit the NGF amplitude A to the
 * DEM widths (run_nonlocal_width_fit()) and write nonlocal_width_fit.csv.
 */
CalibrationRunResult run_calibration(const CalibrationParameters    &parameters,
                                     const ParameterInput           &input,
                                     const dealii::ParameterHandler &prm);
} // namespace granflow::calibration
