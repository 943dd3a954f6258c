// Where the coupling fails, on a coarse Hertz scene (prm/verification/
// hertz_rigid.prm with dx = a/3 and a block of 5a, 4050 particles):
// - a penalty far above the stability limit of the step (Penalty scale 200,
//   7.7x the limit here) is clamped at start (the run then keeps its
//   energy within 1e-3); with the limit ignored the same run gains energy
//   and the energy guard stops it (Guards/Energy growth limit, status
//   failed: tests/base/run_status checks the stop itself);
// - a penalty far too soft (scale 0.01) lets particles sink by more than a
//   quarter of the spacing, and the run flags it;
// - without artificial viscosity (alpha = beta = 0) the glass's zero-energy
//   modes grow once the contact unloads and the total energy rises (by 53%
//   when the guard stops it at 50%); alpha = beta = 0.02 is still stable
//   (doc/contact.md); the default alpha = beta = 1 keeps the energy within
//   1e-4 with no warning.

#include <crater/app/driver.h>

#include <cmath>
#include <sstream>

#include "../tests.h"

using namespace crater_tests;

namespace
{
  using Overrides = std::vector<std::pair<std::string, std::string>>;

  /** Run the coarse scene; false if it failed (blew up, or a guard
   * stopped it). */
  bool
  run(const std::string &name, Overrides o, crater::Summary &s)
  {
    std::ostringstream log;
    o.insert(o.begin(),
             {{"Run/Output directory", name},
              {"Impact/Particles per contact radius", "3"},
              {"Impact/Automatic size", "5"},
              {"Contact/Stiffness above the step limit", "clamp"}});
    try
      {
        s = crater::run_file(prm_file("verification/hertz_rigid.prm"),
                             o,
                             log,
                             {true});
        return true;
      }
    catch (const std::exception &e)
      {
        std::cout << name << ": run failed: " << e.what() << std::endl;
        return false;
      }
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  crater::Summary                          s;
  {
    const bool ok = run("default", {}, s);
    check("default: runs", ok);
    check("default: no energy gain, no penetration warning",
          !s.flag("energy_gained") && !s.flag("penetration_too_large"));
    check("default: energy kept within 1e-4",
          std::abs(s.number("energy_error_relative")) < 1e-4,
          num(s.number("energy_error_relative")));
  }
  {
    const bool ok = run("stiff_clamped", {{"Contact/Penalty scale", "200"}}, s);
    check("scale 200, clamp: runs", ok);
    check("scale 200, clamp: the stiffness was clamped",
          s.flag("penalty_stiffness_clamped"),
          num(s.number("penalty_stiffness_N_per_m")));
    check("scale 200, clamp: energy kept within 1e-3",
          std::abs(s.number("energy_error_relative")) < 1e-3,
          num(s.number("energy_error_relative")));
  }
  {
    crater::Summary s2;
    const bool      ok = run("stiff_ignored",
                        {{"Contact/Penalty scale", "200"},
                              {"Contact/Stiffness above the step limit", "ignore"}},
                        s2);
    check("scale 200, limit ignored: blows up or the run reports an energy "
          "gain",
          !ok || s2.flag("energy_gained"),
          ok ? num(s2.number("energy_error_relative")) : "failed");
  }
  {
    const bool ok = run("soft", {{"Contact/Penalty scale", "0.01"}}, s);
    check("scale 0.01: runs", ok);
    check("scale 0.01: penetration above 1/4 spacing is flagged",
          s.flag("penetration_too_large"),
          num(s.number("max_penetration_m") / s.number("particle_spacing_m")));
  }
  {
    const bool ok = run("no_viscosity",
                        {{"SPH/Artificial viscosity alpha", "0"},
                         {"SPH/Artificial viscosity beta", "0"}},
                        s);
    check("no artificial viscosity: the energy gain is detected",
          !ok || s.flag("energy_gained"),
          ok ? num(s.number("energy_error_relative")) : "failed");
  }
  {
    const bool ok = run("little_viscosity",
                        {{"SPH/Artificial viscosity alpha", "0.02"},
                         {"SPH/Artificial viscosity beta", "0.02"}},
                        s);
    check("alpha = beta = 0.02: still no energy gain",
          ok && !s.flag("energy_gained"),
          ok ? num(s.number("energy_error_relative")) : "failed");
  }
  return finish();
}
