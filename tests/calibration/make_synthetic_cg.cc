// Writes a synthetic `granflow cg` output directory (cg_fields.csv, cg_summary.json): an erf
// shear band omega = 1/2 + 1/2 erf((r - R_c(z))/W(z)) in the thesis cell, R_c = 85 mm - 0.4 z,
// W = max(W_top (1 - (1 - z/H)^2)^beta, 1 mm) with W_top = 12 mm, beta = 0.6, lithostatic
// pressure, and mu from the generalized law with the thesis coefficients (rheology/
// friction_law.h defaults) plus 1% noise. Used by the command-line tests of `granflow calibrate`,
// which assert the recovered coefficients and band against these true values.
//   make_synthetic_cg DIRECTORY [SURFACE_TENSION [SEED [DIAMETER [R_C_SHIFT [FREQUENCY
//                     [CREEP_EXPONENT]]]]]]
// SURFACE_TENSION > 0 makes a wet run (Bo = pi d sigma cos 20deg / (p d^2), f_c = 1 + a Bo);
// DIAMETER changes the particle diameter written to cg_summary.json (a different material);
// R_C_SHIFT [m] moves the band centre to R_c = 85 mm + R_C_SHIFT - 0.4 z. FREQUENCY [rev/s]
// (default 0.01) is the rotation rate (gdot and I scale with it); CREEP_EXPONENT n makes the
// creep number rate dependent, I* = 4.85e-5 (FREQUENCY / 0.01)^n (Sec. 2.4); with FREQUENCY
// given, cg_summary.json also carries dem_seed = SEED.
#include "rheology/friction_law.h"
#include "rheology/material.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <sys/stat.h>

int main(int argc, char **argv)
{
  if (argc < 2 || argc > 8)
  {
    std::cerr << "usage: make_synthetic_cg DIRECTORY [SURFACE_TENSION [SEED [DIAMETER "
                 "[R_C_SHIFT [FREQUENCY [CREEP_EXPONENT]]]]]]\n";
    return 2;
  }
  const std::string dir = argv[1];
  ::mkdir(dir.c_str(), 0755);
  using namespace granflow::rheology;
  Material m; // thesis material, dry unless a surface tension is given
  if (argc > 2)
    m.surface_tension = std::stod(argv[2]);
  if (argc > 4)
    m.particle_diameter = std::stod(argv[4]);
  const double         shift = argc > 5 ? std::stod(argv[5]) : 0.0;
  const double         f     = argc > 6 ? std::stod(argv[6]) : 0.01;
  FrictionCoefficients coefficients; // thesis values
  if (argc > 7)
    coefficients.I_star *= std::pow(f / 0.01, std::stod(argv[7]));
  const GeneralizedFriction        law(coefficients, FactorSwitches{});
  const double                     H = 0.04, R_i = 0.0147, R_o = 0.11, W_top = 0.012, beta = 0.6;
  std::mt19937                     gen(argc > 3 ? std::stoi(argv[3]) : 3);
  std::normal_distribution<double> noise(0.0, 0.01);

  std::ofstream csv(dir + "/cg_fields.csv");
  csv << "# synthetic coarse-grained fields\n"
      << "r,z,rho,phi,omega,u_theta,p,tau,mu,gdot,I,p_star,pg_star,Bo,valid\n";
  csv.precision(10);
  for (int kz = 0; kz < 47; ++kz)
    for (int kr = 0; kr < 47; ++kr)
    {
      const double r = R_i + (R_o - R_i) * kr / 46.0, z = H * kz / 46.0;
      const double s = 1 - z / H, W = std::max(W_top * std::pow(1 - s * s, beta), 1e-3);
      const double Rc = 0.085 + shift - 0.4 * z, x = (r - Rc) / W;
      const double omega = 0.5 + 0.5 * std::erf(x);
      // gdot = 1/2 |d u_theta/dr - u_theta/r| = pi f r d omega/dr (Eq. 2.4, swirl only)
      const double gdot = M_PI * f * r * std::exp(-x * x) / (std::sqrt(M_PI) * W) * 2.0 * 0.5;
      const double p    = 0.6 * m.particle_density * m.gravity * std::max(H - z, 1e-4);
      const auto   n    = dimensionless_numbers(m, gdot, p).value;
      const double mu   = law.evaluate(n).mu * (1.0 + noise(gen));
      csv << r << ',' << z << ',' << 0.6 * m.particle_density << ",0.6," << omega << ','
          << 2 * M_PI * r * f * omega << ',' << p << ',' << mu * p << ',' << mu << ',' << gdot
          << ',' << n.I << ',' << n.p_star << ',' << n.pg_star << ',' << n.Bo << ",1\n";
    }
  std::ofstream json(dir + "/cg_summary.json");
  json << "{\"geometry\": {\"H\": " << H << ", \"mean_diameter\": " << m.particle_diameter
       << ", \"particle_density\": " << m.particle_density << ", \"gravity\": " << m.gravity
       << ", \"rotation_frequency\": " << f
       << "},\n \"material\": {\"contact_stiffness\": " << m.contact_stiffness
       << ", \"surface_tension\": " << m.surface_tension
       << ", \"contact_angle_deg\": 20},\n \"grid\": {\"r_min\": " << R_i << ", \"r_max\": " << R_o
       << "}";
  if (argc > 6)
    json << ",\n \"dem_seed\": " << (argc > 3 ? std::stoi(argv[3]) : 3);
  json << "}\n";
  std::cout << "wrote " << dir << "/cg_fields.csv\n";
  return 0;
}
