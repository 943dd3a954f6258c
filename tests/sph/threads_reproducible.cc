// The same run with 1 and with 2 threads gives bit-identical particles: every
// pair loop gathers into its own particle and neighbour lists are sorted, so
// no sum depends on how the particles are split among threads.

#include <crater/app/driver.h>
#include <crater/base/input.h>
#include <crater/material/elastic.h>
#include <crater/scene/block.h>
#include <crater/sph/solver.h>

#include <deal.II/base/parameter_handler.h>

#include <omp.h>

#include "../tests.h"

using namespace crater_tests;

template <int dim>
crater::sph::ParticleStorage<dim>
run(const int threads, const bool corrected)
{
  omp_set_num_threads(threads);
  dealii::ParameterHandler prm;
  crater::declare_all_parameters(prm);
  std::vector<std::pair<std::string, std::string>> set
    = {{"SPH/Kernel gradient correction", corrected ? "true" : "false"},
       {"SPH/XSPH epsilon", "0.5"},
       {"Block/Symmetry planes", "x=0, y=0"}};
  // The file's motion in the plane: a 2D run refuses the components it
  // would drop.
  if (dim == 2)
    set.insert(set.end(),
               {{"Block/Initial velocity", "1, -2"},
                {"Block/Initial angular velocity", "0, 0, 3e6"}});
  crater::read_parameters(prm, prm_file("verification/free_block.prm"), set);
  crater::sph::SolverParameters sp;
  sp.parse_parameters(prm);
  crater::material::Elastic         glass(2530, 74.56e9, 0.2263);
  crater::scene::Block<dim>         block(prm);
  crater::sph::ParticleStorage<dim> P;
  std::vector<crater::sph::Plane>   planes;
  block.build(sp, glass, P, planes);
  crater::sph::Solver<dim> solver(sp,
                                  glass,
                                  P,
                                  crater::sph::SymmetryPlanes<dim>(planes));
  solver.initialise();
  for (int s = 0; s < 150; ++s)
    solver.advance(solver.stable_time_step());
  return P;
}

template <int dim>
void
compare(const bool corrected)
{
  const auto a    = run<dim>(1, corrected);
  const auto b    = run<dim>(2, corrected);
  bool       same = a.n_owned == b.n_owned && a.size() == b.size();
  for (unsigned int i = 0; same && i < a.n_owned; ++i)
    same = (a.x[i] == b.x[i]) && (a.v[i] == b.v[i]) && (a.S[i] == b.S[i])
           && (a.rho[i] == b.rho[i]) && (a.e[i] == b.e[i]);
  check(std::to_string(dim) + "D " + (corrected ? "corrected" : "plain")
          + ": 1 and 2 threads give identical particles",
        same);
}

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  compare<2>(false);
  compare<2>(true);
  compare<3>(false);
  compare<3>(true);
  return finish();
}
