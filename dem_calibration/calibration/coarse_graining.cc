#include "dem_calibration/calibration/coarse_graining.h"

#include "core/input_error.h"

#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iomanip>
#include <limits>
#include <sstream>
#include <unordered_map>

namespace granflow::calibration
{
namespace
{
using dem::Vec3;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Symmetric part of a (x) b rotated into the cylindrical frame at angle theta:
// T_cyl = Q T Q^T with rows of Q the unit vectors e_r, e_theta, e_z.
SymTensor cylindrical_dyad(const Vec3 &a, const Vec3 &b, const double theta)
{
  const double c = std::cos(theta), s = std::sin(theta);
  const Vec3   ac{{c * a[0] + s * a[1], -s * a[0] + c * a[1], a[2]}};
  const Vec3   bc{{c * b[0] + s * b[1], -s * b[0] + c * b[1], b[2]}};
  return {{ac[0] * bc[0],
           ac[1] * bc[1],
           ac[2] * bc[2],
           0.5 * (ac[0] * bc[1] + ac[1] * bc[0]),
           0.5 * (ac[0] * bc[2] + ac[2] * bc[0]),
           0.5 * (ac[1] * bc[2] + ac[2] * bc[1])}};
}



Vec3 cylindrical_vector(const Vec3 &v, const double theta)
{
  const double c = std::cos(theta), s = std::sin(theta);
  return {{c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2]}};
}



double double_contraction(const SymTensor &a, const SymTensor &b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + 2.0 * (a[3] * b[3] + a[4] * b[4] + a[5] * b[5]);
}
} // namespace



CoarseGrainer::CoarseGrainer(const CGSettings &s)
    : settings(s)
    , kernel(s.kernel, s.width, s.cutoff_widths)
{
  const Grid &g = settings.grid;
  if (g.n_r < 2 || g.n_z < 2 || !(g.r_max > g.r_min) || !(g.z_max > g.z_min) ||
      (g.r_min < 0 && !settings.planar))
    throw InputError("coarse-graining grid: need at least 2 x 2 nodes, r_max > r_min >= 0 and "
                     "z_max > z_min.");
  if (settings.planar && !(settings.planar_length > 0.0))
    throw InputError("coarse-graining: planar averaging needs the periodic length L_y > 0.");
  if (!settings.planar &&
      (!(settings.wedge_angle > 0.0) || settings.wedge_angle > 2.0 * M_PI + 1e-12))
    throw InputError("coarse-graining: the wedge angle must be in (0, 360] degrees.");
  if (!(settings.line_points_per_width > 0.0))
    throw InputError("coarse-graining: the line-integral points per width must be > 0.");
  sums.resize(g.size());
}



// The grid nodes within the kernel support of the point (r, z): i0..i1 in r, k0..k1 in z.
CoarseGrainer::NodeWindow CoarseGrainer::kernel_window(const double r, const double z) const
{
  const Grid  &g   = settings.grid;
  const double cut = kernel.cutoff();
  NodeWindow   w;
  w.i0 = std::max(0, static_cast<int>(std::ceil((r - cut - g.r_min) / g.dr())));
  w.i1 = std::min(static_cast<int>(g.n_r) - 1,
                  static_cast<int>(std::floor((r + cut - g.r_min) / g.dr())));
  w.k0 = std::max(0, static_cast<int>(std::ceil((z - cut - g.z_min) / g.dz())));
  w.k1 = std::min(static_cast<int>(g.n_z) - 1,
                  static_cast<int>(std::floor((z + cut - g.z_min) / g.dz())));
  return w;
}



// Call f(node, psi) for every node within the kernel support of the point (r, z).
template <typename F>
void CoarseGrainer::deposit(const double r, const double z, const F &f)
{
  const Grid      &g = settings.grid;
  const NodeWindow w = kernel_window(r, z);
  for (int k = w.k0; k <= w.k1; ++k)
    for (int i = w.i0; i <= w.i1; ++i)
    {
      const double psi = kernel.value(g.r(i) - r, g.z(k) - z);
      if (psi > 0.0)
        f(sums[static_cast<std::size_t>(k) * g.n_r + i], psi);
    }
}



