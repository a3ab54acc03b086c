# A TUM-VI-like stereo rig in the double sphere model (Usenko et al. 2018 fitted TUM-VI's lenses:
# xi about -0.17, alpha about 0.59), 512x512, mounted where EuRoC's cameras are (EuRoC's
# camera-IMU extrinsics) so a replay of a EuRoC recording sees the same scene as the pinhole rig.
# For `dsvio sim --rig`.
cam0:
  T_cam_imu:
  - [0.0148655429818, 0.999557249008, -0.0257744366974, 0.06522290953550845]
  - [-0.999880929698, 0.0149672133247, 0.00375618835797, -0.020706385492708257]
  - [0.00414029679422, 0.025715529948, 0.999660727178, -0.008054602460028365]
  - [0.0, 0.0, 0.0, 1.0]
  cam_overlaps: [1]
  camera_model: ds
  distortion_coeffs: []
  distortion_model: none
  intrinsics: [-0.17, 0.59, 158.28, 158.27, 254.93, 256.9]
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
  camera_model: ds
  distortion_coeffs: []
  distortion_model: none
  intrinsics: [-0.175, 0.588, 157.92, 157.9, 252.6, 254.92]
  resolution: [512, 512]
  rostopic: /cam1/image_raw
  timeshift_cam_imu: 0.0
