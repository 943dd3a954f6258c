#ifndef crater_scene_stream_h
#define crater_scene_stream_h

#include <crater/analysis/surface.h>
#include <crater/scene/impact.h>

#include <string>
#include <vector>

namespace crater
{
  namespace scene
  {
    /** The entries of the Stream subsection: how the impacts are drawn. */
    struct StreamParameters
    {
      unsigned int n_impacts = 10;
      unsigned int seed      = 1;
      std::string  target    = "uniform";
      std::string  points;                 //< "x, y; x, y; ..." (m)
      double       target_size        = 0; //< m
      std::string  speed_law          = "fixed";
      double       speed_spread       = 0; //< m/s
      std::string  angle_law          = "fixed";
      double       angle_spread       = 0; //< deg
      std::string  diameter_law       = "fixed";
      double       diameter_spread    = 0;   //< m
      double       diameter_deviation = 1.5; //< geometric, d84/d50
      bool         random_azimuth     = true;
      double       settle_energy      = 0.01;
      double       settle_limit       = 2;  //< Hertz contact times
      double       impact_limit       = 20; //< Hertz contact times
      unsigned int map_every          = 0;
      double       particle_rate      = 0; //< impacts per second
      double       active_zone        = 0; //< Hertz contact radii
      bool         carry_off          = false;

      /** Every entry once: name, member (its default), pattern, doc. */
      template <class Entry>
      void
      entries(Entry &&entry)
      {
        using namespace dealii::Patterns;
        entry("Number of impacts",
              n_impacts,
              Integer(1, 100000),
              "Impacts one after the other on the same glass, which keeps "
              "everything from one to the next (damage, plastic strain, "
              "displaced and removed glass, residual stress).");
        entry("Seed",
              seed,
              Integer(0),
              "Seed of the draws (positions, speeds, angles, azimuths): the "
              "same seed gives the same stream on any machine, thread or "
              "rank count.");
        entry("Target",
              target,
              Selection("uniform|gaussian|points"),
              "Where the impacts aim on the surface z = 0: uniform over the "
              "square of half width Target size about the block's centre, "
              "or a Gaussian footprint of standard deviation Target size "
              "(each coordinate; drawn again if it falls outside the block "
              "less two contact radii), or the Aim points in turn.");
        entry("Aim points",
              points,
              Anything(),
              "Target = points: the aim points \"x, y; x, y; ...\" (m; in 2D "
              "\"x; x; ...\"), used in turn (the list repeats if shorter "
              "than the stream).");
        entry("Target size",
              target_size,
              Double(0),
              "Half width of the uniform square, or the Gaussian's standard "
              "deviation (m); 0 aims every impact at the centre.");
        entry("Speed distribution",
              speed_law,
              Selection("fixed|uniform|normal"),
              "The impact speed: Impactor/Speed, or uniform in Impactor/Speed "
              "+- Speed spread, or normal about Impactor/Speed with standard "
              "deviation Speed spread (drawn again below a tenth of it).");
        entry("Speed spread",
              speed_spread,
              Double(0),
              "Half width or standard deviation of the speed (m/s).");
        entry("Angle distribution",
              angle_law,
              Selection("fixed|uniform|normal"),
              "The impact angle from the surface: Impactor/Angle, or uniform "
              "in Impactor/Angle +- Angle spread, or normal about it with "
              "standard deviation Angle spread; an angle beyond 90 deg is "
              "folded back (180 - angle, the other way), one below 5 deg "
              "drawn again.");
        entry("Angle spread",
              angle_spread,
              Double(0),
              "Half width or standard deviation of the angle (deg).");
        entry("Diameter distribution",
              diameter_law,
              Selection("fixed|uniform|normal|lognormal"),
              "The impactor's diameter: Impactor/Diameter, or uniform in "
              "Impactor/Diameter +- Diameter spread, or normal about it with "
              "standard deviation Diameter spread, or log-normal with median "
              "(d50) Impactor/Diameter and geometric standard deviation "
              "Diameter geometric deviation (a slurry's sieve curve); drawn "
              "again outside half to twice Impactor/Diameter. The block is "
              "sized for Impactor/Diameter; each impact's body is built anew "
              "for its diameter (the same Impactor entries otherwise).");
        entry("Diameter spread",
              diameter_spread,
              Double(0),
              "Half width or standard deviation of the diameter (m).");
        entry("Diameter geometric deviation",
              diameter_deviation,
              Double(1),
              "Log-normal diameters: sigma_g = d84 / d50 = d50 / d16 "
              "(dimensionless, at least 1; 1 is one size).");
        entry("Random azimuth",
              random_azimuth,
              Bool(),
              "An oblique impact travels in a direction drawn uniformly "
              "around the normal (in 2D: +x or -x); false: along +x.");
        entry("Settling energy fraction",
              settle_energy,
              Double(0),
              "The next impact starts once the impactor has left and the "
              "glass's kinetic energy is below this fraction of the last "
              "impact's kinetic energy ...");
        entry("Settling time limit",
              settle_limit,
              Double(0),
              "... or, at the latest, this many Hertz contact times after "
              "the impactor left (a block with reflecting faces rings for "
              "long: Impact/Boundary = absorbing lets the waves out).");
        entry("Impact time limit",
              impact_limit,
              Double(1),
              "An impact whose impactor has not left this many Hertz contact "
              "times after it started ends there (it is stuck in the glass: "
              "impacts.csv says so).");
        entry("Height map interval",
              map_every,
              Integer(0),
              "Write the surface's height map (heightmap_K.csv: x, y, z of "
              "each cell of the roughness area) after every this many "
              "impacts, and after the last; 0: after the last only.");
        entry("Particle rate",
              particle_rate,
              Double(0),
              "Abrasive particles per second striking the target (1/s; in "
              "plane strain per metre of length): the summary's removal "
              "rate per unit time is this times the mean removed volume of "
              "the stream's impacts (mm^3/min); 0: not given.");
        entry("Active zone size",
              active_zone,
              Double(0),
              "Pay for the impact, not the patch: only the glass in a box "
              "of this many Hertz contact radii about the impact's aim (its "
              "half width and depth, as Impact/Automatic size sizes one "
              "impact's block) steps; the rest keeps its state untouched "
              "until an impact comes near. The box's cut faces absorb "
              "(dashpots) and hold it elastically (springs for the glass "
              "beyond), and the frozen glass supports it with the force it "
              "exerted when the impact began (doc/stream.md); at least 2, and "
              "a run stops if the contact reaches the box's edge. 0: the "
              "whole block steps (dimensionless).");
        entry(
          "Carry off removed glass",
          carry_off,
          Bool(),
          "When an impact ends, the glass it removed (impacts.csv's "
          "removed volume: fragments and ejecta no longer attached to "
          "the block, and failed glass lifted above the surface) leaves "
          "the run, as the jet's fluid carries it off: it no longer steps, is nobody's neighbour, takes no "
          "part in the contact and is not in the next impactor's way. "
          "It stays in the frames where it was, frozen, and keeps its "
          "mass, momentum and energy in the balances. false: removed "
          "glass stays in the run as any other. One process.");
      }
    };

