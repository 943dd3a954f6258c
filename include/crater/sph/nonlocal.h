#ifndef crater_sph_nonlocal_h
#define crater_sph_nonlocal_h

#include <crater/sph/boundary.h>
#include <crater/sph/geometry.h>
#include <crater/sph/particles.h>

#include <vector>

namespace crater
{
  namespace sph
  {
    /**
     * The nonlocal average of a particle field over a material length l
     * (doc/jh2.md, nonlocal damage): out_i = sum_j W_ij f_j / sum_j W_ij,
     * with the bell w(d) = (1 - d^2/l^2)^2 of the distance between the
     * particles' initial positions integrated over each particle's true
     * volume, so that the average is that of the 3D body in every geometry:
     * a plane-strain particle is a prism along z, a ring is integrated
     * around the axis in closed form. Symmetry planes count the mirror
     * images of the particles (not in axisymmetric runs: a ring already
     * covers the axis). The weights come from the initial positions (a
     * Lagrangian average: fixed neighbours, no list to rebuild); sums run in
     * index order, so the result does not depend on the thread count.
     */
    template <int dim>
    class NonlocalAverage
    {
    public:
      /**
       * Over the owned particles of @p particles (their x_initial and masses
       * m, ring masses in an axisymmetric run, with density @p rho0).
       */
      NonlocalAverage(const ParticleStorage<dim> &particles,
                      double                      length,
                      Geometry                    geometry,
                      const std::vector<Plane>   &symmetry_planes,
                      double                      rho0);

      /**
       * out_i for every owned particle; only f_j > 0 contributes to a
       * numerator, and a particle with no such f_j within l gets 0 (so an
       * undamaged body costs one pass over its cells).
       */
      void
      average(const double *f, double *out) const;

      /** The weight W_ij (m^3) of particle j at the point @p xi. */
      double
      weight(const Vec<dim> &xi, unsigned int j) const;

    private:
      /** The images of x (itself first) across the symmetry planes within
       * l of it; returns their number. */
      unsigned int
      images(const Vec<dim> &x, Vec<dim> (&out)[8]) const;
      /** Particle i's weights: every j with W_ij > 0 (all images). */
      void
      build_weights(unsigned int i) const;
      /** True if a cell within reach of @p x holds an f_j > 0. */
      bool
      near_source(const Vec<dim> &x) const;
      /** The cell of @p x along each axis (may lie outside the grid). */
      void
      cell_of(const Vec<dim> &x, int (&c)[dim]) const;

      const std::vector<Vec<dim>> &X;
      std::vector<double>          volume_factor; //< per particle (see .cc)
      double                       l, l2;
      Geometry                     geometry;
      std::vector<Plane>           planes;
      unsigned int                 n;

      // Cells of edge >= l over the initial positions, particles by cell.
      Vec<dim>                  origin;
      double                    cell_size;
      int                       n_cells[dim];
      std::vector<unsigned int> cell_start, cell_particles, particle_cell;
      mutable std::vector<std::uint8_t> cell_has_source;
      // Built the first time a particle is near a source: its neighbours
      // and their weights, and the sum of the weights.
      struct Weights
      {
        std::vector<unsigned int> j;
        std::vector<double>       w;
        double                    total = 0;
      };
      mutable std::vector<Weights>      weights;
      mutable std::vector<std::uint8_t> has_weights;

      template <class F>
      void
      for_each_near(const Vec<dim> &x, F &&f) const;
    };
  } // namespace sph
} // namespace crater

#endif
