// Unit tests of the generalized local rheology (Eqs. 2.11-2.22, 3.4) against hand-computed
// values, its limits and switches, and its analytic derivatives against finite differences.
#include "rheology/friction_law.h"
#include "rheology/material.h"
#include "rheology/shear_viscosity.h"
#include "rheology/volume_fraction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <vector>

using namespace granflow::rheology;

namespace
{
const FrictionCoefficients thesis; // defaults are the thesis coefficients

GeneralizedFriction generalized(const FactorSwitches &s = FactorSwitches())
{
  return GeneralizedFriction(thesis, s);
}



// Centred difference with Richardson extrapolation: error O(h^4), so a relative 1e-6 check
// measures the analytic derivative, not the difference formula.
double centred_derivative(const std::function<double(double)> &f, const double x, const double h)
{
  const double d1 = (f(x + h) - f(x - h)) / (2 * h);
  const double d2 = (f(x + h / 2) - f(x - h / 2)) / h;
  return (4 * d2 - d1) / 3;
}



std::vector<double> log_spaced(const double a, const double b, const int n)
{
  std::vector<double> x;
  for (int i = 0; i < n; ++i)
    x.push_back(a * std::pow(b / a, double(i) / (n - 1)));
  return x;
}



std::vector<double> lin_spaced(const double a, const double b, const int n)
{
  std::vector<double> x;
  for (int i = 0; i < n; ++i)
    x.push_back(a + (b - a) * double(i) / (n - 1));
  return x;
}



double worst_relative_error = 0.0;

// Compare analytic and numerical derivative; only where the derivative is not tiny relative
// to the function scale (a relative error of a value ~ 0 is meaningless).
void expect_derivative(const double analytic,
                       const double numeric,
                       const double scale,
                       const char  *what,
                       const double x)
{
  if (std::abs(numeric) < 1e-7 * scale)
  {
    EXPECT_NEAR(analytic, numeric, 1e-10 * scale) << what << " at " << x;
    return;
  }
  const double rel     = std::abs(analytic - numeric) / std::abs(numeric);
  worst_relative_error = std::max(worst_relative_error, rel);
  EXPECT_LT(rel, 1e-6) << what << " at x = " << x << ": analytic " << analytic << " numeric "
                       << numeric;
}
} // namespace



TEST(Friction, FactorsMatchHandComputedThesisValues)
{
  // State of the README example: I = 1e-3, p* = 2e-3, p_g* = 5, Bo = 0.3.
  const auto r = generalized().evaluate({1e-3, 2e-3, 5.0, 0.3});
  // mu_I = 0.16 + 0.24 / (1 + 0.07/0.001)                 (Eq. 2.14)
  EXPECT_NEAR(r.mu_I, 0.16338028169014085, 1e-14);
  // f_q = 1 - exp(-(0.001/4.85e-5)^0.48)                  (Eq. 2.17)
  EXPECT_NEAR(r.f_q, 0.9860753270170629, 1e-14);
  // f_p = 1 - (0.002/0.9)^0.5                             (Eq. 2.12)
  EXPECT_NEAR(r.f_p, 0.9528595479208968, 1e-14);
  // f_g = 1 - 0.71 exp(-5/1.19)                           (Eq. 2.16)
  EXPECT_NEAR(r.f_g, 0.9893710193105901, 1e-14);
  // f_c = 1 + 1.47 * 0.3                                  (Eq. 2.21)
  EXPECT_NEAR(r.f_c, 1.441, 1e-14);
  // product (Eq. 2.22)
  EXPECT_NEAR(r.mu, 0.21885767866983305, 1e-14);
  EXPECT_NEAR(r.mu, r.mu_I * r.f_q * r.f_p * r.f_g * r.f_c, 1e-15);
}



