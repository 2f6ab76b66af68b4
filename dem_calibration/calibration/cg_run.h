#pragma once

#include "core/parameter_input.h"
#include "dem_calibration/calibration/coarse_graining.h"
#include "dem_calibration/calibration/importers.h"

#include <string>
#include <vector>

namespace dealii
{
class ParameterHandler;
}

namespace granflow::calibration
{
/**
 * @brief Parameters of `granflow cg`: where the snapshots come from (granflow HDF5 snapshots,
 * LAMMPS/LIGGGHTS dumps or MercuryDPM output), the time window, the kernel and grid, the
 * material constants the snapshots do not carry, and the output directory.
 */
struct CGRunParameters
{
  /** @brief Input formats. */
  enum class Format
  {
    granflow,
    lammps,
    mercury
  };
  Format                   format = Format::granflow;
  std::vector<std::string> snapshot_files; ///< granflow: glob patterns of HDF5 snapshots
  std::string              particle_file;  ///< lammps dump / mercury .data
  std::string              contact_file;   ///< lammps local dump / mercury .fstat
  double                   start_time = 0.0, end_time = 1e30;
  ImportOptions            import; ///< geometry etc. for imported formats

  Kernel::Type kernel             = Kernel::Type::gaussian;
  double       width              = 1.0;
  bool         width_in_diameters = true;
  double       cutoff_widths      = 3.0;
  unsigned int n_r = 47, n_z = 47;
  double       r_min = 0, r_max = 0, z_min = 0, z_max = 0; ///< max <= min: from the geometry
  double       line_points_per_width  = 8.0;
  bool         include_fixed          = false;
  bool         time_averaged_velocity = true;

  double contact_stiffness = 120.0, surface_tension = 0.0, contact_angle_deg = 20.0;

  std::string output_directory = "output/cg";
  bool        write_vtk        = true;

  /** @name Liquid content over time (planar cell, Sec. 6.3) */
  ///@{
  /** @brief Length of the consecutive time windows of liquid_series.csv (s); 0: none. */
  double series_window = 0;
  /** @brief Heights of liquid_front.csv (m). */
  std::vector<double> front_heights;
  /** @brief Band centre x (m) for Eq. 6.2. */
  double band_centre = 0;
  /** @brief Q_0 of Eq. 6.2: "initial field" (Q(x, z) of the reference window, so wall layering is
   * no front) or "initial mean" (its mean over x at the height). */
  std::string front_reference = "initial field";
  /** @brief Q of Eq. 6.2: "liquid per volume" (films + bridges per m^3) or "liquid per particle"
   * (liquid carried per particle, CGNode::liquid_carried / number density, times the mean
   * number density of the row in the reference window: free of the packing-density noise of the
   * sheared band and of the film-to-bridge shift). */
  std::string front_quantity = "liquid per volume";
  /** @brief Average Q(centre + s) and Q(centre - s) before Eq. 6.2 (the cell is symmetric). */
  bool fold_sides = false;
  /** @brief Shear time (s) of the reference window: the first window whose mean time is at least
   * this is Q_0 (initial condition A turns the films into bridges in the first ~0.5 s). */
  double reference_time = 0;
  ///@}

  /** @brief Declare every entry (sections Input, Geometry, Coarse graining, Material, Output). */
  static void declare_parameters(dealii::ParameterHandler &prm);
  /** @brief Read them; cross-checks throw granflow::InputError naming the entry. */
  void parse_parameters(dealii::ParameterHandler &prm);

  /** @brief The CG settings for snapshots of @p geometry. */
  CGSettings settings(const dem::CellGeometry &geometry) const;
};

/** @brief Summary of a `granflow cg` run. */
struct CGRunResult
{
  CGFields          fields;
  dem::CellGeometry geometry;
  std::size_t       snapshots_read = 0;
};

/** @brief The liquid fields of one time window of a planar run (node order of Grid). */
struct WindowFields
{
  double              time        = 0; ///< mean shear time of the window's snapshots (s)
  std::size_t         n_snapshots = 0;
  Grid                grid;
  std::vector<double> films, bridges, carried, volume_fraction, number_density, omega;
};
/** @brief liquid_front.csv and liquid_profiles.csv (`t,z,x,Q`: the rows Eq. 6.2 is applied to). */
struct LiquidFrontTables
{
  std::string fronts, profiles;
};
/** @brief How liquid_front.csv turns the windows into Q(x) rows for Eq. 6.2. */
struct LiquidFrontOptions
{
  double band_centre     = 0;     ///< x of the band centre (m)
  bool   reference_field = true;  ///< Q_0(x) of the reference window, else its mean over x
  bool   per_particle    = false; ///< liquid per particle (times the mean number density)
  bool   fold_sides      = false; ///< average both sides of the centre first
  double reference_time  = 0;     ///< the first window at or after this time is Q_0 (s)
};
/** @brief The liquid fields of @p fields, at time @p time. */
WindowFields window_fields(const CGFields &fields, double time);
/** @brief liquid_series.csv:
 * `t,x,z,Q,liquid_films,liquid_bridges,liquid_carried,phi,number_density,omega,snapshots`. */
std::string liquid_series_csv(const std::vector<WindowFields> &windows);
/** @brief planar_band.csv: `z,R_c,W,A,B,fit_rms` (R_c: the band centre x), the erf fit of u_y / v_y
 * (x) per row. */
std::string planar_band_csv(const CGFields &averaged);
/**
 * @brief liquid_front.csv with the columns of `granflow migrate` (plus Q_0): Eq. 6.2 at each
 * height for each window; Q_0 from the reference window (its field or its mean over x at the
 * height, @p options); W from the erf fit of the time average @p averaged. Also the Q rows
 * themselves (liquid_profiles.csv).
 */
LiquidFrontTables liquid_front_tables(const std::vector<WindowFields> &windows,
                                      const CGFields                  &averaged,
                                      const std::vector<double>       &heights,
                                      const LiquidFrontOptions        &options);

/**
 * @brief Coarse-grain the snapshots selected by @p parameters (those with shear time in
 * [start, end]) and write cg_fields.csv, cg_fields.vti, cg_summary.json (geometry, settings,
 * totals) and the parameter record into the output directory.
 * @throws granflow::InputError if no file matches or no snapshot lies in the window.
 */
CGRunResult run_coarse_graining(const CGRunParameters          &parameters,
                                const ParameterInput           &input,
                                const dealii::ParameterHandler &prm);

/** @brief Expand comma-separated glob patterns into a sorted list of existing files. */
std::vector<std::string> expand_file_patterns(const std::vector<std::string> &patterns);
} // namespace granflow::calibration
