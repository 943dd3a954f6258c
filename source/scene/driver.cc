#include <crater/base/checkpoint.h>
#include <crater/base/input.h>
#include <crater/base/output_files.h>
#include <crater/base/parameter_reference.h>
#include <crater/base/parameters.h>
#include <crater/base/time_series.h>
#include <crater/contact/coupled_step.h>
#include <crater/fem/impactor.h>
#include <crater/io/keyword.h>
#include <crater/io/particle_output.h>
#include <crater/material/material.h>
#include <crater/material/point_driver.h>
#include <crater/scene/driver.h>
#include <crater/scene/scene.h>
#include <crater/sph/lattice.h>
#include <crater/sph/solver.h>

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <omp.h>
#include <sstream>
#include <unistd.h>

namespace crater
{
  namespace
  {
    /** The signal that asked the run to stop (0: none); lock-free, so the
     * handler may run on any thread. */
    std::atomic<int> stop_signal{0};
    static_assert(std::atomic<int>::is_always_lock_free);

    extern "C" void
    request_stop(int signal)
    {
      stop_signal = signal;
    }

    /**
     * While it lives, SIGINT, SIGTERM and SIGHUP (a closed terminal, a batch
     * system's hang-up) ask the time loop to stop after the current step and
     * write what it has ("status": "interrupted"); a second signal ends the
     * program at once (SA_RESETHAND).
     */
    class StopOnSignal
    {
    public:
      StopOnSignal()
      {
        stop_signal             = 0;
        struct sigaction action = {};
        action.sa_handler       = request_stop;
        action.sa_flags         = SA_RESETHAND | SA_RESTART;
        sigemptyset(&action.sa_mask);
        for (unsigned int k = 0; k < signals.size(); ++k)
          sigaction(signals[k], &action, &old[k]);
      }
      ~StopOnSignal()
      {
        for (unsigned int k = 0; k < signals.size(); ++k)
          sigaction(signals[k], &old[k], nullptr);
        stop_signal = 0;
      }

    private:
      static constexpr std::array<int, 3> signals = {{SIGINT, SIGTERM, SIGHUP}};
      std::array<struct sigaction, 3>     old     = {};
    };

    /** The name of a signal that stops a run. */
    std::string
    signal_name(const int signal)
    {
      return signal == SIGINT ? "SIGINT" :
             signal == SIGHUP ? "SIGHUP" :
                                "SIGTERM";
    }

    /**
     * While it lives, a file size limit makes a write fail with EFBIG (which
     * crater reports, exit 3) instead of killing the process with SIGXFSZ
     * (exit 153, nothing said, .part files left).
     */
    class IgnoreFileSizeSignal
    {
    public:
      IgnoreFileSizeSignal()
      {
        struct sigaction ignore = {};
        ignore.sa_handler       = SIG_IGN;
        sigemptyset(&ignore.sa_mask);
        sigaction(SIGXFSZ, &ignore, &old);
      }
      ~IgnoreFileSizeSignal()
      {
        sigaction(SIGXFSZ, &old, nullptr);
      }

    private:
      struct sigaction old = {};
    };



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



    std::string
    format_seconds(const double s)
    {
      std::ostringstream o;
      if (s < 10)
        o << std::fixed << std::setprecision(1) << s << " s";
      else if (s < 120)
        o << std::fixed << std::setprecision(0) << s << " s";
      else if (s < 7200)
        o << std::fixed << std::setprecision(1) << s / 60 << " min";
      else
        o << std::fixed << std::setprecision(1) << s / 3600 << " h";
      return o.str();
    }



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
       * one-rank order), where alone it may be read. Collective. */
      const sph::ParticleStorage<dim> &
      whole_glass();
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



