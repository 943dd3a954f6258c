#include <crater/base/input.h>
#include <crater/sph/lattice.h>

#include <algorithm>
#include <cmath>
#include <unistd.h>

namespace crater
{
  namespace sph
  {
    namespace
    {
      double particle_limit = 1e7;
    }



    double
    set_particle_limit(const double n)
    {
      const double previous = particle_limit;
      particle_limit        = n;
      return previous;
    }



    void
    check_particle_count(const double count, const int dim)
    {
      const std::string advice
        = "coarsen SPH/Particle spacing (or Impact/Particles per contact "
          "radius) or shrink the block";
      // Lattice indices are ints: never beyond 2e9 sites, whatever the limit.
      require(count <= std::min(particle_limit, 2e9),
              "Run/Maximum particles",
              format_number(particle_limit),
              "the scene would lay out " + format_number(count)
                + " particles: " + advice + ", or raise Run/Maximum particles");
      // Measured: about 2.9 KB a particle in 3D with its neighbour list.
      const double bytes = count * (dim == 3 ? 3e3 : 1.5e3);
      const double memory
        = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
      require(memory <= 0 || bytes <= 0.8 * memory,
              "Run/Maximum particles",
              format_number(particle_limit),
              "the scene would lay out " + format_number(count)
                + " particles, about " + format_number(bytes / 1e9)
                + " GB, more than 80% of this machine's "
                + format_number(memory / 1e9) + " GB: " + advice);
    }



    int
    sites_along(const double length, const double dx, const int dim)
    {
      const double n = std::round(length / dx);
      check_particle_count(n, dim);
      return static_cast<int>(n);
    }
  } // namespace sph
} // namespace crater
