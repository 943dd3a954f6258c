// The crater of the reference impact with nonlocal damage
// (Material/JH-2/Damage length = 0.75 um, doc/jh2.md): 12.8 um alumina at
// 50 m/s on K9, the quickstart's 5-radii absorbing block, axisymmetric,
// flaw model, at a/8 and a/12 (a coarse variant of the spacing study in
// doc/validation.md, where a/8 to a/24 stay within 5% of a/24):
// - the crater depth at a/8 and a/12 within 5% of each other (measured
//   1.7%) and at least 4 spacings deep at a/12 (5.3);
// - the damaged volume within 5% (measured 1.9%), the largest approach of
//   the sphere within 2% (measured 1.0%);
// - the average is resolved (damage_length_spacings >= 3) and reported;
// - energy balance within 1e-2;
// - a/8 on 1 thread gives the same numbers bit for bit as on 2 (the
//   average sums in index order).

#include <crater/app/driver.h>

#include <sstream>

#include "../tests.h"

using namespace crater_tests;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::ostringstream                       log;
  std::vector<crater::Summary>             runs;
  for (const std::string n : {"8", "12", "8"})
    {
      const std::string threads = runs.size() == 2 ? "1" : "2";
      const std::string label
        = "a/" + n + (threads == "1" ? " on 1 thread" : "");
      runs.push_back(
        crater::run_file(prm_file("quickstart.prm"),
                         {{"Run/Output directory", "a" + n + "_" + threads},
                          {"Run/Threads", threads},
                          {"Run/Output interval", "0"},
                          {"Run/Geometry", "axisymmetric"},
                          {"Material/Tensile failure", "flaws"},
                          {"Material/JH-2/Damage length", "0.75e-6"},
                          {"Impact/Particles per contact radius", n}},
                         log,
                         {true}));
      const auto  &s  = runs.back();
      const double dx = s.number("particle_spacing_m");
      std::cout << "a/" << n << ": depth " << s.number("crater_depth_m")
                << " m (" << s.number("crater_depth_m") / dx
                << " spacings), width " << s.number("crater_width_m")
                << " m, damaged volume " << s.number("damaged_volume_m3")
                << " m^3, approach " << s.number("max_approach_m")
                << " m, energy error " << s.number("energy_error_relative")
                << std::endl;
      check(label + ": the damage length is resolved and reported",
            s.number("damage_length_m") == 0.75e-6
              && s.number("damage_length_spacings") >= 3,
            num(s.number("damage_length_spacings")) + " spacings");
      check(label + ": energy balance within 1e-2",
            std::abs(s.number("energy_error_relative")) < 1e-2,
            num(s.number("energy_error_relative")));
    }
  const auto &c = runs[0], &f = runs[1], &one = runs[2];
  bool        same = true;
  for (const std::string key : {"crater_depth_m",
                                "crater_width_m",
                                "damaged_volume_m3",
                                "energy_error_relative",
                                "max_contact_force_N"})
    same = same && one.number(key) == c.number(key);
  check("a/8 on 1 thread: the same crater, damage, energy and force bit "
        "for bit as on 2",
        same);
  check_relative("crater depth a/8 against a/12",
                 c.number("crater_depth_m"),
                 f.number("crater_depth_m"),
                 0.05);
  check("crater at least 4 spacings deep at a/12",
        f.number("crater_depth_m") >= 4 * f.number("particle_spacing_m"),
        num(f.number("crater_depth_m") / f.number("particle_spacing_m")));
  check_relative("damaged volume a/8 against a/12",
                 c.number("damaged_volume_m3"),
                 f.number("damaged_volume_m3"),
                 0.05);
  check_relative("largest approach a/8 against a/12",
                 c.number("max_approach_m"),
                 f.number("max_approach_m"),
                 0.02);
  return finish();
}
