#ifndef crater_contact_coupled_step_h
#define crater_contact_coupled_step_h

#include <crater/contact/penalty_contact.h>
#include <crater/sph/solver.h>

#include <functional>
#include <memory>
#include <string>

namespace crater
{
  class Checkpoint;
  class Summary;
  class TimeSeries;

  namespace contact
  {
    /**
     * The Guards subsection: the limits of the checks made after every step
     * (CoupledStep::check). A run that crosses one stops with the reason,
     * its last frame and summary.json with "status": "failed".
     */
    struct GuardParameters
    {
      double energy_growth = 0.5;  //< of the initial system energy
      double penetration   = 2;    //< contact thicknesses
      double escape        = 1;    //< largest edge of the initial box
      double step_fraction = 1e-6; //< of the initial time step

      /** Every entry once: name, member (its default), pattern, doc. */
      template <class Entry>
      void
      entries(Entry &&entry)
      {
        using namespace dealii::Patterns;
        entry("Energy growth limit",
              energy_growth,
              Double(0),
              "Stop when the total energy (glass, impactor, penalty springs, "
              "friction work, what absorbing faces took out) exceeds its "
              "initial value by this fraction of it (dimensionless; 0 turns "
              "the check off). Checked on every time series row; scenes that "
              "drive particles (tension bar grips) do work on the glass and "
              "are not checked.");
        entry("Penetration limit",
              penetration,
              Double(0),
              "Stop when a particle is deeper inside the impactor than this "
              "many contact thicknesses (Contact/Contact thickness factor x "
              "SPH spacing; 0 turns the check off): the contact has lost it.");
        entry("Escape distance",
              escape,
              Double(0),
              "Stop when a particle is farther outside the box of the initial "
              "particle positions than this many times the box's largest edge, "
              "plus the distance the fastest initial motion (glass or "
              "impactor) covers by then (0 turns the check off).");
        entry("Minimum time step fraction",
              step_fraction,
              Double(0, 1),
              "Stop when the time step falls below this fraction of the "
              "initial step (a collapsing step: a particle squeezed or "
              "heated without bound; 0 turns the check off).");
      }
    };



    /**
     * The one explicit step that advances every body together: the SPH
     * glass and, in a contact scene, the impactor (deformable or rigid)
     * with the penalty contact between them. Kick-drift-kick leapfrog:
     *   1. dt = min(SPH CFL, impactor, contact) (time_step());
     *   2. half-kick and drift of every body;
     *   3. forces of every body at the new positions: SPH rates and stress,
     *      then contact (particles and impactor surface), then the
     *      impactor's internal force;
     *   4. second half-kick of every body; friction work.
     * It also owns what belongs to the coupling: the time step candidates,
     * the penalty clamp (Contact/Stiffness above the step limit), the
     * system energy (glass + impactor + springs + friction) and the contact
     * warnings (penetration, energy gain).
     */
    template <int dim>
    class CoupledStep
    {
    public:
      /**
       * @p impactor: nullptr for the glass alone. With an impactor, set up
       * the penalty contact from the glass's reference modulus, choose the
       * time step candidates (clamping the penalty if asked), and evaluate
       * the contact at t = 0 so the first step starts from its forces.
       * @p impactor_safety: Impactor/Time step safety.
       */
      CoupledStep(sph::Solver<dim>          &glass,
                  sph::ParticleStorage<dim> &particles,
                  const material::Material  &material,
                  fem::Impactor<dim>        *impactor,
                  const ContactParameters   &contact_parameters,
                  double                     impactor_safety);
      ~CoupledStep();

      /** The smallest candidate: SPH CFL, impactor, contact (s). */
      double
      stable_time_step() const;

      /**
       * The step to take now: the smallest candidate, and no farther than
       * @p end_time. Throws if it is not positive and finite.
       */
      double
      time_step(double end_time) const;

      /** Advance every body by @p dt (the four phases above). */
      void
      advance(double dt);

      double
      time() const
      {
        return glass.time();
      }
      bool
      has_impactor() const
      {
        return body != nullptr;
      }
      /** What the last contact evaluation found. */
      const ContactResult<dim> &
      contact_result() const
      {
        return contact_now;
      }

      /**
       * Total energy of everything: glass (with what absorbing faces took
       * out), impactor, penalty springs and friction work (J). Pass the
       * impactor's state if it is at hand (its strain energy is a pass over
       * all cells).
       */
      double
      system_energy(const sph::Diagnostics<dim>   &glass_diagnostics,
                    const fem::ImpactorState<dim> *impactor_state
                    = nullptr) const;

