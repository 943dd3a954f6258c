#include <crater/base/input.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

namespace crater
{
  void
  require(const bool         condition,
          const std::string &entry,
          const std::string &value,
          const std::string &allowed)
  {
    if (!condition)
      throw InputError("entry '" + entry + "' has the value '" + value
                       + "', but " + allowed + ".");
  }



  void
  require_positive(const double value, const std::string &entry)
  {
    require(value > 0, entry, format_number(value), "it must be positive");
  }



  std::string
  usage_text()
  {
    return "Usage:\n"
           "  crater FILE.prm [--output DIR] [--set \"Subsection/Entry=value\"]...\n"
           "  crater FILE.prm --verbose [...]  print every summary figure and "
           "the timer table\n"
           "                                 at the end, not the headline\n"
           "  crater FILE.prm --check [--set ...]\n"
           "                                 check the input and set the scene "
           "up; print the\n"
           "                                 plan (particles, step, steps); "
           "write nothing\n"
           "  crater FILE.prm --restart DIR [--set ...]\n"
           "                                 resume the run whose checkpoint "
           "is DIR/checkpoint.h5\n"
           "                                 (same problem; writes on into "
           "DIR); DIR/parameters.prm\n"
           "                                 holds every entry of that run\n"
           "  crater --material-point FILE.prm [--output DIR] [--check] "
           "[--set ...]\n"
           "                                 one material point along a strain "
           "path\n"
           "  crater --import-keyword FILE.k [--units U] [--mid N]\n"
           "                                 print the Material subsection of "
           "an LS-DYNA\n"
           "                                 *MAT_JOHNSON_HOLMQUIST_CERAMICS "
           "card (U: SI, g-cm-us,\n"
           "                                 kg-mm-ms, tonne-mm-s, g-mm-ms; "
           "default: its *CONTROL_UNITS)\n"
           "  crater --print-parameters      every entry with default, range and "
           "documentation\n"
           "  crater --print-parameters prm  every entry at its default as a "
           "parameter file\n"
           "                                 that crater reads back\n"
           "  crater --help                  this text\n"
           "\n"
           "  --output DIR   write results into DIR (overrides Run/Output "
           "directory)\n"
           "  --set S/E=V    override entry E of subsection S (nested "
           "subsections\n"
           "                 joined by '/'); may be given many times\n"
           "\n"
           "Results: DIR/summary.json, DIR/time_series.csv, DIR/particles.pvd "
           "(ParaView);\n"
           "material point: DIR/point.csv and DIR/summary.json.\n";
  }



