# ROS 1 from Debian 12 (roscpp, the message packages, tf2_ros, rosbag_storage), for the ROS
# part (robot/ros/, world/ros/, session/ros/): the target spbd_ros1, or SPBD_ROS_FOUND off.
#
# The catkin configs of nav_msgs, tf2_ros and rosbag_storage pull catkin and ament into the
# build (targets, options, BUILD_SHARED_LIBS): only roscpp's config is used, the rest are
# found as libraries. The message headers are generated afresh for C++20 (regen_ros_msgs.py),
# with spbd's own (spbd_msgs, robot/ros/msg/) beside them, in C++ and in Python (for
# rostopic and rosbag). ROS's Python tools need Debian's /usr/bin/python3.
set(SPBD_ROS_FOUND OFF)
set(SPBD_ROS_PYTHON /usr/bin/python3)
find_package(roscpp CONFIG QUIET)
find_library(SPBD_TF2_ROS_LIB tf2_ros)
find_library(SPBD_TF2_LIB tf2)
find_library(SPBD_ROSBAG_STORAGE_LIB rosbag_storage)
find_library(SPBD_CLASS_LOADER_LIB class_loader)
set(_spbd_ros_missing)
foreach(what roscpp_FOUND SPBD_TF2_ROS_LIB SPBD_TF2_LIB SPBD_ROSBAG_STORAGE_LIB SPBD_CLASS_LOADER_LIB)
  if(NOT ${what})
    list(APPEND _spbd_ros_missing ${what})
  endif()
endforeach()
foreach(file /usr/lib/gencpp/gen_cpp.py /usr/lib/genpy/genmsg_py.py /usr/share/nav_msgs/msg/Odometry.msg
             /usr/share/rosgraph_msgs/msg/Clock.msg /usr/share/std_srvs/srv/Empty.srv)
  if(NOT EXISTS ${file})
    list(APPEND _spbd_ros_missing ${file})
  endif()
endforeach()
if(_spbd_ros_missing)
  set(SPBD_ROS_MISSING "${_spbd_ros_missing}")
  return()
endif()

set(SPBD_ROS_GEN ${CMAKE_BINARY_DIR}/ros_gen)
set(SPBD_ROS_PY ${CMAKE_BINARY_DIR}/ros_py)
execute_process(COMMAND ${SPBD_ROS_PYTHON} ${PROJECT_SOURCE_DIR}/cmake/regen_ros_msgs.py ${SPBD_ROS_GEN}
                        std_msgs geometry_msgs nav_msgs sensor_msgs rosgraph_msgs std_srvs actionlib_msgs
                RESULT_VARIABLE _spbd_regen ERROR_VARIABLE _spbd_regen_error)
if(NOT _spbd_regen EQUAL 0)
  set(SPBD_ROS_MISSING "the message headers could not be generated: ${_spbd_regen_error}")
  return()
endif()

# spbd_msgs: C++ headers for spbd, Python modules for rostopic and rosbag (PYTHONPATH=build/ros_py).
set(SPBD_MSG_DIR ${PROJECT_SOURCE_DIR}/interpreter/robot/ros/msg/spbd_msgs/msg)
set(_spbd_msg_outputs)
foreach(m Bumpers Fiducial FiducialArray Lockstep)
  add_custom_command(
    OUTPUT ${SPBD_ROS_GEN}/spbd_msgs/${m}.h ${SPBD_ROS_PY}/spbd_msgs/msg/_${m}.py
    COMMAND ${SPBD_ROS_PYTHON} /usr/lib/gencpp/gen_cpp.py ${SPBD_MSG_DIR}/${m}.msg -p spbd_msgs
            -o ${SPBD_ROS_GEN}/spbd_msgs -e /usr/share/gencpp -I spbd_msgs:${SPBD_MSG_DIR} -I std_msgs:/usr/share/std_msgs/msg
    COMMAND ${SPBD_ROS_PYTHON} /usr/lib/genpy/genmsg_py.py ${SPBD_MSG_DIR}/${m}.msg -p spbd_msgs
            -o ${SPBD_ROS_PY}/spbd_msgs/msg -I spbd_msgs:${SPBD_MSG_DIR} -I std_msgs:/usr/share/std_msgs/msg
    DEPENDS ${SPBD_MSG_DIR}/${m}.msg
    COMMENT "Generating spbd_msgs/${m}" VERBATIM)
  list(APPEND _spbd_msg_outputs ${SPBD_ROS_GEN}/spbd_msgs/${m}.h ${SPBD_ROS_PY}/spbd_msgs/msg/_${m}.py)
endforeach()
add_custom_command(OUTPUT ${SPBD_ROS_PY}/spbd_msgs/__init__.py
  COMMAND ${SPBD_ROS_PYTHON} /usr/lib/genpy/genmsg_py.py --initpy -p spbd_msgs -o ${SPBD_ROS_PY}/spbd_msgs/msg
  COMMAND ${CMAKE_COMMAND} -E touch ${SPBD_ROS_PY}/spbd_msgs/__init__.py
  DEPENDS ${_spbd_msg_outputs} VERBATIM)
add_custom_target(spbd_msgs_generated DEPENDS ${_spbd_msg_outputs} ${SPBD_ROS_PY}/spbd_msgs/__init__.py)

# Their headers as system headers (they do not pass -Wshadow), the generated ones first.
set(SPBD_ROS_INCLUDE_DIRS ${SPBD_ROS_GEN} ${roscpp_INCLUDE_DIRS} /usr/include/pluginlib /usr/include/class_loader
                          /usr/include/rcpputils /usr/include/rcutils /usr/include/ament_index_cpp)
set(SPBD_ROS_LIBRARIES ${roscpp_LIBRARIES} ${SPBD_TF2_ROS_LIB} ${SPBD_TF2_LIB} ${SPBD_ROSBAG_STORAGE_LIB}
                       ${SPBD_CLASS_LOADER_LIB} console_bridge)
set(SPBD_ROS_FOUND ON)
