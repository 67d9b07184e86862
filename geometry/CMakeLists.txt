# betty_geometry: the geometric world (scene, world file, FCL queries, Ceres steps, the arm read
# from URDF). Its headers speak Eigen only; FCL, OctoMap, Ceres, yaml-cpp, assimp and urdfdom stay
# in its sources. Position independent, so that the geometry plugin (a shared module) can link it statically.
find_package(assimp REQUIRED)
find_package(urdfdom REQUIRED)
# OMPL (the motion pipeline's sampling-based try): Debian's config names boost libraries beside
# libompl that libompl-dev does not install, so only its first library is linked.
find_package(ompl REQUIRED)
# MuJoCo (the physics: geometry/physics.h): Debian's libmujoco-dev.
find_package(mujoco REQUIRED)
list(GET OMPL_LIBRARIES 0 BETTY_OMPL_LIBRARY)
add_library(betty_geometry STATIC scene.cc contacts.cc collision.cc world_file.cc world_schema.cc octomap_file.cc enclosure.cc steps.cc steps_let_go.cc steps_bring.cc mjcf.cc physics.cc replay.cc motion.cc motion_check.cc motion_tries.cc motion_sampled.cc head_space.cc arm.cc urdf.cc ik.cc)
set_target_properties(betty_geometry PROPERTIES POSITION_INDEPENDENT_CODE ON)
betty_include_root(betty_geometry geometry)
target_link_libraries(betty_geometry PUBLIC Eigen3::Eigen
  PRIVATE fcl ccd octomap octomath Ceres::ceres yaml-cpp nlohmann_json::nlohmann_json assimp::assimp
  urdfdom::urdfdom_model console_bridge::console_bridge ${BETTY_OMPL_LIBRARY} mujoco::mujoco
  betty_common)
target_include_directories(betty_geometry SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
