#include <crater/base/input.h>
#include <crater/base/parameters.h>
#include <crater/base/time_series.h>
#include <crater/material/material.h>
#include <crater/scene/breathing_cylinder.h>
#include <crater/sph/lattice.h>

#include <deal.II/base/parameter_handler.h>

#include <cmath>

namespace crater
{
  namespace scene
  {
    template <int dim>
    void
    BreathingCylinder<dim>::declare_parameters(dealii::ParameterHandler &prm)
    {
      declare_entries<BreathingCylinderParameters>(prm, "Breathing cylinder");
    }



    template <int dim>
    BreathingCylinder<dim>::BreathingCylinder(dealii::ParameterHandler &prm)
    {
      read_entries(prm,
                   "Breathing cylinder",
                   static_cast<BreathingCylinderParameters &>(*this));
      require_positive(radius, "Breathing cylinder/Radius");
      require_positive(height, "Breathing cylinder/Height");
    }



    template <int dim>
    double
    BreathingCylinder<dim>::mode_root(const double nu)
    {
      // f(x) = x J0(x) - c J1(x) is x (1 - c/2) > 0 near 0 and -c J1 < 0 at
      // J0's first zero 2.405: bisect between.
      const double c = (1 - 2 * nu) / (1 - nu);
      auto         f = [c](const double x) {
        return x * std::cyl_bessel_j(0.0, x) - c * std::cyl_bessel_j(1.0, x);
      };
      double lo = 1e-3, hi = 2.4048;
      for (int it = 0; it < 200; ++it)
        {
          const double mid       = 0.5 * (lo + hi);
          (f(mid) > 0 ? lo : hi) = mid;
        }
      return 0.5 * (lo + hi);
    }



    template <int dim>
    double
    BreathingCylinder<dim>::theory_period(
      const material::Material &material) const
    {
      if (!material.is_linear_elastic())
        throw InputError(
          "the breathing cylinder scene needs Material/Model = elastic.");
      material::PointState s0;
      const double         cl
        = material.longitudinal_wave_speed(s0, material.reference_density());
      const double x = mode_root(material.reference_moduli().poisson);
      return 2 * M_PI * radius / (x * cl);
    }



    template <int dim>
    void
    BreathingCylinder<dim>::build(const sph::SolverParameters &sph,
                                  const material::Material    &material,
                                  sph::ParticleStorage<dim>   &particles,
                                  std::vector<sph::Plane>     &planes)
    {
      require(sph.axisymmetric(),
              "Run/Geometry",
              dim == 3 ? "3D" : "plane strain",
              "the breathing cylinder scene is axisymmetric: set "
              "Run/Geometry = axisymmetric");
      theory_period(material);
      const double dx = sph.spacing;
      const int    nr = sph::sites_along(radius, dx, dim);
      const int    nz = sph::sites_along(height, dx, dim);
      require(nr >= 4 && nz >= 1,
              "SPH/Particle spacing",
              format_number(dx),
              "the cylinder needs at least 4 particles along its "
              "Breathing cylinder/Radius and one along its Height");
      k = mode_root(material.reference_moduli().poisson) / (nr * dx);
      const double rho0  = material.reference_density();
      const double scale = amplitude / std::cyl_bessel_j(1.0, k * nr * dx);
      std::array<int, dim> lo{}, hi;
      hi[0] = nr;
      hi[1] = nz;
      sph::for_each_lattice_site<dim>(
        lo, hi, [&](const std::array<int, dim> &i) {
          sph::Vec<dim> x, v = sph::Vec<dim>::Zero();
          for (int d = 0; d < dim; ++d)
            x[d] = (i[d] + 0.5) * dx;
          v[0] = scale * std::cyl_bessel_j(1.0, k * x[0]);
          particles.add_particle(x, v, rho0 * dx * dx, rho0);
        });
      planes.push_back({0, 0.0});
      planes.push_back({1, 0.0});
      planes.push_back({1, nz * dx});
    }



    template <int dim>
    double
    BreathingCylinder<dim>::default_end_time(
      const material::Material &material) const
    {
      // Two periods of a 20% slow answer.
      return 2.4 * theory_period(material);
    }



    template <int dim>
    double
    BreathingCylinder<dim>::modal_velocity(
      const sph::ParticleStorage<dim> &p) const
    {
      double num = 0, den = 0;
      for (unsigned int i = 0; i < p.n_owned; ++i)
        {
          const double j1 = std::cyl_bessel_j(1.0, k * p.x_initial[i][0]);
          num += p.m[i] * p.v[i][0] * j1;
          den += p.m[i] * j1 * j1;
        }
      return den > 0 ? num / den : 0.0;
    }



    template <int dim>
    void
    BreathingCylinder<dim>::observe(const double                     t,
                                    const sph::ParticleStorage<dim> &p)
    {
      crossings.add(t, modal_velocity(p));
    }



    template <int dim>
    void
    BreathingCylinder<dim>::add_series(TimeSeries                      &row,
                                       const sph::ParticleStorage<dim> &p) const
    {
      row.add("modal_velocity_m_per_s", modal_velocity(p));
    }



    template <int dim>
    void
    BreathingCylinder<dim>::finish(const sph::ParticleStorage<dim> &,
                                   const material::Material &material,
                                   Summary                  &summary)
    {
      const double theory = theory_period(material);
      summary.set("theory_period_s", theory);
      summary.set("mode_root_ka",
                  mode_root(material.reference_moduli().poisson));
      summary.set("n_crossings", static_cast<long long>(crossings.count()));
      // The velocity starts at its peak: crossings are T/4, 3T/4, ...
      const double period = crossings.period();
      summary.set("period_s", period);
      if (std::isfinite(period))
        summary.set("period_error_relative", (period - theory) / theory);
    }

    template class BreathingCylinder<2>;
    template class BreathingCylinder<3>;
  } // namespace scene
} // namespace crater