TEST(Friction, Limits)
{
  const auto law = generalized();
  // I -> 0: creep factor vanishes, mu -> 0 (Eq. 2.17)
  EXPECT_LT(law.evaluate({1e-16, 1e-3, 10, 0}).f_q, 1e-4);
  EXPECT_EQ(law.evaluate({0.0, 1e-3, 10, 0}).f_q, 0.0);
  EXPECT_EQ(law.evaluate({0.0, 1e-3, 10, 0}).mu, 0.0);
  EXPECT_NEAR(law.evaluate({0.0, 1e-3, 10, 0}).mu_I, thesis.mu_o, 1e-15);
  // I >> I*: f_q -> 1
  EXPECT_NEAR(law.evaluate({0.5, 1e-3, 10, 0}).f_q, 1.0, 1e-12);
  // I -> infinity: mu_I -> mu_inf
  EXPECT_NEAR(law.evaluate({1e9, 1e-3, 10, 0}).mu_I, thesis.mu_inf, 1e-9);
  // p_g* -> 0: f_g -> 1 - a' (Eq. 2.16)
  EXPECT_NEAR(law.evaluate({1e-3, 1e-3, 0.0, 0}).f_g, 1.0 - 0.71, 1e-15);
  // p_g* large: f_g -> 1
  EXPECT_NEAR(law.evaluate({1e-3, 1e-3, 100.0, 0}).f_g, 1.0, 1e-30 + 1e-15);
  // Bo = 0: f_c = 1 exactly
  EXPECT_EQ(law.evaluate({1e-3, 1e-3, 10, 0.0}).f_c, 1.0);
  // p* -> 0: f_p -> 1; p* = p_o*: f_p = 0 (softness limit, Eq. 2.12)
  EXPECT_EQ(law.evaluate({1e-3, 0.0, 10, 0}).f_p, 1.0);
  EXPECT_NEAR(law.evaluate({1e-3, 0.9, 10, 0}).f_p, 0.0, 1e-15);
}



// Each switch turns its factor to exactly 1; mu is then the product of the other factors,
// hand-computed at the README state (I = 1e-3, p* = 2e-3, p_g* = 5, Bo = 0.3) from Eqs. 2.12,
// 2.14, 2.16, 2.17 and 2.21 with the thesis coefficients (python, double precision), not from
// the implementation's own factors.
TEST(Friction, SwitchesTurnFactorsToOne)
{
  const DimensionlessNumbers n{1e-3, 2e-3, 5.0, 0.3};
  // One switch off: its factor (mu_I for the inertial one: mu_o) and mu = the others' product.
  const struct
  {
    bool FactorSwitches::*switched_off;
    double FrictionResult::*factor;
    double                  factor_value;
    double                  mu;
  } single[] = {
      // mu = 0.16 f_q f_p f_g f_c
      {&FactorSwitches::inertial, &FrictionResult::mu_I, thesis.mu_o, 0.21432958876631927},
      // mu = mu_I f_p f_g f_c
      {&FactorSwitches::creep, &FrictionResult::f_q, 1.0, 0.2219482352650387},
      // mu = mu_I f_q f_g f_c
      {&FactorSwitches::softness, &FrictionResult::f_p, 1.0, 0.22968514000554663},
      // mu = mu_I f_q f_p f_c
      {&FactorSwitches::surface, &FrictionResult::f_g, 1.0, 0.22120890383704248},
      // mu = mu_I f_q f_p f_g
      {&FactorSwitches::cohesion, &FrictionResult::f_c, 1.0, 0.15187902752937754},
  };
  for (const auto &c : single)
  {
    FactorSwitches s;
    s.*c.switched_off      = false;
    const FrictionResult r = generalized(s).evaluate(n);
    EXPECT_EQ(r.*c.factor, c.factor_value) << "factor " << &c - single;
    EXPECT_NEAR(r.mu, c.mu, 1e-14) << "factor " << &c - single;
    if (c.switched_off == &FactorSwitches::cohesion)
    {
      EXPECT_EQ(r.dmu_dBo, 0.0);
    }
  }
  const FactorSwitches none{false, false, false, false, false};
  EXPECT_EQ(generalized(none).evaluate(n).mu, thesis.mu_o);
}



TEST(Friction, ModelsSelectedByName)
{
  const DimensionlessNumbers n{1e-2, 2e-3, 5.0, 0.3};
  const auto                 constant = create_friction_law("constant", thesis, {});
  EXPECT_EQ(constant->name(), "constant");
  EXPECT_EQ(constant->evaluate(n).mu, 0.16);
  EXPECT_EQ(constant->evaluate(n).dmu_dI, 0.0);
  const auto mu_i = create_friction_law("mu(I)", thesis, {});
  // Eq. 2.14 at I = 0.01: 0.16 + 0.24 / 8
  EXPECT_NEAR(mu_i->evaluate(n).mu, 0.19, 1e-15);
  EXPECT_EQ(mu_i->evaluate(n).f_c, 1.0);
  const auto full = create_friction_law("generalized", thesis, {});
  EXPECT_NEAR(full->evaluate(n).mu, generalized().evaluate(n).mu, 0.0);
  EXPECT_THROW(create_friction_law("Bingham", thesis, {}), std::invalid_argument);
}



