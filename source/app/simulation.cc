#include <crater/app/simulation.h>
#include <crater/base/input.h>
#include <crater/base/output_files.h>
#include <crater/fem/impactor.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <csignal>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <unistd.h>

namespace crater
{
  namespace app
  {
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
    } // namespace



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
      // Every check before a file is written, in the order a reader of
      // the input would make them.
      const StepInputs inputs = read_input(prm);
      refuse_unread_entries(prm);
      const std::vector<sph::Plane> planes = build_glass(prm);
      choose_threads();
      make_solver_and_step(planes, inputs);
      set_up_checkpoints(prm);
      check_plan();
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



    template <int dim>
    typename Simulation<dim>::StepInputs
    Simulation<dim>::read_input(dealii::ParameterHandler &prm)
    {
      run_prm.parse(prm);
      sph_prm.parse_parameters(prm);
      sph_prm.geometry = sph::geometry_from_name(run_prm.geometry);
      read_entries(prm, "Guards", guards);
      material = material::create(prm, log);
      scene    = scene::create<dim>(run_prm.scene_name, prm);
      StepInputs inputs;
      inputs.contact.parse_parameters(prm);
      prm.enter_subsection("Impactor");
      inputs.impactor_safety = prm.get_double("Time step safety");
      prm.leave_subsection();
      scene->adjust_parameters(sph_prm, *material);
      return inputs;
    }



    template <int dim>
    void
    Simulation<dim>::refuse_unread_entries(const dealii::ParameterHandler &prm)
    {
      // A value in a subsection this run does not read would be ignored
      // silently: refuse it.
      for (const auto &section : scene::unread_subsections(run_prm.scene_name))
        require_defaults(prm,
                         section,
                         "the " + run_prm.scene_name
                           + " scene does not read "
                             "the "
                           + section + " subsection");
      const std::string model
        = prm.get(std::vector<std::string>{"Material"}, "Model");
      const std::string tensile
        = prm.get(std::vector<std::string>{"Material"}, "Tensile failure");
      if (model != "JH-2")
        require_defaults(prm, "Material/JH-2", "Material/Model is " + model);
      // The measured glass has its own density, moduli and flaws.
      if (model != "K9")
        require_defaults(prm, "Material/K9", "Material/Model is " + model);
      else
        {
          for (const std::string entry :
               {"Density", "Young's modulus", "Poisson's ratio"})
            require_defaults(prm,
                             "Material/" + entry,
                             "Material/Model is K9, whose constants are "
                             "Material/K9/"
                               + entry);
          if (tensile != "model")
            require_defaults(prm,
                             "Material/K9/Flaws",
                             "Material/Tensile failure is " + tensile
                               + " (the K9 glass's own flaws act with "
                                 "'model')");
        }
      if (tensile != "flaws")
        require_defaults(prm,
                         "Material/Flaws",
                         "Material/Tensile failure is " + tensile);
    }



    template <int dim>
    std::vector<sph::Plane>
    Simulation<dim>::build_glass(const dealii::ParameterHandler &prm)
    {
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
      return planes;
    }



    template <int dim>
    void
    Simulation<dim>::choose_threads()
    {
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
    }



    template <int dim>
    void
    Simulation<dim>::make_solver_and_step(const std::vector<sph::Plane> &planes,
                                          const StepInputs              &inputs)
    {
      solver
        = std::make_unique<sph::Solver<dim>>(sph_prm,
                                             *material,
                                             particles,
                                             sph::SymmetryPlanes<dim>(planes),
                                             &ranks);
      solver->initialise();
      // A stream's active zone for its first impact (a resumed run's
      // comes with its checkpoint).
      apply_active_zone();
      if (!damage_length_warning().empty() && !options.quiet)
        log << "crater: warning: " << damage_length_warning() << "\n";
      step
        = std::make_unique<contact::CoupledStep<dim>>(*solver,
                                                      particles,
                                                      *material,
                                                      scene->impactor(),
                                                      inputs.contact,
                                                      inputs.impactor_safety);
      dt0 = dt_min = dt_max = step->stable_time_step();
      d0                    = solver->diagnostics();
    }



    template <int dim>
    void
    Simulation<dim>::apply_active_zone()
    {
      sph::Vec<dim>            lo, hi, source;
      const bool               zone = scene->active_zone(lo, hi, source);
      const std::vector<bool> *gone = scene->carried_off();
      const bool               any_gone
        = gone && std::find(gone->begin(), gone->end(), true) != gone->end();
      if (!zone && any_gone)
        {
          // Glass carried off and no zone: a zone of all the rest.
          lo     = sph::Vec<dim>::Constant(-INFINITY);
          hi     = sph::Vec<dim>::Constant(INFINITY);
          source = sph::Vec<dim>::Zero();
        }
      if (zone || any_gone)
        solver->set_active_zone(lo, hi, source, gone);
      else if (solver->has_active_zone())
        solver->clear_active_zone();
    }



