// Checkpoint and restart (Run/Checkpoint steps, crater FILE --restart DIR):
// a run of N steps against one stopped at N/2 (a checkpoint there) and
// resumed to N. Bit-identical, not within a tolerance: every figure of
// summary.json (but the wall times, threads and the output directory), the
// whole time_series.csv, the frame list, and the final state of every particle
// and of the impactor, compared in the checkpoints both write at step N.
// - the axisymmetric impact with flaws and nonlocal damage, deformable
//   sphere, resumed on 1 thread after 2;
// - the 3D quarter impact, rigid sphere with friction;
// - the free 3D block;
// - a plane-strain stream of impacts of drawn diameters stopped in its
//   second impact and resumed into its third (impacts.csv identical too;
//   the resumed run rebuilds the second impact's body); the same on a
//   wider block with an active zone (restored from the checkpoint); and
//   one that carries removed glass off, resumed after its first debris
//   left the run;
// - SIGTERM during a run: exit 143, checkpoint.h5 complete, no .part
//   file, and the run resumed from it to N equals the uninterrupted one;
// - SIGTERM during the set-up (a checkpoint of step 0), on a run with --set
//   overrides: resumed with the hint's command (DIR/parameters.prm), equal
//   to the run never stopped; the resumed run records DIR in
//   parameters.prm; --set "Run/Output directory" and an end time before
//   the checkpoint are refused with --restart;
// - a resumed run with another physical parameter, a directory without a
//   checkpoint, and checkpoints of a scene that cannot be resumed, are
//   refused (exit 2) naming the entry or the file.

