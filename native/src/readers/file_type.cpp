#include "ridges/readers/file_type.hpp"

#include <filesystem>

namespace ridges {

std::string file_extension(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const std::string nii_gz = ".nii.gz";
  if (name.size() >= nii_gz.size() && name.compare(name.size() - nii_gz.size(), 7, nii_gz) == 0)
    return nii_gz;
  return std::filesystem::path(name).extension().string();
}

FileType file_type(const std::string& path) {
  const std::string e = file_extension(path);
  if (e == ".rbs") return FileType::BSplineModel;
  if (e == ".vdb") return FileType::Vdb;
  if (e == ".nrrd" || e == ".nhdr") return FileType::Nrrd;
  if (e == ".nii" || e == ".nii.gz") return FileType::Nifti;
  if (e == ".raw") return FileType::Raw;
  if (e == ".obj" || e == ".ply" || e == ".off" || e == ".stl") return FileType::Mesh;
  if (e == ".xyz") return FileType::Points;
  return FileType::Unknown;
}

const char* supported_extensions() {
  return ".rbs .vdb .nrrd .nhdr .nii .nii.gz .raw .obj .ply .off .stl .xyz";
}

}  // namespace ridges
