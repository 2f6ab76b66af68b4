#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace granflow::calibration
{
/** @brief One coefficient of a fit: its default (kept when the data cannot determine it). */
struct FitParameter
{
  std::string name;
  /** @brief Start value and the value kept when the coefficient is not determined. */
  double value = 0.0;
  /** @brief Fit log(value): keeps the coefficient positive. */
  bool positive = false;
  /** @brief Whether the fit may change it (false: held at value). */
  bool free = true;
  /** @brief Physically allowed range; a fitted value outside counts as not determined. */
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
};

/** @brief A fitted (or kept) coefficient with its standard error. */
struct ParameterEstimate
{
  std::string name;
  double      value = 0.0;
  /** @brief Standard error from the covariance scaled by chi^2/(n - p); NaN if not fitted. */
  double error = std::numeric_limits<double>::quiet_NaN();
  /** @brief True if fitted from the data with a finite, small enough standard error. */
  bool determined = false;
  /** @brief Why it is not determined, or "held fixed". */
  std::string note;
};

/** @brief The result of one least-squares fit. */
struct FitReport
{
  std::string                    name;
  std::string                    model;
  std::vector<ParameterEstimate> parameters;
  std::size_t                    n_points  = 0;
  double                         r_squared = std::numeric_limits<double>::quiet_NaN();
  double                         rms       = std::numeric_limits<double>::quiet_NaN();
  bool                           converged = false;
  /** @brief "ok", or why the fit could not be done. */
  std::string status;

  /** @brief The estimate called @p name. @throws std::out_of_range. */
  const ParameterEstimate &operator[](const std::string &name) const;
};

/** @brief Controls of least_squares(). */
struct FitOptions
{
  /** @brief A coefficient whose relative standard error exceeds this is not determined. */
  double max_relative_error = 0.5;
  /** @brief At least this many degrees of freedom n - p are required. */
  std::size_t min_degrees_of_freedom = 2;
  /** @brief Iteration cap of the trust-region solver. */
  std::size_t max_iterations = 500;
};

/** @brief The model y_i(parameters) for data point i. */
using FitModel = std::function<double(std::size_t i, const std::vector<double> &parameters)>;

/**
 * @brief Nonlinear least squares (GSL gsl_multifit_nlinear, Levenberg-Marquardt trust region,
 * finite-difference Jacobian) of @p model to @p y.
 *
 * Coefficients the data cannot determine (too few points, singular or ill-conditioned normal
 * matrix, relative standard error above FitOptions::max_relative_error, value outside its
 * allowed range) are held at their default one at a time, the worst first, and the fit is
 * repeated with the others; they are reported with determined = false and a note. Standard
 * errors are sqrt(diag((J^T J)^-1) chi^2/(n - p)).
 */
FitReport least_squares(const std::string         &name,
                        const std::string         &model_description,
                        std::vector<FitParameter>  parameters,
                        const std::vector<double> &y,
                        const FitModel            &model,
                        const FitOptions          &options = {});
} // namespace granflow::calibration
