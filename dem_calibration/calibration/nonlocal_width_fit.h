#pragma once

#include <nlohmann/json.hpp>

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace dealii
{
class ParameterHandler;
}

namespace granflow::calibration
{
struct DemBandRow;

/**
 * @brief Options of the fit of the nonlocal amplitude A (cooperativity length
 * xi = A d / sqrt|mu - mu_s|) to the DEM band widths W(z): `subsection Nonlocal fit` of
 * `granflow calibrate`.
 *
 * The continuum model is run as a separate `granflow solve` process per trial A (calibration
 * talks to the solver only through parameter files and shear_band.csv).
 */
struct NonlocalFitParameters
{
  bool        enabled = false;
  std::string continuum_parameter_file; ///< NGF solve of the cell (numerics, local law)
  bool        cell_from_dem = true;     ///< override geometry, rate, grains, phi by the DEM run's
  bool        calibrated_local_law = false;      ///< local part = the calibrated generalized law
  std::vector<std::string> continuum_overrides;  ///< extra "Section/Name=value" for each solve
  double                   z_min = 0, z_max = 0; ///< heights of the fit; max <= min: see .cc
  double                   initial_A = 0.48, A_min = 0.05, A_max = 5.0;
  double                   tolerance              = 1e-3; ///< relative accuracy of A
  unsigned int             maximum_solves         = 40;
  double                   minimum_width_error    = 1e-5; ///< floor on sigma_W [m]
  bool                     kernel_correction      = true; ///< compare sqrt(W^2 + 2 w^2) with DEM
  unsigned int             continuum_band_heights = 60;
  std::string              executable; ///< empty: this program (/proc/self/exe)

  /** @brief Declare `subsection Nonlocal fit`. */
  static void declare_parameters(dealii::ParameterHandler &prm);
  /** @brief Read it; bad values throw granflow::InputError naming the entry. */
  void parse_parameters(dealii::ParameterHandler &prm);
};

/** @brief DEM band widths W(z) with their standard errors (the data of the A fit). */
struct WidthData
{
  std::vector<double> z, W, sigma;
};

/** @brief One evaluation of the model: a continuum solve at amplitude A. */
struct WidthEvaluation
{
  double              A    = 0;
  double              chi2 = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> W;         ///< model widths at the data heights (kernel correction included)
  std::vector<double> W_solver;  ///< the solver's own widths there (no correction)
  std::string         directory; ///< where the solve ran (empty for analytic models)
};

/** @brief Model widths at the data heights for amplitude A; throws on a failed solve. */
using WidthModel = std::function<WidthEvaluation(double A)>;

/** @brief Result of fit_cooperativity_amplitude(). */
struct NonlocalFitResult
{
  double      A       = std::numeric_limits<double>::quiet_NaN();
  double      A_error = std::numeric_limits<double>::quiet_NaN(); ///< scaled by chi^2/(n - 1)
  double      A_error_unscaled = std::numeric_limits<double>::quiet_NaN(); ///< (J^T J)^-1/2 only
  double      chi2             = std::numeric_limits<double>::quiet_NaN();
  double      reduced_chi2     = std::numeric_limits<double>::quiet_NaN();
  double      rms              = std::numeric_limits<double>::quiet_NaN(); ///< of W_model - W [m]
  std::size_t n_points = 0, n_solves = 0, brent_iterations = 0;
  bool        converged = false, at_bound = false;
  std::string status; ///< "ok", or what limited the fit
  WidthEvaluation              best;
  std::vector<WidthEvaluation> history; ///< every evaluation, in order
};

/**
 * @brief Weighted least squares for one parameter: minimize chi^2(A) = sum_i ((W_model(z_i; A) -
 * W_i)/sigma_i)^2 over ln A in [ln A_min, ln A_max].
 *
 * Downhill bracketing from the initial A (steps growing by the golden ratio, clipped at the
 * bounds), then Brent's method (GSL gsl_min_fminimizer_brent) until the bracket is narrower than
 * the relative tolerance in A. The standard error comes from the Gauss-Newton curvature,
 * J_i = d r_i/d A by central differences (step 1 % of A, two more evaluations),
 * sigma_A = sqrt(chi^2/(n - 1) / J^T J) (as least_squares(): scaled by the reduced chi^2).
 *
 * @throws granflow::ComputationError if the model fails, or too few points.
 */
NonlocalFitResult fit_cooperativity_amplitude(const WidthData             &data,
                                              const WidthModel            &model,
                                              const NonlocalFitParameters &parameters);

/** @brief The cell of the DEM run (cg_summary.json "geometry") carried into the solve. */
struct DemCell
{
  double R_i = 0, R_s = 0, R_o = 0, H = 0, rotation_frequency = 0, mean_diameter = 0,
         particle_density = 0, gravity = 0, volume_fraction = 0, kernel_width = 0;
};

/** @brief The Rheology/Nonlocal entries of the solve at the best A (from its parameters.prm). */
struct NonlocalBlock
{
  std::string local_law;
  double      mu_s = 0, mu_2 = 0, I_0 = 0, A = 0;
};

/** @brief Everything the A fit of `granflow calibrate` produced. */
struct NonlocalWidthFitOutput
{
  NonlocalFitResult fit;
  WidthData         data;
  NonlocalBlock     block;
  std::string       continuum_file; ///< the generated parameter file of the solves
  double            wall_time = 0;  ///< s, all solves
};

/**
 * @brief The A fit of `granflow calibrate`: select the DEM band rows with z in the fit range and
 * finite standard errors, write `<output>/nonlocal_fit/continuum.prm` (the user's file, the
 * DEM cell, the calibrated local law if asked), run `granflow solve` per trial A in
 * `<output>/nonlocal_fit/solve_NN/` and read its shear_band.csv, fit A.
 *
 * @param calibrated_rheology_file the calibrated block (included if calibrated_local_law)
 */
NonlocalWidthFitOutput run_nonlocal_width_fit(const NonlocalFitParameters   &parameters,
                                              const std::vector<DemBandRow> &bands,
                                              const DemCell                 &cell,
                                              double                         z_min,
                                              double                         z_max,
                                              const std::string &calibrated_rheology_file,
                                              const std::string &output_directory);

/** @brief nonlocal_width_fit.csv: z, W_DEM, sigma_W, W_NGF at the best A, residual/sigma. */
std::string nonlocal_width_fit_csv(const NonlocalWidthFitOutput &output);

/** @brief `subsection Nonlocal` for calibrated_rheology.prm (comments give the fit). */
std::string nonlocal_rheology_block(const NonlocalWidthFitOutput &output);

/** @brief The "nonlocal_fit" entry of calibration.json. */
nlohmann::json nonlocal_fit_json(const NonlocalWidthFitOutput &output,
                                 const NonlocalFitParameters  &parameters);
} // namespace granflow::calibration
