// Every run ends with a status in summary.json and honest files:
// - completed: status "completed", time_series.csv renamed from its .part;
// - a guard's stop (energy growth on an unstable penalty, a penetration
//   deeper than the limit): exit 1, status "failed" with the reason, the
//   last frame and the time series written;
// - SIGTERM during a run: exit 143, status "interrupted", complete rows;
// - a reused directory keeps no file of the earlier run (and nothing that
//   is not crater's is touched);
// - SIGHUP: exit 129, status interrupted;
// - a material point whose stress turns non-finite: exit 1, status failed;
//   --check with --material-point writes nothing; --print-parameters prm
//   reads back;
// - a write error (file size limit, as a full disk; SIGXFSZ at its
//   default): exit 3, the message names the file, and no result file is
//   left half-written: VTU and HDF5 frames, and a checkpoint (the HDF5 cases
//   ended in a crash in MPI_Finalize before).

#include <crater/app/driver.h>
#include <crater/sph/lattice.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <omp.h>
#include <sstream>
#include <sys/resource.h>
#include <thread>
#include <unistd.h>

#include "../tests.h"

using namespace crater_tests;
namespace fs = std::filesystem;

namespace
{
  struct Result
  {
    int            code;
    std::string    err;
    nlohmann::json summary;
  };

  Result
  run(const std::string       &prm,
      const std::string       &dir,
      std::vector<std::string> set)
  {
    std::vector<std::string> args = {prm_file(prm), "--output", dir};
    for (const auto &s : set)
      {
        args.push_back("--set");
        args.push_back(s);
      }
    args.push_back("--set");
    args.push_back("Run/Progress interval=0");
    std::ostringstream out, err;
    Result        r{crater::run_application(args, out, err), err.str(), {}};
    std::ifstream in(dir + "/summary.json");
    if (in)
      r.summary = nlohmann::json::parse(in);
    std::cout << dir << ": exit " << r.code << " " << r.err;
    return r;
  }

  std::string
  status(const Result &r)
  {
    return r.summary.contains("status") ?
             r.summary["status"].get<std::string>() :
             "(none)";
  }

  bool
  has(const std::string &text, const std::string &word)
  {
    return text.find(word) != std::string::npos;
  }

  /** Every row of DIR/time_series.csv has the header's number of fields. */
  bool
  complete_rows(const std::string &file, unsigned int &rows)
  {
    std::ifstream in(file);
    std::string   line;
    rows = 0;
    if (!std::getline(in, line))
      return false;
    const auto fields = std::count(line.begin(), line.end(), ',');
    while (std::getline(in, line))
      {
        if (std::count(line.begin(), line.end(), ',') != fields)
          return false;
        ++rows;
      }
    return rows > 0;
  }