    template <int dim>
    Simulation<dim>::Simulation(dealii::ParameterHandler &prm,
                                std::ostream             &log,
                                const RunOptions         &options)
      : log(log)
      , options(options)
      , ranks(dealii::Utilities::MPI::job_supports_mpi() && !options.one_rank ?
                sph::Domain<dim>(MPI_COMM_WORLD) :
                sph::Domain<dim>())
    {
      run_prm.parse(prm);
      sph_prm.parse_parameters(prm);
      sph_prm.geometry = sph::geometry_from_name(run_prm.geometry);
      read_entries(prm, "Guards", guards);
      material = material::create(prm, log);
      scene    = scene::create<dim>(run_prm.scene_name, prm);
      contact::ContactParameters contact_prm;
      contact_prm.parse_parameters(prm);
      prm.enter_subsection("Impactor");
      const double impactor_safety = prm.get_double("Time step safety");
      prm.leave_subsection();
      scene->adjust_parameters(sph_prm, *material);

      // A value in a subsection this run does not read would be ignored
      // silently: refuse it.
      for (const auto &section : scene::unread_subsections(run_prm.scene_name))
        require_defaults(prm,
                         section,
                         "the " + run_prm.scene_name
                           + " scene does not read "
                             "the "
                           + section + " subsection");
      prm.enter_subsection("Material");
      const std::string model   = prm.get("Model");
      const std::string tensile = prm.get("Tensile failure");
      prm.leave_subsection();
      if (model != "JH-2")
        require_defaults(prm, "Material/JH-2", "Material/Model is " + model);
      if (tensile != "flaws")
        require_defaults(prm,
                         "Material/Flaws",
                         "Material/Tensile failure is " + tensile);

      if (sph_prm.axisymmetric())
        {
          const std::string obstacle = scene->axisymmetric_obstacle();
          require(dim == 2 && scene->axisymmetric_ready(),
                  "Run/Geometry",
                  run_prm.geometry,
                  obstacle.empty() ?
                    "the " + run_prm.scene_name
                      + " scene has no axisymmetric form (the impact scene "
                        "at normal incidence with Impact/Symmetry = true, "
                        "the block and the breathing cylinder have)" :
                    "the " + run_prm.scene_name + " scene is axisymmetric "
                      + "only as a normal impact on the half model, and "
                      + obstacle);
        }
      std::vector<sph::Plane> planes;
      sph::set_particle_limit(run_prm.max_particles);
      scene->build(sph_prm, *material, particles, planes);
      require(particles.n_owned > 0,
              "Run/Scene",
              run_prm.scene_name,
              "the scene made no particles; check its sizes against "
              "SPH/Particle spacing");
      if (sph_prm.axisymmetric())
        make_rings(planes);
      check_damage_length(planes);
      if (!scene->impactor())
        require_defaults(prm,
                         "Contact",
                         "the " + run_prm.scene_name
                           + " scene has no impactor to make contact with");
      if (run_prm.end_time == 0)
        run_prm.end_time = scene->default_end_time(*material);
      divide_among_ranks();

      // Run/Threads = 0: at most OMP_NUM_THREADS (or all cores), and no more
      // than one per particles_per_thread particles: below that a thread
      // waits at the loops' barriers longer than it works, and on a loaded
      // machine the waiting threads spin against the working ones
      // (doc/benchmarks.md). The results do not depend on the count.
      // The process's own maximum (each run puts it back when it ends:
      // ProcessSettings), so runs in one process do not inherit each
      // other's.
      constexpr unsigned int particles_per_thread = 500;
      const int              available            = omp_get_max_threads();
      if (run_prm.threads > 0)
        omp_set_num_threads(run_prm.threads);
      else
        omp_set_num_threads(std::clamp<int>(
          particles.n_owned / particles_per_thread, 1, available));
      n_threads = omp_get_max_threads();

      solver
        = std::make_unique<sph::Solver<dim>>(sph_prm,
                                             *material,
                                             particles,
                                             sph::SymmetryPlanes<dim>(planes),
                                             &ranks);
      solver->initialise();
      if (!damage_length_warning().empty() && !options.quiet)
        log << "crater: warning: " << damage_length_warning() << "\n";
      step = std::make_unique<contact::CoupledStep<dim>>(*solver,
                                                         particles,
                                                         *material,
                                                         scene->impactor(),
                                                         contact_prm,
                                                         impactor_safety);
      dt0 = dt_min = dt_max = step->stable_time_step();
      d0                    = solver->diagnostics();
      set_up_checkpoints(prm);

      // A run planned beyond 1e8 steps (a collapsed step or a vanishing
      // CFL number) would run for days without a word: refuse it unless
      // Run/Maximum steps allows it.
      const double planned = run_prm.end_time / dt0;
      require(std::isfinite(planned)
                && (planned <= 1e8 || run_prm.max_steps > 0),
              "Run/End time",
              format_number(run_prm.end_time),
              "with the time step of " + format_number(dt0)
                + " s (SPH/CFL number " + format_number(sph_prm.cfl_number)
                + ", SPH/Particle spacing " + format_number(sph_prm.spacing)
                + " m) the run takes about " + format_number(planned)
                + " steps, beyond 1e8: raise SPH/CFL number, shorten Run/End "
                  "time, or set Run/Maximum steps to allow it");
      require(!run_prm.output_dir.empty(),
              "Run/Output directory",
              "",
              "it must name a directory");

      if (options.check_only)
        return;
      // parameters.prm records the directory written, which on a resume is
      // the checkpoint's whatever the file says.
      if (!options.restart_directory.empty())
        {
          prm.enter_subsection("Run");
          prm.set("Output directory", options.restart_directory);
          prm.leave_subsection();
        }
      prepare_output(prm);
    }



    namespace
    {
      /** This process's resident memory (bytes; 0 where /proc is absent). */
      unsigned long long
      resident_bytes()
      {
        std::ifstream      statm("/proc/self/statm");
        unsigned long long pages = 0, resident = 0;
        if (!(statm >> pages >> resident))
          return 0;
        return resident
               * static_cast<unsigned long long>(sysconf(_SC_PAGESIZE));
      }

      /** Frames as two entries: times, and names one per line. */
      void
      put_frames(Checkpoint                                        &file,
                 const std::string                                 &name,
                 const std::vector<std::pair<double, std::string>> &frames)
      {
        std::vector<double> times;
        std::string         names;
        for (const auto &[t, f] : frames)
          {
            times.push_back(t);
            names += f + "\n";
          }
        file.put(name + "_times", times);
        file.put(name + "_names", names);
      }
      std::vector<std::pair<double, std::string>>
      get_frames(const Checkpoint &file, const std::string &name)
      {
        std::vector<double> times;
        file.get(name + "_times", times);
        std::istringstream names(file.get_string(name + "_names"));
        std::vector<std::pair<double, std::string>> frames;
        for (const double t : times)
          {
            std::string f;
            std::getline(names, f);
            frames.emplace_back(t, f);
          }
        return frames;
      }
    } // namespace



    template <int dim>
    void
    Simulation<dim>::divide_among_ranks()
    {
      if (ranks.n_ranks() > 1)
        {
          const std::string ranks_text
            = "runs on " + std::to_string(ranks.n_ranks()) + " MPI ranks";
          require(scene->divisible(),
                  "Run/Scene",
                  run_prm.scene_name,
                  "the " + run_prm.scene_name
                    + " scene is not divided among MPI ranks (the block, "
                      "plate impact and impact scenes are): run one process "
                      "(without mpirun) and set Run/Threads for the cores");
          require(material->damage_length() == 0,
                  "Material/JH-2/Damage length",
                  format_number(material->damage_length()),
                  "nonlocal damage does not run on MPI ranks yet (its "
                  "average reaches past the halo), and this run "
                    + ranks_text + ": run one process");
        }
      // Each rank keeps its part of the glass built above (the impactor is
      // whole on every rank).
      ranks.distribute(particles);
    }



