// Mesh files the tests write themselves: boxes made of coloured parts, in STL (binary),
// OBJ with its MTL, ASCII FBX (with a unit scale and an axis system) and glTF.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace fragaria::sim::testing {

// An axis-aligned box of the file's coordinates, with one colour.
struct BoxPart {
  Eigen::Vector3d lo, hi;
  Eigen::Vector3d colour{1.0, 0.0, 0.0};
  std::string name = "part";
};

// The 8 corners and 12 outward triangles of a box.
inline std::vector<Eigen::Vector3d> box_corners(const BoxPart& b) {
  std::vector<Eigen::Vector3d> c;
  for (int k = 0; k < 8; ++k)
    c.emplace_back(k & 1 ? b.hi.x() : b.lo.x(), k & 2 ? b.hi.y() : b.lo.y(),
                   k & 4 ? b.hi.z() : b.lo.z());
  return c;
}
inline const std::vector<std::array<int, 3>>& box_triangles() {
  static const std::vector<std::array<int, 3>> t{{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6},
                                                 {0, 1, 5}, {0, 5, 4}, {2, 6, 7}, {2, 7, 3},
                                                 {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return t;
}

inline std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// Binary STL: an 80-byte header, the triangle count, 50 bytes per triangle.
inline std::string stl_binary(const std::vector<BoxPart>& parts) {
  std::string out(80, ' ');
  const auto count = static_cast<std::uint32_t>(parts.size() * box_triangles().size());
  out.append(reinterpret_cast<const char*>(&count), 4);
  for (const auto& p : parts) {
    const auto c = box_corners(p);
    for (const auto& t : box_triangles()) {
      float v[12] = {0, 0, 0};
      for (int k = 0; k < 3; ++k)
        for (int a = 0; a < 3; ++a) v[3 + 3 * k + a] = static_cast<float>(c[t[k]][a]);
      out.append(reinterpret_cast<const char*>(v), sizeof v);
      out.append(2, '\0');
    }
  }
  return out;
}

// OBJ text and its MTL text (named `mtl_name`), one material per part.
inline std::string obj(const std::vector<BoxPart>& parts, const std::string& mtl_name) {
  std::string out = "mtllib " + mtl_name + "\n";
  int base = 1;
  for (const auto& p : parts) {
    for (const auto& c : box_corners(p))
      out += "v " + number(c.x()) + " " + number(c.y()) + " " + number(c.z()) + "\n";
    out += "usemtl " + p.name + "\n";
    for (const auto& t : box_triangles())
      out += "f " + std::to_string(base + t[0]) + " " + std::to_string(base + t[1]) + " " +
             std::to_string(base + t[2]) + "\n";
    base += 8;
  }
  return out;
}
inline std::string mtl(const std::vector<BoxPart>& parts) {
  std::string out;
  for (const auto& p : parts)
    out += "newmtl " + p.name + "\nKd " + number(p.colour.x()) + " " + number(p.colour.y()) + " " +
           number(p.colour.z()) + "\n";
  return out;
}

// ASCII FBX 7.4: one model whose polygons take the parts' materials; `unit_cm` is the
// file's UnitScaleFactor (centimetres per unit), `up_axis` its UpAxis (0 x, 1 y, 2 z) with
// the usual front and coordinate axes of that convention.
inline std::string fbx(const std::vector<BoxPart>& parts, double unit_cm, int up_axis) {
  std::string vertices, indices, materials;
  int base = 0, polygons = 0;
  std::size_t nv = 0, ni = 0;
  for (std::size_t m = 0; m < parts.size(); ++m) {
    for (const auto& c : box_corners(parts[m])) {
      for (int a = 0; a < 3; ++a) vertices += (nv++ ? "," : "") + number(c[a]);
    }
    for (const auto& t : box_triangles()) {
      for (int k = 0; k < 3; ++k) {
        const int index = base + t[k];
        indices += (ni++ ? "," : "") + std::to_string(k == 2 ? -index - 1 : index);
      }
      materials += (polygons++ ? "," : "") + std::to_string(m);
    }
    base += 8;
  }
  const int front = up_axis == 1 ? 2 : 1, front_sign = up_axis == 1 ? 1 : -1;
  std::string out = R"(; FBX 7.4.0 project file
FBXHeaderExtension:  {
	FBXHeaderVersion: 1003
	FBXVersion: 7400
}
GlobalSettings:  {
	Version: 1000
	Properties70:  {
)";
  out += "\t\tP: \"UpAxis\", \"int\", \"Integer\", \"\"," + std::to_string(up_axis) + "\n";
  out += "\t\tP: \"UpAxisSign\", \"int\", \"Integer\", \"\",1\n";
  out += "\t\tP: \"FrontAxis\", \"int\", \"Integer\", \"\"," + std::to_string(front) + "\n";
  out +=
      "\t\tP: \"FrontAxisSign\", \"int\", \"Integer\", \"\"," + std::to_string(front_sign) + "\n";
  out += "\t\tP: \"CoordAxis\", \"int\", \"Integer\", \"\",0\n";
  out += "\t\tP: \"CoordAxisSign\", \"int\", \"Integer\", \"\",1\n";
  out += "\t\tP: \"UnitScaleFactor\", \"double\", \"Number\", \"\"," + number(unit_cm) + "\n";
  out += "\t}\n}\nObjects:  {\n\tGeometry: 1000, \"Geometry::box\", \"Mesh\" {\n";
  out += "\t\tVertices: *" + std::to_string(nv) + " {\n\t\t\ta: " + vertices + "\n\t\t}\n";
  out += "\t\tPolygonVertexIndex: *" + std::to_string(ni) + " {\n\t\t\ta: " + indices + "\n\t\t}\n";
  out +=
      "\t\tLayerElementMaterial: 0 {\n\t\t\tVersion: 101\n\t\t\tName: \"\"\n"
      "\t\t\tMappingInformationType: \"ByPolygon\"\n"
      "\t\t\tReferenceInformationType: \"IndexToDirect\"\n";
  out += "\t\t\tMaterials: *" + std::to_string(polygons) + " {\n\t\t\t\ta: " + materials +
         "\n\t\t\t}\n\t\t}\n";
  out +=
      "\t\tLayer: 0 {\n\t\t\tVersion: 100\n\t\t\tLayerElement:  {\n"
      "\t\t\t\tType: \"LayerElementMaterial\"\n\t\t\t\tTypedIndex: 0\n\t\t\t}\n\t\t}\n\t}\n";
  out +=
      "\tModel: 2000, \"Model::box\", \"Mesh\" {\n\t\tVersion: 232\n\t\tProperties70:  {\n"
      "\t\t}\n\t}\n";
  for (std::size_t m = 0; m < parts.size(); ++m) {
    const auto& c = parts[m].colour;
    out += "\tMaterial: " + std::to_string(3000 + m) + ", \"Material::" + parts[m].name +
           "\", \"\" {\n\t\tVersion: 102\n\t\tShadingModel: \"phong\"\n\t\tProperties70:  {\n";
    out += "\t\t\tP: \"DiffuseColor\", \"Color\", \"\", \"A\"," + number(c.x()) + "," +
           number(c.y()) + "," + number(c.z()) + "\n\t\t}\n\t}\n";
  }
  out += "}\nConnections:  {\n\tC: \"OO\",1000,2000\n\tC: \"OO\",2000,0\n";
  for (std::size_t m = 0; m < parts.size(); ++m)
    out += "\tC: \"OO\"," + std::to_string(3000 + m) + ",2000\n";
  out += "}\n";
  return out;
}

// glTF 2.0 with its buffer embedded (base64): one primitive per part, each with a material
// of the part's base colour. glTF is metres and y up.
inline std::string gltf(const std::vector<BoxPart>& parts) {
  std::string bytes;
  for (const auto& p : parts)
    for (const auto& c : box_corners(p))
      for (int a = 0; a < 3; ++a) {
        const float f = static_cast<float>(c[a]);
        bytes.append(reinterpret_cast<const char*>(&f), 4);
      }
  const std::size_t index_offset = bytes.size();
  for (std::size_t m = 0; m < parts.size(); ++m)
    for (const auto& t : box_triangles())
      for (int k = 0; k < 3; ++k) {
        const std::uint16_t i = static_cast<std::uint16_t>(8 * m + t[k]);
        bytes.append(reinterpret_cast<const char*>(&i), 2);
      }
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string b64;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t n = static_cast<std::uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) n |= static_cast<std::uint8_t>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) n |= static_cast<std::uint8_t>(bytes[i + 2]);
    b64 += table[(n >> 18) & 63];
    b64 += table[(n >> 12) & 63];
    b64 += i + 1 < bytes.size() ? table[(n >> 6) & 63] : '=';
    b64 += i + 2 < bytes.size() ? table[n & 63] : '=';
  }
  const std::size_t vertex_count = 8 * parts.size();
  std::string accessors =
      "{\"bufferView\":0,\"componentType\":5126,\"count\":" + std::to_string(vertex_count) +
      ",\"type\":\"VEC3\"}";
  std::string materials, primitives;
  for (std::size_t m = 0; m < parts.size(); ++m) {
    accessors += ",{\"bufferView\":1,\"byteOffset\":" + std::to_string(72 * m) +
                 ",\"componentType\":5123,\"count\":36,\"type\":\"SCALAR\"}";
    const auto& c = parts[m].colour;
    materials += std::string(m ? "," : "") + "{\"name\":\"" + parts[m].name +
                 "\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[" + number(c.x()) + "," +
                 number(c.y()) + "," + number(c.z()) + ",1]}}";
    primitives += std::string(m ? "," : "") +
                  "{\"attributes\":{\"POSITION\":0},\"indices\":" + std::to_string(m + 1) +
                  ",\"material\":" + std::to_string(m) + "}";
  }
  return "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":" +
         std::to_string(bytes.size()) + ",\"uri\":\"data:application/octet-stream;base64," + b64 +
         "\"}],\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":" +
         std::to_string(index_offset) +
         "},{\"buffer\":0,\"byteOffset\":" + std::to_string(index_offset) +
         ",\"byteLength\":" + std::to_string(bytes.size() - index_offset) + "}],\"accessors\":[" +
         accessors + "],\"materials\":[" + materials + "],\"meshes\":[{\"primitives\":[" +
         primitives + "]}],\"nodes\":[{\"mesh\":0}],\"scenes\":[{\"nodes\":[0]}],\"scene\":0}";
}

}  // namespace fragaria::sim::testing
