#include "cosim/trace.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "support/paper_fixture.h"

namespace vfg::cosim {
namespace {

TEST(Trace, WritesHeaderAndRowsAndRejectsWrongWidth) {
  Trace t({"t", "x"});
  t.AddRow({0.0, 1.5});
  t.AddRow({0.001, std::nan("")});
  EXPECT_THROW(t.AddRow({1.0}), vfg::Error);
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.Column("x"), 1u);
  const auto file = testing::FreshDir("trace") / "t.csv";
  t.WriteCsv(file);
  EXPECT_EQ(testing::ReadFile(file), "t,x\n0,1.5\n0.001,nan\n");
}

}  // namespace
}  // namespace vfg::cosim
