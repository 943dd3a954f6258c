#include <crater/analysis/crater.h>
#include <crater/base/checkpoint.h>
#include <crater/base/input.h>
#include <crater/base/parameters.h>
#include <crater/base/time_series.h>
#include <crater/contact/penalty_contact.h>
#include <crater/fem/shape.h>
#include <crater/material/material.h>
#include <crater/scene/stream.h>

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>
#include <variant>

namespace crater
{
  namespace scene
  {
    namespace
    {
      /** Uniform and normal variates from the raw 64-bit numbers (the
       * standard library's distributions differ between its versions). */
      struct Variates
      {
        explicit Variates(const std::uint64_t seed)
          : engine(seed)
        {}
        /** In [0, 1), 53 bits. */
        double
        uniform()
        {
          return (engine() >> 11) * 0x1.0p-53;
        }
        /** Standard normal (Box-Muller, one of the pair). */
        double
        normal()
        {
          double u1 = uniform();
          while (u1 <= 0)
            u1 = uniform();
          const double u2 = uniform();
          return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
        }
        std::mt19937_64 engine;
      };

      /** Draw with @p draw until @p accept, at most 1000 times. */
      template <typename Draw, typename Accept>
      double
      draw_until(Draw &&draw, Accept &&accept, const std::string &entry)
      {
        for (int k = 0; k < 1000; ++k)
          {
            const double v = draw();
            if (accept(v))
              return v;
          }
        throw InputError("the draws of entry '" + entry
                         + "' fall outside what is allowed a thousand times "
                           "in a row: narrow its spread");
      }
    } // namespace



    namespace
    {
      /** Stream/Aim points, each within @p reach of the centre. */
      std::vector<std::vector<double>>
      aim_points(const StreamParameters &s,
                 const double            reach,
                 const double            radius,
                 const int               dim)
      {
        std::vector<std::vector<double>> points;
        for (const std::string &point : split_list(s.points, ';'))
          points.push_back(
            parse_components(point, dim - 1, "Stream/Aim points"));
        require(!points.empty(),
                "Stream/Aim points",
                s.points,
                "Target = points needs at least one point");
        for (const auto &q : points)
          for (const double c : q)
            require(std::abs(c) <= reach,
                    "Stream/Aim points",
                    s.points,
                    "every point must lie within the block less "
                      + format_number(radius)
                      + " m: |x|, |y| <= " + format_number(reach) + " m");
        return points;
      }
    } // namespace



    namespace
    {
      /** Stream/Diameter distribution's draws about @p diameter, from an
       * engine of their own (the seed's other draws do not depend on
       * them). */
      std::vector<double>
      draw_diameters(const StreamParameters &s, const double diameter)
      {
        std::vector<double> diameters(s.n_impacts, diameter);
        if (s.diameter_law != "fixed")
          {
            require(s.diameter_law != "uniform"
                      || s.diameter_spread < 0.5 * diameter,
                    "Stream/Diameter spread",
                    format_number(s.diameter_spread),
                    "uniform diameters must stay above half Impactor/Diameter "
                    "("
                      + format_number(diameter) + " m): a spread below "
                      + format_number(0.5 * diameter) + " m");
            Variates     vd(s.seed ^ 0x9e3779b97f4a7c15ull);
            const double sigma = std::log(s.diameter_deviation);
            const auto   draw  = [&] {
              return s.diameter_law == "uniform" ?
                          diameter + (2 * vd.uniform() - 1) * s.diameter_spread :
                        s.diameter_law == "normal" ?
                          diameter + s.diameter_spread * vd.normal() :
                          diameter * std::exp(sigma * vd.normal());
            };
            for (double &d : diameters)
              d = draw_until(
                draw,
                [&](const double c) {
                  return c >= 0.5 * diameter && c <= 2 * diameter;
                },
                s.diameter_law == "lognormal" ?
                  "Stream/Diameter geometric deviation" :
                  "Stream/Diameter spread");
          }
        return diameters;
      }
    } // namespace



    std::vector<ImpactDraw>
    draw_impacts(const StreamParameters &s,
                 const double            speed,
                 const double            angle,
                 const double            diameter,
                 const double            half_width,
                 const double            nominal_radius,
                 const int               dim)
    {
      // The diameters first (an engine of their own), so that the aims
      // keep the largest one's margin inside the block.
      const std::vector<double> diameters = draw_diameters(s, diameter);
      const double              radius
        = nominal_radius
          * (*std::max_element(diameters.begin(), diameters.end()) / diameter);
      const double reach = half_width - radius;
      require(s.target_size == 0 || reach > 0,
              "Stream/Target size",
              format_number(s.target_size),
              "the block's half width " + format_number(half_width)
                + " m leaves no room to aim at (the aim keeps "
                + format_number(radius) + " m inside the block)");
      require(s.target != "uniform" || s.target_size <= reach,
              "Stream/Target size",
              format_number(s.target_size),
              "the uniform square must lie within the block less "
                + format_number(radius) + " m: at most " + format_number(reach)
                + " m");
      const std::vector<std::vector<double>> points
        = s.target == "points" ? aim_points(s, reach, radius, dim) :
                                 std::vector<std::vector<double>>();
      Variates                v(s.seed);
      std::vector<ImpactDraw> draws(s.n_impacts);
      for (unsigned int k = 0; k < draws.size(); ++k)
        {
          ImpactDraw &d  = draws[k];
          d.diameter     = diameters[k];
          double *aim[2] = {&d.x, &d.y};
          for (int a = 0; a < dim - 1; ++a)
            *aim[a] = !points.empty() ?
                        points[k % points.size()][a] :
                      s.target_size == 0 ?
                        0.0 :
                      s.target == "uniform" ?
                        (2 * v.uniform() - 1) * s.target_size :
                        draw_until([&] { return s.target_size * v.normal(); },
                                   [&](const double c) {
                                     return std::abs(c) <= reach;
                                   },
                                   "Stream/Target size");
          d.speed
            = s.speed_law == "fixed" ?
                speed :
              s.speed_law == "uniform" ?
                speed + (2 * v.uniform() - 1) * s.speed_spread :
                draw_until([&] { return speed + s.speed_spread * v.normal(); },
                           [&](const double c) { return c >= 0.1 * speed; },
                           "Stream/Speed spread");
          // An angle beyond 90 deg is the same impact the other way: folded
          // back; below 5 or beyond 175 deg (grazing, or moving away from
          // the surface) drawn again.
          const auto a_draw = [&] {
            return s.angle_law == "uniform" ?
                     angle + (2 * v.uniform() - 1) * s.angle_spread :
                     angle + s.angle_spread * v.normal();
          };
          const double a
            = s.angle_law == "fixed" ?
                angle :
                draw_until(
                  a_draw,
                  [](const double c) { return c >= 5 && c <= 175; },
                  "Stream/Angle spread");
          const bool folded = a > 90;
          d.angle           = folded ? 180 - a : a;
          d.azimuth         = !s.random_azimuth ? 0.0 :
                              dim == 3          ? 360 * v.uniform() :
                                         (v.uniform() < 0.5 ? 0.0 : 180.0);
          if (folded)
            d.azimuth = std::fmod(d.azimuth + 180, 360);
        }
      return draws;
    }



