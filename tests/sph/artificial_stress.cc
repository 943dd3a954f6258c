// Artificial stress R = -(1/rho^2) sum_k g(s_k) n_k n_k^T, g(s) = eps_t s for
// s > 0 and eps_c |s| otherwise. The 3D form (closed-form eigenvalues and
// projectors, no eigenvectors) against tensors built from known principal
// stresses and directions, repeated, nearly repeated (1e-9 apart) and nearly
// zero (1e-12) ones included, at scales from subnormal to 1e300, and against
// Eigen's iterative decomposition on random tensors; exact cases (uniaxial,
// hydrostatic, pure shear); the 2D closed form against Eigen.

#include <crater/sph/artificial_stress.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/QR>

#include <cmath>
#include <random>

#include "../tests.h"

using namespace crater_tests;
using crater::sph::artificial_stress;
using crater::sph::Mat;

constexpr double rho = 2510., s0 = 1.7e9, eps_t = 0.3;

/** R from principal stresses @p l and directions (columns of @p Q). */
template <int dim>
Mat<dim>
from_principal(const Eigen::Matrix<double, dim, 1> &l,
               const Mat<dim>                      &Q,
               const double                         eps_c)
{
  Mat<dim> R = Mat<dim>::Zero();
  for (int k = 0; k < dim; ++k)
    {
      const double g = l[k] > 0 ? eps_t * l[k] : -eps_c * l[k];
      R += (-g / (rho * rho)) * Q.col(k) * Q.col(k).transpose();
    }
  return R;
}

/** A random rotation (QR of a Gaussian matrix). */
template <int dim>
Mat<dim>
rotation(std::mt19937 &rng)
{
  std::normal_distribution<double> n;
  Mat<dim>                         a;
  for (int i = 0; i < dim; ++i)
    for (int j = 0; j < dim; ++j)
      a(i, j) = n(rng);
  return Eigen::HouseholderQR<Mat<dim>>(a).householderQ();
}

/** The largest |R - R_ref| (entry) over |sigma| (largest entry) / rho^2,
 * for eps_c = 0 and 0.2. */
template <int dim>
double
error(const Mat<dim>                      &sigma,
      const Eigen::Matrix<double, dim, 1> &l,
      const Mat<dim>                      &Q)
{
  double e = 0;
  for (const double eps_c : {0.0, 0.2})
    e = std::max(e,
                 (artificial_stress<dim>(sigma, eps_t, eps_c, rho)
                  - from_principal<dim>(l, Q, eps_c))
                   .cwiseAbs()
                   .maxCoeff());
  return e / (sigma.cwiseAbs().maxCoeff() / (rho * rho));
}

/** The same against Eigen's iterative eigen-decomposition of @p sigma. */
template <int dim>
double
error_against_eigen(const Mat<dim> &sigma)
{
  Eigen::SelfAdjointEigenSolver<Mat<dim>> eig(sigma);
  return error<dim>(sigma, eig.eigenvalues(), eig.eigenvectors());
}

