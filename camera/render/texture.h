#pragma once
// Diffuse texture images of materials (a mesh file's map_Kd): read once, shared by every shape
// that shows them; the renderer uploads each once (mipmapped) and recognises it by identity.

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

namespace vfg::cam {

/// The largest side of a texture image [px].
inline constexpr int kMaxTextureSide = 8192;

/// A texture image, immutable once shared.
struct Texture {
  cv::Mat bgr;       ///< CV_8UC3, B, G, R; row 0 is the image's top (texture coordinate v = 1)
  std::string name;  ///< for messages (the file it came from)
};

/// Reads an image file (PNG, JPEG, ... as OpenCV reads them; alpha dropped, 16-bit scaled to 8).
/// Throws vfg::Error "FILE: reason" for a file that is not an image or a side over
/// kMaxTextureSide.
std::shared_ptr<const Texture> LoadTexture(const std::filesystem::path& file);

/// A texture from an image in memory (CV_8UC3); throws vfg::Error for another type, an empty
/// image or a side over kMaxTextureSide.
std::shared_ptr<const Texture> MakeTexture(cv::Mat bgr, std::string name);

}  // namespace vfg::cam