    template <int dim>
    void
    Stream<dim>::declare_parameters(dealii::ParameterHandler &prm)
    {
      Impact<dim>::declare_parameters(prm);
      declare_entries<StreamParameters>(prm, "Stream");
    }



    template <int dim>
    Stream<dim>::Stream(dealii::ParameterHandler &prm)
      : Impact<dim>(prm)
    {
      read_entries(prm, "Stream", stream);
      require(!this->config.symmetric,
              "Impact/Symmetry",
              "true",
              "a stream has no symmetry plane (its impacts land at drawn "
              "points in drawn directions): set false");
      require(stream.active_zone == 0 || stream.active_zone >= 2,
              "Stream/Active zone size",
              format_number(stream.active_zone),
              "an active zone holds the contact and a margin: at least 2 "
              "Hertz contact radii (8 keeps one impact within 2% of the "
              "whole patch, doc/stream.md), or 0 for none");
      require(stream.speed_law == "fixed"
                || stream.speed_spread < this->imp.speed,
              "Stream/Speed spread",
              format_number(stream.speed_spread),
              "it must be below Impactor/Speed ("
                + format_number(this->imp.speed) + " m/s)");
    }



    template <int dim>
    void
    Stream<dim>::adjust_parameters(sph::SolverParameters    &sph,
                                   const material::Material &material)
    {
      require(!sph.axisymmetric(),
              "Run/Geometry",
              "axisymmetric",
              "a stream's impacts land off the axis: run it in 3D (or in 2D, "
              "plane strain)");
      Impact<dim>::adjust_parameters(sph, material);
      // The zone's support is the frozen glass's force at the impact's
      // start; a corrected gradient changes with the cut neighbourhood, so
      // the two would no longer balance.
      require(stream.active_zone == 0 || !sph.kernel_gradient_correction,
              "Stream/Active zone size",
              format_number(stream.active_zone),
              "an active zone runs without SPH/Kernel gradient correction "
              "(the cut faces' support would not balance the corrected "
              "stress): set it false, or Stream/Active zone size = 0");
    }



    template <int dim>
    void
    Stream<dim>::build(const sph::SolverParameters &sph,
                       const material::Material    &material,
                       sph::ParticleStorage<dim>   &particles,
                       std::vector<sph::Plane>     &planes)
    {
      Impact<dim>::build(sph, material, particles, planes);
      body_diameter                       = this->imp.diameter;
      rho0                                = material.reference_density();
      const material::ElasticModuli glass = material.reference_moduli();
      youngs                              = glass.youngs;
      poisson                             = glass.poisson;
      half_width                          = 0;
      for (int d = 0; d < dim; ++d)
        lattice_lo[d] = std::numeric_limits<double>::max();
      for (unsigned int i = 0; i < particles.n_owned; ++i)
        {
          half_width
            = std::max(half_width,
                       std::abs(particles.x_initial[i][0]) + 0.5 * this->dx);
          for (int d = 0; d < dim; ++d)
            lattice_lo[d]
              = std::min(lattice_lo[d],
                         particles.x_initial[i][d] - 0.5 * this->dx);
        }
      draws = draw_impacts(stream,
                           this->imp.speed,
                           this->imp.angle,
                           this->imp.diameter,
                           half_width,
                           2 * this->hertz.contact_radius,
                           dim);
      // The largest sphere against Impactor/Diameter (1 when fixed); the
      // smallest and the largest body built now, so that a diameter whose
      // mesh cannot be made stops the run at its start, not hours in.
      double d_min = this->imp.diameter, d_max = this->imp.diameter;
      for (const ImpactDraw &d : draws)
        {
          d_min = std::min(d_min, d.diameter);
          d_max = std::max(d_max, d.diameter);
        }
      size_ratio = d_max / this->imp.diameter;
      if (stream.diameter_law != "fixed")
        {
          const double nominal = this->imp.diameter;
          for (const double d : {d_min, d_max})
            {
              this->imp.diameter = d;
              this->make_body(this->v0);
            }
          this->imp.diameter = nominal;
        }
      for (int a = 0; a < dim - 1; ++a)
        {
          area_lo[a] = area_hi[a] = 0;
          for (const ImpactDraw &d : draws)
            {
              const double c = a == 0 ? d.x : d.y;
              area_lo[a]     = std::min(area_lo[a], c);
              area_hi[a]     = std::max(area_hi[a], c);
            }
          // Cell edges on the lattice's (columns at the cells' centres).
          const double grow = 2 * this->hertz.contact_radius * size_ratio,
                       edge = half_width - this->dx, dx = this->dx;
          area_lo[a] = std::max(area_lo[a] - grow, -edge);
          area_hi[a] = std::min(area_hi[a] + grow, edge);
          area_lo[a] = -half_width
                       + std::floor((area_lo[a] + half_width) / dx + 1e-9) * dx;
          area_hi[a] = -half_width
                       + std::ceil((area_hi[a] + half_width) / dx - 1e-9) * dx;
        }
      keep_surface(particles);
      typical_duration = Impact<dim>::default_end_time(material)
                         + stream.settle_limit * this->hertz.contact_time;
      // The impact scene's impactor is the first impact aimed at the
      // centre at Impactor/Speed and Impactor/Angle: place it only if the
      // first draw is another.
      const ImpactDraw &d = draws[0];
      if (d.x != 0 || d.y != 0 || d.speed != this->imp.speed
          || d.angle != this->imp.angle || d.diameter != this->imp.diameter
          || (d.azimuth != 0 && this->imp.angle < 90 - 1e-9))
        place(0, particles);
      else
        count_zone(particles);
      kinetic0 = this->body->state(false).kinetic_energy;
    }



