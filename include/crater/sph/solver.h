#ifndef crater_sph_solver_h
#define crater_sph_solver_h

#include <crater/material/material.h>
#include <crater/sph/boundary.h>
#include <crater/sph/domain.h>
#include <crater/sph/geometry.h>
#include <crater/sph/kernel.h>
#include <crater/sph/neighbor_search.h>
#include <crater/sph/nonlocal.h>
#include <crater/sph/particles.h>

#include <deal.II/base/patterns.h>

#include <memory>
#include <utility>

namespace dealii
{
  class ParameterHandler;
}

namespace crater
{
  namespace material
  {
    class Material;
  }

  namespace sph
  {
    /** The entries of the SPH subsection. */
    struct SolverParameters
    {
      double spacing                 = 1e-7; //< initial spacing dx (m)
      double smoothing_length_factor = 1.3;  //< h = factor * dx
      double cfl_number              = 0.3;
      double av_alpha                = 1.0;
      double av_beta                 = 1.0;
      double av_eta                  = 0.1;
      bool   artificial_stress       = true;
      double artificial_stress_eps   = 0.3;
      double artificial_stress_n     = 4.0;
      double artificial_stress_eps_compression = 0.0;
      double xsph_eps                          = 0.0;
      bool   kernel_gradient_correction        = false;
      double skin_factor = 0.2; //< list radius 2h + skin*h
      /** Not an SPH entry: Run/Geometry, set by the driver before a scene
       * builds (a 2D run is plane strain or axisymmetric). */
      Geometry geometry = Geometry::three_d;

      /** The SPH subsection, declared and read from entries() alone. */
      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);

      /** Every entry once: name, member (its default), pattern, doc. */
      template <class Entry>
      void
      entries(Entry &&entry)
      {
        using namespace dealii::Patterns;
        entry("Particle spacing",
              spacing,
              Double(0),
              "Initial lattice spacing dx of the SPH particles (m).");
        entry("Smoothing length factor",
              smoothing_length_factor,
              Double(1.0, 3.0),
              "h = factor * dx; the cubic spline reaches 2h.");
        entry("CFL number",
              cfl_number,
              Double(0, 1),
              "Safety factor C in dt = C h / max(c_L + |v|), c_L the "
              "longitudinal wave speed.");
        entry("Artificial viscosity alpha",
              av_alpha,
              Double(0),
              "Monaghan viscosity, linear term (dimensionless).");
        entry("Artificial viscosity beta",
              av_beta,
              Double(0),
              "Monaghan viscosity, quadratic term (dimensionless).");
        entry("Artificial viscosity eta",
              av_eta,
              Double(0),
              "Regularisation eta in mu = h v.r / (r^2 + eta^2 h^2).");
        entry("Artificial stress",
              artificial_stress,
              Bool(),
              "Gray-Monaghan-Swift artificial stress against the tensile "
              "instability.");
        entry("Artificial stress epsilon",
              artificial_stress_eps,
              Double(0, 1),
              "Fraction eps of the tensile principal stress added as "
              "repulsion (dimensionless).");
        entry("Artificial stress epsilon in compression",
              artificial_stress_eps_compression,
              Double(0, 1),
              "Fraction of a compressive principal stress added as repulsion "
              "(dimensionless; Monaghan 2000 uses 0.01). Keeps strongly "
              "compressed particles from pairing, e.g. at an impact face; 0 = "
              "off.");
        entry("Artificial stress exponent",
              artificial_stress_n,
              Double(1, 10),
              "Exponent n of f = W(r)/W(dx) (dimensionless).");
        entry("XSPH epsilon",
              xsph_eps,
              Double(0, 1),
              "XSPH velocity smoothing of the position update; 0 = off. "
              "Applied with a lag of one step.");
        entry("Kernel gradient correction",
              kernel_gradient_correction,
              Bool(),
              "Bonet-Lok corrected gradient: first-order consistent velocity "
              "gradient and exact angular momentum.");
        entry("Neighbour list skin",
              skin_factor,
              Double(0, 2),
              "Verlet skin as a fraction of h; lists are rebuilt when a "
              "particle moved more than half of it.");
      }

      double
      smoothing_length() const
      {
        return smoothing_length_factor * spacing;
      }
      bool
      axisymmetric() const
      {
        return geometry == Geometry::axisymmetric;
      }
    };

