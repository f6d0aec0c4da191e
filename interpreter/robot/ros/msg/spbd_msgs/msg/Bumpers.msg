# A robot's bumpers at one instant (pressed: true), and whether its last motion was
# stopped by a collision (Stage's stall).
std_msgs/Header header
bool front
bool back
bool left
bool right
bool stalled
