-- movedBy(d): the robot has moved d metres since its current motor state began:
-- the straight-line distance from ctx.start, the pose at that moment, to the robot's
-- pose now, whichever way it went. It holds from d - tolerance on, so a robot that
-- overshoots between two ticks has still moved by d; the sign of d is ignored.
model "movedBy" {
  signature = "movedBy(d: distance)",
  achieve = "move_by",
  params = {
    tolerance = 0.01,  -- metres short of d that count as d
  },
  test = function(args, frame, ctx, p)
    local dx, dy = frame.pose.x - ctx.start.x, frame.pose.y - ctx.start.y
    return math.sqrt(dx * dx + dy * dy) >= math.abs(args[1]) - p.tolerance
  end,
  observe = function(frame, ctx, p)
    local dx, dy = frame.pose.x - ctx.start.x, frame.pose.y - ctx.start.y
    return { { math.sqrt(dx * dx + dy * dy) } }
  end,
  draw = function(args, frame, ctx, p)
    return { circle(ctx.start.x, ctx.start.y, math.abs(args[1])) }
  end,
  describe = function(args, p)
    if args[1] == "_" then return "has moved" end
    return "moved " .. words_number(math.abs(args[1])) .. " m"
  end,
}