#include <crater/app/driver.h>
#include <crater/base/checkpoint.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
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
  run(std::vector<std::string> args, const std::vector<std::string> &set)
  {
    for (const auto &s : set)
      {
        args.push_back("--set");
        args.push_back(s);
      }
    args.push_back("--set");
    args.push_back("Run/Progress interval=0");
    std::ostringstream out, err;
    Result r{crater::run_application(args, out, err), err.str(), {}};
    // args: FILE, --output or --restart, DIR.
    std::ifstream in(args[2] + "/summary.json");
    if (in)
      r.summary = nlohmann::json::parse(in);
    std::cout << "exit " << r.code << " " << r.err;
    return r;
  }

  std::string
  read(const std::string &file)
  {
    std::ifstream      in(file, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  /** A .pvd without deal.II's line of the date it was written. */
  std::string
  frames(const std::string &file)
  {
    std::istringstream in(read(file));
    std::string        kept;
    for (std::string line; std::getline(in, line);)
      if (line.rfind("#This file was generated", 0) != 0)
        kept += line + "\n";
    return kept;
  }

  /** Summary entries that differ (wall times, memory, threads and the
   * directory excepted). */
  std::string
  summary_differences(const nlohmann::json &a, const nlohmann::json &b)
  {
    std::string diff;
    for (const auto &[key, value] : a.items())
      if (key != "wall_time_s" && key != "particle_steps_per_second"
          && key != "threads" && key != "wall_time_per_simulated_second_s"
          && key != "resident_memory_MB" && key != "output_directory"
          && (!b.contains(key) || b[key] != value))
        diff += key + " ";
    if (a.size() != b.size())
      diff += "(entry count) ";
    return diff;
  }

  /** The arrays of the state at step N that differ in any bit. */
  std::string
  state_differences(const std::string &a, const std::string &b, bool impactor)
  {
    using crater::Checkpoint;
    const Checkpoint ca(a, Checkpoint::Mode::read),
      cb(b, Checkpoint::Mode::read);
    std::vector<std::string> names = {"particles/x",
                                      "particles/v",
                                      "particles/a",
                                      "particles/S",
                                      "particles/p",
                                      "particles/rho",
                                      "particles/e",
                                      "particles/damage",
                                      "particles/plastic_strain",
                                      "particles/tensile_damage",
                                      "particles/damage_driver",
                                      "sph/time",
                                      "sph/absorbed_energy"};
    if (impactor)
      names.insert(names.end(),
                   {"impactor/u",
                    "impactor/v",
                    "impactor/surface/x",
                    "contact/tangential",
                    "step/friction_work"});
    std::string diff;
    for (const auto &name : names)
      {
        std::vector<double> x, y;
        ca.get(name, x);
        cb.get(name, y);
        if (x != y)
          diff += name + " ";
      }
    if (ca.get_integer("driver/step") != cb.get_integer("driver/step"))
      diff += "driver/step";
    return diff;
  }

  /**
   * Run @p prm for N steps in DIR/full and for N/2 in DIR/half, resume
   * DIR/half to N (with @p resume_set), and compare.
   */
  void
  compare(const std::string              &label,
          const std::string              &prm,
          const std::string              &dir,
          const unsigned int              N,
          const std::vector<std::string> &set,
          const std::vector<std::string> &resume_set,
          const bool                      impactor)
  {
    const std::string n = std::to_string(N), half = std::to_string(N / 2);
    auto              full_set = set, half_set = set;
    full_set.insert(full_set.end(),
                    {"Run/Maximum steps=" + n, "Run/Checkpoint steps=" + n});
    half_set.insert(half_set.end(),
                    {"Run/Maximum steps=" + half,
                     "Run/Checkpoint steps=" + half});
    const Result full
      = run({prm_file(prm), "--output", dir + "/full"}, full_set);
    const Result first
      = run({prm_file(prm), "--output", dir + "/half"}, half_set);
    check(label + ": the full run and the first half complete",
          full.code == 0 && first.code == 0
            && fs::exists(dir + "/half/checkpoint.h5"));
    auto again = set;
    again.insert(again.end(), resume_set.begin(), resume_set.end());
    again.insert(again.end(),
                 {"Run/Maximum steps=" + n, "Run/Checkpoint steps=" + half});
    const Result second
      = run({prm_file(prm), "--restart", dir + "/half"}, again);
    check(label + ": resumed to step " + n,
          second.code == 0
            && second.summary.value("n_steps", 0) == static_cast<int>(N));
    const std::string ds = summary_differences(full.summary, second.summary);
    check(label + ": summary.json bit-identical (but wall times and threads)",
          ds.empty(),
          ds);
    check(label + ": time_series.csv identical",
          read(dir + "/full/time_series.csv")
            == read(dir + "/half/time_series.csv"));
    check(label + ": the same frames in particles.pvd",
          frames(dir + "/full/particles.pvd")
            == frames(dir + "/half/particles.pvd"));
    const std::string dst = state_differences(dir + "/full/checkpoint.h5",
                                              dir + "/half/checkpoint.h5",
                                              impactor);
    check(label + ": final particle and impactor state bit-identical",
          dst.empty(),
          dst);
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::vector<std::string>           axisymmetric
    = {"Run/Geometry=axisymmetric",
       "Impact/Particles per contact radius=4",
       "Material/Tensile failure=flaws",
       "Material/JH-2/Damage length=0.75e-6",
       "Run/Output interval=2e-9",
       "Run/Threads=2"};
  compare("axisymmetric impact",
          "quickstart.prm",
          "axisymmetric",
          800,
          axisymmetric,
          {"Run/Threads=1"},
          true);
  compare("3D rigid sphere with friction",
          "quickstart.prm",
          "rigid",
          160,
          {"Impactor/Type=rigid",
           "Contact/Friction coefficient=0.3",
           "Run/Output interval=1e-9"},
          {},
          true);
  compare(
    "3D free block", "verification/free_block.prm", "block", 60, {}, {}, false);
  // A stream of drawn diameters stopped during its second impact (step
  // 1000; the first ends near step 770) and resumed to step 2000, in its
  // third: the resumed run builds the second impact's body anew.
  compare("stream of impacts",
          "stream/k9_plane_strain.prm",
          "stream",
          2000,
          {"Run/Threads=1",
           "Stream/Diameter distribution=uniform",
           "Stream/Diameter spread=2e-6"},
          {},
          true);
  check("stream of impacts: impacts.csv identical",
        read("stream/full/impacts.csv") == read("stream/half/impacts.csv")
          && !read("stream/full/impacts.csv").empty());
  // With an active zone on a wider block: each impact's zone (its box,
  // cut faces' dashpots and springs, the frozen glass's support) is
  // restored from the checkpoint, not drawn again.
  compare("stream with an active zone",
          "stream/k9_plane_strain.prm",
          "zone",
          2000,
          {"Run/Threads=1",
           "Impact/Automatic size=16",
           "Stream/Active zone size=8"},
          {},
          true);
  check("stream with an active zone: impacts.csv identical",
        read("zone/full/impacts.csv") == read("zone/half/impacts.csv")
          && !read("zone/full/impacts.csv").empty());
  // Carrying removed glass off (the paper's JH-2 glass at 3 particles per
  // contact radius, which the first impact breaks): stopped at step 700,
  // in the second impact, after the first's debris left the run (near
  // step 500), and resumed to step 1400.
  compare("stream carrying removed glass off",
          "stream/k9_plane_strain.prm",
          "carry",
          1400,
          {"Run/Threads=1",
           "Material/Model=JH-2",
           "Impact/Particles per contact radius=3",
           "Stream/Carry off removed glass=true"},
          {},
          true);
  check("stream carrying removed glass off: impacts.csv identical",
        read("carry/full/impacts.csv") == read("carry/half/impacts.csv")
          && !read("carry/full/impacts.csv").empty());
  {
    // The checkpoint at step 700 came after glass left the run: the first
    // impact removed some and ended before it.
    const auto rows = csv_columns("carry/full/impacts.csv");
    check("stream carrying removed glass off: the first impact removed glass "
          "and ended before the checkpoint",
          rows.count("steps") && rows.at("steps").size() == 2
            && rows.at("removed_volume_m3")[0] > 0
            && rows.at("steps")[0] < 700);
  }

  {
    // SIGTERM once the axisymmetric run has written three rows (step 20 of
    // 1400, whatever the machine's speed).
    auto set = axisymmetric;
    set.push_back("Run/Maximum steps=1400");
    fs::remove_all("killed");
    std::thread  killer([] {
      for (int wait = 0; wait < 60000; ++wait)
        {
          std::ifstream in("killed/time_series.csv.part");
          std::string   line;
          int           rows = 0;
          while (std::getline(in, line))
            ++rows;
          if (rows >= 4)
            break;
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
      kill(getpid(), SIGTERM);
    });
    const Result r
      = run({prm_file("quickstart.prm"), "--output", "killed"}, set);
    killer.join();
    bool no_part = true;
    for (const auto &f : fs::directory_iterator("killed"))
      no_part = no_part && f.path().extension() != ".part";
    check("SIGTERM: exit 143, checkpoint.h5 written, no .part file left",
          r.code == 128 + SIGTERM && fs::exists("killed/checkpoint.h5")
            && no_part);
    check("SIGTERM: the message says how to resume",
          r.err.find("--restart killed") != std::string::npos,
          r.err);
    const unsigned int k = crater::Checkpoint("killed/checkpoint.h5",
                                              crater::Checkpoint::Mode::read)
                             .get_integer("driver/step");
    std::cout << "stopped at step " << k << "\n";
    check("SIGTERM: stopped between the first and the last step",
          k > 0 && k < 1400);
    auto full = set;
    full.push_back("Run/Checkpoint steps=1400");
    const Result whole
      = run({prm_file("quickstart.prm"), "--output", "unkilled"}, full);
    auto again = set;
    again.push_back("Run/Checkpoint steps=1400");
    const Result resumed
      = run({prm_file("quickstart.prm"), "--restart", "killed"}, again);
    const std::string ds = summary_differences(whole.summary, resumed.summary);
    check("SIGTERM: resumed to the end, summary bit-identical to a run never "
          "stopped",
          whole.code == 0 && resumed.code == 0 && ds.empty(),
          ds);
    check("SIGTERM: time series identical",
          read("killed/time_series.csv") == read("unkilled/time_series.csv"));
    const std::string dst = state_differences("killed/checkpoint.h5",
                                              "unkilled/checkpoint.h5",
                                              true);
    check("SIGTERM: final state bit-identical", dst.empty(), dst);
  }
  {
    // SIGTERM while the run sets itself up, before its first step (the
    // checkpoint of step 0 was refused for lacking the absorbing faces'
    // dashpots), on a run with --set overrides, resumed with the command
    // the message gives (the prm file alone was refused: the overrides
    // were lost).
    const std::vector<std::string> set = {"Impactor/Speed=40",
                                          "Run/Maximum steps=60",
                                          "Run/Output interval=1e-9"};
    fs::remove_all("setup_killed");
    std::thread  killer([] {
      // The moment crater's handler is in place, the set-up has begun.
      for (int wait = 0; wait < 600000; ++wait)
        {
          struct sigaction now;
          sigaction(SIGTERM, nullptr, &now);
          if (now.sa_handler != SIG_DFL)
            break;
          std::this_thread::sleep_for(std::chrono::microseconds(50));
        }
      kill(getpid(), SIGTERM);
    });
    const Result r
      = run({prm_file("quickstart.prm"), "--output", "setup_killed"}, set);
    killer.join();
    const bool written = fs::exists("setup_killed/checkpoint.h5");
    const long k = written ? crater::Checkpoint("setup_killed/checkpoint.h5",
                                                crater::Checkpoint::Mode::read)
                               .get_integer("driver/step") :
                             -1;
    std::cout << "stopped at step " << k << "\n";
    check("SIGTERM in the set-up: exit 143, a checkpoint of step 0",
          r.code == 128 + SIGTERM && k == 0);
    const std::string hint = "resume with: crater setup_killed/parameters.prm "
                             "--restart setup_killed";
    check("SIGTERM in the set-up: the hint resumes from DIR/parameters.prm",
          r.err.find(hint) != std::string::npos,
          r.err);
    auto full = set;
    full.push_back("Run/Checkpoint steps=60");
    const Result whole
      = run({prm_file("quickstart.prm"), "--output", "setup_unkilled"}, full);
    const Result resumed
      = run({"setup_killed/parameters.prm", "--restart", "setup_killed"},
            {"Run/Checkpoint steps=60"});
    const std::string ds = summary_differences(whole.summary, resumed.summary);
    check("SIGTERM in the set-up: resumed with the hint, bit-identical to a "
          "run never stopped",
          whole.code == 0 && resumed.code == 0 && ds.empty()
            && read("setup_killed/time_series.csv")
                 == read("setup_unkilled/time_series.csv")
            && state_differences("setup_killed/checkpoint.h5",
                                 "setup_unkilled/checkpoint.h5",
                                 true)
                 .empty(),
          ds);
    const std::string recorded = read("setup_killed/parameters.prm");
    check("a resumed run records the directory it wrote in parameters.prm",
          std::regex_search(recorded,
                            std::regex("set Output directory *= "
                                       "setup_killed[ \n]")));
    const Result elsewhere
      = run({"setup_killed/parameters.prm", "--restart", "setup_killed"},
            {"Run/Output directory=other"});
    check("--restart with --set Run/Output directory: refused, not ignored",
          elsewhere.code == 2
            && elsewhere.err.find("Run/Output directory=other")
                 != std::string::npos
            && !fs::exists("other"),
          elsewhere.err);
    const Result early = run({"axisymmetric/half/parameters.prm",
                              "--restart",
                              "axisymmetric/half"},
                             {"Run/End time=1e-12"});
    check("--restart with Run/End time before the checkpoint: refused",
          early.code == 2
            && early.err.find("Run/End time") != std::string::npos,
          early.err);
  }
  {
    auto set = axisymmetric;
    set.push_back("Material/JH-2/Damage length=0.5e-6");
    const Result r
      = run({prm_file("quickstart.prm"), "--restart", "axisymmetric/half"},
            set);
    check("another damage length: refused, naming the entry",
          r.code == 2
            && r.err.find("Material/JH-2/Damage length") != std::string::npos,
          r.err);
    fs::create_directories("empty");
    const Result none
      = run({prm_file("quickstart.prm"), "--restart", "empty"}, {});
    check("a directory without checkpoint: refused, naming the file",
          none.code == 2
            && none.err.find("empty/checkpoint.h5") != std::string::npos,
          none.err);
    const Result plate = run({prm_file("verification/oscillating_plate.prm"),
                              "--output",
                              "plate"},
                             {"Run/Checkpoint steps=10"});
    check("checkpoints of a scene that cannot be resumed: refused, naming "
          "Run/Checkpoint steps",
          plate.code == 2
            && plate.err.find("Run/Checkpoint steps") != std::string::npos,
          plate.err);
  }
  return finish();
}
