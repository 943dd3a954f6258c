#include <crater/base/summary.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace crater
{
  void
  Summary::set(const std::string &key, const double value)
  {
    values[key] = value;
  }
  void
  Summary::set(const std::string &key, const long long value)
  {
    values[key] = value;
  }
  void
  Summary::set(const std::string &key, const bool value)
  {
    values[key] = value;
  }
  void
  Summary::set(const std::string &key, const std::string &value)
  {
    values[key] = value;
  }

  bool
  Summary::has(const std::string &key) const
  {
    return values.count(key) > 0;
  }

  double
  Summary::number(const std::string &key) const
  {
    const auto it = values.find(key);
    if (it == values.end())
      throw std::logic_error("summary has no key '" + key + "'");
    if (const auto *d = std::get_if<double>(&it->second))
      return *d;
    if (const auto *i = std::get_if<long long>(&it->second))
      return static_cast<double>(*i);
    throw std::logic_error("summary key '" + key + "' is not a number");
  }

  bool
  Summary::flag(const std::string &key) const
  {
    const auto it = values.find(key);
    if (it == values.end())
      throw std::logic_error("summary has no key '" + key + "'");
    return std::get<bool>(it->second);
  }

  namespace
  {
    std::string
    escape(const std::string &s)
    {
      std::string out;
      for (char c : s)
        {
          if (c == '"' || c == '\\')
            out += '\\';
          if (c == '\n')
            {
              out += "\\n";
              continue;
            }
          out += c;
        }
      return out;
    }
  } // namespace

  std::string
  Summary::to_json() const
  {
    std::ostringstream out;
    out << "{\n";
    std::size_t n = 0;
    for (const auto &[key, value] : values)
      {
        out << "  \"" << escape(key) << "\": ";
        if (const auto *d = std::get_if<double>(&value))
          {
            if (std::isfinite(*d))
              out << std::setprecision(10) << *d;
            else
              out << "null";
          }
        else if (const auto *i = std::get_if<long long>(&value))
          out << *i;
        else if (const auto *b = std::get_if<bool>(&value))
          out << (*b ? "true" : "false");
        else
          out << '"' << escape(std::get<std::string>(value)) << '"';
        out << (++n < values.size() ? ",\n" : "\n");
      }
    out << "}\n";
    return out.str();
  }

  void
  Summary::write(const std::string &file) const
  {
    std::ofstream out(file);
    if (!out)
      throw std::runtime_error("cannot write " + file);
    out << to_json();
  }
} // namespace crater
