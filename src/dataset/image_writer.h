#pragma once
// PNG files written by a thread of their own, so that encoding overlaps the simulation of the
// next frames. Each submitted frame's images are copied into one of a few preallocated slots
// (no allocation once the slots have their size); Submit blocks while every slot is busy. A
// file's bytes depend only on its image and the fixed encoder settings.

#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <opencv2/core.hpp>
#include <thread>
#include <utility>
#include <vector>

namespace vfg::dataset {

/// cv::imwrite parameters for PNGs, stated in full so that the encoder's settings never depend
/// on OpenCV's defaults: -1 = the fast path (SUB filter, zlib level 1, RLE strategy), 0-9 = that
/// zlib level with libpng's adaptive filters and the default strategy.
std::vector<int> PngParams(int png_compression);

class ImageWriter {
 public:
  /// `png_params`: cv::imwrite's parameters; `slots`: frames that may wait or be in encoding.
  explicit ImageWriter(std::vector<int> png_params, int slots = 3);
  /// Waits for the queued files (a write error is dropped here: call Flush to see it).
  ~ImageWriter();
  ImageWriter(const ImageWriter&) = delete;
  ImageWriter& operator=(const ImageWriter&) = delete;

  /// Queues one frame's files (paths and images, copied). Throws vfg::Error if an earlier write
  /// failed.
  void Submit(const std::vector<std::pair<std::filesystem::path, const cv::Mat*>>& files);
  /// Returns when every queued file is written; throws vfg::Error if a write failed.
  void Flush();

 private:
  struct Slot {
    std::vector<std::filesystem::path> paths;
    std::vector<cv::Mat> images;
  };
  void Run();
  void ThrowIfFailed();

  std::vector<int> params_;
  std::vector<Slot> slots_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<int> free_, ready_;
  int busy_ = 0;  // slots being encoded
  bool stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace vfg::dataset
