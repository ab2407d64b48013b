#include "sim/decomposition_cache.h"

#include <fmt/format.h>
#include <nettle/sha2.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <system_error>
#include <thread>

namespace vfg::sim {
namespace fs = std::filesystem;
namespace {

constexpr char kMagic[] = "vfgrasp convex decomposition 1\n";
constexpr std::size_t kDigestBytes = SHA256_DIGEST_SIZE;

std::string Sha256(const std::string& bytes) {
  sha256_ctx ctx;
  sha256_init(&ctx);
  sha256_update(&ctx, bytes.size(), reinterpret_cast<const std::uint8_t*>(bytes.data()));
  std::string digest(kDigestBytes, '\0');
  sha256_digest(&ctx, kDigestBytes, reinterpret_cast<std::uint8_t*>(digest.data()));
  return digest;
}

template <typename T>
void Put(std::string* out, const T& value) {
  out->append(reinterpret_cast<const char*>(&value), sizeof(T));
}

// Reads values from a byte string; `ok` turns false when one would run past its end.
struct Reader {
  const std::string& bytes;
  std::size_t at = 0;
  bool ok = true;
  template <typename T>
  T Get() {
    T value{};
    if (at + sizeof(T) > bytes.size()) {
      ok = false;
      return value;
    }
    std::memcpy(&value, bytes.data() + at, sizeof(T));
    at += sizeof(T);
    return value;
  }
};

std::string Serialize(const ObjectCollision& c) {
  std::string out(kMagic);
  Put(&out, c.mesh_volume);
  Put(&out, c.hull_volume);
  Put(&out, static_cast<std::uint64_t>(c.pieces.size()));
  for (const ConvexPiece& piece : c.pieces) {
    Put(&out, static_cast<std::uint64_t>(piece.points.size()));
    for (const Eigen::Vector3d& p : piece.points)
      for (int i = 0; i < 3; ++i) Put(&out, p[i]);
  }
  return out + Sha256(out);
}

// The decomposition in `bytes`, or nothing if they are cut off, altered or of another format.
std::optional<ObjectCollision> Deserialize(const std::string& bytes) {
  const std::size_t magic = sizeof(kMagic) - 1;
  if (bytes.size() < magic + kDigestBytes || bytes.compare(0, magic, kMagic) != 0) return {};
  const std::string body = bytes.substr(0, bytes.size() - kDigestBytes);
  if (Sha256(body) != bytes.substr(body.size())) return {};
  Reader in{body, magic};
  ObjectCollision c;
  c.convex = false;
  c.mesh_volume = in.Get<double>();
  c.hull_volume = in.Get<double>();
  const auto pieces = in.Get<std::uint64_t>();
  for (std::uint64_t k = 0; in.ok && k < pieces && in.at < body.size(); ++k) {
    const auto n = in.Get<std::uint64_t>();
    ConvexPiece piece;
    for (std::uint64_t i = 0; in.ok && i < n; ++i) {
      Eigen::Vector3d p;
      for (int j = 0; j < 3; ++j) p[j] = in.Get<double>();
      piece.points.push_back(p);
    }
    c.pieces.push_back(std::move(piece));
  }
  if (!in.ok || in.at != body.size() || c.pieces.size() != pieces || c.pieces.empty()) return {};
  return c;
}

std::optional<std::string> ReadAll(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return {};
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// Writes through a temporary file unique to this process and thread, renamed over `file`.
void StoreAtomically(const fs::path& file, const std::string& bytes) {
  std::error_code ec;
  fs::create_directories(file.parent_path(), ec);
  const fs::path tmp =
      file.parent_path() / fmt::format(".{}.tmp-{}-{}", file.filename().string(), ::getpid(),
                                       std::hash<std::thread::id>{}(std::this_thread::get_id()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << bytes;
    out.close();
    if (!out) {
      fs::remove(tmp, ec);
      return;
    }
  }
  fs::rename(tmp, file, ec);
  if (ec) fs::remove(tmp, ec);
}

}  // namespace

fs::path DefaultDecompositionCacheDir() {
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  if (xdg != nullptr && fs::path(xdg).is_absolute()) return fs::path(xdg) / "vfgrasp";
  const char* home = std::getenv("HOME");
  return fs::path(home != nullptr ? home : "/tmp") / ".cache" / "vfgrasp";
}

std::string DecompositionKey(const model::TriangleMesh& mesh, const DecompositionParams& params) {
  std::string bytes(kMagic);
  Put(&bytes, params.concavity);
  Put(&bytes, params.min_pieces);
  Put(&bytes, params.max_vertices_per_hull);
  Put(&bytes, static_cast<std::uint64_t>(mesh.vertices.size()));
  for (const Eigen::Vector3d& v : mesh.vertices)
    for (int i = 0; i < 3; ++i) Put(&bytes, v[i]);
  for (const auto& t : mesh.triangles)
    for (int i : t) Put(&bytes, i);
  std::string hex;
  for (unsigned char b : Sha256(bytes)) hex += fmt::format("{:02x}", b);
  return hex;
}

ObjectCollision CachedObjectCollision(const model::TriangleMesh& mesh,
                                      const DecompositionParams& params, const fs::path& cache_dir,
                                      CollisionSource* source) {
  CollisionSource ignored;
  if (source == nullptr) source = &ignored;
  if (IsConvexMesh(mesh)) {
    *source = CollisionSource::kConvex;
    return ComputeObjectCollision(mesh, params);
  }
  const fs::path file = cache_dir / ("decomposition-" + DecompositionKey(mesh, params) + ".bin");
  if (const std::optional<std::string> bytes = ReadAll(file)) {
    if (std::optional<ObjectCollision> cached = Deserialize(*bytes)) {
      *source = CollisionSource::kCache;
      return *std::move(cached);
    }
  }
  ObjectCollision computed = ComputeObjectCollision(mesh, params);
  StoreAtomically(file, Serialize(computed));
  *source = CollisionSource::kComputed;
  return computed;
}

}  // namespace vfg::sim
