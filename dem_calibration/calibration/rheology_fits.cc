#include "dem_calibration/calibration/rheology_fits.h"

#include "core/csv_table.h"
#include "core/input_error.h"
#include "rheology/material.h"

#include <algorithm>
#include <cmath>
#include <fstream>

namespace granflow::calibration
{
const std::vector<double> &CGTable::operator[](const std::string &name) const
{
  const auto it = columns.find(name);
  if (it == columns.end())
    throw InputError("coarse-grained field table has no column '" + name + "'.");
  return it->second;
}



CGTable read_cg_table(const std::string &path)
{
  if (!std::ifstream(path))
    throw InputError("cannot open the coarse-grained field file '" + path + "'.");
  const CsvTable file = CsvTable::read(path);
  CGTable        table;
  table.rows = file.n_rows();
  for (const auto &name : file.columns())
    table.columns[name] = file.column(name); // "nan" reads as NaN
  return table;
}



std::vector<StatePoint>
select_critical_state(const CGTable &t, const SelectionSettings &s, const bool wet, const int run)
{
  const auto &r = t["r"], &z = t["z"], &gdot = t["gdot"], &p = t["p"], &phi = t["phi"];
  const auto &mu = t["mu"], &tau = t["tau"], &I = t["I"], &ps = t["p_star"], &pgs = t["pg_star"],
             &Bo = t["Bo"];
  auto inside    = [&](std::size_t k)
  {
    return r[k] >= s.r_min && r[k] <= s.r_max && z[k] >= s.z_min && z[k] <= s.z_max &&
           phi[k] >= s.min_volume_fraction && p[k] > 0.0 && std::isfinite(gdot[k]) &&
           std::isfinite(mu[k]) && std::isfinite(I[k]);
  };
  // gdot_max(z) per height (rows of equal z).
  std::map<double, double> gmax;
  for (std::size_t k = 0; k < t.rows; ++k)
    if (inside(k))
      gmax[z[k]] = std::max(gmax[z[k]], gdot[k]);
  std::vector<StatePoint> out;
  for (std::size_t k = 0; k < t.rows; ++k)
  {
    if (!inside(k) || !(gmax[z[k]] > 0.0))
      continue;
    const double ratio = gdot[k] / gmax[z[k]];
    if (ratio <= s.tail_fraction)
      continue;
    StatePoint q;
    q.r = r[k], q.z = z[k], q.I = I[k], q.p_star = ps[k], q.pg_star = pgs[k], q.Bo = Bo[k];
    q.mu = mu[k], q.p = p[k], q.tau = tau[k], q.gdot = gdot[k], q.phi = phi[k];
    q.gdot_ratio = ratio, q.wet = wet, q.run = run;
    out.push_back(q);
  }
  return out;
}



namespace
{
double mu_I_of(double I, const rheology::FrictionCoefficients &c)
{
  return c.mu_o + (c.mu_inf - c.mu_o) / (1.0 + c.I_o / std::max(I, 1e-300)); // Eq. 2.14
}
double f_p_of(double ps, const rheology::FrictionCoefficients &c)
{
  return 1.0 - std::pow(std::max(ps, 0.0) / c.p_o_star, c.beta); // Eq. 2.12
}
double f_g_of(double pgs, const rheology::FrictionCoefficients &c)
{
  return 1.0 - c.a_prime * std::exp(-pgs / c.p_go_star); // Eq. 2.16
}



std::vector<double> collect(const std::vector<StatePoint>                   &points,
                            const std::function<double(const StatePoint &)> &f)
{
  std::vector<double> y;
  y.reserve(points.size());
  for (const auto &q : points)
    y.push_back(f(q));
  return y;
}



constexpr double inf = std::numeric_limits<double>::infinity();
} // namespace



FitReport fit_softness(const std::vector<StatePoint>        &pts,
                       const rheology::FrictionCoefficients &c,
                       const bool                            fit_beta,
                       const FitOptions                     &o)
{
  return least_squares(
      "softness f_p",
      "mu = mu_o (1 - (p*/p_o*)^beta) (Eq. 2.12), band centre, high pressure",
      {{"mu_o", c.mu_o, true, true},
       {"p_o_star", c.p_o_star, true, true},
       {"beta", c.beta, true, fit_beta}},
      collect(pts, [](const StatePoint &q) { return q.mu; }),
      [&](std::size_t i, const std::vector<double> &x)
      { return x[0] * (1.0 - std::pow(pts[i].p_star / x[1], x[2])); },
      o);
}



FitReport fit_mu_I(const std::vector<StatePoint>        &pts,
                   const rheology::FrictionCoefficients &c,
                   const FitOptions                     &o)
{
  return least_squares(
      "inertial mu_I",
      "mu / f_p = mu_o + (mu_inf - mu_o) / (1 + I_o / I) (Eq. 2.14), band centre",
      {{"mu_o", c.mu_o, true, true}, {"mu_inf", c.mu_inf, true, true}, {"I_o", c.I_o, true, true}},
      collect(pts, [&](const StatePoint &q) { return q.mu / f_p_of(q.p_star, c); }),
      [&](std::size_t i, const std::vector<double> &x)
      { return x[0] + (x[1] - x[0]) / (1.0 + x[2] / pts[i].I); },
      o);
}



FitReport fit_surface(const std::vector<StatePoint>        &pts,
                      const rheology::FrictionCoefficients &c,
                      const FitOptions                     &o)
{
  return least_squares(
      "surface f_g",
      "mu / (mu_I f_p) = 1 - a' exp(-p_g*/p_go*) (Eq. 2.16), band centre",
      {{"a_prime", c.a_prime, false, true, 0.0, 1.0}, {"p_go_star", c.p_go_star, true, true}},
      collect(pts,
              [&](const StatePoint &q) { return q.mu / (mu_I_of(q.I, c) * f_p_of(q.p_star, c)); }),
      [&](std::size_t i, const std::vector<double> &x)
      { return 1.0 - x[0] * std::exp(-pts[i].pg_star / x[1]); },
      o);
}



FitReport fit_creep(const std::vector<StatePoint>        &pts,
                    const rheology::FrictionCoefficients &c,
                    const FitOptions                     &o,
                    const bool                            fit_alpha1)
{
  return least_squares(
      "creep f_q",
      "mu / (mu_I f_p f_g) = 1 - exp(-(I/I*)^alpha1) (Eq. 2.17), band centre and tails",
      {{"I_star", c.I_star, true, true}, {"alpha1", c.alpha1, true, fit_alpha1}},
      collect(pts,
              [&](const StatePoint &q)
              { return q.mu / (mu_I_of(q.I, c) * f_p_of(q.p_star, c) * f_g_of(q.pg_star, c)); }),
      [&](std::size_t i, const std::vector<double> &x)
      { return 1.0 - std::exp(-std::pow(pts[i].I / x[0], x[1])); },
      o);
}



FitReport fit_cohesion(const std::vector<StatePoint>        &pts,
                       const rheology::FrictionCoefficients &c,
                       const FitOptions                     &o)
{
  return least_squares(
      "cohesion f_c",
      "mu / ((mu_I/mu_o) f_p f_g) = mu_o_wet (1 + a Bo) (Eq. 2.21), wet band centre",
      {{"mu_o_wet", 0.15, true, true}, {"a", c.a, false, true, 0.0, inf}},
      collect(pts,
              [&](const StatePoint &q) {
                return q.mu * c.mu_o /
                       (mu_I_of(q.I, c) * f_p_of(q.p_star, c) * f_g_of(q.pg_star, c));
              }),
      [&](std::size_t i, const std::vector<double> &x) { return x[0] * (1.0 + x[1] * pts[i].Bo); },
      o);
}



FitReport fit_mohr_coulomb(const std::vector<StatePoint> &pts, const FitOptions &o)
{
  double pm = 0, tm = 0;
  for (const auto &q : pts)
    pm += q.p / pts.size(), tm += q.tau / pts.size();
  FitOptions relaxed = o;
  // c may legitimately vanish (dry material): judge determinability on mu only.
  relaxed.max_relative_error = inf;
  FitReport r                = least_squares(
      "Mohr-Coulomb",
      "tau = mu p + c (Eq. 4.17), band centre above the pressure cut",
      {{"mu", pm > 0 ? tm / pm : 0.15, false, true}, {"c", 0.0, false, true}},
      collect(pts, [](const StatePoint &q) { return q.tau; }),
      [&](std::size_t i, const std::vector<double> &x) { return x[0] * pts[i].p + x[1]; },
      relaxed);
  return r;
}



FitReport fit_generalized(const std::vector<StatePoint>        &pts,
                          const rheology::FrictionCoefficients &c,
                          const std::map<std::string, bool>    &free,
                          const FitOptions                     &o)
{
  auto is_free = [&](const std::string &n)
  {
    const auto it = free.find(n);
    return it != free.end() && it->second;
  };
  std::vector<FitParameter> params = {{"mu_o", c.mu_o, true, is_free("mu_o")},
                                      {"mu_inf", c.mu_inf, true, is_free("mu_inf")},
                                      {"I_o", c.I_o, true, is_free("I_o")},
                                      {"I_star", c.I_star, true, is_free("I_star")},
                                      {"alpha1", c.alpha1, true, is_free("alpha1")},
                                      {"p_o_star", c.p_o_star, true, is_free("p_o_star")},
                                      {"beta", c.beta, true, is_free("beta")},
                                      {"a_prime", c.a_prime, false, is_free("a_prime"), 0.0, 1.0},
                                      {"p_go_star", c.p_go_star, true, is_free("p_go_star")},
                                      {"a", c.a, false, is_free("a"), 0.0, inf}};
  rheology::FactorSwitches  on;
  return least_squares(
      "generalized (joint)",
      "mu = mu_I f_q f_p f_g f_c (Eq. 2.22), all critical-state data, determined coefficients "
      "free",
      params,
      collect(pts, [](const StatePoint &q) { return q.mu; }),
      [&](std::size_t i, const std::vector<double> &x)
      {
        rheology::FrictionCoefficients k;
        k.mu_o = x[0], k.mu_inf = x[1], k.I_o = x[2], k.I_star = x[3], k.alpha1 = x[4];
        k.p_o_star = x[5], k.beta = x[6], k.a_prime = x[7], k.p_go_star = x[8], k.a = x[9];
        const rheology::GeneralizedFriction law(k, on);
        const auto                         &q = pts[i];
        return law.evaluate({q.I, q.p_star, q.pg_star, q.Bo}).mu;
      },
      o);
}



namespace
{
double &coefficient(rheology::FrictionCoefficients &c, const std::string &n)
{
  if (n == "mu_o")
    return c.mu_o;
  if (n == "mu_inf")
    return c.mu_inf;
  if (n == "I_o")
    return c.I_o;
  if (n == "I_star")
    return c.I_star;
  if (n == "alpha1")
    return c.alpha1;
  if (n == "p_o_star")
    return c.p_o_star;
  if (n == "beta")
    return c.beta;
  if (n == "a_prime")
    return c.a_prime;
  if (n == "p_go_star")
    return c.p_go_star;
  if (n == "a")
    return c.a;
  throw std::out_of_range("unknown coefficient " + n);
}



const std::vector<std::string> coefficient_names = {
    "mu_o", "mu_inf", "I_o", "I_star", "alpha1", "p_o_star", "beta", "a_prime", "p_go_star", "a"};
} // namespace



CalibrationResult calibrate_rheology(const std::vector<StatePoint>        &dry,
                                     const std::vector<StatePoint>        &wet,
                                     const FitSettings                    &s,
                                     const rheology::FrictionCoefficients &defaults)
{
  CalibrationResult                        result;
  rheology::FrictionCoefficients           c = defaults;
  const FitOptions                        &o = s.options;
  std::map<std::string, CoefficientResult> table;
  for (const auto &n : coefficient_names)
  {
    CoefficientResult e;
    e.name   = n;
    e.thesis = coefficient(const_cast<rheology::FrictionCoefficients &>(defaults), n);
    e.value  = e.thesis;
    e.error  = NAN;
    e.note   = "no fit determined it; thesis value kept";
    table[n] = e;
  }
  auto take = [&](const FitReport &fit, const std::string &n, bool overwrite)
  {
    const auto &p = fit[n];
    if (!p.determined)
    {
      if (table[n].fit.empty())
        table[n].note = fit.name + ": " + p.note + "; thesis value kept";
      return;
    }
    if (!overwrite && table[n].determined)
      return;
    coefficient(c, n) = p.value;
    auto &e           = table[n];
    e.value = p.value, e.error = p.error, e.n_points = fit.n_points, e.r_squared = fit.r_squared;
    e.determined = true, e.fit = fit.name, e.note = "";
  };
  auto select =
      [](const std::vector<StatePoint> &v, const std::function<bool(const StatePoint &)> &f)
  {
    std::vector<StatePoint> out;
    std::copy_if(v.begin(), v.end(), std::back_inserter(out), f);
    return out;
  };
  const double cf      = s.selection.centre_fraction;
  const auto   centre  = select(dry, [&](const StatePoint &q) { return q.gdot_ratio > cf; });
  double       phi_sum = 0;
  for (const auto &q : centre)
    phi_sum += q.phi;
  if (!centre.empty())
    result.mean_volume_fraction = phi_sum / centre.size();

  // 1. Softness on high-pressure band-centre data (Sec. 2.4.1).
  const auto high =
      select(centre, [&](const StatePoint &q) { return q.pg_star > s.softness_min_pg_star; });
  const FitReport fp = fit_softness(high, c, s.fit_softness_exponent, o);
  take(fp, "p_o_star", true);
  take(fp, "beta", true);
  take(fp, "mu_o", true);
  result.fits.push_back(fp);

  // 2. mu_I on the band centre, mu / f_p vs I (Sec. 2.4.2).
  const auto cI =
      select(centre, [&](const StatePoint &q) { return q.pg_star > s.mu_I_min_pg_star; });
  const FitReport fI = fit_mu_I(cI, c, o);
  for (const auto &n : {"mu_o", "mu_inf", "I_o"})
    take(fI, n, true);
  result.fits.push_back(fI);

  // 3. f_g on mu / (mu_I f_p) vs p_g* (Sec. 2.4.3).
  const FitReport fg = fit_surface(centre, c, o);
  take(fg, "a_prime", true);
  take(fg, "p_go_star", true);
  result.fits.push_back(fg);

  // 4. f_q on the tails (Sec. 2.4.4).
  const auto tails =
      select(dry, [&](const StatePoint &q) { return q.p_star > s.creep_min_p_star; });
  const FitReport fq = fit_creep(tails, c, o);
  take(fq, "I_star", true);
  take(fq, "alpha1", true);
  result.fits.push_back(fq);

  // 5. f_c on the wet runs vs Bo (Sec. 2.5.1).
  const auto wet_centre = select(wet, [&](const StatePoint &q) { return q.gdot_ratio > cf; });
  if (!wet_centre.empty())
  {
    const FitReport fc = fit_cohesion(wet_centre, c, o);
    take(fc, "a", true);
    result.mu_o_wet = fc["mu_o_wet"];
    result.fits.push_back(fc);
  }
  else
  {
    result.mu_o_wet.name = "mu_o_wet";
    result.mu_o_wet.note = "no wet runs";
    table["a"].note      = "no wet runs; thesis value kept";
  }

  // 6. Mohr-Coulomb on the band centre above the pressure cut (Eq. 4.17).
  const auto &mc_source = wet_centre.empty() ? centre : wet_centre;
  result.mohr_coulomb   = fit_mohr_coulomb(select(mc_source,
                                                [&](const StatePoint &q)
                                                { return q.pg_star > s.mohr_coulomb_min_pg_star; }),
                                         o);

  // 7. Joint refinement of the dry coefficients with the full law.
  if (s.joint_refinement)
  {
    std::map<std::string, bool> free;
    for (const auto &n : coefficient_names)
      free[n] = table[n].determined && n != "a";
    const FitReport joint = fit_generalized(dry, c, free, o);
    result.fits.push_back(joint);
    if (joint.status.rfind("ok", 0) == 0)
      for (const auto &n : coefficient_names)
        if (free[n])
        {
          const auto &p = joint[n];
          if (p.determined)
          {
            auto &e           = table[n];
            coefficient(c, n) = p.value;
            e.value = p.value, e.error = p.error, e.n_points = joint.n_points;
            e.r_squared = joint.r_squared, e.fit = joint.name;
          }
        }
  }
  result.fits.push_back(result.mohr_coulomb);
  result.coefficients = c;
  for (const auto &n : coefficient_names)
    result.table.push_back(table[n]);
  return result;
}
} // namespace granflow::calibration
