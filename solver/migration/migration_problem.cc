// The deal.II part of the liquid migration: all templates of the component are instantiated here
// (dim = 1 for the x-only reduction, dim = 2 for the x-z / r-z field).
#include "solver/migration/migration_problem.h"

#include "core/input_error.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/fe_field_function.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace granflow::migration
{
struct MigrationProblem::Implementation
{
  virtual ~Implementation()                                                         = default;
  virtual void                set_time_step(double dt)                              = 0;
  virtual void                step()                                                = 0;
  virtual double              total_liquid() const                                  = 0;
  virtual std::vector<double> sample(const std::vector<double> &x, double z) const  = 0;
  virtual double l2_error(const std::function<double(double, double)> &exact) const = 0;
  virtual std::vector<std::pair<double, double>> support_points() const             = 0;
  virtual std::vector<double>                    nodal_values() const               = 0;
  virtual std::string                            vtu() const                        = 0;
  virtual unsigned int                           n_dofs() const                     = 0;
  virtual unsigned int                           n_cells() const                    = 0;
  virtual double                                 h_min() const                      = 0;
  double                                         time                               = 0.0;
  double       start_time = 0.0; ///< time at the last set_time_step()
  unsigned int steps      = 0;   ///< steps since then (time = start + steps dt, no drift)
};



namespace
{
using namespace dealii;

template <int dim>
class Problem : public MigrationProblem::Implementation
{
public:
  explicit Problem(const ProblemSetup &setup);

  void                set_time_step(double dt) override;
  void                step() override;
  double              total_liquid() const override;
  std::vector<double> sample(const std::vector<double> &x, double z) const override;
  double              l2_error(const std::function<double(double, double)> &exact) const override;
  std::vector<std::pair<double, double>> support_points() const override;
  std::vector<double>                    nodal_values() const override;
  std::string                            vtu() const override;
  unsigned int                           n_dofs() const override { return dofs.n_dofs(); }
  unsigned int                           n_cells() const override { return tria.n_active_cells(); }
  double h_min() const override { return GridTools::minimal_cell_diameter(tria); }

private:
  // (x, z) of a point: z is the fixed height in 1D.
  std::pair<double, double> xz(const Point<dim> &p) const
  {
    return {p[0], dim == 2 ? p[dim - 1] : setup.z_fixed};
  }
  double weight(const Point<dim> &p) const { return setup.axisymmetric ? p[0] : 1.0; }
  void   assemble_operators();

  ProblemSetup            setup;
  Triangulation<dim>      tria;
  FE_Q<dim>               fe;
  MappingQ1<dim>          mapping;
  DoFHandler<dim>         dofs;
  std::vector<Point<dim>> points;

  SparsityPattern      sparsity;
  SparseMatrix<double> mass, stiffness, system;
  SparseDirectUMFPACK  solver;
  bool                 factorised = false;
  double               dt         = 0.0;

  Vector<double> Q, diffusivity, rhs;
};



template <int dim>
Problem<dim>::Problem(const ProblemSetup &s)
    : setup(s)
    , fe(s.degree)
{
  if (setup.axisymmetric && setup.x_min < 0.0)
    throw InputError("an axisymmetric migration problem needs r >= 0.");
  Point<dim>                p1, p2;
  std::vector<unsigned int> repetitions(dim);
  p1[0]          = setup.x_min;
  p2[0]          = setup.x_max;
  repetitions[0] = setup.cells_x;
  if (dim == 2)
  {
    p1[dim - 1]          = setup.z_min;
    p2[dim - 1]          = setup.z_max;
    repetitions[dim - 1] = setup.cells_z;
  }
  GridGenerator::subdivided_hyper_rectangle(tria, repetitions, p1, p2);
  dofs.reinit(tria);
  dofs.distribute_dofs(fe);

  points.resize(dofs.n_dofs());
  DoFTools::map_dofs_to_support_points(mapping, dofs, points);

  Q.reinit(dofs.n_dofs());
  diffusivity.reinit(dofs.n_dofs());
  for (unsigned int i = 0; i < dofs.n_dofs(); ++i)
  {
    const auto [x, z] = xz(points[i]);
    diffusivity[i]    = setup.liquid_diffusivity * setup.shear_rate(x, z);
    Q[i]              = setup.initial(x, z);
  }
  rhs.reinit(dofs.n_dofs());

  DynamicSparsityPattern dsp(dofs.n_dofs());
  DoFTools::make_sparsity_pattern(dofs, dsp);
  sparsity.copy_from(dsp);
  mass.reinit(sparsity);
  stiffness.reinit(sparsity);
  system.reinit(sparsity);
  assemble_operators();
}



template <int dim>
void Problem<dim>::assemble_operators()
{
  const QGauss<dim>                    quadrature(fe.degree + 2);
  FEValues<dim>                        fev(mapping,
                    fe,
                    quadrature,
                    update_values | update_gradients | update_quadrature_points |
                        update_JxW_values);
  const unsigned int                   n = fe.n_dofs_per_cell();
  FullMatrix<double>                   cell_mass(n, n), cell_stiffness(n, n);
  std::vector<types::global_dof_index> indices(n);
  std::vector<double>                  D(n), sqrtD(n);

  for (const auto &cell : dofs.active_cell_iterators())
  {
    fev.reinit(cell);
    cell->get_dof_indices(indices);
    for (unsigned int j = 0; j < n; ++j)
    {
      D[j]     = diffusivity[indices[j]];
      sqrtD[j] = std::sqrt(std::max(D[j], 0.0));
    }
    cell_mass      = 0;
    cell_stiffness = 0;
    for (const unsigned int q : fev.quadrature_point_indices())
    {
      const double w = fev.JxW(q) * weight(fev.quadrature_point(q));
      // Interpolants of D and sqrt(D) at the quadrature point (drift and diffusion forms).
      Tensor<1, dim> grad_D;
      double         sqrtD_q = 0.0;
      for (unsigned int k = 0; k < n; ++k)
      {
        grad_D += D[k] * fev.shape_grad(k, q);
        sqrtD_q += sqrtD[k] * fev.shape_value(k, q);
      }
      for (unsigned int i = 0; i < n; ++i)
        for (unsigned int j = 0; j < n; ++j)
        {
          cell_mass(i, j) += fev.shape_value(i, q) * fev.shape_value(j, q) * w;
          double k_ij = 0.0;
          switch (setup.equation)
          {
            case Equation::full: // grad(D_j phi_j) . grad(phi_i), Eq. 6.1
              k_ij = D[j] * (fev.shape_grad(j, q) * fev.shape_grad(i, q));
              break;
            case Equation::drift: // (phi_j grad(D)/2) . grad(phi_i), Eq. 6.6 in x
              k_ij = 0.5 * fev.shape_value(j, q) * (grad_D * fev.shape_grad(i, q));
              break;
            case Equation::diffusion: // sqrt(D) grad(sqrt(D_j) phi_j) . grad(phi_i), Eq. 6.14
              k_ij = sqrtD_q * sqrtD[j] * (fev.shape_grad(j, q) * fev.shape_grad(i, q));
              break;
          }
          cell_stiffness(i, j) += k_ij * w;
        }
    }
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < n; ++j)
      {
        mass.add(indices[i], indices[j], cell_mass(i, j));
        stiffness.add(indices[i], indices[j], cell_stiffness(i, j));
      }
  }
}



template <int dim>
void Problem<dim>::set_time_step(const double time_step)
{
  dt         = time_step;
  start_time = time;
  steps      = 0;
  system.copy_from(mass);
  system.add(dt, stiffness);
  solver.initialize(system);
  factorised = true;
}



template <int dim>
void Problem<dim>::step()
{
  if (!factorised)
    throw std::logic_error("MigrationProblem::step() before set_time_step()");
  // (M + dt K) Q^{n+1} = M Q^n with the factorised matrix. (One step of iterative refinement
  // changed the conservation error only at the 1e-16 level, so it is not done.)
  mass.vmult(rhs, Q);
  Vector<double> next(rhs);
  solver.solve(next);
  Q = next;
  ++steps;
  time = start_time + steps * dt;
}



template <int dim>
double Problem<dim>::total_liquid() const
{
  // 1^T M Q = int Q (r): exact for the discrete field.
  Vector<double> mq(Q.size());
  mass.vmult(mq, Q);
  // Compensated sum: the conservation check looks at relative changes near 1e-15.
  double sum = 0.0, c = 0.0;
  for (const double v : mq)
  {
    const double y = v - c;
    const double t = sum + y;
    c              = (t - sum) - y;
    sum            = t;
  }
  return sum;
}



template <int dim>
std::vector<double> Problem<dim>::sample(const std::vector<double> &x, const double z) const
{
  Functions::FEFieldFunction<dim> field(dofs, Q, mapping);
  std::vector<double>             values(x.size());
  const double                    eps = 1e-10 * (setup.x_max - setup.x_min);
  for (std::size_t k = 0; k < x.size(); ++k)
  {
    Point<dim> p;
    p[0] = std::clamp(x[k], setup.x_min + eps, setup.x_max - eps);
    if (dim == 2)
      p[dim - 1] = std::clamp(z, setup.z_min + eps, setup.z_max - eps);
    values[k] = field.value(p);
  }
  return values;
}



template <int dim>
double Problem<dim>::l2_error(const std::function<double(double, double)> &exact) const
{
  const QGauss<dim> quadrature(fe.degree + 3);
  FEValues<dim>     fev(
      mapping, fe, quadrature, update_values | update_quadrature_points | update_JxW_values);
  std::vector<double> values(quadrature.size());
  double              sum = 0.0;
  for (const auto &cell : dofs.active_cell_iterators())
  {
    fev.reinit(cell);
    fev.get_function_values(Q, values);
    for (const unsigned int q : fev.quadrature_point_indices())
    {
      const auto [x, z] = xz(fev.quadrature_point(q));
      const double e    = values[q] - exact(x, z);
      sum += e * e * fev.JxW(q);
    }
  }
  return std::sqrt(sum);
}



template <int dim>
std::vector<std::pair<double, double>> Problem<dim>::support_points() const
{
  std::vector<std::pair<double, double>> xzs;
  for (const auto &p : points)
    xzs.push_back(xz(p));
  return xzs;
}



template <int dim>
std::vector<double> Problem<dim>::nodal_values() const
{
  return {Q.begin(), Q.end()};
}



template <int dim>
std::string Problem<dim>::vtu() const
{
  Vector<double> gdot(diffusivity), flux_potential(Q.size());
  gdot /= setup.liquid_diffusivity;
  for (unsigned int i = 0; i < Q.size(); ++i)
    flux_potential[i] = diffusivity[i] * Q[i];

  DataOut<dim> out;
  out.attach_dof_handler(dofs);
  out.add_data_vector(Q, "Q");
  out.add_data_vector(gdot, "shear_rate");
  out.add_data_vector(flux_potential, "D_Q");
  out.build_patches(mapping, fe.degree);
  DataOutBase::VtkFlags flags;
  flags.time = time;
  out.set_flags(flags);
  std::ostringstream s;
  out.write_vtu(s);
  return s.str();
}
} // namespace



