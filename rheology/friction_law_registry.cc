#include "rheology/friction_law_registry.h"

#include "rheology/friction_laws/constant.h"
#include "rheology/friction_laws/generalized.h"
#include "rheology/friction_laws/mu_i.h"

#include <stdexcept>

namespace granflow::rheology
{
namespace
{
// The built-in laws are one explicit table rather than a static registration object in each
// law's file: granflow_rheology is a static library, and the linker drops an object file nobody
// references, so a self-registering law could silently vanish from the Selection; the table
// also fixes the order the parameter help lists them in. Code outside the library (tests,
// applications) adds its laws with FrictionLawRegistration. A function-local static makes the
// registry exist before any such static object in another translation unit uses it.
std::vector<FrictionLawEntry> &registry()
{
  static std::vector<FrictionLawEntry> entries{friction_laws::constant_entry(),
                                               friction_laws::mu_i_entry(),
                                               friction_laws::generalized_entry()};
  return entries;
}



std::string listed_names()
{
  std::string names;
  for (const auto &e : registry())
    names += (names.empty() ? "" : ", ") + e.name;
  return names;
}
} // namespace



void register_friction_law(FrictionLawEntry entry)
{
  const std::string &n = entry.name;
  if (n.empty() || n.find_first_of("|,") != std::string::npos || n.front() == ' ' ||
      n.back() == ' ')
    throw std::logic_error("register_friction_law: '" + n +
                           "' cannot be a Selection value (empty, blank-padded or with '|' "
                           "or ',').");
  if (n == "nonlocal")
    throw std::logic_error("register_friction_law: 'nonlocal' is reserved for the nonlocal "
                           "fluidity model of RheologyParameters.");
  if (is_registered_friction_law(n))
    throw std::logic_error("register_friction_law: a friction law '" + n +
                           "' is already registered.");
  if (entry.description.empty() || !entry.create)
    throw std::logic_error("register_friction_law: '" + n + "' needs a description and a factory.");
  registry().push_back(std::move(entry));
}



const std::vector<FrictionLawEntry> &registered_friction_laws()
{
  return registry();
}



bool is_registered_friction_law(const std::string &name)
{
  for (const auto &e : registry())
    if (e.name == name)
      return true;
  return false;
}



FrictionLawRegistration::FrictionLawRegistration(const std::string &name,
                                                 const std::string &description,
                                                 FrictionLawFactory factory)
{
  register_friction_law({name, description, std::move(factory)});
}



std::vector<std::string> FrictionLaw::available_names()
{
  std::vector<std::string> names;
  for (const auto &e : registry())
    names.push_back(e.name);
  return names;
}



std::unique_ptr<FrictionLaw> create_friction_law(const std::string          &name,
                                                 const FrictionCoefficients &coefficients,
                                                 const FactorSwitches       &switches)
{
  for (const auto &e : registry())
    if (e.name == name)
      return e.create(coefficients, switches);
  throw std::invalid_argument("unknown friction law '" + name +
                              "'; valid names: " + listed_names());
}
} // namespace granflow::rheology
