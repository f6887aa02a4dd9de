// Mesh files through assimp: every mesh of the scene graph, placed by its node's transform,
// triangulated, merged into one TriangleMesh; the file's unit and up axis (from its metadata
// or its format's rule) and its per-part colours.
#include "sim/mesh_file.h"

#include <assimp/commonMetaData.h>
#include <assimp/config.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <string>

namespace fragaria::sim {
namespace {

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return e;
}

// A part's colour from a material the file names (assimp's stand-in "DefaultMaterial" and
// nameless ones are not the file's colours).
bool material_colour(const aiScene& scene, const aiMesh& mesh, Eigen::Vector3f& out) {
  if (mesh.mMaterialIndex >= scene.mNumMaterials) return false;
  const aiMaterial& material = *scene.mMaterials[mesh.mMaterialIndex];
  aiString name;
  material.Get(AI_MATKEY_NAME, name);
  const std::string n = name.C_Str();
  if (n.empty() || n == AI_DEFAULT_MATERIAL_NAME) return false;
  aiColor4D c;
  if (material.Get(AI_MATKEY_BASE_COLOR, c) != AI_SUCCESS &&
      material.Get(AI_MATKEY_COLOR_DIFFUSE, c) != AI_SUCCESS)
    return false;
  out = Eigen::Vector3f(c.r, c.g, c.b).cwiseMax(0.0f).cwiseMin(1.0f);
  return true;
}

// Vertices are placed as placement * (node transforms) * v + origin.
struct Placement {
  Eigen::Matrix3d linear = Eigen::Matrix3d::Identity();
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
};

void append_node(const aiScene& scene, const aiNode& node, const Eigen::Matrix4d& parent,
                 const Placement& place, TriangleMesh& out, bool& coloured) {
  const Eigen::Matrix4d world = parent * to_eigen(node.mTransformation);
  const Eigen::Matrix3d linear = place.linear * world.topLeftCorner<3, 3>();
  // Normals transform with the inverse transpose, including the per-axis scale.
  const Eigen::Matrix3d normal_matrix = linear.inverse().transpose();
  // A mirroring transform turns the winding inside out; swap two indices to keep it outward.
  const bool mirrored = linear.determinant() < 0.0;
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[k]];
    if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const auto base = static_cast<std::uint32_t>(out.vertices.size());
    Eigen::Vector3f part_colour(-1.0f, -1.0f, -1.0f);
    const bool vertex_colours = mesh.HasVertexColors(0);
    const bool has_colour = vertex_colours || material_colour(scene, mesh, part_colour);
    if (has_colour && !coloured) {
      out.colours.assign(out.vertices.size(), Eigen::Vector3f::Constant(-1.0f));
      coloured = true;
    }
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      const Eigen::Vector3d in_file = (world * Eigen::Vector4d(p.x, p.y, p.z, 1.0)).head<3>();
      const Eigen::Vector3d placed = place.linear * in_file + place.origin_m;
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
      if (coloured) {
        if (vertex_colours) {
          const aiColor4D& c = mesh.mColors[0][v];
          out.colours.push_back(Eigen::Vector3f(c.r, c.g, c.b).cwiseMax(0.0f).cwiseMin(1.0f));
        } else {
          out.colours.push_back(part_colour);
        }
      }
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
    append_node(scene, *node.mChildren[c], world, place, out, coloured);
  }
}

// A number of the file's metadata, whatever numeric type the importer stored it as.
bool metadata_number(const aiScene& scene, const char* key, double& out) {
  const aiMetadata* meta = scene.mMetaData;
  if (!meta) return false;
  for (unsigned i = 0; i < meta->mNumProperties; ++i) {
    if (std::string(meta->mKeys[i].C_Str()) != key) continue;
    const aiMetadataEntry& e = meta->mValues[i];
    switch (e.mType) {
      case AI_INT32:
        out = *static_cast<const std::int32_t*>(e.mData);
        return true;
      case AI_UINT64:
        out = static_cast<double>(*static_cast<const std::uint64_t*>(e.mData));
        return true;
      case AI_FLOAT:
        out = *static_cast<const float*>(e.mData);
        return true;
      case AI_DOUBLE:
        out = *static_cast<const double*>(e.mData);
        return true;
      default:
        return false;
    }
  }
  return false;
}

std::string format_of(const aiScene& scene) {
  if (scene.mMetaData) {
    aiString format;
    if (scene.mMetaData->Get(AI_METADATA_SOURCE_FORMAT, format)) return format.C_Str();
  }
  return "";
}

