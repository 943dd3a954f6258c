#ifndef crater_app_simulation_h
#define crater_app_simulation_h

// The application layer's one run (not a public interface: the app/ files
// share it). driver.h is what other code calls.

#include <crater/app/driver.h>
#include <crater/base/input.h>
#include <crater/base/parameters.h>
#include <crater/base/time_series.h>
#include <crater/contact/coupled_step.h>
#include <crater/io/particle_output.h>
#include <crater/material/material.h>
#include <crater/scene/scene.h>
#include <crater/sph/domain.h>
#include <crater/sph/lattice.h>
#include <crater/sph/solver.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>

#include <chrono>
#include <memory>
#include <omp.h>
#include <string>
#include <utility>
#include <vector>

namespace crater
{
  namespace app
  {
    /** The signal that asked the run to stop on this process (0: none;
     * command_line.cc catches it). */
    int
    stop_signal_received();

    /** "SIGINT", "SIGTERM" or "SIGHUP". */
    std::string
    signal_name(int signal);

    /** Seconds as "4.7 s", "12 s", "3.5 min", "2.1 h". */
    std::string
    format_seconds(double s);



    /**
     * The process-wide settings a run changes (OpenMP's thread count, the
     * lattice's particle limit), put back when the run ends, so that runs in
     * one process (tests, sweeps) do not inherit each other's.
     */
    class ProcessSettings
    {
    public:
      ProcessSettings()
        : threads(omp_get_max_threads())
        , limit(sph::set_particle_limit(0))
      {
        sph::set_particle_limit(limit);
      }
      ~ProcessSettings()
      {
        omp_set_num_threads(threads);
        sph::set_particle_limit(limit);
      }

    private:
      const int    threads;
      const double limit;
    };



    /** The Run subsection: what the run as a whole does. */
    struct RunParameters
    {
      std::string  scene_name = "block", output_dir = "output";
      std::string  geometry = "3D";
      double       end_time = 0, out_every = 0, progress_every = 5;
      double       max_particles = 1e7;
      unsigned int csv_every = 10, threads = 0, max_steps = 0;
      std::string  output_format       = "vtu";
      double       checkpoint_interval = 0; //< wall-clock s; 0: none
      unsigned int checkpoint_steps    = 0; //< steps; 0: none

      /** Every entry once: name, member (its default), pattern, doc. */
      template <class Entry>
      void
      entries(Entry &&entry)
      {
        using namespace dealii::Patterns;
        entry("Scene",
              scene_name,
              Selection(scene::scene_names()),
              "What to simulate; each scene reads its own subsection.");
        entry("Geometry",
              geometry,
              Selection(sph::geometry_names()),
              "3D, or 2D in the (x, y) plane: plane strain (a slab of unit "
              "thickness in z; figures per metre), or axisymmetric about the "
              "y axis (x = r >= 0, each particle a ring; figures of the "
              "whole body). The impact and block scenes run axisymmetric.");
        entry("End time",
              end_time,
              Double(0),
              "Simulated time (s); 0 takes the scene's default.");
        entry("Output directory",
              output_dir,
              Anything(),
              "Where results go (created if missing); the --output option "
              "overrides it.");
        entry("Output interval",
              out_every,
              Double(0),
              "Simulated time between ParaView frames (s); 0 writes only the "
              "first and the last.");
        entry("Output format",
              output_format,
              Selection("vtu|hdf5"),
              "Particle frames: vtu (particles_NNNNN.vtu, particles.pvd; "
              "Float32) or hdf5 (particles_NNNNN.h5 and the series "
              "particles.xdmf, doubles; ParaView's XDMF reader; on MPI "
              "ranks written by all ranks together, rows in rank order, "
              "the id field naming each particle). The impactor is "
              "written as VTU either way.");
        entry("Time series interval",
              csv_every,
              Integer(1),
              "Steps between rows of time_series.csv.");
        entry("Threads",
              threads,
              Integer(0, 1024),
              "Threads for the particle loops; 0 uses OMP_NUM_THREADS or all "
              "cores. Results do not depend on it.");
        entry("Progress interval",
              progress_every,
              Double(0),
              "Wall-clock seconds between progress lines.");
        entry("Maximum steps",
              max_steps,
              Integer(0),
              "Stop after this many steps (0: no limit). A run planned "
              "beyond 1e8 steps is refused unless this is set.");
        entry("Checkpoint interval",
              checkpoint_interval,
              Double(0),
              "Wall-clock seconds between checkpoints (OUTPUT/checkpoint.h5, "
              "the whole state in HDF5; resume with crater FILE.prm --restart "
              "OUTPUT); 0: none. SIGINT and SIGTERM write one anyway.");
        entry("Checkpoint steps",
              checkpoint_steps,
              Integer(0),
              "Write a checkpoint every this many steps as well; 0: none.");
        entry("Maximum particles",
              max_particles,
              Double(1),
              "Refuse, before allocating, a scene that would lay out more "
              "particles than this (a run also refuses one that would need "
              "more than 80% of the machine's memory, about 3 KB a particle "
              "in 3D).");
      }

