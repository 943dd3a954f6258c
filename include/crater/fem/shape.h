#ifndef crater_fem_shape_h
#define crater_fem_shape_h

#include <Eigen/Core>

#include <string>
#include <vector>

namespace crater
{
  namespace fem
  {
    struct ImpactorParameters;

    /** What summary.json reports of a shape (SI units). */
    struct ShapeDescriptors
    {
      double volume               = 0; //< m^3
      double surface_area         = 0; //< m^2
      double equivalent_diameter  = 0; //< of the sphere of equal volume (m)
      double sphericity           = 1; //< Wadell: that sphere's area / area
      double inscribed_radius     = 0; //< about the core's centroid (m)
      double circumscribed_radius = 0; //< about the core's centroid (m)
      double sieve_size           = 0; //< smallest square aperture (m)
      double edge_radius          = 0; //< r_e (m)
      /** A mesh file's enclosed volume over its convex hull's (1: convex;
       * the impactor is the hull). */
      double convexity = 1;
    };

    /** What a mesh file gives a shape: the vertices of its surface (file
     * units) and the volume it encloses. */
    struct MeshFileShape
    {
      std::vector<Eigen::Vector3d> points;
      double                       enclosed_volume = 0;
    };

    /** Read Impactor/Mesh file with deal.II's GridIn: gmsh .msh (volume or
     * surface mesh), STL or OBJ (ASSIMP); throws InputError naming the
     * entry for a file it cannot read. */
    MeshFileShape
    read_mesh_file(const std::string &file);

    /**
     * A convex abrasive: a core polyhedron swept by a ball of the edge
     * radius r_e (the Minkowski sum core + B(r_e): flat faces, cylindrical
     * edges and spherical corners of radius r_e). Its size is the
     * equivalent-volume diameter (Impactor/Diameter), so a shape has the
     * mass and impact energy of the paper's sphere; the core is the
     * polyhedron scaled about its centroid until the rounded body has that
     * volume (Steiner's formula, exact). A regular solid's faces keep their
     * places as r_e grows; at r_e = D/2 the core is a point and the body is
     * the sphere. Orientation (Euler angles or a uniform random rotation
     * from a seed) is applied to the core: the shape is built as it
     * strikes. Coordinates are about the core's centroid.
     */
    class Shape
    {
    public:
      /** From the Impactor entries (Geometry, Diameter, Edge radius, the
       * orientation and random-polyhedron entries); throws InputError
       * naming the entry for a shape that cannot be built. */
      explicit Shape(const ImpactorParameters &parameters);

      /** The unit-scale core of a named geometry before scaling and
       * rotation (cube, tetrahedron, octahedron, random polyhedron, mesh
       * file: its distinct surface vertices about their bounding box's
       * centre, the farthest at distance 1, and @p enclosed_volume, the
       * volume the file's mesh encloses at that scale). */
      static std::vector<Eigen::Vector3d>
      core_points(const ImpactorParameters &parameters,
                  double                   *enclosed_volume = nullptr);

      bool
      is_sphere() const
      {
        return sphere;
      }
      /** Distance from the centroid to the surface along the unit vector
       * @p u (m): the body is star-shaped about it. */
      double
      radial(const Eigen::Vector3d &u) const;
      /** The support function max over the body of x . u (m). */
      double
      support(const Eigen::Vector3d &u) const;
      /** A point of the body where x . u is largest (m). */
      Eigen::Vector3d
      support_point(const Eigen::Vector3d &u) const;
      /** Is the body its own mirror image across the plane x_axis = 0? */
      bool
      mirror_symmetric(int axis) const;
      const ShapeDescriptors &
      descriptors() const
      {
        return info;
      }
      /** The rotation applied to the core (body to world). */
      const Eigen::Matrix3d &
      rotation() const
      {
        return Q;
      }
      const std::string &
      name() const
      {
        return geometry;
      }

    private:
      struct Face
      {
        Eigen::Vector3d           n; //< outward unit normal
        double                    h; //< n . x = h on the face
        std::vector<unsigned int> loop;
      };
      /** The side of the smallest square aperture the body passes through
       * by translation (the descriptors' sieve size). */
      double
      sieve_size() const;
      /** Distance from @p x to the core (0 inside). */
      double
      core_distance(const Eigen::Vector3d &x) const;
      /** Hull faces of the points (brute force: a few dozen points). */
      static std::vector<Face>
      hull(const std::vector<Eigen::Vector3d> &p);

      std::string                  geometry;
      bool                         sphere = true;
      double                       r      = 0; //< edge radius (m)
      std::vector<Eigen::Vector3d> v;          //< core vertices (m)
      std::vector<Face>            faces;
      Eigen::Matrix3d              Q = Eigen::Matrix3d::Identity();
      ShapeDescriptors             info;
    };

    /** Rotation of the z-x-z Euler angles (rad). */
    Eigen::Matrix3d
    euler_rotation(double alpha, double beta, double gamma);
    /** A rotation drawn uniformly (Shoemake's quaternion) from @p seed. */
    Eigen::Matrix3d
    random_rotation(unsigned long long seed);
  } // namespace fem
} // namespace crater

#endif
