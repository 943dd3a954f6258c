#include <crater/base/input.h>
#include <crater/base/parameters.h>
#include <crater/base/time_series.h>
#include <crater/material/material.h>
#include <crater/scene/wave_speed.h>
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
    WaveSpeed<dim>::declare_parameters(dealii::ParameterHandler &prm)
    {
      declare_entries<WaveSpeedParameters>(prm, "Wave speed");
    }



    template <int dim>
    WaveSpeed<dim>::WaveSpeed(dealii::ParameterHandler &prm)
    {
      read_entries(prm,
                   "Wave speed",
                   static_cast<WaveSpeedParameters &>(*this));
      uniaxial_strain = mode == "uniaxial strain";
      require(pulse_width < 0.1 * length,
              "Wave speed/Pulse width",
              format_number(pulse_width),
              "it must be below a tenth of Wave speed/Length so that the two "
              "halves of the pulse separate");
      x0         = 0.25 * length;
      station[0] = 0.40 * length;
      station[1] = 0.70 * length;
    }



    template <int dim>
    double
    WaveSpeed<dim>::theory_speed(const material::Material &material) const
    {
      const material::ElasticModuli el = material.reference_moduli();
      if (!material.is_linear_elastic())
        throw InputError(
          "the wave speed scene needs Material/Model = elastic.");
      const double rho = material.reference_density();
      if (uniaxial_strain)
        return std::sqrt((el.bulk + 4.0 / 3.0 * el.shear) / rho);
      if (dim == 3)
        return std::sqrt(el.youngs / rho);
      const double nu = el.poisson;
      return std::sqrt(el.youngs / ((1 - nu * nu) * rho));
    }



    template <int dim>
    void
    WaveSpeed<dim>::build(const sph::SolverParameters &sph,
                          const material::Material    &material,
                          sph::ParticleStorage<dim>   &particles,
                          std::vector<sph::Plane>     &planes)
    {
      theory_speed(material); // refuse non-elastic materials early
      const double dx = sph.spacing;
      require(width >= 2 * dx,
              "SPH/Particle spacing",
              format_number(dx),
              "the bar needs at least two particles across Wave speed/Width");
      require(pulse_width >= 3 * dx,
              "Wave speed/Pulse width",
              format_number(pulse_width),
              "the pulse must span at least three particle spacings");
      const int    nx   = sph::sites_along(length, dx, dim);
      const int    ny   = sph::sites_along(width, dx, dim);
      const double rho0 = material.reference_density();
      const double mass = rho0 * std::pow(dx, dim);
      sph::for_each_bar_site<dim>(
        nx, ny, dx, [&](const sph::Vec<dim> &x, const std::array<int, dim> &) {
          sph::Vec<dim> v       = sph::Vec<dim>::Zero();
          const double  s       = (x[0] - x0) / pulse_width;
          v[0]                  = amplitude * std::exp(-s * s);
          const unsigned int id = particles.size();
          particles.add_particle(x, v, mass, rho0);
          for (int st = 0; st < 2; ++st)
            if (std::abs(x[0] - station[st]) < 0.5 * dx + 1e-12 * dx)
              probes[st].push_back(id);
        });
      for (int st = 0; st < 2; ++st)
        {
          require(!probes[st].empty(),
                  "Wave speed/Length",
                  format_number(length),
                  "the probe stations at 0.4 and 0.7 of the bar's length hold "
                  "no particle: the bar must be several SPH spacings long");
          station[st] = particles.x[probes[st][0]][0];
        }
      if (uniaxial_strain)
        for (int d = 1; d < dim; ++d)
          {
            planes.push_back({d, 0.0});
            planes.push_back({d, ny * dx});
          }
      else
        // Quarter of a free bar: symmetry on y = 0 (and z = 0), free outside.
        for (int d = 1; d < dim; ++d)
          planes.push_back({d, 0.0});
    }



    template <int dim>
    double
    WaveSpeed<dim>::default_end_time(const material::Material &material) const
    {
      // Until the right-going peak is well past the second station.
      return (station[1] - x0 + 3.0 * pulse_width) / theory_speed(material);
    }



    template <int dim>
    double
    WaveSpeed<dim>::probe_velocity(const sph::ParticleStorage<dim> &p,
                                   const int                        s) const
    {
      double sum = 0;
      for (const unsigned int i : probes[s])
        sum += p.v[i][0];
      return sum / probes[s].size();
    }



    template <int dim>
    void
    WaveSpeed<dim>::observe(const double t, const sph::ParticleStorage<dim> &p)
    {
      t_samples.push_back(t);
      for (int s = 0; s < 2; ++s)
        v_samples[s].push_back(probe_velocity(p, s));
    }



    template <int dim>
    void
    WaveSpeed<dim>::add_series(TimeSeries                      &row,
                               const sph::ParticleStorage<dim> &p) const
    {
      row.add("probe1_velocity_m_per_s", probe_velocity(p, 0));
      row.add("probe2_velocity_m_per_s", probe_velocity(p, 1));
    }



    template <int dim>
    void
    WaveSpeed<dim>::finish(const sph::ParticleStorage<dim> &,
                           const material::Material &material,
                           Summary                  &summary)
    {
      // Peak time at each station: parabola through the largest sample and
      // its neighbours.
      // Only before the left-going half, reflected at the free end x = 0,
      // can reach the station (at (x0 + station) / c).
      double       t_peak[2];
      const double c_theory = theory_speed(material);
      for (int s = 0; s < 2; ++s)
        {
          const auto  &v       = v_samples[s];
          const double t_limit = 0.9 * (x0 + station[s]) / c_theory;
          std::size_t  k       = 0;
          for (std::size_t i = 1; i < v.size() && t_samples[i] < t_limit; ++i)
            if (v[i] > v[k])
              k = i;
          if (k == 0 || k + 1 >= v.size())
            throw std::runtime_error(
              "wave speed: the pulse peak did not pass probe "
              + format_number(s + 1)
              + " within the end time; raise Run/End time.");
          const double t0 = t_samples[k - 1], t1 = t_samples[k],
                       t2 = t_samples[k + 1];
          const double y0 = v[k - 1], y1 = v[k], y2 = v[k + 1];
          // Vertex of the parabola through three (not equally spaced) points.
          const double d01 = (y1 - y0) / (t1 - t0), d12 = (y2 - y1) / (t2 - t1);
          const double a = (d12 - d01) / (t2 - t0);
          t_peak[s]      = 0.5 * (t0 + t1) - d01 / (2 * a);
          // (vertex: derivative d01 + a (2t - t0 - t1) = 0)
          summary.set("probe" + format_number(s + 1) + "_peak_time_s",
                      t_peak[s]);
          summary.set("probe" + format_number(s + 1) + "_peak_velocity_m_per_s",
                      y1);
        }
      const double c      = (station[1] - station[0]) / (t_peak[1] - t_peak[0]);
      const double theory = theory_speed(material);
      summary.set("wave_speed_m_per_s", c);
      summary.set("theory_wave_speed_m_per_s", theory);
      summary.set("wave_speed_error_relative", (c - theory) / theory);
      summary.set("wave_mode",
                  uniaxial_strain ? "uniaxial strain" : "thin bar");
    }

    template class WaveSpeed<2>;
    template class WaveSpeed<3>;
  } // namespace scene
} // namespace crater
