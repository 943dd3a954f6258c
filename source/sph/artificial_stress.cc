#include <crater/sph/artificial_stress.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace crater
{
  namespace sph
  {
    namespace
    {
      /** A symmetric 3x3 tensor by its six components (xx, yy, zz, xy, xz,
       * yz): the positive part below in plain scalar arithmetic, which the
       * compiler keeps in registers. */
      struct Sym
      {
        double xx, yy, zz, xy, xz, yz;

        double
        trace() const
        {
          return xx + yy + zz;
        }

        /** The sum of squares of all nine entries. */
        double
        norm_square() const
        {
          return xx * xx + yy * yy + zz * zz
                 + 2 * (xy * xy + xz * xz + yz * yz);
        }

        double
        minor2() const
        {
          return xx * yy - xy * xy;
        }

        double
        det() const
        {
          return xx * (yy * zz - yz * yz) - xy * (xy * zz - yz * xz)
                 + xz * (xy * yz - yy * xz);
        }

        /** x A + y B + z I. */
        static Sym
        combine(const double x,
                const Sym   &A,
                const double y,
                const Sym   &B,
                const double z)
        {
          return {x * A.xx + y * B.xx + z,
                  x * A.yy + y * B.yy + z,
                  x * A.zz + y * B.zz + z,
                  x * A.xy + y * B.xy,
                  x * A.xz + y * B.xz,
                  x * A.yz + y * B.yz};
        }

        /** A A (symmetric: the factors commute). */
        Sym
        square() const
        {
          return {xx * xx + xy * xy + xz * xz,
                  xy * xy + yy * yy + yz * yz,
                  xz * xz + yz * yz + zz * zz,
                  xx * xy + xy * yy + xz * yz,
                  xx * xz + xy * yz + xz * zz,
                  xy * xz + yy * yz + yz * zz};
        }
      };

      /** 2^k for |k| <= 1022, from its bits. */
      inline double
      pow2(const int k)
      {
        const std::uint64_t bits = std::uint64_t(k + 1023) << 52;
        double              x;
        std::memcpy(&x, &bits, sizeof(x));
        return x;
      }

      /** Whether @p b, scaled so that its largest entry is in [1, 2), is
       * clearly positive definite: Sylvester's criterion with every leading
       * minor above 1e-8, far above round-off (about 1e-15 here), so that
       * the smallest eigenvalue is above about 3e-10 and computed
       * eigenvalues are positive too. (A margin relative to the trace would
       * not do: a tensor with principal stresses 1, 0 and -1 + 1e-6 has a
       * trace of 1e-6.) */
      bool
      clearly_positive_definite(const Sym &b)
      {
        return b.xx > 1e-8 && b.minor2() > 1e-8 && b.det() > 1e-8;
      }
    } // namespace



    Mat<3>
    positive_part(const Mat<3> &s)
    {
      // Scaling by powers of two (exact) keeps every product below in
      // range; in two factors, so that a subnormal |s| scales too.
      const double m = s.cwiseAbs().maxCoeff();
      if (m == 0)
        return Mat<3>::Zero();
      const int    e = std::ilogb(m), e1 = e / 2, e2 = e - e1;
      const double f1 = pow2(-e1), f2 = pow2(-e2);
      const Sym    a{s(0, 0) * f1 * f2,
                  s(1, 1) * f1 * f2,
                  s(2, 2) * f1 * f2,
                  s(0, 1) * f1 * f2,
                  s(0, 2) * f1 * f2,
                  s(1, 2) * f1 * f2};
      // Most of a glass under impact is in compression: no eigenvalues
      // needed for a definite tensor.
      if (clearly_positive_definite(Sym::combine(-1, a, 0, a, 0)))
        return Mat<3>::Zero();
      if (clearly_positive_definite(a))
        return s;

      // The eigenvalues in closed form (Smith 1961): a = q I + p b with
      // det(b) / 2 = cos(3 phi).
      const double q  = a.trace() / 3;
      const Sym    b  = Sym::combine(1, a, 0, a, -q);
      const double p2 = b.norm_square() / 6;
      const double p  = std::sqrt(p2);
      if (p == 0) // isotropic (the definiteness tests take it before here)
        return q > 0 ? s : Mat<3>::Zero();
      const double r   = std::clamp(b.det() / (2 * p2 * p), -1., 1.);
      const double phi = std::acos(r) / 3; // in [0, pi/3]
      const double c = std::cos(phi), sq3s = std::sqrt(3.) * std::sin(phi);
      // Of the three eigenvalues q + 2 p cos(phi + 2 pi k / 3), the one
      // farthest from the other two (k = 0 for phi < pi/6, the smallest
      // otherwise) is accurate to round-off; near a repeated pair acos loses
      // half the digits, but only in the pair's split, which is taken from
      // the tensor below instead.
      const bool   top = phi < 3.14159265358979323846 / 6;
      const double li  = top ? q + 2 * p * c : q - p * (c + sq3s);
      // Its projector is (b - m_j I)(b - m_k I) / ((m - m_j)(m - m_k))
      // (Sylvester's formula, m = l - q), and with m_j + m_k = -m,
      // m_j m_k = m^2 - 3 p^2 it needs m alone:
      // (b^2 + m b + (m^2 - 3 p^2) I) / (3 (m^2 - p^2)), where the
      // denominator is at least 6 p^2.
      const double mu = li - q;
      const double k  = 1 / (3 * (mu * mu - p2));
      const Sym    Pi
        = Sym::combine(k, b.square(), k * mu, b, k * (mu * mu - 3 * p2));
      // In the pair's plane (projector I - Pi), a is m_pair (I - Pi) + D with
      // |D|^2 = 2 h^2 for the pair m_pair -+ h: the split from D's entries
      // is accurate to round-off of |a|.
      const double m_pair = 0.5 * (3 * q - li);
      const Sym    a_pair = Sym::combine(1, a, -li, Pi, 0);
      const Sym    D      = Sym::combine(1, a_pair, m_pair, Pi, -m_pair);
      const double h      = std::sqrt(0.5 * D.norm_square());
      const double lj = m_pair - h, lk = m_pair + h;
      // The tensile part: li Pi if li > 0; the pair's whole part if both
      // are tensile; if the pair straddles zero, lk (D + h (I - Pi)) / (2 h).
      const double x = std::max(li, 0.);
      Sym          pos;
      if (lj >= 0)
        pos = Sym::combine(x, Pi, 1, a_pair, 0);
      else if (lk > 0)
        {
          const double t = lk / (2 * h);
          pos            = Sym::combine(x - t * h, Pi, t, D, t * h);
        }
      else
        pos = Sym::combine(x, Pi, 0, Pi, 0);
      Mat<3> out;
      out << pos.xx, pos.xy, pos.xz, pos.xy, pos.yy, pos.yz, pos.xz, pos.yz,
        pos.zz;
      return (out * pow2(e1)) * pow2(e2);
    }



    template <int dim>
    Mat<dim>
    artificial_stress(const Mat<dim> &sigma,
                      const double    eps_tension,
                      const double    eps_compression,
                      const double    rho)
    {
      const double f = -1.0 / (rho * rho);
      if constexpr (dim == 2)
        {
          // Closed form: lambda = m +- r, and the projector on the first
          // principal direction is (sigma - lambda_2 I) / (lambda_1 -
          // lambda_2).
          auto g = [&](const double s) {
            return s > 0 ? eps_tension * s : -eps_compression * s;
          };
          const double m  = 0.5 * (sigma(0, 0) + sigma(1, 1));
          const double dd = 0.5 * (sigma(0, 0) - sigma(1, 1));
          const double r  = std::sqrt(dd * dd + sigma(0, 1) * sigma(0, 1));
          const double l1 = m + r, l2 = m - r;
          if (l1 <= 0 && eps_compression == 0)
            return Mat<dim>::Zero();
          if (r <= 1e-14 * std::abs(m))
            return (f * g(m)) * Mat<dim>::Identity();
          const Mat<dim> P1 = (sigma - l2 * Mat<dim>::Identity()) * (0.5 / r);
          const Mat<dim> P2 = Mat<dim>::Identity() - P1;
          return f * (g(l1) * P1 + g(l2) * P2);
        }
      else
        {
          // g(s) = eps_t s_+ + eps_c (-s)_+, and (-sigma)_+ = sigma_+ - sigma.
          const Mat<3> sp = positive_part(sigma);
          if (eps_compression == 0)
            return (f * eps_tension) * sp;
          return f
                 * ((eps_tension + eps_compression) * sp
                    - eps_compression * sigma);
        }
    }

    template Mat<2>
    artificial_stress<2>(const Mat<2> &, double, double, double);
    template Mat<3>
    artificial_stress<3>(const Mat<3> &, double, double, double);
  } // namespace sph
} // namespace crater
