#pragma once

#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/component_mask.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/numerics/vector_tools.h>

#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>

namespace granflow::solver
{
/**
 * @brief A scope of @p section in @p timer (assembly, linear solve, output), or none without a
 * timer.
 */
inline std::optional<dealii::TimerOutput::Scope> timed_section(dealii::TimerOutput *timer,
                                                               const std::string   &section)
{
  if (timer == nullptr)
    return std::nullopt;
  return std::optional<dealii::TimerOutput::Scope>(std::in_place, *timer, section);
}



/**
 * @brief The nonzero and zero constraints of a prescribed-velocity problem: hanging nodes of
 * @p hanging, then @p velocity (nonzero) or 0 (zero) on the components @p mask of the boundaries
 * @p ids, then whatever @p extra adds (called with each set before it is closed).
 */
inline void
make_velocity_constraints(const dealii::Mapping<2>                                       &mapping,
                          const dealii::DoFHandler<2>                                    &dofs,
                          const dealii::IndexSet                                         &relevant,
                          const dealii::AffineConstraints<double>                        &hanging,
                          const std::set<dealii::types::boundary_id>                     &ids,
                          const dealii::Function<2>                                      &velocity,
                          const dealii::ComponentMask                                    &mask,
                          const std::function<void(dealii::AffineConstraints<double> &)> &extra,
                          dealii::AffineConstraints<double>                              &nonzero,
                          dealii::AffineConstraints<double>                              &zero)
{
  const dealii::Functions::ZeroFunction<2> zero_velocity(velocity.n_components);
  for (auto *c : {&nonzero, &zero})
  {
    c->clear();
    c->reinit(relevant);
    c->merge(hanging);
    const dealii::Function<2> &values = c == &nonzero ? velocity : zero_velocity;
    for (const auto id : ids)
      dealii::VectorTools::interpolate_boundary_values(mapping, dofs, id, values, *c, mask);
    if (extra)
      extra(*c);
    c->close();
  }
}



/**
 * @brief Reaction moments on the rotating and the static boundaries: the residual entries of
 * the prescribed DoFs weighted with their moment arm (r; 1 for forces). A DoF on both kinds of
 * boundary (the split vertex) counts half for each.
 */
class ReactionWeights
{
public:
  /**
   * @brief Collect the locally owned DoFs of the components @p mask on the boundaries
   * @p rotating and @p stationary with the arm @p arm at their support points.
   */
  void reinit(const dealii::Mapping<2>                              &mapping,
              const dealii::DoFHandler<2>                           &dofs,
              const dealii::ComponentMask                           &mask,
              const std::set<dealii::types::boundary_id>            &rotating,
              const std::set<dealii::types::boundary_id>            &stationary,
              const dealii::IndexSet                                &owned,
              const std::function<double(const dealii::Point<2> &)> &arm)
  {
    const dealii::IndexSet rot  = dealii::DoFTools::extract_boundary_dofs(dofs, mask, rotating);
    const dealii::IndexSet stat = dealii::DoFTools::extract_boundary_dofs(dofs, mask, stationary);
    std::map<dealii::types::global_dof_index, dealii::Point<2>> support;
    dealii::DoFTools::map_dofs_to_support_points(mapping, dofs, support);
    rotating_weights.clear();
    stationary_weights.clear();
    for (const auto i : owned)
    {
      const bool in_rot = rot.is_element(i), in_stat = stat.is_element(i);
      if (!in_rot && !in_stat)
        continue;
      const double r = arm(support.at(i));
      const double w = (in_rot && in_stat) ? 0.5 : 1.0;
      if (in_rot)
        rotating_weights[i] = w * r;
      if (in_stat)
        stationary_weights[i] = w * r;
    }
  }

  /**
   * @brief The moments of the reactions @p full times @p cell_factor (2 pi for the full ring):
   * {rotating, stationary}, summed over @p communicator.
   */
  template <typename VectorType>
  std::pair<double, double>
  moments(const VectorType &full, const double cell_factor, const MPI_Comm communicator) const
  {
    double rotating = 0.0, stationary = 0.0;
    for (const auto &[i, w] : rotating_weights)
      rotating += full(i) * w;
    for (const auto &[i, w] : stationary_weights)
      stationary += full(i) * w;
    return {cell_factor * dealii::Utilities::MPI::sum(rotating, communicator),
            cell_factor * dealii::Utilities::MPI::sum(stationary, communicator)};
  }

private:
  std::map<dealii::types::global_dof_index, double> rotating_weights, stationary_weights;
};


/**
 * @brief Face integrals over the rotating and the static boundaries: for every locally owned
 * boundary face with an id in @p rotating or @p stationary, @p face_sum (called with the
 * reinitialized FEFaceValues of Gauss order @p quadrature_points) returns that face's integral;
 * the sums times @p cell_factor over all ranks are returned as {rotating, stationary}.
 */
inline std::pair<double, double>
boundary_face_integrals(const dealii::Mapping<2>                   &mapping,
                        const dealii::DoFHandler<2>                &dofs,
                        const unsigned int                          quadrature_points,
                        const std::set<dealii::types::boundary_id> &rotating,
                        const std::set<dealii::types::boundary_id> &stationary,
                        const double                                cell_factor,
                        const std::function<double(const dealii::FEFaceValues<2> &)> &face_sum,
                        const MPI_Comm                                                communicator)
{
  const dealii::QGauss<1> face_quadrature(quadrature_points);
  dealii::FEFaceValues<2> fv(mapping,
                             dofs.get_fe(),
                             face_quadrature,
                             dealii::update_values | dealii::update_gradients |
                                 dealii::update_quadrature_points | dealii::update_JxW_values |
                                 dealii::update_normal_vectors);
  double                  on_rotating = 0.0, on_stationary = 0.0;
  for (const auto &cell : dofs.active_cell_iterators())
    if (cell->is_locally_owned())
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary())
        {
          const auto id     = cell->face(f)->boundary_id();
          const bool is_rot = rotating.count(id) > 0, is_stat = stationary.count(id) > 0;
          if (!is_rot && !is_stat)
            continue;
          fv.reinit(cell, f);
          const double sum = face_sum(fv);
          (is_rot ? on_rotating : on_stationary) += cell_factor * sum;
        }
  return {dealii::Utilities::MPI::sum(on_rotating, communicator),
          dealii::Utilities::MPI::sum(on_stationary, communicator)};
}
} // namespace granflow::solver