    /** One impact of a stream as drawn: aim point on z = 0 (m), speed
     * (m/s), angle from the surface and azimuth of its direction (deg),
     * the impactor's diameter (m). */
    struct ImpactDraw
    {
      double x = 0, y = 0, speed = 0, angle = 90, azimuth = 0, diameter = 0;
    };

    /**
     * The impacts of a stream from Stream/Seed alone: a 64-bit Mersenne
     * twister whose raw numbers become uniform and normal variates here
     * (Box-Muller), so that the draws are the same on every compiler,
     * thread and rank count. @p speed, @p angle and @p diameter are the
     * Impactor's, @p half_width the block's half width (the aim keeps one
     * @p radius inside it, grown with the largest diameter drawn). The
     * diameters come from an engine of their own, so that the other draws
     * of a seed do not depend on the diameter's law. In 2D y = 0 and the
     * azimuth is 0 or 180.
     */
    std::vector<ImpactDraw>
    draw_impacts(const StreamParameters &stream,
                 double                  speed,
                 double                  angle,
                 double                  diameter,
                 double                  half_width,
                 double                  radius,
                 int                     dim);

    /** What one impact of a stream did (one row of impacts.csv). */
    struct ImpactRecord
    {
      ImpactDraw draw;
      double     start_time = 0, end_time = 0; //< s
      double     steps = 0; //< time steps from its start to the next's
      double     active_particles = 0;   //< glass that stepped (the zone's)
      double     depth            = 0;   //< below the surface before it (m)
      double     removed_volume   = 0;   //< newly removed glass (m^3)
      double     detached_volume  = 0;   //< of which detached (m^3)
      double     cracked_volume   = 0;   //< newly cracked in tension (m^3)
      double     kinetic_energy   = 0;   //< the impactor's at the start (J)
      double     abrasive_mass    = 0;   //< the impactor's mass (kg)
      double     energy_to_glass  = 0;   //< what it lost (J)
      double     rebound_speed    = 0;   //< m/s
      double     max_force        = 0;   //< N
      double     Sa = 0, Sq = 0, Sz = 0; //< roughness after it (m)
      double     width = 0, breadth = 0; //< its own crater's extents (m)
      double     area = 0, volume = 0;   //< m^2, m^3 (2D: m, m^2)
      bool       at_side      = false;   //< its crater reaches the block's side
      double     damage_depth = 0;       //< deepest failed glass (m)
      double     damage_depth_p95 = 0;   //< its 95th percentile (m)
      bool       brittle          = false;
      bool       left             = true; //< the impactor left the glass
      bool       completed        = true; //< ended before the run did
    };

