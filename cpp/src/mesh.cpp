// load_mesh: assimp reads the file (OBJ, STL, PLY, DAE, ...); every mesh of
// its node tree is merged into one TriangleMesh with the node transforms
// applied, so a DAE whose parts are placed by nodes comes out assembled.
#include "graspopt/mesh.hpp"
#include "input_file.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <stdexcept>

namespace graspopt {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::invalid_argument("mesh '" + path + "': " + what);
}

void add_node(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, const Eigen::Vector3d& scale,
              const std::string& path, TriangleMesh& out) {
  const aiMatrix4x4 to_file = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int first = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = to_file * mesh.mVertices[v];
      const Eigen::Vector3d x = Eigen::Vector3d(p.x, p.y, p.z).cwiseProduct(scale);
      if (!x.allFinite()) fail(path, "vertex " + std::to_string(v) + " of mesh " + std::to_string(m) + " is not finite");
      out.vertices.push_back(x);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left after triangulation carry no surface
      out.triangles.emplace_back(first + static_cast<int>(face.mIndices[0]), first + static_cast<int>(face.mIndices[1]),
                                 first + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) add_node(scene, *node.mChildren[c], to_file, scale, path, out);
}

}  // namespace

TriangleMesh load_mesh(const std::string& path, const Eigen::Vector3d& scale) {
  if (!scale.allFinite() || (scale.array() == 0.0).any()) fail(path, "scale must be finite and non-zero");
  try {
    internal::check_input_file(path, kMaxMeshFileBytes, "a mesh file");
  } catch (const internal::InputFileError& e) {
    fail(path, std::string("cannot open the file: ") + e.what());
  }
  Assimp::Importer importer;
  // Keep assimp's own unit conversion of DAE off: URDF scales are in the file's units.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // Normals dropped before the vertices are joined: STL stores each triangle's own corners with its face's
  // normal, so a closed STL mesh would stay a soup of separate triangles (the same mesh as OBJ is closed).
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_DropNormals | aiProcess_JoinIdenticalVertices);
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    fail(path, std::string("assimp cannot read it: ") + importer.GetErrorString());
  TriangleMesh out;
  add_node(*scene, *scene->mRootNode, aiMatrix4x4(), scale, path, out);
  if (out.triangles.empty()) fail(path, "it has no triangles");
  // A mirroring scale (an odd number of negative factors) turns the triangles inside out.
  if (scale.prod() < 0.0)
    for (auto& t : out.triangles) std::swap(t.y(), t.z());
  return out;
}

}  // namespace graspopt