int
main()
{
  std::mt19937                           rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const double                           unit = eps_t * s0 / (rho * rho);

  // Exact cases in rotated axes.
  const Mat<3>          Q  = rotation<3>(rng);
  const Eigen::Vector3d e1 = Q.col(0), e2 = Q.col(1);
  check("uniaxial tension: R = -eps s n n^T / rho^2 to 1e-15",
        (artificial_stress<3>(s0 * e1 * e1.transpose(), eps_t, 0, rho)
         + unit * e1 * e1.transpose())
            .cwiseAbs()
            .maxCoeff()
          <= 1e-15 * unit);
  check("hydrostatic tension: R = -eps p I / rho^2 to 1e-15",
        (artificial_stress<3>(s0 * Mat<3>::Identity(), eps_t, 0, rho)
         + unit * Mat<3>::Identity())
            .cwiseAbs()
            .maxCoeff()
          <= 1e-15 * unit);
  check(
    "hydrostatic compression, eps_c = 0: R = 0 exactly",
    artificial_stress<3>(-s0 * Mat<3>::Identity(), eps_t, 0, rho).isZero(0.0));
  // Pure shear: +s0 along (e1 + e2)/sqrt 2, -s0 along (e1 - e2)/sqrt 2.
  const Eigen::Vector3d m = (e1 + e2) / std::sqrt(2.),
                        w = (e1 - e2) / std::sqrt(2.);
  const Mat<3> shear      = s0 * (e1 * e2.transpose() + e2 * e1.transpose());
  check("pure shear, eps_c = 0.2: both principal parts to 1e-15",
        (artificial_stress<3>(shear, eps_t, 0.2, rho)
         + (eps_t * s0 * m * m.transpose() + 0.2 * s0 * w * w.transpose())
             / (rho * rho))
            .cwiseAbs()
            .maxCoeff()
          <= 1e-15 * unit);

  // Scale: every product of the decomposition would underflow at 1e-300 Pa
  // or overflow at 1e300 Pa without the exact power-of-two scaling; a
  // subnormal 1e-310 Pa is itself rounded to 5e-14 of its value.
  {
    const Eigen::Vector3d d(1.0, -0.4, 0.25);
    const Mat<3>          sigma = Q * d.asDiagonal() * Q.transpose();
    const Mat<3>          ref   = crater::sph::positive_part(sigma);
    double                worst = 0, worst_sub = 0;
    for (const double f : {1e-300, 1e-150, 1e150, 1e300})
      worst = std::max(worst,
                       (crater::sph::positive_part(f * sigma) / f - ref)
                         .cwiseAbs()
                         .maxCoeff());
    worst_sub = (crater::sph::positive_part(1e-310 * sigma) / 1e-310 - ref)
                  .cwiseAbs()
                  .maxCoeff();
    std::cout << "scaled tensors: largest error " << worst
              << ", subnormal: " << worst_sub << "\n";
    check("tensors scaled by 1e-300 to 1e300: the positive part scales, to "
          "1e-15 of |sigma|",
          worst <= 1e-15,
          num(worst));
    check("a subnormal tensor (1e-310): the positive part scales, to 1e-12 "
          "of |sigma|",
          worst_sub <= 1e-12,
          num(worst_sub));
  }

  // Known principal stresses (in units of s0) and random directions.
  const double           pattern[][3] = {{1, 1, -1},
                                         {1, -1, -1},
                                         {1, 1 + 1e-9, -0.5},
                                         {-1, -1 - 1e-9, 0.5},
                                         {1, 1e-12, -1},
                                         {1, -1e-12, -1},
                                         {1e-12, -1, -1},
                                         {-1e-12, 1, 1},
                                         {1e-12, 1e-12, -1},
                                         {-1e-12, -1e-12, 1},
                                         {1, 1, 1e-12},
                                         {2, -1, 0},
                                         {1, 1e-9, -1e-9},
                                         {-1, 1e-9, -1e-9},
                                         {1, 1e-12, -1e-12},
                                         {1e-9, -1e-9, 0},
                                         {1, 1 - 1e-7, -1e-3},
                                         // Nearly traceless: small next to |sigma|.
                                         {1, 0, -1 + 1e-6},
                                         {-1, 0, 1 - 1e-6}};
  constexpr unsigned int n_patterns   = sizeof(pattern) / sizeof(pattern[0]);
  // Directions: random, a random turn about z (one principal axis on a
  // coordinate axis, as at a symmetry plane), and the coordinate axes.
  std::uniform_real_distribution<double> angle(0, 2 * M_PI);
  double                                 e_built = 0;
  for (unsigned int t = 0; t < n_patterns * 3 * 2000; ++t)
    {
      const double         *l = pattern[t % n_patterns];
      const Eigen::Vector3d d(s0 * l[0], s0 * l[1], s0 * l[2]);
      const unsigned int    kind = (t / n_patterns) % 3;
      const Mat<3>          q
        = kind == 0 ?
            rotation<3>(rng) :
          kind == 1 ?
            Mat<3>(Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ())) :
            Mat<3>::Identity();
      const Mat<3> sigma = q * d.asDiagonal() * q.transpose();
      e_built            = std::max(e_built, error<3>(sigma, d, q));
    }
  std::cout << "3D, known principal stresses: largest error " << e_built
            << " of |sigma|\n";
  check("3D tensors of known principal stresses (repeated, 1e-9 apart, "
        "1e-12 of the largest, nearly traceless; random, turned about z and "
        "axis-aligned; 114,000): R to 1e-14 of |sigma|",
        e_built <= 1e-14,
        num(e_built));

  double e_random = 0, e_2d = 0;
  for (unsigned int t = 0; t < 100000; ++t)
    {
      Mat<3> s;
      for (int i = 0; i < 3; ++i)
        for (int j = i; j < 3; ++j)
          s(i, j) = s(j, i) = s0 * u(rng);
      e_random = std::max(e_random, error_against_eigen<3>(s));
      Mat<2> s2;
      s2 << s(0, 0), s(0, 1), s(0, 1), s(1, 1);
      e_2d = std::max(e_2d, error_against_eigen<2>(s2));
    }
  std::cout << "3D random: largest difference " << e_random
            << " of |sigma|; 2D random: " << e_2d << "\n";
  // Eigen's own decomposition is accurate to a few 1e-15 of |sigma|.
  check("3D random tensors (100,000): R equals Eigen's iterative "
        "decomposition's to 2e-14 of |sigma|",
        e_random <= 2e-14,
        num(e_random));
  check("2D random tensors (100,000): the 2D closed form equals Eigen's to "
        "2e-14 of |sigma|",
        e_2d <= 2e-14,
        num(e_2d));
  return finish();
}
