#include "core/geometry/geometry.h"

namespace samp::geometry {

Eigen::Matrix3f ToYUp(UpAxis up) {
  switch (up) {
    case UpAxis::kY:
      return Eigen::Matrix3f::Identity();
    case UpAxis::kZ:
      // A -90 degree rotation about +X maps +Z to +Y and +Y to -Z.
      return Eigen::AngleAxisf(-static_cast<float>(M_PI) / 2, Vec3::UnitX()).toRotationMatrix();
  }
  return Eigen::Matrix3f::Identity();
}

Rigid YawTranslation(float yaw, const Vec3& translation) {
  Rigid t = Rigid::Identity();
  t.translate(translation);
  t.rotate(Eigen::AngleAxisf(yaw, Vec3::UnitY()));
  return t;
}

}  // namespace samp::geometry
