#include <crater/analysis/crater.h>
#include <crater/material/material.h>
#include <crater/sph/neighbor_search.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <vector>

namespace crater
{
  namespace analysis
  {
    namespace
    {
      /** The median of @p v (the mean of the middle two for an even
       * count); reorders @p v. */
      double
      median_of(std::vector<double> &v)
      {
        const std::size_t n = v.size() / 2;
        std::nth_element(v.begin(), v.begin() + n, v.end());
        if (v.size() % 2 == 1)
          return v[n];
        return 0.5 * (v[n] + *std::max_element(v.begin(), v.begin() + n));
      }



      /**
       * The extent of the region around @p deepest where the surface
       * profile lies above @p threshold, see measure_crater(). The top layer
       * is binned one lattice row wide by @p coordinate; each bin is one
       * point of the profile, (the bin's coordinate, its @p drop): the
       * median of both over the bin for a normal impact (@p median: the
       * azimuthal median of a radial bin, the one value of a ring), else the
       * row's deepest particle (along or across a track). Walked outward
       * from the deepest point's bin while the profile is above the
       * threshold; the edge is where the profile crosses it, linear between
       * the last bin above and the first below (after a bin of removed
       * material, drop +inf, half-way to the next bin); particles whose drop
       * is NaN are left out. @p symmetric: the width is
       * twice the outer edge (a distance from an axis or plane), else the
       * extent between the two edges.
       */
      template <typename Coordinate, typename Drop>
      double
      region_width(const std::vector<unsigned int> &top,
                   const unsigned int               deepest,
                   const double                     dx,
                   const Coordinate                &coordinate,
                   const Drop                      &drop,
                   const double                     threshold,
                   const bool                       median,
                   const bool                       symmetric)
      {
        double lo = coordinate(deepest), hi = lo;
        for (const unsigned int i : top)
          {
            lo = std::min(lo, coordinate(i));
            hi = std::max(hi, coordinate(i));
          }
        // Bins centred on the lattice rows (along a row coordinate,
        // x_initial - lo is a whole number of spacings up to round-off, so
        // floor() would scatter one row over two bins and leave gaps).
        const auto bin = [&](const double c) {
          return static_cast<int>((c - lo) / dx + 0.5);
        };
        const int                        n_bins = bin(hi) + 1;
        std::vector<std::vector<double>> bin_c(n_bins), bin_d(n_bins);
        for (const unsigned int i : top)
          {
            const double di = drop(i), ci = coordinate(i);
            if (!std::isnan(di))
              {
                bin_c[bin(ci)].push_back(ci);
                bin_d[bin(ci)].push_back(di);
              }
          }
        // One profile point per bin; an empty bin has none (NaN).
        const double        nan = std::numeric_limits<double>::quiet_NaN();
        std::vector<double> c(n_bins, nan), d(n_bins, nan);
        for (int k = 0; k < n_bins; ++k)
          if (!bin_d[k].empty())
            {
              if (median)
                {
                  c[k] = median_of(bin_c[k]);
                  d[k] = median_of(bin_d[k]);
                }
              else
                {
                  const auto deepest_in_row
                    = std::max_element(bin_d[k].begin(), bin_d[k].end())
                      - bin_d[k].begin();
                  c[k] = bin_c[k][deepest_in_row];
                  d[k] = bin_d[k][deepest_in_row];
                }
            }
        // The crossing between bin k (above) and bin k + s (below, or none).
        const auto edge = [&](const int k, const int s) {
          const int n = k + s;
          if (n < 0 || n >= n_bins || std::isnan(d[n]))
            return c[k];
          if (std::isinf(d[k]))
            return 0.5 * (c[k] + c[n]);
          const double t = (d[k] - threshold) / (d[k] - d[n]);
          return c[k] + t * (c[n] - c[k]);
        };
        const int start = bin(coordinate(deepest));
        if (!(d[start] > threshold))
          return 0;
        int k_hi = start, k_lo = start;
        while (k_hi + 1 < n_bins && d[k_hi + 1] > threshold)
          ++k_hi;
        while (k_lo - 1 >= 0 && d[k_lo - 1] > threshold)
          --k_lo;
        const double b = edge(k_hi, +1);
        return symmetric ? 2 * b : b - edge(k_lo, -1);
      }