    /** Conserved quantities of the owned particles. */
    template <int dim>
    struct Diagnostics
    {
      double          kinetic_energy   = 0; //< J (J/m in 2D)
      double          internal_energy  = 0;
      double          absorbed_energy  = 0; //< taken out by absorbing faces
      double          total_energy     = 0; //< kinetic + internal + absorbed
      Vec<dim>        momentum         = Vec<dim>::Zero();
      Eigen::Vector3d angular_momentum = Eigen::Vector3d::Zero(); //< about 0
      double          momentum_scale   = 0; //< sum m |v|, for relative errors
      double          angular_momentum_scale = 0; //< sum m |x| |v|
      /** Impulse and angular impulse (about 0) the glass took from outside
       * since the start: the fixed layers' supports and the dashpots. The
       * glass's momentum less these is what contact with an impactor
       * alone changes. */
      Vec<dim>        external_impulse         = Vec<dim>::Zero();
      Eigen::Vector3d external_angular_impulse = Eigen::Vector3d::Zero();
    };

    /**
     * Updated-Lagrangian SPH for solids (Gray, Monaghan & Swift 2001; paper
     * Eqs. 5-8), advanced by kick-drift-kick leapfrog:
     *   v += dt/2 a;  x += dt v;  rates at the new x with the half-step v ->
     *   rho, stress, energy;  a from the new stress;  v += dt/2 a.
     * Each pair loop gathers into particle i only, so results do not depend
     * on the number of threads.
     *
     * Axisymmetric runs (x = r, y = z; doc/theory.md): the pair sums use
     * each ring's mass per unit length of circumference m / (2 pi r), so
     * they are the plane sums of the meridian; the material sees the hoop
     * rate v_r / r and the continuity equation its trace; the forces are
     * the adjoint of that gradient (neighbour stress weighted r_j / r_i,
     * hoop stress -sigma_tt / (rho r)), which keeps energy and axial
     * momentum. The axis is a symmetry plane at x = 0; r is capped below
     * at h/4.
     */
    template <int dim>
    class Solver
    {
    public:
      /** @p domain: the ranks the glass is divided among (nullptr: one;
       * Domain::distribute() has been called). */
      Solver(const SolverParameters    &parameters,
             const material::Material  &material,
             ParticleStorage<dim>      &particles,
             const SymmetryPlanes<dim> &symmetry,
             Domain<dim>               *domain = nullptr);

      /** Each point's starting history (flaws), ghosts, neighbour lists,
       * initial pressure and acceleration. */
      void
      initialise();

      /** dt = CFL h / max(c_L + |v|) over the owned particles (s). */
      double
      stable_time_step() const;

      /**
       * One leapfrog step of length @p dt of the glass alone. A step shared
       * with other bodies (contact::CoupledStep) calls its three phases
       * itself and adds the contact accelerations between the last two.
       */
      void
      advance(double dt);

      /** Phase 1: v += dt/2 a, x += dt v; lists refreshed if needed. */
      void
      kick_and_drift(double dt);
      /**
       * Phase 2, at the new positions: velocity gradient, density, material
       * update, accelerations (and the absorbing faces' dashpots) into a.
       */
      void
      compute_forces(double dt);
      /**
       * Phase 3: v += dt/2 a with everything added to a since phase 2; the
       * signal speed for the next step; the clock moves by @p dt.
       */
      void
      kick(double dt);

      Diagnostics<dim>
      diagnostics() const;

      double
      time() const
      {
        return current_time;
      }
      const NeighborList<dim> &
      neighbors() const
      {
        return list;
      }
      const CubicSplineKernel<dim> &
      kernel() const
      {
        return W;
      }
      const SolverParameters &
      get_parameters() const
      {
        return prm;
      }
      /** The ranks: reductions and halo (one rank without MPI). */
      const Domain<dim> &
      ranks() const
      {
        return *domain;
      }

      /**
       * The state a resumed run needs: the owned particles of every rank in
       * the order of their stable numbers, their positions at the last list
       * build, the dashpots' last forces, time, the signal speed of the last
       * kick. Collective: every rank takes part; rank 0's @p file writes
       * (the others pass a Checkpoint::Mode::discard one).
       */
      void
      save(Checkpoint &file) const;
      /**
       * Back from @p file (written on any rank count), after initialise()
       * on the same problem: this rank's particles, and the ghosts and
       * lists rebuilt at the positions of the last build, which gives the
       * pairs that run had.
       */
      void
      load(const Checkpoint &file);

