#include "cosim/trace.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>

#include "core/error.h"
#include "core/files.h"

namespace vfg::cosim {

Trace::Trace(std::vector<std::string> columns) : columns_(std::move(columns)) {}

std::size_t Trace::Column(const std::string& name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i] == name) return i;
  throw vfg::Error(fmt::format("trace has no column '{}'", name));
}

void Trace::AddRow(const std::vector<double>& values) {
  if (values.size() != columns_.size())
    throw vfg::Error(
        fmt::format("trace row has {} values for {} columns", values.size(), columns_.size()));
  data_.insert(data_.end(), values.begin(), values.end());
}

void Trace::WriteCsv(const std::filesystem::path& file) const {
  std::ofstream out(file);
  if (!out) throw vfg::Error(vfg::WriteFailure(file));
  for (std::size_t c = 0; c < columns_.size(); ++c) out << (c ? "," : "") << columns_[c];
  out << '\n';
  fmt::memory_buffer line;
  for (std::size_t r = 0; r < rows(); ++r) {
    line.clear();
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      const double v = at(r, c);
      if (c) line.push_back(',');
      if (std::isnan(v))
        fmt::format_to(std::back_inserter(line), "nan");
      else
        fmt::format_to(std::back_inserter(line), "{:.9g}", v);
    }
    line.push_back('\n');
    out.write(line.data(), static_cast<std::streamsize>(line.size()));
  }
  out.close();
  if (!out) throw vfg::Error(vfg::WriteFailure(file));
}

}  // namespace vfg::cosim
