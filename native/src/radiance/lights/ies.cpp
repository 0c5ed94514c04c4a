#include "radiance/lights/ies.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <utility>

#include "error.h"

namespace lightopt {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Cycles' candela-to-watt factor of a lamp's strength: 4 pi / 177.83.
constexpr double kCandelaToWatt = 0.0706650768394;
constexpr int kMostAngles = 100000;

bool close(double a, double b) { return std::abs(a - b) < 1e-4; }

// The numbers of an LM-63 file after its TILT line, commas read as spaces.
class Numbers {
public:
    explicit Numbers(const std::string &text) : text_(text) {
        std::replace(text_.begin(), text_.end(), ',', ' ');
        const size_t tilt = text_.find("TILT=");
        if (tilt == std::string::npos) fail(LO_ERROR_INVALID_ARGUMENT, "IES profile: no TILT= line (not an LM-63 file)");
        if (text_.compare(tilt, 12, "TILT=INCLUDE") == 0) {
            at_ = tilt + 12;
            next("the lamp-to-luminaire geometry");
            const long tilts = integer("the number of tilt angles");
            for (long i = 0; i < 2 * tilts; ++i) next("a tilt angle or factor");
        } else {
            const size_t end = text_.find('\n', tilt);
            if (end == std::string::npos) fail(LO_ERROR_INVALID_ARGUMENT, "IES profile: nothing after its TILT line");
            at_ = end + 1;
        }
    }

    double next(const char *what) {
        const char *start = text_.c_str() + at_;
        char *end = nullptr;
        const double value = std::strtod(start, &end);
        if (end == start || !std::isfinite(value))
            fail(LO_ERROR_INVALID_ARGUMENT, "IES profile: ", what, " is missing or not a number");
        at_ += size_t(end - start);
        return value;
    }

    long integer(const char *what) {
        const double value = next(what);
        if (value != std::floor(value) || std::abs(value) > kMostAngles)
            fail(LO_ERROR_INVALID_ARGUMENT, "IES profile: ", what, " = ", value, " is not a whole number up to ",
                 kMostAngles);
        return long(value);
    }

private:
    std::string text_;
    size_t at_ = 0;
};

double catmullRom(double a, double b, double c, double d, double x, double &d_x) {
    const double p = d + 3.0 * (b - c) - a, q = 2.0 * a - 5.0 * b + 4.0 * c - d, r = c - a;
    d_x = 0.5 * ((3.0 * p * x + 2.0 * q) * x + r);
    return 0.5 * ((p * x + q) * x + r) * x + b;
}


constexpr long kTypeC = 1, kTypeB = 2;
using Rows = std::vector<std::vector<double>>;  // [horizontal][vertical]

// Type C's symmetries, as Cycles unfolds them (util/ies.cpp): 90-270 shifted
// to 0-180; one angle: the same all round; a quadrant mirrored to a half, a
// half to the whole; a missing 360 entry added.
void unfoldTypeC(std::vector<double> &h, Rows &rows) {
    if (close(h.front(), 90.0))
        for (double &angle : h) angle -= 90.0;
    if (h.size() == 1) {
        h = {0.0, 360.0};
        rows.push_back(rows.front());
    }
    for (const double mirror : {90.0, 180.0})
        if (close(h.back(), mirror)) {
            const size_t count = h.size();
            for (size_t i = count - 1; i-- > 0;) {
                h.push_back(2.0 * mirror - h[i]);
                rows.push_back(rows[i]);
            }
        }
    if (close(h.front(), 0.0) && !close(h.back(), 360.0)) {
        h.push_back(360.0);
        rows.push_back(rows.front());
    }
}

// angles[0..] = 0..90 mirrored about 90 to 0..180, or -90..90 shifted to 0..180,
// each angle's values following it (Cycles' process_type_b, for either axis).
template <typename Mirror>
void unfoldAboutNinety(std::vector<double> &angles, Mirror mirror) {
    if (close(angles.front(), 0.0)) {
        std::vector<double> unfolded;
        for (size_t i = angles.size(); i-- > 1;) unfolded.push_back(90.0 - angles[i]);
        for (const double angle : angles) unfolded.push_back(90.0 + angle);
        angles.swap(unfolded);
        mirror();
    } else if (close(angles.front(), -90.0)) {
        for (double &angle : angles) angle += 90.0;
    }
}

// Type B as Cycles reads it: its horizontal and vertical angles swapped (the
// lamp's axis becomes the profile's pole), each range unfolded about 90
// degrees, the horizontal one closed at 360 with its first row.
void unfoldTypeB(std::vector<double> &h, std::vector<double> &v, Rows &rows) {
    Rows swapped(v.size(), std::vector<double>(h.size()));
    for (size_t i = 0; i < h.size(); ++i)
        for (size_t j = 0; j < v.size(); ++j) swapped[j][i] = rows[i][j];
    rows.swap(swapped);
    h.swap(v);
    if (v.size() < 2)
        fail(LO_ERROR_INVALID_ARGUMENT, "IES profile: a type B profile needs at least 2 horizontal angles, it has ",
             v.size());
    if (!close(h.back(), 90.0) || !close(v.back(), 90.0))
        fail(LO_ERROR_INVALID_ARGUMENT, "IES profile: a type B profile's angles end at ", h.back(), " and ", v.back(),
             " degrees, not at 90 (as Cycles requires)");
    unfoldAboutNinety(h, [&] {
        Rows unfolded(rows.rbegin(), rows.rend() - 1);
        unfolded.insert(unfolded.end(), rows.begin(), rows.end());
        rows.swap(unfolded);
    });
    h.push_back(360.0);
    rows.push_back(rows.front());
    // Cycles mirrors the vertical values one place off its angles: the value
    // at 90 - v[i] is the one of v[i - 1] (its loop starts a value lower than
    // its angles' loop). lightopt renders what Cycles renders.
    unfoldAboutNinety(v, [&] {
        for (auto &row : rows) {
            std::vector<double> unfolded(row.rbegin() + 1, row.rend());
            unfolded.insert(unfolded.end(), row.begin(), row.end());
            row.swap(unfolded);
        }
    });
}

// The outer samples of the segment [i, i + 1] of count samples: the ones
// beside it; past an end, the wrapped range's sample beyond it (low_twin,
// high_twin; -1 where the range does not wrap there), else the segment's
// own sample (i at the lower end, high_own at the upper) or, where none is
// read, -1 (the value 0).
std::pair<int, int> outerSamples(int i, int count, int low_twin, int high_twin, int high_own, bool own_past_end) {
    const int before = i > 0 ? i - 1 : low_twin >= 0 ? low_twin : own_past_end ? i : -1;
    const int after = i + 2 < count ? i + 2 : high_twin >= 0 ? high_twin : own_past_end ? high_own : -1;
    return {before, after};
}
}  // namespace

