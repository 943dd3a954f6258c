#ifndef crater_contact_coupled_step_h
#define crater_contact_coupled_step_h

#include <crater/contact/penalty_contact.h>
#include <crater/sph/solver.h>

#include <memory>
#include <string>

namespace crater
{
  class Summary;
  class TimeSeries;

  namespace contact
  {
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
      bool                                 clamped         = false;
      double                               friction_work   = 0; //< J
      double                               max_penetration = 0; //< m
      double                               energy0         = 0;
      double      impactor_momentum0 = 0, impactor_angular_scale0 = 0;
      std::string report;
    };
  } // namespace contact
} // namespace crater

#endif