    template <int dim>
    void
    Simulation<dim>::prepare_output(const dealii::ParameterHandler &prm)
    {
      // Input accepted: now the output, cleared of an earlier run's files
      // (a resumed run writes on among its own). Rank 0 writes every file;
      // what it meets here every rank hears, so that none runs on alone.
      std::exception_ptr problem;
      bool               input_problem = false;
      if (ranks.is_root())
        try
          {
            const unsigned int removed
              = options.restart_directory.empty() ?
                  prepare_output_directory(run_prm.output_dir,
                                           "Run/Output directory",
                                           options.parameter_file) :
                  0;
            if (removed > 0 && !options.quiet)
              log << "crater: removed " << removed
                  << " file(s) of an earlier run from " << run_prm.output_dir
                  << "\n";
            write_file(run_prm.output_dir + "/parameters.prm",
                       [&](std::ostream &out) {
                         prm.print_parameters(out,
                                              dealii::ParameterHandler::PRM);
                       });
          }
        catch (const InputError &)
          {
            problem       = std::current_exception();
            input_problem = true;
          }
        catch (...)
          {
            problem = std::current_exception();
          }
      const bool any_problem = ranks.broadcast(problem != nullptr);
      input_problem          = ranks.broadcast(input_problem);
      if (problem)
        std::rethrow_exception(problem);
      if (any_problem && input_problem)
        throw InputError("rank 0 refused Run/Output directory");
      if (any_problem)
        throw OutputError("rank 0 could not prepare Run/Output directory");
    }



    template <int dim>
    std::string
    Simulation<dim>::take_step(const double end_time, double &dt)
    {
      // A collapsed step is every rank's (dt is a minimum over them);
      // an error inside the step may be one rank's, which the others
      // would wait for: on several ranks it ends them all.
      try
        {
          dt = step->time_step(end_time);
        }
      catch (const std::exception &e)
        {
          return e.what();
        }
      try
        {
          step->advance(dt);
        }
      catch (const std::exception &e)
        {
          if (ranks.n_ranks() > 1)
            throw;
          return e.what();
        }
      return "";
    }



    template <int dim>
    void
    Simulation<dim>::set_up_checkpoints(const dealii::ParameterHandler &prm)
    {
      const std::string resumable
        = " keeps running figures that checkpoints do not hold yet (resumable "
          "scenes: impact, block, plate impact)";
      require(scene->can_checkpoint()
                || (run_prm.checkpoint_interval == 0
                    && run_prm.checkpoint_steps == 0),
              run_prm.checkpoint_steps > 0 ? "Run/Checkpoint steps" :
                                             "Run/Checkpoint interval",
              run_prm.checkpoint_steps > 0 ?
                std::to_string(run_prm.checkpoint_steps) :
                format_number(run_prm.checkpoint_interval),
              "the " + run_prm.scene_name + " scene" + resumable);
      result_parameters_text = result_parameters(prm);
      if (!options.restart_directory.empty())
        {
          if (!scene->can_checkpoint())
            throw InputError("--restart: the " + run_prm.scene_name + " scene"
                             + resumable);
          run_prm.output_dir = options.restart_directory;
          // Refused before anything is read or said, as a fresh run is.
          if (const std::string why
              = unwritable_directory(options.restart_directory);
              !why.empty())
            throw InputError("--restart " + options.restart_directory
                             + ": the run would write on into it, but it is "
                               "not writable: "
                             + why + ".");
          read_checkpoint();
        }
    }



    template <int dim>
    bool
    Simulation<dim>::checkpoint_due(const unsigned long n)
    {
      if (run_prm.checkpoint_steps == 0 && run_prm.checkpoint_interval == 0)
        return false;
      // Rank 0's clock decides for all.
      if (!ranks.is_root())
        return ranks.broadcast(false);
      const auto now = Clock::now();
      const bool due
        = (run_prm.checkpoint_steps > 0 && n % run_prm.checkpoint_steps == 0)
          || (run_prm.checkpoint_interval > 0
              && std::chrono::duration<double>(now - last_checkpoint).count()
                   >= run_prm.checkpoint_interval);
      if (due)
        last_checkpoint = now;
      return ranks.broadcast(due);
    }



    template <int dim>
    std::string
    Simulation<dim>::result_parameters(
      const dealii::ParameterHandler &prm) const
    {
      // Entries a resumed run may change: they decide when and where it
      // stops and reports, not what it computes.
      static const std::vector<std::string> free = {"Run/End time",
                                                    "Run/Maximum steps",
                                                    "Run/Maximum particles",
                                                    "Run/Output directory",
                                                    "Run/Threads",
                                                    "Run/Progress interval",
                                                    "Run/Checkpoint interval",
                                                    "Run/Checkpoint steps"};
      std::string                           lines;
      for (const auto &[entry, value] : parameter_values(prm))
        if (std::find(free.begin(), free.end(), entry) == free.end())
          lines += entry + " = " + value + "\n";
      return lines;
    }



    template <int dim>
    void
    Simulation<dim>::write_checkpoint(const std::string &series)
    {
      const std::string file = run_prm.output_dir + "/checkpoint.h5";
      const double      wall
        = progress.earlier_wall
          + std::chrono::duration<double>(Clock::now() - wall0).count();
      // Every rank takes part (the glass is gathered); rank 0 writes.
      Checkpoint c(file,
                   ranks.is_root() ? Checkpoint::Mode::write :
                                     Checkpoint::Mode::discard);
      c.put("run/parameters", result_parameters_text);
      c.put("run/scene", run_prm.scene_name);
      c.put("run/dimension", static_cast<long long>(dim));
      step->save(c);
      scene->save(c);
      c.put("driver/step", static_cast<long long>(progress.n));
      c.put("driver/dt", progress.dt);
      c.put("driver/last_row", static_cast<long long>(progress.last_row));
      c.put("driver/last_frame", progress.last_frame);
      c.put("driver/next_output", progress.next_output);
      c.put("driver/dt_min", dt_min);
      c.put("driver/dt_max", dt_max);
      c.put("driver/wall_time", wall);
      c.put("driver/time_series", series);
      put_frames(c, "driver/particle_frames", vtu->written());
      put_frames(c, "driver/impactor_frames", impactor_frames);
      c.close();
      if (!options.quiet && ranks.is_root())
        log << "crater: checkpoint at step " << progress.n
            << " (t = " << step->time() << " s): " << file << std::endl;
    }