bool contains(const std::string& s, const char* part) {
  return s.find(part) != std::string::npos;
}

// The rotation that takes the file's `up` axis to +z (x stays x where it can).
Eigen::Matrix3d up_to_z(MeshUp up) {
  Eigen::Matrix3d a;
  switch (up) {
    case MeshUp::PlusY:  // (x, y, z) -> (x, -z, y)
      a << 1, 0, 0, 0, 0, -1, 0, 1, 0;
      return a;
    case MeshUp::MinusY:  // (x, z, -y)
      a << 1, 0, 0, 0, 0, 1, 0, -1, 0;
      return a;
    case MeshUp::PlusX:  // (-z, y, x)
      a << 0, 0, -1, 0, 1, 0, 1, 0, 0;
      return a;
    case MeshUp::MinusX:  // (z, y, -x)
      a << 0, 0, 1, 0, 1, 0, -1, 0, 0;
      return a;
    case MeshUp::MinusZ:  // (x, -y, -z)
      a << 1, 0, 0, 0, -1, 0, 0, 0, -1;
      return a;
    default:
      return Eigen::Matrix3d::Identity();
  }
}

// FBX's axis system (GlobalSettings UpAxis, FrontAxis, CoordAxis with their signs) as the
// rotation to the body's frame: the file's right (coord) axis to +x, up to +z, front to -y.
bool fbx_axes(const aiScene& scene, Eigen::Matrix3d& out, std::string& up) {
  double u = 1, us = 1, f = 2, fs = 1, c = 0, cs = 1;
  if (!metadata_number(scene, "UpAxis", u)) return false;
  metadata_number(scene, "UpAxisSign", us);
  metadata_number(scene, "FrontAxis", f);
  metadata_number(scene, "FrontAxisSign", fs);
  metadata_number(scene, "CoordAxis", c);
  metadata_number(scene, "CoordAxisSign", cs);
  const int ui = static_cast<int>(u), fi = static_cast<int>(f), ci = static_cast<int>(c);
  if (ui < 0 || ui > 2 || fi < 0 || fi > 2 || ci < 0 || ci > 2 || ui == fi || ui == ci ||
      fi == ci) {
    return false;
  }
  out.setZero();
  out(0, ci) = cs < 0 ? -1.0 : 1.0;
  out(1, fi) = fs < 0 ? 1.0 : -1.0;
  out(2, ui) = us < 0 ? -1.0 : 1.0;
  up = std::string(us < 0 ? "-" : "") + "xyz"[ui];
  return true;
}

const aiScene* read(Assimp::Importer& importer, const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw MeshFileError("mesh file " + name + ": not found");
  }
  // Keep the file's own vertices (no joining or welding): what is loaded is what was written.
  const aiScene* scene = importer.ReadFile(
      name, aiProcess_Triangulate | aiProcess_GenSmoothNormals | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
    throw MeshFileError("mesh file " + name + ": cannot be read (" +
                        std::string(importer.GetErrorString()) + ")");
  }
  return scene;
}

TriangleMesh assemble(const aiScene& scene, const Placement& place,
                      const std::filesystem::path& file) {
  TriangleMesh mesh;
  bool coloured = false;
  append_node(scene, *scene.mRootNode, Eigen::Matrix4d::Identity(), place, mesh, coloured);
  if (mesh.indices.empty()) {
    throw MeshFileError("mesh file " + file.string() + ": holds no triangles");
  }
  return mesh;
}

}  // namespace

std::optional<MeshUnits> mesh_units_from(const std::string& s) {
  if (s == "file") return MeshUnits::File;
  if (s == "m") return MeshUnits::Metre;
  if (s == "cm") return MeshUnits::Centimetre;
  if (s == "mm") return MeshUnits::Millimetre;
  return std::nullopt;
}
const char* mesh_units_name(MeshUnits u) {
  switch (u) {
    case MeshUnits::Metre:
      return "m";
    case MeshUnits::Centimetre:
      return "cm";
    case MeshUnits::Millimetre:
      return "mm";
    default:
      return "file";
  }
}
std::optional<MeshUp> mesh_up_from(const std::string& s) {
  if (s == "file") return MeshUp::File;
  if (s == "x" || s == "+x") return MeshUp::PlusX;
  if (s == "-x") return MeshUp::MinusX;
  if (s == "y" || s == "+y") return MeshUp::PlusY;
  if (s == "-y") return MeshUp::MinusY;
  if (s == "z" || s == "+z") return MeshUp::PlusZ;
  if (s == "-z") return MeshUp::MinusZ;
  return std::nullopt;
}
const char* mesh_up_name(MeshUp u) {
  switch (u) {
    case MeshUp::PlusX:
      return "x";
    case MeshUp::MinusX:
      return "-x";
    case MeshUp::PlusY:
      return "y";
    case MeshUp::MinusY:
      return "-y";
    case MeshUp::PlusZ:
      return "z";
    case MeshUp::MinusZ:
      return "-z";
    default:
      return "file";
  }
}

