#include <crater/app/driver.h>
#include <crater/app/simulation.h>
#include <crater/base/input.h>
#include <crater/base/output_files.h>
#include <crater/base/parameter_reference.h>
#include <crater/io/keyword.h>
#include <crater/material/point_driver.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <array>
#include <atomic>
#include <csignal>
#include <exception>
#include <filesystem>
#include <iostream>

namespace crater
{
  namespace app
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
        static constexpr std::array<int, 3> signals
          = {{SIGINT, SIGTERM, SIGHUP}};
        std::array<struct sigaction, 3> old = {};
      };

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

    } // namespace



    int
    stop_signal_received()
    {
      return stop_signal;
    }



    std::string
    signal_name(const int signal)
    {
      return signal == SIGINT ? "SIGINT" :
             signal == SIGHUP ? "SIGHUP" :
                                "SIGTERM";
    }
  } // namespace app

  using app::IgnoreFileSizeSignal;
  using app::RunParameters;
  using app::signal_name;
  using app::Simulation;
  using app::StopOnSignal;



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



  namespace
  {
    /**
     * The actions that are not a run (--help, --import-keyword,
     * --print-parameters, --material-point): true if @p cl asked for one,
     * which is then done.
     */
    bool
    run_other_action(const CommandLine        &cl,
                     dealii::ParameterHandler &prm,
                     const unsigned int        n_ranks,
                     std::ostream             &out)
    {
      switch (cl.action)
        {
          case CommandLine::Action::help:
            out << usage_text();
            return true;
          case CommandLine::Action::import_keyword:
            io::import_keyword_material(cl.parameter_file,
                                        cl.units,
                                        cl.mid,
                                        out);
            return true;
          case CommandLine::Action::print_parameters:
            if (cl.template_file)
              prm.print_parameters(out, dealii::ParameterHandler::PRM);
            else
              {
                print_parameter_reference(prm, out);
                dealii::ParameterHandler point;
                material::declare_point_path_parameters(point);
                out << "\n# crater --material-point FILE.prm reads the "
                       "Material subsection above and:\n";
                print_parameter_reference(point, out);
              }
            return true;
            case CommandLine::Action::material_point: {
              if (n_ranks > 1)
                throw InputError("--material-point runs on one process; it "
                                 "was started on "
                                 + std::to_string(n_ranks) + " MPI ranks");
              auto overrides = cl.overrides;
              if (!cl.output_directory.empty())
                overrides.emplace_back("Material point/Output directory",
                                       cl.output_directory);
              material::run_point_file(
                cl.parameter_file, overrides, out, false, cl.check_only);
              return true;
            }
          case CommandLine::Action::run:
            return false;
        }
      return false;
    }



    /**
     * The exit code of a finished run: 0, or 128 + the signal that
     * interrupted it (any rank's: the summary's reason), after saying how
     * to resume.
     */
    int
    exit_code(const Summary &s, std::ostream &err)
    {
      const auto status = s.entries().find("status");
      if (status == s.entries().end()
          || std::get<std::string>(status->second) != "interrupted")
        return 0;
      const auto reason = s.entries().find("status_reason");
      int        signal = SIGTERM;
      for (const int k : {SIGINT, SIGTERM, SIGHUP})
        if (reason != s.entries().end()
            && std::get<std::string>(reason->second).rfind(signal_name(k), 0)
                 == 0)
          signal = k;
      err << "crater: interrupted by " << signal_name(signal)
          << "; what the run had is written (status interrupted)";
      // DIR/parameters.prm holds every entry as used (--set ones too), so
      // the hint resumes the same problem whatever the command was.
      const auto dir = s.entries().find("output_directory");
      if (dir != s.entries().end())
        {
          const std::string d = std::get<std::string>(dir->second);
          if (std::filesystem::exists(d + "/checkpoint.h5"))
            err << "; resume with: crater " << d << "/parameters.prm --restart "
                << d;
        }
      err << std::endl;
      return 128 + signal;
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
        if (run_other_action(cl, prm, n_ranks, out))
          return 0;
        auto overrides = cl.overrides;
        if (!cl.output_directory.empty())
          overrides.emplace_back("Run/Output directory", cl.output_directory);
        read_parameters(prm, cl.parameter_file, overrides);
        RunOptions options;
        options.check_only        = cl.check_only;
        options.verbose           = cl.verbose;
        options.parameter_file    = cl.parameter_file;
        options.restart_directory = cl.restart_directory;
        StopOnSignal stop;
        return exit_code(run_simulation(prm, out, options), err);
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
