#pragma once

#include <string>
#include <vector>

namespace dealii
{
class ParameterHandler;
}

namespace granflow::migration
{
/** @brief Which cell the liquid migrates in. */
enum class Geometry
{
  planar, ///< linear split-bottom cell (Fig. 6.1): x across the split, z up, periodic y
  ring    ///< split-bottom ring cell: r-z half plane, all integrals r-weighted
};

/** @brief Where the shear-rate field of Eq. 6.1 comes from. */
enum class ShearRateSource
{
  prescribed,      ///< Gaussian band with W(z) from Eq. 2.34 (Sec. 6.2.3)
  constant,        ///< gdot = const everywhere (verification: plain diffusion)
  shear_band_file, ///< Gaussian band from R_c, W, B per height of a `granflow solve` shear_band.csv
  solve            ///< run `granflow solve` on a given parameter file first, then as above
};

/** @brief Which transport equation is integrated. */
enum class Equation
{
  full,     ///< dQ/dt = D_liq lap(gdot Q) (Eq. 6.1, or Eq. 6.3 with the 1D reduction)
  drift,    ///< drift part of Eq. 6.5 only (Eq. 6.6-6.8): dQ/dt = div(Q grad(D) / 2)
  diffusion ///< diffusion part of Eq. 6.5 only (Eq. 6.14): dQ/dt = div(sqrt(D) grad(sqrt(D) Q))
};

/** @brief Spatial model. */
enum class Reduction
{
  none,   ///< 2D x-z (r-z) field, Eq. 6.1
  one_dim ///< x (r) only, one independent problem per front height, Eq. 6.3
};

/** @brief Initial liquid field. */
enum class InitialCondition
{
  uniform,       ///< Q = Q_0 (as the DEM: liquid spread evenly before shearing)
  gaussian_pulse ///< Q = Q_0 + A exp(-|x - x_0|^2 / (2 sigma_0^2)) (verification)
};



/**
 * @brief Everything `granflow migrate` reads (sections Cell, Shear band, Migration, Time, Mesh,
 * Output). SI units.
 */
struct MigrationParameters
{
  // Cell
  Geometry geometry     = Geometry::planar;
  double   width        = 30 * 2.2e-3; ///< L_x [m], planar: -L_x/2 < x < L_x/2
  double   height       = 8 * 2.2e-3;  ///< H [m]
  double   inner_radius = 0.0147;      ///< R_i [m], ring
  double   outer_radius = 0.110;       ///< R_o [m], ring
  double   split_radius = 0.085;       ///< R_s [m], ring

  // Shear band
  ShearRateSource source              = ShearRateSource::prescribed;
  double          velocity_jump       = 0.036 * 0.14832397; ///< v [m/s] (planar)
  double          rotation_frequency  = 0.01;               ///< f [rev/s] (ring)
  double          top_width           = 4 * 2.2e-3;         ///< W_top [m], Eq. 2.34
  double          width_exponent      = 0.6;                ///< beta, Eq. 2.34
  double          minimum_width       = 0.5 * 2.2e-3;       ///< W floor near z = 0 [m]
  double          top_centre          = 0.07;               ///< R_c(H) [m], ring prescribed
  double          constant_shear_rate = 1.0;                ///< [1/s]
  std::string     shear_band_file;
  std::string     flow_parameter_file;

  // Migration
  Equation         equation               = Equation::full;
  Reduction        reduction              = Reduction::none;
  double           liquid_diffusivity     = 2e-5; ///< D_liq [m^2] (Sec. 6.3.1)
  double           initial_density        = 0.01; ///< Q_0 [-]
  InitialCondition initial_condition      = InitialCondition::uniform;
  double           pulse_amplitude        = 0.01;   ///< A [-]
  double           pulse_width            = 2.2e-3; ///< sigma_0 [m]
  double           pulse_x                = 0.0;    ///< x_0 [m]
  double           pulse_z                = -1.0;   ///< z_0 [m]; < 0: uniform in z
  double           conservation_tolerance = 1e-12;

  // Time
  double end_time        = 200.0; ///< [s]
  double time_step       = 0.1;   ///< [s]
  double output_interval = 5.0;   ///< [s]

  // Mesh
  unsigned int cells_across   = 120;
  unsigned int cells_vertical = 32;
  unsigned int degree         = 1;

  // Output
  std::string         directory = "output/migrate";
  std::vector<double> front_heights{0.0088, 0.0132};
  unsigned int        samples_across = 1200;
  bool                write_fields   = true;
  unsigned int        fields_every   = 4; ///< fields at every k-th output time
  bool                plot           = true;
  bool                quiet          = false;

  /** @brief Declare all sections. */
  static void declare_parameters(dealii::ParameterHandler &prm);
  /** @brief Read all sections; range checks throw InputError naming 'Section/Name'. */
  void parse_parameters(dealii::ParameterHandler &prm);
  /** @brief The range checks of parse_parameters() (also for programmatic use). */
  void validate() const;

  /** @brief Number of time steps (End time / Time step, rounded). */
  unsigned int n_steps() const;
  /** @brief Time steps between two outputs (>= 1). */
  unsigned int steps_per_output() const;
  /** @brief Lowest and highest x (r) of the cell. */
  double x_min() const;
  double x_max() const;
};

/** @brief Parameter-file spelling of the enums (for summary.json and messages). */
std::string to_string(Geometry g);
std::string to_string(ShearRateSource s);
std::string to_string(Equation e);
std::string to_string(Reduction r);
} // namespace granflow::migration