TriangleMesh load_mesh(const std::filesystem::path& file, const Eigen::Vector3d& scale,
                       const Eigen::Vector3d& origin_m) {
  if (!scale.allFinite() || (scale.array() == 0.0).any()) {
    throw MeshFileError("mesh file " + file.string() +
                        ": scale must be finite and non-zero on each axis");
  }
  Assimp::Importer importer;
  const aiScene* scene = read(importer, file);
  Placement place;
  place.linear = scale.asDiagonal();
  place.origin_m = origin_m;
  return assemble(*scene, place, file);
}

TriangleMesh load_mesh(const MeshRef& ref, const std::filesystem::path& scene_dir,
                       MeshFileFrame* frame) {
  const std::filesystem::path path(ref.path);
  const std::filesystem::path file = path.is_absolute() ? path : scene_dir / path;
  if (!ref.scale.allFinite() || (ref.scale.array() == 0.0).any()) {
    throw MeshFileError("mesh file " + file.string() +
                        ": scale must be finite and non-zero on each axis");
  }
  Assimp::Importer importer;
  // An up axis given by the scene replaces COLLADA's, which assimp would otherwise apply.
  if (ref.up != MeshUp::File)
    importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = read(importer, file);
  MeshFileFrame f;
  f.format = format_of(*scene);
  const bool fbx = contains(f.format, "FBX");
  const bool collada = contains(f.format, "Collada");
  const bool gltf = contains(f.format, "glTF");

  // The unit. assimp applies COLLADA's own unit in the root transform; a unit given by the
  // scene takes its place.
  double unit = 1.0;
  const Eigen::Matrix3d root = to_eigen(scene->mRootNode->mTransformation).topLeftCorner<3, 3>();
  const double applied = collada ? std::cbrt(std::abs(root.determinant())) : 1.0;
  switch (ref.units) {
    case MeshUnits::Metre:
      unit = 1.0;
      break;
    case MeshUnits::Centimetre:
      unit = 0.01;
      break;
    case MeshUnits::Millimetre:
      unit = 0.001;
      break;
    case MeshUnits::File:
      break;
  }
  if (ref.units != MeshUnits::File) {
    f.metres_per_unit = unit;
    f.units_from = "the scene";
    if (collada && applied > 0.0) unit /= applied;
  } else {
    double fbx_scale = 0.0;
    if (fbx && metadata_number(*scene, "UnitScaleFactor", fbx_scale) && fbx_scale > 0.0) {
      unit = 0.01 * fbx_scale;  // FBX: centimetres per file unit
      f.metres_per_unit = unit;
      f.units_from = "the file's unit scale";
    } else if (collada) {
      f.metres_per_unit = applied;
      f.units_from = "the file's unit";
    } else {
      f.metres_per_unit = 1.0;
      f.units_from = gltf ? "glTF (metres)" : "the format (no unit: metres)";
    }
  }

  // The up axis.
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  if (ref.up != MeshUp::File) {
    axes = up_to_z(ref.up);
    f.up = mesh_up_name(ref.up);
    f.up_from = "the scene";
  } else if (fbx && fbx_axes(*scene, axes, f.up)) {
    f.up_from = "the file's axis system";
  } else if (gltf || collada) {
    axes = up_to_z(MeshUp::PlusY);
    f.up = "y";
    f.up_from = gltf ? "glTF (y up)" : "COLLADA (y up after assimp)";
  } else {
    f.up = "z";
    f.up_from = "the format (no axis: z up)";
  }

  Placement place;
  place.linear =
      ref.orientation.normalized().toRotationMatrix() * ref.scale.asDiagonal() * (unit * axes);
  place.origin_m = ref.origin_m;
  TriangleMesh mesh = assemble(*scene, place, file);
  if (ref.colour) mesh.colours.assign(mesh.vertices.size(), ref.colour->cast<float>());
  if (frame) *frame = f;
  return mesh;
}

}  // namespace fragaria::sim
