#include "dem_calibration/dem/snapshot.h"

#include "core/atomic_file.h"

#include "core/input_error.h"

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <unistd.h>
#include <utility>

namespace granflow::dem
{
void Snapshot::resize_particles(const std::size_t n)
{
  id.resize(n);
  position.resize(n);
  velocity.resize(n);
  angular_velocity.resize(n);
  radius.resize(n);
  mass.resize(n);
  film_volume.resize(n);
  flags.resize(n);
}



void Snapshot::resize_contacts(const std::size_t n)
{
  contact_i.resize(n);
  contact_j.resize(n);
  contact_point.resize(n);
  force.resize(n);
  branch.resize(n);
  overlap.resize(n);
  bridge_volume.resize(n);
  wet.resize(n);
}



namespace
{
constexpr const char *format_name    = "granflow-dem-snapshot";
constexpr int         format_version = 1;

// The CellGeometry numbers every snapshot has, as root attributes in this order (the type is a
// string attribute, split_velocity is optional).
const std::vector<std::pair<const char *, double CellGeometry::*>> geometry_attributes{
    {"R_i", &CellGeometry::inner_radius},
    {"R_s", &CellGeometry::split_radius},
    {"R_o", &CellGeometry::outer_radius},
    {"H", &CellGeometry::fill_height},
    {"wedge_angle", &CellGeometry::wedge_angle},
    {"rotation_frequency", &CellGeometry::rotation_frequency},
    {"gravity", &CellGeometry::gravity},
    {"particle_density", &CellGeometry::particle_density},
    {"mean_diameter", &CellGeometry::mean_diameter},
    {"box_x", &CellGeometry::box_x},
    {"box_y", &CellGeometry::box_y},
    {"box_z", &CellGeometry::box_z}};

/** Closes an HDF5 handle on scope exit. */
class Handle
{
public:
  Handle(const hid_t id, herr_t (*closer)(hid_t))
      : id(id)
      , closer(closer)
  {
  }
  ~Handle()
  {
    if (id >= 0)
      closer(id);
  }
  Handle(const Handle &)            = delete;
  Handle &operator=(const Handle &) = delete;
          operator hid_t() const { return id; }
  bool    valid() const { return id >= 0; }

private:
  hid_t id;
  herr_t (*closer)(hid_t);
};

void check(const herr_t status, const std::string &what)
{
  if (status < 0)
    throw std::runtime_error("HDF5 error while " + what);
}

void write_attribute(const hid_t object, const char *name, const hid_t type, const void *value)
{
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attribute(H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attribute.valid())
    throw std::runtime_error(std::string("cannot create HDF5 attribute ") + name);
  check(H5Awrite(attribute, type, value), std::string("writing attribute ") + name);
}

void write_string_attribute(const hid_t object, const char *name, const std::string &value)
{
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  check(H5Tset_size(type, value.size() + 1), "setting string size");
  check(H5Tset_strpad(type, H5T_STR_NULLTERM), "setting string padding");
  write_attribute(object, name, type, value.c_str());
}

template <typename T>
void write_dataset(const hid_t       group,
                   const char       *name,
                   const hid_t       type,
                   const T          *data,
                   const std::size_t rows,
                   const std::size_t columns,
                   const hid_t       properties)
{
  const hsize_t dimensions[2] = {rows, columns};
  Handle        space(H5Screate_simple(columns == 1 ? 1 : 2, dimensions, nullptr), H5Sclose);
  Handle        dataset(H5Dcreate2(group, name, type, space, H5P_DEFAULT, properties, H5P_DEFAULT),
                 H5Dclose);
  if (!dataset.valid())
    throw std::runtime_error(std::string("cannot create HDF5 dataset ") + name);
  if (rows > 0)
    check(H5Dwrite(dataset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
          std::string("writing dataset ") + name);
}

void write_vectors(const hid_t              group,
                   const char              *name,
                   const std::vector<Vec3> &v,
                   const hid_t              properties)
{
  write_dataset(
      group, name, H5T_NATIVE_DOUBLE, v.empty() ? nullptr : v[0].data(), v.size(), 3, properties);
}

template <typename T>
void write_scalars(const hid_t           group,
                   const char           *name,
                   const hid_t           type,
                   const std::vector<T> &v,
                   const hid_t           properties)
{
  write_dataset(group, name, type, v.data(), v.size(), 1, properties);
}

double read_double_attribute(const hid_t object, const char *name, const std::string &path)
{
  if (H5Aexists(object, name) <= 0)
    throw InputError("DEM snapshot '" + path + "' lacks attribute '" + name + "'");
  Handle attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
  double value = 0;
  check(H5Aread(attribute, H5T_NATIVE_DOUBLE, &value), std::string("reading ") + name);
  return value;
}

std::string read_string_attribute(const hid_t object, const char *name, const std::string &path)
{
  if (H5Aexists(object, name) <= 0)
    throw InputError("DEM snapshot '" + path + "' lacks attribute '" + name + "'");
  Handle      attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
  Handle      file_type(H5Aget_type(attribute), H5Tclose);
  std::string value(H5Tget_size(file_type), '\0');
  Handle      memory_type(H5Tcopy(H5T_C_S1), H5Tclose);
  check(H5Tset_size(memory_type, value.size()), "setting string size");
  check(H5Aread(attribute, memory_type, value.data()), std::string("reading ") + name);
  value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
  return value;
}

/** Read dataset @p name of @p group into @p data, checking it has @p rows x @p columns. */
template <typename T>
void read_dataset(const hid_t        group,
                  const char        *name,
                  const hid_t        type,
                  T                 *data,
                  const std::size_t  rows,
                  const std::size_t  columns,
                  const std::string &path)
{
  if (H5Lexists(group, name, H5P_DEFAULT) <= 0)
    throw InputError("DEM snapshot '" + path + "' lacks dataset '" + name + "'");
  Handle    dataset(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose);
  Handle    space(H5Dget_space(dataset), H5Sclose);
  hsize_t   dimensions[2] = {0, 1};
  const int rank          = H5Sget_simple_extent_dims(space, dimensions, nullptr);
  if (rank < 1 || dimensions[0] != rows || (rank == 2 ? dimensions[1] : 1) != columns)
    throw InputError("DEM snapshot '" + path + "': dataset '" + name + "' has the wrong shape");
  if (rows > 0)
    check(H5Dread(dataset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
          std::string("reading ") + name);
}

double *vector_data(std::vector<Vec3> &v)
{
  return v.empty() ? nullptr : v[0].data();
}

std::size_t dataset_rows(const hid_t group, const char *name, const std::string &path)
{
  if (H5Lexists(group, name, H5P_DEFAULT) <= 0)
    throw InputError("DEM snapshot '" + path + "' lacks dataset '" + name + "'");
  Handle  dataset(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose);
  Handle  space(H5Dget_space(dataset), H5Sclose);
  hsize_t dimensions[2] = {0, 0};
  H5Sget_simple_extent_dims(space, dimensions, nullptr);
  return dimensions[0];
}
} // namespace



void write_snapshot_hdf5(const std::string &path, const Snapshot &s)
{
  const std::size_t n = s.n_particles(), m = s.n_contacts();
  if (s.position.size() != n || s.velocity.size() != n || s.angular_velocity.size() != n ||
      s.radius.size() != n || s.mass.size() != n || s.film_volume.size() != n ||
      s.flags.size() != n || s.contact_j.size() != m || s.contact_point.size() != m ||
      s.force.size() != m || s.branch.size() != m || s.overlap.size() != m ||
      s.bridge_volume.size() != m || s.wet.size() != m ||
      !(s.mean_velocity.empty() || s.mean_velocity.size() == n))
    throw std::runtime_error("write_snapshot_hdf5: inconsistent array lengths");

  const std::string temporary = path + ".tmp" + std::to_string(getpid());
  {
    // No modification times in object headers: equal content gives equal bytes.
    Handle file_creation(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
    Handle file(H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, file_creation, H5P_DEFAULT), H5Fclose);
    if (!file.valid())
      throw std::runtime_error("cannot create HDF5 file " + temporary);
    Handle group_properties(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
    check(H5Pset_obj_track_times(group_properties, false), "setting group properties");
    Handle dataset_properties(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    check(H5Pset_obj_track_times(dataset_properties, false), "setting dataset properties");

    write_string_attribute(file, "format", format_name);
    write_attribute(file, "version", H5T_NATIVE_INT, &format_version);
    write_attribute(file, "time", H5T_NATIVE_DOUBLE, &s.time);
    write_attribute(file, "shear_time", H5T_NATIVE_DOUBLE, &s.shear_time);
    write_attribute(file, "step", H5T_NATIVE_UINT64, &s.step);
    const CellGeometry &g = s.geometry;
    write_string_attribute(file, "geometry_type", g.type);
    for (const auto &[name, member] : geometry_attributes)
      write_attribute(file, name, H5T_NATIVE_DOUBLE, &(g.*member));
    write_attribute(file, "split_velocity", H5T_NATIVE_DOUBLE, &g.split_velocity);

    {
      Handle p(H5Gcreate2(file, "particles", H5P_DEFAULT, group_properties, H5P_DEFAULT), H5Gclose);
      write_scalars(p, "id", H5T_NATIVE_INT64, s.id, dataset_properties);
      write_vectors(p, "position", s.position, dataset_properties);
      write_vectors(p, "velocity", s.velocity, dataset_properties);
      write_vectors(p, "angular_velocity", s.angular_velocity, dataset_properties);
      write_scalars(p, "radius", H5T_NATIVE_DOUBLE, s.radius, dataset_properties);
      write_scalars(p, "mass", H5T_NATIVE_DOUBLE, s.mass, dataset_properties);
      write_scalars(p, "film_volume", H5T_NATIVE_DOUBLE, s.film_volume, dataset_properties);
      write_scalars(p, "flags", H5T_NATIVE_UINT8, s.flags, dataset_properties);
      if (!s.mean_velocity.empty())
      {
        write_vectors(p, "mean_velocity", s.mean_velocity, dataset_properties);
        Handle d(H5Dopen2(p, "mean_velocity", H5P_DEFAULT), H5Dclose);
        write_attribute(d, "samples", H5T_NATIVE_UINT64, &s.mean_velocity_samples);
      }
    }
    {
      Handle c(H5Gcreate2(file, "contacts", H5P_DEFAULT, group_properties, H5P_DEFAULT), H5Gclose);
      write_scalars(c, "i", H5T_NATIVE_INT64, s.contact_i, dataset_properties);
      write_scalars(c, "j", H5T_NATIVE_INT64, s.contact_j, dataset_properties);
      write_vectors(c, "contact_point", s.contact_point, dataset_properties);
      write_vectors(c, "force", s.force, dataset_properties);
      write_vectors(c, "branch", s.branch, dataset_properties);
      write_scalars(c, "overlap", H5T_NATIVE_DOUBLE, s.overlap, dataset_properties);
      write_scalars(c, "bridge_volume", H5T_NATIVE_DOUBLE, s.bridge_volume, dataset_properties);
      write_scalars(c, "wet", H5T_NATIVE_UINT8, s.wet, dataset_properties);
    }
    check(H5Fflush(file, H5F_SCOPE_GLOBAL), "flushing " + temporary);
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0)
  {
    std::remove(temporary.c_str());
    throw std::runtime_error("cannot move " + temporary + " to " + path);
  }
}



namespace
{
std::string xdmf_item(const std::string &h5,
                      const std::string &dataset,
                      const std::size_t  n,
                      const int          components,
                      const char        *type,
                      const int          precision)
{
  std::ostringstream out;
  out << "<DataItem Dimensions=\"" << n;
  if (components > 1)
    out << ' ' << components;
  out << "\" NumberType=\"" << type << "\" Precision=\"" << precision << "\" Format=\"HDF\">" << h5
      << ":/particles/" << dataset << "</DataItem>";
  return out.str();
}

constexpr const char *grid_begin = "    <Grid Name=\"particles\" GridType=\"Uniform\">";
constexpr const char *grid_end   = "    </Grid>";
} // namespace



void write_snapshot_xdmf(const std::string &xmf_path, const std::string &h5_name, const Snapshot &s)
{
  const std::size_t  n = s.n_particles();
  std::ostringstream out;
  out << std::setprecision(17);
  out << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<Xdmf Version=\"2.0\">\n  <Domain>\n"
      << grid_begin << "\n"
      << "      <Time Value=\"" << s.shear_time << "\"/>\n"
      << "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n"
      << "      <Geometry GeometryType=\"XYZ\">\n        "
      << xdmf_item(h5_name, "position", n, 3, "Float", 8) << "\n      </Geometry>\n";
  auto attribute = [&](const char *name, const int components, const char *type, const int prec)
  {
    out << "      <Attribute Name=\"" << name << "\" AttributeType=\""
        << (components == 3 ? "Vector" : "Scalar") << "\" Center=\"Node\">\n        "
        << xdmf_item(h5_name, name, n, components, type, prec) << "\n      </Attribute>\n";
  };
  attribute("id", 1, "Int", 8);
  attribute("radius", 1, "Float", 8);
  attribute("mass", 1, "Float", 8);
  attribute("velocity", 3, "Float", 8);
  if (!s.mean_velocity.empty())
    attribute("mean_velocity", 3, "Float", 8);
  attribute("angular_velocity", 3, "Float", 8);
  attribute("film_volume", 1, "Float", 8);
  attribute("flags", 1, "UChar", 1);
  out << grid_end << "\n  </Domain>\n</Xdmf>\n";
  write_file_atomically(xmf_path, out.str());
}



void write_snapshot_text_dump(const std::string &path, const Snapshot &s)
{
  const std::size_t n     = s.n_particles();
  double            lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d)
    {
      lo[d] = std::min(lo[d], s.position[i][d] - s.radius[i]);
      hi[d] = std::max(hi[d], s.position[i][d] + s.radius[i]);
    }
  std::ostringstream out;
  out << std::setprecision(17);
  out << "ITEM: TIME\n"
      << s.time << "\nITEM: TIMESTEP\n"
      << s.step << "\nITEM: NUMBER OF ATOMS\n"
      << n << "\nITEM: BOX BOUNDS ff ff ff\n";
  for (int d = 0; d < 3; ++d)
    out << (n ? lo[d] : 0.0) << ' ' << (n ? hi[d] : 0.0) << '\n';
  out << "ITEM: ATOMS id type x y z vx vy vz radius omegax omegay omegaz vxm vym vzm\n";
  for (std::size_t i = 0; i < n; ++i)
  {
    const std::uint8_t f    = s.flags[i];
    const int          type = particle_flags::lammps_type(f);
    const Vec3        &x = s.position[i], &v = s.velocity[i], &w = s.angular_velocity[i];
    const Vec3        &m = s.mean_velocity.empty() ? v : s.mean_velocity[i];
    out << s.id[i] + 1 << ' ' << type << ' ' << x[0] << ' ' << x[1] << ' ' << x[2] << ' ' << v[0]
        << ' ' << v[1] << ' ' << v[2] << ' ' << s.radius[i] << ' ' << w[0] << ' ' << w[1] << ' '
        << w[2] << ' ' << m[0] << ' ' << m[1] << ' ' << m[2] << '\n';
  }
  write_file_atomically(path, out.str());
}



void write_snapshot_series_xdmf(const std::string &directory)
{
  std::vector<std::string> names;
  for (const auto &entry : std::filesystem::directory_iterator(directory))
  {
    const std::string name = entry.path().filename().string();
    if (name.rfind("snapshot_", 0) == 0 && entry.path().extension() == ".xmf")
      names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  std::ostringstream out;
  out << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<Xdmf Version=\"2.0\">\n  <Domain>\n"
      << "  <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const std::string &name : names)
  {
    std::ifstream      in(directory + "/" + name);
    std::ostringstream text;
    text << in.rdbuf();
    const std::string t = text.str();
    const auto        b = t.find(grid_begin), e = t.find(grid_end);
    if (b == std::string::npos || e == std::string::npos)
      continue; // not one of ours
    out << t.substr(b, e + std::string(grid_end).size() - b) << "\n";
  }
  out << "  </Grid>\n  </Domain>\n</Xdmf>\n";
  write_file_atomically(directory + "/snapshots.xmf", out.str());
}



Snapshot read_snapshot_hdf5(const std::string &path)
{
  if (access(path.c_str(), R_OK) != 0)
    throw InputError("DEM snapshot '" + path + "' does not exist or is not readable");
  H5E_auto2_t old_handler;
  void       *old_data;
  H5Eget_auto2(H5E_DEFAULT, &old_handler, &old_data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // report errors ourselves
  struct Restore
  {
    H5E_auto2_t handler;
    void       *data;
    ~Restore() { H5Eset_auto2(H5E_DEFAULT, handler, data); }
  } restore{old_handler, old_data};

  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid())
    throw InputError("'" + path + "' is not an HDF5 file");
  if (H5Aexists(file, "format") <= 0 || read_string_attribute(file, "format", path) != format_name)
    throw InputError("'" + path + "' is not a granflow DEM snapshot (attribute 'format')");

  Snapshot s;
  s.time       = read_double_attribute(file, "time", path);
  s.shear_time = read_double_attribute(file, "shear_time", path);
  {
    Handle attribute(H5Aopen(file, "step", H5P_DEFAULT), H5Aclose);
    if (!attribute.valid())
      throw InputError("DEM snapshot '" + path + "' lacks attribute 'step'");
    check(H5Aread(attribute, H5T_NATIVE_UINT64, &s.step), "reading step");
  }
  CellGeometry &g = s.geometry;
  g.type          = read_string_attribute(file, "geometry_type", path);
  for (const auto &[name, member] : geometry_attributes)
    g.*member = read_double_attribute(file, name, path);
  // absent in snapshots written before the planar split-bottom cell existed
  g.split_velocity = H5Aexists(file, "split_velocity") > 0
                         ? read_double_attribute(file, "split_velocity", path)
                         : 0.0;

  if (H5Lexists(file, "particles", H5P_DEFAULT) <= 0 ||
      H5Lexists(file, "contacts", H5P_DEFAULT) <= 0)
    throw InputError("DEM snapshot '" + path + "' lacks group particles or contacts");
  {
    Handle            p(H5Gopen2(file, "particles", H5P_DEFAULT), H5Gclose);
    const std::size_t n = dataset_rows(p, "id", path);
    s.resize_particles(n);
    read_dataset(p, "id", H5T_NATIVE_INT64, s.id.data(), n, 1, path);
    read_dataset(p, "position", H5T_NATIVE_DOUBLE, vector_data(s.position), n, 3, path);
    read_dataset(p, "velocity", H5T_NATIVE_DOUBLE, vector_data(s.velocity), n, 3, path);
    read_dataset(
        p, "angular_velocity", H5T_NATIVE_DOUBLE, vector_data(s.angular_velocity), n, 3, path);
    read_dataset(p, "radius", H5T_NATIVE_DOUBLE, s.radius.data(), n, 1, path);
    read_dataset(p, "mass", H5T_NATIVE_DOUBLE, s.mass.data(), n, 1, path);
    read_dataset(p, "film_volume", H5T_NATIVE_DOUBLE, s.film_volume.data(), n, 1, path);
    read_dataset(p, "flags", H5T_NATIVE_UINT8, s.flags.data(), n, 1, path);
    if (H5Lexists(p, "mean_velocity", H5P_DEFAULT) > 0)
    {
      s.mean_velocity.resize(n);
      read_dataset(p, "mean_velocity", H5T_NATIVE_DOUBLE, vector_data(s.mean_velocity), n, 3, path);
      Handle d(H5Dopen2(p, "mean_velocity", H5P_DEFAULT), H5Dclose);
      Handle attribute(H5Aopen(d, "samples", H5P_DEFAULT), H5Aclose);
      if (!attribute.valid())
        throw InputError("DEM snapshot '" + path + "': mean_velocity lacks attribute 'samples'");
      check(H5Aread(attribute, H5T_NATIVE_UINT64, &s.mean_velocity_samples), "reading samples");
    }
  }
  {
    Handle            c(H5Gopen2(file, "contacts", H5P_DEFAULT), H5Gclose);
    const std::size_t m = dataset_rows(c, "i", path);
    s.resize_contacts(m);
    read_dataset(c, "i", H5T_NATIVE_INT64, s.contact_i.data(), m, 1, path);
    read_dataset(c, "j", H5T_NATIVE_INT64, s.contact_j.data(), m, 1, path);
    read_dataset(c, "contact_point", H5T_NATIVE_DOUBLE, vector_data(s.contact_point), m, 3, path);
    read_dataset(c, "force", H5T_NATIVE_DOUBLE, vector_data(s.force), m, 3, path);
    read_dataset(c, "branch", H5T_NATIVE_DOUBLE, vector_data(s.branch), m, 3, path);
    read_dataset(c, "overlap", H5T_NATIVE_DOUBLE, s.overlap.data(), m, 1, path);
    read_dataset(c, "bridge_volume", H5T_NATIVE_DOUBLE, s.bridge_volume.data(), m, 1, path);
    read_dataset(c, "wet", H5T_NATIVE_UINT8, s.wet.data(), m, 1, path);
  }
  return s;
}
} // namespace granflow::dem
