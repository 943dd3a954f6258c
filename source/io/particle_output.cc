#include <crater/base/output_files.h>
#include <crater/io/particle_output.h>

#include <deal.II/base/data_out_base.h>

#include <Eigen/Core>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <tuple>

namespace crater
{
  namespace io
  {
    template <int dim>
    ParticleOutput<dim>::ParticleOutput(const std::string &directory,
                                        const std::string &base)
      : directory(directory)
      , base(base)
    {}



    template <int dim>
    std::string
    ParticleOutput<dim>::pvd_file() const
    {
      return directory + "/" + base + ".pvd";
    }



    template <int dim>
    void
    ParticleOutput<dim>::write(const sph::ParticleStorage<dim> &P,
                               const double                     time)
    {
      namespace DOB = dealii::DataOutBase;
      using DCI
        = dealii::DataComponentInterpretation::DataComponentInterpretation;
      const unsigned int n = P.n_owned;
      char               name[64];
      std::snprintf(name,
                    sizeof(name),
                    "%s_%05u.vtu",
                    base.c_str(),
                    static_cast<unsigned int>(frames.size()));
      const std::string file = directory + "/" + name;

      // The fields: velocity (vector), Cauchy stress (tensor; plane strain
      // adds its zz component), then scalars. deal.II stores every field as
      // Float32 (the id is exact up to 2^24 particles).
      std::vector<std::string> names(dim, "velocity_m_per_s");
      std::vector<std::tuple<unsigned int, unsigned int, std::string, DCI>>
        ranges;
      ranges.emplace_back(
        0,
        dim - 1,
        "velocity_m_per_s",
        dealii::DataComponentInterpretation::component_is_part_of_vector);
      const unsigned int first_stress = names.size();
      for (int k = 0; k < dim * dim; ++k)
        names.emplace_back("stress_Pa");
      ranges.emplace_back(
        first_stress,
        first_stress + dim * dim - 1,
        "stress_Pa",
        dealii::DataComponentInterpretation::component_is_part_of_tensor);
      if (dim == 2)
        names.emplace_back("stress_zz_Pa");
      for (const char *scalar : {"von_mises_stress_Pa",
                                 "pressure_Pa",
                                 "density_kg_per_m3",
                                 "internal_energy_J_per_kg",
                                 "damage",
                                 "tensile_damage",
                                 "plastic_strain",
                                 "bulking_pressure_Pa",
                                 "fixed",
                                 "id",
                                 "body"})
        names.emplace_back(scalar);

      std::vector<DOB::Patch<0, dim>> patches(n);
      for (unsigned int i = 0; i < n; ++i)
        {
          auto &patch = patches[i];
          for (int d = 0; d < dim; ++d)
            patch.vertices[0][d] = P.x[i][d];
          patch.patch_index = i;
          patch.data.reinit(names.size(), 1);
          unsigned int c   = 0;
          const auto   put = [&](const double v) { patch.data(c++, 0) = v; };
          for (int d = 0; d < dim; ++d)
            put(P.v[i][d]);
          // Full 3x3 deviator (plane strain: S_zz = -(S_xx + S_yy)).
          Eigen::Matrix3d S                    = Eigen::Matrix3d::Zero();
          S.template topLeftCorner<dim, dim>() = P.S[i];
          if (dim == 2)
            S(2, 2) = -(S(0, 0) + S(1, 1));
          for (int a = 0; a < dim; ++a)
            for (int b = 0; b < dim; ++b)
              put(S(a, b) - (a == b ? P.p[i] : 0.0));
          if (dim == 2)
            put(S(2, 2) - P.p[i]);
          put(std::sqrt(1.5 * S.squaredNorm())); // sqrt(3 J2)
          put(P.p[i]);
          put(P.rho[i]);
          put(P.e[i]);
          put(P.damage[i]);
          put(P.tensile_damage[i]);
          put(P.plastic_strain[i]);
          put(P.bulking_pressure[i]);
          put(P.fixed[i]);
          put(P.id[i]);
          put(P.body[i]);
        }

      DOB::VtkFlags flags;
      flags.time                = time;
      flags.print_date_and_time = false;
      flags.compression_level   = DOB::VtkFlags::best_speed;
      write_file(file, [&](std::ostream &out) {
        DOB::write_vtu(patches, names, ranges, flags, out);
      });
      frames.emplace_back(time, name);
      write_file(pvd_file(), [&](std::ostream &out) {
        dealii::DataOutBase::write_pvd_record(out, frames);
      });
    }



    template class ParticleOutput<2>;
    template class ParticleOutput<3>;
  } // namespace io
} // namespace crater
