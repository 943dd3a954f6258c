#ifndef crater_analysis_surface_h
#define crater_analysis_surface_h

#include <crater/sph/particles.h>

#include <string>
#include <vector>

namespace crater
{
  namespace analysis
  {
    /**
     * The glass surface's heights on a grid of square cells (a profile of
     * one row in 2D): z[j * nx + i] the height of cell (i, j), the cell
     * over [x0 + i h, x0 + (i + 1) h) x [y0 + j h, ...); NaN where no
     * glass is.
     */
    struct HeightMap
    {
      double              x0 = 0, y0 = 0, h = 0; //< m
      unsigned int        nx = 0, ny = 0;
      std::vector<double> z; //< m
    };

    /**
     * The surface over [@p lo, @p hi] (x, then y in 3D; m) in cells of the
     * spacing @p dx: in each cell's column the highest top (centre + dx/2)
     * of the owned particles with @p keep (the glass that stays).
     */
    template <int dim>
    HeightMap
    surface_heights(const sph::ParticleStorage<dim> &particles,
                    const std::vector<bool>         &keep,
                    double                           dx,
                    const double                    *lo,
                    const double                    *hi);

    /** Areal roughness (ISO 25178-2), or its profile form in 2D. */
    struct Roughness
    {
      double       Sa = 0; //< arithmetic mean height (m)
      double       Sq = 0; //< root mean square height (m)
      double       Sz = 0; //< maximum height: highest peak + deepest pit (m)
      unsigned int n  = 0; //< cells with a height
    };

    /**
     * Sa, Sq and Sz of @p map's heights from their least-squares plane (a
     * line in 2D): the form removed, as ISO 25178's F-operator does; the
     * cells without glass left out.
     */
    Roughness
    roughness(const HeightMap &map);

    /** @p map as CSV: x_m, y_m, z_m a cell (its centre), NaN cells left
     * out (written through TimeSeries: FILE.part, then renamed). */
    void
    write_height_map(const HeightMap &map, const std::string &file);

    /**
     * @p map as HDF5 (built in memory, then written atomically): the
     * cells' centres as a structured surface, "points_m" (nx ny rows of
     * x, y, z, x fastest; a cell without glass at the map's lowest height;
     * a profile, one row, in the x-y plane with the height as y)
     * and "height_m" (one per cell, NaN without glass), for
     * write_height_map_xdmf(). OutputError naming the file on failure.
     */
    void
    write_height_map_hdf5(const HeightMap &map, const std::string &file);

    /**
     * The XDMF file that shows @p frames (the number of impacts after
     * each, and its HDF5 file's name relative to @p file) in ParaView as a
     * series of surfaces of @p nx x @p ny points, the impact number as
     * the time.
     */
    void
    write_height_map_xdmf(
      const std::vector<std::pair<unsigned int, std::string>> &frames,
      unsigned int                                             nx,
      unsigned int                                             ny,
      const std::string                                       &file);
  } // namespace analysis
} // namespace crater

#endif