template <typename F>
void CoarseGrainer::deposit_with_gradient(const double r, const double z, const F &f)
{
  const Grid      &g = settings.grid;
  const NodeWindow w = kernel_window(r, z);
  for (int k = w.k0; k <= w.k1; ++k)
    for (int i = w.i0; i <= w.i1; ++i)
    {
      double psi, dR, dZ;
      kernel.value_and_gradient(g.r(i) - r, g.z(k) - z, psi, dR, dZ);
      if (psi > 0.0)
        f(sums[static_cast<std::size_t>(k) * g.n_r + i], psi, dR, dZ);
    }
}



void CoarseGrainer::add(const dem::Snapshot &snap)
{
  const std::size_t                             n = snap.n_particles();
  std::unordered_map<std::int64_t, std::size_t> index;
  index.reserve(2 * n);
  for (std::size_t p = 0; p < n; ++p)
    index.emplace(snap.id[p], p);
  auto is_material = [&](const std::size_t p)
  { return settings.include_fixed_particles || (snap.flags[p] & dem::particle_flags::fixed) == 0; };

  // Per-particle contact and bridge counts (touching: overlap > 0; wet: a bridge exists).
  std::vector<double> n_contacts(n, 0.0), n_wet(n, 0.0);
  for (std::size_t c = 0; c < snap.n_contacts(); ++c)
  {
    const auto   it_i     = index.find(snap.contact_i[c]);
    const auto   it_j     = index.find(snap.contact_j[c]);
    const double touching = snap.overlap[c] > 0.0 ? 1.0 : 0.0;
    const double wet      = snap.wet[c] ? 1.0 : 0.0;
    for (const auto &it : {it_i, it_j})
      if (it != index.end())
      {
        n_contacts[it->second] += touching;
        n_wet[it->second] += wet;
      }
  }

  const bool planar        = settings.planar;
  double     snapshot_mass = 0.0;
  const bool use_mean      = settings.time_averaged_velocity && !snap.mean_velocity.empty();
  if (use_mean)
  {
    ++time_averaged_snapshots;
    mean_velocity_steps += double(snap.mean_velocity_samples);
  }
  for (std::size_t p = 0; p < n; ++p)
  {
    if (!is_material(p))
      continue;
    const Vec3 &x = snap.position[p];
    // planar: the x-z plane, Cartesian components (theta = 0 leaves vectors unrotated)
    const double r     = planar ? x[0] : std::hypot(x[0], x[1]);
    const double theta = planar ? 0.0 : std::atan2(x[1], x[0]);
    const double m     = snap.mass[p];
    const Vec3   v     = cylindrical_vector(snap.velocity[p], theta);
    const Vec3   u     = use_mean ? cylindrical_vector(snap.mean_velocity[p], theta) : v;
    const double vol   = 4.0 / 3.0 * M_PI * std::pow(snap.radius[p], 3);
    const double film  = snap.film_volume[p];
    const double nc = n_contacts[p], nw = n_wet[p];
    snapshot_mass += m;
    deposit_with_gradient(r,
                          x[2],
                          [&](Sums &s, double psi, double dR, double dZ)
                          {
                            s.mass += m * psi;
                            s.number += psi;
                            s.volume += vol * psi;
                            s.mass_gradient[0] += m * dR;
                            s.mass_gradient[1] += m * dZ;
                            for (int a = 0; a < 3; ++a)
                            {
                              s.momentum[a] += m * u[a] * psi;
                              s.momentum_gradient[2 * a] += m * u[a] * dR;
                              s.momentum_gradient[2 * a + 1] += m * u[a] * dZ;
                            }
                            s.momentum_flux[0] += m * v[0] * v[0] * psi;
                            s.momentum_flux[1] += m * v[1] * v[1] * psi;
                            s.momentum_flux[2] += m * v[2] * v[2] * psi;
                            s.momentum_flux[3] += m * v[0] * v[1] * psi;
                            s.momentum_flux[4] += m * v[0] * v[2] * psi;
                            s.momentum_flux[5] += m * v[1] * v[2] * psi;
                            s.films += film * psi;
                            s.carried += film * psi;
                            s.contacts += nc * psi;
                            s.wet_contacts += nw * psi;
                          });
  }

  // Contacts, in the frame of particle i: j' = x_i - b is the interacting image of j.
  for (std::size_t c = 0; c < snap.n_contacts(); ++c)
  {
    const auto it_i = index.find(snap.contact_i[c]);
    if (it_i == index.end())
      continue;
    const auto  it_j  = index.find(snap.contact_j[c]);
    const bool  mat_i = is_material(it_i->second);
    const bool  mat_j = it_j != index.end() && is_material(it_j->second);
    const Vec3 &xi    = snap.position[it_i->second];
    const Vec3 &b     = snap.branch[c];
    const Vec3 &f     = snap.force[c];
    const Vec3 &cp    = snap.contact_point[c];
    const Vec3  xj{{xi[0] - b[0], xi[1] - b[1], xi[2] - b[2]}};

    if (snap.wet[c] && snap.bridge_volume[c] > 0.0 && (mat_i || mat_j))
    {
      const double vb = snap.bridge_volume[c];
      deposit(planar ? cp[0] : std::hypot(cp[0], cp[1]),
              cp[2],
              [&](Sums &s, double psi) { s.bridges += vb * psi; });
      for (const Vec3 *centre : {&xi, &xj})
        deposit(planar ? (*centre)[0] : std::hypot((*centre)[0], (*centre)[1]),
                (*centre)[2],
                [&](Sums &s, double psi) { s.carried += 0.5 * vb * psi; });
    }

    if (settings.skip_contact_stress)
      continue;
    // Segment from a to e carrying -F (x) (e - a): the force F acts on the particle at e.
    Vec3 a, e, F;
    if (mat_i && mat_j)
      a = xj, e = xi, F = f;
    else if (mat_i)
      a = cp, e = xi, F = f;
    else if (mat_j)
      a = cp, e = xj, F = {{-f[0], -f[1], -f[2]}};
    else
      continue;
    const Vec3   l{{e[0] - a[0], e[1] - a[1], e[2] - a[2]}};
    const double length = std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
    const int    n_q    = std::max(
        1, static_cast<int>(std::ceil(settings.line_points_per_width * length / kernel.width())));
    for (int q = 0; q < n_q; ++q)
    {
      const double t = (q + 0.5) / n_q;
      const Vec3   x{{a[0] + t * l[0], a[1] + t * l[1], a[2] + t * l[2]}};
      SymTensor    T = cylindrical_dyad(F, l, planar ? 0.0 : std::atan2(x[1], x[0]));
      for (double &v : T)
        v *= -1.0 / n_q;
      deposit(planar ? x[0] : std::hypot(x[0], x[1]),
              x[2],
              [&](Sums &s, double psi)
              {
                for (int k = 0; k < 6; ++k)
                  s.contact[k] += T[k] * psi;
              });
    }
  }

  if (snapshots == 0)
    first_time = snap.shear_time;
  last_time = snap.shear_time;
  mass_sum += snapshot_mass;
  ++snapshots;
}



