// The nonlocal average of the damage driver (sph::NonlocalAverage,
// Material/JH-2/Damage length): over the 3D body in every geometry, with
// the bell w = (1 - d^2/l^2)^2, the average of f = x^2 at a point inside
// the body is x_i^2 + <s_x^2> with <s_x^2> = l^2/9 (the bell's second
// moment in 3D: int w s^4 / int w s^2 over [0, l] = l^2/3, a third of it
// per axis). Checked on lattices of spacing l/6 (the sum's lattice error
// is below 1% of l^2/9; tolerance 2%):
// - 3D quarter block: f = x^2 + y^2 next to both symmetry planes (their
//   mirror images complete the ball): r_i^2 + 2 l^2/9;
// - plane strain next to the plane x = 0: each particle a prism along z,
//   f = x^2: x_i^2 + l^2/9, and f = y^2 (in-plane, away from the plane);
// - axisymmetric rings (the angle integral in closed form): f = r^2 next
//   to the axis and at r = 2 l: r_i^2 + 2 l^2/9; f = z^2: z_i^2 + l^2/9;
// - a uniform field averages to itself (1 to round-off), a field on one
//   particle reaches no particle farther than l, and a zero field gives 0.

#include <crater/sph/nonlocal.h>

#include <cmath>
#include <vector>

#include "../tests.h"

using namespace crater_tests;
using namespace crater::sph;

namespace
{
  constexpr double rho0 = 2500, l = 1.2e-6, dx = l / 6;

  /** Cell-centred lattice particles in [lo, hi), masses of the geometry. */
  template <int dim>
  ParticleStorage<dim>
  lattice(const Vec<dim> &lo, const Vec<dim> &hi, const Geometry g)
  {
    ParticleStorage<dim> P;
    int                  n[dim];
    for (int a = 0; a < dim; ++a)
      n[a] = int(std::round((hi[a] - lo[a]) / dx));
    const int nz = dim == 3 ? n[2] : 1;
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i)
          {
            Vec<dim> x;
            x[0] = lo[0] + (i + 0.5) * dx;
            x[1] = lo[1] + (j + 0.5) * dx;
            if constexpr (dim == 3)
              x[2] = lo[2] + (k + 0.5) * dx;
            double m = rho0 * std::pow(dx, dim);
            if (g == Geometry::axisymmetric)
              m *= 2 * M_PI * x[0];
            P.add_particle(x, Vec<dim>::Zero(), m, rho0, false, 0);
          }
    P.n_owned = P.size();
    return P;
  }

  /** The index of the particle closest to @p x. */
  template <int dim>
  unsigned int
  closest(const ParticleStorage<dim> &P, const Vec<dim> &x)
  {
    unsigned int best = 0;
    for (unsigned int i = 1; i < P.n_owned; ++i)
      if ((P.x[i] - x).norm() < (P.x[best] - x).norm())
        best = i;
    return best;
  }

  /** Average of f(x) at the particle closest to @p at, minus f there,
   * against @p expected (the second moment term). */
  template <int dim, class F>
  void
  moment(const std::string          &what,
         const ParticleStorage<dim> &P,
         const NonlocalAverage<dim> &A,
         const Vec<dim>             &at,
         F                         &&f,
         const double                expected)
  {
    std::vector<double> field(P.n_owned), avg(P.n_owned);
    for (unsigned int j = 0; j < P.n_owned; ++j)
      field[j] = f(P.x[j]);
    A.average(field.data(), avg.data());
    const unsigned int i = closest(P, at);
    check_relative(what, avg[i] - field[i], expected, 0.02);
  }
} // namespace

