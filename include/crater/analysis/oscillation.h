#ifndef crater_analysis_oscillation_h
#define crater_analysis_oscillation_h

#include <cmath>
#include <vector>

namespace crater
{
  namespace analysis
  {
    /**
     * The period of a signal sampled once a step, from its zero crossings
     * (linearly interpolated): successive crossings are half a period apart.
     * The vibration scenes (oscillating plate, breathing cylinder) measure
     * their frequency with it.
     */
    class ZeroCrossings
    {
    public:
      /** The signal's value @p y at time @p t (times increasing). */
      void
      add(const double t, const double y)
      {
        if (have_last && ((last_y < 0 && y >= 0) || (last_y > 0 && y <= 0)))
          times.push_back(last_t + (t - last_t) * (-last_y) / (y - last_y));
        have_last = true;
        last_t    = t;
        last_y    = y;
      }

      unsigned int
      count() const
      {
        return times.size();
      }

      /** Twice the mean spacing of the crossings (NaN below two). */
      double
      period() const
      {
        if (times.size() < 2)
          return std::nan("");
        return 2.0 * (times.back() - times.front()) / (times.size() - 1);
      }

    private:
      std::vector<double> times;
      double              last_t = 0, last_y = 0;
      bool                have_last = false;
    };
  } // namespace analysis
} // namespace crater

#endif
