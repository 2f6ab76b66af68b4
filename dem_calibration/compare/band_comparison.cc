#include "dem_calibration/compare/band_comparison.h"

#include "core/input_error.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

namespace granflow::compare
{
namespace
{
const double nan = std::numeric_limits<double>::quiet_NaN();

nlohmann::json number_or_null(const double x)
{
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}
} // namespace



std::vector<SurfaceBand> read_surface_bands(const std::string &path, const double H)
{
  const CsvTable           table = CsvTable::read(path);
  std::vector<SurfaceBand> bands;
  auto                     optional_column = [&](const std::string &name) {
    return table.has_column(name) ? table.column(name) : std::vector<double>(table.n_rows(), nan);
  };
  if (table.has_column("R_c") && table.has_column("W"))
  {
    const auto R_c = table.column("R_c"), W = table.column("W");
    const auto R_c_error = optional_column("R_c_error"), W_error = optional_column("W_error");
    for (std::size_t i = 0; i < table.n_rows(); ++i)
    {
      const std::string source =
          table.has_column("source") ? table.text_column("source")[i] : std::string("experiment");
      bands.push_back({source, R_c[i], W[i], R_c_error[i], W_error[i]});
    }
  }
  else if (table.has_column("H_mm") && table.has_column("R_c_mm") && table.has_column("W_mm"))
  {
    const auto H_mm = table.column("H_mm"), R_c = table.column("R_c_mm"), W = table.column("W_mm");
    for (std::size_t i = 0; i < table.n_rows(); ++i)
      if (std::abs(H_mm[i] * 1e-3 - H) <= 0.5e-3)
      {
        std::string label = table.has_column("series") ? table.text_column("series")[i] : "";
        if (table.has_column("source"))
          label += (label.empty() ? "" : " ") + table.text_column("source")[i];
        bands.push_back(
            {label.empty() ? "experiment" : label, R_c[i] * 1e-3, W[i] * 1e-3, nan, nan});
      }
    if (bands.empty())
      throw InputError("Experiment table '" + path +
                       "' has no row with H_mm within 0.5 mm of "
                       "the continuum filling height " +
                       std::to_string(H * 1e3) + " mm.");
  }
  else
    throw InputError("Experiment file '" + path +
                     "' needs columns R_c,W (m; a granflow ptv surface_band.csv) or "
                     "H_mm,R_c_mm,W_mm (a reference table).");
  return bands;
}



BandComparison compare_bands(const BandTable                &continuum,
                             const std::optional<BandTable> &dem,
                             const std::vector<SurfaceBand> &experiment,
                             const std::optional<double>    &torque_continuum,
                             const std::optional<double>    &torque_dem)
{
  BandComparison result;
  result.table   = CsvTable({"z",
                             "R_c_continuum",
                             "W_continuum",
                             "R_c_dem",
                             "W_dem",
                             "R_c_error_dem",
                             "W_error_dem",
                             "dR_c",
                             "dW",
                             "W_relative_error"});
  double max_abs = 0.0, sum_sq = 0.0, sum_rel = 0.0;
  int    n_compared = 0;
  for (std::size_t i = 0; i < continuum.size(); ++i)
  {
    const double z   = continuum.z[i];
    double       R_d = nan, W_d = nan, eR = nan, eW = nan;
    if (dem)
    {
      R_d = dem->R_c_at(z);
      W_d = dem->W_at(z);
      eR  = dem->R_c_error_at(z);
      eW  = dem->W_error_at(z);
      if (!std::isfinite(R_d))
        continue; // outside the DEM's height range: no common height
    }
    const double dR  = continuum.R_c[i] - R_d;
    const double dW  = continuum.W[i] - W_d;
    const double rel = std::abs(dW) / W_d;
    result.table.add_row({z, continuum.R_c[i], continuum.W[i], R_d, W_d, eR, eW, dR, dW, rel});
    if (dem)
    {
      max_abs = std::max(max_abs, std::abs(dR));
      sum_sq += dR * dR;
      sum_rel += rel;
      ++n_compared;
    }
  }

  nlohmann::json &s = result.summary;
  s["continuum"]    = {{"n_heights", continuum.size()},
                       {"z_surface", continuum.z_max()},
                       {"R_c_surface", continuum.R_c.back()},
                       {"W_surface", continuum.W.back()}};
  if (dem)
  {
    if (n_compared == 0)
      throw InputError("The continuum and DEM band tables have no height in common (continuum z "
                       "in [" +
                       std::to_string(continuum.z_min()) + ", " +
                       std::to_string(continuum.z_max()) + "] m, DEM z in [" +
                       std::to_string(dem->z_min()) + ", " + std::to_string(dem->z_max()) +
                       "] m).");
    s["dem"]                       = {{"n_heights", dem->size()},
                                      {"z_surface", dem->z_max()},
                                      {"R_c_surface", dem->R_c.back()},
                                      {"W_surface", dem->W.back()}};
    s["n_common_heights"]          = n_compared;
    s["max_abs_dR_c_m"]            = max_abs;
    s["rms_dR_c_m"]                = std::sqrt(sum_sq / n_compared);
    s["mean_relative_width_error"] = sum_rel / n_compared;
  }
  s["torque_continuum_Nm"] = torque_continuum ? nlohmann::json(*torque_continuum) : nullptr;
  s["torque_dem_Nm"]       = torque_dem ? nlohmann::json(*torque_dem) : nullptr;
  s["torque_ratio_continuum_over_dem"] =
      (torque_continuum && torque_dem && *torque_dem != 0.0)
          ? nlohmann::json(std::abs(*torque_continuum) / std::abs(*torque_dem))
          : nlohmann::json(nullptr);

  nlohmann::json exp = nlohmann::json::array();
  for (const auto &band : experiment)
    exp.push_back({{"label", band.label},
                   {"R_c", band.R_c},
                   {"W", band.W},
                   {"R_c_error", number_or_null(band.R_c_error)},
                   {"W_error", number_or_null(band.W_error)},
                   {"dR_c_continuum", continuum.R_c.back() - band.R_c},
                   {"W_relative_error_continuum", std::abs(continuum.W.back() - band.W) / band.W}});
  s["experiment"] = exp;
  return result;
}



std::optional<double> read_torque(const std::string &directory)
{
  for (const char *name : {"summary.json", "calibration.json"})
  {
    const auto    path = std::filesystem::path(directory) / name;
    std::ifstream in(path);
    if (!in)
      continue;
    try
    {
      const auto json = nlohmann::json::parse(in);
      if (json.contains("torque_rotating_Nm") && json["torque_rotating_Nm"].is_number())
        return json["torque_rotating_Nm"].get<double>();
    }
    catch (const nlohmann::json::exception &e)
    {
      throw InputError("Cannot parse '" + path.string() + "': " + e.what());
    }
  }
  return std::nullopt;
}



DemTorque read_dem_torque(const std::string &directory, const double start_time)
{
  const std::string path  = (std::filesystem::path(directory) / "torque.csv").string();
  const CsvTable    table = CsvTable::read(path);
  const auto        t     = table.column("shear_time");
  const auto        T     = table.column("torque_rotating_full_cell");
  double            t_end = 0.0;
  for (const double x : t)
    if (std::isfinite(x))
      t_end = std::max(t_end, x);
  DemTorque result;
  result.start_s = start_time < 0.0 ? 0.5 * t_end : start_time;
  result.end_s   = t_end;
  double sum     = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= result.start_s && std::isfinite(T[i]))
    {
      sum += std::abs(T[i]);
      ++result.n_rows;
    }
  if (result.n_rows == 0)
    throw InputError(
        "'" + path + "' has no row with shear_time >= " + std::to_string(result.start_s) +
        " s (the run sheared for " + std::to_string(t_end) + " s); lower the torque start time.");
  result.torque_Nm = sum / result.n_rows;
  return result;
}
} // namespace granflow::compare
