#ifndef crater_sph_artificial_stress_h
#define crater_sph_artificial_stress_h

#include <crater/sph/particles.h>

namespace crater
{
  namespace sph
  {
    /**
     * Monaghan's artificial stress (Gray, Monaghan & Swift 2001):
     * R = -(1/rho^2) sum_k g(s_k) n_k n_k^T over the principal stresses s_k
     * and directions n_k of @p sigma, with g(s) = eps_tension s for s > 0 and
     * eps_compression |s| for s < 0: an extra pressure that repels close
     * particles where the glass is in tension (and, if eps_compression > 0,
     * in compression).
     */
    template <int dim>
    Mat<dim>
    artificial_stress(const Mat<dim> &sigma,
                      double          eps_tension,
                      double          eps_compression,
                      double          rho);

    /**
     * The positive part sum_{s_k > 0} s_k n_k n_k^T of the symmetric 3x3
     * tensor @p s, from its eigenvalues alone: R above is
     * -(1/rho^2) ((eps_t + eps_c) s_+ - eps_c s).
     */
    Mat<3>
    positive_part(const Mat<3> &s);
  } // namespace sph
} // namespace crater

#endif
