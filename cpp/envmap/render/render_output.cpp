#include "envmap/render/render_output.h"

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/image/image_io.h"

namespace envmap {

std::string aov_path(const std::string& path) {
  std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + ".aovs.exr")).string();
}

bool is_integer_aov(Aov aov) { return aov == Aov::Label || aov == Aov::Flags || aov == Aov::ObjectId; }

std::vector<std::string> write_render(const std::string& path, const RenderResult& result,
                                      const std::vector<Aov>& order, const ToneMap& tonemap) {
  std::vector<std::string> written{path};

  // The AOVs present, asked-for order first, then the rest in Aov order, each once.
  std::vector<Aov> present;
  auto add = [&](Aov aov) {
    if (result.aovs[std::size_t(aov)].empty()) return;
    for (Aov p : present) {
      if (p == aov) return;
    }
    present.push_back(aov);
  };
  for (Aov aov : order) add(aov);
  for (int a = 0; a < kAovCount; ++a) add(Aov(a));
  if (present.empty()) {
    write_image(path, result.image, {}, tonemap);
    return written;
  }

  const int width = result.image.width(), height = result.image.height();
  int channels = 0;
  for (Aov aov : present) channels += result.aovs[std::size_t(aov)].channels();
  Image packed(width, height, channels);
  std::vector<std::string> names;
  std::vector<ChannelType> types;
  std::string listed;
  int offset = 0;
  for (Aov a : present) {
    const Image& aov = result.aovs[std::size_t(a)];
    if (aov.width() != width || aov.height() != height) {
      throw InvalidArgument(concat("AOV ", aov_name(a), " is ", aov.width(), "x", aov.height(), ", the image ",
                                   width, "x", height));
    }
    const char* const suffixes[3][3] = {{""}, {".U", ".V"}, {".X", ".Y", ".Z"}};
    for (int c = 0; c < aov.channels(); ++c) {
      names.push_back(concat(aov_name(a), suffixes[aov.channels() - 1][c]));
      types.push_back(is_integer_aov(a) ? ChannelType::Int32 : ChannelType::Float);
    }
    listed += concat(listed.empty() ? "" : ",", aov_name(a));
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        for (int c = 0; c < aov.channels(); ++c) packed.at(x, y, offset + c) = aov.at(x, y, c);
      }
    }
    offset += aov.channels();
  }
  // The AOV file first: its checks (integer values) then fail before anything is written, and
  // the image (3 channels, which every format holds) goes to the same folder.
  written.push_back(aov_path(path));
  write_image(written.back(), packed, names, {}, types, {{kAovOrderAttribute, listed}});
  write_image(path, result.image, {}, tonemap);
  return written;
}

}  // namespace envmap
