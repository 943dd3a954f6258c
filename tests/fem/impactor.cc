// The alumina impactor on its own (no glass):
// - geometry: every contact-surface node lies on the sphere; the quarter
//   sphere's mass is rho (4/3 pi R^3)/4 (degree 2: within 0.1%, measured
//   5e-5; degree 1 facets lose volume: within 5%, measured 4.4%); between
//   the nodes the curved degree-2 faces stay within 1e-3 R of the sphere
//   (measured 2.2e-4 R on the coarsest faces), flat degree-1 faces depart by
//   more than 1e-2 R (measured 0.037 R);
// - free flight with spin (full sphere, 12.8 um, rim speed 50 m/s, a
//   quarter turn): the rigid body keeps its kinetic energy to round-off and
//   turns by exactly omega t; the deformable body (total-Lagrangian
//   St. Venant-Kirchhoff) keeps its total energy within 1e-4, and its stress
//   stays at the centrifugal scale rho omega^2 R^2 (below 3x it), where a
//   small-strain update would reach E (1 - cos 90 deg) = 350 GPa;
// - the stable step 2/omega_max from power iteration is sharp: 3000 steps
//   at 0.95x it stay bounded, at 1.05x they blow up (1.02x blows up too).

#include <crater/fem/impactor.h>

#include <cmath>
#include <limits>

#include "../tests.h"

using namespace crater_tests;
using crater::fem::Impactor;
using crater::fem::ImpactorParameters;
using Vec = crater::sph::Vec<3>;

namespace
{
  double
  surface_error(const Impactor<3> &body,
                const Vec         &c,
                const double       R,
                double            *max_node_error)
  {
    const auto &S   = body.surface();
    double      err = 0, node_err = 0;
    for (const auto &x : S.x)
      node_err = std::max(node_err, std::abs((x - c).norm() - R));
    std::vector<double> N(S.nodes_per_face), dN(2 * S.nodes_per_face);
    for (unsigned int f = 0; f < S.n_faces(); ++f)
      for (const double a : {0.25, 0.5, 0.75})
        for (const double b : {0.25, 0.5, 0.75})
          {
            const double xi[2] = {a, b};
            S.shape(xi, N.data(), dN.data());
            Vec x = Vec::Zero();
            for (unsigned int k = 0; k < S.nodes_per_face; ++k)
              x += N[k] * S.x[S.face_nodes[f * S.nodes_per_face + k]];
            err = std::max(err, std::abs((x - c).norm() - R));
          }
    *max_node_error = node_err;
    return err;
  }