IesProfile::IesProfile(const std::string &lm63_text) : text_(lm63_text) {
    Numbers in(lm63_text);
    in.next("the number of lamps");
    in.next("the lumens per lamp");
    double factor = in.next("the candela multiplier");
    const long v_count = in.integer("the number of vertical angles");
    const long h_count = in.integer("the number of horizontal angles");
    const long type = in.integer("the photometric type");
    if (type != kTypeC && type != kTypeB)
        fail(LO_ERROR_INVALID_ARGUMENT, "IES profile: photometric type ", type,
             " is neither C (1) nor B (2); Cycles reads no other (type A: none), nor does lightopt");
    if (v_count < 2 || h_count < 1)
        fail(LO_ERROR_INVALID_ARGUMENT, "IES profile: ", v_count, " vertical and ", h_count,
             " horizontal angles; it needs at least 2 and 1");
    in.integer("the unit of the geometry");
    for (const char *what : {"the width", "the length", "the height"}) in.next(what);
    factor *= in.next("the ballast factor");
    factor *= in.next("the ballast-lamp photometric factor");
    in.next("the input watts");
    factor *= kCandelaToWatt;
    for (long i = 0; i < v_count; ++i) v_.push_back(in.next("a vertical angle"));
    for (long i = 0; i < h_count; ++i) h_.push_back(in.next("a horizontal angle"));
    std::vector<std::vector<double>> rows(static_cast<size_t>(h_count));
    for (auto &row : rows)
        for (long j = 0; j < v_count; ++j) {
            const double candela = in.next("a candela value");
            if (candela < 0.0) fail(LO_ERROR_INVALID_ARGUMENT, "IES profile: a candela value of ", candela, " is negative");
            row.push_back(factor * candela);
        }
    for (size_t i = 1; i < v_.size(); ++i)
        if (!(v_[i] > v_[i - 1])) fail(LO_ERROR_INVALID_ARGUMENT, "IES profile: the vertical angles do not increase");
    for (size_t i = 1; i < h_.size(); ++i)
        if (!(h_[i] > h_[i - 1])) fail(LO_ERROR_INVALID_ARGUMENT, "IES profile: the horizontal angles do not increase");
    if (type == kTypeB) unfoldTypeB(h_, v_, rows);
    else unfoldTypeC(h_, rows);
    float_wraps_ = floatWraps(v_, h_);
    for (double &v : v_) v *= kPi / 180.0;
    for (double &h : h_) h *= kPi / 180.0;
    for (const auto &row : rows) intensity_.insert(intensity_.end(), row.begin(), row.end());
}

