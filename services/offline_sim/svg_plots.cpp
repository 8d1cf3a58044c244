#include "svg_plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>

namespace wellclear::sim_app {
namespace {

constexpr const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                    "#17becf", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22"};
const char* Colour(std::size_t i) { return kPalette[i % std::size(kPalette)]; }

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string NumText(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", std::abs(v) < 1e-9 ? 0.0 : v);
  return buf;
}

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// 1, 2 or 5 × 10^k, about span/target.
double NiceStep(double span, int target) {
  const double raw = span / target;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * power >= raw) return m * power;
  }
  return 10.0 * power;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  [[nodiscard]] bool empty() const { return lo > hi; }
};

// Plot area with data → pixel mapping, y upward.
class Canvas {
 public:
  Canvas(double width, double height, Range x, Range y, bool equal_aspect)
      : width_(width), height_(height) {
    if (x.empty()) x = {0.0, 1.0};
    if (y.empty()) y = {0.0, 1.0};
    if (x.hi - x.lo < 1e-9) x = {x.lo - 1.0, x.hi + 1.0};
    if (y.hi - y.lo < 1e-9) y = {y.lo - 1.0, y.hi + 1.0};
    const double pw = width_ - kLeft - kRight, ph = height_ - kTop - kBottom;
    sx_ = pw / (x.hi - x.lo);
    sy_ = ph / (y.hi - y.lo);
    if (equal_aspect) {
      const double s = std::min(sx_, sy_);
      // Centre the data in the plot area with one scale for both axes.
      x = {0.5 * (x.lo + x.hi) - 0.5 * pw / s, 0.5 * (x.lo + x.hi) + 0.5 * pw / s};
      y = {0.5 * (y.lo + y.hi) - 0.5 * ph / s, 0.5 * (y.lo + y.hi) + 0.5 * ph / s};
      sx_ = sy_ = s;
    }
    x_ = x;
    y_ = y;
    out_ << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width_ << "\" height=\""
         << height_ << "\" viewBox=\"0 0 " << width_ << " " << height_
         << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
         << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  }

  [[nodiscard]] double X(double x) const { return kLeft + (x - x_.lo) * sx_; }
  [[nodiscard]] double Y(double y) const { return height_ - kBottom - (y - y_.lo) * sy_; }
  [[nodiscard]] double Scale() const { return sx_; }

  void Axes(const std::string& x_label, const std::string& y_label, const std::string& title) {
    const double xs = NiceStep(x_.hi - x_.lo, 8), ys = NiceStep(y_.hi - y_.lo, 8);
    out_ << "<g stroke=\"#e4e4e4\" stroke-width=\"1\">\n";
    for (double v = std::ceil(x_.lo / xs) * xs; v <= x_.hi + 1e-9; v += xs) {
      out_ << Line(X(v), Y(y_.lo), X(v), Y(y_.hi));
    }
    for (double v = std::ceil(y_.lo / ys) * ys; v <= y_.hi + 1e-9; v += ys) {
      out_ << Line(X(x_.lo), Y(v), X(x_.hi), Y(v));
    }
    out_ << "</g>\n<g fill=\"#333\">\n";
    for (double v = std::ceil(x_.lo / xs) * xs; v <= x_.hi + 1e-9; v += xs) {
      out_ << Text(X(v), Y(y_.lo) + 16, NumText(v), "middle");
    }
    for (double v = std::ceil(y_.lo / ys) * ys; v <= y_.hi + 1e-9; v += ys) {
      out_ << Text(X(x_.lo) - 6, Y(v) + 4, NumText(v), "end");
    }
    out_ << Text(0.5 * (X(x_.lo) + X(x_.hi)), height_ - 8, x_label, "middle");
    out_ << "<text x=\"16\" y=\"" << Fmt(0.5 * (Y(y_.lo) + Y(y_.hi)))
         << "\" text-anchor=\"middle\" transform=\"rotate(-90 16 "
         << Fmt(0.5 * (Y(y_.lo) + Y(y_.hi))) << ")\">" << Escape(y_label) << "</text>\n";
    out_ << "<text x=\"" << Fmt(0.5 * width_)
         << "\" y=\"20\" text-anchor=\"middle\" font-size=\"15\">" << Escape(title)
         << "</text>\n</g>\n";
    out_ << "<rect x=\"" << Fmt(X(x_.lo)) << "\" y=\"" << Fmt(Y(y_.hi)) << "\" width=\""
         << Fmt(X(x_.hi) - X(x_.lo)) << "\" height=\"" << Fmt(Y(y_.lo) - Y(y_.hi))
         << "\" fill=\"none\" stroke=\"#888\"/>\n";
  }

