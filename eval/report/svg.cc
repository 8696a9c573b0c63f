#include "eval/report/svg.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace binpick::eval {

std::string XmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

SvgDocument::SvgDocument(double width_px, double margin_px)
    : width_px_(width_px),
      margin_px_(margin_px),
      lo_(core::Vec2::Zero()),
      hi_(core::Vec2::Zero()) {}

void SvgDocument::Grow(const core::Vec2& p) {
  if (empty_) {
    lo_ = hi_ = p;
    empty_ = false;
  } else {
    lo_ = lo_.cwiseMin(p);
    hi_ = hi_.cwiseMax(p);
  }
}

void SvgDocument::Polyline(const std::vector<core::Vec2>& points, bool closed,
                           const SvgStyle& style) {
  if (points.empty()) return;
  for (const auto& p : points) Grow(p);
  items_.push_back({closed ? Kind::kPolygon : Kind::kPolyline, points, style, 0.0, ""});
}

void SvgDocument::Segment(const core::Vec2& a, const core::Vec2& b, const SvgStyle& style) {
  Polyline({a, b}, false, style);
}

void SvgDocument::Point(const core::Vec2& p, double radius_px, const SvgStyle& style) {
  Grow(p);
  items_.push_back({Kind::kPoint, {p}, style, radius_px, ""});
}

void SvgDocument::Text(const core::Vec2& p, const std::string& text, double size_px,
                       const std::string& colour) {
  Grow(p);
  SvgStyle style;
  style.fill = colour;
  style.stroke = "none";
  items_.push_back({Kind::kText, {p}, style, size_px, text});
}

namespace {
// Fixed 3 decimals: drawing coordinates for display, not a round-trip number.
std::string Num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", v);
  return buffer;
}
}  // namespace

std::string SvgDocument::ToString() const {
  const core::Vec2 extent = (hi_ - lo_).cwiseMax(core::Vec2::Constant(1e-9));
  const double scale = (width_px_ - 2.0 * margin_px_) / std::max(extent.x(), extent.y());
  const double width = extent.x() * scale + 2.0 * margin_px_;
  const double height = extent.y() * scale + 2.0 * margin_px_;
  const auto X = [&](const core::Vec2& p) { return Num((p.x() - lo_.x()) * scale + margin_px_); };
  const auto Y = [&](const core::Vec2& p) { return Num((hi_.y() - p.y()) * scale + margin_px_); };
  const auto style_attrs = [](const SvgStyle& s) {
    std::string a = " stroke=\"" + XmlEscape(s.stroke) + "\" fill=\"" + XmlEscape(s.fill) +
                    "\" stroke-width=\"" + Num(s.stroke_width) + "\"";
    if (s.opacity < 1.0) a += " opacity=\"" + Num(s.opacity) + "\"";
    if (!s.dash.empty()) a += " stroke-dasharray=\"" + XmlEscape(s.dash) + "\"";
    return a;
  };
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << Num(width) << "\" height=\""
      << Num(height) << "\" viewBox=\"0 0 " << Num(width) << " " << Num(height) << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (const Item& item : items_) {
    switch (item.kind) {
      case Kind::kPolyline:
      case Kind::kPolygon: {
        out << (item.kind == Kind::kPolygon ? "<polygon" : "<polyline") << " points=\"";
        for (size_t i = 0; i < item.points.size(); ++i) {
          out << (i ? " " : "") << X(item.points[i]) << "," << Y(item.points[i]);
        }
        out << "\"" << style_attrs(item.style) << " stroke-linejoin=\"round\"/>\n";
        break;
      }
      case Kind::kPoint:
        out << "<circle cx=\"" << X(item.points[0]) << "\" cy=\"" << Y(item.points[0]) << "\" r=\""
            << Num(item.size) << "\"" << style_attrs(item.style) << "/>\n";
        break;
      case Kind::kText:
        out << "<text x=\"" << X(item.points[0]) << "\" y=\"" << Y(item.points[0])
            << "\" font-family=\"sans-serif\" font-size=\"" << Num(item.size) << "\" fill=\""
            << XmlEscape(item.style.fill) << "\">" << XmlEscape(item.text) << "</text>\n";
        break;
    }
  }
  out << "</svg>\n";
  return out.str();
}

}  // namespace binpick::eval
