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
  double       line_points_per_width = 8.0;
  bool         include_fixed         = false;

  double contact_stiffness = 120.0, surface_tension = 0.0, contact_angle_deg = 20.0;

  std::string output_directory = "cg_output";
  bool        write_vtk        = true;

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

/**
 * @brief Coarse-grain the snapshots selected by @p parameters (those with shear time in
 * [start, end]) and write cg_fields.csv, cg_fields.vtk, cg_summary.json (geometry, settings,
 * totals) and the parameter record into the output directory.
 * @throws granflow::InputError if no file matches or no snapshot lies in the window.
 */
CGRunResult run_coarse_graining(const CGRunParameters          &parameters,
                                const ParameterInput           &input,
                                const dealii::ParameterHandler &prm);

/** @brief Expand comma-separated glob patterns into a sorted list of existing files. */
std::vector<std::string> expand_file_patterns(const std::vector<std::string> &patterns);
} // namespace granflow::calibration
