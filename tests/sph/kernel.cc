// Cubic spline kernel: normalisation in 2D and 3D (the integral of W over a
// fine lattice is 1), dW/dr against a finite difference, W'(r)/r finite at
// r = 0, compact support at 2h, exact antisymmetry of the pair gradient, and
// the vectorised kernel of the pair loops equal to the scalar one.

#include <crater/sph/kernel.h>

#include <cmath>
#include <vector>

#include "../tests.h"

using namespace crater_tests;

template <int dim>
double
lattice_integral(const double h, const double dx)
{
  crater::sph::CubicSplineKernel<dim> W(h);
  const int                           n   = static_cast<int>(2 * h / dx) + 2;
  double                              sum = 0;
  if (dim == 2)
    for (int i = -n; i <= n; ++i)
      for (int j = -n; j <= n; ++j)
        sum += W.value(dx * std::sqrt(double(i * i + j * j)));
  else
    for (int i = -n; i <= n; ++i)
      for (int j = -n; j <= n; ++j)
        for (int k = -n; k <= n; ++k)
          sum += W.value(dx * std::sqrt(double(i * i + j * j + k * k)));
  return sum * std::pow(dx, dim);
}

template <int dim>
void
test_dim()
{
  const std::string d = std::to_string(dim) + "D";
  // A fine lattice integrates W to round-off level; at h = 1.3 dx the SPH sum
  // is the usual partition of unity to about 1%.
  check_relative(d + " integral of W over R^d = 1",
                 lattice_integral<dim>(1.0, 0.01),
                 1.0,
                 1e-4);
  check_relative(d + " lattice sum at h = 1.3 dx",
                 lattice_integral<dim>(1.3, 1.0),
                 1.0,
                 0.02);

  crater::sph::CubicSplineKernel<dim> W(0.7);
  double                              max_err = 0;
  for (double r = 0.01; r < 1.4; r += 0.0137)
    {
      const double e  = 1e-6;
      const double fd = (W.value(r + e) - W.value(r - e)) / (2 * e);
      max_err         = std::max(max_err,
                         std::abs(fd - W.derivative(r))
                           / std::abs(W.derivative(0.7)));
    }
  check(d + " dW/dr matches a central difference to 1e-6",
        max_err < 1e-6,
        "max relative error " + num(max_err));
  check(d + " W'(r)/r finite at r = 0",
        std::isfinite(W.gradient_factor(0.0)) && W.gradient_factor(0.0) < 0);
  check(d + " compact support: W(2h) = 0 and W'(2h) = 0",
        W.value(1.4) == 0.0 && W.derivative(1.4) == 0.0
          && W.value(1.3999) > 0.0);
  check(d + " W continuous at q = 1",
        std::abs(W.value(0.7 * (1 - 1e-12)) - W.value(0.7 * (1 + 1e-12)))
          < 1e-9 * W.value(0.7));

  // grad_i W_ij = F(r) (x_i - x_j) is exactly -grad_j W_ji.
  const double xi[3] = {0.1234567, -0.3456789, 0.2718281};
  const double xj[3] = {-0.2222221, 0.1111119, -0.0987654};
  double       r2    = 0;
  for (int k = 0; k < dim; ++k)
    r2 += (xi[k] - xj[k]) * (xi[k] - xj[k]);
  double r2b = 0;
  for (int k = 0; k < dim; ++k)
    r2b += (xj[k] - xi[k]) * (xj[k] - xi[k]);
  bool exact = true;
  for (int k = 0; k < dim; ++k)
    exact = exact
            && (W.gradient_factor(std::sqrt(r2)) * (xi[k] - xj[k])
                == -(W.gradient_factor(std::sqrt(r2b)) * (xj[k] - xi[k])));
  check(d + " pair gradient antisymmetric to the bit", exact);

  // The vectorised kernel of the pair loops gives the scalar one's values
  // to the last bit, zero from the support on (r^2 just below and at 4h^2
  // included).
  std::vector<double> sq, w(600), f(600);
  for (unsigned int k = 0; k < 597; ++k)
    sq.push_back(std::pow(0.0025 * k, 2));
  const double r2max = W.support_radius() * W.support_radius();
  for (const double s : {std::nextafter(r2max, 0.0), r2max, 0.0})
    sq.push_back(s);
  W.values_and_gradient_factors(sq.size(), sq.data(), w.data(), f.data());
  bool same = true;
  for (unsigned int k = 0; k < sq.size(); ++k)
    {
      double wk = 0, fk = 0;
      if (sq[k] < r2max)
        W.value_and_gradient_factor(std::sqrt(sq[k]), wk, fk);
      same = same && w[k] == wk && f[k] == fk;
    }
  check(d + " vectorised W and W'/r equal the scalar ones to the bit", same);
}

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  test_dim<2>();
  test_dim<3>();
  return finish();
}
