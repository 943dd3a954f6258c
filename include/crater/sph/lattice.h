#ifndef crater_sph_lattice_h
#define crater_sph_lattice_h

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
  } // namespace sph
} // namespace crater

#endif
