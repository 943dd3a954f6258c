// What runs on several MPI ranks and what is refused (README, doc/parallel.md):
// under mpirun -np 2 the block, plate impact, impact and stream scenes
// divide their glass among the ranks (tests/mpi/ranks checks the numbers);
// a scene that is not divided, a stream's active zone or carrying off of
// removed glass, nonlocal damage and --material-point exit with 2 before
// anything is written, rank 0 naming the entry and the remedy and the other
// ranks silent; --help still answers.

#include <crater/app/driver.h>

#include <deal.II/base/mpi.h>

#include <filesystem>
#include <fstream>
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
  // Nothing of an earlier run of this test (its directory is reused).
  std::filesystem::remove_all(dir);
  if (root)
    std::filesystem::remove_all("mpi_block");
  MPI_Barrier(MPI_COMM_WORLD);
  struct Case
  {
    std::string              what;
    std::vector<std::string> args;
    std::vector<std::string> named; //< in rank 0's message
  };
  const std::string       quickstart = prm_file("quickstart.prm");
  const std::vector<Case> cases      = {
         {"a scene not divided among ranks",
          {prm_file("verification/oscillating_plate.prm"), "--output", dir},
          {"Run/Scene", "not divided among MPI ranks", "one process"}},
         {"--check of it",
          {prm_file("verification/oscillating_plate.prm"), "--check"},
          {"Run/Scene", "one process"}},
         {"an active zone",
          {prm_file("stream/k9_plane_strain.prm"),
           "--set",
           "Stream/Active zone size=8",
           "--output",
           dir},
          {"Stream/Active zone size", "one process"}},
         {"a stream carrying removed glass off",
          {prm_file("stream/k9_plane_strain.prm"),
           "--set",
           "Stream/Carry off removed glass=true",
           "--output",
           dir},
          {"Stream/Carry off removed glass", "one process"}},
         {"nonlocal damage",
          {quickstart, "--set", "Material/JH-2/Damage length=2e-6", "--output", dir},
          {"Material/JH-2/Damage length", "one process"}},
         {"--material-point",
          {"--material-point",
           prm_file("verification/jh2/uniaxial_strain.prm"),
           "--output",
           dir},
          {"2 MPI ranks", "one process"}}};
  for (const auto &[what, args, named] : cases)
    {
      std::ostringstream out, err;
      const int          code = crater::run_application(args, out, err);
      const std::string  e    = err.str();
      bool               said = true;
      for (const auto &n : named)
        said = said && e.find(n) != std::string::npos;
      if (!root)
        said = e.empty() && out.str().empty();
      if (root)
        check(what
                + ": exit 2, rank 0 names the entry and the remedy, nothing "
                  "written",
              code == 2 && said && !std::filesystem::exists(dir),
              "exit " + std::to_string(code) + ": " + e);
    }
  // A divided scene runs, and rank 0 alone writes.
  {
    std::ostringstream out, err;
    const int          code = crater::run_application(
      {prm_file("verification/free_block.prm"), "--output", "mpi_block"},
      out,
      err);
    std::ifstream     in("mpi_block/summary.json");
    std::stringstream summary;
    summary << in.rdbuf();
    if (root)
      check("the free block runs on 2 ranks (exit 0, summary.json says "
            "mpi_ranks 2), no file of the other rank's",
            code == 0
              && summary.str().find("\"mpi_ranks\": 2") != std::string::npos
              && !std::filesystem::exists("mpi_run_1"),
            "exit " + std::to_string(code) + ": " + err.str());
  }
  std::ostringstream out, err;
  const int          code = crater::run_application({"--help"}, out, err);
  if (root)
    check("--help still answers", code == 0 && !out.str().empty());
  return root ? finish() : 0;
}
