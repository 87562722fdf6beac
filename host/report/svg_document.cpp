#include "host/report/svg_document.h"

#include <cmath>
#include <cstdio>

namespace ep::report {
namespace {

// Two decimals are sub-pixel; a fixed format keeps the output byte-stable.
std::string number(double value) {
  if (!std::isfinite(value)) value = 0;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", value);
  std::string text = buffer;
  while (text.back() == '0') text.pop_back();
  if (text.back() == '.') text.pop_back();
  return text == "-0" ? "0" : text;
}

std::string stroke_attributes(const Stroke& stroke) {
  std::string text =
      " stroke=\"" + xml_escape(stroke.color) + "\" stroke-width=\"" + number(stroke.width) + "\"";
  if (!stroke.dash.empty()) text += " stroke-dasharray=\"" + xml_escape(stroke.dash) + "\"";
  if (stroke.opacity < 1.0) text += " stroke-opacity=\"" + number(stroke.opacity) + "\"";
  return text;
}

std::string points_attribute(const std::vector<Point>& points) {
  std::string text;
  for (const Point& point : points) {
    if (!text.empty()) text += ' ';
    text += number(point.x) + "," + number(point.y);
  }
  return text;
}

}  // namespace

std::string xml_escape(std::string_view text) {
  std::string escaped;
  escaped.reserve(text.size());
  for (char character : text) {
    switch (character) {
      case '&':
        escaped += "&amp;";
        break;
      case '<':
        escaped += "&lt;";
        break;
      case '>':
        escaped += "&gt;";
        break;
      case '"':
        escaped += "&quot;";
        break;
      case '\'':
        escaped += "&apos;";
        break;
      default:
        escaped += character;
    }
  }
  return escaped;
}

SvgDocument::SvgDocument(double width, double height) : width_(width), height_(height) {}

void SvgDocument::rectangle(double x, double y, double width, double height, std::string_view fill,
                            const Stroke* outline) {
  body_ += "<rect x=\"" + number(x) + "\" y=\"" + number(y) + "\" width=\"" + number(width) +
           "\" height=\"" + number(height) + "\" fill=\"" + xml_escape(fill) + "\"" +
           (outline ? stroke_attributes(*outline) : std::string()) + "/>\n";
}

void SvgDocument::line(Point from, Point to, const Stroke& stroke) {
  body_ += "<line x1=\"" + number(from.x) + "\" y1=\"" + number(from.y) + "\" x2=\"" +
           number(to.x) + "\" y2=\"" + number(to.y) + "\"" + stroke_attributes(stroke) + "/>\n";
}

void SvgDocument::polyline(const std::vector<Point>& points, const Stroke& stroke) {
  if (points.empty()) return;
  body_ += "<polyline fill=\"none\" stroke-linejoin=\"round\" stroke-linecap=\"round\" points=\"" +
           points_attribute(points) + "\"" + stroke_attributes(stroke) + "/>\n";
}

void SvgDocument::polygon(const std::vector<Point>& points, std::string_view fill, double opacity) {
  if (points.empty()) return;
  body_ += "<polygon points=\"" + points_attribute(points) + "\" fill=\"" + xml_escape(fill) +
           "\" fill-opacity=\"" + number(opacity) + "\" stroke=\"none\"/>\n";
}

void SvgDocument::circle(Point center, double radius, std::string_view fill,
                         const Stroke* outline) {
  body_ += "<circle cx=\"" + number(center.x) + "\" cy=\"" + number(center.y) + "\" r=\"" +
           number(radius) + "\" fill=\"" + xml_escape(fill) + "\"" +
           (outline ? stroke_attributes(*outline) : std::string()) + "/>\n";
}

void SvgDocument::text(Point at, std::string_view content, double size, TextAnchor anchor,
                       std::string_view color, double rotate_degrees, bool bold) {
  const char* anchor_name = anchor == TextAnchor::start    ? "start"
                            : anchor == TextAnchor::middle ? "middle"
                                                           : "end";
  body_ += "<text x=\"" + number(at.x) + "\" y=\"" + number(at.y) + "\" font-size=\"" +
           number(size) + "\" text-anchor=\"" + anchor_name + "\" fill=\"" + xml_escape(color) +
           "\"";
  if (bold) body_ += " font-weight=\"bold\"";
  if (rotate_degrees != 0) {
    body_ += " transform=\"rotate(" + number(rotate_degrees) + " " + number(at.x) + " " +
             number(at.y) + ")\"";
  }
  body_ += ">" + xml_escape(content) + "</text>\n";
}

void SvgDocument::title(std::string_view content) { title_ = content; }

std::string SvgDocument::element() const {
  std::string text = "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" +
                     number(width_) + "\" height=\"" + number(height_) + "\" viewBox=\"0 0 " +
                     number(width_) + " " + number(height_) +
                     "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n";
  if (!title_.empty()) text += "<title>" + xml_escape(title_) + "</title>\n";
  text += "<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n";
  return text + body_ + "</svg>\n";
}

std::string SvgDocument::str() const {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + element();
}

}  // namespace ep::report
