// The object's collision geometry: convexity, HACD's pieces of an L-bracket, their quality, and
// the cache that keeps them (content-addressed, corrupt files recomputed).

#include "sim/convex_decomposition.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "l_bracket.h"
#include "sim/decomposition_cache.h"
#include "support/paper_fixture.h"
#include "support/temp_dirs.h"

namespace vfg::sim {
namespace {
namespace fs = std::filesystem;

bool SamePieces(const ObjectCollision& a, const ObjectCollision& b) {
  if (a.pieces.size() != b.pieces.size()) return false;
  for (std::size_t k = 0; k < a.pieces.size(); ++k)
    if (a.pieces[k].points != b.pieces[k].points) return false;
  return true;
}

TEST(ConvexDecomposition, ConvexMeshesAreTheirOwnHull) {
  for (const model::TriangleMesh& mesh :
       {testing::PaperPrism().mesh, testing::LBracketObject(/*hull=*/true).mesh}) {
    const ObjectCollision c = ComputeObjectCollision(mesh);
    EXPECT_TRUE(c.convex);
    ASSERT_EQ(c.pieces.size(), 1u);
    EXPECT_EQ(c.pieces[0].points, mesh.vertices);
    EXPECT_EQ(c.VolumeRatio(), 1.0);
  }
  // Bullet's hull of the bracket: (60^2 - 50^2 / 2) mm^2 x 80 mm = 1.88e-4 m^3.
  EXPECT_NEAR(ConvexHullVolume(testing::LBracketObject().mesh.vertices), 1.88e-4, 1e-15);
  EXPECT_FALSE(IsConvexMesh(testing::LBracketObject().mesh));
}

TEST(ConvexDecomposition, LBracketSplitsIntoPiecesThatFitIt) {
  const model::TriangleMesh mesh = testing::LBracketObject().mesh;
  const ObjectCollision c = ComputeObjectCollision(mesh);
  std::printf("L-bracket: %s\n", DescribeCollision(c).c_str());
  EXPECT_FALSE(c.convex);
  EXPECT_GE(c.pieces.size(), 2u);
  // Volume: 2 legs of 60 x 10 x 80 mm less their shared 10 x 10 x 80 mm.
  EXPECT_NEAR(c.mesh_volume, 8.8e-5, 1e-12);
  // The hull of the whole bracket is 1.98 times its volume; the pieces fit it closely.
  EXPECT_GT(c.VolumeRatio(), 0.999);  // HACD's hulls of at most 64 points may cut a corner
  EXPECT_LT(c.VolumeRatio(), 1.05);
  EXPECT_TRUE(SamePieces(c, ComputeObjectCollision(mesh)));  // deterministic
}

class DecompositionCache : public ::testing::Test {
 protected:
  fs::path dir = testing::TempPath("vfg_decomposition_cache_" + std::to_string(::getpid()));
  model::TriangleMesh mesh = testing::LBracketObject().mesh;
  fs::path File() const { return dir / ("decomposition-" + DecompositionKey(mesh, {}) + ".bin"); }
  ObjectCollision Get(CollisionSource* source) const {
    return CachedObjectCollision(mesh, {}, dir, source);
  }
};

TEST_F(DecompositionCache, StoresOnceAndReadsBackTheSamePieces) {
  CollisionSource source;
  const ObjectCollision first = Get(&source);
  EXPECT_EQ(source, CollisionSource::kComputed);
  ASSERT_TRUE(fs::exists(File()));
  const ObjectCollision second = Get(&source);
  EXPECT_EQ(source, CollisionSource::kCache);
  EXPECT_TRUE(SamePieces(first, second));
  EXPECT_EQ(first.hull_volume, second.hull_volume);
  // Nothing but the one file (no temporary left); a convex mesh is not stored.
  CachedObjectCollision(testing::PaperPrism().mesh, {}, dir, &source);
  EXPECT_EQ(source, CollisionSource::kConvex);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST_F(DecompositionCache, CutOffOrAlteredFilesAreRecomputed) {
  CollisionSource source;
  const ObjectCollision first = Get(&source);
  const auto size = fs::file_size(File());
  fs::resize_file(File(), size / 2);
  EXPECT_TRUE(SamePieces(first, Get(&source)));
  EXPECT_EQ(source, CollisionSource::kComputed);
  EXPECT_EQ(fs::file_size(File()), size);  // rewritten whole
  {
    std::fstream f(File(), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size / 2));
    f.put('\x5a');
  }
  EXPECT_TRUE(SamePieces(first, Get(&source)));
  EXPECT_EQ(source, CollisionSource::kComputed);
  Get(&source);
  EXPECT_EQ(source, CollisionSource::kCache);
}

TEST_F(DecompositionCache, KeyDependsOnTheMeshAndTheParameters) {
  DecompositionParams other;
  other.concavity *= 2;
  EXPECT_NE(DecompositionKey(mesh, {}), DecompositionKey(mesh, other));
  model::TriangleMesh moved = mesh;
  moved.vertices[0].x() += 1e-12;
  EXPECT_NE(DecompositionKey(mesh, {}), DecompositionKey(moved, {}));
  EXPECT_EQ(DecompositionKey(mesh, {}).size(), 64u);
}

TEST(DecompositionCacheDir, FollowsXdgCacheHome) {
  ASSERT_EQ(::setenv("XDG_CACHE_HOME", "/some/cache", 1), 0);
  EXPECT_EQ(DefaultDecompositionCacheDir(), fs::path("/some/cache/vfgrasp"));
  ASSERT_EQ(::setenv("XDG_CACHE_HOME", "relative", 1), 0);  // ignored, as the spec says
  ASSERT_EQ(::setenv("HOME", "/home/someone", 1), 0);
  EXPECT_EQ(DefaultDecompositionCacheDir(), fs::path("/home/someone/.cache/vfgrasp"));
  ::unsetenv("XDG_CACHE_HOME");
}

}  // namespace
}  // namespace vfg::sim
