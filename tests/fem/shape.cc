// Polyhedral abrasives on their own (no glass), against closed forms:
// - descriptors of the sharp regular solids of equivalent-volume diameter D
//   (volume pi D^3/6; Wadell sphericity (pi/6)^(1/3) = 0.806 for the cube,
//   0.671 for the tetrahedron, 0.846 for the octahedron; circumscribed and
//   inscribed radii; the sieve size, the cube's edge and the tetrahedron's
//   edge over sqrt 2), to 1e-9;
// - a rounded cube's volume from Steiner's formula equals the volume of its
//   deal.II mesh mapped onto it: -1.5% at one global refinement (the
//   default), +0.17% at two (asserted: 0.5%), -0.016% at three;
// - r_e = D/2 turns any polyhedron into the sphere of diameter D;
// - the mesh of a turned cube lies on the cube (every contact node within
//   1e-9 D of a face plane, none outside);
// - a mesh file gives the solid it describes: a cube as an ASCII STL
//   (two triangles a face), an octahedron as a gmsh surface mesh, a cube as
//   a gmsh volume mesh of eight hexahedra, a tetrahedron as OBJ: volume,
//   sphericity and radii as the named solid's (1e-9), turned by the same
//   Euler angles to the same support (1e-9 D); an L-shaped prism's STL is
//   its hull (the L's volume over the hull's: 6/7, 1e-9), and a missing
//   file is an input error naming Impactor/Mesh file;
// - free flight of a tumbling rigid random polyhedron (an asymmetric top,
//   spun about an axis off its principal ones, 2,000 steps): its angular
//   momentum and kinetic energy kept to round-off (1e-12 relative).

#include <crater/fem/impactor.h>
#include <crater/fem/shape.h>

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <fstream>
#include <functional>

#include "../tests.h"

using namespace crater_tests;
using crater::fem::Impactor;
using crater::fem::ImpactorParameters;
using crater::fem::Shape;
using Vec = crater::sph::Vec<3>;

namespace
{
  ImpactorParameters
  shape_of(const std::string &geometry, const double edge = 0)
  {
    ImpactorParameters p;
    p.geometry    = geometry;
    p.diameter    = 12.8e-6;
    p.edge_radius = edge;
    p.type        = "rigid";
    p.rigid       = true;
    return p;
  }

  void
  regular_solids()
  {
    const double D = 12.8e-6, V = M_PI * D * D * D / 6;
    // Edge a from the volume: cube a^3, tetrahedron a^3 / (6 sqrt 2),
    // octahedron sqrt(2)/3 a^3.
    struct Solid
    {
      std::string name;
      double      volume_per_a3, area_per_a2, out_per_a, in_per_a;
    };
    for (const Solid &s : {Solid{"cube", 1, 6, std::sqrt(3.0) / 2, 0.5},
                           Solid{"tetrahedron",
                                 1 / (6 * std::sqrt(2.0)),
                                 std::sqrt(3.0),
                                 std::sqrt(6.0) / 4,
                                 1 / (2 * std::sqrt(6.0))},
                           Solid{"octahedron",
                                 std::sqrt(2.0) / 3,
                                 2 * std::sqrt(3.0),
                                 1 / std::sqrt(2.0),
                                 1 / std::sqrt(6.0)}})
      {
        const Shape  shape(shape_of(s.name));
        const auto  &d = shape.descriptors();
        const double a = std::cbrt(V / s.volume_per_a3);
        check_relative(s.name + ": volume pi D^3/6", d.volume, V, 1e-12);
        check_relative(s.name + ": sphericity",
                       d.sphericity,
                       std::cbrt(M_PI) * std::pow(6 * V, 2.0 / 3)
                         / (s.area_per_a2 * a * a),
                       1e-9);
        check_relative(s.name + ": circumscribed radius",
                       d.circumscribed_radius,
                       s.out_per_a * a,
                       1e-9);
        check_relative(s.name + ": inscribed radius",
                       d.inscribed_radius,
                       s.in_per_a * a,
                       1e-9);
        std::cout << s.name << ": edge " << a << " sieve size " << d.sieve_size
                  << " circumscribed " << d.circumscribed_radius
                  << " inscribed " << d.inscribed_radius << std::endl;
        if (s.name == "cube")
          check_relative("cube: sieve size = edge", d.sieve_size, a, 1e-9);
        // A regular tetrahedron passes a square hole of a / sqrt 2.
        if (s.name == "tetrahedron")
          check_relative("tetrahedron: sieve size = edge / sqrt 2",
                         d.sieve_size,
                         a / std::sqrt(2.0),
                         1e-9);
      }
    check_relative("cube sphericity (pi/6)^(1/3)",
                   Shape(shape_of("cube")).descriptors().sphericity,
                   std::cbrt(M_PI / 6),
                   1e-9);
  }