CGFields CoarseGrainer::fields() const
{
  CGFields out;
  out.grid            = settings.grid;
  out.n_snapshots     = snapshots;
  out.n_time_averaged = time_averaged_snapshots;
  out.mean_velocity_steps =
      time_averaged_snapshots ? mean_velocity_steps / double(time_averaged_snapshots) : 0.0;
  out.time_begin = first_time;
  out.time_end   = last_time;
  out.total_mass = snapshots ? mass_sum / snapshots : 0.0;
  out.planar     = settings.planar;
  out.nodes.resize(sums.size());
  const Grid               &g   = settings.grid;
  const double              n   = snapshots ? static_cast<double>(snapshots) : 1.0;
  const rheology::Material &mat = settings.material;

  for (unsigned int kz = 0; kz < g.n_z; ++kz)
    for (unsigned int kr = 0; kr < g.n_r; ++kr)
    {
      const std::size_t idx  = static_cast<std::size_t>(kz) * g.n_r + kr;
      const Sums       &s    = sums[idx];
      CGNode           &node = out.nodes[idx];
      node.r                 = g.r(kr);
      node.z                 = g.z(kz);
      const double R         = node.r;
      // Volume factor of the toroidal average: the kernel is normalised in (r, z) only;
      // planar: the average over the periodic length L_y.
      const double vf = settings.planar ? 1.0 / (settings.planar_length * n)
                        : R > 0.0       ? 1.0 / (settings.wedge_angle * R * n)
                                        : 0.0;
      const double M  = s.mass;

      node.number_density  = s.number * vf;
      node.density         = M * vf;
      node.volume_fraction = s.volume * vf;
      node.liquid_films    = s.films * vf;
      node.liquid_bridges  = s.bridges * vf;
      node.liquid_carried  = s.carried * vf;
      for (int k = 0; k < 6; ++k)
        node.contact_stress[k] = s.contact[k] * vf;
      node.valid = M > 0.0 && (R > 0.0 || settings.planar);
      if (!node.valid)
      {
        node.velocity = {{nan, nan, nan}};
        node.omega    = nan;
        node.kinetic_stress.fill(0.0);
        node.strain_rate.fill(nan);
        node.stress         = node.contact_stress;
        node.gdot           = nan;
        node.contact_number = node.wet_contact_number = nan;
      }
      else
      {
        std::array<double, 3> V;
        std::array<double, 6> dV; // dV_c/dR, dV_c/dZ
        for (int a = 0; a < 3; ++a)
        {
          V[a] = s.momentum[a] / M;
          // Gradient of the ratio P/M; the 1/(theta_w R) factors cancel.
          dV[2 * a]     = (s.momentum_gradient[2 * a] - V[a] * s.mass_gradient[0]) / M;
          dV[2 * a + 1] = (s.momentum_gradient[2 * a + 1] - V[a] * s.mass_gradient[1]) / M;
        }
        node.velocity = V;
        if (settings.planar)
          node.omega = settings.split_velocity > 0.0 ? V[1] / settings.split_velocity : 0.0;
        else
          node.omega = settings.rotation_frequency > 0.0
                           ? V[1] / (2.0 * M_PI * R * settings.rotation_frequency)
                           : 0.0;
        // Kinetic stress -sum m v' v' psi = -(sum m v v psi - rho V V), tension positive.
        const SymTensor vv{
            {V[0] * V[0], V[1] * V[1], V[2] * V[2], V[0] * V[1], V[0] * V[2], V[1] * V[2]}};
        for (int k = 0; k < 6; ++k)
          node.kinetic_stress[k] = -(s.momentum_flux[k] - M * vv[k]) * vf;
        for (int k = 0; k < 6; ++k)
          node.stress[k] = node.kinetic_stress[k] + node.contact_stress[k];

        // Axisymmetric strain rate (d/dtheta = 0); planar: Cartesian with d/dy = 0.
        SymTensor &D            = node.strain_rate;
        D[component::rr]        = dV[0];
        D[component::tt]        = settings.planar ? 0.0 : V[0] / R;
        D[component::zz]        = dV[5];
        D[component::rt]        = 0.5 * (dV[2] - (settings.planar ? 0.0 : V[1] / R));
        D[component::rz]        = 0.5 * (dV[1] + dV[4]);
        D[component::tz]        = 0.5 * dV[3];
        node.gdot               = std::sqrt(0.5 * double_contraction(D, D)); // Eq. 2.4
        node.contact_number     = s.contacts / s.number;
        node.wet_contact_number = s.wet_contacts / s.number;
      }

      const SymTensor &S = node.stress;
      node.pressure      = -(S[0] + S[1] + S[2]) / 3.0;
      SymTensor dev      = S;
      for (int k = 0; k < 3; ++k)
        dev[k] += node.pressure;
      node.shear_stress = std::sqrt(0.5 * double_contraction(dev, dev));
      if (node.pressure > 0.0 && node.valid && std::isfinite(node.gdot))
      {
        node.friction   = node.shear_stress / node.pressure;
        const auto nums = rheology::dimensionless_numbers(mat, node.gdot, node.pressure).value;
        node.I          = nums.I;
        node.p_star     = nums.p_star;
        node.pg_star    = nums.pg_star;
        node.Bo         = nums.Bo;
      }
      else
      {
        node.friction = node.I = node.p_star = node.pg_star = node.Bo = nan;
      }
    }
  return out;
}