    template <int dim>
    void
    Simulation<dim>::read_checkpoint()
    {
      const std::string file = options.restart_directory + "/checkpoint.h5";
      const Checkpoint  c(file, Checkpoint::Mode::read);
      const std::string scene_name = c.get_string("run/scene");
      if (scene_name != run_prm.scene_name
          || c.get_integer("run/dimension") != dim)
        throw InputError("--restart: " + file + " is a checkpoint of a "
                         + std::to_string(c.get_integer("run/dimension")) + "D "
                         + scene_name + " run, this file sets up a "
                         + std::to_string(dim) + "D " + run_prm.scene_name
                         + " run");
      // Same problem: every entry that decides the results as it was.
      const std::string earlier = c.get_string("run/parameters");
      if (earlier != result_parameters_text)
        {
          std::istringstream a(earlier), b(result_parameters_text);
          std::string        la, lb;
          while (std::getline(a, la) && std::getline(b, lb) && la == lb)
            ;
          throw InputError(
            "--restart: the parameters differ from those of the checkpointed "
            "run ("
            + file + "): it had '" + la + "', this run has '" + lb
            + "'. Only Run/End time, Maximum steps, Maximum particles, "
              "Output directory, Threads, Progress interval and the "
              "checkpoint entries may change.");
        }
      step->load(c);
      scene->load(c);
      progress.n              = c.get_integer("driver/step");
      progress.dt             = c.get_double("driver/dt");
      progress.last_row       = c.get_integer("driver/last_row");
      progress.last_frame     = c.get_double("driver/last_frame");
      progress.next_output    = c.get_double("driver/next_output");
      progress.earlier_wall   = c.get_double("driver/wall_time");
      dt_min                  = c.get_double("driver/dt_min");
      dt_max                  = c.get_double("driver/dt_max");
      restart_series          = c.get_string("driver/time_series");
      restart_particle_frames = get_frames(c, "driver/particle_frames");
      impactor_frames         = get_frames(c, "driver/impactor_frames");
      // A run cannot end before where it resumes.
      require(run_prm.end_time >= step->time() * (1 - 1e-12),
              "Run/End time",
              format_number(run_prm.end_time),
              "the checkpoint " + file
                + " is at t = " + format_number(step->time())
                + " s: a resumed run goes on from there, so its end time "
                  "must not be earlier");
      require(run_prm.max_steps == 0 || run_prm.max_steps >= progress.n,
              "Run/Maximum steps",
              std::to_string(run_prm.max_steps),
              "the checkpoint " + file + " is at step "
                + std::to_string(progress.n)
                + ": a resumed run counts on from there, so the limit must "
                  "not be lower");
      if (!options.quiet)
        log << "crater: resuming from " << file << " at step " << progress.n
            << " (t = " << step->time() << " s)" << std::endl;
    }



    template <int dim>
    std::string
    Simulation<dim>::damage_length_warning() const
    {
      const double l = material->damage_length();
      if (l <= 0)
        return "";
      if (l < 3 * sph_prm.spacing)
        return "Material/JH-2/Damage length = " + format_number(l) + " m is "
               + format_number(l / sph_prm.spacing)
               + " particle spacings; below 3 the average hardly reaches past "
                 "the kernel and the crater still moves with the spacing "
                 "(doc/jh2.md): refine SPH/Particle spacing";
      if (l > 0.25 * glass_extent_min)
        return "Material/JH-2/Damage length = " + format_number(l)
               + " m is more than a quarter of the glass's smallest extent ("
               + format_number(glass_extent_min)
               + " m): the average reaches the block's faces and the crater "
                 "moves with the block's size (doc/jh2.md): enlarge the "
                 "block, or shorten the length";
      return "";
    }



    template <int dim>
    void
    Simulation<dim>::check_damage_length(const std::vector<sph::Plane> &planes)
    {
      sph::Vec<dim> lo = sph::Vec<dim>::Constant(1e300), hi = -lo;
      for (unsigned int i = 0; i < particles.n_owned; ++i)
        {
          lo = lo.cwiseMin(particles.x[i]);
          hi = hi.cwiseMax(particles.x[i]);
        }
      glass_extent_min        = (hi - lo).minCoeff() + sph_prm.spacing;
      glass_extent_max        = (hi - lo).maxCoeff() + sph_prm.spacing;
      const double      l     = material->damage_length();
      const std::string entry = "Material/JH-2/Damage length";
      if (l <= 0)
        return;
      require(l <= glass_extent_max,
              entry,
              format_number(l),
              "the glass is only " + format_number(glass_extent_max)
                + " m across: the average would be the whole block's, and "
                  "the crater would follow the block's size. The length is "
                  "the material's (doc/jh2.md), at most a quarter of the "
                  "block's smallest extent ("
                + format_number(glass_extent_min) + " m)");
      // Each particle keeps a weight (12 bytes, 18 with the vectors'
      // growth) for every particle within l, mirror images across the
      // symmetry planes included: at most the ball's (disc's) share of the
      // lattice, and at most every image of every particle.
      const double n      = particles.n_owned;
      const double dx     = sph_prm.spacing;
      const double ball   = dim == 3 ? 4.0 / 3.0 * M_PI * std::pow(l / dx, 3) :
                                       M_PI * std::pow(l / dx, 2);
      const double images = sph_prm.axisymmetric() ?
                              1.0 :
                              std::pow(2.0, std::min<int>(planes.size(), dim));
      const double pairs  = n * std::min(ball, n * images);
      const double bytes  = 18 * pairs + n * (dim == 3 ? 3e3 : 1.5e3);
      const double memory
        = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
      require(memory <= 0 || bytes <= 0.8 * memory,
              entry,
              format_number(l),
              "its average would keep about " + format_number(pairs)
                + " weights (each particle's neighbours within the length), "
                  "with the particles about "
                + format_number(bytes / 1e9) + " GB, more than 80% of this "
                + "machine's " + format_number(memory / 1e9)
                + " GB: shorten the length or coarsen SPH/Particle spacing");
    }



