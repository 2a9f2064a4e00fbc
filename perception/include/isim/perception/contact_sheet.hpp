// The dataset's contact_sheet.png: thumbnails of the first frames, each with its label's box and
// a caption (index, distance, "(no label)"), in rows of six.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "isim/render/labels.hpp"

namespace isim::perception {

// `frame` (BGR) 320 px wide with the label's box (green) or, for a balloon in view but hidden or
// cut below the label threshold, its whole ellipse's box (orange), and the caption of frame `index`.
cv::Mat Thumbnail(const cv::Mat& frame, const render::TargetLabel& label, int index);

// White text on a dark translucent box in the top-left corner of `image` (BGR): readable on any
// sky, white ones too. Returns the box drawn.
cv::Rect DrawCaption(cv::Mat* image, const std::string& text);

// The thumbnails (all the same size) in rows of six on a dark background; empty for none.
cv::Mat ContactSheet(const std::vector<cv::Mat>& thumbs);

}  // namespace isim::perception
