#pragma once
// Escapes text for an XML attribute or element (the SVG figures and the XDMF sidecar).
//   std::string s = hopperflow::xml_escape("a < b & \"c\"");   // a &lt; b &amp; &quot;c&quot;
#include <string>
#include <string_view>

namespace hopperflow {

inline std::string xml_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace hopperflow