    template <int dim>
    void
    Simulation<dim>::make_rings(const std::vector<sph::Plane> &planes)
    {
      bool axis = false;
      for (const auto &plane : planes)
        axis = axis || (plane.axis == 0 && plane.position == 0);
      double r_min = std::numeric_limits<double>::max();
      for (unsigned int i = 0; i < particles.n_owned; ++i)
        r_min = std::min(r_min, particles.x[i][0]);
      require(axis && r_min > 0,
              "Run/Geometry",
              run_prm.geometry,
              "an axisymmetric body lies at x = r > 0 with a symmetry plane "
              "at x = 0, its axis (the closest particle is at x = "
                + format_number(r_min) + " m"
                + (axis ? "" : ", and there is no symmetry plane at x = 0")
                + ")");
      for (unsigned int i = 0; i < particles.n_owned; ++i)
        particles.m[i] *= sph::ring_circumference(particles.x[i][0]);
    }



    template <int dim>
    Summary
    Simulation<dim>::run()
    {
      if (!options.quiet)
        print_plan();
      dealii::TimerOutput timer(log,
                                options.quiet || !options.verbose ?
                                  dealii::TimerOutput::never :
                                  dealii::TimerOutput::summary,
                                dealii::TimerOutput::wall_times);
      vtu = std::make_unique<io::ParticleOutput<dim>>(run_prm.output_dir,
                                                      "particles",
                                                      run_prm.output_format
                                                        == "hdf5",
                                                      &ranks);
      csv = ranks.is_root() ? std::make_unique<TimeSeries>(
              run_prm.output_dir + "/time_series.csv") :
                              std::make_unique<TimeSeries>();
      fem::Impactor<dim> *body = scene->impactor();

      const auto observe = [&](const double dt) {
        if (ranks.n_ranks() == 1)
          scene->observe(step->time(), particles);
        else if (ranks.broadcast(scene->observes(step->time())))
          {
            const auto &whole = whole_glass();
            if (ranks.is_root())
              scene->observe(step->time(), whole);
          }
        if (body)
          scene->observe_contact(step->time(),
                                 dt,
                                 step->contact_result(),
                                 body->state(false));
      };
      const double end_time = run_prm.end_time;
      Progress    &at       = progress;
      if (options.restart_directory.empty())
        {
          observe(0.0);
          write_row(0, dt0);
          write_frames(0.0);
          at.dt = dt0;
          at.next_output
            = run_prm.out_every > 0 ? run_prm.out_every : 2 * end_time;
        }
      else
        {
          csv->resume(restart_series);
          vtu->resume(restart_particle_frames);
          frames_written = restart_particle_frames.size();
          // Without an output interval the last frame is due at the end,
          // and the end may have moved.
          if (run_prm.out_every == 0)
            at.next_output = 2 * end_time;
        }
      // The loop's own names for where it is (a checkpoint holds them).
      long          &last_row       = at.last_row;
      double        &last_frame     = at.last_frame;
      double        &next_output    = at.next_output;
      unsigned long &n              = at.n;
      double        &dt             = at.dt;
      const bool     can_checkpoint = scene->can_checkpoint();
      std::string    failure; // why the run stopped early ("" if it did not)
      while (step->time() < end_time * (1 - 1e-12)
             && (run_prm.max_steps == 0 || n < run_prm.max_steps)
             && !scene->finished() && stop_requested() == 0)
        {
          {
            dealii::TimerOutput::Scope t(timer, "SPH step");
            failure = take_step(end_time, dt);
            if (!failure.empty())
              break;
            ++n;
            dt_min = std::min(dt_min, dt);
            dt_max = std::max(dt_max, dt);
            // The guards run before anything reads the new state.
            failure = step->check(guards);
            if (!failure.empty())
              break;
          }
          {
            dealii::TimerOutput::Scope t(timer, "analysis and output");
            observe(dt);
            if (n % run_prm.csv_every == 0)
              {
                write_row(n, dt);
                last_row = n;
                failure  = energy_check();
                if (!failure.empty())
                  break;
              }
            if (step->time() >= next_output * (1 - 1e-12))
              {
                write_frames(step->time());
                last_frame = step->time();
                next_output += run_prm.out_every;
              }
          }
          if (checkpoint_due(n))
            {
              dealii::TimerOutput::Scope c(timer, "checkpoint");
              write_checkpoint(csv->text());
            }
          report_progress(n, dt);
        }
      // The memory the state and its work arrays hold, before the closing
      // frame's transient copies.
      const unsigned long long resident = ranks.sum(resident_bytes());
      // Stopped by a signal: the state after the last whole step, before
      // the closing row and frame below (a resumed run must not repeat
      // them), so that it goes on as if never stopped.
      const int signal = stop_requested();
      if (signal != 0 && failure.empty() && can_checkpoint
          && step->time() < end_time * (1 - 1e-12) && !scene->finished())
        write_checkpoint(csv->text());
      const bool reached_end = step->time() >= end_time * (1 - 1e-12);
      if (last_row != static_cast<long>(n))
        write_row(n, dt);
      if (failure.empty())
        failure = energy_check(); // the final energy too
      // The status, decided once: a signal that came after the last step
      // does not make a finished run "interrupted".
      const std::string status
        = !failure.empty() ? "failed" :
          signal != 0 && !reached_end && !scene->finished()
              && !(run_prm.max_steps > 0 && n >= run_prm.max_steps) ?
                             "interrupted" :
                             "completed";
      // What the run has: the last row (above) and frame (at a failure, the
      // state that tripped the guard; the frames before it are the good ones).
      // last_frame is a copy of step->time() taken when a frame was
      // written: equal bits mean this state's frame exists (no computed
      // times are compared).
      const bool frame_of_this_state = last_frame == step->time();
      if (!frame_of_this_state
          && (frames_written < 2 || run_prm.out_every == 0
              || status != "completed"))
        write_frames(step->time());
      csv->close();

      const double wall
        = at.earlier_wall
          + std::chrono::duration<double>(Clock::now() - wall0).count();
      Summary summary = summarise(n, wall, failure.empty());
      if (resident > 0)
        summary.set("resident_memory_MB", resident / 1e6);
      summary.set("status", status);
      if (!failure.empty())
        summary.set("status_reason", failure);
      else if (status == "interrupted")
        summary.set("status_reason",
                    signal_name(signal) + " at step " + std::to_string(n));
      else
        summary.set("stopped_by",
                    reached_end       ? "Run/End time" :
                    scene->finished() ? "the scene (its event is over)" :
                                        "Run/Maximum steps");
      if (ranks.is_root())
        summary.write(run_prm.output_dir + "/summary.json");
      if (!failure.empty())
        throw RunFailed("step " + std::to_string(n) + ": " + failure
                        + "; the last frame and summary.json (status failed) "
                          "are in "
                        + run_prm.output_dir);
      print_results(summary, n);
      return summary;
    }



