#include "dataset/image_writer.h"

#include <fmt/format.h>

#include <opencv2/imgcodecs.hpp>

#include "core/error.h"

namespace vfg::dataset {

std::vector<int> PngParams(int png_compression) {
  // Without IMWRITE_PNG_COMPRESSION OpenCV uses the SUB filter and zlib level 1.
  if (png_compression < 0) return {cv::IMWRITE_PNG_STRATEGY, cv::IMWRITE_PNG_STRATEGY_RLE};
  return {cv::IMWRITE_PNG_COMPRESSION, png_compression, cv::IMWRITE_PNG_STRATEGY,
          cv::IMWRITE_PNG_STRATEGY_DEFAULT};
}

ImageWriter::ImageWriter(std::vector<int> png_params, int slots)
    : params_(std::move(png_params)), slots_(static_cast<std::size_t>(std::max(1, slots))) {
  for (int i = 0; i < static_cast<int>(slots_.size()); ++i) free_.push_back(i);
  thread_ = std::thread(&ImageWriter::Run, this);
}

ImageWriter::~ImageWriter() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return ready_.empty() && busy_ == 0; });
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void ImageWriter::ThrowIfFailed() {
  if (error_) std::rethrow_exception(error_);
}

void ImageWriter::Submit(
    const std::vector<std::pair<std::filesystem::path, const cv::Mat*>>& files) {
  int index = -1;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return !free_.empty() || error_; });
    ThrowIfFailed();
    index = free_.front();
    free_.pop_front();
  }
  // The slot is this thread's until it is queued.
  Slot& slot = slots_[static_cast<std::size_t>(index)];
  slot.paths.resize(files.size());
  slot.images.resize(files.size());
  for (std::size_t i = 0; i < files.size(); ++i) {
    slot.paths[i] = files[i].first;
    files[i].second->copyTo(slot.images[i]);
  }
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    ready_.push_back(index);
  }
  changed_.notify_all();
}

void ImageWriter::Flush() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return (ready_.empty() && busy_ == 0) || error_; });
  ThrowIfFailed();
}

void ImageWriter::Run() {
  while (true) {
    int index = -1;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return !ready_.empty() || stop_; });
      if (ready_.empty()) return;  // stopping with nothing left
      index = ready_.front();
      ready_.pop_front();
      ++busy_;
    }
    Slot& slot = slots_[static_cast<std::size_t>(index)];
    std::exception_ptr failure;
    for (std::size_t i = 0; i < slot.paths.size() && !failure; ++i) {
      try {
        if (!cv::imwrite(slot.paths[i].string(), slot.images[i], params_))
          throw vfg::Error(fmt::format("cannot write '{}'", slot.paths[i].string()));
      } catch (const cv::Exception& e) {
        failure = std::make_exception_ptr(
            vfg::Error(fmt::format("cannot write '{}': {}", slot.paths[i].string(), e.what())));
      } catch (...) {
        failure = std::current_exception();
      }
    }
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (failure && !error_) error_ = failure;
      --busy_;
      free_.push_back(index);
    }
    changed_.notify_all();
  }
}

}  // namespace vfg::dataset
