#pragma once

#include "solver/flow_solver.h"
#include "solver/linear_algebra.h"
#include "solver/run_output.h"
#include "solver/shear_band.h"
#include "solver/solver_parameters.h"
#include "solver/swirl_solver.h"

#include <deal.II/base/point.h>
#include <deal.II/base/types.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/grid/tria.h>

#include <nlohmann/json.hpp>

#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace granflow::solver
{
struct SolveReport;

/**
 * @brief A split-bottom cell: everything about the domain that a flow model and the run driver
 * need, and nothing about the unknowns. The flow models (solver/model/) solve on it; the run
 * driver (solver/run.cc) samples and labels the results through it. Implementations: RingCell
 * (solver/cell/ring.cc, the axisymmetric cell of DESIGN 3.2) and PlanarCell
 * (solver/cell/planar.cc, the linear cell of Ch. 6); make_cell() picks one from 'Cell'.
 */
class Cell
{
public:
  virtual ~Cell() = default;

  /** @brief The 'Cell' value: "ring" or "planar". */
  virtual std::string name() const = 0;
  /** @brief One line for the console: the cell and its size. */
  virtual std::string description() const = 0;

  /** @brief r-z half plane with the r weight (axisymmetric) or the planar x-z section. */
  virtual SwirlSolver::CoordinateSystem coordinates() const = 0;
  /** @brief Volume weight of the half plane at @p x: r or 1. */
  double volume_weight(const dealii::Point<2> &x) const
  {
    return coordinates() == SwirlSolver::CoordinateSystem::axisymmetric ? x[0] : 1.0;
  }
  /** @brief The mesh step as a SwirlSolver::MeshGenerator: fills an empty triangulation
   * (boundary ids, refinements); copies what it needs, so it outlives the cell. */
  virtual SwirlSolver::MeshGenerator mesh_generator() const = 0;
  /** @brief The mesh step applied to the empty @p triangulation. */
  void make_mesh(dealii::Triangulation<2> &triangulation) const { mesh_generator()(triangulation); }
  /** @brief Whether the mesh has curved boundaries (fields are written with curved cells). */
  virtual bool curved() const = 0;

  /** @brief The prescribed out-of-plane velocity (u_theta or v_y) on the driven boundaries. */
  virtual std::function<double(const dealii::Point<2> &)> boundary_velocity() const = 0;
  /** @brief Boundaries with a prescribed velocity (the others are traction free). */
  virtual std::set<dealii::types::boundary_id> prescribed_boundaries() const = 0;
  /** @brief The moving ("rotating") prescribed boundaries, for the torques / wall forces. */
  virtual std::set<dealii::types::boundary_id> moving_boundaries() const = 0;
  /** @brief The static (or oppositely moving) prescribed boundaries. */
  virtual std::set<dealii::types::boundary_id> static_boundaries() const = 0;
  /** @brief The free surface. */
  virtual std::set<dealii::types::boundary_id> free_surface() const = 0;

  /** @brief Filling height H [m]. */
  virtual double height() const = 0;
  /** @brief Whether the volume-fraction closure can iterate p(z) on this cell. */
  virtual bool supports_volume_fraction_closure() const = 0;
  /** @brief The lithostatic pressure p(z) of the cell's height and volume fraction (App. A). */
  LithostaticPressure lithostatic_pressure(LithostaticPressure::Representation representation) const
  {
    return LithostaticPressure(parameters.rheology.material,
                               height(),
                               parameters.rheology.constant_volume_fraction,
                               representation);
  }

  /** @brief Name of the velocity unknown in the field files ("u_theta" or "v_y"). */
  virtual std::string velocity_name() const = 0;
  /** @brief The normalised velocity of the field files (omega or v_y / v) and its name. */
  virtual std::pair<std::string, LocalRheologyFields::VelocityMeasure>
  normalised_velocity() const = 0;
  /** @brief gdot (Eq. 2.4) from the point, the velocity and its gradient. */
  virtual LocalRheologyFields::StrainRate strain_rate() const = 0;

  /** @brief Where the band rows sample across the cell (r or x). */
  struct BandSamples
  {
    std::vector<double> across;    ///< the sample positions [m], a hair inside the walls
    double              lo  = 0.0; ///< the walls: the range of the band rule [m]
    double              hi  = 0.0;
    double              eps = 0.0; ///< the hair [m] (also below the free surface)
  };
  /** @brief @p n uniform sample positions between the walls of the cell. */
  virtual BandSamples band_samples(unsigned int n) const = 0;

  /**
   * @brief The shear-band rows: at the heights z = H k / n, k = 1..n (Output/Shear band
   * heights), the normalised velocity (omega or v_y / v) at the band_samples() (Output/Radial
   * samples) fitted with A + B erf((x - R_c)/W) (Eq. 2.28), the band rule, p(z) and I at the
   * centre from the strain_rate() (Eq. 2.4) there. Collective; every rank gets all rows.
   */
  std::vector<ShearBandRow> shear_bands(const dealii::DoFHandler<2>         &dofs,
                                        const dealii::Mapping<2>            &mapping,
                                        const LA::MPI::Vector               &velocity,
                                        const std::function<double(double)> &pressure,
                                        const rheology::ShearViscosity      &viscosity) const;
  /** @brief What R_c means in shear_band.csv (the band normalisation). */
  virtual std::string band_centre_note() const = 0;
  /**
   * @brief Velocity profiles for comparison and quick looks: file name -> CSV text (the ring:
   * omega_profiles.csv, omega_field.csv; none for the planar cell). Collective.
   */
  virtual std::map<std::string, std::string>
  velocity_profiles(const dealii::DoFHandler<2> &dofs,
                    const dealii::Mapping<2>    &mapping,
                    const LA::MPI::Vector       &velocity) const = 0;
  /**
   * @brief The cell's entries of summary.json: the labels of the boundary loads (torques or
   * wall forces), the geometry and the band centre at mid height and at the surface.
   */
  virtual void add_summary(nlohmann::json &summary, const SolveReport &report) const = 0;
  /** @brief The console line after a solve: the load and the band (after "converged in ..."). */
  virtual std::string result_text(const SolveReport &report) const = 0;

protected:
  explicit Cell(const SolverParameters &parameters)
      : parameters(parameters)
  {
  }
  const SolverParameters &parameters;
};



/**
 * @brief The cell of @p parameters ('Cell' = ring or planar); @p parameters must outlive it.
 */
std::unique_ptr<Cell> make_cell(const SolverParameters &parameters);

/** @brief The axisymmetric ring cell (solver/cell/ring.cc). */
std::unique_ptr<Cell> make_ring_cell(const SolverParameters &parameters);
/** @brief The planar cell of Ch. 6 (solver/cell/planar.cc). */
std::unique_ptr<Cell> make_planar_cell(const SolverParameters &parameters);
} // namespace granflow::solver
