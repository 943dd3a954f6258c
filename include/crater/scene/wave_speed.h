#ifndef crater_scene_wave_speed_h
#define crater_scene_wave_speed_h

#include <crater/scene/scene.h>

#include <string>

namespace crater
{
  namespace scene
  {
    /** The entries of the Wave speed subsection (SI units). */
    struct WaveSpeedParameters
    {
      std::string mode   = "uniaxial strain";
      double      length = 0.2, width = 0.01;           //< m
      double      amplitude = 0.01, pulse_width = 0.01; //< m/s, m

      /** Every entry once: name, member (its default), pattern, doc. */
      template <class Entry>
      void
      entries(Entry &&entry)
      {
        using namespace dealii::Patterns;
        entry("Mode",
              mode,
              Selection("uniaxial strain|thin bar"),
              "uniaxial strain: symmetry planes on the lateral faces (infinite "
              "lateral extent); thin bar: free lateral faces.");
        entry("Length", length, Double(0), "Bar length along x (m).");
        entry("Width", width, Double(0), "Bar width in y (and z) (m).");
        entry("Pulse amplitude",
              amplitude,
              Double(0),
              "Peak initial velocity A of the Gaussian pulse (m/s).");
        entry("Pulse width",
              pulse_width,
              Double(0),
              "Width w of the pulse exp(-((x - x0)/w)^2) (m).");
      }
    };

    /**
     * A longitudinal velocity pulse in a bar: in uniaxial strain (symmetry
     * planes on the lateral faces, theory sqrt((K + 4G/3)/rho)) or in a thin
     * bar with free lateral faces (theory sqrt(E/rho) in 3D, and the plane
     * strain plate speed sqrt(E/((1 - nu^2) rho)) in 2D). The Gaussian pulse
     * v_x = A exp(-((x - x0)/w)^2) splits in two; the speed is the distance
     * between two probe stations over the time between the passages of the
     * right-going velocity peak.
     */
    template <int dim>
    class WaveSpeed : public Scene<dim>, private WaveSpeedParameters
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);
      explicit WaveSpeed(dealii::ParameterHandler &prm);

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

      /** The closed-form speed for this mode and dimension (m/s). */
      double
      theory_speed(const material::Material &material) const;

    private:
      bool                      uniaxial_strain = true;
      double                    x0 = 0, station[2] = {0, 0};
      std::vector<unsigned int> probes[2];
      double
      probe_velocity(const sph::ParticleStorage<dim> &p, int s) const;
      // Samples (t, v) near each station's peak.
      std::vector<double> t_samples, v_samples[2];
    };
  } // namespace scene
} // namespace crater

#endif
