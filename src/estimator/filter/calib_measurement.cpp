#include "estimator/filter/calib_measurement.hpp"

#include "core/rotation.hpp"
#include "estimator/filter/stereo_measurement.hpp"

namespace dsvio::estimator {

Eigen::MatrixXd intrinsicJacobian(const CameraModel& lens, const Eigen::Vector2d& xy, int dim) {
  const CameraIntrinsics& K = lens.intrinsics();
  Eigen::Matrix2d J_uv_xy;
  const Eigen::Vector2d uv = lens.normalizedToPixel(xy, &J_uv_xy);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(2, dim);
  B(0, 0) = (uv.x() - K.cx) / K.fx;
  B(1, 1) = (uv.y() - K.cy) / K.fy;
  B(0, 2) = 1.0;
  B(1, 3) = 1.0;
  if (dim > 4) {  // the radtan coefficients after fx fy cx cy
    const double x = xy.x(), y = xy.y(), r2 = x * x + y * y;
    B.block<2, 4>(0, 4) << x * r2, x * r2 * r2, 2.0 * x * y, r2 + 2.0 * x * x,  //
        y * r2, y * r2 * r2, r2 + 2.0 * y * y, 2.0 * x * y;
    B.row(0).tail<4>() *= K.fx;
    B.row(1).tail<4>() *= K.fy;
  }
  return J_uv_xy.inverse() * B;
}

CalibRows calibRows(const MeasurementCalib& calib, const Eigen::Vector3d& p_C0,
                    const Eigen::Vector3d& ray0, const Eigen::Vector3d& ray1, bool has_ray1) {
  CalibRows out;
  const Eigen::Vector3d Rp = calib.T_C0toC1.linear() * p_C0;
  const Eigen::Vector3d p1 = Rp + calib.T_C0toC1.translation();
  const Eigen::Vector2d xy0 = p_C0.head<2>() / p_C0.z(), xy1 = p1.head<2>() / p1.z();
  out.H_c = Eigen::MatrixXd::Zero(has_ray1 ? 4 : 2, calib.cols());
  out.shift.setZero();
  int col = 0;
  if (calib.dim0 > 0 && isPlaneRay(ray0)) {
    const Eigen::MatrixXd A0 = intrinsicJacobian(*calib.cam0, xy0, calib.dim0);
    out.H_c.block(0, col, 2, calib.dim0) = A0;
    out.shift.head<2>() = A0 * calib.dk0;
  }
  col += calib.dim0;
  if (calib.dim1 > 0) {
    if (has_ray1 && isPlaneRay(ray1)) {
      const Eigen::MatrixXd A1 = intrinsicJacobian(*calib.cam1, xy1, calib.dim1);
      out.H_c.block(2, col, 2, calib.dim1) = A1;
      out.shift.tail<2>() = A1 * calib.dk1;
    }
    col += calib.dim1;
  }
  if (calib.stereo && has_ray1) {
    Eigen::Matrix<double, 3, 6> dp1;
    dp1.leftCols<3>() = skew(Rp);
    dp1.rightCols<3>().setIdentity();
    Eigen::Matrix<double, 2, 3> H_p1;
    if (rayResidual(ray1, p1, &H_p1)) out.H_c.block<2, 6>(2, col) = H_p1 * dp1;
  }
  return out;
}

}  // namespace dsvio::estimator
