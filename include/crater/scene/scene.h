#ifndef crater_scene_scene_h
#define crater_scene_scene_h

#include <crater/base/summary.h>
#include <crater/sph/boundary.h>
#include <crater/sph/particles.h>
#include <crater/sph/solver.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace crater
{
  class Checkpoint;
  class TimeSeries;
  namespace material
  {
    class Material;
  }
  namespace fem
  {
    template <int dim>
    class Impactor;
    template <int dim>
    struct ImpactorState;
  } // namespace fem
  namespace contact
  {
    template <int dim>
    struct ContactResult;
  }

  namespace scene
  {
    /**
     * A scene sets up the particles of one problem and measures what the
     * problem is about (a period, a wave speed, whether rings stay intact).
     * The driver owns the time loop, output and the generic figures.
     */
    template <int dim>
    class Scene
    {
    public:
      virtual ~Scene() = default;

      /**
       * Change SPH parameters the scene derives (a spacing from the contact
       * size, say) before anything is built. Default: none.
       */
      virtual void
      adjust_parameters(sph::SolverParameters & /*sph*/,
                        const material::Material & /*material*/)
      {}

      /**
       * Create the owned particles and the symmetry planes. Geometry that
       * makes no sense (spacing larger than the body, a symmetry plane off
       * the block) throws InputError naming the entry.
       */
      virtual void
      build(const sph::SolverParameters &sph,
            const material::Material    &material,
            sph::ParticleStorage<dim>   &particles,
            std::vector<sph::Plane>     &symmetry_planes)
        = 0;

      /**
       * True if the scene's 2D form can stand for an axisymmetric body
       * (Run/Geometry = axisymmetric): it lays out area masses rho dA at
       * x = r > 0 with the axis as a symmetry plane, and measures nothing
       * that assumes a slab. Default: no.
       */
      virtual bool
      axisymmetric_ready() const
      {
        return false;
      }

      /** Why a scene that has an axisymmetric form cannot take it with
       * these entries (naming them), for the refusal; "" if it can. */
      virtual std::string
      axisymmetric_obstacle() const
      {
        return "";
      }

      /** End time to use when Run/End time is 0 (s). */
      virtual double
      default_end_time(const material::Material &material) const = 0;

      /** Called after every step (and once at t = 0) if observes(). */
      virtual void
      observe(double /*time*/, const sph::ParticleStorage<dim> & /*p*/)
      {}
      /**
       * True if observe() reads the particles at @p time: on several ranks
       * the driver gathers them for it only then. Default: always.
       */
      virtual bool
      observes(double /*time*/) const
      {
        return true;
      }
      /**
       * True if the scene runs with its glass divided among MPI ranks: what
       * it reads of the particles it reads in observe(), add_series() and
       * finish(), which get them whole on rank 0 (sph::Domain), and what it
       * measures of the impactor every rank has. Default: no.
       */
      virtual bool
      divisible() const
      {
        return false;
      }
      /**
       * True if what observe() finds in the glass decides what the run
       * does next (a stream's settling, the impactor it then places): on
       * several ranks every rank gets the glass whole and calls observe(),
       * so that all decide alike. Default: no (rank 0 alone observes).
       */
      virtual bool
      decides_from_glass() const
      {
        return false;
      }
      /** True if add_series() reads the particles (default: yes). */
      virtual bool
      series_use_particles() const
      {
        return true;
      }

      /** The impactor of a contact scene (built by build()), else nullptr. */
      virtual fem::Impactor<dim> *
      impactor()
      {
        return nullptr;
      }

      /** Contact scenes: called after every step with what contact did. */
      virtual void
      observe_contact(double /*time*/,
                      double /*dt*/,
                      const contact::ContactResult<dim> & /*contact*/,
                      const fem::ImpactorState<dim> & /*impactor*/)
      {}

      /**
       * A stream of impacts: true when the impact under way has ended and
       * the impactor is to start the next one (asked after every
       * observation). The driver then calls next_impactor() through
       * contact::CoupledStep::replace_impactor, which keeps the energy and
       * momentum balances. Default: never.
       */
      virtual bool
      wants_next_impactor() const
      {
        return false;
      }
      /** Record the impact that ended on the glass @p p (the whole glass,
       * on every rank) and place the impactor for the next. */
      virtual void
      next_impactor(const sph::ParticleStorage<dim> & /*p*/)
      {}

      /**
       * The active zone of the impact under way (sph::Solver::
       * set_active_zone): true and its box in @p lo, @p hi and the point
       * the load acts at in @p source when only the glass there is to
       * step; false (default): all of it. Asked at the start and after
       * each next_impactor().
       */
      virtual bool
      active_zone(sph::Vec<dim> & /*lo*/,
                  sph::Vec<dim> & /*hi*/,
                  sph::Vec<dim> & /*source*/) const
      {
        return false;
      }
      /**
       * Glass to leave out of the run from now on, one flag per particle
       * (removed debris the jet's fluid carries off: sph::Solver::
       * set_active_zone; none flagged yet: an empty or all-false vector),
       * or nullptr (default): the scene never carries glass off. Asked
       * with active_zone().
       */
      virtual const std::vector<bool> *
      carried_off() const
      {
        return nullptr;
      }

      /**
       * The share of the scene's work done at @p time and a note for the
       * progress line ("impact 3 of 10"), when the end time does not say
       * it (a stream ends when its last impact is over); a share below 0:
       * the share of Run/End time.
       */
      virtual std::pair<double, std::string>
      progress(const double /*time*/) const
      {
        return {-1.0, ""};
      }

      /** True once the scene has seen what it needs (the run stops). */
      virtual bool
      finished() const
      {
        return false;
      }

      /** The scene's own time-series columns (name with unit) of this row. */
      virtual void
      add_series(TimeSeries & /*row*/,
                 const sph::ParticleStorage<dim> & /*p*/) const
      {}

      /**
       * True if the scene's running figures go into checkpoints (save and
       * load below), so that a run of it can be resumed. Scenes without
       * running figures say true and keep the empty save and load.
       */
      virtual bool
      can_checkpoint() const
      {
        return false;
      }
      virtual void
      save(Checkpoint & /*file*/) const
      {}
      virtual void
      load(const Checkpoint & /*file*/)
      {}

      /** Scene figures into the summary, printed by the driver. */
      virtual void
      finish(const sph::ParticleStorage<dim> & /*p*/,
             const material::Material & /*material*/,
             Summary & /*summary*/)
      {}

      /**
       * The few figures a user of this scene came for, from the finished
       * run's @p summary, as (label, text) lines of the headline the run
       * prints at its end (the whole summary is in summary.json).
       */
      virtual std::vector<std::pair<std::string, std::string>>
      headline(const Summary & /*summary*/) const
      {
        return {};
      }
    };

    /** Declare the subsections of every scene. */
    void
    declare_parameters(dealii::ParameterHandler &prm);

    /**
     * The subsections that other scenes declare and scene @p name does not
     * read (Block for the impact scene, Impact and Impactor for the block
     * scene, ...): the driver refuses a run that sets entries there.
     */
    std::vector<std::string>
    unread_subsections(const std::string &name);

    /** The scene named in Run/Scene, parsed from its subsection. */
    template <int dim>
    std::unique_ptr<Scene<dim>>
    create(const std::string &name, dealii::ParameterHandler &prm);

    /** The names accepted by Run/Scene, "|"-separated. */
    std::string
    scene_names();
  } // namespace scene
} // namespace crater

#endif
