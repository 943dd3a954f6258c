#include <crater/analysis/cracks.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace crater
{
  namespace analysis
  {
    namespace
    {
      // Site states on the lattice.
      constexpr std::int8_t empty = -1, intact = 0, broken = 1;
      enum Kind : std::int8_t
      {
        none    = 0,
        lateral = 1,
        radial  = 2,
        zone    = 3 //< any cracked site (the largest cracked region)
      };

      /**
       * The reference lattice of a damage field: site k_d = round((x_d -
       * min_d) / dx) of every particle, each site's state (empty, intact,
       * broken), and the mirror across the symmetry planes (on a symmetry
       * axis the first site is centred at dx/2, so site k mirrors to -1-k).
       */
      template <int dim>
      struct DamageLattice
      {
        DamageLattice(const std::vector<sph::Vec<dim>> &reference,
                      const std::vector<bool>          &damaged,
                      const double                      dx,
                      const std::vector<int>           &symmetry_axes)
        {
          std::array<double, dim> lo;
          lo.fill(std::numeric_limits<double>::max());
          for (const auto &x : reference)
            for (int d = 0; d < dim; ++d)
              lo[d] = std::min(lo[d], x[d]);
          n.fill(0);
          site.resize(reference.size());
          for (unsigned int i = 0; i < reference.size(); ++i)
            for (int d = 0; d < dim; ++d)
              {
                site[i][d] = static_cast<int>(
                  std::lround((reference[i][d] - lo[d]) / dx));
                n[d] = std::max(n[d], site[i][d] + 1);
              }
          mirror.fill(false);
          for (const int d : symmetry_axes)
            if (d >= 0 && d < dim && std::abs(lo[d] - 0.5 * dx) < 0.25 * dx)
              mirror[d] = true;
          n_sites = 1;
          for (int d = 0; d < dim; ++d)
            n_sites *= n[d];
          state.assign(n_sites, empty);
          for (unsigned int i = 0; i < reference.size(); ++i)
            state[index(site[i])] = damaged[i] ? broken : intact;
        }

        /** The site's number (mirrored across symmetry planes), -1 off the
         * lattice. */
        long
        index(std::array<int, dim> k) const
        {
          for (int d = 0; d < dim; ++d)
            {
              if (k[d] < 0 && mirror[d])
                k[d] = -1 - k[d];
              if (k[d] < 0 || k[d] >= n[d])
                return -1;
            }
          long id = 0;
          for (int d = dim - 1; d >= 0; --d)
            id = id * n[d] + k[d];
          return id;
        }

        std::array<int, dim>
        site_of(long id) const
        {
          std::array<int, dim> k;
          for (int d = 0; d < dim; ++d)
            {
              k[d] = id % n[d];
              id /= n[d];
            }
          return k;
        }

        std::array<int, dim>              n;
        std::array<bool, dim>             mirror;
        long                              n_sites = 0;
        std::vector<std::array<int, dim>> site;  //< of each particle
        std::vector<std::int8_t>          state; //< of each site
      };

      /** Lattice offsets: within 2.5 spacings (the covariance), within 2
       * (crack links), and the 3^dim - 1 touching sites. */
      template <int dim>
      struct Offsets
      {
        std::vector<std::array<int, dim>> near, links, touching;
        Offsets()
        {
          const int            r = 3;
          std::array<int, dim> c;
          c.fill(-r);
          while (true)
            {
              int r2 = 0;
              for (int d = 0; d < dim; ++d)
                r2 += c[d] * c[d];
              if (r2 <= 6) // 2.5^2 = 6.25
                near.push_back(c);
              if (r2 <= 4 && r2 > 0)
                links.push_back(c);
              if (r2 > 0 && *std::max_element(c.begin(), c.end()) <= 1
                  && *std::min_element(c.begin(), c.end()) >= -1)
                touching.push_back(c);
              int d = 0;
              while (d < dim && ++c[d] > r)
                c[d++] = -r;
              if (d == dim)
                break;
            }
        }
      };

      template <int dim>
      std::array<int, dim>
      shifted(const std::array<int, dim> &k, const std::array<int, dim> &o)
      {
        std::array<int, dim> q;
        for (int d = 0; d < dim; ++d)
          q[d] = k[d] + o[d];
        return q;
      }

      /**
       * The band kind of every damaged site (see find_cracks()): strictly
       * (thin: ratio below 0.25) and loosely (below 0.5, which the rim of a
       * band two particles thick reaches, 0.36, as does the boundary of a
       * thick zone, 0.37). A loose site joins a band only next to a strict
       * site of its kind, so a two-layer band keeps its rim and a thick zone
       * stays out.
       */
      template <int dim>
      std::vector<Kind>
      classify_sites(const DamageLattice<dim> &L,
                     const std::vector<bool>  &damaged,
                     const Offsets<dim>       &offsets)
      {
        const int         z     = dim - 1;
        const double      cos30 = std::sqrt(3.0) / 2;
        std::vector<Kind> strict(L.n_sites, none), loose(L.n_sites, none);
        using Mat = Eigen::Matrix<double, dim, dim>;
        using V   = Eigen::Matrix<double, dim, 1>;
        for (unsigned int i = 0; i < L.site.size(); ++i)
          {
            if (!damaged[i])
              continue;
            const auto &k    = L.site[i];
            V           mean = V::Zero();
            Mat         c    = Mat::Zero();
            unsigned    m    = 0;
            for (const auto &o : offsets.near)
              {
                const long id = L.index(shifted<dim>(k, o));
                if (id < 0 || L.state[id] != broken)
                  continue;
                V v;
                for (int d = 0; d < dim; ++d)
                  v[d] = o[d];
                mean += v;
                c += v * v.transpose();
                ++m;
              }
            if (m < dim + 1)
              continue;
            mean /= m;
            c = c / m - mean * mean.transpose();
            // Eigenvalues ascending, eigenvectors as columns.
            const Eigen::SelfAdjointEigenSolver<Mat> eig(c);
            const V                                 &w = eig.eigenvalues();
            // Thin across, extended along (a thread of damage is not a band).
            if (!(w[1] >= 0.2 && w[0] < 0.5 * w[1]))
              continue;
            const double nz   = std::abs(eig.eigenvectors().col(0)[z]);
            Kind         type = none;
            if (nz >= cos30)
              {
                bool covered = false;
                for (int kz = k[z] + 1; kz < L.n[z] && !covered; ++kz)
                  {
                    auto q        = k;
                    q[z]          = kz;
                    const long id = L.index(q);
                    covered       = id >= 0 && L.state[id] == intact;
                  }
                if (covered)
                  type = lateral;
              }
            else if (nz <= 0.5) // sin 30 deg
              type = radial;
            const long id = L.index(k);
            loose[id]     = type;
            if (w[0] < 0.25 * w[1])
              strict[id] = type;
          }
        std::vector<Kind> kind = strict;
        for (long s = 0; s < L.n_sites; ++s)
          if (loose[s] != none && strict[s] == none)
            for (const auto &o : offsets.touching)
              {
                const long id = L.index(shifted<dim>(L.site_of(s), o));
                if (id >= 0 && strict[id] == loose[s])
                  {
                    kind[s] = loose[s];
                    break;
                  }
              }
        return kind;
      }

      /** Cracks: band sites of one kind joined by @p links (bands: closer
       * than two spacings; the cracked region: touching sites), their
       * counts and largest extents; a cluster within @p reach sites of a
       * symmetry plane spans its mirror too. */
      template <int dim>
      CrackReport
      measure_cracks(const DamageLattice<dim>                &L,
                     const std::vector<Kind>                 &kind,
                     const std::vector<std::array<int, dim>> &links,
                     const double                             dx,
                     const int                                reach = 1)
      {
        CrackReport                       report;
        std::vector<char>                 seen(L.n_sites, 0);
        std::vector<std::array<int, dim>> stack;
        for (long s = 0; s < L.n_sites; ++s)
          {
            if (kind[s] == none || seen[s])
              continue;
            const Kind           type = kind[s];
            std::array<int, dim> kmin = L.site_of(s), kmax = kmin;
            unsigned int         count = 0;
            stack.assign(1, L.site_of(s));
            seen[s] = 1;
            while (!stack.empty())
              {
                const auto k = stack.back();
                stack.pop_back();
                ++count;
                for (int d = 0; d < dim; ++d)
                  {
                    kmin[d] = std::min(kmin[d], k[d]);
                    kmax[d] = std::max(kmax[d], k[d]);
                  }
                for (const auto &o : links)
                  {
                    const auto q      = shifted<dim>(k, o);
                    bool       inside = true;
                    for (int d = 0; d < dim; ++d)
                      inside = inside && q[d] >= 0 && q[d] < L.n[d];
                    if (!inside)
                      continue; // the mirror half is the same crack
                    const long id = L.index(q);
                    if (kind[id] == type && !seen[id])
                      {
                        seen[id] = 1;
                        stack.push_back(q);
                      }
                  }
              }
            double length = 0;
            for (int d = 0; d < (type == lateral ? dim - 1 : dim); ++d)
              {
                // A crack reaching its mirror image spans both halves.
                const int extent = L.mirror[d] && kmin[d] <= reach ?
                                     2 * (kmax[d] + 1) :
                                     kmax[d] - kmin[d] + 1;
                length           = std::max(length, extent * dx);
              }
            auto &particles = type == lateral ? report.lateral_particles :
                              type == radial  ? report.radial_particles :
                                                report.zone_particles;
            auto &longest   = type == lateral ? report.lateral_length :
                              type == radial  ? report.radial_length :
                                                report.zone_length;
            auto &depth     = type == lateral ? report.lateral_depth :
                              type == radial  ? report.radial_depth :
                                                report.zone_depth;
            if (type == zone)
              particles = std::max(particles, count);
            else
              particles += count;
            if (length > longest)
              {
                // Deepest site centre below the top layer's top.
                longest = length;
                depth   = (L.n[dim - 1] - kmin[dim - 1] - 0.5) * dx;
              }
          }
        report.lateral = report.lateral_length >= 3 * dx - 1e-12 * dx;
        report.radial  = report.radial_length >= 3 * dx - 1e-12 * dx;
        return report;
      }
    } // namespace



    template <int dim>
    CrackReport
    find_cracks(const std::vector<sph::Vec<dim>> &reference,
                const std::vector<bool>          &damaged,
                const double                      dx,
                const std::vector<int>           &symmetry_axes)
    {
      if (reference.empty()
          || std::find(damaged.begin(), damaged.end(), true) == damaged.end())
        return CrackReport();
      const DamageLattice<dim> lattice(reference, damaged, dx, symmetry_axes);
      const Offsets<dim>       offsets;
      CrackReport              report = measure_cracks<dim>(
        lattice, classify_sites(lattice, damaged, offsets), offsets.links, dx);
      // Every cracked site, bands or not: the largest region of touching
      // cracked sites (a gap of one intact site separates two regions); it
      // spans its mirror only where it reaches the symmetry plane.
      std::vector<Kind> all(lattice.n_sites, none);
      for (long s = 0; s < lattice.n_sites; ++s)
        if (lattice.state[s] == broken)
          all[s] = zone;
      const CrackReport z
        = measure_cracks<dim>(lattice, all, offsets.touching, dx, 0);
      report.zone_length    = z.zone_length;
      report.zone_depth     = z.zone_depth;
      report.zone_particles = z.zone_particles;
      return report;
    }



    template CrackReport
    find_cracks<2>(const std::vector<sph::Vec<2>> &,
                   const std::vector<bool> &,
                   double,
                   const std::vector<int> &);
    template CrackReport
    find_cracks<3>(const std::vector<sph::Vec<3>> &,
                   const std::vector<bool> &,
                   double,
                   const std::vector<int> &);
  } // namespace analysis
} // namespace crater