  CommandLine
  parse_command_line(const std::vector<std::string> &arguments)
  {
    CommandLine cl;
    for (std::size_t i = 0; i < arguments.size(); ++i)
      {
        const std::string &a    = arguments[i];
        auto               next = [&](const std::string &option) {
          if (i + 1 >= arguments.size())
            throw InputError("the option " + option
                             + " needs a value; see crater --help.");
          return arguments[++i];
        };
        if (a == "--help" || a == "-h")
          cl.action = CommandLine::Action::help;
        else if (a == "--check")
          cl.check_only = true;
        else if (a == "--verbose")
          cl.verbose = true;
        else if (a == "--print-parameters")
          {
            cl.action = CommandLine::Action::print_parameters;
            // "prm": a parameter file of every default, read back as is.
            if (i + 1 < arguments.size() && arguments[i + 1] == "prm")
              {
                cl.template_file = true;
                ++i;
              }
          }
        else if (a == "--material-point")
          {
            cl.action           = CommandLine::Action::material_point;
            const std::string f = next(a);
            if (!cl.parameter_file.empty())
              throw InputError("more than one parameter file given ('"
                               + cl.parameter_file + "' and '" + f + "').");
            cl.parameter_file = f;
          }
        else if (a == "--import-keyword")
          {
            cl.action           = CommandLine::Action::import_keyword;
            const std::string f = next(a);
            if (!cl.parameter_file.empty())
              throw InputError("more than one file given ('" + cl.parameter_file
                               + "' and '" + f + "').");
            cl.parameter_file = f;
          }
        else if (a == "--units")
          {
            cl.units = next(a);
            if (cl.units.empty())
              throw InputError("--units needs a unit system (SI, g-cm-us, "
                               "kg-mm-ms, tonne-mm-s, g-mm-ms), not an empty "
                               "string.");
          }
        else if (a == "--mid")
          {
            const std::string m    = next(a);
            std::size_t       used = 0;
            try
              {
                cl.mid = std::stoi(m, &used);
              }
            catch (...)
              {
                used = 0;
              }
            if (used != m.size() || m.empty() || cl.mid <= 0)
              throw InputError("--mid needs a material number (a positive "
                               "integer), not '"
                               + m + "'.");
          }
        else if (a == "--output")
          {
            cl.output_directory = next(a);
            if (cl.output_directory.empty())
              throw InputError("--output needs a directory name, not an "
                               "empty string.");
          }
        else if (a == "--restart")
          {
            cl.restart_directory = next(a);
            if (cl.restart_directory.empty())
              throw InputError("--restart needs the directory of a run with a "
                               "checkpoint, not an empty string.");
          }
        else if (a == "--set")
          {
            const std::string s  = next(a);
            const auto        eq = s.find('=');
            if (eq == std::string::npos || eq == 0
                || s.substr(0, eq).find_first_not_of(" /") == std::string::npos)
              throw InputError("bad --set syntax '" + s
                               + "': expected \"Subsection/Entry=value\", e.g. "
                                 "--set \"SPH/Particle spacing=0.001\".");
            cl.overrides.emplace_back(s.substr(0, eq), s.substr(eq + 1));
          }
        else if (!a.empty() && a[0] == '-')
          throw InputError("unknown option '" + a + "'; see crater --help.");
        else if (cl.parameter_file.empty())
          cl.parameter_file = a;
        else
          throw InputError("more than one parameter file given ('"
                           + cl.parameter_file + "' and '" + a + "').");
      }
    if (!cl.restart_directory.empty()
        && (cl.action != CommandLine::Action::run || cl.check_only
            || !cl.output_directory.empty()))
      throw InputError("--restart DIR resumes a run and writes on into DIR: it "
                       "does not go with --check, --output or "
                       "--material-point.");
    // Run/Output directory through --set would be recorded yet ignored: a
    // resumed run writes on into DIR.
    const auto path_of = [](const std::string &entry) {
      std::string joined;
      for (const auto &part : split_list(entry, '/'))
        joined += (joined.empty() ? "" : "/") + part;
      return joined;
    };
    for (const auto &[entry, value] : cl.overrides)
      if (!cl.restart_directory.empty()
          && path_of(entry) == "Run/Output directory")
        throw InputError("--restart " + cl.restart_directory
                         + " writes on into that directory, so --set "
                           "\"Run/Output directory="
                         + value
                         + "\" would be ignored: remove it (to continue "
                           "elsewhere, copy the directory first).");
    if ((!cl.units.empty() || cl.mid != 0)
        && cl.action != CommandLine::Action::import_keyword)
      throw InputError("--units and --mid go with --import-keyword FILE.k.");
    if (cl.action == CommandLine::Action::import_keyword
        && (cl.check_only || !cl.output_directory.empty()
            || !cl.overrides.empty() || !cl.restart_directory.empty()))
      throw InputError("--import-keyword FILE.k prints a Material subsection: "
                       "it takes only --units and --mid.");
    if (cl.action == CommandLine::Action::run && cl.parameter_file.empty())
      throw InputError("no parameter file given.\n\n" + usage_text());
    return cl;
  }



  namespace
  {
    std::string
    trim(const std::string &s)
    {
      const auto b = s.find_first_not_of(" \t");
      if (b == std::string::npos)
        return "";
      const auto e = s.find_last_not_of(" \t");
      return s.substr(b, e - b + 1);
    }