  unsigned int
  count_files(const std::string &dir, const std::string &suffix)
  {
    unsigned int n = 0;
    for (const auto &f : fs::directory_iterator(dir))
      if (has(f.path().filename().string(), suffix))
        ++n;
    return n;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::string              block = "verification/free_block.prm";
  const std::string              hertz = "verification/hertz_rigid.prm";
  const std::vector<std::string> coarse_hertz
    = {"Impact/Particles per contact radius=3", "Impact/Automatic size=5"};

  {
    // A run puts back what it changes in the process: OpenMP's thread
    // count, the lattice's particle limit (they leaked into later runs).
    const int threads = omp_get_max_threads();
    run(block, "one_thread", {"Run/Threads=1", "Run/Maximum steps=2"});
    run(block, "few_particles", {"Run/Maximum particles=10"});
    bool limit_back = true;
    try
      {
        crater::sph::check_particle_count(1e6, 3);
      }
    catch (...)
      {
        limit_back = false;
      }
    check("a run restores the thread count and the particle limit",
          omp_get_max_threads() == threads && limit_back,
          std::to_string(omp_get_max_threads()) + " threads, before "
            + std::to_string(threads));
  }
  {
    const Result r    = run(block, "completed", {});
    unsigned int rows = 0;
    check("completed: exit 0, status completed",
          r.code == 0 && status(r) == "completed");
    check("completed: time_series.csv complete, no .part file left",
          complete_rows("completed/time_series.csv", rows)
            && count_files("completed", ".part") == 0);
  }
  {
    auto set = coarse_hertz;
    set.insert(set.end(),
               {"Contact/Penalty scale=200",
                "Contact/Stiffness above the step limit=ignore"});
    const Result r    = run(hertz, "energy_guard", set);
    unsigned int rows = 0;
    check("unstable penalty: exit 1, status failed",
          r.code == 1 && status(r) == "failed");
    check("unstable penalty: the reason names the energy growth limit",
          has(r.summary.value("status_reason", ""), "Energy growth limit")
            && has(r.err, "Energy growth limit"));
    check("unstable penalty: last frame and time series written",
          count_files("energy_guard", "particles_") >= 2
            && complete_rows("energy_guard/time_series.csv", rows));
  }
  {
    auto set = coarse_hertz;
    set.insert(set.end(),
               {"Contact/Penalty scale=0.01", "Guards/Penetration limit=0.5"});
    const Result r = run(hertz, "penetration_guard", set);
    check("soft penalty, limit 0.5 thickness: stopped with the reason",
          r.code == 1 && status(r) == "failed"
            && has(r.summary.value("status_reason", ""), "Penetration limit"),
          r.summary.value("status_reason", ""));
  }
  {
    // SIGTERM half a second into a run of a few seconds.
    std::thread  killer([] {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      kill(getpid(), SIGTERM);
    });
    const Result r = run("quickstart.prm", "interrupted", {"Run/Threads=1"});
    killer.join();
    unsigned int rows = 0;
    check("SIGTERM: exit 143, status interrupted",
          r.code == 128 + SIGTERM && status(r) == "interrupted");
    check("SIGTERM: time series of complete rows, a final frame, no .part",
          complete_rows("interrupted/time_series.csv", rows)
            && count_files("interrupted", "particles_") >= 2
            && count_files("interrupted", ".part") == 0);
  }
  {
    // A directory that held an impact run with many frames, and a note.
    run("quickstart.prm",
        "reused",
        {"Run/Maximum steps=40", "Run/Output interval=2e-10"});
    std::ofstream("reused/notes.txt") << "mine\n";
    const unsigned int before = count_files("reused", ".vtu");
    const Result       r      = run(block, "reused", {});
    check("reused directory: the earlier run's files are gone",
          r.code == 0 && !fs::exists("reused/impactor.pvd")
            && count_files("reused", "impactor_") == 0
            && count_files("reused", ".vtu") == 2,
          std::to_string(before) + " frames before");
    check("reused directory: a file that is not crater's stays",
          fs::exists("reused/notes.txt"));
  }
  {
    // SIGHUP (a closed terminal, a batch system's hang-up) as SIGTERM.
    std::thread  killer([] {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      kill(getpid(), SIGHUP);
    });
    const Result r = run("quickstart.prm", "hung_up", {"Run/Threads=1"});
    killer.join();
    check("SIGHUP: exit 129, status interrupted, the reason names SIGHUP",
          r.code == 128 + SIGHUP && status(r) == "interrupted"
            && r.summary.value("status_reason", "").rfind("SIGHUP", 0) == 0,
          r.summary.value("status_reason", ""));
  }
  {
    // The material point: a strain rate of 1e308 turns the stress
    // non-finite in the first step (it reported "completed" with NaN rows).
    std::ofstream("point.prm") << "subsection Material point\n"
                                  "  set Path = uniaxial strain\n"
                                  "  set Peak strain = 0.3\n"
                                  "  set Strain rate = 1e308\n"
                                  "  set Output directory = point_nan\n"
                                  "end\n";
    std::ostringstream out, err;
    const int          code
      = crater::run_application({"--material-point", "point.prm"}, out, err);
    std::ifstream  in("point_nan/summary.json");
    nlohmann::json summary;
    if (in)
      summary = nlohmann::json::parse(in);
    check("material point, non-finite stress: exit 1, status failed",
          code == 1 && summary.value("status", "") == "failed"
            && has(err.str(), "non-finite"),
          err.str());
    std::ostringstream out2, err2;
    const int          checked = crater::run_application(
      {"--material-point", "point.prm", "--check", "--output", "point_check"},
      out2,
      err2);
    check("material point, --check: exit 0, nothing written",
          checked == 0 && !fs::exists("point_check")
            && has(out2.str(), "nothing was written"),
          err2.str());
  }
  {
    // --print-parameters prm: a parameter file that crater reads back.
    std::ostringstream text, err;
    crater::run_application({"--print-parameters", "prm"}, text, err);
    std::ofstream("template.prm") << text.str();
    std::ostringstream out2, err2;
    const int          code
      = crater::run_application({"template.prm", "--check"}, out2, err2);
    check("--print-parameters prm reads back as a valid input",
          code == 0 && has(text.str(), "subsection Run"),
          err2.str());
  }
  // A full disk, played by a file size limit (writes fail with EFBIG as
  // they would with ENOSPC). SIGXFSZ is left at its default, which kills
  // the process unless crater ignores it while it runs.
  std::signal(SIGXFSZ, SIG_DFL);
  struct rlimit old;
  getrlimit(RLIMIT_FSIZE, &old);
  const auto limited_run = [&](const std::string              &prm,
                               const std::string              &dir,
                               const std::vector<std::string> &set,
                               const unsigned int              kilobytes) {
    struct rlimit small = old;
    small.rlim_cur      = kilobytes * 1024;
    setrlimit(RLIMIT_FSIZE, &small);
    const Result r = run(prm, dir, set);
    setrlimit(RLIMIT_FSIZE, &old);
    return r;
  };
  {
    // 40 KB: parameters.prm (31 KB) and the first frame (14 KB) fit, the
    // last frame (44 KB) not.
    const Result     r = limited_run(block, "disk_full", {}, 40);
    struct sigaction now;
    sigaction(SIGXFSZ, nullptr, &now);
    check("disk full: exit 3, the message names the file",
          r.code == 3 && has(r.err, "output failed")
            && has(r.err, "disk_full/particles_00001.vtu"),
          r.err);
    check("file size limit: no SIGXFSZ, and its disposition restored after",
          now.sa_handler == SIG_DFL);
    bool whole = true;
    for (const auto &f : fs::directory_iterator("disk_full"))
      if (f.path().extension() == ".vtu")
        {
          std::ifstream     in(f.path());
          std::stringstream text;
          text << in.rdbuf();
          whole = whole && has(text.str(), "</VTKFile>");
        }
    check("disk full: the frames left are complete, no summary.json",
          whole && count_files("disk_full", ".vtu") == 1
            && !fs::exists("disk_full/summary.json"));
  }
  {
    // HDF5 frames (110 KB each here) past a 40 KB limit: HDF5 must not meet
    // the failure inside H5Fclose, which left a half-closed file that
    // crashed MPI_Finalize at the end of this test.
    const Result r
      = limited_run(block, "disk_full_hdf5", {"Run/Output format=hdf5"}, 40);
    check("disk full, HDF5 frames: exit 3, the message names the frame",
          r.code == 3 && has(r.err, "disk_full_hdf5/particles_00000.h5"),
          r.err);
    check("disk full, HDF5 frames: no .h5 or .part frame, no summary.json",
          count_files("disk_full_hdf5", ".h5") == 0
            && !fs::exists("disk_full_hdf5/summary.json"));
  }
  {
    // A checkpoint past a 100 KB limit the frames fit under.
    const Result r
      = limited_run("quickstart.prm",
                    "disk_full_checkpoint",
                    {"Run/Checkpoint steps=10", "Run/Maximum steps=20"},
                    100);
    check("disk full, checkpoint: exit 3, the message names the checkpoint",
          r.code == 3 && has(r.err, "disk_full_checkpoint/checkpoint.h5"),
          r.err);
    check("disk full, checkpoint: no checkpoint.h5 or .part left",
          count_files("disk_full_checkpoint", "checkpoint") == 0);
  }
  return finish();
}
