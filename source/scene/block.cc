#include <crater/base/input.h>
#include <crater/material/material.h>
#include <crater/scene/block.h>
#include <crater/sph/boundary.h>
#include <crater/sph/lattice.h>

#include <deal.II/base/parameter_handler.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace crater
{
  namespace scene
  {
    template <int dim>
    void
    Block<dim>::declare_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii::Patterns;
      prm.enter_subsection("Block");
      // Lists of finite numbers: the patterns refuse nan, inf and text.
      const List per_axis(Double(), 2, 3), edges(Double(0), 2, 3);
      prm.declare_entry("Size",
                        "1e-6, 1e-6, 1e-6",
                        edges,
                        "Edge lengths of the block, comma-separated, one per "
                        "dimension (m). A 2D run reads the first two.");
      prm.declare_entry("Origin",
                        "0, 0, 0",
                        per_axis,
                        "Lower corner of the block (m).");
      prm.declare_entry("Initial velocity",
                        "0, 0, 0",
                        per_axis,
                        "Uniform initial velocity (m/s).");
      prm.declare_entry("Initial angular velocity",
                        "0, 0, 0",
                        List(Double(), 3, 3),
                        "Rigid rotation about the block centre (rad/s); 2D "
                        "uses the z component (the third).");
      prm.declare_entry("Random velocity amplitude",
                        "0",
                        Double(0),
                        "Each velocity component gets a reproducible "
                        "pseudo-random value in [-A, A] (m/s).");
      prm.declare_entry("Symmetry planes",
                        "",
                        List(Anything()),
                        "Comma-separated planes such as 'x=0, y=0' (m); each "
                        "must coincide with a face of the block.");
      const List faces(Selection("x-|x+|y-|y+|z-|z+"), 0, 6);
      prm.declare_entry("Fixed faces",
                        "",
                        faces,
                        "Comma-separated faces (x-, x+, y-, y+, z-, z+) that "
                        "get fixed particle layers outside the block.");
      prm.declare_entry("Fixed layers",
                        "3",
                        Integer(1, 10),
                        "Number of fixed particle layers on each fixed face.");
      prm.declare_entry("Absorbing faces",
                        "",
                        faces,
                        "Comma-separated faces (x-, x+, ...) whose outer "
                        "particle layer carries Lysmer-Kuhlemeyer dashpots "
                        "(traction rho c_L v_n, rho c_S v_t): waves leave "
                        "instead of reflecting, as into a half-space. Not on "
                        "fixed faces or symmetry planes.");
      prm.leave_subsection();
    }



    namespace
    {
      std::vector<double>
      first(const std::vector<double> &v, const unsigned int n)
      {
        return std::vector<double>(v.begin(), v.begin() + n);
      }

      /** Reproducible uniform number in [-1, 1] from an integer (splitmix64).
       */
      double
      hash_uniform(std::uint64_t z)
      {
        z += 0x9e3779b97f4a7c15ULL;
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        z = z ^ (z >> 31);
        return 2.0 * (static_cast<double>(z >> 11) / 9007199254740992.0) - 1.0;
      }
    } // namespace



    template <int dim>
    Block<dim>::Block(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Block");
      auto read = [&](const std::string &entry, const unsigned int n) {
        const std::string text = prm.get(entry);
        const auto        all  = split_list(text);
        // Accept "a, b, c" in 2D (the third is ignored) for shared files.
        if (dim == 2 && all.size() == 3)
          return first(parse_components(text, 3, "Block/" + entry), n);
        return parse_components(text, n, "Block/" + entry);
      };
      BlockGeometry<dim> &g         = geometry;
      const std::string   size_text = prm.get("Size");
      g.size                        = read("Size", dim);
      g.origin                      = read("Origin", dim);
      g.velocity                    = read("Initial velocity", dim);
      const std::string velocity    = prm.get("Initial velocity");
      const std::string spin        = prm.get("Initial angular velocity");
      g.angular_velocity
        = parse_components(spin, 3, "Block/Initial angular velocity");
      // A 2D run has no z velocity and turns about z only: a value it would
      // drop is refused (a shared 3D file's zeros are fine).
      if (dim == 2)
        {
          const auto v = split_list(velocity);
          require(v.size() < 3 || parse_components(velocity, 3, "")[2] == 0,
                  "Block/Initial velocity",
                  velocity,
                  "a 2D run has no z component, so its third would be "
                  "ignored: give two components, or 0 as the third");
          require(g.angular_velocity[0] == 0 && g.angular_velocity[1] == 0,
                  "Block/Initial angular velocity",
                  spin,
                  "a 2D run turns about z only (the third component), so "
                  "the x and y components would be ignored: set them to 0");
        }
      g.random_amplitude   = prm.get_double("Random velocity amplitude");
      const auto planes    = split_list(prm.get("Symmetry planes"));
      const auto fixed     = split_list(prm.get("Fixed faces"));
      g.fixed_layers       = prm.get_integer("Fixed layers");
      const auto absorbing = split_list(prm.get("Absorbing faces"));
      prm.leave_subsection();
      for (int d = 0; d < dim; ++d)
        require(g.size[d] > 0,
                "Block/Size",
                size_text,
                "every edge length must be positive");

      // Symmetry planes must lie on a face of the block.
      for (const auto &text : planes)
        {
          const sph::Plane plane
            = sph::parse_plane(text, dim, "Block/Symmetry planes");
          const double lo  = g.origin[plane.axis];
          const double hi  = g.origin[plane.axis] + g.size[plane.axis];
          const double tol = 1e-6 * g.size[plane.axis];
          require(std::abs(plane.position - lo) < tol
                    || std::abs(plane.position - hi) < tol,
                  "Block/Symmetry planes",
                  text,
                  "a symmetry plane must coincide with a face of the block "
                  "(here "
                    + std::string(1, char('x' + plane.axis)) + " = "
                    + format_number(lo) + " or " + format_number(hi) + ")");
          g.symmetry_planes.push_back(plane);
        }
      const auto face = [&](const std::string &name, const std::string &entry) {
        const bool ok = name.size() == 2 && name[0] >= 'x'
                        && name[0] < 'x' + dim
                        && (name[1] == '-' || name[1] == '+');
        require(ok,
                entry,
                name,
                std::string("faces are named x-, x+, y-, y+")
                  + (dim == 3 ? ", z-, z+" : ""));
        return Face{name[0] - 'x', name[1] == '-'};
      };
      for (const auto &f : fixed)
        g.fixed_faces.push_back(face(f, "Block/Fixed faces"));
      for (const auto &f : absorbing)
        g.absorbing_faces.push_back(face(f, "Block/Absorbing faces"));
    }



    template <int dim>
    void
    Block<dim>::build(const sph::SolverParameters &sph,
                      const material::Material    &material,
                      sph::ParticleStorage<dim>   &particles,
                      std::vector<sph::Plane>     &planes)
    {
      // Rings about the y axis move rigidly only along it: a radial
      // velocity stretches every ring, and a turn in the meridian plane
      // is no motion of a ring at all.
      if (sph.axisymmetric())
        {
          require(geometry.velocity[0] == 0,
                  "Block/Initial velocity",
                  format_number(geometry.velocity[0]) + ", "
                    + format_number(geometry.velocity[1]),
                  "in the axisymmetric geometry a uniform x (radial) "
                  "velocity is no rigid motion: it stretches every ring. "
                  "Only the y (axial) component may be set");
          require(geometry.angular_velocity[2] == 0,
                  "Block/Initial angular velocity",
                  format_number(geometry.angular_velocity[2]) + " (z)",
                  "in the axisymmetric geometry a turn in the meridian "
                  "plane is no rigid motion of the rings (the rings about "
                  "the y axis cannot spin in a 2D model): run 3D");
        }
      geometry.build(sph.spacing, material, particles, planes);
    }



    template <int dim>
    double
    Block<dim>::default_end_time(const material::Material &material) const
    {
      // Two longitudinal transits of the largest edge.
      material::PointState s;
      const double         c
        = material.longitudinal_wave_speed(s, material.reference_density());
      return 2.0 * geometry.largest_edge() / c;
    }



    template <int dim>
    double
    BlockGeometry<dim>::largest_edge() const
    {
      double l = 0;
      for (int d = 0; d < dim; ++d)
        l = std::max(l, size[d]);
      return l;
    }



    template <int dim>
    void
    BlockGeometry<dim>::build(const double               dx,
                              const material::Material  &material,
                              sph::ParticleStorage<dim> &particles,
                              std::vector<sph::Plane>   &planes) const
    {
      // The count first: an edge of 1e308 m or a spacing of 1e-300 m must
      // be refused before an index overflows.
      double count = 1;
      for (int d = 0; d < dim; ++d)
        count *= std::max(1.0, size[d] / dx);
      sph::check_particle_count(count, dim);
      std::array<int, dim> n;
      for (int d = 0; d < dim; ++d)
        {
          n[d] = static_cast<int>(std::round(size[d] / dx));
          require(n[d] >= 1 && size[d] >= 0.999 * dx,
                  "SPH/Particle spacing",
                  format_number(dx),
                  "it must not exceed the block's edge lengths (Block/Size)");
        }
      planes.insert(planes.end(),
                    symmetry_planes.begin(),
                    symmetry_planes.end());

      // Fixed faces: extra layers outside the block.
      std::array<int, dim> lo, hi;
      for (int d = 0; d < dim; ++d)
        {
          lo[d] = 0;
          hi[d] = n[d];
        }
      for (const Face &face : fixed_faces)
        (face.low ? lo[face.axis] : hi[face.axis])
          = face.low ? -static_cast<int>(fixed_layers) :
                       n[face.axis] + static_cast<int>(fixed_layers);

      const double    rho0   = material.reference_density();
      const double    mass   = rho0 * std::pow(dx, dim);
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (int d = 0; d < dim; ++d)
        centre[d] = origin[d] + 0.5 * size[d];
      const Eigen::Vector3d w(angular_velocity[0],
                              angular_velocity[1],
                              angular_velocity[2]);
      // Room for every site at once (the count is checked first: a user's
      // size error reads as such, not as a failed allocation).
      particles.reserve(particles.size()
                        + sph::lattice_site_count<dim>(lo, hi));
      sph::for_each_lattice_site<dim>(
        lo, hi, [&](const std::array<int, dim> &i) {
          sph::Vec<dim> x;
          bool          fixed = false;
          for (int k = 0; k < dim; ++k)
            {
              x[k] = origin[k] + (i[k] + 0.5) * dx;
              if (i[k] < 0 || i[k] >= n[k])
                fixed = true;
            }
          sph::Vec<dim> v;
          for (int k = 0; k < dim; ++k)
            v[k] = velocity[k];
          // Rigid rotation omega x (x - c).
          Eigen::Vector3d r = Eigen::Vector3d::Zero();
          for (int k = 0; k < dim; ++k)
            r[k] = x[k] - centre[k];
          const Eigen::Vector3d wr = w.cross(r);
          for (int k = 0; k < dim; ++k)
            v[k] += wr[k];
          if (random_amplitude > 0)
            for (int k = 0; k < dim; ++k)
              v[k]
                += random_amplitude * hash_uniform(particles.size() * 3ULL + k);
          particles.add_particle(x, v, mass, rho0, fixed);
          for (const Face &face : surface_faces)
            if (!fixed && i[face.axis] == (face.low ? 0 : n[face.axis] - 1))
              particles.surface.back() = 1;
        });

      // Absorbing faces: dashpots of the material's reference wave speeds.
      material::PointState s0;
      const double         cl = material.longitudinal_wave_speed(s0, rho0);
      const double         cb = material.bulk_sound_speed(s0, rho0);
      const double cs = std::sqrt(std::max(0.75 * (cl * cl - cb * cb), 0.0));
      for (const Face &face : absorbing_faces)
        {
          require(std::find(fixed_faces.begin(), fixed_faces.end(), face)
                    == fixed_faces.end(),
                  "Block/Absorbing faces",
                  face.name(),
                  "a face is either fixed or absorbing");
          const double position
            = origin[face.axis] + (face.low ? 0 : n[face.axis] * dx);
          for (const auto &plane : planes)
            require(plane.axis != face.axis
                      || std::abs(plane.position - position) > 0.5 * dx,
                    "Block/Absorbing faces",
                    face.name(),
                    "a symmetry plane cannot absorb");
          sph::add_absorbing_face(particles, face.axis, position, dx, cl, cs);
        }
    }

    template struct BlockGeometry<2>;
    template struct BlockGeometry<3>;
    template class Block<2>;
    template class Block<3>;
  } // namespace scene
} // namespace crater
