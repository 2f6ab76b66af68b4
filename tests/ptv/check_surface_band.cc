// Check a surface_band.csv written by `granflow ptv` against the truth of the synthetic data:
//   ptv_check_surface_band FILE R_c W slip f_e
// Each estimate must lie within 3 of its standard errors of the truth; exit code 0 if so.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace
{
std::vector<std::string> split(const std::string &line)
{
  std::vector<std::string> fields;
  std::stringstream        s(line);
  std::string              f;
  while (std::getline(s, f, ','))
    fields.push_back(f);
  return fields;
}
} // namespace

int main(int argc, char **argv)
{
  if (argc != 6)
  {
    std::cerr << "usage: ptv_check_surface_band FILE R_c W slip f_e\n";
    return 2;
  }
  std::ifstream in(argv[1]);
  std::string   header, row;
  // '#' lines (units) are comments
  const auto next = [&in](std::string &line)
  {
    while (std::getline(in, line))
      if (!line.empty() && line[0] != '#')
        return true;
    return false;
  };
  if (!next(header) || !next(row))
  {
    std::cerr << "cannot read header and one row from " << argv[1] << "\n";
    return 1;
  }
  const auto                         names = split(header), values = split(row);
  std::map<std::string, std::string> field;
  for (std::size_t i = 0; i < names.size() && i < values.size(); ++i)
    field[names[i]] = values[i];
  for (const char *c : {"source",
                        "R_c",
                        "R_c_error",
                        "W",
                        "W_error",
                        "slip",
                        "slip_error",
                        "f_e",
                        "f_e_error",
                        "n_tracks"})
    if (field.count(c) == 0)
    {
      std::cerr << "column " << c << " missing\n";
      return 1;
    }
  int         failures = 0;
  const char *params[] = {"R_c", "W", "slip", "f_e"};
  for (int k = 0; k < 4; ++k)
  {
    const std::string name  = params[k];
    const double      truth = std::atof(argv[2 + k]);
    const double      value = std::stod(field[name]);
    const double      se    = std::stod(field[name + "_error"]);
    const bool        ok    = se > 0.0 && std::abs(value - truth) < 3.0 * se;
    std::cout << name << " = " << value << " +- " << se << " (true " << truth << ", "
              << (value - truth) / se << " SE) " << (ok ? "ok" : "FAIL") << "\n";
    failures += ok ? 0 : 1;
  }
  std::cout << "source = " << field["source"] << ", n_tracks = " << field["n_tracks"] << "\n";
  return failures == 0 ? 0 : 1;
}
