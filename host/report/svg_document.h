// A minimal SVG 1.1 writer for the project's figures: shapes in user units (pixels), text
// escaped, numbers printed with fixed precision so that the same figure gives the same bytes.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace ep::report {

struct Point {
  double x;
  double y;
};

struct Stroke {
  std::string color = "#000";
  double width = 1.0;
  std::string dash;  // SVG stroke-dasharray, "" for solid
  double opacity = 1.0;
};

enum class TextAnchor { start, middle, end };

class SvgDocument {
 public:
  SvgDocument(double width, double height);

  void rectangle(double x, double y, double width, double height, std::string_view fill,
                 const Stroke* outline = nullptr);
  void line(Point from, Point to, const Stroke& stroke);
  void polyline(const std::vector<Point>& points, const Stroke& stroke);
  void polygon(const std::vector<Point>& points, std::string_view fill, double opacity);
  void circle(Point center, double radius, std::string_view fill, const Stroke* outline = nullptr);
  // rotate_degrees turns the text about its anchor point (-90: reads bottom to top).
  void text(Point at, std::string_view content, double size, TextAnchor anchor = TextAnchor::start,
            std::string_view color = "#000", double rotate_degrees = 0, bool bold = false);
  // <title> of the whole figure, shown by viewers and read by screen readers.
  void title(std::string_view content);

  double width() const { return width_; }
  double height() const { return height_; }
  // The complete document, starting with the XML declaration.
  std::string str() const;
  // The <svg> element alone, for inlining into HTML.
  std::string element() const;

 private:
  double width_;
  double height_;
  std::string title_;
  std::string body_;
};

// Escapes &, <, >, " and ' for XML text and attribute values.
std::string xml_escape(std::string_view text);

}  // namespace ep::report
