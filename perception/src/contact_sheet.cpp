#include "isim/perception/contact_sheet.hpp"

#include <algorithm>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace isim::perception {

cv::Rect DrawCaption(cv::Mat* image, const std::string& text) {
  constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
  constexpr double kScale = 0.4;
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, kScale, 1, &baseline);
  const cv::Point origin(4, 14);  // the text's baseline starts here
  const cv::Rect box = cv::Rect(origin.x - 3, origin.y - size.height - 3, size.width + 6, size.height + baseline + 5) &
                       cv::Rect(0, 0, image->cols, image->rows);
  if (box.area() > 0) {
    cv::Mat roi = (*image)(box);
    roi.convertTo(roi, -1, 0.35, 0.0);  // 65 % black over the picture
  }
  cv::putText(*image, text, origin, kFont, kScale, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return box;
}

cv::Mat Thumbnail(const cv::Mat& frame, const render::TargetLabel& l, int index) {
  cv::Mat t = frame.clone(), thumb;
  const Eigen::Vector4d b = l.labelled ? l.bbox_px : l.ellipse_bbox_px;
  if (l.in_front && (l.labelled || l.in_image_fraction > 0.0)) {
    const cv::Scalar colour = l.labelled ? cv::Scalar(40, 230, 40) : cv::Scalar(0, 140, 255);
    const int pad = std::max(2, t.cols / 160);
    cv::rectangle(t, cv::Point(int(b(0) + 0.5) - pad, int(b(1) + 0.5) - pad),
                  cv::Point(int(b(2) + 0.5) + pad, int(b(3) + 0.5) + pad), colour, std::max(1, t.cols / 320));
  }
  cv::resize(t, thumb, cv::Size(320, 320 * t.rows / t.cols), 0, 0, cv::INTER_AREA);
  char text[64];
  std::snprintf(text, sizeof text, "#%d %.1f m%s", index, l.distance_m, l.labelled ? "" : " (no label)");
  DrawCaption(&thumb, text);
  return thumb;
}

cv::Mat ContactSheet(const std::vector<cv::Mat>& thumbs) {
  if (thumbs.empty()) return {};
  const int cols = std::min<int>(6, thumbs.size());
  const int rows = (static_cast<int>(thumbs.size()) + cols - 1) / cols;
  const int tw = thumbs[0].cols, th = thumbs[0].rows;
  cv::Mat sheet(rows * (th + 4) + 4, cols * (tw + 4) + 4, CV_8UC3, cv::Scalar(30, 30, 30));
  for (std::size_t i = 0; i < thumbs.size(); ++i)
    thumbs[i].copyTo(sheet(cv::Rect(4 + (i % cols) * (tw + 4), 4 + (i / cols) * (th + 4), tw, th)));
  return sheet;
}

}  // namespace isim::perception
