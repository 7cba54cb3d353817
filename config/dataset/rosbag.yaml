# A ROS bag of an RGB-D camera (labelprop.datasets.rosbag): <root>/<sequence> is a ROS 1 .bag,
# a ROS 2 .db3 or .mcap, a ROS 2 bag folder (metadata.yaml), or a folder holding the bag.
# `labelprop ingest rosbag SRC NAME` writes the store and an experiment that sets root.
# Colour, depth aligned to colour and the colour camera_info are picked from the topics, or named
# by dataset.color_topic, depth_topic, camera_info_topic; 16UC1 depth is depth_scale counts per
# metre (null: 1000, millimetres), 32FC1 metres. No poses: the workflow estimates them. Other keys:
# the schema's defaults (docs/config.md).
name: rosbag
