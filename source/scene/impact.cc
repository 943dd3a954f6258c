#include <crater/analysis/cracks.h>
#include <crater/analysis/crater.h>
#include <crater/analysis/hertz.h>
#include <crater/analysis/paper.h>
#include <crater/base/checkpoint.h>
#include <crater/base/input.h>
#include <crater/base/parameters.h>
#include <crater/base/time_series.h>
#include <crater/contact/penalty_contact.h>
#include <crater/fem/shape.h>
#include <crater/material/material.h>
#include <crater/scene/impact.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <array>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace crater
{
  namespace scene
  {
    template <int dim>
    void
    Impact<dim>::declare_parameters(dealii::ParameterHandler &prm)
    {
      fem::ImpactorParameters::declare_parameters(prm);
      declare_entries<ImpactParameters>(prm, "Impact");
    }



    template <int dim>
    Impact<dim>::Impact(dealii::ParameterHandler &prm)
    {
      imp.parse_parameters(prm);
      read_entries(prm, "Impact", config);
      require_positive(imp.speed, "Impactor/Speed");
      require(imp.angle > 0,
              "Impactor/Angle",
              format_number(imp.angle),
              "it must be in (0, 90] degrees");
    }



    template <int dim>
    Impact<dim>::~Impact() = default;



    template <int dim>
    void
    Impact<dim>::adjust_parameters(sph::SolverParameters    &sph,
                                   const material::Material &material)
    {
      const material::ElasticModuli glass = material.reference_moduli();
      hertz                               = analysis::hertz_estimate(imp,
                                       glass.youngs,
                                       glass.poisson,
                                       imp.speed
                                         * std::sin(imp.angle * M_PI / 180));
      if (config.per_radius > 0)
        {
          // Hertz's estimate sizes the scene; outside its reach the sizes
          // it gives are nonsense (a spacing of atoms at a grazing angle, a
          // contact wider than the sphere at ballistic speeds).
          const double      R  = 0.5 * imp.diameter;
          const double      vn = imp.speed * std::sin(imp.angle * M_PI / 180);
          const std::string why
            = "with Impact/Particles per contact radius = "
              + format_number(config.per_radius) + " the normal speed "
              + format_number(vn) + " m/s gives a Hertz contact radius of "
              + format_number(hertz.contact_radius) + " m for a sphere of "
              + format_number(R) + " m radius";
          // The input that made the normal speed small: a grazing angle,
          // or the speed itself.
          const bool grazing = imp.angle < 1;
          require(hertz.contact_radius >= 1e-3 * R,
                  grazing ? "Impactor/Angle" : "Impactor/Speed",
                  format_number(grazing ? imp.angle : imp.speed),
                  why
                    + ", below R/1000: the automatic spacing would be "
                      "atomic; raise the angle or speed, or set Impact/"
                      "Particles per contact radius = 0 and SPH/Particle "
                      "spacing");
          require(hertz.contact_radius <= R,
                  "Impactor/Speed",
                  format_number(imp.speed),
                  why
                    + ", above R: Hertz's estimate does not hold; lower the "
                      "speed, or set Impact/Particles per contact radius = 0 "
                      "and SPH/Particle spacing");
          sph.spacing = hertz.contact_radius / config.per_radius;
        }
    }



    template <int dim>
    void
    Impact<dim>::build(const sph::SolverParameters &sph,
                       const material::Material    &material,
                       sph::ParticleStorage<dim>   &particles,
                       std::vector<sph::Plane>     &planes)
    {
      dx                  = sph.spacing;
      const double W      = config.width > 0 ?
                              config.width :
                              config.auto_size * hertz.contact_radius;
      const double D      = config.depth > 0 ?
                              config.depth :
                              config.auto_size * hertz.contact_radius;
      const bool   normal = imp.angle >= 90 - 1e-9;
      const bool   sphere = imp.geometry == "sphere";
      require(sphere || (dim == 3 && !sph.axisymmetric()),
              "Impactor/Geometry",
              imp.geometry,
              "a polyhedral abrasive runs in 3D (SPH/Dimension = 3, not "
              "axisymmetric); in 2D and axisymmetric runs it is a sphere");
      // A polyhedron is built here as well as in the impactor (the same
      // entries give the same shape): it keeps the symmetry planes it is
      // mirror-symmetric about.
      std::unique_ptr<fem::Shape> shape;
      if (!sphere)
        shape = std::make_unique<fem::Shape>(imp);
      axes.clear();
      if (config.symmetric)
        {
          if (normal)
            for (int d = 0; d < dim - 1; ++d)
              axes.push_back(d);
          else if (dim == 3)
            axes.push_back(1);
        }
      if (shape)
        axes.erase(std::remove_if(axes.begin(),
                                  axes.end(),
                                  [&shape](const int a) {
                                    return !shape->mirror_symmetric(a);
                                  }),
                   axes.end());
      // An axisymmetric run's rings are the whole body: no fraction.
      axisymmetric = sph.axisymmetric();
      fraction     = axisymmetric ? 1.0 : std::pow(0.5, axes.size());

      // The glass: a block below z = 0, cut by the symmetry planes, held
      // by fixed layers under its bottom or with absorbing bottom and sides.
      BlockGeometry<dim> glass;
      glass.size.assign(dim, 0);
      glass.origin.assign(dim, 0);
      glass.velocity.assign(dim, 0);
      for (int d = 0; d < dim - 1; ++d)
        {
          const bool cut = std::find(axes.begin(), axes.end(), d) != axes.end();
          glass.size[d]  = cut ? W : 2 * W;
          glass.origin[d] = cut ? 0.0 : -W;
          if (cut)
            glass.symmetry_planes.push_back({d, 0.0});
        }
      glass.size[dim - 1]   = D;
      glass.origin[dim - 1] = -D;
      const Face bottom{dim - 1, true};
      if (config.boundary == "absorbing")
        {
          glass.absorbing_faces.push_back(bottom);
          for (int d = 0; d < dim - 1; ++d)
            {
              if (std::find(axes.begin(), axes.end(), d) == axes.end())
                glass.absorbing_faces.push_back({d, true});
              glass.absorbing_faces.push_back({d, false});
            }
        }
      else
        glass.fixed_faces = {bottom};
      glass.fixed_layers = config.bottom_layers;
      // The impact face is the glass's one real surface (the others are
      // cuts of a half-space): it carries the surface flaws.
      glass.surface_faces = {Face{dim - 1, false}};
      // The entry that made the block too small.
      const bool        narrow = W < 4 * dx;
      const std::string entry
        = (narrow ? config.width : config.depth) > 0 ?
            (narrow ? "Impact/Block width" : "Impact/Block depth") :
            "Impact/Automatic size";
      require(W >= 4 * dx && D >= 4 * dx,
              entry,
              format_number(entry == "Impact/Automatic size" ?
                              config.auto_size :
                              (narrow ? W : D)),
              "the block must be at least 4 SPH spacings wide and deep (it is "
                + format_number(W) + " x " + format_number(D)
                + " m for a spacing of " + format_number(dx) + " m)");
      glass.build(dx, material, particles, planes);

      // The impactor just above the surface, moving at Impactor/Angle.
      gap0            = config.initial_gap > 0 ? config.initial_gap : 0.02 * dx;
      const double th = imp.angle * M_PI / 180;
      v0.setZero();
      v0[0]       = normal ? 0.0 : imp.speed * std::cos(th);
      v0[dim - 1] = -imp.speed * std::sin(th);
      normal_dir.setZero();
      normal_dir[dim - 1] = 1;
      body_diameter0      = imp.diameter;
      body_contact_radius = hertz.contact_radius;
      body                = make_body(v0);
      start_spin();
      velocity_now = v0;
      approach     = -gap0;
    }



    template <int dim>
    std::unique_ptr<fem::Impactor<dim>>
    Impact<dim>::make_body(const sph::Vec<dim> &velocity) const
    {
      // Its lowest point Impact/Initial gap above the block's centre.
      sph::Vec<dim> centre = sph::Vec<dim>::Zero(), contact_point;
      centre[dim - 1]      = 0.5 * imp.diameter + gap0;
      contact_point.setZero();
      if (imp.geometry != "sphere")
        {
          // The lowest point of the turned shape (the same entries give the
          // impactor's own shape).
          Eigen::Vector3d down      = Eigen::Vector3d::Zero();
          down[dim - 1]             = -1;
          const Eigen::Vector3d low = fem::Shape(imp).support_point(down);
          for (int d = 0; d < dim; ++d)
            centre[d] = -low[d];
          for (const int a : axes)
            centre[a] = 0;
          centre[dim - 1] += gap0;
        }
      // The mesh follows the diameter alone (a stream's body serves draws
      // of any speed): the Hertz contact radius of the build's impact,
      // which at one speed grows as the diameter.
      const double            a  = imp.diameter == body_diameter0 ?
                                     body_contact_radius :
                                     body_contact_radius * (imp.diameter / body_diameter0);
      fem::ImpactorParameters ip = imp;
      if (ip.refinement_radius == 0)
        ip.refinement_radius = std::max(2.5 * a, 4.0 * ip.degree * dx);
      const double element
        = (ip.contact_element_size > 0 ? ip.contact_element_size : ip.degree)
          * dx;
      try
        {
          return std::make_unique<fem::Impactor<dim>>(
            ip, centre, velocity, axes, contact_point, element, axisymmetric);
        }
      catch (const dealii::ExceptionBase &e)
        {
          // A mesh deal.II cannot map (cells far smaller or larger than
          // the sphere): the user's sizes, not a bug.
          throw InputError(
            "the impactor's mesh cannot be built for "
            "Impactor/Diameter = "
            + format_number(imp.diameter) + " m with contact cells of "
            + format_number(element)
            + " m (Impactor/Contact element size, SPH/Particle "
              "spacing) and refinement radius "
            + format_number(ip.refinement_radius)
            + " m: deal.II's mapping failed (" + e.get_exc_name() + ").");
        }
    }



    template <int dim>
    void
    Impact<dim>::start_spin()
    {
      const std::vector<double> spin
        = parse_components(imp.angular_velocity,
                           3,
                           "Impactor/Angular velocity");
      const Eigen::Vector3d w(spin[0], spin[1], spin[2]);
      if (w.squaredNorm() > 0)
        {
          require(!axisymmetric,
                  "Impactor/Angular velocity",
                  imp.angular_velocity,
                  "an axisymmetric impactor cannot spin: set 0, 0, 0");
          require(dim == 3 || (w[0] == 0 && w[1] == 0),
                  "Impactor/Angular velocity",
                  imp.angular_velocity,
                  "in 2D the impactor spins about z only: set 0, 0, w");
          Eigen::Vector3d kept = w;
          for (int d = 0; d < 3; ++d)
            for (const int a : axes)
              if (d != a)
                kept[d] = 0;
          require(kept == w,
                  "Impactor/Angular velocity",
                  imp.angular_velocity,
                  "the symmetry planes allow a spin about their common "
                  "axis only: set Impact/Symmetry = false");
          body->set_angular_velocity(w);
          spin_energy0 = body->state(false).spin_energy / fraction;
        }
    }



    template <int dim>
    std::string
    Impact<dim>::axisymmetric_obstacle() const
    {
      std::string why;
      if (imp.angle < 90 - 1e-9)
        why = "entry 'Impactor/Angle' has the value '"
              + format_number(imp.angle)
              + "' deg (an axisymmetric impact is normal: 90; an oblique one "
                "runs in 3D)";
      if (!config.symmetric)
        why += std::string(why.empty() ? "" : ", and ")
               + "entry 'Impact/Symmetry' is false (the meridian is the half "
                 "model: set it true)";
      return why;
    }



    template <int dim>
    double
    Impact<dim>::default_end_time(const material::Material &) const
    {
      // Reach the surface, then four times Hertz's elastic contact time:
      // an inelastic impact lasts longer (twice as long for JH-2 glass at
      // 50 m/s), and the run stops by itself once the impactor has left.
      const double vn = imp.speed * std::sin(imp.angle * M_PI / 180);
      return (config.initial_gap > 0 ? config.initial_gap : 0.02 * dx) / vn
             + 4.0 * hertz.contact_time;
    }



    template <int dim>
    void
    Impact<dim>::observe_contact(const double                       time,
                                 const double                       dt,
                                 const contact::ContactResult<dim> &c,
                                 const fem::ImpactorState<dim>     &s)
    {
      time_now     = time;
      normal_force = c.force_on_impactor.dot(normal_dir) / fraction;
      impulse += 0.5 * dt * (previous_force + normal_force);
      previous_force = normal_force;
      // The approach: how far the centre of mass has moved toward the glass
      // since the sphere's lowest point was at the surface (the mass centre
      // of a faceted or locally refined mesh is not the sphere's centre).
      // The first observation (at t = 0, before any step) fixes it; a
      // resumed run has it from the checkpoint.
      if (!centre0_known)
        {
          centre0       = s.centre;
          centre0_known = true;
        }
      approach = (centre0 - s.centre).dot(normal_dir) - gap0;
      if (normal_force > max_force)
        {
          max_force      = normal_force;
          radius_at_peak = c.contact_radius;
        }
      velocity_now = s.velocity;
      omega_now    = s.angular_velocity;
      if (c.n_active > 0)
        {
          if (first_contact < 0)
            first_contact = time;
          last_contact    = time;
          separated_since = -1;
          max_approach    = std::max(max_approach, approach);
        }
      else if (first_contact >= 0 && separated_since < 0)
        separated_since = time;
    }



    template <int dim>
    void
    Impact<dim>::observe(const double time, const sph::ParticleStorage<dim> &p)
    {
      if (time >= next_crack_check)
        {
          look_for_cracks(time, p);
          next_crack_check = time + 0.05 * hertz.contact_time;
        }
    }



    template <int dim>
    void
    Impact<dim>::look_for_cracks(const double                     time,
                                 const sph::ParticleStorage<dim> &p)
    {
      std::vector<bool> damaged(p.n_owned);
      bool              any = false;
      for (unsigned int i = 0; i < p.n_owned; ++i)
        any |= damaged[i]
          = p.tensile_damage[i] >= material::full_damage
            && !(i < cracked_earlier.size() && cracked_earlier[i]);
      if (!any)
        return;
      const std::vector<sph::Vec<dim>> reference(p.x_initial.begin(),
                                                 p.x_initial.begin()
                                                   + p.n_owned);
      const analysis::CrackReport      r
        = analysis::find_cracks<dim>(reference, damaged, dx, axes);
      if (r.lateral && lateral_time < 0)
        lateral_time = time;
      if (r.radial && radial_time < 0)
        radial_time = time;
      if (r.lateral && r.lateral_length > lateral_length)
        {
          lateral_length = r.lateral_length;
          lateral_depth  = r.lateral_depth;
        }
      if (r.radial && r.radial_length > radial_length)
        {
          radial_length = r.radial_length;
          radial_depth  = r.radial_depth;
        }
      if (r.zone_length > zone_length)
        {
          zone_length = r.zone_length;
          zone_depth  = r.zone_depth;
        }
    }



    template <int dim>
    bool
    Impact<dim>::finished() const
    {
      return config.stop && first_contact >= 0 && separated_since >= 0
             && time_now - separated_since
                  > 0.1 * (last_contact - first_contact)
             && velocity_now.dot(normal_dir) > 0;
    }



    template <int dim>
    void
    Impact<dim>::add_series(TimeSeries &row,
                            const sph::ParticleStorage<dim> &) const
    {
      row.add("approach_m", approach);
      row.add("normal_contact_force_N", normal_force);
      row.add("impactor_normal_velocity_m_per_s", velocity_now.dot(normal_dir));
    }



    template <int dim>
    void
    Impact<dim>::finish(const sph::ParticleStorage<dim> &p,
                        const material::Material        &material,
                        Summary                         &summary)
    {
      look_for_cracks(time_now, p);
      analyse_crater(p, material, summary);
      const double vn0 = -v0.dot(normal_dir);
      const double vn1 = velocity_now.dot(normal_dir);
      summary.set("impactor_type", imp.rigid ? "rigid" : "deformable");
      summary.set("impactor_geometry",
                  dim == 3     ? "sphere" :
                  axisymmetric ? "sphere (axisymmetric: the meridian "
                                 "half-disc; masses, energies, forces and "
                                 "volumes of the whole sphere and glass)" :
                                 "plane strain: a cylinder, not a sphere "
                                 "(masses, energies, forces and volumes per "
                                 "metre of length)");
      summary.set("impactor_diameter_m", imp.diameter);
      if (const fem::Shape *shape = body->shape())
        {
          const fem::ShapeDescriptors &d = shape->descriptors();
          summary.set("impactor_geometry", shape->name());
          summary.set("impactor_diameter_note",
                      "the diameter of the sphere of the same volume");
          summary.set("impactor_volume_m3", d.volume);
          summary.set("impactor_surface_area_m2", d.surface_area);
          summary.set("impactor_sphericity", d.sphericity);
          summary.set("impactor_inscribed_radius_m", d.inscribed_radius);
          summary.set("impactor_circumscribed_radius_m",
                      d.circumscribed_radius);
          summary.set("impactor_sieve_size_m", d.sieve_size);
          summary.set("impactor_edge_radius_m", d.edge_radius);
          if (imp.geometry == "mesh file")
            {
              summary.set("impactor_mesh_file", imp.mesh_file);
              summary.set("impactor_mesh_file_convexity", d.convexity);
              if (d.convexity < 0.99)
                summary.set("warning_mesh_file_not_convex",
                            "the mesh file " + imp.mesh_file + " encloses "
                              + format_number(d.convexity)
                              + " of its convex hull's volume: the impactor "
                                "is the hull (its hollows are filled)");
            }
          const Eigen::Matrix3d &Q = shape->rotation();
          std::ostringstream     rows;
          rows << std::setprecision(17);
          for (int i = 0; i < 9; ++i)
            rows << (i ? (i % 3 ? ", " : "; ") : "") << Q(i / 3, i % 3);
          summary.set("impactor_orientation",
                      imp.random_orientation ?
                        "random, seed " + std::to_string(imp.orientation_seed) :
                        "Euler angles z-x-z " + imp.euler_angles + " deg");
          summary.set("impactor_rotation_matrix", rows.str());
          summary.set("impactor_mesh_volume_m3",
                      body->mass() / fraction / imp.density);
        }
      summary.set("impactor_density_kg_per_m3", imp.density);
      summary.set("impactor_mass_kg", body->mass() / fraction);
      summary.set("impact_speed_m_per_s", imp.speed);
      summary.set("impact_angle_deg", imp.angle);
      summary.set("symmetry_fraction", fraction);
      summary.set("impactor_cells", body->describe());
      summary.set("max_approach_m", max_approach);
      summary.set("max_contact_force_N", max_force);
      // The contact radius: the outermost particle centre pressed by more
      // than a tenth of the deepest penetration (each new ring enters as
      // the edge reaches its centre; the indentation test's mean pressure
      // read so is the same at a/dx = 16 and 23, to 0.2%).
      const double a_peak        = max_force > 0 ? radius_at_peak : 0.0;
      const bool   normal_impact = imp.angle >= 90 - 1e-9;
      if (normal_impact)
        summary.set("contact_radius_at_peak_force_m", a_peak);
      if (normal_impact && a_peak > 0)
        summary.set("mean_contact_pressure_at_peak_force_Pa",
                    dim == 3 || axisymmetric ?
                      max_force / (M_PI * a_peak * a_peak) :
                      max_force / (2 * a_peak));
      summary.set("first_contact_time_s", first_contact);
      summary.set("contact_duration_s",
                  first_contact >= 0 ? last_contact - first_contact : 0.0);
      summary.set("restitution_coefficient", vn0 > 0 ? vn1 / vn0 : 0.0);
      summary.set("rebound_speed_m_per_s", velocity_now.norm());
      // Momentum bookkeeping of the full sphere (normal direction).
      const double m_full = body->mass() / fraction;
      summary.set("impactor_normal_momentum_change_N_s", m_full * (vn1 + vn0));
      summary.set("contact_normal_impulse_N_s", impulse);
      summary.set("separated", finished());
      const material::ElasticModuli glass = material.reference_moduli();
      summary.set("glass_youngs_modulus_Pa", glass.youngs);
      summary.set("glass_poisson_ratio", glass.poisson);
      // The block and spacing were sized from Hertz's sphere in 2D as well;
      // a cylinder has no Hertz approach, so plane strain reports only the
      // sizing.
      summary.set("sizing_contact_radius_m", hertz.contact_radius);
      if (dim == 3 || axisymmetric)
        {
          summary.set("theory_hertz_effective_modulus_Pa",
                      hertz.effective_modulus);
          summary.set("theory_hertz_max_approach_m", hertz.max_approach);
          summary.set("theory_hertz_max_force_N", hertz.max_force);
          summary.set("theory_hertz_contact_time_s", hertz.contact_time);
          summary.set("theory_hertz_contact_radius_m", hertz.contact_radius);
        }
      summary.set("rebound_gains_energy", vn0 > 0 && vn1 > vn0);
      if (vn0 > 0 && vn1 > vn0)
        summary.set("warning_rebound",
                    "the impactor rebounds faster than it came (restitution "
                      + format_number(vn1 / vn0)
                      + " > 1): the glass returned more energy than it took; "
                        "contact excites SPH zero-energy modes, raise "
                        "SPH/Artificial viscosity alpha");
    }

    template <int dim>
    void
    Impact<dim>::analyse_crater(const sph::ParticleStorage<dim> &p,
                                const material::Material        &material,
                                Summary                         &summary) const
    {
      // Volumes are those of the whole glass (the modelled part divided by
      // the symmetry fraction; per metre in 2D).
      const analysis::CraterProfile c
        = analysis::measure_crater(p,
                                   dx,
                                   material.reference_density(),
                                   imp.angle >= 90 - 1e-9,
                                   config.min_crater * dx,
                                   this->carried_off());
      summary.set("crater_found", c.found);
      summary.set("minimum_crater_depth_m", config.min_crater * dx);
      summary.set("crater_transverse_width_m", c.transverse_width);
      summary.set("crater_depression_width_m", c.depression_width);
      summary.set("crater_depth_m", c.depth);
      summary.set("crater_width_m", c.width);
      // The footprint needs the whole block: no mirror images.
      if (dim == 3 && fraction == 1)
        {
          summary.set("crater_footprint_width_m", c.footprint_width);
          summary.set("crater_footprint_breadth_m", c.footprint_breadth);
          summary.set("crater_footprint_area_m2", c.footprint_area);
          summary.set("crater_footprint_equivalent_diameter_m",
                      std::sqrt(4 * c.footprint_area / M_PI));
          summary.set("crater_footprint_at_block_side", c.footprint_at_side);
        }
      summary.set("surface_reference_drop_m", c.reference_drop);
      summary.set("damaged_volume_m3", c.damaged_volume / fraction);
      summary.set("cracked_volume_m3", c.cracked_volume / fraction);
      summary.set("compressive_damaged_volume_m3",
                  (c.damaged_volume - c.cracked_volume) / fraction);
      summary.set("removed_volume_m3", c.removed_volume / fraction);
      summary.set("detached_volume_m3", c.detached_volume / fraction);
      summary.set("crater_volume_m3", c.volume / fraction);
      summary.set("subsurface_damage_depth_m", c.damage_depth);

      // The largest tension the glass saw (flaw model: sigma_1 of the intact
      // material) and the Weibull risk of that stress history.
      double       s_max = 0, s_depth = 0, risk = 0;
      unsigned int activated = 0;
      const double E         = material.reference_moduli().youngs;
      // The plastic zone: the largest equivalent plastic strain and the
      // volume that flowed (whole block).
      double eps_max = 0, plastic_volume = 0;
      for (unsigned int i = 0; i < p.n_owned; ++i)
        {
          eps_max = std::max(eps_max, p.plastic_strain[i]);
          if (p.plastic_strain[i] > 0)
            plastic_volume += p.m[i] / material.reference_density()
                              * (dim == 2 && !axisymmetric ? dx : 1.0);
          material::PointState s;
          s.tensile_strain_max = p.tensile_strain_max[i];
          s.surface_per_volume = p.surface[i] ? 1 / dx : 0.0;
          risk
            += material.expected_flaws(s,
                                       p.m[i] / material.reference_density()
                                         * (dim == 2 && !axisymmetric ? dx :
                                                                        1.0));
          if (p.flaw_strain[i] > 0
              && p.tensile_strain_max[i] > p.flaw_strain[i])
            ++activated;
          if (E * p.tensile_strain_max[i] > s_max)
            {
              s_max   = E * p.tensile_strain_max[i];
              s_depth = -p.x_initial[i][dim - 1];
            }
        }
      summary.set("max_plastic_strain", eps_max);
      summary.set("plastic_volume_m3", plastic_volume / fraction);
      if (s_max > 0)
        {
          summary.set("max_tensile_stress_Pa", s_max);
          summary.set("max_tensile_stress_depth_m", s_depth);
          summary.set("flaw_expected_activations", risk / fraction);
          // The modelled part's figures, to compare with each other (its
          // flaws are mirrored across the symmetry planes).
          summary.set("flaw_expected_activations_modelled", risk);
          summary.set("flaw_activated_particles_modelled", activated);
        }

      // Tensile cracks (find_cracks on D_t, checked during the run and now):
      // ever seen, the longest with its depth, and when first seen (-1:
      // never). Brittle: a crack of at least the minimum length.
      summary.set("lateral_crack", lateral_time >= 0);
      summary.set("radial_crack", radial_time >= 0);
      summary.set("lateral_crack_length_m", lateral_length);
      summary.set("radial_crack_length_m", radial_length);
      summary.set("lateral_crack_depth_m", lateral_depth);
      summary.set("radial_crack_depth_m", radial_depth);
      summary.set("lateral_crack_time_s", lateral_time);
      summary.set("radial_crack_time_s", radial_time);
      // The largest region cracked in tension, a band or not (a region
      // broken through more than two particles is no band to the test).
      summary.set("cracked_region_length_m", zone_length);
      summary.set("cracked_region_depth_m", zone_depth);
      const bool lateral = lateral_length >= config.min_crack;
      const bool radial  = radial_length >= config.min_crack;
      const bool region  = zone_length >= config.min_crack;
      summary.set("minimum_crack_length_m", config.min_crack);
      summary.set("crack_kind",
                  lateral && radial ? "lateral and radial" :
                  lateral           ? "lateral" :
                  radial            ? "radial" :
                  region            ? "cracked region" :
                                      "none");
      summary.set("removal_mode",
                  lateral || radial || region ? "brittle" : "plastic");

      // The impactor's energy: translation and rotation of the whole sphere
      // (disc in 2D), before and after.
      const double M  = body->mass() / fraction;
      const double R  = 0.5 * imp.diameter;
      const double I  = (dim == 3 || axisymmetric ? 0.4 : 0.5) * M * R * R;
      const double e0 = 0.5 * M * imp.speed * imp.speed + spin_energy0;
      // A polyhedron's spin energy 1/2 L . omega, with its tensor.
      const double e_spin = body->shape() ?
                              body->state(false).spin_energy / fraction :
                              0.5 * I * omega_now.squaredNorm();
      const double e1     = 0.5 * M * velocity_now.squaredNorm() + e_spin;
      const double vn     = velocity_now.dot(normal_dir);
      const double vt     = (velocity_now - vn * normal_dir).norm();
      summary.set("impactor_initial_kinetic_energy_J", e0);
      summary.set("impactor_rebound_kinetic_energy_J", e1);
      summary.set("energy_loss_J", e0 - e1);
      summary.set("energy_loss_fraction", e0 > 0 ? (e0 - e1) / e0 : 0.0);
      summary.set("rebound_angle_deg",
                  vn > 0 ? std::atan2(vn, vt) * 180 / M_PI : 0.0);
      summary.set("rebound_angular_speed_rad_per_s", omega_now.norm());
    }



    template <int dim>
    template <typename Self>
    auto
    Impact<dim>::running_figures(Self &s)
    {
      // By name in the checkpoint: a member added, removed or moved here
      // cannot load into another's place.
      using F = decltype(&s.approach);
      return std::array<std::pair<const char *, F>, 20>{
        {{"approach", &s.approach},
         {"max_approach", &s.max_approach},
         {"normal_force", &s.normal_force},
         {"max_force", &s.max_force},
         {"first_contact", &s.first_contact},
         {"last_contact", &s.last_contact},
         {"impulse", &s.impulse},
         {"previous_force", &s.previous_force},
         {"separated_since", &s.separated_since},
         {"time_now", &s.time_now},
         {"next_crack_check", &s.next_crack_check},
         {"lateral_time", &s.lateral_time},
         {"radial_time", &s.radial_time},
         {"lateral_length", &s.lateral_length},
         {"radial_length", &s.radial_length},
         {"lateral_depth", &s.lateral_depth},
         {"radial_depth", &s.radial_depth},
         {"radius_at_peak", &s.radius_at_peak},
         {"zone_length", &s.zone_length},
         {"zone_depth", &s.zone_depth}}};
    }



    template <int dim>
    void
    Impact<dim>::save(Checkpoint &file) const
    {
      for (const auto &[name, f] : running_figures(*this))
        file.put(std::string("scene/figures/") + name, *f);
      file.put_eigen("scene/velocity", velocity_now);
      file.put_eigen("scene/angular_velocity", omega_now);
      file.put_eigen("scene/centre0", centre0);
    }



    template <int dim>
    void
    Impact<dim>::load(const Checkpoint &file)
    {
      for (const auto &[name, f] : running_figures(*this))
        *f = file.get_double(std::string("scene/figures/") + name);
      file.get_eigen("scene/velocity", velocity_now);
      file.get_eigen("scene/angular_velocity", omega_now);
      file.get_eigen("scene/centre0", centre0);
      centre0_known = true;
    }



    namespace
    {
      /** @p x in @p unit with 3 significant digits ("0.471 um"). */
      std::string
      figure(const double x, const double unit, const std::string &name)
      {
        std::ostringstream o;
        o << std::setprecision(3) << x / unit << " " << name;
        return o.str();
      }

      /** A summary's figures by key, 0 or "" where absent. */
      struct Figures
      {
        const Summary &s;
        double
        number(const std::string &key) const
        {
          return s.has(key) ? s.number(key) : 0.0;
        }
        std::string
        text(const std::string &key) const
        {
          return s.has(key) ? std::get<std::string>(s.entries().at(key)) :
                              std::string();
        }
        bool
        flag(const std::string &key) const
        {
          return s.has(key) && s.flag(key);
        }
      };

      std::string
      case_line(const Figures &f, const analysis::PaperCase *paper)
      {
        // A polyhedron by its equal-volume diameter and edge radius.
        const bool        shape = f.number("impactor_volume_m3") > 0;
        const std::string body
          = shape ?
              f.text("impactor_geometry") + " (r_e "
                + figure(f.number("impactor_edge_radius_m"), 1e-6, "um)") :
              "sphere";
        return figure(f.number("impactor_diameter_m"), 1e-6, "um ")
               + f.text("impactor_type") + " " + body + " at "
               + figure(f.number("impact_speed_m_per_s"), 1, "m/s, ")
               + figure(f.number("impact_angle_deg"), 1, "deg on ")
               + f.text("material") + " glass; " + f.text("geometry")
               + ", spacing "
               + figure(f.number("particle_spacing_m"), 1e-6, "um")
               + (paper ? " (the paper's case: " + paper->source + ")" : "");
      }

      /** The crater, beside the paper's where the case is the paper's. */
      std::string
      crater_line(const Figures &f, const analysis::PaperCase *paper)
      {
        std::string crater;
        if (f.flag("crater_found"))
          crater = "depth " + figure(f.number("crater_depth_m"), 1e-6, "um")
                   + ", width "
                   + figure(f.number("crater_width_m"), 1e-6, "um");
        else if (f.s.has("crater_found"))
          crater = "none (shallower than "
                   + figure(f.number("minimum_crater_depth_m"), 1e-9, "nm")
                   + ")";
        if (paper && paper->depth_simulation_um > 0)
          {
            const auto both = [](const double depth, const double width) {
              std::ostringstream o;
              o << depth << " / " << width << " um";
              return o.str();
            };
            crater
              += "; paper (depth / width): simulation "
                 + both(paper->depth_simulation_um, paper->width_simulation_um);
            if (paper->depth_experiment_um > 0)
              crater += ", experiment "
                        + both(paper->depth_experiment_um,
                               paper->width_experiment_um);
          }
        return crater;
      }

      /** The removal mode and the cracks that decided it. */
      std::string
      removal_line(const Figures &f, const analysis::PaperCase *paper)
      {
        std::string              mode = f.text("removal_mode");
        std::vector<std::string> cracks;
        if (f.flag("lateral_crack"))
          cracks.push_back(
            "lateral "
            + figure(f.number("lateral_crack_length_m"), 1e-6, "um"));
        if (f.flag("radial_crack"))
          cracks.push_back(
            "radial " + figure(f.number("radial_crack_length_m"), 1e-6, "um"));
        if (cracks.empty() && f.number("cracked_region_length_m") > 0)
          cracks.push_back(
            "a cracked region of "
            + figure(f.number("cracked_region_length_m"), 1e-6, "um")
            + (mode == "plastic" ?
                 ", under the "
                   + figure(f.number("minimum_crack_length_m"), 1e-6, "um")
                   + " of Impact/Minimum crack length" :
                 std::string()));
        if (!cracks.empty())
          {
            mode += " (";
            for (std::size_t k = 0; k < cracks.size(); ++k)
              mode += (k ? ", " : "") + cracks[k];
            mode += ")";
          }
        if (paper && !paper->removal_mode.empty())
          mode += "; paper: " + paper->removal_mode;
        return mode;
      }

      std::string
      contact_line(const Figures &f)
      {
        std::string contact
          = "peak force " + figure(f.number("max_contact_force_N"), 1e-3, "mN");
        if (f.number("theory_hertz_max_force_N") > 0)
          contact += " (elastic Hertz "
                     + figure(f.number("theory_hertz_max_force_N"), 1e-3, "mN")
                     + (f.number("impactor_volume_m3") > 0 ?
                          " for the sphere of equal volume)" :
                          ")");
        if (f.number("contact_duration_s") > 0)
          contact += ", lasting "
                     + figure(f.number("contact_duration_s"), 1e-9, "ns");
        if (f.number("mean_contact_pressure_at_peak_force_Pa") > 0)
          contact
            += ", mean pressure "
               + figure(f.number("mean_contact_pressure_at_peak_force_Pa"),
                        1e9,
                        "GPa");
        return contact;
      }

      std::string
      energy_line(const Figures &f)
      {
        std::ostringstream energy;
        energy << std::setprecision(3) << 100 * f.number("energy_loss_fraction")
               << "% of the "
               << figure(f.number("impactor_initial_kinetic_energy_J"),
                         1e-9,
                         "nJ")
               << " lost";
        if (f.flag("separated"))
          energy << "; rebound "
                 << figure(f.number("rebound_speed_m_per_s"), 1, "m/s")
                 << " (restitution " << std::setprecision(2)
                 << f.number("restitution_coefficient") << ")";
        else
          energy << "; the impactor had not left at the end";
        return energy.str();
      }
    } // namespace



    template <int dim>
    std::vector<std::pair<std::string, std::string>>
    Impact<dim>::headline(const Summary &s) const
    {
      const Figures              f{s};
      const analysis::PaperCase *paper
        = analysis::find_paper_case(f.number("impactor_diameter_m"),
                                    f.number("impact_speed_m_per_s"),
                                    f.number("impact_angle_deg"));
      std::vector<std::pair<std::string, std::string>> lines
        = {{"case", case_line(f, paper)}};
      if (const std::string crater = crater_line(f, paper); !crater.empty())
        lines.emplace_back("crater", crater);
      if (s.has("removal_mode"))
        lines.emplace_back("removal", removal_line(f, paper));
      if (s.has("max_contact_force_N"))
        lines.emplace_back("contact", contact_line(f));
      if (s.has("energy_loss_fraction"))
        lines.emplace_back("energy", energy_line(f));
      return lines;
    }



    template class Impact<2>;
    template class Impact<3>;
  } // namespace scene
} // namespace crater