  using Triangle = std::array<Vec, 3>;

  /** The closed surface of the prism over unit squares (the cells (i, j)
   * of @p cells, in [0, 2]^2), z in [0, 2]: caps of two triangles a square,
   * sides of two a unit square. */
  std::vector<Triangle>
  prism(const std::vector<std::array<int, 2>> &cells)
  {
    std::vector<Triangle> t;
    const auto            in = [&](const int i, const int j) {
      for (const auto &c : cells)
        if (c[0] == i && c[1] == j)
          return true;
      return false;
    };
    // The unit square from corner o along a and b.
    const auto quad = [&](const Vec &o, const Vec &a, const Vec &b) {
      t.push_back(Triangle{{o, o + a, o + a + b}});
      t.push_back(Triangle{{o, o + a + b, o + b}});
    };
    const Vec X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
    for (const auto &c : cells)
      {
        const Vec o(c[0], c[1], 0);
        quad(o, X, Y);
        quad(o + 2 * Z, X, Y);
        for (const double z : {0.0, 1.0})
          {
            const Vec q = o + z * Z;
            if (!in(c[0] - 1, c[1]))
              quad(q, Y, Z);
            if (!in(c[0] + 1, c[1]))
              quad(q + X, Y, Z);
            if (!in(c[0], c[1] - 1))
              quad(q, X, Z);
            if (!in(c[0], c[1] + 1))
              quad(q + Y, X, Z);
          }
      }
    return t;
  }

  /** An ASCII STL of the triangles, each turned so that its normal points
   * along @p outward of its centroid and normal. */
  void
  write_stl(const std::string                                  &file,
            const std::vector<Triangle>                        &triangles,
            const double                                        scale,
            const std::function<Vec(const Vec &, const Vec &)> &outward)
  {
    std::ofstream out(file);
    out << "solid test\n";
    for (auto v : triangles)
      {
        const Vec c = (v[0] + v[1] + v[2]) / 3,
                  n = (v[1] - v[0]).cross(v[2] - v[0]);
        if (n.dot(outward(c, n)) < 0)
          std::swap(v[1], v[2]);
        out << "facet normal 0 0 0\nouter loop\n";
        for (const auto &p : v)
          out << "vertex " << scale * p[0] << " " << scale * p[1] << " "
              << scale * p[2] << "\n";
        out << "endloop\nendfacet\n";
      }
    out << "endsolid test\n";
  }

