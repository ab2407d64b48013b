#include "camera/tag_family.h"

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <fmt/format.h>

#include <memory>

#include "core/error.h"

namespace vfg::cam {
namespace {

struct FamilyDeleter {
  void operator()(apriltag_family_t* f) const { tag36h11_destroy(f); }
};

const apriltag_family_t& Family() {
  static const std::unique_ptr<apriltag_family_t, FamilyDeleter> family(tag36h11_create());
  return *family;
}

}  // namespace

int TagFamily36h11Size() { return static_cast<int>(Family().ncodes); }
int TagBlackWidthCells() { return Family().width_at_border; }
int TagTotalWidthCells() { return Family().total_width; }

cv::Mat TagPattern36h11(int id) {
  const apriltag_family_t& f = Family();
  if (id < 0 || id >= static_cast<int>(f.ncodes))
    throw vfg::Error(fmt::format("tag id {} is not in tag36h11 (0..{})", id, f.ncodes - 1));
  // Black everywhere, then the white quiet-zone ring just outside the black border.
  cv::Mat img(f.total_width, f.total_width, CV_8UC1, cv::Scalar(0));
  const int white_width = f.width_at_border + (f.reversed_border ? 0 : 2);
  const int white_start = (f.total_width - white_width) / 2;
  for (int i = 0; i < white_width; ++i) {
    img.at<uchar>(white_start, white_start + i) = 255;
    img.at<uchar>(white_start + white_width - 1, white_start + i) = 255;
    img.at<uchar>(white_start + i, white_start) = 255;
    img.at<uchar>(white_start + i, white_start + white_width - 1) = 255;
  }
  // Code bits, most significant first, at the family's bit positions inside the black border.
  const int border_start = (f.total_width - f.width_at_border) / 2;
  const std::uint64_t code = f.codes[id];
  for (std::uint32_t i = 0; i < f.nbits; ++i) {
    if (code & (std::uint64_t{1} << (f.nbits - i - 1)))
      img.at<uchar>(static_cast<int>(f.bit_y[i]) + border_start,
                    static_cast<int>(f.bit_x[i]) + border_start) = 255;
  }
  return img;
}

}  // namespace vfg::cam