TEST(Friction, DerivativesMatchFiniteDifferences)
{
  const auto law = generalized();
  // Base state; each sweep varies one number over the range the issue names.
  const DimensionlessNumbers base{1e-3, 2e-3, 5.0, 0.3};
  int                        checked = 0;
  for (const double I : log_spaced(1e-7, 1.0, 25))
  {
    auto f = [&](double x) { return law.evaluate({x, base.p_star, base.pg_star, base.Bo}).mu; };
    const auto r = law.evaluate({I, base.p_star, base.pg_star, base.Bo});
    expect_derivative(r.dmu_dI, centred_derivative(f, I, 1e-3 * I), r.mu / I, "dmu/dI", I);
    ++checked;
  }
  for (const double ps : log_spaced(1e-6, 0.5, 25))
  {
    auto       f = [&](double x) { return law.evaluate({base.I, x, base.pg_star, base.Bo}).mu; };
    const auto r = law.evaluate({base.I, ps, base.pg_star, base.Bo});
    expect_derivative(
        r.dmu_dp_star, centred_derivative(f, ps, 1e-3 * ps), r.mu / ps, "dmu/dp*", ps);
    ++checked;
  }
  for (const double pg : lin_spaced(0.0, 100.0, 25))
  {
    auto       f = [&](double x) { return law.evaluate({base.I, base.p_star, x, base.Bo}).mu; };
    const auto r = law.evaluate({base.I, base.p_star, pg, base.Bo});
    expect_derivative(r.dmu_dpg_star, centred_derivative(f, pg, 1e-3), r.mu, "dmu/dpg*", pg);
    ++checked;
  }
  for (const double Bo : lin_spaced(0.0, 50.0, 25))
  {
    auto f = [&](double x) { return law.evaluate({base.I, base.p_star, base.pg_star, x}).mu; };
    const auto r = law.evaluate({base.I, base.p_star, base.pg_star, Bo});
    expect_derivative(r.dmu_dBo, centred_derivative(f, Bo, 1e-3), r.mu, "dmu/dBo", Bo);
    ++checked;
  }
  // Joint sweep: all four numbers vary together (I and p* log, p_g* and Bo linear).
  const auto Is = log_spaced(1e-7, 1.0, 20), ps = log_spaced(1e-6, 0.5, 20),
             pgs = lin_spaced(0.0, 100.0, 20), Bos = lin_spaced(0.0, 50.0, 20);
  for (int i = 0; i < 20; ++i)
  {
    const DimensionlessNumbers n{Is[i], ps[19 - i], pgs[i], Bos[(7 * i) % 20]};
    const auto                 r = law.evaluate(n);
    auto fI = [&](double x) { return law.evaluate({x, n.p_star, n.pg_star, n.Bo}).mu; };
    auto fp = [&](double x) { return law.evaluate({n.I, x, n.pg_star, n.Bo}).mu; };
    auto fg = [&](double x) { return law.evaluate({n.I, n.p_star, x, n.Bo}).mu; };
    auto fB = [&](double x) { return law.evaluate({n.I, n.p_star, n.pg_star, x}).mu; };
    expect_derivative(r.dmu_dI, centred_derivative(fI, n.I, 1e-3 * n.I), r.mu / n.I, "dmu/dI", n.I);
    expect_derivative(r.dmu_dp_star,
                      centred_derivative(fp, n.p_star, 1e-3 * n.p_star),
                      r.mu / n.p_star,
                      "dmu/dp*",
                      n.p_star);
    expect_derivative(
        r.dmu_dpg_star, centred_derivative(fg, n.pg_star, 1e-3), r.mu, "dmu/dpg*", n.pg_star);
    expect_derivative(r.dmu_dBo, centred_derivative(fB, n.Bo, 1e-3), r.mu, "dmu/dBo", n.Bo);
    checked += 4;
  }
  EXPECT_GE(checked, 180);
  std::cout << "[ derivatives ] " << checked
            << " points, worst relative error of dmu: " << worst_relative_error << "\n";
}



