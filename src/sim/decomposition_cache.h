#pragma once
// Convex decompositions kept between runs: a non-convex mesh's pieces are stored under
// $XDG_CACHE_HOME/vfgrasp (default ~/.cache/vfgrasp), one file per mesh, named by the SHA-256 of
// the mesh's vertex and triangle bytes and the decomposition's parameters. A file that is cut
// off or altered (its own SHA-256 does not match) is ignored and recomputed; files are written
// through a temporary file renamed over the name, so a reader never sees half of one.

#include <filesystem>
#include <string>

#include "model/mesh.h"
#include "sim/convex_decomposition.h"

namespace vfg::sim {

/// $XDG_CACHE_HOME/vfgrasp if XDG_CACHE_HOME is set and absolute, else $HOME/.cache/vfgrasp.
std::filesystem::path DefaultDecompositionCacheDir();

/// Hex SHA-256 of the mesh's content and the parameters (the cache file's key).
std::string DecompositionKey(const model::TriangleMesh& mesh, const DecompositionParams& params);

/// Where CachedObjectCollision's result came from.
enum class CollisionSource { kConvex, kCache, kComputed };

/// ComputeObjectCollision, through the cache in `cache_dir` for a non-convex mesh (a convex
/// mesh is its own hull and is not stored). A cache folder that cannot be written is no error:
/// the pieces are computed again next time.
ObjectCollision CachedObjectCollision(const model::TriangleMesh& mesh,
                                      const DecompositionParams& params,
                                      const std::filesystem::path& cache_dir,
                                      CollisionSource* source = nullptr);

}  // namespace vfg::sim