  // Points closer than half a pixel to the last one drawn are dropped: the
  // line looks the same and a 41-vehicle figure stays small.
  void Polyline(const std::vector<Vec2>& points, const std::string& style) {
    if (points.empty()) return;
    out_ << "<polyline fill=\"none\" " << style << " points=\"";
    double last_x = 0.0, last_y = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double x = X(points[i].x()), y = Y(points[i].y());
      const bool keep =
          i == 0 || i + 1 == points.size() || std::hypot(x - last_x, y - last_y) >= 0.5;
      if (!keep) continue;
      out_ << Fmt(x) << "," << Fmt(y) << " ";
      last_x = x;
      last_y = y;
    }
    out_ << "\"/>\n";
  }
  void Circle(const Vec2& c, double r, const std::string& style) {
    out_ << "<circle cx=\"" << Fmt(X(c.x())) << "\" cy=\"" << Fmt(Y(c.y())) << "\" r=\""
         << Fmt(r * sx_) << "\" " << style << "/>\n";
  }
  void Marker(const Vec2& p, const std::string& colour) {
    const double x = X(p.x()), y = Y(p.y());
    out_ << "<path d=\"M" << Fmt(x - 5) << " " << Fmt(y - 5) << " L" << Fmt(x + 5) << " "
         << Fmt(y + 5) << " M" << Fmt(x - 5) << " " << Fmt(y + 5) << " L" << Fmt(x + 5) << " "
         << Fmt(y - 5) << "\" stroke=\"" << colour << "\" stroke-width=\"2\"/>\n";
  }
  void Label(const Vec2& p, const std::string& text, const std::string& colour) {
    out_ << "<text x=\"" << Fmt(X(p.x()) + 6) << "\" y=\"" << Fmt(Y(p.y()) - 6) << "\" fill=\""
         << colour << "\" font-size=\"11\">" << Escape(text) << "</text>\n";
  }
  void HorizontalLine(double y, const std::string& style, const std::string& text) {
    out_ << "<line x1=\"" << Fmt(X(x_.lo)) << "\" y1=\"" << Fmt(Y(y)) << "\" x2=\"" << Fmt(X(x_.hi))
         << "\" y2=\"" << Fmt(Y(y)) << "\" " << style << "/>\n";
    out_ << Text(X(x_.hi) - 4, Y(y) - 4, text, "end");
  }
  // Legend entries stacked in the top-right corner of the plot area, each
  // box as wide as its text (about 6.6 px a character at 12 px).
  void LegendEntry(const std::string& text, const std::string& style) {
    const double width = 40.0 + 6.6 * static_cast<double>(text.size());
    const double x = X(x_.hi) - width, y = Y(y_.hi) + 16 + 16 * legend_rows_++;
    out_ << "<rect x=\"" << Fmt(x - 6) << "\" y=\"" << Fmt(y - 11) << "\" width=\"" << Fmt(width)
         << "\" height=\"16\" fill=\"white\" fill-opacity=\"0.8\"/>\n";
    out_ << "<line x1=\"" << Fmt(x) << "\" y1=\"" << Fmt(y - 4) << "\" x2=\"" << Fmt(x + 24)
         << "\" y2=\"" << Fmt(y - 4) << "\" " << style << "/>\n";
    out_ << Text(x + 30, y, text, "start");
  }
  std::string Finish() {
    out_ << "</svg>\n";
    return out_.str();
  }

 private:
  static constexpr double kLeft = 64, kRight = 16, kTop = 32, kBottom = 40;

  static std::string Line(double x1, double y1, double x2, double y2) {
    return "<line x1=\"" + Fmt(x1) + "\" y1=\"" + Fmt(y1) + "\" x2=\"" + Fmt(x2) + "\" y2=\"" +
           Fmt(y2) + "\"/>\n";
  }
  static std::string Text(double x, double y, const std::string& text, const char* anchor) {
    return "<text x=\"" + Fmt(x) + "\" y=\"" + Fmt(y) + "\" text-anchor=\"" + anchor + "\">" +
           Escape(text) + "</text>\n";
  }

  double width_, height_;
  Range x_, y_;
  double sx_ = 1.0, sy_ = 1.0;
  int legend_rows_ = 0;
  std::ostringstream out_;
};

// Indices of the samples drawn as "instants": evenly spaced, first and last
// included.
std::vector<std::size_t> Instants(std::size_t n, std::size_t count) {
  std::vector<std::size_t> out;
  if (n == 0) return out;
  count = std::min(count, n);
  for (std::size_t i = 0; i < count; ++i) {
    out.push_back(count == 1 ? 0 : i * (n - 1) / (count - 1));
  }
  return out;
}

