#pragma once
// AprilTag family tables as images: the printed pattern of a tag, drawn from the apriltag
// library's own family data (no image files). The apriltag C API stays out of this header.

#include <opencv2/core.hpp>

namespace vfg::cam {

/// Printed image of tag36h11 code `id`: total_width x total_width (10 x 10) cells, one pixel per
/// cell, 0 = black, 255 = white, row 0 at the top. The outer ring is the white quiet zone, the next
/// ring the black border (its outer corners are the detected corners), the inner 6 x 6 the code.
/// Throws vfg::Error for an id outside the family.
cv::Mat TagPattern36h11(int id);

/// Number of codes in tag36h11.
int TagFamily36h11Size();

/// Cells per side of the black square (8 for tag36h11) and of the whole pattern (10).
int TagBlackWidthCells();
int TagTotalWidthCells();

}  // namespace vfg::cam