    /**
     * A stream of impacts on one glass block (Run/Scene = stream): the
     * impact scene's block, impactor and crater analysis, the impactor
     * placed again for each impact of draw_impacts() once the last one has
     * left and the glass has settled. The first impact of a stream aimed
     * at the centre with Impactor/Speed and Impactor/Angle is the impact
     * scene's run to the last bit. Runs without symmetry planes, on one
     * process or divided among MPI ranks (without an active zone: every
     * rank decides from the whole glass); per-impact rows go to
     * impacts.csv, the stream's removal
     * (erosion rate) to summary.json (doc/stream.md).
     */
    template <int dim>
    class Stream : public Impact<dim>
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);
      explicit Stream(dealii::ParameterHandler &prm);

      void
      adjust_parameters(sph::SolverParameters    &sph,
                        const material::Material &material) override;
      void
      build(const sph::SolverParameters &sph,
            const material::Material    &material,
            sph::ParticleStorage<dim>   &particles,
            std::vector<sph::Plane>     &symmetry_planes) override;
      bool
      axisymmetric_ready() const override
      {
        return false;
      }
      double
      default_end_time(const material::Material &material) const override;
      void
      observe_contact(double                             time,
                      double                             dt,
                      const contact::ContactResult<dim> &contact,
                      const fem::ImpactorState<dim>     &state) override;
      void
      observe(double time, const sph::ParticleStorage<dim> &p) override;
      bool
      observes(double time) const override;
      bool
      finished() const override;
      /** Impacts done and the one under way against the stream. */
      std::pair<double, std::string>
      progress(double time) const override;
      bool
      wants_next_impactor() const override;
      void
      next_impactor(const sph::ParticleStorage<dim> &p) override;
      /** The box about the aim of the impact under way (Stream/Active
       * zone size), its faces on the lattice's mid-planes. */
      bool
      active_zone(sph::Vec<dim> &lo,
                  sph::Vec<dim> &hi,
                  sph::Vec<dim> &source) const override;
      /** The glass removed so far (Stream/Carry off removed glass). */
      const std::vector<bool> *
      carried_off() const override
      {
        return stream.carry_off ? &removed_ever : nullptr;
      }
      /** Particle @p i has left the run (carried off). */
      bool
      carried(const unsigned int i) const
      {
        return stream.carry_off && i < removed_ever.size() && removed_ever[i];
      }
      /** Divided among MPI ranks without an active zone (the zone's
       * support and cut faces are one rank's). */
      bool
      divisible() const override
      {
        return true;
      }
      bool
      decides_from_glass() const override
      {
        return true;
      }
      bool
      can_checkpoint() const override
      {
        return true;
      }
      /** The impact scene's figures and the stream's: the impact under way,
       * the records, the surface before it, the removed and cracked glass
       * (per particle, in the one rank's order), the height maps due. */
      void
      save(Checkpoint &file) const override;
      void
      load(const Checkpoint &file) override;
      void
      add_series(TimeSeries                      &row,
                 const sph::ParticleStorage<dim> &p) const override;
      void
      finish(const sph::ParticleStorage<dim> &p,
             const material::Material        &material,
             Summary                         &summary) override;
      std::vector<std::pair<std::string, std::string>>
      headline(const Summary &summary) const override;

