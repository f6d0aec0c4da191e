#!/usr/bin/python3
# The C++ headers of ROS 1 message packages, generated afresh with Debian's gencpp for C++20.
#
# Debian 12's prebuilt message headers (and ros/serialization.h) use
# ContainerAllocator::template rebind<T>::other, which C++20's std::allocator no longer has;
# gencpp 0.7's templates write std::allocator_traits<...>::rebind_alloc<T> instead. The
# messages' md5sums are the same, so the headers speak to every other ROS node.
#
# usage: regen_ros_msgs.py OUTDIR PACKAGE[=DIR] ...   (DIR: /usr/share/PACKAGE by default)
# Writes OUTDIR/PACKAGE/NAME.h for every message and service, and OUTDIR/ros/serialization.h.
import glob
import os
import re
import sys

import genmsg.template_tools as templates

out = sys.argv[1]
packages = []
for arg in sys.argv[2:]:
    name, _, folder = arg.partition('=')
    packages.append((name, folder or '/usr/share/' + name))
search = ['%s:%s/msg' % (name, folder) for name, folder in packages]
search += ['%s:/usr/share/%s/msg' % (p, p) for p in ('std_msgs', 'geometry_msgs', 'actionlib_msgs')
           if p not in dict(packages)]
for name, folder in packages:
    for f in sorted(glob.glob(folder + '/msg/*.msg') + glob.glob(folder + '/srv/*.srv')):
        templates.generate_from_file(f, name, os.path.join(out, name), '/usr/share/gencpp', search,
                                     {'msg.h.template': '@NAME@.h'}, {'srv.h.template': '@NAME@.h'})
os.makedirs(os.path.join(out, 'ros'), exist_ok=True)
text = open('/usr/include/ros/serialization.h').read()
text = re.sub(r'typename ContainerAllocator::template rebind<T>::other',
              'typename std::allocator_traits<ContainerAllocator>::template rebind_alloc<T>', text)
text = re.sub(r'#include "(roscpp_serialization_macros|serialized_message)\.h"', r'#include <ros/\1.h>', text)
with open(os.path.join(out, 'ros', 'serialization.h'), 'w') as f:
    f.write(text)