    template <int dim>
    sph::Vec<dim>
    Stream<dim>::take_draw(const unsigned int k)
    {
      const ImpactDraw &d  = draws[k];
      const double      th = d.angle * M_PI / 180, az = d.azimuth * M_PI / 180;
      sph::Vec<dim>     v = sph::Vec<dim>::Zero();
      if (d.angle < 90 - 1e-9)
        {
          v[0] = d.speed * std::cos(th) * std::cos(az);
          if (dim == 3)
            v[1] = d.speed * std::cos(th) * std::sin(az);
        }
      v[dim - 1]     = -d.speed * std::sin(th);
      auto &s        = *this;
      s.imp.speed    = d.speed;
      s.imp.angle    = d.angle;
      s.imp.diameter = d.diameter;
      s.v0           = v;
      s.hertz        = analysis::hertz_estimate(s.imp,
                                         youngs,
                                         poisson,
                                         d.speed * std::sin(th));
      return v;
    }



    template <int dim>
    void
    Stream<dim>::place(const unsigned int k, const sph::ParticleStorage<dim> &p)
    {
      auto               &s = *this;
      const ImpactDraw   &d = draws[k];
      constexpr int       z = dim - 1;
      const sph::Vec<dim> v = take_draw(k);
      rebuild_body(v);
      const double R = 0.5 * s.imp.diameter;
      // Where it starts: its lowest point a gap above the highest top of
      // the glass that stays within its reach (its radius, a particle's
      // half spacing and the gap) of the aim, as a column; and clear of any
      // removed glass (debris) there, as a ball.
      sph::Vec<dim> aim = sph::Vec<dim>::Zero();
      aim[0]            = d.x;
      if (dim == 3)
        aim[1] = d.y;
      const fem::Shape *shape  = s.body->shape();
      sph::Vec<dim>     centre = aim;
      double            bottom = R; //< centre above the lowest point
      double            ball   = R; //< a ball about the centre holds it
      if (shape)
        {
          // The lowest point of the shape as built (place() turns it back).
          Eigen::Vector3d down      = Eigen::Vector3d::Zero();
          down[z]                   = -1;
          const Eigen::Vector3d low = shape->support_point(down);
          for (int a = 0; a < z; ++a)
            centre[a] = aim[a] - low[a];
          bottom = -low[z];
          ball   = shape->descriptors().circumscribed_radius
                 + shape->descriptors().edge_radius;
        }
      const double reach      = ball + 0.5 * s.dx + s.gap0;
      const auto   horizontal = [&](const unsigned int i) {
        double r2 = 0;
        for (int a = 0; a < z; ++a)
          r2 += std::pow(p.x[i][a] - centre[a], 2);
        return std::sqrt(r2);
      };
      const auto debris = [&](const unsigned int i) {
        return i < removed_ever.size() && removed_ever[i];
      };
      // Debris carried off is out of the contact: no longer in the way.
      const bool clear_debris = !stream.carry_off;
      // (Below z = 0 where the glass has sunk: the dents, and a block on
      // absorbing faces drifts down under the impacts' momentum.)
      double h = -std::numeric_limits<double>::infinity();
      for (unsigned int i = 0; i < p.n_owned; ++i)
        if (!p.fixed[i] && !debris(i) && horizontal(i) < reach)
          h = std::max(h, p.x[i][z] + 0.5 * s.dx);
      if (!std::isfinite(h))
        h = 0; // no glass left there
      centre[z] = bottom + h + s.gap0;
      for (unsigned int i = 0; i < p.n_owned; ++i)
        if (clear_debris && debris(i) && horizontal(i) < reach)
          centre[z] = std::max(
            centre[z],
            p.x[i][z] + std::sqrt(reach * reach - std::pow(horizontal(i), 2)));
      s.body->place(centre, v);
      start_impact(p);
    }



    template <int dim>
    void
    Stream<dim>::start_impact(const sph::ParticleStorage<dim> &p)
    {
      // The figures of a new impact, its impactor placed.
      auto &s        = *this;
      s.spin_energy0 = 0;
      s.start_spin();
      const fem::ImpactorState<dim> st = s.body->state(false);
      kinetic0                         = st.kinetic_energy;
      s.velocity_now                   = st.velocity;
      s.omega_now                      = st.angular_velocity;
      s.centre0                        = st.centre;
      s.centre0_known                  = true;
      s.approach                       = -s.gap0;
      s.max_approach = s.normal_force = s.max_force = s.radius_at_peak = 0;
      s.impulse = s.previous_force = 0;
      s.first_contact = s.last_contact = s.separated_since = -1;
      s.lateral_time = s.radial_time = -1;
      s.lateral_length = s.radial_length = s.lateral_depth = s.radial_depth = 0;
      s.zone_length = s.zone_depth = 0;
      this->cracked_earlier.assign(p.n_owned, false);
      for (unsigned int i = 0; i < p.n_owned; ++i)
        this->cracked_earlier[i] = p.tensile_damage[i] >= material::full_damage;
      s.next_crack_check = s.time_now;
      impact_start       = s.time_now;
      impact_steps       = 0;
      count_zone(p);
      left = settled = stuck = false;
      separated_at           = -1;
    }



    template <int dim>
    void
    Stream<dim>::rebuild_body(const sph::Vec<dim> &velocity)
    {
      // Another diameter: a new body of the Impactor entries (take_draw set
      // imp.diameter and the Hertz estimate its refinement follows).
      if (this->imp.diameter == body_diameter)
        return;
      this->body    = this->make_body(velocity);
      body_diameter = this->imp.diameter;
    }