// Obstacles (with the combined ones the first vehicle's law avoided, as
// the simulator's guidance formed them) and vehicles at one instant.
void DrawInstant(Canvas& canvas, const sim::Scenario& scenario, const sim::Snapshot& s,
                 double opacity) {
  const std::string t = "t=" + NumText(std::round(s.time_s * 10.0) / 10.0) + "s";
  for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
    const sim::ObstacleState& o = s.obstacles[k];
    canvas.Circle(o.position, o.radius_m,
                  "fill=\"#777\" fill-opacity=\"" + Fmt(0.12 * opacity) +
                      "\" stroke=\"#444\" stroke-opacity=\"" + Fmt(opacity) + "\"");
    if (k == 0) canvas.Label(o.position + Vec2(0.0, o.radius_m), t, "#444");
  }
  for (const sim::CombinedGroup& g : s.combined) {
    if (g.avoidance_radius_m == scenario.vehicles[0].params.avoidance_radius_m) {
      canvas.Circle(
          g.obstacle.position, g.obstacle.radius_m,
          "fill=\"none\" stroke=\"#b8860b\" stroke-width=\"1.5\" stroke-dasharray=\"6 3\" "
          "stroke-opacity=\"" +
              Fmt(opacity) + "\"");
    }
  }
  for (std::size_t i = 0; i < s.vehicles.size(); ++i) {
    const sim::VehicleSample& v = s.vehicles[i];
    const auto& params = scenario.vehicles[i].params;
    const std::string c = Colour(i);
    canvas.Circle(v.filtered_position, params.safety_radius_m,
                  "fill=\"" + c + "\" fill-opacity=\"0.08\" stroke=\"" + c +
                      "\" stroke-opacity=\"" + Fmt(opacity) + "\"");
    canvas.Circle(v.filtered_position, params.avoidance_radius_m,
                  "fill=\"none\" stroke=\"" + c + "\" stroke-dasharray=\"4 3\" stroke-opacity=\"" +
                      Fmt(opacity) + "\"");
  }
}

}  // namespace

std::string TrajectorySvg(const sim::Scenario& scenario,
                          const std::vector<sim::Snapshot>& samples) {
  const std::vector<std::size_t> instants = Instants(samples.size(), 5);
  Range x, y;
  auto extend = [&](const Vec2& p, double r) {
    x.Add(p.x() - r);
    x.Add(p.x() + r);
    y.Add(p.y() - r);
    y.Add(p.y() + r);
  };
  for (const sim::Snapshot& s : samples) {
    for (const sim::VehicleSample& v : s.vehicles) extend(v.position, 0.0);
  }
  for (std::size_t i : instants) {
    for (const sim::ObstacleState& o : samples[i].obstacles) extend(o.position, o.radius_m);
  }
  for (const sim::VehicleSpec& v : scenario.vehicles) {
    for (const Vec2& w : v.waypoints) extend(w, v.params.avoidance_radius_m);
  }
  const double pad = 0.05 * std::max(x.hi - x.lo, y.hi - y.lo);
  x = {x.lo - pad, x.hi + pad};
  y = {y.lo - pad, y.hi + pad};

  Canvas canvas(900, 820, x, y, /*equal_aspect=*/true);
  canvas.Axes("east (m)", "north (m)", scenario.name + ": positions");

  // Obstacles and vehicles at the chosen instants, older ones fainter.
  for (std::size_t n = 0; n < instants.size(); ++n) {
    const sim::Snapshot& s = samples[instants[n]];
    const double opacity =
        0.25 + 0.6 * static_cast<double>(n + 1) / static_cast<double>(instants.size());
    DrawInstant(canvas, scenario, s, opacity);
  }
  // Obstacle tracks (dotted) and vehicle paths (solid), waypoints as crosses.
  for (std::size_t k = 0; k < scenario.obstacles.size(); ++k) {
    std::vector<Vec2> track;
    for (const sim::Snapshot& s : samples) track.push_back(s.obstacles[k].position);
    canvas.Polyline(track, "stroke=\"#444\" stroke-width=\"1\" stroke-dasharray=\"2 3\"");
  }
  const bool label_vehicles = scenario.vehicles.size() <= 12;
  for (std::size_t i = 0; i < scenario.vehicles.size(); ++i) {
    std::vector<Vec2> path;
    for (const sim::Snapshot& s : samples) path.push_back(s.vehicles[i].position);
    const std::string c = Colour(i);
    canvas.Polyline(path, "stroke=\"" + c + "\" stroke-width=\"1.8\"");
    for (const Vec2& w : scenario.vehicles[i].waypoints) canvas.Marker(w, c);
    if (label_vehicles && !path.empty()) canvas.Label(path.front(), scenario.vehicles[i].id, c);
  }
  canvas.LegendEntry("vehicle path", "stroke=\"#1f77b4\" stroke-width=\"1.8\"");
  canvas.LegendEntry("safety area r_s (around xi)", "stroke=\"#1f77b4\"");
  canvas.LegendEntry("avoidance area r_a", "stroke=\"#1f77b4\" stroke-dasharray=\"4 3\"");
  if (!scenario.obstacles.empty()) canvas.LegendEntry("obstacle at instants", "stroke=\"#444\"");
  if (scenario.combine_parallel_obstacles && scenario.obstacles.size() > 1) {
    canvas.LegendEntry("combined obstacle", "stroke=\"#b8860b\" stroke-dasharray=\"6 3\"");
  }
  return canvas.Finish();
}

