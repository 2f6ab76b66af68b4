#pragma once

#include "dem_calibration/dem/vector3.h"

#include <cmath>
#include <cstdint>
#include <vector>

/**
 * @file
 * @brief What a DEM contact law is: three small classes, a normal law, a tangential law and an
 * adhesion law, bundled in ContactLaws and handed to the force loop (force_loop.h) as a template
 * argument. The loop is instantiated once for every combination the parameter file can select
 * (law_table.h), so a pair costs neither a virtual call nor a branch on the law.
 *
 * Every law is constructed once per force pass from the contact parameters and the time step:
 *   Law(const ContactParameters &c, double time_step);
 *
 * A normal law gives the repulsive normal force and the energy stored at overlap delta > 0:
 *   double force(double delta, double overlap_rate) const;   // f_n (N), > 0 pushes apart
 *   double energy(double delta) const;                       // elastic energy (J)
 *
 * A tangential law says whether it acts at all and, if so, updates the tangential spring (in the
 * tangent plane of the contact normal n, frame of the first particle) and returns the force:
 *   static constexpr bool active;
 *   V3 force(V3 &spring, const V3 &n, const V3 &tangential_velocity, double f_n) const;
 *   double energy(const V3 &spring) const;
 *
 * An adhesion law gives the attractive force magnitude (N, > 0 pulls together) while the pair
 * touches and across a gap S > 0; it may set or clear the `wet` bit and the bridge volume of
 * the pair, and queue liquid events (index of the pair in the neighbour list) for the serial
 * liquid redistribution after the force pass:
 *   double touching(PairContact &p, std::uint32_t pair, double r_a, double r_b, double r_sum,
 *                   BridgeEvents &events) const;
 *   double separated(PairContact &p, std::uint32_t pair, double gap, double r_a, double r_b,
 *                    double r_sum, BridgeEvents &events) const;
 * A pair that is neither touching nor wet is not evaluated; a law that never sets `wet`
 * therefore acts only in contact.
 *
 * Laws the parameter file selects also say by which name and when (law_table.h):
 *   static constexpr const char *name;                   // value of the selecting entry
 *   static bool selected_by(const ContactParameters &c);
 */
namespace granflow::dem
{
/** @brief Adhesive interaction between particles. */
enum class AdhesionModel
{
  /** @brief Dry: repulsion and friction only. */
  none,
  /** @brief Willett liquid bridge (DESIGN 3.5, Eqs. 5.1-5.3). */
  willett,
  /** @brief Linear irreversible adhesion (Eqs. 4.15-4.16). */
  linear
};

/**
 * @brief Contact law parameters (SI). Normal: f_n = k delta + gamma_o d(delta)/dt (Eq. 4.8);
 * tangential: linear history spring k_t with damping gamma_t and Coulomb limit
 * mu_p max(f_n, 0) (the repulsive normal force); no rolling resistance.
 */
struct ContactParameters
{
  /** @brief Normal stiffness k (N/m). */
  double normal_stiffness = 120;
  /** @brief Normal viscous damping gamma_o (kg/s). */
  double normal_damping = 0.5e-3;
  /** @brief Tangential stiffness k_t (N/m). */
  double tangential_stiffness = 120 * 2.0 / 7.0;
  /** @brief Tangential viscous damping gamma_t (kg/s). */
  double tangential_damping = 0;
  /** @brief Sliding friction coefficient mu_p. */
  double sliding_friction = 0.01;

  /** @brief The adhesion model. */
  AdhesionModel adhesion = AdhesionModel::none;
  /** @brief Surface tension sigma (N/m), Willett. */
  double surface_tension = 0.02;
  /** @brief Contact angle theta (rad), Willett. */
  double contact_angle = 20.0 * M_PI / 180.0;
  /** @brief Bridge volume V_b (m^3) of every bridge without liquid migration, Willett. */
  double bridge_volume = 75e-12;
  /** @brief Maximum adhesive force (f_a^max)_lin (N), linear model (Eq. 4.15). */
  double linear_max_force = 0;
  /** @brief Adhesive stiffness k_c (N/m), linear model (Eq. 4.15). */
  double linear_adhesive_stiffness = 0;

  /** @brief Liquid migration (Eqs. 5.4-5.6): bridge volumes from films; needs willett. */
  bool liquid_migration = false;
  /** @brief Bridge limit volume V_max = beta r_p^3 (m^3). */
  double max_bridge_volume = 40e-12;

  /** @brief Largest separation at which a bridge can still hold (m): S_c of the model. */
  double max_interaction_gap() const;
};

/** @brief One pair of the neighbour list with its contact history (what a law may change). */
struct PairContact
{
  std::uint32_t j;     ///< index of the second particle (id[i] < id[j])
  std::uint8_t  image; ///< periodic image code of j seen from i
  std::uint8_t  state; ///< bit 0: touching (spring active), bit 1: wet (bridge exists)
  std::uint16_t pad = 0;
  V3            spring; ///< tangential spring xi, in the frame of i
  double        bridge; ///< bridge volume (m^3)

  /** @brief The bits of state. */
  static constexpr std::uint8_t touching = 1, wet = 2;
};

/** @brief Liquid events of one force pass (pair indices), handled serially in pair order. */
struct BridgeEvents
{
  /** @brief Touching dry pairs that may form a bridge from their films (Eq. 5.4). */
  std::vector<std::uint32_t> formations;
  /** @brief Pairs whose bridge ruptured, and the volume each bridge held (Eq. 5.6). */
  std::vector<std::uint32_t> ruptures;
  std::vector<double>        rupture_volumes;
  void                       clear()
  {
    formations.clear();
    ruptures.clear();
    rupture_volumes.clear();
  }
};

/** @brief The three laws one force pass uses. */
template <class Normal, class Tangential, class Adhesion>
struct ContactLaws
{
  Normal     normal;
  Tangential tangential;
  Adhesion   adhesion;
};
} // namespace granflow::dem
