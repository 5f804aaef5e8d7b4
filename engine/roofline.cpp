#include "engine/roofline.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pagc {

std::vector<RooflineRow> roofline_rows(const std::vector<ProfileGroup>& groups, const DevicePeaks& peaks) {
  const double flop_roof = peaks.fp32_gflops * 1e9, byte_roof = peaks.memory_gbps() * 1e9;
  std::vector<RooflineRow> rows;
  for (const auto& g : groups) {
    RooflineRow r;
    r.name = g.name;
    r.dispatches = g.dispatches;
    r.gpu_ms = g.gpu_ms;
    r.flops = static_cast<double>(g.flops);
    r.bytes = static_cast<double>(g.bytes);
    r.intensity = r.bytes > 0 ? r.flops / r.bytes : 0;
    r.gflops = g.gflops();
    r.gbps = g.gbps();
    const double compute_ms = flop_roof > 0 ? r.flops / flop_roof * 1e3 : 0;
    const double memory_ms = byte_roof > 0 ? r.bytes / byte_roof * 1e3 : 0;
    r.memory_bound = memory_ms >= compute_ms;
    r.bound_ms = std::max(compute_ms, memory_ms);
    r.fraction = r.gpu_ms > 0 ? r.bound_ms / r.gpu_ms : 0;
    r.saving_ms = std::max(0.0, r.gpu_ms - r.bound_ms / 0.8);
    rows.push_back(r);
  }
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.saving_ms > b.saving_ms; });
  return rows;
}

std::string roofline_table_markdown(const std::string& title, const std::vector<RooflineRow>& rows, size_t top) {
  std::string out = "\n" + title + "\n";
  char line[512];
  std::snprintf(line, sizeof line,
                "| %-28s | dispatches | GPU ms | FLOP/B | GFLOP/s | GB/s | bound | of bound | saved at 80 %% ms |\n",
                "name");
  out += line;
  out += "|---|---|---|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < rows.size() && i < top; ++i) {
    const auto& r = rows[i];
    std::snprintf(line, sizeof line, "| %-28s | %d | %.2f | %.2f | %.1f | %.1f | %s | %.1f %% | %.2f |\n",
                  r.name.c_str(), r.dispatches, r.gpu_ms, r.intensity, r.gflops, r.gbps,
                  r.memory_bound ? "memory" : "compute", 100.0 * r.fraction, r.saving_ms);
    out += line;
  }
  if (rows.size() > top) {
    std::snprintf(line, sizeof line, "| (%zu more) | | | | | | | | |\n", rows.size() - top);
    out += line;
  }
  return out;
}