      /** The draws and the impacts recorded so far. */
      const std::vector<ImpactDraw> &
      impacts_drawn() const
      {
        return draws;
      }

    private:
      /** Draw @p k's speed, angle, initial velocity and Hertz estimate
       * into the impact's figures; returns the velocity. */
      sph::Vec<dim>
      take_draw(unsigned int k);
      /** A new body if the draw taken is of another diameter than the
       * body's, moving at @p velocity. */
      void
      rebuild_body(const sph::Vec<dim> &velocity);
      /** Put the impactor above draw @p k's aim, clear of the glass @p p
       * there, and start the figures of a new impact. */
      void
      place(unsigned int k, const sph::ParticleStorage<dim> &p);
      /** The figures of a new impact, its impactor placed: the impact
       * scene's running figures reset, the glass cracked before it and the
       * zone's count taken on @p p. */
      void
      start_impact(const sph::ParticleStorage<dim> &p);
      /** The record of the impact under way, measured on @p p. */
      void
      record(const sph::ParticleStorage<dim> &p);
      /** The glass removed (and detached, cracked) since the last record,
       * into @p r; the removed flags as they were before it. */
      std::vector<bool>
      count_removal(const sph::ParticleStorage<dim> &p, ImpactRecord &r);
      /** Horizontal distance of particle @p i's lattice site from @p d's
       * aim. */
      static double
      aim_distance(const sph::ParticleStorage<dim> &p,
                   const ImpactDraw                &d,
                   unsigned int                     i);
      /** The surface's mean drop since the impact began around @p d's
       * aim, the level its own crater is measured from. */
      double
      surface_level(const sph::ParticleStorage<dim> &p,
                    const ImpactDraw                &d) const;
      /** The impact's own crater, from the surface before it: depth, its
       * footprint's extents and its volume. */
      void
      measure_own_crater(const sph::ParticleStorage<dim> &p,
                         const std::vector<bool>         &removed_earlier,
                         ImpactRecord                    &r) const;
      /** The height map, its roughness and the attached failed glass's
       * depth (largest, 95th percentile). */
      void
      measure_surface(const sph::ParticleStorage<dim> &p, ImpactRecord &r);
      /** impacts.csv and the height maps due into @p directory. */
      void
      write_files(const std::string &directory);
      /** The particles in the active zone of the impact under way (all
       * without one), counted when it starts. */
      void
      count_zone(const sph::ParticleStorage<dim> &p);
      /** The top layer's heights now (the next impact's reference). */
      void
      keep_surface(const sph::ParticleStorage<dim> &p);

      StreamParameters          stream;
      std::vector<ImpactDraw>   draws;
      std::vector<ImpactRecord> records;
      unsigned int              current      = 0;
      double                    impact_start = 0, separated_at = -1;
      double                    impact_steps      = 0; //< steps of it so far
      double                    zone_particles    = 0; //< that step in it
      double                    next_settle_check = 0;
      bool                      left = false, settled = false, stuck = false;
      double                    rho0 = 0, youngs = 0, poisson = 0;
      double                    kinetic0      = 0; //< this impact's (J)
      double                    half_width    = 0;
      double                    body_diameter = 0; //< the body's now (m)
      double size_ratio = 1; //< largest drawn diameter / Impactor/Diameter
      /** The lattice's first mid-plane along each axis (m): its sites lie
       * at lattice_lo + (k + 1/2) dx. */
      double lattice_lo[3] = {0, 0, 0};
      /** The roughness area: the aims' bounding box grown by two Hertz
       * contact radii, within the block less a spacing (x, then y). */
      double area_lo[2] = {0, 0}, area_hi[2] = {0, 0};
      double typical_duration = 0;   //< of an impact, for the progress (s)
      std::vector<double> surface_z; //< top layer, before it
      analysis::HeightMap last_map;  //< after the last impact recorded
      /** Height maps due (impact number, map), written at the end. */
      std::vector<std::pair<unsigned int, analysis::HeightMap>> maps;
      /** Glass once removed (detached) stays so (the jet's fluid carries
       * it off): rubble that falls back onto the block does not return. */
      std::vector<bool> removed_ever, detached_ever;
      double removed_before = 0, detached_before = 0, cracked_before = 0;
    };
  } // namespace scene
} // namespace crater

#endif
