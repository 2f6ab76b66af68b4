#include "dem_calibration/calibration/least_squares.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace granflow::calibration
{
const ParameterEstimate &FitReport::operator[](const std::string &n) const
{
  for (const auto &p : parameters)
    if (p.name == n)
      return p;
  throw std::out_of_range("FitReport '" + name + "' has no coefficient '" + n + "'.");
}



namespace
{
struct Problem
{
  const std::vector<FitParameter> *parameters;
  const std::vector<std::size_t>  *free_index; // internal -> parameter index
  const std::vector<double>       *y;
  const FitModel                  *model;
  std::vector<double>              full;
};



void unpack(Problem &p, const gsl_vector *x)
{
  for (std::size_t k = 0; k < p.free_index->size(); ++k)
  {
    const std::size_t i = (*p.free_index)[k];
    const double      u = gsl_vector_get(x, k);
    p.full[i]           = (*p.parameters)[i].positive ? std::exp(u) : u;
  }
}



int residual(const gsl_vector *x, void *data, gsl_vector *f)
{
  auto &p = *static_cast<Problem *>(data);
  unpack(p, x);
  for (std::size_t i = 0; i < p.y->size(); ++i)
  {
    const double r = (*p.model)(i, p.full) - (*p.y)[i];
    gsl_vector_set(f, i, std::isfinite(r) ? r : 1e10);
  }
  return GSL_SUCCESS;
}



std::string format(double x)
{
  std::ostringstream s;
  s.precision(3);
  s << x;
  return s.str();
}
} // namespace



FitReport least_squares(const std::string         &name,
                        const std::string         &model_description,
                        std::vector<FitParameter>  parameters,
                        const std::vector<double> &y,
                        const FitModel            &model,
                        const FitOptions          &options)
{
  FitReport report;
  report.name     = name;
  report.model    = model_description;
  report.n_points = y.size();
  std::vector<std::string> notes(parameters.size());
  for (std::size_t i = 0; i < parameters.size(); ++i)
    if (!parameters[i].free)
      notes[i] = "held fixed";

  gsl_error_handler_t *old_handler = gsl_set_error_handler_off();
  std::vector<double>  values(parameters.size()), errors(parameters.size(), NAN);
  for (std::size_t i = 0; i < parameters.size(); ++i)
    values[i] = parameters[i].value;

  while (true)
  {
    std::vector<std::size_t> free_index;
    for (std::size_t i = 0; i < parameters.size(); ++i)
      if (parameters[i].free)
        free_index.push_back(i);
    const std::size_t n = y.size(), p = free_index.size();
    if (p == 0)
    {
      report.status = n == 0 ? "no data points" : "no coefficient could be determined";
      break;
    }
    if (n < p + options.min_degrees_of_freedom)
    {
      // Too few points for this many coefficients: hold the last free one and retry.
      const std::size_t i = free_index.back();
      parameters[i].free  = false;
      notes[i]            = "not determined: " + std::to_string(n) + " data points are too few";
      continue;
    }

    Problem prob{&parameters, &free_index, &y, &model, std::vector<double>(values)};
    for (std::size_t i = 0; i < parameters.size(); ++i)
      prob.full[i] = parameters[i].value;
    // f, df (none: finite differences), fvv, n, p, params, evaluation counters
    gsl_multifit_nlinear_fdf        fdf{residual, nullptr, nullptr, n, p, &prob, 0, 0, 0};
    gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
    gsl_multifit_nlinear_workspace *w =
        gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, p);
    gsl_vector *x0 = gsl_vector_alloc(p);
    for (std::size_t k = 0; k < p; ++k)
    {
      const auto &par = parameters[free_index[k]];
      gsl_vector_set(x0, k, par.positive ? std::log(par.value) : par.value);
    }
    gsl_multifit_nlinear_init(x0, &fdf, w);
    int       info   = 0;
    const int status = gsl_multifit_nlinear_driver(
        options.max_iterations, 1e-12, 1e-12, 0.0, nullptr, nullptr, &info, w);

    gsl_matrix *covar = gsl_matrix_alloc(p, p);
    gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 1e-12, covar);
    const gsl_vector *f    = gsl_multifit_nlinear_residual(w);
    double            chi2 = 0.0;
    gsl_blas_ddot(f, f, &chi2);
    const double s2 = chi2 / static_cast<double>(n - p);
    unpack(prob, gsl_multifit_nlinear_position(w));

    // The worst coefficient (largest relative error, or singular, or out of range).
    double      worst_score = 0.0;
    std::size_t worst       = p;
    std::string worst_note;
    for (std::size_t k = 0; k < p; ++k)
    {
      const std::size_t i  = free_index[k];
      const double      v  = prob.full[i];
      const double      cu = gsl_matrix_get(covar, k, k);
      const double      se = parameters[i].positive ? v * std::sqrt(cu * s2) : std::sqrt(cu * s2);
      values[i]            = v;
      errors[i]            = se;
      double      score    = 0.0;
      std::string note;
      if (!std::isfinite(v) || !(cu > 0.0) || !std::isfinite(se))
        score = 1e300, note = "not determined: singular fit (the data do not constrain it)";
      else if (v < parameters[i].lower || v > parameters[i].upper)
        score = 1e299, note = "not determined: fitted value " + format(v) +
                              " is outside the allowed range [" + format(parameters[i].lower) +
                              ", " + format(parameters[i].upper) + "]";
      else if (std::abs(se) > options.max_relative_error * std::abs(v))
        score = std::abs(se / v), note = "not determined: relative standard error " +
                                         format(std::abs(se / v)) + " exceeds " +
                                         format(options.max_relative_error);
      if (score > worst_score)
        worst_score = score, worst = k, worst_note = note;
    }
    report.converged = status == GSL_SUCCESS;
    double ss_tot = 0.0, mean = 0.0;
    for (double v : y)
      mean += v / n;
    for (double v : y)
      ss_tot += (v - mean) * (v - mean);
    report.r_squared = ss_tot > 0.0 ? 1.0 - chi2 / ss_tot : NAN;
    report.rms       = std::sqrt(chi2 / n);
    gsl_matrix_free(covar);
    gsl_vector_free(x0);
    gsl_multifit_nlinear_free(w);

    if (worst == p)
    {
      report.status = report.converged ? "ok" : "ok (iteration limit reached)";
      break;
    }
    const std::size_t i = free_index[worst];
    parameters[i].free  = false;
    notes[i]            = worst_note;
    values[i]           = parameters[i].value;
    errors[i]           = NAN;
    for (std::size_t k = 0; k < parameters.size(); ++k)
      if (parameters[k].free)
        values[k] = parameters[k].value; // restart the others from their defaults
  }
  gsl_set_error_handler(old_handler);

  for (std::size_t i = 0; i < parameters.size(); ++i)
  {
    ParameterEstimate e;
    e.name       = parameters[i].name;
    e.determined = parameters[i].free && report.status.rfind("ok", 0) == 0;
    e.value      = e.determined ? values[i] : parameters[i].value;
    e.error      = e.determined ? errors[i] : NAN;
    e.note       = notes[i];
    report.parameters.push_back(e);
  }
  return report;
}
} // namespace granflow::calibration
