// Image's constructors: the filled one and for_overwrite (pixels left unset) take the same sizes
// and refuse the same bad ones.
#include "envmap/image/image.h"

#include <gtest/gtest.h>

#include <array>

#include "envmap/core/error.h"

namespace envmap {
namespace {

TEST(Image, ForOverwriteHasTheSizeOfAFilledImage) {
  const Image filled(5, 3, 4, 0.5f);
  const Image unset = Image::for_overwrite(5, 3, 4);
  EXPECT_EQ(unset.width(), 5);
  EXPECT_EQ(unset.height(), 3);
  EXPECT_EQ(unset.channels(), 4);
  EXPECT_EQ(unset.size(), filled.size());
  EXPECT_EQ(filled.at(4, 2, 3), 0.5f);
}

TEST(Image, ForOverwriteRefusesWhatTheConstructorRefuses) {
  for (const auto& [w, h, c] : {std::array<int, 3>{0, 1, 1}, {1, -2, 1}, {1, 1, 0}, {1 << 30, 1 << 30, 4}}) {
    EXPECT_THROW(Image(w, h, c), InvalidArgument) << w << " " << h << " " << c;
    EXPECT_THROW(Image::for_overwrite(w, h, c), InvalidArgument) << w << " " << h << " " << c;
  }
}

}  // namespace
}  // namespace envmap