    /** The informative part of a deal.II exception, without source lines. */
    std::string
    deal_message(const dealii::ExceptionBase &e)
    {
      std::ostringstream out;
      e.print_info(out);
      std::string text = out.str();
      // deal.II indents and wraps its messages; fold them onto one line.
      std::string folded;
      bool        space = false;
      for (char c : text)
        {
          if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t')
            c = '?'; // never echo control bytes to the terminal
          if (c == '\n' || c == '\t' || c == ' ')
            space = true;
          else
            {
              if (space && !folded.empty())
                folded += ' ';
              folded += c;
              space = false;
            }
        }
      return folded;
    }
  } // namespace



  namespace
  {
    /** The byte offset of the first invalid UTF-8 sequence, or npos. */
    std::size_t
    invalid_utf8(const std::string &text)
    {
      for (std::size_t i = 0; i < text.size();)
        {
          const unsigned char c = text[i];
          const int           n = c < 0x80       ? 0 :
                                  (c >> 5) == 6  ? 1 :
                                  (c >> 4) == 14 ? 2 :
                                  (c >> 3) == 30 ? 3 :
                                                   -1;
          if (n < 0 || i + n >= text.size() + (n == 0 ? 1 : 0))
            return i;
          for (int k = 1; k <= n; ++k)
            if ((static_cast<unsigned char>(text[i + k]) >> 6) != 2)
              return i;
          i += n + 1;
        }
      return std::string::npos;
    }

    /**
     * Every number in every entry representable as a normal double: deal.II's
     * patterns accept 5e-324 or 1e-315, which its get_double() then cannot
     * convert.
     */
    void
    require_normal_numbers(const nlohmann::json &node, const std::string &path)
    {
      for (const auto &[key, child] : node.items())
        {
          if (!child.is_object())
            continue;
          const std::string name = path.empty() ? key : path + "/" + key;
          if (!(child.contains("value") && child["value"].is_string()))
            {
              require_normal_numbers(child, name);
              continue;
            }
          const std::string value = child["value"].get<std::string>();
          for (const auto &item : split_list(value))
            {
              errno            = 0;
              char        *end = nullptr;
              const double x   = std::strtod(item.c_str(), &end);
              if (end == item.c_str() || *end != '\0')
                continue; // not a number: the pattern has judged it
              (void)x;
              require(errno != ERANGE,
                      name,
                      value,
                      "the number " + item
                        + " is outside the range of a double (magnitudes "
                          "from 2.2e-308 to 1.8e308, or 0)");
            }
        }
    }

    /** Same value: item by item, numerically where both are numbers. */
    bool
    same_value(const std::string &a, const std::string &b)
    {
      const auto A = split_list(a), B = split_list(b);
      if (A.size() != B.size())
        return false;
      for (std::size_t k = 0; k < A.size(); ++k)
        {
          if (A[k] == B[k])
            continue;
          try
            {
              std::size_t  ua = 0, ub = 0;
              const double x = std::stod(A[k], &ua), y = std::stod(B[k], &ub);
              if (ua != A[k].size() || ub != B[k].size() || x != y)
                return false;
            }
          catch (...)
            {
              return false;
            }
        }
      return true;
    }

    void
    compare_with_defaults(const nlohmann::json &node,
                          const std::string    &path,
                          const std::string    &why)
    {
      for (const auto &[key, child] : node.items())
        {
          if (!child.is_object())
            continue;
          const std::string name = path + "/" + key;
          if (child.contains("value") && child.contains("default_value")
              && child["value"].is_string())
            require(same_value(child["value"].get<std::string>(),
                               child["default_value"].get<std::string>()),
                    name,
                    child["value"].get<std::string>(),
                    why + ", so the value would be ignored; remove it");
          else
            compare_with_defaults(child, name, why);
        }
    }
  } // namespace



