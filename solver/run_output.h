#pragma once

#include "solver/flow_solver.h"

#include "core/run_directory.h"
#include "rheology/rheology_parameters.h"
#include "rheology/shear_viscosity.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace granflow::solver
{
/**
 * @brief Lithostatic pressure p(z) = g rho_p int_z^H phi dz' (App. A): exact for a constant
 * volume fraction, p = rho_p g phi (H - z), or tabulated on a fine table in z (a laterally
 * averaged phi(z) of the volume-fraction closure, which set_volume_fraction() updates).
 */
class LithostaticPressure
{
public:
  /** @brief How p(z) is evaluated. */
  enum class Representation
  {
    exact,    ///< rho_p g phi (H - z)
    tabulated ///< trapezoidal integral of phi(z) on n intervals, linear in between
  };

  LithostaticPressure(const rheology::Material &material,
                      double                    H,
                      double                    phi,
                      Representation            representation,
                      unsigned int              n = 400);

  /** @brief p(z) [Pa]; 0 above the free surface. */
  double operator()(double z) const;

  /** @brief A new volume-fraction table phi(z_k), z_k = H k / n (tabulated only). */
  void set_volume_fraction(const std::vector<double> &new_phi);

  /** @brief The table intervals n. */
  unsigned int n_intervals() const { return phi.size() - 1; }

  /** @brief p(0) [Pa]. */
  double bottom() const { return (*this)(0.0); }

private:
  void integrate();

  double              H, rho_g;
  Representation      representation;
  std::vector<double> phi, p;
};



/**
 * @brief Derived fields of the local rheology for ParaView (DESIGN 3.3): a velocity measure
 * (omega of the ring, v_y / v of the planar cell), gdot, p, mu and its five factors, eta_s, I,
 * p*, p_g*, Bo, phi; the field names are get_names().
 */
class LocalRheologyFields : public dealii::DataPostprocessor<2>
{
public:
  /** @brief The first field from the point, the unknown (u_theta or v_y) and its gradient
   * (the gradient gives the limit on the axis r = 0 of a disk cell). */
  using VelocityMeasure =
      std::function<double(const dealii::Point<2> &, double, const dealii::Tensor<1, 2> &)>;
  /** @brief gdot (Eq. 2.4) from the point, the unknown and its gradient. */
  using StrainRate =
      std::function<double(const dealii::Point<2> &, double, const dealii::Tensor<1, 2> &)>;

  LocalRheologyFields(const rheology::ShearViscosity     &viscosity,
                      const rheology::RheologyParameters &rheology,
                      std::function<double(double)>       pressure,
                      std::string                         velocity_name,
                      VelocityMeasure                     velocity,
                      StrainRate                          strain_rate);

  std::vector<std::string> get_names() const override;
  std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>
                      get_data_component_interpretation() const override;
  dealii::UpdateFlags get_needed_update_flags() const override;
  void                evaluate_scalar_field(const dealii::DataPostprocessorInputs::Scalar<2> &in,
                                            std::vector<dealii::Vector<double>>              &out) const override;

private:
  const rheology::ShearViscosity     &viscosity;
  const rheology::RheologyParameters &rheology;
  std::function<double(double)>       pressure;
  std::string                         velocity_name;
  VelocityMeasure                     velocity;
  StrainRate                          strain_rate;
};



/**
 * @brief convergence.csv of a continuation-Newton solve: one line per Picard or Newton step.
 */
std::string convergence_csv(const SolveStatistics &stats);

/**
 * @brief Remove the result files of an earlier run from @p dir (summary.json, shear_band.csv,
 * convergence.csv, omega_*.csv, failed_convergence.csv, band.png, solution*), so that a failed
 * run leaves none that look valid. Collective.
 */
void remove_old_results(const RunDirectory &dir, MPI_Comm comm);

/**
 * @brief After a failed solve: failed_convergence.csv = @p history_csv (rank 0) and the staged
 * results moved into @p output. Collective.
 */
void record_failed_run(const RunDirectory &output,
                       const RunDirectory &staging,
                       const std::string  &history_csv,
                       MPI_Comm            comm);

/**
 * @brief The field files of @p data_out (patches built): NAME.<rank>.vtu, NAME.pvtu and, with
 * @p hdf5, NAME.h5 + NAME.xdmf, NAME = @p name. Collective.
 */
void write_field_files(dealii::DataOut<2> &data_out,
                       const RunDirectory &dir,
                       bool                hdf5,
                       MPI_Comm            comm,
                       const std::string  &name = "solution");

/**
 * @brief summary.json entry timings_s: the wall times [s] of the sections "assembly", "linear
 * solve" and "output" of @p timings (0 for a section never entered).
 */
void add_timings(nlohmann::json &summary, const dealii::TimerOutput &timings);

/** @brief The linear-algebra entries of summary.json (package and solver type). */
void add_linear_algebra(nlohmann::json &summary, const std::string &linear_solver);
} // namespace granflow::solver
