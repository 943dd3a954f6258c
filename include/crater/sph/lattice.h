#ifndef crater_sph_lattice_h
#define crater_sph_lattice_h

#include <crater/sph/particles.h>

#include <array>

namespace crater
{
  namespace sph
  {
    /**
     * Visit every site of the index box lo <= i < hi (per axis) of a
     * lattice, x fastest and the last axis slowest: the one loop by which
     * every scene lays out its particles, in the order that keeps
     * neighbours close in memory.
     */
    template <int dim, typename Visitor>
    inline void
    for_each_lattice_site(const std::array<int, dim> &lo,
                          const std::array<int, dim> &hi,
                          const Visitor              &visit)
    {
      for (int d = 0; d < dim; ++d)
        if (hi[d] <= lo[d])
          return;
      std::array<int, dim> i = lo;
      while (true)
        {
          visit(static_cast<const std::array<int, dim> &>(i));
          int d = 0;
          while (d < dim && ++i[d] == hi[d])
            {
              i[d] = lo[d];
              ++d;
            }
          if (d == dim)
            return;
        }
    }

    /**
     * The cell-centred sites x = (i + 1/2) dx of a bar from the origin: @p n
     * sites along x, @p m along every other axis; @p visit gets the
     * position and the index (the verification bars and plates).
     */
    template <int dim, typename Visitor>
    inline void
    for_each_bar_site(const int      n,
                      const int      m,
                      const double   dx,
                      const Visitor &visit)
    {
      std::array<int, dim> lo{}, hi;
      hi[0] = n;
      for (int d = 1; d < dim; ++d)
        hi[d] = m;
      for_each_lattice_site<dim>(lo, hi, [&](const std::array<int, dim> &i) {
        Vec<dim> x;
        for (int d = 0; d < dim; ++d)
          x[d] = (i[d] + 0.5) * dx;
        visit(static_cast<const Vec<dim> &>(x), i);
      });
    }
  } // namespace sph
} // namespace crater

#endif
