// An IES (IESNA LM-63) photometric profile, as Blender's IES Texture node
// applies it to a point or spot lamp in Cycles (util/ies.cpp,
// kernel/util/ies.h): the lamp's intensity toward a direction is its power's
// P / (4 pi) times the profile's value there,
//
//   value = candela * multiplier * ballast * ballast-lamp factor * 4 pi / 177.83,
//
// (Cycles turns candela into W/sr with the luminous efficacy of D65, 177.83
// lm/W), looked up at the direction l in the lamp's local frame by
//
//   vertical angle   = acos(-l.z)          (0: the lamp's local -Z)
//   horizontal angle = atan2(l.x, l.y) + pi
//
// with Catmull-Rom interpolation along both (negative results clipped to 0)
// and 0 outside the angles the file covers. At the ends of a range the
// segment's outer sample is the one past the end wrapped round (the 360
// degree column's neighbour is the 0 degree one's, the pole's the first
// row's) or, where the range is not wrapped, 0 or the segment's own end
// sample. That is what Cycles' versions do differently (IesInterpolation):
//   3.x: wraps the horizontal angles and the lower end of the vertical
//        ones, never the upper (there: the own sample);
//   4.x: wraps an end only where the angle in float lies beyond its 1e-7
//        margin of 0, pi or 2 pi (the margin is below half a float step at
//        pi and 2 pi, so a profile's 180 and 360 degrees never do); 0 past
//        an unwrapped end;
//   5.x: 4.x's ends, the own sample past an unwrapped one (horizontally the
//        segment's first column at both ends).
// Measured against Cycles on the asymmetric downlight of the light-type
// comparison (docs/RESULTS.md): each is exact for its own Blender only.
// type C photometry (what room
// luminaires are measured in) with its symmetries unfolded as Cycles does
// them, and type B as Cycles reads it: its two angles swapped and each range
// unfolded about 90 degrees. Type A is refused, as Cycles reads none; tilt
// data is skipped. The value's derivative in l is exact for that interpolation.
#pragma once

#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "settings.h"

namespace lightopt {

class IesProfile {
public:
    // Parses the file's text; throws Error naming what is wrong.
    explicit IesProfile(const std::string &lm63_text);

    // The value toward the unit local direction l, looked up as
    // interpolation's Cycles does; d_l (may be null) gets its gradient in l.
    double value(const glm::dvec3 &l, IesInterpolation interpolation, glm::dvec3 *d_l) const;

    size_t horizontalCount() const { return h_.size(); }
    // The file's text as given (written back into glTF extras).
    const std::string &text() const { return text_; }
    size_t verticalCount() const { return v_.size(); }

private:
    // Which ends of the angle ranges a lookup wraps round, and what it reads
    // past an end that does not wrap: the segment's own sample, or 0.
    struct Ends {
        bool v_low, v_high, h;
        bool own_past_end;
    };

    double at(int h, int v) const { return intensity_[size_t(h) * v_.size() + size_t(v)]; }
    static Ends floatWraps(const std::vector<double> &v_degrees, const std::vector<double> &h_degrees);
    Ends ends(IesInterpolation interpolation) const;
    double sample(int h, int v) const { return h < 0 || v < 0 ? 0.0 : at(h, v); }
    // Interpolates along v at the h-th horizontal angle: value and d/d(v_frac).
    void vertical(int h, int v, double v_frac, const Ends &ends, double &value, double &d_frac) const;

    std::vector<double> h_, v_;     // radians, increasing
    std::vector<double> intensity_;  // [h][v]
    Ends float_wraps_{};             // Cycles 4.x's and 5.x's, from the angles in float
    std::string text_;
};

}  // namespace lightopt