std::vector<std::string> cg_field_names(const bool planar)
{
  if (planar)
  {
    // the same columns with Cartesian names: r -> x, theta -> y
    std::vector<std::string> names = cg_field_names(false);
    for (std::string &n : names)
    {
      const bool tensor = n.rfind("sigma", 0) == 0 || n.rfind("D_", 0) == 0;
      if (n == "r")
        n = "x";
      else if (n == "u_r")
        n = "u_x";
      else if (n == "u_theta")
        n = "u_y";
      else if (tensor)
        for (std::size_t k = n.size() - 2; k < n.size(); ++k)
          n[k] = n[k] == 'r' ? 'x' : n[k] == 't' ? 'y' : n[k];
    }
    return names;
  }
  return {"r",
          "z",
          "number_density",
          "rho",
          "phi",
          "u_r",
          "u_theta",
          "u_z",
          "omega",
          "sigma_rr",
          "sigma_tt",
          "sigma_zz",
          "sigma_rt",
          "sigma_rz",
          "sigma_tz",
          "sigmak_rr",
          "sigmak_tt",
          "sigmak_zz",
          "sigmak_rt",
          "sigmak_rz",
          "sigmak_tz",
          "sigmac_rr",
          "sigmac_tt",
          "sigmac_zz",
          "sigmac_rt",
          "sigmac_rz",
          "sigmac_tz",
          "p",
          "tau",
          "mu",
          "D_rr",
          "D_tt",
          "D_zz",
          "D_rt",
          "D_rz",
          "D_tz",
          "gdot",
          "I",
          "p_star",
          "pg_star",
          "Bo",
          "liquid_films",
          "liquid_bridges",
          "contact_number",
          "wet_contact_number",
          "valid"};
}