  std::vector<std::pair<std::string, std::string>>
  parameter_values(const dealii::ParameterHandler &prm)
  {
    std::ostringstream text;
    prm.print_parameters(text, dealii::ParameterHandler::JSON);
    std::vector<std::pair<std::string, std::string>> values;
    const std::function<void(const nlohmann::json &, const std::string &)> walk
      = [&](const nlohmann::json &node, const std::string &path) {
          for (const auto &[key, child] : node.items())
            if (child.is_object())
              {
                const std::string name = path.empty() ? key : path + "/" + key;
                if (child.contains("value") && child["value"].is_string())
                  values.emplace_back(name, child["value"].get<std::string>());
                else
                  walk(child, name);
              }
        };
    walk(nlohmann::json::parse(text.str()), "");
    return values;
  }



  std::vector<std::string>
  subsection_names(const dealii::ParameterHandler &prm)
  {
    std::ostringstream text;
    prm.print_parameters(text, dealii::ParameterHandler::JSON);
    const nlohmann::json     all = nlohmann::json::parse(text.str());
    std::vector<std::string> names;
    for (const auto &[key, child] : all.items())
      if (child.is_object() && !child.contains("value"))
        names.push_back(key);
    return names;
  }



  void
  require_defaults(const dealii::ParameterHandler &prm,
                   const std::string              &path,
                   const std::string              &why)
  {
    std::ostringstream text;
    prm.print_parameters(text, dealii::ParameterHandler::JSON);
    const nlohmann::json  all  = nlohmann::json::parse(text.str());
    const nlohmann::json *node = &all;
    for (const auto &part : split_list(path, '/'))
      {
        const std::string key = part;
        if (!node->contains(key))
          throw std::logic_error("require_defaults: no subsection '" + path
                                 + "'");
        node = &(*node)[key];
      }
    // One entry, or every entry of a subsection.
    if (node->contains("value") && node->contains("default_value")
        && (*node)["value"].is_string())
      require(same_value((*node)["value"].get<std::string>(),
                         (*node)["default_value"].get<std::string>()),
              path,
              (*node)["value"].get<std::string>(),
              why + ", so the value would be ignored; remove it");
    else
      compare_with_defaults(*node, path, why);
  }



  std::string
  format_number(const double value)
  {
    std::ostringstream o;
    o << value;
    return o.str();
  }



  std::vector<std::string>
  split_list(const std::string &text, const char separator)
  {
    std::vector<std::string> items;
    std::stringstream        ss(text);
    std::string              item;
    while (std::getline(ss, item, separator))
      {
        item = trim(item);
        if (!item.empty())
          items.push_back(item);
      }
    return items;
  }



  std::vector<double>
  parse_components(const std::string &text,
                   const unsigned int dim,
                   const std::string &entry)
  {
    const auto          items = split_list(text);
    std::vector<double> values;
    for (const auto &item : items)
      {
        std::size_t used = 0;
        double      v    = 0;
        try
          {
            v = std::stod(item, &used);
          }
        catch (...)
          {
            used = 0;
          }
        require(used == item.size(),
                entry,
                text,
                "each component must be a number");
        values.push_back(v);
      }
    require(values.size() == dim,
            entry,
            text,
            "it must have exactly " + std::to_string(dim)
              + " comma-separated components for a " + std::to_string(dim)
              + "D run");
    return values;
  }



