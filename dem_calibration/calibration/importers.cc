#include "dem_calibration/calibration/importers.h"

#include "core/input_error.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace granflow::calibration
{
namespace
{
using dem::Vec3;

// One block of a LAMMPS text dump (atoms or local entries).
struct DumpBlock
{
  std::uint64_t                    step = 0;
  std::optional<double>            time;
  std::array<double, 3>            low{}, high{};
  std::array<bool, 3>              periodic{};
  std::vector<std::string>         columns;
  std::vector<std::vector<double>> rows;

  int column(const std::string &name) const
  {
    const auto it = std::find(columns.begin(), columns.end(), name);
    return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
  }
};



std::vector<std::string> words(const std::string &line)
{
  std::istringstream       in(line);
  std::vector<std::string> w;
  std::string              s;
  while (in >> s)
    w.push_back(s);
  return w;
}



[[noreturn]] void malformed(const std::string &file, std::size_t line, const std::string &what)
{
  throw InputError("'" + file + "' line " + std::to_string(line) + ": " + what);
}



// Read the next block; false at the end of the file.
bool read_block(std::istream &in, const std::string &file, std::size_t &line_no, DumpBlock &b)
{
  b = DumpBlock();
  std::string line;
  std::size_t count    = 0;
  bool        have_any = false;
  while (std::getline(in, line))
  {
    ++line_no;
    if (line.rfind("ITEM:", 0) != 0)
    {
      if (line.find_first_not_of(" \t\r") == std::string::npos)
        continue;
      malformed(file, line_no, "expected an 'ITEM:' line, found '" + line + "'");
    }
    have_any                    = true;
    const std::string it        = line.substr(5);
    auto              next_line = [&]()
    {
      if (!std::getline(in, line))
        malformed(file, line_no, "unexpected end of file after '" + it + "'");
      ++line_no;
      return line;
    };
    if (it.find("TIMESTEP") != std::string::npos)
      b.step = std::stoull(next_line());
    else if (it.find("TIME") != std::string::npos)
      b.time = std::stod(next_line());
    else if (it.find("NUMBER OF") != std::string::npos)
      count = std::stoull(next_line());
    else if (it.find("BOX BOUNDS") != std::string::npos)
    {
      const auto flags = words(it.substr(it.find("BOX BOUNDS") + 10));
      for (int d = 0; d < 3; ++d)
      {
        const auto w = words(next_line());
        if (w.size() < 2)
          malformed(file, line_no, "box bounds need two numbers");
        b.low[d]      = std::stod(w[0]);
        b.high[d]     = std::stod(w[1]);
        b.periodic[d] = flags.size() > static_cast<std::size_t>(d) && flags[d] == "pp";
      }
    }
    else if (it.find("ATOMS") != std::string::npos || it.find("ENTRIES") != std::string::npos)
    {
      const auto head = words(it);
      b.columns.assign(head.begin() + 1, head.end());
      b.rows.reserve(count);
      for (std::size_t k = 0; k < count; ++k)
      {
        const auto          w = words(next_line());
        std::vector<double> row;
        if (w.size() != b.columns.size())
          malformed(file,
                    line_no,
                    std::to_string(w.size()) + " values for " + std::to_string(b.columns.size()) +
                        " columns");
        for (const auto &x : w)
          row.push_back(std::stod(x));
        b.rows.push_back(std::move(row));
      }
      return true;
    }
  }
  if (have_any)
    malformed(file, line_no, "block without an ATOMS/ENTRIES section");
  return false;
}



Vec3 sub(const Vec3 &a, const Vec3 &b)
{
  return {{a[0] - b[0], a[1] - b[1], a[2] - b[2]}};
}
double norm(const Vec3 &a)
{
  return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}



void add_contact(dem::Snapshot &s,
                 std::int64_t   i,
                 std::int64_t   j,
                 const Vec3    &cp,
                 const Vec3    &f,
                 const Vec3    &b,
                 double         overlap)
{
  s.contact_i.push_back(i);
  s.contact_j.push_back(j);
  s.contact_point.push_back(cp);
  s.force.push_back(f);
  s.branch.push_back(b);
  s.overlap.push_back(overlap);
  s.bridge_volume.push_back(0.0);
  s.wet.push_back(0);
}



void push_particle(dem::Snapshot &s,
                   std::int64_t   id,
                   const Vec3    &x,
                   const Vec3    &v,
                   const Vec3    &w,
                   double         radius,
                   double         mass,
                   bool           fixed)
{
  s.id.push_back(id);
  s.position.push_back(x);
  s.velocity.push_back(v);
  s.angular_velocity.push_back(w);
  s.radius.push_back(radius);
  s.mass.push_back(mass);
  s.film_volume.push_back(0.0);
  s.flags.push_back(fixed ? dem::particle_flags::fixed : 0);
}
} // namespace



void read_lammps(const std::string      &particle_file,
                 const std::string      &contact_file,
                 const ImportOptions    &options,
                 const SnapshotCallback &callback)
{
  std::ifstream atoms(particle_file);
  if (!atoms)
    throw InputError("cannot open the LAMMPS particle dump '" + particle_file + "'.");
  std::ifstream local;
  if (!contact_file.empty())
  {
    local.open(contact_file);
    if (!local)
      throw InputError("cannot open the LAMMPS contact dump '" + contact_file + "'.");
  }
  const std::size_t n_columns = options.contact_columns.size();
  if (n_columns == 5 && !options.normal_force_only)
    throw InputError(
        "LAMMPS import: 'Input/Contact columns' names 5 columns (ids, fx fy fz): for LAMMPS' "
        "granular pair styles fx fy fz of compute pair/local are the normal force only, so the "
        "contact stress would miss friction. Add the tangential force (p1 p2 p3 of compute "
        "pair/local) as names 6-8, or set 'Input/Contact force = normal only' to accept that.");
  if (n_columns != 5 && n_columns != 8)
    throw InputError("LAMMPS import: 'Input/Contact columns' needs 8 names (id1, id2, the normal "
                     "force fx fy fz and the tangential force on atom 1), or 5 with 'Contact "
                     "force = normal only'; got " +
                     std::to_string(n_columns) + ".");
  if (!options.mean_velocity_columns.empty() && options.mean_velocity_columns.size() != 3)
    throw InputError("LAMMPS import: 'Input/Mean velocity columns' needs 3 names or none; got " +
                     std::to_string(options.mean_velocity_columns.size()) + ".");
  const bool    cylindrical_mean = options.mean_velocity_cylindrical;
  std::uint64_t previous_step    = 0;

  std::size_t line_a = 0, line_c = 0;
  DumpBlock   a, c;
  bool        have_c = false, c_done = contact_file.empty();
  while (read_block(atoms, particle_file, line_a, a))
  {
    auto col = [&](std::initializer_list<const char *> names)
    {
      for (const char *n : names)
        if (a.column(n) >= 0)
          return a.column(n);
      return -1;
    };
    const int cid = col({"id"}), ctype = col({"type"}), cx = col({"x"}), cy = col({"y"}),
              cz = col({"z"}), cvx = col({"vx"}), cvy = col({"vy"}), cvz = col({"vz"}),
              cwx = col({"omegax", "wx"}), cwy = col({"omegay", "wy"}), cwz = col({"omegaz", "wz"}),
              cr = col({"radius"}), cd = col({"diameter"}), cm = col({"mass"});
    if (cid < 0 || cx < 0 || cy < 0 || cz < 0 || (cr < 0 && cd < 0))
      throw InputError("'" + particle_file +
                       "': the ATOMS section needs columns id, x, y, z and "
                       "radius (or diameter); found: " +
                       [&]
                       {
                         std::string s;
                         for (const auto &n : a.columns)
                           s += n + " ";
                         return s;
                       }());
    int cmean[3] = {-1, -1, -1};
    for (std::size_t q = 0; q < options.mean_velocity_columns.size(); ++q)
      if ((cmean[q] = a.column(options.mean_velocity_columns[q])) < 0)
        throw InputError("'" + particle_file + "': no column '" + options.mean_velocity_columns[q] +
                         "' (parameter 'Input/Mean velocity columns').");
    dem::Snapshot s;
    s.geometry   = options.geometry;
    s.step       = a.step;
    s.time       = a.time ? *a.time : (options.time_step > 0 ? a.step * options.time_step : a.step);
    s.shear_time = s.time;
    std::map<std::int64_t, std::size_t> index;
    auto get = [](const std::vector<double> &row, int k) { return k >= 0 ? row[k] : 0.0; };
    for (const auto &row : a.rows)
    {
      const auto   id     = static_cast<std::int64_t>(row[cid]);
      const double radius = cr >= 0 ? row[cr] : 0.5 * row[cd];
      const double mass =
          cm >= 0 ? row[cm]
                  : options.geometry.particle_density * 4.0 / 3.0 * M_PI * std::pow(radius, 3);
      const int  type  = ctype >= 0 ? static_cast<int>(row[ctype]) : 1;
      const bool fixed = std::find(options.fixed_types.begin(), options.fixed_types.end(), type) !=
                         options.fixed_types.end();
      index[id] = s.n_particles();
      if (cmean[0] >= 0)
      {
        const double a0 = row[cmean[0]], a1 = row[cmean[1]], a2 = row[cmean[2]];
        if (cylindrical_mean)
        {
          const double r = std::hypot(row[cx], row[cy]);
          const double c = r > 0 ? row[cx] / r : 1.0, sn = r > 0 ? row[cy] / r : 0.0;
          s.mean_velocity.push_back({{c * a0 - sn * a1, sn * a0 + c * a1, a2}});
        }
        else
          s.mean_velocity.push_back({{a0, a1, a2}});
      }
      push_particle(s,
                    id,
                    {{row[cx], row[cy], row[cz]}},
                    {{get(row, cvx), get(row, cvy), get(row, cvz)}},
                    {{get(row, cwx), get(row, cwy), get(row, cwz)}},
                    radius,
                    mass,
                    fixed);
    }

    // The local dump block of the same step (contact dumps may start later or be sparser).
    while (!c_done && (!have_c || c.step < a.step))
    {
      have_c = read_block(local, contact_file, line_c, c);
      c_done = !have_c;
    }
    if (cmean[0] >= 0)
      s.mean_velocity_samples = a.step - previous_step;
    previous_step = a.step;
    if (have_c && c.step == a.step)
    {
      int k[8];
      for (std::size_t q = 0; q < n_columns; ++q)
      {
        k[q] = c.column(options.contact_columns[q]);
        if (k[q] < 0)
          throw InputError("'" + contact_file + "': no column '" + options.contact_columns[q] +
                           "' (parameter 'Input/Contact columns').");
      }
      for (const auto &row : c.rows)
      {
        const auto i  = static_cast<std::int64_t>(row[k[0]]),
                   j  = static_cast<std::int64_t>(row[k[1]]);
        const auto it = index.find(i), jt = index.find(j);
        if (it == index.end() || jt == index.end())
          throw InputError("'" + contact_file + "' step " + std::to_string(c.step) +
                           ": contact between unknown atoms " + std::to_string(i) + ", " +
                           std::to_string(j) + ".");
        Vec3 b = sub(s.position[it->second], s.position[jt->second]);
        for (int d = 0; d < 3; ++d)
          if (a.periodic[d])
          {
            const double L = a.high[d] - a.low[d];
            b[d] -= L * std::round(b[d] / L);
          }
        const double l = norm(b), ri = s.radius[it->second], rj = s.radius[jt->second];
        const double overlap = ri + rj - l;
        Vec3         force{{row[k[2]], row[k[3]], row[k[4]]}};
        if (n_columns == 8)
          for (int d = 0; d < 3; ++d)
            force[d] += row[k[5 + d]];
        // neighbour pairs within the cut-off that do not touch carry no force (dry LAMMPS)
        if (overlap <= 0 && force[0] == 0 && force[1] == 0 && force[2] == 0)
          continue;
        const double t  = l > 0 ? (ri - 0.5 * overlap) / l : 0.0;
        const Vec3  &xi = s.position[it->second];
        add_contact(
            s, i, j, {{xi[0] - t * b[0], xi[1] - t * b[1], xi[2] - t * b[2]}}, force, b, overlap);
      }
    }
    callback(s);
  }
}



void read_mercury(const std::string      &data_file,
                  const std::string      &fstat_file,
                  const ImportOptions    &options,
                  const SnapshotCallback &callback)
{
  std::ifstream data(data_file);
  if (!data)
    throw InputError("cannot open the MercuryDPM .data file '" + data_file + "'.");
  std::ifstream fstat;
  if (!fstat_file.empty())
  {
    fstat.open(fstat_file);
    if (!fstat)
      throw InputError("cannot open the MercuryDPM .fstat file '" + fstat_file + "'.");
  }

  // fstat blocks: time and contact rows.
  struct FstatBlock
  {
    double                           time = 0;
    std::vector<std::vector<double>> rows;
  };
  std::size_t fline = 0;
  std::string pending_header;
  bool        fstat_done = fstat_file.empty();
  auto        next_fstat = [&](FstatBlock &blk)
  {
    blk = FstatBlock();
    std::string line;
    bool        in_header = false, started = false;
    if (!pending_header.empty())
    {
      const auto w = words(pending_header.substr(1));
      blk.time     = w.empty() ? 0.0 : std::stod(w[0]);
      started = in_header = true;
      pending_header.clear();
    }
    std::streampos pos;
    while (true)
    {
      if (!std::getline(fstat, line))
        return started;
      ++fline;
      if (line.empty())
        continue;
      if (line[0] == '#')
      {
        if (started && !in_header)
        {
          pending_header = line; // the next block begins
          return true;
        }
        if (!started)
        {
          const auto w = words(line.substr(1));
          blk.time     = w.empty() ? 0.0 : std::stod(w[0]);
          started = in_header = true;
        }
        continue;
      }
      in_header    = false;
      started      = true;
      const auto w = words(line);
      if (w.size() != 16)
        malformed(fstat_file,
                  fline,
                  std::to_string(w.size()) +
                      " values; a contact line has 16 (time i j cx cy cz delta "
                      "deltat fn ft nx ny nz tx ty tz)");
      std::vector<double> row;
      for (const auto &x : w)
        row.push_back(std::stod(x));
      blk.rows.push_back(std::move(row));
    }
  };

  FstatBlock  fb;
  bool        have_fb = false;
  std::string line;
  std::size_t dline = 0;
  while (std::getline(data, line))
  {
    ++dline;
    const auto head = words(line);
    if (head.empty())
      continue;
    if (head.size() == 6)
      malformed(data_file, dline, "2D MercuryDPM data are not supported (3D header has 8 values)");
    if (head.size() != 8)
      malformed(data_file,
                dline,
                "expected the time-step header 'N time xmin ymin zmin xmax ymax "
                "zmax'");
    const auto    n    = static_cast<std::size_t>(std::stoull(head[0]));
    const double  time = std::stod(head[1]);
    dem::Snapshot s;
    s.geometry   = options.geometry;
    s.time       = time;
    s.shear_time = time;
    for (std::size_t k = 0; k < n; ++k)
    {
      if (!std::getline(data, line))
        malformed(data_file, dline, "unexpected end of file in a time step");
      ++dline;
      const auto w = words(line);
      if (w.size() != 14)
        malformed(data_file,
                  dline,
                  std::to_string(w.size()) + " values; a 3D particle line has 14 (x y z vx vy vz r "
                                             "alpha beta gamma wx wy wz info)");
      std::array<double, 14> v;
      for (int q = 0; q < 14; ++q)
        v[q] = std::stod(w[q]);
      const int  info  = static_cast<int>(v[13]);
      const bool fixed = std::find(options.fixed_types.begin(), options.fixed_types.end(), info) !=
                         options.fixed_types.end();
      push_particle(s,
                    static_cast<std::int64_t>(k),
                    {{v[0], v[1], v[2]}},
                    {{v[3], v[4], v[5]}},
                    {{v[10], v[11], v[12]}},
                    v[6],
                    options.geometry.particle_density * 4.0 / 3.0 * M_PI * std::pow(v[6], 3),
                    fixed);
    }

    // The fstat block of the same time.
    const double tol = 1e-9 * std::max(1.0, std::abs(time));
    while (!fstat_done && (!have_fb || fb.time < time - tol))
    {
      have_fb    = next_fstat(fb);
      fstat_done = !have_fb;
    }
    if (have_fb && std::abs(fb.time - time) <= tol)
    {
      std::set<std::pair<std::int64_t, std::int64_t>> seen;
      for (const auto &row : fb.rows)
      {
        const auto i = static_cast<std::int64_t>(row[1]), j = static_cast<std::int64_t>(row[2]);
        if (i < 0 || static_cast<std::size_t>(i) >= n ||
            (j >= 0 && static_cast<std::size_t>(j) >= n))
          throw InputError("'" + fstat_file + "' t = " + std::to_string(time) +
                           ": contact with an unknown particle index " + std::to_string(i) + ", " +
                           std::to_string(j) + ".");
        const Vec3   cp{{row[3], row[4], row[5]}};
        const double delta = row[6], fn = row[8], ft = row[9];
        Vec3         nv{{row[10], row[11], row[12]}}, tv{{row[13], row[14], row[15]}};
        const Vec3  &xi = s.position[i];
        if (j >= 0)
        {
          // Each pair is written once per side; keep one.
          if (!seen.insert({std::min(i, j), std::max(i, j)}).second)
            continue;
          const double l = s.radius[i] + s.radius[j] - delta;
          add_contact(s,
                      i,
                      j,
                      cp,
                      {{fn * nv[0] + ft * tv[0], fn * nv[1] + ft * tv[1], fn * nv[2] + ft * tv[2]}},
                      {{l * nv[0], l * nv[1], l * nv[2]}},
                      delta);
        }
        else
        {
          // Wall: orient n from the contact point to the particle (see the header).
          const Vec3 b = sub(xi, cp);
          if (nv[0] * b[0] + nv[1] * b[1] + nv[2] * b[2] < 0)
            for (int d = 0; d < 3; ++d)
              nv[d] = -nv[d], tv[d] = -tv[d];
          add_contact(s,
                      i,
                      j,
                      cp,
                      {{fn * nv[0] + ft * tv[0], fn * nv[1] + ft * tv[1], fn * nv[2] + ft * tv[2]}},
                      b,
                      delta);
        }
      }
    }
    callback(s);
  }
}
} // namespace granflow::calibration
