#pragma once

#include "dem_calibration/calibration/least_squares.h"
#include "rheology/friction_law.h"

#include <map>
#include <string>
#include <vector>

namespace granflow::calibration
{
/** @brief A coarse-grained field table (cg_fields.csv) as named columns. */
struct CGTable
{
  std::map<std::string, std::vector<double>> columns;
  std::size_t                                rows = 0;

  /** @brief Column @p name. @throws granflow::InputError naming the missing column. */
  const std::vector<double> &operator[](const std::string &name) const;
};

/**
 * @brief Read cg_fields.csv (lines starting with '#' are comments; the first other line names
 * the columns; "nan" allowed). @throws granflow::InputError for a missing or malformed file.
 */
CGTable read_cg_table(const std::string &path);

/** @brief One critical-state data point (a grid node in the shear band). */
struct StatePoint
{
  double r = 0, z = 0;
  double I = 0, p_star = 0, pg_star = 0, Bo = 0;
  double mu = 0, p = 0, tau = 0, gdot = 0, phi = 0;
  /** @brief gdot / gdot_max(z). */
  double gdot_ratio = 0;
  /** @brief From a wet (cohesive) run. */
  bool wet = false;
  /** @brief Index of the run it came from. */
  int run = 0;
};

/** @brief Critical-state selection (Sec. 2.2.4). */
struct SelectionSettings
{
  /** @brief Cut-offs near the walls, the bottom and the surface (m): thesis 0.045, 0.105,
   * 0.004, 0.035. */
  double r_min = 0.045, r_max = 0.105, z_min = 0.004, z_max = 0.035;
  /** @brief Band centre: gdot > centre_fraction gdot_max(z). */
  double centre_fraction = 0.8;
  /** @brief Band tails (critical state): gdot > tail_fraction gdot_max(z). */
  double tail_fraction = 0.1;
  /** @brief Nodes with a smaller solid fraction are ignored (surface, empty). */
  double min_volume_fraction = 0.3;
};

/**
 * @brief The nodes of @p table inside the cut-offs, with p > 0 and gdot > tail_fraction
 * gdot_max(z) (gdot_max over the nodes of the same height inside the cut-offs); gdot_ratio
 * tells centre from tails.
 */
std::vector<StatePoint>
select_critical_state(const CGTable &table, const SelectionSettings &settings, bool wet, int run);

/** @brief Thresholds and options of the fits (Secs. 2.4-2.5, 4.3). */
struct FitSettings
{
  SelectionSettings selection;
  /** @brief f_p is fitted on band-centre data with p_g* above this (Sec. 2.4.1: 4). */
  double softness_min_pg_star = 4.0;
  /** @brief Also fit the softness exponent beta (the thesis keeps 0.5: data range too small). */
  bool fit_softness_exponent = false;
  /** @brief mu_I is fitted on band-centre data with p_g* above this. */
  double mu_I_min_pg_star = 0.0;
  /** @brief f_q is fitted on the tails with p* above this (Fig. 2.7: 0.003). */
  double creep_min_p_star = 0.0;
  /** @brief Mohr-Coulomb on band-centre data with p_g* above this (Fig. 4.5: 4.42). */
  double mohr_coulomb_min_pg_star = 4.42;
  /** @brief Refine all determined coefficients together with the full law (Eq. 2.22). */
  bool       joint_refinement = true;
  FitOptions options;
};

/** @brief A calibrated coefficient with its provenance. */
struct CoefficientResult
{
  std::string name;
  double      value = 0, error = 0, thesis = 0;
  std::size_t n_points   = 0;
  double      r_squared  = 0;
  bool        determined = false;
  std::string fit, note;
};

/** @brief Everything calibrate_rheology() found. */
struct CalibrationResult
{
  /** @brief Coefficients for the Rheology block (joint refinement where it succeeded). */
  rheology::FrictionCoefficients coefficients;
  /** @brief Per coefficient: value, error, points, R^2, determined. */
  std::vector<CoefficientResult> table;
  /** @brief The sequential fits in thesis order, then Mohr-Coulomb and the joint fit. */
  std::vector<FitReport> fits;
  /** @brief Mohr-Coulomb tau = mu p + c (Eq. 4.17). */
  FitReport mohr_coulomb;
  /** @brief Quasi-static friction of the wet fit (Eq. 2.21), if wet data exist. */
  ParameterEstimate mu_o_wet;
  /** @brief Mean solid fraction of the band-centre data. */
  double mean_volume_fraction = 0.6;
};

/** @name The individual fits (each on the points given, no further selection) */
///@{
/** @brief mu = mu_o (1 - (p* / p_o*)^beta) (Eq. 2.12). */
FitReport fit_softness(const std::vector<StatePoint>        &points,
                       const rheology::FrictionCoefficients &start,
                       bool                                  fit_beta,
                       const FitOptions                     &options);
/** @brief mu / f_p = mu_o + (mu_inf - mu_o) / (1 + I_o / I) (Eq. 2.14). */
FitReport fit_mu_I(const std::vector<StatePoint>        &points,
                   const rheology::FrictionCoefficients &c,
                   const FitOptions                     &options);
/** @brief mu / (mu_I f_p) = 1 - a' exp(-p_g* / p_go*) (Eq. 2.16). */
FitReport fit_surface(const std::vector<StatePoint>        &points,
                      const rheology::FrictionCoefficients &c,
                      const FitOptions                     &options);
/** @brief mu / (mu_I f_p f_g) = 1 - exp(-(I / I*)^alpha1) (Eq. 2.17); @p fit_alpha1 = false
 *  holds alpha1 at c.alpha1 and fits I* only. */
FitReport fit_creep(const std::vector<StatePoint>        &points,
                    const rheology::FrictionCoefficients &c,
                    const FitOptions                     &options,
                    bool                                  fit_alpha1 = true);
/** @brief mu / ((mu_I/mu_o) f_p f_g) = mu_o_wet (1 + a Bo) (Eq. 2.21). */
FitReport fit_cohesion(const std::vector<StatePoint>        &points,
                       const rheology::FrictionCoefficients &c,
                       const FitOptions                     &options);
/** @brief tau = mu p + c (Eq. 4.17). */
FitReport fit_mohr_coulomb(const std::vector<StatePoint> &points, const FitOptions &options);
/** @brief All coefficients with determined[name] = true at once, the full law (Eq. 2.22). */
FitReport fit_generalized(const std::vector<StatePoint>        &points,
                          const rheology::FrictionCoefficients &c,
                          const std::map<std::string, bool>    &free,
                          const FitOptions                     &options);
///@}

/**
 * @brief The thesis procedure: f_p on high-pressure band-centre data, mu_I on the band centre,
 * f_g on mu/(mu_I f_p) vs p_g*, f_q on the tails, f_c on the wet runs vs Bo, Mohr-Coulomb on
 * the centre above a pressure cut; then (optionally) a joint fit of the full law. Coefficients
 * not determined keep @p defaults (the thesis values).
 */
CalibrationResult calibrate_rheology(const std::vector<StatePoint>        &dry,
                                     const std::vector<StatePoint>        &wet,
                                     const FitSettings                    &settings,
                                     const rheology::FrictionCoefficients &defaults = {});
} // namespace granflow::calibration
