#include <crater/base/checkpoint.h>
#include <crater/base/input.h>
#include <crater/base/memory.h>
#include <crater/sph/particles.h>

#include <algorithm>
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
        // Growing by doubling, as a vector does, but on huge pages.
        if (n > array.capacity())
          reserve_huge(array, std::max<std::size_t>(n, 2 * array.capacity()));
        array.resize(n, zero<T>());
      });
    }



    template <int dim>
    void
    ParticleStorage<dim>::reserve(const unsigned int n)
    {
      for_each_array(*this, [n](const char *, auto &array) {
        reserve_huge(array, n);
      });
    }



    template <int dim>
    void
    ParticleStorage<dim>::save(Checkpoint        &file,
                               const std::string &prefix) const
    {
      file.put(prefix + "n_owned", static_cast<long long>(n_owned));
      for_each_array(*this, [&](const char *name, const auto &array) {
        const std::decay_t<decltype(array)> owned(array.begin(),
                                                  array.begin() + n_owned);
        file.put(prefix + name, owned);
      });
    }



    template <int dim>
    void
    ParticleStorage<dim>::load(const Checkpoint        &file,
                               const std::string       &prefix,
                               const unsigned long long n_whole)
    {
      const long long stored = file.get_integer(prefix + "n_owned");
      if (stored < 0 || static_cast<unsigned long long>(stored) != n_whole)
        throw InputError("the checkpoint " + file.file() + " has "
                         + std::to_string(stored) + " particles, this run "
                         + std::to_string(n_whole)
                         + ": it was written for another problem");
      clear_ghosts();
      for_each_array(*this, [&](const char *name, auto &array) {
        std::decay_t<decltype(array)> whole;
        file.get(prefix + name, whole);
        if (whole.size() != n_whole)
          throw InputError("the checkpoint " + file.file() + " has "
                           + std::to_string(whole.size()) + " entries of '"
                           + prefix + name + "', not "
                           + std::to_string(n_whole));
        for (unsigned int i = 0; i < n_owned; ++i)
          array[i] = whole[id[i]];
      });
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
