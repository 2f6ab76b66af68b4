#pragma once

#include "rheology/friction_law_interface.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace granflow::rheology
{
/**
 * @brief Builds a friction law from the parsed `Rheology/Friction` block: the coefficients and
 * the factor switches (a law uses the ones it needs).
 */
using FrictionLawFactory = std::function<std::unique_ptr<FrictionLaw>(
    const FrictionCoefficients &coefficients, const FactorSwitches &switches)>;



/**
 * @brief One selectable friction law: the name `Rheology/Model` takes, a one-line description
 * for the parameter help and the factory that builds it.
 */
struct FrictionLawEntry
{
  std::string        name;
  std::string        description;
  FrictionLawFactory create;
};



/**
 * @brief Add a law to the registry, after the built-in ones. The `Rheology/Model` Selection and
 * its help text list every law registered before RheologyParameters::declare_parameters() runs.
 * @throws std::logic_error for an empty name or description, a name with a character that would
 * break the Selection pattern ('|', ',', leading or trailing blanks), a name already registered,
 * the reserved name "nonlocal" (a solver choice, see RheologyParameters), or no factory.
 */
void register_friction_law(FrictionLawEntry entry);

/**
 * @brief Every registered law: the built-in ones of rheology/friction_laws/ in the order of
 * their table (constant, mu(I), generalized), then the ones added by register_friction_law().
 */
const std::vector<FrictionLawEntry> &registered_friction_laws();

/** @brief True if a law called @p name is registered. */
bool is_registered_friction_law(const std::string &name);



/**
 * @brief Registers a law when it is constructed, so a law defined outside the library (a test,
 * an application) only needs a static object in its own source file:
 * @code
 * const FrictionLawRegistration linear("linear", "mu = mu_o + b I", factory);
 * @endcode
 */
class FrictionLawRegistration
{
public:
  FrictionLawRegistration(const std::string &name,
                          const std::string &description,
                          FrictionLawFactory factory);
};



/**
 * @brief The registered friction law called @p name, built from @p coefficients and
 * @p switches.
 * @throws std::invalid_argument for an unknown name, listing the registered ones.
 */
std::unique_ptr<FrictionLaw> create_friction_law(const std::string          &name,
                                                 const FrictionCoefficients &coefficients,
                                                 const FactorSwitches       &switches);
} // namespace granflow::rheology
