<?xml version="1.0"?>
<!-- A ROS package manifest for the importer tests: the URDF names its meshes as
     package://pg_test_hand/..., which the importer resolves by finding this file. -->
<package format="2">
  <name>pg_test_hand</name>
  <version>0.1.0</version>
  <description>Three-digit test hand of prosthesis_grasp's URDF importer tests.</description>
  <maintainer email="dev@example.invalid">The prosthesis_grasp developers</maintainer>
  <license>MIT</license>
</package>
