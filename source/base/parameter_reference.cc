#include <crater/base/parameter_reference.h>

#include <deal.II/base/parameter_handler.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>
#include <sstream>
#include <string>

namespace crater
{
  namespace
  {
    /** ParameterHandler stores names with non-alphanumerics as _XX (hex). */
    std::string
    demangle(const std::string &s)
    {
      std::string out;
      for (std::size_t i = 0; i < s.size(); ++i)
        if (s[i] == '_' && i + 2 < s.size() + 0
            && std::isxdigit(static_cast<unsigned char>(s[i + 1]))
            && std::isxdigit(static_cast<unsigned char>(s[i + 2])))
          {
            out
              += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
            i += 2;
          }
        else
          out += s[i];
      return out;
    }

    void
    print_tree(const boost::property_tree::ptree &tree,
               const std::string                 &path,
               std::ostream                      &out)
    {
      // Entries first, then subsections.
      bool header = false;
      for (const auto &[key, node] : tree)
        if (node.get_child_optional("default_value"))
          {
            if (!header && !path.empty())
              {
                out << "\nsubsection " << path << "\n";
                header = true;
              }
            out << "  " << demangle(key) << " = "
                << node.get<std::string>("default_value") << "\n"
                << "      " << node.get<std::string>("documentation") << "\n"
                << "      allowed: "
                << node.get<std::string>("pattern_description") << "\n";
          }
      for (const auto &[key, node] : tree)
        if (!node.get_child_optional("default_value"))
          print_tree(node,
                     path.empty() ? demangle(key) : path + "/" + demangle(key),
                     out);
    }
  } // namespace

  void
  print_parameter_reference(const dealii::ParameterHandler &prm,
                            std::ostream                   &out)
  {
    std::stringstream json;
    prm.print_parameters(json, dealii::ParameterHandler::JSON);
    boost::property_tree::ptree tree;
    boost::property_tree::read_json(json, tree);
    out << "# crater parameters: name = default, documentation (SI units), "
           "allowed values.\n"
           "# Set them in a .prm file (set Name = value inside "
           "subsection ... end)\n"
           "# or on the command line: --set \"Subsection/Name=value\".\n";
    print_tree(tree, "", out);
  }
} // namespace crater
