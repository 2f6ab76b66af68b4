// Writes a synthetic `granflow cg` output directory (cg_fields.csv, cg_summary.json): an erf
// shear band omega = 1/2 + 1/2 erf((r - R_c(z))/W(z)) in the thesis cell, lithostatic pressure,
// and mu from the generalized law with the thesis coefficients plus 1% noise. Used by the
// command-line tests of `granflow calibrate`.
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
  if (argc != 2)
  {
    std::cerr << "usage: make_synthetic_cg DIRECTORY\n";
    return 2;
  }
  const std::string dir = argv[1];
  ::mkdir(dir.c_str(), 0755);
  using namespace granflow::rheology;
  Material                  m; // thesis material, dry
  const GeneralizedFriction law(FrictionCoefficients{}, FactorSwitches{});
  const double              H = 0.04, f = 0.01, R_i = 0.0147, R_o = 0.11, W_top = 0.012, beta = 0.6;
  std::mt19937              gen(3);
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
      const double Rc = 0.085 - 0.4 * z, x = (r - Rc) / W;
      const double omega = 0.5 + 0.5 * std::erf(x);
      // gdot = 1/2 |d u_theta/dr - u_theta/r| = pi f r d omega/dr (Eq. 2.4, swirl only)
      const double gdot = M_PI * f * r * std::exp(-x * x) / (std::sqrt(M_PI) * W) * 2.0 * 0.5;
      const double p    = 0.6 * m.particle_density * m.gravity * std::max(H - z, 1e-4);
      const auto   n    = dimensionless_numbers(m, gdot, p).value;
      const double mu   = law.evaluate(n).mu * (1.0 + noise(gen));
      csv << r << ',' << z << ',' << 0.6 * m.particle_density << ",0.6," << omega << ','
          << 2 * M_PI * r * f * omega << ',' << p << ',' << mu * p << ',' << mu << ',' << gdot
          << ',' << n.I << ',' << n.p_star << ',' << n.pg_star << ",0,1\n";
    }
  std::ofstream json(dir + "/cg_summary.json");
  json << "{\"geometry\": {\"H\": " << H << ", \"mean_diameter\": " << m.particle_diameter
       << ", \"particle_density\": " << m.particle_density << ", \"gravity\": " << m.gravity
       << ", \"rotation_frequency\": " << f
       << "},\n \"material\": {\"contact_stiffness\": " << m.contact_stiffness
       << ", \"surface_tension\": 0, \"contact_angle_deg\": 20},\n \"grid\": {\"r_min\": " << R_i
       << ", \"r_max\": " << R_o << "}}\n";
  std::cout << "wrote " << dir << "/cg_fields.csv\n";
  return 0;
}
