// A small SVG writer in world coordinates (metres, y up): polylines, polygons, segments,
// points and text, with colours. The view box is fitted to everything drawn; y is flipped
// once at output so the picture reads like the plane seen from above.
#pragma once

#include <string>
#include <vector>

#include "core/geometry/geometry.h"

namespace binpick::eval {

struct SvgStyle {
  std::string stroke = "black";  ///< any SVG colour ("#1f77b4", "none", ...)
  std::string fill = "none";
  double stroke_width = 1.5;  ///< pixels
  double opacity = 1.0;
  std::string dash;  ///< SVG stroke-dasharray in pixels, e.g. "4 2"; empty = solid
};

class SvgDocument {
 public:
  /// `width_px`: width of the picture; the height follows the drawing's aspect ratio.
  explicit SvgDocument(double width_px = 800.0, double margin_px = 20.0);

  void Polyline(const std::vector<core::Vec2>& points, bool closed, const SvgStyle& style);
  void Segment(const core::Vec2& a, const core::Vec2& b, const SvgStyle& style);
  /// A dot of `radius_px` pixels.
  void Point(const core::Vec2& p, double radius_px, const SvgStyle& style);
  /// Text anchored at p (left baseline), `size_px` high.
  void Text(const core::Vec2& p, const std::string& text, double size_px,
            const std::string& colour = "black");

  /// The complete document (well-formed XML, text escaped).
  std::string ToString() const;

 private:
  enum class Kind { kPolyline, kPolygon, kPoint, kText };
  struct Item {
    Kind kind;
    std::vector<core::Vec2> points;
    SvgStyle style;
    double size = 0.0;
    std::string text;
  };
  void Grow(const core::Vec2& p);

  double width_px_, margin_px_;
  std::vector<Item> items_;
  core::Vec2 lo_, hi_;
  bool empty_ = true;
};

/// Escapes &, <, >, " and ' for XML text and attributes.
std::string XmlEscape(const std::string& text);

}  // namespace binpick::eval