    template <int dim>
    const sph::ParticleStorage<dim> &
    Simulation<dim>::whole_glass()
    {
      if (ranks.n_ranks() == 1)
        return particles;
      ranks.gather(particles, gathered);
      return gathered;
    }



    template <int dim>
    int
    Simulation<dim>::stop_requested() const
    {
      // A signal reaches the ranks at different steps: all stop at the
      // first step after any saw one.
      return ranks.n_ranks() == 1 ?
               int(stop_signal) :
               static_cast<int>(ranks.max(double(stop_signal)));
    }



    template <int dim>
    void
    Simulation<dim>::print_plan() const
    {
      log << "crater: scene '" << run_prm.scene_name << "', " << dim << "D, "
          << ranks.n_global() << " particles (+"
          << ranks.sum(static_cast<unsigned long long>(particles.n_ghost()))
          << " ghosts";
      if (ranks.n_ranks() > 1)
        log << " and halo copies; on " << ranks.n_ranks() << " MPI ranks";
      log << "), dx = " << sph_prm.spacing
          << " m, h = " << sph_prm.smoothing_length() << " m\n"
          << "        time step " << dt0
          << " s (the smallest candidate; SPH CFL " << sph_prm.cfl_number
          << "), end time " << run_prm.end_time << " s (about "
          << static_cast<long>(std::ceil(run_prm.end_time / dt0)) << " steps), "
          << n_threads << " thread(s)\n"
          << step->describe() << std::flush;
    }



    template <int dim>
    void
    Simulation<dim>::write_row(const unsigned long n, const double dt)
    {
      const auto  d   = solver->diagnostics();
      TimeSeries &row = *csv;
      row.add("step", static_cast<long long>(n));
      row.add("time_s", step->time());
      row.add("dt_s", dt);
      row.add("kinetic_energy_J", d.kinetic_energy);
      row.add("internal_energy_J", d.internal_energy);
      row.add("total_energy_J", d.total_energy);
      for (int k = 0; k < dim; ++k)
        row.add(std::string("momentum_") + char('x' + k) + "_kg_m_per_s",
                d.momentum[k]);
      // Failed material: volume of the particles fully damaged or cracked
      // (material::failed; m^3, in 2D per metre of thickness).
      std::vector<double> damaged{0.0};
      for (unsigned int i = 0; i < particles.n_owned; ++i)
        if (material::failed(particles.damage[i], particles.tensile_damage[i]))
          damaged[0] += particles.m[i] / particles.rho[i];
      ranks.sum(damaged);
      row.add("damaged_volume_m3", damaged[0]);
      for (int k = (dim == 2 ? 2 : 0); k < 3; ++k)
        row.add(std::string("angular_momentum_") + char('x' + k)
                  + "_kg_m2_per_s",
                d.angular_momentum[k]);
      // Energy taken out by absorbing faces (included in total_energy_J).
      row.add("absorbed_energy_J", d.absorbed_energy);
      step->add_series(row, d);
      if (ranks.n_ranks() == 1 || !scene->series_use_particles())
        scene->add_series(row, particles);
      else
        {
          const auto &whole = whole_glass();
          if (ranks.is_root())
            scene->add_series(row, whole);
        }
      row.end_row();
    }



    template <int dim>
    void
    Simulation<dim>::write_frames(const double t)
    {
      // HDF5 frames on several ranks: each writes its part into the file;
      // otherwise rank 0 writes the whole glass.
      ++frames_written;
      if (vtu->parallel())
        vtu->write(particles, t);
      else
        {
          const auto &whole = whole_glass();
          if (ranks.is_root())
            vtu->write(whole, t);
        }
      if (!ranks.is_root())
        return;
      const fem::Impactor<dim> *body = scene->impactor();
      if (!body)
        return;
      std::ostringstream name;
      name << "impactor_" << std::setw(5) << std::setfill('0')
           << impactor_frames.size() << ".vtu";
      body->write_vtu(run_prm.output_dir + "/" + name.str());
      impactor_frames.emplace_back(t, name.str());
      write_file(run_prm.output_dir + "/impactor.pvd", [&](std::ostream &out) {
        dealii::DataOutBase::write_pvd_record(out, impactor_frames);
      });
    }



    template <int dim>
    void
    Simulation<dim>::report_progress(const unsigned long n, const double dt)
    {
      if (options.quiet || run_prm.progress_every <= 0)
        return;
      const auto   now = Clock::now();
      const double since
        = std::chrono::duration<double>(now - last_report).count();
      if (since < run_prm.progress_every)
        return;
      last_report          = now;
      const double elapsed = std::chrono::duration<double>(now - wall0).count();
      const double frac    = step->time() / run_prm.end_time;
      log << "  step " << std::setw(8) << n << "  t = " << std::scientific
          << std::setprecision(4) << step->time() << " s  dt = " << dt << " s  "
          << std::fixed << std::setprecision(1) << 100 * frac << "%  ETA "
          << format_seconds(elapsed * (1 - frac) / std::max(frac, 1e-9))
          << std::defaultfloat << "\n"
          << std::flush;
    }



