#pragma once
// A time series with named columns, kept in memory during a run and written as CSV at the end
// (so that a failed run never leaves half a trace behind).

#include <filesystem>
#include <string>
#include <vector>

namespace vfg::cosim {

class Trace {
 public:
  explicit Trace(std::vector<std::string> columns);

  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows() const { return data_.size() / columns_.size(); }
  /// Index of a column by name (throws vfg::Error if unknown).
  std::size_t Column(const std::string& name) const;
  /// Value at (row, column).
  double at(std::size_t row, std::size_t column) const {
    return data_[row * columns_.size() + column];
  }

  /// Appends a row; `values` must have one entry per column.
  void AddRow(const std::vector<double>& values);

  /// Writes CSV with a header line; numbers with 9 significant digits; NaN as "nan".
  void WriteCsv(const std::filesystem::path& file) const;

 private:
  std::vector<std::string> columns_;
  std::vector<double> data_;
};

}  // namespace vfg::cosim
