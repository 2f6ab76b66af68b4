// Writes a synthetic `granflow cg` output directory (cg_fields.csv, cg_summary.json) whose shear
// band is that of an NGF continuum run: at each grid height omega = A + B erf((r - R_c)/W_cg)
// with A, B, R_c, W of the run's shear_band.csv (interpolated in z) and W_cg = sqrt(W^2 + 2 w^2)
// the width a Gaussian coarse-graining kernel of standard deviation w gives, plus Gaussian noise
// of standard deviation 0.002 on omega (fixed seed). Pressure is lithostatic and mu follows the
// generalized law (thesis coefficients), so the rheology fits of `granflow calibrate` have data.
// The cell is the fast calibration cell (R_i = 30 mm, R_s = 85 mm, R_o = 110 mm, H = 30 mm,
// 0.2 rev/s, d = 2.2 mm); the continuum run must be of that cell.
//   make_ngf_band_cg SHEAR_BAND_CSV KERNEL_WIDTH DIRECTORY
#include "dem_calibration/compare/band_table.h"
#include "rheology/friction_law.h"
#include "rheology/material.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>

int main(int argc, char **argv)
{
  if (argc != 4)
  {
    std::cerr << "usage: make_ngf_band_cg SHEAR_BAND_CSV KERNEL_WIDTH DIRECTORY\n";
    return 2;
  }
  const auto        band = granflow::compare::BandTable::read(argv[1]);
  const double      w    = std::stod(argv[2]);
  const std::string dir  = argv[3];
  std::filesystem::create_directories(dir);

  // Band A and B are not in BandTable: read them from the CSV columns 3 and 4.
  std::vector<double> zs, As, Bs;
  {
    std::ifstream in(argv[1]);
    std::string   line;
    while (std::getline(in, line))
    {
      if (line.empty() || line[0] == '#' || line[0] == 'z')
        continue;
      std::vector<double> v;
      std::size_t         pos = 0;
      for (int c = 0; c < 5; ++c)
      {
        const std::size_t next = line.find(',', pos);
        v.push_back(std::stod(line.substr(pos, next - pos)));
        pos = next + 1;
      }
      if (std::isfinite(v[1]) && std::isfinite(v[2]))
      {
        zs.push_back(v[0]);
        As.push_back(v[3]);
        Bs.push_back(v[4]);
      }
    }
  }

  using namespace granflow::rheology;
  Material                         m; // thesis material, dry
  const GeneralizedFriction        law(FrictionCoefficients{}, FactorSwitches{});
  const double                     H = 0.03, f = 0.2, R_i = 0.03, R_s = 0.085, R_o = 0.11;
  std::mt19937                     gen(7);
  std::normal_distribution<double> noise(0.0, 0.002), mu_noise(0.0, 0.01);
  const auto                       at = [&](const std::vector<double> &y, const double z)
  {
    const double zc = std::min(std::max(z, zs.front()), zs.back());
    return granflow::compare::interpolate(zs, y, zc);
  };

  std::ofstream csv(dir + "/cg_fields.csv");
  csv << "# synthetic coarse-grained fields with an NGF shear band\n"
      << "r,z,rho,phi,omega,u_theta,p,tau,mu,gdot,I,p_star,pg_star,Bo,valid\n";
  csv.precision(10);
  for (int kz = 0; kz < 47; ++kz)
    for (int kr = 0; kr < 47; ++kr)
    {
      const double r = R_i + (R_o - R_i) * kr / 46.0, z = H * kz / 46.0;
      const double zc = std::min(std::max(z, band.z_min()), band.z_max());
      const double W = band.W_at(zc), Rc = band.R_c_at(zc), A = at(As, z), B = at(Bs, z);
      const double Wcg = std::sqrt(W * W + 2.0 * w * w), x = (r - Rc) / Wcg;
      const double omega = A + B * std::erf(x) + noise(gen);
      // gdot = 1/2 |d u_theta/dr - u_theta/r| = pi f r |d omega/dr| (Eq. 2.4, swirl only)
      const double gdot =
          M_PI * f * r * std::abs(B) * 2.0 / std::sqrt(M_PI) * std::exp(-x * x) / Wcg;
      const double p  = 0.6 * m.particle_density * m.gravity * std::max(H - z, 1e-4);
      const auto   n  = dimensionless_numbers(m, std::max(gdot, 1e-9), p).value;
      const double mu = law.evaluate(n).mu * (1.0 + mu_noise(gen));
      csv << r << ',' << z << ',' << 0.6 * m.particle_density << ",0.6," << omega << ','
          << 2 * M_PI * r * f * omega << ',' << p << ',' << mu * p << ',' << mu << ',' << gdot
          << ',' << n.I << ',' << n.p_star << ',' << n.pg_star << ",0,1\n";
    }
  std::ofstream json(dir + "/cg_summary.json");
  json << "{\"width_m\": " << w << ",\n \"geometry\": {\"type\": \"split bottom\", \"R_i\": " << R_i
       << ", \"R_s\": " << R_s << ", \"R_o\": " << R_o << ", \"H\": " << H
       << ", \"rotation_frequency\": " << f << ", \"mean_diameter\": " << m.particle_diameter
       << ", \"particle_density\": " << m.particle_density << ", \"gravity\": " << m.gravity
       << "},\n \"material\": {\"contact_stiffness\": " << m.contact_stiffness
       << ", \"surface_tension\": 0, \"contact_angle_deg\": 20},\n \"grid\": {\"r_min\": " << R_i
       << ", \"r_max\": " << R_o << "}}\n";
  std::cout << "wrote " << dir << "/cg_fields.csv\n";
  return 0;
}