    template <int dim>
    void
    Stream<dim>::keep_surface(const sph::ParticleStorage<dim> &p)
    {
      surface_z.assign(p.n_owned, std::numeric_limits<double>::quiet_NaN());
      for (unsigned int i = 0; i < p.n_owned; ++i)
        if (p.x_initial[i][dim - 1] > -this->dx && !p.fixed[i])
          surface_z[i] = p.x[i][dim - 1];
    }



    template <int dim>
    double
    Stream<dim>::default_end_time(const material::Material &material) const
    {
      // A bound: each impact at most its time limit, then the settling
      // limit (the stream ends by itself after its last impact).
      // (The contact time grows as the diameter: the largest drawn.)
      return stream.n_impacts
             * (Impact<dim>::default_end_time(material)
                + (stream.impact_limit + stream.settle_limit)
                    * this->hertz.contact_time)
             * size_ratio;
    }



    template <int dim>
    void
    Stream<dim>::observe_contact(const double                       time,
                                 const double                       dt,
                                 const contact::ContactResult<dim> &c,
                                 const fem::ImpactorState<dim>     &st)
    {
      Impact<dim>::observe_contact(time, dt, c, st);
      if (dt > 0) // not the start's observation
        ++impact_steps;
      if (left)
        return;
      const auto &s = *this;
      const bool  gone
        = s.first_contact >= 0 && s.separated_since >= 0
          && time - s.separated_since > 0.1 * (s.last_contact - s.first_contact)
          && s.velocity_now.dot(s.normal_dir) > 0;
      // Or risen a spacing above where it touched, moving away: loose
      // rubble that rides along on it does not hold the stream.
      const bool risen = s.first_contact >= 0 && s.approach < -s.dx
                         && s.velocity_now.dot(s.normal_dir) > 0;
      const bool too_long
        = time - impact_start > stream.impact_limit * s.hertz.contact_time;
      if (gone || risen || too_long)
        {
          left              = true;
          separated_at      = time;
          next_settle_check = time;
          this->stuck       = !gone && !risen;
          // No settling: the next impact (or the end) at once, where the
          // impact scene would stop.
          settled = stream.settle_limit == 0;
        }
    }



    template <int dim>
    bool
    Stream<dim>::observes(const double time) const
    {
      return Impact<dim>::observes(time)
             || (left && !settled && time >= next_settle_check);
    }



    template <int dim>
    void
    Stream<dim>::observe(const double time, const sph::ParticleStorage<dim> &p)
    {
      Impact<dim>::observe(time, p);
      if (!left || settled || time < next_settle_check)
        return;
      // The block's kinetic energy: the glass below the surface (ejecta
      // flying off above it do not settle); with an active zone, the
      // zone's (the frozen glass keeps what it had).
      sph::Vec<dim> lo, hi, source;
      const bool    zone    = active_zone(lo, hi, source);
      const auto    in_zone = [&](const unsigned int i) {
        for (int d = 0; d < dim && zone; ++d)
          if (p.x[i][d] < lo[d] || p.x[i][d] > hi[d])
            return false;
        return true;
      };
      // Glass carried off keeps its (frozen) velocity: not the block's.
      double kinetic = 0;
      for (unsigned int i = 0; i < p.n_owned; ++i)
        if (!p.fixed[i] && p.x[i][dim - 1] < 0.5 * this->dx && in_zone(i)
            && !carried(i))
          kinetic += 0.5 * p.m[i] * p.v[i].squaredNorm();
      const double tc = this->hertz.contact_time;
      settled         = kinetic <= stream.settle_energy * kinetic0
                || time - separated_at >= stream.settle_limit * tc;
      next_settle_check = time + 0.02 * tc;
    }



    template <int dim>
    std::pair<double, std::string>
    Stream<dim>::progress(const double time) const
    {
      // The impacts done, and of the one under way its time against the
      // mean duration of those done (the first: the impact scene's time).
      const double mean
        = current > 0 ? impact_start / current : typical_duration;
      const double under_way
        = std::min(0.99, (time - impact_start) / std::max(mean, 1e-300));
      return {(current + under_way) / draws.size(),
              "impact " + std::to_string(current + 1) + " of "
                + std::to_string(draws.size())};
    }



    template <int dim>
    bool
    Stream<dim>::wants_next_impactor() const
    {
      return left && settled && current + 1 < draws.size();
    }



    template <int dim>
    bool
    Stream<dim>::finished() const
    {
      return left && settled && current + 1 >= draws.size();
    }



    template <int dim>
    void
    Stream<dim>::next_impactor(const sph::ParticleStorage<dim> &p)
    {
      record(p);
      keep_surface(p);
      ++current;
      place(current, p);
    }



    template <int dim>
    void
    Stream<dim>::count_zone(const sph::ParticleStorage<dim> &p)
    {
      // As sph::Solver::set_active_zone selects them, at these positions.
      sph::Vec<dim> lo, hi, source;
      const bool    zone = active_zone(lo, hi, source);
      zone_particles     = 0;
      for (unsigned int i = 0; i < p.n_owned; ++i)
        {
          bool inside = !carried(i);
          for (int d = 0; d < dim && zone; ++d)
            inside = inside && p.x[i][d] >= lo[d] && p.x[i][d] <= hi[d];
          zone_particles += inside;
        }
    }



    template <int dim>
    bool
    Stream<dim>::active_zone(sph::Vec<dim> &lo,
                             sph::Vec<dim> &hi,
                             sph::Vec<dim> &source) const
    {
      if (stream.active_zone <= 0)
        return false;
      // Half width and depth in the impact's own contact radii (its
      // speed and diameter), out to the next mid-plane of the lattice, so
      // that the cut faces' outermost layers are whole layers.
      const double      w  = stream.active_zone * this->hertz.contact_radius;
      const double      dx = this->dx;
      const ImpactDraw &d  = draws[current];
      const auto mid_plane = [&](const int a, const double c, const bool up) {
        const double k = (c - lattice_lo[a]) / dx;
        return lattice_lo[a]
               + (up ? std::ceil(k - 1e-9) : std::floor(k + 1e-9)) * dx;
      };
      for (int a = 0; a < dim - 1; ++a)
        {
          const double c = a == 0 ? d.x : d.y;
          lo[a]          = mid_plane(a, c - w, false);
          hi[a]          = mid_plane(a, c + w, true);
        }
      source    = sph::Vec<dim>::Zero();
      source[0] = d.x;
      if (dim == 3)
        source[1] = d.y;
      lo[dim - 1] = mid_plane(dim - 1, -w, false);
      hi[dim - 1] = std::numeric_limits<double>::infinity();
      return true;
    }



