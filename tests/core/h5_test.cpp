// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <filesystem>

#include "dem/error.hpp"
#include "dem/io/h5.hpp"

namespace fs = std::filesystem;

TEST(H5, RoundTripsAttributesAndDatasetsThroughAtomicPath) {
  const fs::path dir = fs::temp_directory_path() / "demcal_h5_test";
  fs::create_directories(dir);
  const fs::path target = dir / "out.h5";
  fs::remove(target);
  {
    dem::h5::AtomicPath out(target);
    {
      auto f = dem::h5::create_file(out.tmp());
      dem::h5::write_attr(f.id(), "schema", "demcal/test");
      dem::h5::write_attr(f.id(), "x", 2.5);
      auto g = dem::h5::create_group(f.id(), "curve");
      const std::vector<double> v{1, 2, 3};
      dem::h5::write_vector(g.id(), "stress", v, "Pa");
    }
    EXPECT_FALSE(fs::exists(target));
    out.commit();
  }
  ASSERT_TRUE(fs::exists(target));
  auto f = dem::h5::open_file(target);
  EXPECT_EQ(dem::h5::read_attr_string(f.id(), "schema"), "demcal/test");
  EXPECT_DOUBLE_EQ(dem::h5::read_attr_double(f.id(), "x"), 2.5);
  auto g = dem::h5::open_group(f.id(), "curve");
  EXPECT_EQ(dem::h5::read_vector(g.id(), "stress"), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(dem::h5::read_attr_string(dem::h5::open_file(target).id(), "schema"), "demcal/test");
}

TEST(H5, UncommittedOutputLeavesNothing) {
  const fs::path dir = fs::temp_directory_path() / "demcal_h5_test2";
  fs::create_directories(dir);
  const fs::path target = dir / "never.h5";
  fs::remove(target);
  fs::path tmp;
  {
    dem::h5::AtomicPath out(target);
    tmp = out.tmp();
    auto f = dem::h5::create_file(out.tmp());
  }
  EXPECT_FALSE(fs::exists(target));
  EXPECT_FALSE(fs::exists(tmp));
}

TEST(H5, UnwritableFolderIsAnInputError) {
  EXPECT_THROW(dem::h5::AtomicPath("/nonexistent_dir_demcal/out.h5"), dem::InputError);
}
