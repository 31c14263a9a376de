# Everything comes from Debian 12 packages; scripts/install-deps installs them. All packages are
# found here, at the top level, so that their imported targets are visible to every stage.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio features2d video calib3d)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(Ceres 2 REQUIRED)             # needs libunwind-dev on Debian 12
find_package(urdfdom REQUIRED)             # links tinyxml
find_package(tinyobjloader REQUIRED)
find_package(TBB REQUIRED)
find_package(mujoco REQUIRED)              # needs libqhull-dev on Debian 12
find_package(OpenGL REQUIRED COMPONENTS EGL OpenGL)
# PCL is only linked privately by the stages that use it (interaction, shape); its headers
# never appear in the project's public headers.
find_package(PCL 1.12 REQUIRED COMPONENTS common io filters sample_consensus segmentation
             search kdtree features registration)

# ROS 1 bags (rosbag_storage, no catkin): Debian's pkg-config file for it is broken, so its
# libraries and the include roots its headers reach (pluginlib, class_loader, rcpputils, rcutils,
# ament_index_cpp, nested one level deeper than the headers expect) are found here by hand.
# Optional: without it `.bag` input says that this build cannot read bags.
find_path(ROSBAG_INCLUDE_DIR rosbag/bag.h)
set(_rosbag_nested)
foreach(_pkg pluginlib class_loader rcpputils rcutils ament_index_cpp)
  find_path(_rosbag_${_pkg}_dir ${_pkg} PATHS /usr/include/${_pkg} NO_DEFAULT_PATH)
  list(APPEND _rosbag_nested _rosbag_${_pkg}_dir)
endforeach()
set(_rosbag_libs)
foreach(_lib rosbag_storage rostime cpp_common roscpp_serialization console_bridge)
  find_library(_rosbag_lib_${_lib} ${_lib})
  list(APPEND _rosbag_libs _rosbag_lib_${_lib})
endforeach()
set(ARTICULATE_HAVE_ROSBAG ON)
foreach(_var ROSBAG_INCLUDE_DIR ${_rosbag_nested} ${_rosbag_libs})
  if(NOT ${_var})
    set(ARTICULATE_HAVE_ROSBAG OFF)
  endif()
endforeach()
if(ARTICULATE_HAVE_ROSBAG)
  add_library(articulate_rosbag INTERFACE)
  foreach(_var ${_rosbag_nested})
    target_include_directories(articulate_rosbag SYSTEM INTERFACE ${${_var}})
  endforeach()
  target_include_directories(articulate_rosbag SYSTEM INTERFACE ${ROSBAG_INCLUDE_DIR})
  foreach(_var ${_rosbag_libs})
    target_link_libraries(articulate_rosbag INTERFACE ${${_var}})
  endforeach()
  target_compile_definitions(articulate_rosbag INTERFACE ARTICULATE_HAVE_ROSBAG=1)
  message(STATUS "articulate: ROS bag input on (rosbag_storage)")
else()
  message(STATUS "articulate: ROS bag input off (librosbag-storage-dev not found)")
endif()