      /** Union-find with path halving; the root of a set is its smallest
       * index, so the sets do not depend on the order of the unions. */
      struct DisjointSets
      {
        explicit DisjointSets(const unsigned int n)
          : parent(n)
        {
          std::iota(parent.begin(), parent.end(), 0u);
        }
        unsigned int
        find(unsigned int i)
        {
          while (parent[i] != i)
            i = parent[i] = parent[parent[i]];
          return i;
        }
        void
        unite(const unsigned int a, const unsigned int b)
        {
          const unsigned int ra = find(a), rb = find(b);
          if (ra != rb)
            parent[std::max(ra, rb)] = std::min(ra, rb);
        }
        std::vector<unsigned int> parent;
      };



      /**
       * Which of the owned particles are still part of the block, see
       * measure_crater(): two particles closer than @p bond (current
       * positions) touch, and bond if neither failed; the block is the
       * largest set of bonded particles; an intact particle is attached if
       * it bonds to the block, a failed one if it touches something that
       * touches the block (the comminuted glass lying in the crater).
       */
      template <int dim>
      std::vector<bool>
      attached_to_block(const sph::ParticleStorage<dim> &p,
                        const double                     bond,
                        const std::vector<bool>         *gone)
      {
        const unsigned int n = p.n_owned;
        std::vector<bool>  attached(n, true);
        if (n == 0)
          return attached;
        const auto failed = [&](const unsigned int i) {
          return material::failed(p.damage[i], p.tensile_damage[i]);
        };
        const auto left = [&](const unsigned int i) {
          return gone && i < gone->size() && (*gone)[i];
        };
        // The solver's neighbour search (its cells grow for a spread-out
        // cloud of ejecta).
        sph::NeighborList<dim> list;
        list.build(p, bond);
        DisjointSets bonded(n), touching(n);
        const double bond2 = bond * bond;
        for (unsigned int i = 0; i < n; ++i)
          for (unsigned int k = list.begin(i); k < list.end(i); ++k)
            {
              const unsigned int j = list.data()[k];
              if (j <= i || j >= n || (p.x[i] - p.x[j]).squaredNorm() > bond2
                  || left(i) || left(j))
                continue;
              touching.unite(i, j);
              if (!failed(i) && !failed(j))
                bonded.unite(i, j);
            }
        // The block: the largest bonded set (ties to the lowest root).
        std::vector<unsigned int> size(n, 0);
        for (unsigned int i = 0; i < n; ++i)
          if (!failed(i) && !left(i))
            ++size[bonded.find(i)];
        const unsigned int block
          = std::max_element(size.begin(), size.end()) - size.begin();
        if (size[block] == 0)
          return attached;
        const unsigned int touch_root = touching.find(block);
        for (unsigned int i = 0; i < n; ++i)
          attached[i] = !left(i)
                        && (failed(i) ? touching.find(i) == touch_root :
                                        bonded.find(i) == block);
        return attached;
      }
    } // namespace



