#include "envmap/render/path_label.h"

#include "envmap/core/enum_names.h"

namespace envmap {
namespace {

constexpr detail::NameTable<Label, kLabelCount> kLabels = {{"background", Label::Background},
                                                           {"agree", Label::Agree},
                                                           {"self", Label::Self},
                                                           {"inter", Label::Inter},
                                                           {"parallax", Label::Parallax},
                                                           {"refraction", Label::Refraction},
                                                           {"tir", Label::Tir},
                                                           {"depth", Label::Depth}};

}  // namespace

const char* label_name(Label label) { return detail::name_of(kLabels, label); }
Label parse_label(const std::string& name) { return detail::parse_name(kLabels, name, "path label"); }

}  // namespace envmap
