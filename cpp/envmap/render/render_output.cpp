#include "envmap/render/render_output.h"

#include <cstddef>
#include <filesystem>

#include "envmap/image/image_io.h"

namespace envmap {

std::string aov_path(const std::string& path) {
  std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + ".aovs.exr")).string();
}

std::vector<std::string> write_render(const std::string& path, const RenderResult& result) {
  write_image(path, result.image);
  std::vector<std::string> written{path};
  int channels = 0;
  for (const Image& aov : result.aovs) channels += aov.empty() ? 0 : aov.channels();
  if (channels == 0) return written;

  const int width = result.image.width(), height = result.image.height();
  Image packed(width, height, channels);
  std::vector<std::string> names;
  int offset = 0;
  for (int a = 0; a < kAovCount; ++a) {
    const Image& aov = result.aovs[std::size_t(a)];
    if (aov.empty()) continue;
    if (aov.width() != width || aov.height() != height) {
      throw InvalidArgument(concat("AOV ", aov_name(Aov(a)), " is ", aov.width(), "x", aov.height(),
                                   ", the image ", width, "x", height));
    }
    const char* const suffixes[3][3] = {{""}, {".U", ".V"}, {".X", ".Y", ".Z"}};
    for (int c = 0; c < aov.channels(); ++c)
      names.push_back(concat(aov_name(Aov(a)), suffixes[aov.channels() - 1][c]));
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        for (int c = 0; c < aov.channels(); ++c) packed.at(x, y, offset + c) = aov.at(x, y, c);
      }
    }
    offset += aov.channels();
  }
  written.push_back(aov_path(path));
  write_image(written.back(), packed, names);
  return written;
}

}  // namespace envmap