    template <int dim>
    Footprint
    opened_footprint(const sph::ParticleStorage<dim>         &p,
                     const std::vector<unsigned int>         &top,
                     const unsigned int                       deepest,
                     const double                             dx,
                     const std::function<bool(unsigned int)> &opened)
    {
      constexpr int n_lat = dim - 1; // lateral directions
      const auto    lat   = [&](const unsigned int i, const int d) {
        return d < n_lat ? p.x_initial[i][d] : 0.0;
      };
      std::map<std::pair<long, long>, unsigned int> site;
      // Lattice indices from the layer's corner (whole spacings up to
      // round-off, whatever the lattice's offset).
      double lo[2] = {lat(deepest, 0), lat(deepest, 1)};
      double hi[2] = {lo[0], lo[1]};
      for (const unsigned int i : top)
        for (int d = 0; d < 2; ++d)
          {
            lo[d] = std::min(lo[d], lat(i, d));
            hi[d] = std::max(hi[d], lat(i, d));
          }
      const auto cell = [&](const unsigned int i) {
        return std::make_pair(std::lround((lat(i, 0) - lo[0]) / dx),
                              std::lround((lat(i, 1) - lo[1]) / dx));
      };
      for (const unsigned int i : top)
        if (opened(i) || i == deepest)
          site[cell(i)] = i;
      std::vector<unsigned int>       region = {deepest};
      std::set<std::pair<long, long>> seen   = {cell(deepest)};
      for (std::size_t k = 0; k < region.size(); ++k)
        {
          const auto [a, b] = cell(region[k]);
          for (long u = -1; u <= 1; ++u)
            for (long w = -1; w <= 1; ++w)
              {
                const auto n  = std::make_pair(a + u, b + w);
                const auto it = site.find(n);
                if (it != site.end() && seen.insert(n).second)
                  region.push_back(it->second);
              }
        }
      Footprint  f;
      const long n_side[2] = {std::lround((hi[0] - lo[0]) / dx),
                              std::lround((hi[1] - lo[1]) / dx)};
      for (const unsigned int i : region)
        {
          const auto [a, b] = cell(i);
          if (a == 0 || a == n_side[0]
              || (n_lat == 2 && (b == 0 || b == n_side[1])))
            f.at_side = true;
        }
      double width = 0, breadth = std::numeric_limits<double>::max();
      for (int k = 0; k < (n_lat == 2 ? 360 : 1); ++k)
        {
          const double t = k * M_PI / 360, ct = std::cos(t), st = std::sin(t);
          double       a = std::numeric_limits<double>::max(), b = -a;
          for (const unsigned int i : region)
            {
              const double s = ct * lat(i, 0) + st * lat(i, 1);
              a              = std::min(a, s);
              b              = std::max(b, s);
            }
          width   = std::max(width, b - a);
          breadth = std::min(breadth, b - a);
        }
      f.width   = width + dx;
      f.breadth = breadth + dx;
      f.area    = region.size() * (n_lat == 2 ? dx * dx : dx);
      return f;
    }

    template Footprint
    opened_footprint<2>(const sph::ParticleStorage<2> &,
                        const std::vector<unsigned int> &,
                        unsigned int,
                        double,
                        const std::function<bool(unsigned int)> &);
    template Footprint
    opened_footprint<3>(const sph::ParticleStorage<3> &,
                        const std::vector<unsigned int> &,
                        unsigned int,
                        double,
                        const std::function<bool(unsigned int)> &);



    template <int dim>
    std::vector<bool>
    removed_particles(const sph::ParticleStorage<dim> &p,
                      const double                     dx,
                      std::vector<bool>               *attached_out,
                      const std::vector<bool>         *gone)
    {
      // Bonds reach past a lattice's diagonal neighbour (sqrt 2 dx) but not
      // its second neighbour (2 dx).
      const std::vector<bool> attached = attached_to_block(p, 1.5 * dx, gone);
      std::vector<bool>       removed(p.n_owned);
      for (unsigned int i = 0; i < p.n_owned; ++i)
        removed[i] = !attached[i]
                     || (material::failed(p.damage[i], p.tensile_damage[i])
                         && p.x[i][dim - 1] > 0.5 * dx);
      if (attached_out)
        *attached_out = attached;
      return removed;
    }

    template std::vector<bool>
    removed_particles<2>(const sph::ParticleStorage<2> &,
                         double,
                         std::vector<bool> *,
                         const std::vector<bool> *);
    template std::vector<bool>
    removed_particles<3>(const sph::ParticleStorage<3> &,
                         double,
                         std::vector<bool> *,
                         const std::vector<bool> *);



