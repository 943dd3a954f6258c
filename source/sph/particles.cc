#include <crater/base/checkpoint.h>
#include <crater/base/input.h>
#include <crater/sph/particles.h>

#include <stdexcept>
#include <type_traits>

namespace crater
{
  namespace sph
  {
    namespace
    {
      template <typename T>
      T
      zero()
      {
        if constexpr (std::is_arithmetic_v<T>)
          return T(0);
        else
          return T::Zero();
      }
    } // namespace



    template <int dim>
    void
    ParticleStorage<dim>::resize(const unsigned int n)
    {
      for_each_array(*this, [n](const char *, auto &array) {
        using T = typename std::decay_t<decltype(array)>::value_type;
        array.resize(n, zero<T>());
      });
    }



    template <int dim>
    void
    ParticleStorage<dim>::save(Checkpoint        &file,
                               const std::string &prefix) const
    {
      file.put(prefix + "n_owned", static_cast<long long>(n_owned));
      for_each_array(*this, [&](const char *name, const auto &array) {
        file.put(prefix + name, array);
      });
      std::vector<double> dashpots;
      for (const auto &node : absorbing)
        dashpots.insert(dashpots.end(),
                        {double(node.i),
                         double(node.axis),
                         node.normal_rate,
                         node.shear_rate});
      file.put(prefix + "absorbing", dashpots);
      file.put(prefix + "ghost_parent", ghost_parent);
      file.put(prefix + "ghost_axis", ghost_axis);
      file.put(prefix + "ghost_position", ghost_position);
      file.put(prefix + "ghost_mask", ghost_mask);
    }



    template <int dim>
    void
    ParticleStorage<dim>::load(const Checkpoint  &file,
                               const std::string &prefix)
    {
      const long long owned = file.get_integer(prefix + "n_owned");
      if (owned != n_owned)
        throw InputError("the checkpoint " + file.file() + " has "
                         + std::to_string(owned) + " particles, this run "
                         + std::to_string(n_owned)
                         + ": it was written for another problem");
      for_each_array(*this, [&](const char *name, auto &array) {
        file.get(prefix + name, array);
      });
      std::vector<double> dashpots;
      file.get(prefix + "absorbing", dashpots);
      absorbing.resize(dashpots.size() / 4);
      for (std::size_t k = 0; k < absorbing.size(); ++k)
        {
          absorbing[k].i           = static_cast<unsigned int>(dashpots[4 * k]);
          absorbing[k].axis        = static_cast<int>(dashpots[4 * k + 1]);
          absorbing[k].normal_rate = dashpots[4 * k + 2];
          absorbing[k].shear_rate  = dashpots[4 * k + 3];
        }
      file.get(prefix + "ghost_parent", ghost_parent);
      file.get(prefix + "ghost_axis", ghost_axis);
      file.get(prefix + "ghost_position", ghost_position);
      file.get(prefix + "ghost_mask", ghost_mask);
    }



    template <int dim>
    void
    ParticleStorage<dim>::add_particle(const Vec<dim> &position,
                                       const Vec<dim> &velocity,
                                       const double    mass,
                                       const double    density,
                                       const bool      is_fixed,
                                       const int       body_id)
    {
      if (n_ghost() != 0)
        throw std::logic_error("add_particle() after ghosts were created");
      const unsigned int i = size();
      resize(i + 1);
      x[i]         = position;
      x_initial[i] = position;
      v[i]         = is_fixed ? Vec<dim>::Zero() : velocity;
      m[i]         = mass;
      rho[i]       = density;
      fixed[i]     = is_fixed ? 1 : 0;
      id[i]        = i;
      body[i]      = body_id;
      n_owned      = i + 1;
    }



    template <int dim>
    void
    ParticleStorage<dim>::clear_ghosts()
    {
      resize(n_owned);
      ghost_parent.clear();
      ghost_axis.clear();
      ghost_position.clear();
      ghost_mask.clear();
    }

    template struct ParticleStorage<2>;
    template struct ParticleStorage<3>;
  } // namespace sph
} // namespace crater
