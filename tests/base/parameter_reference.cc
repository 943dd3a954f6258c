// doc/parameters.md holds, in its one code block, exactly what
// `crater --print-parameters` prints: the reference users read cannot fall
// behind the entries the program declares. On a mismatch the first
// differing line is shown; regenerate the block with the command.

#include <crater/app/driver.h>

#include <fstream>
#include <sstream>

#include "../tests.h"

using namespace crater_tests;

int
main()
{
  std::ostringstream printed, errors;
  const int          code
    = crater::run_application({"--print-parameters"}, printed, errors);
  check("crater --print-parameters exits with 0", code == 0, errors.str());

  std::ifstream     in(std::string(CRATER_SOURCE_DIR) + "/doc/parameters.md");
  std::stringstream doc;
  doc << in.rdbuf();
  const std::string text  = doc.str();
  const std::string fence = "```\n";
  const auto        begin = text.find(fence);
  const auto        end   = text.find(fence, begin + fence.size());
  check("doc/parameters.md has a code block",
        begin != std::string::npos && end != std::string::npos);
  const std::string block
    = begin != std::string::npos && end != std::string::npos ?
        text.substr(begin + fence.size(), end - begin - fence.size()) :
        std::string();

  std::istringstream a(block), b(printed.str());
  std::string        la, lb, first;
  unsigned int       line = 0;
  while (first.empty())
    {
      const bool more_a = static_cast<bool>(std::getline(a, la));
      const bool more_b = static_cast<bool>(std::getline(b, lb));
      if (!more_a && !more_b)
        break;
      ++line;
      if (la != lb)
        first = "line " + std::to_string(line) + ": doc '" + la
                + "' vs program '" + lb + "'";
      la.clear();
      lb.clear();
    }
  check("doc/parameters.md equals crater --print-parameters",
        block == printed.str(),
        first + " (regenerate: build/crater --print-parameters)");
  return finish();
}
