#include <crater/base/input.h>
#include <crater/base/parameters.h>
#include <crater/base/summary.h>
#include <crater/base/time_series.h>
#include <crater/material/material.h>
#include <crater/scene/tension_bar.h>
#include <crater/sph/lattice.h>

#include <deal.II/base/parameter_handler.h>

#include <array>
#include <cmath>
#include <set>

namespace crater
{
  namespace scene
  {
    template <int dim>
    void
    TensionBar<dim>::declare_parameters(dealii::ParameterHandler &prm)
    {
      declare_entries<TensionBarParameters>(prm, "Tension bar");
    }



    template <int dim>
    TensionBar<dim>::TensionBar(dealii::ParameterHandler &prm)
    {
      read_entries(prm,
                   "Tension bar",
                   static_cast<TensionBarParameters &>(*this));
      require_positive(length, "Tension bar/Length");
      require(width > 0 && width < length,
              "Tension bar/Width",
              format_number(width),
              "it must be positive and below the length");
      require_positive(strain_rate, "Tension bar/Strain rate");
      require(notch < width,
              "Tension bar/Notch depth",
              format_number(notch),
              "it must be below the width");
    }



    template <int dim>
    void
    TensionBar<dim>::build(const sph::SolverParameters &sph,
                           const material::Material    &material,
                           sph::ParticleStorage<dim>   &particles,
                           std::vector<sph::Plane> &)
    {
      dx = sph.spacing;
      nx = sph::sites_along(length, dx, dim);
      ny = sph::sites_along(width, dx, dim);
      require(ny >= 2 && nx >= 4 * ny,
              "SPH/Particle spacing",
              format_number(dx),
              "the bar needs at least two particles across Tension "
              "bar/Width and a length of four widths");
      const double         L    = nx * dx;
      const double         rho0 = material.reference_density();
      const double         mass = rho0 * std::pow(dx, dim);
      const int            g    = static_cast<int>(grip_layers);
      const int            mid  = nx / 2;
      std::array<int, dim> lo{}, hi;
      lo[0] = -g;
      hi[0] = nx + g;
      for (int d = 1; d < dim; ++d)
        hi[d] = ny;
      sph::for_each_lattice_site<dim>(
        lo, hi, [&](const std::array<int, dim> &i) {
          sph::Vec<dim> x, v = sph::Vec<dim>::Zero();
          for (int d = 0; d < dim; ++d)
            x[d] = (i[d] + 0.5) * dx;
          v[0]            = strain_rate * (x[0] - 0.5 * L);
          const bool grip = i[0] < 0 || i[0] >= nx;
          const auto k    = particles.size();
          particles.add_particle(x, v, mass, rho0, grip);
          particles.v[k] = v; // grips move with the nominal rate
          layer.push_back(grip ? -1 : i[0]);
          if (i[0] == mid && x[1] < notch)
            {
              particles.tensile_damage[k] = 1.0;
              ++notched;
            }
        });
      material::PointState s0;
      wave_time = L / material.longitudinal_wave_speed(s0, rho0);
    }



    template <int dim>
    double
    TensionBar<dim>::default_end_time(const material::Material &) const
    {
      return final_strain / strain_rate;
    }



    template <int dim>
    void
    TensionBar<dim>::observe(const double                     time,
                             const sph::ParticleStorage<dim> &p)
    {
      time_now = time;
      // Volume-averaged axial stress of the bar (grips excluded).
      double           sum = 0;
      unsigned int     n   = 0;
      std::vector<int> intact(nx, 0);
      for (unsigned int i = 0; i < p.n_owned; ++i)
        if (layer[i] >= 0)
          {
            sum += p.S[i](0, 0) - p.p[i];
            ++n;
            if (p.tensile_damage[i] < material::full_damage)
              ++intact[layer[i]];
          }
      mean_stress = n > 0 ? sum / n : 0.0;
      if (mean_stress > peak_stress)
        {
          peak_stress = mean_stress;
          peak_time   = time;
        }
      if (separated_time < 0)
        for (int k = 0; k < nx; ++k)
          if (intact[k] == 0)
            {
              separated_time  = time;
              separated_layer = k;
              break;
            }
    }



    template <int dim>
    bool
    TensionBar<dim>::finished() const
    {
      return separated_time >= 0 && time_now > separated_time + 2 * wave_time;
    }



    template <int dim>
    void
    TensionBar<dim>::add_series(TimeSeries &row,
                                const sph::ParticleStorage<dim> &) const
    {
      row.add("nominal_strain", strain_rate * time_now);
      row.add("mean_axial_stress_Pa", mean_stress);
    }



    template <int dim>
    void
    TensionBar<dim>::finish(const sph::ParticleStorage<dim> &p,
                            const material::Material        &material,
                            Summary                         &summary)
    {
      // Dissipated energy of the cracks: sum of each particle's density
      // times its volume (per metre of thickness in 2D), over the crack
      // area: the ligament of the section (width^2 in 3D, width x 1 m in
      // 2D).
      const double  rho0    = material.reference_density();
      double        energy  = 0;
      unsigned int  cracked = 0;
      std::set<int> cracked_layers;
      for (unsigned int i = 0; i < p.n_owned; ++i)
        {
          if (layer[i] < 0)
            continue; // grips
          energy += p.fracture_energy[i] * p.m[i] / rho0;
          if (p.tensile_damage[i] >= material::full_damage)
            {
              ++cracked;
              cracked_layers.insert(layer[i]);
            }
        }
      const double section = std::pow(ny * dx, dim - 1);
      // The crack grows through the ligament: the section less the notch.
      const double area = section - notched * std::pow(dx, dim - 1);
      summary.set("bar_length_m", nx * dx);
      summary.set("bar_width_m", ny * dx);
      summary.set("bar_section_m2", section);
      summary.set("bar_strength_Pa", peak_stress);
      summary.set("bar_strength_time_s", peak_time);
      summary.set("bar_strength_strain", strain_rate * peak_time);
      summary.set("separated", separated_time >= 0);
      summary.set("separation_time_s", separated_time);
      summary.set("separation_layer_x_m",
                  separated_layer >= 0 ? (separated_layer + 0.5) * dx : -1.0);
      summary.set("cracked_particles", cracked);
      summary.set("cracked_layers",
                  static_cast<unsigned int>(cracked_layers.size()));
      summary.set("fracture_energy_J", energy);
      summary.set("crack_area_m2", area);
      summary.set("fracture_energy_per_crack_area_J_per_m2", energy / area);
    }

    template class TensionBar<2>;
    template class TensionBar<3>;
  } // namespace scene
} // namespace crater
