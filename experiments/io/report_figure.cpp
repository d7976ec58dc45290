#include "experiments/io/report_figure.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace smoothsim::experiments {
namespace {

std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve(4 * (bytes.size() + 2) / 3);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const auto b0 = static_cast<unsigned char>(bytes[i]);
    const auto b1 = i + 1 < bytes.size() ? static_cast<unsigned char>(bytes[i + 1]) : 0u;
    const auto b2 = i + 2 < bytes.size() ? static_cast<unsigned char>(bytes[i + 2]) : 0u;
    const unsigned v = (b0 << 16) | (b1 << 8) | b2;
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? k[v & 63] : '=';
  }
  return out;
}

}  // namespace

std::string htmlEscaped(const std::string& s) { return metrology::io::xmlEscaped(s); }

std::string figureHtml(const std::filesystem::path& png, const std::string& caption,
                       const std::vector<FigureLink>& links) {
  std::ifstream in(png, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  const std::string data = bytes.str();
  if (data.empty()) throw std::runtime_error(png.string() + ": empty or missing figure");
  std::string files;
  for (const FigureLink& l : links) {
    files += fmt::format("{}<a class=\"fig-link\" href=\"{}\">{}</a>", files.empty() ? " " : " · ",
                         htmlEscaped(l.href), htmlEscaped(l.label));
  }
  return fmt::format("<figure><img alt=\"{}\" src=\"data:image/png;base64,{}\"><figcaption>{}{}"
                     "</figcaption></figure>\n",
                     htmlEscaped(png.filename().string()), base64(data), caption, files);
}

std::string figureHtml(const metrology::io::FigureFiles& files, const std::string& caption) {
  return figureHtml(files.png, caption,
                    {{"SVG", "img/" + files.svg.filename().string()},
                     {"CSV (" + files.png.stem().string() + ")", "img/" + files.csv.filename().string()}});
}

std::string renderCheckScript() {
  return "<script>window.addEventListener('load',function(){var i=document.images,d=0;"
         "for(var k=0;k<i.length;++k){if(i[k].complete&&i[k].naturalWidth>0)++d;}"
         "document.body.setAttribute('data-render','images='+d+'/'+i.length+' tables='+"
         "document.getElementsByTagName('table').length);"
         "var a=document.querySelectorAll('a.fig-link'),s=[],ok=0,done=0;"
         "for(var k=0;k<a.length;++k){if(/\\.svg$/.test(a[k].getAttribute('href')))s.push(a[k].href);}"
         "var mark=function(){document.body.setAttribute('data-links','svg='+ok+'/'+s.length+"
         "' links='+a.length);};mark();"
         "s.forEach(function(u){var m=new Image();m.onload=function(){if(m.naturalWidth>0)++ok;"
         "if(++done==s.length)mark();};m.onerror=function(){if(++done==s.length)mark();};"
         "m.src=u;});});</script>\n";
}

}  // namespace smoothsim::experiments
