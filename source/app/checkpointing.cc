#include <crater/app/simulation.h>
#include <crater/base/checkpoint.h>
#include <crater/base/input.h>
#include <crater/base/output_files.h>
#include <crater/fem/impactor.h>

#include <algorithm>
#include <sstream>

namespace crater
{
  namespace app
  {
    namespace
    {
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
      // The scene first: a stream rebuilds the impactor of the impact under
      // way (its diameter), whose state the step then reads.
      scene->load(c);
      if (scene->impactor())
        step->rebind_impactor(scene->impactor());
      step->load(c);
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



    template void
    Simulation<2>::set_up_checkpoints(const dealii::ParameterHandler &);
    template bool
    Simulation<2>::checkpoint_due(unsigned long);
    template std::string
    Simulation<2>::result_parameters(const dealii::ParameterHandler &) const;
    template void
    Simulation<2>::write_checkpoint(const std::string &);
    template void
    Simulation<2>::read_checkpoint();
    template void
    Simulation<3>::set_up_checkpoints(const dealii::ParameterHandler &);
    template bool
    Simulation<3>::checkpoint_due(unsigned long);
    template std::string
    Simulation<3>::result_parameters(const dealii::ParameterHandler &) const;
    template void
    Simulation<3>::write_checkpoint(const std::string &);
    template void
    Simulation<3>::read_checkpoint();
  } // namespace app
} // namespace crater
