#ifndef crater_scene_breathing_cylinder_h
#define crater_scene_breathing_cylinder_h

#include <crater/analysis/oscillation.h>
#include <crater/scene/scene.h>

namespace crater
{
  namespace scene
  {
    /** The entries of the Breathing cylinder subsection (SI units). */
    struct BreathingCylinderParameters
    {
      double radius    = 1e-5; //< m
      double height    = 2e-6; //< m
      double amplitude = 1.0;  //< m/s

      /** Every entry once: name, member (its default), pattern, doc. */
      template <class Entry>
      void
      entries(Entry &&entry)
      {
        using namespace dealii::Patterns;
        entry("Radius", radius, Double(0), "Radius a of the cylinder (m).");
        entry("Height",
              height,
              Double(0),
              "Height of the modelled slice between its two symmetry planes "
              "y = 0 and y = height (m): the cylinder is infinitely long, in "
              "plane strain along its axis.");
        entry("Velocity amplitude",
              amplitude,
              Double(0),
              "Initial radial velocity of the surface (m/s); keep it small "
              "against c_L for the linear frequency.");
      }
    };

    /**
     * The breathing mode of a long elastic cylinder (axisymmetric): a solid
     * cylinder of radius a, free at r = a and in plane strain along its axis
     * (a slice between two symmetry planes), starts with the first radial
     * mode's velocity v_r = A J1(k r) / J1(k a). Its frequency omega = k c_L
     * has x = k a the first root of x J0(x) = (1 - 2 nu) / (1 - nu) J1(x)
     * (the free surface's sigma_rr = 0). The scene measures the period from
     * the zero crossings of the modal velocity sum m v_r J1(k r).
     */
    template <int dim>
    class BreathingCylinder : public Scene<dim>,
                              private BreathingCylinderParameters
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);
      explicit BreathingCylinder(dealii::ParameterHandler &prm);

      void
      build(const sph::SolverParameters &sph,
            const material::Material    &material,
            sph::ParticleStorage<dim>   &particles,
            std::vector<sph::Plane>     &symmetry_planes) override;
      double
      default_end_time(const material::Material &material) const override;
      bool
      axisymmetric_ready() const override
      {
        return true;
      }
      void
      observe(double time, const sph::ParticleStorage<dim> &p) override;
      void
      add_series(TimeSeries                      &row,
                 const sph::ParticleStorage<dim> &p) const override;
      void
      finish(const sph::ParticleStorage<dim> &p,
             const material::Material        &material,
             Summary                         &summary) override;

      /** x = k a, the first root of the frequency equation for @p nu. */
      static double
      mode_root(double nu);
      /** 2 pi / (k c_L) (s). */
      double
      theory_period(const material::Material &material) const;

    private:
      double                  k = 0;     //< wave number of the mode (1/m)
      analysis::ZeroCrossings crossings; //< of the modal velocity
      /** sum m v_r J1(k r) / sum m J1(k r)^2: the mode's surface velocity
       * over J1(k a) (m/s). */
      double
      modal_velocity(const sph::ParticleStorage<dim> &p) const;
    };
  } // namespace scene
} // namespace crater

#endif
