#ifndef crater_io_keyword_h
#define crater_io_keyword_h

#include <iosfwd>
#include <string>

namespace crater
{
  namespace io
  {
    /**
     * Read the *MAT_JOHNSON_HOLMQUIST_CERAMICS (*MAT_110) card of the
     * LS-DYNA keyword file @p file and write the matching crater Material
     * subsection (Model = JH-2, every constant in SI) to @p out, as
     * parameter-file text with a comment naming the source.
     *
     * @p units names the deck's consistent units ("SI", "kg-m-s",
     * "g-cm-us", "kg-mm-ms", "tonne-mm-s", "g-mm-ms"); empty: the file's
     * *CONTROL_UNITS card, else an InputError that asks for it. @p mid
     * chooses the card when the file holds several (0: the only one).
     * A field crater cannot map (FS > 0: erosion at an effective plastic
     * strain; a value that is not a number; EPS0 <= 0 with C != 0) is an
     * InputError naming the field, the card and the value.
     */
    void
    import_keyword_material(const std::string &file,
                            const std::string &units,
                            int                mid,
                            std::ostream      &out);
  } // namespace io
} // namespace crater

#endif