TEST(DimensionlessNumbers, ThesisMaterial)
{
  Material m; // d = 2.2 mm, rho_p = 2000, k = 120 N/m
  m.surface_tension = 0.02;
  m.contact_angle   = 20.0 * M_PI / 180.0;
  // f_max = pi d sigma cos(theta) (Eq. 4.12)
  EXPECT_NEAR(m.max_capillary_force(), 1.2989378310011618e-4, 1e-17);
  const auto n = dimensionless_numbers(m, 0.5, 400.0);
  EXPECT_NEAR(n.value.I, 0.0024596747752497687, 1e-16);     // 0.5 * 2.2e-3 / sqrt(400/2000)
  EXPECT_NEAR(n.value.p_star, 0.007333333333333333, 1e-16); // 400 * 2.2e-3 / 120
  EXPECT_NEAR(n.value.pg_star, 9.266981744045962, 1e-12);   // 400 / (2000 * 2.2e-3 * 9.81)
  EXPECT_NEAR(n.value.Bo, 0.06709389622939885, 1e-15);      // f_max / (400 * d^2)
  // derivatives with respect to gdot and p
  auto I_of_p  = [&](double p) { return dimensionless_numbers(m, 0.5, p).value.I; };
  auto Bo_of_p = [&](double p) { return dimensionless_numbers(m, 0.5, p).value.Bo; };
  EXPECT_NEAR(n.dI_dp, centred_derivative(I_of_p, 400.0, 1.0), 1e-12);
  EXPECT_NEAR(n.dBo_dp, centred_derivative(Bo_of_p, 400.0, 1.0), 1e-14);
  EXPECT_NEAR(n.dI_dgdot, n.value.I / 0.5, 1e-15);
  EXPECT_THROW(dimensionless_numbers(m, -1.0, 400.0), std::invalid_argument);
  EXPECT_THROW(dimensionless_numbers(m, 0.5, 0.0), std::invalid_argument);
  EXPECT_THROW(dimensionless_numbers(m, 0.5, -3.0), std::invalid_argument);
  EXPECT_THROW(dimensionless_numbers(m, NAN, 400.0), std::invalid_argument);
}



TEST(VolumeFraction, ClosureValueAndDerivatives)
{
  const VolumeFractionCoefficients c;
  // phi_o (1 - I/I_c)(1 + (1+Bo) p*/p_c*)(1 - (Bo/Bo_c)^alpha)    (Eq. 3.4)
  const auto r = volume_fraction(c, {1e-3, 2e-3, 5.0, 0.3});
  EXPECT_NEAR(r.phi, 0.6466589138802776, 1e-14);
  // Bo = 0 reduces to Eq. 2.23
  EXPECT_NEAR(volume_fraction(c, {0.1, 0.01, 5.0, 0.0}).phi,
              0.65 * (1 + 0.01 / 0.33) * (1 - 0.1 / 0.85),
              1e-15);
  for (const double Bo : {0.05, 0.3, 3.0, 40.0})
    for (const double I : {1e-5, 1e-2, 0.3})
    {
      const DimensionlessNumbers n{I, 2e-3, 5.0, Bo};
      const auto                 v = volume_fraction(c, n);
      auto fI = [&](double x) { return volume_fraction(c, {x, n.p_star, 5.0, Bo}).phi; };
      auto fp = [&](double x) { return volume_fraction(c, {I, x, 5.0, Bo}).phi; };
      auto fB = [&](double x) { return volume_fraction(c, {I, n.p_star, 5.0, x}).phi; };
      expect_derivative(v.dphi_dI, centred_derivative(fI, I, 1e-3 * I), v.phi, "dphi/dI", I);
      expect_derivative(
          v.dphi_dp_star, centred_derivative(fp, 2e-3, 2e-6), v.phi, "dphi/dp*", 2e-3);
      expect_derivative(
          v.dphi_dBo, centred_derivative(fB, Bo, 1e-3 * Bo), v.phi / Bo, "dphi/dBo", Bo);
    }
}



