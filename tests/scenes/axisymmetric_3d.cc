// The axisymmetric model against the 3D quarter model on the same impact
// and spacing: the reference case (12.8 um alumina at 50 m/s, 90 deg) in
// the quickstart's 5-radii absorbing block, the recommended glass (flaw
// model, nonlocal damage over 0.75 um), dx = a/3 in both (3,375 particles
// against 225 rings, about 7 s):
// - crater depth and width within 5% of each other (measured +2.8% and
//   +3.2%; at a/4 +3.9% and +3.7%, at a/6 doc/validation.md);
// - energy loss within 2 percentage points (measured 0.3).
// The width is read where the top layer's radial profile (the azimuthal
// median of each bin one spacing wide; a ring is its own median) crosses
// 5% of the depth, linear between bins (doc/erosion.md), so that a cubic
// lattice and rings measure the same crater.

#include <crater/app/driver.h>

#include <cmath>
#include <sstream>

#include "../tests.h"

using namespace crater_tests;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::ostringstream                       log;
  std::vector<crater::Summary>             runs;
  for (const std::string geometry : {"3D", "axisymmetric"})
    runs.push_back(
      crater::run_file(prm_file("quickstart.prm"),
                       {{"Run/Output directory", geometry},
                        {"Run/Output interval", "0"},
                        {"Run/Geometry", geometry},
                        {"Material/Tensile failure", "flaws"},
                        {"Material/JH-2/Damage length", "0.75e-6"},
                        {"Impact/Particles per contact radius", "3"}},
                       log,
                       {true}));
  const auto &q = runs[0], &r = runs[1];
  check_relative("crater depth, rings against the 3D quarter at a/3",
                 r.number("crater_depth_m"),
                 q.number("crater_depth_m"),
                 0.05);
  check_relative("crater width, rings against the 3D quarter at a/3",
                 r.number("crater_width_m"),
                 q.number("crater_width_m"),
                 0.05);
  const double loss = std::abs(r.number("energy_loss_fraction")
                               - q.number("energy_loss_fraction"));
  check("energy loss within 2 percentage points",
        loss <= 0.02,
        num(100 * loss) + " points");
  return finish();
}
