// Benchmark: run a parameter file (default prm/benchmarks/block_3d.prm) and
// print particle-steps per second and wall time per simulated second, for 1
// thread and for all threads, and the process's peak memory per particle. A
// benchmark, never a test: machines are noisy.
//
//   build/crater-benchmark-block [FILE.prm] [--set "S/E=v" ...]

#include <crater/app/driver.h>
#include <crater/base/input.h>

#include <deal.II/base/mpi.h>

#include <iomanip>
#include <iostream>
#include <omp.h>
#include <sstream>
#include <sys/resource.h>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  try
    {
      std::vector<std::string> args(argv + 1, argv + argc);
      std::string              file
        = std::string(CRATER_SOURCE_DIR) + "/prm/benchmarks/block_3d.prm";
      std::vector<std::pair<std::string, std::string>> overrides;
      for (std::size_t i = 0; i < args.size(); ++i)
        if (args[i] == "--set" && i + 1 < args.size())
          {
            const auto s  = args[++i];
            const auto eq = s.find('=');
            if (eq == std::string::npos)
              throw crater::InputError("bad --set '" + s + "'");
            overrides.emplace_back(s.substr(0, eq), s.substr(eq + 1));
          }
        else
          file = args[i];
      const int all = omp_get_max_threads();
      std::cout << "benchmark: " << file << "\n";
      for (const int threads : {1, all})
        {
          auto o = overrides;
          o.emplace_back("Run/Threads", std::to_string(threads));
          o.emplace_back("Run/Output directory", "output/benchmark");
          std::ostringstream log;
          crater::RunOptions quiet;
          quiet.quiet  = true;
          const auto s = crater::run_file(file, o, log, quiet);
          std::cout << std::setprecision(3) << "  threads " << threads
                    << ": particles " << s.number("n_particles") << ", steps "
                    << s.number("n_steps") << ", neighbour pairs per particle "
                    << s.number("neighbour_pairs") / s.number("n_particles")
                    << ", wall " << s.number("wall_time_s") << " s, "
                    << s.number("particle_steps_per_second")
                    << " particle-steps/s, "
                    << s.number("wall_time_per_simulated_second_s")
                    << " s wall per simulated s\n";
          // Peak resident memory of the process (KB on Linux) over the
          // particles: the run's storage, lists and work arrays, the output
          // frames' transient copies, plus the program itself; and the
          // resident memory after the last step (before the closing frame).
          struct rusage usage;
          getrusage(RUSAGE_SELF, &usage);
          std::cout << "  peak memory " << usage.ru_maxrss / 1024.0 << " MB, "
                    << 1024.0 * usage.ru_maxrss / s.number("n_particles")
                    << " bytes per particle; resident after the steps "
                    << s.number("resident_memory_MB") << " MB, "
                    << 1e6 * s.number("resident_memory_MB")
                         / s.number("n_particles")
                    << " bytes per particle\n";
          if (threads == all)
            break;
        }
      return 0;
    }
  catch (const std::exception &e)
    {
      std::cerr << "crater-benchmark-block: " << e.what() << std::endl;
      return 1;
    }
}
