// Polyhedral impactors on elastic K9 glass (3D), coarse variants of the
// checks in doc/shapes.md:
// - the contact at a cube's face and edge, particle by particle: a particle
//   1.5 contact thicknesses inside the bottom face is pushed out along the
//   face's normal with k times its penetration (1e-9); one below the face's
//   rim, beside the body, along the line from the edge (1e-9); one behind
//   the side face's plane but below the body, nearer the bottom face than
//   the contact thickness only through the side face's rim, feels nothing;
// - flat punch (prm/verification/punch_cube.prm at dx = b/8.3, block 2b
//   deep and wide beyond the face's centre, quarter model): a rigid sharp
//   cube lands face down and rebounds; its contact stiffness F_max /
//   delta_max against the rigid square punch on a half-space, K = 2 beta E*
//   sqrt(A/pi) (beta = 1.0122, King 1987), and the contact time against
//   the harmonic pi sqrt(M/K). Asserted within 10% at this spacing
//   (measured 0.907 and 1.053); doc/shapes.md has the finer runs (0.96-1.17
//   of K: the fixed bottom at 2b stiffens, coarse spacing softens). The
//   momentum the cube lost equals the contact impulse (1e-6) and energy is
//   kept (1e-3);
// - momentum of glass and cube together (less what the fixed layers'
//   supports gave the glass), a tilted cube striking at 45 deg, no
//   symmetry plane, the corrected kernel gradient without artificial
//   stress (whose SPH forces keep angular momentum, tests/sph/
//   momentum_free_block), to 0.6 us (the corner meets the coarse lattice
//   at 0.3 us): linear momentum kept
//   to round-off (1e-9 of the impact's); angular momentum too without
//   friction (1e-9 of p0 R); with Coulomb friction mu = 0.3 the penalty
//   layer's lever arm adds a torque (the particle takes f at its centre,
//   the body at the surface point, up to a contact thickness apart), and
//   angular momentum less its impulse is kept to 1e-9; that impulse is
//   printed (a few % of p0 R at this spacing);
// - a cube with its edge radius at D/2 is the sphere: its run equals the
//   sphere's (prm/verification/hertz_rigid.prm, coarse) to
//   1e-9 in approach, force and duration (dx = a/2, block 5a), though its mass
//   centre, inertia and mesh come through the polyhedron's code.

#include <crater/app/driver.h>
#include <crater/contact/penalty_contact.h>
#include <crater/fem/shape.h>

#include <cmath>
#include <sstream>

#include "../tests.h"

