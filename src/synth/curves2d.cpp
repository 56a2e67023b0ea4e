#include "ishape/synth/curves2d.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ishape::synth {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr int kFine = 4096;

double dist(const Point2& a, const Point2& b) { return std::sqrt(squared_length(a, b)); }
}  // namespace

double uniform01(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return double(z >> 11) * 0x1.0p-53;
}

Curve circle(double radius) { return ellipse(radius, radius); }

Curve ellipse(double a, double b) {
  Curve c;
  for (int i = 0; i < kFine; ++i) {
    const double t = 2 * kPi * i / kFine;
    c.polyline.push_back({a * std::cos(t), b * std::sin(t)});
  }
  c.corner.assign(c.polyline.size(), false);
  return c;
}

Curve star(int tips, double tip_angle_deg) {
  const double half = tip_angle_deg * kPi / 360.0;
  const double a = kPi / tips;  // angle from a tip to the next inner vertex
  const double r = std::tan(half) / (std::sin(a) + std::tan(half) * std::cos(a));
  Curve c;
  for (int i = 0; i < 2 * tips; ++i) {
    const double t = a * i;
    const double rad = i % 2 == 0 ? 1.0 : r;
    c.polyline.push_back({rad * std::cos(t), rad * std::sin(t)});
  }
  c.corner.assign(c.polyline.size(), true);
  return c;
}

Curve u_shape(double arm, double gap, double height) {
  const double w = 2 * arm + gap;
  Curve c;
  c.polyline = {{0, 0}, {w, 0}, {w, height}, {arm + gap, height},
                {arm + gap, arm}, {arm, arm}, {arm, height}, {0, height}};
  c.corner.assign(c.polyline.size(), true);
  return c;
}

Curve blob(std::uint64_t seed, int harmonics, double amplitude) {
  std::vector<double> amp, phase;
  for (int k = 2; k <= harmonics; ++k) {
    amp.push_back(amplitude * uniform01(seed) / k);
    phase.push_back(2 * kPi * uniform01(seed));
  }
  Curve c;
  for (int i = 0; i < kFine; ++i) {
    const double t = 2 * kPi * i / kFine;
    double r = 1;
    for (std::size_t k = 0; k < amp.size(); ++k) r += amp[k] * std::cos((k + 2) * t + phase[k]);
    c.polyline.push_back({r * std::cos(t), r * std::sin(t)});
  }
  c.corner.assign(c.polyline.size(), false);
  return c;
}

double curve_length(const Curve& c) {
  double len = 0;
  for (std::size_t i = 0; i < c.polyline.size(); ++i)
    len += dist(c.polyline[i], c.polyline[(i + 1) % c.polyline.size()]);
  return len;
}

double curve_extent(const Curve& c) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const Point2& p : c.polyline) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  return std::max(x1 - x0, y1 - y0);
}

std::vector<Point2> sample(const Curve& c, const Spacing& spacing, double offset) {
  const std::size_t m = c.polyline.size();
  // Cumulative arc length at each polyline vertex (index m closes the loop).
  std::vector<double> s(m + 1, 0);
  for (std::size_t i = 0; i < m; ++i) s[i + 1] = s[i] + dist(c.polyline[i], c.polyline[(i + 1) % m]);
  const double total = s[m];
  auto point_at = [&](double arc) {  // arc in [0, total]
    arc = std::fmod(arc, total);
    if (arc < 0) arc += total;
    const std::size_t i = std::min<std::size_t>(
        m - 1, std::upper_bound(s.begin(), s.end(), arc) - s.begin() - 1);
    const double f = (arc - s[i]) / std::max(s[i + 1] - s[i], 1e-300);
    const Point2& a = c.polyline[i];
    const Point2& b = c.polyline[(i + 1) % m];
    return Point2{a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)};
  };
  // Sides between consecutive corners; a corner-free curve is one side starting at `offset`.
  std::vector<double> breaks;
  for (std::size_t i = 0; i < m; ++i)
    if (c.corner[i]) breaks.push_back(s[i]);
  if (breaks.empty()) breaks.push_back(offset * total);
  std::vector<Point2> out;
  for (std::size_t k = 0; k < breaks.size(); ++k) {
    const double a = breaks[k];
    const double b = k + 1 < breaks.size() ? breaks[k + 1] : breaks[0] + total;
    // Integrate ds / spacing on a fine grid, then place samples at equal steps of that measure.
    const int steps = 2000;
    std::vector<double> F(steps + 1, 0);
    for (int j = 0; j < steps; ++j) {
      const double mid = a + (b - a) * (j + 0.5) / steps;
      F[j + 1] = F[j] + (b - a) / steps / spacing(std::fmod(mid, total) / total);
    }
    const int count = std::max(1, int(std::lround(F[steps])));
    for (int q = 0; q < count; ++q) {
      const double target = F[steps] * q / count;
      const int j = std::min<int>(steps - 1, std::upper_bound(F.begin(), F.end(), target) - F.begin() - 1);
      const double f = (target - F[j]) / std::max(F[j + 1] - F[j], 1e-300);
      out.push_back(point_at(a + (b - a) * (j + f) / steps));
    }
  }
  return out;
}