namespace
{
std::vector<double> node_values(const CGNode &n)
{
  std::vector<double> v{n.r, n.z, n.number_density, n.density, n.volume_fraction};
  v.insert(v.end(), n.velocity.begin(), n.velocity.end());
  v.push_back(n.omega);
  v.insert(v.end(), n.stress.begin(), n.stress.end());
  v.insert(v.end(), n.kinetic_stress.begin(), n.kinetic_stress.end());
  v.insert(v.end(), n.contact_stress.begin(), n.contact_stress.end());
  v.push_back(n.pressure);
  v.push_back(n.shear_stress);
  v.push_back(n.friction);
  v.insert(v.end(), n.strain_rate.begin(), n.strain_rate.end());
  for (double x : {n.gdot,
                   n.I,
                   n.p_star,
                   n.pg_star,
                   n.Bo,
                   n.liquid_films,
                   n.liquid_bridges,
                   n.contact_number,
                   n.wet_contact_number,
                   n.valid ? 1.0 : 0.0})
    v.push_back(x);
  return v;
}



const char *units_comment =
    "# granflow coarse-grained fields (toroidal average, time average); one row per r-z node.\n"
    "# units: r, z [m]; number_density [1/m^3]; rho [kg/m^3]; phi [-]; u_* [m/s]; omega = "
    "u_theta/(2 pi r f) [-];\n"
    "#   sigma_* (total), sigmak_* (kinetic), sigmac_* (contact) [Pa], tension positive, "
    "cylindrical components rr, tt (theta-theta), zz, rt, rz, tz;\n"
    "#   p = -tr(sigma)/3, tau = sqrt(s:s/2) [Pa]; mu = tau/p [-]; D_* [1/s]; gdot = "
    "sqrt(D:D/2) [1/s];\n"
    "#   I, p_star, pg_star, Bo [-]; liquid_films, liquid_bridges [m^3 liquid / m^3]; "
    "contact_number, wet_contact_number [per particle];\n"
    "#   valid = 1 where particles contributed. Undefined values are written as nan.\n";

const char *planar_units_comment =
    "# granflow coarse-grained fields (planar average over the periodic y, time average); one "
    "row per x-z node.\n"
    "# units: x, z [m]; number_density [1/m^3]; rho [kg/m^3]; phi [-]; u_* [m/s]; omega = "
    "u_y / v_y [-];\n"
    "#   sigma_* (total), sigmak_* (kinetic), sigmac_* (contact) [Pa], tension positive, "
    "Cartesian components xx, yy, zz, xy, xz, yz;\n"
    "#   p = -tr(sigma)/3, tau = sqrt(s:s/2) [Pa]; mu = tau/p [-]; D_* [1/s]; gdot = "
    "sqrt(D:D/2) [1/s];\n"
    "#   I, p_star, pg_star, Bo [-]; liquid_films, liquid_bridges [m^3 liquid / m^3]; "
    "contact_number, wet_contact_number [per particle];\n"
    "#   valid = 1 where particles contributed. Undefined values are written as nan.\n";
} // namespace



