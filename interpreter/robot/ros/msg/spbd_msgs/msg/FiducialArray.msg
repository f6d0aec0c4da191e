# What a robot's fiducial finder sees at one instant.
std_msgs/Header header
Fiducial[] fiducials
