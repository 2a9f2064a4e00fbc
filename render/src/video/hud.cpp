#include "isim/render/hud.hpp"

#include <cstdio>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace isim::render {

namespace {

// Lines of text on a translucent dark panel in the left corner (bottom or top).
void Panel(cv::Mat* bgr, const std::vector<std::string>& lines, bool bottom) {
  const double scale = std::max(0.45, bgr->cols / 1600.0);
  const int thick = scale > 0.7 ? 2 : 1;
  int base = 0, w = 0;
  const int h = cv::getTextSize("Ag", cv::FONT_HERSHEY_SIMPLEX, scale, thick, &base).height + base + 6;
  for (const auto& l : lines) w = std::max(w, cv::getTextSize(l, cv::FONT_HERSHEY_SIMPLEX, scale, thick, &base).width);
  const int bh = std::min(h * static_cast<int>(lines.size()) + 10, bgr->rows - 16);
  const cv::Rect box(8, bottom ? bgr->rows - 8 - bh : 8, std::min(w + 16, bgr->cols - 16), bh);
  cv::Mat roi = (*bgr)(box);
  cv::Mat dark(roi.size(), roi.type(), cv::Scalar(20, 20, 20));
  cv::addWeighted(roi, 0.45, dark, 0.55, 0.0, roi);
  for (std::size_t i = 0; i < lines.size(); ++i)
    cv::putText(*bgr, lines[i], {box.x + 8, box.y + 4 + h * static_cast<int>(i + 1) - base - 3},
                cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(245, 245, 245), thick, cv::LINE_AA);
}

std::string Fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

}  // namespace

void DrawOnboardHud(cv::Mat* bgr, const Detection& strapdown, const Intrinsics& K, const HudInfo& info) {
  DrawDetectionOverlay(bgr, strapdown, K);
  std::vector<std::string> lines;
  if (!info.title.empty()) lines.push_back(info.title);
  lines.push_back(Fmt("t = %.2f s   speed %.1f m/s   distance %.1f m", info.t_s, info.speed_mps, info.distance_m));
  lines.push_back(info.detected ? Fmt("p_bar gimbal  x %+.3f  y %+.3f", info.p_bar_g.x(), info.p_bar_g.y())
                                : std::string("no detection"));
  if (info.has_command)
    lines.push_back(Fmt("cmd v_G  x %+.2f  y %+.2f  z %+.2f m/s  yaw %+.1f deg/s", info.cmd_v_G_mps.x(),
                        info.cmd_v_G_mps.y(), info.cmd_v_G_mps.z(), info.cmd_yaw_rate_radps * 180.0 / M_PI));
  Panel(bgr, lines, true);  // the target sits near the centre and above: keep the top clear
}

void DrawChaseHud(cv::Mat* bgr, const HudInfo& info) {
  std::vector<std::string> lines;
  if (!info.title.empty()) lines.push_back(info.title + " (chase view)");
  lines.push_back(Fmt("t = %.2f s   speed %.1f m/s   distance %.1f m", info.t_s, info.speed_mps, info.distance_m));
  Panel(bgr, lines, false);
}

}  // namespace isim::render
