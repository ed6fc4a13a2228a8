#pragma once
// RenderOptions from the keyword arguments that every render-like binding takes (render,
// compare, capture, scene files), parsed in one place. Callers set what only they know (a
// probe) and then call validate().
#include <string>
#include <vector>

#include "envmap/render/options.h"

namespace envmap::bindings {

/// Throws InvalidArgument (listing the valid names) for an unknown mode, filter or AOV.
inline RenderOptions render_options(const std::string& mode, const std::string& filter, int spp, int threads,
                                    int max_depth, const std::vector<std::string>& aovs = {}) {
  RenderOptions options;
  options.mode = parse_mode(mode);
  options.filter = parse_filter(filter);
  options.spp = spp;
  options.threads = threads;
  options.max_depth = max_depth;
  for (const std::string& name : aovs) options.aovs.add(parse_aov(name));
  return options;
}

}  // namespace envmap::bindings
