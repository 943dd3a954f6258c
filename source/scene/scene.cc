#include <crater/base/input.h>
#include <crater/scene/block.h>
#include <crater/scene/breathing_cylinder.h>
#include <crater/scene/impact.h>
#include <crater/scene/oscillating_plate.h>
#include <crater/scene/plate_impact.h>
#include <crater/scene/rings.h>
#include <crater/scene/scene.h>
#include <crater/scene/stream.h>
#include <crater/scene/tension_bar.h>
#include <crater/scene/wave_speed.h>

#include <deal.II/base/parameter_handler.h>

#include <set>

namespace crater
{
  namespace scene
  {
    namespace
    {
      /** One scene: its Run/Scene name, its entries and its factory. */
      template <int dim>
      struct Registration
      {
        const char *name;
        void (*declare)(dealii::ParameterHandler &);
        std::unique_ptr<Scene<dim>> (*create)(dealii::ParameterHandler &);
      };

      template <template <int> class S, int dim>
      Registration<dim>
      entry(const char *name)
      {
        return {
          name,
          &S<dim>::declare_parameters,
          [](dealii::ParameterHandler &prm) -> std::unique_ptr<Scene<dim>> {
            return std::make_unique<S<dim>>(prm);
          }};
      }

      /** The one list of scenes: add a scene here and nowhere else. */
      template <int dim>
      const std::vector<Registration<dim>> &
      registry()
      {
        static const std::vector<Registration<dim>> scenes
          = {entry<Block, dim>("block"),
             entry<WaveSpeed, dim>("wave speed"),
             entry<OscillatingPlate, dim>("oscillating plate"),
             entry<Rings, dim>("rings"),
             entry<PlateImpact, dim>("plate impact"),
             entry<TensionBar, dim>("tension bar"),
             entry<BreathingCylinder, dim>("breathing cylinder"),
             entry<Impact, dim>("impact"),
             entry<Stream, dim>("stream")};
        return scenes;
      }
    } // namespace



    std::string
    scene_names()
    {
      std::string names;
      for (const auto &r : registry<3>())
        names += (names.empty() ? "" : "|") + std::string(r.name);
      return names;
    }



    void
    declare_parameters(dealii::ParameterHandler &prm)
    {
      // The entries do not depend on dim.
      for (const auto &r : registry<3>())
        r.declare(prm);
    }



    std::vector<std::string>
    unread_subsections(const std::string &name)
    {
      std::set<std::string> own, others;
      for (const auto &r : registry<3>())
        {
          dealii::ParameterHandler declared;
          r.declare(declared);
          for (const auto &section : subsection_names(declared))
            (name == r.name ? own : others).insert(section);
        }
      std::vector<std::string> unread;
      for (const auto &section : others)
        if (own.count(section) == 0)
          unread.push_back(section);
      return unread;
    }



    template <int dim>
    std::unique_ptr<Scene<dim>>
    create(const std::string &name, dealii::ParameterHandler &prm)
    {
      for (const auto &r : registry<dim>())
        if (name == r.name)
          return r.create(prm);
      throw InputError("unknown Run/Scene '" + name
                       + "'; allowed: " + scene_names() + ".");
    }

    template std::unique_ptr<Scene<2>>
    create<2>(const std::string &, dealii::ParameterHandler &);
    template std::unique_ptr<Scene<3>>
    create<3>(const std::string &, dealii::ParameterHandler &);
  } // namespace scene
} // namespace crater