using namespace crater_tests;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::ostringstream                       log;
  {
    // A rigid sharp cube, bottom face at z = 0 (its lowest point at the
    // origin), and three particles.
    crater::fem::ImpactorParameters ip;
    ip.geometry = "cube";
    ip.type     = "rigid";
    ip.rigid    = true;
    const crater::fem::Shape shape(ip);
    const double             h = shape.descriptors().inscribed_radius;
    using Vec                  = crater::sph::Vec<3>;
    crater::fem::Impactor<3> cube(
      ip, Vec(0, 0, h), Vec(0, 0, 0), {}, Vec(0, 0, 0), 1e-6);
    const double                       dx = 0.2e-6;
    crater::contact::ContactParameters cp;
    crater::contact::PenaltyContact<3> contact(cp, dx, 1e11);
    const double rc = contact.thickness(), k = contact.stiffness();
    crater::sph::ParticleStorage<3> P;
    P.resize(3);
    P.n_owned = 3;
    P.x       = {Vec(0.1e-6, 0.2e-6, 0.5 * rc),          // inside, 1.5 rc deep
                 Vec(h + 0.3 * rc, 0.1e-6, -0.4 * rc),   // below the rim
                 Vec(h - 0.05 * rc, 0.1e-6, -1.2 * rc)}; // below, out of reach
    for (unsigned int i = 0; i < 3; ++i)
      {
        P.v[i].setZero();
        P.a[i].setZero();
        P.m[i]     = 1e-15;
        P.fixed[i] = 0;
        P.id[i]    = i;
      }
    const crater::sph::Domain<3> serial;
    contact.apply(P, cube.surface(), 0, serial);
    const Vec f0 = P.a[0] * P.m[0], f1 = P.a[1] * P.m[1], f2 = P.a[2] * P.m[2];
    std::cout << "inside " << f0.transpose() << "\nrim " << f1.transpose()
              << "\nout of reach " << f2.transpose() << std::endl;
    check_relative("inside the face: pushed out with k x 1.5 rc",
                   -f0[2],
                   k * 1.5 * rc,
                   1e-9);
    check("inside the face: along the face's normal",
          std::hypot(f0[0], f0[1]) < 1e-9 * f0.norm(),
          num(std::hypot(f0[0], f0[1]) / f0.norm()));
    const Vec    line = P.x[1] - Vec(h, P.x[1][1], 0);
    const double gap  = line.norm();
    check_relative("below the rim: k (rc - distance to the edge)",
                   f1.norm(),
                   k * (rc - gap),
                   1e-9);
    check("below the rim: along the line from the edge",
          (f1.normalized() - line.normalized()).norm() < 1e-9,
          num((f1.normalized() - line.normalized()).norm()));
    check("out of reach below the body: no force",
          f2.norm() == 0,
          num(f2.norm()));
  }
  {
    const auto   s = crater::run_file(prm_file("verification/punch_cube.prm"),
                                    {{"Run/Output directory", "punch"},
                                       {"SPH/Particle spacing", "1.25e-6"}},
                                    log,
                                    {true});
    const double E = 74.56e9, nu = 0.2263, Es = E / (1 - nu * nu);
    const double b = s.number("impactor_sieve_size_m"); // the cube's edge
    const double K = 2 * 1.0122 * Es * b / std::sqrt(M_PI);
    const double M = s.number("impactor_mass_kg");
    check_relative("cube edge from its volume: (pi/6)^(1/3) D",
                   b,
                   std::cbrt(M_PI / 6) * 12.8e-6,
                   1e-9);
    check_relative("flat punch: stiffness F_max / delta_max vs 2 beta E* "
                   "sqrt(A/pi)",
                   s.number("max_contact_force_N") / s.number("max_approach_m"),
                   K,
                   0.10);
    check_relative("flat punch: contact time vs pi sqrt(M/K)",
                   s.number("contact_duration_s"),
                   M_PI * std::sqrt(M / K),
                   0.10);
    check_relative("flat punch: momentum lost by the cube = contact impulse",
                   s.number("impactor_normal_momentum_change_N_s"),
                   s.number("contact_normal_impulse_N_s"),
                   1e-6);
    check("flat punch: energy kept within 1e-3",
          std::abs(s.number("energy_error_relative")) < 1e-3,
          num(s.number("energy_error_relative")));
    check("flat punch: restitution above 0.95",
          s.number("restitution_coefficient") > 0.95,
          num(s.number("restitution_coefficient")));
  }
  for (const double mu : {0.0, 0.3})
    {
      // Momentum balance of an oblique impact (see the header).
      const std::string what = "45 deg, mu = " + num(mu) + ": ";
      const auto        s
        = crater::run_file(prm_file("verification/punch_cube.prm"),
                           {{"Run/Output directory", "oblique_" + num(mu)},
                            {"Run/End time", "6e-7"},
                            {"SPH/Particle spacing", "1.25e-6"},
                            {"SPH/Kernel gradient correction", "true"},
                            {"SPH/Artificial stress", "false"},
                            {"Impactor/Euler angles", "10, 25, 40"},
                            {"Impactor/Angle", "45"},
                            {"Impact/Symmetry", "false"},
                            {"Impact/Block width", "10e-6"},
                            {"Impact/Block depth", "10e-6"},
                            {"Contact/Friction coefficient", num(mu)}},
                           log,
                           {true});
      check(what + "linear momentum of glass and cube kept (1e-9)",
            s.number("system_momentum_change_relative") < 1e-9,
            num(s.number("system_momentum_change_relative")));
      check(what
              + "angular momentum less the lever's impulse kept (1e-9 "
                "of p0 R)",
            s.number("system_angular_momentum_change_relative") < 1e-9,
            num(s.number("system_angular_momentum_change_relative")));
      const double lever = s.number("contact_lever_angular_impulse_relative");
      if (mu == 0)
        check(what + "no lever impulse without friction (1e-12 of p0 R)",
              lever < 1e-12,
              num(lever));
      else
        {
          std::cout << what << "the penalty layer's lever impulse " << lever
                    << " of p0 R" << std::endl;
          check(what + "friction did work", s.number("friction_work_J") > 0);
        }
    }
  {
    const std::vector<std::pair<std::string, std::string>> coarse
      = {{"Impactor/Speed", "5"},
         {"Impact/Particles per contact radius", "2"},
         {"Impact/Automatic size", "5"}};
    auto sphere = coarse, cube = coarse;
    sphere.push_back({"Run/Output directory", "sphere"});
    cube.push_back({"Run/Output directory", "rounded_cube"});
    cube.push_back({"Impactor/Geometry", "cube"});
    cube.push_back({"Impactor/Edge radius", "6.4e-6"});
    const auto a = crater::run_file(prm_file("verification/hertz_rigid.prm"),
                                    sphere,
                                    log,
                                    {true});
    const auto c = crater::run_file(prm_file("verification/hertz_rigid.prm"),
                                    cube,
                                    log,
                                    {true});
    for (const std::string key :
         {"max_approach_m", "max_contact_force_N", "contact_duration_s"})
      check_relative("cube with r_e = D/2 = the sphere: " + key,
                     c.number(key),
                     a.number(key),
                     1e-9);
  }
  return finish();
}
