#ifndef crater_base_parameter_reference_h
#define crater_base_parameter_reference_h

#include <iosfwd>

namespace dealii
{
  class ParameterHandler;
}

namespace crater
{
  /**
   * Print every declared entry with its default, the allowed values and the
   * documentation, grouped by subsection: the text of
   * `crater --print-parameters` and of doc/parameters.md.
   */
  void
  print_parameter_reference(const dealii::ParameterHandler &prm,
                            std::ostream                   &out);
} // namespace crater

#endif
