#include <crater/base/input.h>
#include <crater/sph/boundary.h>

#include <cmath>
#include <type_traits>

namespace crater
{
  namespace sph
  {
    namespace
    {
      template <int dim>
      inline void
      mirror_tensor(Mat<dim> &t, const int axis)
      {
        // P T P with P = diag(..., -1 at axis, ...): flips row and column.
        for (int d = 0; d < dim; ++d)
          if (d != axis)
            {
              t(axis, d) = -t(axis, d);
              t(d, axis) = -t(d, axis);
            }
      }
    } // namespace



    template <int dim>
    void
    SymmetryPlanes<dim>::make_ghosts(ParticleStorage<dim> &particles,
                                     const double          radius) const
    {
      // After the owned particles and the halo copies (Domain), if any: they
      // are mirrored too, and a mirror's parent is any earlier particle.
      const unsigned int n0          = particles.n_owned;
      const unsigned int first_image = particles.size();
      for (unsigned int p = 0; p < planes.size(); ++p)
        {
          const Plane       &plane     = planes[p];
          const unsigned int n_sources = particles.size();
          for (unsigned int k = 0; k < n_sources; ++k)
            {
              const double dist
                = std::abs(particles.x[k][plane.axis] - plane.position);
              if (dist >= radius)
                continue;
              const unsigned int g = particles.size();
              particles.resize(g + 1);
              particles.ghost_parent.push_back(k);
              particles.ghost_axis.push_back(plane.axis);
              particles.ghost_position.push_back(plane.position);
              particles.ghost_mask.push_back(
                (k < n0 ? 0u : particles.ghost_mask[k - n0]) | (1u << p));
              // Place the ghost now: the later planes test its distance
              // (a ghost of a ghost fills a corner of two planes).
              particles.x[g] = particles.x[k];
              particles.x[g][plane.axis]
                = 2.0 * plane.position - particles.x[k][plane.axis];
              particles.m[g]     = particles.m[k];
              particles.fixed[g] = particles.fixed[k];
              particles.id[g]    = particles.id[k];
              particles.body[g]  = particles.body[k];
            }
        }
      update_kinematics(particles);
      update_stress(particles);
      for (unsigned int g = first_image; g < particles.size(); ++g)
        particles.x_initial[g] = particles.x[g];
    }



    template <int dim>
    void
    SymmetryPlanes<dim>::update_kinematics(ParticleStorage<dim> &particles)
    {
      const unsigned int n0 = particles.n_owned;
      for (unsigned int g = n0; g < particles.size(); ++g)
        {
          const int axis = particles.ghost_axis[g - n0];
          if (axis < 0)
            continue; // a halo copy: Domain refreshes it
          const unsigned int k = particles.ghost_parent[g - n0];
          particles.x[g]       = particles.x[k];
          particles.x[g][axis]
            = 2.0 * particles.ghost_position[g - n0] - particles.x[k][axis];
          particles.v[g] = particles.v[k];
          particles.v[g][axis] *= -1.0;
        }
    }



    template <int dim>
    void
    SymmetryPlanes<dim>::update_stress(ParticleStorage<dim> &particles)
    {
      const unsigned int n0 = particles.n_owned;
      for (unsigned int g = n0; g < particles.size(); ++g)
        {
          const int axis = particles.ghost_axis[g - n0];
          if (axis < 0)
            continue;
          const unsigned int k = particles.ghost_parent[g - n0];
          for_each_stress_array(particles, [&](auto &array) {
            array[g] = array[k];
            using T  = typename std::decay_t<decltype(array)>::value_type;
            if constexpr (std::is_same_v<T, Mat<dim>>)
              mirror_tensor<dim>(array[g], axis);
          });
        }
    }



    template <int dim>
    unsigned int
    add_absorbing_face(ParticleStorage<dim> &particles,
                       const int             axis,
                       const double          position,
                       const double          spacing,
                       const double          c_l,
                       const double          c_s)
    {
      unsigned int n = 0;
      for (unsigned int i = 0; i < particles.n_owned; ++i)
        if (!particles.fixed[i]
            && std::abs(std::abs(particles.x[i][axis] - position)
                        - 0.5 * spacing)
                 < 0.25 * spacing)
          {
            particles.absorbing.push_back(
              {i, axis, c_l / spacing, c_s / spacing});
            ++n;
          }
      return n;
    }



    Plane
    parse_plane(const std::string &text,
                const int          dim,
                const std::string &entry)
    {
      const auto        eq = text.find('=');
      Plane             plane;
      const std::string axis    = eq == std::string::npos ?
                                    "" :
                                    text.substr(0, text.find_first_of(" =", 0));
      const std::string allowed = "each plane must read like 'x=0' (axis x, y"
                                  + std::string(dim == 3 ? " or z" : "")
                                  + ", then the coordinate in m)";
      require(eq != std::string::npos
                && (axis == "x" || axis == "y" || (axis == "z" && dim == 3)),
              entry,
              text,
              allowed);
      plane.axis = axis[0] - 'x';
      try
        {
          std::size_t used = 0;
          const auto  rest = text.substr(eq + 1);
          plane.position   = std::stod(rest, &used);
          require(rest.find_first_not_of(" \t", used) == std::string::npos,
                  entry,
                  text,
                  allowed);
        }
      catch (const std::logic_error &)
        {
          require(false, entry, text, allowed);
        }
      return plane;
    }

    template class SymmetryPlanes<2>;
    template unsigned int
    add_absorbing_face(ParticleStorage<2> &,
                       int,
                       double,
                       double,
                       double,
                       double);
    template unsigned int
    add_absorbing_face(ParticleStorage<3> &,
                       int,
                       double,
                       double,
                       double,
                       double);
    template class SymmetryPlanes<3>;
  } // namespace sph
} // namespace crater
