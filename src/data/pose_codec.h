#pragma once
// The one flat layout of a pose, used wherever a pose becomes a row of numbers: pair-loader
// labels, training and validation tensors, model outputs turned back into poses, prediction
// files (eval/predictions.h) and the label of a pair-file record (data/pair_file.h):
//
//   values[0..3) = (tx, ty, tz)       translation in metres
//   values[3..7) = (qw, qx, qy, qz)   unit Hamilton quaternion, canonical sign w >= 0
//
// Pair files keep their published numpy field order (score, qw, qx, qy, qz, tx, ty, tz; numpy
// reads the fields by name); PairRecord converts to and from this layout through the functions
// below, so the order lives here only.

#include <Eigen/Core>

#include "geometry/rigid3.h"

namespace rpr {

inline constexpr int kPoseValues = 7;
inline constexpr int kTranslationOffset = 0;  // (tx, ty, tz)
inline constexpr int kRotationOffset = 3;     // (qw, qx, qy, qz)
// Column names of the values, for CSV headers and numpy fields.
inline constexpr const char* kPoseValueNames[kPoseValues] = {"tx", "ty", "tz", "qw",
                                                             "qx", "qy", "qz"};

// Writes pose into out[0..7) (quaternion sign canonicalised to w >= 0).
template <typename T>
void encode_pose(const Rigid3& pose, T* out) {
  const Eigen::Vector4d q = pose.quaternion_wxyz();
  for (int k = 0; k < 3; ++k) out[kTranslationOffset + k] = static_cast<T>(pose.translation[k]);
  for (int k = 0; k < 4; ++k) out[kRotationOffset + k] = static_cast<T>(q[k]);
}

// The pose of a translation (tx, ty, tz) and a quaternion (w, x, y, z) given apart (model
// outputs [B, 3] and [B, 4]); the quaternion is normalised. Throws InputError for a zero or
// non-finite quaternion.
template <typename T>
Rigid3 decode_pose(const T* translation, const T* rotation_wxyz) {
  return Rigid3::from_wxyz(rotation_wxyz[0], rotation_wxyz[1], rotation_wxyz[2], rotation_wxyz[3],
                           Eigen::Vector3d(translation[0], translation[1], translation[2]));
}

// The pose of values[0..7); the quaternion is normalised (throws as above).
template <typename T>
Rigid3 decode_pose(const T* values) {
  return decode_pose(values + kTranslationOffset, values + kRotationOffset);
}

// The stored numbers exactly, without normalising, so that encode(decode_exact(v)) == v for
// values that encode_pose wrote.
template <typename T>
Rigid3 decode_pose_exact(const T* values) {
  Rigid3 pose;
  const T* q = values + kRotationOffset;
  pose.rotation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  pose.translation = Eigen::Vector3d(values[0], values[1], values[2]);
  return pose;
}

}  // namespace rpr