std::vector<Point2> transformed(std::vector<Point2> points, double angle, Point2 shift) {
  const double c = std::cos(angle), s = std::sin(angle);
  for (Point2& p : points) p = {c * p.x - s * p.y + shift.x, s * p.x + c * p.y + shift.y};
  return points;
}

const char* family_name(Family f) {
  switch (f) {
    case Family::dense: return "dense";
    case Family::sparse: return "sparse";
    case Family::non_uniform: return "non-uniform";
    case Family::sharp: return "sharp";
    case Family::close_parallel: return "close-parallel";
    case Family::very_sparse: return "very-sparse";
    case Family::very_non_uniform: return "very-non-uniform";
    case Family::very_sharp: return "very-sharp";
    case Family::very_close: return "very-close";
  }
  return "?";
}

std::vector<GroundTruth> ground_truth_family(Family f, int count, std::uint64_t seed) {
  std::vector<GroundTruth> out;
  for (int i = 0; i < count; ++i) {
    const double angle = 2 * kPi * uniform01(seed);
    const double phase = uniform01(seed);
    Curve curve;
    std::string shape;
    switch (i % 4) {  // a mix of smooth, elongated and cornered shapes in every family
      case 0: curve = blob(seed + i, 6, 0.5), shape = "blob"; break;
      case 1: curve = ellipse(1, 0.2 + 0.6 * uniform01(seed)), shape = "ellipse"; break;
      case 2: curve = star(5 + i % 4, 50 + 30 * uniform01(seed)), shape = "star"; break;
      default: curve = blob(seed * 7 + i, 4, 0.3), shape = "round-blob"; break;
    }
    const double extent = curve_extent(curve);
    Spacing spacing;
    switch (f) {
      case Family::dense: {
        const double h = curve_length(curve) / (150 + 150 * uniform01(seed));
        spacing = [h](double) { return h; };
        break;
      }
      case Family::sparse:
      case Family::very_sparse: {
        const double h = f == Family::sparse ? extent * (0.03 + 0.02 * uniform01(seed))
                                             : extent * (0.05 + 0.03 * uniform01(seed));
        spacing = [h](double) { return h; };
        break;
      }
      case Family::non_uniform:
      case Family::very_non_uniform: {
        const double h = curve_length(curve) / 400;
        const double ph = uniform01(seed);
        const double factor = f == Family::non_uniform ? 4.0 : 8.0;
        spacing = [h, ph, factor](double t) {
          return h * std::pow(factor, 0.5 * (1 + std::sin(2 * kPi * (t + ph))));
        };
        break;
      }
      case Family::sharp:
      case Family::very_sharp: {
        // Stars with narrow tips and U outlines: corners kept, spacing fine enough for the tips.
        if (i % 2 == 0 || f == Family::very_sharp) {
          const double tip = f == Family::sharp ? 25 + 25 * uniform01(seed) : 12 + 13 * uniform01(seed);
          curve = star(4 + i % 5, tip), shape = "sharp-star";
        } else {
          curve = u_shape(0.3, 0.3, 1.5), shape = "u-corners";
        }
        const double h = curve_length(curve) / (200 + 100 * uniform01(seed));
        spacing = [h](double) { return h; };
        break;
      }
      case Family::close_parallel:
      case Family::very_close: {
        // Two parts of the curve 2.5-4 (very: 1.5-2.5) spacings apart: the slot and arms of a thin
        // U, the two sides of a needle-like ellipse.
        const double h = 0.01;
        const double gap = (f == Family::close_parallel ? 2.5 + 1.5 * uniform01(seed)
                                                        : 1.5 + 1.0 * uniform01(seed)) * h;
        if (i % 2 == 0) {
          curve = u_shape(gap, gap, 60 * h), shape = "thin-u";
        } else {
          curve = ellipse(1, gap / 2), shape = "needle";
        }
        spacing = [h](double) { return h; };
        break;
      }
    }
    GroundTruth g;
    g.name = std::string(family_name(f)) + "/" + shape + "#" + std::to_string(i);
    g.points = transformed(sample(curve, spacing, phase), angle, {0.5, -0.25});
    out.push_back(std::move(g));
  }
  return out;
}

}  // namespace ishape::synth