    template <int dim>
    Summary
    Simulation<dim>::summarise(const unsigned long n,
                               const double        wall,
                               const bool          complete)
    {
      const auto   d1 = solver->diagnostics();
      const double t  = step->time();
      Summary      summary;
      summary.set("scene", run_prm.scene_name);
      summary.set("dimension", static_cast<long long>(dim));
      summary.set("geometry", run_prm.geometry);
      summary.set("material", material->name());
      summary.set("n_particles", static_cast<long long>(ranks.n_global()));
      summary.set("n_ghost_particles",
                  static_cast<long long>(ranks.sum(
                    static_cast<unsigned long long>(particles.n_ghost()))));
      summary.set("n_steps", static_cast<long long>(n));
      summary.set("simulated_time_s", t);
      summary.set("end_time_s", run_prm.end_time);
      summary.set("wall_time_s", wall);
      summary.set("particle_steps_per_second",
                  wall > 0 ? ranks.n_global() * double(n) / wall : 0.0);
      summary.set("wall_time_per_simulated_second_s", t > 0 ? wall / t : 0.0);
      summary.set("threads", static_cast<long long>(n_threads));
      summary.set("mpi_ranks", static_cast<long long>(ranks.n_ranks()));
      summary.set("particle_spacing_m", sph_prm.spacing);
      material->describe(summary,
                         std::pow(sph_prm.spacing, 3),
                         2 * sph_prm.smoothing_length());
      summary.set("smoothing_length_m", sph_prm.smoothing_length());
      if (const double l = material->damage_length(); l > 0)
        {
          summary.set("damage_length_m", l);
          summary.set("damage_length_spacings", l / sph_prm.spacing);
          if (!damage_length_warning().empty())
            summary.set("warning_damage_length", damage_length_warning());
        }
      summary.set("cfl_number", sph_prm.cfl_number);
      summary.set("time_step_initial_s", dt0);
      summary.set("time_step_min_s", dt_min);
      summary.set("time_step_max_s", dt_max);
      summary.set("neighbour_list_builds", solver->neighbors().n_builds());
      summary.set("neighbour_pairs",
                  static_cast<long long>(
                    ranks.sum(static_cast<unsigned long long>(
                      solver->neighbors().n_pairs()))));
      summary.set("initial_total_energy_J", d0.total_energy);
      summary.set("final_total_energy_J", d1.total_energy);
      summary.set("absorbed_energy_J", d1.absorbed_energy);
      summary.set("final_kinetic_energy_J", d1.kinetic_energy);
      summary.set("final_internal_energy_J", d1.internal_energy);
      const double e_scale
        = std::max(std::abs(d0.total_energy), d0.kinetic_energy);
      summary.set("energy_drift_relative",
                  e_scale > 0 ? (d1.total_energy - d0.total_energy) / e_scale :
                                0.0);
      // Glass at rest has no momentum scale of its own: a contact run
      // measures the glass's momentum change against the impactor's.
      const double p_scale = std::max(
        {d0.momentum_scale, step->initial_impactor_momentum(), 1e-300});
      if (sph_prm.axisymmetric())
        {
          // Rings have momentum along the axis only (their radial sum is no
          // conserved quantity) and no angular momentum in the meridian.
          summary.set("momentum_change_relative",
                      std::abs(d1.momentum[1] - d0.momentum[1]) / p_scale);
        }
      else
        {
          const double dL = (d1.angular_momentum - d0.angular_momentum).norm();
          summary.set("momentum_change_relative",
                      (d1.momentum - d0.momentum).norm() / p_scale);
          summary.set("angular_momentum_change_kg_m2_per_s", dL);
          summary.set("angular_momentum_change_relative",
                      dL
                        / std::max({d0.angular_momentum_scale,
                                    step->initial_impactor_angular_scale(),
                                    1e-300}));
        }
      step->summarise(summary, d1);
      summary.set("output_directory", run_prm.output_dir);
      if (complete)
        {
          const auto &whole = whole_glass();
          if (ranks.is_root())
            scene->finish(whole, *material, summary);
        }
      return summary;
    }