      /**
       * A stream's next impact: @p place puts an impactor where the next
       * one starts (fem::Impactor::place) and returns it: the same body, or
       * a new one (another diameter), whose step candidates and penalty
       * clamp are then chosen afresh. The energy and momentum references
       * take the difference, so that the guards and balances count what
       * glass and impactors did since, not the change of impactor; the old
       * contact's accelerations of the glass are taken back first. Returns
       * "" or why the run cannot go on (the new impactor starts inside the
       * contact layer, or would cross it in one step).
       */
      std::string
      replace_impactor(const std::function<fem::Impactor<dim> *()> &place);

      /**
       * A resumed stream's impactor, built anew by the scene for the impact
       * under way, before load() fills in its state.
       */
      void
      rebind_impactor(fem::Impactor<dim> *impactor);

      /** Impactor momentum |p| and |p| R at the start (0 without one). */
      double
      initial_impactor_momentum() const
      {
        return impactor_momentum0;
      }
      double
      initial_impactor_angular_scale() const
      {
        return impactor_angular_scale0;
      }

      /**
       * The runtime guards after a step: every particle's position,
       * velocity, stress, density and energy finite and within the escape
       * distance, the impactor's state finite, the deepest penetration and
       * the time step against @p limits. Returns "" if all hold, otherwise
       * what failed, where (particle id and position) and when. One O(N)
       * pass.
       */
      std::string
      check(const GuardParameters &limits) const;

      /**
       * The energy guard on the system energy of the last time series row
       * (add_series computes it anyway): "" or why the run must stop.
       */
      std::string
      check_energy(const GuardParameters &limits) const;

      /**
       * Everything the next steps read: the glass (Solver::save), the
       * impactor and the contact's history, the last contact result, the
       * energy references and the running figures.
       */
      void
      save(Checkpoint &file) const;
      /** Back, into a step built from the same problem. */
      void
      load(const Checkpoint &file);

      /** The candidates and the clamp, for the start-up lines. */
      std::string
      describe() const;

      /** Impactor and contact columns of the time series (none without). */
      void
      add_series(TimeSeries                  &row,
                 const sph::Diagnostics<dim> &glass_diagnostics) const;

      /**
       * The coupling's figures into @p summary (energy balance from the
       * glass's final @p glass_final, candidates, penalty, largest
       * penetration) and its warnings: penetration above Contact/Penetration
       * warning fraction x the SPH spacing, energy gain above Contact/Energy
       * gain warning.
       */
      void
      summarise(Summary                     &summary,
                const sph::Diagnostics<dim> &glass_final) const;

    private:
      /** The impactor's and the contact's step candidates for the body now,
       * clamping the penalty if asked (Contact/Stiffness above the step
       * limit); returns the start-up lines. */
      std::string
      choose_time_steps();

      /** Contact at the current positions, then the impactor's forces. */
      void
      contact_forces(double dt);

      sph::Solver<dim>                    &glass;
      sph::ParticleStorage<dim>           &particles;
      fem::Impactor<dim>                  *body;
      ContactParameters                    prm;
      std::unique_ptr<PenaltyContact<dim>> contact;
      ContactResult<dim>                   contact_now;
      double                               dt_impactor, dt_contact;
      double dt_safety       = 1; //< Impactor/Time step safety
      double m_particle      = 0; //< lightest free particle (kg; rings: kg/m)
      double k_unclamped     = 0; //< the penalty before any clamp (N/m)
      double dt_sph_start    = 0; //< the glass's step at the start (s)
      bool   clamped         = false;
      double friction_work   = 0; //< J
      double max_penetration = 0; //< m
      double energy0         = 0;
      /** Momentum and angular momentum (about 0) of glass and impactor,
       * less the glass's external impulses, at the start. */
      /** The time integral of ContactResult::lever_torque over the
       * half-kicks (kg m^2/s). */
      Eigen::Vector3d contact_lever_impulse    = Eigen::Vector3d::Zero();
      sph::Vec<dim>   system_momentum0         = sph::Vec<dim>::Zero();
      Eigen::Vector3d system_angular_momentum0 = Eigen::Vector3d::Zero();
      /** Those of the system now, from the glass's @p d and the impactor's
       * @p st (the rigid or FE body: centre x momentum + its own spin). */
      std::pair<sph::Vec<dim>, Eigen::Vector3d>
                     system_momenta(const sph::Diagnostics<dim>   &d,
                                    const fem::ImpactorState<dim> &st) const;
      double         impactor_momentum0 = 0, impactor_angular_scale0 = 0;
      double         dt_initial = 0;
      double         speed0     = 0;     //< fastest initial speed (m/s)
      mutable double row_energy = 0;     //< system energy of the last row (J)
      bool           driven     = false; //< fixed particles that move
      sph::Vec<dim>  box_lo, box_hi;     //< of the initial positions
      std::string    report;
    };
  } // namespace contact
} // namespace crater

#endif
