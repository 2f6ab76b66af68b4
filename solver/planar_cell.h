#pragma once

#include <deal.II/base/point.h>

namespace dealii
{
class ParameterHandler;
}

namespace granflow::solver
{
/**
 * @brief The linear (planar) split-bottom cell of thesis Ch. 6 (Fig. 6.1, Table 6.1): two 'L'
 * shapes sliding past each other along the split. x across the split (-L_x/2 < x < L_x/2), y along
 * it (periodic), z up (0 < z < H). The left 'L' (bottom x < 0 and the wall x = -L_x/2) moves with
 * v_y = -v/2, the right one with +v/2; the free surface z = H is flat and traction free. SI units,
 * defaults from Table 6.1 (d = 2.2 mm, g = 10 m/s^2).
 */
struct PlanarCellGeometry
{
  double width         = 30 * 2.2e-3;                 ///< L_x [m] = 30 d
  double height        = 8 * 2.2e-3;                  ///< H [m] = 8 d
  double wall_velocity = 0.036 * 0.14832396974191326; ///< v [m/s] = 0.036 sqrt(d g)

  /** @brief Declare `subsection Planar cell`. */
  static void declare_parameters(dealii::ParameterHandler &prm);
  /** @brief Read `subsection Planar cell`; throws InputError unless L_x, H, v > 0. */
  void parse_parameters(dealii::ParameterHandler &prm);
  /** @brief The range checks of parse_parameters(). */
  void validate() const;

  /** @brief Prescribed v_y at a wall or bottom point: sign(x) v/2, 0 at the split itself. */
  double wall_velocity_at(const dealii::Point<2> &x) const;
};
} // namespace granflow::solver
