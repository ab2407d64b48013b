#include "camera/render/texture.h"

#include <fmt/format.h>

#include <opencv2/imgcodecs.hpp>

#include "core/error.h"

namespace vfg::cam {

std::shared_ptr<const Texture> MakeTexture(cv::Mat bgr, std::string name) {
  if (bgr.empty() || bgr.type() != CV_8UC3)
    throw vfg::Error(fmt::format("{}: a texture must be a non-empty 8-bit 3-channel image", name));
  if (bgr.cols > kMaxTextureSide || bgr.rows > kMaxTextureSide)
    throw vfg::Error(fmt::format("{}: texture {}x{} exceeds the largest side, {} px", name,
                                 bgr.cols, bgr.rows, kMaxTextureSide));
  return std::make_shared<const Texture>(Texture{bgr.isContinuous() ? bgr : bgr.clone(), name});
}

std::shared_ptr<const Texture> LoadTexture(const std::filesystem::path& file) {
  cv::Mat bgr;
  try {
    bgr = cv::imread(file.string(), cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    throw vfg::Error(fmt::format("{}: cannot be read as an image ({})", file.string(), e.what()));
  }
  if (bgr.empty())
    throw vfg::Error(
        fmt::format("{}: cannot be read as an image (missing, unreadable or not an "
                    "image format OpenCV reads)",
                    file.string()));
  return MakeTexture(std::move(bgr), file.string());
}

}  // namespace vfg::cam