      void
      parse(dealii::ParameterHandler &prm)
      {
        read_entries(prm, "Run", *this);
        require(!output_dir.empty(),
                "Run/Output directory",
                output_dir,
                "it must name a directory");
      }
    };



    /**
     * One run: set-up (everything checked before a file is written), the
     * time loop over the coupled step, output on its intervals, and the
     * summary. The physics of a step is in contact::CoupledStep; what a
     * scene measures is in the scene and in analysis/.
     */
    template <int dim>
    class Simulation
    {
    public:
      Simulation(dealii::ParameterHandler &prm,
                 std::ostream             &log,
                 const RunOptions         &options);
      Summary
      run();
      /** The start-up lines: scene, particles, step, candidates, threads. */
      void
      print_plan() const;

    private:
      using Clock = std::chrono::steady_clock;

      void
      write_row(unsigned long step, double dt);
      void
      write_frames(double t);
      void
      report_progress(unsigned long step, double dt);
      /**
       * The run's figures, then the scene's own (Scene::finish) if
       * @p complete: the state is sound enough for the scene's analysis
       * (false after a guard's stop: only the run's own figures).
       */
      Summary
      summarise(unsigned long step, double wall, bool complete);
      /** Energies and momenta, and how well they were kept. */
      void
      summarise_conservation(Summary                     &summary,
                             const sph::Diagnostics<dim> &d1) const;
      void
      print_results(const Summary &summary, unsigned long step);
      /**
       * Axisymmetric runs: check that the scene's glass lies at x = r > 0
       * with a symmetry plane on the axis, and turn each lattice
       * site's area mass rho dA into its ring's, 2 pi r rho dA.
       */
      void
      make_rings(const std::vector<sph::Plane> &planes);
      /** What a damage length under 3 spacings, or beyond a quarter of
       * the glass's smallest extent, means; "" for one between. */
      std::string
      damage_length_warning() const;
      /**
       * Refuse a damage length longer than the glass (the average would be
       * the whole block's) or one whose weights (every particle's
       * neighbours within it, mirror images included) would not fit in
       * memory; called once the glass is laid out.
       */
      void
      check_damage_length(const std::vector<sph::Plane> &planes);
      /** The glass's smallest and largest extent (m), for the checks. */
      double glass_extent_min = 0, glass_extent_max = 0;

