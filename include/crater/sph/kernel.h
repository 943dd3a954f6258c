#ifndef crater_sph_kernel_h
#define crater_sph_kernel_h

#include <cmath>

namespace crater
{
  namespace sph
  {
    /**
     * Monaghan's cubic B-spline (paper Eqs. 3-4, with the (2-q)^3 outer
     * branch), support radius 2h. Normalised so that its integral over R^dim
     * is one: sigma = 2/3, 10/(7 pi), 1/pi in 1D, 2D, 3D. Inline because it is
     * evaluated once per particle pair in the hot loops.
     */
    template <int dim>
    class CubicSplineKernel
    {
    public:
      explicit CubicSplineKernel(const double h = 1.0)
      {
        set_smoothing_length(h);
      }

      void
      set_smoothing_length(const double h_)
      {
        h               = h_;
        inv_h           = 1.0 / h;
        const double pi = 3.14159265358979323846;
        const double s  = (dim == 1 ? 2.0 / 3.0 :
                           dim == 2 ? 10.0 / (7.0 * pi) :
                                      1.0 / pi);
        norm            = s * std::pow(inv_h, dim);
        grad_norm       = norm * inv_h * inv_h; // for F = W'(r)/r
      }

      double
      smoothing_length() const
      {
        return h;
      }

      double
      support_radius() const
      {
        return 2.0 * h;
      }

      /** W(r). */
      double
      value(const double r) const
      {
        const double q = r * inv_h;
        if (q < 1.0)
          return norm * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
        if (q < 2.0)
          {
            const double t = 2.0 - q;
            return norm * 0.25 * t * t * t;
          }
        return 0.0;
      }

      /**
       * F(r) = W'(r)/r, so that grad_i W_ij = F(r_ij) (x_i - x_j). Finite at
       * r = 0, which avoids a division there.
       */
      double
      gradient_factor(const double r) const
      {
        const double q = r * inv_h;
        if (q < 1.0)
          return grad_norm * (-3.0 + 2.25 * q);
        if (q < 2.0)
          {
            const double t = 2.0 - q;
            return -grad_norm * 0.75 * t * t / q;
          }
        return 0.0;
      }

      /** W(r) and F(r) = W'(r)/r from one evaluation (hot loops). */
      void
      value_and_gradient_factor(const double r, double &w, double &f) const
      {
        const double q = r * inv_h;
        if (q < 1.0)
          {
            w = norm * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
            f = grad_norm * (-3.0 + 2.25 * q);
          }
        else if (q < 2.0)
          {
            const double t = 2.0 - q;
            w              = norm * 0.25 * t * t * t;
            f              = -grad_norm * 0.75 * t * t / q;
          }
        else
          w = f = 0.0;
      }

      /**
       * W and F = W'/r for the @p n squared distances r2[k]: the values of
       * value_and_gradient_factor(sqrt(r2[k])) to the last bit, zero from
       * r2 = (2h)^2 on. Branch-free and out of line (source/sph/kernel.cc,
       * compiled so that its square root vectorises): in a pair loop the
       * square root and the two branches per pair cost more than the sums
       * that use them. The arrays must not overlap.
       */
      void
      values_and_gradient_factors(unsigned int  n,
                                  const double *r2,
                                  double       *w,
                                  double       *f) const;

      /** dW/dr. */
      double
      derivative(const double r) const
      {
        return gradient_factor(r) * r;
      }

    private:
      double h         = 1;
      double inv_h     = 1;
      double norm      = 1;
      double grad_norm = 1;
    };
  } // namespace sph
} // namespace crater

#endif
