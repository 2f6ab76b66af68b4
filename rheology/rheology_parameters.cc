#include "rheology/rheology_parameters.h"

#include "core/input_error.h"
#include "core/parameter_entries.h"
#include "core/parameter_helpers.h"

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <utility>
#include <vector>

namespace granflow::rheology
{
namespace
{
// Model names: the registered friction laws, then `nonlocal`, which is not a law but selects
// the nonlocal fluidity solver (its local part is built by create_friction_law() below).
const std::string nonlocal_model = "nonlocal";



std::string model_selection()
{
  std::string s;
  for (const auto &law : registered_friction_laws())
    s += law.name + "|";
  return s + nonlocal_model;
}



// "Friction law mu: 'a' (...), 'b' (...) or 'nonlocal' (...)." from the registry.
std::string model_documentation()
{
  std::string s = "Friction law mu: ";
  for (const auto &law : registered_friction_laws())
    s += "'" + law.name + "' (" + law.description + "), ";
  s.erase(s.size() - 2);
  return s + " or '" + nonlocal_model +
         "' (nonlocal granular fluidity, see subsection 'Nonlocal').";
}



const std::vector<std::pair<std::string, RheologyParameters::VolumeFractionModel>>
    volume_fraction_models{{"constant", RheologyParameters::VolumeFractionModel::constant},
                           {"closure", RheologyParameters::VolumeFractionModel::closure}};



void require_positive(const double value, const std::string &entry)
{
  granflow::require_positive("Rheology/" + entry, value);
}
} // namespace



// Every entry once: declare_parameters and parse_parameters both run this list (found by
// argument-dependent lookup from core/parameter_entries.h).
template <class Entries>
static void entries(Entries &e, RheologyParameters &p)
{
  using namespace dealii::Patterns;
  e.enter("Rheology");
  {
    e("Model", p.model, Selection(model_selection()), model_documentation());

    e.enter("Nonlocal");
    {
      auto &n = p.nonlocal;
      e("Local law",
        n.local_law,
        Selection("mu(I)|generalized"),
        "Local part of the nonlocal fluidity model: 'mu(I)' (mu_s, mu_2, I_0 "
        "below, Henann & Kamrin 2013) or 'generalized' (Eq. 2.22 without the "
        "creep factor f_q, coefficients from 'Friction').");
      e("mu_s",
        n.mu_s,
        Double(0),
        "Static friction mu_s [-] of the local mu(I) part (glass beads 0.3819).");
      e("mu_2",
        n.mu_2,
        Double(0),
        "Limiting friction mu_2 [-] of the local mu(I) part (glass beads "
        "0.6435); must exceed mu_s.");
      e("I_0",
        n.I_0,
        Double(0),
        "Inertial-number scale I_0 [-]; b = (mu_2 - mu_s)/I_0 (glass beads "
        "0.278). Must be > 0.");
      e("A",
        n.A,
        Double(0),
        "Nonlocal amplitude A [-]: cooperativity length xi = A d / sqrt|mu - "
        "mu_s| (glass beads 0.48). Must be > 0.");
    }
    e.leave();

    e.enter("Material");
    {
      auto &m = p.material;
      e("Particle diameter",
        m.particle_diameter,
        Double(0),
        "Mean particle diameter d [m]. Must be > 0.");
      e("Particle density",
        m.particle_density,
        Double(0),
        "Particle (solid) density rho_p [kg/m^3]. Must be > 0.");
      e("Contact stiffness",
        m.contact_stiffness,
        Double(0),
        "Normal contact stiffness k of the DEM contact law [N/m]; sets "
        "p* = p d / k (Eq. 2.11). Must be > 0.");
      e("Gravity",
        m.gravity,
        Double(0),
        "Gravitational acceleration g [m/s^2]; sets p_g* = p/(rho_p d g) "
        "(Eq. 2.15) and the lithostatic pressure. Must be > 0.");
      e("Surface tension",
        m.surface_tension,
        Double(0),
        "Surface tension sigma of the interstitial liquid [N/m]; 0 = dry. "
        "Sets f_max = pi d sigma cos(theta) (Eq. 4.12) and Bo (Eq. 2.18).");
      e("Contact angle",
        "20",
        Double(0, 90),
        "Liquid-solid contact angle theta [deg], 0..90.",
        [&m](const std::string &degrees)
        { m.contact_angle = dealii::Utilities::string_to_double(degrees) * M_PI / 180.0; });
    }
    e.leave();

    e.enter("Friction");
    {
      auto &c = p.friction;
      e("mu_o",
        c.mu_o,
        Double(0),
        "Quasi-static friction coefficient mu_o [-] (Eq. 2.14; 0.16 dry, 0.15 "
        "with the cohesion factor, Eq. 2.21).");
      e("mu_inf", c.mu_inf, Double(0), "Dynamic friction limit mu_inf [-] (Eq. 2.14).");
      e("I_o", c.I_o, Double(0), "Inertial-number scale I_o [-] of mu_I (Eq. 2.14). Must be > 0.");
      e("I_star",
        c.I_star,
        Double(0),
        "Creep inertial number I* [-] of f_q = 1 - exp(-(I/I*)^alpha1) "
        "(Eq. 2.17). Must be > 0.");
      e("alpha1", c.alpha1, Double(0), "Creep exponent alpha1 [-] (Eq. 2.17). Must be > 0.");
      e("p_o_star",
        c.p_o_star,
        Double(0),
        "Softness limit p_o* [-] of f_p = 1 - (p*/p_o*)^beta (Eq. 2.12); f_p "
        "<= 0 beyond it. Must be > 0.");
      e("beta", c.beta, Double(0), "Softness exponent beta [-] (Eq. 2.12). Must be > 0.");
      e("a_prime",
        c.a_prime,
        Double(0, 1),
        "Relative friction drop a' [-] at the free surface, f_g = 1 - a' "
        "exp(-p_g*/p_go*) (Eq. 2.16), 0..1.");
      e("p_go_star",
        c.p_go_star,
        Double(0),
        "Surface pressure scale p_go* [-] (Eq. 2.16). Must be > 0.");
      e("a", c.a, Double(0), "Bond-number slope a [-] of f_c = 1 + a Bo (Eq. 2.21).");
      auto &q = p.creep_rate_law;
      e("Creep rate exponent",
        q.exponent,
        Double(-10, 10),
        "Exponent n [-] of the creep rate law I*_eff = I_star (Omega / "
        "Omega_ref)^n (Sec. 2.4 after Eq. 2.17: I* scales with the external "
        "shear rate), Omega = 2 pi f the imposed rotation rate of the ring "
        "[rad/s]; -10..10. 0 (default): constant I* = I_star. With n != 0 the "
        "run must give Omega (granflow solve: the ring's Operating "
        "conditions/Rotation frequency; granflow rheology: "
        "--rotation-frequency), and I_star is the value at Omega_ref.");
      e("Creep reference rate",
        q.reference_rate,
        Double(0),
        "Reference rotation rate Omega_ref [rad/s] of the creep rate law (at "
        "which I*_eff = I_star); default 2 pi x 0.01 rev/s. Must be > 0.");

      auto &s = p.switches;
      e("Inertial correction",
        s.inertial,
        Bool(),
        "Use mu_I(I) (Eq. 2.14); false: mu_I = mu_o. 'generalized' model only.");
      e("Creep correction",
        s.creep,
        Bool(),
        "Use the creep factor f_q(I) (Eq. 2.17). 'generalized' model only.");
      e("Softness correction",
        s.softness,
        Bool(),
        "Use the softness factor f_p(p*) (Eq. 2.12). 'generalized' model only.");
      e("Surface correction",
        s.surface,
        Bool(),
        "Use the free-surface factor f_g(p_g*) (Eq. 2.16). 'generalized' model "
        "only.");
      e("Cohesion correction",
        s.cohesion,
        Bool(),
        "Use the cohesion factor f_c(Bo) (Eq. 2.21). 'generalized' model only; "
        "has no effect when Surface tension = 0 (Bo = 0).");
    }
    e.leave();

    e.enter("Volume fraction");
    {
      auto &v = p.volume_fraction_coefficients;
      e("Model",
        p.volume_fraction_model,
        volume_fraction_models,
        "Volume fraction phi in the lithostatic pressure: 'constant' (the value "
        "below) or 'closure' (phi(I, p*, Bo) of Eq. 3.4).");
      e("Constant volume fraction",
        p.constant_volume_fraction,
        Double(0, 1),
        "phi [-] for Model = constant, 0..1 (0.6 in the thesis' "
        "analytic estimate, Sec. 2.7.1).");
      e("phi_o",
        v.phi_o,
        Double(0, 1),
        "Critical volume fraction phi_o [-] (Eq. 3.4, Table 3.2), 0..1.");
      e("I_c", v.I_c, Double(0), "Dilation inertial number I_c [-], f_I = 1 - I/I_c. Must be > 0.");
      e("p_c_star",
        v.p_c_star,
        Double(0),
        "Compaction pressure p_c* [-], f_p = 1 + (1+Bo)p*/p_c* (Eq. 3.2). Must "
        "be > 0.");
      e("Bo_c",
        v.Bo_c,
        Double(0),
        "Limiting Bond number Bo_c [-] of f_c = 1 - (Bo/Bo_c)^alpha_phi "
        "(Eq. 3.3). Must be > 0.");
      e("alpha_phi", v.alpha_phi, Double(0), "Bond exponent alpha_phi [-] (Eq. 3.3). Must be > 0.");
    }
    e.leave();

    e.enter("Regularization");
    {
      auto &r = p.regularization;
      e("Strain rate floor",
        r.strain_rate_floor,
        Double(0),
        "gdot_0 [1/s] in gdot_reg = sqrt(gdot^2 + gdot_0^2): bounds eta_s where "
        "the material is static. Must be > 0.");
      e("Pressure floor",
        r.pressure_floor,
        Double(0),
        "p_min [Pa]: the rheology uses max(p, p_min), so I and Bo stay finite at "
        "the free surface. Must be > 0.");
      e("Minimum viscosity",
        r.viscosity_min,
        Double(0),
        "Lower bound eta_min of eta_s [Pa s]. Must be > 0.");
      e("Maximum viscosity",
        r.viscosity_max,
        Double(0),
        "Upper bound eta_max of eta_s [Pa s]. Must exceed the minimum.");
    }
    e.leave();
  }
  e.leave();
}



void RheologyParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  declare_entries<RheologyParameters>(prm);
}



void RheologyParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  parse_entries(prm, *this);
  // The Selection already limits Model to these names; the check keeps a law removed from
  // the registry after the entry was declared from becoming a silent fallback later.
  if (model != nonlocal_model && !is_registered_friction_law(model))
    throw InputError("Parameter 'Rheology/Model' = '" + model +
                     "' is not one of the allowed values: " + model_selection() + ".");

  // Cross-parameter checks: strict positivity the Double patterns cannot express.
  require_positive(material.particle_diameter, "Material/Particle diameter");
  require_positive(material.particle_density, "Material/Particle density");
  require_positive(material.contact_stiffness, "Material/Contact stiffness");
  require_positive(material.gravity, "Material/Gravity");
  require_positive(friction.I_o, "Friction/I_o");
  require_positive(friction.I_star, "Friction/I_star");
  require_positive(friction.alpha1, "Friction/alpha1");
  require_positive(friction.p_o_star, "Friction/p_o_star");
  require_positive(friction.beta, "Friction/beta");
  require_positive(friction.p_go_star, "Friction/p_go_star");
  require_positive(creep_rate_law.reference_rate, "Friction/Creep reference rate");
  require_positive(volume_fraction_coefficients.I_c, "Volume fraction/I_c");
  require_positive(volume_fraction_coefficients.p_c_star, "Volume fraction/p_c_star");
  require_positive(volume_fraction_coefficients.Bo_c, "Volume fraction/Bo_c");
  require_positive(volume_fraction_coefficients.alpha_phi, "Volume fraction/alpha_phi");
  require_positive(regularization.strain_rate_floor, "Regularization/Strain rate floor");
  require_positive(regularization.pressure_floor, "Regularization/Pressure floor");
  require_positive(regularization.viscosity_min, "Regularization/Minimum viscosity");
  require_positive(nonlocal.I_0, "Nonlocal/I_0");
  require_positive(nonlocal.A, "Nonlocal/A");
  if (!(nonlocal.mu_2 > nonlocal.mu_s))
    throw_out_of_range("Rheology/Nonlocal/mu_2",
                       nonlocal.mu_2,
                       "it must exceed 'mu_s' = " + number_string(nonlocal.mu_s));
  if (!(regularization.viscosity_max > regularization.viscosity_min))
    throw_out_of_range("Rheology/Regularization/Maximum viscosity",
                       regularization.viscosity_max,
                       "it must exceed 'Minimum viscosity' = " +
                           number_string(regularization.viscosity_min));
}



