#include "dem_calibration/calibration/ensemble.h"


#include <gsl/gsl_fit.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace granflow::calibration
{
namespace
{
bool same_value(const double a, const double b)
{
  if (std::isnan(a) || std::isnan(b))
    return std::isnan(a) && std::isnan(b);
  return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b));
}



std::vector<StatePoint> tails_of(const std::vector<StatePoint> &points, const FitSettings &s)
{
  std::vector<StatePoint> out;
  for (const auto &q : points)
    if (q.p_star > s.creep_min_p_star) // the tail selection of calibrate_rheology()
      out.push_back(q);
  return out;
}
} // namespace



bool RunCondition::same_as(const RunCondition &o) const
{
  return same_value(rotation_frequency, o.rotation_frequency) &&
         same_value(fill_height, o.fill_height) && same_value(gravity, o.gravity) &&
         same_value(surface_tension, o.surface_tension);
}



double sample_standard_deviation(const std::vector<double> &values)
{
  std::vector<double> v;
  std::copy_if(values.begin(),
               values.end(),
               std::back_inserter(v),
               [](double x) { return std::isfinite(x); });
  if (v.size() < 2)
    return std::numeric_limits<double>::quiet_NaN();
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  double       sum  = 0.0;
  for (const double x : v)
    sum += (x - mean) * (x - mean);
  return std::sqrt(sum / (v.size() - 1));
}



std::vector<EnsembleCondition> group_conditions(const std::vector<EnsembleRun> &runs)
{
  std::vector<EnsembleCondition> conditions;
  for (std::size_t k = 0; k < runs.size(); ++k)
  {
    auto it = std::find_if(conditions.begin(),
                           conditions.end(),
                           [&](const EnsembleCondition &c)
                           { return c.condition.same_as(runs[k].condition); });
    if (it == conditions.end())
      conditions.push_back({runs[k].condition, {k}});
    else
      it->runs.push_back(k);
  }
  return conditions;
}



std::vector<std::vector<std::size_t>> replica_sets(const std::vector<EnsembleRun>       &runs,
                                                   const std::vector<EnsembleCondition> &conditions,
                                                   std::string                          *grouping)
{
  const bool by_seed =
      !runs.empty() && std::all_of(runs.begin(),
                                   runs.end(),
                                   [](const EnsembleRun &r) { return r.dem_seed.has_value(); });
  if (grouping)
    *grouping = by_seed ? "dem_seed" : "run order";
  std::vector<std::vector<std::size_t>> sets;
  for (const auto &c : conditions)
  {
    std::vector<std::size_t> order = c.runs;
    if (by_seed)
      std::stable_sort(order.begin(),
                       order.end(),
                       [&](std::size_t a, std::size_t b)
                       { return *runs[a].dem_seed < *runs[b].dem_seed; });
    if (sets.size() < order.size())
      sets.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k)
      sets[k].push_back(order[k]);
  }
  return sets;
}



EnsembleResult calibrate_ensemble(const std::vector<EnsembleRun> &runs,
                                  const CalibrationResult        &pooled,
                                  const FitSettings              &settings)
{
  EnsembleResult result;
  result.conditions = group_conditions(runs);
  result.replicas   = replica_sets(runs, result.conditions, &result.replica_grouping);

  // One fit per replica set; a single set is the pooled data itself (no refit).
  std::vector<CalibrationResult> replica_fits;
  if (result.replicas.size() > 1)
    for (const auto &set : result.replicas)
    {
      std::vector<StatePoint> dry, wet;
      for (const std::size_t k : set)
        (runs[k].wet ? wet : dry)
            .insert((runs[k].wet ? wet : dry).end(), runs[k].points.begin(), runs[k].points.end());
      replica_fits.push_back(calibrate_rheology(dry, wet, settings));
    }

  for (std::size_t i = 0; i < pooled.table.size(); ++i)
  {
    const CoefficientResult &p = pooled.table[i];
    EnsembleCoefficient      e;
    e.name       = p.name;
    e.value      = p.value;
    e.fit_error  = p.determined ? p.error : std::numeric_limits<double>::quiet_NaN();
    e.thesis     = p.thesis;
    e.determined = p.determined;
    if (replica_fits.empty())
      e.replica_values = {p.determined ? p.value : std::numeric_limits<double>::quiet_NaN()};
    for (const auto &fit : replica_fits)
    {
      const CoefficientResult &r = fit.table[i];
      e.replica_values.push_back(r.determined ? r.value : std::numeric_limits<double>::quiet_NaN());
    }
    if (!replica_fits.empty())
      e.seed_spread = sample_standard_deviation(e.replica_values);
    if (std::isfinite(e.seed_spread) && std::isfinite(e.fit_error) && e.fit_error > 0.0)
    {
      e.spread_over_fit_error       = e.seed_spread / e.fit_error;
      e.spread_exceeds_3_fit_errors = e.spread_over_fit_error > 3.0;
    }
    result.coefficients.push_back(e);
  }
  return result;
}



