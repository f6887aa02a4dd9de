// Mesh files through assimp: every mesh of the scene graph, placed by its node's transform,
// triangulated, merged into one TriangleMesh.
#include "sim/mesh_file.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <string>

namespace fragaria::sim {
namespace {

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return e;
}

void append_node(const aiScene& scene, const aiNode& node, const Eigen::Matrix4d& parent,
                 const Eigen::Vector3d& scale, const Eigen::Vector3d& origin_m, TriangleMesh& out) {
  const Eigen::Matrix4d world = parent * to_eigen(node.mTransformation);
  const Eigen::Matrix3d linear = world.topLeftCorner<3, 3>();
  // Normals transform with the inverse transpose, including the per-axis scale.
  const Eigen::Matrix3d normal_matrix = (scale.asDiagonal() * linear).inverse().transpose();
  // A mirroring transform turns the winding inside out; swap two indices to keep it outward.
  const bool mirrored = (scale.asDiagonal() * linear).determinant() < 0.0;
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[k]];
    if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const auto base = static_cast<std::uint32_t>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      const Eigen::Vector3d placed =
          (world * Eigen::Vector4d(p.x, p.y, p.z, 1.0)).head<3>().cwiseProduct(scale) + origin_m;
      out.vertices.push_back(placed.cast<float>());
      Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
      if (mesh.mNormals) {
        n = normal_matrix *
            Eigen::Vector3d(mesh.mNormals[v].x, mesh.mNormals[v].y, mesh.mNormals[v].z);
        if (n.norm() > 0)
          n.normalize();
        else
          n = Eigen::Vector3d::UnitZ();
      }
      out.normals.push_back(n.cast<float>());
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by the triangulation
      out.indices.push_back(base + face.mIndices[0]);
      out.indices.push_back(base + face.mIndices[mirrored ? 2 : 1]);
      out.indices.push_back(base + face.mIndices[mirrored ? 1 : 2]);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    append_node(scene, *node.mChildren[c], world, scale, origin_m, out);
  }
}

}  // namespace

TriangleMesh load_mesh(const std::filesystem::path& file, const Eigen::Vector3d& scale,
                       const Eigen::Vector3d& origin_m) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw MeshFileError("mesh file " + name + ": not found");
  }
  if (!scale.allFinite() || (scale.array() == 0.0).any()) {
    throw MeshFileError("mesh file " + name + ": scale must be finite and non-zero on each axis");
  }
  Assimp::Importer importer;
  // Keep the file's own vertices (no joining or welding): what is loaded is what was written.
  const aiScene* scene = importer.ReadFile(
      name, aiProcess_Triangulate | aiProcess_GenSmoothNormals | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
    throw MeshFileError("mesh file " + name + ": cannot be read (" +
                        std::string(importer.GetErrorString()) + ")");
  }
  TriangleMesh mesh;
  append_node(*scene, *scene->mRootNode, Eigen::Matrix4d::Identity(), scale, origin_m, mesh);
  if (mesh.indices.empty()) {
    throw MeshFileError("mesh file " + name + ": holds no triangles");
  }
  return mesh;
}

TriangleMesh load_mesh(const MeshRef& ref, const std::filesystem::path& scene_dir) {
  const std::filesystem::path path(ref.path);
  return load_mesh(path.is_absolute() ? path : scene_dir / path, ref.scale, ref.origin_m);
}

}  // namespace fragaria::sim
