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
