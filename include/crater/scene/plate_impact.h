#ifndef crater_scene_plate_impact_h
#define crater_scene_plate_impact_h

#include <crater/scene/scene.h>

#include <string>

namespace crater
{
  namespace scene
  {
    /** The entries of the Plate impact subsection (SI units). */
    struct PlateImpactParameters
    {
      double speed = 1200, length = 2e-4, width = 3e-6; //< m/s, m, m

      /** Every entry once: name, member (its default), pattern, doc. */
      template <class Entry>
      void
      entries(Entry &&entry)
      {
        using namespace dealii::Patterns;
        entry("Impact speed",
              speed,
              Double(0),
              "Relative speed V of the two identical plates (m/s); the "
              "modelled plate moves at -V/2 onto the symmetry plane x = 0.");
        entry("Length",
              length,
              Double(0),
              "Plate thickness along the impact direction x (m).");
        entry("Width",
              width,
              Double(0),
              "Lateral width of the modelled column (m); symmetry planes on "
              "its faces make it an infinite plate.");
      }
    };

    /**
     * Symmetric plate impact in uniaxial strain: a plate of length L along x
     * moves at -V/2 onto the symmetry plane x = 0, which is the same as two
     * identical plates meeting at V. Symmetry planes on the lateral faces make
     * the strain uniaxial. Above the impact speed that reaches the HEL the
     * wave splits into an elastic precursor, limited at the HEL, and a slower
     * plastic wave; the run ends when the precursor has crossed 3/4 of the
     * plate, and the axial stress profile along x is written to
     * stress_profile.csv.
     */
    template <int dim>
    class PlateImpact : public Scene<dim>, private PlateImpactParameters
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);
      explicit PlateImpact(dealii::ParameterHandler &prm);

      void
      build(const sph::SolverParameters &sph,
            const material::Material    &material,
            sph::ParticleStorage<dim>   &particles,
            std::vector<sph::Plane>     &symmetry_planes) override;
      double
      default_end_time(const material::Material &material) const override;
      void
      add_series(TimeSeries                      &row,
                 const sph::ParticleStorage<dim> &p) const override;
      void
      finish(const sph::ParticleStorage<dim> &p,
             const material::Material        &material,
             Summary                         &summary) override;
      bool
      divisible() const override
      {
        return true;
      }
      bool
      observes(double) const override
      {
        return false;
      }
      /** No running figures: resumable as it is. */
      bool
      can_checkpoint() const override
      {
        return true;
      }

    private:
      double dx = 0;

      double                    support  = 0; //< kernel support 2h (m)
      unsigned int              n_layers = 0;
      std::vector<unsigned int> layer; //< layer index of each owned particle
      /** Layer averages of axial stress (compression +), p, D, eps_p, v_x
       * and, if asked, the current position x. */
      void
      layer_profile(const sph::ParticleStorage<dim> &p,
                    std::vector<double>             &sigma,
                    std::vector<double>             &pressure,
                    std::vector<double>             &damage,
                    std::vector<double>             &plastic,
                    std::vector<double>             &velocity,
                    std::vector<double>             *position = nullptr) const;
    };
  } // namespace scene
} // namespace crater

#endif