CreepRateLawFit fit_creep_rate_law(const std::vector<EnsembleRun>       &runs,
                                   const rheology::FrictionCoefficients &pooled,
                                   const FitSettings                    &settings)
{
  CreepRateLawFit out;
  out.alpha1 = pooled.alpha1;

  // Dry runs by rotation rate (first appearance order).
  std::vector<std::pair<double, std::vector<std::size_t>>> rates;
  std::size_t                                              without_rate = 0;
  for (std::size_t k = 0; k < runs.size(); ++k)
  {
    if (runs[k].wet)
      continue;
    const double f = runs[k].condition.rotation_frequency;
    if (!(std::isfinite(f) && f > 0.0))
    {
      ++without_rate;
      continue;
    }
    auto it = std::find_if(
        rates.begin(), rates.end(), [&](const auto &r) { return same_value(r.first, f); });
    if (it == rates.end())
      rates.push_back({f, {k}});
    else
      it->second.push_back(k);
  }
  std::sort(rates.begin(), rates.end());

  for (const auto &[f, members] : rates)
  {
    CreepRatePoint point;
    point.rotation_frequency = f;
    point.Omega              = 2.0 * M_PI * f; // the ring's imposed rotation rate
    point.runs               = members.size();
    std::vector<StatePoint> dry;
    for (const std::size_t k : members)
      dry.insert(dry.end(), runs[k].points.begin(), runs[k].points.end());
    const FitReport fit = fit_creep(tails_of(dry, settings), pooled, settings.options, false);
    const auto     &p   = fit["I_star"];
    point.points        = fit.n_points;
    point.determined    = p.determined;
    if (p.determined)
      point.I_star = p.value, point.I_star_error = p.error;
    else
      point.note = fit.status.rfind("ok", 0) == 0 ? p.note : fit.status;
    out.per_rate.push_back(point);
  }

  std::vector<double> omega, y, w;
  for (const auto &p : out.per_rate)
    if (p.determined && p.I_star > 0.0 && p.I_star_error > 0.0)
    {
      omega.push_back(p.Omega);
      y.push_back(std::log(p.I_star));
      const double sigma = p.I_star_error / p.I_star; // standard error of log I*
      w.push_back(1.0 / (sigma * sigma));
    }
  out.rates_fitted = omega.size();
  if (omega.size() < 2)
  {
    std::ostringstream r;
    r << (rates.size() < 2 ? "fewer than two rotation rates among the dry runs"
                           : "I* determined at fewer than two rotation rates")
      << " (" << rates.size() << " rate" << (rates.size() == 1 ? "" : "s")
      << (without_rate > 0 ? ", " + std::to_string(without_rate) + " dry runs without a rate" : "")
      << "): the rate dependence of I* cannot be fitted; constant I* kept";
    out.reason = r.str();
    return out;
  }
  double log_mean = 0.0;
  for (const double o : omega)
    log_mean += std::log(o) / omega.size();
  out.Omega_ref = std::exp(log_mean); // geometric mean of the fitted rates
  std::vector<double> x;
  for (const double o : omega)
    x.push_back(std::log(o / out.Omega_ref));
  double c0, c1, cov00, cov01, cov11, chisq;
  gsl_fit_wlinear(
      x.data(), 1, w.data(), 1, y.data(), 1, x.size(), &c0, &c1, &cov00, &cov01, &cov11, &chisq);
  double scale = 1.0;
  if (x.size() > 2)
  {
    out.reduced_chi2 = chisq / (x.size() - 2);
    scale            = std::max(1.0, out.reduced_chi2); // scatter beyond the fit errors widens
  }
  out.exponent         = c1;
  out.exponent_error   = std::sqrt(cov11 * scale);
  out.I_star_ref       = std::exp(c0);
  out.I_star_ref_error = out.I_star_ref * std::sqrt(cov00 * scale);
  std::ostringstream r;
  r.precision(3);
  const double z = std::abs(out.exponent) / out.exponent_error;
  if (std::isfinite(z) && z > 2.0)
  {
    out.used = true;
    r << "n = " << out.exponent << " +- " << out.exponent_error << " differs from 0 by " << z
      << " standard errors: the calibrated block uses I*_eff = I*_ref (Omega/Omega_ref)^n";
  }
  else
    r << "n = " << out.exponent << " +- " << out.exponent_error << " is within 2 standard errors"
      << " of 0: no rate dependence resolved; constant I* (the pooled fit) kept";
  out.reason = r.str();
  return out;
}
} // namespace granflow::calibration