    template <int dim>
    void
    Stream<dim>::record(const sph::ParticleStorage<dim> &p)
    {
      const auto  &s = *this;
      ImpactRecord r;
      r.draw                                  = draws[current];
      r.start_time                            = impact_start;
      r.end_time                              = s.time_now;
      const std::vector<bool> removed_earlier = count_removal(p, r);
      measure_own_crater(p, removed_earlier, r);
      measure_surface(p, r);
      r.kinetic_energy   = kinetic0;
      r.steps            = impact_steps;
      r.active_particles = zone_particles;
      r.abrasive_mass    = s.body->mass();
      r.energy_to_glass  = kinetic0 - s.body->state(false).kinetic_energy;
      r.rebound_speed    = s.velocity_now.norm();
      r.max_force        = s.max_force;
      const double lmin  = s.config.min_crack;
      r.brittle          = (s.lateral_length >= lmin || s.radial_length >= lmin
                   || s.zone_length >= lmin)
                  && r.cracked_volume > 0;
      r.left      = left && !stuck;
      r.completed = left;
      records.push_back(r);
      const unsigned int k = records.size();
      if (stream.map_every > 0 && k % stream.map_every == 0)
        maps.emplace_back(k, last_map);
    }



    template <int dim>
    std::vector<bool>
    Stream<dim>::count_removal(const sph::ParticleStorage<dim> &p,
                               ImpactRecord                    &r)
    {
      const auto             &s = *this;
      std::vector<bool>       attached;
      const std::vector<bool> now
        = analysis::removed_particles(p, s.dx, &attached, carried_off());
      removed_ever.resize(p.n_owned, false);
      detached_ever.resize(p.n_owned, false);
      const std::vector<bool> removed_earlier = removed_ever;
      for (unsigned int i = 0; i < p.n_owned; ++i)
        {
          removed_ever[i]  = removed_ever[i] || now[i];
          detached_ever[i] = detached_ever[i] || !attached[i];
        }
      const std::vector<bool> &removed   = removed_ever;
      double                   removed_v = 0, detached_v = 0, cracked_v = 0;
      for (unsigned int i = 0; i < p.n_owned; ++i)
        {
          const double vol = p.m[i] / rho0;
          if (removed[i])
            removed_v += vol;
          if (detached_ever[i])
            detached_v += vol;
          if (p.tensile_damage[i] >= material::full_damage)
            cracked_v += vol;
        }
      r.removed_volume  = removed_v - removed_before;
      r.detached_volume = detached_v - detached_before;
      r.cracked_volume  = cracked_v - cracked_before;
      removed_before    = removed_v;
      detached_before   = detached_v;
      cracked_before    = cracked_v;
      return removed_earlier;
    }



    template <int dim>
    double
    Stream<dim>::aim_distance(const sph::ParticleStorage<dim> &p,
                              const ImpactDraw                &d,
                              const unsigned int               i)
    {
      double r2 = std::pow(p.x_initial[i][0] - d.x, 2);
      if (dim == 3)
        r2 += std::pow(p.x_initial[i][1] - d.y, 2);
      return std::sqrt(r2);
    }



    template <int dim>
    double
    Stream<dim>::surface_level(const sph::ParticleStorage<dim> &p,
                               const ImpactDraw                &d) const
    {
      // The mean drop since the impact began of the top layer's glass that
      // stays in the ring just beyond the impactor's reach (R to R + 2a,
      // a the Hertz contact radius), so that glass that settles or rings
      // around the impact is no crater; the block's sides (measure_crater's
      // level) where the ring lies outside the block.
      constexpr int z = dim - 1;
      const double R = 0.5 * this->imp.diameter, a = this->hertz.contact_radius;
      double       ring = 0, sides = 0;
      unsigned int n_ring = 0, n_sides = 0;
      for (unsigned int i = 0; i < p.n_owned && i < surface_z.size(); ++i)
        if (!std::isnan(surface_z[i]) && !removed_ever[i])
          {
            const double drop = surface_z[i] - p.x[i][z];
            const double r_i  = aim_distance(p, d, i);
            if (r_i >= R && r_i <= R + 2 * a)
              {
                ring += drop;
                ++n_ring;
              }
            double side = 0;
            for (int c = 0; c < z; ++c)
              side = std::max(side, std::abs(p.x_initial[i][c]));
            if (side > 0.8 * half_width)
              {
                sides += drop;
                ++n_sides;
              }
          }
      return n_ring > 0 ? ring / n_ring : n_sides > 0 ? sides / n_sides : 0.0;
    }



