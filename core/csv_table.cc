#include "csv_table.h"

#include "input_error.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace granflow
{
namespace
{
std::vector<std::string> split_fields(const std::string &line)
{
  std::vector<std::string> fields;
  std::string              field;
  std::istringstream       in(line);
  while (std::getline(in, field, ','))
  {
    const auto b = field.find_first_not_of(" \t\r");
    const auto e = field.find_last_not_of(" \t\r");
    fields.push_back(b == std::string::npos ? "" : field.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',')
    fields.emplace_back();
  return fields;
}
} // namespace



CsvTable::CsvTable(std::vector<std::string> column_names)
    : names(std::move(column_names))
    , data(names.size())
{
  for (std::size_t i = 0; i < names.size(); ++i)
    index[names[i]] = i;
}



CsvTable CsvTable::read(const std::string &path, const ReadOptions &options)
{
  std::ifstream in(path);
  if (!in)
    throw InputError("Cannot open table '" + path + "'.");
  CsvTable    table;
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line))
  {
    ++line_number;
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos)
      continue;
    auto fields = split_fields(line);
    if (table.names.empty())
    {
      if (options.lower_case_names)
        for (auto &name : fields)
          std::transform(name.begin(),
                         name.end(),
                         name.begin(),
                         [](const unsigned char ch) { return std::tolower(ch); });
      table = CsvTable(fields);
      continue;
    }
    if (options.allow_extra_fields && fields.size() > table.names.size())
      fields.resize(table.names.size());
    if (fields.size() != table.names.size())
      throw InputError("Table '" + path + "', line " + std::to_string(line_number) + ": " +
                       std::to_string(fields.size()) + " fields, the header has " +
                       std::to_string(table.names.size()) + ".");
    table.add_text_row(fields);
    table.lines.back() = line_number;
  }
  if (table.names.empty())
    throw InputError("Table '" + path + "' has no header line.");
  table.origin = path;
  return table;
}



bool CsvTable::has_column(const std::string &name) const
{
  return index.count(name) > 0;
}



const std::vector<std::string> &CsvTable::text_column(const std::string &name) const
{
  const auto it = index.find(name);
  if (it == index.end())
    throw InputError("Table '" + (origin.empty() ? std::string("(in memory)") : origin) +
                     "' has no column '" + name + "'.");
  return data[it->second];
}



std::vector<double> CsvTable::column(const std::string &name) const
{
  const auto         &fields = text_column(name);
  std::vector<double> values;
  values.reserve(fields.size());
  for (std::size_t r = 0; r < fields.size(); ++r)
  {
    const std::string &f     = fields[r];
    char              *end   = nullptr;
    const double       value = std::strtod(f.c_str(), &end);
    if (f.empty() || end == f.c_str() || *end != '\0')
      throw InputError("Table '" + (origin.empty() ? std::string("(in memory)") : origin) +
                       "', row " + std::to_string(r + 1) + ", column '" + name + "': '" + f +
                       "' is not a number.");
    values.push_back(value);
  }
  return values;
}



void CsvTable::add_row(const std::vector<double> &values)
{
  std::vector<std::string> fields;
  for (const double v : values)
  {
    if (std::isnan(v))
    {
      fields.push_back("nan");
      continue;
    }
    // Shortest of 15 or 17 digits that reads back exactly: 0.04 stays "0.04".
    std::ostringstream s;
    s << std::setprecision(15) << v;
    if (std::strtod(s.str().c_str(), nullptr) != v)
    {
      s.str("");
      s << std::setprecision(std::numeric_limits<double>::max_digits10) << v;
    }
    fields.push_back(s.str());
  }
  add_text_row(fields);
}



void CsvTable::add_text_row(const std::vector<std::string> &fields)
{
  if (fields.size() != names.size())
    throw std::invalid_argument("CsvTable: " + std::to_string(fields.size()) + " fields for " +
                                std::to_string(names.size()) + " columns");
  for (std::size_t i = 0; i < fields.size(); ++i)
    data[i].push_back(fields[i]);
  lines.push_back(0);
}



std::string CsvTable::to_string(const std::vector<std::string> &comments) const
{
  std::ostringstream out;
  for (const auto &c : comments)
    out << "# " << c << "\n";
  for (std::size_t i = 0; i < names.size(); ++i)
    out << (i ? "," : "") << names[i];
  out << "\n";
  for (std::size_t r = 0; r < n_rows(); ++r)
  {
    for (std::size_t i = 0; i < names.size(); ++i)
      out << (i ? "," : "") << data[i][r];
    out << "\n";
  }
  return out.str();
}



bool parse_finite_number(const std::string &field, double &value)
{
  if (field.empty())
    return false;
  char *end = nullptr;
  value     = std::strtod(field.c_str(), &end);
  return end == field.c_str() + field.size() && std::isfinite(value);
}
} // namespace granflow
