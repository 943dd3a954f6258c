#include <crater/base/output_files.h>
#include <crater/base/summary.h>

#include <fstream>
#include <nlohmann/json.hpp>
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

  std::string
  Summary::to_json() const
  {
    // nlohmann::json keeps object keys sorted; it escapes every control
    // character and writes a non-finite number as null. Numbers are written
    // in the shortest form that reads back to the same double.
    nlohmann::json j = nlohmann::json::object();
    for (const auto &[key, value] : values)
      std::visit([&, &key = key](const auto &v) { j[key] = v; }, value);
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace)
           + "\n";
  }



  void
  Summary::write(const std::string &file) const
  {
    const std::string text = to_json();
    write_file(file, [&](std::ostream &out) { out << text; });
  }
} // namespace crater