// Cycles 4.x and 5.x (kernel/util/ies.h) wrap a range's end where the angle,
// turned to radians in float as util/ies.cpp does, lies within 1e-7 of 0, pi
// or 2 pi; those margins are below half a float step at pi and 2 pi, so 180
// and 360 degrees, which round to M_PI_F and M_2PI_F, do not wrap.
IesProfile::Ends IesProfile::floatWraps(const std::vector<double> &v_degrees, const std::vector<double> &h_degrees) {
    constexpr float kPiF = 3.14159265358979323846f, kTwoPiF = 6.2831853071795864f;
    const auto radians = [](double degrees) { return float(degrees) * (kPiF / 180.f); };
    return {.v_low = radians(v_degrees.front()) < 1e-7f,
            .v_high = radians(v_degrees.back()) > kPiF - 1e-7f,
            .h = radians(h_degrees.front()) < 1e-7f && radians(h_degrees.back()) > kTwoPiF - 1e-7f,
            .own_past_end = false};
}

IesProfile::Ends IesProfile::ends(IesInterpolation interpolation) const {
    switch (interpolation) {
    case IesInterpolation::Cycles5: return {float_wraps_.v_low, float_wraps_.v_high, float_wraps_.h, true};
    case IesInterpolation::Cycles4: return float_wraps_;
    case IesInterpolation::Cycles3: break;
    }
    return {.v_low = true, .v_high = false, .h = true, .own_past_end = true};  // whatever the angles
}

void IesProfile::vertical(int h, int v, double v_frac, const Ends &ends, double &value, double &d_frac) const {
    // Across the pole the sample mirrored about it (Cycles assumes symmetry).
    const int count = int(v_.size());
    const auto [a, d] =
        outerSamples(v, count, ends.v_low ? 1 : -1, ends.v_high ? count - 2 : -1, v + 1, ends.own_past_end);
    value = catmullRom(sample(h, a), at(h, v), at(h, v + 1), sample(h, d), v_frac, d_frac);
}

double IesProfile::value(const glm::dvec3 &l, IesInterpolation interpolation, glm::dvec3 *d_l) const {
    if (d_l) *d_l = glm::dvec3(0.0);
    const double z = std::clamp(-l.z, -1.0, 1.0);
    const double v_angle = std::acos(z);
    const double h_angle = std::atan2(l.x, l.y) + kPi;
    if (v_angle < v_.front() || v_angle >= v_.back() || h_angle < h_.front() || h_angle >= h_.back()) return 0.0;
    const Ends end = ends(interpolation);
    int hi = 0, vi = 0;
    while (h_[size_t(hi + 1)] < h_angle) ++hi;
    while (v_[size_t(vi + 1)] < v_angle) ++vi;
    const double h_span = h_[size_t(hi + 1)] - h_[size_t(hi)], v_span = v_[size_t(vi + 1)] - v_[size_t(vi)];
    const double h_frac = (h_angle - h_[size_t(hi)]) / h_span, v_frac = (v_angle - v_[size_t(vi)]) / v_span;
    // Across the seam the column beyond the twin 0/360 degree one; an
    // unwrapped end reads 0 or the segment's first column at both ends
    // (Cycles 5.x's kernel_ies_interp).
    const int h_count = int(h_.size());
    const auto [h_before, h_after] =
        outerSamples(hi, h_count, end.h ? h_count - 2 : -1, end.h ? 1 : -1, hi, end.own_past_end);
    double column[4] = {0, 0, 0, 0}, d_column[4] = {0, 0, 0, 0};
    const int hs[4] = {h_before, hi, hi + 1, h_after};
    for (int k = 0; k < 4; ++k)
        if (hs[k] >= 0) vertical(hs[k], vi, v_frac, end, column[k], d_column[k]);
    double d_hfrac = 0.0;
    const double value = catmullRom(column[0], column[1], column[2], column[3], h_frac, d_hfrac);
    if (value <= 0.0) return 0.0;
    if (d_l) {
        double d_vfrac = 0.0, unused = 0.0;
        d_vfrac = catmullRom(d_column[0], d_column[1], d_column[2], d_column[3], h_frac, unused);
        // dv/dl.z = 1 / sqrt(1 - z^2) (v = acos(-l.z)); dh/dl = (l.y, -l.x) / (l.x^2 + l.y^2).
        const double sine = std::sqrt(std::max(1.0 - z * z, 1e-300));
        const double rho2 = std::max(l.x * l.x + l.y * l.y, 1e-300);
        const double d_v = d_vfrac / v_span, d_h = d_hfrac / h_span;
        *d_l = glm::dvec3(d_h * l.y / rho2, -d_h * l.x / rho2, d_v / sine);
    }
    return value;
}

}  // namespace lightopt
