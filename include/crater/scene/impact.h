#ifndef crater_scene_impact_h
#define crater_scene_impact_h

#include <crater/analysis/hertz.h>
#include <crater/fem/impactor.h>
#include <crater/scene/block.h>

#include <memory>

namespace crater
{
  namespace scene
  {
    /** The entries of the Impact subsection (the glass block and the run). */
    struct ImpactParameters
    {
      double       width = 0, depth = 0;          //< m; 0: automatic
      double       auto_size = 8, per_radius = 0; //< in Hertz contact radii
      double       initial_gap = 0;               //< m; 0: 2% of the spacing
      double       min_crack   = 1e-6;            //< m, brittle from this on
      double       min_crater  = 0.05; //< spacings: shallower is no crater
      bool         symmetric = true, stop = true;
      unsigned int bottom_layers = 3;
      std::string  boundary      = "fixed bottom";

      /** Every entry once: name, member (its default), pattern, doc. */
      template <class Entry>
      void
      entries(Entry &&entry)
      {
        using namespace dealii::Patterns;
        entry("Block width",
              width,
              Double(0),
              "Lateral extent of the glass from the impact point (m): the "
              "modelled block spans [0, W] across a symmetry plane and [-W, W] "
              "otherwise; 0 takes Automatic size x the Hertz contact radius.");
        entry("Block depth",
              depth,
              Double(0),
              "Depth of the glass below its surface z = 0 (m); fixed layers "
              "hold its bottom. 0: automatic.");
        entry("Automatic size",
              auto_size,
              Double(1),
              "Block width and depth in Hertz contact radii when they are 0.");
        entry("Particles per contact radius",
              per_radius,
              Double(0),
              "If positive, the SPH spacing becomes the Hertz contact radius "
              "divided by this (it replaces SPH/Particle spacing), so a file "
              "works for any Impactor/Diameter and Impactor/Speed.");
        entry("Initial gap",
              initial_gap,
              Double(0),
              "Distance from the sphere's lowest point to the glass surface at "
              "t = 0 (m); 0 takes 2% of the spacing.");
        entry("Symmetry",
              symmetric,
              Bool(),
              "Cut block and impactor by the symmetry planes of the impact "
              "(quarter for normal, half for oblique impacts in 3D; half for "
              "normal impacts in 2D).");
        entry("Fixed layers",
              bottom_layers,
              Integer(1, 10),
              "Fixed particle layers under the block's bottom.");
        entry("Boundary",
              boundary,
              Selection("fixed bottom|absorbing"),
              "fixed bottom: Fixed layers hold the block's bottom, its sides "
              "are free (waves reflect); absorbing: dashpots on the bottom and "
              "on the sides that are not symmetry planes let the waves leave, "
              "as into a half-space (Block/Absorbing faces).");
        entry("Minimum crack length",
              min_crack,
              Double(0),
              "The removal mode is brittle when a tensile crack (a band of "
              "particles cracked in tension, D_t >= 0.99, at least three "
              "spacings long), or a connected region cracked in tension that "
              "is no band (broken through more than two particles), reaches "
              "this length (m); compressive damage alone is plastic. 1 um is "
              "about the critical flaw size of the Lawn-Evans threshold for "
              "K9 (doc/fracture.md).");
        entry("Minimum crater depth",
              min_crater,
              Double(0),
              "A top-layer drop shallower than this many SPH spacings, with "
              "no material removed, is no crater: crater_found is false and "
              "every crater width 0 (the depth is still reported). The far "
              "field rings by a small fraction of a spacing, so 5% of a dent "
              "of a few nanometres would read as wide as the block.");
        entry("Stop after separation",
              stop,
              Bool(),
              "End the run once the impactor has left the glass and moves away "
              "(after a tenth of the contact time more).");
      }
    };

    /**
     * One impactor (Impactor subsection) striking a glass block (the Block
     * lattice, sized here) at Impactor/Angle. The glass surface is the plane
     * z = 0 (y = 0 in 2D) with the block below it and fixed layers under
     * its bottom; symmetry planes through the impact point cut block and
     * impactor alike: quarter symmetry (x = 0, y = 0) for a normal impact,
     * half symmetry (y = 0) for an oblique one, half (x = 0) in 2D for a
     * normal impact. Records the approach, contact force and rebound and
     * compares them with Hertz when the glass is elastic.
     */
    template <int dim>
    class Impact : public Scene<dim>
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);
      explicit Impact(dealii::ParameterHandler &prm);
      ~Impact() override;

