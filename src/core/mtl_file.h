#pragma once
// Reading Wavefront MTL material libraries: each `newmtl` with its diffuse colour (`Kd`) and
// diffuse texture (`map_Kd`, resolved against the MTL file's folder). Used only by
// core/mesh_import.h for OBJ files.

#include <filesystem>
#include <vector>

#include "core/mesh_import.h"

namespace vfg {

/// Reads `newmtl NAME`, `Kd r g b` (each in [0, 1]) and `map_Kd FILE` (the rest of the line, so a
/// name may hold spaces; options such as `-s` are refused); everything else is ignored. Throws
/// vfg::Error "MTL:LINE: reason" for a malformed record, a texture file that does not exist (its
/// name as written and the path looked at) or a record before the first `newmtl`.
std::vector<MeshMaterial> ReadMtlFile(const std::filesystem::path& file);

}  // namespace vfg
