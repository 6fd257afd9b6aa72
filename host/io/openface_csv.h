// OUT/openface.csv (`--export openface`): each poses.csv row in the columns and conventions of
// OpenFace 2.x's FeatureExtraction output, for the scripts OpenFace users already have
// (docs/openface.md: the conversion, and what differs).
#pragma once
#include <string>

#include "host/io/poses_csv.h"
#include "host/io/row_file.h"

namespace gazeflow {

// frame,face_id,timestamp,confidence,success,gaze_0_x..z,gaze_1_x..z,gaze_angle_x,
// gaze_angle_y,pose_Tx..Tz,pose_Rx..Rz: OpenFace's order, without its landmark and AU columns.
extern const char* const kOpenFaceHeader;

// OpenFace's pose_R (radians, R = Rx(pose_Rx) * Ry(pose_Ry) * Rz(pose_Rz)) of a rotation
// given in docs/formats.md's convention (degrees, R = Ry(yaw) * Rx(pitch) * Rz(roll)); both are
// rotations of the head frame into the camera frame (x right, y down, z forward).
void openface_rotation(double yaw_deg, double pitch_deg, double roll_deg, double r_xyz[3]);

// OpenFace's gaze_angle_x / _y of a gaze direction (eq. of GazeAnalyser::GetGazeAngle:
// atan2(x, -z), atan2(y, -z)): 0, 0 looking into the camera, +x looking right in the image.
void openface_gaze_angles(const double d[3], double* angle_x, double* angle_y);

// The row of `r` in OpenFace's number formats (timestamp 3 decimals, confidence 2, gaze
// vectors 6, gaze angles 3, pose_T 1, pose_R 3). Frames without a pose, or without a gaze,
// get zeros there as OpenFace writes them; readers filter on success.
std::string format_openface_row(const PoseRow& r);

// Appends whole rows (RowFile), like poses.csv.
class OpenFaceWriter {
 public:
  Status open(const std::string& path) { return file_.open(path, kOpenFaceHeader); }
  Status write(const PoseRow& r) { return file_.append(format_openface_row(r)); }
  Status close() { return file_.close(); }
  bool is_open() const { return file_.is_open(); }

 private:
  RowFile file_;
};

}  // namespace gazeflow