MigrationProblem::MigrationProblem(const ProblemSetup &setup)
{
  if (!setup.shear_rate || !setup.initial)
    throw std::invalid_argument("MigrationProblem: shear rate and initial condition are required");
  if (setup.dim == 1)
    impl = std::make_unique<Problem<1>>(setup);
  else if (setup.dim == 2)
    impl = std::make_unique<Problem<2>>(setup);
  else
    throw std::invalid_argument("MigrationProblem: dim must be 1 or 2");
}

MigrationProblem::~MigrationProblem() = default;

void MigrationProblem::set_time_step(const double dt)
{
  impl->set_time_step(dt);
}

void MigrationProblem::step()
{
  impl->step();
}

double MigrationProblem::time() const
{
  return impl->time;
}

double MigrationProblem::total_liquid() const
{
  return impl->total_liquid();
}

std::vector<double> MigrationProblem::sample(const std::vector<double> &x, const double z) const
{
  return impl->sample(x, z);
}

double MigrationProblem::l2_error(const std::function<double(double, double)> &exact) const
{
  return impl->l2_error(exact);
}

std::vector<std::pair<double, double>> MigrationProblem::support_points() const
{
  return impl->support_points();
}

std::vector<double> MigrationProblem::nodal_values() const
{
  return impl->nodal_values();
}

std::string MigrationProblem::vtu() const
{
  return impl->vtu();
}

unsigned int MigrationProblem::n_dofs() const
{
  return impl->n_dofs();
}

unsigned int MigrationProblem::n_cells() const
{
  return impl->n_cells();
}

double MigrationProblem::h_min() const
{
  return impl->h_min();
}
} // namespace granflow::migration
