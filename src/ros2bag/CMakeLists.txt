# ROS 2 bags (rosbag2 folders, .mcap, .db3) without ROS: our own MCAP and CDR readers, sqlite3 for
# .db3, zstd and lz4 for compressed MCAP chunks, libjpeg for CompressedImage JPEGs.
find_package(PkgConfig REQUIRED)
pkg_check_modules(DSVIO_ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(DSVIO_LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)  # crc32 of MCAP chunks
find_package(JPEG REQUIRED)
dsvio_layer(ros2bag
  SOURCES cdr.cpp cdr_writer.cpp mcap_reader.cpp mcap_writer.cpp db3_reader.cpp ros2_messages.cpp
          ros2_output_messages.cpp ros2_image.cpp ros2_bag.cpp
          ros2_bag_sequence.cpp imu_merge.cpp
  DEPS dsvio_io dsvio_camera dsvio_core)
target_link_libraries(dsvio_ros2bag PRIVATE PkgConfig::DSVIO_ZSTD PkgConfig::DSVIO_LZ4
                                            SQLite::SQLite3 JPEG::JPEG ZLIB::ZLIB)
