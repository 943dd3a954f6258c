#include <crater/base/input.h>
#include <crater/base/parameters.h>
#include <crater/base/time_series.h>
#include <crater/material/material.h>
#include <crater/scene/oscillating_plate.h>
#include <crater/sph/lattice.h>

#include <deal.II/base/parameter_handler.h>

#include <array>
#include <cmath>
#include <stdexcept>

namespace crater
{
  namespace scene
  {
    template <int dim>
    void
    OscillatingPlate<dim>::declare_parameters(dealii::ParameterHandler &prm)
    {
      declare_entries<OscillatingPlateParameters>(prm, "Oscillating plate");
    }



    template <int dim>
    OscillatingPlate<dim>::OscillatingPlate(dealii::ParameterHandler &prm)
    {
      if (dim != 2)
        throw InputError("the oscillating plate scene is 2D (plane strain): "
                         "set Run/Geometry = plane strain.");
      read_entries(prm,
                   "Oscillating plate",
                   static_cast<OscillatingPlateParameters &>(*this));
      pysph_layout = lattice == "PySPH";
    }



    template <int dim>
    double
    OscillatingPlate<dim>::theory_period(
      const material::Material &material) const
    {
      const material::ElasticModuli el = material.reference_moduli();
      if (!material.is_linear_elastic())
        throw InputError(
          "the oscillating plate scene needs Material/Model = elastic.");
      const double k  = 1.875 / length;
      const double nu = el.poisson;
      const double omega2
        = el.youngs * thickness * thickness * std::pow(k, 4)
          / (12.0 * material.reference_density() * (1 - nu * nu));
      return 2.0 * M_PI / std::sqrt(omega2);
    }



    template <int dim>
    void
    OscillatingPlate<dim>::build(const sph::SolverParameters &sph,
                                 const material::Material    &material,
                                 sph::ParticleStorage<dim>   &particles,
                                 std::vector<sph::Plane> &)
    {
      theory_period(material);
      const double dx = sph.spacing;
      require(thickness >= 3 * dx,
              "SPH/Particle spacing",
              format_number(dx),
              "the plate needs at least three particles across its "
              "Oscillating plate/Thickness");
      const double rho0 = material.reference_density();
      const double mass = rho0 * dx * dx;
      const double c0   = std::sqrt(material.reference_moduli().bulk / rho0);
      const double kL = 1.875, k = kL / length;
      const double M = std::sin(kL) + std::sinh(kL);
      const double N = std::cos(kL) + std::cosh(kL);
      const double Q
        = 2 * (std::cos(kL) * std::sinh(kL) - std::sin(kL) * std::cosh(kL));

      // Lattice: cell centred (offset dx/2) or nodal (PySPH).
      const double off      = pysph_layout ? 0.0 : 0.5 * dx;
      const int    nx_clamp = sph::sites_along(clamp, dx, dim);
      const int    nx_free  = sph::sites_along(length, dx, dim);
      const int    ny
        = sph::sites_along(thickness, dx, dim) + (pysph_layout ? 1 : 0);
      const int    ix_end   = pysph_layout ? nx_free + 1 : nx_free;
      const double y_bottom = -0.5 * thickness + off;

      double x_tip = -1e300;
      sph::for_each_lattice_site<2>(
        {-nx_clamp, 0}, {ix_end, ny}, [&](const std::array<int, 2> &ij) {
          const int     i = ij[0], j = ij[1];
          sph::Vec<dim> x = sph::Vec<dim>::Zero(), v = sph::Vec<dim>::Zero();
          x[0] = i * dx + off;
          x[1] = y_bottom + j * dx;
          if (x[0] > 0)
            {
              const double kx = k * x[0];
              v[1]            = vf * c0
                     * (M * (std::cos(kx) - std::cosh(kx))
                        - N * (std::sin(kx) - std::sinh(kx)))
                     / Q;
            }
          x_tip = std::max(x_tip, x[0]);
          particles.add_particle(x, v, mass, rho0);
        });
      // Wall: layers above and below the clamped part, and behind it.
      const double y_top = y_bottom + (ny - 1) * dx;
      for (unsigned int l = 1; l <= wall_layers; ++l)
        for (int i = -nx_clamp; i < (pysph_layout ? 1 : 0); ++i)
          for (const double y : {y_bottom - l * dx, y_top + l * dx})
            {
              sph::Vec<dim> x = sph::Vec<dim>::Zero();
              x[0]            = i * dx + off;
              x[1]            = y;
              particles.add_particle(
                x, sph::Vec<dim>::Zero(), mass, rho0, true);
            }
      for (unsigned int l = 1; l <= wall_layers; ++l)
        for (int j = -static_cast<int>(wall_layers);
             j < ny + static_cast<int>(wall_layers);
             ++j)
          {
            sph::Vec<dim> x = sph::Vec<dim>::Zero();
            x[0]            = (-nx_clamp - static_cast<int>(l)) * dx + off;
            x[1]            = y_bottom + j * dx;
            particles.add_particle(x, sph::Vec<dim>::Zero(), mass, rho0, true);
          }

      // Tip: the end column of the plate; its mean y is the deflection.
      for (unsigned int i = 0; i < particles.size(); ++i)
        if (!particles.fixed[i]
            && std::abs(particles.x[i][0] - x_tip) < 1e-9 * dx)
          tip.push_back(i);
      tip_y0 = tip_deflection(particles);
    }



    template <int dim>
    double
    OscillatingPlate<dim>::tip_deflection(
      const sph::ParticleStorage<dim> &p) const
    {
      double y = 0;
      for (const unsigned int i : tip)
        y += p.x[i][1];
      return y / tip.size() - tip_y0;
    }



    template <int dim>
    double
    OscillatingPlate<dim>::default_end_time(
      const material::Material &material) const
    {
      // Two periods of the slowest plausible (20% long) SPH answer.
      return 2.4 * theory_period(material);
    }



    template <int dim>
    void
    OscillatingPlate<dim>::observe(const double                     t,
                                   const sph::ParticleStorage<dim> &p)
    {
      const double y = tip_deflection(p);
      max_deflection = std::max(max_deflection, std::abs(y));
      crossings.add(t, y);
    }



    template <int dim>
    void
    OscillatingPlate<dim>::add_series(TimeSeries                      &row,
                                      const sph::ParticleStorage<dim> &p) const
    {
      row.add("tip_deflection_m", tip_deflection(p));
    }



    template <int dim>
    void
    OscillatingPlate<dim>::finish(const sph::ParticleStorage<dim> &,
                                  const material::Material &material,
                                  Summary                  &summary)
    {
      const double theory = theory_period(material);
      summary.set("theory_period_s", theory);
      summary.set("tip_amplitude_m", max_deflection);
      summary.set("n_tip_crossings", static_cast<long long>(crossings.count()));
      // The first crossing is the start (t = 0 at y = 0 is not counted).
      const double period = crossings.period();
      summary.set("period_s", period);
      if (std::isfinite(period))
        summary.set("period_error_relative", (period - theory) / theory);
    }

    template class OscillatingPlate<2>;
    template class OscillatingPlate<3>;
  } // namespace scene
} // namespace crater