    template <int dim>
    void
    Simulation<dim>::print_results(const Summary      &summary,
                                   const unsigned long n)
    {
      for (const auto &[k, v] : summary.entries())
        if (k.rfind("warning_", 0) == 0)
          log << "crater: warning: " << std::get<std::string>(v) << "\n";
      if (options.quiet)
        return;
      const std::string &dir = run_prm.output_dir;
      const std::string  stopped
        = summary.has("stopped_by") ?
            std::get<std::string>(summary.entries().at("stopped_by")) :
            std::string();
      log << "crater: done (status "
          << std::get<std::string>(summary.entries().at("status"))
          << (stopped.empty() ? "" : ", stopped by " + stopped) << "), " << n
          << " steps in " << format_seconds(summary.number("wall_time_s"))
          << " (" << std::setprecision(3)
          << summary.number("particle_steps_per_second")
          << " particle-steps/s)\n";
      if (options.verbose)
        {
          log << "Results:\n";
          for (const auto &[k, v] : summary.entries())
            {
              log << "  " << std::left << std::setw(38) << k << std::right;
              std::visit([&](const auto &x) { log << x; }, v);
              log << "\n";
            }
        }
      else
        {
          // The headline: what the scene's user came for; every figure is
          // in summary.json (and printed with --verbose).
          for (const auto &[label, text] : scene->headline(summary))
            log << "  " << std::left << std::setw(9) << label << std::right
                << text << "\n";
        }
      log << "  " << std::left << std::setw(9) << "files" << std::right << dir
          << "/: summary.json (every figure), time_series.csv, "
          << vtu->pvd_file().substr(dir.size() + 1)
          << (scene->impactor() ? ", impactor.pvd" : "") << " (ParaView)\n";
      if (scene->impactor())
        log << "  " << std::left << std::setw(9) << "pictures" << std::right
            << "scripts/report " << dir << " (PNG and report.md in " << dir
            << "/report)\n";
      log << std::flush;
    }
  } // namespace



  void
  declare_all_parameters(dealii::ParameterHandler &prm)
  {
    declare_entries<RunParameters>(prm, "Run");
    declare_entries<contact::GuardParameters>(prm, "Guards");
    sph::SolverParameters::declare_parameters(prm);
    contact::ContactParameters::declare_parameters(prm);
    material::declare_parameters(prm);
    scene::declare_parameters(prm);
  }



  Summary
  run_simulation(dealii::ParameterHandler &prm,
                 std::ostream             &log,
                 const RunOptions         &options)
  {
    RunParameters run;
    run.parse(prm);
    if (options.check_only)
      {
        Summary plan;
        plan.set("status", "checked");
        if (run.geometry != "3D")
          Simulation<2>(prm, log, options).print_plan();
        else
          Simulation<3>(prm, log, options).print_plan();
        log << "crater: the input is valid; nothing was written.\n";
        return plan;
      }
    if (run.geometry != "3D")
      return Simulation<2>(prm, log, options).run();
    return Simulation<3>(prm, log, options).run();
  }



  Summary
  run_file(const std::string                                      &file,
           const std::vector<std::pair<std::string, std::string>> &overrides,
           std::ostream                                           &log,
           const RunOptions                                       &options)
  {
    dealii::ParameterHandler prm;
    declare_all_parameters(prm);
    read_parameters(prm, file, overrides);
    return run_simulation(prm, log, options);
  }



  namespace
  {
    /**
     * An error that one rank alone may meet (rank 0's files, a failure in
     * one rank's part) leaves the others waiting in the step's messages:
     * on several ranks it ends them all, after the rank that met it has
     * said what it was. Input errors and guard stops are met by every rank
     * alike and end normally.
     */
    void
    end_all_ranks(const unsigned int n_ranks,
                  const int          code,
                  const bool         root,
                  std::ostream      &err,
                  const char        *what)
    {
      if (n_ranks < 2)
        return;
      if (!root)
        err << "crater: rank "
            << dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) << ": "
            << what << std::endl;
      MPI_Abort(MPI_COMM_WORLD, code);
    }
  } // namespace



  int
  run_application(const std::vector<std::string> &arguments,
                  std::ostream                   &out_all,
                  std::ostream                   &err_all)
  {
    // Under mpirun every rank runs the same problem on its part of the
    // glass; rank 0 alone speaks (every rank sees the same input errors).
    // (Only under MPI: a caller without MPI_Init, such as the fuzzer's child,
    // must not ask for the rank count.)
    const bool mpi = dealii::Utilities::MPI::job_supports_mpi();
    const auto n_ranks
      = mpi ? dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) : 1u;
    std::ostream silent(nullptr);
    const bool   root
      = !mpi || dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
    std::ostream              &out = root ? out_all : silent;
    std::ostream              &err = root ? err_all : silent;
    const IgnoreFileSizeSignal file_size_limit_fails_writes;
    try
      {
        const CommandLine        cl = parse_command_line(arguments);
        dealii::ParameterHandler prm;
        declare_all_parameters(prm);
        if (cl.action == CommandLine::Action::help)
          {
            out << usage_text();
            return 0;
          }
        if (cl.action == CommandLine::Action::import_keyword)
          {
            io::import_keyword_material(cl.parameter_file,
                                        cl.units,
                                        cl.mid,
                                        out);
            return 0;
          }
        if (cl.action == CommandLine::Action::print_parameters
            && cl.template_file)
          {
            prm.print_parameters(out, dealii::ParameterHandler::PRM);
            return 0;
          }
        if (cl.action == CommandLine::Action::print_parameters)
          {
            print_parameter_reference(prm, out);
            dealii::ParameterHandler point;
            material::declare_point_path_parameters(point);
            out << "\n# crater --material-point FILE.prm reads the Material "
                   "subsection above and:\n";
            print_parameter_reference(point, out);
            return 0;
          }
        auto overrides = cl.overrides;
        if (cl.action == CommandLine::Action::material_point)
          {
            if (n_ranks > 1)
              throw InputError("--material-point runs on one process; it "
                               "was started on "
                               + std::to_string(n_ranks) + " MPI ranks");
            if (!cl.output_directory.empty())
              overrides.emplace_back("Material point/Output directory",
                                     cl.output_directory);
            material::run_point_file(
              cl.parameter_file, overrides, out, false, cl.check_only);
            return 0;
          }
        if (!cl.output_directory.empty())
          overrides.emplace_back("Run/Output directory", cl.output_directory);
        read_parameters(prm, cl.parameter_file, overrides);
        RunOptions options;
        options.check_only        = cl.check_only;
        options.verbose           = cl.verbose;
        options.parameter_file    = cl.parameter_file;
        options.restart_directory = cl.restart_directory;
        StopOnSignal  stop;
        const Summary s      = run_simulation(prm, out, options);
        const auto    status = s.entries().find("status");
        if (status != s.entries().end()
            && std::get<std::string>(status->second) == "interrupted")
          {
            // The signal any rank saw (the summary's reason), not only ours.
            const auto reason = s.entries().find("status_reason");
            int        signal = SIGTERM;
            for (const int k : {SIGINT, SIGTERM, SIGHUP})
              if (reason != s.entries().end()
                  && std::get<std::string>(reason->second)
                         .rfind(signal_name(k), 0)
                       == 0)
                signal = k;
            err << "crater: interrupted by " << signal_name(signal)
                << "; what the run had is written (status interrupted)";
            // DIR/parameters.prm holds every entry as used (--set ones too),
            // so the hint resumes the same problem whatever the command was.
            const auto dir = s.entries().find("output_directory");
            if (dir != s.entries().end())
              {
                const std::string d = std::get<std::string>(dir->second);
                if (std::filesystem::exists(d + "/checkpoint.h5"))
                  err << "; resume with: crater " << d
                      << "/parameters.prm --restart " << d;
              }
            err << std::endl;
            return 128 + signal;
          }
        return 0;
      }
    catch (const RunFailed &e)
      {
        err << "crater: run failed: " << e.what() << std::endl;
        return 1;
      }
    catch (const OutputError &e)
      {
        err << "crater: output failed: " << e.what() << std::endl;
        end_all_ranks(n_ranks, 3, root, err_all, e.what());
        return 3;
      }
    catch (const InputError &e)
      {
        err << "crater: error: " << e.what() << std::endl;
        return 2;
      }
    catch (const std::exception &e)
      {
        err << "crater: run failed: " << e.what() << std::endl;
        end_all_ranks(n_ranks, 1, root, err_all, e.what());
        return 1;
      }
  }
} // namespace crater
