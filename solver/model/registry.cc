#include "core/input_error.h"
#include "core/parameter_helpers.h"
#include "solver/model/flow_model.h"

namespace granflow::solver
{
const std::vector<FlowModelEntry> &flow_models()
{
  // One line per model. An explicit table: the library is static, so the linker would drop a
  // self-registering object file nobody references.
  static const std::vector<FlowModelEntry> models{
      {"swirl", "local rheology, u_theta (v_y) only", make_swirl_model},
      {"full", "local rheology, (u_r, u_theta, u_z, p_dyn), Eqs. A.1-A.4", make_full_model},
      {"nonlocal", "nonlocal granular fluidity, swirl form (u_theta, g)", make_nonlocal_model}};
  return models;
}



std::unique_ptr<FlowModel> create_flow_model(const SolverParameters         &parameters,
                                             const dealii::ParameterHandler &prm,
                                             const MPI_Comm                  comm)
{
  const std::string name = enum_name(parameters.flow_model, SolverParameters::flow_model_names());
  std::string       known;
  for (const auto &m : flow_models())
  {
    if (m.name == name)
      return m.factory(parameters, prm, comm);
    known += (known.empty() ? "" : ", ") + m.name;
  }
  throw InputError("Parameter 'Flow model' = " + name + " has no registered flow model; the " +
                   "registered ones are " + known + ".");
}
} // namespace granflow::solver
