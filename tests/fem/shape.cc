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
// - free flight of a tumbling rigid random polyhedron (an asymmetric top,
//   spun about an axis off its principal ones, 2,000 steps): its angular
//   momentum and kinetic energy kept to round-off (1e-12 relative).

#include <crater/fem/impactor.h>
#include <crater/fem/shape.h>

#include <cmath>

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
  mesh_on_shape();
  tumbling();
  return finish();
}