    template <int dim>
    void
    Stream<dim>::measure_own_crater(const sph::ParticleStorage<dim> &p,
                                    const std::vector<bool> &removed_earlier,
                                    ImpactRecord            &r) const
    {
      const auto              &s       = *this;
      constexpr int            z       = dim - 1;
      const std::vector<bool> &removed = removed_ever;
      // The deepest drop, below the surface before this impact, of the top
      // layer's glass that stays, within the impactor's radius R of the
      // aim, from the level around it (surface_level).
      const double R    = 0.5 * s.imp.diameter;
      const auto   kept = [&](const unsigned int i) {
        return i < surface_z.size() && !std::isnan(surface_z[i]) && !removed[i];
      };
      const auto from_aim
        = [&](const unsigned int i) { return aim_distance(p, r.draw, i); };
      const double              ref = surface_level(p, r.draw);
      std::vector<unsigned int> top;
      unsigned int              deepest = p.n_owned;
      for (unsigned int i = 0; i < p.n_owned; ++i)
        {
          if (i < surface_z.size() && !std::isnan(surface_z[i]))
            top.push_back(i);
          if (kept(i) && from_aim(i) < R
              && surface_z[i] - p.x[i][z] - ref > r.depth)
            {
              r.depth = surface_z[i] - p.x[i][z] - ref;
              deepest = i;
            }
        }
      // The impact's own crater: the top layer it opened (removed now and
      // not before, or sunk below the ring's level by more than 5% of its
      // depth), joined to its deepest point (or, where it removed all of
      // the layer there, to its removed particle nearest the aim); its
      // volume the drop of the sunk glass within its radius of the aim
      // times the area each covers, plus the glass it removed.
      const auto sunk = [&](const unsigned int i) {
        return kept(i) && surface_z[i] - p.x[i][z] - ref > 0.05 * r.depth;
      };
      // As measure_crater: a dent shallower than Impact/Minimum crater depth
      // with nothing removed is no crater (its 5% level lies in the
      // ringing), and has no extent.
      bool newly_removed = false;
      for (const unsigned int i : top)
        if (removed[i] && !removed_earlier[i])
          {
            newly_removed = true;
            if (r.depth == 0
                && (deepest == p.n_owned || from_aim(i) < from_aim(deepest)))
              deepest = i;
          }
      const bool crater
        = deepest < p.n_owned
          && (r.depth >= s.config.min_crater * s.dx || newly_removed);
      r.volume = r.removed_volume;
      if (crater)
        {
          for (const unsigned int i : top)
            if (sunk(i) && from_aim(i) < R)
              r.volume
                += (surface_z[i] - p.x[i][z] - ref) * p.m[i] / (rho0 * s.dx);
          const analysis::Footprint f = analysis::opened_footprint<dim>(
            p, top, deepest, s.dx, [&](const unsigned int i) {
              return (removed[i] && !removed_earlier[i]) || sunk(i);
            });
          r.width   = f.width;
          r.breadth = f.breadth;
          r.area    = f.area;
          r.at_side = f.at_side;
        }
    }



    template <int dim>
    void
    Stream<dim>::measure_surface(const sph::ParticleStorage<dim> &p,
                                 ImpactRecord                    &r)
    {
      constexpr int            z       = dim - 1;
      const std::vector<bool> &removed = removed_ever;
      // The surface that stays and its roughness over the area; the depth
      // of the failed glass that is still attached (largest, 95th
      // percentile).
      std::vector<bool>   keep(p.n_owned);
      std::vector<double> failed_depths;
      for (unsigned int i = 0; i < p.n_owned; ++i)
        {
          keep[i] = !removed[i];
          if (!removed[i] && material::failed(p.damage[i], p.tensile_damage[i]))
            failed_depths.push_back(std::max(0.0, -p.x[i][z]));
        }
      last_map = analysis::surface_heights(p, keep, this->dx, area_lo, area_hi);
      const analysis::Roughness rough = analysis::roughness(last_map);
      r.Sa                            = rough.Sa;
      r.Sq                            = rough.Sq;
      r.Sz                            = rough.Sz;
      if (!failed_depths.empty())
        {
          std::sort(failed_depths.begin(), failed_depths.end());
          r.damage_depth     = failed_depths.back();
          r.damage_depth_p95 = failed_depths[std::min<std::size_t>(
            failed_depths.size() - 1,
            std::ceil(0.95 * failed_depths.size()) - 1)];
        }
    }



    template <int dim>
    void
    Stream<dim>::add_series(TimeSeries                      &row,
                            const sph::ParticleStorage<dim> &p) const
    {
      Impact<dim>::add_series(row, p);
      row.add("impact", static_cast<long long>(current + 1));
    }



    template <int dim>
    void
    Stream<dim>::finish(const sph::ParticleStorage<dim> &p,
                        const material::Material        &material,
                        Summary                         &summary)
    {
      if (records.size() == current)
        record(p);
      // The whole crater (from the original surface) and the last impact's
      // contact and rebound.
      Impact<dim>::finish(p, material, summary);
      double removed = 0, detached = 0, cracked = 0, energy = 0, given = 0;
      double abrasive      = 0;
      unsigned int brittle = 0, stuck = 0;
      unsigned int n = 0;
      for (const ImpactRecord &r : records)
        if (r.completed)
          {
            ++n;
            removed += r.removed_volume;
            detached += r.detached_volume;
            cracked += r.cracked_volume;
            energy += r.kinetic_energy;
            abrasive += r.abrasive_mass;
            given += r.energy_to_glass;
            brittle += r.brittle;
            stuck += !r.left;
          }
      double glass_mass = 0;
      for (unsigned int i = 0; i < p.n_owned; ++i)
        glass_mass += p.m[i];
      summary.set("stream_impacts", n);
      if (n < records.size())
        summary.set("warning_stream_unfinished",
                    "the run ended (Run/End time or Run/Maximum steps) during "
                    "impact "
                      + std::to_string(records.size())
                      + ": it is in impacts.csv (completed 0) but not in the "
                        "stream's totals");
      summary.set("stream_impacts_planned",
                  static_cast<unsigned int>(draws.size()));
      summary.set("stream_seed", stream.seed);
      summary.set("stream_removed_volume_m3", removed);
      summary.set("stream_detached_volume_m3", detached);
      summary.set("stream_cracked_volume_m3", cracked);
      summary.set("stream_kinetic_energy_J", energy);
      summary.set("stream_energy_to_glass_J", given);
      summary.set("stream_abrasive_mass_kg", abrasive);
      summary.set("stream_brittle_impacts", brittle);
      summary.set("stream_stuck_impacts", stuck);
      summary.set("erosion_rate_mm3_per_J",
                  energy > 0 ? removed * 1e9 / energy : 0.0);
      summary.set("erosion_rate_mg_per_kg",
                  abrasive > 0 ? removed * rho0 * 1e6 / abrasive : 0.0);
      if (stream.particle_rate > 0 && n > 0)
        summary.set("removal_rate_mm3_per_min",
                    stream.particle_rate * removed / n * 1e9 * 60);
      summary.set("glass_particles", p.n_owned);
      // What an impact paid for: the glass that stepped in it (the active
      // zone's, Stream/Active zone size; all of it without one).
      double active = 0;
      for (const ImpactRecord &r : records)
        active += r.active_particles;
      summary.set("active_zone_size_contact_radii", stream.active_zone);
      summary.set("active_particles_mean",
                  records.empty() ? 0.0 : active / records.size());
      summary.set("glass_mass_kg", glass_mass);
      summary.set("glass_removed_mass_kg", removed * rho0);
      if (dim == 2)
        summary.set("stream_units_note",
                    "plane strain: volumes, masses and energies per metre of "
                    "length");

      const auto dir = summary.entries().find("output_directory");
      if (dir == summary.entries().end())
        return;
      write_files(std::get<std::string>(dir->second));
      summary.set("impacts_file", "impacts.csv");
      if (!records.empty())
        {
          const ImpactRecord &last = records.back();
          summary.set("surface_Sa_m", last.Sa);
          summary.set("surface_Sq_m", last.Sq);
          summary.set("surface_Sz_m", last.Sz);
          summary.set("roughness_area_m",
                      format_number(area_lo[0]) + " .. "
                        + format_number(area_hi[0])
                        + (dim == 3 ? " x " + format_number(area_lo[1]) + " .. "
                                        + format_number(area_hi[1]) :
                                      std::string()));
          summary.set("stream_damage_depth_m", last.damage_depth);
          summary.set("stream_damage_depth_p95_m", last.damage_depth_p95);
        }
    }



