#include <crater/base/input.h>
#include <crater/base/parameters.h>
#include <crater/base/time_series.h>
#include <crater/material/material.h>
#include <crater/scene/rings.h>
#include <crater/sph/lattice.h>
#include <crater/sph/neighbor_search.h>

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace crater
{
  namespace scene
  {
    template <int dim>
    void
    Rings<dim>::declare_parameters(dealii::ParameterHandler &prm)
    {
      declare_entries<RingsParameters>(prm, "Rings");
    }



    template <int dim>
    Rings<dim>::Rings(dealii::ParameterHandler &prm)
    {
      if (dim != 2)
        throw InputError(
          "the rings scene is 2D (plane strain): set Run/Geometry = plane strain.");
      read_entries(prm, "Rings", static_cast<RingsParameters &>(*this));
      require(inner < outer,
              "Rings/Inner radius",
              format_number(inner),
              "it must be smaller than Rings/Outer radius");
      require(centre > outer,
              "Rings/Centre distance",
              format_number(centre),
              "it must exceed Rings/Outer radius so the rings do not overlap");
    }



    template <int dim>
    void
    Rings<dim>::build(const sph::SolverParameters &sph,
                      const material::Material    &material,
                      sph::ParticleStorage<dim>   &particles,
                      std::vector<sph::Plane> &)
    {
      if (!material.is_linear_elastic())
        throw InputError("the rings scene needs Material/Model = elastic.");
      dx = sph.spacing;
      require(outer - inner >= 3 * dx,
              "SPH/Particle spacing",
              format_number(dx),
              "the ring wall (outer - inner radius) needs at least three "
              "particles");
      const double rho0 = material.reference_density();
      c0                = std::sqrt(material.reference_moduli().bulk / rho0);
      const double u    = speed_factor * c0;
      sph::check_particle_count(std::ceil(outer / dx), dim);
      const int n = static_cast<int>(std::ceil(outer / dx));
      // Each ring: the sites of a planar lattice inside its annulus.
      for (int b = 0; b < 2; ++b)
        sph::for_each_lattice_site<2>(
          {-n, -n}, {n, n}, [&](const std::array<int, 2> &i) {
            sph::Vec<dim> r = sph::Vec<dim>::Zero();
            r[0]            = (i[0] + 0.5) * dx;
            r[1]            = (i[1] + 0.5) * dx;
            const double d2 = r.squaredNorm();
            if (d2 < inner * inner || d2 >= outer * outer)
              return;
            sph::Vec<dim> x = r, v = sph::Vec<dim>::Zero();
            x[0] += (b == 0 ? -centre : centre);
            v[0] = (b == 0 ? u : -u);
            particles.add_particle(x, v, rho0 * dx * dx, rho0, false, b);
          });
    }



    template <int dim>
    double
    Rings<dim>::default_end_time(const material::Material &material) const
    {
      const double c = std::sqrt(material.reference_moduli().bulk
                                 / material.reference_density());
      // The rings flatten against each other for about the time a ring
      // needs to move its own outer radius at the impact speed, then spring
      // back as long again (Gray et al.'s case: about 3e-4 s in all).
      return 1.8 * outer / (speed_factor * c);
    }



    template <int dim>
    double
    Rings<dim>::separation(const sph::ParticleStorage<dim> &p) const
    {
      // Distance between the rings' centres of mass.
      sph::Vec<dim> c[2] = {sph::Vec<dim>::Zero(), sph::Vec<dim>::Zero()};
      double        m[2] = {0, 0};
      for (unsigned int i = 0; i < p.n_owned; ++i)
        {
          c[p.body[i]] += p.m[i] * p.x[i];
          m[p.body[i]] += p.m[i];
        }
      return (c[1] / m[1] - c[0] / m[0]).norm();
    }



    template <int dim>
    void
    Rings<dim>::observe(const double, const sph::ParticleStorage<dim> &p)
    {
      min_separation = std::min(min_separation, separation(p));
    }



    template <int dim>
    void
    Rings<dim>::add_series(TimeSeries                      &row,
                           const sph::ParticleStorage<dim> &p) const
    {
      row.add("ring_centre_distance_m", separation(p));
    }



    template <int dim>
    std::vector<unsigned int>
    Rings<dim>::piece_sizes(const sph::ParticleStorage<dim> &p,
                            const int                        b,
                            const double                     link)
    {
      // Union-find over the pairs of one body closer than `link`.
      sph::ParticleStorage<dim> q;
      std::vector<unsigned int> map;
      for (unsigned int i = 0; i < p.n_owned; ++i)
        if (p.body[i] == b)
          {
            q.add_particle(p.x[i], p.v[i], p.m[i], p.rho[i]);
            map.push_back(i);
          }
      sph::NeighborList<dim> list;
      list.build(q, link);
      std::vector<unsigned int> parent(q.size());
      std::iota(parent.begin(), parent.end(), 0u);
      auto find = [&](unsigned int i) {
        while (parent[i] != i)
          i = parent[i] = parent[parent[i]];
        return i;
      };
      for (unsigned int i = 0; i < q.n_owned; ++i)
        for (unsigned int k = list.begin(i); k < list.end(i); ++k)
          parent[find(i)] = find(list.data()[k]);
      std::vector<unsigned int> count(q.size(), 0), sizes;
      for (unsigned int i = 0; i < q.size(); ++i)
        ++count[find(i)];
      for (const unsigned int c : count)
        if (c > 0)
          sizes.push_back(c);
      std::sort(sizes.rbegin(), sizes.rend());
      return sizes;
    }



    template <int dim>
    void
    Rings<dim>::finish(const sph::ParticleStorage<dim> &p,
                       const material::Material &,
                       Summary &summary)
    {
      unsigned int pieces = 0, detached = 0;
      double       smallest_fraction = 1;
      for (int b = 0; b < 2; ++b)
        {
          const auto   sizes = piece_sizes(p, b, 1.5 * dx);
          unsigned int total = 0;
          for (const unsigned int s : sizes)
            total += s;
          pieces += sizes.size();
          detached += total - sizes[0];
          smallest_fraction
            = std::min(smallest_fraction, sizes[0] / double(total));
        }
      const double end_sep = separation(p);
      summary.set("ring_pieces", pieces);
      summary.set("detached_particles", detached);
      summary.set("largest_piece_fraction", smallest_fraction);
      summary.set("intact", smallest_fraction >= 0.99);
      summary.set("min_centre_distance_m", min_separation);
      summary.set("final_centre_distance_m", end_sep);
      summary.set("initial_centre_distance_m", 2.0 * centre);
      summary.set("rebounded", end_sep > min_separation + 2.0 * dx);
      summary.set("c0_m_per_s", c0);
    }

    template class Rings<2>;
    template class Rings<3>;
  } // namespace scene
} // namespace crater
