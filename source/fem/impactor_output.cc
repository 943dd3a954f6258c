#include <crater/base/output_files.h>
#include <crater/fem/impactor_body.h>

#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <cmath>
#include <stdexcept>

namespace crater
{
  namespace fem
  {
    namespace
    {
      /** von Mises stress and pressure of the Cauchy stress (Pa). */
      template <int dim>
      class StressPostprocessor : public dealii::DataPostprocessor<dim>
      {
      public:
        StressPostprocessor(const double lambda, const double mu)
          : lambda(lambda)
          , mu(mu)
        {}
        void
        evaluate_vector_field(
          const dealii::DataPostprocessorInputs::Vector<dim> &in,
          std::vector<dealii::Vector<double>> &out) const override
        {
          using Mat = sph::Mat<dim>;
          for (unsigned int q = 0; q < in.solution_gradients.size(); ++q)
            {
              Mat F = Mat::Identity();
              for (int i = 0; i < dim; ++i)
                for (int j = 0; j < dim; ++j)
                  F(i, j) += in.solution_gradients[q][i][j];
              const Mat    E  = 0.5 * (F.transpose() * F - Mat::Identity());
              const double tr = E.trace();
              const double J  = F.determinant();
              const Mat sig   = F * (lambda * tr * Mat::Identity() + 2 * mu * E)
                              * F.transpose() / J;
              Eigen::Matrix3d s3         = Eigen::Matrix3d::Zero();
              s3.topLeftCorner(dim, dim) = sig;
              if (dim == 2)
                s3(2, 2) = lambda * tr / J;
              const double          p   = -s3.trace() / 3;
              const Eigen::Matrix3d dev = s3 + p * Eigen::Matrix3d::Identity();
              out[q](0) = std::sqrt(1.5 * (dev.array() * dev.array()).sum());
              out[q](1) = p;
            }
        }
        std::vector<std::string>
        get_names() const override
        {
          return {"von_mises_stress_Pa", "pressure_Pa"};
        }
        dealii::UpdateFlags
        get_needed_update_flags() const override
        {
          return dealii::update_gradients;
        }

      private:
        double lambda, mu;
      };
    } // namespace



    template <int dim>
    void
    Impactor<dim>::write_vtu(const std::string &file) const
    {
      using namespace dealii;
      const ImpactorBody<dim> &I = *body;
      using VectorType           = typename ImpactorBody<dim>::VectorType;
      VectorType disp(I.u), vel(I.v);
      motion->nodal_motion(disp, vel);
      Vector<double> du(disp.size()), dv(disp.size()), dt(disp.size());
      for (unsigned int i = 0; i < disp.size(); ++i)
        {
          du(i) = disp(i);
          dv(i) = vel(i);
          dt(i) = I.traction(i);
        }
      const std::vector<
        DataComponentInterpretation::DataComponentInterpretation>
        vec(dim, DataComponentInterpretation::component_is_part_of_vector);
      const auto [lambda, mu] = motion->output_lame_constants();
      StressPostprocessor<dim> stress(lambda, mu);
      DataOut<dim>             out;
      out.attach_dof_handler(I.dof);
      out.add_data_vector(du,
                          std::vector<std::string>(dim, "displacement_m"),
                          DataOut<dim>::type_dof_data,
                          vec);
      out.add_data_vector(dv,
                          std::vector<std::string>(dim, "velocity_m_per_s"),
                          DataOut<dim>::type_dof_data,
                          vec);
      out.add_data_vector(dt,
                          std::vector<std::string>(dim, "contact_traction_Pa"),
                          DataOut<dim>::type_dof_data,
                          vec);
      out.add_data_vector(du, stress);
      out.build_patches(*I.mapping,
                        I.prm.degree,
                        DataOut<dim>::curved_inner_cells);
      DataOutBase::VtkFlags flags;
      flags.print_date_and_time = false;
      flags.compression_level   = DataOutBase::VtkFlags::best_speed;
      out.set_flags(flags);
      write_file(file, [&](std::ostream &os) { out.write_vtu(os); });
    }

    template void
    Impactor<2>::write_vtu(const std::string &) const;
    template void
    Impactor<3>::write_vtu(const std::string &) const;
  } // namespace fem
} // namespace crater