    template <int dim>
    void
    Simulation<dim>::check_plan() const
    {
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
    }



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
                      "plate impact, impact and stream scenes are): run one "
                      "process (without mpirun) and set Run/Threads for the "
                      "cores");
          require(scene->carried_off() == nullptr,
                  "Stream/Carry off removed glass",
                  "true",
                  "removed glass is carried off on one process (it leaves "
                  "the neighbour lists as an active zone does), and this "
                  "run "
                    + ranks_text + ": run one process, or set it false");
          sph::Vec<dim> lo, hi, source;
          require(!scene->active_zone(lo, hi, source),
                  "Stream/Active zone size",
                  "> 0",
                  "the active zone steps on one process (its support and "
                  "cut faces are not divided among ranks), and this run "
                    + ranks_text
                    + ": run one process, or set it 0 to divide the whole "
                      "glass among the ranks");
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
      // The whole glass: a symmetry plane (or the axis of rings) halves
      // the modelled extent along its axis.
      sph::Vec<dim>       extent = (hi - lo).array() + sph_prm.spacing;
      std::array<bool, 3> mirrored{{false, false, false}};
      for (const auto &plane : planes)
        if (!mirrored[plane.axis])
          {
            extent[plane.axis] *= 2;
            mirrored[plane.axis] = true;
          }
      glass_extent_min        = extent.minCoeff();
      glass_extent_max        = extent.maxCoeff();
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
      start_output();
      std::string failure; // why the run stopped early ("" if it did not)
      while (!reached_end() && !reached_step_limit() && !scene->finished()
             && stop_requested() == 0)
        {
          failure = advance(timer);
          if (!failure.empty())
            break;
          report_progress(progress.n, progress.dt);
        }
      return finish(failure);
    }



    template <int dim>
    void
    Simulation<dim>::observe(const double dt)
    {
      if (ranks.n_ranks() == 1)
        scene->observe(step->time(), particles);
      else if (ranks.broadcast(scene->observes(step->time())))
        {
          // A scene that decides from the glass what the run does next
          // decides on every rank, from the same whole glass.
          const bool  everywhere = scene->decides_from_glass();
          const auto &whole      = whole_glass(everywhere);
          if (everywhere || ranks.is_root())
            scene->observe(step->time(), whole);
        }
      if (fem::Impactor<dim> *body = scene->impactor())
        scene->observe_contact(step->time(),
                               dt,
                               step->contact_result(),
                               body->state(false));
    }



    template <int dim>
    void
    Simulation<dim>::start_output()
    {
      vtu = std::make_unique<io::ParticleOutput<dim>>(run_prm.output_dir,
                                                      "particles",
                                                      run_prm.output_format
                                                        == "hdf5",
                                                      &ranks);
      csv = ranks.is_root() ? std::make_unique<TimeSeries>(
              run_prm.output_dir + "/time_series.csv") :
                              std::make_unique<TimeSeries>();
      Progress &at = progress;
      if (options.restart_directory.empty())
        {
          observe(0.0);
          write_row(0, dt0);
          write_frames(0.0);
          at.dt = dt0;
          at.next_output
            = run_prm.out_every > 0 ? run_prm.out_every : 2 * run_prm.end_time;
        }
      else
        {
          csv->resume(restart_series);
          vtu->resume(restart_particle_frames);
          frames_written = restart_particle_frames.size();
          // Without an output interval the last frame is due at the end,
          // and the end may have moved.
          if (run_prm.out_every == 0)
            at.next_output = 2 * run_prm.end_time;
        }
    }



    template <int dim>
    std::string
    Simulation<dim>::advance(dealii::TimerOutput &timer)
    {
      Progress   &at = progress;
      std::string failure;
      {
        dealii::TimerOutput::Scope t(timer, "SPH step");
        failure = take_step(run_prm.end_time, at.dt);
        if (!failure.empty())
          return failure;
        ++at.n;
        dt_min = std::min(dt_min, at.dt);
        dt_max = std::max(dt_max, at.dt);
        // The guards run before anything reads the new state.
        failure = step->check(guards);
        if (!failure.empty())
          return failure;
      }
      {
        dealii::TimerOutput::Scope t(timer, "analysis and output");
        observe(at.dt);
        if (scene->wants_next_impactor())
          {
            failure = step->replace_impactor([&] {
              scene->next_impactor(whole_glass(true));
              apply_active_zone();
              return scene->impactor();
            });
            if (!failure.empty())
              return failure;
          }
        if (at.n % run_prm.csv_every == 0)
          {
            write_row(at.n, at.dt);
            at.last_row = at.n;
            failure     = energy_check();
            if (!failure.empty())
              return failure;
          }
        if (step->time() >= at.next_output * (1 - 1e-12))
          {
            write_frames(step->time());
            at.last_frame = step->time();
            at.next_output += run_prm.out_every;
          }
      }
      if (checkpoint_due(at.n))
        {
          dealii::TimerOutput::Scope c(timer, "checkpoint");
          write_checkpoint(csv->text());
        }
      return "";
    }



    template <int dim>
    typename Simulation<dim>::Stop
    Simulation<dim>::stop_reason(const std::string &failure,
                                 const int          signal) const
    {
      // Decided once: a signal that came after the last step does not make
      // a finished run "interrupted".
      if (!failure.empty())
        return Stop::failure;
      if (signal != 0 && !reached_end() && !scene->finished()
          && !reached_step_limit())
        return Stop::signal;
      return reached_end()     ? Stop::end_time :
             scene->finished() ? Stop::scene :
                                 Stop::step_limit;
    }



    template <int dim>
    Summary
    Simulation<dim>::finish(std::string failure)
    {
      Progress &at = progress;
      // The memory the state and its work arrays hold, before the closing
      // frame's transient copies.
      const unsigned long long resident = ranks.sum(resident_bytes());
      // Stopped by a signal: the state after the last whole step, before
      // the closing row and frame below (a resumed run must not repeat
      // them), so that it goes on as if never stopped.
      const int signal = stop_requested();
      if (signal != 0 && failure.empty() && scene->can_checkpoint()
          && !reached_end() && !scene->finished())
        write_checkpoint(csv->text());
      if (at.last_row != static_cast<long>(at.n))
        write_row(at.n, at.dt);
      if (failure.empty())
        failure = energy_check(); // the final energy too
      const Stop stop = stop_reason(failure, signal);
      // What the run has: the last row (above) and frame (at a failure, the
      // state that tripped the guard; the frames before it are the good
      // ones). last_frame is a copy of step->time() taken when a frame was
      // written: equal bits mean this state's frame exists (no computed
      // times are compared).
      const bool frame_of_this_state = at.last_frame == step->time();
      if (!frame_of_this_state
          && (frames_written < 2 || run_prm.out_every == 0
              || stop == Stop::failure || stop == Stop::signal))
        write_frames(step->time());
      csv->close();

      const double wall
        = at.earlier_wall
          + std::chrono::duration<double>(Clock::now() - wall0).count();
      Summary summary = summarise(at.n, wall, failure.empty());
      if (resident > 0)
        summary.set("resident_memory_MB", resident / 1e6);
      summary.set("status",
                  stop == Stop::failure ? "failed" :
                  stop == Stop::signal  ? "interrupted" :
                                          "completed");
      if (stop == Stop::failure)
        summary.set("status_reason", failure);
      else if (stop == Stop::signal)
        summary.set("status_reason",
                    signal_name(signal) + " at step " + std::to_string(at.n));
      else
        summary.set("stopped_by",
                    stop == Stop::end_time ? "Run/End time" :
                    stop == Stop::scene    ? "the scene (its event is over)" :
                                             "Run/Maximum steps");
      if (ranks.is_root())
        summary.write(run_prm.output_dir + "/summary.json");
      if (stop == Stop::failure)
        throw RunFailed("step " + std::to_string(at.n) + ": " + failure
                        + "; the last frame and summary.json (status failed) "
                          "are in "
                        + run_prm.output_dir);
      print_results(summary, at.n);
      return summary;
    }



    template <int dim>
    const sph::ParticleStorage<dim> &
    Simulation<dim>::whole_glass(const bool every_rank)
    {
      if (ranks.n_ranks() == 1)
        return particles;
      ranks.gather(particles, gathered, every_rank);
      return gathered;
    }



    template <int dim>
    int
    Simulation<dim>::stop_requested() const
    {
      // A signal reaches the ranks at different steps: all stop at the
      // first step after any saw one.
      return ranks.n_ranks() == 1 ?
               stop_signal_received() :
               static_cast<int>(ranks.max(double(stop_signal_received())));
    }



    template class Simulation<2>;
    template class Simulation<3>;
  } // namespace app
} // namespace crater