  /** Run @p steps of free flight; returns the largest energy change. */
  double
  fly(Impactor<3> &body, const double dt, const unsigned int steps)
  {
    const auto   s0 = body.state(true);
    const double e0 = s0.kinetic_energy + s0.strain_energy;
    double       de = 0;
    body.compute_acceleration();
    for (unsigned int n = 0; n < steps; ++n)
      {
        body.half_kick(dt);
        body.drift(dt);
        body.compute_acceleration();
        body.half_kick(dt);
        if (n % 50 == 0 || n + 1 == steps)
          {
            const auto   s = body.state(true);
            const double r
              = std::abs(s.kinetic_energy + s.strain_energy - e0) / e0;
            if (!std::isfinite(r)) // blown up (std::max would drop a NaN)
              return std::numeric_limits<double>::infinity();
            de = std::max(de, r);
          }
      }
    return de;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const double                             R = 6.4e-6;
  const Vec                                c(0, 0, R);
  const Vec                                bottom(0, 0, 0);
  ImpactorParameters                       prm;
  prm.diameter           = 2 * R;
  const double rho       = prm.density;
  const double m_quarter = rho * 4.0 / 3.0 * M_PI * R * R * R / 4;

  // Geometry of the quarter sphere, degree 2 and 1.
  for (const unsigned int p : {2u, 1u})
    {
      prm.degree            = p;
      prm.local_refinements = 3;
      prm.refinement_radius = 2e-6;
      Impactor<3>       body(prm, c, Vec(0, 0, -50), {0, 1}, bottom, 2e-7);
      double            node_err = 0;
      const double      face_err = surface_error(body, c, R, &node_err);
      const std::string d        = "degree " + std::to_string(p) + ": ";
      check(d + "surface nodes on the sphere (1e-12 R)",
            node_err < 1e-12 * R,
            num(node_err));
      if (p == 2)
        {
          check_relative(d + "quarter sphere mass",
                         body.mass(),
                         m_quarter,
                         1e-3);
          check(d + "curved faces within 1e-3 R of the sphere",
                face_err < 1e-3 * R,
                num(face_err / R));
        }
      else
        {
          check_relative(d + "quarter sphere mass",
                         body.mass(),
                         m_quarter,
                         0.05);
          check(d + "flat faces depart from the sphere by more than 1e-2 R",
                face_err > 1e-2 * R,
                num(face_err / R));
        }
      std::cout << body.describe() << ", face error " << face_err / R << " R"
                << std::endl;
    }

  // Free flight with spin: full sphere, rim speed 50 m/s, a quarter turn.
  const double          omega = 50 / R;
  const double          t_end = 0.5 * M_PI / omega;
  const Eigen::Vector3d w(0, omega, 0);
  prm.degree             = 2;
  prm.local_refinements  = 0;
  prm.global_refinements = 1;
  {
    prm.rigid = true;
    Impactor<3> body(prm, c, Vec::Zero(), {}, bottom, 1e-6);
    body.set_angular_velocity(w);
    const Vec    x0 = body.surface().x[0];
    const double dt = t_end / 2000;
    const double de = fly(body, dt, 2000);
    check("rigid spin: kinetic energy kept to 1e-12", de < 1e-12, num(de));
    // A quarter turn about y maps (x, z) - c to (z, -x) - c.
    const Vec    r0     = x0 - c;
    const Vec    expect = c + Vec(r0[2], r0[1], -r0[0]);
    const double err    = (body.surface().x[0] - expect).norm();
    check("rigid spin: a surface node turns by omega t (1e-9 R)",
          err < 1e-9 * R,
          num(err / R));
  }
  {
    prm.rigid = false;
    Impactor<3> body(prm, c, Vec::Zero(), {}, bottom, 1e-6);
    body.set_angular_velocity(w);
    const double dt_crit = body.critical_time_step();
    const double c_l     = std::sqrt(
      prm.youngs_modulus * (1 - prm.poisson_ratio)
      / ((1 + prm.poisson_ratio) * (1 - 2 * prm.poisson_ratio) * rho));
    std::cout << body.describe() << ", critical step " << dt_crit
              << " s, h_min / c_L = " << body.min_cell_size() / c_l << " s"
              << std::endl;
    const unsigned int steps = std::ceil(t_end / (0.8 * dt_crit));
    const double       de    = fly(body, t_end / steps, steps);
    const auto         s     = body.state(true);
    const double       scale = rho * omega * omega * R * R;
    check("deformable spin: total energy kept within 1e-4", de < 1e-4, num(de));
    check("deformable spin: stress below 3 rho omega^2 R^2 after a quarter "
          "turn",
          s.max_von_mises < 3 * scale,
          num(s.max_von_mises) + " Pa vs rho omega^2 R^2 = " + num(scale));
    check("deformable spin: turned as a body (omega kept within 1e-3)",
          std::abs(s.angular_velocity[1] - omega) < 1e-3 * omega,
          num(s.angular_velocity[1] / omega));

    // The stable step: 5% above it the explicit update blows up, 5% below
    // it does not (plain flight without spin, 400 steps from a kick).
    for (const double f : {0.95, 1.05})
      {
        Impactor<3> b2(prm, c, Vec::Zero(), {}, bottom, 1e-6);
        b2.set_angular_velocity(w);
        const double d = fly(b2, f * dt_crit, 3000);
        if (f < 1)
          check("0.95 x the critical step is stable", d < 1e-2, num(d));
        else
          check("1.05 x the critical step is unstable", !(d < 1), num(d));
      }
  }
  return finish();
}