      /**
       * An active zone (a stream of impacts on a large patch, which pays
       * for the impact and not the patch): from now on only the owned
       * particles inside the box [@p lo, @p hi] (at their present
       * positions) step, and the rest keep their state untouched. The zone
       * is a block cut out of the glass: its neighbour lists hold zone
       * particles alone; the outermost layer at each cut face (one with
       * glass beyond it) gets the absorbing faces' dashpots and springs to
       * its place now (a viscous-spring boundary: stiffness alpha G / R per
       * unit area, R the distance from @p source, where the load acts,
       * alpha 4/3 normal and 2/3 shear in 3D, 1 and 1/2 in plane strain;
       * Liu et al. 2006), which stand for the elastic glass beyond; and
       * each zone particle near a cut keeps, as a constant force, what the
       * glass beyond put on it now, so that residual stress stays
       * supported. These forces' impulse and work count as external
       * (Diagnostics' external impulse and absorbed energy): the balances
       * stay closed. One rank, no symmetry planes, not axisymmetric.
       * Replaces a zone set before. The particles flagged in
       * @p carried_off (removed glass the jet's fluid carries away) leave
       * the run: they neither step nor are anyone's neighbour, and no face
       * is cut or supported for them; they keep their state (so their mass,
       * momentum and energy stay in the balances, unchanged). With an
       * unbounded box that is all a zone does.
       */
      void
      set_active_zone(const Vec<dim>          &lo,
                      const Vec<dim>          &hi,
                      const Vec<dim>          &source,
                      const std::vector<bool> *carried_off = nullptr);
      /** Every particle steps again. */
      void
      clear_active_zone();
      /** Particles that step: the zone's, or every owned one. */
      unsigned int
      n_active() const
      {
        return zone_mask.empty() ? P.n_owned : zone_list.size();
      }
      bool
      has_active_zone() const
      {
        return !zone_mask.empty();
      }
      /** The zone's box (set_active_zone's lo and hi). */
      std::pair<Vec<dim>, Vec<dim>>
      zone_box() const
      {
        return {zone_lo, zone_hi};
      }
      /** The zone's particles (ascending), or nullptr: every owned one. */
      const std::vector<unsigned int> *
      zone_particles() const
      {
        return zone_mask.empty() ? nullptr : &zone_list;
      }

      /** True when mirror ghosts stand for cut-away glass (its momentum
       * across a plane is then not the whole block's). */
      bool
      has_symmetry_planes() const
      {
        return !symmetry.empty();
      }

    private:
      /** Particle i's material state (length: the crack band width) and
       * back. */
      material::PointState
      load_state(unsigned int i) const;
      void
      store_state(unsigned int i, const material::PointState &s);

      /** Rebuild lists and ghosts if a particle moved more than skin/2. */
      void
      refresh_neighbors(double max_displacement);
      /** Ghosts and lists now (an active zone's lists with its particles
       * alone, or with every particle as neighbours). */
      void
      rebuild_lists(bool zone_neighbours_only = true);
      /** The accelerations at the present state of every particle that
       * steps, with the dashpots at the present velocities (a new zone or
       * none: a for the next half-kick). */
      void
      restart_accelerations();
      /** The particle @p k of the ones that step (a zone's, or k). */
      unsigned int
      active_index(const unsigned int k) const
      {
        return zone_mask.empty() ? k : zone_list[k];
      }
      /**
       * max(c_L + |v|) over the particles that step. A particle without
       * neighbours (debris flown off the glass, whose density the
       * continuity equation thinned as it left, so that its c_L grew: 377
       * kg/m^3 and 15.6 km/s for K9 debris) has no pair force whose
       * stability its wave speed would limit: its |v| alone counts.
       */
      double
      signal_speed() const;
      /** c_L of particle @p i at its density and damage. */
      double
      wave_speed(unsigned int i) const;
      /** Particle @p i has someone in its neighbour list. */
      bool
      has_neighbours(const unsigned int i) const
      {
        return list.begin(i) != list.end(i);
      }
      /** The step's signal speed over the ranks from the maxima with
       * neighbours and over all (used when every particle is alone). */
      double
      combined_signal_speed(double with_neighbours, double all) const;
      /**
       * Velocity gradient, density, material update, B and R (owned). A hot
       * kernel: one threaded pass over the pairs, kept in one piece.
       */
      void
      compute_rates_and_stress(double dt);
      /** Accelerations and dissipative heating (owned); a hot kernel. */
      void
      compute_accelerations(double dt);
      /** Its loop, for plane or 3D particles or for rings. */
      template <bool rings>
      void
      accelerations(double dt);

