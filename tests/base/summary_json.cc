// summary.json is valid JSON whatever the values hold: strings with quotes,
// backslashes, tabs, newlines and other control characters, non-finite
// numbers (written as null), integers, booleans; every value reads back
// exactly (doubles to the bit), keys sorted.

#include <crater/base/summary.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "../tests.h"

using namespace crater_tests;

int
main()
{
  crater::Summary   s;
  const std::string text = "quote \" backslash \\ tab \t newline \n bell \a "
                           "escape \x1b nul-free end";
  const double      x    = 0.1 + 0.2; // not a short decimal
  s.set("b_text", text);
  s.set("a_number_m", x);
  s.set("c_tiny_J", 4.9406564584124654e-324);
  s.set("d_count", static_cast<long long>(-1234567890123LL));
  s.set("e_flag", true);
  s.set("f_nan", std::numeric_limits<double>::quiet_NaN());
  s.set("g_inf", std::numeric_limits<double>::infinity());

  const std::string json   = s.to_json();
  bool              parsed = true;
  nlohmann::json    j;
  try
    {
      j = nlohmann::json::parse(json);
    }
  catch (const std::exception &e)
    {
      parsed = false;
      std::cout << e.what() << "\n" << json;
    }
  check("the text parses as JSON", parsed);
  if (!parsed)
    return finish();
  check("string with control characters reads back unchanged",
        j["b_text"] == text);
  check("double reads back to the bit", j["a_number_m"].get<double>() == x);
  check("subnormal double reads back to the bit",
        j["c_tiny_J"].get<double>() == 4.9406564584124654e-324);
  check("integer reads back",
        j["d_count"].get<long long>() == -1234567890123LL);
  check("boolean reads back", j["e_flag"].get<bool>());
  check("NaN is written as null", j["f_nan"].is_null());
  check("infinity is written as null", j["g_inf"].is_null());
  bool        sorted = true;
  std::string previous;
  for (const auto &[key, value] : j.items())
    {
      sorted &= previous < key;
      previous = key;
    }
  check("keys are sorted", sorted && j.size() == 7);
  check("no raw control character in the file",
        json.find('\t') == std::string::npos
          && json.find('\a') == std::string::npos
          && json.find('\x1b') == std::string::npos);
  return finish();
}