int
main()
{
  const double m2 = l * l / 9; // <s_x^2> of the bell in 3D

  {
    // 3D quarter block x, y in [0, 4l), z in [-4l, 0), planes x = 0, y = 0.
    const auto               P      = lattice<3>(Vec<3>(0, 0, -4 * l),
                              Vec<3>(4 * l, 4 * l, 0),
                              Geometry::three_d);
    const std::vector<Plane> planes = {{0, 0.0}, {1, 0.0}};
    NonlocalAverage<3>       A(P, l, Geometry::three_d, planes, rho0);
    moment<3>(
      "3D, f = x^2 + y^2 at the corner of two symmetry planes",
      P,
      A,
      Vec<3>(0, 0, -2 * l),
      [](const Vec<3> &x) { return x[0] * x[0] + x[1] * x[1]; },
      2 * m2);

    std::vector<double> one(P.n_owned, 1.0), avg(P.n_owned);
    A.average(one.data(), avg.data());
    double worst = 0;
    for (const double a : avg)
      worst = std::max(worst, std::abs(a - 1));
    check("3D, a uniform field averages to itself (" + num(worst) + ")",
          worst < 1e-12);

    std::vector<double> spike(P.n_owned, 0.0);
    const unsigned int  s = closest(P, Vec<3>(2 * l, 2 * l, -2 * l));
    spike[s]              = 1;
    A.average(spike.data(), avg.data());
    unsigned int wrong = 0;
    for (unsigned int i = 0; i < P.n_owned; ++i)
      {
        // Lattice points at exactly l (6 spacings) are left out: W = 0
        // there, and round-off decides the side.
        const double d = (P.x[i] - P.x[s]).norm();
        if (std::abs(d - l) > 1e-9 * l && (d < l) != (avg[i] > 0))
          ++wrong;
      }
    check("3D, a field on one particle reaches exactly the particles "
          "within l",
          wrong == 0,
          std::to_string(wrong) + " wrong");

    std::vector<double> zero(P.n_owned, 0.0);
    avg.assign(P.n_owned, 7.0);
    A.average(zero.data(), avg.data());
    bool zeros = true;
    for (const double a : avg)
      zeros = zeros && a == 0;
    check("3D, a zero field averages to 0 everywhere", zeros);
  }

  {
    // Plane strain x in [0, 5l), y in [-5l, 0), plane x = 0.
    const auto P
      = lattice<2>(Vec<2>(0, -5 * l), Vec<2>(5 * l, 0), Geometry::plane_strain);
    NonlocalAverage<2> A(P, l, Geometry::plane_strain, {{0, 0.0}}, rho0);
    moment<2>(
      "plane strain, f = x^2 next to the symmetry plane",
      P,
      A,
      Vec<2>(0, -2.5 * l),
      [](const Vec<2> &x) { return x[0] * x[0]; },
      m2);
    moment<2>(
      "plane strain, f = (y + 2.5 l)^2 inside",
      P,
      A,
      Vec<2>(2.5 * l, -2.5 * l),
      [](const Vec<2> &x) { return std::pow(x[1] + 2.5 * l, 2); },
      m2);
  }

  {
    // Axisymmetric rings r in [0, 5l), z in [-5l, 0).
    const auto P
      = lattice<2>(Vec<2>(0, -5 * l), Vec<2>(5 * l, 0), Geometry::axisymmetric);
    // The axis plane is ignored: the ring integral covers the axis.
    NonlocalAverage<2> A(P, l, Geometry::axisymmetric, {{0, 0.0}}, rho0);
    auto               r2 = [](const Vec<2> &x) { return x[0] * x[0]; };
    moment<2>("axisymmetric, f = r^2 next to the axis",
              P,
              A,
              Vec<2>(0, -2.5 * l),
              r2,
              2 * m2);
    moment<2>("axisymmetric, f = r^2 at r = 2 l",
              P,
              A,
              Vec<2>(2 * l, -2.5 * l),
              r2,
              2 * m2);
    moment<2>(
      "axisymmetric, f = (z + 2.5 l)^2 next to the axis",
      P,
      A,
      Vec<2>(0, -2.5 * l),
      [](const Vec<2> &x) { return std::pow(x[1] + 2.5 * l, 2); },
      m2);
  }
  return finish();
}
