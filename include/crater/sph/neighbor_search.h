#ifndef crater_sph_neighbor_search_h
#define crater_sph_neighbor_search_h

#include <crater/sph/particles.h>

#include <cstdint>
#include <string>
#include <vector>

namespace crater
{
  namespace sph
  {
    /**
     * Verlet neighbour lists from an O(N) cell list. For each owned particle
     * it stores (CSR) every particle, owned or ghost, closer than the list
     * radius = support radius + skin; the pair loops skip those beyond the
     * support. The lists are rebuilt only when some particle has moved more
     * than skin/2 since the last build, which in a solid is rare.
     *
     * Each list is sorted by ParticleStorage::key: its order depends only
     * on the positions, never on the number of threads or ranks, so sums
     * over neighbours are reproducible.
     */
    template <int dim>
    class NeighborList
    {
    public:
      /**
       * Build lists for particles [0, n_owned) against [0, size()). With
       * @p active (one flag per owned particle: an active zone; 1 steps, 0
       * frozen, 2 carried off), only the particles of flag 1 get lists,
       * and with @p active_neighbours only they (and ghosts) are in them;
       * without, all but the carried off are.
       */
      void
      build(const ParticleStorage<dim> &particles,
            double                      list_radius,
            const std::uint8_t         *active            = nullptr,
            bool                        active_neighbours = true);

      /** Positions of the owned particles at the last build. */
      const Vec<dim> *
      positions_at_build() const
      {
        return x_at_build.data();
      }

      unsigned int
      begin(const unsigned int i) const
      {
        return offsets[i];
      }
      unsigned int
      end(const unsigned int i) const
      {
        return offsets[i + 1];
      }
      const unsigned int *
      data() const
      {
        return indices.data();
      }
      std::size_t
      n_pairs() const
      {
        return indices.size();
      }
      unsigned int
      n_builds() const
      {
        return builds;
      }
      double
      radius() const
      {
        return list_radius;
      }

      /** Set the count of builds (a resumed run rebuilds its lists at the
       * positions of the last build, then restores the count). */
      void
      restore_builds(const unsigned int n)
      {
        builds = n;
      }

    private:
      std::vector<unsigned int> offsets;
      std::vector<unsigned int> indices;
      std::vector<Vec<dim>>     x_at_build;
      double                    list_radius = 0;
      unsigned int              builds      = 0;

      // Cell list (kept to avoid reallocation).
      std::vector<unsigned int> cell_start, cell_particles;
    };
  } // namespace sph
} // namespace crater

#endif
