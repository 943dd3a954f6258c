#include <crater/base/input.h>
#include <crater/base/output_files.h>
#include <crater/base/parameters.h>
#include <crater/base/time_series.h>
#include <crater/material/material.h>
#include <crater/scene/plate_impact.h>
#include <crater/sph/lattice.h>

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>

namespace crater
{
  namespace scene
  {
    template <int dim>
    void
    PlateImpact<dim>::declare_parameters(dealii::ParameterHandler &prm)
    {
      declare_entries<PlateImpactParameters>(prm, "Plate impact");
    }



    template <int dim>
    PlateImpact<dim>::PlateImpact(dealii::ParameterHandler &prm)
    {
      read_entries(prm,
                   "Plate impact",
                   static_cast<PlateImpactParameters &>(*this));
      require_positive(speed, "Plate impact/Impact speed");
    }



    template <int dim>
    void
    PlateImpact<dim>::build(const sph::SolverParameters &sph,
                            const material::Material    &material,
                            sph::ParticleStorage<dim>   &particles,
                            std::vector<sph::Plane>     &planes)
    {
      dx      = sph.spacing;
      support = 2 * sph.smoothing_length();
      // Mirror ghosts of both lateral planes must not overlap: the column
      // must be wider than the kernel support.
      require(width >= (2 + sph.skin_factor) * sph.smoothing_length(),
              "Plate impact/Width",
              format_number(width),
              "it must be at least the kernel support plus skin ("
                + format_number((2 + sph.skin_factor) * sph.smoothing_length())
                + " m) so that the lateral symmetry planes do not interact");
      require(length >= 20 * dx,
              "Plate impact/Length",
              format_number(length),
              "the plate needs at least 20 particle spacings (SPH/Particle "
              "spacing) so that the two waves can separate");
      n_layers          = sph::sites_along(length, dx, dim);
      const int    ny   = sph::sites_along(width, dx, dim);
      const double rho0 = material.reference_density();
      const double mass = rho0 * std::pow(dx, dim);
      const auto   add
        = [&](const sph::Vec<dim> &x, const std::array<int, dim> &i) {
            sph::Vec<dim> v = sph::Vec<dim>::Zero();
            v[0]            = -0.5 * speed;
            particles.add_particle(x, v, mass, rho0);
            layer.push_back(i[0]);
          };
      sph::for_each_bar_site<dim>(n_layers, ny, dx, add);
      planes.push_back({0, 0.0});
      for (int d = 1; d < dim; ++d)
        {
          planes.push_back({d, 0.0});
          planes.push_back({d, ny * dx});
        }
    }



    template <int dim>
    double
    PlateImpact<dim>::default_end_time(const material::Material &material) const
    {
      material::PointState s;
      return 0.75 * length
             / material.longitudinal_wave_speed(s,
                                                material.reference_density());
    }



    template <int dim>
    void
    PlateImpact<dim>::layer_profile(const sph::ParticleStorage<dim> &p,
                                    std::vector<double>             &sigma,
                                    std::vector<double>             &pressure,
                                    std::vector<double>             &damage,
                                    std::vector<double>             &plastic,
                                    std::vector<double>             &velocity,
                                    std::vector<double> *position) const
    {
      for (auto *v : {&sigma, &pressure, &damage, &plastic, &velocity})
        v->assign(n_layers, 0.0);
      if (position)
        position->assign(n_layers, 0.0);
      std::vector<unsigned int> count(n_layers, 0);
      for (unsigned int i = 0; i < p.n_owned; ++i)
        {
          const unsigned int l = layer[i];
          sigma[l] += p.p[i] - p.S[i](0, 0);
          pressure[l] += p.p[i];
          damage[l] += p.damage[i];
          plastic[l] += p.plastic_strain[i];
          velocity[l] += p.v[i][0];
          if (position)
            (*position)[l] += p.x[i][0];
          ++count[l];
        }
      for (unsigned int l = 0; l < n_layers; ++l)
        {
          for (auto *v : {&sigma, &pressure, &damage, &plastic, &velocity})
            (*v)[l] /= count[l];
          if (position)
            (*position)[l] /= count[l];
        }
    }