namespace {

// One line of the distances figure: (time, distance) points.
struct Series {
  std::string name, style;
  std::vector<Vec2> points;
};

// Up to six vehicles: each one's waypoint distance and clearances; more:
// the worst over all vehicles at each instant.
std::vector<Series> DistanceSeries(const sim::Scenario& scenario,
                                   const std::vector<sim::Snapshot>& samples) {
  const std::size_t nv = scenario.vehicles.size();
  const bool per_vehicle = nv <= 6;
  std::vector<Series> series;
  auto add = [&](std::string name, std::string style, auto value_of) {
    Series s{std::move(name), std::move(style), {}};
    for (const sim::Snapshot& snap : samples) {
      if (const std::optional<double> v = value_of(snap)) s.points.emplace_back(snap.time_s, *v);
    }
    if (!s.points.empty()) series.push_back(std::move(s));
  };
  if (per_vehicle) {
    for (std::size_t i = 0; i < nv; ++i) {
      const std::string c = Colour(i), id = scenario.vehicles[i].id;
      add("|xi - p_wp| " + id, "stroke=\"" + c + "\" stroke-width=\"1.8\"",
          [i](const sim::Snapshot& s) {
            return std::optional<double>(s.vehicles[i].waypoint_distance_m);
          });
      add("min |xi - xi_k| - r_k " + id,
          "stroke=\"" + c + "\" stroke-width=\"1.8\" stroke-dasharray=\"6 3\"",
          [i](const sim::Snapshot& s) { return s.vehicles[i].obstacle_clearance_m; });
      add("min |xi - xi_j| - r_s,j " + id,
          "stroke=\"" + c + "\" stroke-width=\"1.2\" stroke-dasharray=\"2 2\"",
          [i](const sim::Snapshot& s) { return s.vehicles[i].vehicle_clearance_m; });
    }
  } else {
    auto worst = [](const sim::Snapshot& s, auto field, bool take_max) {
      std::optional<double> out;
      for (const sim::VehicleSample& v : s.vehicles) {
        const std::optional<double> x = field(v);
        if (x && (!out || (take_max ? *x > *out : *x < *out))) out = x;
      }
      return out;
    };
    add("max |xi - p_wp| (all vehicles)", "stroke=\"#1f77b4\" stroke-width=\"1.8\"",
        [&](const sim::Snapshot& s) {
          return worst(
              s,
              [](const sim::VehicleSample& v) {
                return std::optional<double>(v.waypoint_distance_m);
              },
              true);
        });
    add("min |xi - xi_k| - r_k (all vehicles)",
        "stroke=\"#d62728\" stroke-width=\"1.8\" stroke-dasharray=\"6 3\"",
        [&](const sim::Snapshot& s) {
          return worst(
              s, [](const sim::VehicleSample& v) { return v.obstacle_clearance_m; }, false);
        });
    add("min |xi_i - xi_j| - r_s,j (all pairs)", "stroke=\"#2ca02c\" stroke-width=\"1.8\"",
        [&](const sim::Snapshot& s) {
          return worst(
              s, [](const sim::VehicleSample& v) { return v.vehicle_clearance_m; }, false);
        });
  }
  return series;
}

}  // namespace

std::string DistanceSvg(const sim::Scenario& scenario, const std::vector<sim::Snapshot>& samples) {
  const std::vector<Series> series = DistanceSeries(scenario, samples);
  Range x, y;
  x.Add(0.0);
  x.Add(samples.empty() ? scenario.duration_s : samples.back().time_s);
  y.Add(0.0);
  for (const Series& s : series) {
    for (const Vec2& p : s.points) y.Add(p.y());
  }
  double safety = 0.0;
  for (const sim::VehicleSpec& v : scenario.vehicles)
    safety = std::max(safety, v.params.safety_radius_m);
  y.Add(safety);
  y.hi += 0.05 * (y.hi - y.lo);

  Canvas canvas(900, 520, x, y, /*equal_aspect=*/false);
  canvas.Axes("time (s)", "distance (m)", scenario.name + ": filtered distances");
  canvas.HorizontalLine(safety, "stroke=\"#000\" stroke-width=\"1\" stroke-dasharray=\"8 4\"",
                        "safety radius r_s = " + NumText(safety) + " m");
  for (const Series& s : series) canvas.Polyline(s.points, s.style);
  for (const Series& s : series) canvas.LegendEntry(s.name, s.style);
  return canvas.Finish();
}

}  // namespace wellclear::sim_app