  void
  read_parameters(
    dealii::ParameterHandler                               &prm,
    const std::string                                      &file,
    const std::vector<std::pair<std::string, std::string>> &overrides)
  {
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec))
      throw InputError("'" + file + "' is a directory, not a parameter file.");
    std::string text;
    {
      std::ifstream in(file, std::ios::binary);
      if (!in)
        throw InputError("cannot open the parameter file '" + file + "'.");
      std::stringstream all;
      all << in.rdbuf();
      text = all.str();
    }
    // A UTF-8 byte-order mark (some editors write one) carries no meaning:
    // drop it. Other control bytes, or bytes that are not UTF-8, mean the
    // file is not text.
    if (text.rfind("\xEF\xBB\xBF", 0) == 0)
      text.erase(0, 3);
    if (const auto bad = invalid_utf8(text); bad != std::string::npos)
      throw InputError(
        "the parameter file '" + file + "' is not UTF-8 text: byte "
        + std::to_string(bad) + " on line "
        + std::to_string(1 + std::count(text.begin(), text.begin() + bad, '\n'))
        + ".");
    unsigned int line = 1;
    for (const unsigned char c : text)
      {
        if (c == '\n')
          ++line;
        else if (c < 0x20 && c != '\t' && c != '\r')
          {
            char hex[8];
            std::snprintf(hex, sizeof(hex), "0x%02x", c);
            throw InputError("the parameter file '" + file
                             + "' is not text: control byte " + hex
                             + " on line " + std::to_string(line) + ".");
          }
      }
    const auto ends_with = [&](const std::string &suffix) {
      return file.size() >= suffix.size()
             && std::equal(suffix.rbegin(),
                           suffix.rend(),
                           file.rbegin(),
                           [](char a, char b) {
                             return std::tolower(static_cast<unsigned char>(a))
                                    == std::tolower(
                                      static_cast<unsigned char>(b));
                           });
    };
    try
      {
        std::istringstream in(text);
        if (ends_with(".json"))
          prm.parse_input_from_json(in, false);
        else if (ends_with(".xml"))
          prm.parse_input_from_xml(in, false);
        else
          prm.parse_input(in, file, "", false);
      }
    catch (const dealii::ExceptionBase &e)
      {
        // Run/Dimension became Run/Geometry: say so to an older file.
        const std::string message = deal_message(e);
        const bool        old_dimension
          = message.find("<Dimension>") != std::string::npos;
        throw InputError("in parameter file '" + file + "': " + message
                         + (old_dimension ?
                              " (Run/Dimension is now Run/Geometry = 3D | "
                              "plane strain | axisymmetric)" :
                              ""));
      }
    catch (const std::exception &e) // JSON and XML syntax (boost)
      {
        throw InputError("in parameter file '" + file + "': " + e.what());
      }

    for (const auto &[path, value] : overrides)
      {
        const std::string name = trim(path);
        if (invalid_utf8(path + value) != std::string::npos)
          throw InputError("--set with bytes that are not UTF-8 text.");
        if (name.empty() || name.back() == '/'
            || name.find("//") != std::string::npos)
          throw InputError("bad --set \"" + path + "=" + value
                           + "\": no entry name after '" + name
                           + "'; expected \"Subsection/Entry=value\".");
        auto parts = split_list(path, '/');
        if (parts.empty())
          throw InputError("bad --set '" + path + "=" + value
                           + "': no entry name.");
        const std::string entry = parts.back();
        parts.pop_back();
        if (!parts.empty() && !prm.subsection_path_exists(parts))
          throw InputError("in --set \"" + path + "=" + value
                           + "\": there is no subsection '"
                           + path.substr(0, path.rfind('/'))
                           + "'; crater --print-parameters lists them all.");
        for (const auto &sub : parts)
          prm.enter_subsection(sub);
        try
          {
            prm.set(entry, trim(value));
          }
        catch (const dealii::ExceptionBase &e)
          {
            for (std::size_t i = 0; i < parts.size(); ++i)
              prm.leave_subsection();
            throw InputError("in --set \"" + path + "=" + value
                             + "\": " + deal_message(e));
          }
        for (std::size_t i = 0; i < parts.size(); ++i)
          prm.leave_subsection();
      }

    std::ostringstream all;
    prm.print_parameters(all, dealii::ParameterHandler::JSON);
    require_normal_numbers(nlohmann::json::parse(all.str()), "");
  }
} // namespace crater
