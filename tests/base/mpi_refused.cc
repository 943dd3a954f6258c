// More than one MPI rank is refused until a scene is divided among ranks
// (README, doc/robustness.md): under mpirun -np 2 every action that runs or
// checks a scene (a run, --check, --material-point) exits with 2, rank 0
// names the rank count and what to do, and nothing is written; --help still
// answers.

#include <crater/scene/driver.h>

#include <deal.II/base/mpi.h>

#include <filesystem>
#include <sstream>

#include "../tests.h"

using namespace crater_tests;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool                               root
    = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  const std::string dir
    = "mpi_run_"
      + std::to_string(
        dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD));
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases
    = {{"a run", {prm_file("quickstart.prm"), "--output", dir}},
       {"--check", {prm_file("quickstart.prm"), "--check"}},
       {"--material-point",
        {"--material-point",
         prm_file("verification/jh2/uniaxial_strain.prm"),
         "--output",
         dir}}};
  for (const auto &[what, args] : cases)
    {
      std::ostringstream out, err;
      const int          code  = crater::run_application(args, out, err);
      const std::string  e     = err.str();
      const bool         named = root ?
                                   e.find("2 MPI ranks") != std::string::npos
                             && e.find("mpirun -np 1") != std::string::npos :
                                   e.empty();
      if (root)
        check(what
                + ": exit 2, rank 0 names the ranks and the remedy, "
                  "nothing written",
              code == 2 && named && !std::filesystem::exists(dir),
              "exit " + std::to_string(code) + ": " + e);
    }
  std::ostringstream out, err;
  const int          code = crater::run_application({"--help"}, out, err);
  if (root)
    check("--help still answers", code == 0 && !out.str().empty());
  return root ? finish() : 0;
}