      SolverParameters          prm;
      const material::Material &material;
      ParticleStorage<dim>     &P;
      SymmetryPlanes<dim>       symmetry;
      Domain<dim>               one_rank;
      Domain<dim>              *domain;
      CubicSplineKernel<dim>    W;
      NeighborList<dim>         list;
      double                    current_time    = 0;
      double                    absorbed_energy = 0; //< J, since the start
      std::vector<Vec<dim>>     absorbing_da;        //< dashpot accelerations
      /** Work the dashpots take out in a half-kick of length @p half_dt. */
      double
      absorbed_work(double half_dt) const;
      /** This rank's share of Diagnostics::external_impulse and its
       * angular part (kg m/s, kg m^2/s). */
      Vec<dim>        external_impulse         = Vec<dim>::Zero();
      Eigen::Vector3d external_angular_impulse = Eigen::Vector3d::Zero();
      /** Add the impulse of the supports (a fixed particle feels the force
       * the glass puts on it, m a, and its support the opposite) and of the
       * dashpots in a half-kick of length @p half_dt, at the positions of
       * that kick (so the leapfrog's angular momentum balances exactly). */
      void
      add_external_impulse(double half_dt);
      /** Masses the pair sums use: P.m, or m / (2 pi r) (axisymmetric). */
      const double *
      pair_masses();
      /** The radius |x| of particle i's ring, at least h/4 (1/r stays
       * bounded on the axis; axisymmetric). */
      double
                          ring_radius(unsigned int i) const;
      std::vector<double> area_mass;      //< m / (2 pi r), owned and ghosts
      double              w_dp       = 1; //< W(dx), for f^n
      double              band_width = 0; //< 2h: crack band width (m)
      std::vector<double> rho_next;       //< densities of this step
      double              cached_signal_speed = -1; //< from kick()
      /** Nonlocal damage (material.damage_length() > 0): the average and
       * its values at this step, read by load_state(). */
      std::unique_ptr<NonlocalAverage<dim>> nonlocal;
      std::vector<double>                   nonlocal_driver;
      /** The active zone: one flag per owned particle (empty: none; 1
       * steps, 0 frozen, 2 carried off), the
       * indices of the zone's particles (ascending), its box, the dashpots
       * of its cut faces and their last accelerations, and the frozen
       * glass's constant support (particle, acceleration). */
      std::vector<std::uint8_t> zone_mask;
      std::vector<unsigned int> zone_list;
      Vec<dim>                  zone_lo, zone_hi;
      std::vector<typename ParticleStorage<dim>::AbsorbingNode> zone_absorbing;
      std::vector<Vec<dim>>                                     zone_da;
      /** Their springs: normal and shear rates K / m (1/s^2), anchors. */
      std::vector<std::array<double, 2>> zone_spring;
      std::vector<Vec<dim>>              zone_anchor;
      std::vector<unsigned int>          support_i;
      std::vector<Vec<dim>>              support_a;
      /** The dashpots' accelerations at the present velocities, into a (the
       * block's on particles that step, and the zone's cut faces), and the
       * frozen glass's support. */
      void
      add_boundary_accelerations();
      /** The zone's cut faces (those with frozen glass within the
       * kernel's reach beyond them, in the lists with every neighbour) get
       * dashpots and springs on their outermost layer. */
      void
      add_cut_faces(const Vec<dim> &lo,
                    const Vec<dim> &hi,
                    const Vec<dim> &source);
      /** The frozen glass's constant support of the zone, from the lists
       * with every neighbour; leaves the zone's own lists built. */
      void
      add_frozen_support();
      /** No zone: its flags, lists, nodes and support emptied. */
      void
      forget_zone();
      /** The zone's part of save() and load() (one rank). */
      void
      save_zone(Checkpoint &file) const;
      void
      load_zone(const Checkpoint &file);
    };
  } // namespace sph
} // namespace crater

#endif