std::string cg_fields_csv(const CGFields &fields)
{
  std::ostringstream out;
  out << (fields.planar ? planar_units_comment : units_comment);
  out << "# snapshots: " << fields.n_snapshots << ", time window [" << fields.time_begin << ", "
      << fields.time_end << "] s\n";
  const auto names = cg_field_names(fields.planar);
  for (std::size_t k = 0; k < names.size(); ++k)
    out << (k ? "," : "") << names[k];
  out << '\n' << std::setprecision(10);
  for (const CGNode &n : fields.nodes)
  {
    const auto v = node_values(n);
    for (std::size_t k = 0; k < v.size(); ++k)
    {
      if (k)
        out << ',';
      if (std::isfinite(v[k]))
        out << v[k];
      else
        out << "nan";
    }
    out << '\n';
  }
  return out.str();
}



namespace
{
// One inline binary DataArray: a UInt32 byte count, then the values, base64-encoded together.
void write_data_array(std::ostream              &out,
                      const std::string         &name,
                      const unsigned int         components,
                      const std::vector<double> &values)
{
  static_assert(sizeof(double) == 8, "Float64 arrays need 8-byte doubles");
  const std::uint32_t        n_bytes = static_cast<std::uint32_t>(values.size() * sizeof(double));
  std::vector<unsigned char> bytes(sizeof n_bytes + n_bytes);
  std::memcpy(bytes.data(), &n_bytes, sizeof n_bytes);
  std::memcpy(bytes.data() + sizeof n_bytes, values.data(), n_bytes);
  out << "        <DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\""
      << components << "\" format=\"binary\">\n          "
      << dealii::Utilities::encode_base64(bytes) << "\n        </DataArray>\n";
}
} // namespace



std::string cg_fields_vti(const CGFields &fields)
{
  const Grid        &g = fields.grid;
  std::ostringstream out;
  std::ostringstream extent;
  extent << "0 " << g.n_r - 1 << " 0 " << g.n_z - 1 << " 0 0";
  out << std::setprecision(12)
      << "<?xml version=\"1.0\"?>\n"
         "<!-- granflow coarse-grained fields in the r-z plane (x = r, y = z); undefined values "
         "are NaN -->\n"
         "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt32\">\n"
      << "  <ImageData WholeExtent=\"" << extent.str() << "\" Origin=\"" << g.r_min << ' '
      << g.z_min << " 0\" Spacing=\"" << g.dr() << ' ' << g.dz() << " 1\">\n"
      << "    <Piece Extent=\"" << extent.str() << "\">\n"
      << "      <PointData Vectors=\"velocity\">\n";
  const auto          names = cg_field_names(fields.planar);
  std::vector<double> velocity;
  velocity.reserve(3 * fields.nodes.size());
  for (const CGNode &n : fields.nodes) // (v_r, v_z, v_theta): in the plane first
    velocity.insert(velocity.end(), {n.velocity[0], n.velocity[2], n.velocity[1]});
  write_data_array(out, "velocity", 3, velocity);
  std::vector<std::vector<double>> values;
  values.reserve(fields.nodes.size());
  for (const CGNode &n : fields.nodes)
    values.push_back(node_values(n));
  for (std::size_t k = 2; k < names.size(); ++k)
  {
    std::vector<double> column(values.size());
    for (std::size_t i = 0; i < values.size(); ++i)
      column[i] = values[i][k];
    write_data_array(out, names[k], 1, column);
  }
  out << "      </PointData>\n    </Piece>\n  </ImageData>\n</VTKFile>\n";
  return out.str();
}
} // namespace granflow::calibration
