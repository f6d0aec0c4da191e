-- turnedBy(a): the robot has turned by a since its current motor state began, either
-- way (turn_right until turnedBy(150) turns 150 degrees clockwise). The turn is
-- ctx.turned, summed tick by tick, so a turn of 270 degrees is not mistaken for one of
-- -90. It holds from |a| - tolerance on.
model "turnedBy" {
  signature = "turnedBy(a: angle)",
  achieve = "turn_by",
  params = {
    tolerance = deg(2),  -- short of a that counts as a
  },
  test = function(args, frame, ctx, p)
    return math.abs(ctx.turned) >= math.abs(args[1]) - p.tolerance
  end,
  observe = function(frame, ctx, p)
    return { { math.abs(ctx.turned) } }
  end,
  draw = function(args, frame, ctx, p)
    local start = ctx.start
    local to = ctx.turned < 0 and -math.abs(args[1]) or math.abs(args[1])
    local from = math.min(0, to)
    return { sector(start.x, start.y, 0.5, start.yaw + from, start.yaw + from + math.abs(to)) }
  end,
  describe = function(args, p)
    if args[1] == "_" then return "has turned" end
    return "turned " .. words_degrees(math.abs(args[1]))
  end,
}
