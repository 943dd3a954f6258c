#include <crater/base/parameters.h>

#include <cstdlib>
#include <sstream>

namespace crater
{
  namespace
  {
    /** The shortest text that reads back to the same double. */
    std::string
    exact_text(const double v)
    {
      std::string best;
      for (int digits = 1; digits <= 17; ++digits)
        {
          std::ostringstream o;
          o.precision(digits);
          o << v;
          const std::string text = o.str();
          if (std::strtod(text.c_str(), nullptr) == v
              && (best.empty() || text.size() < best.size()))
            best = text;
        }
      return best;
    }
  } // namespace



  void
  EntryDeclarer::operator()(const std::string                   &name,
                            double                              &value,
                            const dealii::Patterns::PatternBase &pattern,
                            const std::string                   &doc) const
  {
    prm.declare_entry(name, exact_text(value), pattern, doc);
  }



  void
  EntryDeclarer::operator()(const std::string                   &name,
                            unsigned int                        &value,
                            const dealii::Patterns::PatternBase &pattern,
                            const std::string                   &doc) const
  {
    prm.declare_entry(name, std::to_string(value), pattern, doc);
  }



  void
  EntryDeclarer::operator()(const std::string                   &name,
                            bool                                &value,
                            const dealii::Patterns::PatternBase &pattern,
                            const std::string                   &doc) const
  {
    prm.declare_entry(name, value ? "true" : "false", pattern, doc);
  }



  void
  EntryDeclarer::operator()(const std::string                   &name,
                            std::string                         &value,
                            const dealii::Patterns::PatternBase &pattern,
                            const std::string                   &doc) const
  {
    prm.declare_entry(name, value, pattern, doc);
  }
} // namespace crater
