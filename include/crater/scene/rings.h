#ifndef crater_scene_rings_h
#define crater_scene_rings_h

#include <crater/scene/scene.h>

#include <string>

namespace crater
{
  namespace scene
  {
    /** The entries of the Rings subsection (SI units). */
    struct RingsParameters
    {
      double inner = 0.03, outer = 0.04, centre = 0.041; //< m
      double speed_factor = 0.059;

      /** Every entry once: name, member (its default), pattern, doc. */
      template <class Entry>
      void
      entries(Entry &&entry)
      {
        using namespace dealii::Patterns;
        entry("Inner radius", inner, Double(0), "ri (m).");
        entry("Outer radius", outer, Double(0), "ro (m).");
        entry("Centre distance",
              centre,
              Double(0),
              "Each ring's centre sits at x = -+d (m); the gap is 2 (d - ro).");
        entry("Speed factor",
              speed_factor,
              Double(0, 1),
              "Each ring moves at u c0 towards the other, c0 = sqrt(K/rho) "
              "(dimensionless).");
      }
    };

    /**
     * Gray, Monaghan & Swift's colliding rubber rings (plane strain): two
     * rings of inner radius ri and outer radius ro on a square lattice,
     * centred at -+d, moving at +-u c0 towards each other. There is no
     * closed-form answer: with artificial stress the rings bounce off
     * intact; without it the tensile instability breaks them up.
     *
     * "Intact" is measured on the particle graph whose edges join particles
     * closer than 1.5 dx: a ring is intact when its largest connected piece
     * holds at least 99% of its particles, i.e. no crack has cut through its
     * wall. A few single particles that stick to the other ring on
     * separation are counted (detached_particles) but do not break a ring.
     */
    template <int dim>
    class Rings : public Scene<dim>, private RingsParameters
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);
      explicit Rings(dealii::ParameterHandler &prm);

      void
      build(const sph::SolverParameters &sph,
            const material::Material    &material,
            sph::ParticleStorage<dim>   &particles,
            std::vector<sph::Plane>     &symmetry_planes) override;
      double
      default_end_time(const material::Material &material) const override;
      void
      observe(double time, const sph::ParticleStorage<dim> &p) override;
      void
      add_series(TimeSeries                      &row,
                 const sph::ParticleStorage<dim> &p) const override;
      void
      finish(const sph::ParticleStorage<dim> &p,
             const material::Material        &material,
             Summary                         &summary) override;

      /**
       * Sizes (largest first) of the connected pieces of body @p b in the
       * graph of particles closer than @p link.
       */
      static std::vector<unsigned int>
      piece_sizes(const sph::ParticleStorage<dim> &p, int b, double link);

    private:
      double dx = 0;
      double
             separation(const sph::ParticleStorage<dim> &p) const;
      double min_separation = 1e300, c0 = 0;
    };
  } // namespace scene
} // namespace crater

#endif
