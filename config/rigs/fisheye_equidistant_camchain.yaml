# A TUM-VI-like stereo fisheye on the EuRoC MAV: 512x512 equidistant (Kannala-Brandt) cameras
# with TUM-VI's cam0/cam1 intrinsics (153 degrees across, corners 115 degrees off the axis), mounted where
# EuRoC's cameras are (EuRoC's camera-IMU extrinsics), so a replay of a EuRoC recording sees the
# same scene as the pinhole rig. For `dsvio sim --rig`.
cam0:
  T_cam_imu:
  - [0.0148655429818, 0.999557249008, -0.0257744366974, 0.06522290953550845]
  - [-0.999880929698, 0.0149672133247, 0.00375618835797, -0.020706385492708257]
  - [0.00414029679422, 0.025715529948, 0.999660727178, -0.008054602460028365]
  - [0.0, 0.0, 0.0, 1.0]
  cam_overlaps: [1]
  camera_model: pinhole
  distortion_coeffs: [0.0034823894022493434, 0.0007150348452162257, -0.0020532361418706202, 0.00020293673591811182]
  distortion_model: equidistant
  intrinsics: [190.97847715128717, 190.9733070521226, 254.93170605935475, 256.8974428996504]
  resolution: [512, 512]
  rostopic: /cam0/image_raw
  timeshift_cam_imu: 0.0
cam1:
  T_cam_imu:
  - [0.0125552670891, 0.999598781151, -0.0253898008918, -0.04490198068248875]
  - [-0.999755099723, 0.0130119051815, 0.0179005838253, -0.020569771258913138]
  - [0.0182237714554, 0.0251588363115, 0.999517347078, -0.008638135126030141]
  - [0.0, 0.0, 0.0, 1.0]
  cam_overlaps: [0]
  camera_model: pinhole
  distortion_coeffs: [0.0034003170790442797, 0.001766278153469831, -0.00266312569781606, 0.0003299517423931039]
  distortion_model: equidistant
  intrinsics: [190.44236969414825, 190.4344384721956, 252.59949716835982, 254.91723064636983]
  resolution: [512, 512]
  rostopic: /cam1/image_raw
  timeshift_cam_imu: 0.0