    template <int dim>
    void
    Stream<dim>::write_files(const std::string &out)
    {
      // impacts.csv: one row an impact.
      TimeSeries csv(out + "/impacts.csv");
      for (unsigned int k = 0; k < records.size(); ++k)
        {
          const ImpactRecord &r = records[k];
          csv.add("impact", static_cast<long long>(k + 1));
          csv.add("start_time_s", r.start_time);
          csv.add("end_time_s", r.end_time);
          csv.add("steps", static_cast<long long>(r.steps));
          csv.add("active_particles",
                  static_cast<long long>(r.active_particles));
          csv.add("x_m", r.draw.x);
          csv.add("y_m", r.draw.y);
          csv.add("speed_m_per_s", r.draw.speed);
          csv.add("angle_deg", r.draw.angle);
          csv.add("azimuth_deg", r.draw.azimuth);
          csv.add("diameter_m", r.draw.diameter);
          csv.add("brittle", static_cast<long long>(r.brittle));
          csv.add("left_the_glass", static_cast<long long>(r.left));
          csv.add("completed", static_cast<long long>(r.completed));
          csv.add("depth_m", r.depth);
          csv.add("crater_width_m", r.width);
          csv.add("crater_breadth_m", r.breadth);
          csv.add("crater_area_m2", r.area);
          csv.add("crater_at_block_side", static_cast<long long>(r.at_side));
          csv.add("crater_volume_m3", r.volume);
          csv.add("removed_volume_m3", r.removed_volume);
          csv.add("detached_volume_m3", r.detached_volume);
          csv.add("cracked_volume_m3", r.cracked_volume);
          csv.add("kinetic_energy_J", r.kinetic_energy);
          csv.add("abrasive_mass_kg", r.abrasive_mass);
          csv.add("energy_to_glass_J", r.energy_to_glass);
          csv.add("rebound_speed_m_per_s", r.rebound_speed);
          csv.add("max_contact_force_N", r.max_force);
          csv.add("Sa_m", r.Sa);
          csv.add("Sq_m", r.Sq);
          csv.add("Sz_m", r.Sz);
          csv.add("damage_depth_m", r.damage_depth);
          csv.add("damage_depth_p95_m", r.damage_depth_p95);
          csv.end_row();
        }
      csv.close();
      // The height maps: those due, and the last.
      if (maps.empty() || maps.back().first != records.size())
        maps.emplace_back(records.size(), last_map);
      std::vector<std::pair<unsigned int, std::string>> frames;
      for (const auto &[k, map] : maps)
        {
          std::ostringstream name;
          name << "heightmap_" << std::setw(5) << std::setfill('0') << k;
          analysis::write_height_map(map, out + "/" + name.str() + ".csv");
          analysis::write_height_map_hdf5(map, out + "/" + name.str() + ".h5");
          frames.emplace_back(k, name.str() + ".h5");
        }
      // ParaView: every map a surface, the impact number its time.
      if (!maps.empty() && maps.back().second.z.size() > 0)
        analysis::write_height_map_xdmf(frames,
                                        maps.back().second.nx,
                                        maps.back().second.ny,
                                        out + "/heightmaps.xdmf");
    }



    namespace
    {
      /** A record's numbers in a fixed order, for checkpoints. */
      template <typename Record>
      auto
      record_fields(Record &r)
      {
        using D = decltype(&r.depth);
        return std::array<D, 28>{{&r.draw.x,
                                  &r.draw.y,
                                  &r.draw.speed,
                                  &r.draw.angle,
                                  &r.draw.azimuth,
                                  &r.start_time,
                                  &r.end_time,
                                  &r.depth,
                                  &r.removed_volume,
                                  &r.detached_volume,
                                  &r.cracked_volume,
                                  &r.kinetic_energy,
                                  &r.energy_to_glass,
                                  &r.rebound_speed,
                                  &r.max_force,
                                  &r.Sa,
                                  &r.Sq,
                                  &r.Sz,
                                  &r.damage_depth,
                                  &r.damage_depth_p95,
                                  &r.width,
                                  &r.breadth,
                                  &r.area,
                                  &r.volume,
                                  &r.draw.diameter,
                                  &r.abrasive_mass,
                                  &r.steps,
                                  &r.active_particles}};
      }

      std::vector<std::uint8_t>
      to_bytes(const std::vector<bool> &v)
      {
        return std::vector<std::uint8_t>(v.begin(), v.end());
      }

      std::vector<bool>
      from_bytes(const Checkpoint &file, const std::string &name)
      {
        std::vector<std::uint8_t> b;
        file.get(name, b);
        return std::vector<bool>(b.begin(), b.end());
      }
    } // namespace