      void
      adjust_parameters(sph::SolverParameters    &sph,
                        const material::Material &material) override;
      void
      build(const sph::SolverParameters &sph,
            const material::Material    &material,
            sph::ParticleStorage<dim>   &particles,
            std::vector<sph::Plane>     &symmetry_planes) override;
      /** The impactor of the Impactor entries (imp: a stream's draw may
       * change its diameter) just above the block's centre, moving at
       * @p velocity, cut by the symmetry planes (axes). */
      std::unique_ptr<fem::Impactor<dim>>
      make_body(const sph::Vec<dim> &velocity) const;
      /** Impactor/Angular velocity, checked against the geometry and the
       * symmetry planes, given to the impactor (build). */
      void
      start_spin();
      double
      default_end_time(const material::Material &material) const override;
      /** A normal impact on the half model: the meridian of a sphere. */
      bool
      axisymmetric_ready() const override
      {
        return imp.angle >= 90 - 1e-9 && config.symmetric;
      }
      std::string
      axisymmetric_obstacle() const override;
      fem::Impactor<dim> *
      impactor() override
      {
        return body.get();
      }
      void
      observe_contact(double                             time,
                      double                             dt,
                      const contact::ContactResult<dim> &contact,
                      const fem::ImpactorState<dim>     &state) override;
      /** Looks for cracks every 1/20 of Hertz's contact time. */
      void
      observe(double time, const sph::ParticleStorage<dim> &p) override;
      bool
      finished() const override;
      void
      add_series(TimeSeries                      &row,
                 const sph::ParticleStorage<dim> &p) const override;
      void
      finish(const sph::ParticleStorage<dim> &p,
             const material::Material        &material,
             Summary                         &summary) override;
      /** Crater against the paper, removal mode, contact, energy. */
      std::vector<std::pair<std::string, std::string>>
      headline(const Summary &summary) const override;
      bool
      divisible() const override
      {
        return true;
      }
      /** Cracks are looked for every 0.05 Hertz contact times. */
      bool
      observes(double time) const override
      {
        return time >= next_crack_check;
      }
      bool
      series_use_particles() const override
      {
        return false;
      }
      bool
      can_checkpoint() const override
      {
        return true;
      }
      void
      save(Checkpoint &file) const override;
      void
      load(const Checkpoint &file) override;

    protected:
      /**
       * The crater and the rebound, at the end of the run (doc/erosion.md
       * has the definitions): crater depth and width from the top particle
       * layer, damaged, removed volume and damage depth, the impactor's
       * energy loss and rebound angle and spin.
       */
      void
      analyse_crater(const sph::ParticleStorage<dim> &p,
                     const material::Material        &material,
                     Summary                         &summary) const;

      /** Cracks now (find_cracks on the owned particles); records the
       * first time each kind appears and the longest seen. */
      void
      look_for_cracks(double time, const sph::ParticleStorage<dim> &p);

      /** Pointers to the doubles observe() and look_for_cracks() keep, in
       * the order of a checkpoint's "scene/figures" (@p Self: the scene,
       * const or not). */
      template <typename Self>
      static auto
      running_figures(Self &s);

      fem::ImpactorParameters imp;
      ImpactParameters        config; //< the Impact subsection
      double                  dx = 0, fraction = 1, gap0 = 0;
      /** The spin energy the impactor starts with (Impactor/Angular
       * velocity), in the impact energy (J). */
      double spin_energy0 = 0;
      bool   axisymmetric = false; //< Run/Geometry = axisymmetric
      analysis::HertzEstimate hertz;
      /** Impactor/Diameter and its Hertz contact radius at build: the
       * mesh's refinement for any diameter (make_body). */
      double body_diameter0 = 0, body_contact_radius = 0;
      std::unique_ptr<fem::Impactor<dim>> body;
      sph::Vec<dim>                       normal_dir, v0;

      // What observe_contact() found.
      double          approach = 0, max_approach = 0, normal_force = 0;
      double          max_force = 0, first_contact = -1, last_contact = -1;
      double          radius_at_peak = 0; //< contact radius (centres) at it
      double          impulse = 0, previous_force = 0, separated_since = -1;
      double          time_now = 0;
      sph::Vec<dim>   velocity_now, centre0;
      bool            centre0_known = false; //< centre0 set (first call)
      Eigen::Vector3d omega_now     = Eigen::Vector3d::Zero();

      // What look_for_cracks() found (times -1: not yet); axes: the
      // symmetry planes' normals.
      std::vector<int> axes;
      double           next_crack_check = 0;
      double           lateral_time = -1, radial_time = -1;
      double           lateral_length = 0, radial_length = 0;
      double           lateral_depth = 0, radial_depth = 0;
      double           zone_length = 0, zone_depth = 0; //< cracked region
      /** Glass cracked before this impact (a stream's earlier ones), which
       * look_for_cracks() leaves out; empty: none. */
      std::vector<bool> cracked_earlier;
    };
  } // namespace scene
} // namespace crater

#endif
