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
// and 0 outside the angles the file covers; type C photometry (what room
// luminaires are measured in) with its symmetries unfolded as Cycles does
// them, and type B as Cycles reads it: its two angles swapped and each range
// unfolded about 90 degrees. Type A is refused, as Cycles reads none; tilt
// data is skipped. The value's derivative in l is exact for that interpolation.
#pragma once

#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace lightopt {

class IesProfile {
public:
    // Parses the file's text; throws Error naming what is wrong.
    explicit IesProfile(const std::string &lm63_text);

    // The value toward the unit local direction l; d_l (may be null) gets
    // its gradient in l.
    double value(const glm::dvec3 &l, glm::dvec3 *d_l) const;

    size_t horizontalCount() const { return h_.size(); }
    // The file's text as given (written back into glTF extras).
    const std::string &text() const { return text_; }
    size_t verticalCount() const { return v_.size(); }

private:
    double at(int h, int v) const { return intensity_[size_t(h) * v_.size() + size_t(v)]; }
    // Interpolates along v at the h-th horizontal angle: value and d/d(v_frac).
    void vertical(int h, int v, double v_frac, double &value, double &d_frac) const;

    std::vector<double> h_, v_;     // radians, increasing
    std::vector<double> intensity_;  // [h][v]
    std::string text_;
};

}  // namespace lightopt
