// Surface heights and areal roughness (ISO 25178-2) against closed forms:
// - 3D: two layers of particles whose top follows
//   z = A cos(2 pi x'/L) cos(2 pi y'/L) + a tilted plane, sampled at 32
//   cells a period over two periods: the map's heights are the top layer's
//   tops; the tilt is removed exactly (the product is orthogonal to the
//   plane's basis over whole periods), so Sq = A/2 and Sz = 2 A to
//   round-off (1e-12), Sa = A (2/pi)^2 within 1% (the discrete mean of
//   |cos| at 32 points a period: measured 0.64% below);
// - a particle that is not kept (removed glass) is left out of the map;
// - the map written as HDF5 reads back exactly (points at the cells'
//   centres, heights), and its XDMF file names an n x n surface;
// - 2D profile z = A cos(2 pi x/L) + a line, sampled at the cells' centres
//   (symmetric about the profile's middle, so orthogonal to the line):
//   Rq = A / sqrt 2 and Rz = 2 A cos(pi/32) to round-off, Ra = 2 A / pi
//   within 1%.

#include <crater/analysis/surface.h>

#include <cmath>
#include <fstream>
#include <hdf5.h>
#include <sstream>

#include "../tests.h"

using namespace crater_tests;
using crater::analysis::roughness;
using crater::analysis::surface_heights;

int
main()
{
  const double A = 0.2, h = 1.0;
  const int    N = 32, periods = 2, n = N * periods;
  {
    crater::sph::ParticleStorage<3> p;
    const auto                      top = [&](const int i, const int j) {
      const double x = (i + 0.5) * h, y = (j + 0.5) * h;
      return A * std::cos(2 * M_PI * i / N) * std::cos(2 * M_PI * j / N)
             + 0.3 * x + 0.1 * y + 5;
    };
    for (int layer = 0; layer < 2; ++layer)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          p.add_particle(crater::sph::Vec<3>((i + 0.5) * h,
                                             (j + 0.5) * h,
                                             top(i, j) - 0.5 * h - layer * h),
                         crater::sph::Vec<3>::Zero(),
                         1.0,
                         1.0);
    // A removed particle far above the surface.
    p.add_particle(crater::sph::Vec<3>(3.5, 3.5, 50),
                   crater::sph::Vec<3>::Zero(),
                   1.0,
                   1.0);
    std::vector<bool> keep(p.n_owned, true);
    keep.back()        = false;
    const double lo[2] = {0, 0}, hi[2] = {n * h, n * h};
    const auto   map      = surface_heights<3>(p, keep, h, lo, hi);
    double       max_diff = 0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        max_diff = std::max(max_diff, std::abs(map.z[j * n + i] - top(i, j)));
    check("3D: every cell's height is the top layer's top (1e-12)",
          max_diff < 1e-12 && map.nx == unsigned(n) && map.ny == unsigned(n),
          num(max_diff));
    const auto r = roughness(map);
    check("3D: every cell has a height", r.n == unsigned(n * n));
    check_relative("3D: Sq = A/2 (tilt removed)", r.Sq, A / 2, 1e-12);
    check_relative("3D: Sz = 2 A", r.Sz, 2 * A, 1e-12);
    check_relative("3D: Sa = A (2/pi)^2", r.Sa, A * 4 / (M_PI * M_PI), 0.01);

    // The map as HDF5 (for ParaView through heightmaps.xdmf): read back,
    // every point's x, y at its cell's centre and z its height, exactly.
    crater::analysis::write_height_map_hdf5(map, "map.h5");
    crater::analysis::write_height_map_xdmf({{1, "map.h5"}},
                                            map.nx,
                                            map.ny,
                                            "maps.xdmf");
    const hid_t         f = H5Fopen("map.h5", H5F_ACC_RDONLY, H5P_DEFAULT);
    std::vector<double> xyz(3 * map.z.size()), z(map.z.size());
    const hid_t         sp = H5Dopen2(f, "points_m", H5P_DEFAULT);
    const hid_t         sh = H5Dopen2(f, "height_m", H5P_DEFAULT);
    const bool          read
      = f >= 0
        && H5Dread(
             sp, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, xyz.data())
             >= 0
        && H5Dread(
             sh, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, z.data())
             >= 0;
    H5Dclose(sp);
    H5Dclose(sh);
    H5Fclose(f);
    bool same = read;
    for (int j = 0; same && j < n; ++j)
      for (int i = 0; same && i < n; ++i)
        {
          const std::size_t c = j * n + i;
          same                = xyz[3 * c] == map.x0 + (i + 0.5) * h
                 && xyz[3 * c + 1] == map.y0 + (j + 0.5) * h
                 && xyz[3 * c + 2] == map.z[c] && z[c] == map.z[c];
        }
    check("3D: the HDF5 height map reads back exactly", same);
    std::ifstream      x("maps.xdmf");
    std::ostringstream text;
    text << x.rdbuf();
    check("3D: the XDMF file names the map's surface of n x n points",
          text.str().find("Dimensions=\"" + std::to_string(n) + " "
                          + std::to_string(n) + "\"")
              != std::string::npos
            && text.str().find("map.h5:/points_m") != std::string::npos);
  }
  {
    crater::sph::ParticleStorage<2> p;
    const auto                      top = [&](const int i) {
      return A * std::cos(2 * M_PI * (i + 0.5) / N) - 0.2 * (i + 0.5) * h + 1;
    };
    for (int i = 0; i < n; ++i)
      p.add_particle(crater::sph::Vec<2>((i + 0.5) * h, top(i) - 0.5 * h),
                     crater::sph::Vec<2>::Zero(),
                     1.0,
                     1.0);
    const double lo[1] = {0}, hi[1] = {n * h};
    const auto   r
      = roughness(surface_heights<2>(p, std::vector<bool>(), h, lo, hi));
    check("2D: every cell has a height", r.n == unsigned(n));
    check_relative("2D: Rq = A / sqrt 2 (line removed)",
                   r.Sq,
                   A / std::sqrt(2.0),
                   1e-12);
    check_relative(
      "2D: Rz = 2 A cos(pi/N) (the samples miss the crests by half a cell)",
      r.Sz,
      2 * A * std::cos(M_PI / N),
      1e-12);
    check_relative("2D: Ra = 2 A / pi", r.Sa, 2 * A / M_PI, 0.01);
  }
  return finish();
}
