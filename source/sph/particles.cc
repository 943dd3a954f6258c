#include <crater/sph/particles.h>

#include <stdexcept>

namespace crater
{
  namespace sph
  {
    template <int dim>
    void
    ParticleStorage<dim>::resize(const unsigned int n)
    {
      x.resize(n, Vec<dim>::Zero());
      v.resize(n, Vec<dim>::Zero());
      a.resize(n, Vec<dim>::Zero());
      x_initial.resize(n, Vec<dim>::Zero());
      xsph.resize(n, Vec<dim>::Zero());
      m.resize(n, 0.0);
      rho.resize(n, 0.0);
      p.resize(n, 0.0);
      e.resize(n, 0.0);
      c.resize(n, 0.0);
      S.resize(n, Mat<dim>::Zero());
      damage.resize(n, 0.0);
      plastic_strain.resize(n, 0.0);
      bulking_pressure.resize(n, 0.0);
      tensile_damage.resize(n, 0.0);
      flaw_strain.resize(n, 0.0);
      tensile_strain_max.resize(n, 0.0);
      fracture_energy.resize(n, 0.0);
      damage_driver.resize(n, 0.0);
      L.resize(n, Mat<dim>::Zero());
      B.resize(n, Mat<dim>::Zero());
      R.resize(n, Mat<dim>::Zero());
      e_dot.resize(n, 0.0);
      fixed.resize(n, 0);
      id.resize(n, 0);
      body.resize(n, 0);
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
    }

    template struct ParticleStorage<2>;
    template struct ParticleStorage<3>;
  } // namespace sph
} // namespace crater