  void
  mesh_files()
  {
    // A cube of edge 6 um (its faces' centres and edges' midpoints are
    // vertices of the STL too), each triangle turned away from the centre.
    write_stl("cube.stl",
              prism({{{0, 0}}, {{1, 0}}, {{0, 1}}, {{1, 1}}}),
              3e-6,
              [](const Vec &c, const Vec &) -> Vec {
                return c - Vec(1, 1, 1);
              });
    // An octahedron's surface, gmsh 2.2 ASCII, eight triangles.
    {
      std::ofstream out("octahedron.msh");
      out << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n6\n"
             "1 1 0 0\n2 -1 0 0\n3 0 1 0\n4 0 -1 0\n5 0 0 1\n6 0 0 -1\n"
             "$EndNodes\n$Elements\n8\n";
      int k = 1;
      for (const int x : {1, 2})
        for (const int y : {3, 4})
          for (const int z : {5, 6})
            {
              // Outward: (x, y, z) counter-clockwise in the octant of odd
              // parity, the other way round in the rest.
              const bool odd = (x == 2) ^ (y == 4) ^ (z == 6);
              out << k++ << " 2 2 0 1 " << x << " " << (odd ? z : y) << " "
                  << (odd ? y : z) << "\n";
            }
      out << "$EndElements\n";
    }
    // A cube as a gmsh volume mesh: eight hexahedra (27 nodes).
    {
      std::ofstream out("cube.msh");
      out << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n27\n";
      const auto node = [](const int i, const int j, const int k) {
        return 1 + i + 3 * j + 9 * k;
      };
      for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j)
          for (int i = 0; i < 3; ++i)
            out << node(i, j, k) << " " << i - 1 << " " << j - 1 << " " << k - 1
                << "\n";
      out << "$EndNodes\n$Elements\n8\n";
      int e = 1;
      for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
          for (int i = 0; i < 2; ++i)
            out << e++ << " 5 2 0 1 " << node(i, j, k) << " "
                << node(i + 1, j, k) << " " << node(i + 1, j + 1, k) << " "
                << node(i, j + 1, k) << " " << node(i, j, k + 1) << " "
                << node(i + 1, j, k + 1) << " " << node(i + 1, j + 1, k + 1)
                << " " << node(i, j + 1, k + 1) << "\n";
      out << "$EndElements\n";
    }
    // A tetrahedron as OBJ.
    {
      std::ofstream out("tetrahedron.obj");
      out << "v 1 1 1\nv 1 -1 -1\nv -1 1 -1\nv -1 -1 1\n"
             "f 1 2 3\nf 1 4 2\nf 1 3 4\nf 2 4 3\n";
    }
    struct Case
    {
      std::string file, solid;
    };
    for (const Case &c : {Case{"cube.stl", "cube"},
                          Case{"octahedron.msh", "octahedron"},
                          Case{"cube.msh", "cube"},
                          Case{"tetrahedron.obj", "tetrahedron"}})
      {
        ImpactorParameters f = shape_of("mesh file"), g = shape_of(c.solid);
        f.mesh_file    = c.file;
        f.euler_angles = g.euler_angles = "20, 35, 50";
        const Shape       a(f), b(g);
        const auto       &da = a.descriptors(), &db = b.descriptors();
        const std::string what = c.file + " = the " + c.solid + ": ";
        check_relative(what + "volume", da.volume, db.volume, 1e-9);
        check_relative(what + "sphericity", da.sphericity, db.sphericity, 1e-9);
        check_relative(what + "circumscribed radius",
                       da.circumscribed_radius,
                       db.circumscribed_radius,
                       1e-9);
        check_relative(what + "inscribed radius",
                       da.inscribed_radius,
                       db.inscribed_radius,
                       1e-9);
        check_relative(what + "convexity 1", da.convexity, 1, 1e-9);
        double worst = 0;
        for (int i = 0; i < 40; ++i)
          {
            const Vec u
              = Vec(std::cos(0.7 * i), std::sin(1.3 * i), 0.9 - 0.045 * i)
                  .normalized();
            worst = std::max(worst, std::abs(a.support(u) - b.support(u)));
          }
        check(what + "same support turned by the same Euler angles (1e-9 D)",
              worst < 1e-9 * 12.8e-6,
              num(worst / 12.8e-6));
      }
    // The L-shaped prism (three unit squares of four): the caps face along
    // z, a side away from the L's cell it bounds.
    const auto in_l = [](const Vec &p) {
      return p[0] > 0 && p[1] > 0 && p[0] < 2 && p[1] < 2
             && !(p[0] > 1 && p[1] > 1);
    };
    write_stl("l_prism.stl",
              prism({{{0, 0}}, {{1, 0}}, {{0, 1}}}),
              1,
              [&](const Vec &c, const Vec &n) -> Vec {
                if (std::abs(n[2]) > 0)
                  return Vec(0, 0, c[2] - 1);
                return in_l(c + 0.5 * n.normalized()) ? Vec(-n) : n;
              });
    {
      ImpactorParameters f = shape_of("mesh file");
      f.mesh_file          = "l_prism.stl";
      check_relative("L-shaped prism: its volume over its hull's (6/7)",
                     Shape(f).descriptors().convexity,
                     6.0 / 7.0,
                     1e-9);
      f.mesh_file = "no_such_file.stl";
      bool named  = false;
      try
        {
          const Shape missing(f);
        }
      catch (const std::exception &e)
        {
          named = std::string(e.what()).find("Impactor/Mesh file")
                  != std::string::npos;
        }
      check("a missing mesh file: an input error naming Impactor/Mesh file",
            named);
    }
  }

  void
  rounded_to_sphere()
  {
    for (const std::string g : {"cube", "tetrahedron", "random polyhedron"})
      {
        const Shape s(shape_of(g, 6.4e-6));
        double      worst = 0;
        for (int i = 0; i < 50; ++i)
          {
            const Eigen::Vector3d u = Eigen::Vector3d(std::sin(i),
                                                      std::cos(3.0 * i),
                                                      std::sin(7.0 * i))
                                        .normalized();
            worst = std::max(worst, std::abs(s.radial(u) - 6.4e-6) / 6.4e-6);
          }
        check(g + " with r_e = D/2 is the sphere (radius within 1e-9)",
              worst < 1e-9,
              num(worst));
      }
  }

  void
  mesh_on_shape()
  {
    // A rounded cube: Steiner's volume against the mesh's.
    {
      ImpactorParameters p = shape_of("cube", 1e-6);
      const Shape        s(p);
      double             mesh_volume = 0;
      for (const unsigned int g : {1, 2})
        {
          p.global_refinements = g;
          Impactor<3> body(
            p, Vec(0, 0, 0), Vec(0, 0, 0), {}, Vec(0, 0, -6e-6), 1e-6);
          mesh_volume = body.mass() / p.density;
          std::cout << "rounded cube: Steiner " << s.descriptors().volume
                    << " mesh " << mesh_volume << " "
                    << mesh_volume / s.descriptors().volume - 1 << " "
                    << body.describe() << std::endl;
        }
      check_relative("rounded cube: mesh volume = Steiner's (0.5%)",
                     mesh_volume,
                     s.descriptors().volume,
                     0.005);
    }
    // A turned sharp cube: the surface nodes on its faces.
    {
      ImpactorParameters p = shape_of("cube");
      p.euler_angles       = "30, 40, 50";
      const Shape s(p);
      Impactor<3> body(
        p, Vec(0, 0, 0), Vec(0, 0, 0), {}, Vec(0, 0, -6e-6), 1.5e-6);
      const double h         = s.descriptors().inscribed_radius;
      double       worst_out = 0, worst_on = 0;
      for (const auto &x : body.surface().x)
        {
          const Eigen::Vector3d b = s.rotation().transpose() * x;
          const double          m = b.cwiseAbs().maxCoeff();
          worst_out               = std::max(worst_out, m - h);
          worst_on                = std::max(worst_on, std::abs(m - h));
        }
      check("turned cube: every contact node on a face (1e-9 D)",
            worst_on < 1e-9 * p.diameter,
            num(worst_on));
    }
  }

  void
  tumbling()
  {
    ImpactorParameters p = shape_of("random polyhedron", 0.5e-6);
    p.aspect_ratios      = "1, 0.7, 0.45";
    p.vertices           = 16;
    p.global_refinements = 0;
    p.local_refinements  = 0;
    Impactor<3> body(p, Vec(0, 0, 0), Vec(1, 2, 3), {}, Vec(0, 0, -6e-6), 3e-6);
    // About 10 turns per microsecond, off the principal axes.
    body.set_angular_velocity(Eigen::Vector3d(4e7, -2.5e7, 6e7));
    const auto            s0 = body.state(false);
    const double          e0 = s0.kinetic_energy;
    const Eigen::Vector3d L0 = s0.angular_momentum;
    std::cout << "inertia\n" << body.inertia() << std::endl;
    const double dt = 1e-10;
    double       de = 0, dl = 0;
    for (int n = 0; n < 2000; ++n)
      {
        body.half_kick(dt);
        body.drift(dt);
        body.compute_acceleration();
        body.half_kick(dt);
        const auto s = body.state(false);
        de           = std::max(de, std::abs(s.kinetic_energy - e0) / e0);
        dl = std::max(dl, (s.angular_momentum - L0).norm() / L0.norm());
      }
    std::cout << "tumbling: energy " << de << " momentum " << dl << " |L0| "
              << L0.norm() << std::endl;
    check("tumbling polyhedron: kinetic energy kept (1e-12)",
          de < 1e-12,
          num(de));
    check("tumbling polyhedron: angular momentum kept (1e-12)",
          dl < 1e-12,
          num(dl));
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  regular_solids();
  rounded_to_sphere();
  mesh_files();
  mesh_on_shape();
  tumbling();
  return finish();
}
