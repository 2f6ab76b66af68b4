#pragma once

#include "dem_calibration/calibration/rheology_fits.h"

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace granflow::calibration
{
/**
 * @brief The operating condition of a coarse-grained run (its cg_summary.json): runs with the
 * same values are replicas (DEM seeds) of one condition. NaN: not given.
 */
struct RunCondition
{
  double rotation_frequency = std::numeric_limits<double>::quiet_NaN(); ///< f [rev/s]
  double fill_height        = std::numeric_limits<double>::quiet_NaN(); ///< H [m]
  double gravity            = std::numeric_limits<double>::quiet_NaN(); ///< g [m/s^2]
  double surface_tension    = std::numeric_limits<double>::quiet_NaN(); ///< sigma [N/m]

  /** @brief Every value equal to that of @p other within 1e-9 relative (NaN equals NaN). */
  bool same_as(const RunCondition &other) const;
};

/** @brief One run of an ensemble: its condition, DEM seed (if known) and critical state. */
struct EnsembleRun
{
  std::string              name;
  RunCondition             condition;
  std::optional<long long> dem_seed;
  bool                     wet = false;
  std::vector<StatePoint>  points;
};

/** @brief One operating condition and the indices of its runs (input order). */
struct EnsembleCondition
{
  RunCondition             condition;
  std::vector<std::size_t> runs;
};

/** @brief A coefficient of the pooled fit with its seed-to-seed spread. */
struct EnsembleCoefficient
{
  std::string name;
  double      value = 0, fit_error = 0, thesis = 0; ///< pooled fit (value +- standard error)
  bool        determined = false;                   ///< by the pooled fit
  /// value of the fit on each replica set; NaN where that fit did not determine it
  std::vector<double> replica_values;
  /// sample standard deviation (n - 1) of the determined replica values; NaN for fewer than 2
  double seed_spread                 = std::numeric_limits<double>::quiet_NaN();
  double spread_over_fit_error       = std::numeric_limits<double>::quiet_NaN();
  bool   spread_exceeds_3_fit_errors = false;
};

/** @brief Replica sets, per-replica fits and the spread of every coefficient. */
struct EnsembleResult
{
  std::vector<EnsembleCondition>        conditions;
  std::vector<std::vector<std::size_t>> replicas;         ///< runs of each replica set
  std::string                           replica_grouping; ///< "dem_seed" or "run order"
  std::vector<EnsembleCoefficient>      coefficients;     ///< in the order of pooled.table
};

/** @brief Sample standard deviation (n - 1) of the finite values; NaN for fewer than 2. */
double sample_standard_deviation(const std::vector<double> &values);

/** @brief The runs grouped into operating conditions (first appearance order). */
std::vector<EnsembleCondition> group_conditions(const std::vector<EnsembleRun> &runs);

/**
 * @brief Replica sets: set k holds the k-th run of every condition that has one. Within a
 * condition the runs are ordered by DEM seed when every run carries one (so with the same seeds
 * for every condition set k is one seed), else in input order.
 */
std::vector<std::vector<std::size_t>> replica_sets(const std::vector<EnsembleRun>       &runs,
                                                   const std::vector<EnsembleCondition> &conditions,
                                                   std::string *grouping = nullptr);

/**
 * @brief Refit the pipeline of calibrate_rheology() on every replica set and compare with the
 * pooled fit @p pooled (of all runs): per coefficient the replica values, their sample standard
 * deviation (seed spread), spread / fit error and the flag spread > 3 fit errors. With a single
 * replica set (the pooled data) the spread is NaN and the flag false.
 */
EnsembleResult calibrate_ensemble(const std::vector<EnsembleRun> &runs,
                                  const CalibrationResult        &pooled,
                                  const FitSettings              &settings);

/** @brief I* of the runs at one rotation rate (Eq. 2.17 on their tails, alpha1 held). */
struct CreepRatePoint
{
  double      rotation_frequency = 0;                                        ///< f [rev/s]
  double      Omega              = 0;                                        ///< 2 pi f [rad/s]
  double      I_star             = std::numeric_limits<double>::quiet_NaN(); ///< fitted I* [-]
  double      I_star_error       = std::numeric_limits<double>::quiet_NaN(); ///< its standard error
  std::size_t points             = 0;                                        ///< tail points
  std::size_t runs               = 0;                                        ///< runs pooled
  bool        determined         = false;
  std::string note;
};

/** @brief log I* = log I*_ref + n log(Omega / Omega_ref), weighted least squares. */
struct CreepRateLawFit
{
  std::vector<CreepRatePoint> per_rate;
  double                      exponent       = std::numeric_limits<double>::quiet_NaN(); ///< n [-]
  double                      exponent_error = std::numeric_limits<double>::quiet_NaN();
  double      I_star_ref       = std::numeric_limits<double>::quiet_NaN(); ///< I* at Omega_ref
  double      I_star_ref_error = std::numeric_limits<double>::quiet_NaN();
  double      Omega_ref    = std::numeric_limits<double>::quiet_NaN(); ///< geometric mean [rad/s]
  double      reduced_chi2 = std::numeric_limits<double>::quiet_NaN(); ///< chi^2/(rates - 2)
  std::size_t rates_fitted = 0;
  double      alpha1       = std::numeric_limits<double>::quiet_NaN(); ///< held (pooled)
  bool        used         = false; ///< |n| > 2 errors: the calibrated block gets the law
  std::string reason;
};

/**
 * @brief The creep rate law (Sec. 2.4 after Eq. 2.17: I* scales with the external shear
 * rate): f_q (Eq. 2.17) fitted on the dry tails of each rotation rate separately (all runs of
 * that rate pooled, alpha1 and the other factors held at @p pooled), then log I* against
 * log(Omega / Omega_ref) by GSL weighted linear least squares (weights 1/sigma_log^2, sigma_log
 * = sigma_I* / I*; with more than two rates the covariance is scaled by max(1, chi^2/(m - 2))).
 * Omega_ref is the geometric mean of the fitted rates. used = |n| > 2 sigma_n.
 */
CreepRateLawFit fit_creep_rate_law(const std::vector<EnsembleRun>       &runs,
                                   const rheology::FrictionCoefficients &pooled,
                                   const FitSettings                    &settings);
} // namespace granflow::calibration
