#ifndef crater_io_particle_output_h
#define crater_io_particle_output_h

#include <crater/sph/domain.h>
#include <crater/sph/particles.h>

#include <string>
#include <utility>
#include <vector>

namespace crater
{
  namespace io
  {
    /**
     * VTU files of the owned particles (vertex cells written by deal.II's
     * DataOutBase, zlib-compressed) and the PVD series that ParaView opens
     * as one time-dependent data set. Fields: velocity, Cauchy stress
     * (tensor; in plane strain its zz entry is 0 and the out-of-plane stress
     * is stress_zz_Pa), von Mises stress, pressure, density, internal
     * energy, damage, plastic strain, bulking pressure, fixed flag, id,
     * body. deal.II stores every field, the flags and ids too, as Float32
     * (ids exact up to 2^24); each frame's time is in the .pvd with 12
     * digits (the VTU's own TIME field is Float32).
     */
    template <int dim>
    class ParticleOutput
    {
    public:
      /** @p hdf5: frames as BASE_NNNNN.h5 with the series BASE.xdmf (HDF5 +
       * XDMF, doubles); otherwise BASE_NNNNN.vtu with BASE.pvd. @p ranks:
       * the glass divided among MPI ranks, which then write each HDF5 frame
       * together (parallel HDF5, each rank its block of rows); nullptr or
       * VTU: the particles passed are the whole glass. */
      ParticleOutput(const std::string      &directory,
                     const std::string      &base,
                     bool                    hdf5  = false,
                     const sph::Domain<dim> *ranks = nullptr);
      /** True if every rank calls write() with its own particles (HDF5 on
       * several ranks, if HDF5 was built for MPI); otherwise rank 0 calls it
       * with the whole glass. */
      bool
      parallel() const;

      /** Write one frame at @p time and rewrite the series (.pvd or .xdmf). */
      void
      write(const sph::ParticleStorage<dim> &particles, double time);

      unsigned int
      n_frames() const
      {
        return frames.size();
      }
      std::string
      pvd_file() const;
      /** The frames written so far (time, file name), and a resumed run's
       * list to go on from. */
      const std::vector<std::pair<double, std::string>> &
      written() const
      {
        return frames;
      }
      void
      resume(const std::vector<std::pair<double, std::string>> &earlier)
      {
        frames = earlier;
      }

    private:
      void
      write_vtu_frame(const sph::ParticleStorage<dim> &P,
                      double                           time,
                      const std::string               &file) const;
      void
      write_hdf5_frame(const sph::ParticleStorage<dim> &P,
                       const std::string               &file);
      /** The .pvd, or the .xdmf with one grid of n_points per frame. */
      void
      write_series() const;

      std::string                                 directory, base;
      bool                                        hdf5     = false;
      const sph::Domain<dim>                     *ranks    = nullptr;
      unsigned int                                n_points = 0;
      std::vector<std::pair<double, std::string>> frames;
    };
  } // namespace io
} // namespace crater

#endif
