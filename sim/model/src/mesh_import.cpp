// Mesh files for the URDF importer: resolving a URDF mesh name, converting the file to a
// binary STL in memory through assimp, one asset per file and scale.
#include "mesh_import.hpp"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cctype>
#include <optional>
#include <utility>

#include "import_text.hpp"
#include "trajsim/io/xml_escape.hpp"

namespace trajsim::sim::detail {
namespace {

namespace fs = std::filesystem;

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

void put_float(std::vector<std::uint8_t>& out, float v) { put_u32(out, std::bit_cast<std::uint32_t>(v)); }

}  // namespace

// the candidate files a URDF mesh name may refer to, best first
std::vector<fs::path> mesh_candidates(const std::string& uri, const fs::path& base_dir) {
  const std::string package = "package://";
  const std::string file = "file://";
  if (uri.rfind(package, 0) == 0) {
    const std::string rest = uri.substr(package.size());
    const auto slash = rest.find('/');
    const std::string pkg = rest.substr(0, slash);
    const fs::path rel = slash == std::string::npos ? fs::path() : fs::path(rest.substr(slash + 1));
    std::vector<fs::path> out;
    // nearest directory named after the package
    for (fs::path dir = fs::absolute(base_dir); !dir.empty(); dir = dir.parent_path()) {
      if (dir.filename() == pkg) {
        out.push_back(dir / rel);
        break;
      }
      if (dir == dir.parent_path()) break;
    }
    out.push_back(base_dir / rel);
    out.push_back(base_dir / ".." / rel);
    return out;
  }
  if (uri.rfind(file, 0) == 0) return {fs::path(uri.substr(file.size()))};
  const fs::path p(uri);
  return {p.is_absolute() ? p : base_dir / p};
}

// every triangle of a mesh file, node transforms and `scale` applied, as a binary STL
Result<std::vector<std::uint8_t>> mesh_to_binary_stl(const fs::path& file, const Eigen::Vector3d& scale) {
  Assimp::Importer importer;
  // ROS tools read Collada Z-up data as is; keep its unit scaling
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_PreTransformVertices);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    std::string reason = importer.GetErrorString();
    return Error{"assimp cannot read it" + (reason.empty() ? std::string() : ": " + reason)};
  }

  // collect triangles (points and lines are dropped)
  std::vector<std::array<Eigen::Vector3f, 3>> triangles;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      std::array<Eigen::Vector3f, 3> t;
      for (int k = 0; k < 3; ++k) {
        const aiVector3D& v = mesh->mVertices[face.mIndices[k]];
        t[k] = Eigen::Vector3f(static_cast<float>(v.x * scale.x()), static_cast<float>(v.y * scale.y()),
                               static_cast<float>(v.z * scale.z()));
        // MuJoCo would refuse it later, naming only the converted asset: name the vertex here
        if (!t[k].allFinite()) {
          char text[96];
          std::snprintf(text, sizeof text, "(%g, %g, %g)", static_cast<double>(v.x), static_cast<double>(v.y),
                        static_cast<double>(v.z));
          return Error{"vertex " + std::to_string(face.mIndices[k]) + " of mesh " + std::to_string(m) + " is " + text +
                       ", not finite" +
                       (std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)
                            ? std::string(" once scaled (a float overflows)")
                            : std::string())};
        }
      }
      // a mirroring scale flips the winding; restore outward normals
      if (scale.prod() < 0.0) std::swap(t[1], t[2]);
      triangles.push_back(t);
    }
  }
  if (triangles.empty()) return Error{"contains no triangles"};

  // binary STL: 80-byte header, count, then normal + 3 vertices + 2 spare bytes per triangle
  std::vector<std::uint8_t> out;
  out.reserve(84 + 50 * triangles.size());
  std::string header = "trajsim: converted from " + file.filename().string();
  header.resize(80, ' ');
  out.insert(out.end(), header.begin(), header.end());
  put_u32(out, static_cast<std::uint32_t>(triangles.size()));
  for (const auto& t : triangles) {
    Eigen::Vector3f n = (t[1] - t[0]).cross(t[2] - t[0]);
    if (n.norm() > 0.0f) n.normalize();
    for (int i = 0; i < 3; ++i) put_float(out, n[i]);
    for (const auto& v : t) {
      for (int i = 0; i < 3; ++i) put_float(out, v[i]);
    }
    out.push_back(0);
    out.push_back(0);
  }
  return out;
}

// ---------------------------------------------------------------- MJCF writer

std::string mesh_stem(const fs::path& p) {
  std::string s = p.stem().string();
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '_';
  }
  return s;
}

Result<std::string> MeshAssets::add(const std::string& link, const std::string& filename,
                                    const Eigen::Vector3d& scale) {
  const std::string where = "link " + quote(link) + ": mesh " + quote(filename);
  if (filename.empty()) return Error{"link " + quote(link) + ": mesh without a filename"};

  // resolve the file
  const auto candidates = mesh_candidates(filename, base_dir_);
  std::optional<fs::path> file;
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) {
      file = fs::weakly_canonical(c, ec);
      break;
    }
  }
  if (!file) {
    std::string looked;
    for (const auto& c : candidates) looked += (looked.empty() ? "" : ", ") + c.lexically_normal().string();
    return Error{where + " not found (looked for " + looked + ")"};
  }

  // one asset per file and scale
  if (!scale.allFinite() || (scale.array() == 0.0).any()) {
    return Error{where + ": scale " + quote(vec3(scale.x(), scale.y(), scale.z())) + " must be finite and non-zero"};
  }
  const std::string key = file->string() + "|" + vec3(scale.x(), scale.y(), scale.z());
  if (const auto it = names_.find(key); it != names_.end()) return it->second;
  auto stl = mesh_to_binary_stl(*file, scale);
  if (!stl) return Error{where + " (" + file->string() + "): " + stl.error().message};

  const std::string name = "mesh" + std::to_string(names_.size()) + "_" + mesh_stem(*file);
  names_[key] = name;
  files_.push_back(MjcfAsset{name + ".stl", std::move(*stl)});
  xml_ += "    <mesh name=\"" + xml_escape(name) + "\" file=\"" + xml_escape(name) + ".stl\"/>\n";
  return name;
}

}  // namespace trajsim::sim::detail
