// The runtime guards (contact::CoupledStep::check) on a small free elastic
// block (512 particles): a sound state passes; a non-finite velocity, a
// particle thrown beyond the escape distance and a collapsed time step are
// each reported with what, which particle and when. The energy and
// penetration guards are exercised on whole runs in base/run_status.

#include <crater/app/driver.h>
#include <crater/base/input.h>
#include <crater/contact/coupled_step.h>
#include <crater/material/material.h>
#include <crater/scene/scene.h>

#include <deal.II/base/parameter_handler.h>

#include <limits>
#include <sstream>

#include "../tests.h"

using namespace crater_tests;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  dealii::ParameterHandler                 prm;
  crater::declare_all_parameters(prm);
  prm.parse_input_from_string("subsection Material\n set Model = elastic\nend\n"
                              "subsection SPH\n set Particle spacing = 1e-7\n"
                              "end\nsubsection Block\n set Size = 8e-7, 8e-7, "
                              "8e-7\n set Initial velocity = 1, 0, 0\nend\n");
  std::ostringstream            log;
  auto                          material = crater::material::create(prm, log);
  auto                          scene = crater::scene::create<3>("block", prm);
  crater::sph::SolverParameters sph;
  sph.parse_parameters(prm);
  crater::sph::ParticleStorage<3> particles;
  std::vector<crater::sph::Plane> planes;
  scene->build(sph, *material, particles, planes);
  crater::sph::Solver<3> solver(sph,
                                *material,
                                particles,
                                crater::sph::SymmetryPlanes<3>(planes));
  solver.initialise();
  crater::contact::ContactParameters contact;
  crater::contact::CoupledStep<3>    step(
    solver, particles, *material, nullptr, contact, 1.0);
  crater::contact::GuardParameters limits;
  std::cout << particles.n_owned << " particles\n";

  const auto has = [](const std::string &text, const std::string &word) {
    return text.find(word) != std::string::npos;
  };
  const double dt = step.time_step(1.0);
  step.advance(dt);
  std::string m = step.check(limits);
  check("a sound state passes every guard", m.empty(), m);

  const unsigned int k = 100;
  const auto         v = particles.v[k];
  particles.v[k][1]    = std::numeric_limits<double>::quiet_NaN();
  m                    = step.check(limits);
  check("a NaN velocity is found, with the particle and the time",
        has(m, "non-finite")
          && has(m, "particle " + std::to_string(particles.id[k]))
          && has(m, "t = "),
        m);
  particles.v[k] = v;

  const auto x      = particles.x[k];
  particles.x[k][2] = 8e-7 + 1.2 * 8e-7; // 1.2 box edges above the block
  m                 = step.check(limits);
  check("a particle beyond 1 box edge outside the block is found",
        has(m, "left the block") && has(m, "Escape distance"),
        m);
  // The reach includes the distance the fastest initial motion (the
  // block's 1 m/s) covers by now: half of it beyond one edge passes, twice
  // it does not (the reach left it out before).
  {
    crater::sph::Vec<3> lo = particles.x_initial[0], hi = lo;
    for (unsigned int i = 0; i < particles.n_owned; ++i)
      {
        lo = lo.cwiseMin(particles.x_initial[i]);
        hi = hi.cwiseMax(particles.x_initial[i]);
      }
    const double edge = (hi - lo).maxCoeff(), travel = 1.0 * step.time();
    particles.x[k][2]        = hi[2] + edge + 0.5 * travel;
    const std::string within = step.check(limits);
    particles.x[k][2]        = hi[2] + edge + 2 * travel;
    const std::string beyond = step.check(limits);
    check("the escape reach adds the fastest initial speed x the time",
          within.empty() && has(beyond, "left the block"),
          within);
  }
  limits.escape = 2;
  m             = step.check(limits);
  check("... and passes with Guards/Escape distance = 2", m.empty(), m);
  particles.x[k] = x;

  limits.step_fraction = 0.999999;
  particles.v[k][0] += 1e3; // a fast particle shortens the step a little
  solver.kick(0.0);         // refreshes the signal speed, advances no time
  m = step.check(limits);
  check("a step below Guards/Minimum time step fraction is reported",
        has(m, "time step collapsed") && has(m, "Minimum time step fraction"),
        m);
  return finish();
}