    template <int dim>
    CraterProfile
    measure_crater(const sph::ParticleStorage<dim> &p,
                   const double                     dx,
                   const double                     rho0,
                   const bool                       normal,
                   const double                     min_depth,
                   const std::vector<bool>         *gone)
    {
      const int               z = dim - 1;
      CraterProfile           c;
      std::vector<bool>       attached;
      const std::vector<bool> is_removed
        = removed_particles(p, dx, &attached, gone);
      const auto removed
        = [&](const unsigned int i) { return bool(is_removed[i]); };
      for (unsigned int i = 0; i < p.n_owned; ++i)
        if (!attached[i])
          {
            c.detached_volume += p.m[i] / rho0;
            c.removed_volume += p.m[i] / rho0;
          }
      for (unsigned int i = 0; i < p.n_owned; ++i)
        if (material::failed(p.damage[i], p.tensile_damage[i]))
          {
            const double vol = p.m[i] / rho0;
            c.damaged_volume += vol;
            if (p.tensile_damage[i] >= material::full_damage)
              c.cracked_volume += vol;
            // Failed glass that left the block is no subsurface damage.
            if (attached[i])
              c.damage_depth = std::max(c.damage_depth, -p.x[i][z]);
            if (attached[i] && removed(i))
              c.removed_volume += vol;
          }

      // The top layer (centres at -dx/2) and its far-field level.
      double                    W = 0, ref = 0;
      unsigned int              n_ref = 0;
      std::vector<unsigned int> top;
      for (unsigned int i = 0; i < p.n_owned; ++i)
        if (p.x_initial[i][z] > -dx && !p.fixed[i])
          {
            top.push_back(i);
            for (int d = 0; d < z; ++d)
              W = std::max(W, std::abs(p.x_initial[i][d]));
          }
      const auto radius = [&](const unsigned int i) {
        double r2 = 0;
        for (int d = 0; d < z; ++d)
          r2 += p.x_initial[i][d] * p.x_initial[i][d];
        return std::sqrt(r2);
      };
      // The far field: within 20% of the block's sides; for a normal impact
      // the ring 0.8 W < r <= W about the axis (a quarter block's corners
      // lie farther out, where a ring model has no particle).
      for (const unsigned int i : top)
        {
          double r = 0;
          for (int d = 0; d < z; ++d)
            r = std::max(r, std::abs(p.x_initial[i][d]));
          const bool far
            = normal ? radius(i) > 0.8 * W && radius(i) <= W * (1 + 1e-12) :
                       r > 0.8 * W;
          if (far && !removed(i))
            {
              ref += p.x_initial[i][z] - p.x[i][z];
              ++n_ref;
            }
        }
      ref              = n_ref > 0 ? ref / n_ref : 0.0;
      c.reference_drop = ref;
      const auto drop  = [&](const unsigned int i) {
        return p.x_initial[i][z] - p.x[i][z] - ref;
      };
      bool any_removed = false;
      for (const unsigned int i : top)
        if (!removed(i))
          c.depth = std::max(c.depth, drop(i));
        else
          any_removed = true;
      if (top.empty() || c.depth <= 0 || (c.depth < min_depth && !any_removed))
        return c;
      c.found = true;

      unsigned int deepest = top[0];
      for (const unsigned int i : top)
        if (!removed(i) && drop(i) > drop(deepest))
          deepest = i;
      const auto along
        = [&](const unsigned int i) { return p.x_initial[i][0]; };
      const auto across
        = [&](const unsigned int i) { return std::abs(p.x_initial[i][1]); };
      // The width counts removed material as opened (drop +inf); the
      // depression is the surface that remains (removed material left out).
      const auto opened = [&](const unsigned int i) {
        return removed(i) ? std::numeric_limits<double>::infinity() : drop(i);
      };
      const auto remaining = [&](const unsigned int i) {
        return removed(i) ? std::numeric_limits<double>::quiet_NaN() : drop(i);
      };
      const double threshold = 0.05 * c.depth;
      c.volume               = c.removed_volume;
      for (const unsigned int i : top)
        if (!removed(i) && drop(i) > threshold)
          c.volume += drop(i) * p.m[i] / (rho0 * dx);
      if constexpr (dim == 3)
        {
          const Footprint f = opened_footprint<dim>(
            p, top, deepest, dx, [&](const unsigned int i) {
              return removed(i) || drop(i) > threshold;
            });
          c.footprint_width   = f.width;
          c.footprint_breadth = f.breadth;
          c.footprint_area    = f.area;
          c.footprint_at_side = f.at_side;
        }
      if (normal)
        {
          c.width = region_width(
            top, deepest, dx, radius, opened, threshold, true, true);
          c.depression_width = region_width(
            top, deepest, dx, radius, remaining, threshold, true, true);
          c.transverse_width = c.width;
        }
      else
        {
          c.width = region_width(
            top, deepest, dx, along, opened, threshold, false, false);
          c.depression_width = region_width(
            top, deepest, dx, along, remaining, threshold, false, false);
          c.transverse_width
            = dim == 3 ? region_width(
                top, deepest, dx, across, opened, threshold, false, true) :
                         c.width;
        }
      return c;
    }

    template CraterProfile
    measure_crater<2>(const sph::ParticleStorage<2> &,
                      double,
                      double,
                      bool,
                      double,
                      const std::vector<bool> *);
    template CraterProfile
    measure_crater<3>(const sph::ParticleStorage<3> &,
                      double,
                      double,
                      bool,
                      double,
                      const std::vector<bool> *);
  } // namespace analysis
} // namespace crater
