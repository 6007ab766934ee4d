<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypenamespace="http://www.w3.org/2001/XMLSchema"?>
<!-- cairn as a ROS package (REP 149, format 3), built as a plain CMake project. The version
     follows project(cairn VERSION ...) in CMakeLists.txt (tests/core/version_test.cc checks). -->
<package format="3">
  <name>cairn</name>
  <version>0.1.0</version>
  <description>
    Pose-graph SLAM back-end on Ceres: SE(2)/SE(3) pose graphs read from g2o and TORO files,
    optimized (Levenberg-Marquardt, Gauss-Newton, dogleg, cycle space, HOG-Man hierarchy),
    analysed and evaluated; with command-line tools and factor plugins.
  </description>
  <maintainer email="maintainers@example.org">cairn maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>cmake</buildtool_depend>

  <depend>libceres-dev</depend>
  <depend>eigen</depend>
  <depend>libgoogle-glog-dev</depend>
  <depend>libgflags-dev</depend>
  <depend>suitesparse</depend>
  <!-- The command-line tools' JSON output (cli/). -->
  <build_depend>nlohmann-json-dev</build_depend>

  <test_depend>gtest</test_depend>
  <test_depend>gmock</test_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
