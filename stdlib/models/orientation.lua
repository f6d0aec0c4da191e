-- orientation(a): the robot faces the angle a (counter-clockwise from the world's x
-- axis), within a tolerance; 359 degrees is near 1 degree.
model "orientation" {
  signature = "orientation(a: angle)",
  achieve = "turn_to",
  params = {
    tolerance = deg(5),  -- how far the heading may be from a, either way
  },
  test = function(args, frame, ctx, p)
    return math.abs(wrap(frame.pose.yaw - args[1])) <= p.tolerance
  end,
  observe = function(frame, ctx, p)
    return { { wrap(frame.pose.yaw) } }
  end,
  draw = function(args, frame, ctx, p)
    local pose = frame.pose
    return { sector(pose.x, pose.y, 1.0, args[1] - p.tolerance, args[1] + p.tolerance) }
  end,
  describe = function(args, p)
    if args[1] == "_" then return "faces some way" end
    return "faces " .. words_degrees(args[1])
  end,
}
