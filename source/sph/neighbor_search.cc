#include <crater/base/memory.h>
#include <crater/sph/neighbor_search.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace crater
{
  namespace sph
  {
    template <int dim>
    void
    NeighborList<dim>::build(const ParticleStorage<dim> &particles,
                             const double                radius,
                             const std::uint8_t         *active,
                             const bool                  active_neighbours)
    {
      list_radius                = radius;
      const unsigned int n       = particles.size();
      const unsigned int n_owned = particles.n_owned;
      const auto        &x       = particles.x;
      if (n == 0)
        {
          // A rank that owns no particle (more ranks than the glass needs).
          offsets.assign(1, 0);
          indices.clear();
          x_at_build.clear();
          ++builds;
          return;
        }

      // The particles that can be neighbours: all, or (an active zone) the
      // owned particles of the zone alone; never glass carried off (2).
      // Ghosts are always candidates.
      const auto candidate = [&](const unsigned int j) {
        return !active || j >= n_owned
               || (active_neighbours ? active[j] == 1 : active[j] != 2);
      };

      // Bounding box and cell grid. Cells are at least `radius` wide; a very
      // spread-out cloud (fragments flying off) gets larger cells instead of
      // an unbounded number of empty ones.
      unsigned int first = 0;
      while (first < n - 1 && !candidate(first))
        ++first;
      Vec<dim> lo = x[first], hi = x[first];
      for (unsigned int i = first + 1; i < n; ++i)
        if (candidate(i))
          {
            lo = lo.cwiseMin(x[i]);
            hi = hi.cwiseMax(x[i]);
          }
      double                cell = radius;
      std::array<long, dim> n_cells;
      for (;;)
        {
          double total = 1;
          for (int d = 0; d < dim; ++d)
            {
              n_cells[d] = std::max(
                1L, static_cast<long>(std::floor((hi[d] - lo[d]) / cell)) + 1);
              total *= n_cells[d];
            }
          if (total <= 8.0 * n + 64)
            break;
          cell *= 1.5;
        }
      long n_total_cells = 1;
      for (int d = 0; d < dim; ++d)
        n_total_cells *= n_cells[d];

      // Clamped into the grid: an owned particle of the zone's lists may
      // lie beyond the candidates' box (it is then far from all but the
      // nearest cells, which the clamp keeps).
      auto cell_coord = [&](const Vec<dim> &p) {
        std::array<long, dim> c;
        for (int d = 0; d < dim; ++d)
          c[d] = std::clamp<long>(static_cast<long>(
                                    std::floor((p[d] - lo[d]) / cell)),
                                  0L,
                                  n_cells[d] - 1);
        return c;
      };
      auto cell_index = [&](const std::array<long, dim> &c) {
        long k = c[dim - 1];
        for (int d = dim - 2; d >= 0; --d)
          k = k * n_cells[d] + c[d];
        return k;
      };

      // Counting sort of particles into cells (serial: O(N), deterministic).
      std::vector<unsigned int> cell_of(n);
      cell_start.assign(n_total_cells + 1, 0);
      unsigned int n_candidates = 0;
      for (unsigned int i = 0; i < n; ++i)
        if (candidate(i))
          {
            cell_of[i]
              = static_cast<unsigned int>(cell_index(cell_coord(x[i])));
            ++cell_start[cell_of[i] + 1];
            ++n_candidates;
          }
      for (long c = 0; c < n_total_cells; ++c)
        cell_start[c + 1] += cell_start[c];
      cell_particles.resize(n_candidates);
      {
        std::vector<unsigned int> fill(cell_start.begin(),
                                       cell_start.end() - 1);
        for (unsigned int i = 0; i < n; ++i)
          if (candidate(i))
            cell_particles[fill[cell_of[i]]++] = i;
      }

      const double r2 = radius * radius;
      // Visit the 3^dim neighbouring cells of particle i, call f(j).
      auto for_each_candidate = [&](const unsigned int i, auto &&f) {
        const auto            c = cell_coord(x[i]);
        std::array<long, dim> o;
        const int             n_offsets = (dim == 2 ? 9 : 27);
        for (int k = 0; k < n_offsets; ++k)
          {
            int  kk     = k;
            bool inside = true;
            for (int d = 0; d < dim; ++d)
              {
                o[d] = c[d] + (kk % 3) - 1;
                kk /= 3;
                if (o[d] < 0 || o[d] >= n_cells[d])
                  inside = false;
              }
            if (!inside)
              continue;
            const long cc = cell_index(o);
            for (unsigned int s = cell_start[cc]; s < cell_start[cc + 1]; ++s)
              {
                const unsigned int j = cell_particles[s];
                if (j != i && (x[i] - x[j]).squaredNorm() < r2)
                  f(j);
              }
          }
      };

      offsets.assign(n_owned + 1, 0);
#pragma omp parallel for schedule(dynamic, 256)
      for (unsigned int i = 0; i < n_owned; ++i)
        {
          // A frozen particle (outside an active zone) has no list.
          unsigned int count = 0;
          if (!active || active[i] == 1)
            for_each_candidate(i, [&](unsigned int) { ++count; });
          offsets[i + 1] = count;
        }
      for (unsigned int i = 0; i < n_owned; ++i)
        offsets[i + 1] += offsets[i];
      if (offsets[n_owned] > indices.capacity())
        {
          // Fresh room (nothing to copy), on huge pages, 1/8 to spare for
          // the next builds.
          indices.clear();
          reserve_huge(indices, offsets[n_owned] + offsets[n_owned] / 8);
        }
      indices.resize(offsets[n_owned]);
#pragma omp parallel for schedule(dynamic, 256)
      for (unsigned int i = 0; i < n_owned; ++i)
        {
          unsigned int k = offsets[i];
          if (active && active[i] != 1)
            continue;
          for_each_candidate(i, [&](unsigned int j) { indices[k++] = j; });
          // Sorted by the particles' rank-independent keys (stable number,
          // then mirror planes): the sums over a list run in one order on
          // any number of threads and ranks. On one rank the keys rise with
          // the index, so the lists are also in memory order.
          std::sort(indices.begin() + offsets[i],
                    indices.begin() + offsets[i + 1],
                    [&particles](const unsigned int a, const unsigned int b) {
                      return particles.key(a) < particles.key(b);
                    });
        }

      x_at_build.assign(x.begin(), x.begin() + n_owned);
      ++builds;
    }



    template class NeighborList<2>;
    template class NeighborList<3>;
  } // namespace sph
} // namespace crater