void RheologyParameters::set_imposed_rotation_rate(const double omega)
{
  if (!(std::isfinite(omega) && omega > 0.0))
    throw InputError("The imposed rotation rate Omega = " + number_string(omega) +
                     " rad/s of the creep rate law is out of range: it must be a finite number "
                     "> 0 (Omega = 2 pi f, f the rotation frequency in rev/s).");
  imposed_rotation_rate = omega;
}



FrictionCoefficients RheologyParameters::effective_friction() const
{
  if (!creep_rate_law.active())
    return friction; // constant I* (Eq. 2.17), unchanged
  return creep_rate_law.apply(friction, imposed_rotation_rate);
}



std::shared_ptr<const FrictionLaw> RheologyParameters::create_friction_law() const
{
  const FrictionCoefficients effective = effective_friction();
  if (!is_nonlocal())
    return rheology::create_friction_law(model, effective, switches);
  if (nonlocal.local_law == "generalized")
  {
    FactorSwitches no_creep = switches;
    no_creep.creep          = false;
    return rheology::create_friction_law("generalized", effective, no_creep);
  }
  if (nonlocal.local_law != "mu(I)")
    throw InputError("Parameter 'Rheology/Nonlocal/Local law' = '" + nonlocal.local_law +
                     "' is not one of the allowed values: mu(I) | generalized.");
  // mu(I) of Henann & Kamrin: mu_s + (mu_2 - mu_s) I / (I + I_0), i.e. Eq. 2.14's form
  FrictionCoefficients c = effective;
  c.mu_o                 = nonlocal.mu_s;
  c.mu_inf               = nonlocal.mu_2;
  c.I_o                  = nonlocal.I_0;
  return rheology::create_friction_law("mu(I)", c, switches);
}



ShearViscosity RheologyParameters::create_shear_viscosity() const
{
  return ShearViscosity(material, create_friction_law(), regularization);
}



double RheologyParameters::volume_fraction(const DimensionlessNumbers &numbers) const
{
  if (volume_fraction_model == VolumeFractionModel::constant)
    return constant_volume_fraction;
  return rheology::volume_fraction(volume_fraction_coefficients, numbers).phi;
}
} // namespace granflow::rheology
