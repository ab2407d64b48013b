#pragma once
// A tag layout written as the YAML file LoadTagLayout reads (camera/tag_layout.h), e.g. one that
// `tags: auto` placed, for a user to edit by hand. Numbers keep every digit (shortest form that
// reads back to the same double).

#include <filesystem>
#include <string>

#include "camera/tag_layout.h"

namespace vfg::cam {

/// The layout's YAML text; `comment` (may be empty or several lines) heads it as # lines.
std::string TagLayoutYaml(const TagLayout& layout, const std::string& comment = "");

/// Writes TagLayoutYaml to `file`; throws vfg::Error naming the file when it cannot.
void WriteTagLayoutYaml(const TagLayout& layout, const std::filesystem::path& file,
                        const std::string& comment = "");

}  // namespace vfg::cam