TEST(ShearViscosity, DefinitionAndDerivatives)
{
  Material m;
  m.surface_tension = 0.02;
  Regularization reg;
  reg.strain_rate_floor = 1e-6;
  reg.pressure_floor    = 1e-3;
  reg.viscosity_min     = 1e-9;
  reg.viscosity_max     = 1e12;
  const ShearViscosity eta(m, std::make_shared<GeneralizedFriction>(thesis, FactorSwitches()), reg);
  for (const double gdot : log_spaced(1e-4, 10.0, 10))
    for (const double p : log_spaced(0.1, 2000.0, 6))
    {
      const auto r = eta.evaluate(gdot, p);
      // tau = 2 eta_s gdot = mu p (DESIGN 2), up to the strain-rate floor
      EXPECT_NEAR(2 * r.eta * r.gdot_reg, r.friction.mu * p, 1e-12 * r.friction.mu * p);
      auto eg = [&](double x) { return eta.evaluate(x, p).eta; };
      auto ep = [&](double x) { return eta.evaluate(gdot, x).eta; };
      expect_derivative(r.deta_dgdot,
                        centred_derivative(eg, gdot, 1e-3 * gdot),
                        r.eta / gdot,
                        "deta/dgdot",
                        gdot);
      expect_derivative(r.deta_dp, centred_derivative(ep, p, 1e-3 * p), r.eta / p, "deta/dp", p);
    }
  EXPECT_THROW(eta.evaluate(-1.0, 10.0), std::invalid_argument);
  EXPECT_THROW(eta.evaluate(1.0, -10.0), std::invalid_argument);
  EXPECT_THROW(eta.evaluate(NAN, 10.0), std::invalid_argument);
}



TEST(ShearViscosity, RegularizationLimits)
{
  Material       m; // dry
  Regularization reg;
  reg.strain_rate_floor = 1e-3;
  reg.pressure_floor    = 1.0;
  reg.viscosity_min     = 1e-2;
  reg.viscosity_max     = 1e5;
  const ShearViscosity eta(m, std::make_shared<ConstantFriction>(0.16), reg);
  // gdot -> 0: eta -> mu p / (2 gdot_0)
  EXPECT_NEAR(eta.evaluate(0.0, 100.0).eta, 0.16 * 100.0 / (2e-3), 1e-9);
  EXPECT_EQ(eta.evaluate(0.0, 100.0).deta_dgdot, 0.0);
  // bounded above: clipped with zero derivative
  const auto high = eta.evaluate(0.0, 1e4);
  EXPECT_EQ(high.eta, 1e5);
  EXPECT_TRUE(high.clipped);
  EXPECT_EQ(high.deta_dp, 0.0);
  // dry, p -> 0: the pressure floor applies, then the lower bound
  const auto surface = eta.evaluate(100.0, 0.0);
  EXPECT_EQ(surface.p_eff, 1.0);
  EXPECT_EQ(surface.eta, 1e-2);
  EXPECT_THROW(ShearViscosity(m, std::make_shared<ConstantFriction>(0.16), Regularization{0.0}),
               std::invalid_argument);
}



TEST(Cohesion, MohrCoulombLimit)
{
  Material m;
  m.surface_tension = 0.02;
  const auto   law  = generalized();
  const double d    = m.particle_diameter;
  // Bo = f_max/(p d^2): tau = mu p = mu_dry (p + a f_max/d^2), so c = mu_dry a f_max / d^2
  const double p = 50.0;
  const auto   n = dimensionless_numbers(m, 0.1, p).value;
  const auto   r = law.evaluate(n);
  const double c = law.cohesion(n, m);
  // hand-computed (python, Eqs. 2.12-2.22, 4.12): gdot = 0.1/s, p = 50 Pa, sigma = 0.02 N/m
  // gives I = 1.3914e-3, Bo = 0.53675, mu_dry = 0.11588087028168, c = 4.5716406623631 Pa
  EXPECT_NEAR(r.mu, 0.2073136835289425, 1e-13);
  EXPECT_NEAR(c, 4.57164066236309, 1e-11);
  EXPECT_NEAR(r.mu * p, 0.1158808702816807 * p + c, 1e-10);
  // p -> 0 at fixed gdot: I -> inf (mu_I -> mu_inf), f_q, f_p -> 1, f_g -> 1 - a'
  const double p0 = 1e-10;
  const auto   r0 = law.evaluate(dimensionless_numbers(m, 0.1, p0).value);
  const double c0 = 0.40 * (1 - 0.71) * 1.47 * m.max_capillary_force() / (d * d);
  EXPECT_NEAR(r0.mu * p0, c0, 1e-4 * c0);
  // dry: no cohesion
  EXPECT_EQ(ConstantFriction(0.16).cohesion(n, m), 0.0);
  FactorSwitches no_c;
  no_c.cohesion = false;
  EXPECT_EQ(generalized(no_c).cohesion(n, m), 0.0);
}