    template <int dim>
    void
    PlateImpact<dim>::add_series(TimeSeries                      &row,
                                 const sph::ParticleStorage<dim> &p) const
    {
      std::vector<double> s, pr, d, e, v;
      layer_profile(p, s, pr, d, e, v);
      double damaged = 0;
      for (const double x : d)
        damaged += x >= material::full_damage;
      row.add("impact_face_axial_stress_Pa", s[0]);
      row.add("mid_plate_axial_stress_Pa", s[n_layers / 2]);
      row.add("damaged_layers", damaged);
    }



    template <int dim>
    void
    PlateImpact<dim>::finish(const sph::ParticleStorage<dim> &p,
                             const material::Material        &material,
                             Summary                         &summary)
    {
      std::vector<double> sigma, pressure, damage, plastic, velocity, position;
      layer_profile(p, sigma, pressure, damage, plastic, velocity, &position);
      const std::string dir
        = std::get<std::string>(summary.entries().at("output_directory"));
      write_file(dir + "/stress_profile.csv", [&](std::ostream &csv) {
        csv << "x_initial_m,axial_stress_Pa,pressure_Pa,damage,plastic_"
               "strain,velocity_x_m_per_s\n"
            << std::setprecision(8);
        for (unsigned int l = 0; l < n_layers; ++l)
          csv << (l + 0.5) * dx << "," << sigma[l] << "," << pressure[l] << ","
              << damage[l] << "," << plastic[l] << "," << velocity[l] << "\n";
      });

      // The precursor: the largest axial stress carried by material that has
      // not yielded anywhere in its layer. Behind it the material flows.
      // The layers within one kernel support of the impact face carry the
      // start-up transient of the impact (as wall heating in shock codes):
      // the peak is taken behind them.
      double       precursor = 0, peak = 0;
      unsigned int precursor_layer = 0;
      for (unsigned int l = 0; l < n_layers; ++l)
        {
          if ((l + 0.5) * dx < support)
            continue;
          peak = std::max(peak, sigma[l]);
          if (plastic[l] == 0 && sigma[l] > precursor)
            {
              precursor       = sigma[l];
              precursor_layer = l;
            }
        }
      // The axial strain rate -dv/dx there (central difference of the layer
      // means in current positions): the JH-2 strength depends on it, so a
      // material point at this rate is what the precursor should match.
      double rate = 0;
      if (precursor_layer > 0 && precursor_layer + 1 < n_layers)
        {
          const unsigned int a = precursor_layer - 1, b = precursor_layer + 1;
          rate = -(velocity[b] - velocity[a]) / (position[b] - position[a]);
        }
      summary.set("impact_speed_m_per_s", speed);
      summary.set("precursor_axial_stress_Pa", precursor);
      summary.set("precursor_strain_rate_per_s", rate);
      summary.set("peak_axial_stress_Pa", peak);
      double damaged = 0;
      for (unsigned int l = 0; l < n_layers; ++l)
        damaged += damage[l] >= material::full_damage;
      summary.set("fully_damaged_layers", damaged);
      material::PointState s0;
      const double         rho0 = material.reference_density();
      const double         c    = material.longitudinal_wave_speed(s0, rho0);
      // Linear elastic impact stress rho0 c_L V/2.
      summary.set("theory_elastic_impact_stress_Pa", 0.5 * rho0 * c * speed);
      if (const auto [hel, mu] = material.hugoniot_elastic_limit(); hel > 0)
        {
          // Elastic Hugoniot at the HEL: sigma = rho0 U u with u / U = eps =
          // mu/(1+mu), so u_HEL = sqrt(HEL eps_HEL / rho0); symmetric impact
          // at V = 2 u_HEL reaches the HEL.
          summary.set("theory_hel_Pa", hel);
          summary.set("theory_hel_impact_speed_m_per_s",
                      2.0 * std::sqrt(hel * mu / (1 + mu) / rho0));
        }
    }

    template class PlateImpact<2>;
    template class PlateImpact<3>;
  } // namespace scene
} // namespace crater
