// Coarse erosion impacts (prm/cao2021/impact_12.8um_50ms_90deg.prm: 12.8 um
// deformable alumina sphere at 50 m/s on JH-2 K9 glass, dx = a/3, with
// absorbing bottom and sides) in a block of 5 contact radii instead of the
// file's 10 (the crater differs by 2%, the cost by 4x), at 90 and 15 deg.
// No closed form exists; the test asserts that the crater analysis is there
// and physically ordered:
// - 0 < crater depth < sphere diameter, crater width > crater depth;
// - 0 < energy loss < the sphere's initial kinetic energy;
// - the sphere has left the glass (the run ended by itself);
// - the normal impact digs deeper than the 15 deg one (paper: 0.48 against
//   0.15 um; measured here 0.47 against 0.10 um).
// The energy balance (glass, sphere, penalty, absorbed) closes within 5e-3
// (measured 8e-4 and 6e-5). The crack report is consistent (mode against
// minimum crack length, lengths of at least three spacings, seen after first
// contact).

#include <crater/app/driver.h>

#include <sstream>
#include <variant>

#include "../tests.h"

using namespace crater_tests;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::ostringstream                       log;
  double                                   depth[2];
  int                                      k = 0;
  for (const std::string angle : {"90", "15"})
    {
      const auto s
        = crater::run_file(prm_file("cao2021/impact_12.8um_50ms_90deg.prm"),
                           {{"Run/Output directory", "angle_" + angle},
                            {"Run/Output interval", "0"},
                            {"Impact/Automatic size", "5"},
                            {"Impactor/Angle", angle}},
                           log,
                           {true});
      const std::string t  = angle + " deg: ";
      const double      d  = s.number("crater_depth_m");
      const double      w  = s.number("crater_width_m");
      const double      e  = s.number("energy_loss_J");
      const double      e0 = s.number("impactor_initial_kinetic_energy_J");
      check(t + "0 < crater depth < diameter",
            d > 0 && d < s.number("impactor_diameter_m"),
            num(d));
      check(t + "crater width > crater depth", w > d, num(w));
      check(t + "0 < energy loss < initial kinetic energy",
            e > 0 && e < e0,
            num(e) + " of " + num(e0));
      check(t + "the sphere left the glass", s.flag("separated"));
      check(t + "energy balance within 5e-3",
            std::abs(s.number("energy_error_relative")) < 5e-3,
            num(s.number("energy_error_relative")));
      // Tensile cracks (analysis::find_cracks, verified in
      // crack_detection.cc): the mode is brittle exactly when a crack of the
      // minimum length was seen, a flagged crack is at least three spacings
      // long, and one is first seen after the sphere touched.
      const bool lateral = s.flag("lateral_crack"),
                 radial  = s.flag("radial_crack");
      const double dx    = s.number("particle_spacing_m");
      const double lmin  = s.number("minimum_crack_length_m");
      check(t
              + "removal mode brittle exactly when a crack of the minimum "
                "length was seen",
            std::get<std::string>(s.entries().at("removal_mode"))
                == ((s.number("lateral_crack_length_m") >= lmin
                     || s.number("radial_crack_length_m") >= lmin) ?
                      "brittle" :
                      "plastic")
              && (lateral || radial)
                   == (s.number("lateral_crack_length_m")
                         + s.number("radial_crack_length_m")
                       > 0));
      bool crack_ok = true;
      for (const std::string kind : {"lateral", "radial"})
        if (s.flag(kind + "_crack"))
          crack_ok = crack_ok
                     && s.number(kind + "_crack_length_m") >= 3 * dx * 0.999
                     && s.number(kind + "_crack_time_s")
                          >= s.number("first_contact_time_s");
      check(t + "cracks at least 3 spacings long, after first contact",
            crack_ok);
      std::cout << t << "lateral " << lateral << " "
                << s.number("lateral_crack_length_m") << " m, radial " << radial
                << " " << s.number("radial_crack_length_m") << " m"
                << std::endl;
      std::cout << t << "depth " << d << " m, width " << w << " m, energy loss "
                << e / e0 << ", damaged volume "
                << s.number("damaged_volume_m3") << " m^3, "
                << s.number("n_particles") << " particles, "
                << s.number("wall_time_s") << " s" << std::endl;
      depth[k++] = d;
    }
  check("the 90 deg crater is deeper than the 15 deg one",
        depth[0] > depth[1],
        num(depth[0]) + " vs " + num(depth[1]));
  return finish();
}
