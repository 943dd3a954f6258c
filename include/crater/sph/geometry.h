#ifndef crater_sph_geometry_h
#define crater_sph_geometry_h

#include <cmath>
#include <string>

namespace crater
{
  namespace sph
  {
    /**
     * What a 2D run stands for (Run/Geometry). In both 2D geometries the
     * particles live in the (x, y) plane; in the axisymmetric one x is the
     * radius r >= 0 and y the axis z, each particle is a ring, its mass the
     * ring's mass 2 pi r rho dA, and the material sees the hoop strain
     * v_r / r and the hoop stress.
     */
    enum class Geometry
    {
      three_d,
      plane_strain,
      axisymmetric
    };

    /** "3D|plane strain|axisymmetric", the entry's pattern. */
    inline std::string
    geometry_names()
    {
      return "3D|plane strain|axisymmetric";
    }

    /** The geometry of a Run/Geometry value (the pattern has checked it). */
    inline Geometry
    geometry_from_name(const std::string &name)
    {
      return name == "3D"           ? Geometry::three_d :
             name == "plane strain" ? Geometry::plane_strain :
                                      Geometry::axisymmetric;
    }

    /** The spatial dimension a geometry is computed in. */
    inline int
    geometry_dimension(const Geometry g)
    {
      return g == Geometry::three_d ? 3 : 2;
    }

    /**
     * The circumference 2 pi r of the ring at radius @p r: what turns a
     * quantity per unit of meridian length (a plane-strain force, a
     * lattice area's mass) into the ring's.
     */
    inline double
    ring_circumference(const double r)
    {
      return 2 * M_PI * std::abs(r);
    }
  } // namespace sph
} // namespace crater

#endif