      /** First: restored after everything else is gone. */
      const ProcessSettings                      process;
      std::ostream                              &log;
      const RunOptions                           options;
      const Clock::time_point                    wall0       = Clock::now();
      Clock::time_point                          last_report = wall0;
      RunParameters                              run_prm;
      sph::SolverParameters                      sph_prm;
      contact::GuardParameters                   guards;
      std::unique_ptr<material::Material>        material;
      std::unique_ptr<scene::Scene<dim>>         scene;
      sph::ParticleStorage<dim>                  particles;
      std::unique_ptr<sph::Solver<dim>>          solver;
      std::unique_ptr<contact::CoupledStep<dim>> step;
      int                                        n_threads = 1;
      double                                   dt0 = 0, dt_min = 0, dt_max = 0;
      sph::Diagnostics<dim>                    d0;
      std::unique_ptr<io::ParticleOutput<dim>> vtu;
      std::unique_ptr<TimeSeries>              csv;
      /** The MPI ranks the glass is divided among (one without mpirun). */
      sph::Domain<dim> ranks;
      /** The glass gathered onto rank 0 for scenes and frames (several
       * ranks). */
      sph::ParticleStorage<dim> gathered;
      unsigned int              frames_written = 0; //< on every rank
      /** The whole glass for what reads it (scenes, frames): the particles
       * themselves on one rank; on several, gathered onto rank 0 (in the
       * one-rank order), where alone it may be read, or with @p every_rank
       * onto every rank. Collective. */
      const sph::ParticleStorage<dim> &
      whole_glass(bool every_rank = false);
      /** The signal that asked the run to stop, on any rank (0: none). */
      int
      stop_requested() const;
      /** On several ranks: refuse what does not run on them; then keep
       * this rank's part of the glass. */
      void
      divide_among_ranks();
      /** Rank 0 clears the output directory and writes parameters.prm;
       * every rank hears if it could not. */
      void
      prepare_output(const dealii::ParameterHandler &prm);
      /** What the step needs from the input besides the glass. */
      struct StepInputs
      {
        contact::ContactParameters contact;
        double                     impactor_safety = 1;
      };
      /** Parse the run, SPH, guard, material, scene and contact entries. */
      StepInputs
      read_input(dealii::ParameterHandler &prm);
      /** Refuse values in subsections this run does not read. */
      void
      refuse_unread_entries(const dealii::ParameterHandler &prm);
      /** Lay out the glass (rings, damage length, end time, ranks);
       * returns its symmetry planes. */
      std::vector<sph::Plane>
      build_glass(const dealii::ParameterHandler &prm);
      /** Run/Threads, or one thread per 500 particles. */
      void
      choose_threads();
      /** The solver and the coupled step, and the time step they allow. */
      /** The scene's active zone (a stream's) into the solver, or none. */
      void
      apply_active_zone();
      void
      make_solver_and_step(const std::vector<sph::Plane> &planes,
                           const StepInputs              &inputs);
      /** Refuse a run planned beyond 1e8 steps. */
      void
      check_plan() const;
      /** The first row and frame, or the resumed series and frames. */
      void
      start_output();
      /** What the scene observes after a step of @p dt (and at t = 0). */
      void
      observe(double dt);
      /** One step with its guards, rows, frames and checkpoint as they
       * fall due; "" or why the run must stop. */
      std::string
      advance(dealii::TimerOutput &timer);
      /** Why a run stops. */
      enum class Stop
      {
        end_time,
        step_limit,
        scene,
        signal,
        failure
      };
      bool
      reached_end() const
      {
        return step->time() >= run_prm.end_time * (1 - 1e-12);
      }
      bool
      reached_step_limit() const
      {
        return run_prm.max_steps > 0 && progress.n >= run_prm.max_steps;
      }
      Stop
      stop_reason(const std::string &failure, int signal) const;
      /** The closing checkpoint, row and frame, the summary and the
       * headline after the loop stopped (@p failure: why, "" if not). */
      Summary
      finish(std::string failure);
      /** One step of length @p dt (chosen here); "" or why it failed. */
      std::string
      take_step(double end_time, double &dt);
      /** The energy guard, as rank 0 decides it (its sums may differ from
       * another rank's in the last bit). */
      std::string
      energy_check() const
      {
        return ranks.first_message(ranks.is_root() ? 0 : -1,
                                   step->check_energy(guards));
      }
      std::vector<std::pair<double, std::string>> impactor_frames;

      /** Where the time loop is; a checkpoint holds it. */
      struct Progress
      {
        unsigned long n            = 0; //< steps taken
        double        dt           = 0; //< the last step
        long          last_row     = 0; //< the step of the last series row
        double        last_frame   = 0; //< the time of the last frame
        double        next_output  = 0; //< time of the next frame
        double        earlier_wall = 0; //< wall time before a restart (s)
      } progress;
      /** The parameters that decide the results, as "path = value" lines
       * (the entries that do not are left out: end, limits, output place,
       * threads, progress and checkpoint entries). */
      std::string
      result_parameters(const dealii::ParameterHandler &prm) const;
      /** Refuse checkpoint entries for a scene that cannot resume; with
       * --restart, load the checkpoint into the problem just built. */
      void
      set_up_checkpoints(const dealii::ParameterHandler &prm);
      /** After step @p n: is a checkpoint due (steps or wall time)? */
      bool
      checkpoint_due(unsigned long n);
      /** OUTPUT/checkpoint.h5, atomically; @p series: the time series so
       * far. */
      void
      write_checkpoint(const std::string &series);
      /** The checkpoint of options.restart_directory into every part. */
      void
                  read_checkpoint();
      std::string result_parameters_text; //< of this run
      std::string restart_series;         //< the series a restart goes on with
      std::vector<std::pair<double, std::string>> restart_particle_frames;
      Clock::time_point                           last_checkpoint = wall0;
    };

  } // namespace app
} // namespace crater

#endif