    template <int dim>
    void
    Stream<dim>::save(Checkpoint &file) const
    {
      Impact<dim>::save(file);
      const std::string at = "scene/stream/";
      file.put(at + "current", static_cast<long long>(current));
      for (const auto &[name, value] :
           std::vector<std::pair<const char *, double>>{
             {"impact_start", impact_start},
             {"separated_at", separated_at},
             {"next_settle_check", next_settle_check},
             {"kinetic0", kinetic0},
             {"impact_steps", impact_steps},
             {"zone_particles", zone_particles},
             {"spin_energy0", this->spin_energy0},
             {"removed_before", removed_before},
             {"detached_before", detached_before},
             {"cracked_before", cracked_before},
             {"left", double(left)},
             {"settled", double(settled)},
             {"stuck", double(stuck)}})
        file.put(at + name, value);
      std::vector<double> rows;
      for (const ImpactRecord &r : records)
        {
          ImpactRecord copy = r;
          for (double *f : record_fields(copy))
            rows.push_back(*f);
          rows.insert(rows.end(),
                      {double(r.brittle),
                       double(r.left),
                       double(r.completed),
                       double(r.at_side)});
        }
      file.put(at + "records", rows);
      file.put(at + "record_width",
               static_cast<long long>(
                 rows.size() / std::max<std::size_t>(1, records.size())));
      file.put(at + "surface_z", surface_z);
      file.put(at + "removed_ever", to_bytes(removed_ever));
      file.put(at + "detached_ever", to_bytes(detached_ever));
      file.put(at + "cracked_earlier", to_bytes(this->cracked_earlier));
      std::vector<double> maps_flat;
      for (const auto &[k, m] : maps)
        {
          maps_flat.insert(
            maps_flat.end(),
            {double(k), m.x0, m.y0, m.h, double(m.nx), double(m.ny)});
          maps_flat.insert(maps_flat.end(), m.z.begin(), m.z.end());
        }
      file.put(at + "maps", maps_flat);
    }



    template <int dim>
    void
    Stream<dim>::load(const Checkpoint &file)
    {
      Impact<dim>::load(file);
      const std::string at = "scene/stream/";
      current              = file.get_integer(at + "current");
      AssertThrow(current < draws.size(),
                  dealii::ExcMessage("the checkpoint's impact is beyond the "
                                     "stream's draws"));
      // The impact under way: its draw's figures (speed, angle, Hertz) and
      // its body (the step reads its state next).
      rebuild_body(take_draw(current));
      impact_start       = file.get_double(at + "impact_start");
      separated_at       = file.get_double(at + "separated_at");
      next_settle_check  = file.get_double(at + "next_settle_check");
      kinetic0           = file.get_double(at + "kinetic0");
      impact_steps       = file.has(at + "impact_steps") ?
                             file.get_double(at + "impact_steps") :
                             0;
      zone_particles     = file.has(at + "zone_particles") ?
                             file.get_double(at + "zone_particles") :
                             0;
      this->spin_energy0 = file.get_double(at + "spin_energy0");
      removed_before     = file.get_double(at + "removed_before");
      detached_before    = file.get_double(at + "detached_before");
      cracked_before     = file.get_double(at + "cracked_before");
      left               = file.get_double(at + "left") != 0;
      settled            = file.get_double(at + "settled") != 0;
      stuck              = file.get_double(at + "stuck") != 0;
      std::vector<double> rows;
      file.get(at + "records", rows);
      constexpr std::size_t width = 32;
      require(rows.empty()
                || (file.has(at + "record_width")
                    && file.get_integer(at + "record_width") == long(width)
                    && rows.size() % width == 0),
              "--restart",
              file.file(),
              "the checkpoint's impact records are of another version of "
              "crater: resume it with that version");
      records.clear();
      for (std::size_t k = 0; k + width <= rows.size(); k += width)
        {
          ImpactRecord r;
          std::size_t  j = k;
          for (double *f : record_fields(r))
            *f = rows[j++];
          r.brittle   = rows[j++] != 0;
          r.left      = rows[j++] != 0;
          r.completed = rows[j++] != 0;
          r.at_side   = rows[j++] != 0;
          records.push_back(r);
        }
      file.get(at + "surface_z", surface_z);
      removed_ever          = from_bytes(file, at + "removed_ever");
      detached_ever         = from_bytes(file, at + "detached_ever");
      this->cracked_earlier = from_bytes(file, at + "cracked_earlier");
      std::vector<double> flat;
      file.get(at + "maps", flat);
      maps.clear();
      for (std::size_t j = 0; j + 6 <= flat.size();)
        {
          analysis::HeightMap m;
          const unsigned int  k = flat[j];
          m.x0                  = flat[j + 1];
          m.y0                  = flat[j + 2];
          m.h                   = flat[j + 3];
          m.nx                  = flat[j + 4];
          m.ny                  = flat[j + 5];
          j += 6;
          AssertThrow(j + m.nx * m.ny <= flat.size(),
                      dealii::ExcMessage("a height map in the checkpoint "
                                         "is cut short"));
          m.z.assign(flat.begin() + j, flat.begin() + j + m.nx * m.ny);
          j += m.nx * m.ny;
          maps.emplace_back(k, m);
        }
      if (!records.empty() && !maps.empty())
        last_map = maps.back().second;
    }



    template <int dim>
    std::vector<std::pair<std::string, std::string>>
    Stream<dim>::headline(const Summary &s) const
    {
      const auto text  = [](const double x) { return format_number(x); };
      const bool plane = dim == 2;
      return {{"stream",
               text(s.number("stream_impacts")) + " of "
                 + text(s.number("stream_impacts_planned")) + " impacts, "
                 + text(s.number("stream_brittle_impacts")) + " brittle, "
                 + text(s.number("stream_stuck_impacts")) + " stuck"},
              {"removal",
               text(s.number("stream_removed_volume_m3"))
                 + (plane ? " m^2" : " m^3")
                 + " removed: " + text(s.number("erosion_rate_mm3_per_J"))
                 + " mm^3/J, " + text(s.number("erosion_rate_mg_per_kg"))
                 + " mg/kg of abrasive" + (plane ? " (per metre)" : "")}};
    }

    template class Stream<2>;
    template class Stream<3>;
  } // namespace scene
} // namespace crater