namespace {

std::string xml_escape(const std::string& s) {
  std::string out;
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

double pow10_floor(double v) { return std::pow(10.0, std::floor(std::log10(v))); }
double pow10_ceil(double v) { return std::pow(10.0, std::ceil(std::log10(v))); }

}  // namespace

std::string roofline_svg(const std::string& title, const std::vector<RooflineRow>& rows, const DevicePeaks& peaks) {
  const double W = 960, H = 640, left = 80, right = 30, top = 50, bottom = 60;
  const double peak = std::max(peaks.fp32_gflops, 1e-3), bw = std::max(peaks.memory_gbps(), 1e-3);
  const double ridge = peak / bw;  // FLOP/B where the roofs meet
  // Axis ranges: decades around the ridge, the peak and every dot.
  double xmin = ridge / 10, xmax = ridge * 10, ymin = peak / 1000, ymax = peak * 2;
  for (const auto& r : rows) {
    if (r.intensity <= 0 || r.gflops <= 0) continue;
    xmin = std::min(xmin, r.intensity / 2);
    xmax = std::max(xmax, r.intensity * 2);
    ymin = std::min(ymin, r.gflops / 2);
  }
  xmin = pow10_floor(xmin), xmax = pow10_ceil(xmax), ymin = pow10_floor(ymin), ymax = pow10_ceil(ymax);
  auto X = [&](double v) { return left + (std::log10(v) - std::log10(xmin)) / (std::log10(xmax) - std::log10(xmin)) * (W - left - right); };
  auto Y = [&](double v) { return H - bottom - (std::log10(v) - std::log10(ymin)) / (std::log10(ymax) - std::log10(ymin)) * (H - top - bottom); };
  std::string s;
  char b[1024];
  std::snprintf(b, sizeof b,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\" "
                "font-family=\"system-ui, sans-serif\" font-size=\"12\">\n"
                "<rect width=\"100%%\" height=\"100%%\" fill=\"#fafafa\"/>\n"
                "<text x=\"%.0f\" y=\"28\" font-size=\"16\" font-weight=\"600\" fill=\"#222\">%s</text>\n",
                W, H, W, H, left, xml_escape(title).c_str());
  s += b;
  // Decade grid and labels.
  for (double v = xmin; v <= xmax * 1.001; v *= 10) {
    std::snprintf(b, sizeof b,
                  "<line class=\"grid\" x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>"
                  "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" fill=\"#555\">%g</text>\n",
                  X(v), top, X(v), H - bottom, X(v), H - bottom + 18, v);
    s += b;
  }
  for (double v = ymin; v <= ymax * 1.001; v *= 10) {
    std::snprintf(b, sizeof b,
                  "<line class=\"grid\" x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>"
                  "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\" fill=\"#555\">%g</text>\n",
                  left, Y(v), W - right, Y(v), left - 6, Y(v) + 4, v);
    s += b;
  }
  std::snprintf(b, sizeof b,
                "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" fill=\"#222\">arithmetic intensity (declared FLOP / "
                "declared byte)</text>\n<text transform=\"translate(20 %.1f) rotate(-90)\" text-anchor=\"middle\" "
                "fill=\"#222\">GFLOP/s (declared FLOPs / GPU time)</text>\n",
                (left + W - right) / 2, H - 18, (top + H - bottom) / 2);
  s += b;
  // The roofs: bandwidth up to the ridge, then the fp32 peak.
  std::snprintf(b, sizeof b,
                "<polyline class=\"roof\" fill=\"none\" stroke=\"#c0392b\" stroke-width=\"2.5\" "
                "points=\"%.1f,%.1f %.1f,%.1f %.1f,%.1f\"/>\n",
                X(xmin), Y(std::max(ymin, xmin * bw)), X(ridge), Y(peak), X(xmax), Y(peak));
  s += b;
  if (peaks.read_gbps > 0 && peaks.read_gbps < bw) {  // the storage-buffer roof, where texel fetch is the faster path
    const double r = peaks.read_gbps, rr = peak / r;
    std::snprintf(b, sizeof b,
                  "<polyline class=\"roof-storage\" fill=\"none\" stroke=\"#c0392b\" stroke-dasharray=\"6 4\" "
                  "stroke-width=\"1.5\" points=\"%.1f,%.1f %.1f,%.1f\"/>"
                  "<text x=\"%.1f\" y=\"%.1f\" fill=\"#c0392b\" font-size=\"11\">storage read %.1f GB/s</text>\n",
                  X(xmin), Y(std::max(ymin, xmin * r)), X(std::min(rr, xmax)), Y(std::min(peak, xmax * r)),
                  X(xmin) + 6, Y(std::max(ymin, xmin * r)) + 16, r);
    s += b;
  }
  std::snprintf(b, sizeof b,
                "<circle class=\"ridge\" cx=\"%.1f\" cy=\"%.1f\" r=\"5\" fill=\"#c0392b\"/>"
                "<text x=\"%.1f\" y=\"%.1f\" fill=\"#c0392b\">ridge %.2f FLOP/B</text>\n"
                "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\" fill=\"#c0392b\">fp32 peak %.1f GFLOP/s</text>\n"
                "<text x=\"%.1f\" y=\"%.1f\" fill=\"#c0392b\">bandwidth %.1f GB/s</text>\n",
                X(ridge), Y(peak), X(ridge) + 8, Y(peak) + 16, ridge, W - right - 4, Y(peak) - 6, peak,
                X(xmin) + 6, Y(std::max(ymin, xmin * bw)) - 10, bw);
  s += b;
  // Labels go right of their dot unless that overlaps a label already placed; then above, below,
  // or to the left (a greedy search, enough for the dozen ops of a network).
  struct Box {
    double x0, y0, x1, y1;
  };
  std::vector<Box> placed = {{X(ridge) + 6, Y(peak) + 4, X(ridge) + 130, Y(peak) + 20}};  // the ridge label
  for (const auto& r : rows) {
    if (r.intensity <= 0 || r.gflops <= 0) continue;  // no FLOPs declared: not on a FLOP roofline
    const double cx = X(r.intensity), cy = Y(r.gflops), w = 6.6 * static_cast<double>(r.name.size()), h = 13;
    const double tries[6][3] = {{7, 4, 0}, {7, -8, 0}, {7, 16, 0}, {-7, 4, 1}, {-7, -8, 1}, {-7, 16, 1}};
    double tx = cx + 7, ty = cy + 4;
    bool left = false;
    for (const auto& t : tries) {
      const double x = cx + t[0], y = cy + t[1];
      const Box box = t[2] > 0 ? Box{x - w, y - h + 3, x, y + 3} : Box{x, y - h + 3, x + w, y + 3};
      bool clash = false;
      for (const Box& o : placed) clash = clash || (box.x0 < o.x1 && o.x0 < box.x1 && box.y0 < o.y1 && o.y0 < box.y1);
      if (!clash) {
        tx = x, ty = y, left = t[2] > 0;
        placed.push_back(box);
        break;
      }
    }
    std::snprintf(b, sizeof b,
                  "<g class=\"op\"><title>%s: %.2f ms, %.1f GFLOP/s, %.1f GB/s, %.1f %% of bound</title>"
                  "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"4.5\" fill=\"#2e86c1\" fill-opacity=\"0.8\"/>"
                  "<text x=\"%.1f\" y=\"%.1f\" fill=\"#1b4f72\"%s>%s</text></g>\n",
                  xml_escape(r.name).c_str(), r.gpu_ms, r.gflops, r.gbps, 100 * r.fraction, cx, cy, tx, ty,
                  left ? " text-anchor=\"end\"" : "", xml_escape(r.name).c_str());
    s += b;
  }
  s += "</svg>\n";
  return s;
}

}  // namespace pagc
