#ifndef crater_sph_lattice_h
#define crater_sph_lattice_h

#include <crater/sph/particles.h>

#include <algorithm>
#include <array>

namespace crater
{
  namespace sph
  {
    /**
     * The most particles a scene may lay out (Run/Maximum particles; the
     * driver sets it before a scene builds, and restores the previous
     * limit, which this returns, when the run ends).
     */
    double
    set_particle_limit(double n);

    /**
     * Throw an InputError before allocating if @p count particles in @p dim
     * dimensions exceed the particle limit or about 80% of the machine's
     * memory (3 KB a particle in 3D, 1.5 KB in 2D, measured), naming the
     * entries that drive the count.
     */
    void
    check_particle_count(double count, int dim);

    /**
     * round(@p length / @p dx) sites along one edge, checked first (one line
     * of sites already counts against the limit) so that no index overflows.
     */
    int
    sites_along(double length, double dx, int dim);

    /**
     * The number of sites of the index box lo <= i < hi (per axis), checked
     * against the limits (check_particle_count): what a scene reserves
     * before it lays them out.
     */
    template <int dim>
    inline unsigned int
    lattice_site_count(const std::array<int, dim> &lo,
                       const std::array<int, dim> &hi)
    {
      double count = 1;
      for (int d = 0; d < dim; ++d)
        count *= std::max(double(hi[d]) - double(lo[d]), 0.0);
      check_particle_count(count, dim);
      return static_cast<unsigned int>(count);
    }

    /**
     * Visit every site of the index box lo <= i < hi (per axis) of a
     * lattice, x fastest and the last axis slowest: the one loop by which
     * every scene lays out its particles, in the order that keeps
     * neighbours close in memory. The box's size is checked first
     * (check_particle_count).
     */
    template <int dim, typename Visitor>
    inline void
    for_each_lattice_site(const std::array<int, dim> &lo,
                          const std::array<int, dim> &hi,
                          const Visitor              &visit)
    {
      if (lattice_site_count<dim>(lo, hi) == 0)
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
