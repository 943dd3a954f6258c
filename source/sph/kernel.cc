#include <crater/sph/kernel.h>

// Compiled with -fno-math-errno (CMakeLists.txt): a square root that need not
// set errno vectorises. Alone in its file, so that the flag changes no other
// code's rounding (it lets the compiler fuse multiply-adds across a square
// root elsewhere).

namespace crater
{
  namespace sph
  {
    template <int dim>
    void
    CubicSplineKernel<dim>::values_and_gradient_factors(
      const unsigned int n,
      const double *__restrict r2,
      double *__restrict w,
      double *__restrict f) const
    {
      const double r2max = support_radius() * support_radius();
      for (unsigned int k = 0; k < n; ++k)
        {
          // The expressions of value_and_gradient_factor, both branches.
          const double d2    = r2[k];
          const double q     = std::sqrt(d2) * inv_h;
          const double t     = 2.0 - q;
          const double w_in  = norm * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
          const double f_in  = grad_norm * (-3.0 + 2.25 * q);
          const double w_out = norm * 0.25 * t * t * t;
          const double f_out = -grad_norm * 0.75 * t * t / q;
          const bool   in    = d2 < r2max;
          w[k]               = in ? (q < 1.0 ? w_in : w_out) : 0.0;
          f[k]               = in ? (q < 1.0 ? f_in : f_out) : 0.0;
        }
    }

    template class CubicSplineKernel<1>;
    template class CubicSplineKernel<2>;
    template class CubicSplineKernel<3>;
  } // namespace sph
} // namespace crater
