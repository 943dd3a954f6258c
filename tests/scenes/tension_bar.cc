// The crack band of the flaw model in a notched 3D bar
// (prm/verification/tension_bar.prm: elastic K9 glass, 8 x 1 x 1 um,
// pulled at 1e6/s, a pre-crack through a quarter of the section at
// mid-length) at three spacings, 4, 6 and 8 particles across: the bar
// cracks through at the notch, and the energy the crack dissipated over the
// ligament's area is G_c = K_c^2 (1 - nu^2) / E within 10% at each spacing
// (measured 1.004, 0.947, 1.005: the band is the kernel support 2h wide).

#include <crater/app/driver.h>

#include <sstream>

#include "../tests.h"

using namespace crater_tests;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::ostringstream                       log;
  for (const std::string across : {"4", "6", "8"})
    {
      const double dx = 1e-6 / std::stod(across);
      const auto   s
        = crater::run_file(prm_file("verification/tension_bar.prm"),
                           {{"Run/Output directory", "bar_" + across},
                            {"Run/Output interval", "0"},
                            {"SPH/Particle spacing", num(dx)}},
                           log,
                           {true});
      const std::string t = across + " across: ";
      check(t + "cracked through", s.flag("separated"));
      check(t + "at the notch (mid-length)",
            std::abs(s.number("separation_layer_x_m") - 4e-6) < dx,
            num(s.number("separation_layer_x_m")));
      check_relative(t + "dissipated energy per crack area = G_c",
                     s.number("fracture_energy_per_crack_area_J_per_m2"),
                     s.number("flaw_fracture_energy_J_per_m2"),
                     0.10);
    }
  return finish();
}
