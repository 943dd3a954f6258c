#include <crater/base/input.h>
#include <crater/scene/block.h>
#include <crater/scene/impact.h>
#include <crater/scene/oscillating_plate.h>
#include <crater/scene/plate_impact.h>
#include <crater/scene/rings.h>
#include <crater/scene/scene.h>
#include <crater/scene/wave_speed.h>

#include <deal.II/base/parameter_handler.h>

namespace crater
{
  namespace scene
  {
    std::string
    scene_names()
    {
      return "block|wave speed|oscillating plate|rings|plate impact|impact";
    }



    void
    declare_parameters(dealii::ParameterHandler &prm)
    {
      // The entries do not depend on dim; declare through the 3D classes.
      Block<3>::declare_parameters(prm);
      WaveSpeed<3>::declare_parameters(prm);
      OscillatingPlate<2>::declare_parameters(prm);
      Rings<2>::declare_parameters(prm);
      PlateImpact<3>::declare_parameters(prm);
      Impact<3>::declare_parameters(prm);
    }



    template <int dim>
    std::unique_ptr<Scene<dim>>
    create(const std::string &name, dealii::ParameterHandler &prm)
    {
      if (name == "block")
        return std::make_unique<Block<dim>>(prm);
      if (name == "wave speed")
        return std::make_unique<WaveSpeed<dim>>(prm);
      if (name == "oscillating plate")
        return std::make_unique<OscillatingPlate<dim>>(prm);
      if (name == "rings")
        return std::make_unique<Rings<dim>>(prm);
      if (name == "plate impact")
        return std::make_unique<PlateImpact<dim>>(prm);
      if (name == "impact")
        return std::make_unique<Impact<dim>>(prm);
      throw InputError("unknown Run/Scene '" + name
                       + "'; allowed: " + scene_names() + ".");
    }

    template std::unique_ptr<Scene<2>>
    create<2>(const std::string &, dealii::ParameterHandler &);
    template std::unique_ptr<Scene<3>>
    create<3>(const std::string &, dealii::ParameterHandler &);
  } // namespace scene
} // namespace crater
